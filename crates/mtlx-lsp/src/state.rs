//! What the threads of the server share: the open buffers, their newest
//! text and the last good model of each.

use crate::model::Model;
use lsp_types::Url;
use std::collections::HashMap;
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// One open buffer.
pub struct Buffer {
    /// Its newest text.
    pub text: Arc<String>,
    /// The version of that text.
    pub version: i32,
    /// The newest version analysed (read and checked, well-formed or not).
    pub analysed: Option<i32>,
    /// The model of the newest well-formed version.
    pub model: Option<Arc<Model>>,
    /// The files other than the buffer's own that have diagnostics
    /// published for it (so they can be cleared).
    pub published: Vec<Url>,
}

/// The open buffers, and a signal for "an analysis finished".
#[derive(Default)]
pub struct Shared {
    buffers: Mutex<HashMap<Url, Buffer>>,
    analysed: Condvar,
}

impl Shared {
    /// The buffers, locked. A thread that panicked while holding the lock
    /// left plain data behind: it is used as it is.
    pub fn lock(&self) -> MutexGuard<'_, HashMap<Url, Buffer>> {
        self.buffers.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// Wakes the requests waiting for an analysis.
    pub fn notify(&self) {
        self.analysed.notify_all();
    }

    /// The model to answer a request about `uri` with: once the newest
    /// text has been analysed, or when `patience` runs out, the last good
    /// model (a malformed newest text leaves the one before serving).
    pub fn model(&self, uri: &Url, patience: Duration) -> Option<Arc<Model>> {
        let deadline = Instant::now() + patience;
        let mut buffers = self.lock();
        loop {
            let buffer = buffers.get(uri)?;
            let now = Instant::now();
            if buffer.analysed == Some(buffer.version) || now >= deadline {
                return buffer.model.clone();
            }
            buffers = match self.analysed.wait_timeout(buffers, deadline - now) {
                Ok((guard, _)) => guard,
                Err(poisoned) => poisoned.into_inner().0,
            };
        }
    }

    /// The newest text of `uri` and its version.
    pub fn text(&self, uri: &Url) -> Option<(Arc<String>, i32)> {
        self.lock().get(uri).map(|b| (Arc::clone(&b.text), b.version))
    }
}
