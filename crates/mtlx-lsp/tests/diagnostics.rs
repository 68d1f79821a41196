//! The handshake, diagnostics on open, change, save and close, for the
//! document and its includes; malformed XML mid-edit; shutdown and exit.

use crate::support::*;
use lsp_types::notification::{DidCloseTextDocument, DidSaveTextDocument};
use lsp_types::{DiagnosticSeverity, NumberOrString, Position, PublishDiagnosticsParams, TextDocumentIdentifier, Url};

fn code(d: &lsp_types::Diagnostic) -> &str {
    match &d.code {
        Some(NumberOrString::String(s)) => s,
        _ => "",
    }
}

#[test]
fn initialize_declares_every_feature() {
    let client = Client::start();
    let caps = &client.initialized.capabilities;
    assert!(caps.hover_provider.is_some());
    assert!(caps.definition_provider.is_some());
    assert!(caps.references_provider.is_some());
    assert!(caps.rename_provider.is_some());
    assert!(caps.completion_provider.is_some());
    assert!(caps.document_symbol_provider.is_some());
    assert!(caps.document_formatting_provider.is_some());
    assert!(caps.code_action_provider.is_some());
    let commands = &caps.execute_command_provider.as_ref().unwrap().commands;
    assert_eq!(commands, &["mtlx.diagram".to_owned()]);
    assert_eq!(client.initialized.server_info.as_ref().map(|s| s.name.as_str()), Some("mtlx"));
    client.shutdown();
}

/// The diagnostics of a document and of the file it includes are those
/// `mtlx validate` gives, at 0-based positions.
#[test]
fn diagnostics_cover_the_document_and_its_includes() {
    let mut client = Client::start();
    let uri = fixture_uri("graph.mtlx");
    let text = fixture_text("graph.mtlx");
    // An input the definition does not declare, in the document's own text.
    let bad = text.replace(
        "<input name=\"in2\" type=\"float\" value=\"1.0\" />",
        "<input name=\"in3\" type=\"float\" value=\"1.0\" />",
    );
    let own = client.open_and_wait(&uri, &bad);
    assert_eq!(own.version, Some(1));
    assert_eq!(own.diagnostics.len(), 1, "{:?}", own.diagnostics);
    let d = &own.diagnostics[0];
    assert_eq!(code(d), "MTLX-E203");
    assert_eq!(d.severity, Some(DiagnosticSeverity::ERROR));
    assert_eq!(d.source.as_deref(), Some("mtlx"));
    let start = position_of(&bad, "<input name=\"in3\"", 0, 0);
    assert_eq!(d.range.start, start);
    assert_eq!(d.range.end.line, start.line, "a diagnostic is underlined on its first line");

    let included = client.diagnostics(&fixture_uri("shared.mtlx"), None);
    assert_eq!(included.diagnostics.len(), 1);
    assert_eq!(code(&included.diagnostics[0]), "MTLX-E203");
    assert_eq!(included.diagnostics[0].range.start, Position::new(3, 4));

    // Fixed by an edit: the document's diagnostics go.
    client.change(&uri, 2, &text);
    assert!(client.diagnostics(&uri, Some(2)).diagnostics.is_empty());

    // Saving reads the includes again; closing clears everything.
    client.notify::<DidSaveTextDocument>(lsp_types::DidSaveTextDocumentParams {
        text_document: TextDocumentIdentifier::new(uri.clone()),
        text: None,
    });
    client.notify::<DidCloseTextDocument>(lsp_types::DidCloseTextDocumentParams {
        text_document: TextDocumentIdentifier::new(uri.clone()),
    });
    let deadline = std::time::Instant::now() + PATIENCE;
    loop {
        let closed = client.diagnostics(&uri, None);
        if closed.version.is_none() {
            assert!(closed.diagnostics.is_empty());
            break;
        }
        assert!(std::time::Instant::now() < deadline);
    }
    client.shutdown();
}

/// Columns count UTF-16 code units, as the protocol does: characters
/// outside the Basic Multilingual Plane take two.
#[test]
fn columns_are_utf16_code_units() {
    let mut client = Client::start();
    let uri = fixture_uri("utf16.mtlx");
    let text = "<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n  <constant name=\"c\" type=\"float\" doc=\"𝄞é\" \
                ><input name=\"value\" type=\"float\" value=\"x\" /></constant>\n</materialx>\n";
    let published = client.open_and_wait(&uri, text);
    let d = published.diagnostics.iter().find(|d| code(d) == "MTLX-E401").expect("an invalid value");
    let byte = text.find("value=\"x\"").unwrap() + "value=\"".len();
    let line_start = text[..byte].rfind('\n').unwrap() + 1;
    let units: usize = text[line_start..byte].chars().map(char::len_utf16).sum();
    assert_eq!(d.range.start, Position::new(2, units as u32));
    assert_ne!(units, byte - line_start, "the line holds characters of several bytes");
    client.shutdown();
}

