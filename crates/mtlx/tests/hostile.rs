//! Hostile input: whatever arrives, the reader answers with a clear error or
//! a correct result, promptly, without exhausting the stack or memory.

use mtlx::{ReadOptions, WriteOptions, read_bytes, write_string};
use std::path::Path;

fn read(bytes: Vec<u8>) -> Result<mtlx::Document, mtlx::ReadError> {
    read_bytes(bytes, Path::new("hostile.mtlx"), &ReadOptions::default())
}

#[test]
fn dtd_entities_are_never_expanded() {
    let text = "<?xml version=\"1.0\"?>\n<!DOCTYPE materialx [\n  <!ENTITY lol \"lol\">\n  <!ENTITY lol2 \"&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;\">\n]>\n<materialx version=\"1.39\">\n  <constant name=\"c\" type=\"string\" value=\"&lol2;\" />\n</materialx>\n";
    let err = read(text.as_bytes().to_vec()).expect_err("an undeclared-to-us entity is an error");
    assert!(err.to_string().contains("&lol2;"), "{err}");
    assert_eq!(err.line_col().map(|(l, _)| l), Some(7));
}

#[test]
fn deep_nesting_is_refused_without_recursion() {
    let depth = 200_000;
    let mut text = String::from("<materialx version=\"1.39\">");
    for _ in 0..depth {
        text.push_str("<nodegraph name=\"g\">");
    }
    for _ in 0..depth {
        text.push_str("</nodegraph>");
    }
    text.push_str("</materialx>");
    let err = read(text.into_bytes()).expect_err("too deep");
    assert!(err.to_string().contains("nested more than 256 deep"), "{err}");
    // Within the limit, it reads and writes back.
    let mut text = String::from("<materialx version=\"1.39\">");
    for i in 0..200 {
        text.push_str(&format!("<nodegraph name=\"g{i}\">"));
    }
    for _ in 0..200 {
        text.push_str("</nodegraph>");
    }
    text.push_str("</materialx>");
    let doc = read(text.into_bytes()).expect("200 deep is fine");
    assert!(doc.find_path(&(0..200).map(|i| format!("g{i}")).collect::<Vec<_>>().join("/")).is_some());
}

#[test]
fn a_huge_attribute_reads_and_writes_back() {
    let value = "x".repeat(50 << 20);
    let text = format!(
        "<materialx version=\"1.39\">\n  <constant name=\"c\" type=\"string\" value=\"{value}\" />\n</materialx>\n"
    );
    let doc = read(text.into_bytes()).expect("50 MB attribute");
    let c = doc.find_path("c").unwrap();
    assert_eq!(doc.attribute(c, "value").map(str::len), Some(50 << 20));
    assert!(write_string(&doc, &WriteOptions::default()).len() > 50 << 20);
}

#[test]
fn many_inputs_on_one_node_stay_fast_to_find() {
    let n = 300_000;
    let mut text = String::with_capacity(n * 64);
    text.push_str("<materialx version=\"1.39\">\n  <mystery name=\"wide\" type=\"float\">\n");
    for i in 0..n {
        text.push_str(&format!("    <input name=\"in{i}\" type=\"float\" value=\"{i}\" />\n"));
    }
    text.push_str("  </mystery>\n</materialx>\n");
    let doc = read(text.into_bytes()).expect("wide node");
    let node = doc.find_path("wide").unwrap();
    // Name look-up is hashed: every input found, none by scanning.
    for i in (0..n).step_by(997) {
        assert!(doc.child(node, &format!("in{i}")).is_some());
    }
    assert_eq!(doc.children(node).count(), n);
}

