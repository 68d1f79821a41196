//! A second thread for large files: reading the file in two halves at
//! once, and scanning its markup ahead of the thread that builds the
//! document from it.
//!
//! Scanning is about two fifths of reading a large document, and the two
//! halves need nothing of each other but the tokens, in order: the scanner
//! fills batches of tokens (with their attributes) and sends them over a
//! bounded channel; the builder takes them in turn and sends each emptied
//! batch back, so that the same few buffers go round and reading allocates
//! no more than a few batches (a few megabytes at most), whatever the size
//! of the file.
//!
//! The builder meets tokens in the order one thread would, and stops at
//! the first error in that order: a [`Declined`] from the scanner reaches
//! it only after every token before it, as it would have. When the builder
//! stops first, its receiver goes, and the scanner's next send fails and
//! ends it.

use super::scan::{Attribute, Declined, Scanner, Token};
use std::path::Path;
use std::sync::mpsc;

/// Tokens in the first batch, which the builder waits for; each batch
/// after holds twice as many, up to [`BATCH_MOST`].
const BATCH_FIRST: usize = 1024;
/// Tokens in a batch at most. The scanner is the faster of the two, so it
/// fills the channel and waits; every batch the builder takes then wakes
/// it, at the cost of a system call to the builder: at a thousand tokens
/// a batch, that was a twentieth of reading 100 000 nodes.
const BATCH_MOST: usize = 16 * 1024;
/// Batches the scanner may have sent and the builder not yet taken.
const IN_FLIGHT: usize = 2;
/// Files from this size on get a second thread: below, starting one would
/// cost more than it saves (it takes tens of microseconds; a megabyte
/// takes a millisecond and a half to read).
pub(super) const PARALLEL_FROM: usize = 1 << 20;

/// Tokens in scanning order, each with the end of its attributes in
/// `attrs` (a start tag's are those since the previous token's end).
struct Batch<'s> {
    tokens: Vec<(Token<'s>, u32)>,
    attrs: Vec<Attribute>,
    /// How scanning ended after these tokens, if it did: at the end of the
    /// text, or declined.
    end: Option<Result<(), Declined>>,
}

impl Batch<'_> {
    fn new(tokens: usize) -> Self {
        Batch { tokens: Vec::with_capacity(tokens), attrs: Vec::with_capacity(tokens * 2), end: None }
    }
}

/// Scans with `scanner` on a second thread, and calls `build` on this one
/// for every token up to the end of the text, in order, with the
/// attributes of start tags (empty for the others). Returns the first
/// error of `build`, or the scanner's [`Declined`], whichever comes first
/// in token order; `None`, having built nothing, if the system would not
/// start a thread (the caller then scans on this one).
pub(super) fn scan_ahead<'s, E: From<Declined>>(
    mut scanner: Scanner<'s>,
    mut build: impl FnMut(Token<'s>, &[Attribute]) -> Result<(), E>,
) -> Option<Result<(), E>> {
    let (full_tx, full_rx) = mpsc::sync_channel::<Batch<'s>>(IN_FLIGHT);
    let (empty_tx, empty_rx) = mpsc::channel::<Batch<'s>>();
    std::thread::scope(|scope| {
        let started = std::thread::Builder::new().spawn_scoped(scope, move || {
            let mut attrs = Vec::new();
            let mut size = BATCH_FIRST;
            loop {
                let mut batch = empty_rx.try_recv().unwrap_or_else(|_| Batch::new(size));
                let end = loop {
                    if batch.tokens.len() == size {
                        break None;
                    }
                    match scanner.next(&mut attrs) {
                        Ok(Token::Eof) => break Some(Ok(())),
                        Ok(token) => {
                            if matches!(token, Token::Start { .. }) {
                                batch.attrs.extend_from_slice(&attrs);
                            }
                            let end = batch.attrs.len() as u32;
                            batch.tokens.push((token, end));
                        }
                        Err(declined) => break Some(Err(declined)),
                    }
                };
                size = (size * 2).min(BATCH_MOST);
                let last = end.is_some();
                batch.end = end;
                // A failed send: the builder stopped, and wants no more.
                if full_tx.send(batch).is_err() || last {
                    return;
                }
            }
        });
        if started.is_err() {
            return None;
        }
        // The builder's side: `full_rx` goes when this returns, which ends
        // a scanner still running.
        let full_rx = full_rx;
        let mut built = || {
            for mut batch in full_rx.iter() {
                let mut from = 0;
                for (token, to) in batch.tokens.drain(..) {
                    let attrs = batch.attrs.get(from as usize..to as usize).unwrap_or_default();
                    from = to;
                    build(token, attrs)?;
                }
                if let Some(end) = batch.end.take() {
                    return end.map_err(E::from);
                }
                batch.attrs.clear();
                // The scanner may have finished, and want no more batches.
                empty_tx.send(batch).ok();
            }
            // The scanner always sends its end; it did not, so it panicked
            // (`scope` then re-raises that panic).
            Err(E::from(Declined))
        };
        Some(built())
    })
}

/// The bytes of file `path`, `len` bytes long as its metadata said, read in
/// two halves at once: in a fresh process, most of the time of reading a
/// large file goes to the kernel's first touch of the pages it is copied
/// into, and each thread touches its own half. `None` when the file is
/// not `len` bytes long any more (it changed since), when no thread could
/// be started, or on a system without positioned reads: the caller then
/// reads it whole.
pub(super) fn read_in_halves(path: &Path, len: usize) -> Option<std::io::Result<Vec<u8>>> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileExt;
        let file = match std::fs::File::open(path) {
            Ok(file) => file,
            Err(e) => return Some(Err(e)),
        };
        // Zeroed by the allocator, as fresh pages, untouched until read into.
        let mut bytes = vec![0u8; len];
        let (first, second) = bytes.split_at_mut(len / 2);
        let read = std::thread::scope(|scope| {
            let file = &file;
            let second = std::thread::Builder::new()
                .spawn_scoped(scope, move || file.read_exact_at(second, (len / 2) as u64))
                .ok()?;
            let first = file.read_exact_at(first, 0);
            let second = second.join().unwrap_or_else(|_| Err(std::io::Error::other("reading thread failed")));
            Some(first.and(second))
        });
        match read? {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => return None,
            Err(e) => return Some(Err(e)),
        }
        // Grown since: read whole, as one thread would have.
        match file.read_at(&mut [0u8], len as u64) {
            Ok(0) => Some(Ok(bytes)),
            Ok(_) => None,
            Err(e) => Some(Err(e)),
        }
    }
    #[cfg(not(unix))]
    {
        let _ = (path, len);
        None
    }
}
