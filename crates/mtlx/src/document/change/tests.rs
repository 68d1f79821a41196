//! Each kind of change keeps each derived table right: after every edit,
//! the tables kept through the edits answer as tables built fresh from the
//! document as it now is.

use crate::definitions::{DefinitionIndex, Definitions};
use crate::document::{Derived, Document, ElementId, Position};
use crate::types::TypeRegistry;
use crate::{ReadOptions, read_str};
use proptest::prelude::*;

/// Definitions (nodedefs, an implementation graph, an implementation,
/// typedefs) beside a wide compound graph (more children than a scope
/// scans) whose nodes use them, and document-scope nodes and outputs.
fn fixture() -> Document {
    let mut text = String::from(
        r#"<?xml version="1.0"?>
<materialx version="1.39">
  <typedef name="pair" semantic="x"><member name="a" type="float" value="0"/><member name="b" type="float"/></typedef>
  <typedef name="mood"/>
  <nodedef name="ND_boost_float" node="boost">
    <input name="in" type="float" value="0"/>
    <input name="amount" type="float" value="2"/>
    <output name="out" type="float"/>
  </nodedef>
  <nodedef name="ND_boost_color3" node="boost" version="2" isdefaultversion="true">
    <input name="in" type="color3"/>
    <output name="out" type="color3"/>
  </nodedef>
  <nodegraph name="NG_boost_float" nodedef="ND_boost_float">
    <multiply name="m" type="float">
      <input name="in1" type="float" interfacename="in"/>
      <input name="in2" type="float" interfacename="amount"/>
    </multiply>
    <output name="out" type="float" nodename="m"/>
  </nodegraph>
  <implementation name="IM_boost_color3" nodedef="ND_boost_color3" nodegraph="NG_c"/>
  <nodegraph name="g">
    <input name="gin" type="float" value="1"/>
    <boost name="b1" type="float"><input name="in" type="float" interfacename="gin"/></boost>
    <boost name="b2" type="color3"/>
    <!-- a comment among the nodes -->
"#,
    );
    for i in 0..10 {
        let feed = if i == 0 { "b1".to_owned() } else { format!("a{}", i - 1) };
        text.push_str(&format!(
            "    <add name=\"a{i}\" type=\"float\"><input name=\"in1\" type=\"float\" nodename=\"{feed}\"/>\
             <input name=\"in2\" type=\"float\" nodename=\"b1\"/></add>\n"
        ));
    }
    text.push_str(
        r#"    <output name="out" type="float" nodename="a9"/>
  </nodegraph>
  <boost name="top" type="float"><input name="in" type="float" nodegraph="g" output="out"/></boost>
  <output name="o" type="float" nodename="top"/>
</materialx>
"#,
    );
    read_str(&text, "change.mtlx", &ReadOptions::default()).unwrap()
}

/// Builds every derived table of `doc`, so that the edits that follow
/// keep them (a table not built is told nothing), and fills the
/// definitions' candidate cache.
fn build_tables(doc: &Document) {
    doc.index_names();
    doc.connection_index();
    TypeRegistry::library_part(doc);
    let defs = Definitions::of(doc);
    for node in nodes(doc) {
        defs.nodedef(node);
    }
}

fn nodes(doc: &Document) -> Vec<ElementId> {
    doc.nodes().map(|n| n.id()).collect()
}

/// A copy of `doc` with no derived table: what it has is built fresh.
fn fresh(doc: &Document) -> Document {
    let mut copy = doc.clone();
    copy.derived = Derived::default();
    copy
}

