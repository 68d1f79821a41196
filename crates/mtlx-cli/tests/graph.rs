//! `mtlx graph`, as the contract describes it.

use std::path::PathBuf;
use std::process::Output;

use super::{mtlx, stderr, stdout};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../mtlx/tests/fixtures/export").join(name)
}

fn graph(args: &[&str]) -> Output {
    mtlx(&[&["graph"], args].concat())
}

#[test]
fn every_format_and_direction() {
    let file = fixture("nested.mtlx");
    let file = file.to_str().unwrap();
    let mermaid = graph(&[file]);
    assert_eq!(mermaid.status.code(), Some(0), "{}", stderr(&mermaid));
    let mermaid = stdout(&mermaid);
    assert!(mermaid.starts_with("graph TD;\n"), "{mermaid}");
    assert!(mermaid.contains("outer_base([outer/base]) ==.in2==> outer_sum[outer/sum]"), "{mermaid}");
    assert!(mermaid.contains("tex[tex] --.coat_color--> shader[shader]"), "{mermaid}");
    for (direction, head) in [("LR", "graph LR;"), ("bt", "graph BT;"), ("RL", "graph RL;")] {
        assert!(stdout(&graph(&[file, "--direction", direction])).starts_with(head), "{direction}");
    }
    let dot = stdout(&graph(&[file, "--format", "dot", "--direction", "LR"]));
    assert!(dot.starts_with("digraph mtlx {\n  rankdir=LR;"), "{dot}");
    let svg = stdout(&graph(&[file, "--format", "svg"]));
    assert!(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""), "{svg}");
    let html = stdout(&graph(&[file, "--format", "html"]));
    assert!(html.starts_with("<!DOCTYPE html>") && html.contains("<svg") && html.contains("<script>"));
    let json: serde_json::Value = serde_json::from_slice(&graph(&[file, "--format", "json"]).stdout).expect("JSON");
    assert_eq!(json["roots"], serde_json::json!(["outer/out", "material"]));
}

#[test]
fn one_root_values_and_output_file() {
    let file = fixture("nested.mtlx");
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("g.mmd");
    let out = graph(&[file.to_str().unwrap(), "--root", "material", "--values", "-o", out_path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    assert!(out.stdout.is_empty());
    let written = std::fs::read_to_string(&out_path).unwrap();
    assert!(written.contains("tex[\"tex<br/>file = grid.png\"]"), "{written}");
    assert!(!written.contains("outer/out]"), "only what is upstream of the root: {written}");
}

#[test]
fn bad_roots_and_cycles() {
    let file = fixture("nested.mtlx");
    let missing = graph(&[file.to_str().unwrap(), "--root", "nothing"]);
    assert_eq!(missing.status.code(), Some(2));
    let input = graph(&[file.to_str().unwrap(), "--root", "outer/base"]);
    assert_eq!(input.status.code(), Some(2));
    assert!(stderr(&input).contains("not an output or node"));
    let cycle = graph(&[fixture("cycle.mtlx").to_str().unwrap()]);
    assert_eq!(cycle.status.code(), Some(1));
    assert!(stdout(&cycle).contains("b[b] --.in1--> a[a]"));
    assert!(stderr(&cycle).contains("cycle"));
}
