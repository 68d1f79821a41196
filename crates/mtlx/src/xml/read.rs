//! Reading `.mtlx` files into a [`Document`], with quick-xml.
//!
//! The reader is iterative (no recursion on the XML nesting), so hostile
//! nesting cannot overflow the stack; depth is bounded by
//! [`ReadOptions::max_depth`]. It keeps what MaterialX keeps (elements and
//! their attributes in source order) and what MaterialX's lossless mode keeps
//! (comments, blank lines), plus text and the `xi:include` directives
//! themselves, so a document is written back as it was read.
//!
//! `xi:include` directives are resolved where they stand: the included
//! file's top-level elements are inserted just before the directive, marked
//! as included ([`Document::included_by`]), and receive the included root's
//! `fileprefix`, `geomprefix`, `colorspace` and `namespace` when they lack
//! their own, as MaterialX's `importLibrary` gives them. An href is looked up
//! relative to the including file, then along [`ReadOptions::search_path`].

use super::escape::{BadReference, decode_attribute, decode_text};
use crate::document::{Document, ElementId, ElementKind, Position};
use crate::source::{FileId, SourceFile, Span};
use quick_xml::events::{BytesStart, Event};
use quick_xml::reader::Reader;
use std::borrow::Cow;
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

/// How documents are read.
#[derive(Clone, Debug)]
pub struct ReadOptions {
    /// Folders searched for `xi:include` hrefs not found beside the including file.
    pub search_path: Vec<PathBuf>,
    /// Deepest element nesting accepted (MaterialX's limit is 256).
    pub max_depth: usize,
    /// Deepest chain of nested includes accepted (MaterialX's limit is 256).
    pub max_include_depth: usize,
    /// Bring documents older than 1.39 up to 1.39, as MaterialX does on reading.
    pub upgrade: bool,
    /// Allow an include href that is absolute or climbs out of the including
    /// file's folder with `..`. Off by default: a document should not be able
    /// to read arbitrary files.
    pub allow_outside_includes: bool,
    /// Largest file accepted, in bytes.
    pub max_file_size: u64,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            search_path: Vec::new(),
            max_depth: 256,
            max_include_depth: 256,
            upgrade: true,
            allow_outside_includes: false,
            max_file_size: 1 << 31,
        }
    }
}

/// Why a document could not be read. Every variant names the file, and
/// syntax errors the line and column.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// The file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file is not well-formed XML, or not a MaterialX document.
    #[error("{}:{line}:{column}: {message}", path.display())]
    Syntax {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: u32,
        /// 1-based column (characters).
        column: u32,
        /// What is wrong.
        message: String,
    },
    /// An include refers back to a file that is already being read.
    #[error("include cycle: {}", chain.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(" -> "))]
    IncludeCycle {
        /// The chain of files, ending with the one included again.
        chain: Vec<PathBuf>,
    },
}

impl ReadError {
    /// The line and column of a syntax error.
    pub fn line_col(&self) -> Option<(u32, u32)> {
        match self {
            ReadError::Syntax { line, column, .. } => Some((*line, *column)),
            _ => None,
        }
    }
}

/// Reads the document in file `path`, resolving its includes.
pub fn read_file(path: impl AsRef<Path>, options: &ReadOptions) -> Result<Document, ReadError> {
    let path = path.as_ref();
    let bytes = read_bytes_from(path, options)?;
    read_bytes(bytes, path, options)
}

/// Reads a document from `text`, as if it were the file `path` (which is
/// used for messages and to resolve relative includes).
pub fn read_str(text: &str, path: impl AsRef<Path>, options: &ReadOptions) -> Result<Document, ReadError> {
    read_bytes(text.as_bytes().to_vec(), path.as_ref(), options)
}

