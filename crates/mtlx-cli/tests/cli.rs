//! The `mtlx` binary, driven as users and acceptance checks drive it
//! (shared contract: exit codes, JSON shapes, atomic output).

mod bounded;
#[path = "../../mtlx/tests/support/corpus.rs"]
mod corpus;
mod edit_cli;
mod graph;
mod includes;
mod lsp;
mod traverse;

use corpus::{corpus, corpus_documents, golden, standard_libraries};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn mtlx(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mtlx")).args(args).output().expect("mtlx runs")
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn fixture(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../mtlx/tests/fixtures").join(relative)
}

#[test]
fn info_json_matches_materialx_over_the_corpus() {
    let Some(corpus) = corpus() else { return };
    let library = corpus.join("materialx-1.39.5/libraries");
    let library = library.to_str().unwrap();
    let (mut nodes, mut undefined) = (0, 0);
    for doc in corpus_documents(&corpus) {
        let out = mtlx(&["info", "--format", "json", "--library", library, doc.to_str().unwrap()]);
        assert!(out.status.success(), "{}: {}", doc.display(), stderr(&out));
        let info: Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
        let golden = golden(&corpus, &doc);
        // Documents older than 1.39 are compared as upgraded, as MaterialX reads them.
        assert_eq!(info["version"], golden["read"]["version"], "{}", doc.display());
        assert_eq!(info["elements"], golden["read"]["elements"], "{}", doc.display());
        assert_eq!(info["nodedefs"], golden["nodedefs"], "{}", doc.display());
        nodes += golden["nodedefs"].as_object().map_or(0, |m| m.len());
        undefined += golden["nodedefs"].as_object().map_or(0, |m| m.values().filter(|v| v.is_null()).count());
    }
    assert_eq!((nodes, undefined), (2083, 2), "every corpus node compared; MaterialX finds no definition for 2");
}

#[test]
fn fmt_matches_materialx_over_the_corpus() {
    let Some(corpus) = corpus() else { return };
    let mut same = 0;
    for doc in corpus_documents(&corpus) {
        let out = mtlx(&["fmt", doc.to_str().unwrap()]);
        assert!(out.status.success(), "{}: {}", doc.display(), stderr(&out));
        let golden = golden(&corpus, &doc);
        assert!(stdout(&out) == golden["read"]["xml"].as_str().unwrap(), "{}", doc.display());
        same += 1;
    }
    assert_eq!(same, 197, "every corpus document, the older ones upgraded");
}

#[test]
fn fmt_writes_atomically_and_may_overwrite_its_input() {
    let dir = tempfile::tempdir().unwrap();
    let source = std::fs::read_to_string(fixture("read/layout.mtlx")).unwrap();
    let expected = std::fs::read_to_string(fixture("read/layout.expected.mtlx")).unwrap();
    let input = dir.path().join("layout.mtlx");
    std::fs::write(&input, &source).unwrap();
    let out_path = dir.path().join("out.mtlx");
    let out = mtlx(&["fmt", input.to_str().unwrap(), "-o", out_path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(out.stdout.is_empty(), "nothing on stdout with -o");
    assert_eq!(std::fs::read_to_string(&out_path).unwrap(), expected);
    // -o naming the input: read fully first, then replaced in one rename.
    let out = mtlx(&["fmt", input.to_str().unwrap(), "-o", input.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(&input).unwrap(), expected);
    // No temporary file is left behind.
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().flatten().map(|e| e.file_name()).collect();
    assert_eq!(left.len(), 2, "{left:?}");
}

#[test]
fn a_failed_read_leaves_the_output_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("broken.mtlx");
    std::fs::write(&input, "<materialx version=\"1.39\">\n  <nodegraph name=\"g\">\n</materialx>\n").unwrap();
    let before = std::fs::read(&input).unwrap();
    let out = mtlx(&["fmt", input.to_str().unwrap(), "-o", input.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read(&input).unwrap(), before);
}

#[test]
fn malformed_documents_exit_2_with_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &[u8], &str); 5] = [
        (
            "unclosed.mtlx",
            b"<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n  <nodegraph name=\"g\">\n</materialx>\n",
            ":4:1:",
        ),
        (
            "entity.mtlx",
            b"<materialx version=\"1.39\">\n  <constant name=\"c&bogus;\" type=\"float\" />\n</materialx>\n",
            ":2:20:",
        ),
        ("binary.mtlx", b"\x7fELF\x02\x01\x01\x00\xff\xfe\x00\x00", ":1:9:"),
        ("empty.mtlx", b"", ":1:1:"),
        (
            "truncated.mtlx",
            b"<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n  <constant name=\"c\" ty",
            ":3:3:",
        ),
    ];
    for (name, bytes, at) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, bytes).unwrap();
        for command in ["fmt", "info"] {
            let out = mtlx(&[command, path.to_str().unwrap()]);
            assert_eq!(out.status.code(), Some(2), "{command} {name}: {}", stderr(&out));
            let message = stderr(&out);
            assert!(message.contains(&format!("{name}{at}")), "{command} {name}: {message}");
            assert!(!message.contains("panicked"), "{message}");
        }
    }
}

