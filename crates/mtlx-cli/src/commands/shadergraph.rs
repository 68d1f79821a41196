//! `mtlx shadergraph`: the graph a shader generator sees of one element.

use crate::args::{ShadergraphArgs, TextOrJson};
use crate::common::{CliError, CliResult, Outcome};
use crate::output::{print, print_json};
use mtlx::shadergraph::{ShaderGraph, renderable_elements, shader_graph};
use std::fmt::Write;

pub fn run(args: ShadergraphArgs) -> CliResult {
    let doc = args.read.read_with_library(&args.file)?;
    let elements = match &args.element {
        Some(path) => {
            vec![crate::common::locate(&doc, path, &[])?]
        }
        None => renderable_elements(&doc),
    };
    let mut graphs = Vec::with_capacity(elements.len());
    for element in elements {
        graphs.push(shader_graph(&doc, element).map_err(|e| CliError::Refused(e.to_string()))?);
    }
    match (args.format, args.element.is_some()) {
        (TextOrJson::Json, true) => print_json(&serde_json::to_value(&graphs[0]).map_err(std::io::Error::other)?)?,
        (TextOrJson::Json, false) => print_json(&serde_json::to_value(&graphs).map_err(std::io::Error::other)?)?,
        (TextOrJson::Text, _) => print(&graphs.iter().map(render_text).collect::<Vec<_>>().join("\n"))?,
    }
    Ok(Outcome::Done)
}

/// One block per node, upstream first: its inputs with what feeds them,
/// public ones marked; then the public inputs and the roots.
fn render_text(graph: &ShaderGraph) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "shader graph of {}: {} nodes", graph.element, graph.nodes.len());
    for node in &graph.nodes {
        let _ =
            writeln!(out, "\n{} ({}, {})", node.name, node.category, node.nodedef.as_deref().unwrap_or("no nodedef"));
        for input in &node.inputs {
            let binding = match (&input.connection, &input.value) {
                (Some(c), _) => format!("<- {}.{}", c.node_name, c.output),
                (None, Some(v)) => format!("= {v}"),
                (None, None) => "= (none)".to_owned(),
            };
            let public = if input.public { "  [public]" } else { "" };
            let path = input.path.as_deref().map(|p| format!("  ({p})")).unwrap_or_default();
            let _ = writeln!(out, "  {}: {} {binding}{public}{path}", input.name, input.type_name);
        }
        for output in &node.outputs {
            let _ = writeln!(out, "  -> {}: {}", output.name, output.type_name);
        }
    }
    let _ = writeln!(out, "\npublic inputs ({}):", graph.public_inputs.len());
    for p in &graph.public_inputs {
        let _ = writeln!(out, "  {} ({}: {})", p.path, p.name, p.type_name);
    }
    let _ = writeln!(out, "\noutputs:");
    for o in &graph.outputs {
        let from = o.connection.as_ref().map(|c| format!("{}.{}", c.node_name, c.output)).unwrap_or_default();
        let _ = writeln!(out, "  {} ({}): {} <- {from}", o.path, o.name, o.type_name);
    }
    out
}
