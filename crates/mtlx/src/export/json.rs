//! The diagram model as JSON: `{"roots": [PATH...], "clusters": [{"path",
//! "parent", "functional"}], "nodes": [{"id", "path", "kind", "category",
//! "type", "cluster", "root", "inputs": [{"name", "type", "value",
//! "binding"}]}], "edges": [{"from", "to", "input", "kind"}], "errors":
//! [TEXT...]}`. Nodes and edges are named by path, clusters by path, `id`
//! is the Mermaid identifier.

use super::mermaid;
use super::model::Diagram;
use serde_json::{Value, json};

/// The JSON value of `diagram`.
pub fn to_value(diagram: &Diagram) -> Value {
    let ids = mermaid::identifiers(diagram);
    let cluster_path = |c: Option<usize>| c.map(|c| diagram.clusters[c].path.clone());
    let nodes: Vec<Value> = diagram
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let inputs: Vec<Value> = n
                .inputs
                .iter()
                .map(|p| json!({"name": p.name, "type": p.ty, "value": p.value, "binding": p.binding}))
                .collect();
            json!({
                "id": ids.nodes[i],
                "path": n.path,
                "kind": n.kind.name(),
                "category": n.category,
                "type": n.ty,
                "cluster": cluster_path(n.cluster),
                "root": n.root,
                "library": n.in_library,
                "inputs": inputs,
            })
        })
        .collect();
    let edges: Vec<Value> = diagram
        .edges
        .iter()
        .map(|e| {
            json!({
                "from": diagram.nodes[e.from].path,
                "to": diagram.nodes[e.to].path,
                "input": e.input,
                "kind": e.kind.name(),
            })
        })
        .collect();
    let clusters: Vec<Value> = diagram
        .clusters
        .iter()
        .map(|c| json!({"path": c.path, "parent": cluster_path(c.parent), "functional": c.functional}))
        .collect();
    json!({
        "roots": diagram.roots.iter().map(|&r| diagram.nodes[r].path.clone()).collect::<Vec<_>>(),
        "clusters": clusters,
        "nodes": nodes,
        "edges": edges,
        "errors": diagram.errors.iter().map(|e| e.to_string()).collect::<Vec<_>>(),
    })
}

/// The JSON text of `diagram`, pretty-printed.
pub fn render(diagram: &Diagram) -> String {
    let mut text = serde_json::to_string_pretty(&to_value(diagram)).unwrap_or_default();
    text.push('\n');
    text
}