/// Reads a document from raw bytes, as if they were the file `path`.
pub fn read_bytes(bytes: Vec<u8>, path: &Path, options: &ReadOptions) -> Result<Document, ReadError> {
    let mut doc = Document::new();
    // The chain of files being read, for include cycles. The document's own
    // path is made canonical only if it includes something.
    let mut chain = vec![path.to_path_buf()];
    let file = doc.add_file(SourceFile::new(path.to_path_buf(), Arc::from(bytes)));
    doc.reserve_for_text(doc.file(file).text().len());
    parse_file(&mut doc, file, ElementId::ROOT, None, &mut chain, options)?;
    if options.upgrade {
        crate::xml::upgrade::upgrade_document(&mut doc);
    }
    Ok(doc)
}

fn read_bytes_from(path: &Path, options: &ReadOptions) -> Result<Vec<u8>, ReadError> {
    let io = |source| ReadError::Io { path: path.to_path_buf(), source };
    let meta = std::fs::metadata(path).map_err(io)?;
    if meta.is_dir() {
        return Err(io(std::io::Error::other("is a directory")));
    }
    if meta.len() > options.max_file_size {
        return Err(io(std::io::Error::other(format!(
            "file is {} bytes, more than the limit of {}",
            meta.len(),
            options.max_file_size
        ))));
    }
    std::fs::read(path).map_err(io)
}

fn canonical(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

/// A syntax error at byte `offset` of `file`.
fn syntax(doc: &Document, file: FileId, offset: usize, message: impl Into<String>) -> ReadError {
    let source = doc.file(file);
    let lc = source.line_col(offset as u32);
    ReadError::Syntax { path: source.path().to_path_buf(), line: lc.line, column: lc.column, message: message.into() }
}

const INHERITED_ROOT_ATTRIBUTES: [&str; 4] = ["fileprefix", "geomprefix", "colorspace", "namespace"];

/// Where the parser is inside one file.
struct Frame<'s> {
    element: ElementId,
    tag: &'s str,
    start: usize,
}

/// One attribute as read: its name and value borrow from the source unless
/// the value held references to decode.
type RawAttribute<'s> = (&'s str, Cow<'s, str>, Span);

