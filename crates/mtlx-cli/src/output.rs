//! Writing results: standard output, or a file replaced atomically.

use std::io::Write;
use std::path::Path;

/// Writes `text` to `path` through a temporary file in the same folder and
/// a rename, so the target is either untouched or complete. Writing over the
/// input file is therefore safe.
///
/// The file is not synced to disk before the rename: atomicity is what
/// readers and a failed run need, and waiting for the disk cost more than
/// all the work (8 MB written: about 0.3 s of a 0.5 s flatten). Surviving
/// a power cut is left to the file system, as MaterialX's own writing
/// leaves it (ext4 and XFS flush a file that replaces another by rename).
pub fn write_atomically(path: &Path, text: &str) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::Builder::new().prefix(".mtlx-").suffix(".tmp").tempfile_in(dir)?;
    tmp.write_all(text.as_bytes())?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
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
