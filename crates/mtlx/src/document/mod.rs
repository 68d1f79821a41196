//! The document model: every element of a MaterialX document in one arena
//! (documented on [`Document`]).

mod change;
mod child_index;
mod edit;
mod element_ref;
mod id;
mod interner;
mod kind;
mod names;
mod path;
pub use path::LookupError;
mod spare;
mod views;

pub(crate) use change::{Change, Phase};
pub(crate) use edit::{AttrNames, is_xml_name};
pub use edit::{EditError, Position, increment_name};
pub use element_ref::ElementRef;
pub use id::ElementId;
pub(crate) use interner::{NameCache, Sym};
pub use kind::ElementKind;
pub use views::*;

use crate::source::{FileId, LineCol, Origin, SourceFile, Span};
use interner::Interner;
use names::{NameIndex, ScopeWord, Tree};
use std::hash::BuildHasher;

use std::path::Path;
use std::sync::Arc;

/// A range of text: of the document's text buffer, or (flagged
/// [`IN_FILE`]) of the source file of the element it belongs to, for a
/// name or value read as it stands in the file, which is then never copied.
/// Text that had to be decoded, and text added by edits, is in the buffer.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct TextRef {
    start: u32,
    len: u32,
}

/// In `TextRef::len`: the range is in the element's source file.
const IN_FILE: u32 = 1 << 31;

impl TextRef {
    /// Bytes `start..start + len` of the source file of the element the
    /// text will belong to; `None` if the range cannot be represented.
    #[inline]
    pub(crate) fn in_file(start: usize, len: usize) -> Option<TextRef> {
        if len == 0 {
            return Some(TextRef::default());
        }
        let start = u32::try_from(start).ok()?;
        let len = u32::try_from(len).ok().filter(|&l| l < IN_FILE)?;
        Some(TextRef { start, len: len | IN_FILE })
    }

    /// [`TextRef::in_file`] of a range known to fit: `start + len` below
    /// 2^31, as the fast reader guarantees for every position it hands out.
    #[inline]
    pub(crate) fn in_file_fitting(start: u32, len: u32) -> TextRef {
        debug_assert!(u64::from(start) + u64::from(len) < u64::from(IN_FILE));
        if len == 0 {
            return TextRef::default();
        }
        TextRef { start, len: len | IN_FILE }
    }

    /// The length of the text, in bytes.
    #[inline]
    fn byte_len(self) -> usize {
        (self.len & !IN_FILE) as usize
    }

    /// Whether the text is empty.
    #[inline]
    pub(crate) fn is_empty(self) -> bool {
        self.len == 0
    }
}

/// A range of the document's attribute records.
#[derive(Copy, Clone, Debug, Default)]
struct AttrRange {
    start: u32,
    len: u32,
}

#[derive(Clone, Debug)]
struct AttrData {
    name: Sym,
    value: TextRef,
    /// Where the value's raw text starts in the element's source file; 0
    /// when it was not read from one (a file's first byte is never inside a
    /// value). Its end is not kept: a value cannot hold the quote that opens
    /// it, so [`Document::attribute_origin`] finds that quote again: the
    /// commonest record of all takes sixteen bytes instead of twenty.
    value_start: u32,
}

const _: () = assert!(std::mem::size_of::<AttrData>() == 16);

impl AttrData {
    /// The record of attribute `name`, whose raw value in the source file
    /// is `span` (`Span::default()`: not read from a file).
    #[inline]
    fn new(name: Sym, value: TextRef, span: Span) -> AttrData {
        AttrData { name, value, value_start: span.start }
    }
}

const FLAG_REMOVED: u8 = 1;
/// No source file: the element was made by an edit.
const NO_FILE: u32 = u32::MAX;

#[derive(Clone, Debug)]
struct ElementData {
    kind: ElementKind,
    flags: u8,
    category: Sym,
    /// The name; for comments and text, their content.
    name: TextRef,
    attrs: AttrRange,
    parent: Option<ElementId>,
    first_child: Option<ElementId>,
    last_child: Option<ElementId>,
    prev: Option<ElementId>,
    next: Option<ElementId>,
    file: u32,
    span: Span,
    /// For an element brought in by an `xi:include`, the include directive.
    include: Option<ElementId>,
    /// How its children are found by name (see [`ScopeWord`]).
    names: ScopeWord,
}

