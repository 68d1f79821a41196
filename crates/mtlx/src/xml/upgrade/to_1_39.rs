//! The upgrade from 1.38 to 1.39, as MaterialX 1.39.5 runs it: `channels`
//! attributes become swizzle nodes, and swizzle nodes become `constant`,
//! `extract`, `convert`, `combineN` or `separateN` + `combineN` nodes;
//! thin-film layering becomes thin-film inputs of the BSDFs below it;
//! subsurface radius becomes color3; switch `which` values out of the old
//! range fall back to 0; atan2 inputs are renamed; normalmap loses its
//! `space` (object space becomes a small graph).

use super::query::{PortIndex, connected_node, for_each_upstream, graph_of};
use super::scope::{
    Scope, add_port, attr, copy_content, copy_input_with_bindings, input, inputs, move_before, remove, remove_input,
    rename, set, set_connected_node, set_input_value, type_of, unset,
};
use crate::document::{Document, ElementId, ElementKind};

pub(super) fn upgrade(doc: &mut Document, scope: Scope) {
    channels_to_swizzles(doc, scope);
    upgrade_nodes(doc, scope);
}

/// The number of channels of the types a swizzle converts between.
fn channel_count(type_name: &str) -> Option<usize> {
    match type_name {
        "float" => Some(1),
        "vector2" => Some(2),
        "color3" | "vector3" => Some(3),
        "color4" | "vector4" => Some(4),
        _ => None,
    }
}

/// The channel a swizzle character picks.
fn channel_index(c: u8) -> Option<usize> {
    match c {
        b'r' | b'x' => Some(0),
        b'g' | b'y' => Some(1),
        b'b' | b'z' => Some(2),
        b'a' | b'w' => Some(3),
        _ => None,
    }
}

/// The constant a swizzle character stands for.
fn channel_constant(c: u8) -> Option<f32> {
    match c {
        b'0' => Some(0.0),
        b'1' => Some(1.0),
        _ => None,
    }
}

/// Channel patterns that are plain conversions, with the source channel count.
const CONVERT_PATTERNS: [(&str, usize); 10] = [
    ("rgb", 3),
    ("rgb", 4),
    ("rgba", 4),
    ("xyz", 3),
    ("xyz", 4),
    ("xyzw", 4),
    ("rr", 1),
    ("rrr", 1),
    ("xx", 1),
    ("xxx", 1),
];

/// A port's `channels` becomes a swizzle node between the port and what it
/// was connected to, placed before the port's node (or before the port, for
/// a graph output).
fn channels_to_swizzles(doc: &mut Document, scope: Scope) {
    let mut walk = scope.walk();
    while let Some(port) = walk.next(doc) {
        if !doc.kind(port).is_port() {
            continue;
        }
        let channels = attr(doc, port, "channels").to_owned();
        if channels.is_empty() {
            continue;
        }
        let Some(parent) = doc.parent(port) else {
            continue;
        };
        let graph = graph_of(doc, port);
        let port_type = type_of(doc, port).to_owned();
        let mut upstream_type =
            connected_node(doc, scope, port).map(|n| type_of(doc, n).to_owned()).unwrap_or_default();
        if upstream_type.is_empty() || upstream_type == "multioutput" {
            upstream_type = match channels.as_str() {
                "xx" | "xxx" | "xxxx" => "float",
                "xyz" | "x" | "y" | "z" => "vector3",
                "rgba" | "a" => "color4",
                _ if port_type == "color3" => "color4",
                _ => "color3",
            }
            .to_owned();
        }
        // Channels of a purely scalar connection mean nothing.
        if upstream_type == "float" && port_type == "float" {
            unset(doc, port, "channels");
            continue;
        }
        let name = scope.unique_name(doc, graph, "swizzle");
        let Some(swizzle) = scope.add_node(doc, graph, "swizzle", &name, &port_type) else {
            continue;
        };
        let anchor =
            if doc.parent(parent) == Some(graph) { Some(parent) } else { Some(port).filter(|_| parent == graph) };
        if let Some(anchor) = anchor {
            move_before(doc, swizzle, anchor);
        }
        if let Some(swizzle_in) = add_port(doc, swizzle, "input", "in", "color3") {
            copy_content(doc, port, swizzle_in);
            unset(doc, swizzle_in, "channels");
            set(doc, swizzle_in, "type", &upstream_type);
        }
        set_input_value(doc, swizzle, "channels", "string", &channels);
        set_connected_node(doc, port, &name);
        for key in ["output", "interfacename", "channels"] {
            unset(doc, port, key);
        }
    }
}

