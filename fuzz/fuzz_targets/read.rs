//! Raw bytes into the reader: it answers with a document or an error that
//! names a position, and never panics, hangs or blows up.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mtlx::{ReadOptions, read_bytes};
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    // Includes would read the disk; the fuzz input stands alone.
    let options = ReadOptions { max_file_size: 1 << 20, ..ReadOptions::default() };
    if let Err(e) = read_bytes(data.to_vec(), Path::new("fuzz.mtlx"), &options) {
        let _ = e.to_string();
        let _ = e.line_col();
    }
});
