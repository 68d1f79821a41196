//! Includes as MaterialX reads them: a file reached twice (a diamond, two
//! spellings) is read once; an include may reach what lies inside the
//! document's folder, a search-path folder or an include root, and nothing
//! else unless allowed; cycles are errors naming the chain.
//!
//! The element lists expected are MaterialX 1.39.5's for the same fixtures
//! (`traverseTree` after `readFromXmlFile`), which also validates both.

use crate::support;
use mtlx::{
    Document, ElementId, ElementKind, ReadError, ReadOptions, WriteOptions, read_file, read_str, validate, write_string,
};
use std::path::{Path, PathBuf};

fn fixture(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/includes").join(relative)
}

fn read(relative: &str, options: &ReadOptions) -> Result<Document, ReadError> {
    read_file(fixture(relative), options)
}

fn read_ok(relative: &str) -> Document {
    read(relative, &ReadOptions::default()).unwrap_or_else(|e| panic!("{relative}: {e}"))
}

/// Every element's path, in document order, as MaterialX's `traverseTree`
/// lists them.
fn paths(doc: &Document) -> Vec<String> {
    doc.all_elements().map(|e| doc.path(e)).collect()
}

/// The names of the files a document was read from, in reading order.
fn file_names(doc: &Document) -> Vec<String> {
    doc.files().iter().map(|f| f.path().file_name().unwrap_or_default().to_string_lossy().into_owned()).collect()
}

/// The include directives of the document's own file, in document order.
fn directives(doc: &Document) -> Vec<ElementId> {
    doc.children_of_kind(ElementId::ROOT, ElementKind::Include).filter(|&d| doc.included_by(d).is_none()).collect()
}

/// The top-level elements brought in through `directive`, directly or
/// through the directives it brought.
fn brought_by(doc: &Document, directive: ElementId) -> Vec<String> {
    doc.children_with_trivia(ElementId::ROOT)
        .filter(|&c| c != directive && !doc.kind(c).is_trivia())
        .filter(|&c| std::iter::successors(doc.included_by(c), |&d| doc.included_by(d)).any(|d| d == directive))
        .map(|c| doc.name(c).to_owned())
        .collect()
}

/// The reason an include was refused.
fn refusal(relative: &str, options: &ReadOptions) -> String {
    match read(relative, options) {
        Ok(_) => panic!("{relative}: read, though its include reaches outside"),
        Err(e) => e.to_string(),
    }
}

fn assert_no_errors(doc: &Document, what: &str) {
    let mut doc = doc.clone();
    doc.set_library(support::standard_library());
    let errors: Vec<String> =
        validate(&doc).iter().filter(|d| d.is_error()).map(|d| format!("{}: {}", d.code, d.message)).collect();
    assert!(errors.is_empty(), "{what}: {errors:?}");
}

#[test]
fn a_diamond_reads_the_shared_file_once() {
    let doc = read_ok("diamond/a.mtlx");
    assert_eq!(
        paths(&doc),
        [
            "ND_halve_float",
            "ND_halve_float/in",
            "ND_halve_float/out",
            "NG_halve_float",
            "NG_halve_float/m",
            "NG_halve_float/m/in1",
            "NG_halve_float/m/in2",
            "NG_halve_float/out",
            "shared",
            "shared/in",
            "from_b",
            "from_b/in1",
            "from_b/in2",
            "from_c",
            "from_c/in1",
            "from_c/in2",
            "out",
            "sum",
            "sum/in1",
            "sum/in2",
        ],
        "MaterialX's elements"
    );
    assert_eq!(file_names(&doc), ["a.mtlx", "b.mtlx", "d.mtlx", "c.mtlx"], "d.mtlx is read once");
    let duplicates: Vec<ElementId> = doc.all_elements().filter(|&e| doc.is_duplicate(e)).collect();
    assert!(duplicates.is_empty(), "no element is there twice: {duplicates:?}");
    assert_no_errors(&doc, "diamond");
    // The first path to d.mtlx brings its elements; the second, kept as
    // written, brings nothing.
    let [through_b, through_c] = directives(&doc)[..] else { panic!("two directives in a.mtlx") };
    assert_eq!(brought_by(&doc, through_b), ["ND_halve_float", "NG_halve_float", "shared", "from_b"]);
    assert_eq!(brought_by(&doc, through_c), ["from_c"]);
    let shared = doc.find_path("shared").unwrap();
    let (file, _) = doc.location(shared).unwrap();
    assert!(file.ends_with("diamond/d.mtlx"), "{}", file.display());
}

