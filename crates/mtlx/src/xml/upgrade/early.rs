//! The upgrade steps from 1.22 to 1.36, as MaterialX 1.39.5 runs them.
//!
//! These steps date from before nodes, nodegraphs and nodedefs took their
//! present form: opgraphs become nodegraphs, legacy shaders become nodedefs,
//! shaderrefs gain the nodedef they stand for, geometric attributes become
//! geometric properties, and a few attributes change their names or values.
//! Each step walks the scope in MaterialX's `traverseTree` order and applies
//! its edits as it goes, so later elements see the edits made before them.

use super::query::{active_children, connected_node, shader_nodedef};
use super::scope::{Scope, attr, remove, rename, set, type_of, unset};
use crate::document::{Document, ElementId, ElementKind};

/// 1.22 → 1.23: the `vector` type became `vector3`.
pub(super) fn to_1_23(doc: &mut Document, scope: Scope) {
    let mut walk = scope.walk();
    while let Some(e) = walk.next(doc) {
        if type_of(doc, e) == "vector" {
            set(doc, e, "type", "vector3");
        }
    }
}

/// 1.23 → 1.24: `shadername` became `node`; `<assign>` became `<materialassign>`.
pub(super) fn to_1_24(doc: &mut Document, scope: Scope) {
    // MaterialX converts the document's `assign` children while visiting the
    // document itself, the first element of the walk.
    for assign in scope.children_of_category(doc, ElementId::ROOT, "assign") {
        let _ = doc.change_category(assign, "materialassign");
    }
    let mut walk = scope.walk();
    while let Some(e) = walk.next(doc) {
        if doc.category(e) == "shader" && doc.has_attribute(e, "shadername") {
            let shader = attr(doc, e, "shadername").to_owned();
            set(doc, e, "node", &shader);
            unset(doc, e, "shadername");
        }
    }
}

/// 1.24 → 1.25: an input's `graphname` became `opgraph`.
pub(super) fn to_1_25(doc: &mut Document, scope: Scope) {
    let mut walk = scope.walk();
    while let Some(e) = walk.next(doc) {
        if doc.kind(e) == ElementKind::Input && doc.has_attribute(e, "graphname") {
            let graph = attr(doc, e, "graphname").to_owned();
            set(doc, e, "opgraph", &graph);
            unset(doc, e, "graphname");
        }
    }
}

/// 1.25 → 1.26: a constant's `color` parameter became `value`.
pub(super) fn to_1_26(doc: &mut Document, scope: Scope) {
    let mut walk = scope.walk();
    while let Some(e) = walk.next(doc) {
        if doc.category(e) == "constant" {
            if let Some(param) = scope.child(doc, e, "color") {
                rename(doc, param, "value");
            }
        }
    }
}

