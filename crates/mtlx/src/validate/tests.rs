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

/// Every diagnostic of `text`: code, path and message.
fn diagnostics(text: &str) -> Vec<(Code, Option<String>, String)> {
    let doc = read_str(text, "test.mtlx", &ReadOptions::default()).expect("reads");
    validate(&doc).into_iter().map(|d| (d.code, d.path, d.message)).collect()
}

const TWO_CATEGORIES: &str = r#"
  <nodedef name="ND_one" node="one">
    <input name="in" type="float" value="0" />
    <output name="out" type="float" />
  </nodedef>
  <nodedef name="ND_two" node="two">
    <input name="a" type="float" value="0" />
    <output name="out" type="float" />
  </nodedef>"#;

#[test]
fn a_nodedef_of_another_category_leaves_the_node_s_category_undefined() {
    let text = format!(
        r#"<materialx version="1.39">{TWO_CATEGORIES}
  <one name="n" type="float" nodedef="ND_two"><input name="a" type="float" value="1" /></one>
</materialx>"#
    );
    let found = diagnostics(&text);
    let [(code, path, message)] = found.as_slice() else { panic!("{found:?}") };
    assert_eq!((*code, path.as_deref()), (Code::NoDefinition, Some("n")));
    assert!(message.contains("ND_two") && message.contains("<two>") && message.contains("<one>"), "{message}");
}

#[test]
fn a_nodedef_of_another_category_is_still_the_one_the_inputs_are_checked_against() {
    // MaterialX takes the named nodedef unchecked and reports the input it
    // does not declare: so does this, beside the warning.
    let text = format!(
        r#"<materialx version="1.39">{TWO_CATEGORIES}
  <one name="n" type="float" nodedef="ND_two"><input name="in" type="float" value="1" /></one>
</materialx>"#
    );
    let found: Vec<(Code, Option<String>)> = diagnostics(&text).into_iter().map(|(c, p, _)| (c, p)).collect();
    assert_eq!(found, [(Code::NoDefinition, Some("n".to_owned())), (Code::UndeclaredInput, Some("n/in".to_owned()))]);
}

#[test]
fn a_nodedef_of_the_node_s_own_category_draws_no_warning() {
    // Plain, and qualified by the document's namespace on both sides.
    for namespace in ["", r#" namespace="ns""#] {
        let text = format!(
            r#"<materialx version="1.39"{namespace}>{TWO_CATEGORIES}
  <one name="n" type="float" nodedef="ND_one"><input name="in" type="float" value="1" /></one>
</materialx>"#
        );
        assert_eq!(diagnostics(&text), [], "{namespace}");
    }
    // The nodedef's own namespace, and the node's from its nodegraph: both
    // `ns:one`. The same node outside the nodegraph is a plain `one`.
    let graph = |inside: bool| {
        let node = r#"<one name="n" type="float" nodedef="ND_one"><input name="in" type="float" value="1" /></one>"#;
        let (in_graph, outside) = if inside { (node, "") } else { ("", node) };
        format!(
            r#"<materialx version="1.39">
  <nodedef name="ND_one" node="one" namespace="ns"><input name="in" type="float" value="0" /><output name="out" type="float" /></nodedef>
  <nodegraph name="g" namespace="ns">{in_graph}<output name="o" type="float" nodename="d" /><dot name="d" type="float" /></nodegraph>
  {outside}
</materialx>"#
        )
    };
    let warned = |text: &str, path: &str| {
        diagnostics(text).iter().any(|(c, p, _)| *c == Code::NoDefinition && p.as_deref() == Some(path))
    };
    assert!(!warned(&graph(true), "g/n"), "{:?}", diagnostics(&graph(true)));
    assert!(warned(&graph(false), "n"), "{:?}", diagnostics(&graph(false)));
}

#[test]
fn a_nodedef_for_no_category_is_said_so() {
    let text = r#"<materialx version="1.39">
  <nodedef name="ND_none"><output name="out" type="float" /></nodedef>
  <one name="n" type="float" nodedef="ND_none" />
</materialx>"#;
    let found = diagnostics(text);
    let [(Code::NoDefinition, Some(path), message)] = found.as_slice() else { panic!("{found:?}") };
    assert_eq!(path, "n");
    assert!(message.contains("ND_none") && message.contains("no node category"), "{message}");
}

#[test]
fn a_nodedef_naming_nothing_is_an_error_only_where_the_category_is_declared() {
    // As MaterialX: an undeclared category is accepted ("custom nodes may be
    // declared elsewhere"), a declared one with no definition found is not
    // ("Node interface doesn't support this output type").
    let undeclared = format!(
        r#"<materialx version="1.39">{TWO_CATEGORIES}
  <custom name="n" type="float" nodedef="ND_missing" />
</materialx>"#
    );
    let found = diagnostics(&undeclared);
    let [(Code::NoDefinition, Some(path), message)] = found.as_slice() else { panic!("{found:?}") };
    assert_eq!(path, "n");
    assert!(message.contains("ND_missing") && message.contains("<custom>"), "{message}");

    let declared = format!(
        r#"<materialx version="1.39">{TWO_CATEGORIES}
  <one name="n" type="float" nodedef="ND_missing" />
</materialx>"#
    );
    let found: Vec<(Code, Option<String>)> = diagnostics(&declared).into_iter().map(|(c, p, _)| (c, p)).collect();
    assert_eq!(found, [(Code::NoSuchNodeDef, Some("n".to_owned()))]);
}

#[test]
fn an_output_of_an_undefined_node_must_be_one_it_declares() {
    let text = |outputs: &str, name: &str| {
        format!(
            r#"<materialx version="1.39">{TWO_CATEGORIES}
  <custom name="c" type="multioutput">{outputs}</custom>
  <one name="m" type="float"><input name="in" type="float" nodename="c" output="{name}" /></one>
</materialx>"#
        )
    };
    let declared = r#"<output name="x" type="float" />"#;
    let cases = [("", "x", true), (declared, "y", true), (declared, "x", false)];
    for (outputs, name, error) in cases {
        let found = diagnostics(&text(outputs, name));
        let reported = found.iter().find(|(c, p, _)| *c == Code::NoSuchOutput && p.as_deref() == Some("m/in"));
        assert_eq!(reported.is_some(), error, "{outputs} {name}: {found:?}");
        if let Some((_, _, message)) = reported {
            assert!(message.contains(&format!("'{name}'")) && message.contains("no definition"), "{message}");
        }
        assert!(found.iter().all(|(c, _, _)| *c == Code::NoSuchOutput || *c == Code::NoDefinition), "{found:?}");
    }
}
