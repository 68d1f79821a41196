//! Completing and minimising node instances: a fixture for each rule, and
//! conformance over the corpus (every root keeps its signature, valid stays
//! valid, `minimize(complete(doc)) == minimize(doc)`).

use crate::edit_group::{attr, errors, fixture, reread};
use crate::support::signature::signatures;
use crate::support::{corpus_documents, read_with_library, short, standard_library};
use mtlx::edit::{complete, complete_node, minimize};
use mtlx::{Document, ElementKind, WriteOptions};

fn text(doc: &Document) -> String {
    mtlx::write_string(doc, &WriteOptions::default().with_inline_includes(true))
}

#[test]
fn completing_every_corpus_document_keeps_every_root_and_minimising_undoes_it() {
    let docs = corpus_documents();
    let mut failures = Vec::new();
    let (mut added, mut outputs_added, mut geomprops, mut roots_checked, mut valid_kept) = (0, 0, 0, 0, 0);
    for path in &docs {
        let original = read_with_library(path);
        let before = signatures(&original, false);
        let valid_before = errors(&original).is_empty();
        let mut completed = original.clone();
        let summary = complete(&mut completed).unwrap();
        added += summary.inputs_added;
        outputs_added += summary.outputs_added;
        geomprops += summary.geomprop_defaults_left_out;
        let completed = reread(&completed);
        let after = signatures(&completed, false);
        roots_checked += before.len();
        for (k, v) in &before {
            if after.get(k) != Some(v) {
                failures.push(format!("{}: {k}: want {v}, got {:?}", short(path), after.get(k)));
            }
        }
        if valid_before {
            let errs = errors(&completed);
            if errs.is_empty() {
                valid_kept += 1;
            } else {
                failures.push(format!("{}: invalid once completed: {}", short(path), errs.join("; ")));
            }
        }
        // Completing again adds nothing.
        let mut twice = completed.clone();
        let again = complete(&mut twice).unwrap();
        if again.inputs_added + again.outputs_added != 0 {
            failures.push(format!("{}: a second completion added {again:?}", short(path)));
        }
        let mut a = completed;
        minimize(&mut a).unwrap();
        let mut b = original.clone();
        minimize(&mut b).unwrap();
        if text(&a) != text(&b) {
            failures.push(format!("{}: minimize(complete(doc)) != minimize(doc)", short(path)));
        }
        // Minimising keeps meaning too, up to the spelling of values.
        if valid_before && !errors(&reread(&b)).is_empty() {
            failures.push(format!("{}: invalid once minimised: {:?}", short(path), errors(&reread(&b))));
        }
    }
    eprintln!(
        "completed {} documents: {added} inputs and {outputs_added} outputs added, {geomprops} geometric-property defaults left to their \
         definitions, {roots_checked} roots checked, {valid_kept} valid documents stayed valid",
        docs.len()
    );
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
    if !docs.is_empty() {
        assert!(outputs_added > 0, "no multioutput node of the corpus gained an output");
    }
}

#[test]
fn completing_adds_every_default_but_geometric_properties() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("complete.mtlx");
    let before = signatures(&doc, false);
    let summary = complete(&mut doc).unwrap();
    // image: 10 inputs, 2 authored, texcoord (UV0) left out: 7 added;
    // multiply: none; mix: none.
    assert_eq!(summary.inputs_added, 7, "{summary:?}");
    assert_eq!(summary.geomprop_defaults_left_out, 1);
    assert_eq!(attr(&doc, "picture/uaddressmode", "value"), Some("periodic"));
    assert_eq!(attr(&doc, "picture/uaddressmode", "type"), Some("string"));
    assert_eq!(attr(&doc, "picture/default", "value"), Some("0.0, 0.0, 0.0"));
    assert_eq!(attr(&doc, "picture/layer", "value"), Some(""));
    assert!(doc.find_path("picture/texcoord").is_none(), "UV0 stays the definition's");
    // Authored inputs are untouched.
    assert_eq!(attr(&doc, "picture/file", "value"), Some("grid.png"));
    let doc = reread(&doc);
    assert!(errors(&doc).is_empty(), "{:?}", errors(&doc));
    assert_eq!(signatures(&doc, false), before);
}

/// Completing one node adds that node's inputs and leaves the others.
#[test]
fn completing_one_node_leaves_the_others() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("complete.mtlx");
    let picture = doc.find_path("picture").unwrap();
    let others: Vec<(String, usize)> = doc
        .all_elements()
        .filter(|&e| doc.kind(e) == ElementKind::Node && e != picture)
        .map(|e| (doc.path(e), doc.children_with_trivia(e).count()))
        .collect();
    let summary = complete_node(&mut doc, picture).unwrap();
    assert_eq!((summary.nodes_changed, summary.inputs_added), (1, 7), "{summary:?}");
    assert_eq!(attr(&doc, "picture/uaddressmode", "value"), Some("periodic"));
    for (path, children) in others {
        let id = doc.find_path(&path).unwrap();
        assert_eq!(doc.children_with_trivia(id).count(), children, "{path}");
    }
    let root = doc.root();
    assert!(complete_node(&mut doc, root).is_err(), "the document is not a node");
}

