//! `mtlx._native`: the `mtlx` library for Python, a thin layer as the
//! command line is: it reads documents, calls the library and turns its
//! answers into Python objects. The package `mtlx` (python/mtlx) wraps it
//! with the choice of default libraries and MaterialX interop.

#![forbid(unsafe_code)]

mod document;
mod edges;
mod element;
mod errors;
mod graph;
mod library;
mod reports;

use document::PyDocument;
use errors::{Failure, Outcome};
use pyo3::prelude::*;
use rayon::prelude::*;
use reports::{PyDiagnostic, PyFileReport};
use std::path::PathBuf;
use std::sync::Arc;

/// The package's own allocations come from mimalloc, not the process's
/// malloc: in an interpreter that also runs other native code (MaterialX's
/// bindings, numpy...), glibc's heap holds the small blocks those free,
/// and the first large allocation after a burst of them (each document's
/// arenas) pays to consolidate them all, which doubled the time of reading
/// a corpus right after MaterialX freed its documents. The module's
/// Python objects still come from Python's allocator.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// The library of `dirs`, or none for an empty list.
fn library_of(dirs: &[PathBuf]) -> Outcome<Option<Arc<mtlx::Document>>> {
    if dirs.is_empty() { Ok(None) } else { library::load(dirs).map(Some) }
}

/// Reads the document in file `path` against the libraries of
/// `library_dirs` (none when empty), looking up includes also in `search_path`.
#[pyfunction]
fn read_file(
    py: Python<'_>,
    path: PathBuf,
    library_dirs: Vec<PathBuf>,
    search_path: Vec<PathBuf>,
) -> PyResult<PyDocument> {
    let doc = py.detach(|| -> Outcome<mtlx::Document> {
        let library = library_of(&library_dirs)?;
        // Includes may read the library folders, as the command line lets them.
        let options =
            mtlx::ReadOptions::default().with_search_path(search_path).with_include_roots(library_dirs.clone());
        let mut doc = mtlx::read_file(&path, &options)?;
        doc.set_library(library);
        Ok(doc)
    })?;
    Ok(PyDocument::new(doc, false))
}

/// Reads a document from `text` (named `name` in messages).
#[pyfunction]
fn read_string(py: Python<'_>, text: &str, name: &str, library_dirs: Vec<PathBuf>) -> PyResult<PyDocument> {
    let doc = py.detach(|| -> Outcome<mtlx::Document> {
        let library = library_of(&library_dirs)?;
        let mut doc = mtlx::read_str(text, name, &mtlx::ReadOptions::default())?;
        doc.set_library(library);
        Ok(doc)
    })?;
    Ok(PyDocument::new(doc, true))
}

/// Validates every file of `paths` against one load of the libraries, on
/// `jobs` threads (all cores when None), as `mtlx validate` does; reports
/// in the order given.
#[pyfunction]
#[pyo3(signature = (paths, library_dirs, jobs=None, strict=false))]
fn validate_files(
    py: Python<'_>,
    paths: Vec<PathBuf>,
    library_dirs: Vec<PathBuf>,
    jobs: Option<usize>,
    strict: bool,
) -> PyResult<Vec<PyFileReport>> {
    if jobs == Some(0) {
        return Err(Failure::Value("jobs must be at least 1".into()).into());
    }
    let reports = py.detach(|| -> Outcome<Vec<PyFileReport>> {
        let library = library_of(&library_dirs)?;
        // Many files keep every core busy already: a second thread per large
        // file would only take turns with them.
        let options = mtlx::ReadOptions::default().with_parallel(paths.len() == 1);
        let check = |path: &PathBuf| {
            let diagnostics = match mtlx::read_file(path, &options) {
                Ok(mut doc) => {
                    doc.set_library(library.clone());
                    mtlx::validate(&doc).iter().map(PyDiagnostic::from_library).collect()
                }
                Err(e) => vec![PyDiagnostic::unreadable(&e)],
            };
            let ok = if strict { diagnostics.is_empty() } else { !diagnostics.iter().any(PyDiagnostic::is_error) };
            PyFileReport { file: path.display().to_string(), ok, diagnostics }
        };
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs.unwrap_or(0))
            .build()
            .map_err(|e| Failure::Io(std::io::Error::other(e)))?;
        Ok(pool.install(|| paths.par_iter().map(check).collect()))
    })?;
    Ok(reports)
}

/// The folders searched for the standard libraries when none is given, as
/// the command line searches them: `$MTLX_LIBRARY_PATH`, else
/// `$XDG_DATA_HOME/mtlx/libraries` (`~/.local/share/mtlx/libraries`), where
/// the set-up script installs them. Some may not exist.
#[pyfunction]
fn default_library_dirs() -> Vec<PathBuf> {
    mtlx::library::default_library_dirs()
}

/// Forgets the data libraries loaded so far: the next read loads them again.
#[pyfunction]
fn clear_library_cache() {
    library::clear();
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_function(wrap_pyfunction!(read_file, m)?)?;
    m.add_function(wrap_pyfunction!(read_string, m)?)?;
    m.add_function(wrap_pyfunction!(validate_files, m)?)?;
    m.add_function(wrap_pyfunction!(default_library_dirs, m)?)?;
    m.add_function(wrap_pyfunction!(clear_library_cache, m)?)?;
    m.add_class::<PyDocument>()?;
    m.add_class::<element::PyElement>()?;
    m.add_class::<element::Attributes>()?;
    m.add_class::<graph::PyGraph>()?;
    m.add_class::<reports::PyDiagnostic>()?;
    m.add_class::<reports::PyFileReport>()?;
    m.add_class::<reports::PyShaderGraph>()?;
    m.add("ReadError", py.get_type::<errors::ReadError>())?;
    m.add("EditError", py.get_type::<errors::EditError>())?;
    m.add("TraverseError", py.get_type::<errors::TraverseError>())?;
    m.add("ShaderGraphError", py.get_type::<errors::ShaderGraphError>())?;
    m.add("ConnectionError", py.get_type::<errors::ConnectionError>())?;
    m.add("StaleElementError", py.get_type::<errors::StaleElementError>())?;
    m.add("ForeignElementError", py.get_type::<errors::ForeignElementError>())?;
    m.add("MATERIALX_VERSION", "1.39")?;
    Ok(())
}
