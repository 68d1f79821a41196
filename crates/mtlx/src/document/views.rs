//! Typed views over the arena: `Copy` pairs of a document and an id.
//!
//! [`Element`] offers what every element has; the typed views ([`Node`],
//! [`NodeGraph`], [`Input`], ...) add their kind's attributes and children and
//! are made with `cast`, which checks the kind. Every typed view derefs to
//! [`Element`]. Accessors return views, iterators or `Option`s and never
//! panic: a missing attribute is `None`. What a reference *resolves to* is
//! answered by the module that owns the rule, behind the view:
//! [`Port::connection`] and [`Port::connected_node`] by
//! [`crate::connections`], [`Node::nodedef`] by
//! [`Definitions`](crate::Definitions), [`Node::upstream`] and
//! [`Node::downstream`] by [`crate::traverse`].

use super::{Document, ElementId, ElementKind};
use crate::connections::{self, Broken, Connection};
use crate::{Definitions, traverse};
use std::fmt;

/// Any element of a document.
#[derive(Copy, Clone)]
pub struct Element<'a> {
    doc: &'a Document,
    id: ElementId,
}

impl fmt::Debug for Element<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "<{} {:?}> {:?}", self.category(), self.path(), self.id)
    }
}

impl PartialEq for Element<'_> {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.doc, other.doc) && self.id == other.id
    }
}

impl Eq for Element<'_> {}

impl<'a> Element<'a> {
    pub(crate) fn new(doc: &'a Document, id: ElementId) -> Element<'a> {
        Element { doc, id }
    }

    /// The element's id.
    pub fn id(self) -> ElementId {
        self.id
    }

    /// The document the element belongs to.
    pub fn doc(self) -> &'a Document {
        self.doc
    }

    /// The element's kind.
    pub fn kind(self) -> ElementKind {
        self.doc.kind(self.id)
    }

    /// The element's category (its tag).
    pub fn category(self) -> &'a str {
        self.doc.category(self.id)
    }

    /// The element's name.
    pub fn name(self) -> &'a str {
        self.doc.name(self.id)
    }

    /// The element's name path.
    pub fn path(self) -> String {
        self.doc.path(self.id)
    }

    /// The value of attribute `name`.
    pub fn attribute(self, name: &str) -> Option<&'a str> {
        self.doc.attribute(self.id, name)
    }

    /// The value of attribute `name` if present and not empty.
    pub fn nonempty(self, name: &str) -> Option<&'a str> {
        self.attribute(name).filter(|v| !v.is_empty())
    }

    /// Attributes in source order.
    pub fn attributes(self) -> impl ExactSizeIterator<Item = (&'a str, &'a str)> + 'a {
        self.doc.attributes(self.id)
    }

    /// The `type` attribute.
    pub fn type_name(self) -> Option<&'a str> {
        self.attribute("type")
    }

    /// The parent element.
    pub fn parent(self) -> Option<Element<'a>> {
        self.doc.parent(self.id).map(|p| Element::new(self.doc, p))
    }

    /// Child elements (trivia excluded), in order.
    pub fn children(self) -> impl Iterator<Item = Element<'a>> + 'a {
        let doc = self.doc;
        doc.children(self.id).map(move |c| Element::new(doc, c))
    }

    /// Children of one kind, in order.
    pub fn children_of_kind(self, kind: ElementKind) -> impl Iterator<Item = Element<'a>> + 'a {
        let doc = self.doc;
        doc.children_of_kind(self.id, kind).map(move |c| Element::new(doc, c))
    }

    /// The child called `name`.
    pub fn child(self, name: &str) -> Option<Element<'a>> {
        self.doc.child(self.id, name).map(|c| Element::new(self.doc, c))
    }

    /// Whether this is the document element.
    pub fn is_document(self) -> bool {
        self.id == ElementId::ROOT
    }

    /// The element as a [`Node`], if it is one.
    pub fn as_node(self) -> Option<Node<'a>> {
        Node::cast(self)
    }

    /// The element as a [`NodeGraph`], if it is one.
    pub fn as_nodegraph(self) -> Option<NodeGraph<'a>> {
        NodeGraph::cast(self)
    }

    /// The element as an [`Input`], if it is one.
    pub fn as_input(self) -> Option<Input<'a>> {
        Input::cast(self)
    }

    /// The element as an [`Output`], if it is one.
    pub fn as_output(self) -> Option<Output<'a>> {
        Output::cast(self)
    }

    /// The element as a [`NodeDef`], if it is one.
    pub fn as_nodedef(self) -> Option<NodeDef<'a>> {
        NodeDef::cast(self)
    }

    /// The element as a [`Port`] (input or output), if it is one.
    pub fn as_port(self) -> Option<Port<'a>> {
        Port::cast(self)
    }

    /// The nearest enclosing graph element (document or nodegraph).
    pub fn enclosing_graph(self) -> Element<'a> {
        Element::new(self.doc, self.doc.enclosing_graph(self.id))
    }
}

