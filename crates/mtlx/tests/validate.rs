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

/// Our negative fixtures: (file, code, element path, line). Every code has
/// at least one (see `every_code_has_a_fixture`).
const FIXTURES: &[(&str, Code, Option<&str>, u32)] = &[
    ("e001_err_invalid_name", Code::InvalidName, Some("bad name"), 3),
    ("w002_warn_leading_digit", Code::NameLeadingDigit, Some("1c"), 3),
    ("e003_err_duplicate_name", Code::DuplicateName, Some("c"), 4),
    ("e004_err_nested_document", Code::NestedDocument, Some("materialx1"), 3),
    ("e005_err_unsupported_version", Code::UnsupportedVersion, None, 2),
    ("e006_err_future_version", Code::FutureVersion, None, 2),
    ("e007_err_invalid_inheritance", Code::InvalidInheritance, Some("ND_a"), 3),
    ("e008_err_inheritance_cycle", Code::InheritanceCycle, Some("ND_a"), 3),
    ("e009_err_document_input", Code::DocumentInput, Some("i"), 3),
    ("e101_err_dangling_nodename", Code::DanglingConnection, Some("n/in"), 8),
    ("e102_err_no_such_output", Code::NoSuchOutput, Some("m/in"), 12),
    ("e103_err_output_on_single_output", Code::OutputOnSingleOutput, Some("m/in"), 9),
    ("e104_err_missing_output_name", Code::MissingOutputName, Some("m/in"), 13),
    ("e105_err_connection_type_mismatch", Code::ConnectionTypeMismatch, Some("m/in"), 13),
    ("e106_err_self_connection", Code::SelfConnection, Some("n/in"), 8),
    ("e107_err_cycle", Code::Cycle, Some("a"), 7),
    ("e108_err_too_many_bindings", Code::TooManyBindings, Some("b/in"), 9),
    ("e109_err_unbound_input", Code::UnboundInput, Some("a/in"), 8),
    ("e110_err_uniform_from_varying", Code::UniformFromVarying, Some("t/file"), 12),
    ("e111_err_interface_name_not_allowed", Code::InterfaceNameNotAllowed, Some("g/o"), 10),
    ("e112_err_no_such_interface_input", Code::NoSuchInterfaceInput, Some("g/n/in"), 9),
    ("e113_err_interface_type_mismatch", Code::InterfaceTypeMismatch, Some("g/n/in"), 10),
    ("e114_err_output_connection_kind", Code::OutputConnectionKind, Some("top"), 11),
    ("w201_warn_no_definition", Code::NoDefinition, Some("f"), 3),
    ("e202_err_no_matching_definition", Code::NoMatchingDefinition, Some("n"), 7),
    ("e203_err_undeclared_input", Code::UndeclaredInput, Some("n/extra"), 9),
    ("e204_err_input_type_mismatch", Code::InputTypeMismatch, Some("n/in"), 8),
    ("e205_err_not_multioutput", Code::NotMultiOutput, Some("t"), 7),
    ("e206_err_node_type_mismatch", Code::NodeTypeMismatch, Some("n"), 7),
    ("e207_err_missing_type", Code::MissingType, Some("f"), 3),
    ("e208_err_no_such_nodedef", Code::NoSuchNodeDef, Some("n"), 7),
    ("e209_err_undeclared_output", Code::UndeclaredOutput, Some("t/c"), 8),
    ("e210_err_nodedef_type", Code::NodeDefType, Some("ND_t"), 3),
    ("e211_err_implementation_version", Code::ImplementationVersion, Some("IM_one"), 7),
    ("e212_err_defaultgeomprop_not_allowed", Code::DefaultGeomPropNotAllowed, Some("n/texcoord"), 9),
    ("e213_err_no_such_geompropdef", Code::NoSuchGeomPropDef, Some("ND_uv/texcoord"), 4),
    ("e301_err_nodegraph_version", Code::NodeGraphVersion, Some("g"), 7),
    ("e302_err_nodegraph_output_count", Code::NodeGraphOutputCount, Some("NG_two"), 11),
    ("e303_err_nodegraph_output_type", Code::NodeGraphOutputType, Some("NG_one/out"), 9),
    ("e304_err_functional_graph_input", Code::FunctionalGraphInput, Some("NG_one/in"), 8),
    ("w305_warn_no_outputs", Code::NoOutputs, Some("g"), 7),
    ("e401_err_invalid_value", Code::InvalidValue, Some("n/in"), 8),
    ("w402_warn_unknown_type", Code::UnknownType, Some("c"), 3),
    ("w405_warn_sloppy_value", Code::SloppyValue, Some("n/in"), 8),
    ("e403_err_no_such_unit_type", Code::NoSuchUnitType, Some("n/in"), 8),
    ("e404_err_no_such_unit", Code::NoSuchUnit, Some("n/in"), 12),
    ("e501_err_no_such_collection", Code::NoSuchCollection, Some("lk/ma"), 4),
    ("e502_err_collection_cycle", Code::CollectionCycle, Some("a"), 3),
    ("e503_err_invalid_backdrop_contains", Code::InvalidBackdropContains, Some("bd"), 8),
];

/// Codes no fixture of this list can show: E000 is the command line's
/// (tested in the CLI tests).
const NOT_FROM_DOCUMENTS: &[Code] = &[Code::Unreadable];

fn fixture_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/validate")
}

/// Reads a fixture on its own: fixtures declare the definitions they need,
/// so they run without the standard library.
fn read_fixture(name: &str) -> mtlx::Document {
    let path = fixture_dir().join(format!("{name}.mtlx"));
    mtlx::read_file(&path, &mtlx::ReadOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn every_fixture_reports_its_rule_where_it_is_broken() {
    let mut failures = Vec::new();
    for &(name, code, element, line) in FIXTURES {
        let doc = read_fixture(name);
        let diagnostics = validate(&doc);
        let found = diagnostics.iter().any(|d| d.code == code && d.path.as_deref() == element && d.line() == Some(line));
        // Nothing else may be wrong in a fixture, so that each shows one rule.
        let others: Vec<String> =
            diagnostics.iter().filter(|d| d.code != code && d.code != Code::NoDefinition).map(|d| d.to_string()).collect();
        if !found || !others.is_empty() {
            let all: Vec<String> = diagnostics.iter().map(|d| format!("  {d} (line {:?})", d.line())).collect();
            failures.push(format!("{name}: expected {code} on {element:?} at line {line}; got\n{}", all.join("\n")));
        }
        assert_eq!(is_valid(&diagnostics), code.severity() == mtlx::Severity::Warning, "{name}");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_code_has_a_fixture() {
    for &code in Code::ALL {
        if NOT_FROM_DOCUMENTS.contains(&code) {
            continue;
        }
        assert!(FIXTURES.iter().any(|f| f.1 == code), "no fixture for {code}");
    }
    for &(name, code, _, _) in FIXTURES {
        let prefix = code.as_str().trim_start_matches("MTLX-").to_lowercase();
        assert!(name.starts_with(&prefix), "{name} is named after {prefix}");
        assert!(fixture_dir().join(format!("{name}.mtlx")).is_file(), "{name}.mtlx");
    }
}

#[test]
fn a_correct_graph_has_no_errors() {
    let doc = read_fixture("ok_graph");
    let diagnostics = validate(&doc);
    let unexpected: Vec<String> =
        diagnostics.iter().filter(|d| d.code != Code::NoDefinition).map(|d| d.to_string()).collect();
    assert!(unexpected.is_empty(), "{unexpected:#?}");
}
