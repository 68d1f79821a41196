//! `mtlx info`: what a document holds.

use crate::args::{InfoArgs, TextOrJson};
use crate::common::{CliResult, Outcome};
use crate::output::{print, print_json};
use mtlx::{ElementRef, Definitions, Document, ElementKind};
use serde_json::{Value, json};

pub fn run(args: InfoArgs) -> CliResult {
    let doc = args.read.read_with_library(&args.file)?;
    let report = summarise(&doc);
    match args.format {
        TextOrJson::Json => print_json(&report)?,
        TextOrJson::Text => print(&render_text(&report))?,
    }
    Ok(Outcome::Done)
}

fn summarise(doc: &Document) -> Value {
    let elements: Vec<Value> = doc
        .all_elements()
        .map(|e| json!([doc.path(e), doc.category(e), doc.attribute(e, "type").unwrap_or("")]))
        .collect();
    let mut counts = serde_json::Map::new();
    for e in doc.all_elements() {
        let key = match doc.kind(e) {
            ElementKind::Node => "node",
            _ => doc.category(e),
        };
        let n = counts.get(key).and_then(Value::as_u64).unwrap_or(0);
        counts.insert(key.to_owned(), json!(n + 1));
    }
    let defs = Definitions::of(doc);
    let mut nodedefs = serde_json::Map::new();
    let mut graph_implemented = Vec::new();
    let mut undefined = Vec::new();
    let mut materials = Vec::new();
    for e in doc.all_elements().filter(|&e| doc.kind(e) == ElementKind::Node) {
        let path = doc.path(e);
        let nd = defs.nodedef(e);
        nodedefs.insert(path.clone(), nd.map_or(Value::Null, |nd| json!(nd.element(doc).name())));
        match nd {
            None => undefined.push(json!(path)),
            Some(nd) => {
                if defs.implementation(nd, "").is_some_and(|i| i.element(doc).kind() == ElementKind::NodeGraph) {
                    graph_implemented.push(json!(path));
                }
            }
        }
        if doc.attribute(e, "type") == Some("material") {
            materials.push(json!(doc.path(e)));
        }
    }
    let mut nodegraphs = Vec::new();
    for g in doc.all_elements().filter(|&e| doc.kind(e) == ElementKind::NodeGraph) {
        let functional = defs.is_functional(ElementRef::local(g));
        nodegraphs.push(json!({
            "path": doc.path(g),
            "kind": if functional { "functional" } else { "compound" },
            "nodedef": defs.nodegraph_nodedef(ElementRef::local(g)).map(|nd| nd.element(doc).name()),
        }));
    }
    json!({
        "file": doc.source_path().map(|p| p.display().to_string()),
        "version": doc.version(),
        "counts": counts,
        "materials": materials,
        "nodegraphs": nodegraphs,
        "undefined_nodes": undefined,
        "graph_implemented_nodes": graph_implemented,
        "elements": elements,
        "nodedefs": nodedefs,
    })
}

fn render_text(report: &Value) -> String {
    let mut out = String::new();
    out.push_str(&format!("version: {}\n", report["version"].as_str().unwrap_or("?")));
    if let Some(counts) = report["counts"].as_object() {
        out.push_str("elements:\n");
        for (k, v) in counts {
            out.push_str(&format!("  {k}: {v}\n"));
        }
    }
    let list = |out: &mut String, title: &str, items: &Value| {
        let items = items.as_array().map(Vec::as_slice).unwrap_or(&[]);
        out.push_str(&format!("{title}: {}\n", items.len()));
        for item in items {
            match item {
                Value::String(s) => out.push_str(&format!("  {s}\n")),
                other => out.push_str(&format!(
                    "  {} ({}{})\n",
                    other["path"].as_str().unwrap_or(""),
                    other["kind"].as_str().unwrap_or(""),
                    other["nodedef"].as_str().map(|n| format!(", implements {n}")).unwrap_or_default()
                )),
            }
        }
    };
    list(&mut out, "materials", &report["materials"]);
    list(&mut out, "nodegraphs", &report["nodegraphs"]);
    list(&mut out, "nodes implemented by a nodegraph", &report["graph_implemented_nodes"]);
    list(&mut out, "nodes with no matching definition", &report["undefined_nodes"]);
    out
}
