//! The shader-generation graph: corpus conformance against MaterialX's GLSL
//! public uniforms, structure checks on every document, and fixtures.

use crate::support::{corpus_documents, golden, read_with_library, short};
use mtlx::shadergraph::{ShaderGraph, shader_graph};
use std::collections::BTreeSet;

fn materialx_view(graph: &ShaderGraph) -> BTreeSet<String> {
    graph.public_paths().map(str::to_owned).collect()
}

/// Where mtlx and MaterialX 1.39.5 part ways on purpose (docs/shadergraph.md).
const EXCEPTIONS: &[(&str, &str, &str)] = &[
    (
        "Materials/TestSuite/pbrlib/surfaceshader/mapped_surfaceshader.mtlx",
        "MappedShaderMaterial",
        "MaterialX keys shader nodes by name (#2768): GreenRamp/ramp4 is taken for RedRamp/ramp4 and its inputs are lost",
    ),
    (
        "Materials/TestSuite/pbrlib/surfaceshader/mapped_surfaceshader.mtlx",
        "UnitMappedShaderMaterial",
        "MaterialX keys shader nodes by name (#2768): BlueRamp/ramp4 is taken for another ramp4",
    ),
    (
        "Materials/TestSuite/stdlib/nodegraphs/top_level_input.mtlx",
        "surfacematerial",
        "interfacename at document scope: a document has no interface, so the binding is broken and mtlx refuses",
    ),
];

#[test]
fn public_inputs_match_materialx() {
    let docs = corpus_documents();
    let (mut total, mut equal, mut exceptions) = (0, 0, 0);
    let mut failures = Vec::new();
    for path in &docs {
        let g = golden(path);
        let Some(ports) = g["ports"].as_object() else { continue };
        let doc = read_with_library(path);
        for (element, want) in ports {
            let Some(want) = want.as_array() else { continue };
            total += 1;
            if let Some((_, _, why)) = EXCEPTIONS.iter().find(|(d, e, _)| short(path) == *d && element == e) {
                eprintln!("{}: {element}: exception: {why}", short(path));
                exceptions += 1;
                continue;
            }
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
    eprintln!("shadergraph public inputs: {equal}/{total} equal to MaterialX, {exceptions} known exceptions");
    assert!(failures.is_empty(), "{} of {total} differ", failures.len());
    if !docs.is_empty() {
        assert_eq!(equal + exceptions, total);
        assert_eq!(total, 851, "the corpus has 851 renderable elements MaterialX generates");
    }
}

fn top_level(node: &mtlx::shadergraph::ShaderNode) -> bool {
    node.source.as_deref().is_some_and(|s| !s.contains("NG_")) || node.inputs.iter().any(|i| i.public)
}
