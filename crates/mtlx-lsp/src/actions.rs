//! Code actions: quick fixes for the common diagnostics (add a missing
//! type or value, name the output of a multi-output connection, drop an
//! undeclared input, fix a type), as small edits of the text; and the
//! library's graph edits on the selection (complete a node from its
//! definition, flatten a node, group sibling nodes into a nodegraph), which
//! rewrite the document as the command line writes an edited one. A graph
//! edit's result is worked out when the client resolves the action (when
//! it can), not each time the cursor moves.

use crate::extent::extent;
use crate::formatting::replace_all;
use crate::lines::Utf16Lines;
use crate::locate::element_at;
use crate::model::Model;
use crate::rename::current;
use crate::requests::{Context, Failure};
use lsp_types::{
    CodeAction, CodeActionKind, CodeActionOrCommand, CodeActionParams, CodeActionResponse, Diagnostic, NumberOrString,
    Range, TextEdit, Url, WorkspaceEdit,
};
use mtlx::{Definitions, Document, ElementId, ElementKind, Span};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// A graph edit, as carried in an action's `data` until it is resolved.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Eq)]
pub struct GraphEdit {
    /// The document.
    pub uri: Url,
    /// The version the action was offered for.
    pub version: i32,
    /// `complete`, `flatten` or `group`.
    pub edit: String,
    /// The nodes, by path.
    pub nodes: Vec<String>,
}

/// `textDocument/codeAction`.
pub fn code_actions(cx: &Context, p: CodeActionParams) -> Result<Option<CodeActionResponse>, Failure> {
    let uri = p.text_document.uri;
    // Edits are only offered on a model of the newest text.
    let Ok(model) = current(cx, &uri) else { return Ok(Some(Vec::new())) };
    let mut actions: Vec<CodeActionOrCommand> = Vec::new();
    for d in &p.context.diagnostics {
        for (title, edits) in quick_fixes(&model, d) {
            // Two diagnostics of one cause (a node without a type has no
            // matching definition either) offer one fix.
            let offered = |a: &CodeActionOrCommand| matches!(a, CodeActionOrCommand::CodeAction(a) if a.title == title);
            if actions.iter().any(offered) {
                continue;
            }
            actions.push(CodeActionOrCommand::CodeAction(CodeAction {
                title,
                kind: Some(CodeActionKind::QUICKFIX),
                diagnostics: Some(vec![d.clone()]),
                edit: Some(WorkspaceEdit {
                    changes: Some(HashMap::from([(uri.clone(), edits)])),
                    ..WorkspaceEdit::default()
                }),
                ..CodeAction::default()
            }));
        }
    }
    for (title, edit) in graph_edits(&model, p.range) {
        let mut action = CodeAction {
            title,
            kind: Some(CodeActionKind::REFACTOR_REWRITE),
            data: serde_json::to_value(&edit).ok(),
            ..CodeAction::default()
        };
        if !cx.caps.resolve_actions {
            action.edit = Some(apply(&model, &edit).map_err(Failure::failed)?);
        }
        actions.push(CodeActionOrCommand::CodeAction(action));
    }
    Ok(Some(actions))
}

/// `codeAction/resolve`: the edit of a graph edit.
pub fn resolve(cx: &Context, mut action: CodeAction) -> Result<CodeAction, Failure> {
    let Some(data) = action.data.clone() else { return Ok(action) };
    let edit: GraphEdit = serde_json::from_value(data).map_err(|e| Failure::invalid(e.to_string()))?;
    let model = current(cx, &edit.uri)?;
    if model.version != edit.version {
        return Err(Failure::failed("the document has changed since the action was offered"));
    }
    action.edit = Some(apply(&model, &edit).map_err(Failure::failed)?);
    Ok(action)
}

