//! No sequence of edits crashes the server: random edits (cutting the
//! file, pasting garbage, deleting ranges), each followed by every kind of
//! request at a random place, and every request answered without a fault.
//! And a large document being read never keeps the server from answering.

use crate::support::*;
use lsp_server::ErrorCode;
use lsp_types::Position;
use proptest::prelude::*;
use std::time::{Duration, Instant};

#[derive(Clone, Debug)]
enum Edit {
    CutInHalf,
    Paste { at: usize, garbage: String },
    Delete { at: usize, len: usize },
    Restore,
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        Just(Edit::CutInHalf),
        (any::<usize>(), "[<>\"/= a-z&;\u{e9}\u{1d11e}\n]{0,12}").prop_map(|(at, garbage)| Edit::Paste { at, garbage }),
        (any::<usize>(), 0usize..80).prop_map(|(at, len)| Edit::Delete { at, len }),
        Just(Edit::Restore),
    ]
}

fn boundary(text: &str, at: usize) -> usize {
    let mut at = at % (text.len() + 1);
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

fn applied(text: &str, original: &str, edit: &Edit) -> String {
    match edit {
        Edit::CutInHalf => text[..boundary(text, text.len() / 2)].to_owned(),
        Edit::Paste { at, garbage } => {
            let at = boundary(text, *at);
            format!("{}{garbage}{}", &text[..at], &text[at..])
        }
        Edit::Delete { at, len } => {
            let start = boundary(text, *at);
            let end = boundary(text, (start + len).min(text.len()));
            format!("{}{}", &text[..start], &text[end.max(start)..])
        }
        Edit::Restore => original.to_owned(),
    }
}

const METHODS: [&str; 9] = [
    "textDocument/hover",
    "textDocument/definition",
    "textDocument/references",
    "textDocument/rename",
    "textDocument/documentSymbol",
    "textDocument/formatting",
    "textDocument/completion",
    "textDocument/codeAction",
    "workspace/executeCommand",
];

fn params(method: &str, uri: &lsp_types::Url, position: Position) -> serde_json::Value {
    let doc = serde_json::json!({ "uri": uri });
    let range = serde_json::json!({ "start": position, "end": position });
    match method {
        "textDocument/references" => {
            serde_json::json!({"textDocument": doc, "position": position, "context": {"includeDeclaration": true}})
        }
        "textDocument/rename" => serde_json::json!({"textDocument": doc, "position": position, "newName": "renamed"}),
        "textDocument/documentSymbol" => serde_json::json!({"textDocument": doc}),
        "textDocument/formatting" => {
            serde_json::json!({"textDocument": doc, "options": {"tabSize": 2, "insertSpaces": true}})
        }
        "textDocument/codeAction" => {
            serde_json::json!({"textDocument": doc, "range": range, "context": {"diagnostics": []}})
        }
        "workspace/executeCommand" => {
            serde_json::json!({"command": "mtlx.diagram", "arguments": [{"uri": uri, "position": position}]})
        }
        _ => serde_json::json!({"textDocument": doc, "position": position}),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn every_request_is_answered_whatever_the_edits(
        edits in proptest::collection::vec((edit(), any::<u32>(), any::<u32>()), 1..10)
    ) {
        let mut client = Client::start();
        let uri = fixture_uri("graph.mtlx");
        let original = fixture_text("graph.mtlx");
        client.open_and_wait(&uri, &original);
        let mut text = original.clone();
        for (version, (edit, line, column)) in edits.iter().enumerate() {
            text = applied(&text, &original, edit);
            let version = version as i32 + 2;
            client.change(&uri, version, &text);
            let lines = text.lines().count().max(1) as u32;
            // Positions anywhere, past the end of lines and of the text too.
            let position = Position::new(line % (lines + 2), column % 90);
            for method in METHODS {
                let response = client.raw_request(method, params(method, &uri, position));
                if let Err(error) = &response.response_result {
                    prop_assert_ne!(error.code, ErrorCode::InternalError as i32, "{} failed: {}", method, error.message);
                }
            }
            let published = client.diagnostics(&uri, Some(version));
            prop_assert!(published.diagnostics.iter().all(|d| d.range.start <= d.range.end));
        }
        client.shutdown();
    }
}

/// While a 20 MB document is being read and checked, requests about
/// another document are answered at once.
#[test]
fn a_large_document_never_blocks_the_server() {
    let mut client = Client::start();
    let small = fixture_uri("graph.mtlx");
    let text = fixture_text("graph.mtlx");
    client.open_and_wait(&small, &text);
    let big = fixture_uri("big.mtlx");
    let large = large_document(20 << 20);
    client.open(&big, &large);
    for version in 2..5 {
        // Typing into it: each version replaces the one before.
        client.change(&big, version, &large);
    }
    let asked = Instant::now();
    let hover = client
        .raw_request("textDocument/hover", params("textDocument/hover", &small, position_of(&text, "<add", 0, 2)));
    let waited = asked.elapsed();
    assert!(hover.response_result.is_ok_and(|r| !r.is_null()));
    assert!(waited < Duration::from_secs(1), "hover waited {waited:?} behind the large document");
    // The newest version's diagnostics come, and only they.
    let published = client.diagnostics(&big, Some(4));
    assert!(published.diagnostics.is_empty(), "{:?}", &published.diagnostics[..published.diagnostics.len().min(3)]);
    assert!(
        !client.notifications.iter().any(|n| n.params.get("uri").and_then(|u| u.as_str()) == Some(big.as_str())
            && n.params.get("version").and_then(|v| v.as_i64()).is_some_and(|v| v < 4)),
        "an overtaken version's diagnostics were published"
    );
    client.shutdown();
}
