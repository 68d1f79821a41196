//! The shader-generation graph: corpus conformance against MaterialX's GLSL
//! public uniforms, structure checks on every document, and fixtures.

use crate::support::{corpus_documents, golden, read_with_library, short, standard_library};
use mtlx::shadergraph::{PublicKind, ShaderGraph, TARGET, renderable_elements, shader_graph};
use mtlx::{Definitions, ElementKind, ElementRef};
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

/// On every corpus document, every renderable element's graph is in
/// topological order and holds no nodegraph, nor any node implemented by one.
#[test]
fn corpus_graphs_are_flat_and_ordered() {
    let (mut graphs, mut nodes) = (0, 0);
    for path in corpus_documents() {
        let doc = read_with_library(&path);
        let defs = Definitions::of(&doc);
        for element in renderable_elements(&doc) {
            let Ok(graph) = shader_graph(&doc, element) else { continue };
            graphs += 1;
            nodes += graph.nodes.len();
            let at = || format!("{}: {}", short(&path), graph.element);
            for (i, node) in graph.nodes.iter().enumerate() {
                assert_ne!(node.category, "nodegraph", "{}", at());
                for input in &node.inputs {
                    if let Some(c) = &input.connection {
                        assert!(c.node < i, "{}: {}.{} reads a later node", at(), node.name, input.name);
                        assert_eq!(graph.nodes[c.node].name, c.node_name);
                        assert!(graph.nodes[c.node].outputs.iter().any(|o| o.name == c.output), "{}", at());
                    }
                }
                let Some(nd) = node.nodedef.as_deref() else { continue };
                let nd = defs.nodedef_named(ElementRef::local(doc.root()), nd).expect("the nodedef named exists");
                let implementation = defs.implementation(nd, TARGET);
                assert!(
                    implementation.is_none_or(|i| i.element(&doc).kind() != ElementKind::NodeGraph),
                    "{}: {} is implemented by a nodegraph and was left",
                    at(),
                    node.name
                );
            }
            for o in &graph.outputs {
                assert!(o.connection.as_ref().is_none_or(|c| c.node < graph.nodes.len()));
            }
        }
    }
    if !corpus_documents().is_empty() {
        assert!(graphs > 800 && nodes > graphs, "{graphs} graphs, {nodes} nodes");
    }
}

/// `renderable_elements` offers what MaterialX's `findRenderableElements` does.
#[test]
fn renderable_elements_match_materialx() {
    for path in corpus_documents() {
        let g = golden(&path);
        let Some(ports) = g["ports"].as_object() else { continue };
        let doc = read_with_library(&path);
        let mine: BTreeSet<String> = renderable_elements(&doc).into_iter().map(|e| doc.path(e)).collect();
        let want: BTreeSet<String> = ports.keys().cloned().collect();
        assert_eq!(mine, want, "{}", short(&path));
    }
}

fn fixture(name: &str) -> Option<mtlx::Document> {
    standard_library()?;
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/shadergraph").join(name);
    Some(read_with_library(&path))
}

fn graph_of(doc: &mtlx::Document, element: &str) -> ShaderGraph {
    let id = doc.find_path(element).unwrap_or_else(|| panic!("{element} exists"));
    shader_graph(doc, id).unwrap_or_else(|e| panic!("{element}: {e}"))
}

fn public(graph: &ShaderGraph) -> BTreeSet<&str> {
    graph.public_paths().collect()
}

fn set<'a>(items: &[&'a str]) -> BTreeSet<&'a str> {
    items.iter().copied().collect()
}

// The expected public sets below are MaterialX 1.39.5's PublicUniforms
// paths for these fixtures (mx_oracle.py --part ports), less the two
// path-less uniforms its GLSL image node adds.

#[test]
fn compound_graphs_are_crossed() {
    let Some(doc) = fixture("compound.mtlx") else { return };
    let graph = graph_of(&doc, "downstream/out");
    assert_eq!(public(&graph), set(&["downstream/add/in2", "upstream/gain", "upstream/mul/in1"]));
    let names: Vec<&str> = graph.nodes.iter().map(|n| n.name.as_str()).collect();
    assert_eq!(names, ["upstream/mul", "downstream/add"]);
    let add = &graph.nodes[1];
    let in1 = add.input("in1").expect("in1");
    assert_eq!(in1.connection.as_ref().map(|c| (c.node, c.output.as_str())), Some((0, "out")));
    assert!(!in1.public);
    let gain = graph.nodes[0].input("in2").expect("in2");
    assert!(gain.public);
    assert_eq!((gain.value.as_deref(), gain.path.as_deref()), (Some("0.5"), Some("upstream/gain")));
    // Rooted at the upstream graph, its interface input is the root's socket.
    let up = graph_of(&doc, "upstream/out");
    assert_eq!(public(&up), set(&["upstream/gain", "upstream/mul/in1"]));
    assert_eq!(
        up.public_inputs.iter().find(|p| p.path == "upstream/gain").map(|p| p.kind),
        Some(PublicKind::Interface)
    );
}

#[test]
fn nested_compound_graphs_are_crossed() {
    // MaterialX does not follow the inner graph's interface out to the
    // outer one; mtlx does (rules: nested compound nodegraphs throughout).
    let Some(doc) = fixture("nested.mtlx") else { return };
    let graph = graph_of(&doc, "result");
    let names: Vec<&str> = graph.nodes.iter().map(|n| n.name.as_str()).collect();
    assert_eq!(names, ["outer/inner/mul", "outer/add"]);
    assert_eq!(public(&graph), set(&["outer/add/in2", "outer/inner/mul/in1", "outer/gain"]));
    let rooted = graph_of(&doc, "outer/out");
    assert_eq!(public(&rooted), set(&["outer/add/in2", "outer/inner/mul/in1", "outer/gain"]));
}

