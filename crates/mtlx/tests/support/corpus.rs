//! Where the conformance corpus and the standard libraries are, and the
//! corpus's `.mtlx` files. Small, and using nothing but `mtlx` itself, so
//! that the benches and the CLI tests can include it with `#[path]`.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The corpus folder: `$MTLX_CORPUS`, else `../shared/corpus` beside the
/// repository, when it holds the MaterialX 1.39.5 corpus.
pub fn locate() -> Option<PathBuf> {
    let candidate = candidate();
    candidate.join("materialx-1.39.5").is_dir().then_some(candidate)
}

/// The corpus for a test: as [`locate`], but `None` only after a loud note,
/// and a failure under CI.
pub fn corpus() -> Option<PathBuf> {
    let found = locate();
    if found.is_none() {
        let candidate = candidate();
        if std::env::var_os("CI").is_some() {
            panic!("the conformance corpus is missing at {} (set MTLX_CORPUS)", candidate.display());
        }
        note_skipped(&format!(
            "SKIPPED: conformance tests: no corpus at {} (set MTLX_CORPUS; the README says how to make one)",
            candidate.display()
        ));
    }
    found
}

/// The standard data libraries for a test that needs them but is no
/// conformance test: the corpus's MaterialX 1.39.5 libraries when the corpus
/// is there, else those `scripts/setup` installed where `mtlx` finds them by
/// default. `None` only after a loud note (and a failure under CI, which
/// always has the corpus), so a newcomer sees what was skipped and why.
pub fn standard_libraries() -> Option<PathBuf> {
    if let Some(corpus) = locate() {
        return Some(corpus.join("materialx-1.39.5/libraries"));
    }
    let installed = mtlx::library::default_library_dirs().into_iter().find(|d| d.join("stdlib").is_dir());
    if installed.is_none() {
        if std::env::var_os("CI").is_some() {
            panic!("no standard libraries: neither the corpus nor an installed copy was found");
        }
        note_skipped("SKIPPED: tests that need the standard libraries: none installed (run scripts/setup)");
    }
    installed
}

/// Says once per test binary, on the terminal, why tests skipped. Written
/// to stderr itself rather than through `eprintln!`, which the test harness
/// captures and shows only for failing tests, so a newcomer sees the note.
fn note_skipped(note: &str) {
    use std::io::Write;
    static SAID: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());
    let mut said = SAID.lock().unwrap_or_else(|e| e.into_inner());
    if !said.iter().any(|s| s == note) {
        said.push(note.to_owned());
        let _ = writeln!(std::io::stderr(), "{note}");
    }
}

fn candidate() -> PathBuf {
    std::env::var_os("MTLX_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus"))
}

/// Every `.mtlx` file under `dir`, sorted.
pub fn mtlx_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut pending = vec![dir.to_path_buf()];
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

/// Every corpus document (`resources/**/*.mtlx`), sorted.
pub fn corpus_documents(corpus: &Path) -> Vec<PathBuf> {
    mtlx_files(&corpus.join("materialx-1.39.5/resources"))
}

/// The golden answers MaterialX 1.39.5 gives for corpus document `doc`.
pub fn golden(corpus: &Path, doc: &Path) -> serde_json::Value {
    let relative = doc.strip_prefix(corpus.join("materialx-1.39.5")).expect("a corpus document");
    let path = corpus.join("golden").join(relative).with_extension("json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).expect("golden JSON")
}
