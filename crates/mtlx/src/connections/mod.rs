//! Connections: the one place that answers "what is this port connected to".
//!
//! MaterialX stores every connection on the downstream port, as attributes:
//! - `nodename` (+ `output` for one of several outputs): a node in the
//!   port's scope;
//! - `nodegraph` + `output`: an output of a nodegraph in the port's scope;
//! - `interfacename`: an interface input of the enclosing nodegraph (for a
//!   functional graph, the input of the nodedef it implements);
//! - a bare `output`: a document-scope `<output>` (MaterialX's last resort).
//!
//! The *scope* of a port ([`port_scope`]) is where its references are looked
//! up: for an input of a node, the node's parent graph; for an input of a
//! nodegraph (an interface input, fed from outside), the graph's parent; for
//! an output of a nodegraph (fed from inside), the graph itself; for a
//! document-scope output, the document. Nested nodegraphs follow the same
//! rules at every depth.
//!
//! [`connection`] resolves one port. When a port carries several bindings
//! (an error the validator reports), the one used is the first of
//! `interfacename`, `nodegraph`, `nodename`, bare `output`, which is the
//! order MaterialX's `Input::getConnectedNode` tries them.
//!
//! One binding is broken by our rules but read by MaterialX: an
//! `interfacename` on an input of a node at document scope, which MaterialX
//! takes to name a document-scope `<input>`. `connection` reports it broken;
//! `document_scope_interface_input` says which `<input>` MaterialX reads, for
//! the edits that must keep what it computes.
//!
//! [`connected_node`] follows a port through nodegraph boundaries to the
//! node that feeds it: the relation upstream traversal walks.
//!
//! [`Referrers`] is the reverse: the ports that refer to an element. Its
//! index is built once per document and kept right by every edit (see
//! `index`).
//!
//! Edits change connections through here too: [`connect`] a port to a
//! [`Target`], [`disconnect`] it, [`retarget`] one reference after a
//! rename, or [`rebind`] several attributes at once, each one update of
//! the index.

mod feed;
mod index;
mod write;

pub use feed::connected_node;
pub use index::RefKind;
pub(crate) use index::{BINDING_ATTRIBUTES, ConnectionIndex};
pub(crate) use write::VALUE_OR_CONNECTION;
pub use write::{Target, connect, connect_instead_of_value, disconnect, disconnect_node, rebind, retarget};

use crate::definitions::{Definitions, ElementRef};
use crate::document::{Document, ElementId, ElementKind, Sym};

/// What a port is connected to.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Source {
    /// An output of a node in the port's scope (`nodename`). `output` is the
    /// node instance's own `<output>` child named by the port's `output`
    /// attribute, when the instance declares one; the name itself is in
    /// [`Connection::output_name`].
    Node {
        /// The node.
        node: ElementId,
        /// The node's `<output>` child, if the instance has one of that name.
        output: Option<ElementId>,
    },
    /// An output of a nodegraph in the port's scope (`nodegraph` + `output`).
    GraphOutput {
        /// The nodegraph.
        graph: ElementId,
        /// Its output.
        output: ElementId,
    },
    /// An interface input of the enclosing nodegraph (`interfacename`). For a
    /// functional nodegraph the input is the nodedef's, possibly in the data
    /// library.
    Interface {
        /// The enclosing nodegraph.
        graph: ElementId,
        /// The interface input.
        input: ElementRef,
    },
    /// A document-scope `<output>` named by a bare `output` attribute.
    DocumentOutput {
        /// The output.
        output: ElementId,
    },
}

/// A resolved connection of a port.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Connection<'a> {
    /// What the port is connected to.
    pub source: Source,
    /// The `output` attribute of the port, if any: which output of a
    /// multi-output node or nodegraph.
    pub output_name: Option<&'a str>,
    /// Which binding attribute made the connection.
    pub via: RefKind,
}

/// A binding that refers to something that is not there.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum Broken {
    /// `nodename` names no node in the scope.
    #[error("no node '{name}' in scope '{scope}'")]
    NoSuchNode {
        /// The name.
        name: String,
        /// The scope's path ("" for the document).
        scope: String,
    },
    /// `nodegraph` names no nodegraph in the scope.
    #[error("no nodegraph '{name}' in scope '{scope}'")]
    NoSuchGraph {
        /// The name.
        name: String,
        /// The scope's path.
        scope: String,
    },
    /// `output` names no output of the nodegraph (or the graph has none).
    #[error("nodegraph '{graph}' has no output '{name}'")]
    NoSuchGraphOutput {
        /// The graph's path.
        graph: String,
        /// The output name ("" when none was given and the graph has no output).
        name: String,
    },
    /// `interfacename` names no input of the enclosing graph's interface.
    #[error("interface input '{name}' not found on '{graph}'")]
    NoSuchInterfaceInput {
        /// The name.
        name: String,
        /// The enclosing graph's path ("" for the document, which has no interface).
        graph: String,
    },
    /// A bare `output` names no document-scope output.
    #[error("no output '{name}' at document scope")]
    NoSuchDocumentOutput {
        /// The name.
        name: String,
    },
}

