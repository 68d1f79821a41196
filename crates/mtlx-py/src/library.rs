//! Data libraries for Python: loaded once per set of folders and shared by
//! every document read against them, as the command line shares one load
//! across a batch.

use crate::errors::{Failure, Outcome};
use mtlx::Document;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// Libraries loaded so far, by their folders (a handful at most: one per
/// distinct `library=` list a program uses).
static LOADED: Mutex<Vec<(Vec<PathBuf>, Arc<Document>)>> = Mutex::new(Vec::new());

/// The library of `dirs`, from the cache or loaded now. Every folder must
/// exist when it is loaded: the caller has already picked the defaults
/// that do. (Once loaded, a library is used as it was read, as
/// [`clear`] says, so the folders are not looked at again: each read of a
/// corpus would otherwise ask the file system about them.)
pub fn load(dirs: &[PathBuf]) -> Outcome<Arc<Document>> {
    if let Some(found) = cache().iter().find(|(key, _)| key.as_slice() == dirs).map(|(_, lib)| lib.clone()) {
        return Ok(found);
    }
    let missing: Vec<String> = dirs.iter().filter(|d| !d.is_dir()).map(|d| d.display().to_string()).collect();
    if !missing.is_empty() {
        return Err(Failure::Library(format!("library folder not found: {}", missing.join(", "))));
    }
    // Loaded without the cache's lock held: another thread may load the
    // same folders at once, and the first one stored wins.
    let library = mtlx::library::load_shared(dirs)?;
    let mut cache = cache();
    if let Some((_, lib)) = cache.iter().find(|(key, _)| key.as_slice() == dirs) {
        return Ok(lib.clone());
    }
    cache.push((dirs.to_vec(), library.clone()));
    Ok(library)
}

/// Forgets every library loaded, so that the next read loads its folders
/// again (after the files in them changed).
pub fn clear() {
    cache().clear();
}

fn cache() -> std::sync::MutexGuard<'static, Vec<(Vec<PathBuf>, Arc<Document>)>> {
    LOADED.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}
