use super::*;
use crate::document::{EditError, Position};
use crate::{ReadOptions, read_str};

const GRAPHS: &str = r#"<?xml version="1.0"?>
<materialx version="1.39">
  <nodegraph name="outer">
    <input name="scale" type="float" value="2" />
    <image name="img" type="color3" />
    <multiply name="mul" type="color3">
      <input name="in1" type="color3" nodename="img" />
      <input name="in2" type="float" interfacename="scale" />
    </multiply>
    <nodegraph name="inner">
      <input name="src" type="color3" nodename="mul" />
      <add name="add" type="color3">
        <input name="in1" type="color3" interfacename="src" />
      </add>
      <output name="out" type="color3" nodename="add" />
    </nodegraph>
    <output name="out" type="color3" nodegraph="inner" output="out" />
    <output name="broken" type="color3" nodename="missing" />
  </nodegraph>
  <separate3 name="sep" type="multioutput">
    <input name="in" type="color3" nodegraph="outer" output="out" />
  </separate3>
  <constant name="c" type="float">
    <input name="value" type="float" nodename="sep" output="outr" />
  </constant>
  <output name="top" type="float" nodename="c" />
  <constant name="d" type="float">
    <input name="value" type="float" output="top" />
  </constant>
</materialx>
"#;

fn doc() -> Document {
    parse(GRAPHS)
}

fn parse(text: &str) -> Document {
    read_str(text, "fixture.mtlx", &ReadOptions::default()).unwrap()
}

fn id(doc: &Document, path: &str) -> ElementId {
    doc.find_path(path).unwrap_or_else(|| panic!("no element {path}"))
}

#[test]
fn scopes_follow_the_owner() {
    let doc = doc();
    assert_eq!(port_scope(&doc, id(&doc, "outer/mul/in1")), Some(id(&doc, "outer")));
    assert_eq!(port_scope(&doc, id(&doc, "outer/inner/src")), Some(id(&doc, "outer")));
    assert_eq!(port_scope(&doc, id(&doc, "outer/inner/out")), Some(id(&doc, "outer/inner")));
    assert_eq!(port_scope(&doc, id(&doc, "top")), Some(ElementId::ROOT));
    assert_eq!(port_scope(&doc, id(&doc, "sep/in")), Some(ElementId::ROOT));
}

#[test]
fn every_kind_of_binding_resolves() {
    let doc = doc();
    let c = |p: &str| connection(&doc, id(&doc, p)).unwrap().map(|c| c.source);
    assert_eq!(c("outer/mul/in1"), Some(Source::Node { node: id(&doc, "outer/img"), output: None }));
    assert_eq!(
        c("outer/mul/in2"),
        Some(Source::Interface { graph: id(&doc, "outer"), input: ElementRef::local(id(&doc, "outer/scale")) })
    );
    // An interface input of a nested graph is fed from the enclosing scope.
    assert_eq!(c("outer/inner/src"), Some(Source::Node { node: id(&doc, "outer/mul"), output: None }));
    assert_eq!(
        c("outer/out"),
        Some(Source::GraphOutput { graph: id(&doc, "outer/inner"), output: id(&doc, "outer/inner/out") })
    );
    assert_eq!(c("sep/in"), Some(Source::GraphOutput { graph: id(&doc, "outer"), output: id(&doc, "outer/out") }));
    let sep = connection(&doc, id(&doc, "c/value")).unwrap().unwrap();
    assert_eq!(sep.source, Source::Node { node: id(&doc, "sep"), output: None });
    assert_eq!(sep.output_name, Some("outr"));
    assert_eq!(c("d/value"), Some(Source::DocumentOutput { output: id(&doc, "top") }));
    assert_eq!(c("outer/scale"), None);
}

#[test]
fn dangling_bindings_say_what_is_missing() {
    let doc = doc();
    let err = connection(&doc, id(&doc, "outer/broken")).unwrap_err();
    assert_eq!(err, Broken::NoSuchNode { name: "missing".into(), scope: "outer".into() });
}

#[test]
fn downstream_queries_find_every_kind_of_link() {
    let doc = doc();
    let down = Referrers::of(&doc);
    let paths = |ids: Vec<ElementId>| ids.into_iter().map(|i| doc.path(i)).collect::<Vec<_>>();
    assert_eq!(paths(down.ports_on_node(id(&doc, "outer/img")).collect()), ["outer/mul/in1"]);
    assert_eq!(paths(down.ports_on_node(id(&doc, "outer/mul")).collect()), ["outer/inner/src"]);
    assert_eq!(paths(down.ports_on_interface_input(id(&doc, "outer/scale")).collect()), ["outer/mul/in2"]);
    assert_eq!(paths(down.ports_on_interface_input(id(&doc, "outer/inner/src")).collect()), ["outer/inner/add/in1"]);
    assert_eq!(paths(down.ports_on_graph_output(id(&doc, "outer/out")).collect()), ["sep/in"]);
    assert_eq!(paths(down.ports_on_graph(id(&doc, "outer/inner")).collect()), ["outer/out"]);
    assert_eq!(paths(down.ports_on_node(id(&doc, "sep")).collect()), ["c/value"]);
    assert_eq!(paths(down.ports_on_document_output(id(&doc, "top")).collect()), ["d/value"]);
}