/// Where the references of `port` are looked up (see the module docs), or
/// `None` for a port that takes no connections (on a nodedef, say).
pub fn port_scope(doc: &Document, port: ElementId) -> Option<ElementId> {
    scope_in(doc, doc.parent(port)?, doc.kind(port))
}

/// Where a port of `kind` (an input or an output) that `owner` holds, or
/// would hold, looks its references up: the rule of [`port_scope`], for a
/// port not (yet) in the document, such as one an editor is completing.
pub fn scope_in(doc: &Document, owner: ElementId, kind: ElementKind) -> Option<ElementId> {
    match (kind, doc.kind(owner)) {
        (_, ElementKind::Document) => Some(owner),
        (ElementKind::Output, ElementKind::NodeGraph) => Some(owner),
        (_, ElementKind::NodeGraph | ElementKind::Node) => doc.parent(owner),
        _ => None,
    }
}

/// What `port` is connected to: `Ok(None)` when it has no connection
/// (a value, or nothing), `Err` when its binding refers to nothing.
pub fn connection(doc: &Document, port: ElementId) -> Result<Option<Connection<'_>>, Broken> {
    let Some(scope) = port_scope(doc, port) else { return Ok(None) };
    connection_in(doc, doc.kind(port), scope, PortBinding::of(doc, port))
}

/// What a port of `kind` that `owner` would hold, with the binding
/// attributes `binding`, would connect to: [`connection`] for a port not
/// (yet) in the document, such as one an editor is completing as it is
/// typed.
pub fn written_connection<'a>(
    doc: &'a Document,
    owner: ElementId,
    kind: ElementKind,
    binding: PortBinding<'a>,
) -> Result<Option<Connection<'a>>, Broken> {
    let Some(scope) = scope_in(doc, owner, kind) else { return Ok(None) };
    connection_in(doc, kind, scope, binding)
}

/// The non-empty binding attributes of a port: what [`written_connection`]
/// resolves for a port not yet in the document, and what validation, which
/// reads every attribute of a port in one pass, hands on without looking
/// them up again.
#[derive(Copy, Clone, Debug, Default)]
pub struct PortBinding<'a> {
    /// `interfacename`.
    pub interfacename: Option<&'a str>,
    /// `nodegraph`.
    pub nodegraph: Option<&'a str>,
    /// `nodename`.
    pub nodename: Option<&'a str>,
    /// `output`.
    pub output: Option<&'a str>,
}

impl<'a> PortBinding<'a> {
    /// The binding attributes of `port`, read in one pass over its
    /// attributes (traversal asks for several of them per input).
    #[inline(always)]
    pub(crate) fn of(doc: &'a Document, port: ElementId) -> PortBinding<'a> {
        let mut b = PortBinding::default();
        // The binding attributes' symbols are the same in every document:
        // names are compared as integers.
        let binding = |s| matches!(s, Sym::NODENAME | Sym::NODEGRAPH | Sym::INTERFACENAME | Sym::OUTPUT);
        for (key, value) in doc.attribute_symbols_where(port, binding) {
            let slot = match key {
                Sym::NODENAME => &mut b.nodename,
                Sym::NODEGRAPH => &mut b.nodegraph,
                Sym::INTERFACENAME => &mut b.interfacename,
                Sym::OUTPUT => &mut b.output,
                _ => continue,
            };
            // The first of a repeated attribute wins, as `Document::attribute` finds it.
            slot.get_or_insert(value);
        }
        b
    }

    /// The bindings these attributes make, with a `value` attribute when
    /// `value` is true.
    pub(crate) fn bindings(self, value: bool) -> Bindings {
        Bindings {
            value,
            nodename: self.nodename.is_some(),
            nodegraph: self.nodegraph.is_some(),
            interfacename: self.interfacename.is_some(),
            bare_output: self.bare_output().is_some(),
        }
    }

    /// `output` when neither `nodename` nor `nodegraph` is given: a
    /// connection to a document-scope output.
    pub(crate) fn bare_output(self) -> Option<&'a str> {
        if self.nodename.is_none() && self.nodegraph.is_none() { self.output } else { None }
    }
}