#[test]
fn functional_graphs_are_expanded() {
    let Some(doc) = fixture("functional.mtlx") else { return };
    let graph = graph_of(&doc, "result");
    assert_eq!(public(&graph), set(&["q/in"]));
    let names: Vec<&str> = graph.nodes.iter().map(|n| n.name.as_str()).collect();
    assert_eq!(names, ["q/first/mul", "q/second/mul"]);
    let first = &graph.nodes[0];
    let in1 = first.input("in1").expect("in1");
    assert!(in1.public);
    assert_eq!((in1.value.as_deref(), in1.path.as_deref()), (Some("5"), Some("q/in")));
    let in2 = first.input("in2").expect("in2");
    assert!(!in2.public);
    assert_eq!((in2.value.as_deref(), in2.path.as_deref()), (Some("2"), Some("NG_double_float/mul/in2")));
    let second_in1 = graph.nodes[1].input("in1").expect("in1");
    assert_eq!(second_in1.connection.as_ref().map(|c| c.node_name.as_str()), Some("q/first/mul"));
    assert_eq!(graph.outputs[0].connection.as_ref().map(|c| c.node), Some(1));
    // Rooted inside the functional graphs, their nodes are the top level.
    assert_eq!(public(&graph_of(&doc, "NG_double_float/out")), set(&["ND_double_float/in", "NG_double_float/mul/in2"]));
    assert_eq!(
        public(&graph_of(&doc, "NG_quadruple_float/out")),
        set(&["ND_quadruple_float/in", "NG_quadruple_float/first/unused", "NG_quadruple_float/second/unused"])
    );
}

#[test]
fn defaultgeomprop_adds_a_geometric_node() {
    let Some(doc) = fixture("defaultgeomprop.mtlx") else { return };
    let graph = graph_of(&doc, "result");
    let want = [
        "UV0",
        "img/default",
        "img/file",
        "img/filtertype",
        "img/frameendaction",
        "img/frameoffset",
        "img/framerange",
        "img/layer",
        "img/uaddressmode",
        "img/vaddressmode",
    ];
    assert_eq!(public(&graph), set(&want));
    let geom = &graph.nodes[0];
    assert_eq!(
        (geom.name.as_str(), geom.category.as_str(), geom.nodedef.as_deref()),
        ("geomprop_UV0", "texcoord", Some("ND_texcoord_vector2"))
    );
    let index = geom.input("index").expect("index");
    assert_eq!((index.value.as_deref(), index.path.as_deref(), index.public), (Some("0"), Some("UV0"), true));
    let texcoord = graph.nodes[1].input("texcoord").expect("texcoord");
    assert_eq!(texcoord.connection.as_ref().map(|c| c.node_name.as_str()), Some("geomprop_UV0"));
}

#[test]
fn constants_are_elided() {
    let Some(doc) = fixture("constant.mtlx") else { return };
    let graph = graph_of(&doc, "result");
    assert_eq!(graph.nodes.len(), 1, "only the add is left");
    assert_eq!(graph.public_inputs.len(), 2, "one uniform per input the constant fed");
    assert_eq!(public(&graph), set(&["c/value"]));
    for name in ["in1", "in2"] {
        let input = graph.nodes[0].input(name).expect("input");
        assert!(input.connection.is_none() && input.public);
        assert_eq!((input.value.as_deref(), input.path.as_deref()), (Some("0.25"), Some("c/value")));
    }
}

#[test]
fn unconnected_inputs_take_their_defaults() {
    let Some(doc) = fixture("defaults.mtlx") else { return };
    let graph = graph_of(&doc, "result");
    assert_eq!(public(&graph), set(&["cl/high", "cl/in", "cl/low"]));
    let node = &graph.nodes[0];
    let inputs: Vec<(&str, Option<&str>)> = node.inputs.iter().map(|i| (i.name.as_str(), i.value.as_deref())).collect();
    assert_eq!(inputs, [("in", Some("0, 0, 0")), ("low", Some("0.1, 0.1, 0.1")), ("high", Some("1, 1, 1"))]);
    assert_eq!(node.input("high").and_then(|i| i.path.as_deref()), Some("cl/high"));
}

#[test]
fn public_and_private_ports() {
    let Some(doc) = fixture("public_private.mtlx") else { return };
    let graph = graph_of(&doc, "M");
    let mine = public(&graph);
    assert!(
        mine.contains("dp/in2") && mine.contains("SR/coat") && mine.contains("ND_surfacematerial/backsurfaceshader")
    );
    assert!(!mine.contains("SR/base"), "connected");
    assert!(!mine.contains("n/space"), "selects a geometric stream");
    assert_eq!(mine.len(), 41, "{mine:?}");
    assert!(mine.iter().all(|p| p.starts_with("SR/") || p.starts_with("ND_surfacematerial/") || *p == "dp/in2"));
    // Inside the standard_surface's graph, nothing of its own is public.
    let inner: Vec<_> = graph.nodes.iter().filter(|n| n.name.starts_with("SR/")).collect();
    assert!(inner.len() > 10);
    for node in inner {
        for input in &node.inputs {
            if input.public {
                assert!(input.path.as_deref().is_some_and(|p| p.starts_with("SR/")), "{}.{}", node.name, input.name);
            }
        }
    }
    let space = graph.node("n").and_then(|n| n.input("space")).expect("n.space");
    assert!(!space.public);
    assert_eq!(graph.nodes.last().map(|n| n.name.as_str()), Some("M"));
}
