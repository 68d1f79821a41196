//! Integration tests: one binary, one module per area.

mod support;

mod read;
mod shadergraph;
mod types;
mod upgrade;
