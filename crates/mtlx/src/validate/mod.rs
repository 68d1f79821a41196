//! Validation: every rule of MaterialX 1.39.5's `Document::validate`, and the
//! stricter rules of graph handling, each with a stable [`Code`].
//!
//! [`validate`] walks the document once in document order, running the
//! checks of each element's kind, then runs the whole-graph checks (cycles,
//! inheritance and collection chains), and returns every diagnostic, sorted
//! by the document position of the element it is about. It never stops at
//! the first problem and never panics on any input.
//!
//! Rule families, one module each:
//! - [`names`]: names, duplicate siblings, document structure and version;
//! - [`ports`]: what every input and output binds to (through
//!   [`crate::connections`]), types across connections, uniforms;
//! - [`cycles`]: self-connections and every cycle, reachable or not;
//! - [`nodes`]: node instances against their definitions;
//! - [`graphs`]: nodegraphs, functional ones against their nodedefs;
//! - [`defs`]: nodedefs, implementations, `defaultgeomprop`;
//! - [`inheritance`]: `inherit` targets and chains;
//! - [`values`]: types, values and units;
//! - [`misc`]: collections and backdrops.
//!
//! Cost: linear in the size of the document. Every look-up by name goes
//! through a hash table ([`Document::child`], the definition and connection
//! indexes); each node's definition is resolved once; the graph checks are
//! single depth-first passes.

mod attrs;
mod cycles;
mod defs;
mod graphs;
mod inheritance;
mod misc;
mod names;
mod nodes;
mod ports;
mod values;

use crate::definitions::{DefRef, Definitions, NodeDefMatch, NodeFacts};
use crate::diagnostic::{Code, Diagnostic};
use crate::document::{Document, ElementId, ElementKind};
use crate::types::TypeRegistry;
use attrs::{AttrKeys, Attrs};
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// Every problem in `doc`: errors and warnings, in document order.
///
/// The document's data library (if one is set) supplies definitions; the
/// library itself is not validated.
///
/// ```
/// use mtlx::{read_str, ReadOptions, validate::validate, diagnostic::Code};
/// let text = r#"<materialx version="1.39">
///   <add name="a" type="float"><input name="in1" type="float" nodename="missing"/></add>
/// </materialx>"#;
/// let doc = read_str(text, "example.mtlx", &ReadOptions::default()).unwrap();
/// let diagnostics = validate(&doc);
/// assert!(diagnostics.iter().any(|d| d.code == Code::DanglingConnection && d.path.as_deref() == Some("a/in1")));
/// ```
pub fn validate(doc: &Document) -> Vec<Diagnostic> {
    let mut checker = Checker::new(doc);
    checker.run();
    checker.finish()
}

/// Whether `diagnostics` hold no error (warnings allowed).
pub fn is_valid(diagnostics: &[Diagnostic]) -> bool {
    !diagnostics.iter().any(Diagnostic::is_error)
}

/// The outputs of a nodedef, inherited ones included, as node checks need them.
#[derive(Copy, Clone, Debug)]
pub(crate) enum OutputShape<'a> {
    /// No output.
    None,
    /// One output, of this type ("" when it has none).
    One(&'a str),
    /// This many outputs (more than one).
    Many(usize),
}

/// What the checks ask of a nodedef, computed once per nodedef.
struct NodeDefFacts<'a> {
    outputs: OutputShape<'a>,
    /// Each name with an active input, and that input's `type`.
    inputs: Box<[(&'a str, Option<&'a str>)]>,
    /// The names whose active input is uniform (usually none).
    uniform_inputs: Box<[&'a str]>,
}

impl NodeDefFacts<'_> {
    /// [`Definitions::inputs_match_exactly`] through the table of inputs.
    fn inputs_match_exactly(&self, doc: &Document, node: ElementId) -> bool {
        doc.children_of_kind(node, ElementKind::Input).all(|input| {
            let name = doc.name(input);
            self.inputs
                .iter()
                .find(|(n, _)| same_str(n, name))
                .is_some_and(|&(_, declared)| declared == doc.attribute(input, "type"))
        })
    }
}

