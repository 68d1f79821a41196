//! Element ids: small copyable handles into a [`Document`](super::Document)'s arena.

use std::fmt;
use std::num::NonZeroU32;

/// A handle to one element of a [`Document`](super::Document).
///
/// Four bytes, `Copy`, and `Option<ElementId>` is four bytes too. An id means
/// something only for the document that made it. Ids stay valid across
/// edits: a removed element leaves a tombstone and its slot is never reused,
/// so a stale id is detectable ([`Document::is_live`]). An id carries no
/// mark of its document: in another one it names whatever element has that
/// slot, or, beyond that document's arena, makes the accessors that take
/// it panic ([`Document::element`] says so). [`Document::get`] is the
/// checked look-up: `None` for a removed element or an id beyond the arena.
///
/// [`Document::is_live`]: super::Document::is_live
/// [`Document::element`]: super::Document::element
/// [`Document::get`]: super::Document::get
#[derive(Copy, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ElementId(NonZeroU32);

impl ElementId {
    /// The document element itself: the root of every document.
    pub const ROOT: ElementId = ElementId(NonZeroU32::MIN);

    pub(crate) fn from_index(index: usize) -> ElementId {
        // Each element record is 64 bytes: 2^32 of them would be 256 GiB,
        // and reading refuses files over `ReadOptions::max_file_size`
        // (2 GiB by default, a few bytes per element at the least).
        let raw = u32::try_from(index).ok().and_then(|i| NonZeroU32::MIN.checked_add(i));
        #[allow(clippy::expect_used, reason = "an arena never holds 2^32 - 1 elements (above)")]
        ElementId(raw.expect("more than u32::MAX - 1 elements in a document"))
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
