//! Integration tests: one binary, one module per area.

mod support;

mod api;
mod edit_complete;
mod edit_group;
mod edit_interface;
mod edit_materialx;
mod edit_publish;
mod export;
mod flatten;
mod hostile;
mod includes;
mod read;
mod read_parallel;
mod read_paths;
mod shadergraph;
mod traverse;
mod types;
mod upgrade;
mod validate;
