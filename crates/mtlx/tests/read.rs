//! Reading and writing: the corpus against MaterialX's own answers, and our
//! fixtures for each element kind, writing rule and include case.

use crate::support;
use mtlx::{
    Document, ElementId, ElementKind, ReadError, ReadOptions, WriteOptions, read_file, read_str, write_string, write_to,
};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

fn fixture(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(relative)
}

fn read_fixture(relative: &str) -> Document {
    read_file(fixture(relative), &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// `[path, category, type]` for every element in document order, as
/// `mtlx info --format json` lists them and MaterialX's `traverseTree` does.
fn elements(doc: &Document) -> Value {
    doc.all_elements().map(|e| json!([doc.path(e), doc.category(e), doc.attribute(e, "type").unwrap_or("")])).collect()
}

/// Whether the file was written at 1.39 or later (older ones are upgraded on
/// reading; their conformance is checked with the upgrade).
fn is_current(doc: &Document) -> bool {
    doc.files().first().and_then(|f| f.version()).is_some_and(|v| {
        let mut parts = v.split('.').map(|p| p.parse::<u32>().unwrap_or(0));
        (parts.next().unwrap_or(0), parts.next().unwrap_or(0)) >= (1, 39)
    })
}

#[test]
fn every_library_file_reads() {
    let Some(dir) = support::corpus_libraries() else { return };
    let files = mtlx::library::library_files(&dir).expect("library folder");
    assert_eq!(files.len(), 56, "the MaterialX 1.39.5 libraries hold 56 documents");
    for file in &files {
        read_file(file, &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    }
    // The folder's own files come before those of its subfolders, as
    // MaterialX lists them, so an untargeted implementation look-up finds
    // stdlib's nodegraphs before the genglsl sources.
    let position = |suffix: &str| files.iter().position(|f| f.ends_with(suffix)).expect(suffix);
    assert!(position("stdlib/stdlib_ng.mtlx") < position("stdlib/genglsl/stdlib_genglsl_impl.mtlx"));
}

#[test]
fn corpus_elements_equal_materialx() {
    let docs = support::corpus_documents();
    let mut compared = 0;
    for path in &docs {
        let doc = read_file(path, &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        if !is_current(&doc) {
            continue;
        }
        let golden = support::golden(path);
        assert_eq!(elements(&doc), golden["read"]["elements"], "{}", support::short(path));
        compared += 1;
    }
    if !docs.is_empty() {
        assert_eq!(docs.len(), 197);
        assert!(compared >= 180, "only {compared} documents at 1.39");
    }
}

#[test]
fn corpus_writes_back_as_materialx_writes() {
    let docs = support::corpus_documents();
    let mut same = 0;
    for path in &docs {
        let doc = read_file(path, &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        if !is_current(&doc) {
            continue;
        }
        let golden = support::golden(path);
        let written = write_string(&doc, &WriteOptions::default());
        let want = golden["read"]["xml"].as_str().expect("golden xml");
        assert!(
            written == want,
            "{}: written text differs from MaterialX's\n{}",
            support::short(path),
            first_difference(&written, want)
        );
        same += 1;
        // Writing is a fixed point: what we write reads back to the same text.
        let again = read_str(&written, path, &ReadOptions::default()).expect("written text reads");
        assert_eq!(write_string(&again, &WriteOptions::default()), written, "{}", support::short(path));
    }
    if !docs.is_empty() {
        assert!(same >= 181, "only {same} documents compared");
    }
}

fn first_difference(a: &str, b: &str) -> String {
    let line = a.lines().zip(b.lines()).position(|(x, y)| x != y).unwrap_or(a.lines().count().min(b.lines().count()));
    format!(
        "line {}:\n  ours:      {:?}\n  MaterialX: {:?}",
        line + 1,
        a.lines().nth(line).unwrap_or(""),
        b.lines().nth(line).unwrap_or("")
    )
}

#[test]
fn every_element_kind_is_recognised() {
    let doc = read_fixture("read/element_kinds.mtlx");
    let expected = [
        ("rgb_pair", ElementKind::TypeDef),
        ("rgb_pair/first", ElementKind::Member),
        ("distance", ElementKind::UnitTypeDef),
        ("UD_distance", ElementKind::UnitDef),
        ("UD_distance/meter", ElementKind::Unit),
        ("studio_glsl", ElementKind::TargetDef),
        ("AD_note", ElementKind::AttributeDef),
        ("uv_main", ElementKind::GeomPropDef),
        ("ND_tint_color3", ElementKind::NodeDef),
        ("ND_tint_color3/in", ElementKind::Input),
        ("ND_tint_color3/label", ElementKind::Token),
        ("ND_tint_color3/out", ElementKind::Output),
        ("IM_tint_color3_studio", ElementKind::Implementation),
        ("NG_tint_color3", ElementKind::NodeGraph),
        ("NG_tint_color3/scaled", ElementKind::Node),
        ("shading/odd", ElementKind::Node),
        ("surface", ElementKind::Node),
        ("material", ElementKind::Node),
        ("note", ElementKind::Backdrop),
        ("geometry", ElementKind::GeomInfo),
        ("geometry/udim_set", ElementKind::GeomProp),
        ("meshes", ElementKind::Collection),
        ("render_flags", ElementKind::PropertySet),
        ("render_flags/matte", ElementKind::Property),
        ("finishes", ElementKind::VariantSet),
        ("finishes/glossy", ElementKind::Variant),
        ("finishes/glossy/specular_roughness", ElementKind::Input),
        ("hero", ElementKind::Look),
        ("hero/assign_material", ElementKind::MaterialAssign),
        ("hero/assign_property", ElementKind::PropertyAssign),
        ("hero/assign_flags", ElementKind::PropertySetAssign),
        ("hero/assign_variant", ElementKind::VariantAssign),
        ("hero/hide_mesh", ElementKind::Visibility),
        ("looks", ElementKind::LookGroup),
        // An unknown tag at document scope is a node, as in MaterialX, for
        // the document is a graph.
        ("extra", ElementKind::Node),
    ];
    for (path, kind) in expected {
        let id = doc.find_path(path).unwrap_or_else(|| panic!("{path} not found"));
        assert_eq!(doc.kind(id), kind, "{path}");
    }
    // Typed views see what they should.
    let nodedef = doc.element(doc.find_path("ND_tint_color3").unwrap()).as_nodedef().expect("a nodedef");
    assert_eq!(nodedef.node_category(), Some("tint"));
    assert_eq!(nodedef.inputs().map(|i| i.element().name()).collect::<Vec<_>>(), ["in", "amount"]);
    let graph = doc.element(doc.find_path("shading").unwrap()).as_nodegraph().expect("a nodegraph");
    assert_eq!(graph.nodes().map(|n| n.element().name()).collect::<Vec<_>>(), ["tinted", "odd"]);
    let input = doc.element(doc.find_path("shading/tinted/in").unwrap()).as_input().expect("an input");
    assert_eq!(input.interfacename(), Some("base"));
    // Every element remembers where it was written.
    let (file, at) = doc.location(doc.find_path("hero/hide_mesh").unwrap()).expect("a location");
    assert!(file.ends_with("element_kinds.mtlx"));
    assert_eq!((at.line, at.column), (61, 5));
    // Attributes in source order (the name is held apart, as MaterialX holds it).
    let unit = doc.find_path("hero/assign_property").unwrap();
    let names: Vec<&str> = doc.attributes(unit).map(|(k, _)| k).collect();
    assert_eq!(names, ["property", "type", "value", "geom"]);
    // And it all writes back unchanged.
    let text = std::fs::read_to_string(fixture("read/element_kinds.mtlx")).unwrap();
    assert_eq!(write_string(&doc, &WriteOptions::default()), text);
}

#[test]
fn writing_follows_materialx_layout() {
    // The expected text is what MaterialX 1.39.5 writes for this input, read
    // with comments and blank lines kept: declaration, two-space indent,
    // ` />`, attribute whitespace normalised, only `&` and `"` escaped,
    // comments and blank lines in place, the comment before the document
    // element dropped.
    let doc = read_fixture("read/layout.mtlx");
    let expected = std::fs::read_to_string(fixture("read/layout.expected.mtlx")).unwrap();
    let written = write_string(&doc, &WriteOptions::default());
    assert_eq!(written, expected, "{}", first_difference(&written, &expected));
    let file = doc.find_path("texture/file").unwrap();
    assert_eq!(doc.attribute(file, "value"), Some("grid.<UDIM>.png"));
    let graph = doc.find_path("graph").unwrap();
    assert_eq!(doc.attribute(graph, "doc"), Some("single 'quoted' <b>"));
    let kinds: Vec<ElementKind> = doc.children_with_trivia(ElementId::ROOT).map(|c| doc.kind(c)).collect();
    assert_eq!(
        kinds,
        [
            ElementKind::Comment,
            ElementKind::Newline,
            ElementKind::Node,
            ElementKind::Newline,
            ElementKind::Newline,
            ElementKind::NodeGraph
        ]
    );
}

#[test]
fn duplicate_names_are_kept_and_flagged() {
    let text = "<materialx version=\"1.39\">\n  <constant name=\"c\" type=\"float\" value=\"1\" />\n  <constant name=\"c\" type=\"float\" value=\"2\" />\n</materialx>\n";
    let doc = read_str(text, "dup.mtlx", &ReadOptions::default()).unwrap();
    let both: Vec<ElementId> = doc.children(ElementId::ROOT).collect();
    assert_eq!(both.len(), 2);
    assert!(!doc.is_duplicate(both[0]));
    assert!(doc.is_duplicate(both[1]));
    assert_eq!(doc.child(ElementId::ROOT, "c"), Some(both[0]), "look-up finds the first, as MaterialX");
    assert!(write_string(&doc, &WriteOptions::default()).contains("value=\"2\""), "the second is written too");
}

#[test]
fn includes_relative_and_nested() {
    let doc = read_fixture("include/main.mtlx");
    let nodedef = doc.find_path("ND_tint_color3").expect("from lib/definitions.mtlx");
    let outer = doc.find_path("from_outer").expect("from nested/outer.mtlx");
    assert!(doc.included_by(outer).is_some());
    let inner = doc.find_path("from_inner").expect("from nested/inner.mtlx, relative to outer.mtlx");
    assert!(doc.included_by(nodedef).is_some());
    assert!(doc.included_by(inner).is_some());
    assert!(doc.included_by(doc.find_path("tinted").unwrap()).is_none());
    // The included root's colorspace passes to what it brings in.
    assert_eq!(doc.attribute(nodedef, "colorspace"), Some("acescg"));
    // Elements sit where their directive was: before it, in document order.
    let order: Vec<String> = doc.children(ElementId::ROOT).map(|c| doc.name(c).to_owned()).collect();
    assert_eq!(order, ["ND_tint_color3", "tinted", "from_outer", "from_inner", "out"]);
    let (file, at) = doc.location(inner).unwrap();
    assert!(file.ends_with("nested/inner.mtlx"));
    assert_eq!(at.line, 3);
    // Written back, the directives stay and the included elements do not.
    let text = std::fs::read_to_string(fixture("include/main.mtlx")).unwrap();
    assert_eq!(write_string(&doc, &WriteOptions::default()), text);
    // Inlined, the content takes the directive's place.
    let inlined = write_string(&doc, &WriteOptions::default().with_inline_includes(true));
    assert!(!inlined.contains("xi:include"));
    for name in ["ND_tint_color3", "from_outer", "from_inner"] {
        assert!(inlined.contains(&format!("name=\"{name}\"")), "{name} inlined");
    }
    let reread = read_str(&inlined, fixture("include/inlined.mtlx"), &ReadOptions::default()).unwrap();
    assert_eq!(elements(&reread), elements(&doc));
}

#[test]
fn include_cycle_names_the_chain() {
    let err = read_file(fixture("include/cycle/first.mtlx"), &ReadOptions::default()).unwrap_err();
    match &err {
        ReadError::IncludeCycle { chain } => {
            let names: Vec<String> =
                chain.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
            assert_eq!(names, ["first.mtlx", "second.mtlx", "first.mtlx"]);
        }
        other => panic!("expected a cycle, got {other}"),
    }
    assert!(err.to_string().contains("first.mtlx -> "), "{err}");
}

#[test]
fn missing_include_is_an_error_naming_the_file() {
    let err = read_file(fixture("include/missing.mtlx"), &ReadOptions::default()).unwrap_err();
    let message = err.to_string();
    assert!(message.contains("not_there.mtlx"), "{message}");
    assert!(message.contains("missing.mtlx"), "the including file is named: {message}");
}

#[test]
fn includes_outside_the_folder_are_refused_unless_allowed() {
    let err = read_file(fixture("include/outside.mtlx"), &ReadOptions::default()).unwrap_err();
    assert!(err.to_string().contains("../read/element_kinds.mtlx"), "{err}");
    let allowed = ReadOptions::default().with_allow_outside_includes(true);
    let doc = read_file(fixture("include/outside.mtlx"), &allowed).unwrap_or_else(|e| panic!("{e}"));
    assert!(doc.find_path("ND_tint_color3").is_some());
}

#[test]
fn includes_are_found_along_the_search_path() {
    assert!(read_file(fixture("include/searched.mtlx"), &ReadOptions::default()).is_err());
    let options = ReadOptions::default().with_search_path(vec![fixture("include/lib")]);
    let doc = read_file(fixture("include/searched.mtlx"), &options).unwrap_or_else(|e| panic!("{e}"));
    assert!(doc.find_path("ND_tint_color3").is_some());
}

#[test]
fn malformed_input_is_an_error_at_line_and_column() {
    let cases: [(&str, &[u8], (u32, u32)); 6] = [
        (
            "unclosed tag",
            b"<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n  <nodegraph name=\"g\">\n</materialx>\n",
            (4, 1),
        ),
        (
            "bad entity",
            b"<materialx version=\"1.39\">\n  <constant name=\"c&bogus;\" type=\"float\" />\n</materialx>\n",
            (2, 20),
        ),
        ("truncated", b"<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n  <constant name=\"c\" ty", (3, 3)),
        ("empty", b"", (1, 1)),
        ("binary", b"\x00\x9f\x92\x96<materialx>", (1, 2)),
        ("not MaterialX", b"<?xml version=\"1.0\"?>\n<other />\n", (2, 1)),
    ];
    for (what, bytes, at) in cases {
        let err = mtlx::read_bytes(bytes.to_vec(), Path::new("bad.mtlx"), &ReadOptions::default()).expect_err(what);
        assert_eq!(err.line_col(), Some(at), "{what}: {err}");
        assert!(err.to_string().starts_with(&format!("bad.mtlx:{}:{}:", at.0, at.1)), "{what}: {err}");
    }
}

/// Where an attribute's value came from is the raw value as it stands in
/// the file, between its quotes, on both read paths: as written, decoded,
/// empty, single-quoted around double quotes; and it stays so in a copy
/// that keeps origins, and goes when the value is edited.
#[test]
fn attribute_origins_are_the_raw_values_as_written() {
    let text = "<materialx version=\"1.39\">\n  <constant name=\"c\" type=\"string\" doc='say \"hi\"' \
                note=\"a &amp; b\" empty=\"\">\n    <input name=\"value\" type=\"string\" value=\"x&lt;y\" />\n  \
                </constant>\n</materialx>\n";
    let path = Path::new("origins.mtlx");
    let expected =
        [("c", "type", "string"), ("c", "doc", "say \"hi\""), ("c", "note", "a &amp; b"), ("c", "empty", "")];
    let raw = |doc: &Document, id: ElementId, attr: &str| {
        let origin = doc.attribute_origin(id, attr).unwrap_or_else(|| panic!("{attr}: no origin"));
        String::from_utf8(doc.file(origin.file).text()[origin.span.range()].to_vec()).unwrap()
    };
    let fast = read_str(text, path, &ReadOptions::default()).unwrap();
    let quick = mtlx::internals::read_bytes_quick_xml(text.as_bytes().to_vec(), path, &ReadOptions::default()).unwrap();
    for doc in [&fast, &quick] {
        let c = doc.child(doc.root(), "c").unwrap();
        for (_, attr, written) in expected {
            assert_eq!(raw(doc, c, attr), written, "{attr}");
        }
        assert_eq!(doc.attribute(c, "note"), Some("a & b"));
        let input = doc.child(c, "value").unwrap();
        assert_eq!(raw(doc, input, "value"), "x&lt;y");
        assert_eq!(doc.attribute(input, "value"), Some("x<y"));
    }

    let mut copy = Document::new();
    let root = copy.root();
    let c = fast.child(fast.root(), "c").unwrap();
    let copied = copy.copy_from_keeping_origin(&fast, c, root, "c", mtlx::Position::Last).unwrap();
    for (_, attr, written) in expected {
        assert_eq!(raw(&copy, copied, attr), written, "copied {attr}");
    }
    copy.set_attribute(copied, "note", "edited").unwrap();
    assert!(copy.attribute_origin(copied, "note").is_none());
    assert_eq!(raw(&copy, copied, "doc"), "say \"hi\"");
}

/// Where an element's name came from is its `name` value as it stands in
/// the file, on both read paths; an element renamed, or named by the
/// reader (it had no name), has none.
#[test]
fn name_origins_are_the_names_as_written() {
    let text = "<materialx version=\"1.39\">\n  <nodegraph name=\"g\">\n    <add type=\"float\" name='sum'>\
                <input name=\"in1\" type=\"float\" value=\"1\" /></add>\n    <constant type=\"float\" />\n  \
                </nodegraph>\n</materialx>\n";
    let path = Path::new("names.mtlx");
    let fast = read_str(text, path, &ReadOptions::default()).unwrap();
    let quick = mtlx::internals::read_bytes_quick_xml(text.as_bytes().to_vec(), path, &ReadOptions::default()).unwrap();
    for doc in [&fast, &quick] {
        for path in ["g", "g/sum", "g/sum/in1"] {
            let id = doc.find_path(path).unwrap();
            let origin = doc.name_origin(id).unwrap_or_else(|| panic!("{path}: no name origin"));
            assert_eq!(&text[origin.span.range()], doc.name(id), "{path}");
        }
        let unnamed = doc.find_path("g/constant1").unwrap();
        assert_eq!(doc.name_origin(unnamed), None);
        assert_eq!(doc.name_origin(doc.root()), None);
    }
    // Copied with its origin, or decoded: found again in the start tag.
    let mut copy = Document::new();
    let root = copy.root();
    let g = fast.find_path("g").unwrap();
    let copied = copy.copy_from_keeping_origin(&fast, g, root, "g", mtlx::Position::Last).unwrap();
    let sum = copy.child(copied, "sum").unwrap();
    assert_eq!(&text[copy.name_origin(sum).unwrap().span.range()], "sum");
    let decoded = "<materialx version=\"1.39\">\n  <constant name=\"a&#95;b\" type=\"float\" />\n</materialx>\n";
    let doc = read_str(decoded, path, &ReadOptions::default()).unwrap();
    let c = doc.find_path("a_b").unwrap();
    assert_eq!(&decoded[doc.name_origin(c).unwrap().span.range()], "a&#95;b");
    let mut renamed = fast.clone();
    let sum = renamed.find_path("g/sum").unwrap();
    renamed.rename(sum, "total").unwrap();
    assert_eq!(renamed.name_origin(sum), None);
}

#[test]
fn writing_to_a_writer_is_writing_a_string() {
    // Over 64 KiB, so the text reaches the writer in several pieces.
    let mut text = String::from("<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n  <!-- a comment -->\n\n");
    for i in 0..3000 {
        text.push_str(&format!("  <add name=\"a{i}\" type=\"float\">\n    <input name=\"in1\" type=\"float\" value=\"&amp;{i}\" />\n  </add>\n"));
    }
    text.push_str("</materialx>\n");
    let doc = read_str(&text, "many.mtlx", &ReadOptions::default()).unwrap();
    let mut pieces: Vec<usize> = Vec::new();
    let mut bytes = Vec::new();
    struct Counting<'a>(&'a mut Vec<u8>, &'a mut Vec<usize>);
    impl std::io::Write for Counting<'_> {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            self.0.extend_from_slice(buf);
            self.1.push(buf.len());
            Ok(buf.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    write_to(&doc, &WriteOptions::default(), Counting(&mut bytes, &mut pieces)).unwrap();
    assert_eq!(String::from_utf8(bytes).unwrap(), write_string(&doc, &WriteOptions::default()));
    assert!(pieces.len() > 2, "{pieces:?}");
}
