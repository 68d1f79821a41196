//! The JSON report, written as it is made: each file's entry goes out when
//! it is ready, each diagnostic serialized straight into the output, so that
//! a file with 300 000 diagnostics never becomes one tree of JSON values or
//! one string. The text is the same, byte for byte, as the report written
//! as one pretty-printed value would be (keys in alphabetical order, two
//! spaces of indent).

use mtlx::diagnostic::Diagnostic;
use serde::Serialize;
use std::borrow::Cow;
use std::io::{self, Write};

/// One file's entry.
#[derive(Serialize)]
pub struct FileEntry<'a> {
    pub diagnostics: Diagnostics<'a>,
    pub file: String,
    pub ok: bool,
}

/// The diagnostics of a file: those of the document, or the one that says
/// why it could not be read.
pub enum Diagnostics<'a> {
    Found(&'a [Diagnostic]),
    Unreadable(DiagnosticEntry<'a>),
}

/// One diagnostic, as the contract lays it out.
#[derive(Serialize)]
pub struct DiagnosticEntry<'a> {
    pub code: &'a str,
    pub column: Option<u32>,
    pub element: Option<&'a str>,
    pub line: Option<u32>,
    pub message: Cow<'a, str>,
    pub severity: &'a str,
}

impl<'a> From<&'a Diagnostic> for DiagnosticEntry<'a> {
    fn from(d: &'a Diagnostic) -> Self {
        DiagnosticEntry {
            code: d.code.as_str(),
            column: d.column(),
            element: d.path.as_deref(),
            line: d.line(),
            message: Cow::Borrowed(&d.message),
            severity: d.severity.as_str(),
        }
    }
}

impl Serialize for Diagnostics<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Diagnostics::Found(found) => s.collect_seq(found.iter().map(DiagnosticEntry::from)),
            Diagnostics::Unreadable(entry) => s.collect_seq(std::iter::once(entry)),
        }
    }
}

/// The report's array, written one entry at a time.
pub struct Report<W: Write> {
    out: W,
    entries: usize,
}

impl<W: Write> Report<W> {
    pub fn new(out: W) -> Report<W> {
        Report { out, entries: 0 }
    }

    /// Writes `entry` as the array's next element, and flushes.
    pub fn entry(&mut self, entry: &FileEntry<'_>) -> io::Result<()> {
        self.out.write_all(if self.entries == 0 { b"[\n  " } else { b",\n  " })?;
        self.entries += 1;
        let mut serializer = serde_json::Serializer::pretty(Indented(&mut self.out));
        entry.serialize(&mut serializer).map_err(io::Error::other)?;
        self.out.flush()
    }

    /// Closes the array.
    pub fn finish(mut self) -> io::Result<()> {
        self.out.write_all(if self.entries == 0 { b"[]\n" } else { b"\n]\n" })?;
        self.out.flush()
    }
}

/// Indents what is written through it by one level (two spaces after each
/// line break): an entry pretty-printed alone, as it is inside the array.
/// JSON text holds no raw line break but those of the layout.
struct Indented<W: Write>(W);

impl<W: Write> Write for Indented<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        for (i, part) in buf.split(|&b| b == b'\n').enumerate() {
            if i > 0 {
                self.0.write_all(b"\n  ")?;
            }
            self.0.write_all(part)?;
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        self.0.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry<'a>(file: &str, ok: bool, diagnostics: Diagnostics<'a>) -> FileEntry<'a> {
        FileEntry { diagnostics, file: file.to_owned(), ok }
    }

    #[test]
    fn entries_written_one_by_one_make_the_pretty_printed_array() {
        let unreadable = DiagnosticEntry {
            code: "MTLX-E000",
            column: Some(3),
            element: None,
            line: None,
            message: "a \"quoted\"\nmessage".into(),
            severity: "error",
        };
        let mut out = Vec::new();
        let mut report = Report::new(&mut out);
        report.entry(&entry("a.mtlx", true, Diagnostics::Found(&[]))).unwrap();
        report.entry(&entry("b.mtlx", false, Diagnostics::Unreadable(unreadable))).unwrap();
        report.finish().unwrap();
        let expected = serde_json::json!([
            {"file": "a.mtlx", "ok": true, "diagnostics": []},
            {"file": "b.mtlx", "ok": false, "diagnostics": [{"severity": "error", "code": "MTLX-E000",
                "message": "a \"quoted\"\nmessage", "element": null, "line": null, "column": 3}]},
        ]);
        assert_eq!(String::from_utf8(out).unwrap(), serde_json::to_string_pretty(&expected).unwrap() + "\n");

        let mut out = Vec::new();
        Report::new(&mut out).finish().unwrap();
        assert_eq!(out, b"[]\n");
    }
}