/// `a == b`. Empty strings (most versions and targets) may have a dangling
/// pointer, and comparing those bytes with a vector `memcmp` costs a
/// suppressed fault each time (see `definitions/candidates.rs`).
#[inline]
fn same_str(a: &str, b: &str) -> bool {
    a.len() == b.len() && (a.is_empty() || a == b)
}

/// What chooses the nodedef candidates of a node (see
/// `definitions/candidates.rs`), borrowed from the document.
#[derive(Copy, Clone, Eq, Hash)]
struct CandidateKey<'a> {
    namespace: Option<&'a str>,
    category: &'a str,
    node_type: &'a str,
    version: &'a str,
}

impl PartialEq for CandidateKey<'_> {
    fn eq(&self, other: &Self) -> bool {
        let same = same_str;
        let namespace = match (self.namespace, other.namespace) {
            (None, None) => true,
            (Some(a), Some(b)) => same(a, b),
            _ => false,
        };
        namespace
            && same(self.category, other.category)
            && same(self.node_type, other.node_type)
            && same(self.version, other.version)
    }
}

/// The state of one validation run: the document, its definitions, what
/// has been found, and per-element facts computed once.
pub(crate) struct Checker<'a> {
    pub(crate) doc: &'a Document,
    pub(crate) defs: Definitions<'a>,
    diagnostics: Vec<Diagnostic>,
    /// Which attribute symbols of the document fill which [`Attrs`] slot.
    keys: AttrKeys,
    /// Each node's definition (rough matches accepted, as MaterialX's
    /// validation asks), by arena index: `None` until resolved, which is
    /// when the node is reached in document order or, earlier, when a
    /// connection needs it.
    nodedefs: Vec<Option<Option<NodeDefMatch>>>,
    /// Document position of each element reached so far, by arena index,
    /// for sorting and for the graph checks.
    order: Vec<u32>,
    /// The edges of the cycle check's graph, in document order of the ports
    /// that make them: (downstream vertex, upstream vertex). The port checks
    /// record them, so each connection is resolved once.
    edges: Vec<(ElementId, ElementId)>,
    /// Inputs connected to their own node: (node, input).
    self_connections: Vec<(ElementId, ElementId)>,
    /// The elements with a non-empty `inherit`, in document order.
    inheriting: Vec<ElementId>,
    /// The collections, in document order.
    collections: Vec<ElementId>,
    nodedef_facts: FxHashMap<DefRef, NodeDefFacts<'a>>,
    /// The nodedef candidates per key, taken once per run from the
    /// definition index's cache.
    candidates: FxHashMap<CandidateKey<'a>, Arc<[DefRef]>>,
    /// The nearest namespace of the last parent of a node resolved.
    parent_namespace: Option<(ElementId, Option<&'a str>)>,
    units: Option<values::UnitTable>,
}

