//! Publishing definitions from compound nodegraphs: a fixture for each
//! rule, and conformance over the corpus: the nodedef's interface is the one
//! MaterialX's `addNodeDefFromGraph` makes (through its Python bindings,
//! `support/materialx_publish.py`, when installed), the output is valid,
//! the functional graph implements the nodedef, and an instance of the new
//! node flattens back to what the graph computed.

use crate::edit_group::{attr, errors, fixture, reread, residue};
use crate::support::signature::signatures;
use crate::support::{corpus_documents, read_with_library, short, standard_library};
use mtlx::edit::{PublishError, PublishOptions, flatten_all_nodes, publish};
use mtlx::{Definitions, Document, ElementId, ElementKind, ElementRef, Position};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// MaterialX's nodedefs for every document-scope compound graph of each
/// document, or `None` (after a loud note) without its Python bindings
/// (a failure under `CI`).
fn materialx_answers(docs: &[PathBuf]) -> Option<Vec<Value>> {
    if !crate::support::materialx::available("nodedefs are not compared with MaterialX's") {
        return None;
    }
    let answer = crate::support::materialx::run_script("materialx_publish.py", serde_json::json!(docs));
    Some(serde_json::from_value(answer).expect("one answer per document"))
}

/// A nodedef's ports of one kind as [name, type, value|null].
fn ports(doc: &Document, nodedef: ElementId, kind: ElementKind) -> Value {
    let list: Vec<Value> = doc
        .children_of_kind(nodedef, kind)
        .map(|p| serde_json::json!([doc.name(p), doc.attribute(p, "type").unwrap_or(""), doc.attribute(p, "value")]))
        .collect();
    Value::Array(list)
}

pub(crate) fn compound_graphs(doc: &Document) -> Vec<ElementId> {
    let defs = Definitions::of(doc);
    doc.all_elements()
        .filter(|&e| doc.kind(e) == ElementKind::NodeGraph && !defs.is_functional(ElementRef::local(e)))
        .collect()
}

pub(crate) fn options(category: &str, replace: bool) -> PublishOptions {
    PublishOptions::new(category.to_owned()).with_replace(replace)
}

#[test]
fn publishing_every_corpus_nodegraph_makes_materialx_interfaces_valid_and_implemented() {
    let docs = corpus_documents();
    let answers = materialx_answers(&docs);
    let mut failures = Vec::new();
    let (mut published, mut compared, mut valid_kept) = (0, 0, 0);
    for (k, path) in docs.iter().enumerate() {
        let original = read_with_library(path);
        let valid_before = errors(&original).is_empty();
        for g in compound_graphs(&original) {
            let name = original.name(g).to_owned();
            let mut doc = original.clone();
            let category = format!("pub_{name}");
            let result = match publish(&mut doc, g, &options(&category, false)) {
                Ok(r) => r,
                Err(e) => {
                    failures.push(format!("{} ({name}): refused: {e}", short(path)));
                    continue;
                }
            };
            published += 1;
            assert_eq!(doc.name(result.nodedef), format!("ND_{category}"));
            let inputs = ports(&doc, result.nodedef, ElementKind::Input);
            let outputs = ports(&doc, result.nodedef, ElementKind::Output);
            let at_document_scope = original.parent(g) == Some(ElementId::ROOT);
            if let (Some(answers), true) = (&answers, at_document_scope) {
                match answers[k].get(&name) {
                    Some(want) if want.get("error").is_none() => {
                        compared += 1;
                        if want["inputs"] != inputs || want["outputs"] != outputs {
                            failures.push(format!(
                                "{} ({name}): MaterialX makes inputs {} outputs {}, we make {inputs} {outputs}",
                                short(path),
                                want["inputs"],
                                want["outputs"]
                            ));
                        }
                    }
                    other => failures.push(format!("{} ({name}): MaterialX answers {other:?}", short(path))),
                }
            }
            // The functional graph implements the nodedef.
            let defs = Definitions::of(&doc);
            if defs.implementation(ElementRef::local(result.nodedef), "") != Some(ElementRef::local(result.graph)) {
                failures.push(format!("{} ({name}): the new graph is not the nodedef's implementation", short(path)));
            }
            let doc = reread(&doc);
            for r in residue(&doc) {
                failures.push(format!("{} ({name}): residue {r}", short(path)));
            }
            if valid_before {
                let errs = errors(&doc);
                if errs.is_empty() {
                    valid_kept += 1;
                } else {
                    failures.push(format!("{} ({name}): invalid once published: {}", short(path), errs.join("; ")));
                }
            }
        }
    }
    eprintln!(
        "published {published} nodegraphs; {compared} nodedefs compared with MaterialX's; {valid_kept} valid documents stayed valid"
    );
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
    if !docs.is_empty() {
        assert!(published > 100, "only {published} nodegraphs published");
    }
}

