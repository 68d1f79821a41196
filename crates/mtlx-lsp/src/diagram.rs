//! The `mtlx.diagram` command: the Mermaid or SVG diagram of the element
//! under the cursor (a node or output: what is upstream of it; a nodegraph:
//! of its outputs; anything else: every root of the document), for a
//! preview pane. Arguments: `{"uri": URI, "position": POSITION, "format":
//! "mermaid" | "svg"}`; the answer is the diagram's text.

use crate::locate::element_at;
use crate::requests::{Context, Failure};
use lsp_types::{ExecuteCommandParams, Position, Url};
use mtlx::export::{Diagram, DiagramOptions, Direction, mermaid, svg};
use mtlx::{Document, ElementId, ElementKind};
use serde::Deserialize;

#[derive(Deserialize)]
struct Arguments {
    uri: Url,
    position: Option<Position>,
    format: Option<String>,
}

/// `workspace/executeCommand` of `mtlx.diagram`.
pub fn diagram(cx: &Context, p: ExecuteCommandParams) -> Result<Option<serde_json::Value>, Failure> {
    let first = p.arguments.into_iter().next().ok_or_else(|| Failure::invalid("mtlx.diagram takes one argument"))?;
    let args: Arguments = serde_json::from_value(first).map_err(|e| Failure::invalid(e.to_string()))?;
    let model = cx.model(&args.uri)?;
    let doc = &model.doc;
    let at = args.position.and_then(|pos| element_at(doc, model.offset(pos)));
    let roots = at.map(|e| roots_of(doc, e)).unwrap_or_default();
    let options = DiagramOptions::default();
    let diagram =
        if roots.is_empty() { Diagram::of_document(doc, options) } else { Diagram::upstream(doc, &roots, options) };
    let text = match args.format.as_deref().unwrap_or("mermaid") {
        "mermaid" => mermaid::render(&diagram, Direction::TD),
        "svg" => svg::render(&diagram, Direction::TD),
        other => return Err(Failure::invalid(format!("no diagram format '{other}' (mermaid or svg)"))),
    };
    Ok(Some(serde_json::Value::String(text)))
}

/// The roots to draw for element `e`: itself (a node or output), the
/// outputs of a nodegraph, the node of a node's input or output; none for
/// anything else (the whole document is drawn).
fn roots_of(doc: &Document, e: ElementId) -> Vec<ElementId> {
    let parent = doc.parent(e);
    match doc.kind(e) {
        ElementKind::Node => vec![e],
        ElementKind::Output if parent.is_some_and(|p| doc.kind(p) != ElementKind::Node) => vec![e],
        ElementKind::NodeGraph => doc.children_of_kind(e, ElementKind::Output).collect(),
        ElementKind::Input | ElementKind::Output => match parent {
            Some(p) if doc.kind(p) == ElementKind::Node => vec![p],
            Some(p) if doc.kind(p) == ElementKind::NodeGraph => doc.children_of_kind(p, ElementKind::Output).collect(),
            _ => Vec::new(),
        },
        _ => Vec::new(),
    }
}