#[test]
fn minimising_drops_only_unconnected_defaults_compared_as_values() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("complete.mtlx");
    let summary = minimize(&mut doc).unwrap();
    // filtertype="linear" and in2="1,1,1" (= 1.0, 1.0, 1.0) are defaults;
    // mix="0.50" is not (default 0.0); bg has a colorspace of its own.
    assert_eq!(summary.inputs_removed, 2, "{summary:?}");
    assert!(doc.find_path("picture/filtertype").is_none());
    assert!(doc.find_path("scaled/in2").is_none());
    assert_eq!(attr(&doc, "scaled/in1", "nodename"), Some("picture"), "connected inputs stay");
    assert_eq!(attr(&doc, "blend/bg", "colorspace"), Some("srgb_texture"));
    assert_eq!(attr(&doc, "blend/mix", "value"), Some("0.50"));
    assert_eq!(attr(&doc, "picture/file", "value"), Some("grid.png"));
    assert!(errors(&reread(&doc)).is_empty());
}

#[test]
fn minimise_of_complete_is_minimise() {
    if standard_library().is_none() {
        return;
    }
    let original = fixture("complete.mtlx");
    let mut a = original.clone();
    complete(&mut a).unwrap();
    minimize(&mut a).unwrap();
    let mut b = original;
    minimize(&mut b).unwrap();
    assert_eq!(text(&a), text(&b));
}

fn outputs_of(doc: &Document, node: &str) -> Vec<(String, String)> {
    let node = doc.find_path(node).unwrap_or_else(|| panic!("{node}"));
    doc.children_of_kind(node, ElementKind::Output)
        .map(|o| (doc.name(o).to_owned(), doc.attribute(o, "type").unwrap_or("").to_owned()))
        .collect()
}

fn named(list: &[(&str, &str)]) -> Vec<(String, String)> {
    list.iter().map(|(n, t)| (n.to_string(), t.to_string())).collect()
}

#[test]
fn completing_gives_multioutput_nodes_every_output_of_their_definition() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("complete_outputs.mtlx");
    let before = signatures(&doc, false);
    let summary = complete(&mut doc).unwrap();
    // split: 3; axes: outz; channels: outr, outg, outb. No input is missing.
    assert_eq!(summary.outputs_added, 7, "{summary:?}");
    assert_eq!(summary.inputs_added, 0, "{summary:?}");
    assert_eq!(summary.nodes_changed, 3, "{summary:?}");
    assert_eq!(outputs_of(&doc, "split"), named(&[("outr", "float"), ("outg", "float"), ("outb", "float")]));
    assert_eq!(outputs_of(&doc, "axes"), named(&[("outx", "float"), ("outy", "float"), ("outz", "float")]));
    assert_eq!(
        outputs_of(&doc, "graph/channels"),
        named(&[("outa", "float"), ("outr", "float"), ("outg", "float"), ("outb", "float")])
    );
    // Only the name and type: a value or connection would say more than the definition.
    assert_eq!(doc.find_path("split/outr").map(|o| doc.attributes(o).count()), Some(1));
    assert!(outputs_of(&doc, "sum").is_empty(), "a single-output node declares none");
    assert_eq!(attr(&doc, "axes/outx", "doc"), Some("the first axis"), "authored outputs stay as they are");
    let doc = reread(&doc);
    assert!(errors(&doc).is_empty(), "{:?}", errors(&doc));
    assert_eq!(signatures(&doc, false), before);
    let mut again = doc.clone();
    assert_eq!(complete(&mut again).unwrap().outputs_added, 0);
}

#[test]
fn minimising_drops_outputs_that_only_repeat_their_declaration() {
    if standard_library().is_none() {
        return;
    }
    let mut doc = fixture("complete_outputs.mtlx");
    let before = signatures(&doc, false);
    let summary = minimize(&mut doc).unwrap();
    // axes/outy and graph/channels/outa; axes/outx has a doc string.
    assert_eq!(summary.outputs_removed, 2, "{summary:?}");
    assert_eq!(summary.inputs_removed, 0, "{summary:?}");
    assert_eq!(outputs_of(&doc, "axes"), named(&[("outx", "float")]));
    assert!(outputs_of(&doc, "graph/channels").is_empty());
    // What read the removed outputs reads the definition's, by name.
    assert_eq!(attr(&doc, "sum/in2", "output"), Some("outy"));
    let doc = reread(&doc);
    assert!(errors(&doc).is_empty(), "{:?}", errors(&doc));
    assert_eq!(signatures(&doc, false), before);
    // And completing then minimising is minimising.
    let mut a = fixture("complete_outputs.mtlx");
    complete(&mut a).unwrap();
    minimize(&mut a).unwrap();
    assert_eq!(text(&a), text(&doc));
}
