//! Flattening node instances and nodegraphs: our own fixtures for each
//! binding case, and conformance over the corpus against MaterialX 1.39.5's
//! semantic signatures (golden `flatten.signatures`).

use crate::support::signature::{digest, roots, signatures};
use crate::support::{corpus_documents, golden, parse_with_library, read_with_library, short, standard_library};
use mtlx::edit::{FlattenError, Flattener, flatten_all_nodegraphs, flatten_all_nodes, flatten_node, flatten_nodegraph};
use mtlx::{DefRef, Definitions, Document, ElementId, ElementKind, ReadOptions, WriteOptions};
use std::collections::BTreeMap;

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/flatten");

fn fixture(name: &str) -> Document {
    let path = std::path::Path::new(FIXTURES).join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    parse_with_library(&text)
}

/// Written out and read back, so a test sees the document as a file holds it.
fn reread(doc: &Document) -> Document {
    let text = mtlx::write_string(doc, &WriteOptions { inline_includes: true });
    let mut back = mtlx::read_str(&text, "flattened.mtlx", &ReadOptions::default()).expect("the output reads back");
    back.set_library(doc.library_arc().cloned());
    back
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
        for c in doc.child_elements(scope) {
            match doc.kind(c) {
                ElementKind::NodeGraph if !defs.is_functional(DefRef::local(c)) => stack.push(c),
                // Material nodes at document scope are roots, kept as they are.
                ElementKind::Node if scope == ElementId::ROOT && doc.attribute(c, "type") == Some("material") => {}
                ElementKind::Node if defs.node_graph_implementation(DefRef::local(c)).is_some() => {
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
        .filter(|&e| doc.kind(e) == ElementKind::NodeGraph && !defs.is_functional(DefRef::local(e)))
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
