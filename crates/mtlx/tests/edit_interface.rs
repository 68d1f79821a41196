//! Editing compound nodegraph interfaces: publishing inner inputs,
//! unpublishing interface inputs, renaming ports. Fixtures for each rule,
//! and over the corpus: every edit keeps every root's signature and
//! validity, and leaves no residue.

use crate::edit_group::{attr, errors, fixture, reread, residue};
use crate::support::signature::signatures;
use crate::support::{corpus_documents, read_with_library, short, standard_library};
use mtlx::connections::Bindings;
use mtlx::edit::{InterfaceError, publish_input, rename_port, unpublish_input};
use mtlx::{Definitions, Document, ElementId, ElementKind, ElementRef};
use std::collections::BTreeMap;

fn compound_graphs(doc: &Document) -> Vec<ElementId> {
    let defs = Definitions::of(doc);
    doc.all_elements()
        .filter(|&e| doc.kind(e) == ElementKind::NodeGraph && !defs.is_functional(ElementRef::local(e)))
        .collect()
}

/// The signatures of `after` with each renamed root's old path.
fn renamed_back(after: BTreeMap<String, String>, old: &str, new: &str) -> BTreeMap<String, String> {
    after.into_iter().map(|(k, v)| (if k == new { old.to_owned() } else { k }, v)).collect()
}

#[test]
fn interface_edits_over_the_corpus_keep_every_root() {
    let docs = corpus_documents();
    let mut failures = Vec::new();
    let (mut published, mut unpublished, mut renamed) = (0, 0, 0);
    for path in &docs {
        let original = read_with_library(path);
        let before = signatures(&original, false);
        let valid_before = errors(&original).is_empty();
        let check = |doc: &Document, what: String, want: &BTreeMap<String, String>| -> Vec<String> {
            let mut out = Vec::new();
            let doc = reread(doc);
            let got = signatures(&doc, false);
            if &got != want {
                out.push(format!("{} ({what}): signatures differ: want {want:?}, got {got:?}", short(path)));
            }
            for r in residue(&doc) {
                out.push(format!("{} ({what}): residue {r}", short(path)));
            }
            if valid_before && !errors(&doc).is_empty() {
                out.push(format!("{} ({what}): invalid: {:?}", short(path), errors(&doc)));
            }
            out
        };
        for g in compound_graphs(&original) {
            // Publish every unconnected input of every node, one at a time.
            for node in original.children_of_kind(g, ElementKind::Node) {
                for input in original.children_of_kind(node, ElementKind::Input) {
                    if Bindings::of(&original, input).is_connected() || !original.has_attribute(input, "value") {
                        continue;
                    }
                    let mut doc = original.clone();
                    let as_name = doc.unique_child_name(g, &format!("{}_{}", doc.name(node), doc.name(input)));
                    if let Err(e) = publish_input(&mut doc, node, original.name(input), Some(&as_name)) {
                        failures.push(format!("{} ({}): refused: {e}", short(path), original.path(input)));
                        continue;
                    }
                    published += 1;
                    failures.extend(check(&doc, format!("publish {}", original.path(input)), &before));
                }
            }
            for port in original.children(g) {
                let kind = original.kind(port);
                let unconnected = !Bindings::of(&original, port).is_connected();
                if kind == ElementKind::Input && unconnected && original.has_attribute(port, "value") {
                    let mut doc = original.clone();
                    match unpublish_input(&mut doc, port) {
                        Ok(_) => {
                            unpublished += 1;
                            failures.extend(check(&doc, format!("unpublish {}", original.path(port)), &before));
                        }
                        Err(e) => failures.push(format!("{} ({}): refused: {e}", short(path), original.path(port))),
                    }
                }
                if matches!(kind, ElementKind::Input | ElementKind::Output) {
                    let mut doc = original.clone();
                    let new = doc.unique_child_name(g, &format!("{}_renamed", original.name(port)));
                    if let Err(e) = rename_port(&mut doc, port, &new) {
                        failures.push(format!("{} ({}): refused: {e}", short(path), original.path(port)));
                        continue;
                    }
                    renamed += 1;
                    let old_path = original.path(port);
                    let new_path = doc.path(port);
                    let got = renamed_back(signatures(&reread(&doc), false), &old_path, &new_path);
                    if got != before {
                        failures.push(format!("{} (rename {old_path}): signatures differ", short(path)));
                    }
                    if valid_before && !errors(&reread(&doc)).is_empty() {
                        failures.push(format!(
                            "{} (rename {old_path}): invalid: {:?}",
                            short(path),
                            errors(&reread(&doc))
                        ));
                    }
                }
            }
        }
    }
    eprintln!("{published} inputs published, {unpublished} unpublished, {renamed} ports renamed");
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
    if !docs.is_empty() {
        assert!(published > 100 && unpublished > 20 && renamed > 100, "{published} {unpublished} {renamed}");
    }
}

fn scene() -> Option<Document> {
    standard_library()?;
    Some(fixture("scene.mtlx"))
}

