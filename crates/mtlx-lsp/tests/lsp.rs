//! End-to-end tests: the server driven as an editor drives it, one module
//! per area of the protocol.

mod support;

mod completion;
mod diagnostics;
mod editing;
mod navigation;
mod robustness;
