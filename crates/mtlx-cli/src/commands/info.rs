//! `mtlx info`: what a document holds.

use crate::args::{InfoArgs, TextOrJson};
use crate::common::{CliResult, Outcome};
use crate::output::{print, print_json};
use mtlx::{Document, ElementKind};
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
    json!({
        "file": doc.source_path().map(|p| p.display().to_string()),
        "version": doc.version(),
        "counts": counts,
        "elements": elements,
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
    out
}
