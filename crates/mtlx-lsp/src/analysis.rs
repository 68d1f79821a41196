//! Reading one version of a buffer and checking it: the model, and the
//! diagnostics `mtlx validate` gives, grouped by the file they are in (the
//! document's own and the files it includes).

use crate::lines::Utf16Lines;
use crate::lines::{LineIndex, character_column_to_utf16};
use crate::model::Model;
use lsp_types::{Diagnostic, DiagnosticRelatedInformation, DiagnosticSeverity, NumberOrString, Position, Range, Url};
use mtlx::diagnostic::{Code, Severity};
use mtlx::{Document, ReadError, ReadOptions};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What analysing a buffer gives.
pub struct Analysis {
    /// The model, when the text was read; `None` for malformed XML.
    pub model: Option<Model>,
    /// Diagnostics per file, the document's own first (possibly empty, to
    /// clear what an earlier version had).
    pub diagnostics: Vec<(Url, Vec<Diagnostic>)>,
}

/// The path a buffer is read as: its file, or for a buffer that has none
/// (an unsaved one) a name in the working folder.
pub fn path_of(uri: &Url) -> PathBuf {
    uri.to_file_path().unwrap_or_else(|()| {
        let name = uri.path_segments().and_then(|mut s| s.next_back()).filter(|s| !s.is_empty());
        PathBuf::from(name.unwrap_or("untitled.mtlx"))
    })
}

/// Reads and checks version `version` of `uri`, whose text is `text`.
pub fn analyze(uri: &Url, version: i32, text: &str, options: &ReadOptions, library: Option<Arc<Document>>) -> Analysis {
    let path = path_of(uri);
    match mtlx::read_str(text, &path, options) {
        Ok(mut doc) => {
            doc.set_library(library);
            let found = mtlx::validate(&doc);
            let model = Model::new(uri.clone(), version, doc);
            let diagnostics = convert_all(&model, &found);
            Analysis { model: Some(model), diagnostics }
        }
        Err(err) => Analysis { model: None, diagnostics: read_error(uri, &path, text, &err) },
    }
}

/// Every diagnostic of a model, converted, grouped by file; each file of
/// the document has an entry.
pub fn convert_all(model: &Model, found: &[mtlx::diagnostic::Diagnostic]) -> Vec<(Url, Vec<Diagnostic>)> {
    let mut by_file: Vec<Vec<Diagnostic>> = model.doc.files().iter().map(|_| Vec::new()).collect();
    for d in found {
        let index = d.location.map_or(0, |l| l.file().index());
        if let Some(list) = by_file.get_mut(index) {
            list.push(convert(model, d));
        }
    }
    by_file.into_iter().enumerate().filter_map(|(i, list)| Some((model.uri_of(i)?, list))).collect()
}

/// One diagnostic as LSP shows it. The range is the element's start tag
/// (or the attribute value at fault) up to its first line break, as the
/// command line underlines it; notes follow the message.
pub fn convert(model: &Model, d: &mtlx::diagnostic::Diagnostic) -> Diagnostic {
    let range = d.location.map_or_else(Range::default, |l| {
        let mut range = model.range(l.origin);
        if range.end.line != range.start.line {
            let text = model.doc.files().get(l.file().index()).map_or(&[][..], |f| f.text());
            let start = l.origin.span.range().start.min(text.len());
            let end = text[start..].iter().position(|&b| b == b'\n').map_or(text.len(), |i| start + i);
            range = model.lines(l.file().index()).range(text, start, end);
        }
        range
    });
    let mut message = d.message.clone();
    for note in &d.notes {
        message.push_str("\nnote: ");
        message.push_str(note);
    }
    let related: Vec<DiagnosticRelatedInformation> = d
        .labels
        .iter()
        .filter_map(|label| {
            let location = model.location(label.location?.origin)?;
            Some(DiagnosticRelatedInformation { location, message: label.message.clone() })
        })
        .collect();
    Diagnostic {
        range,
        severity: Some(match d.severity {
            Severity::Error => DiagnosticSeverity::ERROR,
            Severity::Warning => DiagnosticSeverity::WARNING,
        }),
        code: Some(NumberOrString::String(d.code.as_str().to_owned())),
        source: Some("mtlx".to_owned()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        data: d.path.as_ref().map(|p| serde_json::json!({ "element": p })),
        ..Diagnostic::default()
    }
}

/// The diagnostic of a text that could not be read: on the document at
/// the error's place, or, for an error in an included file, on that file
/// and on the document where the file is named.
fn read_error(uri: &Url, path: &Path, text: &str, err: &ReadError) -> Vec<(Url, Vec<Diagnostic>)> {
    let bytes = text.as_bytes();
    let own = LineIndex::new(bytes);
    let diagnostic = |range: Range, message: String| Diagnostic {
        range,
        severity: Some(DiagnosticSeverity::ERROR),
        code: Some(NumberOrString::String(Code::Unreadable.as_str().to_owned())),
        source: Some("mtlx".to_owned()),
        message,
        ..Diagnostic::default()
    };
    let message = err.to_string();
    let (elsewhere, line_col) = match err {
        ReadError::Syntax { path: p, line, column, .. } => (p.as_path(), Some((*line, *column))),
        ReadError::Io { path: p, .. } => (p.as_path(), None),
        ReadError::IncludeCycle { chain } => (chain.last().map_or(path, |p| p.as_path()), None),
        _ => (path, None),
    };
    if elsewhere == path {
        let range = line_col.map_or_else(Range::default, |(line, column)| {
            let line = line.saturating_sub(1) as usize;
            let character = character_column_to_utf16(&own, bytes, line, column);
            let start = Position::new(line as u32, character);
            let end_offset = own.offset(bytes, start).saturating_add(1).min(bytes.len());
            Range { start, end: own.position(bytes, end_offset).max(start) }
        });
        return vec![(uri.clone(), vec![diagnostic(range, message)])];
    }
    // The error is in another file: shown where the document names it (the
    // href holding its file name), or at the top.
    let name = elsewhere.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let at = (!name.is_empty()).then(|| text.find(&name)).flatten();
    let range = at.map_or_else(Range::default, |start| own.range(bytes, start, start + name.len()));
    let mut out = vec![(uri.clone(), vec![diagnostic(range, message.clone())])];
    if let (Some((line, column)), Ok(other)) = (line_col, Url::from_file_path(elsewhere)) {
        let other_text = std::fs::read(elsewhere).unwrap_or_default();
        let index = LineIndex::new(&other_text);
        let line = line.saturating_sub(1) as usize;
        let start = Position::new(line as u32, character_column_to_utf16(&index, &other_text, line, column));
        out.push((other, vec![diagnostic(Range { start, end: start }, message)]));
    }
    out
}