impl<'a> Checker<'a> {
    fn new(doc: &'a Document) -> Checker<'a> {
        Checker {
            doc,
            defs: Definitions::of(doc),
            diagnostics: Vec::new(),
            keys: AttrKeys::of(doc),
            nodedefs: Vec::new(),
            order: Vec::new(),
            edges: Vec::new(),
            self_connections: Vec::new(),
            inheriting: Vec::new(),
            collections: Vec::new(),
            nodedef_facts: FxHashMap::default(),
            candidates: FxHashMap::default(),
            parent_namespace: None,
            units: None,
        }
    }

    /// One walk in document order runs every element's checks; the graph
    /// checks (inheritance, cycles, collections) follow, over what the walk
    /// gathered.
    fn run(&mut self) {
        let doc = self.doc;
        self.order = vec![0; doc.arena_len()];
        self.nodedefs = vec![None; doc.arena_len()];
        names::check_document(self);
        let registry = TypeRegistry::new(doc);
        let mut elements = Vec::with_capacity(doc.arena_len());
        for id in doc.all_elements() {
            elements.push(id);
            self.order[id.index()] = elements.len() as u32;
            let kind = doc.kind(id);
            let attrs = Attrs::read(doc, &self.keys, id);
            values::check_type_and_value(self, &registry, id, &attrs);
            names::check_element(self, id);
            match kind {
                ElementKind::Node => {
                    if self.nodedefs[id.index()].is_none() {
                        self.resolve_nodedef(id, &attrs);
                    }
                    nodes::check_node(self, id, &attrs);
                }
                ElementKind::NodeGraph => graphs::check_nodegraph(self, id),
                ElementKind::NodeDef => defs::check_nodedef(self, id),
                ElementKind::Implementation => defs::check_implementation(self, id),
                ElementKind::Backdrop => misc::check_backdrop(self, id),
                ElementKind::Collection => self.collections.push(id),
                _ => {}
            }
            if kind.is_port() {
                ports::check_port(self, id, &attrs);
            }
            if kind == ElementKind::Input {
                defs::check_defaultgeomprop(self, id, &attrs);
            }
            if kind == ElementKind::Token {
                ports::check_token(self, id);
            }
            if attrs.has_interfacename() {
                ports::check_interfacename_allowed(self, id);
            }
            if attrs.has_unit_or_unittype() {
                values::check_units(self, id);
            }
            if attrs.has_collection() {
                misc::check_collection_reference(self, id);
            }
            if attrs.inherit().is_some() {
                self.inheriting.push(id);
            }
        }
        let inheriting = std::mem::take(&mut self.inheriting);
        inheritance::check(self, &inheriting);
        cycles::check(self, &elements);
        let collections = std::mem::take(&mut self.collections);
        misc::check_collection_cycles(self, &collections);
    }

    /// The definition of node `node` (rough matches included), resolved on
    /// first use.
    pub(crate) fn nodedef_of(&mut self, node: ElementId) -> Option<NodeDefMatch> {
        match self.nodedefs.get(node.index()) {
            Some(Some(resolved)) => *resolved,
            Some(None) if self.doc.kind(node) == ElementKind::Node => {
                let attrs = Attrs::read(self.doc, &self.keys, node);
                self.resolve_nodedef(node, &attrs)
            }
            _ => None,
        }
    }

    /// [`Definitions::nodedef_match`] with rough matches, from the node's
    /// attributes as read already; the candidates of each key are asked
    /// of the definition index once per run.
    fn resolve_nodedef(&mut self, node: ElementId, attrs: &Attrs<'a>) -> Option<NodeDefMatch> {
        let doc = self.doc;
        let defs = self.defs;
        let found = if let Some(name) = attrs.nodedef() {
            defs.nodedef_named(DefRef::local(node), name).map(|nodedef| NodeDefMatch { nodedef, exact: true })
        } else {
            let namespace = attrs.namespace().or_else(|| {
                let parent = doc.parent(node)?;
                match self.parent_namespace {
                    Some((p, ns)) if p == parent => ns,
                    _ => {
                        let ns = Definitions::namespace_of(doc, parent);
                        self.parent_namespace = Some((parent, ns));
                        ns
                    }
                }
            });
            let key = CandidateKey {
                namespace,
                category: doc.category(node),
                node_type: attrs.type_name(),
                version: attrs.version().unwrap_or(""),
            };
            let survivors = self
                .candidates
                .entry(key)
                .or_insert_with(|| {
                    let facts = NodeFacts {
                        nodedef: None,
                        namespace: key.namespace,
                        node_type: key.node_type,
                        version: key.version,
                    };
                    defs.candidates(DefRef::local(node), facts, "")
                })
                .clone();
            // `Definitions::best_match`, each candidate's inputs in a table.
            let mut found = None;
            for &nodedef in survivors.iter() {
                if self.nodedef_facts(nodedef).inputs_match_exactly(doc, node) {
                    found = Some(NodeDefMatch { nodedef, exact: true });
                    break;
                }
                found = found.or(Some(NodeDefMatch { nodedef, exact: false }));
            }
            found
        };
        if let Some(slot) = self.nodedefs.get_mut(node.index()) {
            *slot = Some(found);
        }
        found
    }

    fn nodedef_facts(&mut self, nodedef: DefRef) -> &NodeDefFacts<'a> {
        let doc = self.doc;
        let defs = self.defs;
        self.nodedef_facts.entry(nodedef).or_insert_with(|| {
            let outputs = defs.active_outputs(nodedef);
            let outputs = match outputs.as_slice() {
                [] => OutputShape::None,
                [only] => OutputShape::One(only.element(doc).type_name().unwrap_or("")),
                many => OutputShape::Many(many.len()),
            };
            // Every input along the chain that its name finds, so each
            // answer is `active_input`'s.
            let active: Vec<DefRef> = defs
                .inheritance_chain(nodedef)
                .into_iter()
                .flat_map(|link| {
                    let d = link.doc(doc);
                    d.children_of_kind(link.id, ElementKind::Input)
                        .map(move |c| DefRef { in_library: link.in_library, id: c })
                })
                .filter(|&input| defs.active_input(nodedef, input.element(doc).name()) == Some(input))
                .collect();
            let inputs = active.iter().map(|i| (i.element(doc).name(), i.element(doc).type_name())).collect();
            let uniform_inputs = active
                .iter()
                .filter(|i| i.element(doc).attribute("uniform") == Some("true"))
                .map(|i| i.element(doc).name())
                .collect();
            NodeDefFacts { outputs, inputs, uniform_inputs }
        })
    }

