//! Shared test helpers: finding the conformance corpus and the standard
//! libraries, and reading documents against them.

#![allow(dead_code)]

pub mod signature;

use mtlx::{Document, ReadOptions};
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

/// The repository root.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The conformance corpus: `$MTLX_CORPUS`, else `../shared/corpus` beside
/// the repository. `None` (after a loud note) when neither exists, except
/// under CI, where a missing corpus is a failure.
pub fn corpus() -> Option<PathBuf> {
    let candidate =
        std::env::var_os("MTLX_CORPUS").map(PathBuf::from).unwrap_or_else(|| repo_root().join("../shared/corpus"));
    if candidate.join("materialx-1.39.5").is_dir() {
        return Some(candidate);
    }
    if std::env::var_os("CI").is_some() {
        panic!("the conformance corpus is missing at {} (set MTLX_CORPUS)", candidate.display());
    }
    eprintln!("SKIPPED: conformance corpus not found at {} (set MTLX_CORPUS to run these tests)", candidate.display());
    None
}

/// The corpus's MaterialX 1.39.5 data libraries.
pub fn corpus_libraries() -> Option<PathBuf> {
    corpus().map(|c| c.join("materialx-1.39.5/libraries"))
}

/// The standard libraries, loaded once per test binary.
pub fn standard_library() -> Option<Arc<Document>> {
    static LIBRARY: OnceLock<Option<Arc<Document>>> = OnceLock::new();
    LIBRARY
        .get_or_init(|| {
            let dir = corpus_libraries()?;
            Some(mtlx::library::load_shared(&[dir]).expect("the standard libraries read"))
        })
        .clone()
}

/// Every corpus document (`resources/**/*.mtlx`), sorted.
pub fn corpus_documents() -> Vec<PathBuf> {
    let Some(corpus) = corpus() else { return Vec::new() };
    let mut out = Vec::new();
    let mut pending = vec![corpus.join("materialx-1.39.5/resources")];
    while let Some(dir) = pending.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|e| e == "mtlx") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// The golden answers MaterialX 1.39.5 gives for corpus document `doc`.
pub fn golden(doc: &Path) -> serde_json::Value {
    let corpus = corpus().expect("corpus");
    let resources = corpus.join("materialx-1.39.5");
    let relative = doc.strip_prefix(&resources).expect("a corpus document");
    let path = corpus.join("golden").join(relative).with_extension("json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).expect("golden JSON")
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
