//! The element and attribute storage of a dropped document, kept for the
//! next document the same thread makes.
//!
//! Reading many documents one after another (a batch check, a corpus, a
//! server) would otherwise allocate and free the two large arena vectors
//! of every one. Freed blocks that large go back to the system (the
//! allocator trims its heap, or they were mapped on their own), and the
//! next document then takes a page fault for every page it touches again:
//! on the corpus that was a tenth of the reading time, and whether it
//! happened turned on the order of unrelated allocations. One spare
//! vector of each kind per thread, up to a size, takes that away.

use super::{AttrData, ElementData};
use std::cell::RefCell;

/// Storage kept only up to this many bytes per vector, so that a thread
/// does not hold on to the arena of a very large document it dropped.
const KEEP_BYTES: usize = 32 << 20;

#[derive(Default)]
struct Spare {
    elements: Vec<ElementData>,
    attrs: Vec<AttrData>,
}

thread_local! {
    static SPARE: RefCell<Spare> = RefCell::new(Spare::default());
}

/// Empty element and attribute storage, with the capacities of the last
/// dropped document's (or none).
pub(super) fn take() -> (Vec<ElementData>, Vec<AttrData>) {
    SPARE
        .try_with(|s| {
            s.try_borrow_mut()
                .map(|mut s| (std::mem::take(&mut s.elements), std::mem::take(&mut s.attrs)))
                .unwrap_or_default()
        })
        .unwrap_or_default()
}

/// Keeps the storage of a dropped document, if it is larger than what is
/// kept already and not too large.
pub(super) fn keep(mut elements: Vec<ElementData>, mut attrs: Vec<AttrData>) {
    elements.clear();
    attrs.clear();
    let _ = SPARE.try_with(|s| {
        if let Ok(mut s) = s.try_borrow_mut() {
            if fits(&elements) && elements.capacity() > s.elements.capacity() {
                s.elements = elements;
            }
            if fits(&attrs) && attrs.capacity() > s.attrs.capacity() {
                s.attrs = attrs;
            }
        }
    });
}

fn fits<T>(v: &Vec<T>) -> bool {
    v.capacity().saturating_mul(std::mem::size_of::<T>()) <= KEEP_BYTES
}

#[cfg(test)]
mod tests {
    use crate::{ReadOptions, read_str};

    #[test]
    fn a_document_made_after_another_is_dropped_starts_empty() {
        let text = "<materialx version=\"1.39\"><nodegraph name=\"g\"><add name=\"a\" type=\"float\"><input name=\"in1\" type=\"float\" value=\"1\"/></add></nodegraph></materialx>";
        let first = read_str(text, "first.mtlx", &ReadOptions::default()).unwrap();
        let count = first.all_elements().count();
        drop(first);
        let empty = crate::Document::new();
        assert_eq!(empty.all_elements().count(), 0);
        let second = read_str(text, "second.mtlx", &ReadOptions::default()).unwrap();
        assert_eq!(second.all_elements().count(), count);
        let input = second.all_elements().find(|&e| second.name(e) == "in1").unwrap();
        assert_eq!(second.attribute(input, "value"), Some("1"));
    }
}
