//! Flattening on whatever reads: instances and nodegraphs flatten or are
//! refused with a reason; what comes out writes, reads back, and keeps
//! every connection resolvable (no error the input did not have).
#![no_main]

mod common;

common::structured_mutator!();

use libfuzzer_sys::fuzz_target;
use mtlx::edit::{flatten_all_nodegraphs, flatten_all_nodes};
use mtlx::{ReadOptions, WriteOptions, read_bytes, write_string};
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Some(mut doc) = common::document(data) else { return };
    let was_valid = mtlx::is_valid(&mtlx::validate(&doc));
    if flatten_all_nodes(&mut doc).is_err() {
        return;
    }
    let _ = flatten_all_nodegraphs(&mut doc);
    let text = write_string(&doc, &WriteOptions::default().with_inline_includes(true));
    let again = match read_bytes(text.clone().into_bytes(), Path::new("flat.mtlx"), &ReadOptions::default()) {
        Ok(d) => d,
        Err(e) => panic!("flattened text does not read back: {e}\n{text}"),
    };
    let mut again = again;
    again.set_library(common::library());
    if was_valid {
        let errors: Vec<_> = mtlx::validate(&again)
            .into_iter()
            .filter(|d| d.severity == mtlx::diagnostic::Severity::Error)
            .map(|d| d.to_string())
            .collect();
        assert!(errors.is_empty(), "a valid document flattened into an invalid one: {errors:#?}\n{text}");
    }
});