/// 1.26 → 1.34: opgraphs became nodegraphs and shaders nodedefs; graph
/// connections moved from parameters to `nodename`; shaderrefs name their
/// nodedef, and nodedef inputs bound to graphs became bindinputs; geomattrs
/// became geomprops, and udim assignments are gathered in a udim set.
pub(super) fn to_1_34(doc: &mut Document, scope: Scope) {
    let mut walk = scope.walk();
    while let Some(elem) = walk.next(doc) {
        for child in scope.children(doc, elem) {
            if !doc.is_live(child) {
                continue;
            }
            match doc.category(child) {
                "opgraph" => {
                    let _ = doc.change_category(child, "nodegraph");
                }
                "shader" => {
                    let _ = doc.change_category(child, "nodedef");
                    if doc.has_attribute(child, "shadertype") {
                        set(doc, child, "type", "surfaceshader");
                    }
                    if doc.has_attribute(child, "shaderprogram") {
                        let program = attr(doc, child, "shaderprogram").to_owned();
                        set(doc, child, "node", &program);
                    }
                }
                "shaderref" if doc.has_attribute(child, "shadertype") => {
                    set(doc, child, "type", "surfaceshader");
                    unset(doc, child, "shadertype");
                }
                "parameter" if type_of(doc, child) == "opgraphnode" => match doc.kind(elem) {
                    ElementKind::Node => {
                        let _ = doc.change_category(child, "input");
                        let target = attr(doc, child, "value").to_owned();
                        set(doc, child, "nodename", &target);
                        unset(doc, child, "value");
                        let type_name = match connected_node(doc, scope, child) {
                            Some(node) => type_of(doc, node).to_owned(),
                            None => "color3".to_owned(),
                        };
                        set(doc, child, "type", &type_name);
                    }
                    ElementKind::Output => {
                        if doc.name(child) == "in" {
                            let target = attr(doc, child, "value").to_owned();
                            set(doc, elem, "nodename", &target);
                        }
                        remove(doc, child);
                    }
                    _ => {}
                },
                _ => {}
            }
        }
    }

    // Shaderrefs without a nodedef of their own take the nodedef of their name.
    let materials = scope.children_of_category(doc, ElementId::ROOT, "material");
    for &mat in &materials {
        for shaderref in scope.children_of_category(doc, mat, "shaderref") {
            if shader_nodedef(doc, scope, shaderref).is_some() {
                continue;
            }
            let name = doc.name(shaderref).to_owned();
            if let Some(nodedef) = scope.child_of_kind(doc, ElementId::ROOT, &name, ElementKind::NodeDef) {
                let nodedef_name = doc.name(nodedef).to_owned();
                let node = attr(doc, nodedef, "node").to_owned();
                set(doc, shaderref, "nodedef", &nodedef_name);
                set(doc, shaderref, "node", &node);
            }
        }
    }

    // Nodedef inputs bound to a graph output become bindinputs of the
    // shaderrefs that use the nodedef.
    for nodedef in scope.children_of_kind(doc, ElementId::ROOT, ElementKind::NodeDef) {
        for input in active_children(doc, scope, nodedef, |k| k == ElementKind::Input) {
            if !(doc.has_attribute(input, "opgraph") && doc.has_attribute(input, "graphoutput")) {
                continue;
            }
            for &mat in &materials {
                if !doc.is_live(mat) {
                    continue;
                }
                for shaderref in scope.children_of_category(doc, mat, "shaderref") {
                    let name = doc.name(input).to_owned();
                    if shader_nodedef(doc, scope, shaderref) != Some(nodedef)
                        || scope.child(doc, shaderref, &name).is_some()
                    {
                        continue;
                    }
                    let type_name = type_of(doc, input).to_owned();
                    let graph = attr(doc, input, "opgraph").to_owned();
                    let output = attr(doc, input, "graphoutput").to_owned();
                    if let Some(bind) = scope.append(doc, shaderref, "bindinput", &name) {
                        set(doc, bind, "type", &type_name);
                        set(doc, bind, "nodegraph", &graph);
                        set(doc, bind, "output", &output);
                    }
                }
            }
            unset(doc, input, "opgraph");
            unset(doc, input, "graphoutput");
        }
    }

    geomattrs_to_geomprops(doc, scope);

    // Udim assignments are gathered in one udim set, when there is none.
    if universal_geomprop(doc, scope, "udim") && !universal_geomprop(doc, scope, "udimset") {
        let mut udims: Vec<String> = Vec::new();
        for info in scope.children_of_kind(doc, ElementId::ROOT, ElementKind::GeomInfo) {
            for prop in doc.children_of_kind(info, ElementKind::GeomProp) {
                if doc.name(prop) == "udim" {
                    udims.push(attr(doc, prop, "value").to_owned());
                }
            }
        }
        // MaterialX gathers them in a sorted set.
        udims.sort();
        udims.dedup();
        let joined = udims.join(", ");
        let name = scope.unique_name(doc, ElementId::ROOT, "geominfo1");
        if let Some(info) = scope.append(doc, ElementId::ROOT, "geominfo", &name) {
            // `addGeomInfo` gives the new geominfo the universal geometry.
            set(doc, info, "geom", "/");
            if let Some(prop) = scope.append(doc, info, "geomprop", "udimset") {
                set(doc, prop, "type", "stringarray");
                set(doc, prop, "value", &joined);
            }
        }
    }
}

/// MaterialX's `changeChildCategory(geomattr, "geomprop")` on every geominfo.
pub(super) fn geomattrs_to_geomprops(doc: &mut Document, scope: Scope) {
    for info in scope.children_of_kind(doc, ElementId::ROOT, ElementKind::GeomInfo) {
        for geomattr in scope.children_of_category(doc, info, "geomattr") {
            let _ = doc.change_category(geomattr, "geomprop");
        }
    }
}