/// [`connection`] of a port of `kind`, whose scope is `scope` (its
/// [`port_scope`]) and whose binding attributes are `binding`.
pub(crate) fn connection_in<'a>(
    doc: &'a Document,
    kind: ElementKind,
    scope: ElementId,
    binding: PortBinding<'a>,
) -> Result<Option<Connection<'a>>, Broken> {
    let output_name = binding.output;
    let scope_path = || doc.path(scope);

    if let Some(name) = binding.interfacename {
        if kind == ElementKind::Input {
            let input = interface_input(doc, scope, name)
                .ok_or_else(|| Broken::NoSuchInterfaceInput { name: name.to_owned(), graph: scope_path() })?;
            return Ok(Some(Connection {
                source: Source::Interface { graph: scope, input },
                output_name,
                via: RefKind::Interface,
            }));
        }
    }
    if let Some(name) = binding.nodegraph {
        let graph = doc
            .child_of_kind(scope, name, ElementKind::NodeGraph)
            .ok_or_else(|| Broken::NoSuchGraph { name: name.to_owned(), scope: scope_path() })?;
        let output = match output_name {
            Some(o) => doc.child_of_kind(graph, o, ElementKind::Output),
            // MaterialX takes the graph's first output when none is named.
            None => doc.children_of_kind(graph, ElementKind::Output).next(),
        }
        .ok_or_else(|| Broken::NoSuchGraphOutput {
            graph: doc.path(graph),
            name: output_name.unwrap_or("").to_owned(),
        })?;
        return Ok(Some(Connection {
            source: Source::GraphOutput { graph, output },
            output_name,
            via: RefKind::Graph,
        }));
    }
    if let Some(name) = binding.nodename {
        let node = doc
            .child_of_kind(scope, name, ElementKind::Node)
            .ok_or_else(|| Broken::NoSuchNode { name: name.to_owned(), scope: scope_path() })?;
        let output = output_name.and_then(|o| doc.child_of_kind(node, o, ElementKind::Output));
        return Ok(Some(Connection { source: Source::Node { node, output }, output_name, via: RefKind::Node }));
    }
    if let Some(name) = output_name {
        let output = doc
            .child_of_kind(ElementId::ROOT, name, ElementKind::Output)
            .ok_or_else(|| Broken::NoSuchDocumentOutput { name: name.to_owned() })?;
        return Ok(Some(Connection {
            source: Source::DocumentOutput { output },
            output_name,
            via: RefKind::DocumentOutput,
        }));
    }
    Ok(None)
}

/// The interface input `name` of graph element `graph`: its own `<input>`,
/// or for a functional graph the active input of its nodedef. The document
/// has no interface.
pub fn interface_input(doc: &Document, graph: ElementId, name: &str) -> Option<ElementRef> {
    if doc.kind(graph) != ElementKind::NodeGraph {
        return None;
    }
    if let Some(own) = doc.child_of_kind(graph, name, ElementKind::Input) {
        return Some(ElementRef::local(own));
    }
    let defs = Definitions::of(doc);
    let nodedef = defs.nodegraph_nodedef(ElementRef::local(graph))?;
    defs.active_input(nodedef, name)
}

/// The document-scope `<input>` that the `interfacename` of `port` names,
/// for an input of a node at document scope: `None` for any other port, or
/// when the document has no `<input>` of that name.
///
/// By our rules the document has no interface, so [`connection`] answers
/// such a binding with [`Broken::NoSuchInterfaceInput`] and validation
/// rejects it. MaterialX reads it otherwise: `Input::getInterfaceInput`
/// looks the name up on the nearest enclosing graph element, and the
/// document is one, so at document scope it finds a top-level `<input>`
/// (the corpus's `stdlib/nodegraphs/top_level_input.mtlx` binds a node
/// input that way, and MaterialX validates and renders it). An edit that
/// must keep what MaterialX computes, such as grouping the node into a new
/// graph whose interface the binding would name instead, asks this for
/// what MaterialX reads.
pub(crate) fn document_scope_interface_input(doc: &Document, port: ElementId) -> Option<ElementId> {
    if doc.kind(port) != ElementKind::Input {
        return None;
    }
    let owner = doc.parent(port)?;
    let scope = doc.parent(owner)?;
    if doc.kind(owner) != ElementKind::Node || doc.kind(scope) != ElementKind::Document {
        return None;
    }
    let name = PortBinding::of(doc, port).interfacename?;
    doc.child_of_kind(scope, name, ElementKind::Input)
}

/// The bindings authored on a port, for the one-binding rule.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct Bindings {
    /// A `value` attribute.
    pub value: bool,
    /// A non-empty `nodename`.
    pub nodename: bool,
    /// A non-empty `nodegraph`.
    pub nodegraph: bool,
    /// A non-empty `interfacename`.
    pub interfacename: bool,
    /// A non-empty `output` with neither `nodename` nor `nodegraph`.
    pub bare_output: bool,
}

