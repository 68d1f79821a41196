//! The public API's typed views, checked look-ups and the summary.

use mtlx::connections::Source;
use mtlx::{Document, ElementId, ElementKind, ElementRef, ReadOptions, read_str};

const SCENE: &str = r#"<?xml version="1.0"?>
<materialx version="1.39">
  <nodedef name="ND_tint" node="tint">
    <input name="in" type="color3" value="1, 1, 1" />
    <output name="out" type="color3" />
  </nodedef>
  <nodegraph name="NG_tint" nodedef="ND_tint">
    <multiply name="m" type="color3">
      <input name="in1" type="color3" interfacename="in" />
      <input name="in2" type="float" value="0.5" />
    </multiply>
    <output name="out" type="color3" nodename="m" />
  </nodegraph>
  <nodegraph name="look">
    <constant name="base" type="color3" />
    <tint name="t" type="color3">
      <input name="in" type="color3" nodename="base" />
    </tint>
    <output name="out" type="color3" nodename="t" />
  </nodegraph>
  <standard_surface name="surface" type="surfaceshader">
    <input name="base_color" type="color3" nodegraph="look" output="out" />
    <input name="coat" type="float" nodename="nowhere" />
  </standard_surface>
  <surfacematerial name="material" type="material">
    <input name="surfaceshader" type="surfaceshader" nodename="surface" />
  </surfacematerial>
</materialx>
"#;

fn scene() -> Document {
    read_str(SCENE, "scene.mtlx", &ReadOptions::default()).unwrap()
}

#[test]
fn typed_views_answer_connections_and_definitions() {
    let doc = scene();
    let surface = doc.find("surface").and_then(|e| e.as_node()).unwrap();
    let base_color = surface.input("base_color").unwrap();
    let connection = base_color.connection().unwrap().unwrap();
    assert!(matches!(connection.source, Source::GraphOutput { graph, .. } if doc.name(graph) == "look"));
    // Through the graph's boundary to the node behind its output.
    assert_eq!(base_color.connected_node().map(|n| n.path()), Some("look/t".to_owned()));
    // A binding naming nothing is an error, not a missing connection.
    assert!(surface.input("coat").unwrap().connection().is_err());

    let tint = doc.find("look/t").and_then(|e| e.as_node()).unwrap();
    assert_eq!(tint.nodedef().map(|nd| nd.name()), Some("ND_tint"));
    assert_eq!(surface.nodedef(), None, "no library is attached: standard_surface is undefined");

    let upstream: Vec<String> =
        surface.upstream().map(|e| mtlx::traverse::path_of(&doc, e.unwrap().upstream)).collect();
    assert_eq!(upstream, ["look/t", "look/base"]);
    let base = doc.find("look/base").and_then(|e| e.as_node()).unwrap();
    let downstream: Vec<String> =
        base.downstream().map(|e| mtlx::traverse::path_of(&doc, e.unwrap().downstream)).collect();
    assert_eq!(downstream.first().map(String::as_str), Some("look/t"));
}

#[test]
fn document_views_list_nodes_graphs_materials_and_nodedefs() {
    let doc = scene();
    let names = |it: &mut dyn Iterator<Item = String>| it.collect::<Vec<_>>();
    assert_eq!(names(&mut doc.nodes().map(|n| n.path())), ["NG_tint/m", "look/base", "look/t", "surface", "material"]);
    assert_eq!(names(&mut doc.nodegraphs().map(|g| g.path())), ["NG_tint", "look"]);
    assert_eq!(names(&mut doc.materials().map(|m| m.path())), ["material"]);
    assert_eq!(names(&mut doc.nodedefs().map(|d| d.path())), ["ND_tint"]);
    assert!(doc.find("look/nothing").is_none());
}

#[test]
fn checked_look_ups_refuse_foreign_and_removed_ids() {
    let mut doc = scene();
    let small = read_str("<materialx version=\"1.39\"/>", "small.mtlx", &ReadOptions::default()).unwrap();
    let far = doc.find_path("material").unwrap();
    assert!(small.get(far).is_none(), "an id beyond another document's arena");
    assert!(doc.get(far).is_some());
    doc.remove(far).unwrap();
    assert!(doc.get(far).is_none(), "a removed element");
    // A library reference with no library attached finds nothing, instead
    // of reading the id in the document's own arena.
    let library_ref = ElementRef::library(ElementId::ROOT);
    assert!(library_ref.document(&doc).is_none());
    assert!(library_ref.get(&doc).is_none());
    assert!(ElementRef::local(ElementId::ROOT).get(&doc).is_some());
}

#[test]
#[should_panic(expected = "no data library")]
fn a_library_reference_without_a_library_panics_as_documented() {
    let doc = scene();
    let _ = ElementRef::library(ElementId::ROOT).element(&doc);
}

#[test]
fn the_summary_counts_and_classifies() {
    let doc = scene();
    let summary = doc.summary();
    assert_eq!(summary.counts.get("node"), Some(&5));
    assert_eq!(summary.counts.get("nodegraph"), Some(&2));
    assert_eq!(summary.counts.get("input"), Some(&7));
    let graphs: Vec<(String, bool)> = summary.nodegraphs.iter().map(|g| (doc.path(g.graph), g.functional)).collect();
    assert_eq!(graphs, [("NG_tint".to_owned(), true), ("look".to_owned(), false)]);
    assert_eq!(summary.nodegraphs[0].nodedef.and_then(|nd| nd.get(&doc)).map(|nd| nd.name()), Some("ND_tint"));
    let paths = |ids: Vec<ElementId>| ids.into_iter().map(|e| doc.path(e)).collect::<Vec<_>>();
    assert_eq!(paths(summary.graph_implemented_nodes.clone()), ["look/t"]);
    assert_eq!(paths(summary.materials.clone()), ["material"]);
    // Without the libraries, the standard nodes resolve to nothing.
    assert_eq!(paths(summary.undefined_nodes().collect()), ["NG_tint/m", "look/base", "surface", "material"]);
    assert_eq!(doc.kind(summary.nodes[2].0), ElementKind::Node);
}

#[test]
fn options_are_built_from_their_defaults() {
    let read = ReadOptions::default().with_upgrade(false).with_max_depth(8);
    assert!(!read.upgrade);
    assert_eq!(read.max_depth, 8);
    assert!(read.parallel, "fields not set keep their defaults");
    let publish = mtlx::edit::PublishOptions::new("dimmer").with_replace(true);
    assert_eq!(publish.category, "dimmer");
    assert!(publish.replace && publish.nodedef.is_none());
}
