//! Ports: what every input and output binds to.
//!
//! Every connection is resolved by [`crate::connections::connection`]; this
//! module only judges the answer:
//! - the binding names something in scope (MaterialX's "Invalid port
//!   connection", "Interface name not found in referenced declaration");
//! - `output` names an output of the connected element, is given exactly
//!   when that element has several ("Multi-output type expected in port
//!   connection", "No output found for port connection"; MaterialX does not
//!   require the name on a connection to a multi-output node);
//! - the type that arrives (the upstream output's) is the port's
//!   ("Mismatched types in port connection", "Interface name refers to value
//!   element of a different type");
//! - one binding per input, and on node inputs at least one ("Node input has
//!   too many bindings", "Node input binds no value or connection");
//! - a uniform input takes no varying connection (MaterialX does not check);
//! - `<output>`s connect by `nodename` only; `interfacename` only on inputs
//!   and tokens.

use super::attrs::Attrs;
use super::{Checker, cycles, type_of};
use crate::ElementRef;
use crate::connections::{
    Bindings, Broken, Connection, Source, connection, connection_in, interface_input, port_scope,
};
use crate::diagnostic::Code;
use crate::document::{ElementId, ElementKind};

/// Node categories that pass a value through unchanged: fed by a value or
/// an interface input, they may feed a uniform input (the corpus feeds
/// `image/file` from a `dot` of a filename).
const PASS_THROUGH: [&str; 2] = ["constant", "dot"];

pub(super) fn check_port(c: &mut Checker<'_>, port: ElementId, attrs: &Attrs<'_>) {
    let doc = c.doc;
    // Ports of definitions declare; they do not connect.
    let Some(scope) = port_scope(doc, port) else { return };
    let Some(owner) = doc.parent(port) else { return };
    let owner_kind = doc.kind(owner);
    let is_input = doc.kind(port) == ElementKind::Input;
    let binding = attrs.binding();
    let bindings = binding.bindings(attrs.value().is_some());
    // Resolved once, for these checks and the cycle check's graph.
    let resolved = connection_in(doc, doc.kind(port), scope, binding);
    if let Ok(Some(conn)) = &resolved {
        cycles::record(c, port, owner, owner_kind, conn.source);
    }

    if is_input && matches!(owner_kind, ElementKind::Node | ElementKind::NodeGraph) {
        check_binding_count(c, port, owner_kind, bindings);
    }
    if !is_input && (bindings.nodegraph || bindings.bare_output) {
        let attr = if bindings.nodegraph { "nodegraph" } else { "output" };
        c.report_at(
            Code::OutputConnectionKind,
            port,
            attr,
            format!(
                "the output '{}' connects by {attr}; an <output> connects to a node in its scope by nodename (and output) only",
                doc.name(port)
            ),
        );
        return;
    }
    match resolved {
        Ok(None) => {}
        Ok(Some(conn)) => check_connection(c, port, attrs, conn),
        Err(broken) => report_broken(c, port, &broken),
    }
}

fn check_binding_count(c: &mut Checker<'_>, port: ElementId, owner_kind: ElementKind, bindings: Bindings) {
    let doc = c.doc;
    if bindings.count() > 1 {
        let mut names = Vec::new();
        if bindings.value {
            names.push("value");
        }
        if bindings.nodename {
            names.push("nodename");
        }
        if bindings.nodegraph {
            names.push("nodegraph");
        }
        if bindings.interfacename {
            names.push("interfacename");
        }
        if bindings.bare_output {
            names.push("output");
        }
        c.report(
            Code::TooManyBindings,
            port,
            format!(
                "the input '{}' has {} bindings ({}); an input takes one value or one connection",
                doc.name(port),
                names.len(),
                names.join(", ")
            ),
        );
    } else if bindings.count() == 0 && owner_kind == ElementKind::Node {
        c.report(
            Code::UnboundInput,
            port,
            format!(
                "the input '{}' has neither a value nor a connection (leave it out to take the definition's default)",
                doc.name(port)
            ),
        );
    }
}

