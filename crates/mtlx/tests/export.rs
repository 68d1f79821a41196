//! Diagrams: Mermaid against the graph-handling document's examples, every
//! format over our fixtures and the corpus, the layout's geometry, and the
//! browser (Mermaid's own renderer, and the HTML page).

use crate::support;
use mtlx::export::{Diagram, DiagramOptions, Direction, EdgeKind, NodeKind, dot, html, json, mermaid, svg};
use mtlx::internals::Rect;
use mtlx::{Document, ElementId};
use quick_xml::events::Event;
use std::collections::{BTreeSet, HashMap, HashSet};
use std::path::{Path, PathBuf};

const DIRECTIONS: [Direction; 4] = [Direction::TD, Direction::LR, Direction::BT, Direction::RL];

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/export").join(name)
}

fn read_fixture(name: &str) -> Document {
    support::read_with_library(&fixture(name))
}

fn corpus_doc(relative: &str) -> Option<Document> {
    let corpus = support::corpus()?;
    Some(support::read_with_library(&corpus.join("materialx-1.39.5/resources").join(relative)))
}

fn root(doc: &Document, path: &str) -> ElementId {
    doc.find_path(path).unwrap_or_else(|| panic!("no {path}"))
}

/// The edges of a Mermaid text as written: (upstream node, arrow,
/// downstream node), each node as its shape and label without its
/// identifier (`[graph/node]`, `([graph/input])`).
fn mermaid_edges(text: &str) -> Vec<(String, String, String)> {
    let shape = |token: &str| -> String {
        let at = token.find('[').unwrap_or(token.len());
        let at = if token[..at].ends_with('(') { at - 1 } else { at };
        token[at..].to_owned()
    };
    text.lines()
        .map(str::trim)
        .filter(|l| l.contains("-->") || l.contains("==>") || l.contains("-.->"))
        .map(|l| {
            let tokens = tokens(l);
            assert_eq!(tokens.len(), 3, "an edge line of three tokens: {l}");
            (shape(tokens[0]), tokens[1].to_owned(), shape(tokens[2]))
        })
        .collect()
}

/// `line` split at spaces outside double quotes.
fn tokens(line: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let (mut start, mut quoted) = (None, false);
    for (i, c) in line.char_indices() {
        match c {
            '"' => quoted = !quoted,
            ' ' if !quoted => {
                if let Some(s) = start.take() {
                    out.push(&line[s..i]);
                }
                continue;
            }
            _ => {}
        }
        start.get_or_insert(i);
    }
    if let Some(s) = start {
        out.push(&line[s..]);
    }
    out
}

fn edges(expected: &[(&str, &str, &str)]) -> Vec<(String, String, String)> {
    expected.iter().map(|(a, b, c)| ((*a).to_owned(), (*b).to_owned(), (*c).to_owned())).collect()
}

/// The style line of the node labelled `label` (by its identifier).
fn style_of(text: &str, label: &str) -> Option<String> {
    let id = text
        .lines()
        .map(str::trim)
        .find_map(|l| l.strip_suffix(&format!("[{label}]")).or_else(|| l.strip_suffix(&format!("([{label}])"))))?;
    text.lines().map(str::trim).find_map(|l| l.strip_prefix(&format!("style {id} ")).map(str::to_owned))
}

// The graph-handling document, "Interior of nodegraph to upstream
// nodegraphs and nodes": its edges, in its order.
#[test]
fn mermaid_matches_the_interior_of_nodegraph_example() {
    let Some(doc) = corpus_doc("Materials/TestSuite/stdlib/nodegraphs/nodegraph_nodegraph.mtlx") else { return };
    let diagram =
        Diagram::upstream(&doc, &[root(&doc, "surf_graph_graph/surf_graph_graph_out")], DiagramOptions::default());
    let text = mermaid::render(&diagram, Direction::TD);
    assert!(text.starts_with("graph TD;\n"), "{text}");
    assert_eq!(
        mermaid_edges(&text),
        edges(&[
            ("[surf_graph_graph/default_shader]", "-->", "[surf_graph_graph/surf_graph_graph_out]"),
            ("([surf_graph_graph/input])", "==.base_color==>", "[surf_graph_graph/default_shader]"),
            ("[graph_graph/multiply]", "--.base_color-->", "[surf_graph_graph/default_shader]"),
            ("([graph_graph/input])", "==.in1==>", "[graph_graph/multiply]"),
            ("[upstream_graph/image]", "--.in1-->", "[graph_graph/multiply]"),
            ("([upstream_graph/file])", "==.file==>", "[upstream_graph/image]"),
        ]),
        "{text}"
    );
    // Styled as in the document: the output, and each interface input.
    assert_eq!(style_of(&text, "surf_graph_graph/surf_graph_graph_out").as_deref(), Some("fill:#1b1,color:#fff"));
    for input in ["surf_graph_graph/input", "graph_graph/input", "upstream_graph/file"] {
        assert_eq!(style_of(&text, input).as_deref(), Some("fill:#0bb,color:#fff"), "{input}");
    }
    // One subgraph per nodegraph reached.
    for graph in ["surf_graph_graph", "graph_graph", "upstream_graph"] {
        assert!(text.contains(&format!("subgraph {graph} [{graph}]")), "{graph}: {text}");
    }
}

