//! # mtlx: MaterialX documents in Rust
//!
//! MaterialX (`.mtlx`, XML) describes shading as graphs of nodes and
//! nodegraphs. This crate reads and writes those documents losslessly, checks
//! them, walks their graphs in both directions and edits them.
//!
//! ## The model
//! A [`Document`] holds every element in an arena addressed by small copyable
//! [`ElementId`]s. Each element has a [`kind`](ElementKind), a category (its
//! tag), a name, attributes in source order, children, and the place it was
//! read from ([`Document::location`]). Typed views ([`Node`], [`NodeGraph`],
//! [`Input`], [`Output`], [`NodeDef`]...) are `Copy` pairs of a document and
//! an id. Comments and blank lines are children too, so a document written
//! back is the document read.
//!
//! The standard data libraries are a separate [`Document`] attached with
//! [`Document::set_library`]; see [`library`].
//!
//! ## Reading and writing
//! ```
//! use mtlx::{read_str, write_string, ReadOptions, WriteOptions};
//! let text = "<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n  <constant name=\"c\" type=\"float\" />\n</materialx>\n";
//! let doc = read_str(text, "example.mtlx", &ReadOptions::default()).unwrap();
//! let c = doc.find_path("c").unwrap();
//! assert_eq!(doc.category(c), "constant");
//! assert_eq!(write_string(&doc, &WriteOptions::default()), text);
//! ```

#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![cfg_attr(not(test), deny(clippy::print_stdout, clippy::print_stderr, clippy::exit))]

pub mod connections;
pub mod definitions;
pub mod diagnostic;
pub mod document;
pub mod edit;
pub mod export;
pub mod library;
pub mod shadergraph;
pub mod source;
pub mod synthetic;
pub mod traverse;
pub mod types;
pub mod validate;
pub mod xml;

pub use definitions::{DefRef, Definitions};
pub use diagnostic::{Code, Diagnostic, Severity};
pub use document::{
    Document, EditError, Element, ElementId, ElementKind, GeomPropDef, Implementation, Input, Interface, Node, NodeDef,
    NodeGraph, Output, Port, Position, Token, TypeDef,
};
pub use source::{FileId, LineCol, Origin, SourceFile, Span};
pub use validate::validate;
pub use xml::{
    ReadError, ReadOptions, WriteOptions, read_bytes, read_file, read_str, write_file, write_string, write_to,
};