macro_rules! typed_view {
    ($(#[$meta:meta])* $name:ident, $($kind:ident)|+) => {
        $(#[$meta])*
        #[derive(Copy, Clone, PartialEq, Eq)]
        pub struct $name<'a>(Element<'a>);

        impl<'a> $name<'a> {
            /// The view of `element`, if it is of this kind.
            pub fn cast(element: Element<'a>) -> Option<Self> {
                matches!(element.kind(), $(ElementKind::$kind)|+).then_some($name(element))
            }

            /// The element of `doc` with id `id`, if it is of this kind.
            pub fn from_id(doc: &'a Document, id: ElementId) -> Option<Self> {
                if !doc.is_live(id) {
                    return None;
                }
                Self::cast(Element::new(doc, id))
            }

            /// The untyped view.
            pub fn element(self) -> Element<'a> {
                self.0
            }
        }

        impl<'a> std::ops::Deref for $name<'a> {
            type Target = Element<'a>;
            fn deref(&self) -> &Element<'a> {
                &self.0
            }
        }

        impl fmt::Debug for $name<'_> {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                self.0.fmt(f)
            }
        }
    };
}

typed_view!(
    /// A node instance: `<image>`, `<standard_surface>`, `<surfacematerial>`...
    Node, Node
);
typed_view!(
    /// A `<nodegraph>`: compound, or functional when it implements a nodedef.
    NodeGraph, NodeGraph
);
typed_view!(
    /// An `<input>`, on a node, nodegraph, nodedef or implementation.
    Input, Input
);
typed_view!(
    /// An `<output>`, on a node, nodegraph, nodedef, or at document scope.
    Output, Output
);
typed_view!(
    /// An input or an output.
    Port, Input | Output
);
typed_view!(
    /// A `<nodedef>`.
    NodeDef, NodeDef
);
typed_view!(
    /// An `<implementation>`.
    Implementation, Implementation
);
typed_view!(
    /// A `<typedef>`.
    TypeDef, TypeDef
);
typed_view!(
    /// A `<geompropdef>`.
    GeomPropDef, GeomPropDef
);
typed_view!(
    /// A `<token>`.
    Token, Token
);
typed_view!(
    /// An element with inputs and outputs: node, nodegraph, nodedef,
    /// implementation or variant (MaterialX's InterfaceElement).
    Interface, Node | NodeGraph | NodeDef | Implementation | Variant
);

impl<'a> Interface<'a> {
    /// The `<input>` children, in order.
    pub fn inputs(self) -> impl Iterator<Item = Input<'a>> + 'a {
        self.children_of_kind(ElementKind::Input).map(Input)
    }

    /// The `<output>` children, in order.
    pub fn outputs(self) -> impl Iterator<Item = Output<'a>> + 'a {
        self.children_of_kind(ElementKind::Output).map(Output)
    }

    /// The `<token>` children, in order.
    pub fn tokens(self) -> impl Iterator<Item = Token<'a>> + 'a {
        self.children_of_kind(ElementKind::Token).map(Token)
    }

