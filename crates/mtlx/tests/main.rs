//! Integration tests: one binary, one module per area.

mod support;

mod export;
mod flatten;
mod hostile;
mod read;
mod shadergraph;
mod traverse;
mod types;
mod upgrade;
mod validate;
