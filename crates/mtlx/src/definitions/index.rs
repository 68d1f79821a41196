//! The per-document index of definitions, built in one pass.

use super::Definitions;
use super::candidates::CandidateCache;
use crate::document::{Change, Document, ElementId, ElementKind, Phase, Sym};
use rustc_hash::FxHashMap;

/// What an edit leaves of a document's definition index
/// ([`DefinitionIndex::staleness`]).
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Staleness {
    /// All of it holds.
    None,
    /// What it records holds, but not its cache of the candidate nodedefs
    /// of each kind of node (which reads nodedefs' versions, targets and
    /// outputs, and the data library's nodedefs).
    Candidates,
    /// It must be built again.
    All,
}

/// The attributes of a definition element that decide where the index
/// records it (its keys, or whether it is recorded at all).
const KEY_ATTRIBUTES: [&str; 7] = ["node", "nodedef", "nodegraph", "namespace", "name", "inherit", "target"];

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

    /// What `change` (told in `phase`, see [`crate::document::Change`])
    /// leaves of the index of `doc`: the index reads definition elements
    /// (and, for a nodegraph, whether it names a nodedef), and its
    /// candidate cache reads nodedefs and their children. Ordinary graph
    /// edits keep it whole: flattening copies compound graphs by the
    /// thousand, and rebuilding the index after each would be quadratic.
    pub(crate) fn staleness(doc: &Document, phase: Phase, change: Change<'_>) -> Staleness {
        match (phase, change) {
            (Phase::After, Change::Attribute { id, .. } | Change::Rebound { id, .. }) => {
                let kind = doc.kind(id);
                if !is_definition_kind(kind) && kind != ElementKind::NodeGraph {
                    // Most edits: a port's attributes, whatever their names.
                    return under_nodedef(doc, id);
                }
                change.attribute_names().map(|name| attribute_staleness(doc, id, name)).max().unwrap_or(Staleness::None)
            }
            // A subtree is looked at while it is in place: before it goes
            // or moves (a move within a scope reorders definitions), after
            // it is made.
            (Phase::After, Change::Added(top)) | (Phase::Before, Change::Removed(top)) => subtree_staleness(doc, top),
            (Phase::Before, Change::Moved { id, to, .. }) => {
                let into_nodedef =
                    if doc.kind(to) == ElementKind::NodeDef { Staleness::Candidates } else { Staleness::None };
                subtree_staleness(doc, id).max(into_nodedef)
            }
            (Phase::After, Change::Renamed(id)) => {
                if is_definition_kind(doc.kind(id)) {
                    Staleness::All
                } else {
                    under_nodedef(doc, id)
                }
            }
            // Definitions are found by category (a nodedef's `node`, a
            // node's category), and kinds may change with it.
            (Phase::After, Change::Category(_)) => Staleness::All,
            // The index records the document's own definitions; the
            // candidates hold the library's too.
            (Phase::After, Change::Library) => Staleness::Candidates,
            _ => Staleness::None,
        }
    }

    /// Empties the cache of candidate nodedefs ([`Staleness::Candidates`]).
    pub(crate) fn forget_candidates(&mut self) {
        self.candidates = CandidateCache::default();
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
    pub(crate) fn listing(&self) -> Vec<(String, Vec<ElementId>)> {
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

/// Whether elements of `kind` are definitions whatever their attributes
/// say (the document counts: its `namespace` qualifies every key).
fn is_definition_kind(kind: ElementKind) -> bool {
    matches!(
        kind,
        ElementKind::NodeDef
            | ElementKind::Implementation
            | ElementKind::TargetDef
            | ElementKind::TypeDef
            | ElementKind::Document
    )
}

/// What setting or removing attribute `name` of `id` leaves of the index.
fn attribute_staleness(doc: &Document, id: ElementId, name: &str) -> Staleness {
    let kind = doc.kind(id);
    if (is_definition_kind(kind) || kind == ElementKind::NodeGraph) && KEY_ATTRIBUTES.contains(&name) {
        return Staleness::All;
    }
    if kind == ElementKind::NodeDef {
        // Its version, default version, type...: what candidates check.
        return Staleness::Candidates;
    }
    under_nodedef(doc, id)
}

/// What adding, removing or moving the subtree of `top` leaves of the index.
fn subtree_staleness(doc: &Document, top: ElementId) -> Staleness {
    match doc.kind(top) {
        kind if is_definition_kind(kind) => Staleness::All,
        kind if kind.is_trivia() => Staleness::None,
        // Any element may hold one (edits can put a nodegraph in a node):
        // the subtree is walked, which costs what the edit itself costs.
        _ if doc.holds_definitions(top) => Staleness::All,
        _ => under_nodedef(doc, top),
    }
}

/// [`Staleness::Candidates`] for a child of a nodedef (an output's type is
/// the nodedef's type), else none.
fn under_nodedef(doc: &Document, id: ElementId) -> Staleness {
    match doc.parent(id) {
        Some(p) if doc.kind(p) == ElementKind::NodeDef => Staleness::Candidates,
        _ => Staleness::None,
    }
}

impl Document {
    /// Whether the subtree of `top` holds an element the definition index
    /// records: a nodedef, an implementation (a nodegraph naming a nodedef
    /// included), a targetdef or a typedef.
    pub(crate) fn holds_definitions(&self, top: ElementId) -> bool {
        self.descendants(top).any(|e| self.is_definition(e))
    }

    /// Whether `id` is an element the definition index records (see
    /// [`Document::holds_definitions`]).
    pub(crate) fn is_definition(&self, id: ElementId) -> bool {
        match self.kind(id) {
            ElementKind::NodeDef | ElementKind::Implementation | ElementKind::TargetDef | ElementKind::TypeDef => true,
            ElementKind::NodeGraph => self.attribute_by_symbol(id, Sym::NODEDEF).is_some_and(|n| !n.is_empty()),
            _ => false,
        }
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
