//! Writing results: standard output, or a file replaced atomically.

use std::io::Write;
use std::path::Path;

/// Writes `text` to `path` atomically (see [`write_atomically_with`]).
pub fn write_atomically(path: &Path, text: &str) -> std::io::Result<()> {
    write_atomically_with(path, |file| file.write_all(text.as_bytes()))
}

/// Writes to `path` through a temporary file in the same folder, filled by
/// `fill`, and a rename, so the target is either untouched or complete.
/// Writing over the input file is therefore safe. The new file keeps the
/// permissions of the file it replaces; a new one gets the usual `0666`
/// less the umask (a temporary file's own `0600` would hide the result from
/// everyone else).
///
/// The file is not synced to disk before the rename: atomicity is what
/// readers and a failed run need, and waiting for the disk on every write
/// of a large result can cost more than the work. Surviving a power cut is
/// left to the file system, as MaterialX's own writing leaves it (ext4 and
/// XFS flush a file that replaces another by rename).
pub fn write_atomically_with(
    path: &Path,
    fill: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>,
) -> std::io::Result<()> {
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

/// Writes `doc` to `-o OUT` (atomically) if given, else to standard
/// output. Into a file, the text is made on this thread and written on
/// another, a piece at a time, so making and writing a large document
/// overlap instead of following each other.
pub fn emit_document(output: Option<&Path>, doc: &mtlx::Document, options: &mtlx::WriteOptions) -> std::io::Result<()> {
    let Some(path) = output else {
        return mtlx::write_to(doc, options, std::io::stdout().lock());
    };
    write_atomically_with(path, |file| {
        let threaded = std::thread::scope(|scope| {
            let (send, receive) = std::sync::mpsc::sync_channel::<Vec<u8>>(4);
            let target = &mut *file;
            let writer = std::thread::Builder::new().spawn_scoped(scope, move || -> std::io::Result<()> {
                for piece in receive {
                    target.write_all(&piece)?;
                }
                Ok(())
            });
            let writer = writer.ok()?;
            let made = mtlx::write_to(doc, options, Pieces(send));
            // The writer's own error, if it stopped, says more than the
            // closed channel the maker then met.
            let written = writer.join().unwrap_or_else(|_| Err(std::io::Error::other("the writing thread failed")));
            Some(written.and(made))
        });
        // No thread to be had: this thread writes too.
        threaded.unwrap_or_else(|| mtlx::write_to(doc, options, file))
    })
}

/// Hands each piece of text to the writing thread.
struct Pieces(std::sync::mpsc::SyncSender<Vec<u8>>);

impl Write for Pieces {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.send(buf.to_vec()).map_err(|_| std::io::Error::from(std::io::ErrorKind::BrokenPipe))?;
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Writes `text` to standard output.
pub fn print(text: &str) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()
}

/// Writes the document text to `-o OUT` if given, else to standard output.
pub fn emit(output: Option<&Path>, text: &str) -> std::io::Result<()> {
    match output {
        Some(path) => write_atomically(path, text),
        None => print(text),
    }
}

/// Writes `value` as pretty JSON and a newline to standard output.
pub fn print_json(value: &serde_json::Value) -> std::io::Result<()> {
    let mut text = serde_json::to_string_pretty(value).map_err(std::io::Error::other)?;
    text.push('\n');
    print(&text)
}
