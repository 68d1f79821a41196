use super::validate;
use crate::diagnostic::Code;
use crate::{ReadOptions, read_str};

fn codes(text: &str) -> Vec<(Code, Option<String>)> {
    let doc = read_str(text, "test.mtlx", &ReadOptions::default()).expect("reads");
    validate(&doc).into_iter().map(|d| (d.code, d.path)).collect()
}

#[test]
fn a_cycle_through_a_compound_graph_interface_is_found() {
    // a feeds g's interface input i; inside, n reads i and feeds g's
    // output; a reads that output: a <- g/o <- g/n <- g/i <- a.
    let text = r#"<materialx version="1.39">
  <nodegraph name="g">
    <input name="i" type="float" nodename="a" />
    <add name="n" type="float"><input name="in1" type="float" interfacename="i" /></add>
    <output name="o" type="float" nodename="n" />
  </nodegraph>
  <add name="a" type="float"><input name="in1" type="float" nodegraph="g" output="o" /></add>
</materialx>"#;
    let found = codes(text);
    assert!(found.contains(&(Code::Cycle, Some("g/i".to_owned()))), "{found:?}");
    assert_eq!(found.iter().filter(|(c, _)| *c == Code::Cycle).count(), 1, "one component, one diagnostic");
}

#[test]
fn a_long_chain_does_not_exhaust_the_stack() {
    let mut text = String::from("<materialx version=\"1.39\">\n");
    let n = 200_000;
    for i in 0..n {
        let up = (i + 1) % n;
        text.push_str(&format!(
            "<add name=\"n{i}\" type=\"float\"><input name=\"in1\" type=\"float\" nodename=\"n{up}\" /></add>\n"
        ));
    }
    text.push_str("</materialx>\n");
    let found = codes(&text);
    assert_eq!(
        found.iter().filter(|(c, _)| *c == Code::Cycle).collect::<Vec<_>>(),
        [&(Code::Cycle, Some("n0".to_owned()))]
    );
}

#[test]
fn diagnostics_come_in_document_order() {
    let text = r#"<materialx version="1.39">
  <add name="b" type="float"><input name="in1" type="float" nodename="x" /></add>
  <add name="a" type="float"><input name="in1" type="float" nodename="y" /></add>
  <add name="c" type="float"><input name="in1" type="float" nodename="c" /></add>
</materialx>"#;
    let paths: Vec<String> =
        codes(text).into_iter().filter(|(c, _)| *c != Code::NoDefinition).filter_map(|(_, p)| p).collect();
    assert_eq!(paths, ["b/in1", "a/in1", "c/in1"]);
}

#[test]
fn a_graph_output_anywhere_among_its_children_counts() {
    let graph =
        |children: &str| format!(r#"<materialx version="1.39"><nodegraph name="g">{children}</nodegraph></materialx>"#);
    let node = |n: &str| {
        format!(r#"<constant name="{n}" type="float"><input name="value" type="float" value="1" /></constant>"#)
    };
    let output = r#"<output name="o" type="float" nodename="a" />"#;
    let cases = [
        (format!("{output}{}{}{}", node("a"), node("b"), node("c")), false),
        (format!("{}{}{}{output}", node("a"), node("b"), node("c")), false),
        (format!("{}{}{output}{}{}", node("a"), node("b"), node("c"), node("d")), false),
        (format!("{}{}{}", node("a"), node("b"), node("c")), true),
        (node("a"), true),
        (String::new(), true),
    ];
    for (children, no_outputs) in cases {
        let found = codes(&graph(&children));
        assert_eq!(found.contains(&(Code::NoOutputs, Some("g".to_owned()))), no_outputs, "{children}: {found:?}");
    }
}

#[test]
fn connections_forward_in_the_document_are_no_cycle() {
    // b reads a, which is written after it: an edge forward, no loop.
    let text = r#"<materialx version="1.39">
  <add name="b" type="float"><input name="in1" type="float" nodename="a" /></add>
  <add name="a" type="float"><input name="in1" type="float" value="1" /></add>
  <output name="out" type="float" nodename="b" />
</materialx>"#;
    let found = codes(text);
    assert!(found.iter().all(|(c, _)| *c != Code::Cycle), "{found:?}");
}

#[test]
fn a_node_later_in_the_document_is_resolved_when_a_connection_needs_it() {
    // `b/in1` names output `nope` of `s`, written after it: the answer
    // needs `s`'s definition before the walk reaches `s`.
    let text = r#"<materialx version="1.39">
  <add name="b" type="float"><input name="in1" type="float" nodename="s" output="nope" /></add>
  <separate2 name="s" type="multioutput"><input name="in" type="vector2" value="1, 2" /></separate2>
  <nodedef name="ND_separate2_vector2" node="separate2">
    <input name="in" type="vector2" value="0, 0" />
    <output name="outx" type="float" />
    <output name="outy" type="float" />
  </nodedef>
</materialx>"#;
    let found = codes(text);
    assert!(found.contains(&(Code::NoSuchOutput, Some("b/in1".to_owned()))), "{found:?}");
}
