//! Integration tests: one binary, one module per area.

mod support;

mod read;
mod types;
mod upgrade;
mod validate;
