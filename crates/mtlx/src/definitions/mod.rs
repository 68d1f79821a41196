//! Definitions: which nodedef a node instantiates, and what implements it.
//!
//! Resolution follows MaterialX 1.39.5 exactly (materialx-reference.md §4):
//! - [`Definitions::nodedef`] is `Node::getNodeDef`: an explicit `nodedef`
//!   attribute wins unchecked; otherwise the candidates are the nodedefs for
//!   the node's namespace-qualified category, then its plain category, the
//!   data library's before the document's, each in declaration order, and
//!   the first whose target, version, output type and inputs all match wins.
//! - [`Definitions::implementation`] is `NodeDef::getImplementation`:
//!   `<implementation>` elements and nodegraphs naming the nodedef, library
//!   first; with no target the first one, otherwise the first whose target
//!   is the requested target or one it inherits from, then the first
//!   untargeted one. An `<implementation nodegraph="X">` stands for graph X.
//!
//! Each document keeps a [`DefinitionIndex`] (nodedefs by node category,
//! implementations by nodedef name, graphs named by implementations), built
//! once on first use and dropped only by edits to definition elements, so
//! resolving every node of a document is linear.
//!
//! Definitions can live in the document or in its data library; a
//! [`ElementRef`] says which.

mod candidates;
mod index;
mod summary;

pub use index::DefinitionIndex;
pub(crate) use index::Staleness;
pub use summary::{GraphSummary, Summary};

pub(crate) use candidates::CandidateKey;
pub(crate) use candidates::same as same_str;
use std::sync::Arc;

pub(crate) use crate::document::ElementRef;
use crate::document::{Document, ElementId, ElementKind, Sym};

/// The definition layer of one document: look-ups through its own index and
/// its library's.
#[derive(Copy, Clone)]
pub struct Definitions<'a> {
    doc: &'a Document,
    own: &'a DefinitionIndex,
    lib: Option<&'a DefinitionIndex>,
}

/// The attributes of a node that choose its nodedef, for
/// [`Definitions::nodedef_match_with`].
#[derive(Copy, Clone, Debug, Default)]
pub(crate) struct NodeFacts<'k> {
    /// A non-empty `nodedef` attribute.
    pub(crate) nodedef: Option<&'k str>,
    /// The nearest non-empty `namespace` of the node or its ancestors.
    pub(crate) namespace: Option<&'k str>,
    /// `type`, "" when absent.
    pub(crate) node_type: &'k str,
    /// `version`, "" when absent.
    pub(crate) version: &'k str,
}

/// The nodedef a node resolved to, with how well it matched.
#[derive(Copy, Clone, PartialEq, Eq, Debug)]
pub struct NodeDefMatch {
    /// The nodedef.
    pub nodedef: ElementRef,
    /// False when only a rough match was found (every check but the inputs).
    pub exact: bool,
}

impl<'a> Definitions<'a> {
    /// The definitions of `doc` (indexes built on first use).
    pub fn of(doc: &'a Document) -> Definitions<'a> {
        let own = doc.derived.definitions.get_or_init(|| DefinitionIndex::build(doc));
        let lib = doc.library().map(|l| l.derived.definitions.get_or_init(|| DefinitionIndex::build(l)));
        Definitions { doc, own, lib }
    }

    /// The document.
    pub fn document(self) -> &'a Document {
        self.doc
    }

