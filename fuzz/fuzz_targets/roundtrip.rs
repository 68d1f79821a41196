//! Whatever reads writes back, and what is written reads back to the same
//! elements and the same text (the writer's fixed point).
#![no_main]

#[allow(dead_code)]
mod common;

common::structured_mutator!();

use libfuzzer_sys::fuzz_target;
use mtlx::{WriteOptions, read_bytes, write_string};
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let path = Path::new("fuzz.mtlx");
    let options = common::read_options();
    let Ok(doc) = read_bytes(data.to_vec(), path, &options) else { return };
    let text = write_string(&doc, &WriteOptions::default());
    let again = match read_bytes(text.clone().into_bytes(), path, &options) {
        Ok(d) => d,
        Err(e) => panic!("written text does not read back: {e}\n{text}"),
    };
    let paths =
        |d: &mtlx::Document| d.all_elements().map(|e| (d.path(e), d.category(e).to_owned())).collect::<Vec<_>>();
    assert_eq!(paths(&doc), paths(&again));
    assert_eq!(write_string(&again, &WriteOptions::default()), text);
});
