//! The name index: which child of a scope has a given name, and which
//! children repeat an earlier sibling's name.
//!
//! It is derived data, like the connection index: built on the first
//! look-up by name ([`Document::child`], [`Document::is_duplicate`]) in one
//! pass over the document, then kept right by every edit. Reading builds
//! none, so a document that is only read and written (`fmt`, `info`, a
//! conversion) never pays for it, and one that is looked up in pays once,
//! with every table sized exactly.
//!
//! A scope with at most [`SCAN_LIMIT`] named children is scanned (nodes,
//! with their few inputs, are most scopes); a wider one gets a
//! [`ChildIndex`]. Of two siblings with one name, the first is found (in
//! sibling order when the index is built; afterwards, the one that had the
//! name first) and the others are flagged as duplicates.

use super::child_index::ChildIndex;
use super::{Document, ElementData, ElementId, FLAG_REMOVED, interner, name_bytes_in, name_hash};

/// Named children that are scanned for a name rather than indexed.
const SCAN_LIMIT: u32 = 8;
/// In a scope word: the children are indexed, by the table whose index
/// the other bits hold.
const WIDE: u32 = 1 << 31;

/// See the [module docs](self).
#[derive(Clone, Debug, Default)]
pub(crate) struct NameIndex {
    /// Per element (by index; missing means 0): how its children are found
    /// by name. While it has at most [`SCAN_LIMIT`] named children, by
    /// scanning them (this holds their count); after, through
    /// `tables[word & !WIDE]`.
    scopes: Vec<u32>,
    /// Per element, a bit: an earlier sibling has its name.
    duplicate: Vec<u64>,
    tables: Vec<ChildIndex>,
    /// How many elements are flagged as duplicates.
    duplicates: usize,
}

/// Whether the element is found by name: trivia and nameless elements
/// (include directives) are not.
#[inline]
fn named(d: &ElementData) -> bool {
    !d.kind.is_trivia() && !d.name.is_empty()
}

impl NameIndex {
    /// The index of the whole document, in one pass over its scopes.
    pub(crate) fn build(doc: &Document) -> NameIndex {
        let n = doc.elements.len();
        let mut index = NameIndex { scopes: vec![0; n], duplicate: vec![0; n.div_ceil(64)], ..NameIndex::default() };
        let names = NamesOf::new(doc);
        // The distinct names of a scope while it is narrow.
        let mut seen: Vec<(ElementId, &[u8])> = Vec::with_capacity(SCAN_LIMIT as usize);
        for (i, d) in doc.elements.iter().enumerate() {
            let Some(first) = d.first_child else { continue };
            if d.flags & FLAG_REMOVED != 0 {
                continue;
            }
            seen.clear();
            let mut count = 0;
            let mut next = Some(first);
            // One walk of the children while the scope is narrow, which
            // most are; a wide one continues into a table.
            while let Some(c) = next {
                let cd = doc.data(c);
                next = cd.next;
                if !named(cd) {
                    continue;
                }
                if count == SCAN_LIMIT {
                    index.scopes[i] = index.table_from(&names, &seen, c);
                    break;
                }
                count += 1;
                index.scopes[i] = count;
                let name = names.of(cd);
                if seen.iter().any(|&(_, other)| interner::same_short(other, name)) {
                    index.flag(c);
                } else {
                    seen.push((c, name));
                }
            }
        }
        index
    }

    /// The table of a wide scope, while the index is built: `seen`, the
    /// distinct names of its first children, and the named children from
    /// `from` on. Returns the scope's word.
    fn table_from(&mut self, names: &NamesOf<'_>, seen: &[(ElementId, &[u8])], from: ElementId) -> u32 {
        let doc = names.doc;
        let rest = std::iter::successors(Some(from), |&c| doc.data(c).next).filter(|&c| named(doc.data(c)));
        let mut table = ChildIndex::default();
        table.reserve(seen.len() + rest.clone().count());
        for &(c, name) in seen {
            table.insert(name_hash(name), c);
        }
        for c in rest {
            let name = names.of(doc.data(c));
            let hash = name_hash(name);
            if table.find(hash, |other| names.of(doc.data(other)) == name).is_some() {
                self.flag(c);
            } else {
                table.insert(hash, c);
            }
        }
        self.tables.push(table);
        WIDE | (self.tables.len() - 1) as u32
    }

