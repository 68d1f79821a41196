//! Grouping nodes into a compound nodegraph: our own fixture for each
//! boundary case, and conformance over the corpus (every root keeps its
//! semantic signature; the output stays valid; grouping inside a nodegraph
//! and dissolving every nodegraph gives back every document root).

use crate::support::signature::signatures;
use crate::support::{corpus_documents, parse_with_library, read_with_library, short, standard_library};
use mtlx::connections::Referrers;
use mtlx::diagnostic::Code;
use mtlx::edit::{GroupError, Grouped, flatten_all_nodegraphs, group};
use mtlx::{Definitions, Document, ElementId, ElementKind, ElementRef, ReadOptions, WriteOptions};
use mtlx::{is_valid, validate};
use std::collections::BTreeMap;

pub const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/group");

pub fn fixture(name: &str) -> Document {
    let path = std::path::Path::new(FIXTURES).join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    parse_with_library(&text)
}

/// Written out and read back, so a test sees the document as a file holds it.
pub fn reread(doc: &Document) -> Document {
    let text = mtlx::write_string(doc, &WriteOptions::default().with_inline_includes(true));
    let mut back = mtlx::read_str(&text, "edited.mtlx", &ReadOptions::default()).expect("the output reads back");
    back.set_library(doc.library_arc().cloned());
    back
}

pub fn attr<'a>(doc: &'a Document, path: &str, name: &str) -> Option<&'a str> {
    doc.find_path(path).and_then(|e| doc.attribute(e, name))
}

/// Attributes an edit must never leave empty.
pub fn residue(doc: &Document) -> Vec<String> {
    let mut out = Vec::new();
    for e in doc.all_elements() {
        for a in ["output", "interfacename", "nodename", "nodegraph"] {
            if doc.attribute(e, a) == Some("") {
                out.push(format!("{} {a}=\"\"", doc.path(e)));
            }
        }
    }
    out
}

/// The errors of a document, as text.
pub fn errors(doc: &Document) -> Vec<String> {
    validate(doc).iter().filter(|d| d.is_error()).map(|d| format!("{:?}: {}", d.code, d.message)).collect()
}

fn mismatches(want: &BTreeMap<String, String>, got: &BTreeMap<String, String>) -> Vec<String> {
    want.iter()
        .filter(|(k, v)| got.get(*k) != Some(v))
        .map(|(k, v)| format!("{k}: want {v}, got {:?}", got.get(k)))
        .collect()
}

/// Reconnects every consumer of each dot to what feeds the dot, and
/// removes it. A dot is the identity: bypassed, what each root computes is
/// what it computed through the dot. (Before dissolving, an output then
/// connects to the new graph by `nodegraph=`, which validation rejects but
/// the signature follows as MaterialX does.)
pub fn bypass_dots(doc: &mut Document, dots: &[ElementId]) {
    for &dot in dots {
        if !doc.is_live(dot) {
            continue;
        }
        let Some(input) = doc.child(dot, "in") else { continue };
        let feed: Vec<(String, String)> = ["nodename", "nodegraph", "output"]
            .iter()
            .filter_map(|&k| doc.attribute(input, k).map(|v| (k.to_owned(), v.to_owned())))
            .collect();
        let consumers: Vec<ElementId> = Referrers::of(doc).ports_on_node(dot).collect();
        for port in consumers {
            for k in ["nodename", "nodegraph", "output"] {
                doc.remove_attribute(port, k).unwrap();
            }
            for (k, v) in &feed {
                doc.set_attribute(port, k, v).unwrap();
            }
        }
        doc.remove(dot).unwrap();
    }
}

fn is_material(doc: &Document, n: ElementId) -> bool {
    doc.attribute(n, "type") == Some("material")
}

/// Sets of document-scope nodes to group: the shader nodes, and each half
/// of the others in document order (materials are roots and stay out).
pub(crate) fn document_scope_sets(doc: &Document) -> Vec<(&'static str, Vec<ElementId>)> {
    let nodes: Vec<ElementId> =
        doc.children(ElementId::ROOT).filter(|&e| doc.kind(e) == ElementKind::Node && !is_material(doc, e)).collect();
    let shaders: Vec<ElementId> =
        nodes.iter().copied().filter(|&n| doc.attribute(n, "type").is_some_and(|t| t.ends_with("shader"))).collect();
    let half = nodes.len().div_ceil(2);
    let mut sets =
        vec![("shaders", shaders), ("first half", nodes[..half].to_vec()), ("second half", nodes[half..].to_vec())];
    sets.retain(|(_, s)| !s.is_empty());
    sets
}