// The graph-handling document, "Cascading nodegraph to nodegraph".
#[test]
fn mermaid_matches_the_cascading_nodegraphs_example() {
    let Some(doc) = corpus_doc("Materials/TestSuite/stdlib/nodegraphs/cascade_nodegraphs.mtlx") else { return };
    let diagram = Diagram::upstream(&doc, &[root(&doc, "surfacematerial")], DiagramOptions::default());
    let text = mermaid::render(&diagram, Direction::TD);
    assert_eq!(
        mermaid_edges(&text),
        edges(&[
            ("[standard_surface]", "--.surfaceshader-->", "[surfacematerial]"),
            ("[upstream1/make_yellow]", "--.base_color-->", "[standard_surface]"),
            ("([upstream1/upstream1_in1])", "==.in1==>", "[upstream1/make_yellow]"),
            ("[upstream2/multiply_by_image]", "--.in1-->", "[upstream1/make_yellow]"),
            ("([upstream2/upstream2_in1])", "==.in1==>", "[upstream2/multiply_by_image]"),
            ("[upstream3/upstream_image]", "--.in1-->", "[upstream2/multiply_by_image]"),
            ("([upstream3/file])", "==.file==>", "[upstream3/upstream_image]"),
            ("[upstream2/image]", "--.in2-->", "[upstream2/multiply_by_image]"),
        ]),
        "{text}"
    );
}

/// Identifier and shape of every node declaration and edge end.
fn declared_ids(text: &str) -> HashMap<String, String> {
    let mut out: HashMap<String, String> = HashMap::new();
    for line in text.lines().map(str::trim) {
        let tokens = tokens(line);
        let ends: Vec<&str> = match tokens.as_slice() {
            [one] if one.contains('[') => vec![*one],
            [a, _, b] if !line.starts_with("style") && !line.starts_with("subgraph") => vec![*a, *b],
            _ => continue,
        };
        for token in ends {
            let at = token.find(['[', '(']).expect("a shape");
            let (id, label) = token.split_at(at);
            let label =
                label.trim_start_matches('(').trim_start_matches('[').trim_end_matches(')').trim_end_matches(']');
            if let Some(previous) = out.insert(id.to_owned(), label.to_owned()) {
                assert_eq!(previous, label, "identifier {id} names two nodes");
            }
        }
    }
    out
}

#[test]
fn mermaid_identifiers_never_collide_and_avoid_keywords() {
    let doc = read_fixture("names.mtlx");
    let diagram = Diagram::of_document(&doc, DiagramOptions::default());
    let text = mermaid::render(&diagram, Direction::LR);
    assert!(text.starts_with("graph LR;\n"));
    let ids = declared_ids(&text);
    // Every node once, each under an identifier of its own.
    let labels: BTreeSet<&String> = ids.values().collect();
    assert_eq!(labels.len(), ids.len(), "{text}");
    assert_eq!(ids.len(), diagram.nodes.len());
    assert_eq!(ids.get("a_b_c").map(String::as_str), Some("a/b_c"));
    assert_eq!(ids.get("a_b_c_2").map(String::as_str), Some("a_b/c"));
    for id in ids.keys() {
        assert!(!mermaid::is_reserved(id), "{id} is a keyword");
    }
    for (id, label) in [("n_end", "end"), ("n_graph", "graph"), ("n_style", "style"), ("n_class", "class")] {
        assert_eq!(ids.get(id).map(String::as_str), Some(label), "{text}");
    }
    // Nodegraphs named like keywords, or like the document's own box.
    assert!(text.contains("subgraph n_End [End]"), "{text}");
    assert!(text.contains("subgraph Document_2 [Document]"), "{text}");
    assert!(text.contains("  subgraph Document [Document]\n"), "{text}");
    // The edges are still right.
    let edges = mermaid_edges(&text);
    assert!(edges.contains(&("[end]".into(), "--.in1-->".into(), "[subgraph]".into())), "{edges:?}");
    assert!(edges.contains(&("([a_b/end])".into(), "==.in1==>".into(), "[a_b/c]".into())), "{edges:?}");
}

