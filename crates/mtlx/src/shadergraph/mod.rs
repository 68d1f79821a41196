//! The shader-generation graph: what a shading-language generator sees of a
//! renderable element, as a flat graph of nodes and ports.
//!
//! [`shader_graph`] derives it, read-only, from a material node, a shader
//! node or an output:
//! - every node carries every input of its definition, with the instance's
//!   binding or the definition's default;
//! - compound nodegraphs are crossed and functional graphs expanded, so
//!   no nodegraph is left: a node whose [`TARGET`] implementation is a
//!   nodegraph is replaced by that graph's nodes (recursively, virtually:
//!   the document is not edited), while nodes implemented in source code
//!   stay nodes;
//! - an unconnected input whose definition names a `defaultgeomprop` reads a
//!   geometric node (`geomprop_UV0` for `UV0`, a `texcoord` with `index` 0);
//! - `constant` nodes and `dot` nodes of filenames are elided, their value
//!   pushed to the inputs they fed, as MaterialX 1.39.5 does by default;
//! - only nodes that feed the root are kept, upstream first.
//!
//! Ports are *public* (bindable as shader inputs: [`ShaderGraph::public_inputs`],
//! or exposed as roots: [`ShaderGraph::outputs`]) or private. The public
//! inputs are the ports MaterialX 1.39.5's GLSL generator publishes as its
//! `PublicUniforms` with the complete interface: every unconnected, editable
//! input of a node at the top level (in the document or in a compound
//! nodegraph), every unconnected input of a node implemented by a nodegraph
//! (the inputs of its expansion bound to it read that one public port), the
//! root's unconnected inputs and, for an output of a nodegraph, the
//! interface inputs its nodes use. Inputs inside an expanded functional
//! graph are private unless bound to such a port (or unconnected filenames,
//! which the GLSL generator binds at any depth). See docs/shadergraph.md.
//!
//! Every connection is resolved through [`crate::connections`], every
//! definition and implementation through [`Definitions`](crate::Definitions).
//!
//! ```
//! use mtlx::{read_str, ReadOptions};
//! let text = r#"<materialx version="1.39">
//!   <nodedef name="ND_scale_float" node="scale"><input name="in" type="float" value="1"/>
//!     <input name="by" type="float" value="2"/><output name="out" type="float"/></nodedef>
//!   <implementation name="IM_scale_float_genglsl" nodedef="ND_scale_float" target="genglsl"/>
//!   <output name="result" type="float" nodename="s"/>
//!   <scale name="s" type="float"><input name="in" type="float" value="3"/></scale>
//! </materialx>"#;
//! let doc = read_str(text, "scale.mtlx", &ReadOptions::default()).unwrap();
//! let graph = mtlx::shadergraph::shader_graph(&doc, doc.find_path("result").unwrap()).unwrap();
//! assert_eq!(graph.nodes.len(), 1);
//! assert_eq!(graph.public_paths().collect::<Vec<_>>(), ["s/in", "s/by"]);
//! ```

mod build;
mod publish;

use crate::document::{Document, ElementId, ElementKind};
use crate::types::StandardType;
use serde::Serialize;

pub use publish::is_editable;

/// The shading-language target whose implementations decide what is
/// expanded: MaterialX's GLSL generator.
pub const TARGET: &str = "genglsl";

/// The shader-generation graph of one renderable element.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ShaderGraph {
    /// The path of the element it was built from.
    pub element: String,
    /// The nodes, upstream first.
    pub nodes: Vec<ShaderNode>,
    /// The public inputs: the ports bindable as shader inputs.
    #[serde(serialize_with = "publish::serialize_public_paths")]
    pub public_inputs: Vec<PublicInput>,
    /// The roots: what the graph evaluates.
    pub outputs: Vec<GraphOutput>,
}

impl ShaderGraph {
    /// The element paths of the public inputs, in order.
    pub fn public_paths(&self) -> impl Iterator<Item = &str> + '_ {
        self.public_inputs.iter().map(|p| p.path.as_str())
    }

    /// The node called `name`.
    pub fn node(&self, name: &str) -> Option<&ShaderNode> {
        self.nodes.iter().find(|n| n.name == name)
    }
}

/// A node of the flattened graph.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ShaderNode {
    /// Unique in the graph: the node's element path for a node of the
    /// document; the expanded node's path under the name of the node it
    /// expands (`SR/node1`); `geomprop_<NAME>` for a geometric node.
    pub name: String,
    /// The node category.
    pub category: String,
    /// The name of its nodedef.
    pub nodedef: Option<String>,
    /// The element path of the node element it comes from (in the document
    /// or its data library), `None` for a geometric node.
    #[serde(skip)]
    pub source: Option<String>,
    /// Every input of its definition, in the definition's order.
    pub inputs: Vec<ShaderInput>,
    /// Every output of its definition.
    pub outputs: Vec<ShaderOutput>,
}

impl ShaderNode {
    /// The input called `name`.
    pub fn input(&self, name: &str) -> Option<&ShaderInput> {
        self.inputs.iter().find(|i| i.name == name)
    }
}

/// An input of a node.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ShaderInput {
    /// The name.
    pub name: String,
    /// The type.
    #[serde(rename = "type")]
    pub type_name: String,
    /// The value, when not connected (`None` when there is none).
    pub value: Option<String>,
    /// The upstream output, `NODE.OUTPUT`.
    #[serde(serialize_with = "publish::serialize_connection")]
    pub connection: Option<ShaderConnection>,
    /// Whether it reads a public port.
    pub public: bool,
    /// The element path its binding comes from, when one does: the input
    /// itself, the interface input or upstream input it takes its value
    /// from, or the public port it reads.
    pub path: Option<String>,
}

