//! Where elements came from: source files, byte spans, and line/column lookup.
//!
//! Every element read from a file records the file and the byte span of its
//! start tag; attribute values record the span of their text. Line and column
//! are computed on demand from one [`LineIndex`] per file, built once when the
//! file is read. Lines and columns are 1-based; columns count characters
//! (Unicode scalar values), not bytes, so they match what an editor shows.

use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A half-open byte range `start..end` in one source file.
#[derive(Copy, Clone, PartialEq, Eq, Hash, Debug, Default)]
pub struct Span {
    /// First byte.
    pub start: u32,
    /// One past the last byte.
    pub end: u32,
}

impl Span {
    /// A span from byte offsets (saturating at `u32::MAX`).
    #[inline]
    pub fn new(start: usize, end: usize) -> Span {
        let clamp = |v: usize| u32::try_from(v).unwrap_or(u32::MAX);
        Span { start: clamp(start), end: clamp(end) }
    }

    /// The span as a `usize` range.
    #[inline]
    pub fn range(self) -> std::ops::Range<usize> {
        self.start as usize..self.end as usize
    }
}

/// Index of a source file within a [`Document`](crate::Document).
#[derive(Copy, Clone, PartialEq, Eq, Hash, Debug)]
pub struct FileId(pub(crate) u32);

impl FileId {
    /// The first file of a document: the one it was read from.
    pub(crate) const FIRST: FileId = FileId(0);

    /// The position of the file in [`Document::files`](crate::Document::files).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A line and column, both 1-based; the column counts characters.
#[derive(Copy, Clone, PartialEq, Eq, Debug, serde::Serialize)]
pub struct LineCol {
    /// 1-based line.
    pub line: u32,
    /// 1-based column, in characters.
    pub column: u32,
}

/// The byte offset of the start of each line, computed once per file, when
/// first needed.
///
/// A column counts the characters between its line's start and its offset.
/// Counted from the line's start each time, a column far into a long line
/// would cost the line's length, and a line of 300 000 elements reported
/// one by one would cost its length squared; so past 256 bytes the
/// count starts from the nearest of the characters counted once before every
/// 256-byte boundary of the file (made when first needed).
#[derive(Clone, Debug, Default)]
pub struct LineIndex {
    starts: Vec<u32>,
    /// Characters before each `CHUNK`-byte boundary; `None` when the text
    /// is not UTF-8 (columns then count as lossy decoding does, from the
    /// line's start).
    chunk_chars: std::sync::OnceLock<Option<Vec<u32>>>,
}

/// The distance, in bytes, between two character counts kept by a
/// [`LineIndex`], and the longest stretch it counts byte by byte.
const CHUNK: usize = 256;

/// The characters of UTF-8 `bytes`: the bytes that do not continue one.
fn utf8_chars(bytes: &[u8]) -> usize {
    bytes.iter().filter(|&&b| (b as i8) >= -0x40).count()
}

impl LineIndex {
    /// Scans `text` once for line breaks.
    pub fn new(text: &[u8]) -> LineIndex {
        let mut starts = Vec::with_capacity(text.len() / 40 + 1);
        starts.push(0);
        starts.extend(memchr::memchr_iter(b'\n', text).map(|i| (i + 1) as u32));
        LineIndex { starts, chunk_chars: std::sync::OnceLock::new() }
    }

    /// The line and column of byte `offset` of `text` (the text this index was built from).
    pub fn line_col(&self, text: &[u8], offset: usize) -> LineCol {
        let offset = offset.min(text.len());
        let line = match self.starts.binary_search(&(offset as u32)) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        let start = (self.starts[line] as usize).min(offset);
        let column = match self.chunk_chars(text) {
            Some(counts) if offset - start > CHUNK => {
                let before = |at: usize| {
                    let chunk = at / CHUNK;
                    let base = counts.get(chunk).map_or(0, |&n| n as usize);
                    let ascii = counts.get(chunk + 1).is_some_and(|&next| next as usize - base == CHUNK);
                    let within = &text[chunk * CHUNK..at];
                    base + if ascii { within.len() } else { utf8_chars(within) }
                };
                before(offset) - before(start)
            }
            Some(_) => utf8_chars(&text[start..offset]),
            None => String::from_utf8_lossy(&text[start..offset]).chars().count(),
        };
        LineCol { line: line as u32 + 1, column: column as u32 + 1 }
    }