/// The node pass.
fn upgrade_nodes(doc: &mut Document, scope: Scope) {
    let mut unused: Vec<ElementId> = Vec::new();
    let mut ports: Option<PortIndex> = None;
    let mut walk = scope.walk();
    while let Some(node) = walk.next(doc) {
        if doc.kind(node) != ElementKind::Node {
            continue;
        }
        match doc.category(node) {
            "layer" => thin_film_layer(doc, scope, node, &mut ports, &mut unused),
            "subsurface_bsdf" => {
                let Some(radius) = input(doc, node, "radius").filter(|&r| type_of(doc, r) == "vector3") else {
                    continue;
                };
                let graph = graph_of(doc, node);
                let name = scope.unique_name(doc, graph, "convert");
                if let Some(convert) = scope.add_node(doc, graph, "convert", &name, "color3") {
                    copy_input_with_bindings(doc, node, "radius", convert, "in");
                    set_connected_node(doc, radius, &name);
                    set(doc, radius, "type", "color3");
                }
            }
            "switch" => {
                if let Some(which) = input(doc, node, "which") {
                    let value = attr(doc, which, "value");
                    let out_of_range = match type_of(doc, which) {
                        "integer" => parse_int(value).is_some_and(|v| v >= 5),
                        "float" => parse_float(value).is_some_and(|v| v >= 5.0),
                        _ => false,
                    };
                    if out_of_range {
                        set(doc, which, "value", "0");
                    }
                }
            }
            "swizzle" => swizzle_to_node(doc, scope, node),
            "atan2" => {
                if let Some(i) = input(doc, node, "in1") {
                    rename(doc, i, "iny");
                }
                if let Some(i) = input(doc, node, "in2") {
                    rename(doc, i, "inx");
                }
            }
            "normalmap" => normalmap(doc, scope, node),
            _ => {}
        }
    }
    for node in unused {
        if doc.is_live(node) {
            remove(doc, node);
        }
    }
}

/// A `layer` with a thin_film_bsdf on top: the film's thickness and ior go
/// to every dielectric, conductor and generalized_schlick BSDF upstream
/// (but transmissive ones), the ports fed by the layer take its base, and
/// the layer and the film go.
fn thin_film_layer(
    doc: &mut Document,
    scope: Scope,
    layer: ElementId,
    ports: &mut Option<PortIndex>,
    unused: &mut Vec<ElementId>,
) {
    let top = input(doc, layer, "top").and_then(|i| connected_node(doc, scope, i));
    let base = input(doc, layer, "base").and_then(|i| connected_node(doc, scope, i));
    let (Some(top), Some(base)) = (top, base) else {
        return;
    };
    if doc.category(top) != "thin_film_bsdf" {
        return;
    }
    for_each_upstream(doc, scope, layer, |doc, upstream| {
        if doc.kind(upstream) != ElementKind::Node
            || !matches!(doc.category(upstream), "dielectric_bsdf" | "conductor_bsdf" | "generalized_schlick_bsdf")
        {
            return;
        }
        let transmissive = input(doc, upstream, "scatter_mode").is_some_and(|m| attr(doc, m, "value") == "T");
        if !transmissive {
            copy_input_with_bindings(doc, top, "thickness", upstream, "thinfilm_thickness");
            copy_input_with_bindings(doc, top, "ior", upstream, "thinfilm_ior");
        }
    });
    let base_name = doc.name(base).to_owned();
    let index = ports.get_or_insert_with(|| PortIndex::build(doc, scope));
    for port in index.downstream(doc, scope, layer) {
        set(doc, port, "nodename", &base_name);
        index.retarget(port, &base_name);
    }
    unused.push(layer);
    unused.push(top);
}

