//! Reading `.mtlx` files into a [`Document`].
//!
//! Two tokenizers feed one builder (`Reading`), so both build documents
//! the same way. The fast scanner (`scan.rs`) reads the XML subset
//! MaterialX documents use, straight from the validated text; whenever it
//! meets anything else, or the document has any error, the whole document
//! is read again with quick-xml, which is the authority on what a document
//! means and gives every error message with its line and column. Names and
//! values that need no decoding are never copied: they refer into the
//! source file, which the document keeps.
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
//! relative to the including file, then along [`ReadOptions::search_path`];
//! what it may reach, and how a file reached twice is read once, is in
//! `include.rs`.

use super::escape::{BadReference, decode_attribute, decode_text};
use super::include::{Includes, Unreachable, Visit};
use super::parallel;
use super::scan::{Attribute, Declined, KnownKey, Scanner, Token};
use crate::document::{AttrNames, Document, ElementId, ElementKind, NameCache, Position, Sym, TextRef};
use crate::source::{FileId, SourceFile, Span};
use quick_xml::events::{BytesStart, Event};
use quick_xml::reader::Reader;
use std::borrow::Cow;
use std::path::{Path, PathBuf};

/// How documents are read: [`ReadOptions::default`], then `with_` methods
/// for what differs.
///
/// ```
/// let options = mtlx::ReadOptions::default().with_upgrade(false).with_search_path(vec!["libraries".into()]);
/// assert!(!options.upgrade);
/// ```
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct ReadOptions {
    /// Folders searched for `xi:include` hrefs not found beside the including
    /// file. Includes may read the files inside them.
    pub search_path: Vec<PathBuf>,
    /// Folders, besides the document's own and the search path, whose files
    /// includes may read (the data-library folders, say); they are not
    /// searched.
    pub include_roots: Vec<PathBuf>,
    /// Deepest element nesting accepted (MaterialX's limit is 256).
    pub max_depth: usize,
    /// Deepest chain of nested includes accepted (MaterialX's limit is 256).
    pub max_include_depth: usize,
    /// Bring documents older than 1.39 up to 1.39, as MaterialX does on reading.
    pub upgrade: bool,
    /// Allow an include to read any file. Off by default, an include may
    /// read only files inside the top-level document's folder (at any
    /// depth), a search-path folder or one of `include_roots`: a document
    /// should not be able to read arbitrary files.
    pub allow_outside_includes: bool,
    /// Largest file accepted, in bytes.
    pub max_file_size: u64,
    /// Use a second thread for large files (a megabyte or more): to read
    /// the file, and to scan its markup while this thread builds the
    /// document. On by default; work that already keeps every core busy,
    /// reading many files at once, may turn it off.
    pub parallel: bool,
}

option_setters!(ReadOptions {
    with_search_path => search_path: Vec<PathBuf>,
    with_include_roots => include_roots: Vec<PathBuf>,
    with_max_depth => max_depth: usize,
    with_max_include_depth => max_include_depth: usize,
    with_upgrade => upgrade: bool,
    with_allow_outside_includes => allow_outside_includes: bool,
    with_max_file_size => max_file_size: u64,
    with_parallel => parallel: bool,
});

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            search_path: Vec::new(),
            include_roots: Vec::new(),
            max_depth: 256,
            max_include_depth: 256,
            upgrade: true,
            allow_outside_includes: false,
            max_file_size: 1 << 31,
            parallel: true,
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
///
/// The document is read by a fast scanner of its own when every file of it
/// keeps to the XML that MaterialX documents use, else (and on any error)
/// by quick-xml, which therefore gives every error message.
pub fn read_bytes(bytes: Vec<u8>, path: &Path, options: &ReadOptions) -> Result<Document, ReadError> {
    let file = SourceFile::from_bytes(path.to_path_buf(), bytes);
    match read_with(file, options, Tokenizer::Fast) {
        Ok(doc) => Ok(doc),
        // The document's own file, given back by the failed read, is read
        // again.
        Err(failed) => read_with(failed.1, options, Tokenizer::QuickXml).map_err(|failed| failed.0.into_error()),
    }
}

