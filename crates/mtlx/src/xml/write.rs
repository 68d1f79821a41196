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
use crate::document::{Document, ElementId, ElementKind, Sym};

/// How documents are written: [`WriteOptions::default`] writes the
/// document as it was read.
#[derive(Clone, Debug, Default)]
#[non_exhaustive]
pub struct WriteOptions {
    /// Write the content of each `xi:include` in its place instead of the directive.
    pub inline_includes: bool,
}

option_setters!(WriteOptions { with_inline_includes => inline_includes: bool });

/// The document as `.mtlx` text.
pub fn write_string(doc: &Document, options: &WriteOptions) -> String {
    let mut out = String::with_capacity(doc.files().first().map_or(4096, |f| f.text().len() + 256));
    // The one sink that never fails: nothing is handed on, the text grows.
    let never: Result<(), std::convert::Infallible> = write_into(doc, options, &mut out, |_| Ok(()));
    let Ok(()) = never;
    out
}

/// How much text [`write_to`] gathers before handing it to the writer.
const CHUNK: usize = 64 * 1024;

/// Writes the document, as [`write_string`] lays it out, to `writer`, in
/// pieces of about 64 KiB as they are made: the whole text is never held,
/// and a writer that hands its pieces to another thread (or a pipe) works
/// while the rest is being made.
pub fn write_to<W: std::io::Write>(doc: &Document, options: &WriteOptions, mut writer: W) -> std::io::Result<()> {
    let mut buffer = String::with_capacity(CHUNK + 4096);
    write_into(doc, options, &mut buffer, |text| {
        if text.len() >= CHUNK {
            writer.write_all(text.as_bytes())?;
            text.clear();
        }
        Ok::<(), std::io::Error>(())
    })?;
    writer.write_all(buffer.as_bytes())?;
    writer.flush()
}

/// Writes the document to the file `path`, replacing it atomically (see
/// [`replace_file`](super::replace_file)): the file is either as it was or
/// the whole document.
pub fn write_file(doc: &Document, options: &WriteOptions, path: &std::path::Path) -> std::io::Result<()> {
    super::replace_file(path, |file| write_to(doc, options, std::io::BufWriter::new(file)))
}

/// The writer itself: appends to `out`, and offers it to `hand_on` after
/// each element, which may take the text and clear it.
fn write_into<E>(
    doc: &Document,
    options: &WriteOptions,
    out: &mut String,
    mut hand_on: impl FnMut(&mut String) -> Result<(), E>,
) -> Result<(), E> {
    out.push_str("<?xml version=\"1.0\"?>\n");
    // (element, depth, whether its children are done)
    let mut stack: Vec<(ElementId, usize, bool)> = vec![(ElementId::ROOT, 0, false)];
    let mut children: Vec<ElementId> = Vec::new();
    // The pieces of markup around each category and attribute name met,
    // by symbol, each made once and written in one piece instead of three
    // (a large document writes millions).
    let mut tags = Pieces::default();
    let mut end_tags = Pieces::default();
    let mut openings = Pieces::default();
    while let Some((id, depth, closing)) = stack.pop() {
        hand_on(out)?;
        if closing {
            indent(out, depth);
            out.push_str(end_tags.get(doc, doc.category_symbol(id), |c| format!("</{c}>\n")));
            continue;
        }
        match doc.kind(id) {
            ElementKind::Newline => {
                out.push('\n');
                continue;
            }
            ElementKind::Comment => {
                indent(out, depth);
                out.push_str("<!--");
                out.push_str(doc.content(id));
                out.push_str("-->\n");
                continue;
            }
            ElementKind::Text => {
                indent(out, depth);
                escape_text_into(out, doc.content(id));
                out.push('\n');
                continue;
            }
            _ => {}
        }
        indent(out, depth);
        out.push_str(tags.get(doc, doc.category_symbol(id), |c| format!("<{c}")));
        // Whether a value was written whose closing quote is not: each
        // attribute's opening (`" key="`) closes the value before it.
        let mut open_value = false;
        let name = doc.name(id);
        if !name.is_empty() {
            out.push_str(" name=\"");
            escape_attribute_into(out, name);
            open_value = true;
        }
        for (key, value) in doc.attribute_symbols(id) {
            let opening = openings.get(doc, key, |k| format!("\" {k}=\""));
            out.push_str(if open_value { opening } else { opening.get(1..).unwrap_or_default() });
            escape_attribute_into(out, value);
            open_value = true;
        }
        if open_value {
            out.push('"');
        }
        // The children go on the stack in reverse, through one scratch
        // vector for the whole document (a vector per element was a tenth
        // of writing a large document, in allocation alone).
        children.clear();
        children.extend(doc.children_with_trivia(id).filter(|&c| written(doc, c, options)));
        if children.is_empty() {
            out.push_str(" />\n");
            continue;
        }
        out.push_str(">\n");
        stack.push((id, depth, true));
        stack.extend(children.iter().rev().map(|&c| (c, depth + 1, false)));
    }
    Ok(())
}

/// Text made once per symbol (of a category or an attribute name) for the
/// whole of one write.
#[derive(Default)]
struct Pieces(Vec<String>);

impl Pieces {
    /// The piece of `sym`, made by `make` from its name on first use.
    fn get(&mut self, doc: &Document, sym: Sym, make: impl FnOnce(&str) -> String) -> &str {
        let at = sym.0 as usize;
        if self.0.len() <= at {
            self.0.resize(at + 1, String::new());
        }
        let piece = &mut self.0[at];
        if piece.is_empty() {
            *piece = make(doc.symbol_name(sym));
        }
        piece
    }
}

/// Whether child `id` appears in the output.
fn written(doc: &Document, id: ElementId, options: &WriteOptions) -> bool {
    if options.inline_includes {
        doc.kind(id) != ElementKind::Include
    } else {
        // A directive brought in by another include belongs to that file.
        doc.included_by(id).is_none()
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
