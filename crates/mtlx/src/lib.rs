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
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

// The document model, reading and writing, definitions and validation are
// the crate root's (every task starts there); each other capability is a
// module whose items have that one path. See docs/architecture.md.
mod definitions;
mod document;
mod source;
mod validate;
mod xml;

pub mod connections;
pub mod diagnostic;
pub mod edit;
pub mod export;
pub mod library;
pub mod shadergraph;
pub mod traverse;
pub mod types;

#[cfg(feature = "internals")]
#[doc(hidden)]
pub mod synthetic;

pub use definitions::{Definitions, NodeDefMatch};
pub use document::{
    Children, Descendants, Document, EditError, Element, ElementId, ElementKind, ElementRef, GeomPropDef,
    Implementation, Input, Interface, Node, NodeDef, NodeGraph, Output, Port, Position, Token, TypeDef,
    increment_name, parse_version,
};
pub use source::{FileId, LineCol, LineIndex, Origin, SourceFile, Span};
pub use validate::{is_valid, validate};
pub use xml::{
    ReadError, ReadOptions, WriteOptions, read_bytes, read_file, read_str, replace_file, write_file, write_string,
    write_to,
};

/// Not part of the API: what the crate's own tests, benchmarks and
/// examples reach inside it (behind the `internals` feature).
#[cfg(feature = "internals")]
#[doc(hidden)]
pub mod internals {
    pub use crate::export::layout::{Layout, Point, Rect};
    pub use crate::xml::read::{read_bytes_fast, read_bytes_quick_xml, scan_fast_only};

    /// The layout an SVG diagram is drawn from.
    pub fn layout_of(diagram: &crate::export::Diagram, direction: crate::export::Direction) -> Layout {
        crate::export::svg::layout_of(diagram, direction)
    }
}