/// Parses file `file` (already registered in `doc`). For the document's own
/// file, `include` is `None` and the `<materialx>` element is the document
/// root; for an included file, its top-level elements go under `parent`
/// before the directive `include`.
fn parse_file(
    doc: &mut Document,
    file: FileId,
    parent: ElementId,
    include: Option<ElementId>,
    chain: &mut Vec<PathBuf>,
    options: &ReadOptions,
) -> Result<(), ReadError> {
    let source = doc.file(file).text_arc();
    let mut base = 0;
    if source.starts_with(&[0xEF, 0xBB, 0xBF]) {
        base = 3;
    } else if source.starts_with(&[0xFF, 0xFE]) || source.starts_with(&[0xFE, 0xFF]) {
        return Err(syntax(doc, file, 0, "the file is UTF-16; MaterialX documents are UTF-8"));
    }
    let body = &source[base..];
    let text = match std::str::from_utf8(body) {
        Ok(text) => text,
        Err(e) => return Err(syntax(doc, file, base + e.valid_up_to(), "the file is not valid UTF-8")),
    };
    // XML forbids NUL anywhere in a document (and pugixml stops reading at
    // one), so a NUL byte is malformed input, not data to carry.
    if let Some(at) = memchr::memchr(0, body) {
        return Err(syntax(doc, file, base + at, "the file contains a NUL character, which XML forbids"));
    }
    if body.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(syntax(doc, file, base, "the file is empty: no <materialx> element"));
    }
    let mut reader = Reader::from_reader(body);
    // End tags are matched against our own stack (below), which needs no copy
    // of each name as quick-xml's check makes.
    reader.config_mut().check_end_names = false;

    let mut stack: Vec<Frame<'_>> = Vec::new();
    // Reused for every element: reading allocates per document, not per attribute.
    let mut attrs: Vec<RawAttribute<'_>> = Vec::new();
    let mut seen_root = false;
    let mut pending = PendingText::default();
    let mut root_attrs: Vec<(String, String)> = Vec::new();
    let mut included_tops: Vec<ElementId> = Vec::new();

    loop {
        let start = base + reader.buffer_position() as usize;
        let event = match reader.read_event() {
            Ok(e) => e,
            Err(e) => {
                let at = base + reader.error_position() as usize;
                return Err(syntax(doc, file, at, describe_xml_error(&e)));
            }
        };
        let end = base + reader.buffer_position() as usize;
        match event {
            Event::Eof => break,
            Event::Decl(_) | Event::PI(_) | Event::DocType(_) => {}
            Event::Text(t) => {
                let raw = &*t;
                pending.push_raw(raw, start);
            }
            Event::GeneralRef(r) => {
                let raw = &*r;
                pending.push_reference(raw, start);
            }
            Event::CData(c) => {
                let raw = &*c;
                pending.push_cdata(raw, start);
            }
            Event::Comment(c) => {
                let scope = current_scope(&stack);
                flush_text(doc, file, &mut pending, scope, include, &stack)?;
                if let Some(scope) = scope {
                    let text = &*c;
                    let id =
                        doc.push_raw(scope, ElementKind::Comment, "comment", text, Some((file, Span::new(start, end))));
                    if stack.len() <= 1 {
                        mark_included(doc, id, include, &mut included_tops);
                    }
                }
            }
            ev @ (Event::Start(_) | Event::Empty(_)) => {
                let is_empty = matches!(ev, Event::Empty(_));
                let (Event::Start(e) | Event::Empty(e)) = ev else { continue };
                let scope = current_scope(&stack);
                flush_text(doc, file, &mut pending, scope, include, &stack)?;
                let tag = within(text, e.name().0);
                parse_attributes(doc, file, &e, text, base, start, &mut attrs)?;

                if stack.is_empty() {
                    // The document element.
                    if seen_root {
                        return Err(syntax(
                            doc,
                            file,
                            start,
                            format!("a second root element <{tag}>; a document has one <materialx> element"),
                        ));
                    }
                    if tag != "materialx" {
                        return Err(syntax(doc, file, start, format!("the root element is <{tag}>, not <materialx>")));
                    }
                    seen_root = true;
                    let version = attrs.iter().find(|(k, _, _)| *k == "version").map(|(_, v, _)| v.to_string());
                    doc.file_mut(file).set_version(version);
                    if include.is_none() {
                        doc.set_origin(ElementId::ROOT, file, Span::new(start, end));
                        for (k, v, span) in &attrs {
                            if *k != "name" {
                                doc.push_attr_raw(ElementId::ROOT, k, v, *span);
                            }
                        }
                    } else {
                        root_attrs = attrs.iter().map(|(k, v, _)| ((*k).to_owned(), v.to_string())).collect();
                    }
                    if !is_empty {
                        let element = if include.is_none() { ElementId::ROOT } else { parent };
                        stack.push(Frame { element, tag, start });
                    }
                    continue;
                }

                let depth = stack.len();
                if depth > options.max_depth {
                    return Err(syntax(
                        doc,
                        file,
                        start,
                        format!("elements are nested more than {} deep", options.max_depth),
                    ));
                }
                let scope = stack.last().map_or(parent, |f| f.element);
                let id = if tag == "xi:include" {
                    let id =
                        add_element(doc, file, scope, ElementKind::Include, tag, "", &attrs, Span::new(start, end));
                    resolve_include(doc, file, id, scope, &attrs, start, chain, options)?;
                    id
                } else {
                    let parent_kind = doc.kind(scope);
                    let kind =
                        if tag == "materialx" { ElementKind::Generic } else { ElementKind::classify(tag, parent_kind) };
                    let name = attrs.iter().find(|(k, _, _)| *k == "name").map(|(_, v, _)| &**v).unwrap_or("");
                    let name: Cow<str> = if name.is_empty() {
                        // MaterialX names an unnamed element after its category.
                        Cow::Owned(doc.unique_child_name(scope, &format!("{tag}1")))
                    } else {
                        Cow::Borrowed(name)
                    };
                    add_element(doc, file, scope, kind, tag, &name, &attrs, Span::new(start, end))
                };
                if depth == 1 {
                    mark_included(doc, id, include, &mut included_tops);
                }
                if !is_empty {
                    stack.push(Frame { element: id, tag, start });
                }
            }
            Event::End(e) => {
                let scope = current_scope(&stack);
                flush_text(doc, file, &mut pending, scope, include, &stack)?;
                let tag = within(text, e.name().0);
                match stack.pop() {
                    Some(frame) if frame.tag == tag => {}
                    Some(frame) => {
                        return Err(syntax(doc, file, start, format!("</{tag}> closes <{}>", frame.tag)));
                    }
                    None => return Err(syntax(doc, file, start, format!("</{tag}> closes nothing"))),
                }
            }
        }
    }
    if let Some(frame) = stack.last() {
        let lc = doc.file(file).line_col(frame.start as u32);
        let at = source.len();
        return Err(syntax(
            doc,
            file,
            at,
            format!("the file ends inside <{}>, opened at line {} column {}", frame.tag, lc.line, lc.column),
        ));
    }
    if !seen_root {
        return Err(syntax(doc, file, base, "no <materialx> element"));
    }
    if include.is_some() {
        for top in included_tops {
            if doc.kind(top).is_trivia() {
                continue;
            }
            for (k, v) in &root_attrs {
                if INHERITED_ROOT_ATTRIBUTES.contains(&k.as_str()) && doc.attribute(top, k).is_none() {
                    doc.push_attr_raw(top, k, v, Span::default());
                }
            }
        }
    }
    Ok(())
}

