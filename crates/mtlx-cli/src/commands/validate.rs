//! `mtlx validate [--format text|json] [--strict] FILE...`: check documents.
//!
//! Every file is read against the same data libraries (loaded once) and
//! validated; files are checked in parallel (with a progress bar on a
//! terminal) and reported in the order given. Text output renders each
//! diagnostic like a compiler does, with the source line and a caret, on
//! standard error; JSON goes to standard output as the contract lays out.
//! A file that cannot be read or is not well-formed gets one `MTLX-E000`
//! diagnostic and makes the exit status 2; otherwise the status is 1 when
//! any file is not ok, else 0.

use crate::args::{TextOrJson, ValidateArgs};
use crate::batch;
use crate::common::{CliError, CliResult, Outcome};
use crate::output::print_json;
use codespan_reporting::diagnostic as cs;
use codespan_reporting::files::SimpleFiles;
use codespan_reporting::term::{self, termcolor};
use mtlx::diagnostic::{Code, Diagnostic, Location, Severity};
use mtlx::{Document, ReadError};
use serde_json::{Value, json};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// The result of checking one file.
enum Checked {
    Read { doc: Box<Document>, diagnostics: Vec<Diagnostic> },
    Unreadable(ReadError),
}

impl Checked {
    fn ok(&self, strict: bool) -> bool {
        match self {
            Checked::Read { diagnostics, .. } => {
                if strict {
                    diagnostics.is_empty()
                } else {
                    !diagnostics.iter().any(Diagnostic::is_error)
                }
            }
            Checked::Unreadable(_) => false,
        }
    }
}

pub fn run(args: ValidateArgs) -> CliResult {
    let library = args.read.load_library()?;
    // Many files keep every core busy already: a second thread per large
    // file would only take turns with them.
    let options = mtlx::ReadOptions { parallel: args.files.len() == 1, ..args.read.options() };
    let checked = batch::run(&args.files, "validate", |path| match mtlx::read_file(path, &options) {
        Ok(mut doc) => {
            doc.set_library(library.clone());
            let diagnostics = mtlx::validate(&doc);
            Checked::Read { doc: Box::new(doc), diagnostics }
        }
        Err(e) => Checked::Unreadable(e),
    });
    let results: Vec<(PathBuf, Checked)> = args.files.iter().cloned().zip(checked).collect();

    match args.format {
        TextOrJson::Json => {
            print_json(&Value::Array(results.iter().map(|(p, c)| file_json(p, c, args.strict)).collect()))?
        }
        TextOrJson::Text => print_text(&results, args.strict).map_err(CliError::Output)?,
    }

    if results.iter().any(|(_, c)| matches!(c, Checked::Unreadable(_))) {
        return Err(CliError::Input(format!(
            "{} of {} files could not be read",
            results.iter().filter(|(_, c)| matches!(c, Checked::Unreadable(_))).count(),
            results.len()
        )));
    }
    Ok(if results.iter().all(|(_, c)| c.ok(args.strict)) { Outcome::Done } else { Outcome::Refused })
}

fn file_json(path: &Path, checked: &Checked, strict: bool) -> Value {
    let diagnostics: Vec<Value> = match checked {
        Checked::Read { diagnostics, .. } => diagnostics
            .iter()
            .map(|d| {
                json!({
                    "severity": d.severity.as_str(),
                    "code": d.code.as_str(),
                    "message": d.message,
                    "element": d.path,
                    "line": d.line(),
                    "column": d.column(),
                })
            })
            .collect(),
        Checked::Unreadable(e) => {
            let (line, column) = e.line_col().map_or((None, None), |(l, c)| (Some(l), Some(c)));
            vec![json!({
                "severity": "error",
                "code": Code::Unreadable.as_str(),
                "message": e.to_string(),
                "element": null,
                "line": line,
                "column": column,
            })]
        }
    };
    json!({"file": path.display().to_string(), "ok": checked.ok(strict), "diagnostics": diagnostics})
}

