//! Interned strings for the small vocabularies of a document: categories and
//! attribute names. Element names and values are not interned (they are
//! mostly unique); they live in the document's text buffer.

use rustc_hash::FxBuildHasher;
use std::collections::HashMap;

/// An interned string: an index into an [`Interner`].
#[derive(Copy, Clone, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub(crate) struct Sym(pub(crate) u32);

/// A string interner. Strings are never removed.
#[derive(Clone, Default)]
pub(crate) struct Interner {
    map: HashMap<Box<str>, Sym, FxBuildHasher>,
    strings: Vec<Box<str>>,
}

impl Interner {
    pub(crate) fn intern(&mut self, s: &str) -> Sym {
        if let Some(&sym) = self.map.get(s) {
            return sym;
        }
        let sym = Sym(u32::try_from(self.strings.len()).expect("interner overflow"));
        self.strings.push(s.into());
        self.map.insert(s.into(), sym);
        sym
    }

    pub(crate) fn get(&self, s: &str) -> Option<Sym> {
        self.map.get(s).copied()
    }

    pub(crate) fn resolve(&self, sym: Sym) -> &str {
        &self.strings[sym.0 as usize]
    }
}