/// The element that receives trivia: none outside the root element.
fn current_scope(stack: &[Frame]) -> Option<ElementId> {
    stack.last().map(|f| f.element)
}

fn mark_included(doc: &mut Document, id: ElementId, include: Option<ElementId>, tops: &mut Vec<ElementId>) {
    if let Some(marker) = include {
        doc.set_include_origin(id, marker);
        tops.push(id);
    }
}

#[allow(clippy::too_many_arguments)]
fn add_element(
    doc: &mut Document,
    file: FileId,
    scope: ElementId,
    kind: ElementKind,
    tag: &str,
    name: &str,
    attrs: &[RawAttribute<'_>],
    span: Span,
) -> ElementId {
    let id = doc.push_raw(scope, kind, tag, name, Some((file, span)));
    for (k, v, vspan) in attrs {
        if *k != "name" || kind == ElementKind::Include {
            doc.push_attr_raw(id, k, v, *vspan);
        }
    }
    id
}

/// `part`, a slice of `whole` that the XML reader handed out, with the
/// lifetime of `whole`. The reader reads from a borrowed buffer, so its
/// names and values are slices of it; anything else (never seen) is copied
/// into a leaked-free owned fallback by the caller's `Cow`.
fn within<'s>(whole: &'s str, part: &str) -> &'s str {
    let offset = (part.as_ptr() as usize).wrapping_sub(whole.as_ptr() as usize);
    whole.get(offset..offset.wrapping_add(part.len())).unwrap_or("")
}

fn parse_attributes<'s>(
    doc: &Document,
    file: FileId,
    e: &BytesStart<'_>,
    text: &'s str,
    base: usize,
    tag_start: usize,
    out: &mut Vec<RawAttribute<'s>>,
) -> Result<(), ReadError> {
    out.clear();
    // quick-xml's duplicate check is quadratic in the attribute count; ours
    // below is linear.
    for attr in e.attributes().with_checks(false) {
        let attr = attr.map_err(|err| {
            let offset = match &err {
                quick_xml::events::attributes::AttrError::ExpectedEq(p)
                | quick_xml::events::attributes::AttrError::ExpectedValue(p)
                | quick_xml::events::attributes::AttrError::UnquotedValue(p)
                | quick_xml::events::attributes::AttrError::ExpectedQuote(p, _)
                | quick_xml::events::attributes::AttrError::Duplicated(p, _) => *p,
            };
            // Offsets count from the tag name, one byte after '<'.
            syntax(doc, file, tag_start + 1 + offset, format!("bad attribute: {err}"))
        })?;
        let key = within(text, attr.key.0);
        let raw = within(text, &attr.value);
        // The value is a slice of the source: its offset there is its span.
        let value_start = base + (raw.as_ptr() as usize).wrapping_sub(text.as_ptr() as usize);
        let span = Span::new(value_start, value_start + raw.len());
        let value = decode_attribute(raw)
            .map_err(|BadReference { offset, message }| syntax(doc, file, value_start + offset, message))?;
        out.push((key, value, span));
    }
    if out.len() > 1 {
        let duplicate = if out.len() <= 16 {
            (1..out.len()).find(|&i| out[..i].iter().any(|a| a.0 == out[i].0))
        } else {
            let mut seen = rustc_hash::FxHashSet::default();
            (0..out.len()).find(|&i| !seen.insert(out[i].0))
        };
        if let Some(i) = duplicate {
            return Err(syntax(doc, file, out[i].2.range().start, format!("attribute '{}' is repeated", out[i].0)));
        }
    }
    Ok(())
}

