//! Completion, from the text being typed ([`crate::context`]) and the last
//! good model: element tags valid in the scope (node categories with
//! definitions, with their types), the inputs a node's nodedef declares
//! (type and default filled in), `type` values, `nodename` candidates of a
//! matching type in the port's scope, `interfacename` candidates of the
//! enclosing graph, output names of multi-output nodes and graphs,
//! `nodedef` names for the node's category, and `enum` values.

use crate::context::{At, CursorContext, context_at};
use crate::lines::LineIndex;
use crate::lines::Utf16Lines;
use crate::model::Model;
use crate::requests::{Context, Failure};
use lsp_types::{
    CompletionItem, CompletionItemKind, CompletionParams, CompletionResponse, CompletionTextEdit, Documentation,
    InsertTextFormat, Range, TextEdit,
};
use mtlx::connections::{self, Source};
use mtlx::types::{StandardType, can_connect};
use mtlx::{Definitions, Document, ElementId, ElementKind, ElementRef};
use std::collections::BTreeMap;

/// `textDocument/completion`.
pub fn complete(cx: &Context, p: CompletionParams) -> Result<Option<CompletionResponse>, Failure> {
    let at = p.text_document_position;
    let uri = &at.text_document.uri;
    let Some((text, _)) = cx.text(uri) else { return Ok(None) };
    let model = cx.model(uri)?;
    let lines = LineIndex::new(text.as_bytes());
    let cursor = lines.offset(text.as_bytes(), at.position);
    let context = context_at(&text, cursor);
    let replace = |start: usize| Range { start: lines.position(text.as_bytes(), start), end: at.position };
    let items = items(&model, &context, cx.caps.snippets, replace);
    Ok(Some(CompletionResponse::Array(items)))
}

/// The completion items for a cursor context; `replace` gives the range
/// from a byte offset to the cursor.
pub fn items(
    model: &Model,
    context: &CursorContext,
    snippets: bool,
    replace: impl Fn(usize) -> Range,
) -> Vec<CompletionItem> {
    let doc = &model.doc;
    let parent = context.parent_path().and_then(|p| if p.is_empty() { Some(doc.root()) } else { doc.find_path(&p) });
    match &context.at {
        At::TagName { start, .. } => match parent {
            Some(scope) => tags(doc, scope, snippets, replace(*start)),
            None => Vec::new(),
        },
        At::Value { tag, attribute, start, .. } => {
            let range = replace(*start);
            let values = values(doc, parent, context, tag, attribute);
            values
                .into_iter()
                .map(|(label, detail)| CompletionItem {
                    label: label.clone(),
                    kind: Some(CompletionItemKind::VALUE),
                    detail,
                    text_edit: Some(CompletionTextEdit::Edit(TextEdit { range, new_text: label })),
                    ..CompletionItem::default()
                })
                .collect()
        }
        At::Content | At::AttributeName { .. } => Vec::new(),
    }
}

/// Node categories with definitions, each with the types it comes in, from
/// the library and the document.
fn categories(doc: &Document) -> BTreeMap<String, Vec<String>> {
    let mut out: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let defs = Definitions::of(doc);
    let sources = [(doc.library(), true), (Some(doc), false)];
    for (source, in_library) in sources {
        let Some(d) = source else { continue };
        for nd in d.children_of_kind(d.root(), ElementKind::NodeDef) {
            let Some(category) = d.attribute(nd, "node").filter(|c| !c.is_empty()) else { continue };
            let r = ElementRef { in_library, id: nd };
            let ty = defs.nodedef_type(r).to_owned();
            let types = out.entry(category.to_owned()).or_default();
            if !types.contains(&ty) {
                types.push(ty);
            }
        }
    }
    out
}