    #[inline]
    fn scope(&self, parent: ElementId) -> u32 {
        self.scopes.get(parent.index()).copied().unwrap_or(0)
    }

    fn set_scope(&mut self, parent: ElementId, word: u32) {
        let i = parent.index();
        if i >= self.scopes.len() {
            self.scopes.resize(i + 1, 0);
        }
        self.scopes[i] = word;
    }

    /// Whether an earlier sibling of `id` has its name.
    #[inline]
    pub(crate) fn is_duplicate(&self, id: ElementId) -> bool {
        let i = id.index();
        self.duplicate.get(i / 64).is_some_and(|w| w >> (i % 64) & 1 != 0)
    }

    fn flag(&mut self, id: ElementId) {
        let i = id.index();
        if i / 64 >= self.duplicate.len() {
            self.duplicate.resize(i / 64 + 1, 0);
        }
        self.duplicate[i / 64] |= 1 << (i % 64);
        self.duplicates += 1;
    }

    fn unflag(&mut self, id: ElementId) {
        let i = id.index();
        self.duplicate[i / 64] &= !(1 << (i % 64));
        self.duplicates -= 1;
    }

    /// The child of `parent` called `name` (not a duplicate).
    pub(crate) fn find(&self, doc: &Document, parent: ElementId, name: &str) -> Option<ElementId> {
        let scope = self.scope(parent);
        if scope & WIDE == 0 {
            return self.scan(doc, parent, name, None);
        }
        let name = name.as_bytes();
        self.tables[(scope & !WIDE) as usize].find(name_hash(name), |id| doc.name_bytes(doc.data(id)) == name)
    }

    /// The child of `parent` called `name`, other than `except`, found by
    /// walking the children.
    fn scan(&self, doc: &Document, parent: ElementId, name: &str, except: Option<ElementId>) -> Option<ElementId> {
        doc.children(parent).find(|&c| {
            let d = doc.data(c);
            Some(c) != except
                && !d.kind.is_trivia()
                && d.name.byte_len() == name.len()
                && !self.is_duplicate(c)
                && interner::same_short(doc.name_bytes(d), name.as_bytes())
        })
    }

    /// Counts `id`, just linked under `parent`; past [`SCAN_LIMIT`], gives
    /// `parent` a table of its other named children (`id` is added by
    /// [`NameIndex::add`] after, or already is when it only moves within
    /// `parent`, which cannot cross the limit).
    pub(crate) fn count_child(&mut self, doc: &Document, parent: ElementId, id: ElementId) {
        if !named(doc.data(id)) {
            return;
        }
        let scope = self.scope(parent);
        if scope & WIDE != 0 {
            return;
        }
        if scope < SCAN_LIMIT {
            self.set_scope(parent, scope + 1);
            return;
        }
        let mut table = ChildIndex::default();
        table.reserve(scope as usize * 2);
        for c in doc.children(parent) {
            let d = doc.data(c);
            if c != id && named(d) && !self.is_duplicate(c) {
                table.insert(name_hash(doc.name_bytes(d)), c);
            }
        }
        self.set_scope(parent, WIDE | self.tables.len() as u32);
        self.tables.push(table);
    }

    /// Uncounts `id`, just unlinked from `parent`. A table, once made,
    /// stays: the count matters only below the limit.
    pub(crate) fn uncount_child(&mut self, doc: &Document, parent: ElementId, id: ElementId) {
        let scope = self.scope(parent);
        if named(doc.data(id)) && scope & WIDE == 0 {
            self.set_scope(parent, scope.saturating_sub(1));
        }
    }

