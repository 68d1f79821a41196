//! What a document holds, at a glance: `mtlx info`'s answer, and any
//! tool's that wants the same.

use std::collections::BTreeMap;

use super::Definitions;
use crate::document::{Document, ElementId, ElementKind, ElementRef};

/// What a document holds: counts by category, its materials, its
/// nodegraphs and what kind each is, and how its nodes resolve against
/// their definitions. Made by [`Document::summary`].
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct Summary {
    /// How many elements of each category, node instances counted together
    /// under `node`; the document itself and trivia left out.
    pub counts: BTreeMap<String, usize>,
    /// The material nodes ([`Document::materials`]).
    pub materials: Vec<ElementId>,
    /// Every nodegraph, in document order.
    pub nodegraphs: Vec<GraphSummary>,
    /// Every node instance with the nodedef it resolves to (`None`: no
    /// definition matches), in document order.
    pub nodes: Vec<(ElementId, Option<ElementRef>)>,
    /// The nodes whose definition is implemented by a nodegraph: what
    /// flattening would expand.
    pub graph_implemented_nodes: Vec<ElementId>,
}

/// One nodegraph of a [`Summary`].
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct GraphSummary {
    /// The nodegraph.
    pub graph: ElementId,
    /// Whether it implements a nodedef (a functional graph) rather than
    /// being part of the document's own graph (a compound one). A
    /// `nodedef` attribute makes it functional even when it names nothing.
    pub functional: bool,
    /// The nodedef it implements, when that is found.
    pub nodedef: Option<ElementRef>,
}

impl Summary {
    /// The nodes that resolve to no definition.
    pub fn undefined_nodes(&self) -> impl Iterator<Item = ElementId> + '_ {
        self.nodes.iter().filter(|(_, nd)| nd.is_none()).map(|&(n, _)| n)
    }
}

impl Document {
    /// What the document holds (see [`Summary`]), its definitions looked
    /// up in its library too.
    pub fn summary(&self) -> Summary {
        let defs = Definitions::of(self);
        let mut counts: BTreeMap<String, usize> = BTreeMap::new();
        let mut nodes = Vec::new();
        let mut graph_implemented_nodes = Vec::new();
        let mut nodegraphs = Vec::new();
        for e in self.all_elements() {
            let kind = self.kind(e);
            let key = if kind == ElementKind::Node { "node" } else { self.category(e) };
            *counts.entry(key.to_owned()).or_default() += 1;
            match kind {
                ElementKind::Node => {
                    let nodedef = defs.nodedef(e);
                    let by_graph = nodedef.and_then(|nd| defs.implementation(nd, "")).and_then(|i| i.get(self));
                    if by_graph.is_some_and(|i| i.kind() == ElementKind::NodeGraph) {
                        graph_implemented_nodes.push(e);
                    }
                    nodes.push((e, nodedef));
                }
                ElementKind::NodeGraph => {
                    let graph = ElementRef::local(e);
                    let functional = defs.is_functional(graph);
                    let nodedef = if functional { defs.nodegraph_nodedef(graph) } else { None };
                    nodegraphs.push(GraphSummary { graph: e, functional, nodedef });
                }
                _ => {}
            }
        }
        let materials = self.materials().map(|m| m.id()).collect();
        Summary { counts, materials, nodegraphs, nodes, graph_implemented_nodes }
    }
}
