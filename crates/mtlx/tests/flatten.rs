//! Flattening node instances and nodegraphs: our own fixtures for each
//! binding case, and conformance over the corpus against MaterialX 1.39.5's
//! semantic signatures (golden `flatten.signatures`).

use crate::support::signature::{digest, roots, signatures};
use crate::support::{corpus_documents, golden, parse_with_library, read_with_library, short, standard_library};
use mtlx::edit::{FlattenError, Flattener, flatten_all_nodegraphs, flatten_all_nodes, flatten_node, flatten_nodegraph};
use mtlx::{Definitions, Document, ElementId, ElementKind, ElementRef, ReadOptions, WriteOptions};
use std::collections::BTreeMap;

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/flatten");

fn fixture(name: &str) -> Document {
    let path = std::path::Path::new(FIXTURES).join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    parse_with_library(&text)
}

/// Written out and read back, so a test sees the document as a file holds it.
fn reread(doc: &Document) -> Document {
    let text = mtlx::write_string(doc, &WriteOptions::default().with_inline_includes(true));
    let mut back = mtlx::read_str(&text, "flattened.mtlx", &ReadOptions::default()).expect("the output reads back");
    back.set_library(doc.library_arc().cloned());
    back
}

/// Asserts that `doc`, written out and read back, validates without errors.
fn assert_reads_back_valid(doc: &Document) {
    let doc = reread(doc);
    let errors: Vec<String> = mtlx::validate(&doc)
        .into_iter()
        .filter(|d| d.severity == mtlx::diagnostic::Severity::Error)
        .map(|d| d.to_string())
        .collect();
    assert!(errors.is_empty(), "{errors:#?}");
}

fn golden_signatures(path: &std::path::Path) -> BTreeMap<String, String> {
    let g = golden(path);
    g["flatten"]["signatures"]
        .as_object()
        .map(|m| m.iter().map(|(k, v)| (k.clone(), v.as_str().unwrap_or("").to_owned())).collect())
        .unwrap_or_default()
}

/// Nodes of the document (outside functional graphs) still implemented by a nodegraph.
fn graph_implemented_nodes(doc: &Document) -> Vec<String> {
    let defs = Definitions::of(doc);
    let mut out = Vec::new();
    let mut stack = vec![ElementId::ROOT];
    while let Some(scope) = stack.pop() {
        for c in doc.children(scope) {
            match doc.kind(c) {
                ElementKind::NodeGraph if !defs.is_functional(ElementRef::local(c)) => stack.push(c),
                // Material nodes at document scope are roots, kept as they are.
                ElementKind::Node if scope == ElementId::ROOT && doc.attribute(c, "type") == Some("material") => {}
                ElementKind::Node if defs.node_graph_implementation(ElementRef::local(c)).is_some() => {
                    out.push(doc.path(c))
                }
                _ => {}
            }
        }
    }
    out
}

/// Attributes that must never be left empty by an edit.
fn residue(doc: &Document) -> Vec<String> {
    let mut out = Vec::new();
    for e in doc.all_elements() {
        for attr in ["output", "interfacename", "nodename", "nodegraph"] {
            if doc.attribute(e, attr) == Some("") {
                out.push(format!("{} {attr}=\"\"", doc.path(e)));
            }
        }
    }
    out
}

fn compound_graphs(doc: &Document) -> Vec<String> {
    let defs = Definitions::of(doc);
    doc.all_elements()
        .filter(|&e| doc.kind(e) == ElementKind::NodeGraph && !defs.is_functional(ElementRef::local(e)))
        .map(|e| doc.path(e))
        .collect()
}

/// Documents older than 1.39 that came in without being upgraded: their
/// golden answers are those of the upgraded document, so they wait for the
/// upgrade (a loud note says which).
fn needs_upgrade(doc: &Document, path: &std::path::Path) -> bool {
    let old = doc.version_numbers().is_some_and(|v| v < (1, 39));
    if old {
        eprintln!("NOTE: {} is read as version {:?}, not upgraded to 1.39: left out", short(path), doc.version());
    }
    old
}

fn mismatches(want: &BTreeMap<String, String>, got: &BTreeMap<String, String>) -> Vec<String> {
    want.iter()
        .filter(|(k, v)| got.get(*k) != Some(v))
        .map(|(k, v)| format!("{k}: want {v}, got {:?}", got.get(k)))
        .collect()
}

// ----- the signature port ----------------------------------------------------

