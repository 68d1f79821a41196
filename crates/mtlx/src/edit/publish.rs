//! Publishing a definition: a compound nodegraph becomes a nodedef and a

use super::group::{is_valid_name, node_references_to_graph};
use super::namer::Namer;
use crate::connections::{self, Bindings, Referrers, Target};
use crate::definitions::{Definitions, ElementRef};
use crate::document::{Document, EditError, ElementId, ElementKind, Position};

/// Attributes of an interface port that are connections (or layout), not
/// part of a definition.
const NOT_DEFINITION: [&str; 7] = ["nodename", "nodegraph", "output", "interfacename", "channels", "xpos", "ypos"];
/// Attributes that connect a port.
const CONNECTION: [&str; 4] = crate::connections::BINDING_ATTRIBUTES;

/// What to publish a graph as: [`PublishOptions::new`] with the category,
/// then `with_` methods for the rest.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct PublishOptions {
    /// The node category the definition declares (`node=`).
    pub category: String,
    /// The nodedef's name; default `ND_<category>`.
    pub nodedef: Option<String>,
    /// The nodedef's `nodegroup`.
    pub nodegroup: Option<String>,
    /// The nodedef's `version`.
    pub version: Option<String>,
    /// The nodedef's `doc` string.
    pub doc: Option<String>,
    /// Replace the original graph by an instance of the new node.
    pub replace: bool,
}

impl PublishOptions {
    /// Publishing as a definition of node category `category`, with the
    /// defaults for everything else.
    pub fn new(category: impl Into<String>) -> PublishOptions {
        PublishOptions { category: category.into(), ..PublishOptions::default() }
    }
}

option_setters!(PublishOptions {
    with_nodedef => nodedef: Option<String>,
    with_nodegroup => nodegroup: Option<String>,
    with_version => version: Option<String>,
    with_doc => doc: Option<String>,
    with_replace => replace: bool,
});

/// Why a publication was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PublishError {
    /// The element is not a compound nodegraph.
    #[error("'{0}' is not a compound nodegraph")]
    NotCompound(String),
    /// No category was given.
    #[error("a definition needs a node category")]
    NoCategory,
    /// A name is not a valid MaterialX name.
    #[error("'{0}' is not a valid name")]
    InvalidName(String),
    /// The nodedef's name is taken.
    #[error("the name '{0}' is already taken at document scope (or by a library definition)")]
    NodeDefTaken(String),
    /// Replacing needs an output to connect the instance by.
    #[error("'{0}' has no outputs: no instance can stand for it")]
    NoOutputs(String),
    /// An edit failed.
    #[error(transparent)]
    Edit(#[from] EditError),
}

/// What a publication made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Published {
    /// The new nodedef.
    pub nodedef: ElementId,
    /// The functional nodegraph implementing it.
    pub graph: ElementId,
    /// With `replace`, the instance that took the original graph's place.
    pub instance: Option<ElementId>,
}

