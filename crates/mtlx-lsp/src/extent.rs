//! The whole extent of an element in its file: from its start tag to the
//! end of its end tag (the model keeps only the start tag's span).

use mtlx::{Document, ElementId, Span};

/// Where element `id` ends in its file: its start tag's end when it is
/// empty (`<x />`), else the end of its `</x>`, found after the last of its
/// children from the same file. `None` when it was not read from a file.
pub fn extent(doc: &Document, id: ElementId) -> Option<Span> {
    let origin = doc.origin(id)?;
    let text = doc.files().get(origin.file.index())?.text();
    let tag = origin.span.range();
    if text.get(..tag.end).is_some_and(|t| t.ends_with(b"/>")) {
        return Some(origin.span);
    }
    // Only the last element child's extent is needed: the others end
    // before it starts. Trivia after it (a comment) ends where it starts.
    let mut from = tag.end;
    let mut last_element = None;
    let mut child = doc.first_child(id);
    while let Some(c) = child {
        if let Some(o) = doc.origin(c).filter(|o| o.file == origin.file) {
            if doc.kind(c).is_trivia() {
                from = from.max(o.span.end as usize);
            } else {
                last_element = Some(c);
            }
        }
        child = doc.next_sibling(c);
    }
    if let Some(c) = last_element {
        from = from.max(extent(doc, c)?.end as usize);
    }
    let closing = format!("</{}", doc.category(id));
    let rest = text.get(from..)?;
    let at = rest.windows(closing.len()).position(|w| w == closing.as_bytes())?;
    let close = rest[at..].iter().position(|&b| b == b'>')?;
    Some(Span::new(tag.start, from + at + close + 1))
}
