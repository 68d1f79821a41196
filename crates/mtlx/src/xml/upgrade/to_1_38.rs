//! The upgrade from 1.37 to 1.38, as MaterialX 1.39.5 runs it: `color2`
//! becomes `vector2`; material elements with shaderrefs become shader and
//! material nodes; BRDF/BTDF nodes become BSDF nodes, nested layering
//! becomes `layer` nodes and conductors get an `artistic_ior` node; atan2
//! inputs swap; nodes named like an interface name are renamed; and
//! parameters become inputs.

use super::query::{PortIndex, connected_node, nodedef_type, shader_nodedef};
use super::scope::{
    Scope, add_port, attr, copy_content, copy_input_with_bindings, input, inputs, output, remove, remove_input, rename,
    set, type_of, unset,
};
use crate::document::{Document, ElementId, ElementKind};

pub(super) fn upgrade(doc: &mut Document, scope: Scope) {
    color2_to_vector2(doc, scope);
    materials_to_nodes(doc, scope);
    upgrade_nodes(doc, scope);
    rename_nodes_named_like_interfaces(doc, scope);
    parameters_to_inputs(doc, scope);
}

/// `color2` becomes `vector2`. For an element under a node, the channels
/// and output names of the ports connected to that node are rewritten
/// (`r` → `x`, `a` → `y`), and so is the node's `channels` value.
fn color2_to_vector2(doc: &mut Document, scope: Scope) {
    let remap = |s: &str| s.replace('a', "y").replace('r', "x");
    let mut ports: Option<PortIndex> = None;
    let mut walk = scope.walk();
    while let Some(e) = walk.next(doc) {
        if type_of(doc, e) != "color2" {
            continue;
        }
        set(doc, e, "type", "vector2");
        let Some(parent) = doc.parent(e).filter(|&p| doc.kind(p) == ElementKind::Node) else {
            continue;
        };
        // The index only needs names, which this pass does not change.
        let index = ports.get_or_insert_with(|| PortIndex::build(doc, scope));
        for port in index.downstream(doc, scope, parent) {
            if doc.has_attribute(port, "channels") {
                let channels = remap(attr(doc, port, "channels"));
                set(doc, port, "channels", &channels);
            }
            if doc.has_attribute(port, "output") {
                let out = remap(attr(doc, port, "output"));
                set(doc, port, "output", &out);
            }
        }
        if let Some(channels) = scope.child(doc, parent, "channels") {
            if doc.has_attribute(channels, "value") {
                let value = remap(attr(doc, channels, "value"));
                set(doc, channels, "value", &value);
            }
        }
    }
}

/// Each `<material>` becomes a shader node per shaderref (its bindings as
/// inputs and tokens) and one material node connected to them, which takes
/// the material's name and attributes.
fn materials_to_nodes(doc: &mut Document, scope: Scope) {
    for mat in scope.children_of_category(doc, ElementId::ROOT, "material") {
        // A shader whose category cannot be a tag (`node="standard'surface"`)
        // cannot become a node: the material stays as written rather than
        // losing its shaders.
        let writable = scope.children_of_category(doc, mat, "shaderref").into_iter().all(|shaderref| {
            let category = match shader_nodedef(doc, scope, shaderref) {
                Some(nd) => attr(doc, nd, "node"),
                None => attr(doc, shaderref, "node"),
            };
            crate::document::is_xml_name(category)
        });
        if !writable {
            continue;
        }
        let mut material_node: Option<ElementId> = None;
        for shaderref in scope.children_of_category(doc, mat, "shaderref") {
            let nodedef = shader_nodedef(doc, scope, shaderref);
            let (shader_type, shader_category) = match nodedef {
                Some(nd) => (nodedef_type(doc, scope, nd), attr(doc, nd, "node").to_owned()),
                None => ("surfaceshader".to_owned(), attr(doc, shaderref, "node").to_owned()),
            };
            let name = scope.unique_name(doc, ElementId::ROOT, doc.name(shaderref));
            let Some(shader) = scope.add_node(doc, ElementId::ROOT, &shader_category, &name, &shader_type) else {
                continue;
            };
            for key in ["nodedef", "target", "version"] {
                let value = attr(doc, shaderref, key).to_owned();
                if !value.is_empty() {
                    set(doc, shader, key, &value);
                }
            }
            for child in scope.children(doc, shaderref) {
                let child_name = doc.name(child).to_owned();
                let copy = match doc.category(child) {
                    "bindinput" | "bindparam" => add_port(doc, shader, "input", &child_name, "color3"),
                    "bindtoken" => scope.append(doc, shader, "token", &child_name),
                    _ => None,
                };
                if let Some(copy) = copy {
                    copy_content(doc, child, copy);
                }
            }
            let material = match material_node {
                Some(m) => m,
                None => {
                    let category = if shader_type == "volumeshader" { "volumematerial" } else { "surfacematerial" };
                    let Some(m) = scope.add_node(doc, ElementId::ROOT, category, "temp", "material") else {
                        continue;
                    };
                    if let Some(i) = add_port(doc, m, "input", &shader_type, &shader_type) {
                        set(doc, i, "nodename", &name);
                    }
                    material_node = Some(m);
                    m
                }
            };
            if input(doc, material, &shader_type).is_none() {
                if let Some(i) = add_port(doc, material, "input", &shader_type, &shader_type) {
                    set(doc, i, "nodename", &name);
                }
            }
        }
        let mat_name = doc.name(mat).to_owned();
        let mat_attrs: Vec<(String, String)> = doc.attributes(mat).map(|(k, v)| (k.to_owned(), v.to_owned())).collect();
        remove(doc, mat);
        if let Some(material) = material_node {
            rename(doc, material, &mat_name);
            for (k, v) in mat_attrs {
                if !doc.has_attribute(material, &k) {
                    set(doc, material, &k, &v);
                }
            }
        }
    }
}

