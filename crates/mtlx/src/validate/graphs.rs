//! Nodegraphs (MaterialX's `NodeGraph::validate`): no version string; a
//! functional graph's nodedef exists, and its outputs match the nodedef's in
//! number and type (and, stricter than MaterialX, in name when there are
//! several); a functional graph has no inputs of its own. A graph with no
//! outputs at all is a warning: nothing in it can be evaluated.

use super::{Checker, type_of};
use crate::ElementRef;
use crate::diagnostic::Code;
use crate::document::{Document, ElementId, ElementKind};

pub(super) fn check_nodegraph(c: &mut Checker<'_>, graph: ElementId) {
    let doc = c.doc;
    let name = doc.name(graph);
    if doc.attribute(graph, "version").is_some_and(|v| !v.is_empty()) {
        c.report_at(
            Code::NodeGraphVersion,
            graph,
            "version",
            format!("the nodegraph '{name}' has a version; versions belong on its nodedef"),
        );
    }
    let nodedef_attr = doc.attribute(graph, "nodedef").filter(|n| !n.is_empty());
    let nodedef = c.defs.nodegraph_nodedef(ElementRef::local(graph));
    if let (Some(nd_name), None) = (nodedef_attr, nodedef) {
        c.report_at(
            Code::NoSuchNodeDef,
            graph,
            "nodedef",
            format!("the nodegraph '{name}' implements nodedef '{nd_name}', which does not exist"),
        );
    }
    let Some(nodedef) = nodedef else {
        if nodedef_attr.is_none() && !has_output(doc, graph) {
            c.report(Code::NoOutputs, graph, format!("the nodegraph '{name}' has no outputs"));
        }
        return;
    };
    let outputs: Vec<ElementId> = doc.children_of_kind(graph, ElementKind::Output).collect();
    let nd_name = nodedef.element(doc).name().to_owned();
    for input in doc.children_of_kind(graph, ElementKind::Input) {
        c.report(
            Code::FunctionalGraphInput,
            input,
            format!("the nodegraph '{name}' implements {nd_name}, whose inputs are its interface: its own input '{}' has no effect", doc.name(input)),
        );
    }
    let declared = c.defs.active_outputs(nodedef);
    if declared.len() != outputs.len() {
        c.report(
            Code::NodeGraphOutputCount,
            graph,
            format!(
                "the nodegraph '{name}' has {} outputs, but the nodedef it implements, {nd_name}, has {}",
                outputs.len(),
                declared.len()
            ),
        );
    }
    if let ([output], [decl]) = (outputs.as_slice(), declared.as_slice()) {
        let declared_type = decl.element(doc).type_name().unwrap_or("");
        let actual = type_of(doc, *output);
        if declared_type != actual {
            c.report_at(
                Code::NodeGraphOutputType,
                *output,
                "type",
                format!(
                    "the output '{}' is of type '{actual}', but {nd_name} outputs '{declared_type}'",
                    doc.name(*output)
                ),
            );
        }
        return;
    }
    for &output in &outputs {
        let out_name = doc.name(output);
        match c.defs.active_output(nodedef, out_name) {
            None => c.report(
                Code::UndeclaredOutput,
                output,
                format!("the nodegraph '{name}' has an output '{out_name}', which the nodedef it implements, {nd_name}, does not declare"),
            ),
            Some(decl) => {
                let declared_type = decl.element(doc).type_name().unwrap_or("");
                let actual = type_of(doc, output);
                if declared_type != actual {
                    c.report_at(
                        Code::NodeGraphOutputType,
                        output,
                        "type",
                        format!("the output '{out_name}' is of type '{actual}', but {nd_name} declares it '{declared_type}'"),
                    );
                }
            }
        }
    }
}

/// Whether `graph` has an output child. Outputs are usually declared first
/// or last, so the children are searched from both ends at once: a large
/// graph is not walked through for the answer.
fn has_output(doc: &Document, graph: ElementId) -> bool {
    let (mut front, mut back) = (doc.first_child(graph), doc.last_child(graph));
    while let (Some(f), Some(b)) = (front, back) {
        if doc.kind(f) == ElementKind::Output || doc.kind(b) == ElementKind::Output {
            return true;
        }
        if f == b || doc.next_sibling(f) == Some(b) {
            return false;
        }
        front = doc.next_sibling(f);
        back = doc.prev_sibling(b);
    }
    false
}