#[test]
fn publishing_moves_the_value_onto_the_interface() {
    let Some(mut doc) = scene() else { return };
    let before = signatures(&doc, false);
    let picture = doc.find_path("graph/picture").unwrap();
    let iface = publish_input(&mut doc, picture, "file", Some("texture")).unwrap();
    assert_eq!(doc.path(iface), "graph/texture");
    assert_eq!(attr(&doc, "graph/texture", "value"), Some("grid.png"));
    assert_eq!(attr(&doc, "graph/texture", "type"), Some("filename"));
    assert_eq!(attr(&doc, "graph/picture/file", "interfacename"), Some("texture"));
    assert_eq!(attr(&doc, "graph/picture/file", "value"), None);
    // After the graph's other interface inputs.
    let names: Vec<&str> =
        doc.children_of_kind(doc.find_path("graph").unwrap(), ElementKind::Input).map(|i| doc.name(i)).collect();
    assert_eq!(names, ["gain", "tone", "texture"]);
    // An input the node leaves to its definition: published with the default.
    publish_input(&mut doc, picture, "uaddressmode", None).unwrap();
    assert_eq!(attr(&doc, "graph/uaddressmode", "value"), Some("periodic"));
    assert_eq!(attr(&doc, "graph/picture/uaddressmode", "interfacename"), Some("uaddressmode"));
    let doc = reread(&doc);
    assert!(errors(&doc).is_empty(), "{:?}", errors(&doc));
    assert_eq!(signatures(&doc, false), before);
}

#[test]
fn unpublishing_gives_the_value_back_and_leaves_nothing() {
    let Some(mut doc) = scene() else { return };
    let before = signatures(&doc, false);
    let gain = doc.find_path("graph/gain").unwrap();
    assert_eq!(unpublish_input(&mut doc, gain).unwrap(), 2);
    assert!(doc.find_path("graph/gain").is_none());
    for p in ["graph/dim/in2", "graph/blend/mix"] {
        assert_eq!(attr(&doc, p, "value"), Some("0.5"), "{p}");
        assert_eq!(attr(&doc, p, "interfacename"), None, "{p}: no interfacename=\"\" left");
    }
    let doc = reread(&doc);
    assert!(errors(&doc).is_empty(), "{:?}", errors(&doc));
    assert!(residue(&doc).is_empty());
    assert_eq!(signatures(&doc, false), before);
}

#[test]
fn renaming_a_port_takes_every_reference_along() {
    let Some(mut doc) = scene() else { return };
    let before = signatures(&doc, false);
    let gain = doc.find_path("graph/gain").unwrap();
    assert_eq!(rename_port(&mut doc, gain, "level").unwrap(), 2);
    assert_eq!(attr(&doc, "graph/dim/in2", "interfacename"), Some("level"));
    assert_eq!(attr(&doc, "graph/blend/mix", "interfacename"), Some("level"));
    let out = doc.find_path("graph/out").unwrap();
    assert_eq!(rename_port(&mut doc, out, "result").unwrap(), 1);
    assert_eq!(attr(&doc, "user/in1", "output"), Some("result"));
    assert_eq!(attr(&doc, "user/in2", "output"), Some("dimmed"));
    let doc = reread(&doc);
    assert!(errors(&doc).is_empty(), "{:?}", errors(&doc));
    let got = renamed_back(signatures(&doc, false), "graph/out", "graph/result");
    assert_eq!(got, before);
}

#[test]
fn interface_edits_that_cannot_be_made_are_refused() {
    let Some(mut doc) = scene() else { return };
    let dim = doc.find_path("graph/dim").unwrap();
    assert!(matches!(publish_input(&mut doc, dim, "in1", None), Err(InterfaceError::Connected(_))));
    assert!(matches!(publish_input(&mut doc, dim, "in2", None), Err(InterfaceError::Connected(_))));
    let picture = doc.find_path("graph/picture").unwrap();
    assert!(matches!(publish_input(&mut doc, picture, "file", Some("gain")), Err(InterfaceError::NameTaken { .. })));
    assert!(matches!(publish_input(&mut doc, picture, "texcoord", None), Err(InterfaceError::GeomPropDefault(_))));
    assert!(matches!(publish_input(&mut doc, picture, "nonesuch", None), Err(InterfaceError::NoSuchInput { .. })));
    let scaled = doc.find_path("scaled").unwrap();
    assert!(matches!(publish_input(&mut doc, scaled, "in2", None), Err(InterfaceError::NotInCompoundGraph(_))));
    let gain = doc.find_path("graph/gain").unwrap();
    assert!(matches!(rename_port(&mut doc, gain, "tone"), Err(InterfaceError::NameTaken { .. })));
    assert!(matches!(rename_port(&mut doc, gain, "a b"), Err(InterfaceError::InvalidName(_))));
    let tone = doc.find_path("graph/tone").unwrap();
    doc.set_attribute(tone, "nodename", "base").unwrap();
    assert!(matches!(unpublish_input(&mut doc, tone), Err(InterfaceError::ConnectedFromOutside(_))));
    let file = doc.find_path("graph/picture/file").unwrap();
    assert!(matches!(unpublish_input(&mut doc, file), Err(InterfaceError::NotAnInterfacePort(_))));
}