#[test]
fn mermaid_nests_subgraphs_and_declares_nodes_in_their_nodegraph() {
    let doc = read_fixture("nested.mtlx");
    let diagram = Diagram::of_document(&doc, DiagramOptions::default());
    let text = mermaid::render(&diagram, Direction::TD);
    let lines: Vec<&str> = text.lines().collect();
    let at = |needle: &str| lines.iter().position(|l| l.trim() == needle).unwrap_or_else(|| panic!("{needle}: {text}"));
    let outer = at("subgraph outer [outer]");
    let inner = at("subgraph outer_inner [outer/inner]");
    let scale = at("outer_inner_scale[outer/inner/scale]");
    let sum = at("outer_sum[outer/sum]");
    assert!(outer < inner && inner < scale && scale < sum, "{text}");
    // The inner graph's interface input is fed from the outer's.
    let edges = mermaid_edges(&text);
    assert!(edges.contains(&("([outer/inner/src])".into(), "==.in1==>".into(), "[outer/inner/scale]".into())));
    assert!(edges.contains(&("([outer/base])".into(), "==.in2==>".into(), "[outer/sum]".into())));
    // An interface input bound to the outer graph's (MaterialX does not walk
    // through it: scale is a leaf) is drawn bound to it.
    assert!(edges.contains(&("([outer/base])".into(), "==>".into(), "([outer/inner/src])".into())), "{edges:?}");
    assert!(edges.contains(&("[tex]".into(), "--.in2-->".into(), "[outer/sum]".into())), "{edges:?}");
    assert!(edges.contains(&("[outer/inner/scale]".into(), "--.in1-->".into(), "[outer/sum]".into())));
}

#[test]
fn every_root_or_one_and_edges_once() {
    let doc = read_fixture("nested.mtlx");
    let all = Diagram::of_document(&doc, DiagramOptions::default());
    let one = Diagram::upstream(&doc, &[root(&doc, "material")], DiagramOptions::default());
    let roots: Vec<&str> = all.roots.iter().map(|&r| all.nodes[r].path.as_str()).collect();
    assert_eq!(roots, ["outer/out", "material"]);
    assert_eq!(one.roots.len(), 1);
    let set: HashSet<_> = all.edges.iter().collect();
    assert_eq!(set.len(), all.edges.len(), "no edge twice");
    let paths: HashSet<&str> = all.nodes.iter().map(|n| n.path.as_str()).collect();
    assert_eq!(paths.len(), all.nodes.len(), "no node twice");
    assert!(one.nodes.len() < all.nodes.len());
}

#[test]
fn values_and_definitions() {
    let doc = read_fixture("functional.mtlx");
    let plain = Diagram::of_document(&doc, DiagramOptions::default());
    assert!(plain.nodes.iter().all(|n| !n.path.starts_with("NG_twice_float")));
    let deep = Diagram::of_document(&doc, DiagramOptions::default().with_into_definitions(true).with_values(true));
    let text = mermaid::render(&deep, Direction::TD);
    let edges = mermaid_edges(&text);
    assert!(edges.contains(&("[NG_twice_float/out]".into(), "-.->".into(), "[t]".into())), "{text}");
    let inner = "[\"NG_twice_float/m<br/>in2 = 2\"]";
    assert!(edges.contains(&(inner.into(), "-->".into(), "[NG_twice_float/out]".into())), "{text}");
    // The functional graph's interface is its nodedef's.
    assert!(
        edges.contains(&(
            "([ND_twice_float/in])".into(),
            "==.in1==>".into(),
            "[\"NG_twice_float/m<br/>in2 = 2\"]".into()
        )),
        "{text}"
    );
    let graph = deep.clusters.iter().find(|c| c.path == "NG_twice_float").expect("the definition's box");
    assert!(graph.functional);
    assert!(text.contains("c[\"c<br/>value = 0.25\"]"), "{text}");
    let dot = dot::render(&deep, Direction::TD);
    assert!(dot.contains("style=dashed"), "{dot}");
    assert!(dot.contains("\\nin2 = 2"), "{dot}");
}

#[test]
fn a_cycle_is_reported_and_drawn_up_to_it() {
    let doc = read_fixture("cycle.mtlx");
    let diagram = Diagram::of_document(&doc, DiagramOptions::default());
    assert_eq!(diagram.errors.len(), 1);
    let text = mermaid::render(&diagram, Direction::TD);
    assert_eq!(mermaid_edges(&text), edges(&[("[a]", "-->", "[out]"), ("[b]", "--.in1-->", "[a]")]),);
    // The layout still places everything.
    let lay = mtlx::internals::layout_of(&diagram, Direction::TD);
    assert!(lay.nodes.iter().all(|r| r.w > 0.0 && r.x.is_finite() && r.y.is_finite()));
}

