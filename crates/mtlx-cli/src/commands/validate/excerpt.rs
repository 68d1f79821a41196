//! The source shown under a rendered diagnostic: each line a label points
//! at, whole when it is short, otherwise a window of it around the labels,
//! cut with an ellipsis where the line goes on. A document may hold its
//! whole content on one line, megabytes long; each diagnostic then shows
//! about a hundred characters of it, found from the labels' places in the
//! file (through the file's line index) without reading the rest of the line.
//!
//! codespan renders from a [`Files`]; [`Excerpts`] is one whose files hold
//! only these lines, each numbered as in the real file, with the columns of
//! the real line, so that the header (`file:line:column`) and the gutter say
//! where they are.

use codespan_reporting::files::{Error, Files};
use mtlx::Document;
use mtlx::FileId;
use mtlx::diagnostic::Location;
use std::ops::Range;

/// Characters shown before a line's first label.
const BEFORE: usize = 40;
/// Characters of a label shown at most; a longer one is cut there.
const LABEL: usize = 60;
/// Characters shown after a line's last label.
const AFTER: usize = 30;
/// A line of at most this many characters is shown whole.
const WHOLE_LINE: usize = BEFORE + LABEL + AFTER;
/// Labels on one line share its window when they span at most this many
/// characters; others are shown in a window of their own.
const SHARED: usize = LABEL + AFTER;
/// The most bytes a character takes in UTF-8.
const CHAR_BYTES: usize = 4;
const ELLIPSIS: &str = "…";

/// The source lines of one diagnostic, as codespan's files, and where its
/// labels are in them.
pub struct Excerpts {
    files: Vec<Excerpt>,
}

/// Lines of one real file, as one file for codespan.
struct Excerpt {
    name: String,
    /// The lines shown, each followed by a line break, in order.
    text: String,
    lines: Vec<Line>,
}

/// One line (or window of one) of an [`Excerpt`].
struct Line {
    /// The 0-based line in the real file.
    index: usize,
    /// Where it is in the excerpt's text, without its line break.
    range: Range<usize>,
    /// The length of its leading ellipsis (0 when it starts the real line).
    lead: usize,
    /// The 1-based column, in the real line, of its first character.
    column: usize,
    /// The byte of the real file it starts at.
    start: usize,
}

/// A label's place: its real file and 0-based line, the bytes of it that
/// are shown, and the bytes of its line (without its line break).
#[derive(Clone)]
struct Place {
    file: FileId,
    line: usize,
    /// The 1-based column of `shown.start`.
    column: usize,
    shown: Range<usize>,
    /// Whether the label goes on past `shown` on its line.
    cut: bool,
    line_bytes: Range<usize>,
}

impl Excerpts {
    /// The lines that show `locations`, and for each location its excerpt
    /// and range there: up to the span's first line break (a start tag over
    /// several lines is underlined on its first line) and at most [`LABEL`]
    /// characters.
    pub fn of(doc: &Document, locations: &[Location]) -> (Excerpts, Vec<(usize, Range<usize>)>) {
        let places: Vec<Place> = locations.iter().map(|&l| Place::of(doc, l)).collect();
        // Which excerpt each place goes in: the first of its file that has
        // no window on its line yet, or one whose window it can share.
        let mut groups: Vec<(FileId, Vec<usize>)> = Vec::new();
        let mut assigned = Vec::with_capacity(places.len());
        for (i, place) in places.iter().enumerate() {
            let text = doc.file(place.file).text();
            let fits = |members: &[usize]| {
                members.iter().filter(|&&m| places[m].line == place.line).all(|&m| {
                    let other = &places[m];
                    let span = other.shown.start.min(place.shown.start)..other.shown.end.max(place.shown.end);
                    chars_at_most(&text[span], SHARED)
                })
            };
            let group = groups.iter().position(|(file, members)| *file == place.file && fits(members));
            let group = group.unwrap_or_else(|| {
                groups.push((place.file, Vec::new()));
                groups.len() - 1
            });
            groups[group].1.push(i);
            assigned.push(group);
        }
        let files: Vec<Excerpt> = groups.iter().map(|(_, members)| Excerpt::new(doc, &places, members)).collect();
        let ranges = places
            .iter()
            .zip(assigned)
            .map(|(place, group)| (group, files[group].range_of(doc.file(place.file).text(), place)))
            .collect();
        (Excerpts { files }, ranges)
    }