#[test]
fn the_index_stays_right_across_edits() {
    let mut doc = doc();
    let _ = doc.connection_index();
    let img = id(&doc, "outer/img");
    let in1 = id(&doc, "outer/mul/in1");
    // Re-point a binding.
    doc.set_attribute(in1, "nodename", "inner").unwrap();
    assert_eq!(Referrers::of(&doc).ports_on_node(img).count(), 0);
    doc.set_attribute(in1, "nodename", "img").unwrap();
    assert_eq!(Referrers::of(&doc).ports_on_node(img).collect::<Vec<_>>(), vec![in1]);
    // A renamed target no longer matches; renaming back restores it.
    doc.rename(img, "picture").unwrap();
    assert_eq!(Referrers::of(&doc).ports_on_node(img).count(), 0);
    doc.rename(img, "img").unwrap();
    assert_eq!(Referrers::of(&doc).ports_on_node(img).count(), 1);
    // A new port is found once it has a binding.
    let outer = id(&doc, "outer");
    let n = doc.add_element(outer, "add", "extra", Position::Last).unwrap();
    let i = doc.add_element(n, "input", "in1", Position::Last).unwrap();
    doc.set_attribute(i, "type", "color3").unwrap();
    doc.set_attribute(i, "nodename", "img").unwrap();
    assert_eq!(Referrers::of(&doc).ports_on_node(img).count(), 2);
    // Removing the consumer removes its port.
    doc.remove(n).unwrap();
    assert_eq!(Referrers::of(&doc).ports_on_node(img).count(), 1);
    // Moving the consumer out of scope: its nodename now names nothing there.
    let mul = id(&doc, "outer/mul");
    doc.move_element(mul, ElementId::ROOT, Position::Last).unwrap();
    assert_eq!(Referrers::of(&doc).ports_on_node(img).count(), 0);
    // The index equals a fresh build.
    let fresh = crate::connections::ConnectionIndex::build(&doc);
    for p in doc.all_elements() {
        for kind in [RefKind::Node, RefKind::Graph, RefKind::Interface, RefKind::DocumentOutput] {
            let name = doc.name(p);
            let scope = doc.parent(p).unwrap_or(ElementId::ROOT);
            assert_eq!(doc.connection_index().ports(&doc, scope, kind, name), fresh.ports(&doc, scope, kind, name));
        }
    }
}

#[test]
fn bindings_count_like_materialx() {
    let doc = read_str(
        r#"<materialx version="1.39"><add name="a" type="float"><input name="in1" type="float" value="1" nodename="b" /><input name="in2" type="float" output="o" /></add></materialx>"#,
        "b.mtlx",
        &ReadOptions::default(),
    )
    .unwrap();
    assert_eq!(Bindings::of(&doc, id(&doc, "a/in1")).count(), 2);
    let b = Bindings::of(&doc, id(&doc, "a/in2"));
    assert!(b.bare_output && b.count() == 1);
}

const DOCUMENT_INPUT: &str = r#"<?xml version="1.0"?>
<materialx version="1.39">
  <input name="tint" type="color3" value="0.2, 0.4, 0.6" />
  <input name="relayed" type="color3" interfacename="tint" />
  <multiply name="top" type="color3">
    <input name="in1" type="color3" interfacename="tint" />
    <input name="in2" type="color3" interfacename="absent" />
    <input name="in3" type="color3" interfacename="" />
  </multiply>
  <nodegraph name="g">
    <input name="own" type="color3" value="1, 1, 1" />
    <multiply name="inner" type="color3">
      <input name="in1" type="color3" interfacename="tint" />
      <input name="in2" type="color3" interfacename="own" />
    </multiply>
    <output name="out" type="color3" nodename="inner" />
  </nodegraph>
  <output name="result" type="color3" nodename="top" />
</materialx>
"#;

#[test]
fn an_interfacename_at_document_scope_names_a_document_input_for_materialx_only() {
    let doc = read_str(DOCUMENT_INPUT, "document_input.mtlx", &ReadOptions::default()).unwrap();
    let tint = id(&doc, "tint");
    let found = |p: &str| document_scope_interface_input(&doc, id(&doc, p));
    assert_eq!(found("top/in1"), Some(tint));
    // By our rules the document has no interface: the binding is broken.
    assert_eq!(
        connection(&doc, id(&doc, "top/in1")),
        Err(Broken::NoSuchInterfaceInput { name: "tint".to_owned(), graph: String::new() })
    );
    // No document input of that name, or no name.
    assert_eq!(found("top/in2"), None);
    assert_eq!(found("top/in3"), None);
    // Inside a nodegraph the graph's interface answers, never the document's.
    assert_eq!(found("g/inner/in1"), None);
    assert_eq!(found("g/inner/in2"), None);
    // Only inputs of nodes: not a document-scope input, not an output.
    assert_eq!(found("relayed"), None);
    assert_eq!(found("result"), None);
}