// ----- corpus conformance ------------------------------------------------------

#[test]
fn grouping_at_document_scope_keeps_every_root_and_validity() {
    let docs = corpus_documents();
    let mut failures = Vec::new();
    let (mut groupings, mut roots_checked, mut valid_kept, mut refused_material) = (0, 0, 0, 0);
    for path in &docs {
        let original = read_with_library(path);
        let before = signatures(&original, false);
        let valid_before = is_valid(&validate(&original));
        for (what, set) in document_scope_sets(&original) {
            let mut doc = original.clone();
            let name = doc.unique_child_name(ElementId::ROOT, "grouped");
            let grouped = match group(&mut doc, &set, &name) {
                Ok(g) => g,
                Err(e @ GroupError::OutputNeedsNode { .. }) => {
                    eprintln!("NOTE: {} ({what}): {e}", short(path));
                    refused_material += 1;
                    continue;
                }
                Err(e) => {
                    failures.push(format!("{} ({what}): refused: {e}", short(path)));
                    continue;
                }
            };
            groupings += 1;
            let mut bypassed = doc.clone();
            bypass_dots(&mut bypassed, &grouped.dots);
            let got = signatures(&reread(&bypassed), false);
            let doc = reread(&doc);
            roots_checked += before.len();
            for m in mismatches(&before, &got) {
                failures.push(format!("{} ({what}): {m}", short(path)));
            }
            for r in residue(&doc) {
                failures.push(format!("{} ({what}): residue {r}", short(path)));
            }
            if valid_before {
                let errs = errors(&doc);
                if errs.is_empty() {
                    valid_kept += 1;
                } else {
                    failures.push(format!("{} ({what}): invalid after grouping: {}", short(path), errs.join("; ")));
                }
            }
        }
    }
    eprintln!(
        "grouped {groupings} node sets, {roots_checked} roots checked, {valid_kept} valid documents stayed valid, \
         {refused_material} refused (a material output)"
    );
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
    if !docs.is_empty() {
        assert!(groupings > 100, "only {groupings} groupings");
    }
}

#[test]
fn grouping_inside_a_nodegraph_then_dissolving_gives_back_every_document_root() {
    let docs = corpus_documents();
    let mut failures = Vec::new();
    let mut groupings = 0;
    for path in &docs {
        let original = read_with_library(path);
        let graphs: Vec<ElementId> = {
            let defs = Definitions::of(&original);
            original
                .all_elements()
                .filter(|&e| original.kind(e) == ElementKind::NodeGraph && !defs.is_functional(ElementRef::local(e)))
                .collect()
        };
        let mut reference = original.clone();
        flatten_all_nodegraphs(&mut reference).unwrap();
        let want: BTreeMap<String, String> = signatures(&reread(&reference), false);
        for g in graphs {
            let nodes: Vec<ElementId> =
                original.children(g).filter(|&e| original.kind(e) == ElementKind::Node).collect();
            if nodes.is_empty() {
                continue;
            }
            let set = &nodes[..nodes.len().div_ceil(2)];
            let mut doc = original.clone();
            let name = doc.unique_child_name(g, "half");
            let grouped = match group(&mut doc, set, &name) {
                Ok(g) => g,
                Err(e @ GroupError::OutputNeedsNode { .. }) => {
                    eprintln!("NOTE: {} ({}): {e}", short(path), original.path(g));
                    continue;
                }
                Err(e) => {
                    failures.push(format!("{} ({}): refused: {e}", short(path), original.path(g)));
                    continue;
                }
            };
            groupings += 1;
            if !errors(&original).is_empty() || errors(&reread(&doc)).is_empty() {
                // valid in, valid out
            } else {
                failures.push(format!(
                    "{} ({}): invalid after grouping: {:?}",
                    short(path),
                    original.path(g),
                    errors(&reread(&doc))
                ));
            }
            flatten_all_nodegraphs(&mut doc).unwrap();
            bypass_dots(&mut doc, &grouped.dots);
            let got = signatures(&reread(&doc), false);
            for m in mismatches(&want, &got) {
                failures.push(format!("{} ({}): {m}", short(path), original.path(g)));
            }
        }
    }
    eprintln!("grouped half of {groupings} nodegraphs");
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
    if !docs.is_empty() {
        assert!(groupings > 50, "only {groupings} groupings");
    }
}