    fn get(&self, id: usize) -> Result<&Excerpt, Error> {
        self.files.get(id).ok_or(Error::FileMissing)
    }
}

impl Place {
    fn of(doc: &Document, location: Location) -> Place {
        let source = doc.file(location.file());
        let text = source.text();
        let span = location.origin.span.range();
        let start = span.start.min(text.len());
        let end = span.end.clamp(start, text.len());
        let line = source.lines().line_range(text, location.line).filter(|l| l.start <= start && start <= l.end);
        let (end, line_bytes) = match line {
            Some(line) => (end.min(line.end), line),
            // Not where the line index says: the span alone, to its first
            // line break, looked for no further than a label is shown.
            None => {
                let end = end.min(start.saturating_add(LABEL * CHAR_BYTES));
                let end = text[start..end].iter().position(|&b| b == b'\n').map_or(end, |i| start + i);
                (end, start..end)
            }
        };
        let shown_end =
            if chars_at_most(&text[line_bytes.clone()], WHOLE_LINE) { end } else { forward(text, start, LABEL, end) };
        Place {
            file: location.file(),
            line: (location.line as usize).saturating_sub(1),
            column: location.column as usize,
            shown: start..shown_end,
            cut: shown_end < end,
            line_bytes,
        }
    }
}

/// The part of one line an excerpt shows: around `labels`, the bytes from
/// the first label's start to the last one's end.
struct Window {
    /// The 0-based line.
    line: usize,
    labels: Range<usize>,
    /// The 1-based column of `labels.start`.
    column: usize,
    /// Whether the last label is cut: the window then ends there.
    cut: bool,
}

impl Excerpt {
    /// The lines of `members` (places of one file), and between two of
    /// them one line apart, the line between, as codespan shows it.
    fn new(doc: &Document, places: &[Place], members: &[usize]) -> Excerpt {
        let source = doc.file(places[members[0]].file);
        let text = source.text();
        let mut by_line: Vec<&Place> = members.iter().map(|&m| &places[m]).collect();
        by_line.sort_by_key(|p| (p.line, p.shown.start));
        let mut windows: Vec<Window> = Vec::new();
        for place in &by_line {
            match windows.last_mut() {
                Some(w) if w.line == place.line => {
                    if place.shown.end >= w.labels.end {
                        w.labels.end = place.shown.end;
                        w.cut = place.cut;
                    }
                }
                previous => {
                    let between = previous.map(|w| w.line + 1).filter(|&b| b + 1 == place.line);
                    if let Some(bytes) = between.and_then(|b| source.lines().line_range(text, b as u32 + 1)) {
                        let labels = bytes.start..forward(text, bytes.start, LABEL, bytes.end);
                        windows.push(Window { line: place.line - 1, labels, column: 1, cut: false });
                    }
                    windows.push(Window {
                        line: place.line,
                        labels: place.shown.clone(),
                        column: place.column,
                        cut: place.cut,
                    });
                }
            }
        }
        let mut excerpt = Excerpt { name: source.path().display().to_string(), text: String::new(), lines: Vec::new() };
        for w in windows {
            let line = by_line
                .iter()
                .find(|p| p.line == w.line)
                .map(|p| p.line_bytes.clone())
                .or_else(|| source.lines().line_range(text, w.line as u32 + 1))
                .unwrap_or(w.labels.clone());
            let (start, end) = if chars_at_most(&text[line.clone()], WHOLE_LINE) {
                (line.start, line.end)
            } else {
                let end = if w.cut { w.labels.end } else { forward(text, w.labels.end, AFTER, line.end) };
                (back(text, w.labels.start, BEFORE, line.start), end)
            };
            let lead = if start > line.start { ELLIPSIS } else { "" };
            let trail = if end < line.end { ELLIPSIS } else { "" };
            let before = String::from_utf8_lossy(&text[start..w.labels.start]).chars().count();
            let from = excerpt.text.len();
            excerpt.text.push_str(lead);
            excerpt.text.push_str(&String::from_utf8_lossy(&text[start..end]));
            excerpt.text.push_str(trail);
            excerpt.lines.push(Line {
                index: w.line,
                range: from..excerpt.text.len(),
                lead: lead.len(),
                column: w.column.saturating_sub(before).max(1),
                start,
            });
            excerpt.text.push('\n');
        }
        excerpt
    }