#[test]
fn one_file_spelled_two_ways_is_read_once() {
    // `d.mtlx`, `./sub/../d.mtlx`, and `../d.mtlx` from `sub/user.mtlx`.
    let doc = read_ok("spellings/main.mtlx");
    assert_eq!(paths(&doc), ["shared", "shared/value", "user", "user/in1", "user/in2", "out"], "MaterialX's elements");
    assert_eq!(file_names(&doc), ["main.mtlx", "d.mtlx", "user.mtlx"]);
    assert_no_errors(&doc, "two spellings");
    let [plain, roundabout, user] = directives(&doc)[..] else { panic!("three directives in main.mtlx") };
    assert_eq!(brought_by(&doc, plain), ["shared"]);
    assert!(brought_by(&doc, roundabout).is_empty());
    assert_eq!(brought_by(&doc, user), ["user"]);
}

#[test]
fn a_file_read_once_writes_back_every_directive_as_written() {
    for (relative, shared) in
        [("diamond/a.mtlx", "<halve name=\"shared\""), ("spellings/main.mtlx", "<constant name=\"shared\"")]
    {
        let doc = read_ok(relative);
        let text = std::fs::read_to_string(fixture(relative)).unwrap();
        assert_eq!(write_string(&doc, &WriteOptions::default()), text, "{relative}");
        // Inlined, the shared file's elements are there once, and read
        // back as they were.
        let inlined = write_string(&doc, &WriteOptions::default().with_inline_includes(true));
        assert_eq!(inlined.matches(shared).count(), 1, "{relative}: {inlined}");
        let reread = read_str(&inlined, fixture(relative).with_file_name("inlined.mtlx"), &ReadOptions::default())
            .unwrap_or_else(|e| panic!("{relative}: {e}"));
        assert_eq!(paths(&reread), paths(&doc), "{relative}");
    }
}

#[test]
fn both_readers_read_a_file_once() {
    for relative in ["diamond/a.mtlx", "spellings/main.mtlx"] {
        let path = fixture(relative);
        let bytes = std::fs::read(&path).unwrap();
        let quick = mtlx::internals::read_bytes_quick_xml(bytes, &path, &ReadOptions::default())
            .unwrap_or_else(|e| panic!("{relative}: {e}"));
        assert_eq!(paths(&quick), paths(&read_ok(relative)), "{relative}");
    }
}

#[test]
fn an_include_may_climb_back_into_the_documents_folder() {
    // tree/folder1/x.mtlx includes `../folder2/y.mtlx`: inside tree/.
    let doc = read_ok("tree/main.mtlx");
    assert_eq!(paths(&doc), ["from_y", "from_y/value", "from_x", "from_x/in1", "from_x/in2", "out"]);
    let from_y = doc.find_path("from_y").unwrap();
    assert!(doc.location(from_y).unwrap().0.ends_with("folder1/../folder2/y.mtlx"), "named as reached");
    // Read on its own, x.mtlx is the document: folder2 is outside its folder.
    let message = refusal("tree/folder1/x.mtlx", &ReadOptions::default());
    assert!(message.contains("'../folder2/y.mtlx' reaches outside"), "{message}");
    assert!(message.contains("folder1/x.mtlx:3:3"), "at the directive: {message}");
}

