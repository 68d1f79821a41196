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
//! ## The everyday tasks
//! Read a file, find a node by its path, walk upstream from it, flatten,
//! write:
//! ```
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! # let dir = tempfile::tempdir()?;
//! # let path = dir.path().join("look.mtlx");
//! # std::fs::write(&path, r#"<?xml version="1.0"?>
//! # <materialx version="1.39">
//! #   <nodegraph name="tint">
//! #     <constant name="base" type="color3"><input name="value" type="color3" value="0.8, 0.2, 0.1" /></constant>
//! #     <multiply name="scaled" type="color3">
//! #       <input name="in1" type="color3" nodename="base" />
//! #       <input name="in2" type="float" value="0.5" />
//! #     </multiply>
//! #     <output name="out" type="color3" nodename="scaled" />
//! #   </nodegraph>
//! #   <standard_surface name="surface" type="surfaceshader">
//! #     <input name="base_color" type="color3" nodegraph="tint" output="out" />
//! #   </standard_surface>
//! # </materialx>
//! # "#)?;
//! use mtlx::{ReadOptions, WriteOptions};
//!
//! // Read a file (the standard libraries attach with `library::load_shared`).
//! let mut doc = mtlx::read_file(&path, &ReadOptions::default())?;
//!
//! // Find a node by its path, and ask what feeds one of its inputs.
//! let scaled = doc.find("tint/scaled").and_then(|e| e.as_node()).ok_or("no such node")?;
//! let in1 = scaled.input("in1").ok_or("no input in1")?;
//! assert_eq!(in1.connected_node().map(|n| n.name()), Some("base"));
//!
//! // Walk upstream from the shader, across the nodegraph's boundary.
//! let surface = doc.find("surface").and_then(|e| e.as_node()).ok_or("no surface")?;
//! let mut upstream = Vec::new();
//! for edge in surface.upstream() {
//!     upstream.push(mtlx::traverse::path_of(&doc, edge?.upstream));
//! }
//! assert_eq!(upstream, ["tint/scaled", "tint/base"]);
//!
//! // Flatten: the compound nodegraph's nodes move to the document.
//! let tint = doc.find_path("tint").ok_or("no graph")?;
//! mtlx::edit::flatten_nodegraph(&mut doc, tint)?;
//! assert!(doc.find("scaled").is_some() && doc.find("tint").is_none());
//!
//! // Write it back, atomically.
//! mtlx::write_file(&doc, &WriteOptions::default(), &path)?;
//! assert!(std::fs::read_to_string(&path)?.contains(r#"<multiply name="scaled""#));
//! # Ok(())
//! # }
//! ```
//!
//! A document read and written unchanged is the same text:
//! ```
//! use mtlx::{read_str, write_string, ReadOptions, WriteOptions};
//! let text = "<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n  <constant name=\"c\" type=\"float\" />\n</materialx>\n";
//! let doc = read_str(text, "example.mtlx", &ReadOptions::default()).unwrap();
//! let c = doc.find_path("c").unwrap();
//! assert_eq!(doc.category(c), "constant");
//! assert_eq!(write_string(&doc, &WriteOptions::default()), text);
//! ```
//!
//! ## Where things are
//! The crate root has the document model ([`Document`], its typed views,
//! [`ElementRef`]), reading and writing, [`Definitions`] and [`validate`].
//! Each other capability is a module: [`connections`] (what a port is
//! connected to, and changing it), [`traverse`], [`edit`] (flatten, group,
//! publish, complete), [`shadergraph`], [`export`] (Mermaid, DOT, SVG,
//! JSON), [`library`] (finding and loading the data libraries), [`types`]
//! and [`diagnostic`].

#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![cfg_attr(not(test), deny(clippy::print_stdout, clippy::print_stderr, clippy::exit))]
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

/// `with_<field>` methods for an options struct: `#[non_exhaustive]`
/// keeps struct literals out of other crates, so that fields can be added,
/// and these (after `Default`) are how they set one.
macro_rules! option_setters {
    ($type:ident { $($setter:ident => $field:ident: $ty:ty),+ $(,)? }) => {
        impl $type {
            $(
                #[doc = concat!("These options with [`", stringify!($field), "`](Self::", stringify!($field), ") set to `value`.")]
                #[must_use]
                pub fn $setter(mut self, value: $ty) -> Self {
                    self.$field = value;
                    self
                }
            )+
        }
    };
}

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

pub use definitions::{Definitions, GraphSummary, NodeDefMatch, Summary};
pub use document::{
    Children, Descendants, Document, EditError, Element, ElementId, ElementKind, ElementRef, GeomPropDef,
    Implementation, Input, Interface, LookupError, Node, NodeDef, NodeGraph, Output, Port, Position, Token, TypeDef,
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

/// The README's example, compiled with the doctests so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
struct ReadmeExample;