fn report_broken(c: &mut Checker<'_>, port: ElementId, broken: &Broken) {
    let doc = c.doc;
    let port_name = doc.name(port);
    let scope_text = |scope: &str| if scope.is_empty() { "the document".to_owned() } else { format!("'{scope}'") };
    match broken {
        Broken::NoSuchNode { name, scope } => {
            let mut message = format!("'{port_name}' connects to node '{name}', which is not in {}", scope_text(scope));
            let scope_id = port_scope(doc, port).unwrap_or(doc.root());
            if doc.child_of_kind(scope_id, name, ElementKind::NodeGraph).is_some() {
                message.push_str(&format!(" ('{name}' is a nodegraph: connect with nodegraph=\"{name}\")"));
            }
            c.report_at(Code::DanglingConnection, port, "nodename", message);
        }
        Broken::NoSuchGraph { name, scope } => c.report_at(
            Code::DanglingConnection,
            port,
            "nodegraph",
            format!("'{port_name}' connects to nodegraph '{name}', which is not in {}", scope_text(scope)),
        ),
        Broken::NoSuchDocumentOutput { name } => c.report_at(
            Code::DanglingConnection,
            port,
            "output",
            format!("'{port_name}' connects to output '{name}', which is not at document scope"),
        ),
        Broken::NoSuchGraphOutput { graph, name } => {
            let (attr, message) = if name.is_empty() {
                ("nodegraph", format!("'{port_name}' connects to nodegraph '{graph}', which has no output"))
            } else {
                (
                    "output",
                    format!(
                        "'{port_name}' connects to output '{name}' of nodegraph '{graph}', which has no such output"
                    ),
                )
            };
            c.report_at(Code::NoSuchOutput, port, attr, message);
        }
        Broken::NoSuchInterfaceInput { name, graph } => {
            let message = if graph.is_empty() {
                format!(
                    "'{port_name}' is bound to interface input '{name}', but at document scope there is no interface"
                )
            } else {
                format!(
                    "'{port_name}' is bound to interface input '{name}', which nodegraph '{graph}' does not declare"
                )
            };
            c.report_at(Code::NoSuchInterfaceInput, port, "interfacename", message);
        }
    }
}

/// What arrives over a connection: the element that produces it and its type.
struct Arrival<'a> {
    /// The upstream output (or node, for a single-output node).
    from: ElementId,
    /// The type, if it is known.
    type_name: Option<&'a str>,
}

