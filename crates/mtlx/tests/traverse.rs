//! Traversal: our fixtures, and conformance with MaterialX 1.39.5 over the
//! corpus (golden `upstream` and `downstream`).

use crate::support;
use mtlx::connections::{self, RefKind, Source};
use mtlx::traverse::{self, Downstream, TraverseError, Upstream, UpstreamOptions, downstream_ports};
use mtlx::{Document, ElementId, ElementKind};
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

type PathEdge = (String, Option<String>, String);

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/traverse").join(name)
}

fn read_fixture(name: &str) -> Document {
    let mut doc = mtlx::read_file(fixture(name), &mtlx::ReadOptions::default()).expect("fixture reads");
    doc.set_library(support::standard_library());
    doc
}

fn id(doc: &Document, path: &str) -> ElementId {
    doc.find_path(path).unwrap_or_else(|| panic!("no element {path}"))
}

fn up_with(doc: &Document, root: &str, options: UpstreamOptions) -> (Vec<PathEdge>, Option<TraverseError>) {
    let mut edges = Vec::new();
    for step in Upstream::new(doc, id(doc, root), options) {
        match step {
            Ok(e) => edges.push(e.paths(doc)),
            Err(e) => return (edges, Some(e)),
        }
    }
    (edges, None)
}

fn up(doc: &Document, root: &str) -> Vec<PathEdge> {
    let (edges, err) = up_with(doc, root, UpstreamOptions::default());
    assert!(err.is_none(), "unexpected {err:?}");
    edges
}

fn down(doc: &Document, root: &str) -> (Vec<String>, Vec<PathEdge>, Option<TraverseError>) {
    let mut walk = Downstream::new(doc, id(doc, root));
    let ports = walk.ports().iter().map(|&p| doc.path(p)).collect();
    let mut edges = Vec::new();
    for step in walk.by_ref() {
        match step {
            Ok(e) => edges.push(e.paths(doc)),
            Err(e) => return (ports, edges, Some(e)),
        }
    }
    (ports, edges, None)
}

fn e(up: &str, conn: Option<&str>, down: &str) -> PathEdge {
    (up.to_owned(), conn.map(str::to_owned), down.to_owned())
}

// ----- fixtures -------------------------------------------------------------

#[test]
fn chain_yields_depth_first_edges_once() {
    let doc = read_fixture("chain.mtlx");
    // b(in1 <- s.outr, in2 <- m), m(in1, in2 <- a), a(in1, in2 <- c): the
    // order MaterialX gives (materialx-reference.md, traversal).
    assert_eq!(
        up(&doc, "out"),
        vec![
            e("b", None, "out"),
            e("s", Some("b/in1"), "b"),
            e("m", Some("b/in2"), "b"),
            e("a", Some("m/in1"), "m"),
            e("c", Some("a/in1"), "a"),
            e("c", Some("a/in2"), "a"),
            e("a", Some("m/in2"), "m"),
        ]
    );
    // A node root: its own inputs first; unconnected inputs make no edge.
    assert_eq!(up(&doc, "a"), vec![e("c", Some("a/in1"), "a"), e("c", Some("a/in2"), "a")]);
    assert_eq!(up(&doc, "c"), vec![]);
}

#[test]
fn chain_downstream_inverts_upstream() {
    let doc = read_fixture("chain.mtlx");
    let (ports, edges, err) = down(&doc, "c");
    assert!(err.is_none());
    assert_eq!(ports, vec!["a/in1", "a/in2"]);
    assert_eq!(
        edges,
        vec![
            e("c", Some("a/in1"), "a"),
            e("a", Some("m/in1"), "m"),
            e("m", Some("b/in2"), "b"),
            e("b", None, "out"),
            e("a", Some("m/in2"), "m"),
            e("c", Some("a/in2"), "a"),
        ]
    );
    // Every downstream edge is an upstream edge of the root it ends at.
    let upstream: BTreeSet<PathEdge> = up(&doc, "out").into_iter().collect();
    for edge in &edges {
        assert!(upstream.contains(edge), "{edge:?} is not an upstream edge");
    }
}