/// A swizzle node becomes the node that does its job.
fn swizzle_to_node(doc: &mut Document, scope: Scope, node: ElementId) {
    let in_input = input(doc, node, "in");
    let source_type = in_input.map_or("float", |i| type_of(doc, i)).to_owned();
    let dest_type = type_of(doc, node).to_owned();
    let (Some(source_count), Some(dest_count)) = (channel_count(&source_type), channel_count(&dest_type)) else {
        return;
    };
    let channels_input = input(doc, node, "channels");
    let channels: Vec<u8> = channels_input.map(|c| attr(doc, c, "value").as_bytes().to_vec()).unwrap_or_default();
    let has_nodedef = doc.has_attribute(node, "nodedef");

    // A value beside a connection is dropped.
    if let Some(i) = in_input {
        if doc.has_attribute(i, "value")
            && ["nodename", "nodegraph", "interfacename"].iter().any(|k| doc.has_attribute(i, k))
        {
            unset(doc, i, "value");
        }
    }
    let constant_input = in_input.is_none_or(|i| doc.has_attribute(i, "value"));
    let all_constant = (0..dest_count).all(|i| channels.get(i).is_some_and(|&c| channel_constant(c).is_some()));

    if constant_input || all_constant {
        let _ = doc.set_category(node, "constant");
        if has_nodedef {
            set(doc, node, "nodedef", &format!("ND_constant_{dest_type}"));
        }
        let value = in_input.map_or("0", |i| attr(doc, i, "value")).to_owned();
        let tokens: Vec<&str> = value.split([',', ' ']).filter(|t| !t.is_empty()).collect();
        let fallback = tokens.first().copied().unwrap_or("0");
        let picked: Vec<String> = (0..dest_count)
            .map(|i| {
                let Some(&c) = channels.get(i) else {
                    return fallback.to_owned();
                };
                if let Some(index) = channel_index(c) {
                    if let Some(t) = tokens.get(index) {
                        return (*t).to_owned();
                    }
                } else if let Some(k) = channel_constant(c) {
                    // C++'s `std::to_string` of a float.
                    return format!("{k:.6}");
                }
                fallback.to_owned()
            })
            .collect();
        if let Some(v) = add_port(doc, node, "input", "value", &dest_type) {
            set(doc, v, "value", &picked.join(", "));
        }
        if let Some(i) = in_input {
            remove(doc, i);
        }
    } else if dest_count == 1 {
        let _ = doc.set_category(node, "extract");
        if has_nodedef {
            set(doc, node, "nodedef", &format!("ND_extract_{source_type}"));
        }
        if let Some(index) = channels.first().and_then(|&c| channel_index(c)) {
            set_input_value(doc, node, "index", "integer", &index.to_string());
        }
    } else if source_type != dest_type
        && CONVERT_PATTERNS.iter().any(|&(p, n)| p.as_bytes() == channels.as_slice() && n == source_count)
    {
        let _ = doc.set_category(node, "convert");
        if has_nodedef {
            set(doc, node, "nodedef", &format!("ND_convert_{source_type}_{dest_type}"));
        }
    } else if let Some(in_input) = in_input {
        let combine = format!("combine{dest_count}");
        if source_count == 1 {
            let _ = doc.set_category(node, &combine);
            if has_nodedef {
                set(doc, node, "nodedef", &format!("ND_{combine}_{dest_type}"));
            }
            for i in 0..dest_count {
                let name = format!("in{}", i + 1);
                let Some(port) = add_port(doc, node, "input", &name, "float") else {
                    continue;
                };
                match channels.get(i).and_then(|&c| channel_constant(c)) {
                    Some(k) => set(doc, port, "value", &format_float(k)),
                    None => copy_input_with_bindings(doc, node, "in", node, &name),
                }
            }
            remove(doc, in_input);
        } else {
            let graph = graph_of(doc, node);
            let separate_name = scope.unique_name(doc, graph, "separate");
            let Some(separate) =
                scope.add_node(doc, graph, &format!("separate{source_count}"), &separate_name, "multioutput")
            else {
                return;
            };
            move_before(doc, separate, node);
            let _ = doc.set_category(node, &combine);
            if has_nodedef {
                set(doc, node, "nodedef", &format!("ND_{combine}_{dest_type}"));
            }
            let color_source = matches!(source_type.as_str(), "color3" | "color4");
            for i in 0..dest_count {
                let name = format!("in{}", i + 1);
                let Some(port) = add_port(doc, node, "input", &name, "float") else {
                    continue;
                };
                let c = channels.get(i).copied();
                if let Some(k) = c.and_then(channel_constant) {
                    set(doc, port, "value", &format_float(k));
                    continue;
                }
                set_connected_node(doc, port, &separate_name);
                let out = match c {
                    Some(c) if channel_index(c).is_some() => format!("out{}", char::from(c)),
                    _ if color_source => "outr".to_owned(),
                    _ => "outx".to_owned(),
                };
                set(doc, port, "output", &out);
            }
            copy_input_with_bindings(doc, node, "in", separate, "in");
            remove(doc, in_input);
        }
    }
    if let Some(c) = channels_input {
        if doc.is_live(c) {
            remove(doc, c);
        }
    }
}