/// Character data collected between two markup events.
#[derive(Default)]
struct PendingText {
    decoded: String,
    raw: String,
    start: Option<usize>,
    has_cdata: bool,
    /// Line breaks seen while the text is all whitespace (the common case,
    /// indentation): such text is counted, never copied.
    blank_breaks: usize,
    /// Something other than whitespace has arrived.
    has_content: bool,
}

impl PendingText {
    fn push_raw(&mut self, raw: &str, at: usize) {
        self.start.get_or_insert(at);
        let mut raw = raw;
        if !self.has_content {
            // Leading whitespace is trimmed from text anyway: count its line
            // breaks (blank lines) and keep the rest.
            let content = raw.trim_start_matches(|c: char| c.is_ascii_whitespace());
            let lead = &raw[..raw.len() - content.len()];
            self.blank_breaks += memchr::memchr_iter(b'\n', lead.as_bytes()).count();
            if content.is_empty() {
                return;
            }
            self.has_content = true;
            raw = content;
        }
        self.raw.push_str(raw);
    }

    fn push_reference(&mut self, name: &str, at: usize) {
        self.start.get_or_insert(at);
        self.has_content = true;
        self.raw.push('&');
        self.raw.push_str(name);
        self.raw.push(';');
    }

    fn push_cdata(&mut self, text: &str, at: usize) {
        self.start.get_or_insert(at);
        // CDATA is literal: decode what came before, then append as is.
        self.flush_raw_into_decoded().ok();
        self.decoded.push_str(text);
        self.has_cdata = true;
        self.has_content = true;
    }

    fn flush_raw_into_decoded(&mut self) -> Result<(), BadReference> {
        if !self.raw.is_empty() {
            let decoded = decode_text(&self.raw)?.into_owned();
            self.decoded.push_str(&decoded);
            self.raw.clear();
        }
        Ok(())
    }
}

