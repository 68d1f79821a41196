//! Edited corpus documents as MaterialX 1.39.5 sees them: the flattening of
//! every node instance, the dissolving of every nodegraph, every grouping at
//! document scope, every completion and minimisation and every publication
//! (with and without `--replace`) of each corpus document is written out and
//! validated by MaterialX's own `Document::validate`, all in one Python
//! process (`support/materialx_validate.py`, with the standard libraries
//! loaded as the oracle loads them). An output must be valid wherever
//! MaterialX finds the original valid.
//!
//! Without MaterialX's Python package the test says so loudly and passes,
//! except under `CI`, where it fails.

use crate::edit_group::{document_scope_sets, fixture};
use crate::edit_publish::{compound_graphs, options};
use crate::support::{corpus_documents, read_with_library, short, standard_library};
use mtlx::edit::{GroupError, complete, flatten_all_nodegraphs, flatten_all_nodes, group, minimize, publish};
use mtlx::{Document, ElementId, ElementKind, WriteOptions};
use serde_json::Value;
use std::path::PathBuf;

/// Edits whose output MaterialX rejects although it accepts the original:
/// (document, edit, why). Each must still be rejected, so the list cannot go
/// stale.
// None today. (Flattening once brought a node named `material` to document
// scope, where MaterialX resolves names through the data library first and
// finds the typedef; fresh names now avoid the library's names there.)
const MATERIALX_REJECTS: &[(&str, &str, &str)] = &[];

/// Whether MaterialX's Python package is there (see
/// [`crate::support::materialx::available`]).
fn materialx_available() -> bool {
    crate::support::materialx::available("edited documents are not validated by MaterialX")
}

/// What MaterialX's `validate()` says of each document: `Ok(())`, or
/// `Err(message)` (its messages, or why the document did not read).
pub fn materialx_validate(paths: &[PathBuf]) -> Vec<Result<(), String>> {
    let answer = crate::support::materialx::run_script("materialx_validate.py", serde_json::json!(paths));
    let answers: Vec<Value> = serde_json::from_value(answer).expect("a list of answers");
    assert_eq!(answers.len(), paths.len(), "one answer per document");
    answers
        .into_iter()
        .map(|a| match (a.get(0).and_then(Value::as_bool), a.get(1).and_then(Value::as_str)) {
            (Some(true), _) => Ok(()),
            (Some(false), message) => Err(message.unwrap_or("").trim().replace('\n', "; ")),
            _ => Err(format!("unreadable: {}", a.get("error").and_then(Value::as_str).unwrap_or("?"))),
        })
        .collect()
}

/// One edited document written out: which corpus document, which edit, and
/// what it must be valid wherever: the original, or another output (a
/// grouping dissolved afterwards answers to the original dissolved).
struct Edited {
    original: usize,
    edit: String,
    path: PathBuf,
    baseline: Option<usize>,
}

/// Writes documents out, one file each, numbered in a temporary folder.
struct Outputs {
    dir: tempfile::TempDir,
    edited: Vec<Edited>,
}

impl Outputs {
    fn add(&mut self, original: usize, edit: String, doc: &Document) -> usize {
        self.add_against(original, edit, doc, None)
    }

    fn add_against(&mut self, original: usize, edit: String, doc: &Document, baseline: Option<usize>) -> usize {
        let path = self.dir.path().join(format!("{:05}.mtlx", self.edited.len()));
        let text = mtlx::write_string(doc, &WriteOptions::default().with_inline_includes(true));
        std::fs::write(&path, text).expect("the output is written");
        self.edited.push(Edited { original, edit, path, baseline });
        self.edited.len() - 1
    }
}

/// Every edit of one corpus document whose output is checked.
fn edit_all(outputs: &mut Outputs, k: usize, original: &Document) {
    for (what, set) in document_scope_sets(original) {
        let mut doc = original.clone();
        let name = doc.unique_child_name(ElementId::ROOT, "grouped");
        match group(&mut doc, &set, &name) {
            Ok(_) => {
                outputs.add(k, format!("group ({what})"), &doc);
            }
            // Refused on purpose (a material output); the grouping tests say so.
            Err(GroupError::OutputNeedsNode { .. }) => {}
            Err(e) => panic!("group ({what}) refused: {e}"),
        }
    }
    // Inside a nodegraph grouping makes a nested graph, which MaterialX does
    // not resolve; dissolving every nodegraph afterwards gives it a document
    // it reads, to be valid wherever the original dissolved is.
    let mut dissolved = original.clone();
    flatten_all_nodegraphs(&mut dissolved).expect("flatten --all-nodegraphs");
    let reference = outputs.add(k, "flatten --all-nodegraphs".to_owned(), &dissolved);
    for g in compound_graphs(original) {
        let nodes: Vec<ElementId> = original.children(g).filter(|&e| original.kind(e) == ElementKind::Node).collect();
        if nodes.is_empty() {
            continue;
        }
        let mut doc = original.clone();
        let name = doc.unique_child_name(g, "half");
        match group(&mut doc, &nodes[..nodes.len().div_ceil(2)], &name) {
            Ok(_) => {
                flatten_all_nodegraphs(&mut doc).expect("flatten --all-nodegraphs");
                let edit = format!("group half of {}, flatten --all-nodegraphs", original.path(g));
                outputs.add_against(k, edit, &doc, Some(reference));
            }
            Err(GroupError::OutputNeedsNode { .. }) => {}
            Err(e) => panic!("group half of {} refused: {e}", original.path(g)),
        }
    }
    // `mtlx flatten`'s default: every node instance with a nodegraph
    // implementation replaced by its graph (issue: MaterialX's own
    // flattening leaves invalid documents; ours must not).
    let mut flattened = original.clone();
    flatten_all_nodes(&mut flattened).expect("flatten");
    outputs.add(k, "flatten".to_owned(), &flattened);
    let mut completed = original.clone();
    complete(&mut completed).expect("complete");
    outputs.add(k, "complete".to_owned(), &completed);
    minimize(&mut completed).expect("minimize");
    outputs.add(k, "complete, then minimize".to_owned(), &completed);
    let mut minimised = original.clone();
    minimize(&mut minimised).expect("minimize");
    outputs.add(k, "minimize".to_owned(), &minimised);
    for g in compound_graphs(original) {
        for replace in [false, true] {
            let mut doc = original.clone();
            let category = format!("pub_{}", original.name(g));
            let edit = format!("publish {}{}", original.path(g), if replace { " --replace" } else { "" });
            match publish(&mut doc, g, &options(&category, replace)) {
                Ok(_) => {
                    outputs.add(k, edit, &doc);
                }
                Err(e) => panic!("{edit} refused: {e}"),
            }
        }
    }
}

