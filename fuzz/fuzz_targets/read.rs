//! Raw bytes into the reader: it answers with a document or an error that
//! names a position, and never panics, hangs or blows up.
#![no_main]

#[allow(dead_code)]
mod common;

common::structured_mutator!();

use libfuzzer_sys::fuzz_target;
use mtlx::read_bytes;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    if let Err(e) = read_bytes(data.to_vec(), Path::new("fuzz.mtlx"), &common::read_options()) {
        let _ = e.to_string();
        let _ = e.line_col();
    }
});
