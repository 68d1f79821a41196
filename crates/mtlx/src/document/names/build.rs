//! Building the name index of a whole document, on its first look-up. Two
//! ways: walking each scope's children, which works whatever edits did to
//! the order of the element records; and, for large documents whose records are in document order
//! (as read), one pass over the records with a stack of the scopes still
//! open, which reads each record once. On small documents the walk is the
//! faster (the one pass was 4 % slower reading the corpus and building its
//! indexes: it pushes a frame per scope, and a scope's children lie next
//! to it, in cache).

use super::{ChildIndex, NameIndex, SCAN_LIMIT, Tree, WIDE, named};
use crate::document::{ElementData, ElementId, FLAG_REMOVED, interner, name_bytes_in, name_hash};

/// Documents of at least this many elements are indexed in one pass in
/// document order, when their records are in it: past the caches, walking
/// each scope's children reads the records again, far apart (a document of
/// 150 000 elements, one scope of 50 000 nodes: 10 ms walked). Below, the
/// walk is faster: the children lie next to their scope, in cache.
const IN_ORDER_FROM: usize = 1 << 14;

impl NameIndex {
    /// The index of the whole document; sets every element's scope word.
    pub(crate) fn build(tree: Tree<'_>) -> NameIndex {
        let names = FileNames::of(tree);
        if tree.elements.len() >= IN_ORDER_FROM {
            if let Some(index) = NameIndex::build_in_order(&names) {
                return index;
            }
        }
        NameIndex::build_by_walk(&names)
    }

    /// The index by walking each scope's children, whatever the order of
    /// the element records.
    fn build_by_walk(names: &FileNames<'_>) -> NameIndex {
        let tree = names.tree;
        // Duplicates are rare: their bits are allocated when one is met.
        let mut index = NameIndex::default();
        for (i, d) in tree.elements.iter().enumerate() {
            if d.first_child.is_none() || d.flags & FLAG_REMOVED != 0 {
                d.names.set(0);
                continue;
            }
            let mut scope = ScopeBuild::new(ElementId::from_index(i), d, true);
            for c in tree.siblings_from(d.first_child) {
                let cd = tree.data(c);
                if named(cd) {
                    scope.add(&mut index, names, c, cd);
                }
            }
            d.names.set(scope.word());
        }
        index
    }

    /// Indexes the scopes of the subtree of `top`, every element of which
    /// is new (made or copied in one edit, none in the index yet): each
    /// element's children are counted and checked for repeated names as a
    /// build checks them. `top` itself is its parent's to index.
    pub(super) fn add_fresh_scopes(&mut self, tree: Tree<'_>, top: ElementId) {
        let names = FileNames::of(tree);
        for id in tree.subtree(top) {
            let d = tree.data(id);
            if d.first_child.is_none() {
                d.names.set(0);
                continue;
            }
            let mut scope = ScopeBuild::new(id, d, true);
            for c in tree.siblings_from(d.first_child) {
                let cd = tree.data(c);
                if named(cd) {
                    scope.add(self, &names, c, cd);
                }
            }
            d.names.set(scope.word());
        }
    }

    /// The index in one pass over the records, if they are in document
    /// order: every element after its parent and its earlier siblings, as
    /// a document is read. `None` (with scope words partly set, which the
    /// walk then sets again) if they are not, as edits can leave them (an
    /// element moved to the front, or appended to an earlier scope).
    fn build_in_order(names: &FileNames<'_>) -> Option<NameIndex> {
        let tree = names.tree;
        let mut index = NameIndex::default();
        let mut open: Vec<ScopeBuild<'_>> = Vec::new();
        for (i, d) in tree.elements.iter().enumerate() {
            if d.flags & FLAG_REMOVED != 0 {
                continue;
            }
            let id = ElementId::from_index(i);
            if let Some(parent) = d.parent {
                while open.last().is_some_and(|scope| scope.id != parent) {
                    open.pop()?.close(tree)?;
                }
                let scope = open.last_mut()?;
                // The children met so far must be the first of the
                // parent's sibling list, in its order.
                if d.prev != scope.last {
                    return None;
                }
                scope.last = Some(id);
                if named(d) {
                    scope.add(&mut index, names, id, d);
                }
            } else if !open.is_empty() {
                return None;
            }
            if d.first_child.is_some() {
                open.push(ScopeBuild::new(id, d, false));
            } else {
                d.names.set(0);
            }
        }
        while let Some(scope) = open.pop() {
            scope.close(tree)?;
        }
        Some(index)
    }
}