/// Malformed XML mid-edit shows the XML error; the last good model keeps
/// serving hover meanwhile.
#[test]
fn malformed_text_shows_the_xml_error_and_the_last_good_model_serves() {
    let mut client = Client::start();
    let uri = fixture_uri("graph.mtlx");
    let text = fixture_text("graph.mtlx");
    client.open_and_wait(&uri, &text);
    let cut = &text[..text.find("<double").unwrap() + 4];
    client.change(&uri, 2, cut);
    let published = client.diagnostics(&uri, Some(2));
    assert_eq!(published.diagnostics.len(), 1, "{:?}", published.diagnostics);
    assert_eq!(code(&published.diagnostics[0]), "MTLX-E000");
    let err = mtlx::read_str(cut, fixtures().join("graph.mtlx"), &mtlx::ReadOptions::default()).unwrap_err();
    let (line, _) = err.line_col().unwrap();
    assert_eq!(published.diagnostics[0].range.start.line, line - 1);

    let hover = client
        .request::<lsp_types::request::HoverRequest>(lsp_types::HoverParams {
            text_document_position_params: at(&uri, position_of(&text, "name=\"sum\"", 0, 7)),
            work_done_progress_params: Default::default(),
        })
        .unwrap()
        .expect("hover from the last good model");
    let lsp_types::HoverContents::Markup(m) = hover.contents else { panic!("markdown expected") };
    assert!(m.value.contains("ND_add_float"), "{}", m.value);
    client.shutdown();
}

/// A missing include is reported at its directive.
#[test]
fn a_missing_include_is_shown_at_its_directive() {
    let mut client = Client::start();
    let uri = fixture_uri("missing_include.mtlx");
    let text = "<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n  <xi:include href=\"not_there.mtlx\" />\n</materialx>\n";
    let published = client.open_and_wait(&uri, text);
    assert_eq!(published.diagnostics.len(), 1);
    assert_eq!(code(&published.diagnostics[0]), "MTLX-E000");
    assert_eq!(published.diagnostics[0].range.start, position_of(text, "<xi:include", 0, 0));
    assert!(published.diagnostics[0].message.contains("not_there.mtlx"), "{}", published.diagnostics[0].message);
    client.shutdown();
}

/// After `shutdown` requests are refused; `exit` ends the server, and an
/// `exit` without `shutdown` says so.
#[test]
fn shutdown_then_exit() {
    let mut client = Client::start();
    client.request::<lsp_types::request::Shutdown>(()).unwrap();
    let refused = client.raw_request("textDocument/hover", serde_json::json!({}));
    assert_eq!(refused.response_result.err().map(|e| e.code), Some(lsp_server::ErrorCode::InvalidRequest as i32));
    client.notify::<lsp_types::notification::Exit>(());

    let (server, conn) = lsp_server::Connection::memory();
    let handle = std::thread::spawn(move || mtlx_lsp::serve(server, config()));
    let init = lsp_server::Request::new(1.into(), "initialize".into(), serde_json::json!({"capabilities": {}}));
    conn.sender.send(init.into()).unwrap();
    conn.sender.send(lsp_server::Notification::new("initialized".into(), serde_json::json!({})).into()).unwrap();
    conn.sender.send(lsp_server::Notification::new("exit".into(), serde_json::Value::Null).into()).unwrap();
    assert!(!handle.join().unwrap().unwrap(), "exit without shutdown is not clean");
}

#[test]
fn includes_may_read_the_library_folders_as_the_command_line_lets_them() {
    // A document in a folder of its own including a file of the library
    // folder by its absolute path: outside the document's tree, inside a
    // library folder, so read; a file elsewhere stays refused.
    let dir = tempfile::tempdir().unwrap();
    let uri = Url::from_file_path(dir.path().join("uses_library.mtlx")).unwrap();
    let library_file = fixtures().join("library/stdlib/defs.mtlx");
    let elsewhere = dir.path().parent().unwrap().join("elsewhere.mtlx");
    let text = |href: &std::path::Path| {
        format!(
            "<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n  <xi:include href=\"{}\" />\n</materialx>\n",
            href.display()
        )
    };
    let outside = |p: &PublishDiagnosticsParams| p.diagnostics.iter().any(|d| d.message.contains("reaches outside"));
    let mut client = Client::start();
    let published = client.open_and_wait(&uri, &text(&library_file));
    assert!(!outside(&published), "{:?}", published.diagnostics);
    client.change(&uri, 2, &text(&elsewhere));
    let published = client.diagnostics(&uri, Some(2));
    assert!(outside(&published), "{:?}", published.diagnostics);
    client.shutdown();
}
