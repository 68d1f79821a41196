//! Node instances against their definitions (MaterialX's `Node::validate`).
//!
//! The definition is [`crate::definitions`]' `nodedef_match` with rough
//! matches accepted, as MaterialX's validation asks, resolved once per node.
//! Where MaterialX reports only the first input that does not match
//! ("Node interface error: Input 'X' doesn't match declaration"), every one
//! is reported here, as an undeclared input or a type that differs. A node
//! whose category no nodedef defines is a warning (MaterialX says nothing);
//! a category that has nodedefs of which none fits is an error ("Node
//! interface doesn't support this output type").

use super::attrs::Attrs;
use super::{Checker, OutputShape, type_of};
use crate::DefRef;
use crate::definitions::Definitions;
use crate::diagnostic::Code;
use crate::document::{ElementId, ElementKind};

pub(super) fn check_node(c: &mut Checker<'_>, node: ElementId, attrs: &Attrs<'_>) {
    let doc = c.doc;
    let category = doc.category(node);
    let node_type = attrs.type_name();
    if node_type.is_empty() {
        c.report(Code::MissingType, node, format!("the <{category}> node '{}' has no type", doc.name(node)));
    }
    if let Some(name) = attrs.nodedef() {
        if c.defs.nodedef_named(DefRef::local(node), name).is_none() {
            c.report_at(
                Code::NoSuchNodeDef,
                node,
                "nodedef",
                format!("the node '{}' names nodedef '{name}', which does not exist", doc.name(node)),
            );
            return;
        }
    }
    let Some(found) = c.nodedef_of(node) else {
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
fn check_inputs(c: &mut Checker<'_>, node: ElementId, nodedef: DefRef, nd_name: NameOf<'_>) {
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

fn report_no_definition(c: &mut Checker<'_>, node: ElementId, category: &str, node_type: &str) {
    let doc = c.doc;
    let qualified = Definitions::qualified_name(doc, node, category);
    let declared = c.defs.nodedefs_for(&qualified).next().is_some() || c.defs.nodedefs_for(category).next().is_some();
    if declared {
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
