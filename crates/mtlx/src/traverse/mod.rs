//! Graph traversal, upstream and downstream, across nodegraph boundaries.
//!
//! An [`Edge`] is a (upstream, connecting, downstream) triple, as MaterialX's
//! `Edge`: the connecting element is the downstream node's input, or `None`
//! for the edge from an output to its node.
//!
//! - [`Upstream`] walks from an output or a node towards what feeds it and
//!   yields exactly the edges of MaterialX 1.39.5's `traverseGraph`, in its
//!   order: depth first, inputs in declaration order, each distinct edge
//!   once, a node reached again yielded but not expanded again. It enters a
//!   compound nodegraph through the output an input names and leaves it
//!   through the interface inputs inner inputs are bound to; a node
//!   implemented by a functional nodegraph is a leaf unless
//!   [`UpstreamOptions::into_definitions`] asks to descend into its
//!   implementation. A cycle ends the walk with [`TraverseError::Cycle`],
//!   which carries the cycle's path.
//! - [`downstream_ports`] and [`Downstream`] go the other way, through the
//!   document's connection index (built once, kept right across edits):
//!   the ports a node or nodegraph feeds directly, and every edge from there
//!   on down.
//!
//! Traversal never reads `nodename`, `nodegraph` or `interfacename` itself:
//! every port is resolved by [`crate::connections`].
//!
//! ```
//! use mtlx::{read_str, ReadOptions};
//! use mtlx::traverse::{Upstream, UpstreamOptions};
//! let doc = read_str(r#"<materialx version="1.39">
//!   <constant name="c" type="float" />
//!   <multiply name="m" type="float"><input name="in1" type="float" nodename="c" /></multiply>
//!   <output name="out" type="float" nodename="m" />
//! </materialx>"#, "doc.mtlx", &ReadOptions::default()).unwrap();
//! let out = doc.find_path("out").unwrap();
//! let edges: Vec<_> = Upstream::new(&doc, out, UpstreamOptions::default())
//!     .map(|e| e.unwrap().paths(&doc))
//!     .collect();
//! assert_eq!(edges, vec![
//!     ("m".to_string(), None, "out".to_string()),
//!     ("c".to_string(), Some("m/in1".to_string()), "m".to_string()),
//! ]);
//! ```

mod downstream;
mod marks;
mod upstream;

pub use downstream::{Downstream, downstream_ports};
pub use upstream::{Upstream, UpstreamOptions, upstream_edges};

use crate::definitions::{Definitions, ElementRef};
use crate::document::{Document, ElementId, ElementKind};

/// One step of a traversal: `upstream` feeds `downstream` through
/// `connecting` (an input of `downstream`, or `None` when `downstream` is an
/// output fed by `upstream`, or a node descending into the output of the
/// functional graph that implements it).
///
/// Elements are [`ElementRef`]s because, when traversal descends into
/// definitions, they can belong to the data library.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub struct Edge {
    /// The element upstream (a node, or a functional graph's output).
    pub upstream: ElementRef,
    /// The input of `downstream` that makes the connection, if any.
    pub connecting: Option<ElementRef>,
    /// The element downstream (a node or an output).
    pub downstream: ElementRef,
}

impl Edge {
    /// The edge as name paths (upstream, connecting, downstream), each path
    /// taken in the element's own document.
    pub fn paths(&self, doc: &Document) -> (String, Option<String>, String) {
        (path_of(doc, self.upstream), self.connecting.map(|c| path_of(doc, c)), path_of(doc, self.downstream))
    }
}

/// The name path of an element of `doc` or of its data library.
pub fn path_of(doc: &Document, element: ElementRef) -> String {
    element.doc(doc).path(element.id)
}

/// Why a traversal stopped early.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum TraverseError {
    /// The walk came back to an element on its current path. `path` runs
    /// from the start of the walk to the element met again, which is both
    /// in the path and its last entry; `element` describes it as MaterialX
    /// does (`<category name="..." attr="...">`).
    #[error("Encountered cycle at element: {element} (path: {})", .names.join(" > "))]
    Cycle {
        /// The elements of the cycle's path, first to last.
        path: Vec<ElementRef>,
        /// Their name paths.
        names: Vec<String>,
        /// The element met again, as MaterialX's `Element::asString`.
        element: String,
    },
}

impl TraverseError {
    fn cycle(doc: &Document, path: Vec<ElementRef>) -> TraverseError {
        let names = path.iter().map(|&e| path_of(doc, e)).collect();
        let element = path.last().map(|&e| describe(doc, e)).unwrap_or_default();
        TraverseError::Cycle { path, names, element }
    }
}

/// An element as MaterialX's `Element::asString` prints it: its tag, name
/// and attributes in authored order.
pub fn describe(doc: &Document, element: ElementRef) -> String {
    let d = element.doc(doc);
    let mut out = format!("<{}", d.category(element.id));
    let name = d.name(element.id);
    if !name.is_empty() {
        out.push_str(&format!(" name=\"{name}\""));
    }
    for (k, v) in d.attributes(element.id) {
        out.push_str(&format!(" {k}=\"{v}\""));
    }
    out.push('>');
    out
}

/// The roots of a document, where evaluation starts: its document-scope
/// outputs, the outputs of its compound nodegraphs at document scope, and
/// its material nodes (type `material`), in that order, each group in
/// document order.
pub fn roots(doc: &Document) -> Vec<ElementId> {
    let defs = Definitions::of(doc);
    let top: Vec<ElementId> = doc.children(ElementId::ROOT).collect();
    let mut out: Vec<ElementId> = top.iter().copied().filter(|&e| doc.kind(e) == ElementKind::Output).collect();
    for &g in &top {
        if doc.kind(g) == ElementKind::NodeGraph && !defs.is_functional(ElementRef::local(g)) {
            out.extend(doc.children_of_kind(g, ElementKind::Output));
        }
    }
    out.extend(
        top.iter()
            .copied()
            .filter(|&e| doc.kind(e) == ElementKind::Node && doc.attribute(e, "type") == Some("material")),
    );
    out
}
