//! Raw bytes into the reader: it answers with a document or an error that
//! names a position, and never panics, hangs or blows up.
#![no_main]

#[allow(dead_code)]
mod common;

// With `--features structured`, libFuzzer mutates documents, not bytes.
#[cfg(feature = "structured")]
mod structure;
#[cfg(feature = "structured")]
libfuzzer_sys::fuzz_mutator!(|data: &mut [u8], size: usize, max_size: usize, seed: u32| {
    structure::mutate(data, size, max_size, seed)
});

use libfuzzer_sys::fuzz_target;
use mtlx::read_bytes;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    if let Err(e) = read_bytes(data.to_vec(), Path::new("fuzz.mtlx"), &common::read_options()) {
        let _ = e.to_string();
        let _ = e.line_col();
    }
});