    /// Adds `id` under its name in its parent's scope, or flags it as a
    /// duplicate if a sibling has the name already.
    pub(crate) fn add(&mut self, doc: &Document, id: ElementId) {
        let d = doc.data(id);
        let Some(parent) = d.parent.filter(|_| named(d)) else { return };
        let name = doc.name_of(d);
        let scope = self.scope(parent);
        let taken = if scope & WIDE == 0 {
            self.scan(doc, parent, name, Some(id)).is_some()
        } else {
            let name = name.as_bytes();
            let hash = name_hash(name);
            let table = &mut self.tables[(scope & !WIDE) as usize];
            let taken = table.find(hash, |other| doc.name_bytes(doc.data(other)) == name).is_some();
            if !taken {
                table.insert(hash, id);
            }
            taken
        };
        if taken {
            self.flag(id);
        }
    }

    /// Takes `id` out of its parent's scope. With `promote`, the next
    /// sibling of the same name, if any, takes its place.
    pub(crate) fn remove(&mut self, doc: &Document, id: ElementId, promote: bool) {
        let d = doc.data(id);
        let Some(parent) = d.parent.filter(|_| named(d)) else { return };
        if self.is_duplicate(id) {
            self.unflag(id);
            return;
        }
        let name = doc.name_bytes(d);
        let hash = name_hash(name);
        let scope = self.scope(parent);
        if scope & WIDE != 0 {
            self.tables[(scope & !WIDE) as usize].remove(hash, id);
        }
        // The scan is skipped unless the document has duplicates at all, so
        // removing many elements from one scope stays linear.
        if !promote || self.duplicates == 0 {
            return;
        }
        let successor =
            doc.children(parent).find(|&c| c != id && self.is_duplicate(c) && doc.name_bytes(doc.data(c)) == name);
        if let Some(s) = successor {
            self.unflag(s);
            if scope & WIDE != 0 {
                self.tables[(scope & !WIDE) as usize].insert(hash, s);
            }
        }
    }
}

/// The names of a document's elements as bytes, for building the index:
/// each file's text is looked up once, not once per name.
struct NamesOf<'d> {
    doc: &'d Document,
    files: Vec<&'d str>,
}

impl<'d> NamesOf<'d> {
    fn new(doc: &'d Document) -> NamesOf<'d> {
        NamesOf { doc, files: doc.files.iter().map(|f| f.utf8().unwrap_or("")).collect() }
    }

    #[inline]
    fn of(&self, d: &ElementData) -> &'d [u8] {
        name_bytes_in(self.doc.text.as_bytes(), |file| self.files.get(file).copied(), d)
    }
}

#[cfg(test)]
mod tests {
    use crate::document::{Document, ElementId, Position};
    use crate::{ReadOptions, read_str};

    /// A wide scope (`g`, twelve nodes, `n3` twice) and a narrow one (node
    /// `n0`, its input `in1` twice).
    fn read_graph() -> (Document, ElementId) {
        let mut text = String::from("<materialx version=\"1.39\">\n  <nodegraph name=\"g\">\n");
        text.push_str("    <add name=\"n0\" type=\"float\">\n");
        text.push_str("      <input name=\"in1\" type=\"float\" value=\"1\"/>\n");
        text.push_str("      <input name=\"in1\" type=\"float\" value=\"2\"/>\n");
        text.push_str("    </add>\n");
        for n in [1, 2, 3, 3, 4, 5, 6, 7, 8, 9, 10] {
            text.push_str(&format!("    <add name=\"n{n}\" type=\"float\"/>\n"));
        }
        text.push_str("  </nodegraph>\n</materialx>\n");
        let doc = read_str(&text, "names.mtlx", &ReadOptions::default()).unwrap();
        let g = doc.child_elements(doc.root()).next().unwrap();
        (doc, g)
    }