#[test]
fn dot_has_every_node_edge_and_cluster() {
    let doc = read_fixture("names.mtlx");
    let diagram = Diagram::of_document(&doc, DiagramOptions::default());
    let text = dot::render(&diagram, Direction::RL);
    assert!(text.starts_with("digraph mtlx {\n  rankdir=RL;\n"), "{text}");
    assert_eq!(text.matches('{').count(), text.matches('}').count());
    let ids = diagram.identifiers(&[], |_| false);
    for (i, n) in diagram.nodes.iter().enumerate() {
        assert!(text.contains(&format!("\"{}\" [label=\"{}\"", ids.nodes[i], n.path)), "{}", n.path);
    }
    for e in &diagram.edges {
        let line = format!("\"{}\" -> \"{}\"", ids.nodes[e.from], ids.nodes[e.to]);
        assert!(text.contains(&line), "{line}");
    }
    assert_eq!(text.matches("subgraph \"cluster_").count(), diagram.clusters.len());
    assert!(text.contains("[label=\".in1\", penwidth=2]"), "{text}");
}

/// The line range of the DOT subgraph opened on line `open`, up to its
/// closing brace.
fn dot_block(lines: &[&str], open: usize) -> std::ops::Range<usize> {
    let mut depth = 0;
    for (i, line) in lines.iter().enumerate().skip(open) {
        let line = line.trim();
        if line.starts_with("subgraph ") && line.ends_with('{') {
            depth += 1;
        } else if line == "}" {
            depth -= 1;
            if depth == 0 {
                return open..i;
            }
        }
    }
    panic!("subgraph on line {open} never closes")
}

#[test]
fn dot_nests_clusters_as_the_nodegraphs_nest() {
    let doc = read_fixture("nested.mtlx");
    let diagram = Diagram::of_document(&doc, DiagramOptions::default());
    let text = dot::render(&diagram, Direction::TD);
    let lines: Vec<&str> = text.lines().collect();
    let at = |needle: &str| {
        lines.iter().position(|l| l.trim_start().starts_with(needle)).unwrap_or_else(|| panic!("{needle}: {text}"))
    };
    let outer = dot_block(&lines, at("subgraph \"cluster_outer\" {"));
    let inner = dot_block(&lines, at("subgraph \"cluster_outer_inner\" {"));
    assert!(outer.start < inner.start && inner.end < outer.end, "{text}");
    for node in ["\"outer_inner_scale\" [", "\"outer_inner_src\" ["] {
        assert!(inner.contains(&at(node)), "{node} in outer/inner: {text}");
    }
    for node in ["\"outer_sum\" [", "\"outer_base\" [", "\"outer_out\" ["] {
        let line = at(node);
        assert!(outer.contains(&line) && !inner.contains(&line), "{node} directly in outer: {text}");
    }
    for node in ["\"tex\" [", "\"shader\" [", "\"material\" ["] {
        assert!(at(node) > outer.end, "{node} outside every cluster: {text}");
    }
    // Each level is indented one step deeper than the one around it.
    assert_eq!(lines[outer.start], "  subgraph \"cluster_outer\" {");
    assert_eq!(lines[inner.start], "    subgraph \"cluster_outer_inner\" {");
    assert_eq!(lines[inner.end], "    }");
    assert_eq!(lines[outer.end], "  }");
}

#[test]
fn json_lists_the_model() {
    let doc = read_fixture("nested.mtlx");
    let diagram = Diagram::of_document(&doc, DiagramOptions::default());
    let value: serde_json::Value = serde_json::from_str(&json::render(&diagram)).expect("JSON");
    assert_eq!(value["roots"], serde_json::json!(["outer/out", "material"]));
    assert_eq!(value["nodes"].as_array().map(Vec::len), Some(diagram.nodes.len()));
    assert_eq!(value["edges"].as_array().map(Vec::len), Some(diagram.edges.len()));
    let inner = &value["clusters"].as_array().unwrap()[1];
    assert_eq!(inner["path"], "outer/inner");
    assert_eq!(inner["parent"], "outer");
    let first = &value["edges"][0];
    assert_eq!(first["from"], "outer/sum");
    assert_eq!(first["to"], "outer/out");
    assert_eq!(first["kind"], "output");
    assert!(
        value["nodes"].as_array().unwrap().iter().any(|n| n["kind"] == "interface_input" && n["path"] == "outer/base")
    );
}