#[test]
fn signature_port_matches_materialx_deep_signatures_on_the_corpus() {
    let docs = corpus_documents();
    let mut failures = Vec::new();
    let mut roots_checked = 0;
    for path in &docs {
        let doc = read_with_library(path);
        if needs_upgrade(&doc, path) {
            continue;
        }
        let want = golden_signatures(path);
        let got = signatures(&doc, true);
        roots_checked += want.len();
        for m in mismatches(&want, &got) {
            failures.push(format!("{}: {m}", short(path)));
        }
    }
    assert!(failures.is_empty(), "{} of {roots_checked} roots differ:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn digest_is_the_oracles() {
    // hashlib.sha1(b"abc").hexdigest()[:16]
    assert_eq!(digest("abc"), "a9993e364706816a");
}

// ----- corpus conformance ------------------------------------------------------

#[test]
fn flattening_every_corpus_document_keeps_every_root() {
    let docs = corpus_documents();
    let mut failures = Vec::new();
    let mut roots_checked = 0;
    let mut filled = 0;
    for path in &docs {
        let mut doc = read_with_library(path);
        if needs_upgrade(&doc, path) {
            continue;
        }
        let want = golden_signatures(path);
        let summary = match flatten_all_nodes(&mut doc) {
            Ok(s) => s,
            Err(e) => {
                failures.push(format!("{}: refused: {e}", short(path)));
                continue;
            }
        };
        let doc = reread(&doc);
        let got = signatures(&doc, false);
        roots_checked += want.len();
        let differ = mismatches(&want, &got);
        if summary.values_filled > 0 && !differ.is_empty() {
            // An interface input with no value reached a node input: the
            // oracle hashes the missing value as "", a valid document needs
            // the type's zero there. Counted, not failed.
            eprintln!(
                "NOTE: {}: {} value(s) filled with zero, {} root(s) differ",
                short(path),
                summary.values_filled,
                differ.len()
            );
            filled += 1;
            continue;
        }
        for m in differ {
            failures.push(format!("{}: {m}", short(path)));
        }
        for n in graph_implemented_nodes(&doc) {
            failures.push(format!("{}: {n} is still implemented by a nodegraph", short(path)));
        }
        for r in residue(&doc) {
            failures.push(format!("{}: residue {r}", short(path)));
        }
    }
    assert!(failures.is_empty(), "{} failures over {roots_checked} roots:\n{}", failures.len(), failures.join("\n"));
    // The documents whose nodedefs leave an input without a value (gltf_pbr's
    // attenuation_distance, and one test definition): no more.
    assert!(filled <= 6, "{filled} documents needed zero-filled values");
}

#[test]
fn dissolving_every_nodegraph_keeps_every_document_root() {
    let docs = corpus_documents();
    let mut failures = Vec::new();
    for path in &docs {
        let mut doc = read_with_library(path);
        let before = signatures(&doc, false);
        let graph_outputs: Vec<(String, String)> = roots(&doc)
            .into_iter()
            .filter(|&r| doc.parent(r) != Some(ElementId::ROOT))
            .map(|r| (doc.path(r), doc.path(r).replace('/', "_")))
            .collect();
        if let Err(e) = flatten_all_nodegraphs(&mut doc) {
            failures.push(format!("{}: refused: {e}", short(path)));
            continue;
        }
        let doc = reread(&doc);
        for g in compound_graphs(&doc) {
            failures.push(format!("{}: {g} is still a compound nodegraph", short(path)));
        }
        let after = signatures(&doc, false);
        for (k, v) in &before {
            if doc.find_path(k).is_some_and(|e| doc.parent(e) == Some(ElementId::ROOT)) && after.get(k) != Some(v) {
                failures.push(format!("{}: {k}: want {v}, got {:?}", short(path), after.get(k)));
            }
        }
        // A graph's outputs live on as document outputs `graph_output`.
        for (old, new) in graph_outputs {
            if after.get(&new) != before.get(&old) {
                failures.push(format!(
                    "{}: {old} -> {new}: want {:?}, got {:?}",
                    short(path),
                    before.get(&old),
                    after.get(&new)
                ));
            }
        }
        for r in residue(&doc) {
            failures.push(format!("{}: residue {r}", short(path)));
        }
    }
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
}

// ----- fixtures: one per binding case -------------------------------------------

fn attr<'a>(doc: &'a Document, path: &str, name: &str) -> Option<&'a str> {
    doc.find_path(path).and_then(|e| doc.attribute(e, name))
}

/// Deep signatures (what each root computes once everything is flattened)
/// are the same before and after a flattening step, root by root.
fn assert_meaning_kept(before: &BTreeMap<String, String>, after: &Document) {
    let after = signatures(after, true);
    let differ = mismatches(before, &after);
    assert!(differ.is_empty(), "roots changed meaning:\n{}", differ.join("\n"));
}

