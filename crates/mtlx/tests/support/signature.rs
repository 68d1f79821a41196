//! The semantic signature of a document's roots: a port of the `Signer` of
//! the MaterialX oracle script (`mx_oracle.py --signatures [--deep]`), so
//! tests compare what each root computes without running Python.
//!
//! A signature is a name-free, order-free hash of what flows into a root: a
//! node is its category, type, nodedef and, for every input of its nodedef,
//! the hash of what it is connected to or of its value (the nodedef default
//! when the instance leaves it out). Interface inputs and compound nodegraph
//! outputs are followed through; a `defaultgeomprop` stands for the
//! geometric-property node it implies; an empty numeric value hashes as its
//! type's zero (an empty boolean as false), and a connection to a
//! single-output node alike whether it names that output or not. Deep, a
//! node implemented by a nodegraph hashes as that graph's output with its
//! interface bound to the instance: what the node computes once flattened.
//!
//! The port answers the oracle's MaterialX calls the way MaterialX 1.39.5
//! answers them (`Input::getConnectedOutput`, `PortElement::getConnectedNode`,
//! `Input::getInterfaceInput`...), quirks included, since the golden
//! signatures were made by MaterialX: definitions come from
//! [`mtlx::Definitions`], which follows MaterialX's resolution.

#![allow(dead_code)]

use mtlx::{Definitions, Document, ElementId, ElementKind, ElementRef};
use std::collections::{BTreeMap, HashMap};

/// The first 16 hex digits of the SHA-1 of `text`, as the oracle's `digest`.
pub fn digest(text: &str) -> String {
    TRACE.with(|t| {
        if let Some(log) = t.borrow_mut().as_mut() {
            log.push(text.to_owned());
        }
    });
    let hex = sha1_smol::Sha1::from(text.as_bytes()).digest().to_string();
    hex[..16].to_owned()
}

thread_local! {
    static TRACE: std::cell::RefCell<Option<Vec<String>>> = const { std::cell::RefCell::new(None) };
}

/// The signature of the root at `path` with every text hashed on the way,
/// in order: for comparing with the oracle's own (debugging a mismatch).
pub fn trace(doc: &Document, path: &str, deep: bool) -> (String, Vec<String>) {
    TRACE.with(|t| *t.borrow_mut() = Some(Vec::new()));
    let h = doc.find_path(path).map(|r| Signer::new(doc, deep).root(ElementRef::local(r))).unwrap_or_default();
    let log = TRACE.with(|t| t.borrow_mut().take()).unwrap_or_default();
    (h, log)
}

/// The oracle's `normalise`: comma-separated components, trimmed.
fn normalise(value: &str) -> String {
    value.split(',').map(|v| v.trim()).collect::<Vec<_>>().join(",")
}

/// The oracle's `canon`: a value as the shader generators use it. An empty
/// numeric value is its type's zero and an empty boolean false, so that
/// `value=""` and a written zero hash alike; anything else is normalised.
fn canon(ty: &str, value: &str) -> String {
    if value.trim().is_empty() {
        let arity = match ty {
            "float" | "integer" => 1,
            "vector2" => 2,
            "vector3" | "color3" => 3,
            "vector4" | "color4" => 4,
            "boolean" => return "false".to_owned(),
            _ => 0,
        };
        if arity > 0 {
            return vec!["0"; arity].join(",");
        }
    }
    normalise(value)
}

/// The roots of a document: outputs at document scope, outputs of compound
/// nodegraphs (no `nodedef` attribute) at document scope, and material
/// nodes at document scope; as the oracle lists them.
pub fn roots(doc: &Document) -> Vec<ElementId> {
    let own: Vec<ElementId> = doc.children(ElementId::ROOT).collect();
    let mut out: Vec<ElementId> = own.iter().copied().filter(|&e| doc.kind(e) == ElementKind::Output).collect();
    for &g in &own {
        if doc.kind(g) == ElementKind::NodeGraph && !doc.has_attribute(g, "nodedef") {
            out.extend(doc.children_of_kind(g, ElementKind::Output));
        }
    }
    out.extend(
        own.iter()
            .copied()
            .filter(|&e| doc.kind(e) == ElementKind::Node && doc.attribute(e, "type") == Some("material")),
    );
    out
}

