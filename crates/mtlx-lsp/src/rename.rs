//! Rename a node, nodegraph, output or interface input: the name and every
//! reference to it (the ports the downstream index lists) change together,
//! in whichever of the document's files they are written. An invalid name,
//! or one already taken in the scope, is refused with the reason.

use crate::locate::{Part, spot_at};
use crate::model::Model;
use crate::references::{readers, subject};
use crate::requests::{Context, Failure};
use lsp_types::{PrepareRenameResponse, RenameParams, TextDocumentPositionParams, TextEdit, Url, WorkspaceEdit};
use mtlx::{Document, ElementId, ElementKind};
use std::collections::HashMap;

/// Whether an element can be renamed here, and why not.
fn renamable(doc: &Document, id: ElementId) -> Result<(), String> {
    let parent = doc.parent(id).map(|p| doc.kind(p));
    match (doc.kind(id), parent) {
        (ElementKind::Node | ElementKind::NodeGraph, _) => Ok(()),
        (ElementKind::Output, Some(ElementKind::NodeGraph | ElementKind::Document)) => Ok(()),
        (ElementKind::Input, Some(ElementKind::NodeGraph)) => Ok(()),
        _ => Err(format!(
            "a {} here cannot be renamed: only nodes, nodegraphs, outputs and nodegraph inputs are",
            doc.category(id)
        )),
    }
}

/// Why `name` cannot be the new name of `id`, if it cannot: names are
/// `[A-Za-z_][A-Za-z0-9_]*` (as validation checks them), and unique
/// among their siblings.
pub fn refusal(doc: &Document, id: ElementId, name: &str) -> Option<String> {
    if name.is_empty() {
        return Some("a name cannot be empty".into());
    }
    if let Some(bad) = name.chars().find(|c| !(c.is_ascii_alphanumeric() || *c == '_')) {
        return Some(format!("'{name}' is not a valid name: '{bad}' is not allowed (only A-Z, a-z, 0-9 and _)"));
    }
    if name.starts_with(|c: char| c.is_ascii_digit()) {
        return Some(format!("'{name}' is not a valid name: a name cannot start with a digit"));
    }
    let parent = doc.parent(id).unwrap_or(doc.root());
    match doc.child(parent, name) {
        Some(other) if other != id => {
            let scope =
                if parent == doc.root() { "the document".to_owned() } else { format!("'{}'", doc.path(parent)) };
            Some(format!("'{name}' is already taken in {scope} (by a {})", doc.category(other)))
        }
        _ => None,
    }
}

/// The element to rename at the cursor and where its name is written.
fn target(model: &Model, at: &TextDocumentPositionParams) -> Result<ElementId, Failure> {
    let spot = spot_at(model, model.offset(at.position)).ok_or_else(|| Failure::failed("nothing to rename here"))?;
    let part = if spot.part == Part::Tag { Part::Name } else { spot.part };
    let id = subject(model, spot.element, &part).ok_or_else(|| Failure::failed("nothing to rename here"))?;
    renamable(&model.doc, id).map_err(Failure::failed)?;
    if model.doc.name_origin(id).is_none() {
        return Err(Failure::failed(format!("'{}' has no name written in the document", model.doc.path(id))));
    }
    Ok(id)
}

/// `textDocument/prepareRename`: the range of the name, or the reason it
/// cannot be renamed.
pub fn prepare(cx: &Context, p: TextDocumentPositionParams) -> Result<Option<PrepareRenameResponse>, Failure> {
    let model = current(cx, &p.text_document.uri)?;
    let id = target(&model, &p)?;
    let origin = model.doc.name_origin(id).ok_or_else(|| Failure::failed("no name to rename"))?;
    if !Model::is_own(origin) {
        return Err(Failure::failed("the element is in an included file: rename it there"));
    }
    Ok(Some(PrepareRenameResponse::RangeWithPlaceholder {
        range: model.range(origin),
        placeholder: model.doc.name(id).to_owned(),
    }))
}

/// `textDocument/rename`.
pub fn rename(cx: &Context, p: RenameParams) -> Result<Option<WorkspaceEdit>, Failure> {
    let at = p.text_document_position;
    let model = current(cx, &at.text_document.uri)?;
    let id = target(&model, &at)?;
    let doc = &model.doc;
    if let Some(reason) = refusal(doc, id, &p.new_name) {
        return Err(Failure::failed(reason));
    }
    let mut changes: HashMap<Url, Vec<TextEdit>> = HashMap::new();
    let mut edit = |origin: mtlx::Origin| {
        if let Some(location) = model.location(origin) {
            changes
                .entry(location.uri)
                .or_default()
                .push(TextEdit { range: location.range, new_text: p.new_name.clone() });
        }
    };
    edit(doc.name_origin(id).ok_or_else(|| Failure::failed("no name to rename"))?);
    for (port, attr) in readers(doc, id) {
        match doc.attribute_origin(port, attr) {
            Some(origin) => edit(origin),
            None => {
                return Err(Failure::failed(format!("the reference of '{}' is not written in a file", doc.path(port))));
            }
        }
    }
    Ok(Some(WorkspaceEdit { changes: Some(changes), ..WorkspaceEdit::default() }))
}

/// The model of the buffer's newest text: edits are computed on it only,
/// never on an older model whose offsets the buffer no longer has.
pub fn current(cx: &Context, uri: &Url) -> Result<std::sync::Arc<Model>, Failure> {
    let model = cx.model(uri)?;
    match cx.text(uri) {
        Some((_, version)) if version == model.version => Ok(model),
        _ => Err(Failure::failed("the document has changed since it was last well-formed: fix its XML first")),
    }
}
