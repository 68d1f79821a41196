//! Validation: conformance with MaterialX 1.39.5 over the corpus, our own
//! negative fixtures (one per rule), and mutations of corpus documents.

use crate::support;
use mtlx::diagnostic::Code;
use mtlx::{is_valid, validate};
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
            diagnostics
                .iter()
                .filter(|d| d.is_error())
                .map(|d| format!("  {d} (line {:?})", d.line()))
                .collect::<Vec<_>>()
                .join("\n")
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
        eprintln!(
            "note: {} documents older than 1.39 are not compared until they are upgraded on reading: {}",
            not_upgraded.len(),
            not_upgraded.join(", ")
        );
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
    ("w010_warn_library_name_taken", Code::LibraryNameTaken, Some("material"), 3),
    ("e101_err_dangling_nodename", Code::DanglingConnection, Some("n/in"), 8),
    ("e102_err_no_such_output", Code::NoSuchOutput, Some("m/in"), 12),
    ("e102_err_no_such_output_of_undefined_node", Code::NoSuchOutput, Some("m/in"), 9),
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
    ("w201_warn_nodedef_for_another_category", Code::NoDefinition, Some("n"), 11),
    ("w201_warn_no_such_nodedef_undeclared_category", Code::NoDefinition, Some("n"), 7),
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
/// so they run without the standard library. A fixture about the data
/// library has a small one of its own beside it, in `NAME.library/`.
fn read_fixture(name: &str) -> mtlx::Document {
    let path = fixture_dir().join(format!("{name}.mtlx"));
    let mut doc = mtlx::read_file(&path, &mtlx::ReadOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
    let library = fixture_dir().join(format!("{name}.library"));
    if library.is_dir() {
        doc.set_library(Some(mtlx::library::load_shared(&[library]).unwrap_or_else(|e| panic!("{name}: {e}"))));
    }
    doc
}

#[test]
fn every_fixture_reports_its_rule_where_it_is_broken() {
    let mut failures = Vec::new();
    for &(name, code, element, line) in FIXTURES {
        let doc = read_fixture(name);
        let diagnostics = validate(&doc);
        let found =
            diagnostics.iter().any(|d| d.code == code && d.path.as_deref() == element && d.line() == Some(line));
        // Nothing else may be wrong in a fixture, so that each shows one rule.
        let others: Vec<String> = diagnostics
            .iter()
            .filter(|d| d.code != code && d.code != Code::NoDefinition)
            .map(|d| d.to_string())
            .collect();
        if !found || !others.is_empty() {
            let all: Vec<String> = diagnostics.iter().map(|d| format!("  {d} (line {:?})", d.line())).collect();
            failures.push(format!("{name}: expected {code} on {element:?} at line {line}; got\n{}", all.join("\n")));
        }
        assert_eq!(is_valid(&diagnostics), code.severity() == mtlx::diagnostic::Severity::Warning, "{name}");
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

#[test]
fn an_undefined_node_is_read_by_the_outputs_it_declares() {
    // MaterialX reports "No output found for port connection" here too (it
    // looks the output up in the definition only); the project's rule
    // accepts an `<output>` the node declares itself.
    let doc = read_fixture("ok_undefined_node_outputs");
    let diagnostics = validate(&doc);
    let codes: Vec<Code> = diagnostics.iter().map(|d| d.code).collect();
    assert_eq!(codes, [Code::NoDefinition], "{diagnostics:#?}");
}

// ----- mutations of corpus documents ------------------------------------

/// Whether MaterialX 1.39.5's `validate` reports a mutation, as checked with
/// its Python package over every mutated corpus document (the mutated texts
/// are written to `$MTLX_MUTATIONS_OUT` when it is set, for that check).
///
/// Last check: every mutation marked `Reports` was reported in every mutated
/// document; "cycle between two nodes" in 140 of 142 and "self-connection"
/// in 180 of 186 (the others feed no output); the `Silent` ones in none.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum MaterialX {
    /// MaterialX reports an error in every mutated document.
    Reports,
    /// Only where the broken element is upstream of an output (a cycle it
    /// finds by traversing from outputs).
    ReportsWhenReachable,
    /// MaterialX accepts the mutated document: only the project's stricter
    /// rules catch it.
    Silent,
}

/// The mutated text, and the path where the error belongs (`None` when any
/// element of the change may carry it).
type Mutated = Option<(String, Option<String>)>;

struct Mutation {
    name: &'static str,
    /// Applies the mutation to the first place in the document it fits.
    apply: fn(&mtlx::Document) -> Mutated,
    expect: Code,
    materialx: MaterialX,
}

use mtlx::connections::{Source, connection};
use mtlx::{ElementId, ElementKind, Position};

fn written(doc: &mtlx::Document) -> String {
    mtlx::write_string(doc, &mtlx::WriteOptions::default().with_inline_includes(true))
}

/// Node inputs of the document, in document order.
fn node_inputs(doc: &mtlx::Document) -> impl Iterator<Item = ElementId> + '_ {
    doc.all_elements().filter(move |&e| {
        doc.kind(e) == ElementKind::Input && doc.parent(e).is_some_and(|p| doc.kind(p) == ElementKind::Node)
    })
}

fn has(doc: &mtlx::Document, id: ElementId, attr: &str) -> bool {
    doc.attribute(id, attr).is_some_and(|v| !v.is_empty())
}

/// Makes `input` connect to node `target` by nodename alone.
fn rebind(doc: &mut mtlx::Document, input: ElementId, target: &str) {
    for attr in ["value", "interfacename", "nodegraph", "output"] {
        doc.remove_attribute(input, attr).expect("live input");
    }
    doc.set_attribute(input, "nodename", target).expect("live input");
}

fn node_connected_to_node(doc: &mtlx::Document) -> Option<(ElementId, ElementId)> {
    node_inputs(doc).find_map(|i| match connection(doc, i) {
        Ok(Some(c)) => match c.source {
            Source::Node { node, .. } if Some(node) != doc.parent(i) => Some((i, node)),
            _ => None,
        },
        _ => None,
    })
}

const MUTATIONS: &[Mutation] = &[
    Mutation {
        name: "dangling nodename",
        apply: |doc| {
            let input = node_inputs(doc).find(|&i| has(doc, i, "nodename"))?;
            let mut doc = doc.clone();
            doc.set_attribute(input, "nodename", "no_such_node").ok()?;
            Some((written(&doc), Some(doc.path(input))))
        },
        expect: Code::DanglingConnection,
        materialx: MaterialX::Reports,
    },
    Mutation {
        name: "wrong type on a connected input",
        apply: |doc| {
            let (input, node) = node_connected_to_node(doc)?;
            if doc.attribute(node, "type") == Some("multioutput") {
                return None;
            }
            let mut doc = doc.clone();
            let new_type = if doc.attribute(input, "type") == Some("float") { "color3" } else { "float" };
            doc.set_attribute(input, "type", new_type).ok()?;
            Some((written(&doc), Some(doc.path(input))))
        },
        expect: Code::ConnectionTypeMismatch,
        materialx: MaterialX::Reports,
    },
    Mutation {
        name: "cycle between two nodes",
        apply: |doc| {
            let (input, upstream) = node_connected_to_node(doc)?;
            let down = doc.parent(input)?;
            let back = doc.children_of_kind(upstream, ElementKind::Input).next()?;
            let mut doc = doc.clone();
            let down_name = doc.name(down).to_owned();
            rebind(&mut doc, back, &down_name);
            Some((written(&doc), None))
        },
        expect: Code::Cycle,
        materialx: MaterialX::ReportsWhenReachable,
    },
    Mutation {
        name: "self-connection",
        apply: |doc| {
            let input = node_inputs(doc).next()?;
            let node = doc.parent(input)?;
            let mut doc = doc.clone();
            let name = doc.name(node).to_owned();
            rebind(&mut doc, input, &name);
            Some((written(&doc), Some(doc.path(input))))
        },
        expect: Code::SelfConnection,
        materialx: MaterialX::ReportsWhenReachable,
    },
    Mutation {
        name: "cycle no output reaches",
        apply: |doc| {
            let mut doc = doc.clone();
            let root = doc.root();
            for (name, other) in [("mtlx_cycle_a", "mtlx_cycle_b"), ("mtlx_cycle_b", "mtlx_cycle_a")] {
                let node = doc.add_element(root, "add", name, Position::Last).ok()?;
                doc.set_attribute(node, "type", "float").ok()?;
                let input = doc.add_element(node, "input", "in1", Position::Last).ok()?;
                doc.set_attribute(input, "type", "float").ok()?;
                doc.set_attribute(input, "nodename", other).ok()?;
            }
            Some((written(&doc), Some("mtlx_cycle_a".to_owned())))
        },
        expect: Code::Cycle,
        materialx: MaterialX::Silent,
    },
    Mutation {
        name: "name with a space",
        apply: |doc| {
            let node = doc.all_elements().find(|&e| doc.kind(e) == ElementKind::Node)?;
            let mut doc = doc.clone();
            doc.rename(node, "bad name").ok()?;
            Some((written(&doc), Some(doc.path(node))))
        },
        expect: Code::InvalidName,
        materialx: MaterialX::Reports,
    },
    Mutation {
        name: "duplicate sibling name",
        apply: |doc| {
            let node = doc.children(doc.root()).find(|&e| doc.kind(e) == ElementKind::Node)?;
            let name = doc.name(node).to_owned();
            let mut doc = doc.clone();
            let root = doc.root();
            let marker = doc.add_element(root, "constant", "mtlx_duplicate_marker", Position::Last).ok()?;
            doc.set_attribute(marker, "type", "float").ok()?;
            let text = written(&doc).replace("name=\"mtlx_duplicate_marker\"", &format!("name=\"{name}\""));
            Some((text, Some(name)))
        },
        expect: Code::DuplicateName,
        materialx: MaterialX::Silent,
    },
    Mutation {
        name: "interfacename naming nothing",
        apply: |doc| {
            let input = node_inputs(doc).find(|&i| has(doc, i, "interfacename"))?;
            let mut doc = doc.clone();
            doc.set_attribute(input, "interfacename", "no_such_input").ok()?;
            Some((written(&doc), Some(doc.path(input))))
        },
        expect: Code::NoSuchInterfaceInput,
        materialx: MaterialX::Reports,
    },
    Mutation {
        name: "input the definition does not declare",
        apply: |doc| {
            let defs = mtlx::Definitions::of(doc);
            let node = doc.all_elements().find(|&e| doc.kind(e) == ElementKind::Node && defs.nodedef(e).is_some())?;
            let mut doc = doc.clone();
            let input = doc.add_element(node, "input", "no_such_input", Position::Last).ok()?;
            doc.set_attribute(input, "type", "float").ok()?;
            doc.set_attribute(input, "value", "0").ok()?;
            Some((written(&doc), Some(doc.path(input))))
        },
        expect: Code::UndeclaredInput,
        materialx: MaterialX::Reports,
    },
    Mutation {
        name: "value that is no number",
        apply: |doc| {
            let input =
                node_inputs(doc).find(|&i| doc.attribute(i, "type") == Some("float") && has(doc, i, "value"))?;
            let mut doc = doc.clone();
            doc.set_attribute(input, "value", "not_a_number").ok()?;
            Some((written(&doc), Some(doc.path(input))))
        },
        expect: Code::InvalidValue,
        materialx: MaterialX::Reports,
    },
    Mutation {
        name: "output naming no output of a nodegraph",
        apply: |doc| {
            let input = doc.all_elements().find(|&i| doc.kind(i) == ElementKind::Input && has(doc, i, "nodegraph"))?;
            let mut doc = doc.clone();
            doc.set_attribute(input, "output", "no_such_output").ok()?;
            Some((written(&doc), Some(doc.path(input))))
        },
        expect: Code::NoSuchOutput,
        materialx: MaterialX::Reports,
    },
    Mutation {
        name: "connection to a multi-output node without output",
        apply: |doc| {
            let input = node_inputs(doc).find(|&i| {
                has(doc, i, "output")
                    && matches!(connection(doc, i), Ok(Some(c)) if matches!(c.source, Source::Node { node, .. } if doc.attribute(node, "type") == Some("multioutput")))
            })?;
            let mut doc = doc.clone();
            doc.remove_attribute(input, "output").ok()?;
            Some((written(&doc), Some(doc.path(input))))
        },
        expect: Code::MissingOutputName,
        materialx: MaterialX::Silent,
    },
    Mutation {
        name: "value beside a connection",
        apply: |doc| {
            let input = node_inputs(doc).find(|&i| has(doc, i, "nodename") && !has(doc, i, "value"))?;
            let mut doc = doc.clone();
            doc.set_attribute(input, "value", "").ok()?;
            Some((written(&doc), Some(doc.path(input))))
        },
        expect: Code::TooManyBindings,
        materialx: MaterialX::Reports,
    },
    Mutation {
        name: "input with no binding",
        apply: |doc| {
            let input = node_inputs(doc).find(|&i| {
                mtlx::connections::Bindings::of(doc, i).count() == 1 && doc.attribute(i, "value").is_some()
            })?;
            let mut doc = doc.clone();
            doc.remove_attribute(input, "value").ok()?;
            Some((written(&doc), Some(doc.path(input))))
        },
        expect: Code::UnboundInput,
        materialx: MaterialX::Reports,
    },
];

#[test]
fn mutated_corpus_documents_are_rejected() {
    let docs = support::corpus_documents();
    if docs.is_empty() {
        return;
    }
    let out_dir = std::env::var_os("MTLX_MUTATIONS_OUT").map(std::path::PathBuf::from);
    let mut failures = Vec::new();
    for mutation in MUTATIONS {
        let mut applied = 0;
        for path in &docs {
            let doc = support::read_with_library(path);
            if doc.version_numbers().is_some_and(|v| v < (1, 39)) {
                continue;
            }
            let Some((text, site)) = (mutation.apply)(&doc) else { continue };
            applied += 1;
            if let Some(dir) = &out_dir {
                let slug: String =
                    mutation.name.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
                let file = dir.join(&slug).join(support::short(path).replace('/', "__"));
                std::fs::create_dir_all(file.parent().expect("a folder")).expect("mutation folder");
                std::fs::write(&file, &text).expect("mutated document written");
            }
            let mutated = support::parse_with_library(&text);
            let diagnostics = validate(&mutated);
            let hit = diagnostics.iter().any(|d| d.code == mutation.expect && (site.is_none() || d.path == site));
            if !hit {
                let errors: Vec<String> =
                    diagnostics.iter().filter(|d| d.is_error()).map(|d| format!("    {d}")).collect();
                failures.push(format!(
                    "{} on {}: no {} at {site:?}; got\n{}",
                    mutation.name,
                    support::short(path),
                    mutation.expect,
                    errors.join("\n")
                ));
            }
            if mutation.materialx != MaterialX::Silent
                || mutation.expect.severity() == mtlx::diagnostic::Severity::Error
            {
                // Every mutation breaks a rule that is an error, whatever MaterialX says.
                assert!(!is_valid(&diagnostics), "{} on {} validates", mutation.name, support::short(path));
            }
        }
        assert!(applied >= 5, "{} applies to only {applied} corpus documents", mutation.name);
    }
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
}

// ----- size -------------------------------------------------------------

use mtlx::synthetic::{SyntheticSpec, generate};

fn synthetic_doc(nodes: usize) -> mtlx::Document {
    let text = generate(&SyntheticSpec::validation(nodes));
    let mut doc = mtlx::read_str(&text, "synthetic.mtlx", &mtlx::ReadOptions::default()).expect("synthetic document");
    doc.set_library(support::standard_library());
    doc
}

fn seconds(doc: &mtlx::Document) -> f64 {
    let start = std::time::Instant::now();
    std::hint::black_box(validate(doc));
    start.elapsed().as_secs_f64()
}

#[test]
fn validation_time_grows_linearly() {
    if support::standard_library().is_none() {
        return;
    }
    let small = synthetic_doc(20_000);
    let large = synthetic_doc(100_000);
    let diagnostics = validate(&large);
    assert!(diagnostics.is_empty(), "{:?}", &diagnostics[..diagnostics.len().min(5)]);
    // Best of five each, interleaved so that other work on the machine
    // weighs on both alike.
    let (mut best_small, mut best_large) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..5 {
        best_small = best_small.min(seconds(&small));
        best_large = best_large.min(seconds(&large));
    }
    let ratio = best_large / best_small;
    // Five times the nodes: linear is about 5; quadratic would be 25.
    assert!(ratio < 12.0, "100 000 nodes take {ratio:.1} times as long as 20 000");
}

#[test]
fn every_problem_of_a_large_document_is_reported() {
    if support::standard_library().is_none() {
        return;
    }
    // Break every group's chain in the same place: one diagnostic each.
    let spec = SyntheticSpec::validation(20_000);
    let text = generate(&spec).replace("nodename=\"n41\"", "nodename=\"missing\"");
    let mut doc = mtlx::read_str(&text, "synthetic.mtlx", &mtlx::ReadOptions::default()).expect("synthetic document");
    doc.set_library(support::standard_library());
    let dangling = validate(&doc).iter().filter(|d| d.code == Code::DanglingConnection).count();
    assert_eq!(dangling, spec.groups());
    assert_eq!(text.matches("nodename=\"missing\"").count(), spec.groups());
}

#[test]
fn the_design_note_lists_every_code() {
    let note = std::fs::read_to_string(support::repo_root().join("docs/validation.md")).expect("docs/validation.md");
    for &code in Code::ALL {
        assert!(note.contains(&format!("| {code} |")), "docs/validation.md does not list {code}");
    }
}
