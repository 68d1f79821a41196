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
        match top_level_definitions(doc) {
            Some(found) => found.into_iter().for_each(|id| index.add(doc, id)),
            None => doc.all_elements().for_each(|id| index.add(doc, id)),
        }
        index
    }

    /// Records `id` if it is a definition element.
    pub(super) fn add(&mut self, doc: &Document, id: ElementId) {
        match doc.kind(id) {
            ElementKind::NodeDef => {
                if let Some(node) = doc.attribute(id, "node").filter(|n| !n.is_empty()) {
                    let key = Definitions::qualified_name(doc, id, node);
                    self.nodedefs_by_node.entry(key).or_default().push(id);
                }
            }
            ElementKind::Implementation | ElementKind::NodeGraph => {
                if let Some(nd) = doc.attribute(id, "nodedef").filter(|n| !n.is_empty()) {
                    let key = Definitions::qualified_name(doc, id, nd);
                    self.implementations_by_nodedef.entry(key).or_default().push(id);
                }
                if doc.kind(id) == ElementKind::Implementation {
                    if let Some(g) = doc.attribute(id, "nodegraph").filter(|g| !g.is_empty()) {
                        let key = Definitions::qualified_name(doc, id, g);
                        self.implementation_by_graph.entry(key).or_insert(id);
                    }
                }
            }
            _ => {}
        }
    }

    /// Every key with its elements, sorted: for tests comparing two builds.
    #[cfg(test)]
    pub(super) fn listing(&self) -> Vec<(String, Vec<ElementId>)> {
        let mut out: Vec<(String, Vec<ElementId>)> = Vec::new();
        for (key, ids) in self.nodedefs_by_node.iter().chain(&self.implementations_by_nodedef) {
            out.push((key.clone(), ids.clone()));
        }
        for (key, &id) in &self.implementation_by_graph {
            out.push((format!("graph {key}"), vec![id]));
        }
        out.sort();
        out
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
}

/// The definition elements ([`Document::is_definition`]), in document
/// order, found without walking the tree, when all of them are children
/// of the document and its children's records
/// are in document order (as reading leaves them); `None` otherwise, and
/// the caller walks the tree.
///
/// One pass over the records, each looked at independently: on a large
/// document of nodes (150 000 elements, no definition) walking the tree
/// is ten times slower, one dependent load after another.
pub(super) fn top_level_definitions(doc: &Document) -> Option<Vec<ElementId>> {
    let mut found = Vec::new();
    // The last child of the document met so far: each next one must name
    // it as its previous sibling.
    let mut last_top: Option<ElementId> = None;
    for i in 1..doc.arena_len() {
        let id = ElementId::from_index(i);
        if !doc.is_live(id) {
            continue;
        }
        let top = doc.parent(id) == Some(ElementId::ROOT);
        if top {
            if doc.prev_sibling(id) != last_top {
                return None;
            }
            last_top = Some(id);
        }
        // Nested compound graphs are common, and no definition: only the
        // elements that are must be at the top.
        if doc.is_definition(id) {
            if !top {
                return None;
            }
            found.push(id);
        }
    }
    (doc.last_child(ElementId::ROOT) == last_top).then_some(found)
}
