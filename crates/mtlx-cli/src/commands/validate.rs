//! `mtlx validate [--format text|json] [--strict] [--max-diagnostics N] FILE...`:
//! check documents.
//!
//! Every file is read against the same data libraries (loaded once) and
//! validated; files are checked in parallel (with a progress bar on a
//! terminal) and reported in the order given, each as soon as it and those
//! before it are checked. Text output renders each diagnostic like a
//! compiler does, with the source line (a window of it, when it is long) and
//! a caret, on standard error, at most `--max-diagnostics` per file and then
//! a line counting the rest by code; JSON goes to standard output as the
//! contract lays out, with every diagnostic. A file that cannot be read or
//! is not well-formed gets one `MTLX-E000` diagnostic and makes the exit
//! status 2; otherwise the status is 1 when any file is not ok, else 0.

mod excerpt;
mod json;

use crate::args::{TextOrJson, ValidateArgs};
use crate::batch;
use crate::common::{CliError, CliResult, Outcome};
use codespan_reporting::diagnostic as cs;
use codespan_reporting::files::SimpleFiles;
use codespan_reporting::term::{self, termcolor};
use excerpt::Excerpts;
use mtlx::diagnostic::{Code, Diagnostic, Location, Severity, shorten};
use mtlx::{Document, ReadError};
use std::collections::BTreeMap;
use std::io::{IsTerminal, Write};
use std::path::Path;

/// The longest element path a rendered label shows, in bytes (JSON has it
/// whole).
const MAX_LABEL_LEN: usize = 200;
/// The most related places (secondary labels) one rendered diagnostic shows.
const MAX_RELATED: usize = 16;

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

/// What the files checked so far come to.
#[derive(Default)]
struct Tally {
    files: usize,
    unreadable: usize,
    not_ok: usize,
}

pub fn run(args: ValidateArgs) -> CliResult {
    let library = args.read.load_library()?;
    // Many files keep every core busy already: a second thread per large
    // file would only take turns with them.
    let options = args.read.options().with_parallel(args.files.len() == 1);
    let check = |path: &_| match mtlx::read_file(path, &options) {
        Ok(mut doc) => {
            doc.set_library(library.clone());
            let diagnostics = mtlx::validate(&doc);
            Checked::Read { doc: Box::new(doc), diagnostics }
        }
        Err(e) => Checked::Unreadable(e),
    };
    let mut tally = Tally::default();
    let mut count = |checked: &Checked| {
        tally.files += 1;
        tally.unreadable += usize::from(matches!(checked, Checked::Unreadable(_)));
        tally.not_ok += usize::from(!checked.ok(args.strict));
    };

    match args.format {
        TextOrJson::Json => {
            let mut report = json::Report::new(std::io::BufWriter::with_capacity(1 << 16, std::io::stdout()));
            batch::for_each_in_order(&args.files, "validate", check, |path, checked| {
                count(&checked);
                report.entry(&file_json(path, &checked, args.strict))
            })?;
            report.finish()?;
        }
        TextOrJson::Text => {
            let text = Text::new(args.strict, args.max_diagnostics);
            batch::for_each_in_order(&args.files, "validate", check, |path, checked| {
                count(&checked);
                text.print(path, &checked)
            })
            .map_err(CliError::Output)?;
        }
    }

    if tally.unreadable > 0 {
        return Err(CliError::Input(format!("{} of {} files could not be read", tally.unreadable, tally.files)));
    }
    Ok(if tally.not_ok == 0 { Outcome::Done } else { Outcome::Refused })
}

fn file_json<'a>(path: &Path, checked: &'a Checked, strict: bool) -> json::FileEntry<'a> {
    let diagnostics = match checked {
        Checked::Read { diagnostics, .. } => json::Diagnostics::Found(diagnostics),
        Checked::Unreadable(e) => {
            let (line, column) = e.line_col().map_or((None, None), |(l, c)| (Some(l), Some(c)));
            json::Diagnostics::Unreadable(json::DiagnosticEntry {
                code: Code::Unreadable.as_str(),
                column,
                element: None,
                line,
                message: read_error_message(e).into(),
                severity: "error",
            })
        }
    };
    json::FileEntry { diagnostics, file: path.display().to_string(), ok: checked.ok(strict) }
}

/// What a read error says, kept to a diagnostic message's length: it may
/// quote a name or reference from the file, which may be megabytes long.
fn read_error_message(e: &ReadError) -> String {
    shorten(&e.to_string(), mtlx::diagnostic::MAX_MESSAGE_LEN).into_owned()
}

/// The text report's settings.
struct Text {
    strict: bool,
    /// Diagnostics rendered per file; `usize::MAX` for all.
    shown: usize,
    color: termcolor::ColorChoice,
    config: term::Config,
}

impl Text {
    fn new(strict: bool, max_diagnostics: usize) -> Text {
        let color =
            if std::io::stderr().is_terminal() { termcolor::ColorChoice::Auto } else { termcolor::ColorChoice::Never };
        let shown = if max_diagnostics == 0 { usize::MAX } else { max_diagnostics };
        Text { strict, shown, color, config: term::Config::default() }
    }