#[test]
fn nodegraph_output_is_entered_and_skipped() {
    let doc = read_fixture("nodegraph_output.mtlx");
    // The material leads to its shader; the shader's input names the graph's
    // output, and the edge goes straight to the node behind it.
    assert_eq!(
        up(&doc, "M"),
        vec![
            e("SR", Some("M/surfaceshader"), "M"),
            e("NG/mul", Some("SR/base_color"), "SR"),
            e("NG/img", Some("NG/mul/in1"), "NG/mul"),
        ]
    );
    assert_eq!(up(&doc, "NG/out"), vec![e("NG/mul", None, "NG/out"), e("NG/img", Some("NG/mul/in1"), "NG/mul")]);
    let (ports, edges, _) = down(&doc, "NG/mul");
    assert_eq!(ports, vec!["NG/out", "SR/base_color"]);
    assert_eq!(
        edges,
        vec![
            e("NG/mul", None, "NG/out"),
            e("NG/mul", Some("SR/base_color"), "SR"),
            e("SR", Some("M/surfaceshader"), "M")
        ]
    );
    // From the graph: the ports bound to its outputs.
    assert_eq!(downstream_ports(&doc, id(&doc, "NG")), vec![id(&doc, "SR/base_color")]);
}

#[test]
fn interface_inputs_lead_out_of_the_graph() {
    let doc = read_fixture("interface.mtlx");
    assert_eq!(
        up(&doc, "NG/out"),
        vec![
            e("NG/add", None, "NG/out"),
            e("src", Some("NG/add/in1"), "NG/add"),
            e("bias", Some("NG/add/in2"), "NG/add"),
        ]
    );
    // A value-only interface input is a dead end.
    assert_eq!(up(&doc, "NG/out2"), vec![e("NG/mul", None, "NG/out2")]);
    // Downstream of src: the interface input (MaterialX's port) and the inner
    // input bound to it (the link MaterialX does not index).
    let (ports, edges, _) = down(&doc, "src");
    assert_eq!(ports, vec!["NG/in", "NG/add/in1"]);
    assert_eq!(edges, vec![e("src", Some("NG/add/in1"), "NG/add"), e("NG/add", None, "NG/out")]);
}

#[test]
fn nested_nodegraphs_are_crossed_both_ways() {
    let doc = read_fixture("nested.mtlx");
    assert_eq!(
        up(&doc, "outer/out"),
        vec![
            e("outer/pass", None, "outer/out"),
            e("outer/inner/add", Some("outer/pass/in"), "outer/pass"),
            e("outer/mul", Some("outer/inner/add/in1"), "outer/inner/add"),
            e("src", Some("outer/mul/in1"), "outer/mul"),
        ]
    );
    let (ports, _, _) = down(&doc, "outer/mul");
    assert_eq!(ports, vec!["outer/inner/src", "outer/inner/add/in1"]);
}

#[test]
fn material_reaches_shader_and_beyond() {
    let doc = read_fixture("material.mtlx");
    assert_eq!(
        up(&doc, "mat"),
        vec![
            e("surf", Some("mat/surfaceshader"), "mat"),
            e("tex", Some("surf/base"), "surf"),
            e("disp", Some("mat/displacementshader"), "mat"),
            e("tex", Some("disp/displacement"), "disp"),
        ]
    );
}

#[test]
fn multioutput_nodes_are_one_upstream_element() {
    let doc = read_fixture("multioutput.mtlx");
    assert_eq!(
        up(&doc, "out"),
        vec![
            e("combine", None, "out"),
            e("sep", Some("combine/in1"), "combine"),
            e("img", Some("sep/in"), "sep"),
            e("sep", Some("combine/in2"), "combine"),
            e("sep", Some("combine/in3"), "combine"),
        ]
    );
    let (ports, _, _) = down(&doc, "sep");
    assert_eq!(ports, vec!["combine/in1", "combine/in2", "combine/in3"]);
}

