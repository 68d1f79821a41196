//! An editor's side of the protocol, for the tests: the server runs on
//! in-memory pipes (the same `serve` that `mtlx lsp` runs over stdio), and
//! every message is a `lsp-types` value sent and received as JSON.

mod large;
pub use large::large_document;

use lsp_server::{Connection, Message, Notification, Request, RequestId, Response, ResponseError};
use lsp_types::notification::{
    DidChangeTextDocument, DidOpenTextDocument, Exit, Initialized, Notification as LspNotification, PublishDiagnostics,
};
use lsp_types::request::{Initialize, Request as LspRequest, Shutdown};
use lsp_types::{
    ClientCapabilities, CodeActionCapabilityResolveSupport, CodeActionClientCapabilities, CompletionClientCapabilities,
    CompletionItemCapability, DidChangeTextDocumentParams, DidOpenTextDocumentParams, InitializeParams,
    InitializeResult, Position, PublishDiagnosticsParams, TextDocumentClientCapabilities,
    TextDocumentContentChangeEvent, TextDocumentIdentifier, TextDocumentItem, TextDocumentPositionParams, Url,
    VersionedTextDocumentIdentifier,
};
use std::path::{Path, PathBuf};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How long any answer may take before a test fails.
pub const PATIENCE: Duration = Duration::from_secs(60);

pub fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

pub fn fixture_uri(name: &str) -> Url {
    Url::from_file_path(fixtures().join(name)).unwrap()
}

pub fn fixture_text(name: &str) -> String {
    std::fs::read_to_string(fixtures().join(name)).unwrap()
}

/// The configuration of the tests: the fixture library.
pub fn config() -> mtlx_lsp::Config {
    mtlx_lsp::Config { library: vec![fixtures().join("library")], ..mtlx_lsp::Config::default() }
}

pub struct Client {
    conn: Connection,
    server: Option<JoinHandle<Result<bool, mtlx_lsp::ServeError>>>,
    next_id: i32,
    /// Notifications received while waiting for something else.
    pub notifications: Vec<Notification>,
    pub initialized: InitializeResult,
}

/// What a client declares it can do.
pub fn capabilities(resolve_actions: bool) -> ClientCapabilities {
    ClientCapabilities {
        text_document: Some(TextDocumentClientCapabilities {
            completion: Some(CompletionClientCapabilities {
                completion_item: Some(CompletionItemCapability { snippet_support: Some(true), ..Default::default() }),
                ..Default::default()
            }),
            code_action: Some(CodeActionClientCapabilities {
                resolve_support: resolve_actions
                    .then(|| CodeActionCapabilityResolveSupport { properties: vec!["edit".into()] }),
                ..Default::default()
            }),
            ..Default::default()
        }),
        ..Default::default()
    }
}

impl Client {
    pub fn start() -> Client {
        Client::start_with(config(), capabilities(true))
    }

    pub fn start_with(config: mtlx_lsp::Config, caps: ClientCapabilities) -> Client {
        let (server, conn) = Connection::memory();
        let handle = std::thread::spawn(move || mtlx_lsp::serve(server, config));
        let mut client = Client {
            conn,
            server: Some(handle),
            next_id: 0,
            notifications: Vec::new(),
            initialized: InitializeResult::default(),
        };
        #[allow(deprecated)]
        let params = InitializeParams { capabilities: caps, ..InitializeParams::default() };
        client.initialized = client.request::<Initialize>(params).expect("initialize");
        client.notify::<Initialized>(lsp_types::InitializedParams {});
        client
    }

    /// Sends a request and waits for its response (keeping notifications).
    pub fn request<R: LspRequest>(&mut self, params: R::Params) -> Result<R::Result, ResponseError> {
        let response = self.raw_request(R::METHOD, serde_json::to_value(params).unwrap());
        match response.response_result {
            Err(e) => Err(e),
            Ok(value) => Ok(serde_json::from_value(value).unwrap()),
        }
    }

    pub fn send_request(&mut self, method: &str, params: serde_json::Value) -> RequestId {
        self.next_id += 1;
        let id = RequestId::from(self.next_id);
        self.conn.sender.send(Message::Request(Request::new(id.clone(), method.to_owned(), params))).unwrap();
        id
    }