#[test]
fn every_edited_corpus_document_is_valid_for_materialx_where_the_original_is() {
    let docs = corpus_documents();
    if docs.is_empty() || !materialx_available() {
        return;
    }
    let mut outputs = Outputs { dir: tempfile::tempdir().expect("a temporary folder"), edited: Vec::new() };
    for (k, path) in docs.iter().enumerate() {
        let original = read_with_library(path);
        // The document as we write it, unedited: what every edit starts from.
        outputs.add(k, "written as read".to_owned(), &original);
        edit_all(&mut outputs, k, &original);
    }
    let mut paths: Vec<PathBuf> = docs.clone();
    paths.extend(outputs.edited.iter().map(|e| e.path.clone()));
    let answers = materialx_validate(&paths);
    let (before, after) = answers.split_at(docs.len());

    let mut failures = Vec::new();
    let mut excepted = vec![false; MATERIALX_REJECTS.len()];
    let (mut checked, mut valid) = (0, 0);
    let mut by_edit: std::collections::BTreeMap<&str, (usize, usize)> = Default::default();
    for (e, answer) in outputs.edited.iter().zip(after) {
        let baseline = match e.baseline {
            Some(b) => &after[b],
            None => &before[e.original],
        };
        if baseline.is_err() {
            continue;
        }
        checked += 1;
        let kind = e.edit.split([' ', ',']).next().unwrap_or("");
        let kind = match e.edit.as_str() {
            "written as read" => "write",
            "flatten --all-nodegraphs" => "dissolve",
            _ if e.baseline.is_some() => "group-then-flatten",
            _ => kind,
        };
        let entry = by_edit.entry(kind).or_default();
        entry.0 += 1;
        let file = short(&docs[e.original]);
        match answer {
            Ok(()) => {
                valid += 1;
                entry.1 += 1;
            }
            Err(message) => match MATERIALX_REJECTS.iter().position(|(d, edit, _)| *d == file && *edit == e.edit) {
                Some(i) => excepted[i] = true,
                None => failures.push(format!("{file} ({}): MaterialX rejects the output: {message}", e.edit)),
            },
        }
    }
    for (i, (d, edit, why)) in MATERIALX_REJECTS.iter().enumerate() {
        if !excepted[i] {
            failures.push(format!("{d} ({edit}): listed as rejected by MaterialX ({why}), but it is not"));
        }
    }
    let summary: Vec<String> = by_edit.iter().map(|(k, (n, ok))| format!("{k} {ok}/{n}")).collect();
    eprintln!(
        "MaterialX validated {} documents: {valid} of {checked} outputs of documents it accepts are valid ({}); \
         {} originals it rejects",
        paths.len(),
        summary.join(", "),
        before.iter().filter(|b| b.is_err()).count()
    );
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
    assert!(checked > 1000, "only {checked} outputs checked");
}

/// Our own fixtures, edited every way, are valid for MaterialX too.
#[test]
fn edited_fixtures_are_valid_for_materialx() {
    if standard_library().is_none() || !materialx_available() {
        return;
    }
    let names = ["scene.mtlx", "complete.mtlx", "complete_outputs.mtlx", "document_input.mtlx"];
    let mut outputs = Outputs { dir: tempfile::tempdir().expect("a temporary folder"), edited: Vec::new() };
    for (k, name) in names.iter().enumerate() {
        let doc = fixture(name);
        outputs.add(k, "written as read".to_owned(), &doc);
        edit_all(&mut outputs, k, &doc);
    }
    let paths: Vec<PathBuf> = outputs.edited.iter().map(|e| e.path.clone()).collect();
    let answers = materialx_validate(&paths);
    let failures: Vec<String> = outputs
        .edited
        .iter()
        .zip(&answers)
        .filter_map(|(e, a)| a.as_ref().err().map(|m| format!("{} ({}): {m}", names[e.original], e.edit)))
        .collect();
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
    assert!(paths.len() > 8, "only {} outputs", paths.len());
}