fn flush_text(
    doc: &mut Document,
    file: FileId,
    pending: &mut PendingText,
    scope: Option<ElementId>,
    include: Option<ElementId>,
    stack: &[Frame],
) -> Result<(), ReadError> {
    let Some(start) = pending.start else { return Ok(()) };
    if let Err(BadReference { offset, message }) = pending.flush_raw_into_decoded() {
        return Err(syntax(doc, file, start + offset, message));
    }
    let text = std::mem::take(&mut pending.decoded);
    let has_cdata = pending.has_cdata;
    let blank_breaks = pending.blank_breaks;
    let has_content = pending.has_content;
    pending.start = None;
    pending.has_cdata = false;
    pending.blank_breaks = 0;
    pending.has_content = false;
    pending.raw.clear();
    let Some(scope) = scope else {
        if !text.trim().is_empty() {
            return Err(syntax(doc, file, start, "text outside the <materialx> element"));
        }
        return Ok(());
    };
    let top_level = stack.len() <= 1;
    if !has_content || (text.trim().is_empty() && !has_cdata) {
        // MaterialX keeps one blank-line element per empty line.
        let breaks = blank_breaks + text.bytes().filter(|&b| b == b'\n').count();
        for _ in 1..breaks {
            let id = doc.push_raw(scope, ElementKind::Newline, "newline", "", Some((file, Span::new(start, start))));
            if top_level && include.is_some() {
                doc.set_include_origin(id, include.unwrap_or(ElementId::ROOT));
            }
        }
    } else {
        // Blank lines before the text are blank-line elements, as they would
        // be before an element, so that what is written reads back the same.
        for _ in 1..blank_breaks {
            let id = doc.push_raw(scope, ElementKind::Newline, "newline", "", Some((file, Span::new(start, start))));
            if top_level && include.is_some() {
                doc.set_include_origin(id, include.unwrap_or(ElementId::ROOT));
            }
        }
        let id = doc.push_raw(scope, ElementKind::Text, "text", text.trim(), Some((file, Span::new(start, start))));
        if top_level && include.is_some() {
            doc.set_include_origin(id, include.unwrap_or(ElementId::ROOT));
        }
        // And so are the blank lines after it.
        let trailing = text[text.trim_end().len()..].bytes().filter(|&b| b == b'\n').count();
        for _ in 1..trailing {
            let id = doc.push_raw(scope, ElementKind::Newline, "newline", "", Some((file, Span::new(start, start))));
            if top_level && include.is_some() {
                doc.set_include_origin(id, include.unwrap_or(ElementId::ROOT));
            }
        }
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn resolve_include(
    doc: &mut Document,
    file: FileId,
    marker: ElementId,
    scope: ElementId,
    attrs: &[RawAttribute<'_>],
    at: usize,
    chain: &mut Vec<PathBuf>,
    options: &ReadOptions,
) -> Result<(), ReadError> {
    let Some((_, href, _)) = attrs.iter().find(|(k, _, _)| *k == "href") else {
        return Err(syntax(doc, file, at, "<xi:include> without an href"));
    };
    if chain.len() > options.max_include_depth {
        return Err(syntax(doc, file, at, format!("includes are nested more than {} deep", options.max_include_depth)));
    }
    let href_path = Path::new(&**href);
    let outside = href_path.is_absolute()
        || href_path.components().any(|c| matches!(c, Component::ParentDir | Component::Prefix(_)));
    if outside && !options.allow_outside_includes {
        return Err(syntax(
            doc,
            file,
            at,
            format!(
                "include '{href}' reaches outside the including file's folder (absolute or '..'); allow it explicitly to read it"
            ),
        ));
    }
    let including = doc.file(file).path().to_path_buf();
    let beside = including.parent().map(|d| d.join(href_path)).unwrap_or_else(|| href_path.to_path_buf());
    let found =
        std::iter::once(beside).chain(options.search_path.iter().map(|d| d.join(href_path))).find(|p| p.is_file());
    let Some(found) = found else {
        return Err(syntax(
            doc,
            file,
            at,
            format!("included file '{href}' not found beside {} or on the search path", including.display()),
        ));
    };
    let key = canonical(&found);
    if chain.len() == 1 {
        chain[0] = canonical(&chain[0]);
    }
    if let Some(pos) = chain.iter().position(|p| *p == key) {
        let mut cycle: Vec<PathBuf> = chain[pos..].to_vec();
        cycle.push(key);
        return Err(ReadError::IncludeCycle { chain: cycle });
    }
    let bytes = read_bytes_from(&found, options)?;
    // Register the included file under the path as it was reached.
    let included = doc.add_file(SourceFile::new(found, Arc::from(bytes)));
    chain.push(key);
    let result = parse_file(doc, included, scope, Some(marker), chain, options);
    chain.pop();
    result?;
    // parse_file appended the included elements after the directive; move
    // the directive after them so the document reads as the file did.
    let last = doc.children(scope).last();
    if let Some(last) = last {
        if last != marker {
            doc.move_element(marker, scope, Position::After(last)).ok();
        }
    }
    Ok(())
}

fn describe_xml_error(e: &quick_xml::Error) -> String {
    match e {
        quick_xml::Error::Syntax(s) => format!("malformed XML: {s}"),
        quick_xml::Error::IllFormed(s) => format!("malformed XML: {s}"),
        other => format!("malformed XML: {other}"),
    }
}
