//! Editing a compound nodegraph's interface: publishing an inner input,

use super::group::is_valid_name;
use crate::connections::{self, Bindings, Referrers, Target};
use crate::definitions::{Definitions, ElementRef};
use crate::document::{Document, EditError, ElementId, ElementKind, Position};

/// Attributes that travel with a value.
const QUALIFIERS: [&str; 3] = ["colorspace", "unit", "unittype"];

/// Why an interface edit was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum InterfaceError {
    /// The element is not inside (or on) a compound nodegraph.
    #[error("'{0}' is not in a compound nodegraph")]
    NotInCompoundGraph(String),
    /// The node has no such input, authored or declared.
    #[error("'{node}' has no input '{input}', and its definition declares none")]
    NoSuchInput {
        /// The node's path.
        node: String,
        /// The input name.
        input: String,
    },
    /// The element is not an interface port of a compound nodegraph.
    #[error("'{0}' is not an interface port of a compound nodegraph")]
    NotAnInterfacePort(String),
    /// The input to publish is connected.
    #[error("'{0}' is connected: only an input holding a value can be published")]
    Connected(String),
    /// The input's default is a geometric property.
    #[error("the default of '{0}' is a geometric property, which only a definition can declare")]
    GeomPropDefault(String),
    /// The interface input to unpublish is connected from outside.
    #[error("'{0}' is connected from outside the nodegraph: its connection cannot move inside")]
    ConnectedFromOutside(String),
    /// The interface input to unpublish has no value for its inner inputs.
    #[error("'{0}' has no value to give back to the inputs bound to it")]
    NoValue(String),
    /// The new name is already used in the graph.
    #[error("the name '{name}' is already taken in '{scope}'")]
    NameTaken {
        /// The name.
        name: String,
        /// The graph's path.
        scope: String,
    },
    /// The new name is not a valid MaterialX name.
    #[error("'{0}' is not a valid name")]
    InvalidName(String),
    /// An edit failed.
    #[error(transparent)]
    Edit(#[from] EditError),
}

fn is_compound_graph(doc: &Document, graph: ElementId) -> bool {
    doc.kind(graph) == ElementKind::NodeGraph && !Definitions::of(doc).is_functional(ElementRef::local(graph))
}

fn check_new_name(doc: &Document, graph: ElementId, name: &str) -> Result<(), InterfaceError> {
    if !is_valid_name(name) {
        return Err(InterfaceError::InvalidName(name.to_owned()));
    }
    if doc.child(graph, name).is_some() {
        return Err(InterfaceError::NameTaken { name: name.to_owned(), scope: doc.path(graph) });
    }
    Ok(())
}

/// Publishes input `input` of `node` (a node in a compound nodegraph) on
/// the graph's interface, as `as_name` (default: the input's name). Returns
/// the new interface input.
pub fn publish_input(
    doc: &mut Document,
    node: ElementId,
    input: &str,
    as_name: Option<&str>,
) -> Result<ElementId, InterfaceError> {
    let graph = doc.parent(node).unwrap_or(ElementId::ROOT);
    if doc.kind(node) != ElementKind::Node || !is_compound_graph(doc, graph) {
        return Err(InterfaceError::NotInCompoundGraph(doc.path(node)));
    }
    let name = as_name.unwrap_or(input);
    check_new_name(doc, graph, name)?;
    // What the interface input carries: the inner input's own type, value
    // and qualifiers, or its declaration's.
    let own = doc.child_of_kind(node, input, ElementKind::Input);
    let mut attrs: Vec<(&str, String)> = Vec::new();
    match own {
        Some(port) => {
            if Bindings::of(doc, port).is_connected() {
                return Err(InterfaceError::Connected(doc.path(port)));
            }
            for k in ["type", "value"].into_iter().chain(QUALIFIERS) {
                if let Some(v) = doc.attribute(port, k) {
                    attrs.push((k, v.to_owned()));
                }
            }
        }
        None => {
            let defs = Definitions::of(doc);
            let decl = defs
                .nodedef(node)
                .and_then(|nd| defs.active_input(nd, input))
                .ok_or_else(|| InterfaceError::NoSuchInput { node: doc.path(node), input: input.to_owned() })?;
            let d = decl.element(doc);
            if d.nonempty("defaultgeomprop").is_some() {
                return Err(InterfaceError::GeomPropDefault(format!("{}/{input}", doc.path(node))));
            }
            for k in ["type", "value"].into_iter().chain(QUALIFIERS) {
                if let Some(v) = d.attribute(k).filter(|v| k == "value" || !v.is_empty()) {
                    attrs.push((k, v.to_owned()));
                }
            }
        }
    }
    let pos = match doc.children_of_kind(graph, ElementKind::Input).last() {
        Some(last) => Position::After(last),
        None => Position::First,
    };
    let iface = doc.add_element(graph, "input", name, pos)?;
    for (k, v) in &attrs {
        doc.set_attribute(iface, k, v)?;
    }
    let port = match own {
        Some(port) => {
            // The value and its qualifiers moved to the interface input.
            let moved: Vec<&str> = ["value"].into_iter().chain(QUALIFIERS).collect();
            connections::rebind(doc, port, &moved, &[])?;
            port
        }
        None => {
            let port = doc.add_element(node, "input", input, Position::Last)?;
            let ty = attrs.iter().find(|(k, _)| *k == "type").map_or("", |(_, v)| v.as_str()).to_owned();
            doc.set_attribute(port, "type", &ty)?;
            port
        }
    };
    connections::connect(doc, port, Target::Interface(name))?;
    Ok(iface)
}

