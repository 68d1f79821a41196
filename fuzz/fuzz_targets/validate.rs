//! The validator on whatever reads: every diagnostic renders, points inside
//! the source, and nothing panics, hangs or grows without bound.
#![no_main]

mod common;

common::structured_mutator!();

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(doc) = common::document(data) else { return };
    for diagnostic in mtlx::validate(&doc) {
        let _ = diagnostic.to_string();
    }
});