    /// The outputs of `nodedef`.
    pub(crate) fn output_shape(&mut self, nodedef: DefRef) -> OutputShape<'a> {
        self.nodedef_facts(nodedef).outputs
    }

    /// Whether the active input `name` of `nodedef` is uniform.
    pub(crate) fn declares_uniform(&mut self, nodedef: DefRef, name: &str) -> bool {
        self.nodedef_facts(nodedef).uniform_inputs.iter().any(|n| same_str(n, name))
    }

    fn finish(mut self) -> Vec<Diagnostic> {
        let order = &self.order;
        // Stable: diagnostics about one element keep the order the checks
        // found them in.
        self.diagnostics.sort_by_key(|d| d.element.map_or(0, |e| order.get(e.index()).copied().unwrap_or(0)));
        self.diagnostics
    }

    /// Records a diagnostic.
    pub(crate) fn push(&mut self, diagnostic: Diagnostic) {
        self.diagnostics.push(diagnostic);
    }

    /// Records a diagnostic `code` on `element`.
    pub(crate) fn report(&mut self, code: Code, element: ElementId, message: impl Into<String>) {
        let d = Diagnostic::new(self.doc, code, element, message);
        self.push(d);
    }

    /// Records a diagnostic `code` on `element`, pointing at `attribute`.
    pub(crate) fn report_at(&mut self, code: Code, element: ElementId, attribute: &str, message: impl Into<String>) {
        let d = Diagnostic::new(self.doc, code, element, message).at_attribute(self.doc, attribute);
        self.push(d);
    }

    /// A new diagnostic, to be finished with labels and notes and then pushed.
    pub(crate) fn diagnostic(&self, code: Code, element: ElementId, message: impl Into<String>) -> Diagnostic {
        Diagnostic::new(self.doc, code, element, message)
    }

    /// The document position of `element` (1-based; 0 for the document).
    pub(crate) fn position(&self, element: ElementId) -> u32 {
        self.order.get(element.index()).copied().unwrap_or(0)
    }

    /// `'name'` of `element` for messages: its path, or "the document".
    pub(crate) fn describe(&self, element: ElementId) -> String {
        if element == self.doc.root() { "the document".to_owned() } else { format!("'{}'", self.doc.path(element)) }
    }
}

/// The `type` attribute of an element, "" when absent.
pub(crate) fn type_of(doc: &Document, id: ElementId) -> &str {
    doc.attribute(id, "type").unwrap_or("")
}

#[cfg(test)]
mod tests;