/// Asserts that the maintained index answers every key as a fresh build does.
fn assert_index_fresh(doc: &Document) {
    let fresh = crate::connections::ConnectionIndex::build(doc);
    let scopes: Vec<ElementId> = std::iter::once(ElementId::ROOT).chain(doc.all_elements()).collect();
    for &scope in &scopes {
        for p in doc.all_elements() {
            for kind in [RefKind::Node, RefKind::Graph, RefKind::Interface, RefKind::DocumentOutput] {
                let name = doc.name(p);
                assert_eq!(
                    doc.connection_index().ports(doc, scope, kind, name),
                    fresh.ports(doc, scope, kind, name),
                    "{kind:?} {name} in {}",
                    doc.path(scope)
                );
            }
        }
    }
}

#[test]
fn a_key_with_several_ports_keeps_them_in_order_across_edits() {
    let mut doc = parse(
        r#"<materialx version="1.39">
  <constant name="src" type="float" />
  <constant name="other" type="float" />
  <add name="a" type="float"><input name="in1" type="float" nodename="src" /></add>
  <add name="b" type="float"><input name="in1" type="float" nodename="src" /></add>
  <add name="c" type="float"><input name="in1" type="float" nodename="src" /></add>
</materialx>"#,
    );
    let src = id(&doc, "src");
    let [a, b, c] = ["a/in1", "b/in1", "c/in1"].map(|p| id(&doc, p));
    let on_src = |doc: &Document| Referrers::of(doc).ports_on_node(src).collect::<Vec<_>>();
    assert_eq!(on_src(&doc), [a, b, c]);
    // The first port leaves, and comes back in front of the others.
    doc.set_attribute(a, "nodename", "other").unwrap();
    assert_eq!(on_src(&doc), [b, c]);
    assert_index_fresh(&doc);
    doc.set_attribute(a, "nodename", "src").unwrap();
    assert_eq!(on_src(&doc), [a, b, c]);
    assert_index_fresh(&doc);
    // The middle one, then the first, are removed: down to one port.
    doc.remove(id(&doc, "b")).unwrap();
    assert_eq!(on_src(&doc), [a, c]);
    doc.remove_attribute(a, "nodename").unwrap();
    assert_eq!(on_src(&doc), [c]);
    assert_index_fresh(&doc);
    // A new consumer makes it several again; then none is left.
    let d = doc.add_element(ElementId::ROOT, "add", "d", Position::Last).unwrap();
    let d_in = doc.add_element(d, "input", "in1", Position::Last).unwrap();
    doc.set_attribute(d_in, "nodename", "src").unwrap();
    assert_eq!(on_src(&doc), [c, d_in]);
    assert_index_fresh(&doc);
    doc.remove(id(&doc, "c")).unwrap();
    doc.remove(d).unwrap();
    assert!(on_src(&doc).is_empty());
    assert_index_fresh(&doc);
}

#[test]
fn one_port_first_in_keys_of_two_kinds() {
    // `a/in1` carries two bindings (an error the validator reports, kept as
    // written): it is the first port of the `nodename` key and of the
    // `interfacename` key, whose other ports differ.
    let mut doc = parse(
        r#"<materialx version="1.39">
  <nodegraph name="g">
    <input name="x" type="float" value="1" />
    <constant name="src" type="float" />
    <add name="a" type="float"><input name="in1" type="float" nodename="src" interfacename="x" /></add>
    <add name="b" type="float"><input name="in1" type="float" nodename="src" /></add>
    <add name="c" type="float"><input name="in1" type="float" interfacename="x" /></add>
    <output name="out" type="float" nodename="a" />
  </nodegraph>
</materialx>"#,
    );
    let g = id(&doc, "g");
    let [a, b, c] = ["g/a/in1", "g/b/in1", "g/c/in1"].map(|p| id(&doc, p));
    let ports = |doc: &Document, kind, name| doc.connection_index().ports(doc, g, kind, name).to_vec();
    assert_eq!(ports(&doc, RefKind::Node, "src"), [a, b]);
    assert_eq!(ports(&doc, RefKind::Interface, "x"), [a, c]);
    doc.remove(id(&doc, "g/b")).unwrap();
    assert_eq!(ports(&doc, RefKind::Node, "src"), [a]);
    assert_eq!(ports(&doc, RefKind::Interface, "x"), [a, c]);
    assert_index_fresh(&doc);
}