/// Asserts that every table `doc` kept answers as a fresh one.
fn assert_tables_match(doc: &Document, step: &str) {
    let new = fresh(doc);
    // Names: every child found by its name, every duplicate flag.
    for scope in std::iter::once(ElementId::ROOT).chain(doc.all_elements()) {
        for child in doc.children(scope) {
            let name = doc.name(child);
            assert_eq!(doc.child(scope, name), new.child(scope, name), "{step}: look-up of {name}");
            assert_eq!(doc.is_duplicate(child), new.is_duplicate(child), "{step}: duplicate {name}");
        }
        assert_eq!(doc.child(scope, "no_such_child"), None, "{step}");
    }
    // Connections: the same keys with the same ports, in the same order.
    assert_eq!(doc.connection_index().listing(doc), new.connection_index().listing(&new), "{step}: connections");
    // Definitions: the index, if the edits kept it, records what a build
    // does, and its candidate cache gives the nodes the same nodedefs.
    if let Some(kept) = doc.derived.definitions.get() {
        assert_eq!(kept.listing(), DefinitionIndex::build(&new).listing(), "{step}: definitions");
    }
    let (defs, new_defs) = (Definitions::of(doc), Definitions::of(&new));
    for node in nodes(doc) {
        let found = |d: Definitions<'_>| d.nodedef(node).map(|nd| (nd.in_library, nd.id));
        assert_eq!(found(defs), found(new_defs), "{step}: nodedef of {}", doc.path(node));
    }
    // Typedefs, as a data library sees them.
    if let Some(kept) = doc.derived.library_types.get() {
        assert_eq!(format!("{kept:?}"), format!("{:?}", TypeRegistry::library_part(&new)), "{step}: typedefs");
    }
}

const ATTRIBUTES: [&str; 14] = [
    "nodename",
    "nodegraph",
    "output",
    "interfacename",
    "value",
    "type",
    "node",
    "nodedef",
    "version",
    "isdefaultversion",
    "target",
    "namespace",
    "inherit",
    "semantic",
];
const VALUES: [&str; 14] = [
    "a1",
    "b1",
    "g",
    "out",
    "top",
    "boost",
    "ND_boost_float",
    "2",
    "true",
    "float",
    "color3",
    "ns",
    "",
    "NG_boost_float",
];
const NAMES: [&str; 8] = ["a1", "x", "y", "in", "out", "b1", "g", "z9"];
const CATEGORIES: [&str; 10] =
    ["add", "boost", "input", "output", "nodegraph", "nodedef", "typedef", "member", "implementation", "multiply"];

/// One edit, its operands picked by index (modulo what there is).
#[derive(Debug, Clone)]
struct Edit {
    op: u8,
    element: usize,
    other: usize,
    a: usize,
    b: usize,
}

fn pick<T: Copy>(items: &[T], i: usize) -> T {
    items[i % items.len()]
}

/// Applies `edit` to `doc` (a refused edit changes nothing, which is fine);
/// returns what it did, for messages.
fn apply(doc: &mut Document, edit: &Edit) -> String {
    let live: Vec<ElementId> = std::iter::once(ElementId::ROOT).chain(doc.all_elements()).collect();
    let e = pick(&live, edit.element);
    let f = pick(&live, edit.other);
    let (attr, value, name, category) =
        (pick(&ATTRIBUTES, edit.a), pick(&VALUES, edit.b), pick(&NAMES, edit.b), pick(&CATEGORIES, edit.a));
    let pos = if edit.b % 2 == 0 { Position::Last } else { Position::First };
    let what = match edit.op % 11 {
        0 => format!("set {attr}={value} {:?}", doc.set_attribute(e, attr, value)),
        1 => format!("remove {attr} {:?}", doc.remove_attribute(e, attr)),
        2 => format!("add {category} {name} {:?}", doc.add_element(e, category, name, pos)),
        3 => format!("remove {:?}", doc.remove(e)),
        4 => format!("move under {f:?} {:?}", doc.move_element(e, f, pos)),
        5 => format!("rename {name} {:?}", doc.rename(e, name)),
        6 => {
            let source = doc.clone();
            format!("copy under {f:?} as {name} {:?}", doc.copy_from(&source, e, f, name, pos))
        }
        7 => format!("set category {category} {:?}", doc.set_category(e, category)),
        8 => format!("change category {category} {:?}", doc.change_category(e, category)),
        9 => {
            let set = [(attr, value)];
            format!("rebind {attr}={value} {:?}", doc.rebind(e, &[pick(&ATTRIBUTES, edit.b)], &set))
        }
        _ => format!("comment {:?}", doc.add_comment(e, "note", pos)),
    };
    format!("{what} on {}", if doc.is_live(e) { doc.path(e) } else { format!("{e:?}") })
}

