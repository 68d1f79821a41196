//! One analysed version of an open document: the model read from its text,
//! with its data libraries attached, and how its byte offsets map to LSP
//! positions and locations.

use crate::lines::LineIndex;
use crate::lines::Utf16Lines;
use lsp_types::{Location, Position, Range, Url};
use mtlx::{Document, ElementId, Origin};
use std::sync::OnceLock;

/// A document read from one version of an editor's buffer.
pub struct Model {
    /// The document's URI.
    pub uri: Url,
    /// The version of the buffer it was read from.
    pub version: i32,
    /// The document, data libraries attached.
    pub doc: Document,
}

impl Model {
    /// The model of `doc`, read from version `version` of `uri`.
    pub fn new(uri: Url, version: i32, doc: Document) -> Model {
        Model { uri, version, doc }
    }

    /// The text of the document's own file (its first).
    pub fn text(&self) -> &[u8] {
        self.doc.files().first().map_or(&[][..], |f| f.text())
    }

    /// The line index of file `index` of the document: the one the file
    /// keeps (built on first use).
    pub fn lines(&self, index: usize) -> &LineIndex {
        static EMPTY: OnceLock<LineIndex> = OnceLock::new();
        match self.doc.files().get(index) {
            Some(file) => file.lines(),
            None => EMPTY.get_or_init(|| LineIndex::new(&[])),
        }
    }

    /// The byte offset of `position` in the document's own text.
    pub fn offset(&self, position: Position) -> usize {
        self.lines(0).offset(self.text(), position)
    }

    /// The position of byte `offset` of the document's own text.
    pub fn position(&self, offset: usize) -> Position {
        self.lines(0).position(self.text(), offset)
    }

    /// The URI of file `index` of the document: its own for the first.
    pub fn uri_of(&self, index: usize) -> Option<Url> {
        if index == 0 {
            return Some(self.uri.clone());
        }
        Url::from_file_path(self.doc.files().get(index)?.path()).ok()
    }

    /// The range of an origin in the document's files.
    pub fn range(&self, origin: Origin) -> Range {
        let index = origin.file.index();
        let text = self.doc.files().get(index).map_or(&[][..], |f| f.text());
        let span = origin.span.range();
        self.lines(index).range(text, span.start, span.end)
    }

    /// The location of an origin in the document's files.
    pub fn location(&self, origin: Origin) -> Option<Location> {
        Some(Location { uri: self.uri_of(origin.file.index())?, range: self.range(origin) })
    }

    /// Whether an origin is in the document's own file.
    pub fn is_own(origin: Origin) -> bool {
        origin.file.index() == 0
    }

    /// Where the element's name is written, or else its start tag.
    pub fn name_or_tag(&self, id: ElementId) -> Option<Origin> {
        self.doc.name_origin(id).or_else(|| self.doc.origin(id))
    }

    /// The location of the element's name (else its start tag).
    pub fn element_location(&self, id: ElementId) -> Option<Location> {
        self.location(self.name_or_tag(id)?)
    }
}

/// The location of an element of `doc` that is not an open model's: a
/// definition in a data library file, say.
pub fn foreign_location(doc: &Document, id: ElementId) -> Option<Location> {
    let origin = doc.name_origin(id).or_else(|| doc.origin(id))?;
    let file = doc.files().get(origin.file.index())?;
    let uri = Url::from_file_path(std::path::absolute(file.path()).ok()?).ok()?;
    let lines = file.lines();
    let span = origin.span.range();
    Some(Location { uri, range: lines.range(file.text(), span.start, span.end) })
}
