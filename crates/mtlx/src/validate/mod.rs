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
//! - `names`: names, duplicate siblings, document structure and version;
//! - `ports`: what every input and output binds to (through
//!   [`crate::connections`]), types across connections, uniforms;
//! - `cycles`: self-connections and every cycle, reachable or not;
//! - `nodes`: node instances against their definitions;
//! - `graphs`: nodegraphs, functional ones against their nodedefs;
//! - `defs`: nodedefs, implementations, `defaultgeomprop`;
//! - `inheritance`: `inherit` targets and chains;
//! - `values`: types, values and units;
//! - `misc`: collections and backdrops.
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
mod resolve;
mod values;

use crate::definitions::{Definitions, NodeDefMatch};
use crate::diagnostic::{Code, Diagnostic};
use crate::document::{Document, ElementId, ElementKind};
use crate::types::TypeRegistry;
use attrs::{AttrKeys, Attrs};
pub(crate) use resolve::OutputShape;

/// Every problem in `doc`: errors and warnings, in document order.
///
/// The document's data library (if one is set) supplies definitions; the
/// library itself is not validated.
///
/// ```
/// use mtlx::{read_str, ReadOptions, validate, diagnostic::Code};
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

/// The state of one validation run: the document, its definitions, what
/// has been found, and per-element facts computed once.
pub(crate) struct Checker<'a> {
    pub(crate) doc: &'a Document,
    pub(crate) defs: Definitions<'a>,
    diagnostics: Vec<Diagnostic>,
    /// Which attribute symbols of the document fill which [`Attrs`] slot.
    keys: AttrKeys,
    /// Each node's definition (rough matches accepted, as MaterialX's
    /// validation asks), by arena index, as a [`resolve::Resolver`] code:
    /// resolved when the node is reached in document order or, earlier,
    /// when a connection needs it.
    nodedefs: Vec<u32>,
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
    /// Nodedef resolution and what the checks ask of nodedefs, memoized.
    resolver: resolve::Resolver<'a>,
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
            resolver: resolve::Resolver::default(),
            units: None,
        }
    }

    /// One walk in document order runs every element's checks; the graph
    /// checks (inheritance, cycles, collections) follow, over what the walk
    /// gathered.
    fn run(&mut self) {
        let doc = self.doc;
        self.order = vec![0; doc.arena_len()];
        self.nodedefs = vec![resolve::UNRESOLVED; doc.arena_len()];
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
                    if self.nodedefs[id.index()] == resolve::UNRESOLVED {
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

    /// The definition of node `node` (rough matches included).
    pub(crate) fn nodedef_of(&mut self, node: ElementId) -> Option<NodeDefMatch> {
        let code = self.nodedef_code(node);
        self.resolver.decode(code)
    }

    /// What the checks ask of the definition of node `node`.
    fn node_facts(&mut self, node: ElementId) -> Option<&resolve::NodeDefFacts<'a>> {
        let code = self.nodedef_code(node);
        self.resolver.facts_of_code(code)
    }

    /// The outputs of the definition of node `node`.
    pub(crate) fn node_output_shape(&mut self, node: ElementId) -> OutputShape<'a> {
        self.node_facts(node).map_or(OutputShape::None, |f| f.outputs)
    }

    /// Whether the active input `name` of the definition of node `node` is uniform.
    pub(crate) fn node_declares_uniform(&mut self, node: ElementId, name: &str) -> bool {
        self.node_facts(node).is_some_and(|f| f.declares_uniform(name))
    }

    /// The resolver's code for the definition of `node`, resolving it on
    /// first use.
    fn nodedef_code(&mut self, node: ElementId) -> u32 {
        match self.nodedefs.get(node.index()) {
            Some(&resolve::UNRESOLVED) if self.doc.kind(node) == ElementKind::Node => {
                let attrs = Attrs::read(self.doc, &self.keys, node);
                self.resolve_nodedef(node, &attrs)
            }
            Some(&resolve::UNRESOLVED) | None => resolve::NO_NODEDEF,
            Some(&code) => code,
        }
    }

    /// [`Definitions::nodedef_match`] with rough matches, from the node's
    /// attributes as read already; returns and records its code.
    fn resolve_nodedef(&mut self, node: ElementId, attrs: &Attrs<'a>) -> u32 {
        let code = self.resolver.nodedef_match(self.doc, self.defs, node, attrs);
        if let Some(slot) = self.nodedefs.get_mut(node.index()) {
            *slot = code;
        }
        code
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
