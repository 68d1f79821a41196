//! Validation: conformance with MaterialX 1.39.5 over the corpus, our own
//! negative fixtures (one per rule), and mutations of corpus documents.

use crate::support;
use mtlx::diagnostic::Code;
use mtlx::validate::{is_valid, validate};
use std::collections::BTreeSet;

/// Corpus documents MaterialX 1.39.5 accepts that break a stricter rule of
/// the project (shared rules, "graph-handling rules"): the errors expected,
/// and the rule.
const STRICTER: &[(&str, &[Code], &str)] = &[
    (
        "Materials/TestSuite/stdlib/nodegraphs/cascade_nodegraphs.mtlx",
        &[Code::DanglingConnection],
        "connections: the target must exist in the scope; a document <output> with nodename naming a nodegraph \
         names no node (MaterialX's validation lets it pass, but its traversal never follows it)",
    ),
    (
        "Materials/TestSuite/stdlib/nodegraphs/top_level_input.mtlx",
        &[Code::DocumentInput, Code::NoSuchInterfaceInput],
        "elements and scope: a document holds no interface inputs, so there is nothing for interfacename to name",
    ),
];

#[test]
fn corpus_validates_as_materialx_does() {
    let docs = support::corpus_documents();
    if docs.is_empty() {
        return;
    }
    let mut failures = Vec::new();
    let mut not_upgraded = Vec::new();
    let mut checked = 0;
    for path in &docs {
        let short = support::short(path);
        let golden = support::golden(path);
        let golden_ok = golden["validate"]["ok"].as_bool().expect("golden validate.ok");
        let doc = support::read_with_library(path);
        if doc.version_numbers().is_some_and(|v| v < (1, 39)) {
            // MaterialX validates the document upgraded to 1.39; until the
            // reader upgrades it, the two are not comparable.
            not_upgraded.push(short);
            continue;
        }
        checked += 1;
        let diagnostics = validate(&doc);
        let errors: BTreeSet<Code> = diagnostics.iter().filter(|d| d.is_error()).map(|d| d.code).collect();
        let shown = || {
            diagnostics.iter().filter(|d| d.is_error()).map(|d| format!("  {d} (line {:?})", d.line())).collect::<Vec<_>>().join("\n")
        };
        match STRICTER.iter().find(|(p, _, _)| *p == short) {
            Some((_, expected, rule)) => {
                assert!(golden_ok, "{short} is listed as stricter, but MaterialX rejects it too");
                let expected: BTreeSet<Code> = expected.iter().copied().collect();
                if errors != expected {
                    failures.push(format!("{short}: expected exactly {expected:?} ({rule}), got\n{}", shown()));
                }
            }
            None => {
                let ok = is_valid(&diagnostics);
                if ok != golden_ok {
                    failures.push(format!("{short}: mtlx ok={ok}, MaterialX ok={golden_ok}\n{}", shown()));
                }
            }
        }
    }
    if !not_upgraded.is_empty() {
        eprintln!("note: {} documents older than 1.39 are not compared until they are upgraded on reading: {}", not_upgraded.len(), not_upgraded.join(", "));
    }
    assert!(checked > 150, "only {checked} corpus documents were compared");
    assert!(failures.is_empty(), "{} of {checked} documents differ:\n{}", failures.len(), failures.join("\n"));
}