/// What an SVG shows: node paths, edges (from, to, input), cluster paths.
#[derive(Default, Debug)]
struct SvgContent {
    nodes: Vec<String>,
    edges: Vec<(String, String, String)>,
    clusters: Vec<String>,
}

/// Parses `text` as XML (failing on malformed XML) and collects what it shows.
fn parse_svg(text: &str) -> SvgContent {
    let mut reader = quick_xml::Reader::from_str(text);
    let mut out = SvgContent::default();
    let mut depth = 0i64;
    loop {
        let event = reader.read_event().unwrap_or_else(|e| panic!("malformed SVG: {e}"));
        let element = match &event {
            Event::Start(e) => {
                depth += 1;
                Some(e.clone())
            }
            Event::Empty(e) => Some(e.clone()),
            Event::End(_) => {
                depth -= 1;
                None
            }
            Event::Eof => break,
            _ => None,
        };
        let Some(e) = element else { continue };
        if e.name().as_ref() != "g" {
            continue;
        }
        let mut attrs: HashMap<String, String> = HashMap::new();
        for a in e.attributes() {
            let a = a.expect("attribute");
            let value = a.normalized_value(quick_xml::XmlVersion::Implicit1_0).expect("attribute value").into_owned();
            attrs.insert(a.key.as_ref().to_owned(), value);
        }
        let get = |k: &str| attrs.get(k).cloned().unwrap_or_default();
        match attrs.get("class").map(String::as_str) {
            Some("node") => out.nodes.push(get("data-path")),
            Some("edge") => out.edges.push((get("data-from"), get("data-to"), get("data-input"))),
            Some("cluster") => out.clusters.push(get("data-path")),
            _ => {}
        }
    }
    assert_eq!(depth, 0, "unbalanced SVG");
    out
}

fn check_svg(diagram: &Diagram, text: &str, what: &str) {
    let content = parse_svg(text);
    let nodes: Vec<String> = diagram.nodes.iter().map(|n| n.path.clone()).collect();
    assert_eq!(content.nodes, nodes, "{what}: nodes");
    let edges: Vec<(String, String, String)> = diagram
        .edges
        .iter()
        .map(|e| {
            (diagram.nodes[e.from].path.clone(), diagram.nodes[e.to].path.clone(), e.input.clone().unwrap_or_default())
        })
        .collect();
    assert_eq!(content.edges, edges, "{what}: edges");
    let clusters: Vec<String> = diagram.clusters.iter().map(|c| c.path.clone()).collect();
    assert_eq!(content.clusters, clusters, "{what}: clusters");
}

fn overlaps(a: &Rect, b: &Rect) -> bool {
    a.x < b.x + b.w - 0.01 && b.x < a.x + a.w - 0.01 && a.y < b.y + b.h - 0.01 && b.y < a.y + a.h - 0.01
}

fn inside(inner: &Rect, outer: &Rect) -> bool {
    inner.x >= outer.x - 0.01
        && inner.y >= outer.y - 0.01
        && inner.x + inner.w <= outer.x + outer.w + 0.01
        && inner.y + inner.h <= outer.y + outer.h + 0.01
}