fn print_text(results: &[(PathBuf, Checked)], strict: bool) -> std::io::Result<()> {
    let choice =
        if std::io::stderr().is_terminal() { termcolor::ColorChoice::Auto } else { termcolor::ColorChoice::Never };
    let stream = termcolor::StandardStream::stderr(choice);
    let mut out = stream.lock();
    let config = term::Config::default();
    for (path, checked) in results {
        match checked {
            Checked::Unreadable(e) => {
                let rendered =
                    cs::Diagnostic::<usize>::error().with_code(Code::Unreadable.as_str()).with_message(e.to_string());
                let files: SimpleFiles<String, String> = SimpleFiles::new();
                term::emit_to_write_style(&mut out, &config, &files, &rendered).map_err(std::io::Error::other)?;
            }
            Checked::Read { doc, diagnostics } => {
                let files = source_files(doc, diagnostics);
                for d in diagnostics {
                    term::emit_to_write_style(&mut out, &config, &files, &render(doc, d))
                        .map_err(std::io::Error::other)?;
                }
                use std::io::Write;
                writeln!(out, "{}: {}", path.display(), summary(diagnostics, checked.ok(strict)))?;
            }
        }
    }
    Ok(())
}

/// "ok", or "2 errors, 1 warning".
fn summary(diagnostics: &[Diagnostic], ok: bool) -> String {
    let errors = diagnostics.iter().filter(|d| d.severity == Severity::Error).count();
    let warnings = diagnostics.len() - errors;
    let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
    let verdict = if ok { "ok" } else { "invalid" };
    match (errors, warnings) {
        (0, 0) => verdict.to_owned(),
        (0, w) => format!("{verdict}, {}", plural(w, "warning")),
        (e, 0) => format!("{verdict}, {}", plural(e, "error")),
        (e, w) => format!("{verdict}, {}, {}", plural(e, "error"), plural(w, "warning")),
    }
}

/// The document's source files, as codespan sees them (only when a
/// diagnostic will show a source line).
fn source_files(doc: &Document, diagnostics: &[Diagnostic]) -> SimpleFiles<String, String> {
    let mut files = SimpleFiles::new();
    if diagnostics.iter().any(|d| d.location.is_some()) {
        for file in doc.files() {
            files.add(file.path().display().to_string(), String::from_utf8_lossy(file.text()).into_owned());
        }
    }
    files
}

/// The span of a location, cut at its first line break so that a start
/// tag over several lines is underlined on its first line only.
fn range(doc: &Document, location: Location) -> std::ops::Range<usize> {
    let text = doc.file(location.file()).text();
    let span = location.origin.span.range();
    let start = span.start.min(text.len());
    let end = span.end.clamp(start, text.len());
    let end = text[start..end].iter().position(|&b| b == b'\n').map_or(end, |i| start + i);
    start..end.max(start)
}

fn render(doc: &Document, d: &Diagnostic) -> cs::Diagnostic<usize> {
    let base = match d.severity {
        Severity::Error => cs::Diagnostic::error(),
        Severity::Warning => cs::Diagnostic::warning(),
    };
    let mut rendered = base.with_code(d.code.as_str()).with_message(&d.message);
    if let Some(location) = d.location {
        let label = cs::Label::primary(location.file().index(), range(doc, location));
        rendered = rendered.with_label(match &d.path {
            Some(path) => label.with_message(path),
            None => label,
        });
    }
    for label in &d.labels {
        if let Some(location) = label.location {
            rendered = rendered.with_label(
                cs::Label::secondary(location.file().index(), range(doc, location)).with_message(&label.message),
            );
        }
    }
    let mut notes = d.notes.clone();
    if d.location.is_none() {
        if let Some(path) = &d.path {
            notes.insert(0, format!("element: {path}"));
        }
    }
    rendered.with_notes(notes)
}