/// The graph edits that fit the selection: the nodes whose start tags are
/// in it, or the node under the cursor.
pub fn graph_edits(model: &Model, range: Range) -> Vec<(String, GraphEdit)> {
    let doc = &model.doc;
    let (start, end) = (model.offset(range.start), model.offset(range.end));
    let mut nodes: Vec<ElementId> = doc
        .all_elements()
        .filter(|&e| doc.kind(e) == ElementKind::Node)
        .filter(|&e| {
            doc.origin(e)
                .is_some_and(|o| Model::is_own(o) && start <= o.span.start as usize && (o.span.end as usize) <= end)
        })
        .collect();
    if nodes.is_empty() {
        let at = element_at(doc, start)
            .map(|e| if doc.kind(e) == ElementKind::Node { e } else { doc.parent(e).unwrap_or(e) });
        nodes.extend(at.filter(|&e| doc.kind(e) == ElementKind::Node));
    }
    let edit = |kind: &str, nodes: &[ElementId]| GraphEdit {
        uri: model.uri.clone(),
        version: model.version,
        edit: kind.to_owned(),
        nodes: nodes.iter().map(|&n| doc.path(n)).collect(),
    };
    let defs = Definitions::of(doc);
    let mut out = Vec::new();
    if let [node] = nodes.as_slice() {
        let name = doc.name(*node);
        if let Some(nd) = defs.nodedef(*node) {
            let missing = defs.active_inputs(nd).iter().any(|i| doc.child(*node, i.element(doc).name()).is_none());
            if missing {
                out.push((format!("Complete '{name}' from its definition"), edit("complete", &nodes)));
            }
        }
        if defs.node_graph_implementation(mtlx::ElementRef::local(*node)).is_some() {
            out.push((format!("Flatten '{name}' into its nodegraph's nodes"), edit("flatten", &nodes)));
        }
    }
    let siblings = nodes.first().is_some_and(|&f| nodes.iter().all(|&n| doc.parent(n) == doc.parent(f)));
    if !nodes.is_empty() && siblings {
        let what =
            if nodes.len() == 1 { format!("'{}'", doc.name(nodes[0])) } else { format!("{} nodes", nodes.len()) };
        out.push((format!("Group {what} into a new nodegraph"), edit("group", &nodes)));
    }
    out
}

/// Carries out a graph edit on a copy of the model's document: the whole
/// text, rewritten.
pub fn apply(model: &Model, edit: &GraphEdit) -> Result<WorkspaceEdit, String> {
    let mut doc = model.doc.clone();
    let nodes: Vec<ElementId> = edit
        .nodes
        .iter()
        .map(|p| doc.find_path(p).ok_or_else(|| format!("no node '{p}' in the document")))
        .collect::<Result<_, _>>()?;
    match (edit.edit.as_str(), nodes.as_slice()) {
        ("complete", [node]) => mtlx::edit::complete_node(&mut doc, *node).map(drop).map_err(|e| e.to_string())?,
        ("flatten", [node]) => mtlx::edit::flatten_node(&mut doc, *node).map(drop).map_err(|e| e.to_string())?,
        ("group", [first, ..]) => {
            let scope = doc.parent(*first).unwrap_or(doc.root());
            let name = doc.unique_child_name(scope, "nodegraph1");
            mtlx::edit::group(&mut doc, &nodes, &name).map(drop).map_err(|e| e.to_string())?
        }
        _ => return Err(format!("no graph edit '{}' of {} nodes", edit.edit, nodes.len())),
    }
    // As the command line writes an edited document: an edit may have
    // changed what an include brought in.
    let text = mtlx::write_string(&doc, &mtlx::WriteOptions::default().with_inline_includes(true));
    let edits: Vec<TextEdit> = replace_all(model, text).into_iter().collect();
    Ok(WorkspaceEdit { changes: Some(HashMap::from([(model.uri.clone(), edits)])), ..WorkspaceEdit::default() })
}

/// The element a diagnostic is about: by the path it carries, else the
/// start tag at its range.
fn subject(model: &Model, d: &Diagnostic) -> Option<ElementId> {
    let doc = &model.doc;
    let by_path =
        d.data.as_ref().and_then(|v| v.get("element")).and_then(|p| p.as_str()).and_then(|p| doc.find_path(p));
    by_path.or_else(|| element_at(doc, model.offset(d.range.start)))
}