/// Reads a document with the fast scanner only: `None` when it declines
/// the document or the document has an error. For tests comparing the
/// two read paths.
#[doc(hidden)]
#[cfg_attr(not(feature = "internals"), allow(dead_code))]
pub fn read_bytes_fast(bytes: Vec<u8>, path: &Path, options: &ReadOptions) -> Option<Document> {
    read_with(SourceFile::from_bytes(path.to_path_buf(), bytes), options, Tokenizer::Fast).ok()
}

/// Reads a document with quick-xml only. For tests comparing the two read
/// paths.
#[doc(hidden)]
#[cfg_attr(not(feature = "internals"), allow(dead_code))]
pub fn read_bytes_quick_xml(bytes: Vec<u8>, path: &Path, options: &ReadOptions) -> Result<Document, ReadError> {
    read_with(SourceFile::from_bytes(path.to_path_buf(), bytes), options, Tokenizer::QuickXml)
        .map_err(|failed| failed.0.into_error())
}

/// What tokenizes the markup of a file.
#[derive(Copy, Clone, PartialEq, Eq, Debug)]
enum Tokenizer {
    /// The MaterialX-specialised scanner, which may decline.
    Fast,
    /// quick-xml, which reads any XML and reports every error.
    QuickXml,
}

/// Why reading stopped.
#[derive(Debug)]
enum Failure {
    /// The fast scanner met markup it does not read.
    Declined,
    /// The document is not readable.
    Error(ReadError),
}

impl From<ReadError> for Failure {
    fn from(e: ReadError) -> Failure {
        Failure::Error(e)
    }
}

impl From<Declined> for Failure {
    fn from(_: Declined) -> Failure {
        Failure::Declined
    }
}

impl Failure {
    fn into_error(self) -> ReadError {
        match self {
            Failure::Error(e) => e,
            // Only the fast scanner declines.
            Failure::Declined => ReadError::Syntax {
                path: PathBuf::new(),
                line: 1,
                column: 1,
                message: "the document could not be read".into(),
            },
        }
    }
}

/// Reads the document whose file is `source`; on failure, gives the file
/// back with the reason, so that it can be read again without a copy.
fn read_with(
    source: SourceFile,
    options: &ReadOptions,
    tokenizer: Tokenizer,
) -> Result<Document, Box<(Failure, SourceFile)>> {
    let mut doc = Document::new();
    // The files being read and read so far: nothing until the document
    // includes something (`resolve_include` starts it).
    let mut includes = Includes::default();
    let file = doc.add_file(source);
    doc.reserve_for_text(doc.file(file).text().len());
    if let Err(failure) = parse_file(&mut doc, file, ElementId::ROOT, None, &mut includes, options, tokenizer) {
        return match doc.into_first_file() {
            Some(source) => Err(Box::new((failure, source))),
            None => unreachable_file(failure),
        };
    }
    if options.upgrade {
        crate::xml::upgrade::upgrade_document(&mut doc);
    }
    Ok(doc)
}

/// `read_with` registers the file before anything can fail, so a failed
/// read always has it; were it ever missing, the failure is still reported
/// (against an empty file).
fn unreachable_file(failure: Failure) -> Result<Document, Box<(Failure, SourceFile)>> {
    Err(Box::new((failure, SourceFile::from_bytes(PathBuf::new(), Vec::new()))))
}

fn read_bytes_from(path: &Path, options: &ReadOptions) -> Result<Vec<u8>, ReadError> {
    use std::io::Read;
    let io = |source| ReadError::Io { path: path.to_path_buf(), source };
    // One open, and the size from the open file: each path resolved once
    // (reading a corpus of small files spent a third of its time in the
    // file system calls, two per file).
    let mut file = std::fs::File::open(path).map_err(io)?;
    let meta = file.metadata().map_err(io)?;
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
    match usize::try_from(meta.len()) {
        Ok(len) if options.parallel && len >= parallel::PARALLEL_FROM => {
            if let Some(read) = parallel::read_in_halves(path, len) {
                return read.map_err(io);
            }
        }
        _ => {}
    }
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0).saturating_add(1));
    // A file that grew since its size was taken still stops at the limit.
    (&mut file).take(options.max_file_size.saturating_add(1)).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > options.max_file_size {
        return Err(io(std::io::Error::other(format!(
            "file is more than the limit of {} bytes",
            options.max_file_size
        ))));
    }
    Ok(bytes)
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

