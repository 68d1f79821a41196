//! Interned strings for the small vocabularies of a document: categories and
//! attribute names. Element names and values are not interned (they are
//! mostly unique); they live in the document's text buffer.
//!
//! The commonest attribute names and categories are interned up front, in
//! a fixed order, so their symbols are the same in every document and are
//! found by a `match` on the string (compiled to a few integer
//! comparisons) instead of a hash look-up: reading interns every attribute
//! name, and every attribute query needs the symbol of the name asked for.

use rustc_hash::FxBuildHasher;
use std::collections::HashMap;

/// An interned string: an index into an [`Interner`].
#[derive(Copy, Clone, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub(crate) struct Sym(pub(crate) u32);

/// The strings every interner starts with, their symbols their positions.
const WELL_KNOWN: [&str; 33] = [
    "materialx",
    "type",
    "value",
    "nodename",
    "nodegraph",
    "output",
    "interfacename",
    "uniform",
    "input",
    "nodedef",
    "version",
    "colorspace",
    "node",
    "channels",
    "defaultgeomprop",
    "unit",
    "unittype",
    "xpos",
    "ypos",
    "doc",
    "comment",
    "newline",
    "implementation",
    "member",
    "target",
    "isdefaultversion",
    "inherit",
    "namespace",
    "nodegroup",
    "default",
    "enum",
    "enumvalues",
    "uiname",
];

/// The symbol of a [`WELL_KNOWN`] string.
#[inline]
fn well_known(s: &str) -> Option<Sym> {
    let index = match s {
        "materialx" => 0,
        "type" => 1,
        "value" => 2,
        "nodename" => 3,
        "nodegraph" => 4,
        "output" => 5,
        "interfacename" => 6,
        "uniform" => 7,
        "input" => 8,
        "nodedef" => 9,
        "version" => 10,
        "colorspace" => 11,
        "node" => 12,
        "channels" => 13,
        "defaultgeomprop" => 14,
        "unit" => 15,
        "unittype" => 16,
        "xpos" => 17,
        "ypos" => 18,
        "doc" => 19,
        "comment" => 20,
        "newline" => 21,
        "implementation" => 22,
        "member" => 23,
        "target" => 24,
        "isdefaultversion" => 25,
        "inherit" => 26,
        "namespace" => 27,
        "nodegroup" => 28,
        "default" => 29,
        "enum" => 30,
        "enumvalues" => 31,
        "uiname" => 32,
        _ => return None,
    };
    Some(Sym(index))
}

/// A string interner. Strings are never removed. The [`WELL_KNOWN`] ones
/// are there from the start without being stored: their symbols come first.
#[derive(Clone, Default)]
pub(crate) struct Interner {
    map: HashMap<Box<str>, Sym, FxBuildHasher>,
    /// The strings after the well-known ones.
    strings: Vec<Box<str>>,
}

impl Interner {
    pub(crate) fn intern(&mut self, s: &str) -> Sym {
        if let Some(sym) = self.get(s) {
            return sym;
        }
        let index = WELL_KNOWN.len() + self.strings.len();
        let sym = Sym(u32::try_from(index).expect("interner overflow"));
        self.strings.push(s.into());
        self.map.insert(s.into(), sym);
        sym
    }

    #[inline]
    pub(crate) fn get(&self, s: &str) -> Option<Sym> {
        well_known(s).or_else(|| self.map.get(s).copied())
    }

    #[inline]
    pub(crate) fn resolve(&self, sym: Sym) -> &str {
        let index = sym.0 as usize;
        match WELL_KNOWN.get(index) {
            Some(s) => s,
            None => &self.strings[index - WELL_KNOWN.len()],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn well_known_strings_have_their_positions() {
        let mut interner = Interner::default();
        for (i, s) in WELL_KNOWN.iter().enumerate() {
            assert_eq!(well_known(s), Some(Sym(i as u32)));
            assert_eq!(interner.intern(s), Sym(i as u32));
            assert_eq!(interner.resolve(Sym(i as u32)), *s);
        }
        let other = interner.intern("texcoord");
        assert_eq!(other, Sym(WELL_KNOWN.len() as u32));
        assert_eq!(interner.get("texcoord"), Some(other));
        assert_eq!(interner.get("absent"), None);
    }
}
