//! Integration tests: one binary, one module per area.

mod support;
mod flatten;
mod read;
mod types;
