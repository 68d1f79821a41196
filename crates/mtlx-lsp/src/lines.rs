//! Byte offsets and LSP positions: lines counted from 0, columns in UTF-16
//! code units, as the protocol counts them by default, over the line index
//! each source file already keeps ([`mtlx::SourceFile::lines`]).

use lsp_types::{Position, Range};

pub use mtlx::LineIndex;

/// LSP positions from a [`LineIndex`] and the text it was built from.
pub trait Utf16Lines {
    /// The position of byte `offset` of `text` (clamped to the text; an
    /// offset inside a character counts as that character's start).
    fn position(&self, text: &[u8], offset: usize) -> Position;

    /// The range of bytes `start..end` of `text`.
    fn range(&self, text: &[u8], start: usize, end: usize) -> Range {
        Range { start: self.position(text, start), end: self.position(text, end.max(start)) }
    }

    /// The byte offset of `position` in `text`: a column past the end of
    /// its line is the line's end, a line past the end the text's end.
    fn offset(&self, text: &[u8], position: Position) -> usize;

    /// The 0-based line of `offset`.
    fn line_of(&self, offset: usize) -> usize;
}

/// The start of 0-based line `line`, if the text has it.
fn start_of(index: &LineIndex, line: usize) -> Option<usize> {
    index.line_starts().get(line).map(|&s| s as usize)
}

impl Utf16Lines for LineIndex {
    fn position(&self, text: &[u8], offset: usize) -> Position {
        let offset = offset.min(text.len());
        let line = self.line_of(offset);
        let start = start_of(self, line).unwrap_or(0).min(offset);
        let character = utf16_len(&text[start..offset]);
        Position { line: line as u32, character: character as u32 }
    }

    fn offset(&self, text: &[u8], position: Position) -> usize {
        let Some(start) = start_of(self, position.line as usize) else { return text.len() };
        let end = start_of(self, position.line as usize + 1).map_or(text.len(), |e| e.saturating_sub(1));
        let line = &text[start..end.max(start)];
        let mut units = 0usize;
        let mut at = 0usize;
        let line_str = String::from_utf8_lossy(line);
        // A lossy copy has the same characters at the same places only for
        // valid UTF-8; anything else is counted a byte per unit.
        if line_str.len() == line.len() {
            for ch in line_str.chars() {
                if units >= position.character as usize {
                    break;
                }
                units += ch.len_utf16();
                at += ch.len_utf8();
            }
        } else {
            at = (position.character as usize).min(line.len());
        }
        start + at
    }

    fn line_of(&self, offset: usize) -> usize {
        self.line_starts().partition_point(|&s| s as usize <= offset).saturating_sub(1)
    }
}

/// UTF-16 code units in `bytes` (invalid UTF-8 counts a unit per byte).
fn utf16_len(bytes: &[u8]) -> usize {
    match std::str::from_utf8(bytes) {
        Ok(s) => s.chars().map(char::len_utf16).sum(),
        Err(_) => String::from_utf8_lossy(bytes).chars().map(char::len_utf16).sum(),
    }
}

/// The UTF-16 column of the 1-based character column `column` on 0-based
/// line `line` of `text`: a reader's error positions count characters.
pub fn character_column_to_utf16(index: &LineIndex, text: &[u8], line: usize, column: u32) -> u32 {
    let Some(start) = start_of(index, line) else { return 0 };
    let end = start_of(index, line + 1).unwrap_or(text.len());
    let line_text = String::from_utf8_lossy(&text[start..end]);
    line_text.chars().take(column.saturating_sub(1) as usize).map(char::len_utf16).sum::<usize>() as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_count_utf16_units() {
        // 'é' is two bytes and one unit; '𝄞' four bytes and two units.
        let text = "ab\n<é𝄞x>\n".as_bytes();
        let index = LineIndex::new(text);
        assert_eq!(index.position(text, 0), Position::new(0, 0));
        assert_eq!(index.position(text, 3), Position::new(1, 0));
        let x = text.iter().position(|&b| b == b'x').unwrap();
        assert_eq!(index.position(text, x), Position::new(1, 4));
        assert_eq!(index.offset(text, Position::new(1, 4)), x);
        assert_eq!(index.offset(text, Position::new(1, 99)), text.len() - 1);
        assert_eq!(index.offset(text, Position::new(7, 0)), text.len());
        assert_eq!(character_column_to_utf16(&index, text, 1, 4), 4);
    }
}