    /// The characters before each `CHUNK`-byte boundary of `text`, if it
    /// is UTF-8.
    fn chunk_chars(&self, text: &[u8]) -> Option<&[u32]> {
        self.chunk_chars
            .get_or_init(|| {
                std::str::from_utf8(text).ok()?;
                let mut total = 0u32;
                let mut counts = Vec::with_capacity(text.len() / CHUNK + 1);
                for chunk in text.chunks(CHUNK) {
                    counts.push(total);
                    total = total.saturating_add(utf8_chars(chunk) as u32);
                }
                Some(counts)
            })
            .as_deref()
    }

    /// The byte offset where each line starts, the first line's (0) first:
    /// what a front end counting columns its own way (the language
    /// server, in UTF-16 units) needs of the index the file already has.
    pub fn line_starts(&self) -> &[u32] {
        &self.starts
    }

    /// The byte range of 1-based line `line`, without its line break.
    pub fn line_range(&self, text: &[u8], line: u32) -> Option<std::ops::Range<usize>> {
        let i = (line as usize).checked_sub(1)?;
        let start = *self.starts.get(i)? as usize;
        let mut end = self.starts.get(i + 1).map_or(text.len(), |&e| e as usize);
        while end > start && matches!(text[end - 1], b'\n' | b'\r') {
            end -= 1;
        }
        Some(start..end)
    }
}

/// One file a document was read from: its path, its text and its line index.
#[derive(Clone, Debug)]
pub struct SourceFile {
    path: PathBuf,
    contents: Contents,
    /// For [`SourceFile::text_arc`] of a file held as text: made on first use.
    bytes: std::sync::OnceLock<Arc<[u8]>>,
    /// Built on first use: most reads never report a position.
    lines: std::sync::OnceLock<LineIndex>,
    version: Option<String>,
}

/// How a file's bytes are held.
#[derive(Clone, Debug)]
enum Contents {
    /// As given to [`SourceFile::new`].
    Bytes(Arc<[u8]>),
    /// As read, when they are UTF-8: a document's names and values are
    /// read from here as they stand in the file, never copied.
    Text(Arc<String>),
}

impl SourceFile {
    /// A source file holding `text`, read from `path`.
    pub fn new(path: PathBuf, text: Arc<[u8]>) -> SourceFile {
        SourceFile::with(path, Contents::Bytes(text))
    }

    fn with(path: PathBuf, contents: Contents) -> SourceFile {
        SourceFile {
            path,
            contents,
            bytes: std::sync::OnceLock::new(),
            lines: std::sync::OnceLock::new(),
            version: None,
        }
    }

    /// A source file holding `bytes`, read from `path`. UTF-8 bytes are
    /// kept as they are, as text (checked once, here, and never copied).
    pub(crate) fn from_bytes(path: PathBuf, bytes: Vec<u8>) -> SourceFile {
        match String::from_utf8(bytes) {
            Ok(text) => SourceFile::with(path, Contents::Text(Arc::new(text))),
            Err(e) => SourceFile::new(path, Arc::from(e.into_bytes())),
        }
    }

    /// The file's text, if it was read as UTF-8.
    #[inline]
    pub(crate) fn utf8(&self) -> Option<&str> {
        match &self.contents {
            Contents::Text(text) => Some(text),
            Contents::Bytes(_) => None,
        }
    }

