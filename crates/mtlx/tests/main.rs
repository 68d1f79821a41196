//! Integration tests: one binary, one module per area.

mod support;
mod export;
mod read;
mod traverse;
mod types;
