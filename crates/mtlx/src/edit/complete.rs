//! Completing and minimising node instances.

use crate::connections::Bindings;
use crate::definitions::{Definitions, ElementRef};
use crate::document::{Document, EditError, ElementId, ElementKind, Position};
use crate::types::TypeRegistry;

/// Attributes that travel with a value.
const QUALIFIERS: [&str; 3] = ["colorspace", "unit", "unittype"];

/// What completing or minimising did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CompleteSummary {
    /// Nodes that gained or lost inputs.
    pub nodes_changed: usize,
    /// Inputs added (completing).
    pub inputs_added: usize,
    /// Inputs removed (minimising).
    pub inputs_removed: usize,
    /// Outputs added to `multioutput` nodes (completing).
    pub outputs_added: usize,
    /// Outputs removed from `multioutput` nodes (minimising).
    pub outputs_removed: usize,
    /// Inputs left out because their default is a geometric property.
    pub geomprop_defaults_left_out: usize,
}

/// Every node of the document, its own inputs and outputs aside, with its
/// nodedef.
fn nodes_with_definitions(doc: &Document) -> Vec<(ElementId, ElementRef)> {
    let defs = Definitions::of(doc);
    doc.all_elements()
        .filter(|&e| doc.kind(e) == ElementKind::Node)
        .filter_map(|n| Some((n, defs.nodedef(n)?)))
        .collect()
}

