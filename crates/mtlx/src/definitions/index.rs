//! The per-document index of definitions, built in one pass.

use super::Definitions;
use super::candidates::CandidateCache;
use crate::document::{Document, ElementId, ElementKind};
use rustc_hash::FxHashMap;

/// Nodedefs, implementations and implementation-named graphs of one
/// document, keyed as MaterialX's `Document::Cache` keys them (by
/// namespace-qualified names), each list in document order.
#[derive(Clone, Debug, Default)]
pub struct DefinitionIndex {
    nodedefs_by_node: FxHashMap<String, Vec<ElementId>>,
    implementations_by_nodedef: FxHashMap<String, Vec<ElementId>>,
    /// `<implementation nodegraph="X">`: the first implementation naming graph X.
    implementation_by_graph: FxHashMap<String, ElementId>,
    /// Nodedefs passing the node-independent checks, per node signature.
    pub(super) candidates: CandidateCache,
}

impl DefinitionIndex {
    /// Indexes every definition element of `doc` (in document order, as
    /// MaterialX's cache walks the whole tree).
    pub fn build(doc: &Document) -> DefinitionIndex {
        let mut index = DefinitionIndex::default();
        for id in doc.all_elements() {
            match doc.kind(id) {
                ElementKind::NodeDef => {
                    if let Some(node) = doc.attribute(id, "node").filter(|n| !n.is_empty()) {
                        let key = Definitions::qualified_name(doc, id, node);
                        index.nodedefs_by_node.entry(key).or_default().push(id);
                    }
                }
                ElementKind::Implementation | ElementKind::NodeGraph => {
                    if let Some(nd) = doc.attribute(id, "nodedef").filter(|n| !n.is_empty()) {
                        let key = Definitions::qualified_name(doc, id, nd);
                        index.implementations_by_nodedef.entry(key).or_default().push(id);
                    }
                    if doc.kind(id) == ElementKind::Implementation {
                        if let Some(g) = doc.attribute(id, "nodegraph").filter(|g| !g.is_empty()) {
                            let key = Definitions::qualified_name(doc, id, g);
                            index.implementation_by_graph.entry(key).or_insert(id);
                        }
                    }
                }
                _ => {}
            }
        }
        index
    }

    /// The nodedefs whose (qualified) `node` is `category`.
    pub fn nodedefs_for(&self, category: &str) -> &[ElementId] {
        self.nodedefs_by_node.get(category).map_or(&[], Vec::as_slice)
    }

    /// The implementations and nodegraphs whose (qualified) `nodedef` is `nodedef`.
    pub fn implementations_for(&self, nodedef: &str) -> &[ElementId] {
        self.implementations_by_nodedef.get(nodedef).map_or(&[], Vec::as_slice)
    }

    /// The implementation whose `nodegraph` names graph `graph`.
    pub fn implementation_naming_graph(&self, graph: &str) -> Option<ElementId> {
        self.implementation_by_graph.get(graph).copied()
    }

    /// Every node category with at least one nodedef.
    pub fn categories(&self) -> impl Iterator<Item = &str> {
        self.nodedefs_by_node.keys().map(String::as_str)
    }
}