    /// Renders one file's diagnostics (the first `shown`), the line
    /// counting the others, and the file's verdict.
    fn print(&self, path: &Path, checked: &Checked) -> std::io::Result<()> {
        let mut out = termcolor::BufferedStandardStream::stderr(self.color);
        match checked {
            Checked::Unreadable(e) => {
                let rendered = cs::Diagnostic::<usize>::error()
                    .with_code(Code::Unreadable.as_str())
                    .with_message(read_error_message(e));
                let files = SimpleFiles::<String, String>::new();
                term::emit_to_write_style(&mut out, &self.config, &files, &rendered).map_err(std::io::Error::other)?;
            }
            Checked::Read { doc, diagnostics } => {
                for d in diagnostics.iter().take(self.shown) {
                    let (rendered, excerpts) = render(doc, d);
                    term::emit_to_write_style(&mut out, &self.config, &excerpts, &rendered)
                        .map_err(std::io::Error::other)?;
                }
                if let Some(rest) = diagnostics.get(self.shown..).filter(|rest| !rest.is_empty()) {
                    writeln!(out, "{}: {}", path.display(), not_shown(rest))?;
                }
                writeln!(out, "{}: {}", path.display(), summary(diagnostics, checked.ok(self.strict)))?;
            }
        }
        out.flush()
    }
}

/// "299900 more diagnostics not shown (MTLX-E203: 299899, MTLX-W201: 1); --max-diagnostics 0 shows all".
fn not_shown(rest: &[Diagnostic]) -> String {
    let mut by_code: BTreeMap<&str, usize> = BTreeMap::new();
    for d in rest {
        *by_code.entry(d.code.as_str()).or_default() += 1;
    }
    let counts: Vec<String> = by_code.iter().map(|(code, n)| format!("{code}: {n}")).collect();
    let noun = if rest.len() == 1 { "diagnostic" } else { "diagnostics" };
    format!("{} more {noun} not shown ({}); --max-diagnostics 0 shows all", rest.len(), counts.join(", "))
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

/// `d` as codespan renders it, and the excerpts of the source it shows.
fn render(doc: &Document, d: &Diagnostic) -> (cs::Diagnostic<usize>, Excerpts) {
    let base = match d.severity {
        Severity::Error => cs::Diagnostic::error(),
        Severity::Warning => cs::Diagnostic::warning(),
    };
    // The element, named by its path, then the related places.
    let mut places: Vec<(Location, cs::LabelStyle, String)> = Vec::new();
    if let Some(at) = d.location {
        let path = d.path.as_deref().map_or_else(String::new, |p| shorten(p, MAX_LABEL_LEN).into_owned());
        places.push((at, cs::LabelStyle::Primary, path));
    }
    let related: Vec<_> = d.labels.iter().filter_map(|l| Some((l.location?, l.message.as_str()))).collect();
    places.extend(related.iter().take(MAX_RELATED).map(|&(at, m)| (at, cs::LabelStyle::Secondary, m.to_owned())));
    let locations: Vec<Location> = places.iter().map(|&(at, _, _)| at).collect();
    let (excerpts, ranges) = Excerpts::of(doc, &locations);
    let labels = places
        .into_iter()
        .zip(ranges)
        .map(|((_, style, message), (id, range))| cs::Label::new(style, id, range).with_message(message))
        .collect();
    let mut notes = d.notes.clone();
    if d.location.is_none() {
        if let Some(path) = &d.path {
            notes.insert(0, format!("element: {}", shorten(path, MAX_LABEL_LEN)));
        }
    }
    if let Some(more) = related.len().checked_sub(MAX_RELATED).filter(|&n| n > 0) {
        notes.push(format!("{more} more related places not shown"));
    }
    (base.with_code(d.code.as_str()).with_message(&d.message).with_labels(labels).with_notes(notes), excerpts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_diagnostic_shows_a_bounded_number_of_related_places() {
        let text = format!(
            "<materialx version=\"1.39\">\n{}</materialx>\n",
            (0..20).map(|i| format!("  <nodegraph name=\"g{i}\" />\n")).collect::<String>()
        );
        let doc = mtlx::read_str(&text, "related.mtlx", &mtlx::ReadOptions::default()).unwrap();
        let graphs: Vec<_> = doc.children_with_trivia(doc.root()).collect();
        let mut d = Diagnostic::new(&doc, Code::Cycle, graphs[0], "a cycle");
        for &g in &graphs[1..] {
            d = d.with_label(&doc, g, "on the cycle");
        }
        let (rendered, _) = render(&doc, &d);
        assert_eq!(rendered.labels.len(), 1 + MAX_RELATED);
        assert_eq!(rendered.notes, [format!("{} more related places not shown", 19 - MAX_RELATED)]);
        // Each label is on its own line of the excerpt, numbered as in the file.
        let mut out = termcolor::NoColor::new(Vec::new());
        let (rendered, excerpts) = render(&doc, &d);
        term::emit_to_write_style(&mut out, &term::Config::default(), &excerpts, &rendered).unwrap();
        let out = String::from_utf8(out.into_inner()).unwrap();
        assert!(
            out.contains("2 │   <nodegraph name=\"g0\" />") && out.contains("18 │   <nodegraph name=\"g16\" />"),
            "{out}"
        );
        assert!(!out.contains("g17"), "{out}");
    }
}