/// Parses file `file` (already registered in `doc`). For the document's own
/// file, `include` is `None` and the `<materialx>` element is the document
/// root; for an included file, its top-level elements go under `parent`
/// before the directive `include`.
fn parse_file(
    doc: &mut Document,
    file: FileId,
    parent: ElementId,
    include: Option<ElementId>,
    includes: &mut Includes,
    options: &ReadOptions,
    tokenizer: Tokenizer,
) -> Result<(), Failure> {
    // The text was checked once, when the file was read (`SourceFile::from_bytes`).
    let Some(utf8) = doc.file(file).utf8_arc() else {
        let source = doc.file(file).text_arc();
        if source.starts_with(&[0xFF, 0xFE]) || source.starts_with(&[0xFE, 0xFF]) {
            return Err(syntax(doc, file, 0, "the file is UTF-16; MaterialX documents are UTF-8").into());
        }
        let base = if source.starts_with(&[0xEF, 0xBB, 0xBF]) { 3 } else { 0 };
        let at = std::str::from_utf8(&source[base..]).err().map_or(0, |e| e.valid_up_to());
        return Err(syntax(doc, file, base + at, "the file is not valid UTF-8").into());
    };
    // A byte-order mark is one character: the text after it starts at `base`.
    let base = if utf8.starts_with('\u{feff}') { 3 } else { 0 };
    let text = utf8.get(base..).unwrap_or("");
    let body = text.as_bytes();
    // XML forbids NUL anywhere in a document (and pugixml stops reading at
    // one), so a NUL byte is malformed input, not data to carry.
    if let Some(at) = memchr::memchr(0, body) {
        return Err(syntax(doc, file, base + at, "the file contains a NUL character, which XML forbids").into());
    }
    if body.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(syntax(doc, file, base, "the file is empty: no <materialx> element").into());
    }
    let mut reading = Reading {
        doc,
        file,
        parent,
        include,
        includes,
        options,
        tokenizer,
        text,
        base,
        stack: Vec::new(),
        attrs: Vec::new(),
        decoded: Vec::new(),
        seen_root: false,
        names: NameCache::default(),
        pending: PendingText::default(),
        root_attrs: Vec::new(),
        included_tops: Vec::new(),
    };
    match tokenizer {
        Tokenizer::Fast => reading.scan_fast()?,
        Tokenizer::QuickXml => reading.scan_quick_xml()?,
    }
    reading.finish(utf8.len())?;
    Ok(())
}

/// The state of reading one file: what the tokenizers feed, and what builds
/// the elements, so that both read paths build documents the same way.
struct Reading<'s, 'd> {
    doc: &'d mut Document,
    file: FileId,
    parent: ElementId,
    include: Option<ElementId>,
    includes: &'d mut Includes,
    options: &'d ReadOptions,
    tokenizer: Tokenizer,
    /// The text of the file (after any byte-order mark).
    text: &'s str,
    /// Where `text` starts in the file.
    base: usize,
    stack: Vec<Frame<'s>>,
    /// The attributes of the current tag; reused for every element, so
    /// reading allocates per document, not per attribute.
    attrs: Vec<Attribute>,
    /// The values of the current tag's attributes that were decoded (by
    /// their positions in `attrs`): held in the document's text buffer.
    decoded: Vec<(u32, TextRef)>,
    seen_root: bool,
    /// The symbols of the names met so far in this file.
    names: NameCache,
    pending: PendingText,
    root_attrs: Vec<(String, String)>,
    included_tops: Vec<ElementId>,
}

