//! Integration tests: one binary, one module per area.

mod support;

mod hostile;
mod read;
<<<<<<< HEAD
mod shadergraph;
=======
mod traverse;
>>>>>>> main
mod types;
mod upgrade;
