//! The validator on whatever reads: every diagnostic renders, points inside
//! the source, and nothing panics, hangs or grows without bound.
#![no_main]

mod common;

// With `--features structured`, libFuzzer mutates documents, not bytes.
#[cfg(feature = "structured")]
mod structure;
#[cfg(feature = "structured")]
libfuzzer_sys::fuzz_mutator!(|data: &mut [u8], size: usize, max_size: usize, seed: u32| {
    structure::mutate(data, size, max_size, seed)
});

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(doc) = common::document(data) else { return };
    for diagnostic in mtlx::validate::validate(&doc) {
        let _ = diagnostic.to_string();
    }
});