/// One port to add: input or output, its name, type, value and qualifiers.
struct NewPort {
    category: &'static str,
    name: String,
    attrs: Vec<(&'static str, String)>,
}

/// Whether `node` is a `multioutput` instance of a nodedef with several
/// outputs: the nodes whose outputs are completed and minimised.
fn has_several_outputs(doc: &Document, defs: Definitions<'_>, node: ElementId, nodedef: ElementRef) -> bool {
    doc.attribute(node, "type") == Some("multioutput") && defs.nodedef_type(nodedef) == "multioutput"
}

/// Adds to every node each input of its definition it leaves out, with the
/// default value, and to every `multioutput` node each output it leaves
/// out; see the [module docs](crate::edit).
pub fn complete(doc: &mut Document) -> Result<CompleteSummary, EditError> {
    let nodes = nodes_with_definitions(doc);
    complete_nodes(doc, nodes)
}

/// [`complete`] for one node: the inputs (and, for a `multioutput` node,
/// the outputs) of its definition it leaves out are added. A node with no
/// definition is left as it is.
pub fn complete_node(doc: &mut Document, node: ElementId) -> Result<CompleteSummary, EditError> {
    if !doc.is_live(node) || doc.kind(node) != ElementKind::Node {
        return Err(EditError::Refused(format!("'{}' is not a node", doc.path(node))));
    }
    let nodes: Vec<(ElementId, ElementRef)> =
        Definitions::of(doc).nodedef(node).map(|nd| (node, nd)).into_iter().collect();
    complete_nodes(doc, nodes)
}

fn complete_nodes(doc: &mut Document, nodes: Vec<(ElementId, ElementRef)>) -> Result<CompleteSummary, EditError> {
    let mut summary = CompleteSummary::default();
    let mut plan: Vec<(ElementId, Vec<NewPort>)> = Vec::new();
    {
        let defs = Definitions::of(doc);
        for (node, nodedef) in nodes {
            let mut missing = Vec::new();
            for decl in defs.active_inputs(nodedef) {
                let d = decl.element(doc);
                if doc.child(node, d.name()).is_some() {
                    continue;
                }
                if d.nonempty("defaultgeomprop").is_some() {
                    summary.geomprop_defaults_left_out += 1;
                    continue;
                }
                let Some(value) = d.attribute("value") else { continue };
                let mut attrs = vec![("type", d.type_name().unwrap_or("").to_owned()), ("value", value.to_owned())];
                for q in QUALIFIERS {
                    if let Some(v) = d.nonempty(q) {
                        attrs.push((q, v.to_owned()));
                    }
                }
                missing.push(NewPort { category: "input", name: d.name().to_owned(), attrs });
            }
            if has_several_outputs(doc, defs, node, nodedef) {
                for decl in defs.active_outputs(nodedef) {
                    let d = decl.element(doc);
                    if doc.child(node, d.name()).is_none() {
                        let attrs = vec![("type", d.type_name().unwrap_or("").to_owned())];
                        missing.push(NewPort { category: "output", name: d.name().to_owned(), attrs });
                    }
                }
            }
            if !missing.is_empty() {
                plan.push((node, missing));
            }
        }
    }
    for (node, missing) in plan {
        summary.nodes_changed += 1;
        for port in missing {
            let id = doc.add_element(node, port.category, &port.name, Position::Last)?;
            for (k, v) in &port.attrs {
                doc.set_attribute(id, k, v)?;
            }
            match port.category {
                "output" => summary.outputs_added += 1,
                _ => summary.inputs_added += 1,
            }
        }
    }
    Ok(summary)
}

/// Removes every unconnected node input whose value is its definition's
/// default, and every output of a `multioutput` node that only repeats its
/// declaration; see the [module docs](crate::edit).
pub fn minimize(doc: &mut Document) -> Result<CompleteSummary, EditError> {
    let mut summary = CompleteSummary::default();
    let mut plan: Vec<ElementId> = Vec::new();
    {
        let defs = Definitions::of(doc);
        let types = TypeRegistry::new(doc);
        for (node, nodedef) in nodes_with_definitions(doc) {
            let before = plan.len();
            for input in doc.children_of_kind(node, ElementKind::Input) {
                if is_default(doc, defs, &types, nodedef, input) {
                    plan.push(input);
                }
            }
            if has_several_outputs(doc, defs, node, nodedef) {
                plan.extend(
                    doc.children_of_kind(node, ElementKind::Output)
                        .filter(|&o| is_declared_output(doc, defs, nodedef, o)),
                );
            }
            if plan.len() > before {
                summary.nodes_changed += 1;
            }
        }
    }
    for port in plan {
        match doc.kind(port) {
            ElementKind::Output => summary.outputs_removed += 1,
            _ => summary.inputs_removed += 1,
        }
        doc.remove(port)?;
    }
    Ok(summary)
}

/// Whether node input `input` only repeats its declaration's default: no
/// connection, the declaration's type, the same value as a value of that
/// type, the same qualifiers, and a declaration whose default is a value
/// (not a geometric property).
fn is_default(
    doc: &Document,
    defs: Definitions<'_>,
    types: &TypeRegistry,
    nodedef: ElementRef,
    input: ElementId,
) -> bool {
    if Bindings::of(doc, input).is_connected() || doc.has_attribute(input, "defaultgeomprop") {
        return false;
    }
    let Some(value) = doc.attribute(input, "value") else { return false };
    let Some(decl) = defs.active_input(nodedef, doc.name(input)) else { return false };
    let d = decl.element(doc);
    if d.nonempty("defaultgeomprop").is_some() {
        return false;
    }
    let Some(default) = d.attribute("value") else { return false };
    let ty = d.type_name().unwrap_or("");
    if doc.attribute(input, "type").is_some_and(|t| t != ty) {
        return false;
    }
    QUALIFIERS.iter().all(|q| nonempty(doc.attribute(input, q)) == nonempty(d.attribute(q)))
        && types.same_value(ty, value, default)
}

/// Whether node output `output` only repeats its declaration: the name and
/// type of an output of `nodedef`, and no other attribute (no value, no
/// connection, no layout), as [`complete`] writes it.
fn is_declared_output(doc: &Document, defs: Definitions<'_>, nodedef: ElementRef, output: ElementId) -> bool {
    let Some(decl) = defs.active_output(nodedef, doc.name(output)) else { return false };
    let Some(ty) = doc.attribute(output, "type") else { return false };
    decl.element(doc).type_name() == Some(ty)
        && doc.attributes(output).all(|(k, _)| k == "type")
        && doc.children(output).next().is_none()
}

fn nonempty(v: Option<&str>) -> Option<&str> {
    v.filter(|v| !v.is_empty())
}
