//! Version upgrades on reading, against MaterialX 1.39.5: the corpus
//! documents older than 1.39 against the golden answers, and our own
//! fixtures (one or more per upgrade step) against what MaterialX writes
//! for them (`*.expected.mtlx`, produced by MaterialX 1.39.5 reading the
//! fixture with comments and blank lines kept).

use crate::support;
use mtlx::{Document, ReadOptions, WriteOptions};
use std::path::{Path, PathBuf};

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/upgrade")
}

fn read(path: &Path, upgrade: bool) -> Document {
    let options = ReadOptions::default().with_upgrade(upgrade);
    mtlx::read_file(path, &options).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn write(doc: &Document) -> String {
    mtlx::write_string(doc, &WriteOptions::default())
}

/// The elements as the golden answers list them: `[path, category, type]`
/// in document order.
fn elements(doc: &Document) -> serde_json::Value {
    doc.all_elements()
        .map(|e| serde_json::json!([doc.path(e), doc.category(e), doc.attribute(e, "type").unwrap_or("")]))
        .collect()
}

/// Whether the file says it is older than 1.39.
fn older_than_1_39(path: &Path) -> bool {
    read(path, false).version_numbers().is_some_and(|v| v < (1, 39))
}

/// Every fixture of ours with the MaterialX answer beside it.
fn fixtures_with_answers() -> Vec<(PathBuf, PathBuf)> {
    let mut out: Vec<(PathBuf, PathBuf)> = std::fs::read_dir(fixtures())
        .expect("the upgrade fixtures")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "mtlx") && !p.to_string_lossy().ends_with(".expected.mtlx"))
        .filter_map(|p| {
            let answer = p.with_extension("expected.mtlx");
            answer.exists().then_some((p, answer))
        })
        .collect();
    out.sort();
    out
}

#[test]
fn corpus_documents_older_than_1_39_upgrade_as_materialx_does() {
    let old: Vec<PathBuf> = support::corpus_documents().into_iter().filter(|p| older_than_1_39(p)).collect();
    if support::corpus().is_none() {
        return;
    }
    assert!(old.len() >= 10, "only {} corpus documents older than 1.39", old.len());
    let mut failures = Vec::new();
    for path in &old {
        let golden = support::golden(path);
        let doc = read(path, true);
        if write(&doc) != golden["read"]["xml"].as_str().unwrap_or_default() {
            failures.push(format!("{}: written XML differs", support::short(path)));
        }
        if elements(&doc) != golden["read"]["elements"] {
            failures.push(format!("{}: elements differ", support::short(path)));
        }
        assert_eq!(doc.version(), Some("1.39"), "{}", support::short(path));
    }
    assert!(failures.is_empty(), "{} of {} differ:\n{}", failures.len(), old.len(), failures.join("\n"));
}

#[test]
fn every_corpus_document_writes_back_as_materialx_reads_it() {
    let docs = support::corpus_documents();
    let failures: Vec<String> = docs
        .iter()
        .filter(|path| write(&read(path, true)) != support::golden(path)["read"]["xml"].as_str().unwrap_or_default())
        .map(|path| support::short(path))
        .collect();
    assert!(failures.is_empty(), "{} of {} differ:\n{}", failures.len(), docs.len(), failures.join("\n"));
}