// ----- fixtures -------------------------------------------------------------------

fn scene() -> Option<Document> {
    standard_library()?;
    Some(fixture("scene.mtlx"))
}

fn ids(doc: &Document, paths: &[&str]) -> Vec<ElementId> {
    paths.iter().map(|p| doc.find_path(p).unwrap_or_else(|| panic!("{p}"))).collect()
}

#[test]
fn crossing_connections_become_shared_interface_ports() {
    let Some(mut doc) = scene() else { return };
    let before = signatures(&doc, false);
    let nodes = ids(&doc, &["scaled", "tinted", "split"]);
    let Grouped { graph, inputs, outputs, dots } = group(&mut doc, &nodes, "mid").unwrap();
    assert_eq!(doc.path(graph), "mid");
    // `base` feeds scaled/in1 and tinted/in2: one interface input for both.
    assert_eq!(inputs.len(), 1);
    assert_eq!(attr(&doc, "mid/in1", "nodename"), Some("base"));
    assert_eq!(attr(&doc, "mid/scaled/in1", "interfacename"), Some("in1"));
    assert_eq!(attr(&doc, "mid/tinted/in2", "interfacename"), Some("in1"));
    assert_eq!(attr(&doc, "mid/tinted/in2", "nodename"), None);
    // Inner connections and values stay as they were.
    assert_eq!(attr(&doc, "mid/tinted/in1", "nodename"), Some("scaled"));
    assert_eq!(attr(&doc, "mid/scaled/in2", "value"), Some("2"));
    // tinted feeds the shader and a document output: one graph output;
    // each named output of split gets its own.
    assert_eq!(outputs.len(), 4);
    assert_eq!(attr(&doc, "mid/tinted_out", "nodename"), Some("tinted"));
    assert_eq!(attr(&doc, "mid/split_outr", "output"), Some("outr"));
    assert_eq!(attr(&doc, "mid/split_outr", "type"), Some("float"));
    assert_eq!(attr(&doc, "shader/specular_color", "nodegraph"), Some("mid"));
    assert_eq!(attr(&doc, "shader/specular_color", "output"), Some("tinted_out"));
    assert_eq!(attr(&doc, "shader/specular_color", "nodename"), None);
    assert_eq!(attr(&doc, "joined/in3", "output"), Some("split_outr"));
    // The document output reaches the graph through a dot.
    assert_eq!(dots.len(), 1);
    assert_eq!(attr(&doc, "tint_out", "nodename"), Some("mid_tinted_out"));
    assert_eq!(doc.category(dots[0]), "dot");
    assert_eq!(attr(&doc, "mid_tinted_out/in", "nodegraph"), Some("mid"));
    // Interface inputs first, then nodes, then outputs.
    let order: Vec<&str> = doc.children(graph).map(|c| doc.category(c)).collect();
    assert_eq!(order, ["input", "multiply", "add", "separate3", "output", "output", "output", "output"]);
    assert!(errors(&reread(&doc)).is_empty(), "{:?}", errors(&reread(&doc)));
    assert!(residue(&doc).is_empty());
    let mut bypassed = doc.clone();
    bypass_dots(&mut bypassed, &dots);
    let got = signatures(&bypassed, false);
    assert!(mismatches(&before, &got).is_empty(), "{:?}", mismatches(&before, &got));
}

#[test]
fn bindings_to_the_enclosing_interface_are_passed_on() {
    let Some(mut doc) = scene() else { return };
    let mut reference = doc.clone();
    flatten_all_nodegraphs(&mut reference).unwrap();
    let want = signatures(&reread(&reference), false);
    let nodes = ids(&doc, &["graph/dim", "graph/colour"]);
    let grouped = group(&mut doc, &nodes, "inner").unwrap();
    // dim/in2 and colour/in2 were bound to graph's gain and tone.
    assert_eq!(attr(&doc, "graph/inner/gain", "interfacename"), Some("gain"));
    assert_eq!(attr(&doc, "graph/inner/tone", "interfacename"), Some("tone"));
    assert_eq!(attr(&doc, "graph/inner/dim/in2", "interfacename"), Some("gain"));
    assert_eq!(attr(&doc, "graph/inner/in1", "nodename"), Some("picture"));
    // blend (left outside) still uses gain directly.
    assert_eq!(attr(&doc, "graph/blend/mix", "interfacename"), Some("gain"));
    assert_eq!(attr(&doc, "graph/blend/bg", "nodegraph"), Some("inner"));
    // graph's own output `dimmed` goes through a dot.
    assert_eq!(attr(&doc, "graph/dimmed", "nodename"), Some("inner_dim_out"));
    assert!(errors(&reread(&doc)).is_empty(), "{:?}", errors(&reread(&doc)));
    // Dissolving everything gives back what dissolving the original gives.
    flatten_all_nodegraphs(&mut doc).unwrap();
    bypass_dots(&mut doc, &grouped.dots);
    let got = signatures(&reread(&doc), false);
    assert!(mismatches(&want, &got).is_empty(), "{:?}", mismatches(&want, &got));
}