fn run(edits: &[Edit]) {
    let mut doc = fixture();
    build_tables(&doc);
    for (i, edit) in edits.iter().enumerate() {
        let what = apply(&mut doc, edit);
        assert_tables_match(&doc, &format!("edit {i}: {what}"));
        // Dropped tables are built again, so the next edit is kept too.
        build_tables(&doc);
    }
}

#[test]
fn each_kind_of_change_keeps_each_table() {
    // Every kind of change, on a definition, a port, a wide scope and the
    // document, each checked as it is made.
    let mut doc = fixture();
    build_tables(&doc);
    let at = |doc: &Document, p: &str| doc.find_path(p).unwrap();
    type Step = (&'static str, fn(&mut Document, &dyn Fn(&Document, &str) -> ElementId));
    let steps: [Step; 17] = [
        ("a nodedef's default version removed", |d, at| {
            d.remove_attribute(at(d, "ND_boost_color3"), "isdefaultversion").unwrap();
        }),
        ("a nodedef output's type", |d, at| d.set_attribute(at(d, "ND_boost_float/out"), "type", "color3").unwrap()),
        ("a binding", |d, at| d.set_attribute(at(d, "g/a3/in1"), "nodename", "a7").unwrap()),
        ("a rebinding", |d, at| d.rebind(at(d, "g/a3/in2"), &["nodename"], &[("interfacename", "gin")]).unwrap()),
        ("a binding removed", |d, at| {
            d.remove_attribute(at(d, "g/a4/in1"), "nodename").unwrap();
        }),
        ("a node added first to a wide scope", |d, at| {
            d.add_element(at(d, "g"), "boost", "b0", Position::First).unwrap();
        }),
        ("a port renamed", |d, at| d.rename(at(d, "g/a5/in1"), "in3").unwrap()),
        ("a node moved into a graph", |d, at| d.move_element(at(d, "top"), at(d, "g"), Position::Last).unwrap()),
        ("a node moved within its scope", |d, at| d.move_element(at(d, "g/a9"), at(d, "g"), Position::First).unwrap()),
        ("a graph copied", |d, at| {
            let source = d.clone();
            d.copy_from(&source, at(&source, "g"), ElementId::ROOT, "g2", Position::Last).unwrap();
        }),
        ("a nodedef copied", |d, at| {
            let source = d.clone();
            d.copy_from(&source, at(&source, "ND_boost_float"), ElementId::ROOT, "ND_boost_2", Position::First)
                .unwrap();
        }),
        ("a typedef's semantic", |d, at| d.set_attribute(at(d, "pair"), "semantic", "y").unwrap()),
        ("a member removed", |d, at| d.remove(at(d, "pair/b")).unwrap()),
        ("a category set", |d, at| d.set_category(at(d, "g/top"), "add").unwrap()),
        ("a graph turned into a node", |d, at| d.change_category(at(d, "g2"), "add").unwrap()),
        ("the document's namespace", |d, _| d.set_attribute(ElementId::ROOT, "namespace", "ns").unwrap()),
        ("a nodedef removed", |d, at| d.remove(at(d, "ND_boost_color3")).unwrap()),
    ];
    for (what, step) in steps {
        step(&mut doc, &at);
        assert_tables_match(&doc, what);
        build_tables(&doc);
    }
    doc.add_comment(ElementId::ROOT, "note", Position::First).unwrap();
    assert_tables_match(&doc, "a comment");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn random_edits_keep_every_table(
        edits in prop::collection::vec(
            (0u8..11, 0usize..64, 0usize..64, 0usize..16, 0usize..16)
                .prop_map(|(op, element, other, a, b)| Edit { op, element, other, a, b }),
            1..24,
        )
    ) {
        run(&edits);
    }
}