/// An upstream connection: an output of a node of the graph.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShaderConnection {
    /// The index of the node in [`ShaderGraph::nodes`].
    pub node: usize,
    /// The node's name.
    pub node_name: String,
    /// The output's name.
    pub output: String,
}

/// An output of a node.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ShaderOutput {
    /// The name.
    pub name: String,
    /// The type.
    #[serde(rename = "type")]
    pub type_name: String,
}

/// Where a public input comes from.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PublicKind {
    /// An unconnected input of a node at the top level.
    NodeInput,
    /// An unconnected input of a node implemented by a nodegraph; the
    /// inputs of its expansion bound to it read it.
    GraphNodeInput,
    /// An unconnected input of the root node.
    RootInput,
    /// An interface input of the nodegraph whose output is the root.
    Interface,
    /// An input of a geometric node set from its geompropdef.
    GeomProp,
    /// An unconnected `filename` input inside an expansion: MaterialX's
    /// GLSL generator binds every file texture's file, at any depth.
    FileInput,
}

/// A public input: one uniform of the generated shader.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PublicInput {
    /// The element path it stands for.
    pub path: String,
    /// The uniform name MaterialX gives it (`<node>_<input>`, or the
    /// interface input's name).
    pub name: String,
    /// The type.
    #[serde(rename = "type")]
    pub type_name: String,
    /// Its value.
    pub value: Option<String>,
    /// What it is.
    pub kind: PublicKind,
    /// The inputs that read it: (node index, input index).
    pub readers: Vec<(usize, usize)>,
}

/// A root of the graph.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GraphOutput {
    /// The name.
    pub name: String,
    /// The type.
    #[serde(rename = "type")]
    pub type_name: String,
    /// The element path of the root.
    pub path: String,
    /// What it is connected to.
    #[serde(serialize_with = "publish::serialize_connection")]
    pub connection: Option<ShaderConnection>,
    /// Its value, when nothing feeds it.
    pub value: Option<String>,
}

/// Why no shader graph could be built.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ShaderGraphError {
    /// The element is not a node or an output.
    #[error("'{0}' is not a material node, a shader node or an output")]
    NotRenderable(String),
    /// A node has no matching definition.
    #[error("could not find a nodedef for node '{0}'")]
    NoNodeDef(String),
    /// A binding refers to nothing.
    #[error("'{port}': {problem}")]
    Broken {
        /// The port's path.
        port: String,
        /// What is wrong.
        problem: crate::connections::Broken,
    },
    /// A node depends on itself.
    #[error("cycle through node '{0}'")]
    Cycle(String),
    /// A nodegraph implementation has no output to follow.
    #[error("nodegraph '{graph}' has no output '{output}'")]
    NoGraphOutput {
        /// The graph's path.
        graph: String,
        /// The output name asked for ("" for the first).
        output: String,
    },
    /// A defaultgeomprop names no geompropdef, or no geometric nodedef fits.
    #[error("defaultgeomprop '{name}' on '{port}': {problem}")]
    GeomProp {
        /// The geomprop name.
        name: String,
        /// The input's path.
        port: String,
        /// What is missing.
        problem: String,
    },
    /// The graph nests deeper than [`MAX_DEPTH`] nodes.
    #[error("the graph upstream of '{0}' nests deeper than {MAX_DEPTH} nodes")]
    TooDeep(String),
    /// Expanding the definitions would create more than [`MAX_NODES`] nodes
    /// (a few definitions that each instantiate the next twice grow it
    /// exponentially).
    #[error("the graph upstream of '{0}' expands to more than {MAX_NODES} nodes")]
    TooLarge(String),
}

/// How deep dependencies may nest (a guard for the recursive build).
pub const MAX_DEPTH: usize = 400;

/// How many nodes and expansions one shader graph may hold (real ones hold
/// hundreds; the bound keeps a small hostile document from taking gigabytes).
pub const MAX_NODES: usize = 100_000;

/// The shader-generation graph of `element`: a material node, a shader node
/// or an output (see the module docs).
pub fn shader_graph(doc: &Document, element: ElementId) -> Result<ShaderGraph, ShaderGraphError> {
    build::Builder::new(doc).build(element)
}

/// The elements MaterialX's `findRenderableElements` offers: the material
/// nodes at document scope with a shader connected; when there are none, the document-scope outputs
/// and the outputs of the document's nodegraphs (functional ones too),
/// light shaders and closures left out.
pub fn renderable_elements(doc: &Document) -> Vec<ElementId> {
    let root = doc.root();
    let defs = crate::Definitions::of(doc);
    let materials: Vec<ElementId> = doc
        .children_of_kind(root, ElementKind::Node)
        .filter(|&n| doc.attribute(n, "type") == Some("material"))
        // A material with no shader connected renders nothing, unless a
        // nodegraph implements it (its shaders are inside).
        .filter(|&n| {
            doc.children_of_kind(n, ElementKind::Input)
                .any(|i| matches!(crate::connections::connection(doc, i), Ok(Some(_))))
                || defs.node_graph_implementation(crate::ElementRef::local(n)).is_some()
        })
        .collect();
    if !materials.is_empty() {
        return materials;
    }
    // Light shaders and closures are not renderable on their own.
    let renderable = |o: &ElementId| {
        doc.attribute(*o, "type")
            .and_then(StandardType::from_name)
            .is_none_or(|t| !(t.is_closure() || t == StandardType::LightShader))
    };
    let mut out: Vec<ElementId> = doc.children_of_kind(root, ElementKind::Output).filter(renderable).collect();
    for graph in doc.children_of_kind(root, ElementKind::NodeGraph) {
        out.extend(doc.children_of_kind(graph, ElementKind::Output).filter(renderable));
    }
    out
}