    /// The input called `name`.
    pub fn input(self, name: &str) -> Option<Input<'a>> {
        self.child(name).and_then(Input::cast)
    }

    /// The output called `name`.
    pub fn output(self, name: &str) -> Option<Output<'a>> {
        self.child(name).and_then(Output::cast)
    }

    /// The `nodedef` attribute.
    pub fn nodedef_name(self) -> Option<&'a str> {
        self.nonempty("nodedef")
    }

    /// The `version` attribute.
    pub fn version(self) -> Option<&'a str> {
        self.nonempty("version")
    }

    /// The `target` attribute.
    pub fn target(self) -> Option<&'a str> {
        self.nonempty("target")
    }
}

macro_rules! interface_accessors {
    ($name:ident) => {
        impl<'a> $name<'a> {
            /// The view as an [`Interface`].
            pub fn interface(self) -> Interface<'a> {
                Interface(self.0)
            }
            /// The `<input>` children, in order.
            pub fn inputs(self) -> impl Iterator<Item = Input<'a>> + 'a {
                self.interface().inputs()
            }
            /// The `<output>` children, in order.
            pub fn outputs(self) -> impl Iterator<Item = Output<'a>> + 'a {
                self.interface().outputs()
            }
            /// The input called `name`.
            pub fn input(self, name: &str) -> Option<Input<'a>> {
                self.interface().input(name)
            }
            /// The output called `name`.
            pub fn output(self, name: &str) -> Option<Output<'a>> {
                self.interface().output(name)
            }
            /// The `nodedef` attribute.
            pub fn nodedef_name(self) -> Option<&'a str> {
                self.interface().nodedef_name()
            }
        }
    };
}

interface_accessors!(Node);
interface_accessors!(NodeGraph);
interface_accessors!(NodeDef);
interface_accessors!(Implementation);

impl<'a> NodeGraph<'a> {
    /// The nodes directly inside the graph, in order.
    pub fn nodes(self) -> impl Iterator<Item = Node<'a>> + 'a {
        self.children_of_kind(ElementKind::Node).map(Node)
    }

    /// The nodegraphs directly inside the graph (nested compound graphs).
    pub fn nodegraphs(self) -> impl Iterator<Item = NodeGraph<'a>> + 'a {
        self.children_of_kind(ElementKind::NodeGraph).map(NodeGraph)
    }
}

impl<'a> NodeDef<'a> {
    /// The `node` attribute: the category of the nodes it defines.
    pub fn node_category(self) -> Option<&'a str> {
        self.nonempty("node")
    }

    /// The `nodegroup` attribute.
    pub fn nodegroup(self) -> Option<&'a str> {
        self.nonempty("nodegroup")
    }
}

impl<'a> Implementation<'a> {
    /// The `nodegraph` attribute.
    pub fn nodegraph_name(self) -> Option<&'a str> {
        self.nonempty("nodegraph")
    }
}

macro_rules! port_accessors {
    ($name:ident) => {
        impl<'a> $name<'a> {
            /// The `value` attribute.
            pub fn value(self) -> Option<&'a str> {
                self.attribute("value")
            }
            /// The `nodename` attribute, if not empty.
            pub fn nodename(self) -> Option<&'a str> {
                self.nonempty("nodename")
            }
            /// The `nodegraph` attribute, if not empty.
            pub fn nodegraph(self) -> Option<&'a str> {
                self.nonempty("nodegraph")
            }
            /// The `output` attribute, if not empty.
            pub fn output_name(self) -> Option<&'a str> {
                self.nonempty("output")
            }
            /// The `interfacename` attribute, if not empty.
            pub fn interfacename(self) -> Option<&'a str> {
                self.nonempty("interfacename")
            }
            /// The `colorspace` attribute.
            pub fn colorspace(self) -> Option<&'a str> {
                self.nonempty("colorspace")
            }
            /// Whether `uniform="true"` is set on the port itself.
            pub fn is_uniform(self) -> bool {
                self.attribute("uniform") == Some("true")
            }
            /// The element the port belongs to (node, nodegraph, nodedef...),
            /// or the document for a document-scope output.
            pub fn owner(self) -> Element<'a> {
                self.parent().unwrap_or(self.0)
            }
        }
    };
}

port_accessors!(Input);
port_accessors!(Output);
port_accessors!(Port);

