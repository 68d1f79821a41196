//! Diagrams of a document's graphs: Mermaid, Graphviz DOT, SVG laid out
//! here, a self-contained HTML page around that SVG, and JSON.
//!
//! Every format draws one [`Diagram`] (see [the diagram model](#the-diagram-model)): the nodes, nodegraph
//! clusters and edges of the upstream traversal from one root or from every
//! root, plus the edges from interface inputs. Renderers never look at the
//! document; building the model is the only place that does, and it goes
//! through [`crate::traverse`] and [`crate::connections`].
//!
//! ```
//! use mtlx::{read_str, ReadOptions};
//! use mtlx::export::{mermaid, Diagram, DiagramOptions, Direction};
//! let doc = read_str(r#"<materialx version="1.39">
//!   <nodegraph name="g">
//!     <input name="i" type="float" value="1" />
//!     <multiply name="m" type="float"><input name="in1" type="float" interfacename="i" /></multiply>
//!     <output name="out" type="float" nodename="m" />
//!   </nodegraph>
//! </materialx>"#, "doc.mtlx", &ReadOptions::default()).unwrap();
//! let diagram = Diagram::of_document(&doc, DiagramOptions::default());
//! let text = mermaid::render(&diagram, Direction::TD);
//! assert!(text.contains("g_m[g/m] --> g_out[g/out]"));
//! assert!(text.contains("g_i([g/i]) ==.in1==> g_m[g/m]"));
//! ```
//!
//! ## The diagram model
//! The diagram model every renderer draws: nodes, nodegraph clusters and
//! edges, built once from a document's upstream traversal.
//!
//! The edges are those of [`Upstream`](crate::traverse::Upstream) (MaterialX's `traverseGraph`) from
//! each root, plus the *interface edges*: for each node the walk reaches,
//! an edge from every interface input one of its inputs is bound to
//! (`interfacename`). Each interface edge comes right after the traversal
//! edge that first reached its node, which is the order of the
//! graph-handling document's diagrams. Several roots share nodes and edges:
//! each is drawn once.

pub mod dot;
pub mod html;
pub mod json;
pub(crate) mod layout;
pub mod mermaid;
mod model;
pub mod svg;

pub use model::{Cluster, Diagram, DiagramEdge, DiagramNode, DiagramOptions, EdgeKind, NodeKind, PortInfo};

/// Which way the graph flows, upstream to downstream (Mermaid's names).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Top to bottom.
    #[default]
    TD,
    /// Left to right.
    LR,
    /// Bottom to top.
    BT,
    /// Right to left.
    RL,
}

impl Direction {
    /// Mermaid's name of the direction.
    pub fn mermaid(self) -> &'static str {
        match self {
            Direction::TD => "TD",
            Direction::LR => "LR",
            Direction::BT => "BT",
            Direction::RL => "RL",
        }
    }

    /// Graphviz's `rankdir`.
    pub fn rankdir(self) -> &'static str {
        match self {
            Direction::TD => "TB",
            Direction::LR => "LR",
            Direction::BT => "BT",
            Direction::RL => "RL",
        }
    }

    /// Whether ranks run horizontally (LR, RL).
    pub fn is_horizontal(self) -> bool {
        matches!(self, Direction::LR | Direction::RL)
    }
}

/// The values shown for a node with [`Diagram::show_values`]: its
/// unconnected inputs that hold a value, as `name = value`.
pub fn value_lines(node: &DiagramNode) -> Vec<String> {
    node.inputs
        .iter()
        .filter(|p| p.binding.is_none())
        .filter_map(|p| p.value.as_ref().map(|v| format!("{} = {}", p.name, v)))
        .collect()
}
