//! The main loop: the `initialize` handshake, then routing. Buffer
//! notifications update the shared buffers and wake the analysis thread;
//! requests go to the request thread; `$/cancelRequest` marks a request
//! not yet started; `shutdown` is answered here, and `exit` ends the loop.

use crate::lines::Utf16Lines;
use crate::requests::{self, ClientCaps};
use crate::state::{Buffer, Shared};
use crate::{Config, lines::LineIndex, notify, worker};
use lsp_server::{Connection, ErrorCode, Message, Notification, Request, RequestId, Response};
use lsp_types::notification::{
    Cancel, DidChangeTextDocument, DidCloseTextDocument, DidOpenTextDocument, DidSaveTextDocument, Notification as _,
    PublishDiagnostics,
};
use lsp_types::{
    CodeActionKind, CodeActionOptions, CodeActionProviderCapability, CompletionOptions, ExecuteCommandOptions,
    HoverProviderCapability, InitializeParams, NumberOrString, OneOf, PositionEncodingKind, PublishDiagnosticsParams,
    RenameOptions, SaveOptions, ServerCapabilities, TextDocumentContentChangeEvent, TextDocumentSyncCapability,
    TextDocumentSyncKind, TextDocumentSyncOptions, TextDocumentSyncSaveOptions, WorkDoneProgressOptions,
};
use std::collections::HashSet;
use std::sync::{Arc, Mutex};

/// Why serving stopped before `exit`: the connection failed.
#[derive(Debug)]
pub struct ServeError(pub String);

impl std::fmt::Display for ServeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ServeError {}

impl From<lsp_server::ProtocolError> for ServeError {
    fn from(e: lsp_server::ProtocolError) -> Self {
        ServeError(e.to_string())
    }
}

/// The command that returns the diagram of the element under the cursor.
pub const DIAGRAM_COMMAND: &str = "mtlx.diagram";

/// What the server offers.
pub fn capabilities() -> ServerCapabilities {
    ServerCapabilities {
        position_encoding: Some(PositionEncodingKind::UTF16),
        text_document_sync: Some(TextDocumentSyncCapability::Options(TextDocumentSyncOptions {
            open_close: Some(true),
            change: Some(TextDocumentSyncKind::FULL),
            save: Some(TextDocumentSyncSaveOptions::SaveOptions(SaveOptions { include_text: Some(false) })),
            ..TextDocumentSyncOptions::default()
        })),
        hover_provider: Some(HoverProviderCapability::Simple(true)),
        definition_provider: Some(OneOf::Left(true)),
        references_provider: Some(OneOf::Left(true)),
        rename_provider: Some(OneOf::Right(RenameOptions {
            prepare_provider: Some(true),
            work_done_progress_options: WorkDoneProgressOptions::default(),
        })),
        document_symbol_provider: Some(OneOf::Left(true)),
        document_formatting_provider: Some(OneOf::Left(true)),
        completion_provider: Some(CompletionOptions {
            trigger_characters: Some(vec!["<".into(), "\"".into()]),
            ..CompletionOptions::default()
        }),
        code_action_provider: Some(CodeActionProviderCapability::Options(CodeActionOptions {
            code_action_kinds: Some(vec![CodeActionKind::QUICKFIX, CodeActionKind::REFACTOR_REWRITE]),
            resolve_provider: Some(true),
            work_done_progress_options: WorkDoneProgressOptions::default(),
        })),
        execute_command_provider: Some(ExecuteCommandOptions {
            commands: vec![DIAGRAM_COMMAND.to_owned()],
            work_done_progress_options: WorkDoneProgressOptions::default(),
        }),
        ..ServerCapabilities::default()
    }
}

