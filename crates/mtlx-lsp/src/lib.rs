//! # mtlx-lsp: MaterialX in every editor
//!
//! A Language Server Protocol server for `.mtlx` documents, a thin layer
//! over the `mtlx` library as the command line is: diagnostics as
//! `mtlx validate` gives them, hover, go to definition, find references,
//! rename, completion, document symbols, formatting as `mtlx fmt`, code
//! actions (quick fixes and the library's graph edits) and diagrams.
//!
//! The main loop ([`server`]) only routes messages: buffers are read and
//! checked on an analysis thread ([`worker`]), the newest version winning,
//! and requests are answered on a thread of their own from the last good
//! model of their buffer, so that no document, however large, keeps the
//! server from answering.

#![forbid(unsafe_code)]

pub mod actions;
pub mod analysis;
pub mod completion;
pub mod context;
pub mod definition;
pub mod diagram;
pub mod extent;
pub mod formatting;
pub mod hover;
pub mod lines;
pub mod locate;
pub mod model;
pub mod references;
pub mod rename;
mod requests;
pub mod server;
mod state;
pub mod symbols;
mod worker;

use lsp_server::{Connection, Message, Notification};
use std::path::PathBuf;
use std::time::Duration;

pub use server::{ServeError, serve};

/// How the server reads documents.
#[derive(Clone, Debug)]
pub struct Config {
    /// Data-library folders; empty for the default libraries.
    pub library: Vec<PathBuf>,
    /// Folders searched for `xi:include` files not found beside a document.
    pub search_path: Vec<PathBuf>,
    /// Buffers of this many bytes or more are read only once their edits
    /// pause for [`Config::debounce`].
    pub large_document: usize,
    /// How long a large buffer's edits must pause before it is read again.
    pub debounce: Duration,
    /// How long a request waits for its buffer's newest text to be read
    /// before it is answered from the last good model.
    pub patience: Duration,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            library: Vec::new(),
            search_path: Vec::new(),
            large_document: 4 << 20,
            debounce: Duration::from_millis(150),
            patience: Duration::from_secs(2),
        }
    }
}

impl Config {
    /// The options documents are read with: includes may also read the
    /// library folders, as the command line lets them.
    pub fn read_options(&self) -> mtlx::ReadOptions {
        mtlx::ReadOptions::default()
            .with_search_path(self.search_path.clone())
            .with_include_roots(mtlx::library::dirs_or_default(&self.library))
    }
}

/// Serves over standard input and output until the client says `exit`.
/// Returns whether the client asked for `shutdown` first (the protocol's
/// exit status: 0 if it did, 1 if not).
pub fn serve_stdio(config: Config) -> Result<bool, ServeError> {
    let (connection, io_threads) = Connection::stdio();
    let clean = serve(connection, config)?;
    io_threads.join().map_err(|e| ServeError(e.to_string()))?;
    Ok(clean)
}

/// A notification message.
pub(crate) fn notify<N: lsp_types::notification::Notification>(params: N::Params) -> Message {
    Message::Notification(Notification::new(N::METHOD.to_owned(), params))
}
