use super::*;
use crate::{ReadOptions, read_str};
use std::sync::Arc;

const LIBRARY: &str = r#"<?xml version="1.0"?>
<materialx version="1.39">
  <targetdef name="essl" inherit="genglsl" />
  <targetdef name="genglsl" />
  <targetdef name="genosl" />
  <nodedef name="ND_blend_float" node="blend">
    <input name="fg" type="float" value="0" />
    <input name="bg" type="float" value="0" />
    <output name="out" type="float" />
  </nodedef>
  <nodedef name="ND_blend_color3" node="blend">
    <input name="fg" type="color3" value="0, 0, 0" />
    <input name="bg" type="color3" value="0, 0, 0" />
    <output name="out" type="color3" />
  </nodedef>
  <nodedef name="ND_shade_v1" node="shade" version="1.0">
    <input name="base" type="float" value="1" />
    <output name="out" type="surfaceshader" />
  </nodedef>
  <nodedef name="ND_shade_v2" node="shade" version="2.0" isdefaultversion="true" inherit="ND_shade_v1">
    <input name="coat" type="float" value="0" />
  </nodedef>
  <nodedef name="ND_split" node="split">
    <input name="in" type="color3" value="0, 0, 0" />
    <output name="outr" type="float" />
    <output name="outg" type="float" />
  </nodedef>
  <implementation name="IM_blend_float_genglsl" nodedef="ND_blend_float" target="genglsl" />
  <implementation name="IM_blend_float_genosl" nodedef="ND_blend_float" target="genosl" />
  <nodegraph name="NG_blend_float" nodedef="ND_blend_float">
    <output name="out" type="float" />
  </nodegraph>
  <nodegraph name="NG_shade">
    <output name="out" type="surfaceshader" />
  </nodegraph>
  <implementation name="IM_shade_v1" nodedef="ND_shade_v1" nodegraph="NG_shade" />
</materialx>
"#;

fn library() -> Arc<Document> {
    Arc::new(read_str(LIBRARY, "lib.mtlx", &ReadOptions::default()).unwrap())
}

fn doc(text: &str) -> Document {
    let mut doc = read_str(text, "doc.mtlx", &ReadOptions::default()).unwrap();
    doc.set_library(Some(library()));
    doc
}

fn nodedef_name(doc: &Document, path: &str) -> Option<String> {
    let node = doc.find_path(path).unwrap();
    Definitions::of(doc).nodedef(node).map(|nd| nd.element(doc).name().to_owned())
}