#[test]
fn a_rebinding_is_the_sequence_of_edits_it_stands_for() {
    // The same port moved from an interface input to a node output, to a
    // graph output and to a value, once by rebinding and once attribute by
    // attribute: the same attributes in the same order, the same index.
    let steps: [&[(&str, &str)]; 3] =
        [&[("nodename", "img")], &[("nodegraph", "inner"), ("output", "out")], &[("value", "0.5")]];
    let port = "outer/mul/in2";
    let remove = ["value", "nodename", "nodegraph", "output", "interfacename"];
    let mut rebound = doc();
    let mut stepwise = doc();
    let _ = (rebound.connection_index(), stepwise.connection_index());
    for set in steps {
        let p = id(&rebound, port);
        rebound.rebind(p, &remove, set).unwrap();
        let q = id(&stepwise, port);
        for k in remove {
            stepwise.remove_attribute(q, k).unwrap();
        }
        for (k, v) in set {
            stepwise.set_attribute(q, k, v).unwrap();
        }
        assert_eq!(rebound.attributes(p).collect::<Vec<_>>(), stepwise.attributes(q).collect::<Vec<_>>());
        assert_index_fresh(&rebound);
    }
    let img = id(&rebound, "outer/img");
    assert_eq!(Referrers::of(&rebound).ports_on_node(img).count(), 1, "only mul/in1 reads img once in2 holds a value");
    let p = id(&rebound, port);
    assert!(rebound.rebind(p, &[], &[("name", "other")]).is_err(), "a rebinding never renames");
}

#[test]
fn the_write_side_replaces_bindings_and_keeps_the_index_right() {
    let mut doc = parse(GRAPHS);
    let _ = doc.connection_index();
    let path = |doc: &Document, p: &str| doc.find_path(p).unwrap();
    let attrs = |doc: &Document, p: ElementId| -> Vec<(String, String)> {
        doc.attributes(p).map(|(k, v)| (k.to_owned(), v.to_owned())).collect()
    };

    // A connection replaces the one before; the value of the port stays.
    let in2 = path(&doc, "outer/mul/in2");
    doc.set_attribute(in2, "value", "0.5").unwrap();
    connect(&mut doc, in2, Target::Node { node: "img", output: None }).unwrap();
    assert_eq!(
        attrs(&doc, in2),
        [("type", "float"), ("value", "0.5"), ("nodename", "img")].map(|(k, v)| (k.into(), v.into()))
    );
    let c = connection(&doc, in2).unwrap().unwrap();
    assert_eq!(c.source, Source::Node { node: path(&doc, "outer/img"), output: None });
    assert_index_fresh(&doc);

    // In place of the value: the value goes too.
    connect_instead_of_value(&mut doc, in2, Target::GraphOutput { graph: "inner", output: "out" }).unwrap();
    assert_eq!(
        attrs(&doc, in2),
        [("type", "float"), ("nodegraph", "inner"), ("output", "out")].map(|(k, v)| (k.into(), v.into()))
    );
    assert!(matches!(connection(&doc, in2), Ok(Some(Connection { source: Source::GraphOutput { .. }, .. }))));
    assert_index_fresh(&doc);

    // A rename followed by one reference; only binding attributes may be retargeted.
    connect(&mut doc, in2, Target::Interface("scale")).unwrap();
    let scale = path(&doc, "outer/scale");
    doc.rename(scale, "gain").unwrap();
    assert!(connection(&doc, in2).is_err(), "the old name no longer resolves");
    retarget(&mut doc, in2, "interfacename", "gain").unwrap();
    assert!(matches!(connection(&doc, in2), Ok(Some(_))));
    assert!(matches!(retarget(&mut doc, in2, "value", "1"), Err(EditError::Refused(_))));
    assert_index_fresh(&doc);

    // Disconnecting says whether there was anything to remove.
    assert!(disconnect(&mut doc, in2).unwrap());
    assert!(!disconnect(&mut doc, in2).unwrap());
    assert_eq!(connection(&doc, in2), Ok(None));
    assert_index_fresh(&doc);

    // A node reference goes with its output, any other binding stays.
    let value = path(&doc, "c/value");
    doc.set_attribute(value, "interfacename", "x").unwrap();
    disconnect_node(&mut doc, value).unwrap();
    assert_eq!(doc.attribute(value, "nodename"), None);
    assert_eq!(doc.attribute(value, "output"), None);
    assert_eq!(doc.attribute(value, "interfacename"), Some("x"));
    assert_index_fresh(&doc);

    // A removed port is refused, not panicked on.
    doc.remove(value).unwrap();
    assert!(matches!(connect(&mut doc, value, Target::DocumentOutput("top")), Err(EditError::NoSuchElement(_))));
}