#[test]
fn cycles_are_reported_with_their_path() {
    let doc = read_fixture("cycle.mtlx");
    // MaterialX: a-out, b-a/in1, then "Encountered cycle at element: <add name="a" type="float">".
    let (edges, err) = up_with(&doc, "out", UpstreamOptions::default());
    assert_eq!(edges, vec![e("a", None, "out"), e("b", Some("a/in1"), "a")]);
    match err {
        Some(TraverseError::Cycle { names, element, .. }) => {
            assert_eq!(names, vec!["out", "a", "b", "a"]);
            assert_eq!(element, r#"<add name="a" type="float">"#);
        }
        other => panic!("expected a cycle, got {other:?}"),
    }
    // MaterialX misses this one (c's first input is a value, which drops c
    // from its cycle path); we report it.
    let (edges, err) = up_with(&doc, "out2", UpstreamOptions::default());
    assert_eq!(edges, vec![e("c", None, "out2"), e("d", Some("c/in2"), "c")]);
    assert!(matches!(err, Some(TraverseError::Cycle { names, .. }) if names == ["out2", "c", "d", "c"]));
    // Downstream too.
    let (_, edges, err) = down(&doc, "a");
    assert_eq!(edges, vec![e("a", Some("b/in1"), "b")]);
    assert!(matches!(err, Some(TraverseError::Cycle { names, .. }) if names == ["a", "b", "a"]));
}

#[test]
fn functional_graphs_are_leaves_unless_asked() {
    let Some(_) = support::standard_library() else {
        return;
    };
    let doc = read_fixture("functional.mtlx");
    assert_eq!(up(&doc, "out"), vec![e("ctr", None, "out"), e("c", Some("ctr/in"), "ctr")]);
    let (edges, err) = up_with(&doc, "out", UpstreamOptions::default().with_into_definitions(true));
    assert!(err.is_none());
    assert_eq!(
        edges,
        vec![
            e("ctr", None, "out"),
            e("c", Some("ctr/in"), "ctr"),
            e("NG_contrast_float/out", None, "ctr"),
            e("NG_contrast_float/N_add_float", None, "NG_contrast_float/out"),
            e(
                "NG_contrast_float/N_mul_float",
                Some("NG_contrast_float/N_add_float/in1"),
                "NG_contrast_float/N_add_float"
            ),
            e(
                "NG_contrast_float/N_sub_float",
                Some("NG_contrast_float/N_mul_float/in1"),
                "NG_contrast_float/N_mul_float"
            ),
        ]
    );
    // The definition's elements are the library's.
    let walk = Upstream::new(&doc, id(&doc, "out"), UpstreamOptions::default().with_into_definitions(true));
    let last = walk.last().expect("edges").expect("no cycle");
    assert!(last.upstream.in_library);
}

#[test]
fn downstream_follows_edits() {
    let mut doc = read_fixture("chain.mtlx");
    let m_in2 = id(&doc, "m/in2");
    doc.set_attribute(m_in2, "nodename", "c").unwrap();
    let (ports, _, _) = down(&doc, "c");
    assert_eq!(ports, vec!["a/in1", "a/in2", "m/in2"]);
    let b = id(&doc, "b");
    doc.rename(b, "b2").unwrap();
    // out still names "b": it no longer connects.
    assert_eq!(up(&doc, "out"), vec![]);
    let (ports, _, _) = down(&doc, "b2");
    assert!(ports.is_empty());
}

// ----- corpus conformance ---------------------------------------------------

fn golden_edges(value: &Value) -> Vec<PathEdge> {
    let s = |v: &Value| v.as_str().map(str::to_owned);
    value
        .as_array()
        .expect("edge list")
        .iter()
        .map(|edge| (s(&edge[0]).unwrap_or_default(), s(&edge[1]), s(&edge[2]).unwrap_or_default()))
        .collect()
}

#[test]
fn upstream_matches_materialx_on_the_corpus() {
    let documents = support::corpus_documents();
    if documents.is_empty() {
        return;
    }
    let (mut roots, mut edges, mut failures) = (0, 0, Vec::new());
    for path in &documents {
        let golden = support::golden(path);
        let Some(upstream) = golden["upstream"].as_object() else {
            continue;
        };
        let doc = support::read_with_library(path);
        let mut found = Vec::new();
        let ours: BTreeSet<String> = traverse::roots(&doc).iter().map(|&r| doc.path(r)).collect();
        let theirs: BTreeSet<String> = upstream.keys().cloned().collect();
        if ours != theirs {
            found.push(format!("{}: roots {ours:?} != {theirs:?}", support::short(path)));
        }
        for (root, expected) in upstream {
            roots += 1;
            let expected = golden_edges(expected);
            edges += expected.len();
            let Some(root_id) = doc.find_path(root) else {
                found.push(format!("{}: no root {root}", support::short(path)));
                continue;
            };
            let mut got = Vec::new();
            for step in Upstream::new(&doc, root_id, UpstreamOptions::default()) {
                match step {
                    Ok(e) => got.push(e.paths(&doc)),
                    Err(e) => got.push(("error".into(), Some(e.to_string()), String::new())),
                }
            }
            if got != expected {
                found.push(format!("{} {root}:\n  ours   {got:?}\n  golden {expected:?}", support::short(path)));
            }
        }
        failures.extend(found);
    }
    eprintln!("upstream: {roots} roots, {edges} edges compared over {} documents", documents.len());
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
}

/// Why a port we report downstream of a node is missing from MaterialX's
/// `Node::getDownstreamPorts`: the kind of link MaterialX's port cache does
/// not index under the node's name.
fn missed_link(doc: &Document, port: ElementId) -> Option<&'static str> {
    let connection = connections::connection(doc, port).ok().flatten()?;
    match (connection.via, connection.source) {
        (RefKind::Interface, Source::Interface { .. }) => {
            Some("interfacename: bound to an interface input the node feeds; MaterialX does not index interface links")
        }
        (RefKind::Graph, Source::GraphOutput { .. }) => Some(
            "nodegraph + output: names a nodegraph output the node feeds; MaterialX indexes the port under the graph's name",
        ),
        (RefKind::DocumentOutput, Source::DocumentOutput { .. }) => {
            Some("bare output: names a document output the node feeds; MaterialX indexes it under no node")
        }
        _ => None,
    }
}

