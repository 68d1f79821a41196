//! Find references: every port that reads a node, a nodegraph, an output
//! or an interface input, from the downstream index of the connections
//! module. The cursor may be on the element itself or on a reference to it.

use crate::definition::referenced;
use crate::locate::{Part, spot_at};
use crate::model::Model;
use crate::requests::{Context, Failure};
use lsp_types::{Location, ReferenceParams};
use mtlx::connections::{Referrers, connection};
use mtlx::{Document, ElementId, ElementKind};

/// The element whose references are asked for at a spot: the element
/// itself, or what the attribute under the cursor names (when it is in
/// the document; definitions in the library have no references here).
pub fn subject(model: &Model, element: ElementId, part: &Part) -> Option<ElementId> {
    match part {
        Part::Attribute(attr) => referenced(model, element, attr).filter(|t| !t.in_library).map(|t| t.id),
        _ => Some(element),
    }
}

/// The ports that read `target`, each with the attribute holding the name
/// (the one a rename rewrites).
pub fn readers(doc: &Document, target: ElementId) -> Vec<(ElementId, &'static str)> {
    let ds = Referrers::of(doc);
    let parent_kind = doc.parent(target).map(|p| doc.kind(p));
    match (doc.kind(target), parent_kind) {
        (ElementKind::Node, _) => ds.ports_on_node(target).map(|p| (p, "nodename")).collect(),
        (ElementKind::NodeGraph, _) => ds.ports_on_graph(target).map(|p| (p, "nodegraph")).collect(),
        (ElementKind::Output, Some(ElementKind::NodeGraph)) => ds
            .ports_on_graph_output(target)
            // A port naming no output reads the graph's first: it names the graph only.
            .filter(|&p| matches!(connection(doc, p), Ok(Some(c)) if c.output_name.is_some()))
            .map(|p| (p, "output"))
            .collect(),
        (ElementKind::Output, Some(ElementKind::Document)) => {
            ds.ports_on_document_output(target).map(|p| (p, "output")).collect()
        }
        (ElementKind::Input, Some(ElementKind::NodeGraph)) => {
            ds.ports_on_interface_input(target).map(|p| (p, "interfacename")).collect()
        }
        _ => Vec::new(),
    }
}

/// `textDocument/references`.
pub fn references(cx: &Context, p: ReferenceParams) -> Result<Option<Vec<Location>>, Failure> {
    let at = p.text_document_position;
    let model = cx.model(&at.text_document.uri)?;
    let Some(spot) = spot_at(&model, model.offset(at.position)) else { return Ok(None) };
    let Some(target) = subject(&model, spot.element, &spot.part) else { return Ok(None) };
    let doc = &model.doc;
    let mut locations: Vec<Location> = Vec::new();
    if p.context.include_declaration {
        locations.extend(model.element_location(target));
    }
    for (port, attr) in readers(doc, target) {
        let origin = doc.attribute_origin(port, attr).or_else(|| doc.origin(port));
        locations.extend(origin.and_then(|o| model.location(o)));
    }
    Ok(Some(locations))
}