fn check_connection(c: &mut Checker<'_>, port: ElementId, attrs: &Attrs<'_>, conn: Connection<'_>) {
    let doc = c.doc;
    let port_name = doc.name(port);
    let arrival = match conn.source {
        Source::Node { node, output } => node_arrival(c, port, node, output, conn.output_name),
        Source::GraphOutput { graph, output } => {
            let count = doc.children_of_kind(graph, ElementKind::Output).count();
            match conn.output_name {
                None if count > 1 => c.report_at(
                    Code::MissingOutputName,
                    port,
                    "nodegraph",
                    format!(
                        "'{port_name}' connects to nodegraph '{}', which has {count} outputs, without saying which (add output=\"...\")",
                        doc.path(graph)
                    ),
                ),
                Some(name) if count <= 1 && c.defs.is_functional(ElementRef::local(graph)) => c.report_at(
                    Code::OutputOnSingleOutput,
                    port,
                    "output",
                    format!(
                        "'{port_name}' names output '{name}' of functional nodegraph '{}', which has a single output",
                        doc.path(graph)
                    ),
                ),
                _ => {}
            }
            Some(Arrival { from: output, type_name: doc.attribute(output, "type") })
        }
        Source::Interface { graph, input } => {
            let idoc = input.doc(doc);
            let input_type = idoc.attribute(input.id, "type").unwrap_or("");
            let port_type = attrs.type_name();
            if input_type != port_type {
                let mut d = c
                    .diagnostic(
                        Code::InterfaceTypeMismatch,
                        port,
                        format!(
                            "'{port_name}' is of type '{port_type}' but is bound to interface input '{}' of nodegraph '{}', of type '{input_type}'",
                            idoc.name(input.id),
                            doc.path(graph)
                        ),
                    )
                    .at_attribute(doc, "interfacename");
                if !input.in_library {
                    d = d.with_label(doc, input.id, format!("declared here as '{input_type}'"));
                }
                c.push(d);
            }
            // An interface input may feed a uniform: nothing more to check.
            return;
        }
        Source::DocumentOutput { output } => {
            if !Bindings::of(doc, output).nodename {
                let d = c
                    .diagnostic(
                        Code::DanglingConnection,
                        port,
                        format!(
                            "'{port_name}' connects to document output '{}', which connects to no node",
                            doc.name(output)
                        ),
                    )
                    .at_attribute(doc, "output")
                    .with_label(doc, output, "this output connects to nothing");
                c.push(d);
                return;
            }
            Some(Arrival { from: output, type_name: doc.attribute(output, "type") })
        }
    };
    let Some(arrival) = arrival else { return };
    if let Some(arriving) = arrival.type_name {
        let port_type = attrs.type_name();
        if !types_connect(port_type, arriving) {
            let attr = match conn.via {
                crate::connections::RefKind::Node => "nodename",
                crate::connections::RefKind::Graph => "nodegraph",
                _ => "output",
            };
            let d = c
                .diagnostic(
                    Code::ConnectionTypeMismatch,
                    port,
                    format!(
                        "'{port_name}' is of type '{port_type}' but '{}' delivers '{arriving}'",
                        doc.path(arrival.from)
                    ),
                )
                .at_attribute(doc, attr)
                .with_label(doc, arrival.from, format!("this is of type '{arriving}'"));
            c.push(d);
        }
    }
    if doc.kind(port) == ElementKind::Input && is_uniform(c, port, attrs) {
        check_uniform(c, port, conn.source);
    }
}

/// Whether a value of type `arriving` may feed a port of type `port_type`.
fn types_connect(port_type: &str, arriving: &str) -> bool {
    port_type == arriving
}

/// What arrives from node `node` (its output `output_name`, or its only
/// output), reporting a missing, superfluous or unknown output name.
fn node_arrival<'a>(
    c: &mut Checker<'a>,
    port: ElementId,
    node: ElementId,
    instance_output: Option<ElementId>,
    output_name: Option<&str>,
) -> Option<Arrival<'a>> {
    let doc = c.doc;
    let port_name = doc.name(port);
    let node_type = type_of(doc, node);
    let nodedef = c.nodedef_of(node).map(|m| m.nodedef);
    let Some(name) = output_name else {
        if node_type == "multioutput" {
            c.report_at(
                Code::MissingOutputName,
                port,
                "nodename",
                format!(
                    "'{port_name}' connects to node '{}', which has several outputs, without saying which (add output=\"...\")",
                    doc.path(node)
                ),
            );
            return None;
        }
        return Some(Arrival { from: node, type_name: doc.attribute(node, "type") });
    };
    // The output: the instance's own `<output>` child, else the definition's.
    let declared = instance_output.map(|o| (o, doc.attribute(o, "type").unwrap_or(""))).or_else(|| {
        let nd = nodedef?;
        let out = c.defs.active_output(nd, name)?;
        Some((node, out.element(doc).type_name().unwrap_or("")))
    });
    match declared {
        Some((from, type_name)) => {
            if node_type != "multioutput" {
                c.report_at(
                    Code::OutputOnSingleOutput,
                    port,
                    "output",
                    format!(
                        "'{port_name}' names output '{name}' of node '{}', which is of type '{node_type}', not multioutput (leave output out)",
                        doc.path(node)
                    ),
                );
            }
            Some(Arrival { from, type_name: Some(type_name) })
        }
        None => {
            // A node without a definition has the outputs it declares
            // itself, and no others (MaterialX, which looks only in the
            // definition, finds none at all).
            let which = if nodedef.is_some() {
                "which has no such output"
            } else {
                "which has no definition and declares no such <output>"
            };
            let d = c
                .diagnostic(
                    Code::NoSuchOutput,
                    port,
                    format!("'{port_name}' connects to output '{name}' of node '{}', {which}", doc.path(node)),
                )
                .at_attribute(doc, "output")
                .with_label(doc, node, "this node");
            c.push(d);
            None
        }
    }
}