/// No two nodes overlap; each node is inside its nodegraph's box and no
/// other's; boxes nest as the nodegraphs do and siblings do not overlap;
/// everything is inside the drawing. Checks by sweeping along x, so that
/// large diagrams stay cheap.
fn check_geometry(diagram: &Diagram, direction: Direction, what: &str) {
    let lay = mtlx::internals::layout_of(diagram, direction);
    let mut boxes: Vec<(Rect, Option<usize>, bool)> = Vec::new();
    for (i, r) in lay.nodes.iter().enumerate() {
        assert!(r.x >= 0.0 && r.y >= 0.0 && r.x + r.w <= lay.width + 0.01 && r.y + r.h <= lay.height + 0.01, "{what}");
        boxes.push((*r, diagram.nodes[i].cluster, false));
        if let Some(c) = diagram.nodes[i].cluster {
            assert!(inside(r, &lay.clusters[c]), "{what}: {} outside its box", diagram.nodes[i].path);
        }
    }
    for (c, cluster) in diagram.clusters.iter().enumerate() {
        if let Some(p) = cluster.parent {
            assert!(inside(&lay.clusters[c], &lay.clusters[p]), "{what}: {} outside its parent", cluster.path);
        }
        boxes.push((lay.clusters[c], Some(c), true));
    }
    let ancestors = |mut c: Option<usize>| {
        let mut out = Vec::new();
        while let Some(k) = c {
            out.push(k);
            c = diagram.clusters[k].parent;
        }
        out
    };
    // Sweep: sorted by left edge, compare with those still open.
    let mut order: Vec<usize> = (0..boxes.len()).collect();
    order.sort_by(|&a, &b| boxes[a].0.x.total_cmp(&boxes[b].0.x));
    let mut open: Vec<usize> = Vec::new();
    for &i in &order {
        let (r, c, is_cluster) = boxes[i];
        open.retain(|&j| boxes[j].0.x + boxes[j].0.w > r.x + 0.01);
        for &j in &open {
            let (s, d, other_cluster) = boxes[j];
            if !overlaps(&r, &s) {
                continue;
            }
            // Allowed: a box and what it holds.
            let holds = |outer: Option<usize>, inner_cluster: Option<usize>, inner_is_cluster: bool| {
                let chain = ancestors(inner_cluster);
                let chain = if inner_is_cluster { &chain[1..] } else { &chain[..] };
                outer.is_some_and(|o| chain.contains(&o))
            };
            let fine = (is_cluster && holds(c, d, other_cluster)) || (other_cluster && holds(d, c, is_cluster));
            assert!(fine, "{what} {direction:?}: overlap {r:?} / {s:?}");
        }
        open.push(i);
    }
    // Edges end on their downstream node's border.
    for (e, edge) in diagram.edges.iter().enumerate() {
        let pts = &lay.edges[e];
        assert!(pts.len() >= 2, "{what}");
        let last = pts[pts.len() - 1];
        let r = lay.nodes[edge.to];
        let on_border = (last.x - r.x).abs() < 0.5
            || (last.x - r.x - r.w).abs() < 0.5
            || (last.y - r.y).abs() < 0.5
            || (last.y - r.y - r.h).abs() < 0.5;
        assert!(on_border || edge.from == edge.to, "{what}: edge {e} ends at {last:?}, node {r:?}");
    }
}

#[test]
fn svg_and_layout_of_the_fixtures() {
    for name in ["names.mtlx", "nested.mtlx", "functional.mtlx", "cycle.mtlx"] {
        let doc = read_fixture(name);
        for into_definitions in [false, true] {
            let diagram = Diagram::of_document(
                &doc,
                DiagramOptions::default().with_into_definitions(into_definitions).with_values(true),
            );
            for direction in DIRECTIONS {
                check_svg(&diagram, &svg::render(&diagram, direction), name);
                check_geometry(&diagram, direction, name);
            }
        }
    }
}

#[test]
fn svg_layers_run_downstream() {
    // In every direction, each node is past (along the flow) what feeds it.
    let doc = read_fixture("nested.mtlx");
    let diagram = Diagram::of_document(&doc, DiagramOptions::default());
    for direction in DIRECTIONS {
        let lay = mtlx::internals::layout_of(&diagram, direction);
        for e in &diagram.edges {
            let (a, b) = (lay.nodes[e.from], lay.nodes[e.to]);
            let ok = match direction {
                Direction::TD => a.y + a.h <= b.y,
                Direction::BT => b.y + b.h <= a.y,
                Direction::LR => a.x + a.w <= b.x,
                Direction::RL => b.x + b.w <= a.x,
            };
            assert!(ok, "{direction:?}: {} before {}", diagram.nodes[e.from].path, diagram.nodes[e.to].path);
        }
    }
}

#[test]
fn svg_of_the_interior_example_has_ports_and_no_crossings_in_a_chain() {
    let Some(doc) = corpus_doc("Materials/TestSuite/stdlib/nodegraphs/cascade_nodegraphs.mtlx") else { return };
    let diagram = Diagram::upstream(&doc, &[root(&doc, "surfacematerial")], DiagramOptions::default());
    let text = svg::render(&diagram, Direction::TD);
    for port in ["surfaceshader", "base_color", "in1", "in2", "file"] {
        assert!(text.contains(&format!(">{port}</text>")), "port {port}");
    }
    // Edges into one node arrive at distinct ports, ordered like their sources.
    let lay = mtlx::internals::layout_of(&diagram, Direction::TD);
    let target = diagram.nodes.iter().position(|n| n.path == "upstream2/multiply_by_image").unwrap();
    let mut arrivals: Vec<(f64, f64)> = diagram
        .edges
        .iter()
        .enumerate()
        .filter(|(_, e)| e.to == target)
        .map(|(i, _)| {
            let pts = &lay.edges[i];
            (pts[pts.len() - 2].x, pts[pts.len() - 1].x)
        })
        .collect();
    arrivals.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(arrivals.len(), 3);
    assert!(arrivals.windows(2).all(|w| w[0].1 < w[1].1), "{arrivals:?}");
}