#[test]
fn downstream_covers_materialx_on_the_corpus() {
    let documents = support::corpus_documents();
    if documents.is_empty() {
        return;
    }
    let mut failures = Vec::new();
    let mut extras: BTreeMap<&'static str, Vec<String>> = BTreeMap::new();
    let (mut nodes, mut theirs_total, mut ours_total) = (0, 0, 0);
    for path in &documents {
        let golden = support::golden(path);
        let Some(downstream) = golden["downstream"].as_object() else {
            continue;
        };
        let doc = support::read_with_library(path);
        let mut found = Vec::new();
        let mut extras_here: Vec<(&'static str, String)> = Vec::new();
        for (node, expected) in downstream {
            nodes += 1;
            let Some(node_id) = doc.find_path(node) else {
                found.push(format!("{}: no node {node}", support::short(path)));
                continue;
            };
            if doc.kind(node_id) != ElementKind::Node {
                found.push(format!(
                    "{} {node}: a {:?} here, a node for MaterialX",
                    support::short(path),
                    doc.kind(node_id)
                ));
                continue;
            }
            let ours: BTreeMap<String, ElementId> =
                downstream_ports(&doc, node_id).into_iter().map(|p| (doc.path(p), p)).collect();
            let theirs: BTreeSet<String> =
                expected.as_array().expect("ports").iter().filter_map(|p| p.as_str().map(str::to_owned)).collect();
            theirs_total += theirs.len();
            ours_total += ours.len();
            for missing in theirs.iter().filter(|p| !ours.contains_key(*p)) {
                found.push(format!("{} {node}: MaterialX has {missing}, we do not", support::short(path)));
            }
            for (extra, &port) in ours.iter().filter(|(p, _)| !theirs.contains(*p)) {
                let line = format!("{} {node} -> {extra}", support::short(path));
                match missed_link(&doc, port) {
                    Some(reason) => extras_here.push((reason, line)),
                    None => found.push(format!("{line}: an extra port with no known reason")),
                }
            }
        }
        for (reason, line) in extras_here {
            extras.entry(reason).or_default().push(line);
        }
        failures.extend(found);
    }
    eprintln!("downstream: {nodes} nodes; MaterialX {theirs_total} ports, ours {ours_total}");
    for (reason, ports) in &extras {
        eprintln!("extra ports ({}) — {reason}:", ports.len());
        for port in ports {
            eprintln!("  {port}");
        }
    }
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
}
