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

mod cycles;
mod defs;
mod graphs;
mod inheritance;
mod misc;
mod names;
mod nodes;
mod ports;
mod values;

use crate::definitions::{Definitions, NodeDefMatch};
use crate::diagnostic::{Code, Diagnostic};
use crate::document::{Document, ElementId, ElementKind};
use crate::types::TypeRegistry;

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

/// The state of one validation run: the document, its definitions, what
/// has been found, and per-element facts computed once.
pub(crate) struct Checker<'a> {
    pub(crate) doc: &'a Document,
    pub(crate) defs: Definitions<'a>,
    diagnostics: Vec<Diagnostic>,
    /// Each node's definition (rough matches accepted, as MaterialX's
    /// validation asks), by arena index; filled before any check runs.
    nodedefs: Vec<Option<NodeDefMatch>>,
    /// Document position of each element, by arena index, for sorting.
    order: Vec<u32>,
    units: Option<values::UnitTable>,
}

impl<'a> Checker<'a> {
    fn new(doc: &'a Document) -> Checker<'a> {
        Checker {
            doc,
            defs: Definitions::of(doc),
            diagnostics: Vec::new(),
            nodedefs: Vec::new(),
            order: Vec::new(),
            units: None,
        }
    }

    fn run(&mut self) {
        let doc = self.doc;
        let elements: Vec<ElementId> = doc.all_elements().collect();
        self.order = vec![0; doc.arena_len()];
        self.nodedefs = vec![None; doc.arena_len()];
        for (position, &id) in elements.iter().enumerate() {
            self.order[id.index()] = position as u32 + 1;
            if doc.kind(id) == ElementKind::Node {
                self.nodedefs[id.index()] = self.defs.nodedef_match(crate::DefRef::local(id), "", true);
            }
        }

        names::check_document(self);
        let registry = TypeRegistry::new(doc);
        for &id in &elements {
            values::check_type_and_value(self, &registry, id);
            names::check_element(self, id);
            match doc.kind(id) {
                ElementKind::Node => nodes::check_node(self, id),
                ElementKind::NodeGraph => graphs::check_nodegraph(self, id),
                ElementKind::NodeDef => defs::check_nodedef(self, id),
                ElementKind::Implementation => defs::check_implementation(self, id),
                ElementKind::Backdrop => misc::check_backdrop(self, id),
                _ => {}
            }
            if doc.kind(id).is_port() {
                ports::check_port(self, id);
            }
            if doc.kind(id) == ElementKind::Input {
                defs::check_defaultgeomprop(self, id);
            }
            if doc.kind(id) == ElementKind::Token {
                ports::check_token(self, id);
            }
            if doc.has_attribute(id, "interfacename") {
                ports::check_interfacename_allowed(self, id);
            }
            if doc.has_attribute(id, "unittype") || doc.has_attribute(id, "unit") {
                values::check_units(self, id);
            }
            if doc.has_attribute(id, "collection") {
                misc::check_collection_reference(self, id);
            }
        }
        inheritance::check(self, &elements);
        cycles::check(self, &elements);
        misc::check_collection_cycles(self, &elements);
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

    /// The definition of node `node` (rough matches included).
    pub(crate) fn nodedef_of(&self, node: ElementId) -> Option<NodeDefMatch> {
        self.nodedefs.get(node.index()).copied().flatten()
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
