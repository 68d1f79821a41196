//! Edit a 1 MB document, get its fresh diagnostics: the time from the
//! `didChange` an editor sends to the `publishDiagnostics` of that version,
//! through the server on in-memory pipes, with the standard libraries when
//! they are installed (else the tests' small library). The target is 50 ms.

use criterion::{Criterion, criterion_group, criterion_main};
use lsp_server::{Connection, Message, Notification, Request};
use std::path::Path;
use std::time::Duration;

#[path = "../tests/support/large.rs"]
mod large;
use large::large_document;

fn send(conn: &Connection, method: &str, params: serde_json::Value) {
    conn.sender.send(Message::Notification(Notification::new(method.to_owned(), params))).unwrap();
}

/// Waits for the diagnostics of `version`; returns how many there were.
fn diagnostics(conn: &Connection, version: i64) -> usize {
    loop {
        match conn.receiver.recv_timeout(Duration::from_secs(60)).unwrap() {
            Message::Notification(n)
                if n.method == "textDocument/publishDiagnostics"
                    && n.params.get("version").and_then(|v| v.as_i64()) == Some(version) =>
            {
                return n.params["diagnostics"].as_array().map_or(0, Vec::len);
            }
            _ => {}
        }
    }
}

fn edit_then_diagnostics(c: &mut Criterion) {
    let standard = mtlx::library::default_library_dirs().iter().any(|d| d.is_dir());
    let library =
        if standard { Vec::new() } else { vec![Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/library")] };
    let config = mtlx_lsp::Config { library, ..mtlx_lsp::Config::default() };
    let (server, conn) = Connection::memory();
    let handle = std::thread::spawn(move || mtlx_lsp::serve(server, config));
    let init = Request::new(1.into(), "initialize".into(), serde_json::json!({"capabilities": {}}));
    conn.sender.send(init.into()).unwrap();
    let _ = conn.receiver.recv().unwrap();
    send(&conn, "initialized", serde_json::json!({}));

    let uri = "file:///bench/large.mtlx";
    let text = large_document(1 << 20);
    // The two texts an edit goes between: a value changed in the middle.
    let at = text.len() / 2 + text[text.len() / 2..].find("value=\"0.5\"").unwrap();
    let edited = format!("{}value=\"0.7\"{}", &text[..at], &text[at + "value=\"0.5\"".len()..]);
    send(
        &conn,
        "textDocument/didOpen",
        serde_json::json!({"textDocument": {"uri": uri, "languageId": "materialx", "version": 1, "text": text}}),
    );
    assert_eq!(diagnostics(&conn, 1), 0, "the document is valid");

    let mut version = 1;
    let mut group = c.benchmark_group("lsp");
    group.sample_size(20);
    group.bench_function("edit a 1 MB document -> fresh diagnostics", |b| {
        b.iter(|| {
            version += 1;
            let body = if version % 2 == 0 { &edited } else { &text };
            send(
                &conn,
                "textDocument/didChange",
                serde_json::json!({"textDocument": {"uri": uri, "version": version}, "contentChanges": [{"text": body}]}),
            );
            diagnostics(&conn, version)
        })
    });
    group.finish();
    conn.sender.send(Request::new(2.into(), "shutdown".into(), serde_json::Value::Null).into()).unwrap();
    send(&conn, "exit", serde_json::Value::Null);
    drop(conn);
    let _ = handle.join();
}

criterion_group!(benches, edit_then_diagnostics);
criterion_main!(benches);