/// A normalmap: in object space it becomes `normalize(in * 2 - 1)`; in
/// tangent space it loses `space`, and a normal or tangent without a
/// bitangent gets the bitangent `normalize(cross(normal, tangent))`.
fn normalmap(doc: &mut Document, scope: Scope, node: ElementId) {
    let graph = graph_of(doc, node);
    let object_space = input(doc, node, "space").is_some_and(|s| attr(doc, s, "value") == "object");
    if object_space {
        let multiply_name = scope.unique_name(doc, graph, "multiply");
        let Some(multiply) = scope.add_node(doc, graph, "multiply", &multiply_name, "vector3") else {
            return;
        };
        copy_input_with_bindings(doc, node, "in", multiply, "in1");
        set_input_value(doc, multiply, "in2", "float", "2");
        let subtract_name = scope.unique_name(doc, graph, "subtract");
        let Some(subtract) = scope.add_node(doc, graph, "subtract", &subtract_name, "vector3") else {
            return;
        };
        if let Some(i) = add_port(doc, subtract, "input", "in1", "vector3") {
            set_connected_node(doc, i, &multiply_name);
        }
        set_input_value(doc, subtract, "in2", "float", "1");
        let _ = doc.set_category(node, "normalize");
        for i in inputs(doc, node) {
            remove(doc, i);
        }
        if let Some(i) = add_port(doc, node, "input", "in", "vector3") {
            set_connected_node(doc, i, &subtract_name);
        }
        if doc.has_attribute(node, "nodedef") {
            set(doc, node, "nodedef", "ND_normalize_vector3");
        }
        return;
    }
    remove_input(doc, node, "space");
    let has_normal = input(doc, node, "normal").is_some();
    let has_tangent = input(doc, node, "tangent").is_some();
    let has_bitangent = input(doc, node, "bitangent").is_some();
    if (has_normal || has_tangent) && !has_bitangent {
        let cross_name = scope.unique_name(doc, graph, "normalmap_cross");
        if let Some(cross) = scope.add_node(doc, graph, "crossproduct", &cross_name, "vector3") {
            copy_input_with_bindings(doc, node, "normal", cross, "in1");
            copy_input_with_bindings(doc, node, "tangent", cross, "in2");
            let norm_name = scope.unique_name(doc, graph, "normalmap_cross_norm");
            if let Some(norm) = scope.add_node(doc, graph, "normalize", &norm_name, "vector3") {
                if let Some(i) = add_port(doc, norm, "input", "in", "vector3") {
                    set_connected_node(doc, i, &cross_name);
                }
                if let Some(i) = add_port(doc, node, "input", "bitangent", "vector3") {
                    set_connected_node(doc, i, &norm_name);
                }
            }
        }
    }
    if attr(doc, node, "nodedef") == "ND_normalmap" {
        set(doc, node, "nodedef", "ND_normalmap_float");
    }
}

/// A float as MaterialX writes a value: the shortest form (`1`, `0.5`).
fn format_float(v: f32) -> String {
    format!("{v}")
}

/// An integer value as MaterialX reads one (`stringstream >> int`):
/// leading blanks skipped, the longest number prefix taken.
fn parse_int(text: &str) -> Option<i32> {
    super::stoi(text)
}

/// A float value as MaterialX reads one (`stringstream >> float`).
fn parse_float(text: &str) -> Option<f32> {
    let text = text.trim_start();
    let bytes = text.as_bytes();
    let mut end = 0;
    if matches!(bytes.first(), Some(b'+' | b'-')) {
        end = 1;
    }
    let digits_start = end;
    while bytes.get(end).is_some_and(u8::is_ascii_digit) {
        end += 1;
    }
    if bytes.get(end) == Some(&b'.') {
        end += 1;
        while bytes.get(end).is_some_and(u8::is_ascii_digit) {
            end += 1;
        }
    }
    if end == digits_start || (end == digits_start + 1 && bytes.get(digits_start) == Some(&b'.')) {
        return None;
    }
    if matches!(bytes.get(end), Some(b'e' | b'E')) {
        let mut exp = end + 1;
        if matches!(bytes.get(exp), Some(b'+' | b'-')) {
            exp += 1;
        }
        if bytes.get(exp).is_some_and(u8::is_ascii_digit) {
            while bytes.get(exp).is_some_and(u8::is_ascii_digit) {
                exp += 1;
            }
            end = exp;
        }
    }
    text[..end].parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_parse_as_a_stream_reads_them() {
        assert_eq!(parse_float(" 7.5abc"), Some(7.5));
        assert_eq!(parse_float("1e3"), Some(1000.0));
        assert_eq!(parse_float("2e"), Some(2.0));
        assert_eq!(parse_float("."), None);
        assert_eq!(parse_float("abc"), None);
        assert_eq!(parse_int(" 7"), Some(7));
        assert_eq!(format_float(1.0), "1");
        assert_eq!(format_float(0.0), "0");
    }
}