    /// A shared handle to the file's text, if it was read as UTF-8.
    pub(crate) fn utf8_arc(&self) -> Option<Arc<String>> {
        match &self.contents {
            Contents::Text(text) => Some(Arc::clone(text)),
            Contents::Bytes(_) => None,
        }
    }

    /// The `version` attribute of the file's `<materialx>` element, as
    /// written in the file (before any upgrade).
    pub fn version(&self) -> Option<&str> {
        self.version.as_deref()
    }

    pub(crate) fn set_version(&mut self, version: Option<String>) {
        self.version = version;
    }

    /// The path the file was read from, as it was given.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The bytes of the file.
    pub fn text(&self) -> &[u8] {
        match &self.contents {
            Contents::Bytes(bytes) => bytes,
            Contents::Text(text) => text.as_bytes(),
        }
    }

    /// A shared handle to the bytes of the file.
    pub fn text_arc(&self) -> Arc<[u8]> {
        match &self.contents {
            Contents::Bytes(bytes) => Arc::clone(bytes),
            Contents::Text(text) => Arc::clone(self.bytes.get_or_init(|| Arc::from(text.as_bytes()))),
        }
    }

    /// The file's line index.
    pub fn lines(&self) -> &LineIndex {
        self.lines.get_or_init(|| LineIndex::new(self.text()))
    }

    /// The line and column of byte `offset`.
    pub fn line_col(&self, offset: u32) -> LineCol {
        self.lines().line_col(self.text(), offset as usize)
    }
}

/// Where something is in its source: a file and a span in it.
#[derive(Copy, Clone, PartialEq, Eq, Hash, Debug)]
pub struct Origin {
    /// The file.
    pub file: FileId,
    /// The bytes.
    pub span: Span,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_characters_from_one() {
        let text = "ab\nçd\n\nx".as_bytes();
        let index = LineIndex::new(text);
        assert_eq!(index.line_col(text, 0), LineCol { line: 1, column: 1 });
        assert_eq!(index.line_col(text, 3), LineCol { line: 2, column: 1 });
        // 'd' follows a two-byte character: byte 5, column 2.
        assert_eq!(index.line_col(text, 5), LineCol { line: 2, column: 2 });
        assert_eq!(index.line_col(text, 7), LineCol { line: 3, column: 1 });
        assert_eq!(index.line_col(text, 8), LineCol { line: 4, column: 1 });
        assert_eq!(index.line_range(text, 2), Some(3..6));
        assert_eq!(index.line_range(text, 9), None);
    }

    #[test]
    fn columns_far_into_a_long_line_count_characters() {
        // A long line after a short one: ASCII chunks (counted by their
        // length), chunks of two- and three-byte characters, ASCII again;
        // then a file that is not UTF-8.
        let mixed: String = (0..3 * CHUNK).map(|i| ['a', 'ç', '€'][i % 3]).collect();
        let line = format!("{}{mixed}{}", "a".repeat(2 * CHUNK + 5), "b".repeat(2 * CHUNK));
        let text = format!("x\n{line}\nend");
        let index = LineIndex::new(text.as_bytes());
        let mut offsets: Vec<usize> = text.char_indices().map(|(i, _)| i).step_by(97).collect();
        let mixed_from = 2 + 2 * CHUNK + 5;
        offsets.extend((mixed_from + CHUNK..mixed_from + CHUNK + 4).filter(|&i| text.is_char_boundary(i)));
        offsets.push(text.len());
        for offset in offsets {
            let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
            let expected = text[start..offset].chars().count() as u32 + 1;
            assert_eq!(index.line_col(text.as_bytes(), offset).column, expected, "byte {offset}");
        }
        let bytes = [b"a".repeat(2 * CHUNK), vec![0xff, b'b']].concat();
        let index = LineIndex::new(&bytes);
        assert_eq!(index.line_col(&bytes, bytes.len()), LineCol { line: 1, column: 2 * CHUNK as u32 + 3 });
    }
}