#[test]
fn bom_crlf_and_bad_encodings() {
    // A UTF-8 byte-order mark and CRLF line ends read as MaterialX reads
    // them: attribute line breaks become spaces, positions count lines right.
    let text = "\u{feff}<?xml version=\"1.0\"?>\r\n<materialx version=\"1.39\">\r\n  <constant name=\"c\" type=\"string\" value=\"a\r\nb\" />\r\n  <constant name=\"d\" type=\"float\" />\r\n</materialx>\r\n";
    let doc = read(text.as_bytes().to_vec()).expect("BOM and CRLF");
    let c = doc.find_path("c").unwrap();
    assert_eq!(doc.attribute(c, "value"), Some("a b"), "CRLF is one line break, as pugixml reads it");
    let (_, at) = doc.location(doc.find_path("d").unwrap()).unwrap();
    assert_eq!((at.line, at.column), (5, 3));
    // UTF-16 and invalid UTF-8 are errors that say so.
    let err = read(vec![0xFF, 0xFE, b'<', 0]).unwrap_err();
    assert!(err.to_string().contains("UTF-16"), "{err}");
    let err = read(b"<materialx version=\"1.39\">\n  <c name=\"\xC3\x28\" />\n</materialx>".to_vec()).unwrap_err();
    assert!(err.to_string().contains("UTF-8") && err.line_col() == Some((2, 12)), "{err}");
}

#[test]
fn arbitrary_bytes_never_panic() {
    // A cheap, deterministic sweep of mutations of a small document; the
    // fuzz targets go much further.
    let base = b"<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n  <nodegraph name=\"g\">\n    <constant name=\"c\" type=\"float\" value=\"1\" />\n    <output name=\"out\" type=\"float\" nodename=\"c\" />\n  </nodegraph>\n  <xi:include href=\"x.mtlx\" />\n</materialx>\n";
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for _ in 0..3000 {
        let mut bytes = base.to_vec();
        for _ in 0..(next() % 4 + 1) {
            let at = (next() as usize) % bytes.len();
            match next() % 3 {
                0 => bytes[at] = next() as u8,
                1 => {
                    bytes.remove(at);
                }
                _ => bytes.insert(at, b"<>&\"'/=;#x"[(next() % 10) as usize]),
            }
        }
        if let Ok(doc) = read(bytes) {
            let text = write_string(&doc, &WriteOptions::default());
            let again = read(text.clone().into_bytes()).unwrap_or_else(|e| panic!("{e}\n{text}"));
            assert_eq!(write_string(&again, &WriteOptions::default()), text);
        }
    }
}

#[test]
fn regression_cases_write_a_fixed_point() {
    // Each case is a hostile or broken document of our own, many of them
    // minimised fuzz findings; whatever of them reads must write text that
    // reads back to the same elements and writes the same text again.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/regressions");
    let mut read = 0;
    for entry in std::fs::read_dir(&dir).expect("regression cases").flatten() {
        let path = entry.path();
        let Ok(doc) = mtlx::read_file(&path, &ReadOptions::default()) else { continue };
        read += 1;
        let text = write_string(&doc, &WriteOptions::default());
        let again = read_bytes(text.clone().into_bytes(), &path, &ReadOptions::default())
            .unwrap_or_else(|e| panic!("{}: written text does not read back: {e}", path.display()));
        let names = |d: &mtlx::Document| d.all_elements().map(|e| d.path(e)).collect::<Vec<_>>();
        assert_eq!(names(&doc), names(&again), "{}", path.display());
        assert!(
            names(&doc).iter().all(|p| !p.ends_with('/') && !p.contains("//")),
            "{}: a nameless element",
            path.display()
        );
        assert_eq!(write_string(&again, &WriteOptions::default()), text, "{}", path.display());
    }
    assert!(read >= 4, "only {read} cases read");
}

#[test]
fn text_keeps_the_blank_lines_around_it() {
    // Found by the round-trip fuzz target: blank lines written around stray
    // text read back as part of the text, so the second write lost them.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/regressions/text_after_blank_line.mtlx");
    let text = std::fs::read_to_string(&path).unwrap();
    let doc = mtlx::read_file(&path, &ReadOptions::default()).unwrap();
    assert_eq!(write_string(&doc, &WriteOptions::default()), text);
}

