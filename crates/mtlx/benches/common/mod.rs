//! What the benches share: finding the conformance corpus and its files.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The corpus: `$MTLX_CORPUS`, else `../shared/corpus` beside the repository.
pub fn corpus() -> Option<PathBuf> {
    let dir = std::env::var_os("MTLX_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus"));
    dir.join("materialx-1.39.5").is_dir().then_some(dir)
}

/// Every `.mtlx` file under `dir`, sorted.
pub fn mtlx_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(d) = pending.pop() {
        for entry in std::fs::read_dir(&d).into_iter().flatten().flatten() {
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
