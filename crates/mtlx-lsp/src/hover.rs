//! Hover: on a node, its nodedef (name, version, node group, `doc` text,
//! inputs with types and defaults, outputs); on an input, its type,
//! default, `uniform`, and what it connects to or holds; on a `nodename`,
//! `nodegraph`, `output`, `interfacename` or `nodedef` value, what it names.

use crate::definition::{nodedef_of, referenced};
use crate::locate::{Part, spot_at};
use crate::model::Model;
use crate::requests::{Context, Failure};
use lsp_types::{Hover, HoverContents, HoverParams, MarkupContent, MarkupKind};
use mtlx::connections::{Source, connection};
use mtlx::{Definitions, Document, ElementId, ElementKind, ElementRef};
use std::fmt::Write;

/// `textDocument/hover`.
pub fn hover(cx: &Context, p: HoverParams) -> Result<Option<Hover>, Failure> {
    let at = p.text_document_position_params;
    let model = cx.model(&at.text_document.uri)?;
    let Some(spot) = spot_at(&model, model.offset(at.position)) else { return Ok(None) };
    let text = match &spot.part {
        Part::Attribute(attr) => match referenced(&model, spot.element, attr) {
            Some(target) => {
                Some(format!("`{attr}` names {}\n\n{}", what(&model.doc, target), describe(&model, target)))
            }
            None => attribute_note(&model, spot.element, attr),
        },
        _ => Some(describe(&model, ElementRef::local(spot.element))),
    };
    let range = spot_range(&model, &spot);
    Ok(text.filter(|t| !t.is_empty()).map(|value| Hover {
        contents: HoverContents::Markup(MarkupContent { kind: MarkupKind::Markdown, value }),
        range,
    }))
}

fn spot_range(model: &Model, spot: &crate::locate::Spot) -> Option<lsp_types::Range> {
    let doc = &model.doc;
    let origin = match &spot.part {
        Part::Name => doc.name_origin(spot.element),
        Part::Attribute(a) => doc.attribute_origin(spot.element, a),
        _ => doc.origin(spot.element),
    }?;
    Some(model.range(origin))
}

/// A broken binding says why; other attributes say nothing.
fn attribute_note(model: &Model, element: ElementId, attr: &str) -> Option<String> {
    if !matches!(attr, "nodename" | "nodegraph" | "output" | "interfacename") {
        return None;
    }
    match connection(&model.doc, element) {
        Err(broken) => Some(format!("`{attr}`: {broken}")),
        _ => None,
    }
}

/// "node `g/n` (add, float)", for a line that names an element.
fn what(doc: &Document, target: ElementRef) -> String {
    let e = target.element(doc);
    let place = if target.in_library { " in the data library" } else { "" };
    match e.type_name() {
        Some(t) => format!("{} `{}` ({t}){place}", e.category(), e.path()),
        None => format!("{} `{}`{place}", e.category(), e.path()),
    }
}

/// The Markdown text for an element.
pub fn describe(model: &Model, target: ElementRef) -> String {
    let doc = &model.doc;
    let defs = Definitions::of(doc);
    let e = target.element(doc);
    let mut out = String::new();
    match e.kind() {
        ElementKind::Node => {
            let _ = writeln!(out, "**{}** `{}` : `{}`", e.category(), e.path(), e.type_name().unwrap_or(""));
            let nodedef = if target.in_library { None } else { nodedef_of(doc, target.id) };
            match nodedef {
                Some(nd) => {
                    out.push('\n');
                    out.push_str(&nodedef_text(doc, nd));
                }
                None => out.push_str("\nno matching definition\n"),
            }
        }
        ElementKind::NodeDef => out.push_str(&nodedef_text(doc, target)),
        ElementKind::NodeGraph => {
            let _ = writeln!(out, "**nodegraph** `{}`", e.path());
            if let Some(nd) = defs.nodegraph_nodedef(target) {
                let _ = writeln!(out, "\nimplements `{}`", nd.element(doc).name());
            }
            ports_table(&mut out, target.doc(doc), target.id);
        }
        ElementKind::Input | ElementKind::Output | ElementKind::Token => port_text(model, target, &mut out),
        _ => {
            let _ = writeln!(out, "**{}** `{}`", e.category(), e.path());
        }
    }
    out
}