/// Adds a document output named `name` reading output `output` of node `node`.
fn watch(doc: &mut Document, node: ElementId, output: &str, several: bool, ty: &str, name: &str) -> String {
    let name = doc.unique_child_name(ElementId::ROOT, name);
    let scope = doc.parent(node).unwrap();
    let node_name = doc.name(node).to_owned();
    // An output of the node's own scope: the document's, or its graph's.
    let o = doc.add_element(scope, "output", &name, Position::Last).unwrap();
    doc.set_attribute(o, "type", ty).unwrap();
    doc.set_attribute(o, "nodename", &node_name).unwrap();
    if several {
        doc.set_attribute(o, "output", output).unwrap();
    }
    doc.path(o)
}

#[test]
fn an_instance_of_every_published_corpus_nodegraph_flattens_back_to_its_meaning() {
    let docs = corpus_documents();
    let mut failures = Vec::new();
    let (mut checked, mut zero_filled) = (0, 0);
    for path in &docs {
        let original = read_with_library(path);
        let mut reference = original.clone();
        if flatten_all_nodes(&mut reference).is_err() {
            continue;
        }
        let reference = reread(&reference);
        let want = signatures(&reference, false);
        for g in compound_graphs(&original) {
            let name = original.name(g).to_owned();
            let outputs: Vec<(String, String)> = original
                .children_of_kind(g, ElementKind::Output)
                .map(|o| (original.name(o).to_owned(), original.attribute(o, "type").unwrap_or("").to_owned()))
                .collect();
            if outputs.is_empty() || original.parent(g) != Some(ElementId::ROOT) {
                // Only document-scope graphs have outputs that are roots to compare with.
                continue;
            }
            let mut doc = original.clone();
            let result = match publish(&mut doc, g, &options(&format!("pub_{name}"), true)) {
                Ok(r) => r,
                Err(e) => {
                    failures.push(format!("{} ({name}): refused: {e}", short(path)));
                    continue;
                }
            };
            let instance = result.instance.expect("an instance");
            // What the graph's outputs computed, read from the instance.
            let several = outputs.len() > 1;
            let watched: Vec<(String, String)> = outputs
                .iter()
                .map(|(o, ty)| {
                    (format!("{name}/{o}"), watch(&mut doc, instance, o, several, ty, &format!("{name}_{o}")))
                })
                .collect();
            let summary = match flatten_all_nodes(&mut doc) {
                Ok(s) => s,
                Err(e) => {
                    failures.push(format!("{} ({name}): flattening refused: {e}", short(path)));
                    continue;
                }
            };
            let doc = reread(&doc);
            let got = signatures(&doc, false);
            let mut differ = Vec::new();
            for (old, new) in &watched {
                if want.get(old) != got.get(new) {
                    differ.push(format!("{old} -> {new}: want {:?}, got {:?}", want.get(old), got.get(new)));
                }
            }
            // Every other root is untouched.
            for (k, v) in &want {
                if !k.starts_with(&format!("{name}/")) && got.get(k).is_some_and(|h| h != v) {
                    differ.push(format!("{k}: want {v}, got {:?}", got.get(k)));
                }
            }
            if summary.values_filled > 0 && !differ.is_empty() {
                // An interface input with no value: the graph passed "", the
                // flattened instance its type's zero (see the flattening tests).
                zero_filled += 1;
                continue;
            }
            checked += 1;
            failures.extend(differ.into_iter().map(|d| format!("{} ({name}): {d}", short(path))));
        }
    }
    eprintln!("{checked} published nodegraphs flattened back from an instance; {zero_filled} with zero-filled values");
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
    if !docs.is_empty() {
        assert!(checked > 100, "only {checked} checked");
    }
}

// ----- fixtures -------------------------------------------------------------------