/// The tags that can be written in `scope`.
fn tags(doc: &Document, scope: ElementId, snippets: bool, range: Range) -> Vec<CompletionItem> {
    let mut items = Vec::new();
    let plain = |label: &str, detail: &str| CompletionItem {
        label: label.to_owned(),
        kind: Some(CompletionItemKind::KEYWORD),
        detail: Some(detail.to_owned()),
        text_edit: Some(CompletionTextEdit::Edit(TextEdit { range, new_text: label.to_owned() })),
        ..CompletionItem::default()
    };
    match doc.kind(scope) {
        ElementKind::Document | ElementKind::NodeGraph => {
            let structural: &[(&str, &str)] = if doc.kind(scope) == ElementKind::Document {
                &[("nodegraph", "a graph of nodes"), ("output", "a document output"), ("nodedef", "a node definition")]
            } else {
                &[("input", "an interface input"), ("output", "a graph output")]
            };
            items.extend(structural.iter().map(|(l, d)| plain(l, d)));
            for (category, types) in categories(doc) {
                let name = doc.unique_child_name(scope, &format!("{category}1"));
                let (new_text, format) = if snippets {
                    let choice = types.join(",").replace('|', "\\|");
                    (
                        format!("{category} name=\"${{1:{name}}}\" type=\"${{2|{choice}|}}\">\n  $0\n</{category}>"),
                        InsertTextFormat::SNIPPET,
                    )
                } else {
                    (category.clone(), InsertTextFormat::PLAIN_TEXT)
                };
                items.push(CompletionItem {
                    label: category.clone(),
                    kind: Some(CompletionItemKind::FUNCTION),
                    detail: Some(format!("node: {}", types.join(", "))),
                    insert_text_format: Some(format),
                    text_edit: Some(CompletionTextEdit::Edit(TextEdit { range, new_text })),
                    ..CompletionItem::default()
                });
            }
        }
        ElementKind::Node => {
            let defs = Definitions::of(doc);
            if let Some(nd) = crate::definition::nodedef_of(doc, scope) {
                for decl in defs.active_inputs(nd) {
                    let d = decl.element(doc);
                    if doc.child(scope, d.name()).is_some() {
                        continue;
                    }
                    let ty = d.type_name().unwrap_or("");
                    let value = d.attribute("value").map(|v| format!(" value=\"{v}\"")).unwrap_or_default();
                    let new_text = format!("input name=\"{}\" type=\"{ty}\"{value} />", d.name());
                    items.push(CompletionItem {
                        label: format!("input {}", d.name()),
                        kind: Some(CompletionItemKind::FIELD),
                        detail: Some(format!(
                            "{ty}{}",
                            d.attribute("value").map(|v| format!(" = {v}")).unwrap_or_default()
                        )),
                        documentation: d.nonempty("doc").map(|t| Documentation::String(t.to_owned())),
                        filter_text: Some(format!("input {}", d.name())),
                        text_edit: Some(CompletionTextEdit::Edit(TextEdit { range, new_text })),
                        ..CompletionItem::default()
                    });
                }
            }
            items.extend([plain("input", "a node input"), plain("output", "a node output"), plain("token", "a token")]);
        }
        ElementKind::NodeDef => {
            items.extend([
                plain("input", "a declared input"),
                plain("output", "a declared output"),
                plain("token", "a token"),
            ]);
        }
        _ => {}
    }
    items
}

/// The port element being written: in the model, when it is there by path.
fn port_element(doc: &Document, parent: Option<ElementId>, context: &CursorContext) -> Option<ElementId> {
    doc.child(parent?, context.attr("name")?)
}

/// The declaration of an input being written on a node: its nodedef's.
/// For a node being typed, not yet in the model, its category's first
/// definition of the type written on it.
fn declaration(doc: &Document, owner: Option<ElementId>, context: &CursorContext, name: &str) -> Option<ElementRef> {
    let defs = Definitions::of(doc);
    let nodedef = match owner {
        Some(owner) if doc.kind(owner) == ElementKind::Node => {
            // A rough match too: the node's own mistakes may keep it from matching exactly.
            defs.nodedef_match(ElementRef::local(owner), "", true)?.nodedef
        }
        Some(_) => return None,
        None => {
            let open = context.parents.last()?;
            let ty = open.type_name.as_deref();
            defs.nodedefs_for(&open.category).find(|&nd| ty.is_none_or(|t| defs.nodedef_type(nd) == t))?
        }
    };
    defs.active_input(nodedef, name)
}

/// The port's type: written on it, or its declaration's.
fn port_type(doc: &Document, parent: Option<ElementId>, context: &CursorContext) -> Option<String> {
    if let Some(t) = context.attr("type").filter(|t| !t.is_empty()) {
        return Some(t.to_owned());
    }
    let decl = declaration(doc, parent, context, context.attr("name")?)?;
    decl.element(doc).type_name().map(str::to_owned)
}

/// Where a port written in `parent` looks up its `nodename`: the scope the
/// connections module gives a port of the model, or the one it gives a port
/// of that tag not yet in the model.
fn port_scope(doc: &Document, parent: ElementId, tag: &str, port: Option<ElementId>) -> Option<ElementId> {
    match port {
        Some(port) => connections::port_scope(doc, port),
        None => connections::scope_in(doc, parent, port_kind(tag)),
    }
}

/// The kind of port a tag makes: an `<output>` or, for any other, an input.
fn port_kind(tag: &str) -> ElementKind {
    if tag == "output" { ElementKind::Output } else { ElementKind::Input }
}

