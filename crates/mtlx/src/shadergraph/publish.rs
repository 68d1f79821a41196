//! Which inputs MaterialX's GLSL generator lets a user edit, and how the
//! graph is written as JSON.

use super::{PublicInput, ShaderConnection};
use crate::types::StandardType;
use serde::Serializer;

/// Geometric nodes whose GLSL implementation (an `HwImplementation`) marks
/// the inputs that select a geometric stream as not editable: changing them
/// means a new shader, not a new uniform value.
const STREAM_SELECTING_NODES: &[&str] = &["position", "normal", "tangent", "bitangent", "geomcolor", "viewdirection"];

/// The inputs those implementations treat as stream selectors.
const STREAM_SELECTORS: &[&str] = &["index", "space", "attrname"];

/// Whether MaterialX 1.39.5's GLSL generator can publish input `input` of
/// type `type_name` of a node of category `category` (definition
/// `nodedef`) as a uniform: closures, shaders and materials never; the
/// stream selectors of the geometric nodes (`space`, `index`, `attrname`)
/// and every input of `geompropvalue` never, except its boolean variant,
/// which GLSL reads from a uniform (`texcoord`'s `index` and
/// `geompropvalueuniform`'s inputs are editable in 1.39.5).
pub fn is_editable(nodedef: &str, category: &str, input: &str, type_name: &str) -> bool {
    if !is_value_type(type_name) {
        return false;
    }
    if category == "geompropvalue" && nodedef != "ND_geompropvalue_boolean" {
        return false;
    }
    !(STREAM_SELECTING_NODES.contains(&category) && STREAM_SELECTORS.contains(&input))
}

/// Whether a node input of type `type_name` can hold a uniform: not a
/// closure (`BSDF`, `EDF`, `VDF`), shader or material type. Custom types
/// count as values.
pub(super) fn is_value_type(type_name: &str) -> bool {
    StandardType::from_name(type_name).is_none_or(|t| !(t.is_closure() || t.is_shader() || t.is_material()))
}

pub(super) fn serialize_connection<S: Serializer>(c: &Option<ShaderConnection>, s: S) -> Result<S::Ok, S::Error> {
    match c {
        Some(u) => s.serialize_str(&format!("{}.{}", u.node_name, u.output)),
        None => s.serialize_none(),
    }
}

pub(super) fn serialize_public_paths<S: Serializer>(ports: &[PublicInput], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(ports.iter().map(|p| p.path.as_str()))
}
