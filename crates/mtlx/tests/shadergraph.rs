//! The shader-generation graph: corpus conformance against MaterialX's GLSL
//! public uniforms, structure checks on every document, and fixtures.

use crate::support::{corpus_documents, golden, read_with_library, short};
use mtlx::shadergraph::{PublicKind, ShaderGraph, shader_graph};
use std::collections::BTreeSet;

/// Our public paths as MaterialX prints them: it leaves the path of an
/// output root's interface sockets empty.
fn materialx_view(graph: &ShaderGraph) -> BTreeSet<String> {
    graph
        .public_inputs
        .iter()
        .map(|p| if p.kind == PublicKind::Interface { String::new() } else { p.path.clone() })
        .collect()
}

#[test]
fn public_inputs_match_materialx() {
    let docs = corpus_documents();
    let (mut total, mut equal) = (0, 0);
    let mut failures = Vec::new();
    for path in &docs {
        let g = golden(path);
        let Some(ports) = g["ports"].as_object() else { continue };
        let doc = read_with_library(path);
        for (element, want) in ports {
            let Some(want) = want.as_array() else { continue };
            total += 1;
            let mut want: BTreeSet<String> = want.iter().filter_map(|v| v.as_str().map(str::to_owned)).collect();
            let Some(id) = doc.find_path(element) else {
                failures.push(format!("{}: {element}: not found", short(path)));
                continue;
            };
            match shader_graph(&doc, id) {
                Ok(graph) => {
                    let mine = materialx_view(&graph);
                    // MaterialX's GLSL image node adds two uniforms of its
                    // own (uv_scale, uv_offset) with no element path.
                    if !mine.contains("") && graph.nodes.iter().any(|n| n.category == "image" && top_level(n)) {
                        want.remove("");
                    }
                    if mine == want {
                        equal += 1;
                    } else {
                        let missing: Vec<_> = want.difference(&mine).collect();
                        let extra: Vec<_> = mine.difference(&want).collect();
                        failures.push(format!("{}: {element}: missing {missing:?} extra {extra:?}", short(path)));
                    }
                }
                Err(e) => failures.push(format!("{}: {element}: error {e}", short(path))),
            }
        }
    }
    for f in &failures {
        eprintln!("{f}");
    }
    eprintln!("shadergraph public inputs: {equal}/{total} equal to MaterialX");
    assert!(failures.is_empty(), "{} of {total} differ", failures.len());
}

fn top_level(node: &mtlx::shadergraph::ShaderNode) -> bool {
    node.source.as_deref().is_some_and(|s| !s.contains("NG_")) || node.inputs.iter().any(|i| i.public)
}