/// Serves `connection` until the client says `exit`; returns whether it
/// asked for `shutdown` first.
pub fn serve(connection: Connection, config: Config) -> Result<bool, ServeError> {
    let (id, params) = connection.initialize_start()?;
    let params: InitializeParams = serde_json::from_value(params).unwrap_or_default();
    let init = serde_json::json!({
        "capabilities": capabilities(),
        "serverInfo": { "name": "mtlx", "version": env!("CARGO_PKG_VERSION") },
    });
    connection.initialize_finish(id, init)?;

    let config = Arc::new(config);
    let shared = Arc::new(Shared::default());
    let cancelled: Arc<Mutex<HashSet<RequestId>>> = Arc::default();
    let (jobs, job_queue) = crossbeam_channel::unbounded();
    let (requests, request_queue) = crossbeam_channel::unbounded();
    let spawn_error = |e: std::io::Error| ServeError(format!("cannot start a thread: {e}"));
    let analysis = worker::spawn(Arc::clone(&shared), connection.sender.clone(), Arc::clone(&config), job_queue)
        .map_err(spawn_error)?;
    let answering = requests::spawn(
        requests::Context {
            shared: Arc::clone(&shared),
            out: connection.sender.clone(),
            config: Arc::clone(&config),
            caps: ClientCaps::of(&params),
            cancelled: Arc::clone(&cancelled),
        },
        request_queue,
    )
    .map_err(spawn_error)?;

    let mut shut_down = false;
    for message in &connection.receiver {
        match message {
            Message::Request(request) if shut_down => {
                let message = "the server is shutting down".to_owned();
                let _ = connection
                    .sender
                    .send(Response::new_err(request.id, ErrorCode::InvalidRequest as i32, message).into());
            }
            Message::Request(request) if request.method == "shutdown" => {
                shut_down = true;
                let _ = connection.sender.send(Response::new_ok(request.id, ()).into());
            }
            Message::Request(request) => {
                let _ = requests.send(request);
            }
            Message::Notification(n) if n.method == "exit" => break,
            Message::Notification(n) => on_notification(&shared, &connection, &jobs, &cancelled, n),
            Message::Response(_) => {}
        }
    }
    drop(jobs);
    drop(requests);
    // Both threads end with their queues; one still reading a large
    // buffer finishes it first.
    let _ = analysis.join();
    let _ = answering.join();
    Ok(shut_down)
}

fn on_notification(
    shared: &Shared,
    connection: &Connection,
    jobs: &crossbeam_channel::Sender<lsp_types::Url>,
    cancelled: &Mutex<HashSet<RequestId>>,
    n: Notification,
) {
    match n.method.as_str() {
        DidOpenTextDocument::METHOD => {
            let Ok(p) = serde_json::from_value::<lsp_types::DidOpenTextDocumentParams>(n.params) else { return };
            let doc = p.text_document;
            shared.lock().insert(
                doc.uri.clone(),
                Buffer {
                    text: Arc::new(doc.text),
                    version: doc.version,
                    analysed: None,
                    model: None,
                    published: Vec::new(),
                },
            );
            let _ = jobs.send(doc.uri);
        }
        DidChangeTextDocument::METHOD => {
            let Ok(p) = serde_json::from_value::<lsp_types::DidChangeTextDocumentParams>(n.params) else { return };
            let uri = p.text_document.uri;
            {
                let mut buffers = shared.lock();
                let Some(buffer) = buffers.get_mut(&uri) else { return };
                let mut text = String::clone(&buffer.text);
                for change in p.content_changes {
                    apply_change(&mut text, change);
                }
                buffer.text = Arc::new(text);
                buffer.version = p.text_document.version;
            }
            let _ = jobs.send(uri);
        }
        DidSaveTextDocument::METHOD => {
            // An included file may have been saved: every buffer is read
            // again (each once, at its newest text).
            let uris: Vec<lsp_types::Url> = shared.lock().keys().cloned().collect();
            for uri in uris {
                let _ = jobs.send(uri);
            }
        }
        DidCloseTextDocument::METHOD => {
            let Ok(p) = serde_json::from_value::<lsp_types::DidCloseTextDocumentParams>(n.params) else { return };
            let uri = p.text_document.uri;
            let mut buffers = shared.lock();
            let published = buffers.remove(&uri).map(|b| b.published).unwrap_or_default();
            for file in std::iter::once(uri).chain(published) {
                let params = PublishDiagnosticsParams { uri: file, diagnostics: Vec::new(), version: None };
                let _ = connection.sender.send(notify::<PublishDiagnostics>(params));
            }
            drop(buffers);
            shared.notify();
        }
        Cancel::METHOD => {
            let Ok(p) = serde_json::from_value::<lsp_types::CancelParams>(n.params) else { return };
            let id: RequestId = match p.id {
                NumberOrString::Number(n) => n.into(),
                NumberOrString::String(s) => s.into(),
            };
            cancelled.lock().unwrap_or_else(|p| p.into_inner()).insert(id);
        }
        _ => {}
    }
}

/// Applies one change to a buffer's text: the whole text, or a range of it.
fn apply_change(text: &mut String, change: TextDocumentContentChangeEvent) {
    let Some(range) = change.range else {
        *text = change.text;
        return;
    };
    let index = LineIndex::new(text.as_bytes());
    let mut start = index.offset(text.as_bytes(), range.start);
    let mut end = index.offset(text.as_bytes(), range.end).max(start);
    while !text.is_char_boundary(start) {
        start -= 1;
    }
    while !text.is_char_boundary(end) {
        end += 1;
    }
    text.replace_range(start..end, &change.text);
}

/// A response to `request` with no result, for methods the server does
/// not serve.
pub(crate) fn method_not_found(request: &Request) -> Response {
    Response::new_err(request.id.clone(), ErrorCode::MethodNotFound as i32, format!("no method {}", request.method))
}