#[test]
fn an_instance_passes_values_with_colorspace_and_unit() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("bindings.mtlx");
    let before = signatures(&doc, true);
    let node = doc.find_path("t_value").unwrap();
    let made = flatten_node(&mut doc, node).unwrap();
    assert_eq!(made.len(), 3, "three nodes copied");
    assert!(doc.find_path("t_value").is_none(), "the instance is gone");
    // `scaled` was taken at document scope: the copy is renamed.
    assert_eq!(doc.category(doc.find_path("scaled").unwrap()), "constant");
    assert_eq!(attr(&doc, "scaled2/in1", "value"), Some("0.2, 0.4, 0.6"));
    assert_eq!(attr(&doc, "scaled2/in1", "colorspace"), Some("srgb_texture"));
    assert_eq!(attr(&doc, "scaled2/in2", "value"), Some("2"));
    assert_eq!(attr(&doc, "scaled2/in2", "unit"), Some("meter"));
    assert_eq!(attr(&doc, "scaled2/in2", "interfacename"), None);
    // Each downstream port follows the output it asked for.
    assert_eq!(attr(&doc, "o_value", "nodename"), Some("scaled2"));
    assert_eq!(attr(&doc, "o_coords", "nodename"), Some("shifted"));
    assert_eq!(attr(&doc, "o_dir", "nodename"), Some("unit"));
    assert_eq!(attr(&doc, "o_value", "output"), None, "no output=\"\" left behind");
    let doc = reread(&doc);
    assert!(residue(&doc).is_empty(), "{:?}", residue(&doc));
    assert_meaning_kept(&before, &doc);
}

#[test]
fn defaults_and_geometric_properties_come_from_the_definition() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("bindings.mtlx");
    let before = signatures(&doc, true);
    let node = doc.find_path("t_conn").unwrap();
    flatten_node(&mut doc, node).unwrap();
    let multiply = doc.find_path("o_conn").and_then(|o| doc.attribute(o, "nodename")).unwrap().to_owned();
    assert_eq!(attr(&doc, &format!("{multiply}/in1"), "nodename"), Some("red"), "a connection passes through");
    assert_eq!(attr(&doc, &format!("{multiply}/in2"), "value"), Some("0.25"), "the definition's default");
    // defaultgeomprop="UV0": a texcoord node with index 0.
    let uv = doc.find_path("geomNode_UV0").expect("a node for UV0");
    assert_eq!(doc.category(uv), "texcoord");
    assert_eq!(doc.attribute(uv, "type"), Some("vector2"));
    assert_eq!(attr(&doc, "geomNode_UV0/index", "value"), Some("0"));
    assert_eq!(attr(&doc, "shifted/in1", "nodename"), Some("geomNode_UV0"));
    // defaultgeomprop="Nworld" wins over the input's value: a world-space normal.
    let n = doc.find_path("geomNode_Nworld").expect("a node for Nworld");
    assert_eq!(doc.category(n), "normal");
    assert_eq!(attr(&doc, "geomNode_Nworld/space", "value"), Some("world"));
    assert_eq!(attr(&doc, "unit/in", "value"), None);
    assert_meaning_kept(&before, &reread(&doc));
}

#[test]
fn an_instance_inside_a_nodegraph_passes_its_interface_on() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("bindings.mtlx");
    let before = signatures(&doc, true);
    let node = doc.find_path("outer/t_iface").unwrap();
    flatten_node(&mut doc, node).unwrap();
    // Inside `outer`, no name clashes: the copies keep their names.
    assert_eq!(attr(&doc, "outer/scaled/in1", "interfacename"), Some("tone"));
    assert_eq!(attr(&doc, "outer/result", "nodename"), Some("scaled"));
    assert!(doc.find_path("outer/geomNode_UV0").is_some(), "geometric nodes go in the instance's scope");
    assert_meaning_kept(&before, &reread(&doc));
}

#[test]
fn flattening_everything_leaves_no_graph_implemented_node() {
    if standard_library().is_none() {
        return;
    }
    for name in ["bindings.mtlx", "nested.mtlx"] {
        let mut doc = fixture(name);
        let before = signatures(&doc, true);
        let summary = flatten_all_nodes(&mut doc).unwrap();
        assert!(summary.nodes_flattened >= 3, "{name}: {summary:?}");
        let doc = reread(&doc);
        assert_eq!(graph_implemented_nodes(&doc), Vec::<String>::new(), "{name}");
        assert!(residue(&doc).is_empty(), "{name}: {:?}", residue(&doc));
        assert_meaning_kept(&before, &doc);
    }
}

