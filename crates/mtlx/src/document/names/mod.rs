//! The name index: which child of a scope has a given name, and which
//! children repeat an earlier sibling's name.
//!
//! It is derived data, like the connection index: built on the first
//! look-up by name ([`Document::child`], [`Document::is_duplicate`]), for
//! the whole document at once (see [`build`]), then kept right by every
//! edit. Reading builds
//! none, so a document that is only read and written (`fmt`, `info`, a
//! conversion) never pays for it, and one that is looked up in pays once.
//!
//! A scope with at most [`SCAN_LIMIT`] named children is scanned (nodes,
//! with their few inputs, are most scopes); a wider one gets a
//! [`ChildIndex`]. Which one is the scope's [`ScopeWord`], kept in the
//! element's own record: a look-up reads that record anyway, and a word
//! apart would cost a cache miss per look-up on large documents. Of two
//! siblings with one name, the first is found (in sibling order when the
//! index is built; afterwards, the one that had the name first) and the
//! others are flagged as duplicates.

mod build;

use super::change::{Change, Phase};
use super::child_index::ChildIndex;
use super::{Document, ElementData, ElementId, interner, name_bytes_in, name_hash};
use crate::source::SourceFile;
use std::sync::atomic::{AtomicU32, Ordering};

/// Named children that are scanned for a name rather than indexed.
const SCAN_LIMIT: u32 = 8;
/// In a scope word: the children are indexed, by the table whose index
/// the other bits hold.
const WIDE: u32 = 1 << 31;

/// How an element's children are found by name, once the name index is
/// built: while it has at most [`SCAN_LIMIT`] named children, by scanning
/// them (the word holds their count); after, through table `word & !WIDE`
/// of the index. Atomic so that the index, built on first use through a
/// shared reference, can write it: the build runs once, inside the
/// index's `OnceLock`, and every reader reads it only after that (the
/// lock orders the two), so relaxed ordering suffices. Edits, which hold
/// the document exclusively, write it the same way.
#[derive(Debug, Default)]
pub(crate) struct ScopeWord(AtomicU32);

impl Clone for ScopeWord {
    fn clone(&self) -> Self {
        ScopeWord(AtomicU32::new(self.get()))
    }
}

impl ScopeWord {
    #[inline]
    fn get(&self) -> u32 {
        self.0.load(Ordering::Relaxed)
    }

    #[inline]
    fn set(&self, word: u32) {
        self.0.store(word, Ordering::Relaxed)
    }
}

/// What the index reads of a document: its elements and their names.
/// Borrowed apart from the index, so that edits can update the index while
/// they read the elements.
#[derive(Copy, Clone)]
pub(crate) struct Tree<'d> {
    pub(super) elements: &'d [ElementData],
    pub(super) buffer: &'d [u8],
    pub(super) files: &'d [SourceFile],
}

impl<'d> Tree<'d> {
    pub(super) fn of(doc: &'d Document) -> Tree<'d> {
        Tree { elements: &doc.elements, buffer: doc.text.as_bytes(), files: &doc.files }
    }

    #[inline]
    fn data(self, id: ElementId) -> &'d ElementData {
        &self.elements[id.index()]
    }

    #[inline]
    fn name(self, d: &ElementData) -> &'d [u8] {
        name_bytes_in(self.buffer, |file| self.files.get(file).and_then(|f| f.utf8()), d)
    }

    /// The children of `parent`, trivia included, from `first` on.
    fn siblings_from(self, first: Option<ElementId>) -> impl Iterator<Item = ElementId> + Clone + 'd {
        std::iter::successors(first, move |&c| self.data(c).next)
    }

    fn children(self, parent: ElementId) -> impl Iterator<Item = ElementId> + Clone + 'd {
        self.siblings_from(self.data(parent).first_child)
    }

    /// `top` and every element below it, trivia included, in pre-order,
    /// following the tree's links (no stack to allocate).
    pub(super) fn subtree(self, top: ElementId) -> impl Iterator<Item = ElementId> + 'd {
        std::iter::successors(Some(top), move |&cur| {
            let d = self.data(cur);
            if let Some(child) = d.first_child {
                return Some(child);
            }
            let mut at = cur;
            while at != top {
                let a = self.data(at);
                if let Some(next) = a.next {
                    return Some(next);
                }
                at = a.parent?;
            }
            None
        })
    }
}