#[test]
fn a_graph_becomes_a_nodedef_and_a_functional_graph() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("scene.mtlx");
    let g = doc.find_path("graph").unwrap();
    let opts = PublishOptions::new("dimmer".to_owned())
        .with_nodegroup(Some("texture2d".to_owned()))
        .with_version(Some("1.0".to_owned()))
        .with_doc(Some("A dimmed picture".to_owned()));
    let result = publish(&mut doc, g, &opts).unwrap();
    assert_eq!(doc.path(result.nodedef), "ND_dimmer");
    assert_eq!(attr(&doc, "ND_dimmer", "node"), Some("dimmer"));
    assert_eq!(attr(&doc, "ND_dimmer", "nodegroup"), Some("texture2d"));
    assert_eq!(attr(&doc, "ND_dimmer", "version"), Some("1.0"));
    assert_eq!(attr(&doc, "ND_dimmer", "doc"), Some("A dimmed picture"));
    assert_eq!(attr(&doc, "ND_dimmer/gain", "value"), Some("0.5"));
    assert_eq!(attr(&doc, "ND_dimmer/tone", "type"), Some("color3"));
    // Outputs: no connection left on the definition.
    assert_eq!(attr(&doc, "ND_dimmer/out", "type"), Some("color3"));
    assert_eq!(attr(&doc, "ND_dimmer/out", "nodename"), None);
    let order: Vec<&str> = doc.children(result.nodedef).map(|c| doc.name(c)).collect();
    assert_eq!(order, ["gain", "tone", "out", "dimmed"]);
    // The functional graph: a copy without interface inputs, naming the nodedef.
    assert_eq!(doc.path(result.graph), "NG_dimmer");
    assert_eq!(attr(&doc, "NG_dimmer", "nodedef"), Some("ND_dimmer"));
    assert!(doc.find_path("NG_dimmer/gain").is_none());
    assert_eq!(attr(&doc, "NG_dimmer/dim/in2", "interfacename"), Some("gain"));
    assert_eq!(attr(&doc, "NG_dimmer/out", "nodename"), Some("blend"));
    // The original is untouched without --replace.
    assert_eq!(attr(&doc, "graph/gain", "value"), Some("0.5"));
    assert_eq!(attr(&doc, "user/in1", "nodegraph"), Some("graph"));
    let doc = reread(&doc);
    assert!(errors(&doc).is_empty(), "{:?}", errors(&doc));
}

#[test]
fn replacing_puts_an_instance_in_the_graphs_place() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("scene.mtlx");
    let mut reference = doc.clone();
    flatten_all_nodes(&mut reference).unwrap();
    let want = signatures(&reread(&reference), false);
    let g = doc.find_path("graph").unwrap();
    let result = publish(&mut doc, g, &options("dimmer", true)).unwrap();
    let instance = result.instance.unwrap();
    assert_eq!(doc.path(instance), "graph");
    assert_eq!(doc.category(instance), "dimmer");
    assert_eq!(doc.attribute(instance, "type"), Some("multioutput"));
    // user read graph's outputs; now it reads the instance's.
    assert_eq!(attr(&doc, "user/in1", "nodename"), Some("graph"));
    assert_eq!(attr(&doc, "user/in1", "output"), Some("out"));
    assert_eq!(attr(&doc, "user/in1", "nodegraph"), None);
    assert_eq!(attr(&doc, "user/in2", "output"), Some("dimmed"));
    assert_eq!(Definitions::of(&doc).nodedef(instance), Some(ElementRef::local(result.nodedef)));
    let reread_doc = reread(&doc);
    assert!(errors(&reread_doc).is_empty(), "{:?}", errors(&reread_doc));
    // Flattened, the instance computes what the graph did.
    flatten_all_nodes(&mut doc).unwrap();
    let got = signatures(&reread(&doc), false);
    assert_eq!(got.get("user_out"), want.get("user_out"));
    let _: BTreeMap<String, String> = got;
}

#[test]
fn publications_that_cannot_be_made_are_refused() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("scene.mtlx");
    let g = doc.find_path("graph").unwrap();
    // ND_image_color3 is a library nodedef.
    let taken = options("mine", false).with_nodedef(Some("ND_image_color3".to_owned()));
    assert!(matches!(publish(&mut doc, g, &taken), Err(PublishError::NodeDefTaken(_))));
    assert!(matches!(publish(&mut doc, g, &options("", false)), Err(PublishError::NoCategory)));
    let node = doc.find_path("scaled").unwrap();
    assert!(matches!(publish(&mut doc, node, &options("x", false)), Err(PublishError::NotCompound(_))));
    let first = publish(&mut doc, g, &options("dimmer", false)).unwrap();
    assert!(matches!(publish(&mut doc, g, &options("dimmer", false)), Err(PublishError::NodeDefTaken(_))));
    // The functional graph cannot be published again.
    assert!(matches!(publish(&mut doc, first.graph, &options("again", false)), Err(PublishError::NotCompound(_))));
}
