//! Building the name index of a whole document, on its first look-up: one
//! walk of each scope's children, a wide scope's table sized exactly.
//!
//! Tried and slower (4 % of reading the corpus and building its index): a
//! single pass over the element records in document order with a stack of
//! open scopes, which saves walking the sibling links but pushes a frame
//! per scope; a scope's children are near it and in cache already.

use super::{ChildIndex, NameIndex, SCAN_LIMIT, Tree, WIDE, named};
use crate::document::{ElementData, ElementId, FLAG_REMOVED, interner, name_bytes_in, name_hash};

impl NameIndex {
    /// The index of the whole document, in one pass over its scopes; sets
    /// every element's scope word.
    pub(crate) fn build(tree: Tree<'_>) -> NameIndex {
        // Duplicates are rare: their bits are allocated when one is met.
        let mut index = NameIndex::default();
        let names = FileNames::of(tree);
        // The distinct names of a scope while it is narrow, the first
        // `distinct` of `seen` (the rest hold the document element, as
        // filler: no allocation).
        let Some(root) = tree.elements.first() else { return index };
        let mut seen = [(ElementId::ROOT, root); SCAN_LIMIT as usize];
        for d in tree.elements {
            let mut word = 0;
            if d.flags & FLAG_REMOVED == 0 {
                let mut distinct = 0;
                let mut next = d.first_child;
                // One walk of the children while the scope is narrow,
                // which most are; a wide one continues into a table.
                while let Some(c) = next {
                    let cd = tree.data(c);
                    next = cd.next;
                    if !named(cd) {
                        continue;
                    }
                    if word == SCAN_LIMIT {
                        word = index.table_from(&names, &seen[..distinct], c);
                        break;
                    }
                    word += 1;
                    // Most siblings differ in length: their text is not read.
                    let len = cd.name.byte_len();
                    let repeated = seen[..distinct].iter().any(|&(_, other)| {
                        other.name.byte_len() == len
                            && interner::same_short(names.of_element(other), names.of_element(cd))
                    });
                    if repeated {
                        index.flag(c);
                    } else {
                        seen[distinct] = (c, cd);
                        distinct += 1;
                    }
                }
            }
            d.names.set(word);
        }
        index
    }

    /// The table of a wide scope, while the index is built: `seen`, the
    /// distinct names of its first children, and the named children from
    /// `from` on. Returns the scope's word.
    fn table_from(&mut self, names: &FileNames<'_>, seen: &[(ElementId, &ElementData)], from: ElementId) -> u32 {
        let tree = names.tree;
        let rest = tree.siblings_from(Some(from)).filter(|&c| named(tree.data(c)));
        let mut table = ChildIndex::default();
        table.reserve(seen.len() + rest.clone().count());
        for &(c, d) in seen {
            table.insert(name_hash(names.of_element(d)), c);
        }
        for c in rest {
            let name = names.of_element(tree.data(c));
            let hash = name_hash(name);
            if table.find(hash, |other| interner::same_short(names.of_element(tree.data(other)), name)).is_some() {
                self.flag(c);
            } else {
                table.insert(hash, c);
            }
        }
        self.tables.push(table);
        WIDE | (self.tables.len() - 1) as u32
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
