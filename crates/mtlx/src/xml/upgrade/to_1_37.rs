//! The upgrade from 1.36 to 1.37, as MaterialX 1.39.5 runs it: nodedef
//! types become outputs, legacy shader nodedefs go, geometric attributes
//! become geometric properties, several node categories are renamed or
//! split by type, and backdrop nodes become backdrop elements.

use super::early::geomattrs_to_geomprops;
use super::scope::{Scope, attr, input, output, remove, rename, set, type_of, unset};
use crate::document::{Document, ElementId, ElementKind};

pub(super) fn upgrade(doc: &mut Document, scope: Scope) {
    types_to_outputs(doc, scope);
    remove_shader_nodedefs(doc, scope);
    geomattrs_to_geomprops(doc, scope);

    let mut walk = scope.walk();
    while let Some(node) = walk.next(doc) {
        if doc.kind(node) == ElementKind::Node && doc.category(node) == "geomattrvalue" {
            let _ = doc.set_category(node, "geompropvalue");
            if doc.has_attribute(node, "attrname") {
                let name = attr(doc, node, "attrname").to_owned();
                set(doc, node, "geomprop", &name);
                unset(doc, node, "attrname");
            }
        }
    }

    let mut backdrops = Vec::new();
    let mut walk = scope.walk();
    while let Some(node) = walk.next(doc) {
        if doc.kind(node) == ElementKind::Node {
            rename_category(doc, scope, node, &mut backdrops);
        }
    }
    for node in backdrops {
        remove(doc, node);
    }
}

/// A nodedef's `type` becomes an output `out` of that type (unless it is
/// `multioutput`), and its `defaultinput` moves to that output.
fn types_to_outputs(doc: &mut Document, scope: Scope) {
    for nodedef in scope.children_of_kind(doc, ElementId::ROOT, ElementKind::NodeDef) {
        if !doc.has_attribute(nodedef, "type") {
            continue;
        }
        let type_name = type_of(doc, nodedef).to_owned();
        let mut out = None;
        if !type_name.is_empty() && type_name != "multioutput" {
            out = output(doc, nodedef, "out")
                .or_else(|| super::scope::add_port(doc, nodedef, "output", "out", &type_name));
        }
        unset(doc, nodedef, "type");
        let default_input = attr(doc, nodedef, "defaultinput").to_owned();
        if let Some(out) = out {
            if !default_input.is_empty() {
                set(doc, out, "defaultinput", &default_input);
            }
        }
        unset(doc, nodedef, "defaultinput");
    }
}

/// Nodedefs with a `shadertype` (legacy shaders) are removed, and the
/// shaderrefs that name them forget the name.
fn remove_shader_nodedefs(doc: &mut Document, scope: Scope) {
    for nodedef in scope.children_of_kind(doc, ElementId::ROOT, ElementKind::NodeDef) {
        if !doc.has_attribute(nodedef, "shadertype") {
            continue;
        }
        let name = doc.name(nodedef).to_owned();
        for mat in scope.children_of_category(doc, ElementId::ROOT, "material") {
            for shaderref in scope.children_of_category(doc, mat, "shaderref") {
                if attr(doc, shaderref, "nodedef") == name {
                    unset(doc, shaderref, "nodedef");
                }
            }
        }
        remove(doc, nodedef);
    }
}

/// The category renames of 1.37 for one node; backdrop nodes are converted
/// and queued for removal after the walk.
fn rename_category(doc: &mut Document, scope: Scope, node: ElementId, backdrops: &mut Vec<ElementId>) {
    let category = doc.category(node).to_owned();
    let type_name = type_of(doc, node).to_owned();
    match category.as_str() {
        "invert" if type_name == "matrix33" || type_name == "matrix44" => {
            let _ = doc.set_category(node, "invertmatrix");
        }
        "rotate" => {
            let _ = doc.set_category(node, if type_name == "vector2" { "rotate2d" } else { "rotate3d" });
        }
        "compare" => {
            let _ = doc.set_category(node, "ifgreatereq");
            if let Some(intest) = input(doc, node, "intest") {
                rename(doc, intest, "value1");
            }
            if let Some(cutoff) = scope.child(doc, node, "cutoff") {
                let _ = doc.change_category(cutoff, "input");
                rename(doc, cutoff, "value2");
            }
            if let (Some(in1), Some(in2)) = (input(doc, node, "in1"), input(doc, node, "in2")) {
                // MaterialX takes the temporary name free at document level.
                let temp = scope.unique_name(doc, ElementId::ROOT, "temp");
                if rename(doc, in1, &temp) {
                    rename(doc, in2, "in1");
                    rename(doc, in1, "in2");
                }
            }
        }
        "transformpoint" | "transformvector" | "transformnormal"
            if scope.child(doc, node, "fromspace").is_none() && scope.child(doc, node, "tospace").is_none() =>
        {
            let _ = doc.set_category(node, "transformmatrix");
        }
        "combine" => {
            let new = if scope.child(doc, node, "in4").is_some() {
                "combine4"
            } else if scope.child(doc, node, "in3").is_some() {
                "combine3"
            } else {
                "combine2"
            };
            let _ = doc.set_category(node, new);
        }
        "separate" => {
            if let Some(i) = input(doc, node, "in") {
                let new = match type_of(doc, i) {
                    "vector4" | "color4" => "separate4",
                    "vector3" | "color3" => "separate3",
                    _ => "separate2",
                };
                let _ = doc.set_category(node, new);
            }
        }
        "backdrop" => {
            let name = doc.name(node).to_owned();
            if let Some(backdrop) = scope.append(doc, ElementId::ROOT, "backdrop", &name) {
                for param in scope.children_of_category(doc, node, "parameter") {
                    if doc.has_attribute(param, "value") {
                        let key = doc.name(param).to_owned();
                        let value = attr(doc, param, "value").to_owned();
                        set(doc, backdrop, &key, &value);
                    }
                }
            }
            backdrops.push(node);
        }
        _ => {}
    }
}