impl<'s> Reading<'s, '_> {
    fn scan_quick_xml(&mut self) -> Result<(), Failure> {
        let text = self.text;
        let base = self.base;
        let mut reader = Reader::from_reader(text.as_bytes());
        // End tags are matched against our own stack (below), which needs no
        // copy of each name as quick-xml's check makes.
        reader.config_mut().check_end_names = false;
        loop {
            let start = base + reader.buffer_position() as usize;
            let event = match reader.read_event() {
                Ok(e) => e,
                Err(e) => {
                    let at = base + reader.error_position() as usize;
                    return Err(syntax(self.doc, self.file, at, describe_xml_error(&e)).into());
                }
            };
            let end = base + reader.buffer_position() as usize;
            match event {
                Event::Eof => break,
                Event::Decl(_) | Event::PI(_) | Event::DocType(_) => {}
                Event::Text(t) => self.pending.push_raw(&t, start),
                Event::GeneralRef(r) => self.pending.push_reference(&r, start),
                Event::CData(c) => self.pending.push_cdata(&c, start),
                Event::Comment(c) => self.comment(within(text, &c), Span::new(start, end))?,
                ev @ (Event::Start(_) | Event::Empty(_)) => {
                    let is_empty = matches!(ev, Event::Empty(_));
                    let (Event::Start(e) | Event::Empty(e)) = ev else { continue };
                    let tag = within(text, e.name().0);
                    // Text before the tag is checked before its attributes.
                    self.flush_text()?;
                    let out = (&mut self.attrs, &mut self.decoded);
                    parse_attributes(self.doc, self.file, &e, text, base, start, out)?;
                    self.start_tag(tag, is_empty, Span::new(start, end))?;
                }
                Event::End(e) => self.end_tag(within(text, e.name().0), start)?,
            }
        }
        Ok(())
    }

    fn scan_fast(&mut self) -> Result<(), Failure> {
        let mut scanner = Scanner::new(self.text, self.base)?;
        if self.options.parallel && self.text.len() >= parallel::PARALLEL_FROM {
            let ahead = parallel::scan_ahead(scanner, |token, attrs| {
                self.attrs.clear();
                self.attrs.extend_from_slice(attrs);
                self.fast_token(token)
            });
            match ahead {
                Some(result) => return result,
                None => scanner = Scanner::new(self.text, self.base)?,
            }
        }
        loop {
            match scanner.next(&mut self.attrs)? {
                Token::Eof => return Ok(()),
                token => self.fast_token(token)?,
            }
        }
    }

    /// Builds from one token of the fast scanner (a start tag's attributes
    /// in `self.attrs`). Inlined into both loops: a call per token cost
    /// the corpus read 6 %.
    #[inline(always)]
    fn fast_token(&mut self, token: Token<'s>) -> Result<(), Failure> {
        match token {
            Token::Eof => {}
            Token::Text { text, start } => self.pending.push_raw(text, start),
            Token::Blank { text, breaks, start } => self.pending.push_blank(text, breaks, start),
            Token::Comment { content, span } => self.comment(content, span)?,
            Token::Start { tag, empty, span, decode } => {
                self.decoded.clear();
                if decode {
                    for i in 0..self.attrs.len() {
                        let raw = self.raw_value(&self.attrs[i]);
                        if let Cow::Owned(decoded) = decode_attribute(raw).map_err(|_| Declined)? {
                            let value = self.doc.store_text(&decoded);
                            self.decoded.push((i as u32, value));
                        }
                    }
                }
                // The attributes of other elements are checked on their
                // interned names once they are pushed (`add_element`).
                if self.stack.is_empty() || tag == "xi:include" {
                    check_repeated(self.doc, self.file, self.text, &self.attrs)?;
                }
                self.start_tag(tag, empty, span)?;
            }
            Token::End { tag, start } => self.end_tag(tag, start)?,
        }
        Ok(())
    }

    /// The name of attribute `a` of the current tag.
    #[inline]
    fn key(&self, a: &Attribute) -> &'s [u8] {
        self.text.as_bytes().get(a.key_start as usize..a.key_end as usize).unwrap_or_default()
    }

    /// The name of attribute `a` of the current tag, as text.
    fn key_str(&self, a: &Attribute) -> &'s str {
        key_str(self.text, a)
    }

    /// The raw text of the value of attribute `a`, before any decoding.
    fn raw_value(&self, a: &Attribute) -> &'s str {
        raw_value(self.text, self.base, a)
    }

    /// The value of attribute `i` of the current tag as the document holds
    /// it: decoded by the reader, or else the raw text in the file.
    #[inline]
    fn value_ref(&self, i: usize) -> TextRef {
        if !self.decoded.is_empty() {
            if let Some(&(_, value)) = self.decoded.iter().find(|d| d.0 as usize == i) {
                return value;
            }
        }
        let span = self.attrs[i].span;
        TextRef::in_file_fitting(span.start, span.end - span.start)
    }

    /// The value of attribute `i` of the current tag, decoded.
    fn value(&self, i: usize) -> &str {
        self.doc.text_of(self.file, self.value_ref(i))
    }

    /// The first attribute of the current tag called `key`.
    fn find_attr(&self, key: &[u8]) -> Option<usize> {
        self.attrs.iter().position(|a| self.key(a) == key)
    }

    /// `s` for an element of this file: where it stands in the file if it
    /// is a slice of it, else stored in the document's text buffer.
    fn text_ref(&mut self, s: &str) -> TextRef {
        let offset = offset_in(self.text, s);
        if offset <= self.text.len() && s.len() <= self.text.len() - offset {
            if let Some(r) = TextRef::in_file(self.base + offset, s.len()) {
                return r;
            }
        }
        self.doc.store_text(s)
    }

    /// The element that receives trivia: none outside the root element.
    fn scope(&self) -> Option<ElementId> {
        self.stack.last().map(|f| f.element)
    }

    #[inline]
    fn flush_text(&mut self) -> Result<(), ReadError> {
        // Mostly nothing is pending: the fast scanner gives no token for
        // indentation.
        if self.pending.start.is_none() {
            return Ok(());
        }
        let scope = self.scope();
        flush_text(self.doc, self.file, &mut self.pending, scope, self.include, &self.stack)
    }

    fn mark_included(&mut self, id: ElementId) {
        if let Some(marker) = self.include {
            self.doc.set_include_origin(id, marker);
            self.included_tops.push(id);
        }
    }

    fn comment(&mut self, content: &'s str, span: Span) -> Result<(), ReadError> {
        self.flush_text()?;
        if let Some(scope) = self.scope() {
            let content = self.text_ref(content);
            let id = self.doc.push_read(scope, ElementKind::Comment, "comment", content, Some((self.file, span)));
            if self.stack.len() <= 1 {
                self.mark_included(id);
            }
        }
        Ok(())
    }

    /// A start tag, its attributes in `self.attrs`.
    fn start_tag(&mut self, tag: &'s str, is_empty: bool, span: Span) -> Result<(), Failure> {
        self.flush_text()?;
        let start = span.start as usize;
        let file = self.file;
        if self.stack.is_empty() {
            // The document element.
            if self.seen_root {
                return Err(syntax(
                    self.doc,
                    file,
                    start,
                    format!("a second root element <{tag}>; a document has one <materialx> element"),
                )
                .into());
            }
            if tag != "materialx" {
                return Err(
                    syntax(self.doc, file, start, format!("the root element is <{tag}>, not <materialx>")).into()
                );
            }
            self.seen_root = true;
            let version = self.find_attr(b"version").map(|i| self.value(i).to_owned());
            self.doc.file_mut(file).set_version(version);
            if self.include.is_none() {
                self.doc.set_origin(ElementId::ROOT, file, span);
                for i in 0..self.attrs.len() {
                    let a = self.attrs[i];
                    if self.key(&a) != b"name" {
                        let value = self.value_ref(i);
                        self.doc.push_attr_read(ElementId::ROOT, self.key_str(&a), value, a.span);
                    }
                }
            } else {
                self.root_attrs = (0..self.attrs.len())
                    .map(|i| (self.key_str(&self.attrs[i]).to_owned(), self.value(i).to_owned()))
                    .collect();
            }
            if !is_empty {
                let element = if self.include.is_none() { ElementId::ROOT } else { self.parent };
                self.stack.push(Frame { element, tag, start });
            }
            return Ok(());
        }

        let depth = self.stack.len();
        if depth > self.options.max_depth {
            return Err(syntax(
                self.doc,
                file,
                start,
                format!("elements are nested more than {} deep", self.options.max_depth),
            )
            .into());
        }
        let scope = self.stack.last().map_or(self.parent, |f| f.element);
        let id = if tag == "xi:include" {
            let id = self.add_element(scope, ElementKind::Include, tag, span)?;
            let href = self.find_attr(b"href").map(|i| self.value(i).to_owned());
            resolve_include(self.doc, file, id, scope, href, start, self.includes, self.options, self.tokenizer)?;
            id
        } else {
            let parent_kind = self.doc.kind(scope);
            let kind = if tag == "materialx" { ElementKind::Generic } else { ElementKind::classify(tag, parent_kind) };
            self.add_element(scope, kind, tag, span)?
        };
        if depth == 1 {
            self.mark_included(id);
        }
        if !is_empty {
            self.stack.push(Frame { element: id, tag, start });
        }
        Ok(())
    }

    /// Adds the element and its attributes (its `name` is the element's
    /// name, except on an include directive); declines an attribute
    /// repeated in the tag (the quick-xml path has checked that already,
    /// and reports it).
    fn add_element(
        &mut self,
        scope: ElementId,
        kind: ElementKind,
        tag: &str,
        span: Span,
    ) -> Result<ElementId, Declined> {
        let first = self.doc.attr_records();
        let mut seen = AttrNames::default();
        let mut name = None;
        let mut fresh = true;
        for i in 0..self.attrs.len() {
            let a = self.attrs[i];
            let value = self.value_ref(i);
            let is_name = match a.known {
                KnownKey::Name => true,
                KnownKey::Type | KnownKey::Value => false,
                KnownKey::Other => self.key(&a) == b"name",
            };
            if is_name && kind != ElementKind::Include {
                fresh &= name.replace(value).is_none();
            } else {
                let sym = match a.known {
                    KnownKey::Type => Sym::TYPE,
                    KnownKey::Value => Sym::VALUE,
                    KnownKey::Name | KnownKey::Other => {
                        let text = self.text.as_bytes();
                        self.doc.intern_read(&mut self.names, text, a.key_start as usize, a.key_end as usize)
                    }
                };
                fresh &= self.doc.push_attr_of_next(sym, value, a.span, &mut seen);
            }
        }
        if !fresh || (seen.rare && self.doc.repeats_rare_attribute(first)) {
            return Err(Declined);
        }
        let name = match name {
            Some(value) if !value.is_empty() => value,
            Some(_) | None if kind == ElementKind::Include => TextRef::default(),
            // MaterialX names an unnamed element after its category.
            _ => {
                let name = self.doc.unique_child_name(scope, &format!("{tag}1"));
                self.doc.store_text(&name)
            }
        };
        let tag_start = offset_in(self.text, tag);
        let category = self.doc.intern_read(&mut self.names, self.text.as_bytes(), tag_start, tag_start + tag.len());
        Ok(self.doc.push_read_with_attrs(scope, kind, category, name, Some((self.file, span)), first))
    }

    fn end_tag(&mut self, tag: &str, start: usize) -> Result<(), ReadError> {
        self.flush_text()?;
        match self.stack.pop() {
            Some(frame) if frame.tag == tag => Ok(()),
            Some(frame) => Err(syntax(self.doc, self.file, start, format!("</{tag}> closes <{}>", frame.tag))),
            None => Err(syntax(self.doc, self.file, start, format!("</{tag}> closes nothing"))),
        }
    }

    /// The checks at the end of the file (`len` bytes long), and the root
    /// attributes an included file passes to its elements.
    fn finish(self, len: usize) -> Result<(), ReadError> {
        let doc = self.doc;
        let file = self.file;
        if let Some(frame) = self.stack.last() {
            let lc = doc.file(file).line_col(frame.start as u32);
            return Err(syntax(
                doc,
                file,
                len,
                format!("the file ends inside <{}>, opened at line {} column {}", frame.tag, lc.line, lc.column),
            ));
        }
        if !self.seen_root {
            return Err(syntax(doc, file, self.base, "no <materialx> element"));
        }
        if self.include.is_some() {
            for top in self.included_tops {
                if doc.kind(top).is_trivia() {
                    continue;
                }
                for (k, v) in &self.root_attrs {
                    if INHERITED_ROOT_ATTRIBUTES.contains(&k.as_str()) && doc.attribute(top, k).is_none() {
                        doc.push_attr_raw(top, k, v, Span::default());
                    }
                }
            }
        }
        Ok(())
    }
}