fn nodedef_text(doc: &Document, nodedef: ElementRef) -> String {
    let d = nodedef.element(doc);
    let mut out = format!("nodedef **{}**", d.name());
    for (label, attr) in [("version", "version"), ("nodegroup", "nodegroup")] {
        if let Some(v) = d.nonempty(attr) {
            let _ = write!(out, ", {label} `{v}`");
        }
    }
    if d.attribute("isdefaultversion") == Some("true") {
        out.push_str(" (default version)");
    }
    out.push('\n');
    if let Some(text) = d.nonempty("doc") {
        let _ = writeln!(out, "\n{text}");
    }
    let defs = Definitions::of(doc);
    let inputs = defs.active_inputs(nodedef);
    if !inputs.is_empty() {
        out.push_str("\n| input | type | default |\n|---|---|---|\n");
        for i in inputs {
            let i = i.element(doc);
            let default = i
                .attribute("value")
                .map(|v| format!("`{v}`"))
                .or_else(|| i.nonempty("defaultgeomprop").map(|g| format!("geomprop `{g}`")));
            let uniform = if i.attribute("uniform") == Some("true") { " (uniform)" } else { "" };
            let _ = writeln!(
                out,
                "| {}{uniform} | `{}` | {} |",
                i.name(),
                i.type_name().unwrap_or(""),
                default.unwrap_or_default()
            );
        }
    }
    let outputs: Vec<String> = defs
        .active_outputs(nodedef)
        .into_iter()
        .map(|o| format!("`{}` : `{}`", o.element(doc).name(), o.element(doc).type_name().unwrap_or("")))
        .collect();
    if !outputs.is_empty() {
        let _ = writeln!(out, "\noutputs: {}", outputs.join(", "));
    }
    out
}

fn ports_table(out: &mut String, doc: &Document, graph: ElementId) {
    for kind in [ElementKind::Input, ElementKind::Output] {
        let ports: Vec<String> = doc
            .children_of_kind(graph, kind)
            .map(|p| format!("`{}` : `{}`", doc.name(p), doc.attribute(p, "type").unwrap_or("")))
            .collect();
        if !ports.is_empty() {
            let label = if kind == ElementKind::Input { "inputs" } else { "outputs" };
            let _ = writeln!(out, "\n{label}: {}", ports.join(", "));
        }
    }
}

/// An input, output or token: its type, its declaration's default, whether
/// it is uniform, and what it connects to or holds.
fn port_text(model: &Model, target: ElementRef, out: &mut String) {
    let doc = &model.doc;
    let defs = Definitions::of(doc);
    let e = target.element(doc);
    let _ = writeln!(out, "**{}** `{}` : `{}`", e.category(), e.path(), e.type_name().unwrap_or(""));
    let owner = e.parent().map(|o| o.id());
    let declaration = owner.filter(|_| !target.in_library).and_then(|o| match doc.kind(o) {
        ElementKind::Node => nodedef_of(doc, o).and_then(|nd| match e.kind() {
            ElementKind::Output => defs.active_output(nd, e.name()),
            _ => defs.active_input(nd, e.name()),
        }),
        _ => None,
    });
    if let Some(decl) = declaration {
        let d = decl.element(doc);
        if let Some(v) = d.attribute("value") {
            let _ = writeln!(out, "\ndefault `{v}` (from `{}`)", d.parent().map_or("", |p| p.name()));
        }
        if let Some(values) = d.nonempty("enum") {
            let _ = writeln!(out, "\none of: {values}");
        }
    }
    let uniform = e.attribute("uniform").or_else(|| declaration.and_then(|d| d.element(doc).attribute("uniform")));
    if uniform == Some("true") {
        out.push_str("\nuniform\n");
    }
    if target.in_library {
        if let Some(v) = e.attribute("value") {
            let _ = writeln!(out, "\ndefault `{v}`");
        }
        return;
    }
    match connection(doc, target.id) {
        Ok(Some(c)) => {
            let from = match c.source {
                Source::Node { node, .. } => format!("node `{}`", doc.path(node)),
                Source::GraphOutput { output, .. } => format!("nodegraph output `{}`", doc.path(output)),
                Source::Interface { input, .. } => format!("interface input `{}`", input.element(doc).path()),
                Source::DocumentOutput { output } => format!("output `{}`", doc.path(output)),
            };
            let output = c.output_name.map(|o| format!(" (output `{o}`)")).unwrap_or_default();
            let _ = writeln!(out, "\nconnected to {from}{output}");
        }
        Ok(None) => {
            if let Some(v) = e.attribute("value") {
                let _ = writeln!(out, "\nvalue `{v}`");
            }
        }
        Err(broken) => {
            let _ = writeln!(out, "\nbroken connection: {broken}");
        }
    }
}
