//! Which file an `xi:include` reads, whether it may, and whether it has
//! been read already.
//!
//! An href is looked up beside the including file, then in each folder of
//! [`ReadOptions::search_path`], as MaterialX looks it up. What it may
//! reach: files inside the folder of the top-level document (at any depth),
//! inside a search-path folder or inside one of
//! [`ReadOptions::include_roots`]; anything else (an absolute path
//! elsewhere, `..` climbing above all of them, a symbolic link leading out)
//! is refused unless [`ReadOptions::allow_outside_includes`]. A candidate
//! that climbs out is refused on its spelling, before the file system is
//! asked about it, so a document cannot probe which files exist elsewhere;
//! the file found is checked again once its symbolic links are resolved.
//!
//! Files are told apart by their canonical paths, so `d.mtlx` and
//! `./sub/../d.mtlx` are one file. Each is read once per document:
//! MaterialX imports every include into the document and skips each
//! element whose name is taken already, so a file reached a second time
//! (a diamond, or two spellings) brings nothing new. A file met again while
//! it is still being read is a cycle.

use super::read::ReadOptions;
use rustc_hash::FxHashSet;
use std::path::{Component, Path, PathBuf};

/// The includes of one document as it is read.
#[derive(Default)]
pub(super) struct Includes {
    /// The files being read, outermost first (the document itself first),
    /// by canonical path: for cycles and the include depth.
    chain: Vec<PathBuf>,
    /// Every file read so far, by canonical path.
    read: FxHashSet<PathBuf>,
    /// The folders includes may reach, canonical.
    roots: Vec<PathBuf>,
    /// The top-level document's folder, as given: for messages.
    top_folder: PathBuf,
}

/// The file an href names.
pub(super) struct Found {
    /// As reached (the including file's folder or a search-path folder
    /// joined with the href): the name the file is known by in messages.
    pub(super) path: PathBuf,
    /// Its canonical path, which tells files apart.
    key: PathBuf,
}

/// Why an href names no file that may be read.
pub(super) enum Unreachable {
    /// Every place it could be is outside the folders includes may reach.
    Outside,
    /// It is nowhere includes may reach.
    NotFound,
}

/// What to do with a file found for an include.
pub(super) enum Visit {
    /// Read it: the first time it is met.
    Read,
    /// Skip it: it was read already, and brings nothing new.
    ReadAlready,
    /// It is being read: the chain of files, ending with it again.
    Cycle(Vec<PathBuf>),
}

impl Includes {
    /// Starts the bookkeeping when the document's first include is met (a
    /// document without includes never pays for it): the document itself,
    /// read from `document`, is the first file of the chain.
    pub(super) fn start(&mut self, document: &Path, options: &ReadOptions) {
        if !self.chain.is_empty() {
            return;
        }
        let key = canonical(document);
        self.read.insert(key.clone());
        self.chain.push(key);
        self.top_folder = or_current(folder_of(document)).to_path_buf();
        if !options.allow_outside_includes {
            let folders = std::iter::once(self.top_folder.as_path())
                .chain(options.search_path.iter().map(PathBuf::as_path))
                .chain(options.include_roots.iter().map(PathBuf::as_path));
            self.roots = folders.map(|folder| absolute(or_current(folder))).collect();
        }
    }

    /// How many files are being read, the document included.
    pub(super) fn depth(&self) -> usize {
        self.chain.len()
    }

    /// The top-level document's folder, as given.
    pub(super) fn top_folder(&self) -> &Path {
        &self.top_folder
    }

    /// The file `href`, included by the file at `including`, names.
    pub(super) fn locate(&self, href: &str, including: &Path, options: &ReadOptions) -> Result<Found, Unreachable> {
        let href = Path::new(href);
        let beside = folder_of(including);
        let folders = std::iter::once(beside).chain(options.search_path.iter().map(PathBuf::as_path));
        let mut outside = false;
        for folder in folders {
            let spelled = lexical(&absolute(or_current(folder)).join(href));
            if !options.allow_outside_includes && !self.may_reach(&spelled) {
                outside = true;
                continue;
            }
            let path = folder.join(href);
            if !path.is_file() {
                continue;
            }
            let key = canonical(&path);
            if !options.allow_outside_includes && !self.may_reach(&key) {
                return Err(Unreachable::Outside);
            }
            return Ok(Found { path, key });
        }
        Err(if outside { Unreachable::Outside } else { Unreachable::NotFound })
    }

    /// Whether `found` is to be read, skipped or reported as a cycle.
    pub(super) fn visit(&self, found: &Found) -> Visit {
        if let Some(at) = self.chain.iter().position(|p| *p == found.key) {
            let mut cycle = self.chain[at..].to_vec();
            cycle.push(found.key.clone());
            return Visit::Cycle(cycle);
        }
        if self.read.contains(&found.key) { Visit::ReadAlready } else { Visit::Read }
    }

    /// `found` is being read.
    pub(super) fn enter(&mut self, found: &Found) {
        self.read.insert(found.key.clone());
        self.chain.push(found.key.clone());
    }

    /// The file last entered has been read.
    pub(super) fn leave(&mut self) {
        self.chain.pop();
    }

    fn may_reach(&self, path: &Path) -> bool {
        self.roots.iter().any(|root| path.starts_with(root))
    }
}

/// The folder of the file at `path` (empty for a bare file name, so that
/// what is joined to it reads as written).
fn folder_of(path: &Path) -> &Path {
    path.parent().unwrap_or(Path::new(""))
}

/// `folder`, or `.` for the empty path, which names no folder of its own.
fn or_current(folder: &Path) -> &Path {
    if folder.as_os_str().is_empty() { Path::new(".") } else { folder }
}

/// `path` with its symbolic links, `.` and `..` resolved; as it stands if
/// it does not exist.
fn canonical(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

/// The folder `path`, canonical; made absolute and resolved on its spelling
/// alone when it does not exist.
fn absolute(path: &Path) -> PathBuf {
    std::fs::canonicalize(path)
        .unwrap_or_else(|_| lexical(&std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())))
}

/// `path` with `.` dropped and each `..` taking away the component before
/// it, on the spelling alone (`..` at the root stays at the root).
fn lexical(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for component in path.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir => match out.components().next_back() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                Some(Component::RootDir | Component::Prefix(_)) => {}
                _ => out.push(component),
            },
            other => out.push(other),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lexical_resolves_dots_on_the_spelling() {
        assert_eq!(lexical(Path::new("/a/b/./c/../d.mtlx")), Path::new("/a/b/d.mtlx"));
        assert_eq!(lexical(Path::new("/a/../../d.mtlx")), Path::new("/d.mtlx"));
        assert_eq!(lexical(Path::new("a/../../../d.mtlx")), Path::new("../../d.mtlx"));
    }

    #[test]
    fn a_bare_file_name_is_in_the_current_folder() {
        assert_eq!(or_current(folder_of(Path::new("doc.mtlx"))), Path::new("."));
        assert_eq!(folder_of(Path::new("doc.mtlx")).join("d.mtlx"), Path::new("d.mtlx"));
        assert_eq!(or_current(folder_of(Path::new("sub/doc.mtlx"))), Path::new("sub"));
    }
}
