//! `mtlx group`, `publish`, `complete` and `interface`, as the contract
//! describes them: the edited document on stdout or in `-o OUT`, exit 1 with
//! the reason when the document refuses the edit, 2 for usage errors.

use std::path::PathBuf;

use super::{mtlx, stderr, stdout};

fn fixture(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../mtlx/tests/fixtures/group").join(name).display().to_string()
}

/// Whether the standard libraries are installed where the CLI finds them.
fn libraries() -> bool {
    let out = mtlx(&["validate", &fixture("scene.mtlx")]);
    let ok = out.status.code() == Some(0);
    if !ok {
        eprintln!("SKIPPED: the standard libraries are not installed: {}", stderr(&out));
    }
    ok
}

#[test]
fn group_writes_the_grouped_document_and_it_validates() {
    if !libraries() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("grouped.mtlx");
    let out_str = out_path.display().to_string();
    let out = mtlx(&["group", &fixture("scene.mtlx"), "--nodes", "scaled,tinted", "--name", "mid", "-o", &out_str]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = std::fs::read_to_string(&out_path).unwrap();
    assert!(text.contains("<nodegraph name=\"mid\">"), "{text}");
    assert!(text.contains("interfacename=\"in1\""), "{text}");
    let check = mtlx(&["validate", &out_str]);
    assert_eq!(check.status.code(), Some(0), "{}", stdout(&check));
}

#[test]
fn group_refusals_exit_1_with_the_reason() {
    if !libraries() {
        return;
    }
    let scene = fixture("scene.mtlx");
    for (nodes, name, reason) in [("scaled,graph/dim", "g", "are not siblings"), ("scaled", "tinted", "already taken")]
    {
        let out = mtlx(&["group", &scene, "--nodes", nodes, "--name", name]);
        assert_eq!(out.status.code(), Some(1), "{nodes}: {}", stderr(&out));
        assert!(stderr(&out).contains(reason), "{nodes}: {}", stderr(&out));
        assert!(stdout(&out).is_empty());
    }
    let usage = mtlx(&["group", &scene, "--name", "g"]);
    assert_eq!(usage.status.code(), Some(2));
    // Paths that name no node are usage errors, not refusals.
    for (nodes, reason) in [("scaled,nonesuch", "no node 'nonesuch'"), ("tint_out", "is an output, not a node")] {
        let out = mtlx(&["group", &scene, "--nodes", nodes, "--name", "g"]);
        assert_eq!(out.status.code(), Some(2), "{nodes}: {}", stderr(&out));
        assert!(stderr(&out).contains(reason), "{nodes}: {}", stderr(&out));
    }
}

#[test]
fn publish_makes_a_definition_and_replace_an_instance() {
    if !libraries() {
        return;
    }
    let scene = fixture("scene.mtlx");
    let out = mtlx(&[
        "publish",
        &scene,
        "--nodegraph",
        "graph",
        "--node",
        "dimmer",
        "--nodegroup",
        "texture2d",
        "--version",
        "2.0",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(
        text.contains("<nodedef name=\"ND_dimmer\" node=\"dimmer\" nodegroup=\"texture2d\" version=\"2.0\">"),
        "{text}"
    );
    assert!(text.contains("<nodegraph name=\"NG_dimmer\" nodedef=\"ND_dimmer\">"), "{text}");
    let replaced =
        mtlx(&["publish", &scene, "--nodegraph", "graph", "--node", "dimmer", "--nodedef", "ND_dim", "--replace"]);
    assert_eq!(replaced.status.code(), Some(0), "{}", stderr(&replaced));
    assert!(stdout(&replaced).contains("<dimmer name=\"graph\" type=\"multioutput\""), "{}", stdout(&replaced));
    let taken = mtlx(&["publish", &scene, "--nodegraph", "graph", "--node", "x", "--nodedef", "ND_image_color3"]);
    assert_eq!(taken.status.code(), Some(1));
    assert!(stderr(&taken).contains("already taken"), "{}", stderr(&taken));
    let missing = mtlx(&["publish", &scene, "--nodegraph", "nonesuch", "--node", "x"]);
    assert_eq!(missing.status.code(), Some(2), "a path that names nothing is a usage error");
}

#[test]
fn complete_and_minimize_round_trip() {
    if !libraries() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let completed = dir.path().join("completed.mtlx").display().to_string();
    let out = mtlx(&["complete", &fixture("complete.mtlx"), "-o", &completed]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = std::fs::read_to_string(&completed).unwrap();
    assert!(text.contains("name=\"uaddressmode\""), "{text}");
    assert!(!text.contains("name=\"texcoord\""), "{text}");
    let a = mtlx(&["complete", "--minimize", &completed]);
    let b = mtlx(&["complete", "--minimize", &fixture("complete.mtlx")]);
    assert_eq!(a.status.code(), Some(0));
    assert_eq!(stdout(&a), stdout(&b));
    assert!(!stdout(&b).contains("name=\"filtertype\""));
}

#[test]
fn complete_declares_the_outputs_of_multioutput_nodes() {
    if !libraries() {
        return;
    }
    let out = mtlx(&["complete", &fixture("complete_outputs.mtlx")]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("<output name=\"outg\" type=\"float\" />"), "{text}");
    assert!(text.contains("<output name=\"outz\" type=\"float\" />"), "{text}");
    assert!(stderr(&out).contains("added 0 input(s) and 7 output(s) to 3 node(s)"), "{}", stderr(&out));
    let min = mtlx(&["complete", "--minimize", &fixture("complete_outputs.mtlx")]);
    assert_eq!(min.status.code(), Some(0), "{}", stderr(&min));
    assert!(!stdout(&min).contains("name=\"outy\""), "{}", stdout(&min));
    assert!(stdout(&min).contains("name=\"outx\""), "{}", stdout(&min));
    assert!(stderr(&min).contains("removed 0 input(s) and 2 output(s)"), "{}", stderr(&min));
}

#[test]
fn interface_publishes_unpublishes_and_renames() {
    if !libraries() {
        return;
    }
    let scene = fixture("scene.mtlx");
    let out = mtlx(&["interface", &scene, "--publish", "graph/picture/file", "--as", "texture"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(
        stdout(&out).contains("<input name=\"texture\" type=\"filename\" value=\"grid.png\" />"),
        "{}",
        stdout(&out)
    );
    let out = mtlx(&["interface", &scene, "--unpublish", "graph/gain"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(!stdout(&out).contains("interfacename=\"gain\""));
    assert!(!stdout(&out).contains("interfacename=\"\""));
    let out = mtlx(&["interface", &scene, "--rename", "graph/out", "--to", "result"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stdout(&out).contains("nodegraph=\"graph\" output=\"result\""), "{}", stdout(&out));
    let refused = mtlx(&["interface", &scene, "--rename", "graph/gain", "--to", "tone"]);
    assert_eq!(refused.status.code(), Some(1));
    assert!(stderr(&refused).contains("already taken"), "{}", stderr(&refused));
    let connected = mtlx(&["interface", &scene, "--publish", "graph/dim/in1"]);
    assert_eq!(connected.status.code(), Some(1));
    let usage = mtlx(&["interface", &scene, "--rename", "graph/gain"]);
    assert_eq!(usage.status.code(), Some(2));
}

/// Every command that takes an element's path looks it up the same way:
/// a path that names nothing, the document itself (`""`), or an element of
/// the wrong kind is a usage error (exit 2) saying so, and nothing is
/// written.
#[test]
fn every_command_refuses_a_path_that_names_no_fitting_element_alike() {
    let scene = fixture("scene.mtlx");
    let cases: Vec<Vec<&str>> = vec![
        vec!["group", &scene, "--nodes", "nonesuch", "--name", "g"],
        vec!["group", &scene, "--nodes", "graph", "--name", "g"],
        vec!["publish", &scene, "--nodegraph", "nonesuch", "--node", "x"],
        vec!["publish", &scene, "--nodegraph", "", "--node", "x"],
        vec!["flatten", &scene, "--node", "nonesuch"],
        vec!["interface", &scene, "--unpublish", "nonesuch"],
        vec!["traverse", &scene, "--upstream", "nonesuch"],
        vec!["traverse", &scene, "--upstream", ""],
        vec!["traverse", &scene, "--downstream", "graph/out"],
        vec!["graph", &scene, "--root", "nonesuch"],
        vec!["shadergraph", &scene, "--element", "nonesuch"],
        vec!["shadergraph", &scene, "--element", ""],
    ];
    for args in cases {
        let out = mtlx(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        let err = stderr(&out);
        assert!(err.contains("no ") || err.contains(", not "), "{args:?}: {err}");
        assert!(stdout(&out).is_empty(), "{args:?} wrote a document: {}", stdout(&out));
    }
}
