//! Definition elements: a nodedef declares its type through its outputs
//! (no `type` attribute); an implementation has no version of its own; a
//! `defaultgeomprop` belongs on a definition's or a nodegraph's input and
//! names an existing geompropdef.

use super::Checker;
use super::attrs::Attrs;
use crate::diagnostic::Code;
use crate::document::{ElementId, ElementKind};

pub(super) fn check_nodedef(c: &mut Checker<'_>, nodedef: ElementId) {
    let doc = c.doc;
    if let Some(t) = doc.attribute(nodedef, "type") {
        c.report_at(
            Code::NodeDefType,
            nodedef,
            "type",
            format!(
                "the nodedef '{}' has type '{t}'; a nodedef's type is given by its <output> elements",
                doc.name(nodedef)
            ),
        );
    }
}

pub(super) fn check_implementation(c: &mut Checker<'_>, implementation: ElementId) {
    let doc = c.doc;
    if doc.attribute(implementation, "version").is_some_and(|v| !v.is_empty()) {
        c.report_at(
            Code::ImplementationVersion,
            implementation,
            "version",
            format!("the implementation '{}' has a version; versions belong on its nodedef", doc.name(implementation)),
        );
    }
}

pub(super) fn check_defaultgeomprop(c: &mut Checker<'_>, input: ElementId, attrs: &Attrs<'_>) {
    let doc = c.doc;
    let Some(name) = attrs.defaultgeomprop() else { return };
    let owner_kind = doc.parent(input).map(|p| doc.kind(p));
    if !matches!(owner_kind, Some(ElementKind::NodeDef | ElementKind::NodeGraph)) {
        c.report_at(
            Code::DefaultGeomPropNotAllowed,
            input,
            "defaultgeomprop",
            format!(
                "the input '{}' has a defaultgeomprop; only inputs of nodedefs and nodegraphs declare one",
                doc.name(input)
            ),
        );
    }
    if c.defs.geompropdef(name).is_none() {
        c.report_at(
            Code::NoSuchGeomPropDef,
            input,
            "defaultgeomprop",
            format!("the input '{}' has defaultgeomprop '{name}', which no geompropdef defines", doc.name(input)),
        );
    }
}