/// BRDF and BTDF categories with their BSDF successors.
const BSDF_RENAMES: [(&str, &str); 10] = [
    ("dielectric_brdf", "dielectric_bsdf"),
    ("dielectric_btdf", "dielectric_bsdf"),
    ("generalized_schlick_brdf", "generalized_schlick_bsdf"),
    ("conductor_brdf", "conductor_bsdf"),
    ("sheen_brdf", "sheen_bsdf"),
    ("diffuse_brdf", "oren_nayar_diffuse_bsdf"),
    ("burley_diffuse_brdf", "burley_diffuse_bsdf"),
    ("diffuse_btdf", "translucent_bsdf"),
    ("subsurface_brdf", "subsurface_bsdf"),
    ("thin_film_brdf", "thin_film_bsdf"),
];

/// The node pass: category renames and the rewrites that go with them;
/// connections of vector3 inputs to `artistic_ior` outputs (now color3) get
/// a conversion node after the walk.
fn upgrade_nodes(doc: &mut Document, scope: Scope) {
    let mut ior_inputs: Vec<ElementId> = Vec::new();
    let mut extinction_inputs: Vec<ElementId> = Vec::new();
    let mut walk = scope.walk();
    while let Some(node) = walk.next(doc) {
        if doc.kind(node) != ElementKind::Node {
            continue;
        }
        let category = doc.category(node).to_owned();
        match category.as_str() {
            "atan2" => {
                let in1 = input(doc, node, "in1");
                let in2 = input(doc, node, "in2");
                match (in1, in2) {
                    (Some(a), Some(b)) => {
                        // MaterialX frees the name by emptying it; any
                        // unused name does here.
                        let temp = doc.unique_child_name(node, "in1_");
                        rename(doc, a, &temp);
                        rename(doc, b, "in1");
                        rename(doc, a, "in2");
                    }
                    (a, b) => {
                        if let Some(a) = a {
                            rename(doc, a, "in2");
                        }
                        if let Some(b) = b {
                            rename(doc, b, "in1");
                        }
                    }
                }
            }
            "rotate3d" => {
                if let Some(axis) = scope.child(doc, node, "axis") {
                    let _ = doc.change_category(axis, "input");
                }
            }
            "dielectric_brdf" | "generalized_schlick_brdf" | "sheen_brdf" | "thin_film_brdf" => {
                rename_bsdf(doc, node, &category);
                layer_bsdf(doc, scope, node);
            }
            "dielectric_btdf" => {
                rename_bsdf(doc, node, &category);
                remove_input(doc, node, "interior");
                if let Some(mode) = add_port(doc, node, "input", "scatter_mode", "string") {
                    set(doc, mode, "value", "T");
                }
            }
            "conductor_brdf" => {
                rename_bsdf(doc, node, &category);
                conductor_to_artistic_ior(doc, scope, node);
            }
            "diffuse_brdf" | "burley_diffuse_brdf" | "diffuse_btdf" | "subsurface_brdf" => {
                rename_bsdf(doc, node, &category);
            }
            "artistic_ior" => {
                for name in ["ior", "extinction"] {
                    if let Some(out) = output(doc, node, name) {
                        set(doc, out, "type", "color3");
                    }
                }
            }
            _ => {}
        }
        for i in inputs(doc, node) {
            let which = match attr(doc, i, "output") {
                "ior" => &mut ior_inputs,
                "extinction" => &mut extinction_inputs,
                _ => continue,
            };
            if type_of(doc, i) == "vector3"
                && connected_node(doc, scope, i).is_some_and(|n| doc.category(n) == "artistic_ior")
            {
                which.push(i);
            }
        }
    }
    for (list, output_name) in [(ior_inputs, "ior"), (extinction_inputs, "extinction")] {
        for i in list {
            insert_ior_conversion(doc, scope, i, output_name);
        }
    }
}

fn rename_bsdf(doc: &mut Document, node: ElementId, category: &str) {
    if let Some(&(_, new)) = BSDF_RENAMES.iter().find(|(old, _)| *old == category) {
        let _ = doc.set_category(node, new);
    }
}