#[test]
fn usage_errors_and_missing_files_exit_2() {
    assert_eq!(mtlx(&["info"]).status.code(), Some(2));
    assert_eq!(mtlx(&["no-such-command"]).status.code(), Some(2));
    let out = mtlx(&["fmt", "/no/such/file.mtlx"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("/no/such/file.mtlx"));
}

#[test]
fn info_reports_definitions_and_graphs() {
    let Some(library) = standard_libraries() else { return };
    let out = mtlx(&[
        "info",
        "--format",
        "json",
        "--library",
        library.to_str().unwrap(),
        fixture("read/element_kinds.mtlx").to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let info: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(info["version"], "1.39");
    assert_eq!(info["materials"], serde_json::json!(["material"]));
    assert_eq!(info["nodedefs"]["shading/tinted"], "ND_tint_color3");
    assert_eq!(info["nodedefs"]["surface"], "ND_standard_surface_surfaceshader");
    let undefined = info["undefined_nodes"].as_array().unwrap();
    assert!(undefined.contains(&"shading/odd".into()) && undefined.contains(&"extra".into()), "{undefined:?}");
    let graphs = info["nodegraphs"].as_array().unwrap();
    let kind = |name: &str| graphs.iter().find(|g| g["path"] == name).map(|g| g["kind"].clone());
    assert_eq!(kind("NG_tint_color3"), Some("functional".into()));
    assert_eq!(kind("shading"), Some("compound".into()));
    // An untargeted look-up takes the first implementation in document order,
    // as MaterialX's getImplementation("") does: here the studio_glsl source,
    // not the nodegraph, so the instance does not count as graph-implemented.
    assert!(!info["graph_implemented_nodes"].as_array().unwrap().contains(&"shading/tinted".into()));
    // The text form says the same things for people.
    let text =
        mtlx(&["info", "--library", library.to_str().unwrap(), fixture("read/element_kinds.mtlx").to_str().unwrap()]);
    let text = stdout(&text);
    assert!(text.contains("version: 1.39") && text.contains("shading/odd"), "{text}");
}

#[test]
fn fmt_check_lists_the_files_that_would_change() {
    let dir = tempfile::tempdir().unwrap();
    let clean = dir.path().join("clean.mtlx");
    let messy = dir.path().join("messy.mtlx");
    let broken = dir.path().join("broken.mtlx");
    std::fs::copy(fixture("read/layout.expected.mtlx"), &clean).unwrap();
    std::fs::copy(fixture("read/layout.mtlx"), &messy).unwrap();
    std::fs::write(&broken, "<materialx>").unwrap();
    let before = std::fs::read(&messy).unwrap();

    let out = mtlx(&["fmt", "--check", clean.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(out.stdout.is_empty());

    let out = mtlx(&["fmt", "--check", clean.to_str().unwrap(), messy.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert_eq!(stdout(&out).trim(), messy.to_str().unwrap());
    assert_eq!(std::fs::read(&messy).unwrap(), before, "--check writes nothing");

    let out = mtlx(&["fmt", "--check", clean.to_str().unwrap(), broken.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("broken.mtlx:1:"), "{}", stderr(&out));

    // Without --check, fmt writes one document.
    let out = mtlx(&["fmt", clean.to_str().unwrap(), messy.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
}

// ----- validate ------------------------------------------------------------

fn validate_fixture(name: &str) -> String {
    fixture(&format!("validate/{name}.mtlx")).to_str().unwrap().to_owned()
}

#[test]
fn validate_json_reports_every_file_with_code_element_and_line() {
    let dangling = validate_fixture("e101_err_dangling_nodename");
    let warning = validate_fixture("w201_warn_no_definition");
    let good = validate_fixture("ok_graph");
    let out = mtlx(&["validate", "--format", "json", &dangling, &warning, &good]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let report: Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let files = report.as_array().expect("one entry per file");
    assert_eq!(files.len(), 3);
    assert_eq!(files[0]["file"], dangling.as_str());
    assert_eq!(files[0]["ok"], false);
    let d = &files[0]["diagnostics"][0];
    assert_eq!(d["severity"], "error");
    assert_eq!(d["code"], "MTLX-E101");
    assert_eq!(d["element"], "n/in");
    assert_eq!(d["line"], 8);
    // The value of nodename="missing" starts at column 45 of that line (4 spaces, then 40 characters before it).
    assert_eq!(d["column"], 45);
    assert!(d["message"].as_str().unwrap().contains("missing"));
    assert_eq!(files[1]["ok"], true, "a warning leaves a file ok");
    assert_eq!(files[1]["diagnostics"][0]["severity"], "warning");
    assert_eq!(files[2]["ok"], true);
}

#[test]
fn validate_strict_fails_on_warnings() {
    let warning = validate_fixture("w201_warn_no_definition");
    assert_eq!(mtlx(&["validate", &warning]).status.code(), Some(0));
    let out = mtlx(&["validate", "--strict", "--format", "json", &warning]);
    assert_eq!(out.status.code(), Some(1));
    let report: Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    assert_eq!(report[0]["ok"], false);
}

#[test]
fn validate_text_shows_the_source_line_and_a_caret() {
    let out = mtlx(&["validate", &validate_fixture("e101_err_dangling_nodename")]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stdout(&out).is_empty(), "text diagnostics go to stderr");
    let text = stderr(&out);
    assert!(text.contains("error[MTLX-E101]"), "{text}");
    assert!(text.contains("e101_err_dangling_nodename.mtlx:8:45"), "{text}");
    assert!(text.contains(r#"<input name="in" type="float" nodename="missing" />"#), "{text}");
    assert!(text.contains("^^^^^^^ n/in"), "{text}");
    assert!(text.contains("invalid, 1 error"), "{text}");
}

#[test]
fn validate_exits_2_on_unreadable_files_and_still_reports_the_others() {
    let dir = tempfile::tempdir().unwrap();
    let broken = dir.path().join("broken.mtlx");
    std::fs::write(&broken, "<materialx version=\"1.39\"><add name=\"a\"></materialx>").unwrap();
    let missing = dir.path().join("missing.mtlx");
    let good = validate_fixture("ok_graph");
    let out = mtlx(&["validate", "--format", "json", broken.to_str().unwrap(), missing.to_str().unwrap(), &good]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let report: Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    assert_eq!(report[0]["ok"], false);
    assert_eq!(report[0]["diagnostics"][0]["code"], "MTLX-E000");
    assert!(report[0]["diagnostics"][0]["line"].is_number());
    assert_eq!(report[1]["diagnostics"][0]["code"], "MTLX-E000");
    assert_eq!(report[2]["ok"], true);
}

#[test]
fn validate_agrees_with_materialx_over_the_corpus() {
    let Some(corpus) = corpus() else { return };
    let library = corpus.join("materialx-1.39.5/libraries");
    let docs = corpus_documents(&corpus);
    let mut args = vec!["validate".to_owned(), "--format".into(), "json".into(), "--library".into()];
    args.push(library.to_str().unwrap().to_owned());
    args.extend(docs.iter().map(|d| d.to_str().unwrap().to_owned()));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = mtlx(&args);
    let report: Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let mut differ = Vec::new();
    for (doc, entry) in docs.iter().zip(report.as_array().unwrap()) {
        if golden(&corpus, doc)["validate"]["ok"] != entry["ok"] {
            differ.push(doc.file_name().unwrap().to_string_lossy().into_owned());
        }
    }
    differ.sort();
    // Where the project's stricter rules fire (listed with their rules in
    // the library's validation tests).
    assert_eq!(differ, ["cascade_nodegraphs.mtlx", "top_level_input.mtlx"]);
    assert_eq!(out.status.code(), Some(1));
}

// ----- robustness ----------------------------------------------------------

/// Every subcommand on every regression case (hostile or broken documents
/// of our own, and minimised fuzz findings): a result or a clear error, the
/// exit status of the contract, never a panic.
#[test]
fn no_subcommand_panics_on_a_regression_case() {
    let dir = fixture("regressions");
    let mut cases: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("regression cases")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "mtlx"))
        .collect();
    cases.sort();
    assert!(cases.len() >= 7);
    let library = standard_libraries();
    for case in &cases {
        let file = case.to_str().unwrap();
        let doc = std::fs::read_to_string(case).unwrap_or_default();
        // Some path in the document to aim element-taking subcommands at.
        let some_path = ["mat", "out", "result", "loop", "g", "c", "m"]
            .into_iter()
            .find(|p| doc.contains(&format!("name=\"{p}\"")))
            .unwrap_or("out");
        let port = format!("{some_path}/out");
        let runs: Vec<Vec<&str>> = vec![
            vec!["validate", file],
            vec!["validate", "--format", "json", "--strict", file],
            vec!["info", "--format", "json", file],
            vec!["fmt", file],
            vec!["fmt", "--check", file],
            vec!["traverse", file, "--upstream", some_path],
            vec!["traverse", file, "--downstream", some_path, "--format", "json"],
            vec!["traverse", file, "--upstream", some_path, "--into-definitions"],
            vec!["flatten", file],
            vec!["flatten", "--all-nodegraphs", file],
            vec!["shadergraph", file, "--element", some_path, "--format", "json"],
            vec!["group", file, "--nodes", some_path, "--name", "grouped"],
            vec!["publish", file, "--nodegraph", some_path, "--node", "published", "--replace"],
            vec!["complete", file],
            vec!["complete", "--minimize", file],
            vec!["interface", file, "--rename", &port, "--to", "renamed"],
        ];
        for mut args in runs {
            if let Some(lib) = &library {
                args.extend(["--library", lib.to_str().unwrap()]);
            }
            let out = mtlx(&args);
            let code = out.status.code();
            assert!(matches!(code, Some(0..=2)), "{args:?}: exit {code:?}\n{}", stderr(&out));
            assert!(!stderr(&out).contains("panicked"), "{args:?}:\n{}", stderr(&out));
            if code == Some(2) {
                assert!(!stderr(&out).trim().is_empty(), "{args:?}: exit 2 says why");
            }
        }
    }
}

#[test]
fn flatten_writes_a_flattened_document_and_refuses_bad_selectors() {
    let Some(library) = standard_libraries() else { return };
    let lib = library.to_str().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("flat.mtlx");
    let input = fixture("flatten/bindings.mtlx");
    let out = mtlx(&["flatten", "--library", lib, input.to_str().unwrap(), "-o", out_path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).is_empty(), "the document goes to the file");
    let text = std::fs::read_to_string(&out_path).unwrap();
    assert!(!text.contains("<tint "), "every instance is flattened:\n{text}");
    assert!(text.contains("geomNode_UV0") && !text.contains("output=\"\"") && !text.contains("interfacename=\"\""));
    // One instance only: the others stay.
    let out = mtlx(&["flatten", "--library", lib, input.to_str().unwrap(), "--node", "t_conn"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("name=\"t_value\"") && !text.contains("name=\"t_conn\""), "{text}");
    // Dissolving nodegraphs leaves none that is compound.
    let out =
        mtlx(&["flatten", "--library", lib, fixture("flatten/dissolve.mtlx").to_str().unwrap(), "--all-nodegraphs"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(!stdout(&out).contains("<nodegraph"), "{}", stdout(&out));
    let out = mtlx(&[
        "flatten",
        "--library",
        lib,
        fixture("flatten/dissolve.mtlx").to_str().unwrap(),
        "--nodegraph",
        "inner",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(!stdout(&out).contains("name=\"inner\"") && stdout(&out).contains("name=\"g\""));
    // A node that is not there: a usage error.
    let out = mtlx(&["flatten", "--library", lib, input.to_str().unwrap(), "--node", "missing"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("no node 'missing'"), "{}", stderr(&out));
    // Refusals: exit 1 with the reason.
    for args in [vec!["--node", "red"], vec!["--nodegraph", "NG_tint"]] {
        let mut all = vec!["flatten", "--library", lib, input.to_str().unwrap()];
        all.extend(args.iter().copied());
        let out = mtlx(&all);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {}", stderr(&out));
        assert!(!stderr(&out).is_empty());
    }
    let out = mtlx(&["flatten", "--library", lib, fixture("flatten/recursive.mtlx").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("instantiates it again"), "{}", stderr(&out));
    // Unreadable input: exit 2.
    let out = mtlx(&["flatten", "--library", lib, dir.path().join("none.mtlx").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn shadergraph_json_is_the_contract() {
    let Some(library) = standard_libraries() else { return };
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/tiled_brass.mtlx");
    let out = mtlx(&[
        "shadergraph",
        example.to_str().unwrap(),
        "--element",
        "brass",
        "--format",
        "json",
        "--library",
        library.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let graph: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(graph["element"], "brass");
    let nodes = graph["nodes"].as_array().unwrap();
    let names: Vec<&str> = nodes.iter().map(|n| n["name"].as_str().unwrap()).collect();
    // Upstream first: the texture coordinates before what reads them, the
    // material last; the nodegraph itself is gone.
    let at = |n: &str| names.iter().position(|x| *x == n).unwrap_or_else(|| panic!("{n} in {names:?}"));
    assert!(at("brass_pattern/uv") < at("brass_pattern/scaled_uv"));
    assert_eq!(names.last(), Some(&"brass"));
    assert!(!names.contains(&"brass_pattern"));
    for node in nodes {
        for input in node["inputs"].as_array().unwrap() {
            for key in ["name", "type", "value", "connection", "public", "path"] {
                assert!(input.get(key).is_some(), "{key} missing in {input}");
            }
        }
    }
    // The interface input the multiply reads is public under its own path.
    let public: Vec<&str> = graph["public_inputs"].as_array().unwrap().iter().map(|p| p.as_str().unwrap()).collect();
    assert!(public.contains(&"brass_pattern/tiling"), "{public:?}");
    assert!(public.contains(&"brass_surface/metalness"), "{public:?}");
    // An element that is not renderable is refused with a reason.
    let out = mtlx(&[
        "shadergraph",
        example.to_str().unwrap(),
        "--element",
        "nowhere",
        "--library",
        library.to_str().unwrap(),
    ]);
    assert!(matches!(out.status.code(), Some(1 | 2)), "{}", stderr(&out));
    assert!(!stderr(&out).is_empty());
}

#[test]
fn output_files_are_whole_in_pieces_and_keep_their_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    // Large enough to be written in many pieces on the writing thread.
    let mut text = String::from("<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n");
    for i in 0..4000 {
        text.push_str(&format!("  <constant name=\"c{i}\" type=\"float\">\n    <input name=\"value\" type=\"float\" value=\"{i}\" />\n  </constant>\n"));
    }
    text.push_str("</materialx>\n");
    let input = dir.path().join("many.mtlx");
    std::fs::write(&input, &text).unwrap();
    let out_path = dir.path().join("out.mtlx");
    let out = mtlx(&["fmt", input.to_str().unwrap(), "-o", out_path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(&out_path).unwrap(), text, "every piece, in order");
    let to_stdout = mtlx(&["fmt", input.to_str().unwrap()]);
    assert_eq!(stdout(&to_stdout), text);
    // A new file is readable by others as any file made with the umask
    // (not a temporary file's 0600); a replaced one keeps its mode.
    assert_ne!(std::fs::metadata(&out_path).unwrap().permissions().mode() & 0o044, 0);
    std::fs::set_permissions(&out_path, std::fs::Permissions::from_mode(0o640)).unwrap();
    let out = mtlx(&["fmt", input.to_str().unwrap(), "-o", out_path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(std::fs::metadata(&out_path).unwrap().permissions().mode() & 0o7777, 0o640);
}
