//! CLI tests.

mod traverse;
