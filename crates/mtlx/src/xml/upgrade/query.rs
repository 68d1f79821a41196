//! What the upgrade asks of a document while it changes it: where a port
//! connects, which ports connect to a node, which nodedef a legacy
//! shaderref names. Each answer follows the MaterialX 1.39.5 call the
//! upgrade makes (`Input::getConnectedNode`, `Node::getDownstreamPorts`,
//! `getShaderNodeDef`...) and is computed on the document as it is at the
//! time of the call, restricted to the scope being upgraded. Namespaces
//! (qualified names) are not resolved: names are matched as written.

use super::scope::{Scope, attr, type_of};
use crate::document::{Document, ElementId, ElementKind};
use rustc_hash::{FxHashMap, FxHashSet};

/// How deep interface-name indirections are followed; MaterialX recurses
/// without a limit (and overflows its stack on a loop).
const MAX_INDIRECTIONS: usize = 64;

/// The nearest graph element above `id` (MaterialX's
/// `getAncestorOfType<GraphElement>` for an element that is not a graph).
pub(super) fn graph_of(doc: &Document, id: ElementId) -> ElementId {
    doc.enclosing_graph(id)
}

/// The node called `name` in `graph` (MaterialX's `GraphElement::getNode`).
pub(super) fn node_in(doc: &Document, scope: Scope, graph: ElementId, name: &str) -> Option<ElementId> {
    scope.child_of_kind(doc, graph, name, ElementKind::Node)
}

/// The node a port is connected to: `Input::getConnectedNode` for inputs,
/// `PortElement::getConnectedNode` for outputs.
pub(super) fn connected_node(doc: &Document, scope: Scope, port: ElementId) -> Option<ElementId> {
    connected_node_at(doc, scope, port, 0)
}

fn connected_node_at(doc: &Document, scope: Scope, port: ElementId, depth: usize) -> Option<ElementId> {
    if doc.kind(port) == ElementKind::Input {
        // An interface name bound to a connected graph input follows it.
        let interface = attr(doc, port, "interfacename");
        if !interface.is_empty() && depth < MAX_INDIRECTIONS {
            let graph = graph_of(doc, port);
            if let Some(graph_input) = scope.child_of_kind(doc, graph, interface, ElementKind::Input) {
                if doc.has_attribute(graph_input, "nodename") || doc.has_attribute(graph_input, "nodegraph") {
                    return connected_node_at(doc, scope, graph_input, depth + 1);
                }
            }
        }
        // An input of a compound nodegraph names a node at document level.
        let parent = doc.parent(port)?;
        if doc.kind(parent) == ElementKind::NodeGraph {
            if let Some(node) = node_in(doc, scope, ElementId::ROOT, attr(doc, port, "nodename")) {
                return Some(node);
            }
        }
        // A connection through an output goes to that output's node.
        if let Some(out) = connected_output(doc, scope, port) {
            if let Some(node) = node_in(doc, scope, graph_of(doc, out), attr(doc, out, "nodename")) {
                return Some(node);
            }
        }
    }
    node_in(doc, scope, graph_of(doc, port), attr(doc, port, "nodename"))
}

/// The output a port is connected to (MaterialX's `PortElement::getConnectedOutput`).
pub(super) fn connected_output(doc: &Document, scope: Scope, port: ElementId) -> Option<ElementId> {
    let output_name = attr(doc, port, "output");
    // The scope the connected element is looked for in: the port's
    // element's parent, then the document.
    let near = doc.parent(port).and_then(|p| doc.parent(p)).unwrap_or(ElementId::ROOT);
    let resolve = |name: &str, kind: ElementKind| {
        scope.child_of_kind(doc, near, name, kind).or_else(|| scope.child_of_kind(doc, ElementId::ROOT, name, kind))
    };
    let owner = if doc.has_attribute(port, "nodegraph") {
        resolve(attr(doc, port, "nodegraph"), ElementKind::NodeGraph)
    } else if doc.has_attribute(port, "nodename") {
        resolve(attr(doc, port, "nodename"), ElementKind::Node)
    } else {
        None
    };
    let found = owner.and_then(|owner| {
        let first = doc.children_of_kind(owner, ElementKind::Output).next()?;
        if output_name.is_empty() { Some(first) } else { doc.child_of_kind(owner, output_name, ElementKind::Output) }
    });
    found.or_else(|| scope.child_of_kind(doc, ElementId::ROOT, output_name, ElementKind::Output))
}

/// Every port of the scope, by the name it refers to: its `nodename`, or
/// else its `nodegraph`, as MaterialX's document cache indexes them for
/// `getMatchingPorts`. Built once for a pass; ports re-targeted by the pass
/// are added with [`PortIndex::retarget`].
pub(super) struct PortIndex {
    by_name: FxHashMap<String, Vec<ElementId>>,
}

impl PortIndex {
    /// Indexes the scope's ports as they are now.
    pub(super) fn build(doc: &Document, scope: Scope) -> PortIndex {
        let mut by_name: FxHashMap<String, Vec<ElementId>> = FxHashMap::default();
        let mut walk = scope.walk();
        while let Some(id) = walk.next(doc) {
            if !doc.kind(id).is_port() {
                continue;
            }
            let key = match attr(doc, id, "nodename") {
                "" => attr(doc, id, "nodegraph"),
                name => name,
            };
            if !key.is_empty() {
                by_name.entry(key.to_owned()).or_default().push(id);
            }
        }
        PortIndex { by_name }
    }

    /// Records that `port` now refers to `name`.
    pub(super) fn retarget(&mut self, port: ElementId, name: &str) {
        self.by_name.entry(name.to_owned()).or_default().push(port);
    }