    #[test]
    fn reading_builds_no_index_and_the_first_look_up_builds_it() {
        let (doc, g) = read_graph();
        assert!(doc.derived.names.get().is_none());
        assert_eq!(doc.child(g, "n7").map(|n| doc.name(n)), Some("n7"));
        assert!(doc.derived.names.get().is_some());
    }

    #[test]
    fn duplicates_are_found_when_the_index_is_built() {
        let (doc, g) = read_graph();
        let nodes: Vec<ElementId> = doc.child_elements(g).collect();
        let inputs: Vec<ElementId> = doc.child_elements(nodes[0]).collect();
        let flagged: Vec<bool> = nodes.iter().chain(&inputs).map(|&e| doc.is_duplicate(e)).collect();
        let mut expected = vec![false; nodes.len() + inputs.len()];
        // The second `n3` and the second `in1`.
        expected[4] = true;
        expected[nodes.len() + 1] = true;
        assert_eq!(flagged, expected);
        assert_eq!(doc.child(g, "n3"), Some(nodes[3]));
        assert_eq!(doc.child(nodes[0], "in1"), Some(inputs[0]));
    }

    #[test]
    fn edits_before_the_first_look_up_are_what_it_sees() {
        let (mut doc, g) = read_graph();
        let nodes: Vec<ElementId> = doc.child_elements(g).collect();
        let inputs: Vec<ElementId> = doc.child_elements(nodes[0]).collect();
        // No look-up by name happens in these edits.
        doc.remove(nodes[3]).unwrap();
        doc.remove(inputs[0]).unwrap();
        doc.move_element(nodes[9], g, Position::First).unwrap();
        doc.remove(nodes[1]).unwrap();
        assert!(doc.derived.names.get().is_none());

        assert_eq!(doc.child(g, "n3"), Some(nodes[4]));
        assert!(!doc.is_duplicate(nodes[4]));
        assert_eq!(doc.child(nodes[0], "in1"), Some(inputs[1]));
        assert!(!doc.is_duplicate(inputs[1]));
        assert_eq!(doc.child(g, "n1"), None);
        assert_eq!(doc.child(g, "n8"), Some(nodes[9]));
        for &n in nodes.iter().filter(|&&n| doc.is_live(n)) {
            assert_eq!(doc.child(g, doc.name(n)), Some(n));
        }
    }

    #[test]
    fn the_first_in_sibling_order_keeps_the_name_when_the_index_is_built() {
        let (mut doc, g) = read_graph();
        let nodes: Vec<ElementId> = doc.child_elements(g).collect();
        // The second `n3` moves before the first, before any look-up.
        doc.move_element(nodes[4], g, Position::Before(nodes[3])).unwrap();
        assert_eq!(doc.child(g, "n3"), Some(nodes[4]));
        assert!(doc.is_duplicate(nodes[3]));
        // Once built, the index keeps who has the name across moves, and
        // gives it to the duplicate when its holder goes.
        doc.move_element(nodes[3], g, Position::First).unwrap();
        assert_eq!(doc.child(g, "n3"), Some(nodes[4]));
        doc.remove(nodes[4]).unwrap();
        assert_eq!(doc.child(g, "n3"), Some(nodes[3]));
        assert!(!doc.is_duplicate(nodes[3]));
    }

    #[test]
    fn a_scope_that_grows_past_the_scan_limit_gets_a_table() {
        let (mut doc, g) = read_graph();
        let node = doc.child_elements(g).next().unwrap();
        assert_eq!(doc.name_index().scope(node), 2);
        for i in 2..12 {
            doc.add_element(node, "input", &format!("in{i}"), Position::Last).unwrap();
        }
        assert_ne!(doc.name_index().scope(node) & super::WIDE, 0);
        for i in 1..12 {
            let input = doc.child(node, &format!("in{i}")).unwrap();
            assert_eq!(doc.name(input), format!("in{i}"));
        }
        assert_eq!(doc.child(node, "in12"), None);
        assert_ne!(doc.name_index().scope(g) & super::WIDE, 0);
    }
}
