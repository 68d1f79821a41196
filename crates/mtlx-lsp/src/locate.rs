//! What is under the cursor: the element whose start tag holds a byte
//! offset of the document's own text, and which part of the tag.

use crate::model::Model;
use mtlx::{Document, ElementId, Origin};

/// The part of a start tag an offset is in.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Part {
    /// The tag's name: the element's category.
    Tag,
    /// The value of its `name` attribute.
    Name,
    /// The value of another attribute.
    Attribute(String),
    /// Anywhere else in the tag.
    Elsewhere,
}

/// An element and the part of its start tag under the cursor.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Spot {
    /// The element.
    pub element: ElementId,
    /// Where in its start tag.
    pub part: Part,
}

/// The element whose start tag holds `offset` (its end included, so a
/// cursor just after a value is still on it), in the document's own file.
pub fn element_at(doc: &Document, offset: usize) -> Option<ElementId> {
    // Start tags do not overlap, and elements read from one file come in
    // document order: the last tag starting at or before the offset is
    // the only one that can hold it.
    let mut found = None;
    for id in doc.all_elements() {
        let Some(origin) = doc.origin(id).filter(|o| Model::is_own(*o)) else { continue };
        let span = origin.span.range();
        if span.start <= offset && offset <= span.end && !doc.kind(id).is_trivia() && id != doc.root() {
            found = Some(id);
        }
    }
    found
}

/// What is under the cursor at `offset`.
pub fn spot_at(model: &Model, offset: usize) -> Option<Spot> {
    let doc = &model.doc;
    let element = element_at(doc, offset)?;
    let holds = |o: Option<Origin>| o.is_some_and(|o| o.span.range().start <= offset && offset <= o.span.range().end);
    let part = if holds(doc.name_origin(element)) {
        Part::Name
    } else if let Some(name) = doc.attributes(element).map(|(k, _)| k).find(|k| holds(doc.attribute_origin(element, k)))
    {
        Part::Attribute(name.to_owned())
    } else {
        let start = doc.origin(element).map_or(0, |o| o.span.range().start);
        if offset > start && offset <= start + 1 + doc.category(element).len() { Part::Tag } else { Part::Elsewhere }
    };
    Some(Spot { element, part })
}
