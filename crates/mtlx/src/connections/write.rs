//! The write side of connections: what every edit that changes what a port
//! is connected to goes through, as every question about it goes through
//! [`connection`](super::connection).
//!
//! Each of these is one update of the connection index, however many
//! binding attributes change ([`Document::rebind`]). A port's `value` and
//! its other attributes are left alone unless asked: MaterialX keeps the
//! value of a connected input (unused while it is connected), and the edits
//! that drop it say so.

use crate::document::{Document, EditError, ElementId};

use super::BINDING_ATTRIBUTES;

/// What a port is to be connected to, as its binding attributes name it.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Target<'a> {
    /// An output of a node in the port's scope: `nodename`, with `output`
    /// when the node has several.
    Node {
        /// The node's name.
        node: &'a str,
        /// The output's name, if one is named.
        output: Option<&'a str>,
    },
    /// An output of a nodegraph in the port's scope: `nodegraph` + `output`.
    GraphOutput {
        /// The nodegraph's name.
        graph: &'a str,
        /// The output's name.
        output: &'a str,
    },
    /// An interface input of the enclosing nodegraph: `interfacename`.
    Interface(&'a str),
    /// A document-scope `<output>`: a bare `output`.
    DocumentOutput(&'a str),
}

impl<'a> Target<'a> {
    /// The binding attributes that name the target, the unused slot empty.
    fn attributes(self) -> ([(&'static str, &'a str); 2], usize) {
        match self {
            Target::Node { node, output: Some(output) } => ([("nodename", node), ("output", output)], 2),
            Target::Node { node, output: None } => ([("nodename", node), ("", "")], 1),
            Target::GraphOutput { graph, output } => ([("nodegraph", graph), ("output", output)], 2),
            Target::Interface(name) => ([("interfacename", name), ("", "")], 1),
            Target::DocumentOutput(name) => ([("output", name), ("", "")], 1),
        }
    }
}

/// Connects `port` to `target`: the binding attributes it had give way to
/// `target`'s; its value stays.
pub fn connect(doc: &mut Document, port: ElementId, target: Target<'_>) -> Result<(), EditError> {
    let (set, n) = target.attributes();
    doc.rebind(port, &BINDING_ATTRIBUTES, &set[..n])
}

/// Connects `port` to `target` in place of its value: as [`connect`], with
/// the `value` attribute removed too (a port an edit wires up afresh, whose
/// old value would only mislead a reader).
pub fn connect_instead_of_value(doc: &mut Document, port: ElementId, target: Target<'_>) -> Result<(), EditError> {
    let (set, n) = target.attributes();
    doc.rebind(port, &VALUE_OR_CONNECTION, &set[..n])
}

/// Removes every binding attribute of `port` (its value stays); whether
/// it had one.
pub fn disconnect(doc: &mut Document, port: ElementId) -> Result<bool, EditError> {
    let had = BINDING_ATTRIBUTES.iter().any(|k| doc.has_attribute(port, k));
    if had {
        doc.rebind(port, &BINDING_ATTRIBUTES, &[])?;
    }
    Ok(had)
}

/// Removes the `nodename` of `port`, with its `output`: a reference that
/// names a node which is going away (or a name a node is about to take),
/// while any other binding the port has stays for validation to report.
pub fn disconnect_node(doc: &mut Document, port: ElementId) -> Result<(), EditError> {
    doc.rebind(port, &["nodename", "output"], &[])
}

/// Sets binding attribute `attr` of `port` to `name`, leaving the others:
/// a reference following its target's rename (`interfacename` after an
/// interface input's, `output` after a graph output's).
///
/// # Errors
/// [`EditError::Refused`] when `attr` is not a binding attribute; as
/// [`Document::set_attribute`] otherwise.
pub fn retarget(doc: &mut Document, port: ElementId, attr: &str, name: &str) -> Result<(), EditError> {
    if !BINDING_ATTRIBUTES.contains(&attr) {
        return Err(EditError::Refused(format!("'{attr}' is not a binding attribute")));
    }
    doc.rebind(port, &[], &[(attr, name)])
}

/// Replaces what `port` carries in one update: the attributes `remove`
/// names go, then each of `set` is set (a removed and set one goes to the
/// end, as MaterialX writes a new attribute). The general form of the
/// others, for an edit that moves a value and a connection together (an
/// interface input's value given back to the ports bound to it).
pub fn rebind(doc: &mut Document, port: ElementId, remove: &[&str], set: &[(&str, &str)]) -> Result<(), EditError> {
    doc.rebind(port, remove, set)
}

/// The binding attributes and `value`: what a port holds that says where
/// its value comes from.
pub(crate) const VALUE_OR_CONNECTION: [&str; 5] =
    [BINDING_ATTRIBUTES[0], BINDING_ATTRIBUTES[1], BINDING_ATTRIBUTES[2], BINDING_ATTRIBUTES[3], "value"];