/// Unpublishes interface input `iface` of a compound nodegraph: its value
/// goes back to every inner port bound to it, and it is removed. Returns
/// how many ports got the value back.
pub fn unpublish_input(doc: &mut Document, iface: ElementId) -> Result<usize, InterfaceError> {
    let graph = doc.parent(iface).unwrap_or(ElementId::ROOT);
    if doc.kind(iface) != ElementKind::Input || !is_compound_graph(doc, graph) {
        return Err(InterfaceError::NotAnInterfacePort(doc.path(iface)));
    }
    if Bindings::of(doc, iface).is_connected() {
        return Err(InterfaceError::ConnectedFromOutside(doc.path(iface)));
    }
    let bound: Vec<ElementId> = Referrers::of(doc).ports_on_interface_input(iface).collect();
    let mut carried: Vec<(&str, String)> = Vec::new();
    for k in ["value"].into_iter().chain(QUALIFIERS) {
        if let Some(v) = doc.attribute(iface, k) {
            carried.push((k, v.to_owned()));
        }
    }
    if !bound.is_empty() && !carried.iter().any(|(k, _)| *k == "value") {
        return Err(InterfaceError::NoValue(doc.path(iface)));
    }
    let carried: Vec<(&str, &str)> = carried.iter().map(|(k, v)| (*k, v.as_str())).collect();
    for &port in &bound {
        connections::rebind(doc, port, &["interfacename"], &carried)?;
    }
    doc.remove(iface)?;
    Ok(bound.len())
}

/// Renames interface port `port` (an input or output of a compound
/// nodegraph) to `new_name`, with every reference to it. Returns how many
/// references followed.
pub fn rename_port(doc: &mut Document, port: ElementId, new_name: &str) -> Result<usize, InterfaceError> {
    let graph = doc.parent(port).unwrap_or(ElementId::ROOT);
    let kind = doc.kind(port);
    if !matches!(kind, ElementKind::Input | ElementKind::Output) || !is_compound_graph(doc, graph) {
        return Err(InterfaceError::NotAnInterfacePort(doc.path(port)));
    }
    if doc.name(port) == new_name {
        return Ok(0);
    }
    check_new_name(doc, graph, new_name)?;
    let ds = Referrers::of(doc);
    let (refs, attr): (Vec<ElementId>, &str) = if kind == ElementKind::Input {
        (ds.ports_on_interface_input(port).collect(), "interfacename")
    } else {
        // A port naming no output takes the graph's first: it stays as it is.
        let named = ds
            .ports_on_graph_output(port)
            .filter(|&p| matches!(connections::connection(doc, p), Ok(Some(c)) if c.output_name.is_some()));
        (named.collect(), "output")
    };
    doc.rename(port, new_name)?;
    for &r in &refs {
        connections::retarget(doc, r, attr, new_name)?;
    }
    Ok(refs.len())
}