/// Whether input `port` is uniform: by its own `uniform` attribute, or (on a
/// node) by its definition's.
fn is_uniform(c: &mut Checker<'_>, port: ElementId, attrs: &Attrs<'_>) -> bool {
    let doc = c.doc;
    if let Some(u) = attrs.uniform() {
        return u == "true";
    }
    let Some(owner) = doc.parent(port) else { return false };
    if doc.kind(owner) != ElementKind::Node {
        return false;
    }
    c.node_declares_uniform(owner, doc.name(port))
}

/// A uniform input may be bound to an interface input, or to a constant or
/// dot node that is itself fed by values or interface inputs only.
fn check_uniform(c: &mut Checker<'_>, port: ElementId, source: Source) {
    let doc = c.doc;
    let upstream = match source {
        Source::Node { node, .. } => Some(node),
        Source::GraphOutput { output, .. } | Source::DocumentOutput { output } => match connection(doc, output) {
            Ok(Some(Connection { source: Source::Node { node, .. }, .. })) => Some(node),
            _ => None,
        },
        Source::Interface { .. } => return,
    };
    let Some(node) = upstream else { return };
    let category = doc.category(node);
    let passes = PASS_THROUGH.contains(&category)
        && doc.children_of_kind(node, ElementKind::Input).all(|i| {
            let b = Bindings::of(doc, i);
            !(b.nodename || b.nodegraph || b.bare_output)
        });
    if !passes {
        let d = c
            .diagnostic(
                Code::UniformFromVarying,
                port,
                format!(
                    "'{}' is uniform but is connected to '{}', a varying output; bind it to a value, an interface input, or a constant fed by one",
                    doc.name(port),
                    doc.path(node)
                ),
            )
            .with_label(doc, node, "varying");
        c.push(d);
    }
}

/// A token's `interfacename` names an input of the enclosing graph's
/// interface.
pub(super) fn check_token(c: &mut Checker<'_>, token: ElementId) {
    let doc = c.doc;
    let Some(name) = doc.attribute(token, "interfacename").filter(|n| !n.is_empty()) else { return };
    let Some(owner) = doc.parent(token) else { return };
    if doc.kind(owner) != ElementKind::Node {
        return;
    }
    let graph = doc.enclosing_graph(owner);
    if interface_input(doc, graph, name).is_none() {
        let message = if graph == doc.root() {
            format!(
                "the token '{}' is bound to interface input '{name}', but at document scope there is no interface",
                doc.name(token)
            )
        } else {
            format!(
                "the token '{}' is bound to interface input '{name}', which nodegraph '{}' does not declare",
                doc.name(token),
                doc.path(graph)
            )
        };
        c.report_at(Code::NoSuchInterfaceInput, token, "interfacename", message);
    }
}

/// `interfacename` belongs on inputs and tokens only.
pub(super) fn check_interfacename_allowed(c: &mut Checker<'_>, id: ElementId) {
    let doc = c.doc;
    if matches!(doc.kind(id), ElementKind::Input | ElementKind::Token) {
        return;
    }
    c.report_at(
        Code::InterfaceNameNotAllowed,
        id,
        "interfacename",
        format!(
            "the <{}> '{}' has an interfacename; only inputs and tokens bind to an interface",
            doc.category(id),
            doc.name(id)
        ),
    );
}
