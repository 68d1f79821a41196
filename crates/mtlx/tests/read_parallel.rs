//! Large files are read on two threads (`ReadOptions::parallel`): the file
//! in two halves, and its markup scanned ahead of the building. That must
//! build the document one thread builds, and fail where one thread fails,
//! with the same error.

use crate::read_paths::{dump, options};
use mtlx::internals::read_bytes_fast;
use mtlx::synthetic::{SyntheticSpec, generate};
use mtlx::{Document, ReadError, ReadOptions, read_file};
use std::path::{Path, PathBuf};

/// Files from this size on get the second thread.
const PARALLEL_FROM: usize = 1 << 20;

/// A synthetic document of well over a megabyte, with what the reader
/// treats apart near its start (a comment, a blank line, values to decode,
/// an include, text) and `tail` just before its end. Its length is odd, so
/// that its two halves differ in length.
fn large(dir: &Path, tail: &str) -> PathBuf {
    std::fs::write(
        dir.join("included.mtlx"),
        "<materialx version=\"1.39\">\n  <constant name=\"from_include\" type=\"float\"/>\n</materialx>\n",
    )
    .unwrap();
    let mut text = generate(&SyntheticSpec { nodes: 9000, ..SyntheticSpec::default() });
    let open = text.find("<materialx").unwrap();
    let body = open + text[open..].find('>').unwrap() + 1;
    text.insert_str(
        body,
        "\n  <!-- read apart -->\n\n  <xi:include href=\"included.mtlx\" />\n  \
         <constant name=\"decoded\" type=\"string\" doc=\"a &amp; b &lt; c\">\n    \
         <input name=\"value\" type=\"string\" value=\"&quot;quoted&quot;\" />\n  </constant>\n",
    );
    let end = text.rfind("</materialx>").unwrap();
    text.insert_str(end, tail);
    if text.len() % 2 == 0 {
        text.push('\n');
    }
    assert!(text.len() > PARALLEL_FROM + PARALLEL_FROM / 4, "{} bytes", text.len());
    let path = dir.join("large.mtlx");
    std::fs::write(&path, text).unwrap();
    path
}

fn one_thread() -> ReadOptions {
    options().with_parallel(false)
}

/// Reads `path` on two threads and on one, asserts that the two agree
/// (the same document, or the same error at the same place), and gives
/// what the two threads read.
fn read_alike(path: &Path) -> Result<Document, ReadError> {
    let (two, one) = (read_file(path, &options()), read_file(path, &one_thread()));
    match (&two, &one) {
        (Ok(t), Ok(o)) => assert_eq!(dump(t), dump(o)),
        (Err(t), Err(o)) => {
            assert_eq!(t.to_string(), o.to_string());
            assert_eq!(t.line_col(), o.line_col());
        }
        (t, o) => panic!("two threads: {:?}; one: {:?}", t.as_ref().err(), o.as_ref().err()),
    }
    two
}

#[test]
fn a_large_file_read_on_two_threads_is_the_document_one_thread_reads() {
    let dir = tempfile::tempdir().unwrap();
    let path = large(
        dir.path(),
        "  <!-- the end -->
",
    );
    let two = read_alike(&path).unwrap();
    // The halves were put together in order.
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(two.file(two.origin(two.root()).unwrap().file).text(), &bytes[..]);
    // The fast scanner read it on both threads, without declining (which
    // would leave the file to quick-xml, on one).
    let fast = read_bytes_fast(bytes, &path, &options()).expect("the fast path reads it");
    assert_eq!(dump(&fast), dump(&two));
    assert!(two.child(two.root(), "from_include").is_some());
    assert_eq!(two.attribute(two.child(two.root(), "decoded").unwrap(), "doc"), Some("a & b < c"));
}

#[test]
fn what_the_scanner_declines_late_is_read_by_quick_xml_either_way() {
    // A processing instruction: the fast scanner declines it, after
    // scanning a megabyte ahead; the whole file is then read by quick-xml.
    let dir = tempfile::tempdir().unwrap();
    let path = large(dir.path(), "  <?note ignored?>\n  <constant name=\"after\" type=\"float\"/>\n");
    let two = read_alike(&path).unwrap();
    assert!(two.child(two.root(), "after").is_some());
    assert!(read_bytes_fast(std::fs::read(&path).unwrap(), &path, &options()).is_none());
}

#[test]
fn a_syntax_error_late_in_a_large_file_is_the_same_error_on_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let path = large(dir.path(), "  <constant name=\"late\" type=\"float\">\n  </output>\n");
    let error = read_alike(&path).unwrap_err();
    assert!(error.to_string().contains("</output> closes <constant>"), "{error}");
    assert!(error.line_col().is_some_and(|(line, _)| line > 10_000), "{error}");
}

#[test]
fn an_error_early_in_a_large_file_stops_the_reading_on_both_threads() {
    // The builder stops at the first lines while the scanner has most of
    // the file before it: the read still ends, with the builder's error.
    let dir = tempfile::tempdir().unwrap();
    let path = large(dir.path(), "");
    let text = std::fs::read_to_string(&path).unwrap();
    let broken = text.replacen("<!-- read apart -->", "<constant name=\"early\" type=\"float\"></input>", 1);
    std::fs::write(&path, broken).unwrap();
    let error = read_alike(&path).unwrap_err();
    assert!(error.to_string().contains("</input> closes <constant>"), "{error}");
    assert!(error.line_col().is_some_and(|(line, _)| line < 5), "{error}");
}

/// Bytes that change how markup reads, to put into a large file.
const MUTATIONS: [&[u8]; 10] = [b"<", b">", b"\"", b"'", b"&", b"&amp;", b"</", b"/>", b"<!--", b"\xff"];

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 24, ..Default::default() })]

    /// A large file with a few bytes changed anywhere reads on two threads
    /// as on one: the same document, or the same error at the same place.
    #[test]
    fn a_changed_large_file_reads_alike_on_one_thread_and_two(
        at in proptest::collection::vec((0.0f64..1.0, 0usize..MUTATIONS.len()), 1..4),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let path = large(dir.path(), "");
        let mut bytes = std::fs::read(&path).unwrap();
        for &(where_, what) in &at {
            let i = ((bytes.len() as f64) * where_) as usize;
            bytes.splice(i..i, MUTATIONS[what].iter().copied());
        }
        std::fs::write(&path, &bytes).unwrap();
        // Agreeing is the property; whether the result is a document or an
        // error depends on where the bytes went.
        let _ = read_alike(&path);
    }
}