fn regression_case(name: &str) -> mtlx::Document {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/regressions").join(name);
    mtlx::read_file(&path, &ReadOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn a_definition_that_instantiates_itself_is_a_cycle_everywhere() {
    // Found through the structure-aware mutations: a functional nodegraph
    // holding a node of its own nodedef (or of a nodedef whose graph holds
    // one of its own) made the shader graph expand without end until the
    // stack overflowed.
    use mtlx::shadergraph::{ShaderGraphError, shader_graph};
    use mtlx::traverse::{Upstream, UpstreamOptions};
    for (file, again) in
        [("recursive_definition.mtlx", "NG_loop_float/inner"), ("mutual_definitions.mtlx", "NG_pong_float/p")]
    {
        let doc = regression_case(file);
        let result = doc.find_path("result").expect("result");
        match shader_graph(&doc, result) {
            Err(ShaderGraphError::Cycle(node)) => assert_eq!(node, again, "{file}"),
            other => panic!("{file}: {other:?}"),
        }
        let walk: Vec<_> =
            Upstream::new(&doc, result, UpstreamOptions::default().with_into_definitions(true)).collect();
        assert!(walk.last().is_some_and(|step| step.is_err()), "{file}: the walk into definitions ends with a cycle");
        let mut flat = doc.clone();
        let refused = mtlx::edit::flatten_all_nodes(&mut flat).expect_err("flattening never ends: refused");
        assert!(refused.to_string().contains("instantiates it again"), "{file}: {refused}");
    }
}

/// `levels` definitions, each implemented by a graph holding two instances
/// of the one below: the top instance expands to 2^(levels-1) leaf nodes.
fn doubling_definitions(levels: usize) -> mtlx::Document {
    let mut text = String::from("<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n");
    for i in 0..levels {
        text.push_str(&format!(
            "  <nodedef name=\"ND_l{i}\" node=\"l{i}\"><input name=\"in\" type=\"float\" value=\"0\" /><output name=\"out\" type=\"float\" /></nodedef>\n"
        ));
        if i > 0 {
            let below = i - 1;
            text.push_str(&format!(
                "  <nodegraph name=\"NG_l{i}\" nodedef=\"ND_l{i}\"><l{below} name=\"b\" type=\"float\"><input name=\"in\" type=\"float\" interfacename=\"in\" /></l{below}><l{below} name=\"a\" type=\"float\"><input name=\"in\" type=\"float\" nodename=\"b\" /></l{below}><output name=\"out\" type=\"float\" nodename=\"a\" /></nodegraph>\n"
            ));
        }
    }
    text.push_str(&format!("  <l{} name=\"top\" type=\"float\" />\n", levels - 1));
    text.push_str("  <output name=\"result\" type=\"float\" nodename=\"top\" />\n</materialx>\n");
    read(text.into_bytes()).expect("reads")
}

#[test]
fn definitions_that_double_at_each_level_are_refused_by_the_shader_graph() {
    // 42 elements that expand to 2^20 nodes: the shader graph stops at its
    // node budget instead of taking gigabytes and minutes.
    use mtlx::shadergraph::{ShaderGraphError, shader_graph};
    let small = doubling_definitions(4);
    let graph = shader_graph(&small, small.find_path("result").expect("result")).expect("small enough");
    assert_eq!(graph.nodes.len(), 8);
    let doc = doubling_definitions(21);
    let started = std::time::Instant::now();
    match shader_graph(&doc, doc.find_path("result").expect("result")) {
        Err(ShaderGraphError::TooLarge(top)) => assert!(top.starts_with("NG_l"), "{top}"),
        other => panic!("{:?}", other.map(|g| g.nodes.len())),
    }
    assert!(started.elapsed().as_secs() < 30, "refused promptly");
}

#[test]
fn definitions_that_double_at_each_level_are_refused_by_flattening() {
    // The same 42 elements: flattening would make 2^20 leaf nodes. It stops
    // at the flattener's element budget with an error naming the node.
    use mtlx::edit::{FlattenError, Flattener, flatten_all_nodes};
    let mut small = doubling_definitions(4);
    let summary = flatten_all_nodes(&mut small).expect("small enough");
    assert_eq!(summary.nodes_flattened, 1 + 2 + 4, "every level expanded");
    let mut doc = doubling_definitions(21);
    match flatten_all_nodes(&mut doc) {
        Err(FlattenError::TooLarge { limit, .. }) => assert!(limit > 1_000_000, "the default budget: {limit}"),
        other => panic!("{other:?}"),
    }
    // A budget of one's own is kept to.
    let mut doc = doubling_definitions(8);
    match Flattener::with_element_limit(200).flatten_all_nodes(&mut doc) {
        Err(FlattenError::TooLarge { limit: 200, node }) => assert!(!node.is_empty()),
        other => panic!("{other:?}"),
    }
    let mut doc = doubling_definitions(8);
    assert!(flatten_all_nodes(&mut doc).is_ok(), "128 leaves are well within the default budget");
}