    fn lib_doc(self) -> Option<&'a Document> {
        self.doc.library()
    }

    /// `name` qualified by the nearest `namespace` of `context` or its
    /// ancestors (`ns:name`), as MaterialX's `getQualifiedName`.
    pub fn qualified_name(doc: &Document, context: ElementId, name: &str) -> String {
        match Self::namespace_of(doc, context) {
            Some(ns) => format!("{ns}:{name}"),
            None => name.to_owned(),
        }
    }

    /// A top-level element of kind `kind` called `name`, as MaterialX's
    /// `resolveNameReference` from `context`: the qualified name first, then
    /// the plain one; the data library before the document.
    pub fn resolve_top_level(self, context: ElementRef, name: &str, kind: ElementKind) -> Option<ElementRef> {
        if name.is_empty() {
            return None;
        }
        let qualified = Self::qualified_name(context.doc(self.doc), context.id, name);
        let names: &[&str] = if qualified == name { &[name] } else { &[qualified.as_str(), name] };
        for n in names {
            if let Some(lib) = self.lib_doc() {
                if let Some(id) = lib.child_of_kind(ElementId::ROOT, n, kind) {
                    return Some(ElementRef::library(id));
                }
            }
            if let Some(id) = self.doc.child_of_kind(ElementId::ROOT, n, kind) {
                return Some(ElementRef::local(id));
            }
        }
        None
    }

    /// The nodedef called `name` (qualified from `context`).
    pub fn nodedef_named(self, context: ElementRef, name: &str) -> Option<ElementRef> {
        self.resolve_top_level(context, name, ElementKind::NodeDef)
    }

    /// Every nodedef for node category `category` (an exact key: pass a
    /// qualified name for namespaced definitions), library first.
    pub fn nodedefs_for(self, category: &str) -> impl Iterator<Item = ElementRef> + 'a {
        let lib = self.lib.map(|l| l.nodedefs_for(category)).unwrap_or(&[]);
        let own = self.own.nodedefs_for(category);
        lib.iter().map(|&id| ElementRef::library(id)).chain(own.iter().map(|&id| ElementRef::local(id)))
    }

    /// The nodedef of a node in the document, as `Node::getNodeDef()`.
    pub fn nodedef(self, node: ElementId) -> Option<ElementRef> {
        self.nodedef_match(ElementRef::local(node), "", false).map(|m| m.nodedef)
    }

    /// The nodedef of a node (in the document or the library), for `target`
    /// ("" for any), accepting a rough match when `allow_rough` is set (as
    /// MaterialX's validation does).
    pub fn nodedef_match(self, node: ElementRef, target: &str, allow_rough: bool) -> Option<NodeDefMatch> {
        let ndoc = node.doc(self.doc);
        let nodedef = ndoc.attribute(node.id, "nodedef").filter(|n| !n.is_empty());
        if let Some(name) = nodedef {
            return self.nodedef_named(node, name).map(|nodedef| NodeDefMatch { nodedef, exact: true });
        }
        let facts = NodeFacts {
            nodedef,
            namespace: Self::namespace_of(ndoc, node.id),
            node_type: ndoc.attribute(node.id, "type").unwrap_or(""),
            version: ndoc.attribute(node.id, "version").unwrap_or(""),
        };
        self.nodedef_match_with(node, facts, target, allow_rough)
    }

    /// [`Definitions::nodedef_match`] for a node whose attributes the
    /// caller has read already.
    pub(crate) fn nodedef_match_with(
        self,
        node: ElementRef,
        facts: NodeFacts<'_>,
        target: &str,
        allow_rough: bool,
    ) -> Option<NodeDefMatch> {
        if let Some(name) = facts.nodedef {
            return self.nodedef_named(node, name).map(|nodedef| NodeDefMatch { nodedef, exact: true });
        }
        let survivors = self.candidates(node, facts, target);
        self.best_match(node, &survivors, allow_rough)
    }

    /// The nodedefs that pass every check of [`Definitions::nodedef_match`]
    /// but the exact input match, for a node of `facts` (its `nodedef`
    /// attribute aside), in resolution order; cached in the index.
    pub(crate) fn candidates(self, node: ElementRef, facts: NodeFacts<'_>, target: &str) -> Arc<[ElementRef]> {
        self.candidates_for(&self.candidate_key(node, facts), target)
    }

    /// What [`Definitions::candidates`] depends on besides the target, for
    /// a node of `facts` (its `nodedef` attribute aside).
    pub(crate) fn candidate_key<'k>(self, node: ElementRef, facts: NodeFacts<'k>) -> CandidateKey<'k>
    where
        'a: 'k,
    {
        CandidateKey {
            namespace: facts.namespace,
            category: node.doc(self.doc).category(node.id),
            node_type: facts.node_type,
            version: facts.version,
        }
    }

    /// [`Definitions::candidates`] by key, for `target` ("" for any).
    pub(crate) fn candidates_for(self, key: &CandidateKey<'_>, target: &str) -> Arc<[ElementRef]> {
        self.own.candidates.get_or_compute(key, target, || self.node_independent_candidates(key, target))
    }

    /// The first of `candidates` whose inputs `node`'s match exactly, else
    /// (when `allow_rough`) the first one, as a rough match.
    pub(crate) fn best_match(
        self,
        node: ElementRef,
        candidates: &[ElementRef],
        allow_rough: bool,
    ) -> Option<NodeDefMatch> {
        let mut rough = None;
        for &nd in candidates {
            if !self.inputs_match_exactly(node, nd) {
                if allow_rough && rough.is_none() {
                    rough = Some(NodeDefMatch { nodedef: nd, exact: false });
                }
                continue;
            }
            return Some(NodeDefMatch { nodedef: nd, exact: true });
        }
        rough
    }

    /// The nearest non-empty `namespace` of `context` or its ancestors.
    pub(crate) fn namespace_of(doc: &Document, context: ElementId) -> Option<&str> {
        let mut cur = Some(context);
        while let Some(c) = cur {
            // By symbol: flattening asks this of every node it scans.
            if let Some(ns) = doc.attribute_by_symbol(c, Sym::NAMESPACE).filter(|n| !n.is_empty()) {
                return Some(ns);
            }
            cur = doc.parent(c);
        }
        None
    }

    /// The candidate nodedefs for `key`, in resolution order (qualified
    /// category, then plain; library first), that pass every check but the
    /// exact input match: target, version and output type.
    fn node_independent_candidates(self, key: &CandidateKey<'_>, target: &str) -> Vec<ElementRef> {
        let qualified = key.namespace.map(|ns| format!("{ns}:{}", key.category));
        let plain = self.nodedefs_for(key.category);
        let candidates: Box<dyn Iterator<Item = ElementRef>> = match &qualified {
            Some(q) => Box::new(self.nodedefs_for(q).chain(plain)),
            None => Box::new(plain),
        };
        candidates
            .filter(|&nd| {
                let nd_doc = nd.doc(self.doc);
                target_strings_match(nd_doc.attribute(nd.id, "target").unwrap_or(""), target)
                    && self.version_compatible(nd, key.version)
                    && self.nodedef_type(nd) == key.node_type
            })
            .collect()
    }

    /// `NodeDef::isVersionCompatible`: the same version, or no version asked
    /// for and the nodedef is the default version.
    fn version_compatible(self, nodedef: ElementRef, version: &str) -> bool {
        let d = nodedef.doc(self.doc);
        let nd_version = d.attribute(nodedef.id, "version").unwrap_or("");
        if nd_version == version {
            return true;
        }
        version.is_empty() && d.attribute(nodedef.id, "isdefaultversion") == Some("true")
    }

    /// `hasExactInputMatch`: every input of the node exists among the
    /// nodedef's active inputs with the same type.
    pub fn inputs_match_exactly(self, node: ElementRef, nodedef: ElementRef) -> bool {
        self.first_input_mismatch(node, nodedef).is_none()
    }

    /// The first input of `node` that its nodedef does not declare with the
    /// same type, if any.
    pub fn first_input_mismatch(self, node: ElementRef, nodedef: ElementRef) -> Option<ElementId> {
        let ndoc = node.doc(self.doc);
        ndoc.children_of_kind(node.id, ElementKind::Input).find(|&input| {
            let name = ndoc.name(input);
            match self.active_input(nodedef, name) {
                Some(decl) => decl.element(self.doc).type_name() != ndoc.attribute(input, "type"),
                None => true,
            }
        })
    }

    /// The chain of elements `interface` inherits from (`inherit`),
    /// starting with itself, stopping at a cycle or a missing target.
    pub fn inheritance_chain(self, interface: ElementRef) -> Vec<ElementRef> {
        let mut chain = vec![interface];
        let mut cur = interface;
        while let Some(name) = cur.doc(self.doc).attribute(cur.id, "inherit").filter(|n| !n.is_empty()) {
            let kind = cur.doc(self.doc).kind(cur.id);
            let Some(next) = self.resolve_top_level(cur, name, kind) else { break };
            if chain.contains(&next) {
                break;
            }
            chain.push(next);
            cur = next;
        }
        chain
    }

    fn active_children(self, interface: ElementRef, kind: ElementKind) -> Vec<ElementRef> {
        let chain = self.inheritance_chain(interface);
        if chain.len() == 1 {
            let d = interface.doc(self.doc);
            return d
                .children_of_kind(interface.id, kind)
                .map(|c| ElementRef { in_library: interface.in_library, id: c })
                .collect();
        }
        let mut seen = rustc_hash::FxHashSet::default();
        let mut out = Vec::new();
        for link in chain {
            let d = link.doc(self.doc);
            for c in d.children_of_kind(link.id, kind) {
                if seen.insert(d.name(c)) {
                    out.push(ElementRef { in_library: link.in_library, id: c });
                }
            }
        }
        out
    }

    /// The inputs of an interface element, inherited ones included, each name once.
    pub fn active_inputs(self, interface: ElementRef) -> Vec<ElementRef> {
        self.active_children(interface, ElementKind::Input)
    }

    /// The outputs of an interface element, inherited ones included.
    pub fn active_outputs(self, interface: ElementRef) -> Vec<ElementRef> {
        self.active_children(interface, ElementKind::Output)
    }

    /// The input `name` of an interface element or of what it inherits from.
    pub fn active_input(self, interface: ElementRef, name: &str) -> Option<ElementRef> {
        self.active_child(interface, name, ElementKind::Input)
    }

    /// The output `name` of an interface element or of what it inherits from.
    pub fn active_output(self, interface: ElementRef, name: &str) -> Option<ElementRef> {
        self.active_child(interface, name, ElementKind::Output)
    }

    fn active_child(self, interface: ElementRef, name: &str, kind: ElementKind) -> Option<ElementRef> {
        let d = interface.doc(self.doc);
        if let Some(c) = d.child_of_kind(interface.id, name, kind) {
            return Some(ElementRef { in_library: interface.in_library, id: c });
        }
        if d.attribute(interface.id, "inherit").is_none_or(str::is_empty) {
            return None;
        }
        self.inheritance_chain(interface).into_iter().skip(1).find_map(|link| {
            let ld = link.doc(self.doc);
            ld.child_of_kind(link.id, name, kind).map(|c| ElementRef { in_library: link.in_library, id: c })
        })
    }

    /// `NodeDef::getType`: the single output's type, `multioutput` for
    /// several, and MaterialX's default `color3` for none.
    pub fn nodedef_type(self, nodedef: ElementRef) -> &'a str {
        let d = nodedef.doc(self.doc);
        if d.attribute(nodedef.id, "inherit").is_none_or(str::is_empty) {
            // No inheritance: count the outputs without collecting them.
            let mut outputs = d.children_of_kind(nodedef.id, ElementKind::Output);
            return match (outputs.next(), outputs.next()) {
                (None, _) => "color3",
                (Some(o), None) => d.attribute(o, "type").unwrap_or(""),
                _ => "multioutput",
            };
        }
        let outputs = self.active_outputs(nodedef);
        match outputs.len() {
            0 => "color3",
            1 => outputs[0].element(self.doc).type_name().unwrap_or(""),
            _ => "multioutput",
        }
    }

    /// Every implementation naming `nodedef` (qualified name first, then the
    /// plain name; library first), as `getMatchingImplementations`.
    pub fn implementations_of(self, nodedef: ElementRef) -> Vec<ElementRef> {
        let d = nodedef.doc(self.doc);
        let name = d.name(nodedef.id);
        let qualified = Self::qualified_name(d, nodedef.id, name);
        let mut out = Vec::new();
        let mut push_key = |key: &str| {
            if let Some(lib) = self.lib {
                out.extend(lib.implementations_for(key).iter().map(|&id| ElementRef::library(id)));
            }
            out.extend(self.own.implementations_for(key).iter().map(|&id| ElementRef::local(id)));
        };
        push_key(&qualified);
        if qualified != name {
            push_key(name);
        }
        out
    }

    /// `NodeDef::getImplementation(target)`, with `<implementation
    /// nodegraph=...>` resolved to its graph.
    pub fn implementation(self, nodedef: ElementRef, target: &str) -> Option<ElementRef> {
        let candidates = self.implementations_of(nodedef);
        let chosen = if target.is_empty() {
            candidates.first().copied()
        } else {
            let targets = self.matching_targets(target);
            targets
                .iter()
                .find_map(|t| {
                    candidates.iter().copied().find(|c| {
                        let ct = c.doc(self.doc).attribute(c.id, "target").unwrap_or("");
                        !ct.is_empty() && target_strings_match(ct, t)
                    })
                })
                .or_else(|| {
                    candidates
                        .iter()
                        .copied()
                        .find(|c| c.doc(self.doc).attribute(c.id, "target").is_none_or(str::is_empty))
                })
        }?;
        Some(self.resolve_implementation_graph(chosen))
    }

    /// An `<implementation nodegraph="X">` stands for graph X; anything
    /// else stands for itself.
    fn resolve_implementation_graph(self, implementation: ElementRef) -> ElementRef {
        let d = implementation.doc(self.doc);
        if d.kind(implementation.id) == ElementKind::Implementation {
            if let Some(g) = d.attribute(implementation.id, "nodegraph").filter(|g| !g.is_empty()) {
                if let Some(graph) = self.resolve_top_level(implementation, g, ElementKind::NodeGraph) {
                    return graph;
                }
            }
        }
        implementation
    }

    /// The target and every target it inherits from (`TargetDef::getMatchingTargets`).
    pub fn matching_targets(self, target: &str) -> Vec<String> {
        let context = ElementRef::local(ElementId::ROOT);
        let Some(def) = self.resolve_top_level(context, target, ElementKind::TargetDef) else {
            // MaterialX finds no candidates without a targetdef.
            return Vec::new();
        };
        self.inheritance_chain(def).into_iter().map(|t| t.element(self.doc).name().to_owned()).collect()
    }

    /// The implementation of a node: its nodedef's implementation for `target`.
    pub fn node_implementation(self, node: ElementRef, target: &str) -> Option<ElementRef> {
        let nd = self.nodedef_match(node, target, false)?.nodedef;
        self.implementation(nd, target)
    }

    /// The functional graph implementing a node, if its implementation (with
    /// no target, as MaterialX's flattening asks) is a nodegraph.
    pub fn node_graph_implementation(self, node: ElementRef) -> Option<ElementRef> {
        self.node_implementation(node, "").filter(|i| i.doc(self.doc).kind(i.id) == ElementKind::NodeGraph)
    }

    /// The nodedef a nodegraph implements: its `nodedef` attribute, or the
    /// nodedef of an `<implementation nodegraph=...>` naming it
    /// (`NodeGraph::getNodeDef`, through the index instead of a scan).
    pub fn nodegraph_nodedef(self, graph: ElementRef) -> Option<ElementRef> {
        let d = graph.doc(self.doc);
        if let Some(name) = d.attribute(graph.id, "nodedef").filter(|n| !n.is_empty()) {
            return self.nodedef_named(graph, name);
        }
        let index = if graph.in_library { self.lib? } else { self.own };
        let key = Self::qualified_name(d, graph.id, d.name(graph.id));
        let implementation = index.implementation_naming_graph(&key)?;
        let imp = ElementRef { in_library: graph.in_library, id: implementation };
        let nd_name = imp.doc(self.doc).attribute(imp.id, "nodedef")?;
        self.nodedef_named(imp, nd_name)
    }

    /// Whether a nodegraph is functional (implements a nodedef) rather than
    /// compound. A `nodedef` attribute makes it functional even if dangling.
    pub fn is_functional(self, graph: ElementRef) -> bool {
        let d = graph.doc(self.doc);
        d.attribute(graph.id, "nodedef").is_some_and(|n| !n.is_empty()) || self.nodegraph_nodedef(graph).is_some()
    }

    /// `getDeclaration`: a node's nodedef; a nodegraph's nodedef, or the graph
    /// itself when it is compound; an implementation's nodedef.
    pub fn declaration(self, element: ElementRef) -> Option<ElementRef> {
        let d = element.doc(self.doc);
        match d.kind(element.id) {
            ElementKind::Node => self.nodedef_match(element, "", false).map(|m| m.nodedef),
            ElementKind::NodeGraph => {
                if d.attribute(element.id, "nodedef").is_some_and(|n| !n.is_empty()) || self.is_functional(element) {
                    self.nodegraph_nodedef(element)
                } else {
                    Some(element)
                }
            }
            ElementKind::Implementation => {
                let name = d.attribute(element.id, "nodedef")?;
                self.nodedef_named(element, name)
            }
            ElementKind::NodeDef => Some(element),
            _ => None,
        }
    }

    /// The geompropdef called `name`.
    pub fn geompropdef(self, name: &str) -> Option<ElementRef> {
        self.resolve_top_level(ElementRef::local(ElementId::ROOT), name, ElementKind::GeomPropDef)
    }

    /// The typedef called `name`.
    pub fn typedef(self, name: &str) -> Option<ElementRef> {
        self.resolve_top_level(ElementRef::local(ElementId::ROOT), name, ElementKind::TypeDef)
    }
}

/// MaterialX's `targetStringsMatch`: either side empty, or the comma lists share a target.
pub fn target_strings_match(a: &str, b: &str) -> bool {
    if a.is_empty() || b.is_empty() {
        return true;
    }
    let left: Vec<&str> = a.split(',').map(str::trim).collect();
    b.split(',').map(str::trim).any(|t| left.contains(&t))
}

#[cfg(test)]
mod tests;