/// `part`, a slice of `whole` that the XML reader handed out, with the
/// lifetime of `whole`. The reader reads from a borrowed buffer, so its
/// names and values are slices of it (anything else, never seen, reads as
/// empty).
fn within<'s>(whole: &'s str, part: &str) -> &'s str {
    let offset = offset_in(whole, part);
    whole.get(offset..offset.wrapping_add(part.len())).unwrap_or("")
}

fn parse_attributes(
    doc: &mut Document,
    file: FileId,
    e: &BytesStart<'_>,
    text: &str,
    base: usize,
    tag_start: usize,
    (out, decoded_values): (&mut Vec<Attribute>, &mut Vec<(u32, TextRef)>),
) -> Result<(), ReadError> {
    out.clear();
    decoded_values.clear();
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
        let key_start = offset_in(text, key);
        let raw = within(text, &attr.value);
        // The value is a slice of the source: its offset there is its span.
        let value_start = base + offset_in(text, raw);
        let span = Span::new(value_start, value_start + raw.len());
        let decoded = decode_attribute(raw)
            .map_err(|BadReference { offset, message }| syntax(doc, file, value_start + offset, message))?;
        // What needed decoding, or lies beyond what a reference into the
        // file can reach (31 bits), is kept in the document's text buffer.
        let fits = value_start.checked_add(raw.len()).is_some_and(|end| end < 1 << 31);
        if matches!(decoded, Cow::Owned(_)) || !fits {
            let value = doc.store_text(&decoded);
            decoded_values.push((out.len() as u32, value));
        }
        let key_end = key_start + key.len();
        let (Ok(key_start), Ok(key_end)) = (u32::try_from(key_start), u32::try_from(key_end)) else {
            return Err(syntax(doc, file, tag_start, "the file is too large to read"));
        };
        out.push(Attribute { key_start, key_end, span, known: KnownKey::Other });
    }
    check_repeated(doc, file, text, out)
}

