//! Go to definition: a connection to the node, nodegraph, output or
//! interface input it names; a node's category or `nodedef` to the nodedef
//! in the file (often a data library's) that declares it; a functional
//! nodegraph to its nodedef, and a nodedef to the nodegraphs that
//! implement it.

use crate::locate::{Part, Spot, spot_at};
use crate::model::{Model, foreign_location};
use crate::requests::{Context, Failure};
use lsp_types::{GotoDefinitionParams, GotoDefinitionResponse, Location};
use mtlx::connections::{Source, connection};
use mtlx::{Definitions, ElementId, ElementKind, ElementRef};

/// The nodedef of a node, as validation finds it: an exact match, or else
/// the rough one (every check but the inputs), so that a node with a
/// mistake in its inputs still shows and leads to its definition.
pub fn nodedef_of(doc: &mtlx::Document, node: ElementId) -> Option<ElementRef> {
    Definitions::of(doc).nodedef_match(ElementRef::local(node), "", true).map(|m| m.nodedef)
}

/// The element an attribute of `element` names, through the connections
/// module for bindings and the definitions module for definitions.
pub fn referenced(model: &Model, element: ElementId, attribute: &str) -> Option<ElementRef> {
    let doc = &model.doc;
    let defs = Definitions::of(doc);
    match attribute {
        "nodedef" => match doc.kind(element) {
            ElementKind::Node => nodedef_of(doc, element),
            ElementKind::NodeGraph => defs.nodegraph_nodedef(ElementRef::local(element)),
            _ => defs.nodedef_named(ElementRef::local(element), doc.attribute(element, "nodedef")?),
        },
        "nodegraph" if doc.kind(element) == ElementKind::Implementation => defs.resolve_top_level(
            ElementRef::local(element),
            doc.attribute(element, "nodegraph")?,
            ElementKind::NodeGraph,
        ),
        "nodename" | "nodegraph" | "output" | "interfacename" => {
            let c = connection(doc, element).ok()??;
            match (attribute, c.source) {
                ("nodename", Source::Node { node, .. }) => Some(ElementRef::local(node)),
                ("output", Source::Node { node, output }) => output.map(ElementRef::local).or_else(|| {
                    let nodedef = defs.nodedef(node)?;
                    defs.active_output(nodedef, c.output_name?)
                }),
                ("nodegraph", Source::GraphOutput { graph, .. }) => Some(ElementRef::local(graph)),
                ("output", Source::GraphOutput { output, .. }) => Some(ElementRef::local(output)),
                ("interfacename", Source::Interface { input, .. }) => Some(input),
                ("output", Source::DocumentOutput { output }) => Some(ElementRef::local(output)),
                _ => None,
            }
        }
        _ => None,
    }
}

/// Where the definitions of what is under the cursor are.
pub fn targets(model: &Model, spot: &Spot) -> Vec<ElementRef> {
    let doc = &model.doc;
    let defs = Definitions::of(doc);
    let element = spot.element;
    match (&spot.part, doc.kind(element)) {
        (Part::Attribute(attr), _) => referenced(model, element, attr).into_iter().collect(),
        (Part::Tag | Part::Name, ElementKind::Node) => nodedef_of(doc, element).into_iter().collect(),
        (Part::Tag | Part::Name, ElementKind::NodeGraph) => {
            defs.nodegraph_nodedef(ElementRef::local(element)).into_iter().collect()
        }
        (Part::Tag | Part::Name, ElementKind::NodeDef) => defs
            .implementations_of(ElementRef::local(element))
            .into_iter()
            .map(|i| match i.doc(doc).kind(i.id) {
                // An <implementation nodegraph="..."> stands for its graph.
                ElementKind::Implementation => defs
                    .resolve_top_level(i, i.doc(doc).attribute(i.id, "nodegraph").unwrap_or(""), ElementKind::NodeGraph)
                    .unwrap_or(i),
                _ => i,
            })
            .collect(),
        _ => Vec::new(),
    }
}

/// The location of an element of the document or of its library.
pub fn location_of(model: &Model, target: ElementRef) -> Option<Location> {
    if target.in_library {
        let library = model.doc.library()?;
        foreign_location(library, target.id)
    } else {
        model.element_location(target.id)
    }
}

/// `textDocument/definition`.
pub fn definition(cx: &Context, p: GotoDefinitionParams) -> Result<Option<GotoDefinitionResponse>, Failure> {
    let at = p.text_document_position_params;
    let model = cx.model(&at.text_document.uri)?;
    let Some(spot) = spot_at(&model, model.offset(at.position)) else { return Ok(None) };
    let locations: Vec<Location> = targets(&model, &spot).into_iter().filter_map(|t| location_of(&model, t)).collect();
    Ok(match locations.len() {
        0 => None,
        1 => locations.into_iter().next().map(GotoDefinitionResponse::Scalar),
        _ => Some(GotoDefinitionResponse::Array(locations)),
    })
}
