//! What the benches share: finding the conformance corpus and its files,
//! as the tests find them.

#![allow(dead_code)]

#[path = "../../tests/support/corpus.rs"]
mod corpus;

/// The corpus, or `None` (the bench then skips quietly).
pub use corpus::locate as corpus;
#[allow(unused_imports)] // not every bench lists files
pub use corpus::mtlx_files;
