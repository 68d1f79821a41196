//! Node instances against their definitions (MaterialX's `Node::validate`).
//!
//! The definition is [`crate::definitions`]' `nodedef_match` with rough
//! matches accepted, as MaterialX's validation asks, resolved once per node.
//! Where MaterialX reports only the first input that does not match
//! ("Node interface error: Input 'X' doesn't match declaration"), every one
//! is reported here, as an undeclared input or a type that differs. A node
//! whose category is undefined is a warning (MaterialX says nothing): no
//! nodedef declares the category, or the node's `nodedef` attribute names a
//! nodedef of another category (which is still the one the node is checked
//! against, as in MaterialX), or names none where no nodedef declares the
//! category. A category that has nodedefs of which none fits is an error
//! ("Node interface doesn't support this output type").

use super::attrs::Attrs;
use super::{Checker, OutputShape, type_of};
use crate::ElementRef;
use crate::definitions::Definitions;
use crate::diagnostic::Code;
use crate::document::{ElementId, ElementKind};
use std::borrow::Cow;

pub(super) fn check_node(c: &mut Checker<'_>, node: ElementId, attrs: &Attrs<'_>) {
    let doc = c.doc;
    let category = doc.category(node);
    let node_type = attrs.type_name();
    if node_type.is_empty() {
        c.report(Code::MissingType, node, format!("the <{category}> node '{}' has no type", doc.name(node)));
    }
    let found = c.nodedef_of(node);
    if let Some(name) = attrs.nodedef() {
        // With a `nodedef` attribute, `found` is the nodedef it names.
        match found {
            Some(named) => check_named_category(c, node, category, name, named.nodedef),
            None => {
                report_no_such_nodedef(c, node, category, name);
                return;
            }
        }
    }
    let Some(found) = found else {
        report_no_definition(c, node, category, node_type);
        return;
    };
    let nodedef = found.nodedef;
    // For messages only.
    let nd_name = NameOf(nodedef.element(doc));

    // An exact match was found by checking that the definition declares
    // every input with its type (a `nodedef` attribute is taken unchecked):
    // only a rough or named one can leave an input undeclared or mistyped.
    let inputs_checked = found.exact && attrs.nodedef().is_none();
    if !inputs_checked {
        check_inputs(c, node, nodedef, nd_name);
    }

    match c.node_output_shape(node) {
        OutputShape::None => {}
        OutputShape::One(out_type) => {
            if node_type != out_type && !node_type.is_empty() {
                c.report_at(
                    Code::NodeTypeMismatch,
                    node,
                    "type",
                    format!(
                        "the node '{}' is of type '{node_type}', but its definition {nd_name} outputs '{out_type}'",
                        doc.name(node)
                    ),
                );
            }
        }
        OutputShape::Many(count) => {
            if node_type != "multioutput" && !node_type.is_empty() {
                c.report_at(
                    Code::NotMultiOutput,
                    node,
                    "type",
                    format!(
                        "the node '{}' is of type '{node_type}', but its definition {nd_name} has {count} outputs: its type must be multioutput",
                        doc.name(node),
                    ),
                );
            }
        }
    }

    for output in doc.children_of_kind(node, ElementKind::Output) {
        if c.defs.active_output(nodedef, doc.name(output)).is_none() {
            c.report(
                Code::UndeclaredOutput,
                output,
                format!(
                    "the node '{}' has an output '{}', which its definition {nd_name} does not declare",
                    doc.name(node),
                    doc.name(output)
                ),
            );
        }
    }
}

/// Every input of `node` is declared by `nodedef` with its type.
fn check_inputs(c: &mut Checker<'_>, node: ElementId, nodedef: ElementRef, nd_name: NameOf<'_>) {
    let doc = c.doc;
    for input in doc.children_of_kind(node, ElementKind::Input) {
        let name = doc.name(input);
        match c.defs.active_input(nodedef, name) {
            None => {
                let d = c
                    .diagnostic(
                        Code::UndeclaredInput,
                        input,
                        format!(
                            "the node '{}' has an input '{name}', which its definition {nd_name} does not declare",
                            doc.name(node)
                        ),
                    )
                    .with_note("MaterialX reports this as a node interface error");
                c.push(d);
            }
            Some(decl) => {
                let declared = decl.element(doc).type_name().unwrap_or("");
                let actual = type_of(doc, input);
                if declared != actual {
                    c.report_at(
                        Code::InputTypeMismatch,
                        input,
                        "type",
                        format!("the input '{name}' is of type '{actual}', but {nd_name} declares it '{declared}'"),
                    );
                }
            }
        }
    }
}

