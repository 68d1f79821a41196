//! Writing results: standard output, or a file replaced atomically.

use std::io::Write;
use std::path::Path;

/// Writes `text` to `path` atomically (see [`mtlx::replace_file`]).
pub fn write_atomically(path: &Path, text: &str) -> std::io::Result<()> {
    mtlx::replace_file(path, |file| file.write_all(text.as_bytes()))
}

/// Writes `doc` to `-o OUT` (atomically) if given, else to standard
/// output. Into a file, the text is made on this thread and written on
/// another, a piece at a time, so making and writing a large document
/// overlap instead of following each other.
pub fn emit_document(output: Option<&Path>, doc: &mtlx::Document, options: &mtlx::WriteOptions) -> std::io::Result<()> {
    let Some(path) = output else {
        return mtlx::write_to(doc, options, std::io::stdout().lock());
    };
    mtlx::replace_file(path, |file| {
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