/// See the [module docs](self).
#[derive(Clone, Debug, Default)]
pub(crate) struct NameIndex {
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
    /// Keeps the index right across `change` (see
    /// [`crate::document::change`]): only elements added, removed, moved to
    /// another scope or renamed change what it records.
    pub(crate) fn apply(&mut self, tree: Tree<'_>, phase: Phase, change: Change<'_>) {
        match (phase, change) {
            (Phase::After, Change::Added(top)) => {
                // Every element of a new subtree is new: its scopes are
                // indexed as a build indexes them, each child once.
                self.add_fresh_scopes(tree, top);
                if let Some(parent) = tree.data(top).parent {
                    self.count_child(tree, parent, top);
                    self.add(tree, top);
                }
            }
            (Phase::Before, Change::Removed(top)) => {
                self.remove(tree, top, true);
                // Descendants' own names are keyed by their (removed)
                // parent; take them out so look-ups never see them.
                for cur in tree.subtree(top).skip(1) {
                    self.remove(tree, cur, false);
                }
                if let Some(parent) = tree.data(top).parent {
                    self.uncount_child(tree, parent, top);
                }
            }
            (Phase::Before, Change::Moved { id, from, to }) if from != to => {
                self.remove(tree, id, true);
                self.uncount_child(tree, from, id);
            }
            (Phase::After, Change::Moved { id, from, to }) if from != to => {
                self.count_child(tree, to, id);
                self.add(tree, id);
            }
            (Phase::Before, Change::Renamed(id)) => self.remove(tree, id, true),
            (Phase::After, Change::Renamed(id)) => self.add(tree, id),
            _ => {}
        }
    }

    /// Whether an earlier sibling of `id` has its name.
    #[inline]
    pub(crate) fn is_duplicate(&self, id: ElementId) -> bool {
        let i = id.index();
        self.duplicate.get(i / 64).is_some_and(|w| w >> (i % 64) & 1 != 0)
    }