impl Bindings {
    /// The bindings of `port`.
    pub fn of(doc: &Document, port: ElementId) -> Bindings {
        PortBinding::of(doc, port).bindings(doc.has_attribute(port, "value"))
    }

    /// How many bindings there are (MaterialX counts value, nodename,
    /// nodegraph, interfacename and a bare output).
    pub fn count(self) -> usize {
        [self.value, self.nodename, self.nodegraph, self.interfacename, self.bare_output]
            .into_iter()
            .filter(|&b| b)
            .count()
    }

    /// Whether any connection attribute is set.
    pub fn is_connected(self) -> bool {
        self.nodename || self.nodegraph || self.interfacename || self.bare_output
    }
}

/// The ports that refer to elements of one document, through its
/// connection index (built on first use, then kept right by every edit;
/// [`Document::index_connections`] builds it ahead).
#[derive(Copy, Clone)]
pub struct Referrers<'a> {
    doc: &'a Document,
    index: &'a ConnectionIndex,
}

impl<'a> Referrers<'a> {
    /// The downstream view of `doc` (its index is built on first use).
    pub fn of(doc: &'a Document) -> Referrers<'a> {
        Referrers { doc, index: doc.connection_index() }
    }

    /// The ports whose binding of kind `kind` names `name` in `scope`, in
    /// element-id order.
    pub fn referring(self, scope: ElementId, kind: RefKind, name: &str) -> &'a [ElementId] {
        self.index.ports(self.doc, scope, kind, name)
    }

    /// The ports connected to node `node` by `nodename` (any output of it).
    pub fn ports_on_node(self, node: ElementId) -> impl Iterator<Item = ElementId> + 'a {
        let doc = self.doc;
        let scope = doc.parent(node).unwrap_or(ElementId::ROOT);
        self.referring(scope, RefKind::Node, doc.name(node))
            .iter()
            .copied()
            .filter(move |&p| resolves_to(doc, p, |s| matches!(s, Source::Node { node: n, .. } if n == node)))
    }

    /// The ports connected to output `output` of nodegraph `graph`
    /// (`nodegraph` + `output`, or `nodegraph` alone for its first output).
    pub fn ports_on_graph_output(self, output: ElementId) -> impl Iterator<Item = ElementId> + 'a {
        let doc = self.doc;
        let graph = doc.parent(output).unwrap_or(ElementId::ROOT);
        let scope = doc.parent(graph).unwrap_or(ElementId::ROOT);
        self.referring(scope, RefKind::Graph, doc.name(graph)).iter().copied().filter(move |&p| {
            resolves_to(doc, p, |s| matches!(s, Source::GraphOutput { output: o, .. } if o == output))
        })
    }

    /// The ports connected to any output of nodegraph `graph`.
    pub fn ports_on_graph(self, graph: ElementId) -> impl Iterator<Item = ElementId> + 'a {
        let doc = self.doc;
        let scope = doc.parent(graph).unwrap_or(ElementId::ROOT);
        self.referring(scope, RefKind::Graph, doc.name(graph))
            .iter()
            .copied()
            .filter(move |&p| resolves_to(doc, p, |s| matches!(s, Source::GraphOutput { graph: g, .. } if g == graph)))
    }

    /// The inner ports bound by `interfacename` to interface input `input`
    /// of its nodegraph.
    pub fn ports_on_interface_input(self, input: ElementId) -> impl Iterator<Item = ElementId> + 'a {
        let doc = self.doc;
        let graph = doc.parent(input).unwrap_or(ElementId::ROOT);
        self.referring(graph, RefKind::Interface, doc.name(input)).iter().copied().filter(move |&p| {
            resolves_to(doc, p, |s| matches!(s, Source::Interface { input: i, .. } if i == ElementRef::local(input)))
        })
    }

    /// The ports connected to document-scope output `output` by a bare `output`.
    pub fn ports_on_document_output(self, output: ElementId) -> impl Iterator<Item = ElementId> + 'a {
        let doc = self.doc;
        self.referring(ElementId::ROOT, RefKind::DocumentOutput, doc.name(output))
            .iter()
            .copied()
            .filter(move |&p| resolves_to(doc, p, |s| matches!(s, Source::DocumentOutput { output: o } if o == output)))
    }
}

fn resolves_to(doc: &Document, port: ElementId, want: impl Fn(Source) -> bool) -> bool {
    matches!(connection(doc, port), Ok(Some(c)) if want(c.source))
}

#[cfg(test)]
mod tests;
