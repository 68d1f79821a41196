//! `mtlx info`: what a document holds.

use crate::args::{InfoArgs, TextOrJson};
use crate::common::{CliResult, Outcome};
use crate::output::{print, print_json};
use mtlx::Document;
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

/// The library's [`mtlx::Summary`], with paths, as `mtlx info` shows it.
fn summarise(doc: &Document) -> Value {
    let summary = doc.summary();
    let path = |e| json!(doc.path(e));
    let elements: Vec<Value> = doc
        .all_elements()
        .map(|e| json!([doc.path(e), doc.category(e), doc.attribute(e, "type").unwrap_or("")]))
        .collect();
    let nodedefs: serde_json::Map<String, Value> = summary
        .nodes
        .iter()
        .map(|&(node, nd)| (doc.path(node), nd.and_then(|nd| nd.get(doc)).map_or(Value::Null, |nd| json!(nd.name()))))
        .collect();
    let nodegraphs: Vec<Value> = summary
        .nodegraphs
        .iter()
        .map(|g| {
            json!({
                "path": doc.path(g.graph),
                "kind": if g.functional { "functional" } else { "compound" },
                "nodedef": g.nodedef.and_then(|nd| nd.get(doc)).map(|nd| nd.name()),
            })
        })
        .collect();
    json!({
        "file": doc.source_path().map(|p| p.display().to_string()),
        "version": doc.version(),
        "counts": summary.counts,
        "materials": summary.materials.iter().map(|&m| path(m)).collect::<Vec<_>>(),
        "nodegraphs": nodegraphs,
        "undefined_nodes": summary.undefined_nodes().map(path).collect::<Vec<_>>(),
        "graph_implemented_nodes": summary.graph_implemented_nodes.iter().map(|&n| path(n)).collect::<Vec<_>>(),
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
