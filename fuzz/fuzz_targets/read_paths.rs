//! Raw bytes into both read paths: the fast scanner either declines or
//! builds the same document as quick-xml (every element, attribute, span
//! and origin, and the written output).
#![no_main]

#[allow(dead_code)]
mod common;

common::structured_mutator!();

use libfuzzer_sys::fuzz_target;
use mtlx::internals::{read_bytes_fast, read_bytes_quick_xml};
use mtlx::{Document, ReadOptions, WriteOptions, write_string};
use std::fmt::Write as _;
use std::path::Path;

fn dump(doc: &Document) -> String {
    let mut out = String::new();
    let mut stack = vec![doc.root()];
    while let Some(id) = stack.pop() {
        let origin = doc.origin(id).map(|o| (o.file.index(), o.span.range()));
        let _ = writeln!(
            out,
            "{id:?} {:?} <{}> {:?} {:?} dup={} {origin:?} {:?}",
            doc.kind(id),
            doc.category(id),
            doc.name(id),
            doc.content(id),
            doc.is_duplicate(id),
            doc.parent(id)
        );
        for (k, v) in doc.attributes(id) {
            let span = doc.attribute_origin(id, k).map(|o| o.span.range());
            let _ = writeln!(out, "  {k}={v:?} {span:?}");
        }
        let children: Vec<_> = doc.children(id).collect();
        stack.extend(children.into_iter().rev());
    }
    out.push_str(&write_string(doc, &WriteOptions::default()));
    out
}

fuzz_target!(|data: &[u8]| {
    // Includes would read the disk; the fuzz input stands alone.
    let options = ReadOptions::default().with_max_file_size(1 << 20, ..ReadOptions::default());
    let path = Path::new("fuzz.mtlx");
    let Some(fast) = read_bytes_fast(data.to_vec(), path, &options) else { return };
    match read_bytes_quick_xml(data.to_vec(), path, &options) {
        Ok(quick) => assert_eq!(dump(&fast), dump(&quick), "the read paths differ"),
        Err(e) => panic!("the fast path reads what quick-xml refuses: {e}"),
    }
});