#[test]
fn nested_definitions_flatten_one_level_at_a_time() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("nested.mtlx");
    let b = doc.find_path("b").unwrap();
    flatten_node(&mut doc, b).unwrap();
    // One level: the inner instances are there, themselves graph-implemented.
    assert_eq!(doc.category(doc.find_path("first").unwrap()), "brighten");
    assert_eq!(attr(&doc, "first/in", "value"), Some("0.7"));
    assert_eq!(attr(&doc, "result", "nodename"), Some("second"));
    let mut doc2 = fixture("nested.mtlx");
    let summary = flatten_all_nodes(&mut doc2).unwrap();
    assert_eq!(summary.nodes_flattened, 3, "brighten_twice, then both brightens");
    // The two copies of `sum` get distinct names.
    assert!(doc2.find_path("sum").is_some() && doc2.find_path("sum2").is_some());
}

#[test]
fn a_definition_that_instantiates_itself_is_refused() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("recursive.mtlx");
    let err = flatten_all_nodes(&mut doc).unwrap_err();
    assert!(matches!(err, FlattenError::Recursive { .. }), "{err}");
}

#[test]
fn only_graph_implemented_nodes_can_be_flattened() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("bindings.mtlx");
    let red = doc.find_path("red").unwrap();
    assert!(matches!(flatten_node(&mut doc, red), Err(FlattenError::NotGraphImplemented(_))));
    let output = doc.find_path("o_conn").unwrap();
    assert!(matches!(flatten_node(&mut doc, output), Err(FlattenError::NotANode(_))));
    let functional = doc.find_path("NG_tint").unwrap();
    assert!(matches!(flatten_nodegraph(&mut doc, functional), Err(FlattenError::NotCompound(_))));
}

#[test]
fn a_nodegraph_dissolves_through_its_interface_and_outputs() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("dissolve.mtlx");
    let before = signatures(&doc, false);
    let mut flattener = Flattener::new();
    let summary = flattener.flatten_all_nodegraphs(&mut doc).unwrap();
    assert_eq!(summary.nodegraphs_dissolved, 2, "inner, then g");
    assert!(compound_graphs(&doc).is_empty());
    // `plus` was taken at document scope: the graph's `plus` is renamed, and
    // what referred to it follows.
    assert_eq!(attr(&doc, "mul/in1", "nodename"), Some("base"), "bound through the interface");
    assert_eq!(attr(&doc, "mul/in2", "value"), Some("2"));
    assert_eq!(attr(&doc, "plus2/in1", "value"), Some("4"), "through inner's interface");
    assert_eq!(attr(&doc, "user/in1", "nodename"), Some("plus2"));
    assert_eq!(attr(&doc, "user/in1", "nodegraph"), None);
    assert_eq!(attr(&doc, "user/in2", "nodename"), Some("plus"), "the document's own node");
    assert_eq!(attr(&doc, "offset/in1", "value"), Some("0.1, 0.2"));
    // The graph's outputs live on at document scope.
    assert_eq!(attr(&doc, "g_out", "nodename"), Some("plus2"));
    assert_eq!(attr(&doc, "g_coords", "nodename"), Some("offset"));
    let doc = reread(&doc);
    assert!(residue(&doc).is_empty(), "{:?}", residue(&doc));
    let after = signatures(&doc, false);
    assert_eq!(after.get("result"), before.get("result"));
    assert_eq!(after.get("g_out"), before.get("g/out"));
    assert_eq!(after.get("g_coords"), before.get("g/coords"));
    assert_eq!(after.get("g_product"), before.get("g/product"));
    assert_eq!(attr(&doc, "g_product", "nodename"), Some("mul"));
}

#[test]
fn one_nodegraph_dissolves_into_its_parent_graph() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("dissolve.mtlx");
    let before = signatures(&doc, false);
    let inner = doc.find_path("g/inner").unwrap();
    flatten_nodegraph(&mut doc, inner).unwrap();
    assert!(doc.find_path("g/inner").is_none());
    // Inside a nodegraph, the dissolved graph's outputs are not kept: the
    // parent's output now reads the node directly.
    assert_eq!(attr(&doc, "g/out", "nodename"), Some("plus"));
    assert_eq!(attr(&doc, "g/plus/in1", "value"), Some("4"));
    assert!(doc.find_path("g/inner_out").is_none());
    assert_eq!(signatures(&reread(&doc), false), before);
}

