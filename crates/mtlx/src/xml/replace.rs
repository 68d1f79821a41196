//! Replacing a file atomically: what `-o` promises, and what writing a
//! document to a path does from every front end.

use std::io;
use std::path::Path;

/// Replaces (or creates) `path` with what `fill` writes: through a
/// temporary file in the same folder and a rename, so the target is either
/// untouched or complete, and writing over the file a document was read from
/// is safe. The new file keeps the permissions of the file it replaces; a
/// new one gets the usual `0666` less the umask, not a temporary file's
/// private `0600`.
///
/// The file is not synced to disk before the rename: atomicity is what
/// readers and a failed run need, and waiting for the disk on every write
/// of a large result can cost more than the work. Surviving a power cut is
/// left to the file system, as MaterialX's own writing leaves it (ext4 and
/// XFS flush a file that replaces another by rename).
pub fn replace_file(path: &Path, fill: impl FnOnce(&mut std::fs::File) -> io::Result<()>) -> io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".mtlx-").suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(path).map_or(0o666, |m| m.permissions().mode() & 0o7777);
        builder.permissions(std::fs::Permissions::from_mode(mode));
    }
    let mut tmp = builder.tempfile_in(dir)?;
    fill(tmp.as_file_mut())?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn a_failed_fill_leaves_the_target_and_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.mtlx");
        std::fs::write(&target, "before").unwrap();
        let failed = replace_file(&target, |f| {
            f.write_all(b"half")?;
            Err(io::Error::other("stopped"))
        });
        assert!(failed.is_err());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "before");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "the temporary file is gone");
        replace_file(&target, |f| f.write_all(b"after")).unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "after");
    }
}