/// Values for attribute `attribute` of a `tag` being written in `parent`,
/// each with a detail.
fn values(
    doc: &Document,
    parent: Option<ElementId>,
    context: &CursorContext,
    tag: &str,
    attribute: &str,
) -> Vec<(String, Option<String>)> {
    let defs = Definitions::of(doc);
    let port = port_element(doc, parent, context);
    let wanted = port_type(doc, parent, context);
    let fits = |ty: &str| wanted.as_deref().is_none_or(|w| ty == "multioutput" || can_connect(ty, w));
    match attribute {
        "type" => {
            let mut names: Vec<String> = StandardType::ALL.iter().map(|t| t.name().to_owned()).collect();
            for d in [doc.library(), Some(doc)].into_iter().flatten() {
                names.extend(d.children_of_kind(d.root(), ElementKind::TypeDef).map(|t| d.name(t).to_owned()));
            }
            names.push("multioutput".into());
            names.sort();
            names.dedup();
            names.into_iter().map(|n| (n, None)).collect()
        }
        "nodename" => {
            let Some(scope) = parent.and_then(|p| port_scope(doc, p, tag, port)) else { return Vec::new() };
            let own_node = parent.filter(|&p| doc.kind(p) == ElementKind::Node);
            doc.children_of_kind(scope, ElementKind::Node)
                .filter(|&n| Some(n) != own_node)
                .filter(|&n| fits(doc.attribute(n, "type").unwrap_or("")))
                .map(|n| {
                    (
                        doc.name(n).to_owned(),
                        Some(format!("{} : {}", doc.category(n), doc.attribute(n, "type").unwrap_or(""))),
                    )
                })
                .collect()
        }
        "nodegraph" => {
            let Some(scope) = parent.and_then(|p| port_scope(doc, p, tag, port)) else { return Vec::new() };
            doc.children_of_kind(scope, ElementKind::NodeGraph)
                .filter(|&g| {
                    doc.children_of_kind(g, ElementKind::Output).any(|o| fits(doc.attribute(o, "type").unwrap_or("")))
                })
                .map(|g| (doc.name(g).to_owned(), Some("nodegraph".to_owned())))
                .collect()
        }
        "interfacename" => {
            let Some(parent) = parent else { return Vec::new() };
            let graph = doc.enclosing_graph(parent);
            if doc.kind(graph) != ElementKind::NodeGraph {
                return Vec::new();
            }
            let inputs: Vec<ElementRef> = match defs.nodegraph_nodedef(ElementRef::local(graph)) {
                Some(nd) => defs.active_inputs(nd),
                None => doc.children_of_kind(graph, ElementKind::Input).map(ElementRef::local).collect(),
            };
            inputs
                .into_iter()
                .map(|i| i.element(doc))
                .filter(|i| fits(i.type_name().unwrap_or("")))
                .map(|i| (i.name().to_owned(), i.type_name().map(str::to_owned)))
                .collect()
        }
        "output" => {
            let Some(parent) = parent else { return Vec::new() };
            // What the port's node or graph is, as the connections module
            // resolves it from what is written so far (the output being
            // completed left out).
            let binding = connections::PortBinding {
                nodename: context.attr("nodename").filter(|n| !n.is_empty()),
                nodegraph: context.attr("nodegraph").filter(|g| !g.is_empty()),
                ..Default::default()
            };
            let kind = port.map_or_else(|| port_kind(tag), |p| doc.kind(p));
            let source = connections::written_connection(doc, parent, kind, binding).ok().flatten().map(|c| c.source);
            let outputs: Vec<ElementRef> = match source {
                Some(Source::Node { node, .. }) => match defs.nodedef(node) {
                    Some(nd) => defs.active_outputs(nd),
                    None => doc.children_of_kind(node, ElementKind::Output).map(ElementRef::local).collect(),
                },
                Some(Source::GraphOutput { graph, .. }) => {
                    doc.children_of_kind(graph, ElementKind::Output).map(ElementRef::local).collect()
                }
                _ if binding.nodename.is_some() || binding.nodegraph.is_some() => Vec::new(),
                _ => doc.children_of_kind(doc.root(), ElementKind::Output).map(ElementRef::local).collect(),
            };
            outputs
                .into_iter()
                .map(|o| o.element(doc))
                .filter(|o| fits(o.type_name().unwrap_or("")))
                .map(|o| (o.name().to_owned(), o.type_name().map(str::to_owned)))
                .collect()
        }
        "nodedef" => {
            // The tag of a node is its category.
            let category = tag;
            defs.nodedefs_for(category)
                .map(|nd| {
                    let name = nd.element(doc).name().to_owned();
                    (name, Some(defs.nodedef_type(nd).to_owned()))
                })
                .collect()
        }
        "value" => {
            let decl = context.attr("name").and_then(|n| declaration(doc, parent, context, n));
            if let Some(list) = decl.and_then(|d| d.element(doc).nonempty("enum")) {
                return list.split(',').map(|v| (v.trim().to_owned(), Some("enum".to_owned()))).collect();
            }
            if wanted.as_deref() == Some("boolean") {
                return vec![("true".into(), None), ("false".into(), None)];
            }
            Vec::new()
        }
        _ => Vec::new(),
    }
}