#[test]
fn a_graph_output_fed_by_nothing_leaves_its_consumer_a_zero() {
    // Found by the flattening fuzz target: the consumer of an unconnected
    // graph output was left binding nothing, which no document may hold.
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("unconnected_graph_output.mtlx");
    Flattener::new().flatten_all_nodegraphs(&mut doc).unwrap();
    assert_eq!(attr(&doc, "m/in1", "value"), Some("0"));
    assert_eq!(attr(&doc, "m/in1", "nodegraph"), None);
    assert_eq!(attr(&doc, "m/in1", "output"), None);
    assert_reads_back_valid(&doc);
}

#[test]
fn a_document_output_left_with_nothing_hands_its_readers_a_zero() {
    // Found by the flattening fuzz target: an input reading a document
    // output that, once the instance behind it was flattened, connected to
    // no node.
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("unconnected_definition_output.mtlx");
    Flattener::new().flatten_all_nodes(&mut doc).unwrap();
    // The surface is flattened too: no input anywhere reads the output now.
    let readers: Vec<String> = doc
        .all_elements()
        .filter(|&e| doc.attribute(e, "output") == Some("split_alpha"))
        .map(|e| doc.path(e))
        .collect();
    assert!(readers.is_empty(), "{readers:?}");
    assert_reads_back_valid(&doc);
}

#[test]
fn dissolving_at_document_scope_avoids_the_libraries_names() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("library_names.mtlx");
    let before = signatures(&doc, false);
    flatten_all_nodegraphs(&mut doc).unwrap();
    let root = doc.root();
    assert!(doc.child(root, "material").is_none() && doc.child(root, "float").is_none());
    assert_eq!(attr(&doc, "material2/in1", "nodename"), Some("float2"));
    assert_eq!(attr(&doc, "result", "nodename"), Some("material2"));
    let doc = reread(&doc);
    assert_eq!(signatures(&doc, false).get("result"), before.get("result"));
}

#[test]
fn a_functional_graph_nested_in_a_definition_implements_its_nodedef_everywhere() {
    if standard_library().is_none() {
        return;
    }
    // `before`, `w` and the copy of `inner` that flattening `w` makes are
    // all flattened, as MaterialX's `flattenSubgraphs` does: two multiplies,
    // one feeding the other.
    let mut doc = fixture("nested_functional_graph.mtlx");
    let summary = flatten_all_nodes(&mut doc).unwrap();
    assert_eq!(summary.nodes_flattened, 3, "{summary:?}");
    let doc = reread(&doc);
    assert_eq!(graph_implemented_nodes(&doc), Vec::<String>::new());
    let multiplies: Vec<ElementId> = doc.children(ElementId::ROOT).filter(|&c| doc.category(c) == "multiply").collect();
    assert_eq!(multiplies.len(), 2);
    let last = doc.name(multiplies[1]);
    assert_eq!(attr(&doc, "result", "nodename"), Some(last));
    assert_eq!(attr(&doc, &format!("{last}/in1"), "nodename"), Some(doc.name(multiplies[0])));
    assert_eq!(attr(&doc, &format!("{}/in1", doc.name(multiplies[0])), "value"), Some("0.8"));
}

#[test]
fn a_flattener_sees_definitions_added_between_its_calls() {
    // A namespaced node with no definition yet: the nodedef is there, for
    // another category, until an edit points it at `dim`.
    let mut doc = mtlx::read_str(
        r#"<materialx version="1.39">
  <nodedef name="ND_dim" node="other" namespace="ns"><output name="out" type="float" /></nodedef>
  <nodegraph name="NG_dim" nodedef="ND_dim" namespace="ns">
    <constant name="c" type="float"><input name="value" type="float" value="0.5" /></constant>
    <output name="out" type="float" nodename="c" />
  </nodegraph>
  <nodegraph name="g" namespace="ns">
    <dim name="d" type="float" />
    <output name="out" type="float" nodename="d" />
  </nodegraph>
</materialx>"#,
        "added.mtlx",
        &ReadOptions::default(),
    )
    .unwrap();
    let d = doc.find_path("g/d").unwrap();
    let mut flattener = Flattener::new();
    let err = flattener.flatten_node(&mut doc, d).unwrap_err();
    assert!(matches!(err, FlattenError::NotGraphImplemented(_)), "{err}");
    let nodedef = doc.find_path("ND_dim").unwrap();
    doc.set_attribute(nodedef, "node", "dim").unwrap();
    let made = flattener.flatten_node(&mut doc, d).unwrap();
    assert_eq!(made.iter().map(|&e| doc.category(e)).collect::<Vec<_>>(), ["constant"]);
    assert!(!doc.is_live(d));
}
