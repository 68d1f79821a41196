//! Data libraries: the standard definitions (`stdlib`, `pbrlib`, `bxdf`...)
//! that documents are read against.
//!
//! [`load_libraries`] reads every `.mtlx` file under one or more library
//! folders into one [`Document`], as MaterialX's `loadLibraries` does:
//! each file is read as a document of its own, then its top-level elements
//! are imported (first one of a name wins; the file root's `colorspace`,
//! `fileprefix`, `geomprefix` and `namespace` pass to each imported element
//! that lacks its own; a `namespace` qualifies the imported name as
//! `ns:name`). Files are taken in the order of [`library_files`]. The library is then attached
//! to documents with [`Document::set_library`], held apart from them.

use crate::document::{Document, ElementId, Position};
use crate::xml::{ReadError, ReadOptions, read_file};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The environment variable naming the default library folders
/// (separated like `PATH`).
pub const LIBRARY_PATH_VAR: &str = "MTLX_LIBRARY_PATH";

/// The data-library folders to use: `given` (as `--library` gives them,
/// replacing the defaults), else [`default_library_dirs`].
pub fn dirs_or_default(given: &[PathBuf]) -> Vec<PathBuf> {
    if given.is_empty() { default_library_dirs() } else { given.to_vec() }
}

/// The folders searched for the standard libraries when none is given:
/// `$MTLX_LIBRARY_PATH` if set, else `$XDG_DATA_HOME/mtlx/libraries`
/// (`~/.local/share/mtlx/libraries`), where the set-up script installs
/// MaterialX's own.
pub fn default_library_dirs() -> Vec<PathBuf> {
    if let Some(v) = std::env::var_os(LIBRARY_PATH_VAR) {
        let dirs: Vec<PathBuf> = std::env::split_paths(&v).filter(|p| !p.as_os_str().is_empty()).collect();
        if !dirs.is_empty() {
            return dirs;
        }
    }
    let data_home = std::env::var_os("XDG_DATA_HOME")
        .map(PathBuf::from)
        .filter(|p| p.is_absolute())
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/share")));
    data_home.map(|d| vec![d.join("mtlx").join("libraries")]).unwrap_or_default()
}

/// Every `.mtlx` file under `dir`, in MaterialX's order: a folder's own files
/// before those of its subfolders (as `FilePath::getSubDirectories` lists
/// folders, parent first), names sorted within each folder so the result
/// does not depend on the file system. The order matters: where two
/// implementations serve one nodedef, the first one read is the one
/// MaterialX picks for an untargeted look-up (`stdlib_ng.mtlx` before
/// `genglsl/`).
pub fn library_files(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(d) = pending.pop() {
        let mut here = Vec::new();
        let mut subdirs = Vec::new();
        for entry in std::fs::read_dir(&d)? {
            let path = entry?.path();
            if path.is_dir() {
                subdirs.push(path);
            } else if path.extension().is_some_and(|e| e == "mtlx") {
                here.push(path);
            }
        }
        here.sort();
        files.extend(here);
        // Pushed in reverse so the stack yields subfolders in sorted order.
        subdirs.sort_by(|a, b| b.cmp(a));
        pending.extend(subdirs);
    }
    Ok(files)
}

/// Reads every library file under each of `dirs` into one library document.
pub fn load_libraries(dirs: &[PathBuf]) -> Result<Document, ReadError> {
    let mut library = Document::new();
    for dir in dirs {
        let files = library_files(dir).map_err(|source| ReadError::Io { path: dir.clone(), source })?;
        for file in files {
            let part = read_file(&file, &ReadOptions::default())?;
            import_library(&mut library, &part);
        }
    }
    library.set_attribute(ElementId::ROOT, "version", "1.39").ok();
    Ok(library)
}

/// Loads the libraries of `dirs` into a shared handle, ready for
/// [`Document::set_library`]. The library never changes once shared, so
/// the tables documents read of it (its name and definition indexes, its
/// typedefs) are built here, once.
pub fn load_shared(dirs: &[PathBuf]) -> Result<Arc<Document>, ReadError> {
    let library = load_libraries(dirs)?;
    library.build_shared_tables();
    Ok(Arc::new(library))
}

const INHERITED: [&str; 4] = ["fileprefix", "geomprefix", "colorspace", "namespace"];

/// Imports the top-level elements of `part` into `library`, as MaterialX's
/// `Document::importLibrary`.
pub fn import_library(library: &mut Document, part: &Document) {
    let root_attrs: Vec<(String, String)> = INHERITED
        .iter()
        .filter_map(|k| part.attribute(ElementId::ROOT, k).map(|v| ((*k).to_owned(), v.to_owned())))
        .collect();
    for child in part.children(ElementId::ROOT).collect::<Vec<_>>() {
        let name = part.name(child);
        let namespace = part.attribute(child, "namespace").or_else(|| part.attribute(ElementId::ROOT, "namespace"));
        let qualified = match namespace {
            Some(ns) if !ns.is_empty() => format!("{ns}:{name}"),
            _ => name.to_owned(),
        };
        if library.child(ElementId::ROOT, &qualified).is_some() {
            continue;
        }
        let Ok(copy) = library.copy_from_keeping_origin(part, child, ElementId::ROOT, &qualified, Position::Last)
        else {
            continue;
        };
        for (k, v) in &root_attrs {
            if library.attribute(copy, k).is_none() {
                library.set_attribute(copy, k, v).ok();
            }
        }
    }
}