/// The signature of every root, by path (the oracle's `signatures`).
pub fn signatures(doc: &Document, deep: bool) -> BTreeMap<String, String> {
    let mut signer = Signer::new(doc, deep);
    roots(doc).into_iter().map(|r| (doc.path(r), signer.root(ElementRef::local(r)))).collect()
}

/// One pass of hashing over a document (memoised per element and binding
/// context, as the oracle's `Signer`).
pub struct Signer<'a> {
    doc: &'a Document,
    defs: Definitions<'a>,
    deep: bool,
    memo: HashMap<(String, String, usize), String>,
    /// Binding contexts, interned: index 0 is the empty context.
    contexts: Vec<Vec<(String, String)>>,
    context_ids: HashMap<Vec<(String, String)>, usize>,
}

impl<'a> Signer<'a> {
    /// A signer for `doc` (deep: as if flattened).
    pub fn new(doc: &'a Document, deep: bool) -> Signer<'a> {
        let mut context_ids = HashMap::new();
        context_ids.insert(Vec::new(), 0);
        Signer { doc, defs: Definitions::of(doc), deep, memo: HashMap::new(), contexts: vec![Vec::new()], context_ids }
    }

    /// The signature of one root.
    pub fn root(&mut self, element: ElementRef) -> String {
        self.element(element, 0)
    }

    fn d(&self, e: ElementRef) -> &'a Document {
        e.doc(self.doc)
    }

    fn child_of(&self, parent: ElementRef, name: &str, kind: ElementKind) -> Option<ElementRef> {
        self.d(parent).child_of_kind(parent.id, name, kind).map(|id| ElementRef { in_library: parent.in_library, id })
    }

    fn children_of(&self, parent: ElementRef, kind: ElementKind) -> Vec<ElementRef> {
        self.d(parent)
            .children_of_kind(parent.id, kind)
            .map(|id| ElementRef { in_library: parent.in_library, id })
            .collect()
    }

