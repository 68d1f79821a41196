//! The request thread: each request is answered from the model of its
//! buffer (see [`Shared::model`]), one feature module per method. A
//! request cancelled before it started is answered as cancelled; a fault
//! in a feature is answered as an internal error instead of ending the
//! server.

use crate::model::Model;
use crate::server::{DIAGRAM_COMMAND, method_not_found};
use crate::state::Shared;
use crate::{Config, actions, completion, definition, diagram, formatting, hover, references, rename, symbols};
use crossbeam_channel::{Receiver, Sender};
use lsp_server::{ErrorCode, Message, Request, RequestId, Response};
use lsp_types::request::{
    CodeActionRequest, CodeActionResolveRequest, Completion, DocumentSymbolRequest, ExecuteCommand, Formatting,
    GotoDefinition, HoverRequest, PrepareRenameRequest, References, Rename, Request as LspRequest,
};
use lsp_types::{InitializeParams, Url};
use std::collections::HashSet;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Arc, Mutex};

/// What the client can do, as far as the answers depend on it.
#[derive(Clone, Copy, Debug, Default)]
pub struct ClientCaps {
    /// Completion items may be snippets.
    pub snippets: bool,
    /// Code actions may come without their edit, filled in by `codeAction/resolve`.
    pub resolve_actions: bool,
}

impl ClientCaps {
    /// The capabilities an `initialize` request declares.
    pub fn of(params: &InitializeParams) -> ClientCaps {
        let text = params.capabilities.text_document.as_ref();
        let snippets = text
            .and_then(|t| t.completion.as_ref())
            .and_then(|c| c.completion_item.as_ref())
            .and_then(|i| i.snippet_support)
            .unwrap_or(false);
        let resolve_actions = text
            .and_then(|t| t.code_action.as_ref())
            .and_then(|c| c.resolve_support.as_ref())
            .is_some_and(|r| r.properties.iter().any(|p| p == "edit"));
        ClientCaps { snippets, resolve_actions }
    }
}

/// What the request thread works with.
pub struct Context {
    /// The buffers.
    pub shared: Arc<Shared>,
    /// Messages to the client.
    pub out: Sender<Message>,
    /// The server's configuration.
    pub config: Arc<Config>,
    /// The client's capabilities.
    pub caps: ClientCaps,
    /// Requests cancelled by the client.
    pub cancelled: Arc<Mutex<HashSet<RequestId>>>,
}

impl Context {
    /// The model to answer a request about `uri` with.
    pub fn model(&self, uri: &Url) -> Result<Arc<Model>, Failure> {
        self.shared
            .model(uri, self.config.patience)
            .ok_or_else(|| Failure::failed(format!("{uri} is not open, or has never been well-formed")))
    }

    /// The newest text of `uri` and its version.
    pub fn text(&self, uri: &Url) -> Option<(Arc<String>, i32)> {
        self.shared.text(uri)
    }

    fn take_cancelled(&self, id: &RequestId) -> bool {
        self.cancelled.lock().unwrap_or_else(|p| p.into_inner()).remove(id)
    }
}

/// A request refused, with the reason the client shows.
#[derive(Debug)]
pub struct Failure {
    /// The JSON-RPC error code.
    pub code: i32,
    /// Why.
    pub message: String,
}

impl Failure {
    /// A request that could not be carried out (`RequestFailed`).
    pub fn failed(message: impl Into<String>) -> Failure {
        Failure { code: ErrorCode::RequestFailed as i32, message: message.into() }
    }

    /// Parameters that do not fit (`InvalidParams`).
    pub fn invalid(message: impl Into<String>) -> Failure {
        Failure { code: ErrorCode::InvalidParams as i32, message: message.into() }
    }
}

/// Starts the thread; it ends when `queue` is closed.
pub fn spawn(context: Context, queue: Receiver<Request>) -> std::io::Result<std::thread::JoinHandle<()>> {
    std::thread::Builder::new().name("mtlx-requests".into()).spawn(move || {
        for request in queue {
            let response = if context.take_cancelled(&request.id) {
                Response::new_err(request.id.clone(), ErrorCode::RequestCanceled as i32, "cancelled".into())
            } else {
                let id = request.id.clone();
                catch_unwind(AssertUnwindSafe(|| dispatch(&context, request))).unwrap_or_else(|_| {
                    Response::new_err(id, ErrorCode::InternalError as i32, "the server failed on this request".into())
                })
            };
            let _ = context.out.send(response.into());
        }
    })
}

fn dispatch(cx: &Context, request: Request) -> Response {
    match request.method.as_str() {
        HoverRequest::METHOD => answer::<HoverRequest>(cx, request, hover::hover),
        GotoDefinition::METHOD => answer::<GotoDefinition>(cx, request, definition::definition),
        References::METHOD => answer::<References>(cx, request, references::references),
        PrepareRenameRequest::METHOD => answer::<PrepareRenameRequest>(cx, request, rename::prepare),
        Rename::METHOD => answer::<Rename>(cx, request, rename::rename),
        DocumentSymbolRequest::METHOD => answer::<DocumentSymbolRequest>(cx, request, symbols::document_symbols),
        Formatting::METHOD => answer::<Formatting>(cx, request, formatting::format),
        Completion::METHOD => answer::<Completion>(cx, request, completion::complete),
        CodeActionRequest::METHOD => answer::<CodeActionRequest>(cx, request, actions::code_actions),
        CodeActionResolveRequest::METHOD => answer::<CodeActionResolveRequest>(cx, request, actions::resolve),
        ExecuteCommand::METHOD => answer::<ExecuteCommand>(cx, request, |cx, p| {
            if p.command != DIAGRAM_COMMAND {
                return Err(Failure::invalid(format!("no command {}", p.command)));
            }
            diagram::diagram(cx, p)
        }),
        _ => method_not_found(&request),
    }
}

fn answer<R: LspRequest>(
    cx: &Context,
    request: Request,
    handler: impl FnOnce(&Context, R::Params) -> Result<R::Result, Failure>,
) -> Response {
    let id = request.id.clone();
    let params = match serde_json::from_value::<R::Params>(request.params) {
        Ok(p) => p,
        Err(e) => return Response::new_err(id, ErrorCode::InvalidParams as i32, e.to_string()),
    };
    match handler(cx, params) {
        Ok(result) => Response::new_ok(id, result),
        Err(f) => Response::new_err(id, f.code, f.message),
    }
}