    /// Where `place`'s shown bytes are in this excerpt's text.
    fn range_of(&self, text: &[u8], place: &Place) -> Range<usize> {
        let Some(i) = self.lines.iter().position(|l| l.index == place.line) else { return 0..0 };
        let line = &self.lines[i];
        let from = line.range.start + line.lead + String::from_utf8_lossy(&text[line.start..place.shown.start]).len();
        from..from + String::from_utf8_lossy(&text[place.shown.clone()]).len()
    }

    fn line(&self, index: usize) -> Result<&Line, Error> {
        let max = self.lines.last().map_or(0, |l| l.index);
        self.lines.iter().find(|l| l.index == index).ok_or(Error::LineTooLarge { given: index, max })
    }
}

/// Whether `bytes` hold at most `count` characters (counted only when
/// they could).
fn chars_at_most(bytes: &[u8], count: usize) -> bool {
    bytes.len() <= count
        || (bytes.len() <= count * CHAR_BYTES && bytes.iter().filter(|&&b| starts_char(b)).count() <= count)
}

/// Whether `byte` starts a character (or is not UTF-8 at all).
fn starts_char(byte: u8) -> bool {
    (byte as i8) >= -0x40
}

/// The offset `count` characters before `from`, no earlier than `limit`.
fn back(text: &[u8], from: usize, count: usize, limit: usize) -> usize {
    let (mut at, mut seen) = (from, 0);
    while at > limit && seen < count {
        at -= 1;
        if starts_char(text[at]) {
            seen += 1;
        }
    }
    at
}

/// The offset `count` characters after `from`, no later than `limit`.
fn forward(text: &[u8], from: usize, count: usize, limit: usize) -> usize {
    let (mut at, mut seen) = (from, 0);
    while at < limit && seen < count {
        at += 1;
        while at < limit && !starts_char(text[at]) {
            at += 1;
        }
        seen += 1;
    }
    at
}

impl<'a> Files<'a> for Excerpts {
    type FileId = usize;
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, id: usize) -> Result<&'a str, Error> {
        Ok(&self.get(id)?.name)
    }

    fn source(&'a self, id: usize) -> Result<&'a str, Error> {
        Ok(&self.get(id)?.text)
    }

    /// The real line index of the excerpt's line holding `byte_index`.
    fn line_index(&'a self, id: usize, byte_index: usize) -> Result<usize, Error> {
        let excerpt = self.get(id)?;
        let after = excerpt.lines.partition_point(|l| l.range.start <= byte_index);
        Ok(excerpt.lines.get(after.saturating_sub(1)).map_or(0, |l| l.index))
    }

    fn column_number(&'a self, id: usize, line_index: usize, byte_index: usize) -> Result<usize, Error> {
        let excerpt = self.get(id)?;
        let line = excerpt.line(line_index)?;
        let shown_from = line.range.start + line.lead;
        let shown = excerpt.text.get(shown_from..byte_index.max(shown_from)).unwrap_or("");
        Ok(line.column + shown.chars().count())
    }

    fn line_range(&'a self, id: usize, line_index: usize) -> Result<Range<usize>, Error> {
        Ok(self.get(id)?.line(line_index)?.range.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_count_characters_and_stop_at_their_limit() {
        let text = "aé€b".as_bytes(); // bytes: a 0, é 1..3, € 3..6, b 6
        assert_eq!(forward(text, 0, 2, text.len()), 3);
        assert_eq!(forward(text, 0, 9, text.len()), 7);
        assert_eq!(forward(text, 0, 9, 3), 3);
        assert_eq!(back(text, 6, 1, 0), 3);
        assert_eq!(back(text, 6, 2, 0), 1);
        assert_eq!(back(text, 6, 9, 1), 1);
        assert!(chars_at_most("é€".as_bytes(), 2));
        assert!(!chars_at_most("é€b".as_bytes(), 2));
    }
}