/// A MaterialX document: elements in an arena, with their sources.
///
/// Documents are made by [`crate::read_file`] and friends, or empty by
/// [`Document::new`].
///
/// A [`Document`] owns a `Vec` of element records addressed by [`ElementId`],
/// a flat `Vec` of attribute records, and its text: names, attribute values
/// and comments read as they stand in a file refer into that file (which
/// the document keeps); decoded text and text set by edits live in one text
/// buffer. Each element knows its kind, category
/// (the XML tag), name, attributes in source order, parent, children (a linked
/// list of siblings, so insertion and removal are O(1)) and where it came from.
///
/// Invariants:
/// - [`ElementId::ROOT`] is the document element; every other live element
///   has a live parent.
/// - Removal leaves a tombstone; slots are never reused, so ids stay stable
///   across every edit and a removed id is detectable with
///   [`Document::is_live`].
/// - Names are looked up per scope through the name index: a scan of a
///   scope's few children, or a hash table for a wide one, so
///   [`Document::child`] is O(1). The index is derived data, built on the
///   first look-up and then kept right by every edit. When two siblings
///   share a name (MaterialX drops the second on reading; this model keeps
///   it), the first is the one found by name and the others are flagged
///   ([`Document::is_duplicate`]) for validation to report.
/// - Comments, blank lines, text and `xi:include` directives are children
///   too (their kinds are "trivia", [`ElementKind::is_trivia`]); they have no
///   name and are never found by name.
///
/// The data library a document is read against is held apart
/// ([`Document::library`]), as MaterialX's `setDataLibrary` does: library
/// elements are never children of the document and never written with it.
#[derive(Clone)]
pub struct Document {
    elements: Vec<ElementData>,
    attrs: Vec<AttrData>,
    text: String,
    symbols: Interner,
    files: Vec<SourceFile>,
    library: Option<Arc<Document>>,
    revision: u64,
    /// Tables derived from the elements, built on first use (see
    /// [`Derived`] for how edits keep them right).
    pub(crate) derived: Derived,
}

/// Tables derived from a document's elements, each built on first use.
/// Every edit is told to those built as one [`Change`], which each table's
/// own module applies by its own rule (see [`change`]): the name and
/// connection indexes keep themselves right, the definition index and the
/// library part of the type registry say when they are stale (and are
/// then dropped, to be built again on their next use).
#[derive(Clone, Default)]
pub(crate) struct Derived {
    names: std::sync::OnceLock<NameIndex>,
    pub(crate) definitions: std::sync::OnceLock<crate::definitions::DefinitionIndex>,
    pub(crate) connections: std::sync::OnceLock<crate::connections::ConnectionIndex>,
    /// The registry of this document's own typedefs, as a data library.
    pub(crate) library_types: std::sync::OnceLock<crate::types::TypeRegistry>,
}

impl Default for Document {
    fn default() -> Self {
        Document::new()
    }
}

impl Drop for Document {
    fn drop(&mut self) {
        spare::keep(std::mem::take(&mut self.elements), std::mem::take(&mut self.attrs));
    }
}

impl std::fmt::Debug for Document {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Document")
            .field("elements", &self.elements.len())
            .field("files", &self.files.len())
            .field("has_library", &self.library.is_some())
            .finish()
    }
}

fn name_hash(name: &[u8]) -> u64 {
    rustc_hash::FxBuildHasher.hash_one(name)
}

/// The bytes of element `d`'s name, given the document's text buffer and
/// a way to the text of its files: slicing bytes, for comparing and hashing
/// names, needs no check of character boundaries.
#[inline]
fn name_bytes_in<'t>(buffer: &'t [u8], file_text: impl FnOnce(usize) -> Option<&'t str>, d: &ElementData) -> &'t [u8] {
    let r = d.name;
    let text = if r.len & IN_FILE == 0 { buffer } else { file_text(d.file as usize).map_or(&[][..], str::as_bytes) };
    let start = r.start as usize;
    text.get(start..start + r.byte_len()).unwrap_or_default()
}

