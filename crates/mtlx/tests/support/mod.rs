//! Shared test helpers: finding the conformance corpus and the standard
//! libraries, and reading documents against them.

#![allow(dead_code)]

pub mod corpus;
pub mod materialx;
pub mod signature;

pub use corpus::corpus;

use mtlx::{Document, ReadOptions};
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

/// The repository root.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The corpus's MaterialX 1.39.5 data libraries.
pub fn corpus_libraries() -> Option<PathBuf> {
    corpus().map(|c| c.join("materialx-1.39.5/libraries"))
}

/// The standard libraries (the corpus's, else the installed ones: see
/// [`corpus::standard_libraries`]), loaded once per test binary.
pub fn standard_library() -> Option<Arc<Document>> {
    static LIBRARY: OnceLock<Option<Arc<Document>>> = OnceLock::new();
    LIBRARY
        .get_or_init(|| {
            let dir = corpus::standard_libraries()?;
            Some(mtlx::library::load_shared(&[dir]).expect("the standard libraries read"))
        })
        .clone()
}

/// Every corpus document (`resources/**/*.mtlx`), sorted.
pub fn corpus_documents() -> Vec<PathBuf> {
    corpus().map_or_else(Vec::new, |c| corpus::corpus_documents(&c))
}

/// The golden answers MaterialX 1.39.5 gives for corpus document `doc`.
pub fn golden(doc: &Path) -> serde_json::Value {
    corpus::golden(&corpus().expect("corpus"), doc)
}

/// The path of a corpus document relative to `resources/`, for messages.
pub fn short(doc: &Path) -> String {
    let s = doc.to_string_lossy();
    s.split("resources/").nth(1).unwrap_or(&s).to_owned()
}

/// Reads a document with the standard library attached.
pub fn read_with_library(path: &Path) -> Document {
    let mut doc = mtlx::read_file(path, &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    doc.set_library(standard_library());
    doc
}

/// Reads a document from text with the standard library attached.
pub fn parse_with_library(text: &str) -> Document {
    let mut doc = mtlx::read_str(text, "fixture.mtlx", &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    doc.set_library(standard_library());
    doc
}
