//! Element ids: small copyable handles into a [`Document`](super::Document)'s arena.

use std::fmt;
use std::num::NonZeroU32;

/// A handle to one element of a [`Document`](super::Document).
///
/// Four bytes, `Copy`, and `Option<ElementId>` is four bytes too. An id means
/// something only for the document that made it: nothing checks it against
/// another document, and using it there gives an unrelated element or `None`.
/// Ids stay valid across edits: a removed element leaves a tombstone and its
/// slot is never reused, so a stale id is detectable ([`Document::is_live`]).
///
/// [`Document::is_live`]: super::Document::is_live
#[derive(Copy, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ElementId(NonZeroU32);

impl ElementId {
    /// The document element itself: the root of every document.
    pub const ROOT: ElementId = ElementId(NonZeroU32::MIN);

    pub(crate) fn from_index(index: usize) -> ElementId {
        let raw = u32::try_from(index + 1).expect("more than u32::MAX - 1 elements in a document");
        ElementId(NonZeroU32::new(raw).expect("index + 1 is never zero"))
    }

    /// The position of the element in its document's arena.
    #[inline]
    pub fn index(self) -> usize {
        (self.0.get() - 1) as usize
    }
}

impl fmt::Debug for ElementId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "#{}", self.index())
    }
}