impl Document {
    /// An empty document: just the `<materialx>` element, with no version.
    pub fn new() -> Document {
        let (elements, attrs) = spare::take();
        let mut doc = Document {
            elements,
            attrs,
            text: String::new(),
            symbols: Interner::default(),
            files: Vec::new(),
            library: None,
            revision: 0,
            derived: Derived::default(),
        };
        let category = doc.symbols.intern("materialx");
        doc.elements.push(ElementData {
            kind: ElementKind::Document,
            flags: 0,
            category,
            name: TextRef::default(),
            attrs: AttrRange::default(),
            parent: None,
            first_child: None,
            last_child: None,
            prev: None,
            next: None,
            file: NO_FILE,
            span: Span::default(),
            include: None,
            names: ScopeWord::default(),
        });
        doc
    }

    // ----- arena access -------------------------------------------------

    #[inline]
    fn data(&self, id: ElementId) -> &ElementData {
        &self.elements[id.index()]
    }

    /// The text `r` of an element from source file `file`.
    #[inline]
    fn text_in(&self, file: u32, r: TextRef) -> &str {
        if r.len & IN_FILE == 0 {
            return &self.text[r.start as usize..(r.start + r.len) as usize];
        }
        let (start, len) = (r.start as usize, (r.len & !IN_FILE) as usize);
        self.files.get(file as usize).and_then(|f| f.utf8()).and_then(|t| t.get(start..start + len)).unwrap_or("")
    }

    /// Text `r` of an element read from `file`, for the reader.
    #[inline]
    pub(crate) fn text_of(&self, file: FileId, r: TextRef) -> &str {
        self.text_in(file.0, r)
    }

    /// The name (or content) of an element.
    #[inline]
    fn name_of(&self, d: &ElementData) -> &str {
        self.text_in(d.file, d.name)
    }

    /// Reserves room for a document read from `bytes` of XML, so reading
    /// grows no vector: MaterialX documents run at roughly one element per
    /// 60 bytes and one attribute per 30, generated ones more densely, and
    /// room reserved but never used costs no memory (its pages are never
    /// touched).
    pub(crate) fn reserve_for_text(&mut self, bytes: usize) {
        self.elements.reserve(bytes / 40);
        self.attrs.reserve(bytes / 20);
    }

    pub(crate) fn store_text(&mut self, s: &str) -> TextRef {
        if s.is_empty() {
            return TextRef::default();
        }
        let start = self.text.len();
        self.text.push_str(s);
        TextRef { start: start as u32, len: s.len() as u32 }
    }

    /// The document element, [`ElementId::ROOT`].
    pub fn root(&self) -> ElementId {
        ElementId::ROOT
    }