    pub(super) fn flag(&mut self, id: ElementId) {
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
    #[inline]
    pub(crate) fn find(&self, tree: Tree<'_>, parent: ElementId, name: &str) -> Option<ElementId> {
        let word = tree.data(parent).names.get();
        let name = name.as_bytes();
        if word & WIDE == 0 {
            return self.scan(tree, parent, name, None);
        }
        self.tables[(word & !WIDE) as usize]
            .find(name_hash(name), |id| interner::same_short(tree.name(tree.data(id)), name))
    }

    /// The child of `parent` called `name`, other than `except`, found by
    /// walking the children.
    fn scan(&self, tree: Tree<'_>, parent: ElementId, name: &[u8], except: Option<ElementId>) -> Option<ElementId> {
        tree.children(parent).find(|&c| {
            let d = tree.data(c);
            Some(c) != except
                && !d.kind.is_trivia()
                && d.name.byte_len() == name.len()
                && !self.is_duplicate(c)
                && interner::same_short(tree.name(d), name)
        })
    }

    /// Counts `id`, just linked under `parent`; past [`SCAN_LIMIT`], gives
    /// `parent` a table of its other named children (`id` is added by
    /// [`NameIndex::add`] after, or already is when it only moves within
    /// `parent`, which cannot cross the limit).
    pub(crate) fn count_child(&mut self, tree: Tree<'_>, parent: ElementId, id: ElementId) {
        if !named(tree.data(id)) {
            return;
        }
        let scope = &tree.data(parent).names;
        let word = scope.get();
        if word & WIDE != 0 {
            return;
        }
        if word < SCAN_LIMIT {
            scope.set(word + 1);
            return;
        }
        let mut table = ChildIndex::default();
        table.reserve(word as usize * 2);
        for c in tree.children(parent) {
            let d = tree.data(c);
            if c != id && named(d) && !self.is_duplicate(c) {
                table.insert(name_hash(tree.name(d)), c);
            }
        }
        scope.set(WIDE | self.tables.len() as u32);
        self.tables.push(table);
    }

    /// Uncounts `id`, just unlinked from `parent`. A table, once made,
    /// stays: the count matters only below the limit.
    pub(crate) fn uncount_child(&mut self, tree: Tree<'_>, parent: ElementId, id: ElementId) {
        let scope = &tree.data(parent).names;
        let word = scope.get();
        if named(tree.data(id)) && word & WIDE == 0 {
            scope.set(word.saturating_sub(1));
        }
    }

    /// Adds `id` under its name in its parent's scope, or flags it as a
    /// duplicate if a sibling has the name already.
    pub(crate) fn add(&mut self, tree: Tree<'_>, id: ElementId) {
        let d = tree.data(id);
        let Some(parent) = d.parent.filter(|_| named(d)) else { return };
        let name = tree.name(d);
        let word = tree.data(parent).names.get();
        if word & WIDE != 0 {
            let same = |other| interner::same_short(tree.name(tree.data(other)), name);
            self.insert_or_flag((word & !WIDE) as usize, name_hash(name), id, same);
        } else if self.scan(tree, parent, name, Some(id)).is_some() {
            self.flag(id);
        }
    }

    /// Adds `id`, whose name hashes to `hash`, to table `t`, or flags it as
    /// a duplicate when `same` holds for an entry already there.
    fn insert_or_flag(&mut self, t: usize, hash: u64, id: ElementId, same: impl FnMut(ElementId) -> bool) {
        if self.tables[t].find(hash, same).is_some() {
            self.flag(id);
        } else {
            self.tables[t].insert(hash, id);
        }
    }

    /// Takes `id` out of its parent's scope. With `promote`, the next
    /// sibling of the same name, if any, takes its place.
    pub(crate) fn remove(&mut self, tree: Tree<'_>, id: ElementId, promote: bool) {
        let d = tree.data(id);
        let Some(parent) = d.parent.filter(|_| named(d)) else { return };
        if self.is_duplicate(id) {
            self.unflag(id);
            return;
        }
        let name = tree.name(d);
        let hash = name_hash(name);
        let word = tree.data(parent).names.get();
        if word & WIDE != 0 {
            self.tables[(word & !WIDE) as usize].remove(hash, id);
        }
        // The scan is skipped unless the document has duplicates at all, so
        // removing many elements from one scope stays linear.
        if !promote || self.duplicates == 0 {
            return;
        }
        let successor =
            tree.children(parent).find(|&c| c != id && self.is_duplicate(c) && tree.name(tree.data(c)) == name);
        if let Some(s) = successor {
            self.unflag(s);
            if word & WIDE != 0 {
                self.tables[(word & !WIDE) as usize].insert(hash, s);
            }
        }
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
        let g = doc.children(doc.root()).next().unwrap();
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
    fn threads_that_look_up_at_once_share_one_build() {
        let (doc, g) = read_graph();
        let nodes: Vec<ElementId> = doc.children(g).collect();
        std::thread::scope(|s| {
            for _ in 0..4 {
                s.spawn(|| {
                    for &n in &nodes {
                        let found = doc.child(g, doc.name(n));
                        assert_eq!(found.map(|f| doc.name(f)), Some(doc.name(n)));
                        assert_eq!(found == Some(n), !doc.is_duplicate(n));
                    }
                });
            }
        });
    }

    #[test]
    fn duplicates_are_found_when_the_index_is_built() {
        let (doc, g) = read_graph();
        let nodes: Vec<ElementId> = doc.children(g).collect();
        let inputs: Vec<ElementId> = doc.children(nodes[0]).collect();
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
        let nodes: Vec<ElementId> = doc.children(g).collect();
        let inputs: Vec<ElementId> = doc.children(nodes[0]).collect();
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
        let nodes: Vec<ElementId> = doc.children(g).collect();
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
        let node = doc.children(g).next().unwrap();
        doc.name_index();
        assert_eq!(doc.data(node).names.get(), 2);
        for i in 2..12 {
            doc.add_element(node, "input", &format!("in{i}"), Position::Last).unwrap();
        }
        assert_ne!(doc.data(node).names.get() & super::WIDE, 0);
        for i in 1..12 {
            let input = doc.child(node, &format!("in{i}")).unwrap();
            assert_eq!(doc.name(input), format!("in{i}"));
        }
        assert_eq!(doc.child(node, "in12"), None);
        assert_ne!(doc.data(g).names.get() & super::WIDE, 0);
    }
}
