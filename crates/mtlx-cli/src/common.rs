//! What every subcommand shares: reading documents with their libraries,
//! and the errors that end a run.

use crate::args::ReadArgs;
use mtlx::{Document, ElementId, ElementKind, ReadOptions};
use std::fmt;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

/// How a run ended without an error.
pub enum Outcome {
    /// Exit 0.
    Done,
    /// Exit 1: the document is invalid, or the operation was refused.
    Refused,
}

impl Outcome {
    pub fn exit_code(self) -> ExitCode {
        match self {
            Outcome::Done => ExitCode::SUCCESS,
            Outcome::Refused => ExitCode::from(1),
        }
    }
}

/// An error that ends a run, with the exit status it maps to.
#[derive(Debug)]
pub enum CliError {
    /// Exit 2: unreadable file, malformed XML.
    Input(String),
    /// Exit 2: arguments that do not fit together.
    Usage(String),
    /// Exit 1: refused for a reason found in the document.
    Refused(String),
    /// Writing the output failed (exit 2).
    Output(std::io::Error),
}

impl CliError {
    pub fn exit_code(&self) -> ExitCode {
        match self {
            CliError::Refused(_) => ExitCode::from(1),
            _ => ExitCode::from(2),
        }
    }

    pub fn is_broken_pipe(&self) -> bool {
        matches!(self, CliError::Output(e) if e.kind() == std::io::ErrorKind::BrokenPipe)
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Input(m) | CliError::Usage(m) | CliError::Refused(m) => f.write_str(m),
            CliError::Output(e) => write!(f, "cannot write output: {e}"),
        }
    }
}

impl From<mtlx::ReadError> for CliError {
    /// The error's message, kept to a diagnostic message's length: it may
    /// quote a name or reference from the file, megabytes long.
    fn from(e: mtlx::ReadError) -> Self {
        CliError::Input(mtlx::diagnostic::shorten(&e.to_string(), mtlx::diagnostic::MAX_MESSAGE_LEN).into_owned())
    }
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        CliError::Output(e)
    }
}

pub type CliResult<T = Outcome> = Result<T, CliError>;

impl ReadArgs {
    pub fn options(&self) -> ReadOptions {
        ReadOptions::default()
            .with_search_path(self.search_path.clone())
            // Includes may read the library files too.
            .with_include_roots(self.library_dirs())
            .with_upgrade(!self.no_upgrade)
            .with_allow_outside_includes(self.allow_outside_includes)
    }

    /// The library folders: `--library` if given, else the defaults.
    pub fn library_dirs(&self) -> Vec<PathBuf> {
        mtlx::library::dirs_or_default(&self.library)
    }

    /// Loads the data libraries. A missing default folder is a warning (the
    /// document is read without definitions); a missing `--library` folder
    /// is an error.
    pub fn load_library(&self) -> CliResult<Option<Arc<Document>>> {
        let dirs = self.library_dirs();
        let existing: Vec<PathBuf> = dirs.iter().filter(|d| d.is_dir()).cloned().collect();
        if !self.library.is_empty() && existing.len() != dirs.len() {
            let missing: Vec<String> = dirs.iter().filter(|d| !d.is_dir()).map(|d| d.display().to_string()).collect();
            return Err(CliError::Input(format!("library folder not found: {}", missing.join(", "))));
        }
        if existing.is_empty() {
            eprintln!(
                "mtlx: warning: no data libraries found (looked in {}); run the set-up script or pass --library DIR",
                dirs.iter().map(|d| d.display().to_string()).collect::<Vec<_>>().join(", ")
            );
            return Ok(None);
        }
        Ok(Some(mtlx::library::load_shared(&existing)?))
    }

    /// Reads a document without libraries.
    pub fn read(&self, path: &Path) -> CliResult<Document> {
        Ok(mtlx::read_file(path, &self.options())?)
    }

    /// Reads a document with its data libraries attached.
    pub fn read_with_library(&self, path: &Path) -> CliResult<Document> {
        let library = self.load_library()?;
        let mut doc = self.read(path)?;
        doc.set_library(library);
        Ok(doc)
    }
}

/// The element at `path` named on the command line, of one of `kinds`
/// ([`Document::lookup`]). Every command looks its paths up here, all of
/// them before anything changes. A path that names no element, the
/// document itself (`""`), or an element of another kind is a usage error
/// (exit 2): the command was asked about something that is not there,
/// which says nothing about the document.
pub fn locate(doc: &Document, path: &str, kinds: &[ElementKind]) -> CliResult<ElementId> {
    doc.lookup(path, kinds).map_err(|e| CliError::Usage(e.to_string()))
}

/// Writes an edited document to `output` (atomically) or standard output,
/// with included content in place of `xi:include` directives: an edit may
/// have changed or moved what they brought in.
pub fn write_edited(doc: &Document, output: Option<&Path>) -> CliResult {
    crate::output::emit_document(output, doc, &mtlx::WriteOptions::default().with_inline_includes(true))?;
    Ok(Outcome::Done)
}
