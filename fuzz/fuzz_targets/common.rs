//! What the targets share: the standard libraries, loaded once, so that
//! definitions take part (from `$MTLX_LIBRARY_PATH` or the set-up script's
//! folder; without them documents are checked on their own).

use mtlx::{Document, ReadOptions, read_bytes};
use std::path::Path;
use std::sync::{Arc, OnceLock};

pub fn library() -> Option<Arc<Document>> {
    static LIBRARY: OnceLock<Option<Arc<Document>>> = OnceLock::new();
    LIBRARY
        .get_or_init(|| {
            let dirs: Vec<_> = mtlx::library::default_library_dirs().into_iter().filter(|d| d.is_dir()).collect();
            if dirs.is_empty() { None } else { mtlx::library::load_shared(&dirs).ok() }
        })
        .clone()
}

/// The fuzz input read as a document with the libraries attached.
pub fn document(data: &[u8]) -> Option<Document> {
    let options = ReadOptions { max_file_size: 1 << 20, ..ReadOptions::default() };
    let mut doc = read_bytes(data.to_vec(), Path::new("fuzz.mtlx"), &options).ok()?;
    doc.set_library(library());
    Some(doc)
}