#[test]
fn an_include_climbing_above_the_document_is_refused_unless_allowed() {
    let message = refusal("tree/climb.mtlx", &ReadOptions::default());
    assert!(message.contains("'../../outside/z.mtlx' reaches outside"), "{message}");
    assert!(message.contains("escape.mtlx:3:3"), "at the nested directive: {message}");
    assert!(message.contains("--allow-outside-includes"), "says how to allow it: {message}");
    let allowed = ReadOptions::default().with_allow_outside_includes(true);
    let doc = read("tree/climb.mtlx", &allowed).unwrap_or_else(|e| panic!("{e}"));
    assert!(doc.find_path("from_z").is_some());
    // An include root lets it in too.
    let rooted = ReadOptions::default().with_include_roots(vec![fixture("outside")]);
    let doc = read("tree/climb.mtlx", &rooted).unwrap_or_else(|e| panic!("{e}"));
    assert!(doc.find_path("from_z").is_some());
    // A root beside the file's folder is not its folder's parent.
    let beside = ReadOptions::default().with_include_roots(vec![fixture("outsid")]);
    refusal("tree/climb.mtlx", &beside);
}

#[test]
fn an_absolute_include_is_read_only_inside_the_allowed_folders() {
    let document = fixture("tree/absolute.mtlx");
    let including = |target: &Path| {
        let href = target.canonicalize().unwrap();
        assert!(href.is_absolute());
        format!("<materialx version=\"1.39\">\n  <xi:include href=\"{}\" />\n</materialx>\n", href.display())
    };
    let inside = including(&fixture("tree/folder2/y.mtlx"));
    let doc = read_str(&inside, &document, &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert!(doc.find_path("from_y").is_some(), "inside the document's folder");
    let elsewhere = including(&fixture("outside/z.mtlx"));
    let message = read_str(&elsewhere, &document, &ReadOptions::default()).map(|_| ()).unwrap_err().to_string();
    assert!(message.contains("outside/z.mtlx' reaches outside"), "{message}");
    let allowed = ReadOptions::default().with_allow_outside_includes(true);
    assert!(read_str(&elsewhere, &document, &allowed).unwrap().find_path("from_z").is_some());
}

#[test]
fn an_include_is_refused_before_a_file_outside_is_looked_for() {
    // Whether a file exists outside is not for a document to learn: a
    // missing file outside is refused as outside, not reported missing.
    let text = "<materialx version=\"1.39\">\n  <xi:include href=\"../../no_such_file.mtlx\" />\n</materialx>\n";
    let message = read_str(text, fixture("tree/probe.mtlx"), &ReadOptions::default()).map(|_| ()).unwrap_err();
    assert!(message.to_string().contains("reaches outside"), "{message}");
}

#[test]
fn an_include_may_reach_the_search_path_folders() {
    // searched/main.mtlx includes `defs/lib.mtlx`, found in searchroot/,
    // which includes `../common.mtlx`: inside searchroot/.
    let message = refusal("searched/main.mtlx", &ReadOptions::default());
    assert!(message.contains("'defs/lib.mtlx' not found"), "{message}");
    let options = ReadOptions::default().with_search_path(vec![fixture("searchroot")]);
    let doc = read("searched/main.mtlx", &options).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(paths(&doc), ["from_common", "from_common/value", "from_lib", "from_lib/in1", "from_lib/in2", "out"]);
    // Searched from its own folder, lib.mtlx's include leaves it.
    let narrow = ReadOptions::default().with_search_path(vec![fixture("searchroot/defs")]);
    let text = "<materialx version=\"1.39\">\n  <xi:include href=\"lib.mtlx\" />\n</materialx>\n";
    let message = read_str(text, fixture("searched/narrow.mtlx"), &narrow).map(|_| ()).unwrap_err().to_string();
    assert!(message.contains("'../common.mtlx' reaches outside"), "{message}");
}

#[test]
fn a_cycle_is_reported_however_its_files_are_spelled() {
    // a.mtlx -> b.mtlx -> ./c.mtlx -> ../cycle/a.mtlx
    match read("cycle/a.mtlx", &ReadOptions::default()) {
        Err(ReadError::IncludeCycle { chain }) => {
            let names: Vec<String> =
                chain.iter().map(|p| p.file_name().unwrap_or_default().to_string_lossy().into_owned()).collect();
            assert_eq!(names, ["a.mtlx", "b.mtlx", "c.mtlx", "a.mtlx"]);
        }
        Err(other) => panic!("expected a cycle, got {other}"),
        Ok(_) => panic!("a cycle read"),
    }
}
