//! The two read paths (the fast scanner and quick-xml) build the same
//! document: on every corpus file and fixture, and on generated and mutated
//! documents, where the fast path may only decline or agree.

use crate::support;
use mtlx::internals::{read_bytes_fast, read_bytes_quick_xml};
use mtlx::{Document, ReadOptions, WriteOptions, write_string};
use proptest::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

/// Everything a read document holds, as text: every element in tree order
/// (trivia included) with its kind, category, name, content, flags, origin
/// and attributes (in order, with values and spans), the files, and the
/// document written back both ways.
pub(crate) fn dump(doc: &Document) -> String {
    let mut out = String::new();
    writeln!(out, "arena {}", doc.arena_len()).unwrap();
    for file in doc.files() {
        writeln!(out, "file {} {:?} {}", file.path().display(), file.version(), file.text().len()).unwrap();
    }
    let mut stack = vec![(doc.root(), 0usize)];
    while let Some((id, depth)) = stack.pop() {
        writeln!(
            out,
            "{:depth$}{id:?} {:?} <{}> name={:?} content={:?} dup={} origin={:?} included_by={:?} parent={:?}",
            "",
            doc.kind(id),
            doc.category(id),
            doc.name(id),
            doc.content(id),
            doc.is_duplicate(id),
            doc.origin(id).map(|o| (o.file.index(), o.span.range())),
            doc.included_by(id),
            doc.parent(id),
        )
        .unwrap();
        for (k, v) in doc.attributes(id) {
            let span = doc.attribute_origin(id, k).map(|o| (o.file.index(), o.span.range()));
            writeln!(out, "{:depth$}  @{k}={v:?} {span:?}", "").unwrap();
        }
        let children: Vec<_> = doc.children_with_trivia(id).collect();
        for &c in children.iter().rev() {
            stack.push((c, depth + 1));
        }
    }
    out.push_str(&write_string(doc, &WriteOptions::default()));
    out.push_str(&write_string(doc, &WriteOptions::default().with_inline_includes(true)));
    out
}

pub(crate) fn options() -> ReadOptions {
    ReadOptions::default().with_allow_outside_includes(true)
}

/// Reads `bytes` both ways. `Some(true)` when the fast path read it (and
/// agreed), `Some(false)` when it declined; panics when they disagree.
fn compare(bytes: &[u8], path: &Path) -> bool {
    let quick = read_bytes_quick_xml(bytes.to_vec(), path, &options());
    let fast = read_bytes_fast(bytes.to_vec(), path, &options());
    match (&quick, &fast) {
        (Ok(q), Some(f)) => {
            let (q, f) = (dump(q), dump(f));
            if q != f {
                let line = q.lines().zip(f.lines()).position(|(a, b)| a != b).unwrap_or(0);
                panic!(
                    "{}: the read paths differ at line {line} of the dump:\nquick-xml: {}\nfast:      {}",
                    path.display(),
                    q.lines().nth(line).unwrap_or(""),
                    f.lines().nth(line).unwrap_or("")
                );
            }
            true
        }
        (Err(e), Some(_)) => panic!("{}: quick-xml refuses ({e}) what the fast path reads", path.display()),
        (_, None) => false,
    }
}

#[test]
fn both_paths_read_every_corpus_file_alike() {
    let Some(corpus) = support::corpus() else { return };
    let files = support::corpus::mtlx_files(&corpus.join("materialx-1.39.5"));
    assert!(files.len() > 200, "{} corpus files", files.len());
    let mut declined = Vec::new();
    for file in &files {
        let bytes = std::fs::read(file).unwrap();
        if !compare(&bytes, file) {
            declined.push(file.display().to_string());
        }
    }
    // Every corpus file is in the subset the fast path reads; one that is
    // not (and is readable) would be read, slowly, by quick-xml.
    let unreadable: Vec<_> = declined
        .iter()
        .filter(|f| read_bytes_quick_xml(std::fs::read(f).unwrap(), Path::new(f), &options()).is_ok())
        .collect();
    assert!(unreadable.is_empty(), "the fast path declines readable corpus files: {unreadable:#?}");
}

