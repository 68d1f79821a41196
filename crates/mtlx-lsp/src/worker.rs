//! The analysis thread: reads and checks buffers off the main loop, the
//! newest version of each winning.
//!
//! The main loop sends the URI of every buffer that changed. The thread
//! takes all that are waiting at once (a buffer changed five times is read
//! once, at its newest text), and for a large buffer waits until its edits
//! pause (the debounce), so that typing into a 20 MB document does not
//! queue one full read per keystroke. A version that was overtaken while
//! it was read still installs its model when well-formed (it is newer than
//! the one serving), but its diagnostics are not published: the newer
//! version's are on their way.

use crate::analysis::{Analysis, analyze};
use crate::state::Shared;
use crate::{Config, notify};
use crossbeam_channel::{Receiver, RecvTimeoutError, Sender};
use lsp_server::Message;
use lsp_types::notification::{PublishDiagnostics, ShowMessage};
use lsp_types::{MessageType, PublishDiagnosticsParams, ShowMessageParams, Url};
use mtlx::Document;
use std::path::PathBuf;
use std::sync::Arc;

/// Starts the thread; it ends when `jobs` is closed.
pub fn spawn(
    shared: Arc<Shared>,
    out: Sender<Message>,
    config: Arc<Config>,
    jobs: Receiver<Url>,
) -> std::io::Result<std::thread::JoinHandle<()>> {
    std::thread::Builder::new().name("mtlx-analysis".into()).spawn(move || {
        let library = load_library(&config, &out);
        while let Ok(first) = jobs.recv() {
            let mut queue = vec![first];
            take_waiting(&jobs, &mut queue);
            while queue.iter().any(|uri| shared.text(uri).is_some_and(|(t, _)| t.len() >= config.large_document)) {
                match jobs.recv_timeout(config.debounce) {
                    Ok(uri) => {
                        push_once(&mut queue, uri);
                        take_waiting(&jobs, &mut queue);
                    }
                    Err(RecvTimeoutError::Timeout | RecvTimeoutError::Disconnected) => break,
                }
            }
            for uri in queue {
                // A fault in one read leaves the thread serving the others
                // (the buffer keeps its last good model).
                let run = || analyse(&shared, &out, &config, library.clone(), &uri);
                let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(run));
            }
        }
    })
}

fn push_once(queue: &mut Vec<Url>, uri: Url) {
    if !queue.contains(&uri) {
        queue.push(uri);
    }
}

fn take_waiting(jobs: &Receiver<Url>, queue: &mut Vec<Url>) {
    while let Ok(uri) = jobs.try_recv() {
        push_once(queue, uri);
    }
}

/// Loads the data libraries (`--library` folders, else the default ones).
/// A folder that cannot be read is reported to the user; documents are
/// then read without definitions.
pub fn load_library(config: &Config, out: &Sender<Message>) -> Option<Arc<Document>> {
    let dirs = mtlx::library::dirs_or_default(&config.library);
    let existing: Vec<PathBuf> = dirs.iter().filter(|d| d.is_dir()).cloned().collect();
    let warn = |message: String| {
        let params = ShowMessageParams { typ: MessageType::WARNING, message };
        let _ = out.send(notify::<ShowMessage>(params));
    };
    if existing.len() != dirs.len() || existing.is_empty() {
        let missing: Vec<String> = dirs.iter().filter(|d| !d.is_dir()).map(|d| d.display().to_string()).collect();
        warn(format!("mtlx: data library folders not found: {}", missing.join(", ")));
    }
    if existing.is_empty() {
        return None;
    }
    match mtlx::library::load_shared(&existing) {
        Ok(library) => Some(library),
        Err(e) => {
            warn(format!("mtlx: the data libraries could not be read: {e}"));
            None
        }
    }
}

fn analyse(shared: &Shared, out: &Sender<Message>, config: &Config, library: Option<Arc<Document>>, uri: &Url) {
    let Some((text, version)) = shared.text(uri) else { return };
    let Analysis { model, diagnostics } = analyze(uri, version, &text, &config.read_options(), library);
    let mut buffers = shared.lock();
    let Some(buffer) = buffers.get_mut(uri) else { return };
    if let Some(model) = model {
        if buffer.model.as_ref().is_none_or(|m| m.version <= version) {
            buffer.model = Some(Arc::new(model));
        }
    }
    if buffer.version == version {
        buffer.analysed = Some(version);
        let now: Vec<Url> = diagnostics.iter().map(|(u, _)| u.clone()).filter(|u| u != uri).collect();
        let gone: Vec<Url> = buffer.published.iter().filter(|u| !now.contains(u)).cloned().collect();
        buffer.published = now;
        // Sent under the lock: a close cannot come between, to be undone
        // by diagnostics of a buffer no longer open.
        for (file, list) in diagnostics {
            let own = &file == uri;
            let params = PublishDiagnosticsParams { uri: file, diagnostics: list, version: own.then_some(version) };
            let _ = out.send(notify::<PublishDiagnostics>(params));
        }
        for file in gone {
            let params = PublishDiagnosticsParams { uri: file, diagnostics: Vec::new(), version: None };
            let _ = out.send(notify::<PublishDiagnostics>(params));
        }
    }
    drop(buffers);
    shared.notify();
}
