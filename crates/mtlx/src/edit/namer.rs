//! Fresh element names, issued without rescanning a scope.
//!
//! A name is kept when it is free; a taken one is bumped as MaterialX's
//! `createValidChildName` bumps it (`add1` → `add2`, `mix` → `mix2`). The
//! namer remembers the last name it issued for each (scope, base), so
//! flattening the same graph thousands of times into one scope starts each
//! search where the previous one stopped instead of walking `add2`, `add3`...
//! again: naming stays linear in the number of names issued. At document
//! scope, the names of the data library's elements are taken too.

use crate::document::{Document, ElementId, increment_name};
use hashbrown::{Equivalent, HashMap};
use rustc_hash::FxBuildHasher;
use std::borrow::Cow;
use std::hash::{Hash, Hasher};

/// Issues names that are free in a scope: a free name is kept, a taken one
/// bumped as MaterialX bumps it, and the search for each (scope, base)
/// resumes where the last one stopped.
#[derive(Debug, Default, Clone)]
pub struct Namer {
    /// The last name issued per (scope, base), looked up by a borrowed
    /// base ([`Base`]): flattening asks for every copy it makes.
    last: HashMap<(ElementId, String), String, FxBuildHasher>,
}

/// A borrowed (scope, base) key of [`Namer::last`], hashed as the owned one.
struct Base<'b>(ElementId, &'b str);

impl Hash for Base<'_> {
    fn hash<H: Hasher>(&self, state: &mut H) {
        // As the tuple `(ElementId, String)` hashes: its fields in order.
        self.0.hash(state);
        self.1.hash(state);
    }
}

impl Equivalent<(ElementId, String)> for Base<'_> {
    fn equivalent(&self, key: &(ElementId, String)) -> bool {
        self.0 == key.0 && self.1 == key.1
    }
}

impl Namer {
    /// A namer with no memory.
    pub fn new() -> Namer {
        Namer::default()
    }

    /// A name free among `scope`'s children, made from `base`.
    pub fn fresh(&mut self, doc: &Document, scope: ElementId, base: &str) -> String {
        self.fresh_where(doc, scope, base, |_| true)
    }

    /// A name free among `scope`'s children for which `also_free` holds too
    /// (say, free in a second scope the element passes through).
    pub fn fresh_where(
        &mut self,
        doc: &Document,
        scope: ElementId,
        base: &str,
        also_free: impl Fn(&str) -> bool,
    ) -> String {
        let base = sanitise(base);
        let free = |n: &str| !is_taken(doc, scope, n) && also_free(n);
        if free(&base) {
            return base.into_owned();
        }
        let mut candidate = match self.last.get(&Base(scope, &base)) {
            Some(last) => increment_name(last),
            None => increment_name(&base),
        };
        while !free(&candidate) {
            candidate = increment_name(&candidate);
        }
        match self.last.get_mut(&Base(scope, &base)) {
            Some(last) => last.clone_from(&candidate),
            None => {
                self.last.insert((scope, base.into_owned()), candidate.clone());
            }
        }
        candidate
    }
}

/// Whether `name` is taken in `scope`: by a child, or, at document scope,
/// by an element of the data library. MaterialX looks document-scope names
/// up through the data library first, so a node named `material` or
/// `float` (typedefs) would be found by no connection that names it.
pub(crate) fn is_taken(doc: &Document, scope: ElementId, name: &str) -> bool {
    doc.child(scope, name).is_some()
        || (scope == doc.root() && doc.library().is_some_and(|l| l.child(l.root(), name).is_some()))
}

/// A valid MaterialX name made from `base`: characters other than letters,
/// digits, `_` and `:` become `_`; an empty name becomes `_`. A name that
/// is valid already (the usual case) is borrowed, not copied.
fn sanitise(base: &str) -> Cow<'_, str> {
    let valid = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == ':';
    if !base.is_empty() && base.chars().all(valid) {
        return Cow::Borrowed(base);
    }
    let name: String =
        base.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' || c == ':' { c } else { '_' }).collect();
    if name.is_empty() { Cow::Borrowed("_") } else { Cow::Owned(name) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::Position;

    #[test]
    fn free_names_are_kept_and_taken_ones_bumped() {
        let mut doc = Document::new();
        let root = ElementId::ROOT;
        let mut namer = Namer::new();
        assert_eq!(namer.fresh(&doc, root, "add1"), "add1");
        doc.add_element(root, "add", "add1", Position::Last).unwrap();
        doc.add_element(root, "add", "add2", Position::Last).unwrap();
        let n = namer.fresh(&doc, root, "add1");
        assert_eq!(n, "add3");
        doc.add_element(root, "add", &n, Position::Last).unwrap();
        // The search resumes after the last issued name.
        assert_eq!(namer.fresh(&doc, root, "add1"), "add4");
        assert_eq!(namer.fresh(&doc, root, "a b"), "a_b");
        assert_eq!(namer.fresh_where(&doc, root, "x", |n| n != "x"), "x2");
    }

    #[test]
    fn library_names_are_taken_at_document_scope_only() {
        let mut library = Document::new();
        library.add_element(ElementId::ROOT, "typedef", "material", Position::Last).unwrap();
        let mut doc = Document::new();
        doc.set_library(Some(std::sync::Arc::new(library)));
        let graph = doc.add_element(ElementId::ROOT, "nodegraph", "g", Position::Last).unwrap();
        let mut namer = Namer::new();
        assert_eq!(namer.fresh(&doc, ElementId::ROOT, "material"), "material2");
        assert_eq!(namer.fresh(&doc, graph, "material"), "material");
    }
}