#[test]
fn both_paths_read_every_fixture_alike() {
    let files = support::corpus::mtlx_files(&support::repo_root().join("crates"));
    assert!(files.len() > 50, "{} fixtures", files.len());
    let mut read = 0;
    for file in &files {
        let bytes = std::fs::read(file).unwrap();
        if compare(&bytes, file) {
            read += 1;
        }
    }
    // Malformed fixtures are declined; the well-formed ones are read fast.
    assert!(read * 2 > files.len(), "the fast path read {read} of {} fixtures", files.len());
}

#[test]
fn the_fast_path_declines_what_it_does_not_read_and_errors_keep_their_place() {
    let path = Path::new("fixture.mtlx");
    let good = "<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n  <image name=\"i\" type=\"color3\">\n    <input name=\"file\" type=\"filename\" value=\"grid.&lt;UDIM&gt;.png\" />\n  </image>\n</materialx>\n";
    assert!(compare(good.as_bytes(), path));
    let declined = [
        "<!DOCTYPE materialx>\n<materialx version=\"1.39\"/>",
        "<materialx version=\"1.39\"><![CDATA[text]]></materialx>",
        "<materialx version=\"1.39\"><?target x?></materialx>",
        "<materialx version=\"1.39\">a &amp; b</materialx>",
        "<materialx version = \"1.39\"/>",
    ];
    for text in declined {
        assert!(!compare(text.as_bytes(), path), "{text}");
        assert!(mtlx::read_str(text, path, &options()).is_ok(), "{text}");
    }
    // After a byte-order mark, names and values still come from the right
    // place in the file.
    let bom = "\u{feff}<materialx version=\"1.39\">\n  <constant name=\"c\" type=\"float\">\n    <input name=\"value\" type=\"float\" value=\"0.5\" />\n  </constant>\n</materialx>\n";
    assert!(compare(bom.as_bytes(), path));
    let doc = mtlx::read_str(bom, path, &options()).unwrap();
    let c = doc.child(doc.root(), "c").unwrap();
    let input = doc.child(c, "value").unwrap();
    assert_eq!((doc.name(c), doc.attribute(c, "type")), ("c", Some("float")));
    assert_eq!(doc.attribute(input, "value"), Some("0.5"));
    let origin = doc.attribute_origin(input, "value").unwrap();
    assert_eq!(&doc.file(origin.file).text()[origin.span.range()], b"0.5");
    // Errors come from quick-xml's path, with its line and column.
    let broken =
        "<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n  <image name=\"i\" type=\"color3\">\n</materialx>\n";
    assert!(!compare(broken.as_bytes(), path));
    let via_read = mtlx::read_str(broken, path, &options()).unwrap_err();
    let via_quick = read_bytes_quick_xml(broken.as_bytes().to_vec(), path, &options()).unwrap_err();
    assert_eq!(via_read.to_string(), via_quick.to_string());
    assert_eq!(via_read.line_col(), Some((4, 1)));
}

/// Pieces of MaterialX markup, mostly well-formed, some off the subset or
/// malformed.
fn piece() -> impl Strategy<Value = String> {
    let name = prop_oneof![
        8 => prop::sample::select(vec!["a", "in1", "x:y", "n_2", "input", "nodegraph", "materialx", "name"]),
        1 => prop::sample::select(vec!["é", "1a", ""]),
    ];
    let value = prop_oneof![
        8 => prop::sample::select(vec!["", "1.0", "grid.<UDIM>.png", "a&amp;b", "&#10;", "a\tb\r\nc", "'", ">", "<", "a--b"]),
        1 => prop::sample::select(vec!["&bad;", "&", "\""]),
    ];
    let attrs = prop::collection::vec((name.clone(), value.clone(), any::<bool>()), 0..4).prop_map(|attrs| {
        let mut s = String::new();
        for (k, v, single) in attrs {
            let q = if single { '\'' } else { '"' };
            write!(s, " {k}={q}{v}{q}").unwrap();
        }
        s
    });
    let space = prop::sample::select(vec!["", "\n", "\n\n", "  ", "\r\n", "\n\n\n    "]);
    prop_oneof![
        6 => (name.clone(), attrs.clone(), space.clone()).prop_map(|(tag, attrs, sp)| format!("<{tag}{attrs}/>{sp}")),
        3 => (name.clone(), attrs, space.clone(), space.clone())
            .prop_map(|(tag, attrs, a, b)| format!("<{tag}{attrs}>{a}<input name=\"x\"/>{b}</{tag}>")),
        2 => value.prop_map(|v| format!("<!--{v}-->")),
        2 => space.prop_map(str::to_owned),
        1 => name.prop_map(|tag| format!("</{tag}>")),
        1 => prop::sample::select(vec![
            "text", " a &amp; b ", "<![CDATA[x]]>", "<?pi?>", "<!DOCTYPE x>", "<", ">", "&lt;", "<!-->", "<!--->",
            "<!---->", "</ a>", "<a / >", "<a b = 'c'/>", "<a b=c/>", "<a b='c'd='e'/>",
        ])
        .prop_map(str::to_owned),
    ]
}