fn written_at_1_39(path: &Path) -> bool {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let Some(start) = text.find("<materialx") else { return false };
    let head = &text[start..text[start..].find('>').map_or(text.len(), |e| start + e)];
    head.contains("version=\"1.39\"")
}

/// Every readable corpus document, with its diagram of every root.
fn corpus_diagrams() -> Vec<(String, Document)> {
    let mut out = Vec::new();
    for path in support::corpus_documents() {
        let Ok(mut doc) = mtlx::read_file(&path, &mtlx::ReadOptions::default()) else { continue };
        doc.set_library(support::standard_library());
        out.push((support::short(&path), doc));
    }
    out
}

#[test]
fn svg_and_layout_over_the_corpus() {
    let docs = corpus_diagrams();
    if docs.is_empty() {
        return;
    }
    let mut nodes = 0;
    for (name, doc) in &docs {
        let diagram = Diagram::of_document(doc, DiagramOptions::default());
        nodes += diagram.nodes.len();
        check_svg(&diagram, &svg::render(&diagram, Direction::TD), name);
        check_geometry(&diagram, Direction::TD, name);
        check_geometry(&diagram, Direction::LR, name);
        // Mermaid: every node declared once, identifiers unique.
        let text = mermaid::render(&diagram, Direction::TD);
        assert_eq!(declared_ids(&text).len(), diagram.nodes.len(), "{name}");
        assert_eq!(mermaid_edges(&text).len(), diagram.edges.len(), "{name}");
        // Every traversal edge of every root is there (the golden answers
        // hold MaterialX's), with the interface edges besides.
        let path = support::corpus().unwrap().join("materialx-1.39.5/resources").join(name);
        let golden = support::golden(&path);
        // Older documents are compared once upgrading matches MaterialX's.
        if !written_at_1_39(&path) {
            continue;
        }
        if let Some(upstream) = golden["upstream"].as_object() {
            let have: HashSet<(String, String, Option<String>)> = diagram
                .edges
                .iter()
                .filter(|e| e.kind != EdgeKind::Interface)
                .map(|e| (diagram.nodes[e.from].path.clone(), diagram.nodes[e.to].path.clone(), e.input.clone()))
                .collect();
            for edges in upstream.values() {
                for edge in edges.as_array().into_iter().flatten() {
                    let (Some(up), Some(down)) = (edge[0].as_str(), edge[2].as_str()) else { continue };
                    let input = edge[1].as_str().map(|c| c.rsplit('/').next().unwrap_or(c).to_owned());
                    assert!(
                        have.contains(&(up.to_owned(), down.to_owned(), input.clone())),
                        "{name}: {up} {input:?} {down}"
                    );
                }
            }
        }
        // Walking every root at once draws the union of each root's diagram.
        let key = |d: &Diagram, e: &mtlx::export::DiagramEdge| {
            (d.nodes[e.from].path.clone(), d.nodes[e.to].path.clone(), e.input.clone(), e.kind)
        };
        let all: HashSet<_> = diagram.edges.iter().map(|e| key(&diagram, e)).collect();
        let mut union = HashSet::new();
        for r in mtlx::traverse::roots(doc) {
            let one = Diagram::upstream(doc, &[r], DiagramOptions::default());
            union.extend(one.edges.iter().map(|e| key(&one, e)));
        }
        assert_eq!(all, union, "{name}");
        for (i, n) in diagram.nodes.iter().enumerate() {
            if n.kind == NodeKind::InterfaceInput {
                assert!(diagram.edges.iter().any(|e| e.from == i && e.kind == EdgeKind::Interface), "{name}");
            }
        }
    }
    eprintln!("{} documents, {nodes} nodes drawn", docs.len());
    assert!(docs.len() > 150, "only {} documents", docs.len());
    assert!(nodes > 1000, "only {nodes} nodes drawn");
}

// --- The browser -----------------------------------------------------------

fn browser_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/browser")
}

/// Whether node, Chromium and the npm packages are here; a loud skip when
/// not, a failure under CI (where `tests/browser/run.sh` installs them).
fn browser_available() -> bool {
    let chromium =
        std::env::var_os("CHROMIUM").map(PathBuf::from).unwrap_or_else(|| PathBuf::from("/usr/bin/chromium"));
    let node = std::process::Command::new("node").arg("--version").output().is_ok_and(|o| o.status.success());
    let packages = browser_dir().join("node_modules/mermaid/dist/mermaid.min.js").is_file()
        && browser_dir().join("node_modules/playwright-core").is_dir();
    let missing: Vec<&str> = [(!node, "node"), (!chromium.is_file(), "chromium"), (!packages, "npm packages (npm ci)")]
        .iter()
        .filter(|(m, _)| *m)
        .map(|(_, what)| *what)
        .collect();
    if missing.is_empty() {
        return true;
    }
    let message = format!(
        "browser test needs {} (run crates/mtlx/tests/browser/run.sh, which installs them)",
        missing.join(", ")
    );
    if std::env::var_os("CI").is_some() {
        panic!("{message}");
    }
    eprintln!("SKIPPED: {message}");
    false
}