impl<'a> Input<'a> {
    /// The `defaultgeomprop` attribute.
    pub fn defaultgeomprop(self) -> Option<&'a str> {
        self.nonempty("defaultgeomprop")
    }

    /// Whether the input belongs to a nodegraph (an interface input).
    pub fn is_graph_input(self) -> bool {
        self.parent().is_some_and(|p| p.kind() == ElementKind::NodeGraph)
    }
}

impl<'a> Node<'a> {
    /// The `<token>` children, in order.
    pub fn tokens(self) -> impl Iterator<Item = Token<'a>> + 'a {
        self.interface().tokens()
    }
}

macro_rules! port_resolution {
    ($name:ident) => {
        impl<'a> $name<'a> {
            /// What the port is connected to, as [`connections::connection`]
            /// answers it: `Ok(None)` when it binds nothing, an error when a
            /// binding names nothing there.
            pub fn connection(self) -> Result<Option<Connection<'a>>, Broken> {
                connections::connection(self.doc(), self.id())
            }

            /// The node that feeds the port, followed through nodegraph
            /// boundaries ([`connections::connected_node`]).
            pub fn connected_node(self) -> Option<Node<'a>> {
                let doc = self.doc();
                connections::connected_node(doc, self.id()).and_then(|n| Node::from_id(doc, n))
            }
        }
    };
}

port_resolution!(Input);
port_resolution!(Output);
port_resolution!(Port);

impl<'a> Node<'a> {
    /// The nodedef the node instantiates, in the document or its data
    /// library, chosen as MaterialX's `Node::getNodeDef` chooses it
    /// ([`Definitions::nodedef`]).
    pub fn nodedef(self) -> Option<NodeDef<'a>> {
        let doc = self.doc();
        let found = Definitions::of(doc).nodedef(self.id())?;
        NodeDef::from_id(found.document(doc)?, found.id)
    }

    /// The edges upstream of the node, walked as MaterialX's
    /// `traverseGraph` does ([`traverse::Upstream`]); inside definitions
    /// too with [`traverse::Upstream::new`]'s options.
    pub fn upstream(self) -> traverse::Upstream<'a> {
        traverse::Upstream::new(self.doc(), self.id(), traverse::UpstreamOptions::default())
    }

    /// The edges downstream of the node, to every port it feeds and on
    /// ([`traverse::Downstream`]).
    pub fn downstream(self) -> traverse::Downstream<'a> {
        traverse::Downstream::new(self.doc(), self.id())
    }
}

impl<'a> Output<'a> {
    /// The edges upstream of the output ([`traverse::Upstream`]).
    pub fn upstream(self) -> traverse::Upstream<'a> {
        traverse::Upstream::new(self.doc(), self.id(), traverse::UpstreamOptions::default())
    }
}

/// Typed views of the document's elements.
impl Document {
    /// The element at name path `path` (`graph/node/input`), if there is one.
    pub fn find(&self, path: &str) -> Option<Element<'_>> {
        self.find_path(path).map(|id| Element::new(self, id))
    }

    /// Every node instance, at every depth, in document order.
    pub fn nodes(&self) -> impl Iterator<Item = Node<'_>> + '_ {
        self.all_elements().filter_map(move |e| Node::from_id(self, e))
    }

    /// Every nodegraph, at every depth, in document order.
    pub fn nodegraphs(&self) -> impl Iterator<Item = NodeGraph<'_>> + '_ {
        self.all_elements().filter_map(move |e| NodeGraph::from_id(self, e))
    }

    /// The material nodes: the document-scope nodes of type `material`, as
    /// MaterialX's `Document::getMaterialNodes`.
    pub fn materials(&self) -> impl Iterator<Item = Node<'_>> + '_ {
        self.children_of_kind(ElementId::ROOT, ElementKind::Node)
            .filter(move |&n| self.attribute(n, "type") == Some("material"))
            .map(move |n| Node(Element::new(self, n)))
    }

    /// The document's own nodedefs (not its library's), in order.
    pub fn nodedefs(&self) -> impl Iterator<Item = NodeDef<'_>> + '_ {
        self.children_of_kind(ElementId::ROOT, ElementKind::NodeDef).map(move |n| NodeDef(Element::new(self, n)))
    }
}