/// Where `part`, a slice of `whole`, starts in it (a wrapped, out of
/// range offset when it is not a slice of it).
fn offset_in(whole: &str, part: &str) -> usize {
    (part.as_ptr() as usize).wrapping_sub(whole.as_ptr() as usize)
}

/// The name of attribute `a` of a tag in `text`.
fn key_str<'s>(text: &'s str, a: &Attribute) -> &'s str {
    text.get(a.key_start as usize..a.key_end as usize).unwrap_or("")
}

/// The raw value of attribute `a` of a tag in `text`, which starts at byte
/// `base` of its file.
fn raw_value<'s>(text: &'s str, base: usize, a: &Attribute) -> &'s str {
    let r = a.span.range();
    text.get(r.start.wrapping_sub(base)..r.end.wrapping_sub(base)).unwrap_or("")
}

/// XML forbids an attribute repeated in one tag.
fn check_repeated(doc: &Document, file: FileId, text: &str, attrs: &[Attribute]) -> Result<(), ReadError> {
    if attrs.len() > 1 {
        let attrs: Vec<(&str, Span)> = attrs.iter().map(|a| (key_str(text, a), a.span)).collect();
        let duplicate = if attrs.len() <= 16 {
            // Length, first and last byte tell most names apart without
            // comparing them.
            let mut keys = [0u32; 16];
            for (key, (name, _)) in keys.iter_mut().zip(&attrs) {
                let b = name.as_bytes();
                let ends = match (b.first(), b.last()) {
                    (Some(&f), Some(&l)) => u32::from(f) << 8 | u32::from(l),
                    _ => 0,
                };
                *key = (b.len() as u32).wrapping_shl(16) | ends;
            }
            (1..attrs.len()).find(|&i| (0..i).any(|j| keys[j] == keys[i] && attrs[j].0 == attrs[i].0))
        } else {
            let mut seen = rustc_hash::FxHashSet::default();
            (0..attrs.len()).find(|&i| !seen.insert(attrs[i].0))
        };
        if let Some(i) = duplicate {
            return Err(syntax(doc, file, attrs[i].1.range().start, format!("attribute '{}' is repeated", attrs[i].0)));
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

    /// [`PendingText::push_raw`] of whitespace holding `breaks` line feeds.
    fn push_blank(&mut self, raw: &str, breaks: usize, at: usize) {
        if self.has_content {
            self.push_raw(raw, at);
        } else {
            self.start.get_or_insert(at);
            self.blank_breaks += breaks;
        }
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
    let top_level = stack.len() <= 1;
    if !pending.has_content {
        // Whitespace only (nothing else was collected): MaterialX keeps one
        // blank-line element per empty line.
        let breaks = std::mem::take(&mut pending.blank_breaks);
        pending.start = None;
        if let Some(scope) = scope {
            for _ in 1..breaks {
                let id =
                    doc.push_raw(scope, ElementKind::Newline, "newline", "", Some((file, Span::new(start, start))));
                if top_level && include.is_some() {
                    doc.set_include_origin(id, include.unwrap_or(ElementId::ROOT));
                }
            }
        }
        return Ok(());
    }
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

/// Resolves include directive `marker`, in `scope` of file `file`: the
/// included file's top-level elements go before it, unless the file was
/// read already (MaterialX would import nothing new from it).
#[allow(clippy::too_many_arguments)]
fn resolve_include(
    doc: &mut Document,
    file: FileId,
    marker: ElementId,
    scope: ElementId,
    href: Option<String>,
    at: usize,
    includes: &mut Includes,
    options: &ReadOptions,
    tokenizer: Tokenizer,
) -> Result<(), Failure> {
    let Some(href) = href else {
        return Err(syntax(doc, file, at, "<xi:include> without an href").into());
    };
    includes.start(doc.file(FileId::FIRST).path(), options);
    if includes.depth() > options.max_include_depth {
        return Err(
            syntax(doc, file, at, format!("includes are nested more than {} deep", options.max_include_depth)).into()
        );
    }
    let including = doc.file(file).path().to_path_buf();
    let found = match includes.locate(&href, &including, options) {
        Ok(found) => found,
        Err(Unreachable::Outside) => {
            let message = format!(
                "include '{href}' reaches outside the folders includes may read (the document's folder, {}, and \
                 the search path); allow it explicitly to read it (--allow-outside-includes)",
                includes.top_folder().display()
            );
            return Err(syntax(doc, file, at, message).into());
        }
        Err(Unreachable::NotFound) => {
            let message =
                format!("included file '{href}' not found beside {} or on the search path", including.display());
            return Err(syntax(doc, file, at, message).into());
        }
    };
    match includes.visit(&found) {
        Visit::Read => {}
        Visit::ReadAlready => return Ok(()),
        Visit::Cycle(chain) => return Err(ReadError::IncludeCycle { chain }.into()),
    }
    let bytes = read_bytes_from(&found.path, options)?;
    includes.enter(&found);
    // Register the included file under the path as it was reached.
    let included = doc.add_file(SourceFile::from_bytes(found.path, bytes));
    let result = parse_file(doc, included, scope, Some(marker), includes, options, tokenizer);
    includes.leave();
    result?;
    // parse_file appended the included elements after the directive; move
    // the directive after them so the document reads as the file did.
    let last = doc.children_with_trivia(scope).last();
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

/// The fast scanner alone over `text`, building nothing: how many tokens
/// and attributes it finds, or `None` where it declines. For the read
/// benchmark, which compares it with the whole reader.
#[doc(hidden)]
#[cfg_attr(not(feature = "internals"), allow(dead_code))]
pub fn scan_fast_only(text: &str) -> Option<usize> {
    let mut scanner = Scanner::new(text, 0).ok()?;
    let mut attrs = Vec::new();
    let mut found = 0;
    loop {
        match scanner.next(&mut attrs).ok()? {
            Token::Eof => return Some(found),
            Token::Start { .. } => found += 1 + attrs.len(),
            _ => found += 1,
        }
    }
}