    /// A view of element `id`.
    ///
    /// # Panics
    /// This and every other accessor that takes an [`ElementId`] panic for
    /// an id outside this document's arena (one made by another document);
    /// a removed element's id is still inside it. [`Document::get`] is the
    /// checked form.
    #[track_caller]
    pub fn element(&self, id: ElementId) -> Element<'_> {
        assert!(id.index() < self.elements.len(), "element {id:?} is not of this document");
        Element::new(self, id)
    }

    /// A view of element `id`, if it is a live element of this document:
    /// `None` for a removed element or an id of another document.
    pub fn get(&self, id: ElementId) -> Option<Element<'_>> {
        self.is_live(id).then(|| Element::new(self, id))
    }

    /// Whether `id` names a live element of this document (not removed, in range).
    pub fn is_live(&self, id: ElementId) -> bool {
        self.elements.get(id.index()).is_some_and(|d| d.flags & FLAG_REMOVED == 0)
    }

    /// Number of arena slots, removed elements included: ids are below this.
    pub fn arena_len(&self) -> usize {
        self.elements.len()
    }

    /// How many edits the document has seen; derived tables compare it to
    /// know when they are stale.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// The element's kind.
    pub fn kind(&self, id: ElementId) -> ElementKind {
        self.data(id).kind
    }

    /// The element's category: its XML tag (`image`, `input`, `nodegraph`...).
    pub fn category(&self, id: ElementId) -> &str {
        self.symbols.resolve(self.data(id).category)
    }

    /// The symbol of the element's category, for tables indexed by category.
    pub(crate) fn category_symbol(&self, id: ElementId) -> Sym {
        self.data(id).category
    }

    /// The element's name; empty for the document and for trivia.
    pub fn name(&self, id: ElementId) -> &str {
        match self.data(id).kind {
            ElementKind::Comment | ElementKind::Text => "",
            _ => self.name_of(self.data(id)),
        }
    }

    /// The content of a comment or text element (empty for any other element).
    pub fn content(&self, id: ElementId) -> &str {
        match self.data(id).kind {
            ElementKind::Comment | ElementKind::Text => self.name_of(self.data(id)),
            _ => "",
        }
    }

    /// Whether another sibling before this one has the same name.
    pub fn is_duplicate(&self, id: ElementId) -> bool {
        self.name_index().is_duplicate(id)
    }

    /// Builds the name index now, if it is not built yet. The first
    /// look-up by name builds it anyway (reading builds none, for what is
    /// only read and written); this puts that one pass over the document
    /// where the caller wants it, as reading in MaterialX fills its child
    /// maps: before timing an operation, or before threads share the
    /// document.
    pub fn index_names(&self) {
        self.name_index();
    }

    /// The name index, built on first use.
    #[inline]
    fn name_index(&self) -> &NameIndex {
        self.derived.names.get_or_init(|| NameIndex::build(Tree::of(self)))
    }

    /// The parent element; `None` for the document.
    pub fn parent(&self, id: ElementId) -> Option<ElementId> {
        self.data(id).parent
    }

    /// The value of attribute `name`, if the element has it. `name` itself is
    /// not an attribute here: see [`Document::name`].
    pub fn attribute(&self, id: ElementId, name: &str) -> Option<&str> {
        // The symbol of a common name comes without hashing (see interner.rs).
        self.attribute_by_symbol(id, self.symbols.get(name)?)
    }

    /// [`Document::attribute`] for a name whose symbol is known: no look-up
    /// of the name (flattening asks this of every node it scans).
    pub(crate) fn attribute_by_symbol(&self, id: ElementId, sym: Sym) -> Option<&str> {
        let file = self.data(id).file;
        self.attr_record(id, sym).map(|a| self.text_in(file, a.value))
    }

    /// The element's first attribute record named `sym`.
    #[inline]
    fn attr_record(&self, id: ElementId, sym: Sym) -> Option<&AttrData> {
        self.attr_slice(id).iter().find(|a| a.name == sym)
    }

    /// The symbol of attribute name `name` in this document, if any element
    /// may carry it: with [`Document::attribute_symbols`], a caller reading
    /// the same few attributes of many elements compares integers, not names.
    pub(crate) fn attribute_symbol(&self, name: &str) -> Option<Sym> {
        self.symbols.get(name)
    }

    /// The name a symbol of this document stands for.
    pub(crate) fn symbol_name(&self, sym: Sym) -> &str {
        self.symbols.resolve(sym)
    }

    /// The element's attributes in source order, as (name symbol, value).
    pub(crate) fn attribute_symbols(&self, id: ElementId) -> impl Iterator<Item = (Sym, &str)> + '_ {
        let file = self.data(id).file;
        self.attr_slice(id).iter().map(move |a| (a.name, self.text_in(file, a.value)))
    }

    /// The element's non-empty attributes whose name symbol `wanted`
    /// accepts, in source order. Only those values are read: finding the
    /// text of the others would touch the source for nothing (traversal
    /// and the connection index look at every port's few bindings).
    #[inline]
    pub(crate) fn attribute_symbols_where<'a>(
        &'a self,
        id: ElementId,
        wanted: impl Fn(Sym) -> bool + 'a,
    ) -> impl Iterator<Item = (Sym, &'a str)> + 'a {
        let file = self.data(id).file;
        self.attr_slice(id)
            .iter()
            .filter(move |a| !a.value.is_empty() && wanted(a.name))
            .map(move |a| (a.name, self.text_in(file, a.value)))
    }

    /// Whether the element has attribute `name` (possibly empty).
    pub fn has_attribute(&self, id: ElementId, name: &str) -> bool {
        self.attribute(id, name).is_some()
    }

    /// The element's attributes in source order, `name` excluded.
    pub fn attributes(&self, id: ElementId) -> impl ExactSizeIterator<Item = (&str, &str)> + '_ {
        let file = self.data(id).file;
        self.attr_slice(id).iter().map(move |a| (self.symbols.resolve(a.name), self.text_in(file, a.value)))
    }

    fn attr_slice(&self, id: ElementId) -> &[AttrData] {
        let r = self.data(id).attrs;
        &self.attrs[r.start as usize..(r.start + r.len) as usize]
    }

    /// Where the value of attribute `name` is in its source, if it was read.
    pub fn attribute_origin(&self, id: ElementId, name: &str) -> Option<Origin> {
        let sym = self.symbols.get(name)?;
        let data = self.data(id);
        if data.file == NO_FILE {
            return None;
        }
        let attr = self.attr_record(id, sym)?;
        if attr.value_start == 0 {
            return None;
        }
        let file = FileId(data.file);
        let start = attr.value_start as usize;
        let end = if attr.value.len & IN_FILE != 0 && attr.value.start == attr.value_start {
            // The value as it stands in the file.
            start + attr.value.byte_len()
        } else {
            // Decoded, copied or empty: up to its closing quote.
            let text = self.file(file).text();
            let quote = start.checked_sub(1).and_then(|q| text.get(q)).copied().unwrap_or(b'"');
            let rest = text.get(start..).unwrap_or_default();
            start + memchr::memchr(quote, rest).unwrap_or(0)
        };
        Some(Origin { file, span: Span::new(start, end) })
    }

    /// Where the value of the element's `name` attribute is in its source:
    /// `None` when the element was not read from a file, was renamed, or
    /// its name was made up by the reader (an unnamed element). An editor
    /// renaming the element replaces these bytes.
    pub fn name_origin(&self, id: ElementId) -> Option<Origin> {
        let data = self.data(id);
        if data.file == NO_FILE || data.kind.is_trivia() || data.name.is_empty() {
            return None;
        }
        let file = FileId(data.file);
        if data.name.len & IN_FILE != 0 {
            let start = data.name.start as usize;
            return Some(Origin { file, span: Span::new(start, start + data.name.byte_len()) });
        }
        // A name decoded, or copied with its origin (as the data library's
        // elements are): found again in the start tag, if it still reads so.
        let text = self.file(file).text();
        let tag = text.get(data.span.range())?;
        let mut from = 0;
        while let Some(at) = memchr::memmem::find(&tag[from..], b"name").map(|i| from + i) {
            from = at + 4;
            if !tag.get(at.wrapping_sub(1)).is_some_and(u8::is_ascii_whitespace) {
                continue;
            }
            let rest = &tag[from..];
            let eq = rest.iter().position(|b| !b.is_ascii_whitespace())?;
            if rest[eq] != b'=' {
                continue;
            }
            let open = eq + 1 + rest[eq + 1..].iter().position(|b| !b.is_ascii_whitespace())?;
            let quote = rest[open];
            let len = memchr::memchr(quote, &rest[open + 1..])?;
            let raw = std::str::from_utf8(&rest[open + 1..open + 1 + len]).ok()?;
            let decoded = crate::xml::escape::decode_attribute(raw).ok()?;
            if decoded != self.name_of(data) {
                return None;
            }
            let start = data.span.start as usize + from + open + 1;
            return Some(Origin { file, span: Span::new(start, start + len) });
        }
        None
    }

    /// Where the element's start tag is in its source, if it was read.
    pub fn origin(&self, id: ElementId) -> Option<Origin> {
        let data = self.data(id);
        (data.file != NO_FILE).then_some(Origin { file: FileId(data.file), span: data.span })
    }

    /// The file, line and column of the element's start tag, if it was read.
    pub fn location(&self, id: ElementId) -> Option<(&Path, LineCol)> {
        let origin = self.origin(id)?;
        let file = self.file(origin.file);
        Some((file.path(), file.line_col(origin.span.start)))
    }

    /// The line and column of an origin in this document's files.
    pub fn line_col(&self, origin: Origin) -> LineCol {
        self.file(origin.file).line_col(origin.span.start)
    }

    /// The document's first source file, taking the document apart: what
    /// a failed read gives back.
    pub(crate) fn into_first_file(mut self) -> Option<SourceFile> {
        std::mem::take(&mut self.files).into_iter().next()
    }

    /// The source files the document was read from: the document's own
    /// first, then every included file.
    pub fn files(&self) -> &[SourceFile] {
        &self.files
    }

    /// One source file.
    pub fn file(&self, id: FileId) -> &SourceFile {
        &self.files[id.index()]
    }

    /// The path of the document's own file, if it was read from one.
    pub fn source_path(&self) -> Option<&Path> {
        self.files.first().map(|f| f.path())
    }

    /// For an element brought in by an `xi:include`, the include directive
    /// (an [`ElementKind::Include`] child of the document) it came through.
    pub fn included_by(&self, id: ElementId) -> Option<ElementId> {
        let mut cur = id;
        loop {
            let data = self.data(cur);
            if data.include.is_some() {
                return data.include;
            }
            cur = data.parent?;
        }
    }

    // ----- tree navigation ----------------------------------------------

    /// Every child, trivia included, in order.
    pub fn children_with_trivia(&self, id: ElementId) -> Children<'_> {
        Children { doc: self, next: self.data(id).first_child }
    }

    /// The children that are MaterialX elements (no trivia), in order.
    pub fn children(&self, id: ElementId) -> impl Iterator<Item = ElementId> + '_ {
        self.children_with_trivia(id).filter(move |&c| !self.kind(c).is_trivia())
    }

    /// The children of one kind, in order.
    pub fn children_of_kind(&self, id: ElementId, kind: ElementKind) -> impl Iterator<Item = ElementId> + '_ {
        self.children_with_trivia(id).filter(move |&c| self.kind(c) == kind)
    }

    /// The first child, trivia included.
    pub fn first_child(&self, id: ElementId) -> Option<ElementId> {
        self.data(id).first_child
    }

    /// The last child, trivia included.
    pub(crate) fn last_child(&self, id: ElementId) -> Option<ElementId> {
        self.data(id).last_child
    }

    /// The next sibling, trivia included.
    pub fn next_sibling(&self, id: ElementId) -> Option<ElementId> {
        self.data(id).next
    }

    /// The previous sibling, trivia included.
    pub fn prev_sibling(&self, id: ElementId) -> Option<ElementId> {
        self.data(id).prev
    }

    /// The child of `parent` called `name` (the first, if several are).
    pub fn child(&self, parent: ElementId, name: &str) -> Option<ElementId> {
        if name.is_empty() {
            return None;
        }
        let data = self.data(parent);
        if data.flags & FLAG_REMOVED != 0 {
            return None;
        }
        self.name_index().find(Tree::of(self), parent, name)
    }

    /// The child of `parent` called `name`, if it is of kind `kind`.
    pub fn child_of_kind(&self, parent: ElementId, name: &str, kind: ElementKind) -> Option<ElementId> {
        self.child(parent, name).filter(|&c| self.kind(c) == kind)
    }

    /// The element and its descendants in document order (pre-order), trivia
    /// excluded: MaterialX's `traverseTree`.
    pub fn descendants(&self, id: ElementId) -> Descendants<'_> {
        Descendants { doc: self, top: id, next: Some(id) }
    }

    /// Every live element of the document in document order, the document
    /// itself and trivia excluded.
    pub fn all_elements(&self) -> impl Iterator<Item = ElementId> + '_ {
        self.descendants(ElementId::ROOT).skip(1)
    }

    /// The nearest ancestor (or the element itself) that is a graph element.
    pub fn enclosing_graph(&self, id: ElementId) -> ElementId {
        let mut cur = self.parent(id);
        while let Some(p) = cur {
            if self.kind(p).is_graph() {
                return p;
            }
            cur = self.parent(p);
        }
        ElementId::ROOT
    }

    /// Builds the connection index now, if it is not built yet: as
    /// [`Document::index_names`], for the first question of
    /// [`connections::Referrers`](crate::connections::Referrers) (or
    /// anything that asks which ports refer to an element) to cost what
    /// the later ones do.
    pub fn index_connections(&self) {
        self.connection_index();
    }

    /// The document's connection index (built on first use, then kept
    /// right by every edit).
    pub(crate) fn connection_index(&self) -> &crate::connections::ConnectionIndex {
        self.derived.connections.get_or_init(|| crate::connections::ConnectionIndex::build(self))
    }

    /// Makes room in the connection index, if it is built, for about
    /// `additional` more references: an edit that will add many (a large
    /// flattening) says so first, and the table is sized once.
    pub(crate) fn reserve_connections(&mut self, additional: usize) {
        if let Some(index) = self.derived.connections.get_mut() {
            index.reserve(additional);
        }
    }

    // ----- the data library ---------------------------------------------

    /// The data library this document is read against, if one is set.
    pub fn library(&self) -> Option<&Document> {
        self.library.as_deref()
    }

    /// The shared handle of the data library.
    pub fn library_arc(&self) -> Option<&Arc<Document>> {
        self.library.as_ref()
    }

    /// Sets (or clears) the data library, as MaterialX's `setDataLibrary`.
    ///
    /// A library shared by documents is never edited (no one holds it
    /// exclusively), so the tables documents read of it (its name and
    /// definition indexes, its typedefs) are built here, once, if they are
    /// not built yet, and hold for as long as it lives.
    pub fn set_library(&mut self, library: Option<Arc<Document>>) {
        if let Some(library) = &library {
            library.build_shared_tables();
        }
        self.changing(Change::Library);
        self.library = library;
        self.changed(Change::Library);
    }

    /// Builds every table that documents read of this one as their data
    /// library (see [`Document::set_library`]).
    pub(crate) fn build_shared_tables(&self) {
        self.index_names();
        self.derived.definitions.get_or_init(|| crate::definitions::DefinitionIndex::build(self));
        crate::types::TypeRegistry::library_part(self);
    }

    /// The document's `version` attribute.
    pub fn version(&self) -> Option<&str> {
        self.attribute(ElementId::ROOT, "version")
    }

    /// The version as (major, minor), if it parses.
    pub fn version_numbers(&self) -> Option<(u32, u32)> {
        parse_version(self.version()?)
    }

    /// The number of live elements, trivia and the document excluded.
    pub fn element_count(&self) -> usize {
        self.elements.iter().skip(1).filter(|d| d.flags & FLAG_REMOVED == 0 && !d.kind.is_trivia()).count()
    }
}