    /// The ports connected to `node` (MaterialX's `Node::getDownstreamPorts`;
    /// its order, by name, is not needed by any caller).
    pub(super) fn downstream(&self, doc: &Document, scope: Scope, node: ElementId) -> Vec<ElementId> {
        let Some(candidates) = self.by_name.get(doc.name(node)) else {
            return Vec::new();
        };
        let mut ports: Vec<ElementId> = candidates
            .iter()
            .copied()
            .filter(|&p| doc.is_live(p) && connected_node(doc, scope, p) == Some(node))
            .collect();
        ports.sort_unstable();
        ports.dedup();
        ports
    }
}

/// The elements `id` inherits from, itself first, following `inherit` at
/// document level (MaterialX's `traverseInheritance`), cycles cut.
pub(super) fn inheritance(doc: &Document, scope: Scope, id: ElementId) -> Vec<ElementId> {
    let mut chain = vec![id];
    let mut cur = id;
    loop {
        let name = attr(doc, cur, "inherit");
        let Some(next) = scope.child(doc, ElementId::ROOT, name) else {
            break;
        };
        if chain.contains(&next) || doc.category(next) != doc.category(id) {
            break;
        }
        chain.push(next);
        cur = next;
    }
    chain
}

/// The children of `kind` of an interface and of what it inherits from,
/// the first of each name (MaterialX's `getActiveInputs`/`getActiveOutputs`).
pub(super) fn active_children(
    doc: &Document,
    scope: Scope,
    id: ElementId,
    keep: impl Fn(ElementKind) -> bool,
) -> Vec<ElementId> {
    let mut seen: FxHashSet<&str> = FxHashSet::default();
    let mut out = Vec::new();
    for element in inheritance(doc, scope, id) {
        for child in doc.children(element) {
            if keep(doc.kind(child)) && seen.insert(doc.name(child)) {
                out.push(child);
            }
        }
    }
    out
}

/// A nodedef's type: that of its one output, `multioutput` for several,
/// `color3` for none (MaterialX's `NodeDef::getType`).
pub(super) fn nodedef_type(doc: &Document, scope: Scope, nodedef: ElementId) -> String {
    let outputs = active_children(doc, scope, nodedef, |k| k == ElementKind::Output);
    match outputs.as_slice() {
        [] => "color3".to_owned(),
        [one] => type_of(doc, *one).to_owned(),
        _ => "multioutput".to_owned(),
    }
}

/// MaterialX's `targetStringsMatch`: an empty target matches any; else the
/// comma-separated lists share an entry.
fn targets_match(a: &str, b: &str) -> bool {
    if a.is_empty() || b.is_empty() {
        return true;
    }
    let left: Vec<&str> = a.split(',').filter(|s| !s.is_empty()).collect();
    b.split(',').filter(|s| !s.is_empty()).any(|s| left.contains(&s))
}

/// MaterialX's `isVersionCompatible`: the same version, or no version asked
/// and the nodedef is the default one.
fn version_compatible(doc: &Document, nodedef: ElementId, version: &str) -> bool {
    attr(doc, nodedef, "version") == version || (version.is_empty() && attr(doc, nodedef, "isdefaultversion") == "true")
}

/// The nodedef a legacy `<shaderref>` stands for (`getShaderNodeDef` of
/// MaterialX's upgrade): the one its `nodedef` names, or else the first
/// nodedef for its `node` whose target, version and type fit.
pub(super) fn shader_nodedef(doc: &Document, scope: Scope, shaderref: ElementId) -> Option<ElementId> {
    if doc.has_attribute(shaderref, "nodedef") {
        return scope.child_of_kind(doc, ElementId::ROOT, attr(doc, shaderref, "nodedef"), ElementKind::NodeDef);
    }
    if !doc.has_attribute(shaderref, "node") {
        return None;
    }
    let node = attr(doc, shaderref, "node");
    let type_name = attr(doc, shaderref, "type");
    let target = attr(doc, shaderref, "target");
    let version = attr(doc, shaderref, "version");
    scope.children_of_kind(doc, ElementId::ROOT, ElementKind::NodeDef).into_iter().find(|&nd| {
        attr(doc, nd, "node") == node
            && targets_match(attr(doc, nd, "target"), target)
            && version_compatible(doc, nd, version)
            && (type_name.is_empty() || nodedef_type(doc, scope, nd) == type_name)
    })
}

/// The nodes upstream of `node`, following every input's connection as
/// MaterialX's `traverseGraph` does, each once, `node` itself excluded
/// unless a cycle leads back to it. `visit` runs on each before its own
/// inputs are followed, so connections it adds are followed too.
pub(super) fn for_each_upstream(
    doc: &mut Document,
    scope: Scope,
    node: ElementId,
    mut visit: impl FnMut(&mut Document, ElementId),
) {
    let mut seen: FxHashSet<ElementId> = FxHashSet::default();
    seen.insert(node);
    let mut stack: Vec<ElementId> = Vec::new();
    let expand = |doc: &Document, from: ElementId, stack: &mut Vec<ElementId>| {
        let ups: Vec<ElementId> =
            doc.children_of_kind(from, ElementKind::Input).filter_map(|i| connected_node(doc, scope, i)).collect();
        stack.extend(ups.into_iter().rev());
    };
    expand(doc, node, &mut stack);
    while let Some(up) = stack.pop() {
        if !seen.insert(up) {
            continue;
        }
        visit(doc, up);
        expand(doc, up, &mut stack);
    }
}