    fn attr(&self, e: ElementRef, name: &str) -> Option<&'a str> {
        self.d(e).attribute(e.id, name)
    }

    fn attr_or_empty(&self, e: ElementRef, name: &str) -> &'a str {
        self.attr(e, name).unwrap_or("")
    }

    fn parent(&self, e: ElementRef) -> Option<ElementRef> {
        self.d(e).parent(e.id).map(|id| ElementRef { in_library: e.in_library, id })
    }

    fn intern(&mut self, ctx: Vec<(String, String)>) -> usize {
        if let Some(&id) = self.context_ids.get(&ctx) {
            return id;
        }
        let id = self.contexts.len();
        self.contexts.push(ctx.clone());
        self.context_ids.insert(ctx, id);
        id
    }

    fn element(&mut self, e: ElementRef, ctx: usize) -> String {
        let d = self.d(e);
        let key = (d.path(e.id), d.category(e.id).to_owned(), ctx);
        if let Some(h) = self.memo.get(&key) {
            return h.clone();
        }
        self.memo.insert(key.clone(), "cycle".to_owned());
        let h = match d.kind(e.id) {
            ElementKind::Input | ElementKind::Output => self.port(e, ctx),
            ElementKind::Node => self.node(e, None, ctx),
            _ => digest(d.category(e.id)),
        };
        self.memo.insert(key, h.clone());
        h
    }

    fn nodedef(&self, node: ElementRef) -> Option<ElementRef> {
        self.defs.nodedef_match(node, "", false).map(|m| m.nodedef)
    }

    fn via_node(&mut self, node: ElementRef, output: Option<&str>, ctx: usize) -> String {
        let nd = self.nodedef(node);
        let implementation = if self.deep { nd.and_then(|nd| self.defs.implementation(nd, "")) } else { None };
        if let (Some(nd), Some(graph)) = (nd, implementation) {
            if self.d(graph).kind(graph.id) == ElementKind::NodeGraph {
                let mut bindings = Vec::new();
                for decl in self.defs.active_inputs(nd) {
                    let name = self.d(decl).name(decl.id).to_owned();
                    let h = match self.child_of(node, &name, ElementKind::Input) {
                        Some(input) => self.element(input, ctx),
                        None => digest(&self.default(decl)),
                    };
                    bindings.push((name, h));
                }
                bindings.sort();
                let outs = self.children_of(graph, ElementKind::Output);
                let out = match output.filter(|o| !o.is_empty()) {
                    Some(o) => self.child_of(graph, o, ElementKind::Output),
                    None => outs.first().copied(),
                };
                let Some(out) = out else {
                    return digest(&format!("missing-output:{}", output.map_or("None".to_owned(), str::to_owned)));
                };
                let inner = self.intern(bindings);
                return self.element(out, inner);
            }
        }
        digest(&format!("node:{}", self.node(node, output, ctx)))
    }

    fn node(&mut self, node: ElementRef, output: Option<&str>, ctx: usize) -> String {
        let d = self.d(node);
        // A single-output node's one output hashes alike, named or not.
        let output = output.filter(|_| d.attribute(node.id, "type") == Some("multioutput"));
        let nd = self.nodedef(node);
        let mut parts = vec![
            d.category(node.id).to_owned(),
            d.attribute(node.id, "type").unwrap_or("").to_owned(),
            nd.map_or("?".to_owned(), |nd| self.d(nd).name(nd.id).to_owned()),
        ];
        let mut names: Vec<String> =
            d.children_of_kind(node.id, ElementKind::Input).map(|i| d.name(i).to_owned()).collect();
        if let Some(nd) = nd {
            names.extend(self.defs.active_inputs(nd).into_iter().map(|i| self.d(i).name(i.id).to_owned()));
        }
        names.sort();
        names.dedup();
        for name in names {
            if let Some(input) = self.child_of(node, &name, ElementKind::Input) {
                let h = self.element(input, ctx);
                parts.push(format!("{name}={h}"));
            } else if let Some(decl) = nd.and_then(|nd| self.defs.active_input(nd, &name)) {
                parts.push(format!("{name}={}", digest(&self.default(decl))));
            }
        }
        let h = digest(&format!("({})", parts.join(" ")));
        match output.filter(|o| !o.is_empty()) {
            Some(o) => format!("{h}.{o}"),
            None => h,
        }
    }

    fn default(&self, decl: ElementRef) -> String {
        let ty = self.attr_or_empty(decl, "type");
        if let Some(g) = self.attr(decl, "defaultgeomprop") {
            return self.geomprop(g, ty);
        }
        format!("v:{ty}:{}", canon(ty, self.attr_or_empty(decl, "value")))
    }

    fn geomprop(&self, name: &str, ty: &str) -> String {
        let Some(gpd) = self.defs.geompropdef(name) else {
            return format!("geomprop:{name}");
        };
        let category = self.attr_or_empty(gpd, "geomprop");
        let nd = self.defs.nodedefs_for(category).find(|&nd| self.defs.nodedef_type(nd) == ty);
        let mut parts =
            vec![category.to_owned(), ty.to_owned(), nd.map_or("?".to_owned(), |nd| self.d(nd).name(nd.id).to_owned())];
        let mut decls = nd.map(|nd| self.defs.active_inputs(nd)).unwrap_or_default();
        decls.sort_by(|a, b| self.d(*a).name(a.id).cmp(self.d(*b).name(b.id)));
        for decl in decls {
            let dname = self.d(decl).name(decl.id);
            let v = match (dname, self.attr(gpd, "space"), self.attr(gpd, "index")) {
                ("space", Some(space), _) => format!("v:string:{space}"),
                ("index", _, Some(index)) => format!("v:integer:{index}"),
                _ => self.default(decl),
            };
            parts.push(format!("{dname}={}", digest(&v)));
        }
        format!("node:{}", digest(&format!("({})", parts.join(" "))))
    }

    /// `Element::resolveNameReference<T>(name, scope)`: the qualified name,
    /// then the plain one, among `scope`'s children; with no scope, or
    /// nothing found there, among the children of the port's own parent.
    fn resolve_reference(
        &self,
        port: ElementRef,
        name: &str,
        scope: Option<ElementRef>,
        kind: ElementKind,
    ) -> Option<ElementRef> {
        let qualified = Definitions::qualified_name(self.d(port), port.id, name);
        let look =
            |within: ElementRef| self.child_of(within, &qualified, kind).or_else(|| self.child_of(within, name, kind));
        scope.and_then(look).or_else(|| self.parent(port).and_then(look))
    }

    fn document_output(&self, context: ElementRef, name: &str) -> Option<ElementRef> {
        let root = ElementRef { in_library: context.in_library, id: ElementId::ROOT };
        self.child_of(root, name, ElementKind::Output)
    }

    /// `PortElement::getConnectedOutput` (MaterialX 1.39.5): a nodegraph's
    /// or node's output, looked up from the scope of the port's parent,
    /// else a document-scope output named by `output`.
    fn connected_output(&self, port: ElementRef) -> Option<ElementRef> {
        let output_string = self.attr_or_empty(port, "output");
        let scope = self.parent(port).and_then(|p| self.parent(p));
        let owner = match (self.attr(port, "nodegraph"), self.attr(port, "nodename")) {
            (Some(ng), _) => self.resolve_reference(port, ng, scope, ElementKind::NodeGraph),
            (None, Some(nn)) => self.resolve_reference(port, nn, scope, ElementKind::Node),
            (None, None) => None,
        };
        let result = owner.and_then(|o| {
            let outs = self.children_of(o, ElementKind::Output);
            if outs.is_empty() {
                None
            } else if output_string.is_empty() {
                outs.first().copied()
            } else {
                self.child_of(o, output_string, ElementKind::Output)
            }
        });
        result.or_else(|| self.document_output(port, output_string))
    }

    /// `getAncestorOfType<GraphElement>`: the nearest nodegraph or document.
    fn graph_element(&self, e: ElementRef) -> Option<ElementRef> {
        let mut cur = Some(e);
        while let Some(c) = cur {
            if self.d(c).kind(c.id).is_graph() {
                return Some(c);
            }
            cur = self.parent(c);
        }
        None
    }

    /// `getConnectedNode` once no connected output was found: for an input
    /// of a nodegraph, a document-scope node first (`Input::getConnectedNode`);
    /// then the node of that name in the nearest graph element
    /// (`PortElement::getConnectedNode`).
    fn connected_node(&self, port: ElementRef) -> Option<ElementRef> {
        let nodename = self.attr_or_empty(port, "nodename");
        let d = self.d(port);
        if d.kind(port.id) == ElementKind::Input {
            let parent_is_graph = self.parent(port).is_some_and(|p| self.d(p).kind(p.id) == ElementKind::NodeGraph);
            if parent_is_graph {
                let root = ElementRef { in_library: port.in_library, id: ElementId::ROOT };
                if let Some(n) = self.child_of(root, nodename, ElementKind::Node) {
                    return Some(n);
                }
            }
        }
        self.graph_element(port).and_then(|g| self.child_of(g, nodename, ElementKind::Node))
    }

    fn port(&mut self, port: ElementRef, ctx: usize) -> String {
        let d = self.d(port);
        let is_input = d.kind(port.id) == ElementKind::Input;
        if is_input {
            if let Some(iname) = d.attribute(port.id, "interfacename") {
                if ctx != 0 {
                    return match self.contexts[ctx].iter().find(|(n, _)| n == iname) {
                        Some((_, h)) => h.clone(),
                        None => digest(&format!("unbound:{iname}")),
                    };
                }
                // `Input::getInterfaceInput`: an input of the nearest graph
                // element (a nodegraph, or the document itself).
                let iface = self.graph_element(port).and_then(|g| self.child_of(g, iname, ElementKind::Input));
                if let Some(iface) = iface {
                    return self.element(iface, ctx);
                }
            }
        }
        if let Some(out) = self.connected_output(port) {
            let parent = self.parent(out).unwrap_or(out);
            let pk = self.d(parent).kind(parent.id);
            if pk == ElementKind::NodeGraph || pk == ElementKind::Document {
                return self.element(out, ctx);
            }
            let name = self.d(out).name(out.id).to_owned();
            return self.via_node(parent, Some(&name), ctx);
        }
        if let Some(node) = self.connected_node(port) {
            let output = d.attribute(port.id, "output").map(str::to_owned);
            return self.via_node(node, output.as_deref(), ctx);
        }
        let ty = d.attribute(port.id, "type").unwrap_or("");
        if is_input {
            if let Some(g) = d.attribute(port.id, "defaultgeomprop") {
                return digest(&self.geomprop(g, ty));
            }
        }
        digest(&format!("v:{ty}:{}", canon(ty, d.attribute(port.id, "value").unwrap_or(""))))
    }
}