/// Parses `major.minor` (any further components are ignored).
pub fn parse_version(v: &str) -> Option<(u32, u32)> {
    let mut parts = v.trim().split('.');
    let major = parts.next()?.trim().parse().ok()?;
    let minor = parts.next().map_or(Some(0), |m| m.trim().parse().ok())?;
    Some((major, minor))
}

/// Iterator over the children of an element, trivia included.
pub struct Children<'a> {
    doc: &'a Document,
    next: Option<ElementId>,
}

impl Iterator for Children<'_> {
    type Item = ElementId;
    fn next(&mut self) -> Option<ElementId> {
        let cur = self.next?;
        self.next = self.doc.data(cur).next;
        Some(cur)
    }
}

/// Pre-order iterator over an element and its descendants, trivia excluded.
///
/// It follows the tree's links (first child, next sibling, parent) and keeps
/// no stack: each element is read about once, where a stack of pending
/// children reads every child of a wide scope twice, far apart.
pub struct Descendants<'a> {
    doc: &'a Document,
    top: ElementId,
    next: Option<ElementId>,
}

impl Descendants<'_> {
    /// The first element of the sibling chain starting at `from` that is
    /// not trivia.
    fn first_element(&self, mut from: Option<ElementId>) -> Option<ElementId> {
        while let Some(c) = from {
            let d = self.doc.data(c);
            if !d.kind.is_trivia() {
                return Some(c);
            }
            from = d.next;
        }
        None
    }

    /// The element after `cur` in pre-order, within `top`'s subtree.
    fn successor(&self, cur: ElementId) -> Option<ElementId> {
        if let Some(child) = self.first_element(self.doc.data(cur).first_child) {
            return Some(child);
        }
        let mut at = cur;
        while at != self.top {
            let d = self.doc.data(at);
            if let Some(sibling) = self.first_element(d.next) {
                return Some(sibling);
            }
            at = d.parent?;
        }
        None
    }
}

impl Iterator for Descendants<'_> {
    type Item = ElementId;
    fn next(&mut self) -> Option<ElementId> {
        let cur = self.next?;
        self.next = self.successor(cur);
        Some(cur)
    }
}
