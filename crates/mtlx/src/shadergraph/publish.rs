//! Which inputs MaterialX's GLSL generator lets a user edit, and how the
//! graph is written as JSON.

use super::{PublicInput, Upstream};
use crate::types::StandardType;
use serde::Serializer;

/// Geometric nodes whose GLSL implementation (an `HwImplementation`) marks
/// the inputs that select a geometric stream as not editable: changing them
/// means a new shader, not a new uniform value.
const STREAM_SELECTING_NODES: &[&str] = &["position", "normal", "tangent", "bitangent", "geomcolor", "viewdirection"];

/// The inputs those implementations treat as stream selectors.
const STREAM_SELECTORS: &[&str] = &["index", "space", "attrname"];

/// Whether MaterialX 1.39.5's GLSL generator can publish input `input` of
/// type `type_name` of a node of category `category` as a uniform: closures
/// never; the stream selectors of the geometric nodes (`space`, `index`,
/// `attrname`) and every input of `geompropvalue` never (`texcoord`'s
/// `index` and `geompropvalueuniform`'s inputs are editable in 1.39.5).
pub fn is_editable(category: &str, input: &str, type_name: &str) -> bool {
    if is_closure(type_name) {
        return false;
    }
    if category == "geompropvalue" {
        return false;
    }
    !(STREAM_SELECTING_NODES.contains(&category) && STREAM_SELECTORS.contains(&input))
}

/// Whether `type_name` is a closure type (`BSDF`, `EDF`, `VDF`).
pub(super) fn is_closure(type_name: &str) -> bool {
    StandardType::from_name(type_name).is_some_and(StandardType::is_closure)
}

pub(super) fn serialize_connection<S: Serializer>(c: &Option<Upstream>, s: S) -> Result<S::Ok, S::Error> {
    match c {
        Some(u) => s.serialize_str(&format!("{}.{}", u.node_name, u.output)),
        None => s.serialize_none(),
    }
}

pub(super) fn serialize_public_paths<S: Serializer>(ports: &[PublicInput], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(ports.iter().map(|p| p.path.as_str()))
}
