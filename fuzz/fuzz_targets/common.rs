//! What the targets share: the standard libraries, loaded once, so that
//! definitions take part (from `$MTLX_LIBRARY_PATH` or the set-up script's
//! folder; without them documents are checked on their own), and the
//! options every target reads with, and the mutator they all install.

use mtlx::{Document, ReadOptions, read_bytes};
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

fn library_dirs() -> &'static [PathBuf] {
    static DIRS: OnceLock<Vec<PathBuf>> = OnceLock::new();
    DIRS.get_or_init(|| mtlx::library::default_library_dirs().into_iter().filter(|d| d.is_dir()).collect())
}

pub fn library() -> Option<Arc<Document>> {
    static LIBRARY: OnceLock<Option<Arc<Document>>> = OnceLock::new();
    LIBRARY
        .get_or_init(|| {
            let dirs = library_dirs();
            if dirs.is_empty() { None } else { mtlx::library::load_shared(dirs).ok() }
        })
        .clone()
}

/// Inputs up to 1 MiB; an `xi:include` not found beside the input is looked
/// for in the library folders (so that includes of library files resolve).
pub fn read_options() -> ReadOptions {
    ReadOptions::default().with_max_file_size(1 << 20, search_path: library_dirs().to_vec(), ..ReadOptions::default())
}

/// The fuzz input read as a document with the libraries attached.
pub fn document(data: &[u8]) -> Option<Document> {
    let mut doc = read_bytes(data.to_vec(), Path::new("fuzz.mtlx"), &read_options()).ok()?;
    doc.set_library(library());
    Some(doc)
}

/// Installs the structure-aware mutator of `structure.rs` when built with
/// `--features structured`, so that libFuzzer mutates documents, not bytes;
/// without the feature it expands to nothing and libFuzzer's own byte
/// mutations apply. Every target invokes it once, at the top level.
macro_rules! structured_mutator {
    () => {
        #[cfg(feature = "structured")]
        mod structure;
        #[cfg(feature = "structured")]
        libfuzzer_sys::fuzz_mutator!(|data: &mut [u8], size: usize, max_size: usize, seed: u32| {
            structure::mutate(data, size, max_size, seed)
        });
    };
}
pub(crate) use structured_mutator;