fn document() -> impl Strategy<Value = String> {
    (any::<bool>(), prop::collection::vec(piece(), 0..12)).prop_map(|(decl, pieces)| {
        let mut s = String::new();
        if decl {
            s.push_str("<?xml version=\"1.0\"?>\n");
        }
        s.push_str("<materialx version=\"1.39\">\n");
        for p in pieces {
            s.push_str(&p);
        }
        s.push_str("\n</materialx>\n");
        s
    })
}

/// A small well-formed document to mutate byte by byte.
const SEED: &str = "<?xml version=\"1.0\"?>\n<materialx version=\"1.38\" colorspace=\"lin_rec709\">\n  <!-- a comment -->\n\n  <nodegraph name=\"g\">\n    <image name=\"img\" type=\"color3\">\n      <input name=\"file\" type=\"filename\" value=\"grid.<UDIM>.png\" />\n    </image>\n    <output name=\"out\" type=\"color3\" nodename=\"img\" />\n  </nodegraph>\n  <standard_surface name='s' type='surfaceshader'>\n    <input name=\"base_color\" type=\"color3\" nodegraph=\"g\" output=\"out\" />\n  </standard_surface>\n</materialx>\n";

#[test]
fn generated_documents_exercise_both_outcomes() {
    // The property tests below mean something only if the generator makes
    // documents the fast path reads as well as ones it declines.
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let (mut read, mut declined) = (0, 0);
    for _ in 0..300 {
        let doc = document().new_tree(&mut runner).unwrap().current();
        if compare(doc.as_bytes(), Path::new("generated.mtlx")) {
            read += 1;
        } else {
            declined += 1;
        }
    }
    assert!(read >= 30 && declined >= 30, "read {read}, declined {declined}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn generated_documents_are_declined_or_read_alike(doc in document()) {
        compare(doc.as_bytes(), Path::new("generated.mtlx"));
    }

    #[test]
    fn mutated_documents_are_declined_or_read_alike(
        edits in prop::collection::vec((0..SEED.len(), 0u8..4, prop::sample::select(b"<>/=\"' \n\t&!-?abx;#".to_vec())), 1..4)
    ) {
        let mut bytes = SEED.as_bytes().to_vec();
        for (at, op, b) in edits {
            let at = at.min(bytes.len());
            match op {
                0 => bytes.insert(at, b),
                1 if at < bytes.len() => { bytes.remove(at); }
                2 if at < bytes.len() => bytes[at] = b,
                _ => bytes.truncate(at),
            }
        }
        compare(&bytes, Path::new("mutated.mtlx"));
    }
}

