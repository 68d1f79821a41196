//! Writing a [`Document`] as MaterialX writes it.
//!
//! The layout is pugixml's, as MaterialX's `writeToXmlString` produces it:
//! the `<?xml version="1.0"?>` declaration, two-space indentation, `name`
//! first and then every attribute in source order, ` />` for an element with
//! no children, one empty line per blank-line element, comments in place.
//! `xi:include` directives are written where they were read, and the
//! elements they brought in are left out, unless
//! [`WriteOptions::inline_includes`] asks for them in the directive's place.
//! Elements of the data library are never part of a document, so they are
//! never written.
//!
//! The writer walks the tree with an explicit stack: no recursion on depth.

use super::escape::{escape_attribute_into, escape_text_into};
use crate::document::{Document, ElementId, ElementKind};

/// How documents are written.
#[derive(Clone, Debug, Default)]
pub struct WriteOptions {
    /// Write the content of each `xi:include` in its place instead of the directive.
    pub inline_includes: bool,
}

/// The document as `.mtlx` text.
pub fn write_string(doc: &Document, options: &WriteOptions) -> String {
    let mut out = String::with_capacity(doc.files().first().map_or(4096, |f| f.text().len() + 256));
    out.push_str("<?xml version=\"1.0\"?>\n");
    // (element, depth, whether its children are done)
    let mut stack: Vec<(ElementId, usize, bool)> = vec![(ElementId::ROOT, 0, false)];
    let mut children: Vec<ElementId> = Vec::new();
    while let Some((id, depth, closing)) = stack.pop() {
        if closing {
            indent(&mut out, depth);
            out.push_str("</");
            out.push_str(doc.category(id));
            out.push_str(">\n");
            continue;
        }
        match doc.kind(id) {
            ElementKind::Newline => {
                out.push('\n');
                continue;
            }
            ElementKind::Comment => {
                indent(&mut out, depth);
                out.push_str("<!--");
                out.push_str(doc.content(id));
                out.push_str("-->\n");
                continue;
            }
            ElementKind::Text => {
                indent(&mut out, depth);
                escape_text_into(&mut out, doc.content(id));
                out.push('\n');
                continue;
            }
            _ => {}
        }
        indent(&mut out, depth);
        out.push('<');
        out.push_str(doc.category(id));
        let name = doc.name(id);
        if !name.is_empty() {
            out.push_str(" name=\"");
            escape_attribute_into(&mut out, name);
            out.push('"');
        }
        for (key, value) in doc.attributes(id) {
            out.push(' ');
            out.push_str(key);
            out.push_str("=\"");
            escape_attribute_into(&mut out, value);
            out.push('"');
        }
        // The children go on the stack in reverse, through one scratch
        // vector for the whole document (a vector per element was a tenth
        // of writing a large document, in allocation alone).
        children.clear();
        children.extend(doc.children(id).filter(|&c| written(doc, c, options)));
        if children.is_empty() {
            out.push_str(" />\n");
            continue;
        }
        out.push_str(">\n");
        stack.push((id, depth, true));
        stack.extend(children.iter().rev().map(|&c| (c, depth + 1, false)));
    }
    out
}

/// Whether child `id` appears in the output.
fn written(doc: &Document, id: ElementId, options: &WriteOptions) -> bool {
    let included = doc.included_by(id).is_some();
    let is_directive = doc.kind(id) == ElementKind::Include;
    if options.inline_includes {
        !is_directive
    } else {
        // A directive brought in by another include belongs to that file.
        !included
    }
}

fn indent(out: &mut String, depth: usize) {
    const SPACES: &str = "                                ";
    let mut width = depth * 2;
    while width > 0 {
        let step = width.min(SPACES.len());
        out.push_str(&SPACES[..step]);
        width -= step;
    }
}