#[test]
fn nodedefs_match_by_category_type_version_and_inputs() {
    let doc = doc(r#"<materialx version="1.39">
      <blend name="f" type="float"><input name="fg" type="float" value="1" /></blend>
      <blend name="c" type="color3" />
      <blend name="wrong_input" type="float"><input name="mix" type="float" value="1" /></blend>
      <blend name="wrong_type" type="vector3" />
      <shade name="default_version" type="surfaceshader" />
      <shade name="v1" type="surfaceshader" version="1.0" />
      <shade name="inherited_input" type="surfaceshader"><input name="base" type="float" value="1" /></shade>
      <blend name="explicit" type="vector3" nodedef="ND_blend_color3" />
      <split name="multi" type="multioutput" />
    </materialx>"#);
    assert_eq!(nodedef_name(&doc, "f").as_deref(), Some("ND_blend_float"));
    assert_eq!(nodedef_name(&doc, "c").as_deref(), Some("ND_blend_color3"));
    assert_eq!(nodedef_name(&doc, "wrong_input"), None);
    assert_eq!(nodedef_name(&doc, "wrong_type"), None);
    assert_eq!(nodedef_name(&doc, "default_version").as_deref(), Some("ND_shade_v2"));
    assert_eq!(nodedef_name(&doc, "v1").as_deref(), Some("ND_shade_v1"));
    assert_eq!(nodedef_name(&doc, "inherited_input").as_deref(), Some("ND_shade_v2"));
    // An explicit nodedef wins without checks, as in MaterialX.
    assert_eq!(nodedef_name(&doc, "explicit").as_deref(), Some("ND_blend_color3"));
    assert_eq!(nodedef_name(&doc, "multi").as_deref(), Some("ND_split"));

    let defs = Definitions::of(&doc);
    let wrong = ElementRef::local(doc.find_path("wrong_input").unwrap());
    let rough = defs.nodedef_match(wrong, "", true).unwrap();
    assert!(!rough.exact);
    assert_eq!(rough.nodedef.element(&doc).name(), "ND_blend_float");
}

#[test]
fn implementations_by_target_with_inheritance() {
    let doc = doc(r#"<materialx version="1.39"><blend name="f" type="float" /></materialx>"#);
    let defs = Definitions::of(&doc);
    let nd = defs.nodedef(doc.find_path("f").unwrap()).unwrap();
    let name = |t: &str| defs.implementation(nd, t).map(|i| i.element(&doc).name().to_owned());
    // No target: the first candidate.
    assert_eq!(name("").as_deref(), Some("IM_blend_float_genglsl"));
    assert_eq!(name("genosl").as_deref(), Some("IM_blend_float_genosl"));
    // essl inherits from genglsl.
    assert_eq!(name("essl").as_deref(), Some("IM_blend_float_genglsl"));
    // A target with no targetdef matches no targeted implementation, only
    // an untargeted one, as in MaterialX.
    assert_eq!(name("nowhere").as_deref(), Some("NG_blend_float"));
}

#[test]
fn implementation_elements_naming_graphs_stand_for_them() {
    let doc = doc(r#"<materialx version="1.39"><shade name="s" type="surfaceshader" version="1.0" /></materialx>"#);
    let defs = Definitions::of(&doc);
    let node = ElementRef::local(doc.find_path("s").unwrap());
    let graph = defs.node_graph_implementation(node).unwrap();
    assert_eq!(graph.element(&doc).name(), "NG_shade");
    assert!(graph.in_library);
    // The graph knows what it implements, through the implementation element.
    let nd = defs.nodegraph_nodedef(graph).unwrap();
    assert_eq!(nd.element(&doc).name(), "ND_shade_v1");
    assert!(defs.is_functional(graph));
}

#[test]
fn compound_and_functional_graphs() {
    let doc = doc(r#"<materialx version="1.39">
      <nodegraph name="compound"><output name="out" type="float" /></nodegraph>
      <nodegraph name="functional" nodedef="ND_blend_float"><output name="out" type="float" /></nodegraph>
    </materialx>"#);
    let defs = Definitions::of(&doc);
    let g = |p: &str| ElementRef::local(doc.find_path(p).unwrap());
    assert!(!defs.is_functional(g("compound")));
    assert!(defs.is_functional(g("functional")));
    assert_eq!(defs.declaration(g("compound")), Some(g("compound")));
    assert_eq!(defs.declaration(g("functional")).map(|d| d.element(&doc).name()), Some("ND_blend_float"));
}

#[test]
fn active_inputs_follow_inheritance_and_nodedef_types() {
    let doc = doc(r#"<materialx version="1.39" />"#);
    let defs = Definitions::of(&doc);
    let lib = doc.library().unwrap();
    let v2 = ElementRef::library(lib.find_path("ND_shade_v2").unwrap());
    let names: Vec<&str> = defs.active_inputs(v2).iter().map(|i| i.element(&doc).name()).collect();
    assert_eq!(names, ["coat", "base"]);
    assert_eq!(defs.nodedef_type(v2), "surfaceshader");
    let split = ElementRef::library(lib.find_path("ND_split").unwrap());
    assert_eq!(defs.nodedef_type(split), "multioutput");
}

#[test]
fn target_strings() {
    assert!(target_strings_match("", "genglsl"));
    assert!(target_strings_match("genglsl, genosl", "genosl"));
    assert!(!target_strings_match("genglsl", "genosl"));
}

#[test]
fn cached_candidates_follow_edits_the_index_does_not_watch() {
    let mut doc = doc(r#"<materialx version="1.39">
      <nodedef name="ND_local" node="local" version="1.0" isdefaultversion="true">
        <output name="out" type="float" />
      </nodedef>
      <local name="n" type="float" />
      <local name="v" type="float" version="2.0" />
    </materialx>"#);
    assert_eq!(nodedef_name(&doc, "n").as_deref(), Some("ND_local"));
    assert_eq!(nodedef_name(&doc, "v"), None);

    // A version edit leaves the definition index alone, not the answers.
    let nd = doc.find_path("ND_local").unwrap();
    doc.set_attribute(nd, "version", "2.0").unwrap();
    assert_eq!(nodedef_name(&doc, "v").as_deref(), Some("ND_local"));
    // "n" asks for no version: ND_local is still the default version.
    assert_eq!(nodedef_name(&doc, "n").as_deref(), Some("ND_local"));

    // Nor does an edit of the nodedef's output type.
    let out = doc.find_path("ND_local/out").unwrap();
    doc.set_attribute(out, "type", "color3").unwrap();
    assert_eq!(nodedef_name(&doc, "v"), None);

    // A library swapped for one without the blend nodedefs.
    let blend = r#"<materialx version="1.39"><blend name="b" type="float" /></materialx>"#;
    let mut doc = super::tests::doc(blend);
    assert_eq!(nodedef_name(&doc, "b").as_deref(), Some("ND_blend_float"));
    let empty = read_str(r#"<materialx version="1.39" />"#, "empty.mtlx", &ReadOptions::default()).unwrap();
    doc.set_library(Some(Arc::new(empty)));
    assert_eq!(nodedef_name(&doc, "b"), None);
}

#[test]
fn namespaced_nodes_try_the_qualified_category_first() {
    let doc = doc(r#"<materialx version="1.39">
      <nodedef name="ND_ns_blend" node="blend" namespace="ns">
        <input name="fg" type="float" value="0" />
        <output name="out" type="float" />
      </nodedef>
      <nodegraph name="g" namespace="ns">
        <blend name="q" type="float" />
        <blend name="plain" type="color3" />
      </nodegraph>
      <blend name="top" type="float" />
    </materialx>"#);
    assert_eq!(nodedef_name(&doc, "g/q").as_deref(), Some("ND_ns_blend"));
    assert_eq!(nodedef_name(&doc, "g/plain").as_deref(), Some("ND_blend_color3"));
    assert_eq!(nodedef_name(&doc, "top").as_deref(), Some("ND_blend_float"));
}

/// The index as the tree walk builds it, to compare the one-pass build with.
fn walked(doc: &Document) -> Vec<(String, Vec<ElementId>)> {
    let mut index = DefinitionIndex::default();
    doc.all_elements().for_each(|id| index.add(doc, id));
    index.listing()
}

#[test]
fn the_one_pass_build_agrees_with_the_walk_in_document_order() {
    let text = r#"<?xml version="1.0"?>
<materialx version="1.39">
  <nodedef name="ND_a1" node="a"><output name="out" type="float" /></nodedef>
  <!-- a comment among the definitions -->
  <nodegraph name="NG_a1" nodedef="ND_a1"><output name="out" type="float" /></nodegraph>
  <nodedef name="ND_a2" node="a"><output name="out" type="color3" /></nodedef>
  <nodegraph name="plain"><add name="n" type="float" /></nodegraph>
  <implementation name="IM_a2" nodedef="ND_a2" nodegraph="NG_a1" />
</materialx>"#;
    let mut d = doc(text);
    // As read: one pass, children of the document only.
    assert!(index::top_level_definitions(&d).is_some());
    assert_eq!(DefinitionIndex::build(&d).listing(), walked(&d));
    let a2 = d.find_path("ND_a2").unwrap();
    assert_eq!(DefinitionIndex::build(&d).nodedefs_for("a"), &[d.find_path("ND_a1").unwrap(), a2]);

    // Moved to the front: the records are out of document order, so the
    // tree is walked, and the order is the document's.
    d.move_element(a2, ElementId::ROOT, crate::document::Position::First).unwrap();
    assert!(index::top_level_definitions(&d).is_none());
    assert_eq!(DefinitionIndex::build(&d).nodedefs_for("a"), &[a2, d.find_path("ND_a1").unwrap()]);
    assert_eq!(DefinitionIndex::build(&d).listing(), walked(&d));
}

#[test]
fn definitions_below_the_document_are_found_by_the_walk() {
    let text = r#"<?xml version="1.0"?>
<materialx version="1.39">
  <nodedef name="ND_b" node="b"><output name="out" type="float" /></nodedef>
  <nodegraph name="outer">
    <nodegraph name="NG_b" nodedef="ND_b"><output name="out" type="float" /></nodegraph>
    <nodegraph name="inner"><output name="out" type="float" /></nodegraph>
  </nodegraph>
</materialx>"#;
    let d = doc(text);
    assert!(index::top_level_definitions(&d).is_none());
    let built = DefinitionIndex::build(&d);
    assert_eq!(built.implementations_for("ND_b"), &[d.find_path("outer/NG_b").unwrap()]);
    assert_eq!(built.listing(), walked(&d));

    // A nested compound graph alone leaves the one pass possible.
    let d = doc(r#"<?xml version="1.0"?>
<materialx version="1.39">
  <nodegraph name="outer"><nodegraph name="inner"><output name="out" type="float" /></nodegraph></nodegraph>
  <nodedef name="ND_c" node="c"><output name="out" type="float" /></nodedef>
</materialx>"#);
    assert!(index::top_level_definitions(&d).is_some());
    assert_eq!(DefinitionIndex::build(&d).listing(), walked(&d));
}