#[test]
fn dissolving_the_new_graph_undoes_the_grouping() {
    let Some(mut doc) = scene() else { return };
    let before = signatures(&doc, false);
    let nodes = ids(&doc, &["base", "scaled"]);
    let grouped = group(&mut doc, &nodes, "pair").unwrap();
    assert!(grouped.dots.is_empty());
    assert_eq!(grouped.inputs.len(), 0, "nothing outside feeds base or scaled");
    mtlx::edit::flatten_nodegraph(&mut doc, grouped.graph).unwrap();
    let doc = reread(&doc);
    let after = signatures(&doc, false);
    for (k, v) in &before {
        assert_eq!(after.get(k), Some(v), "{k}");
    }
    assert_eq!(attr(&doc, "tinted/in1", "nodename"), Some("scaled"));
}

#[test]
fn groupings_that_cannot_be_made_are_refused() {
    let Some(mut doc) = scene() else { return };
    let a = ids(&doc, &["scaled", "graph/dim"]);
    assert!(matches!(group(&mut doc, &a, "g"), Err(GroupError::NotSiblings { .. })));
    let b = ids(&doc, &["scaled", "tint_out"]);
    assert!(matches!(group(&mut doc, &b, "g"), Err(GroupError::NotANode(p)) if p == "tint_out"));
    let c = ids(&doc, &["scaled"]);
    assert!(matches!(group(&mut doc, &c, "tinted"), Err(GroupError::NameTaken { .. })));
    assert!(matches!(group(&mut doc, &c, "1st"), Err(GroupError::InvalidName(_))));
    assert!(matches!(group(&mut doc, &[], "g"), Err(GroupError::Empty)));
    // Nothing changed.
    assert_eq!(doc.parent(c[0]), Some(ElementId::ROOT));
}

#[test]
fn a_document_scope_interfacename_is_carried_as_materialx_reads_it() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("document_input.mtlx");
    let before = signatures(&doc, false);
    let codes = |doc: &Document| validate(doc).iter().filter(|d| d.is_error()).map(|d| d.code).collect::<Vec<_>>();
    assert_eq!(codes(&doc), [Code::DocumentInput, Code::NoSuchInterfaceInput, Code::NoSuchInterfaceInput]);
    let nodes = ids(&doc, &["tinted", "brightened"]);
    let grouped = group(&mut doc, &nodes, "g").unwrap();
    // Left as they were, both bindings would name an input of `g` that is not
    // there (MaterialX: "Interface name not found"). One interface input
    // takes the document input's value and qualifiers for both.
    assert_eq!(grouped.inputs.len(), 1);
    assert_eq!(attr(&doc, "g/tint", "value"), Some("0.2, 0.4, 0.6"));
    assert_eq!(attr(&doc, "g/tint", "colorspace"), Some("srgb_texture"));
    assert_eq!(attr(&doc, "g/tint", "type"), Some("color3"));
    assert_eq!(attr(&doc, "g/tint", "interfacename"), None);
    assert_eq!(attr(&doc, "g/tinted/in1", "interfacename"), Some("tint"));
    assert_eq!(attr(&doc, "g/brightened/in1", "interfacename"), Some("tint"));
    // The document's own <input> stays (whatever else names it still may).
    assert_eq!(attr(&doc, "tint", "value"), Some("0.2, 0.4, 0.6"));
    let mut bypassed = doc.clone();
    bypass_dots(&mut bypassed, &grouped.dots);
    let got = signatures(&reread(&bypassed), false);
    let doc = reread(&doc);
    assert_eq!(codes(&doc), [Code::DocumentInput], "only the document input itself is left to reject");
    assert!(mismatches(&before, &got).is_empty(), "{:?}", mismatches(&before, &got));
}