/// The nodedef `nodedef` that a node's `nodedef` attribute names defines
/// the node's category. When it defines another, MaterialX takes it
/// unchecked (and so do the other checks here), but by the project's rules
/// the node's own category is then undefined: a warning.
fn check_named_category(c: &mut Checker<'_>, node: ElementId, category: &str, name: &str, nodedef: ElementRef) {
    let doc = c.doc;
    let nd_doc = nodedef.doc(doc);
    let defined = nd_doc.attribute(nodedef.id, "node").unwrap_or("");
    // The category as the definition index keys the nodedef, and the
    // node's as resolution looks it up: plainly, then qualified.
    let defined = match Definitions::namespace_of(nd_doc, nodedef.id) {
        Some(_) if !defined.is_empty() => Cow::Owned(Definitions::qualified_name(nd_doc, nodedef.id, defined)),
        _ => Cow::Borrowed(defined),
    };
    if !defined.is_empty() && (*defined == *category || *defined == Definitions::qualified_name(doc, node, category)) {
        return;
    }
    let defines =
        if defined.is_empty() { "defines no node category".to_owned() } else { format!("defines <{defined}>") };
    let mut d = c
        .diagnostic(
            Code::NoDefinition,
            node,
            format!(
                "the node '{}' is a <{category}>, but its nodedef '{name}' {defines}: no definition of <{category}> applies to it",
                doc.name(node)
            ),
        )
        .at_attribute(doc, "nodedef")
        .with_note("MaterialX takes the named nodedef as it is; the node is checked against it");
    if !nodedef.in_library {
        d = d.with_label(doc, nodedef.id, "the nodedef named");
    }
    c.push(d);
}

/// A `nodedef` attribute that names no nodedef. Where no nodedef declares
/// the node's category either, the category is undefined like any custom
/// one (a warning, and MaterialX accepts it); where the category has
/// nodedefs, the node has none of them (an error, as in MaterialX: "Node
/// interface doesn't support this output type").
fn report_no_such_nodedef(c: &mut Checker<'_>, node: ElementId, category: &str, name: &str) {
    let doc = c.doc;
    let qualified = Definitions::qualified_name(doc, node, category);
    if category_declared(c, category, &qualified) {
        c.report_at(
            Code::NoSuchNodeDef,
            node,
            "nodedef",
            format!("the node '{}' names nodedef '{name}', which does not exist", doc.name(node)),
        );
    } else {
        c.report_at(
            Code::NoDefinition,
            node,
            "nodedef",
            format!(
                "the node '{}' is a <{category}>, a category no definition declares, and its nodedef '{name}' does not exist",
                doc.name(node)
            ),
        );
    }
}

/// Whether any nodedef declares `category` (plain, or as `qualified` by
/// the node's namespace).
fn category_declared(c: &Checker<'_>, category: &str, qualified: &str) -> bool {
    c.defs.nodedefs_for(qualified).next().is_some() || c.defs.nodedefs_for(category).next().is_some()
}

fn report_no_definition(c: &mut Checker<'_>, node: ElementId, category: &str, node_type: &str) {
    let doc = c.doc;
    let qualified = Definitions::qualified_name(doc, node, category);
    if category_declared(c, category, &qualified) {
        let mut types: Vec<String> = c
            .defs
            .nodedefs_for(&qualified)
            .chain(c.defs.nodedefs_for(category))
            .map(|nd| c.defs.nodedef_type(nd).to_owned())
            .collect();
        types.sort();
        types.dedup();
        let shown = if types.len() > 12 { format!("{}, ...", types[..12].join(", ")) } else { types.join(", ") };
        let d = c
            .diagnostic(
                Code::NoMatchingDefinition,
                node,
                format!(
                    "no definition of <{category}> matches the node '{}' of type '{node_type}' (defined types: {shown})",
                    doc.name(node)
                ),
            )
            .at_attribute(doc, "type");
        c.push(d);
    } else {
        c.report(
            Code::NoDefinition,
            node,
            format!("the node '{}' is a <{category}>, a category no definition declares", doc.name(node)),
        );
    }
}

/// Displays an element's name, looked up only when a message is written.
#[derive(Copy, Clone)]
struct NameOf<'a>(crate::document::Element<'a>);

impl std::fmt::Display for NameOf<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.0.name())
    }
}
