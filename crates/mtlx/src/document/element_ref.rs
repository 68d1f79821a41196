//! References to an element of a document or of its data library.

use super::{Document, Element, ElementId};

/// An element of a document or of the data library attached to it
/// ([`Document::library`]): what definition look-ups and traversal answer,
/// since a node's nodedef, an interface input of a functional graph or an
/// upstream node of an implementation may live in either.
///
/// An `ElementRef` is resolved against the document it came from; its
/// library part means something only while that document has a library.
#[derive(Copy, Clone, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub struct ElementRef {
    /// Whether the element belongs to the data library.
    pub in_library: bool,
    /// The element's id in its document (the library, when `in_library`).
    pub id: ElementId,
}

impl ElementRef {
    /// An element of the document itself.
    pub fn local(id: ElementId) -> ElementRef {
        ElementRef { in_library: false, id }
    }

    /// An element of the data library.
    pub fn library(id: ElementId) -> ElementRef {
        ElementRef { in_library: true, id }
    }

    /// The document the element lives in: `doc`, or its library; `None`
    /// for a library element when `doc` has no library (it was cleared
    /// since), so an id is never read in the wrong arena.
    pub fn document(self, doc: &Document) -> Option<&Document> {
        if self.in_library { doc.library() } else { Some(doc) }
    }

    /// A view of the element, if it is live in the document it belongs to
    /// (see [`ElementRef::document`]).
    pub fn get(self, doc: &Document) -> Option<Element<'_>> {
        self.document(doc)?.get(self.id)
    }

    /// The document the element lives in: `doc` or its library.
    ///
    /// # Panics
    /// For a library element when `doc` has no library; see
    /// [`ElementRef::document`] for the checked form. References handed out
    /// by [`Definitions`](crate::Definitions) and traversal for a document
    /// always find their library while the document keeps it.
    #[track_caller]
    pub fn doc(self, doc: &Document) -> &Document {
        match self.document(doc) {
            Some(d) => d,
            None => no_library(self.id),
        }
    }

    /// A view of the element.
    ///
    /// # Panics
    /// As [`ElementRef::doc`], and as [`Document::element`] for an id
    /// outside its document; [`ElementRef::get`] is the checked form.
    #[track_caller]
    pub fn element<'a>(self, doc: &'a Document) -> Element<'a> {
        self.doc(doc).element(self.id)
    }
}

#[cold]
#[track_caller]
#[allow(
    clippy::panic,
    reason = "the documented misuse of ElementRef::doc: reading the id in the document instead would give an unrelated element"
)]
fn no_library(id: ElementId) -> ! {
    panic!("library element {id:?} looked up in a document with no data library")
}