/// Nested layering through a `base` input becomes a `layer` node that takes
/// the node's name (so references to it need no change), with the node,
/// renamed `<name>__layer_top`, as its top and the base as its base.
fn layer_bsdf(doc: &mut Document, scope: Scope, node: ElementId) {
    let Some(base) = input(doc, node, "base") else {
        return;
    };
    if let Some(base_node) = connected_node(doc, scope, base) {
        let old = doc.name(node).to_owned();
        let base_name = doc.name(base_node).to_owned();
        let graph = doc.parent(node).unwrap_or(ElementId::ROOT);
        if rename(doc, node, &format!("{old}__layer_top")) {
            if let Some(layer) = scope.add_node(doc, graph, "layer", &old, "BSDF") {
                let top = add_port(doc, layer, "input", "top", "BSDF");
                let bottom = add_port(doc, layer, "input", "base", "BSDF");
                if let Some(top) = top {
                    let top_name = doc.name(node).to_owned();
                    set(doc, top, "nodename", &top_name);
                }
                if let Some(bottom) = bottom {
                    set(doc, bottom, "nodename", &base_name);
                }
            }
        }
    }
    remove_input(doc, node, "base");
}

/// A conductor's artistic parameters move to a new `artistic_ior` node
/// whose outputs feed the conductor's `ior` and `extinction`.
fn conductor_to_artistic_ior(doc: &mut Document, scope: Scope, node: ElementId) {
    let graph = doc.parent(node).unwrap_or(ElementId::ROOT);
    let name = format!("{}__artistic_ior", doc.name(node));
    let Some(artistic) = scope.add_node(doc, graph, "artistic_ior", &name, "multioutput") else {
        return;
    };
    add_port(doc, artistic, "output", "ior", "color3");
    add_port(doc, artistic, "output", "extinction", "color3");
    copy_input_with_bindings(doc, node, "reflectivity", artistic, "reflectivity");
    copy_input_with_bindings(doc, node, "edge_color", artistic, "edge_color");
    remove_input(doc, node, "reflectivity");
    remove_input(doc, node, "edge_color");
    for port in ["ior", "extinction"] {
        if let Some(i) = add_port(doc, node, "input", port, "color3") {
            set(doc, i, "nodename", &name);
            set(doc, i, "output", port);
        }
    }
}

/// A vector3 input fed by an `artistic_ior` output gets a `convert` node
/// (color3 → vector3) in between.
fn insert_ior_conversion(doc: &mut Document, scope: Scope, port: ElementId, output_name: &str) {
    let Some(artistic) = connected_node(doc, scope, port) else {
        return;
    };
    let artistic_name = doc.name(artistic).to_owned();
    let Some(owner) = doc.parent(port) else {
        return;
    };
    let graph = doc.parent(owner).unwrap_or(ElementId::ROOT);
    let name = format!("{}__convert_{output_name}", doc.name(owner));
    let Some(convert) = scope.add_node(doc, graph, "convert", &name, "vector3") else {
        return;
    };
    if let Some(i) = add_port(doc, convert, "input", "in", "color3") {
        set(doc, i, "nodename", &artistic_name);
        set(doc, i, "output", output_name);
    }
    set(doc, port, "nodename", &name);
    unset(doc, port, "output");
}

/// In each nodegraph (whose stray `version` goes), a node named like an
/// interface name used by the graph's nodes is renamed, and the ports that
/// named it follow.
fn rename_nodes_named_like_interfaces(doc: &mut Document, scope: Scope) {
    let mut ports: Option<PortIndex> = None;
    for graph in scope.children_of_kind(doc, ElementId::ROOT, ElementKind::NodeGraph) {
        unset(doc, graph, "version");
        let mut names: Vec<String> = Vec::new();
        for node in doc.children_of_kind(graph, ElementKind::Node) {
            for v in doc.children(node) {
                if doc.kind(v).is_value_element() {
                    let name = attr(doc, v, "interfacename");
                    if !name.is_empty() {
                        names.push(name.to_owned());
                    }
                }
            }
        }
        // MaterialX keeps them in an ordered set.
        names.sort();
        names.dedup();
        for name in names {
            let Some(node) = scope.child_of_kind(doc, graph, &name, ElementKind::Node) else {
                continue;
            };
            let new_name = doc.unique_child_name(graph, &name);
            let index = ports.get_or_insert_with(|| PortIndex::build(doc, scope));
            let downstream = index.downstream(doc, scope, node);
            for port in downstream {
                if attr(doc, port, "nodename") == name {
                    set(doc, port, "nodename", &new_name);
                    index.retarget(port, &new_name);
                }
            }
            rename(doc, node, &new_name);
        }
    }
}

/// Parameters of interface elements become inputs; on nodedefs they are
/// marked uniform.
fn parameters_to_inputs(doc: &mut Document, scope: Scope) {
    let mut walk = scope.walk();
    while let Some(e) = walk.next(doc) {
        if !doc.kind(e).is_interface() {
            continue;
        }
        for param in scope.children_of_category(doc, e, "parameter") {
            let _ = doc.change_category(param, "input");
            if doc.kind(e) == ElementKind::NodeDef {
                set(doc, param, "uniform", "true");
            }
        }
    }
}
