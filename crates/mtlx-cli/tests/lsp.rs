//! `mtlx lsp` as an editor runs it: the built binary over its standard
//! input and output, messages framed with Content-Length headers.

use serde_json::{Value, json};
use std::io::{BufRead, BufReader, Read, Write};
use std::path::Path;
use std::process::{ChildStdout, Command, Stdio};

fn send(stdin: &mut impl Write, message: &Value) {
    let body = message.to_string();
    write!(stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).unwrap();
    stdin.flush().unwrap();
}

fn receive(stdout: &mut BufReader<ChildStdout>) -> Value {
    let mut length = None;
    loop {
        let mut line = String::new();
        assert!(stdout.read_line(&mut line).unwrap() > 0, "the server closed its output");
        let line = line.trim_end();
        if line.is_empty() {
            break;
        }
        if let Some(n) = line.strip_prefix("Content-Length: ") {
            length = n.parse::<usize>().ok();
        }
    }
    let mut body = vec![0; length.expect("a Content-Length header")];
    stdout.read_exact(&mut body).unwrap();
    serde_json::from_slice(&body).unwrap()
}

/// The next message that answers request `id`, or the next notification of `method`.
fn wait(stdout: &mut BufReader<ChildStdout>, pick: impl Fn(&Value) -> bool) -> Value {
    loop {
        let message = receive(stdout);
        if pick(&message) {
            return message;
        }
    }
}

#[test]
fn mtlx_lsp_serves_over_stdio_and_exits_on_shutdown_and_exit() {
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("../mtlx-lsp/tests/fixtures");
    let library = fixtures.join("library");
    let mut child = Command::new(env!("CARGO_BIN_EXE_mtlx"))
        .args(["lsp", "--library", library.to_str().unwrap()])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("mtlx lsp starts");
    let mut stdin = child.stdin.take().unwrap();
    let mut stdout = BufReader::new(child.stdout.take().unwrap());

    send(&mut stdin, &json!({"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"capabilities": {}}}));
    let init = wait(&mut stdout, |m| m["id"] == 1);
    assert_eq!(init["result"]["capabilities"]["hoverProvider"], true);
    send(&mut stdin, &json!({"jsonrpc": "2.0", "method": "initialized", "params": {}}));

    let path = fixtures.join("graph.mtlx");
    let uri = format!("file://{}", path.canonicalize().unwrap().display());
    let text = std::fs::read_to_string(&path).unwrap().replace("name=\"in2\"", "name=\"in7\"");
    send(
        &mut stdin,
        &json!({"jsonrpc": "2.0", "method": "textDocument/didOpen",
                "params": {"textDocument": {"uri": uri, "languageId": "materialx", "version": 1, "text": text}}}),
    );
    let published =
        wait(&mut stdout, |m| m["method"] == "textDocument/publishDiagnostics" && m["params"]["uri"] == uri);
    let diagnostics = published["params"]["diagnostics"].as_array().unwrap();
    assert_eq!(diagnostics.len(), 1, "{published}");
    assert_eq!(diagnostics[0]["code"], "MTLX-E203");
    // 0-based: the input is on the file's eleventh line, four columns in.
    assert_eq!(diagnostics[0]["range"]["start"], json!({"line": 10, "character": 6}));

    send(
        &mut stdin,
        &json!({"jsonrpc": "2.0", "id": 2, "method": "textDocument/hover",
                "params": {"textDocument": {"uri": uri}, "position": {"line": 8, "character": 6}}}),
    );
    let hover = wait(&mut stdout, |m| m["id"] == 2);
    assert!(hover["result"]["contents"]["value"].as_str().unwrap().contains("ND_add_float"), "{hover}");

    send(&mut stdin, &json!({"jsonrpc": "2.0", "id": 3, "method": "shutdown"}));
    let shutdown = wait(&mut stdout, |m| m["id"] == 3);
    assert!(shutdown["result"].is_null() && shutdown.get("error").is_none(), "{shutdown}");
    send(&mut stdin, &json!({"jsonrpc": "2.0", "method": "exit"}));
    drop(stdin);
    let status = child.wait().unwrap();
    assert!(status.success(), "{status}");
}