/// The children of one scope as the index is built: counted, and checked
/// for repeated names, by scanning the distinct names met while the scope
/// is narrow, then through its table.
struct ScopeBuild<'d> {
    id: ElementId,
    /// The last child met (the one-pass build checks the order with it).
    last: Option<ElementId>,
    /// Named children met, duplicates included.
    count: u32,
    /// The distinct names met, while the scope is narrow: the first
    /// `distinct` (no allocation; the others hold the scope itself, as
    /// filler).
    seen: [(ElementId, &'d ElementData); SCAN_LIMIT as usize],
    distinct: usize,
    /// Once it is wide, its table in the index.
    table: Option<usize>,
    /// Whether a table is sized for all the children when it is made (see
    /// [`ScopeBuild::widen`]).
    sized: bool,
}

impl<'d> ScopeBuild<'d> {
    /// The scope `id`, whose record is `d`; `sized`: see [`ScopeBuild::widen`].
    fn new(id: ElementId, d: &'d ElementData, sized: bool) -> ScopeBuild<'d> {
        ScopeBuild { id, last: None, count: 0, seen: [(id, d); SCAN_LIMIT as usize], distinct: 0, table: None, sized }
    }

    /// Adds named child `c`, its record `d`.
    #[inline]
    fn add(&mut self, index: &mut NameIndex, names: &FileNames<'d>, c: ElementId, d: &'d ElementData) {
        if self.table.is_none() && self.count == SCAN_LIMIT {
            self.widen(index, names, c);
        }
        if let Some(t) = self.table {
            let name = names.of_element(d);
            index.insert_or_flag(t, name_hash(name), c, |other| {
                interner::same_short(names.of_element(names.tree.data(other)), name)
            });
            return;
        }
        self.count += 1;
        // Most siblings differ in length: their text is not read.
        let len = d.name.byte_len();
        let repeated = self.seen[..self.distinct].iter().any(|&(_, other)| {
            other.name.byte_len() == len && interner::same_short(names.of_element(other), names.of_element(d))
        });
        if repeated {
            index.flag(c);
        } else {
            self.seen[self.distinct] = (c, d);
            self.distinct += 1;
        }
    }

    /// Gives the scope a table holding the distinct names met so far, the
    /// next child being `from`. Walking a scope's children, the table is
    /// sized for them all: they are counted from `from` on, and lie next to
    /// the scope, in cache. In the one pass over a large document, the
    /// table grows as they are added instead: counting them there meant a
    /// walk of the remaining siblings ahead of the pass, record by record
    /// far apart (9 % of reading and indexing 100 000 nodes), and growing
    /// (which moves slots, never re-hashes) ends at the same size.
    fn widen(&mut self, index: &mut NameIndex, names: &FileNames<'d>, from: ElementId) {
        let tree = names.tree;
        let rest = if self.sized { tree.siblings_from(Some(from)).filter(|&c| named(tree.data(c))).count() } else { 0 };
        let mut table = ChildIndex::default();
        table.reserve(self.distinct + rest);
        for &(c, d) in &self.seen[..self.distinct] {
            table.insert(name_hash(names.of_element(d)), c);
        }
        index.tables.push(table);
        self.table = Some(index.tables.len() - 1);
    }

    /// The scope's word (see `ScopeWord`).
    fn word(&self) -> u32 {
        match self.table {
            Some(t) => WIDE | t as u32,
            None => self.count,
        }
    }

    /// Sets the scope's word once the one-pass build has met every child;
    /// `None` if the children met are not all of them.
    fn close(self, tree: Tree<'d>) -> Option<()> {
        let d = tree.data(self.id);
        if self.last != d.last_child {
            return None;
        }
        d.names.set(self.word());
        Some(())
    }
}

/// The names of a document's elements as bytes, for building the index:
/// each file's text is found once, not once per name.
/// Most documents are one file or a few: their texts are kept at hand,
/// without allocating.
struct FileNames<'d> {
    tree: Tree<'d>,
    first: [&'d str; 4],
}

impl<'d> FileNames<'d> {
    fn of(tree: Tree<'d>) -> FileNames<'d> {
        let mut first = [""; 4];
        for (text, file) in first.iter_mut().zip(tree.files) {
            *text = file.utf8().unwrap_or_default();
        }
        FileNames { tree, first }
    }

    #[inline]
    fn of_element(&self, d: &ElementData) -> &'d [u8] {
        let file_text = |file: usize| match self.first.get(file) {
            Some(&text) => Some(text),
            None => self.tree.files.get(file).and_then(|f| f.utf8()),
        };
        name_bytes_in(self.tree.buffer, file_text, d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::{Document, Position};
    use crate::{ReadOptions, read_str};

    /// Wide and narrow scopes, nested (a wide graph inside a wide one, so
    /// that the two builds make tables in a different order), with repeated
    /// names in both, and trivia between them.
    fn nested() -> Document {
        let mut text = String::from("<materialx version=\"1.39\">\n");
        for g in 0..3 {
            text.push_str(&format!("  <nodegraph name=\"g{g}\">\n"));
            for n in 0..(3 + g * 5) {
                if n == 2 {
                    text.push_str("    <!-- a comment -->\n\n    <nodegraph name=\"inner\">\n");
                    for m in 0..12 {
                        text.push_str(&format!("      <add name=\"m{}\" type=\"float\"/>\n", m % 10));
                    }
                    text.push_str("    </nodegraph>\n");
                }
                text.push_str(&format!("    <add name=\"n{}\" type=\"float\">\n", n % 7));
                text.push_str("      <input name=\"in1\" type=\"float\"/>\n");
                text.push_str(&format!("      <input name=\"in{}\" type=\"float\"/>\n    </add>\n", 1 + n % 2));
            }
            text.push_str("  </nodegraph>\n");
        }
        text.push_str("</materialx>\n");
        read_str(&text, "nested.mtlx", &ReadOptions::default()).unwrap()
    }

    /// What an index says of every live element (wide, or how many named
    /// children; a duplicate or not), and what a look-up of each of its
    /// children's names finds.
    type Answers = Vec<(bool, u32, bool, Vec<Option<ElementId>>)>;

    fn answers(doc: &Document, index: &NameIndex) -> Answers {
        let tree = Tree::of(doc);
        (0..doc.elements.len())
            .map(ElementId::from_index)
            .filter(|&e| doc.is_live(e))
            .map(|e| {
                let word = doc.data(e).names.get();
                let found = tree.children(e).map(|c| index.find(tree, e, doc.name(c))).collect();
                (word & WIDE != 0, if word & WIDE != 0 { 0 } else { word }, index.is_duplicate(e), found)
            })
            .collect()
    }

    /// The one-pass build's answers (if the order allows it), then the
    /// walk's.
    fn both(doc: &Document) -> (Option<Answers>, Answers) {
        let tree = Tree::of(doc);
        let in_order = NameIndex::build_in_order(&FileNames::of(tree)).map(|index| answers(doc, &index));
        (in_order, answers(doc, &NameIndex::build_by_walk(&FileNames::of(tree))))
    }

    #[test]
    fn a_document_as_read_is_built_in_one_pass_with_the_walks_answers() {
        let doc = nested();
        let (in_order, by_walk) = both(&doc);
        assert_eq!(in_order.as_ref(), Some(&by_walk));
        // Both kinds of scope, and duplicates, are there to compare.
        assert!(by_walk.iter().any(|a| a.0) && by_walk.iter().any(|a| !a.0 && a.1 > 1));
        assert!(by_walk.iter().any(|a| a.2));
    }

    #[test]
    fn edits_that_break_document_order_leave_the_build_to_the_walk() {
        // An element moved before its siblings; a comment appended to an
        // earlier scope; a removal, which keeps the order. None of these
        // edits looks a name up, so no index is built before.
        let mut moved = nested();
        let g0 = moved.children(moved.root()).next().unwrap();
        let last = moved.children(g0).last().unwrap();
        moved.move_element(last, g0, Position::First).unwrap();
        let mut appended = nested();
        let g0 = appended.children(appended.root()).next().unwrap();
        appended.add_comment(g0, "late", Position::Last).unwrap();
        let mut removed = nested();
        let g1 = removed.children(removed.root()).nth(1).unwrap();
        let first = removed.children(g1).next().unwrap();
        removed.remove(first).unwrap();

        for (doc, in_order) in [(&moved, false), (&appended, false), (&removed, true)] {
            assert!(doc.derived.names.get().is_none());
            let (got, by_walk) = both(doc);
            assert_eq!(got.is_some(), in_order);
            if let Some(got) = got {
                assert_eq!(got, by_walk);
            }
            assert_eq!(answers(doc, doc.name_index()), by_walk);
        }
    }

    #[test]
    fn a_large_document_as_read_is_built_in_one_pass() {
        // Past IN_ORDER_FROM elements: the document's own index comes from
        // the one pass, and answers as the walk does.
        let mut text = String::from("<materialx version=\"1.39\">\n");
        for n in 0..(IN_ORDER_FROM / 3 + 10) {
            text.push_str(&format!("<add name=\"n{}\" type=\"float\"><input name=\"in1\" type=\"float\"/><input name=\"in1\" type=\"float\"/></add>\n", n % 5000));
        }
        text.push_str("</materialx>\n");
        let doc = read_str(&text, "large.mtlx", &ReadOptions::default()).unwrap();
        assert!(doc.elements.len() >= IN_ORDER_FROM);
        let own = answers(&doc, doc.name_index());
        let (in_order, by_walk) = both(&doc);
        assert_eq!(in_order.as_ref(), Some(&by_walk));
        assert_eq!(own, by_walk);
    }
}