    pub fn raw_request(&mut self, method: &str, params: serde_json::Value) -> Response {
        let id = self.send_request(method, params);
        self.response(&id)
    }

    pub fn response(&mut self, id: &RequestId) -> Response {
        let deadline = Instant::now() + PATIENCE;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.conn.receiver.recv_timeout(left) {
                Ok(Message::Response(r)) if &r.id == id => return r,
                Ok(Message::Response(_)) => {}
                Ok(Message::Notification(n)) => self.notifications.push(n),
                Ok(Message::Request(_)) => {}
                Err(e) => panic!("no response to request {id:?}: {e}"),
            }
        }
    }

    pub fn notify<N: LspNotification>(&mut self, params: N::Params) {
        self.conn.sender.send(Message::Notification(Notification::new(N::METHOD.to_owned(), params))).unwrap();
    }

    pub fn open(&mut self, uri: &Url, text: &str) {
        self.notify::<DidOpenTextDocument>(DidOpenTextDocumentParams {
            text_document: TextDocumentItem::new(uri.clone(), "materialx".into(), 1, text.to_owned()),
        });
    }

    pub fn change(&mut self, uri: &Url, version: i32, text: &str) {
        self.notify::<DidChangeTextDocument>(DidChangeTextDocumentParams {
            text_document: VersionedTextDocumentIdentifier::new(uri.clone(), version),
            content_changes: vec![TextDocumentContentChangeEvent {
                range: None,
                range_length: None,
                text: text.to_owned(),
            }],
        });
    }

    /// Waits for the diagnostics published for `uri` (of `version`, when
    /// given), taking them out of the received notifications.
    pub fn diagnostics(&mut self, uri: &Url, version: Option<i32>) -> PublishDiagnosticsParams {
        let matches = |n: &Notification| {
            n.method == PublishDiagnostics::METHOD && {
                let p: PublishDiagnosticsParams = serde_json::from_value(n.params.clone()).unwrap();
                &p.uri == uri && (version.is_none() || p.version == version)
            }
        };
        let deadline = Instant::now() + PATIENCE;
        loop {
            if let Some(i) = self.notifications.iter().position(matches) {
                let n = self.notifications.remove(i);
                return serde_json::from_value(n.params).unwrap();
            }
            let left = deadline.saturating_duration_since(Instant::now());
            match self.conn.receiver.recv_timeout(left) {
                Ok(Message::Notification(n)) => self.notifications.push(n),
                Ok(_) => {}
                Err(e) => panic!("no diagnostics for {uri}: {e}"),
            }
        }
    }

    /// Opens a document and waits for its first diagnostics.
    pub fn open_and_wait(&mut self, uri: &Url, text: &str) -> PublishDiagnosticsParams {
        self.open(uri, text);
        self.diagnostics(uri, Some(1))
    }

    /// `shutdown`, then `exit`; the server must have stopped cleanly.
    pub fn shutdown(mut self) {
        self.request::<Shutdown>(()).expect("shutdown");
        self.notify::<Exit>(());
        let clean = self.server.take().unwrap().join().unwrap().unwrap();
        assert!(clean, "the server saw shutdown before exit");
    }
}

/// The position of the `nth` (0-based) occurrence of `needle` in `text`,
/// plus `delta` bytes (ASCII text: a byte is a UTF-16 unit).
pub fn position_of(text: &str, needle: &str, nth: usize, delta: usize) -> Position {
    let mut from = 0;
    let mut at = 0;
    for _ in 0..=nth {
        at = from + text[from..].find(needle).unwrap_or_else(|| panic!("'{needle}' not in the text"));
        from = at + 1;
    }
    let offset = at + delta;
    let line = text[..offset].matches('\n').count() as u32;
    let column = offset - text[..offset].rfind('\n').map_or(0, |p| p + 1);
    Position::new(line, column as u32)
}

pub fn at(uri: &Url, position: Position) -> TextDocumentPositionParams {
    TextDocumentPositionParams { text_document: TextDocumentIdentifier::new(uri.clone()), position }
}