/// Whether `getGeomPropValue(name)` finds a value: some geominfo holds a
/// geomprop `name` with a type and a value. Every geominfo matches the
/// universal geometry MaterialX asks about.
fn universal_geomprop(doc: &Document, scope: Scope, name: &str) -> bool {
    scope.children_of_kind(doc, ElementId::ROOT, ElementKind::GeomInfo).into_iter().any(|info| {
        doc.child_of_kind(info, name, ElementKind::GeomProp)
            .is_some_and(|p| !type_of(doc, p).is_empty() && !attr(doc, p, "value").is_empty())
    })
}

/// 1.34 → 1.35: `matrix` became `matrix44`; `default` became `value`; a
/// materialassign names its material.
pub(super) fn to_1_35(doc: &mut Document, scope: Scope) {
    let mut walk = scope.walk();
    while let Some(e) = walk.next(doc) {
        if type_of(doc, e) == "matrix" {
            set(doc, e, "type", "matrix44");
        }
        if doc.has_attribute(e, "default") && !doc.has_attribute(e, "value") {
            let default = attr(doc, e, "default").to_owned();
            set(doc, e, "value", &default);
            unset(doc, e, "default");
        }
        if doc.kind(e) == ElementKind::MaterialAssign {
            let name = doc.name(e).to_owned();
            set(doc, e, "material", &name);
        }
    }
}

/// 1.35 → 1.36: the universal geometry `*` became `/`; `%UDIM` and
/// `%UVTILE` tokens became `<UDIM>` and `<UVTILE>`; material overrides
/// became bindings and material and look inheritance became `inherit`.
pub(super) fn to_1_36(doc: &mut Document, scope: Scope) {
    let mut walk = scope.walk();
    while let Some(elem) = walk.next(doc) {
        if type_of(doc, elem) == "geomname" && attr(doc, elem, "value") == "*" {
            set(doc, elem, "value", "/");
        }
        if type_of(doc, elem) == "filename" {
            // MaterialX sets the value even when there was none.
            let value = attr(doc, elem, "value").replace("%UDIM", "<UDIM>").replace("%UVTILE", "<UVTILE>");
            set(doc, elem, "value", &value);
        }
        let is_material = doc.category(elem) == "material";
        let is_look = doc.kind(elem) == ElementKind::Look;
        for child in scope.children(doc, elem) {
            if !doc.is_live(child) {
                continue;
            }
            let category = doc.category(child);
            if is_material && category == "override" {
                override_to_bindings(doc, scope, elem, child);
                remove(doc, child);
            } else if is_material && category == "materialinherit" {
                let inherit = attr(doc, child, "material").to_owned();
                set(doc, elem, "inherit", &inherit);
                remove(doc, child);
            } else if is_look && category == "lookinherit" {
                let inherit = attr(doc, child, "look").to_owned();
                set(doc, elem, "inherit", &inherit);
                remove(doc, child);
            }
        }
    }
}

/// A material's `<override>`: every shaderref whose nodedef has a value
/// element published under the override's name gets a binding for it.
fn override_to_bindings(doc: &mut Document, scope: Scope, material: ElementId, over: ElementId) {
    let over_name = doc.name(over).to_owned();
    let value = attr(doc, over, "value").to_owned();
    for shaderref in scope.children_of_category(doc, material, "shaderref") {
        let Some(nodedef) = shader_nodedef(doc, scope, shaderref) else {
            continue;
        };
        for active in active_children(doc, scope, nodedef, ElementKind::is_value_element) {
            if attr(doc, active, "publicname") != over_name || scope.child(doc, shaderref, &over_name).is_some() {
                continue;
            }
            let category = if doc.category(active) == "parameter" {
                "bindparam"
            } else if doc.kind(active) == ElementKind::Input {
                "bindinput"
            } else {
                continue;
            };
            let name = doc.name(active).to_owned();
            let type_name = type_of(doc, active).to_owned();
            if let Some(bind) = scope.append(doc, shaderref, category, &name) {
                set(doc, bind, "type", &type_name);
                set(doc, bind, "value", &value);
            }
        }
    }
}
