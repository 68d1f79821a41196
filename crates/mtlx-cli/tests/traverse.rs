//! `mtlx traverse`, as the contract describes it.

use serde_json::{Value, json};
use std::path::PathBuf;
use std::process::Output;

use super::mtlx;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../mtlx/tests/fixtures/traverse").join(name)
}

fn json_of(output: &Output) -> Value {
    serde_json::from_slice(&output.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&output.stdout)))
}

#[test]
fn upstream_json_is_the_contract() {
    let file = fixture("nodegraph_output.mtlx");
    let out = mtlx(&["traverse", file.to_str().unwrap(), "--upstream", "M", "--format", "json"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(
        json_of(&out),
        json!({"root": "M", "edges": [
            ["SR", "M/surfaceshader", "M"],
            ["NG/mul", "SR/base_color", "SR"],
            ["NG/img", "NG/mul/in1", "NG/mul"],
        ]})
    );
    let out = mtlx(&["traverse", file.to_str().unwrap(), "--upstream", "NG/out", "--format", "json"]);
    assert_eq!(json_of(&out)["edges"][0], json!(["NG/mul", null, "NG/out"]));
}

#[test]
fn downstream_json_has_ports_and_edges() {
    let file = fixture("interface.mtlx");
    let out = mtlx(&["traverse", file.to_str().unwrap(), "--downstream", "src", "--format", "json"]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        json_of(&out),
        json!({"root": "src", "ports": ["NG/in", "NG/add/in1"], "edges": [
            ["src", "NG/add/in1", "NG/add"],
            ["NG/add", null, "NG/out"],
        ]})
    );
}

#[test]
fn text_is_readable() {
    let file = fixture("chain.mtlx");
    let out = mtlx(&["traverse", file.to_str().unwrap(), "--upstream", "a"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("upstream of a:"), "{text}");
    assert!(text.contains("c --[a/in1]--> a"), "{text}");
}

#[test]
fn a_cycle_is_reported_and_exits_1() {
    let file = fixture("cycle.mtlx");
    let out = mtlx(&["traverse", file.to_str().unwrap(), "--upstream", "out", "--format", "json"]);
    assert_eq!(out.status.code(), Some(1));
    let value = json_of(&out);
    assert_eq!(value["edges"], json!([["a", null, "out"], ["b", "a/in1", "a"]]));
    assert_eq!(value["error"]["kind"], "cycle");
    assert_eq!(value["error"]["path"], json!(["out", "a", "b", "a"]));
    assert!(String::from_utf8_lossy(&out.stderr).contains("Encountered cycle at element"));
}

#[test]
fn bad_paths_are_usage_errors() {
    let file = fixture("chain.mtlx");
    let file = file.to_str().unwrap();
    assert_eq!(mtlx(&["traverse", file, "--upstream", "nothing"]).status.code(), Some(2));
    assert_eq!(mtlx(&["traverse", file, "--upstream", "a/in1"]).status.code(), Some(2));
    assert_eq!(mtlx(&["traverse", file]).status.code(), Some(2));
    assert_eq!(mtlx(&["traverse", file, "--upstream", "a", "--downstream", "a"]).status.code(), Some(2));
}

#[test]
fn every_root_and_every_node() {
    let file = fixture("chain.mtlx");
    let out = mtlx(&["traverse", file.to_str().unwrap(), "--all-roots", "--format", "json"]);
    assert_eq!(out.status.code(), Some(0));
    let roots = json_of(&out);
    assert_eq!(roots.as_array().map(Vec::len), Some(1));
    assert_eq!(roots[0]["root"], "out");
    assert_eq!(roots[0]["edges"].as_array().map(Vec::len), Some(7));
    let out = mtlx(&["traverse", file.to_str().unwrap(), "--all-nodes", "--format", "json"]);
    let nodes = json_of(&out);
    let names: Vec<&str> = nodes.as_array().unwrap().iter().filter_map(|w| w["root"].as_str()).collect();
    assert_eq!(names, ["c", "a", "m", "s", "b"]);
    assert_eq!(nodes[0]["ports"], json!(["a/in1", "a/in2"]));
}