/// Publishes compound nodegraph `graph` as a definition; see the
/// [module docs](crate::edit).
pub fn publish(doc: &mut Document, graph: ElementId, options: &PublishOptions) -> Result<Published, PublishError> {
    if !doc.is_live(graph)
        || doc.kind(graph) != ElementKind::NodeGraph
        || Definitions::of(doc).is_functional(ElementRef::local(graph))
    {
        let path = if doc.is_live(graph) { doc.path(graph) } else { format!("{graph:?}") };
        return Err(PublishError::NotCompound(path));
    }
    let category = options.category.as_str();
    if category.is_empty() {
        return Err(PublishError::NoCategory);
    }
    if !is_valid_name(category) {
        return Err(PublishError::InvalidName(category.to_owned()));
    }
    let nd_name = options.nodedef.clone().unwrap_or_else(|| format!("ND_{category}"));
    if !is_valid_name(&nd_name) {
        return Err(PublishError::InvalidName(nd_name));
    }
    let in_library = doc.library().is_some_and(|l| l.child(ElementId::ROOT, &nd_name).is_some());
    if doc.child(ElementId::ROOT, &nd_name).is_some() || in_library {
        return Err(PublishError::NodeDefTaken(nd_name));
    }
    let outputs: Vec<ElementId> = doc.children_of_kind(graph, ElementKind::Output).collect();
    if options.replace && outputs.is_empty() {
        return Err(PublishError::NoOutputs(doc.path(graph)));
    }
    let mut namer = Namer::new();

    // The nodedef.
    let nodedef = doc.add_element(ElementId::ROOT, "nodedef", &nd_name, Position::Last)?;
    doc.set_attribute(nodedef, "node", category)?;
    for (k, v) in [("nodegroup", &options.nodegroup), ("version", &options.version), ("doc", &options.doc)] {
        if let Some(v) = v {
            doc.set_attribute(nodedef, k, v)?;
        }
    }
    // Inputs first, then outputs, as MaterialX lays a nodedef out.
    let ports: Vec<ElementId> = doc
        .children_with_trivia(graph)
        .filter(|&c| matches!(doc.kind(c), ElementKind::Input | ElementKind::Output))
        .collect();
    let (port_inputs, port_outputs): (Vec<ElementId>, Vec<ElementId>) =
        ports.iter().partition(|&&p| doc.kind(p) == ElementKind::Input);
    for p in port_inputs.into_iter().chain(port_outputs) {
        let attrs: Vec<(String, String)> = doc
            .attributes(p)
            .filter(|(k, _)| !NOT_DEFINITION.contains(k))
            .map(|(k, v)| (k.to_owned(), v.to_owned()))
            .collect();
        let name = doc.name(p).to_owned();
        let category = doc.category(p).to_owned();
        let decl = doc.add_element(nodedef, &category, &name, Position::Last)?;
        for (k, v) in &attrs {
            doc.set_attribute(decl, k, v)?;
        }
    }

    // The functional graph: a copy, by way of a scratch document (the
    // document cannot lend itself as the source of its own copy).
    let ng_base = match nd_name.strip_prefix("ND_") {
        Some(rest) => format!("NG_{rest}"),
        None => format!("NG_{nd_name}"),
    };
    let ng_name = namer.fresh_where(doc, ElementId::ROOT, &ng_base, |n| n != nd_name);
    let mut scratch = Document::new();
    let copy = scratch.copy_from(doc, graph, ElementId::ROOT, doc.name(graph), Position::Last)?;
    let functional = doc.copy_from(&scratch, copy, ElementId::ROOT, &ng_name, Position::Last)?;
    drop(scratch);
    doc.set_attribute(functional, "nodedef", &nd_name)?;
    let children: Vec<ElementId> = doc.children(functional).collect();
    for c in children {
        if doc.kind(c) == ElementKind::Input {
            doc.remove(c)?;
            continue;
        }
        doc.remove_attribute(c, "xpos")?;
        doc.remove_attribute(c, "ypos")?;
    }

    let instance = if options.replace { Some(replace(doc, graph, nodedef, category, &outputs)?) } else { None };
    Ok(Published { nodedef, graph: functional, instance })
}

/// Puts an instance of `category` in `graph`'s place, connected as the
/// graph was.
fn replace(
    doc: &mut Document,
    graph: ElementId,
    nodedef: ElementId,
    category: &str,
    outputs: &[ElementId],
) -> Result<ElementId, PublishError> {
    let ds = Referrers::of(doc);
    let mut consumers: Vec<(ElementId, String)> = Vec::new();
    for &o in outputs {
        consumers.extend(ds.ports_on_graph_output(o).map(|p| (p, doc.name(o).to_owned())));
    }
    // A `nodename` naming the graph connects nothing (MaterialX finds no
    // node by that name); once an instance takes the name it would connect
    // to it, so it goes, with its `output`, as when a graph is dissolved.
    let scope = doc.parent(graph).unwrap_or(ElementId::ROOT);
    let dangling = node_references_to_graph(doc, scope, graph);
    // The interface inputs that are connected: the instance's inputs.
    let mut inputs: Vec<(String, Vec<(String, String)>)> = Vec::new();
    for i in doc.children_of_kind(graph, ElementKind::Input) {
        if !Bindings::of(doc, i).is_connected() {
            continue;
        }
        let attrs = doc
            .attributes(i)
            .filter(|(k, v)| {
                *k == "type"
                    || ["colorspace", "unit", "unittype"].contains(k)
                    || (CONNECTION.contains(k) && !v.is_empty())
            })
            .map(|(k, v)| (k.to_owned(), v.to_owned()))
            .collect();
        inputs.push((doc.name(i).to_owned(), attrs));
    }
    let node_type = match outputs {
        [one] => doc.attribute(*one, "type").unwrap_or("").to_owned(),
        _ => "multioutput".to_owned(),
    };
    let name = doc.name(graph).to_owned();
    let pos = doc.next_sibling(graph).map_or(Position::Last, Position::Before);
    doc.remove(graph)?;
    for port in dangling {
        connections::disconnect_node(doc, port)?;
    }
    let node = doc.add_element(scope, category, &name, pos)?;
    doc.set_attribute(node, "type", &node_type)?;
    for (input, attrs) in &inputs {
        let i = doc.add_element(node, "input", input, Position::Last)?;
        for (k, v) in attrs {
            doc.set_attribute(i, k, v)?;
        }
    }
    // Another definition of the same category may match first: name ours.
    if Definitions::of(doc).nodedef(node) != Some(ElementRef::local(nodedef)) {
        let nd_name = doc.name(nodedef).to_owned();
        doc.set_attribute(node, "nodedef", &nd_name)?;
    }
    let several = outputs.len() > 1;
    for (port, output) in consumers {
        let output = several.then_some(output.as_str());
        connections::connect(doc, port, Target::Node { node: &name, output })?;
    }
    Ok(node)
}