#[test]
fn browser_renders_every_corpus_diagram_and_the_page() {
    let docs = corpus_diagrams();
    if docs.is_empty() || !browser_available() {
        return;
    }
    let dir = tempfile::tempdir().expect("a temporary folder");
    // Every corpus document's diagram of every root, our fixtures in every
    // direction, and one diagram per root of the two examples.
    let mut expected: Vec<(String, usize, usize, usize)> = Vec::new();
    let mut list = Vec::new();
    let mut add = |name: String, diagram: &Diagram, direction: Direction| {
        list.push(serde_json::json!({"name": name, "text": mermaid::render(diagram, direction)}));
        expected.push((name, diagram.nodes.len(), diagram.clusters.len() + 1, diagram.edges.len()));
    };
    for (name, doc) in &docs {
        add(name.clone(), &Diagram::of_document(doc, DiagramOptions::default()), Direction::TD);
    }
    for fixture_name in ["names.mtlx", "nested.mtlx", "functional.mtlx", "cycle.mtlx"] {
        let doc = read_fixture(fixture_name);
        for direction in DIRECTIONS {
            let diagram =
                Diagram::of_document(&doc, DiagramOptions::default().with_into_definitions(true).with_values(true));
            add(format!("{fixture_name} {direction:?}"), &diagram, direction);
        }
    }
    let diagrams_path = dir.path().join("diagrams.json");
    std::fs::write(&diagrams_path, serde_json::to_string(&list).unwrap()).unwrap();

    let (_, page_doc) = docs
        .iter()
        .find(|(n, _)| n.ends_with("nodegraphs/cascade_nodegraphs.mtlx"))
        .expect("cascade_nodegraphs.mtlx in the corpus");
    let page_diagram = Diagram::of_document(page_doc, DiagramOptions::default().with_values(true));
    let page_path = dir.path().join("cascade_nodegraphs.html");
    std::fs::write(&page_path, html::render(&page_diagram, Direction::TD, "cascade_nodegraphs.mtlx")).unwrap();
    let shots = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("diagrams");
    std::fs::create_dir_all(&shots).unwrap();
    let shot = shots.join("cascade_nodegraphs.png");

    let output = std::process::Command::new("node")
        .arg(browser_dir().join("render.mjs"))
        .args([&diagrams_path, &page_path, &shot])
        .output()
        .expect("node runs");
    assert!(output.status.success(), "render.mjs failed: {}", String::from_utf8_lossy(&output.stderr));
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).expect("a JSON report");

    let rendered = report["diagrams"].as_array().expect("diagram reports");
    assert_eq!(rendered.len(), expected.len());
    let mut failures = Vec::new();
    for (entry, (name, nodes, clusters, edges)) in rendered.iter().zip(&expected) {
        if let Some(error) = entry["error"].as_str() {
            failures.push(format!("{name}: {error}"));
            continue;
        }
        // Mermaid drew every node, subgraph (the document's too) and edge.
        let drew = (entry["nodes"].as_u64(), entry["clusters"].as_u64(), entry["edges"].as_u64());
        if drew != (Some(*nodes as u64), Some(*clusters as u64), Some(*edges as u64)) {
            failures.push(format!("{name}: drew {drew:?}; expected {nodes}, {clusters}, {edges}"));
        }
    }
    assert!(failures.is_empty(), "{} of {} diagrams failed:\n{}", failures.len(), expected.len(), failures.join("\n"));

    let page = &report["page"];
    assert_eq!(page["errors"], serde_json::json!([]), "script errors on the page");
    assert_eq!(page["nodes"].as_u64(), Some(page_diagram.nodes.len() as u64));
    assert_eq!(page["edges"].as_u64(), Some(page_diagram.edges.len() as u64));
    assert_eq!(page["tip"]["shown"], true, "hovering a node shows its inputs");
    assert!(page["tip"]["text"].as_str().is_some_and(|t| t.contains(" : ")), "{}", page["tip"]);
    assert_ne!(page["before"], page["zoomed"], "the wheel zooms");
    assert_ne!(page["zoomed"], page["panned"], "dragging pans");
    let png = std::fs::read(&shot).expect("a screenshot");
    assert!(png.starts_with(b"\x89PNG") && png.len() > 10_000, "a real screenshot");
    eprintln!("screenshot: {}", shot.display());
}