/// The quick fixes of one diagnostic: titles and edits.
pub fn quick_fixes(model: &Model, d: &Diagnostic) -> Vec<(String, Vec<TextEdit>)> {
    let Some(NumberOrString::String(code)) = &d.code else { return Vec::new() };
    let Some(id) = subject(model, d) else { return Vec::new() };
    let doc = &model.doc;
    let defs = Definitions::of(doc);
    // The definition validation compared the node with: a rough match
    // too, since the node's own mistakes may keep it from matching exactly.
    let nodedef_of = |node: ElementId| defs.nodedef_match(mtlx::ElementRef::local(node), "", true).map(|m| m.nodedef);
    let declaration = || {
        let owner = doc.parent(id)?;
        defs.active_input(nodedef_of(owner)?, doc.name(id))
    };
    let mut fixes = Vec::new();
    match code.as_str() {
        // UndeclaredInput
        "MTLX-E203" => {
            if let Some(edit) = removal(model, id) {
                fixes.push((format!("Remove the undeclared input '{}'", doc.name(id)), vec![edit]));
            }
        }
        // InputTypeMismatch
        "MTLX-E204" => {
            if let Some(ty) = declaration().and_then(|decl| decl.element(doc).type_name()) {
                fixes.extend(
                    set_attribute(model, id, "type", ty).map(|e| (format!("Change the type to '{ty}'"), vec![e])),
                );
            }
        }
        // NodeTypeMismatch, NoMatchingDefinition, MissingType: the types
        // the category's definitions come in.
        "MTLX-E206" | "MTLX-E202" | "MTLX-E207" => {
            let mut types: Vec<&str> = match (code.as_str(), nodedef_of(id)) {
                ("MTLX-E206", Some(nd)) => vec![defs.nodedef_type(nd)],
                _ => defs.nodedefs_for(doc.category(id)).map(|nd| defs.nodedef_type(nd)).collect(),
            };
            types.dedup();
            for ty in types.into_iter().take(12) {
                let verb = if doc.has_attribute(id, "type") { "Change the type to" } else { "Add the type" };
                fixes.extend(set_attribute(model, id, "type", ty).map(|e| (format!("{verb} '{ty}'"), vec![e])));
            }
        }
        // UnboundInput
        "MTLX-E109" => {
            if let Some(value) = declaration().and_then(|decl| decl.element(doc).attribute("value")) {
                fixes.extend(
                    set_attribute(model, id, "value", value)
                        .map(|e| (format!("Set the definition's default value '{value}'"), vec![e])),
                );
            }
        }
        // MissingOutputName: each output of what the port connects to.
        "MTLX-E104" => {
            for name in upstream_outputs(doc, id) {
                fixes.extend(
                    set_attribute(model, id, "output", &name).map(|e| (format!("Connect to output '{name}'"), vec![e])),
                );
            }
        }
        _ => {}
    }
    fixes
}

/// The output names of the node or nodegraph a port's `nodename` or
/// `nodegraph` names (as the connections module resolves it).
fn upstream_outputs(doc: &Document, port: ElementId) -> Vec<String> {
    use mtlx::connections::{Source, connection};
    let defs = Definitions::of(doc);
    let node = match connection(doc, port) {
        Ok(Some(c)) => match c.source {
            Source::Node { node, .. } => Some(node),
            Source::GraphOutput { graph, .. } => {
                return doc.children_of_kind(graph, ElementKind::Output).map(|o| doc.name(o).to_owned()).collect();
            }
            _ => None,
        },
        _ => None,
    };
    let Some(node) = node else { return Vec::new() };
    match defs.nodedef(node) {
        Some(nd) => defs.active_outputs(nd).into_iter().map(|o| o.element(doc).name().to_owned()).collect(),
        None => doc.children_of_kind(node, ElementKind::Output).map(|o| doc.name(o).to_owned()).collect(),
    }
}

/// An edit giving attribute `name` of `id` the value `value`: its value
/// replaced when it is written, else the attribute added after the others.
fn set_attribute(model: &Model, id: ElementId, name: &str, value: &str) -> Option<TextEdit> {
    let doc = &model.doc;
    let escaped = value.replace('&', "&amp;").replace('"', "&quot;").replace('<', "&lt;");
    if let Some(origin) = doc.attribute_origin(id, name).filter(|o| Model::is_own(*o)) {
        return Some(TextEdit { range: model.range(origin), new_text: escaped });
    }
    // After the last attribute: before the tag's `/>` or `>` and the
    // blanks before it.
    let tag = doc.origin(id).filter(|o| Model::is_own(*o))?.span.range();
    let bytes = model.text().get(tag.clone())?;
    let mut at = bytes.len() - if bytes.ends_with(b"/>") { 2 } else { 1 };
    while at > 0 && bytes[at - 1].is_ascii_whitespace() {
        at -= 1;
    }
    let at = tag.start + at;
    let position = model.position(at);
    Some(TextEdit { range: Range { start: position, end: position }, new_text: format!(" {name}=\"{escaped}\"") })
}

/// An edit removing element `id`, with its line when it stands alone on it.
fn removal(model: &Model, id: ElementId) -> Option<TextEdit> {
    let span: Span = extent(&model.doc, id)?;
    if !Model::is_own(model.doc.origin(id)?) {
        return None;
    }
    let text = model.text();
    let (mut start, mut end) = (span.start as usize, span.end as usize);
    let line_start = text[..start].iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1);
    let line_end = text[end..].iter().position(|&b| b == b'\n').map_or(text.len(), |p| end + p + 1);
    let blank = |bytes: &[u8]| bytes.iter().all(|b| b.is_ascii_whitespace());
    if blank(&text[line_start..start]) && blank(&text[end..line_end]) {
        (start, end) = (line_start, line_end);
    }
    Some(TextEdit { range: model.lines(0).range(text, start, end), new_text: String::new() })
}