/// The fast path looks for NUL only where it can meet one; wherever a NUL
/// stands, it declines, and the error is quick-xml's path's, at the NUL.
#[test]
fn a_nul_anywhere_is_declined_and_reported_where_it_stands() {
    let path = Path::new("nul.mtlx");
    let good = "<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n  <!-- a comment -->\n  <constant name=\"c\" type=\"float\">\n    <input name=\"value\" type=\"float\" value=\"0.5\" />\n  </constant>\n</materialx>\n";
    assert!(compare(good.as_bytes(), path));
    // Every byte position but the very first: a NUL in the declaration, a
    // name, a key, between attributes, a value, a comment, indentation,
    // after the root.
    for at in 1..good.len() {
        let mut bytes = good.as_bytes().to_vec();
        bytes.insert(at, 0);
        assert!(read_bytes_fast(bytes.clone(), path, &options()).is_none(), "NUL at {at} read by the fast path");
        let err = mtlx::read_bytes(bytes, path, &options()).unwrap_err();
        assert!(err.to_string().contains("NUL"), "NUL at {at}: {err}");
    }
}

/// Siblings of one name are found as duplicates whatever names them: a
/// name written out, one the reader decodes, one MaterialX gives an
/// unnamed element, and elements an include brings into the scope.
#[test]
fn repeated_sibling_names_are_flagged_however_they_are_named() {
    let path = Path::new("dups.mtlx");
    let cases = [
        // Written out, first and later positions.
        (
            "<nodegraph name=\"g\"><add name=\"a\" type=\"float\"/><add name=\"b\" type=\"float\"/><add name=\"a\" type=\"float\"/></nodegraph>",
            1,
        ),
        // Decoded: `a&#98;` is `ab`.
        ("<nodegraph name=\"g\"><add name=\"ab\" type=\"float\"/><add name=\"a&#98;\" type=\"float\"/></nodegraph>", 1),
        ("<nodegraph name=\"g\"><add name=\"a&#98;\" type=\"float\"/><add name=\"ab\" type=\"float\"/></nodegraph>", 1),
        // Generated for an unnamed element, then written out.
        ("<nodegraph name=\"g\"><add type=\"float\"/><add name=\"add1\" type=\"float\"/></nodegraph>", 1),
        // Names longer than a word, alike but for the middle.
        (
            "<nodegraph name=\"g\"><add name=\"long_name_one_x_end_of_it\" type=\"float\"/><add name=\"long_name_one_y_end_of_it\" type=\"float\"/><add name=\"long_name_one_x_end_of_it\" type=\"float\"/></nodegraph>",
            1,
        ),
        // Past the first eight children.
        (
            "<nodegraph name=\"g\"><add name=\"n1\"/><add name=\"n2\"/><add name=\"n3\"/><add name=\"n4\"/><add name=\"n5\"/><add name=\"n6\"/><add name=\"n7\"/><add name=\"n8\"/><add name=\"n9\"/><add name=\"n3\"/><add name=\"n9\"/></nodegraph>",
            2,
        ),
    ];
    for (body, duplicates) in cases {
        let text = format!("<materialx version=\"1.39\">{body}</materialx>");
        let doc = mtlx::read_str(&text, path, &options()).unwrap();
        let g = doc.child(doc.root(), "g").unwrap();
        let flagged = doc.children(g).filter(|&c| doc.is_duplicate(c)).count();
        assert_eq!(flagged, duplicates, "{body}");
        compare(text.as_bytes(), path);
    }
}

/// Elements an include brings into a scope count as its children for the
/// names that follow.
#[test]
fn names_repeated_across_an_include_are_flagged() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("inc.mtlx"),
        "<materialx version=\"1.39\"><nodedef name=\"X\" node=\"x\"/><nodedef name=\"Y\" node=\"y\"/></materialx>",
    )
    .unwrap();
    let main = dir.path().join("main.mtlx");
    std::fs::write(
        &main,
        "<materialx version=\"1.39\"><nodedef name=\"X\" node=\"x\"/><xi:include href=\"inc.mtlx\"/><nodedef name=\"Y\" node=\"y\"/></materialx>",
    )
    .unwrap();
    let doc = mtlx::read_file(&main, &options()).unwrap();
    let flagged: Vec<bool> = doc.children(doc.root()).map(|c| doc.is_duplicate(c)).collect();
    // X, X (included), Y (included), the directive, Y.
    assert_eq!(flagged.iter().filter(|&&f| f).count(), 2, "{flagged:?}");
}
