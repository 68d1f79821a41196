//! Includes through the command line: a file reached twice is read once
//! (no duplicate-name errors, every directive written back), and what an
//! include may read (`--search-path`, `--library`, `--allow-outside-includes`).

use serde_json::Value;
use std::path::{Path, PathBuf};

use super::{mtlx, stderr, stdout};

fn fixture(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../mtlx/tests/fixtures/includes").join(relative)
}

fn arg(path: &Path) -> &str {
    path.to_str().expect("fixture paths are UTF-8")
}

#[test]
fn validate_reads_a_file_reached_twice_once() {
    let files = [fixture("diamond/a.mtlx"), fixture("spellings/main.mtlx"), fixture("tree/main.mtlx")];
    let mut args = vec!["validate", "--format", "json"];
    args.extend(files.iter().map(|f| arg(f)));
    let out = mtlx(&args);
    assert_eq!(out.status.code(), Some(0), "{}{}", stdout(&out), stderr(&out));
    let report: Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let reports = report.as_array().expect("one report per file");
    assert_eq!(reports.len(), files.len());
    for file in reports {
        assert_eq!(file["ok"], true, "{file}");
        let duplicates = file["diagnostics"].as_array().unwrap().iter().filter(|d| d["code"] == "MTLX-E003").count();
        assert_eq!(duplicates, 0, "{file}");
    }
}

#[test]
fn fmt_writes_back_every_directive_of_a_file_read_once() {
    for relative in ["diamond/a.mtlx", "spellings/main.mtlx", "tree/main.mtlx"] {
        let path = fixture(relative);
        let out = mtlx(&["fmt", arg(&path)]);
        assert_eq!(out.status.code(), Some(0), "{relative}: {}", stderr(&out));
        assert_eq!(stdout(&out), std::fs::read_to_string(&path).unwrap(), "{relative}");
        let check = mtlx(&["fmt", "--check", arg(&path)]);
        assert_eq!(check.status.code(), Some(0), "{relative}: {}", stderr(&check));
    }
    // Written over itself in a copy of its folder, the document keeps its
    // three directives and still reads.
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("sub")).unwrap();
    for relative in ["main.mtlx", "d.mtlx", "sub/user.mtlx"] {
        std::fs::copy(fixture("spellings").join(relative), dir.path().join(relative)).unwrap();
    }
    let main = dir.path().join("main.mtlx");
    let out = mtlx(&["fmt", arg(&main), "-o", arg(&main)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let written = std::fs::read_to_string(&main).unwrap();
    assert_eq!(written, std::fs::read_to_string(fixture("spellings/main.mtlx")).unwrap());
    assert_eq!(written.matches("<xi:include").count(), 3);
    let out = mtlx(&["validate", arg(&main)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn validate_refuses_an_include_climbing_above_the_document_unless_allowed() {
    let climb = fixture("tree/climb.mtlx");
    let out = mtlx(&["validate", arg(&climb)]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let message = stderr(&out);
    assert!(message.contains("'../../outside/z.mtlx' reaches outside"), "{message}");
    assert!(message.contains("escape.mtlx:3:3"), "{message}");
    assert!(message.contains("--allow-outside-includes"), "{message}");
    let out = mtlx(&["validate", "--allow-outside-includes", arg(&climb)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    // A library folder may be read too.
    let library = fixture("outside");
    let out = mtlx(&["validate", "--library", arg(&library), arg(&climb)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    // `..` that stays inside the document's folder is read.
    let out = mtlx(&["validate", arg(&fixture("tree/main.mtlx"))]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn validate_refuses_an_absolute_include_elsewhere_unless_allowed() {
    let dir = tempfile::tempdir().unwrap();
    let target = fixture("outside/z.mtlx").canonicalize().unwrap();
    let document = dir.path().join("absolute.mtlx");
    let text = format!("<materialx version=\"1.39\">\n  <xi:include href=\"{}\" />\n</materialx>\n", target.display());
    std::fs::write(&document, text).unwrap();
    let out = mtlx(&["validate", arg(&document)]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("reaches outside"), "{}", stderr(&out));
    let out = mtlx(&["validate", "--allow-outside-includes", arg(&document)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn validate_reads_includes_along_the_search_path() {
    let searched = fixture("searched/main.mtlx");
    let out = mtlx(&["validate", arg(&searched)]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("'defs/lib.mtlx' not found"), "{}", stderr(&out));
    // lib.mtlx, found in searchroot/, includes `../common.mtlx`: inside it.
    let root = fixture("searchroot");
    let out = mtlx(&["validate", "--search-path", arg(&root), arg(&searched)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn validate_reports_an_include_cycle() {
    let out = mtlx(&["validate", arg(&fixture("cycle/a.mtlx"))]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let message = stderr(&out);
    assert!(message.contains("include cycle:"), "{message}");
    assert!(message.contains("a.mtlx -> ") && message.contains("c.mtlx -> "), "names the chain: {message}");
}