#[test]
fn fixtures_upgrade_as_materialx_does() {
    let cases = fixtures_with_answers();
    assert!(cases.len() >= 12, "upgrade fixtures missing");
    let mut failures = Vec::new();
    for (fixture, answer) in &cases {
        let want = std::fs::read_to_string(answer).expect("the MaterialX answer");
        let got = write(&read(fixture, true));
        if got != want {
            failures.push(format!("{}:\n--- ours\n{got}--- MaterialX\n{want}", fixture.display()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn no_upgrade_keeps_the_original_text() {
    // The fixtures are written in MaterialX's layout, so (as MaterialX does
    // with `upgradeVersion` off) they are written back byte for byte.
    for (path, _) in fixtures_with_answers() {
        let original = std::fs::read_to_string(&path).expect("the fixture");
        assert_eq!(write(&read(&path, false)), original, "{}", path.display());
    }
    // Corpus documents keep their version and legacy content.
    for path in support::corpus_documents().into_iter().filter(|p| older_than_1_39(p)) {
        let doc = read(&path, false);
        let version = doc.version().unwrap_or_default().to_owned();
        let text = std::fs::read_to_string(&path).expect("the corpus document");
        assert!(text.contains(&format!("version=\"{version}\"")), "{}", support::short(&path));
        let golden = support::golden(&path);
        assert_ne!(write(&doc), golden["read"]["xml"].as_str().unwrap_or_default(), "{}", support::short(&path));
    }
}

#[test]
fn upgraded_version_is_the_first_attribute() {
    let doc = read(&fixtures().join("v1_37_nodes.mtlx"), true);
    let first = doc.attributes(doc.root()).next();
    assert_eq!(first, Some(("version", "1.39")));
}

#[test]
fn versions_without_a_step_or_newer_are_left_alone() {
    // MaterialX has no step from 1.30, and nothing to do for 2.0 or for a
    // document without a version (taken to be current).
    let doc = read(&fixtures().join("v1_30_no_step.mtlx"), true);
    assert_eq!(doc.version(), Some("1.30"));
    assert_eq!(doc.attribute(doc.find_path("c").unwrap(), "type"), Some("vector"));
    let doc = read(&fixtures().join("v2_0_newer.mtlx"), true);
    assert!(doc.find_path("a/in1").is_some());
    let doc = read(&fixtures().join("no_version.mtlx"), true);
    assert_eq!(doc.version(), None);
    assert!(doc.find_path("a/in1").is_some());
}

/// The inputs of a document as (path, value), in document order.
fn input_values(doc: &Document) -> Vec<(String, String)> {
    doc.all_elements()
        .filter(|&e| doc.category(e) == "input")
        .map(|e| (doc.path(e), doc.attribute(e, "value").unwrap_or("").to_owned()))
        .collect()
}

#[test]
fn included_files_upgrade_from_their_own_version() {
    // MaterialX's answers: the 1.37 file is upgraded on its own (atan2's
    // inputs swap at 1.38, then are renamed at 1.39), before the including
    // document's own upgrade, which finds nothing left to do in it.
    let pairs = |v: &[(&str, &str)]| v.iter().map(|(p, x)| (p.to_string(), x.to_string())).collect::<Vec<_>>();
    let doc = read(&fixtures().join("v1_39_includes_1_37.mtlx"), true);
    assert_eq!(input_values(&doc), pairs(&[("lib_graph/at/inx", "1"), ("lib_graph/at/iny", "2"), ("own/iny", "1")]));
    let doc = read(&fixtures().join("v1_38_includes_1_37.mtlx"), true);
    assert_eq!(
        input_values(&doc),
        pairs(&[("lib_graph/at/inx", "1"), ("lib_graph/at/iny", "2"), ("own/iny", "1"), ("own/inx", "2")])
    );
    assert_eq!(doc.version(), Some("1.39"));
    // The include directive is written back, not its upgraded content.
    assert!(write(&doc).contains("<xi:include href=\"include/old_graph.mtlx\" />"));
}

#[test]
fn a_material_whose_shader_cannot_be_a_tag_stays_as_written() {
    let path = fixtures().join("v1_37_shader_category_not_a_name.mtlx");
    let doc = read(&path, true);
    assert_eq!(doc.version(), Some("1.39"));
    let root = doc.root();
    // Nothing of the odd material is lost: it keeps its shaderref and binding.
    let odd = doc.child(root, "odd").expect("the odd material is kept");
    assert_eq!(doc.category(odd), "material");
    let shaderref = doc.child(odd, "odd_ref").expect("its shaderref is kept");
    assert_eq!(doc.attribute(shaderref, "node"), Some("standard'surface"));
    let base = doc.child(shaderref, "base").expect("its binding is kept");
    assert_eq!(doc.attribute(base, "value"), Some("0.5"));
    // The other material is upgraded as usual.
    let plain = doc.child(root, "plain").expect("the plain material");
    assert_eq!(doc.category(plain), "surfacematerial");
    let shader = doc.child(root, "plain_ref").expect("its shader node");
    assert_eq!(doc.category(shader), "standard_surface");
    // What is written reads back, unlike MaterialX's `<standard'surface>`.
    let text = write(&doc);
    let again = mtlx::read_str(&text, &path, &ReadOptions::default()).expect("the written text reads back");
    assert_eq!(elements(&again), elements(&doc));
}
