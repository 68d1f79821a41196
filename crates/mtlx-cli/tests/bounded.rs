//! `mtlx validate` on hostile documents, written here into a temporary
//! folder: every one answers with the contract's exit status and no panic,
//! in text and in JSON; text output stays small however many diagnostics
//! there are and however long the line they are on (a window of the line,
//! at most `--max-diagnostics` per file, then a count of the rest by code),
//! and JSON holds every diagnostic. How fast and in how much memory is
//! measured by `bench/hostile.py` on a release build, not here.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Output;

use super::{mtlx, stderr};

/// Text output of a file with a thousand diagnostics or a million stays
/// under this.
const TEXT_BOUND: usize = 64 << 10;

fn arg(path: &Path) -> &str {
    path.to_str().expect("temporary paths are UTF-8")
}

fn write(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).expect("temporary file written");
    path
}

/// `mtlx validate` with an empty data library (the documents define what
/// they use): the output does not depend on what is installed.
fn validate(dir: &Path, extra: &[&str], file: &Path) -> Output {
    let library = dir.join("empty-library");
    std::fs::create_dir_all(&library).expect("library folder");
    let mut args = vec!["validate", "--library", arg(&library)];
    args.extend(extra);
    args.push(arg(file));
    mtlx(&args)
}

fn json(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

fn no_panic(out: &Output) {
    assert!(!stderr(out).contains("panicked"), "{}", stderr(out));
}

/// A document whose node `a`, of a category the document defines with one
/// input `in`, has `count` inputs `in0`, `in1`... that its definition does
/// not declare; its elements separated by `separator`. With `invalid_last`,
/// the last input's value is no float (one more diagnostic, of another code).
fn wide_node(count: usize, separator: &str, invalid_last: bool) -> String {
    let mut text = String::with_capacity(count * 48 + 300);
    text.push_str(r#"<materialx version="1.39">"#);
    text.push_str(separator);
    text.push_str(r#"<nodedef name="ND_wide" node="wide"><input name="in" type="float" value="0" /><output name="out" type="float" /></nodedef>"#);
    text.push_str(separator);
    text.push_str(r#"<wide name="a" type="float">"#);
    for i in 0..count {
        text.push_str(separator);
        let value = if invalid_last && i + 1 == count { "one" } else { "1" };
        text.push_str(&format!(r#"<input name="in{i}" type="float" value="{value}" />"#));
    }
    text.push_str(separator);
    text.push_str("</wide></materialx>\n");
    text
}

/// The rendered source lines of text output: those after a line number and
/// a bar.
fn source_lines(text: &str) -> Vec<&str> {
    text.lines()
        .filter_map(|l| l.split_once(" │ ").filter(|(n, _)| n.trim().parse::<u32>().is_ok()).map(|(_, s)| s))
        .collect()
}

#[test]
fn hostile_documents_that_do_not_read_exit_2_in_text_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    let mut laughs = String::from("<?xml version=\"1.0\"?>\n<!DOCTYPE materialx [\n  <!ENTITY lol0 \"lol\">\n");
    for i in 1..10 {
        laughs.push_str(&format!("  <!ENTITY lol{i} \"{}\">\n", format!("&lol{};", i - 1).repeat(10)));
    }
    laughs.push_str(
        "]>\n<materialx version=\"1.39\">\n  <constant name=\"c\" type=\"string\" value=\"&lol9;\" />\n</materialx>\n",
    );
    let depth = 200_000;
    let deep = format!(
        "<materialx version=\"1.39\">{}{}</materialx>\n",
        "<nodegraph name=\"g\">".repeat(depth),
        "</nodegraph>".repeat(depth)
    );
    // Bytes of a fixed pseudo-random sequence, not UTF-8 for long.
    let mut state = 19u32;
    let garbage: Vec<u8> = (0..1 << 20)
        .map(|_| {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (state >> 24) as u8
        })
        .collect();
    let huge_reference = format!(
        "<materialx version=\"1.39\">\n  <constant name=\"c\" type=\"string\" value=\"&{};\" />\n</materialx>\n",
        "x".repeat(50 << 20)
    );
    let include =
        |href: &str| format!("<materialx version=\"1.39\">\n  <xi:include href=\"{href}\" />\n</materialx>\n");
    write(dir, "cycle_b.mtlx", include("cycle_a.mtlx"));
    write(dir, "outside.mtlx", "<materialx version=\"1.39\" />\n");
    std::fs::create_dir_all(dir.join("tree")).unwrap();
    let outside = format!("../../{}/outside.mtlx", dir.file_name().unwrap().to_str().unwrap());
    let cases = [
        ("billion laughs", write(dir, "laughs.mtlx", laughs), "&lol9;"),
        ("deep nesting", write(dir, "deep.mtlx", deep), "nested more than 256 deep"),
        ("garbage", write(dir, "garbage.mtlx", garbage), ""),
        ("empty", write(dir, "empty.mtlx", ""), ""),
        (
            "unclosed",
            write(dir, "unclosed.mtlx", "<materialx version=\"1.39\">\n  <add name=\"a\">\n</materialx>\n"),
            "",
        ),
        ("include cycle", write(dir, "cycle_a.mtlx", include("cycle_b.mtlx")), "cycle_b.mtlx"),
        ("include escape", write(dir, "tree/escape.mtlx", include(&outside)), "outside.mtlx"),
        ("absolute include", write(dir, "tree/absolute.mtlx", include("/etc/passwd")), "/etc/passwd"),
        // The error quotes the reference: cut, in text and JSON.
        ("a 50 MB entity reference", write(dir, "entity.mtlx", &huge_reference), "bytes cut"),
    ];
    for (what, file, says) in &cases {
        let text = validate(dir, &[], file);
        no_panic(&text);
        assert_eq!(text.status.code(), Some(2), "{what}: {}", stderr(&text));
        assert!(stderr(&text).contains("error[MTLX-E000]"), "{what}: {}", stderr(&text));
        assert!(stderr(&text).contains(says), "{what} says {says:?}: {}", stderr(&text));
        assert!(stderr(&text).len() < 4096, "{what}: {} bytes", stderr(&text).len());

        let out = validate(dir, &["--format", "json"], file);
        no_panic(&out);
        assert_eq!(out.status.code(), Some(2), "{what}: {}", stderr(&out));
        let report = json(&out);
        assert_eq!(report[0]["ok"], false, "{what}");
        let diagnostics = report[0]["diagnostics"].as_array().unwrap();
        assert_eq!(diagnostics.len(), 1, "{what}");
        assert_eq!(diagnostics[0]["code"], "MTLX-E000", "{what}");
        assert!(diagnostics[0]["message"].as_str().unwrap().contains(says), "{what}: {}", diagnostics[0]);
    }
}

#[test]
fn a_50_mb_value_is_shown_as_a_window_of_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    let before = r#"<materialx version="1.39"><nodedef name="ND_c" node="c"><input name="value" type="float" value=""#;
    let value = "x".repeat(50 << 20);
    let file = write(
        dir,
        "huge.mtlx",
        format!("{before}{value}\" /><output name=\"out\" type=\"float\" /></nodedef></materialx>\n"),
    );
    let out = validate(dir, &[], &file);
    no_panic(&out);
    assert_eq!(out.status.code(), Some(1), "{}", &stderr(&out)[..stderr(&out).len().min(4096)]);
    let text = stderr(&out);
    assert!(text.len() < 8192, "{} bytes of text", text.len());
    // Where the value starts, on line 1.
    let column = before.len() + 1;
    assert!(text.contains(&format!("huge.mtlx:1:{column}")), "{text}");
    let lines = source_lines(&text);
    assert_eq!(lines.len(), 1, "{text}");
    let shown = lines[0];
    assert!(shown.starts_with('…') && shown.ends_with('…'), "cut at both ends: {shown}");
    assert!(shown.contains(r#"type="float" value="xxx"#), "{shown}");
    assert!(shown.chars().count() < 160, "{shown}");
    // The caret starts under the value's first character.
    let carets = text.lines().find(|l| l.contains('^')).expect("a caret line");
    let offset = |line: &str, at: usize| line[..at].chars().count();
    let value_at = offset(shown, shown.find("xxx").unwrap());
    let shown_at = text.lines().find(|l| l.ends_with(shown)).map(|l| offset(l, l.len() - shown.len())).unwrap();
    let caret_at = offset(carets, carets.find('^').unwrap());
    assert_eq!(caret_at, shown_at + value_at, "{text}");

    let out = validate(dir, &["--format", "json"], &file);
    no_panic(&out);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.len() < 8192, "{} bytes of JSON", out.stdout.len());
    let report = json(&out);
    let d = &report[0]["diagnostics"][0];
    assert_eq!(d["code"], "MTLX-E401");
    assert_eq!((d["line"].as_u64(), d["column"].as_u64()), (Some(1), Some(column as u64)));
    let message = d["message"].as_str().unwrap();
    assert!(message.contains("bytes cut") && message.ends_with("is not a number"), "{message}");
}

/// Text output of 300 000 diagnostics: the first 100, and a count of the rest.
fn assert_first_hundred_and_a_count(text: &str, name: &str) {
    assert!(text.len() < TEXT_BOUND, "{} bytes of text", text.len());
    assert_eq!(text.matches("error[MTLX-E203]").count(), 100, "{text}");
    assert!(text.contains("input 'in99', which its definition ND_wide does not declare"), "{text}");
    assert!(!text.contains("'in100'"), "{text}");
    let more = format!(
        "{name}: 299900 more diagnostics not shown (MTLX-E203: 299899, MTLX-E401: 1); --max-diagnostics 0 shows all"
    );
    assert!(text.contains(&more), "{text}");
    assert!(text.trim_end().ends_with(&format!("{name}: invalid, 300000 errors")), "{text}");
    assert!(source_lines(text).iter().all(|l| l.chars().count() < 160), "{text}");
}

/// JSON of 300 000 diagnostics: every one, in document order, each at its input.
fn assert_every_one(out: &Output, document: &str) {
    let report = json(out);
    let diagnostics = report[0]["diagnostics"].as_array().unwrap();
    assert_eq!(diagnostics.len(), 300_000);
    let last = &diagnostics[299_998];
    assert_eq!((&last["code"], &last["element"]), (&"MTLX-E203".into(), &"a/in299998".into()));
    assert_eq!(diagnostics[299_999]["code"], "MTLX-E401");
    let start = document.find(r#"<input name="in299998""#).unwrap();
    let line_start = document[..start].rfind('\n').map_or(0, |i| i + 1);
    let line = document[..start].matches('\n').count() + 1;
    assert_eq!(last["line"].as_u64(), Some(line as u64));
    assert_eq!(last["column"].as_u64(), Some((start - line_start + 1) as u64));
}

#[test]
fn three_hundred_thousand_inputs_on_one_line_are_counted_not_all_shown() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    let document = wide_node(299_999, "", true);
    let file = write(dir, "one_line.mtlx", &document);
    let out = validate(dir, &[], &file);
    no_panic(&out);
    assert_eq!(out.status.code(), Some(1));
    let text = stderr(&out);
    assert_first_hundred_and_a_count(&text, arg(&file));
    assert!(source_lines(&text).iter().all(|l| l.starts_with('…') && l.ends_with('…')), "{text}");

    let out = validate(dir, &["--format", "json"], &file);
    no_panic(&out);
    assert_eq!(out.status.code(), Some(1));
    assert_every_one(&out, &document);
}

#[test]
fn three_hundred_thousand_inputs_on_many_lines_are_counted_not_all_shown() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    let document = wide_node(299_999, "\n", true);
    let file = write(dir, "many_lines.mtlx", &document);
    let out = validate(dir, &[], &file);
    no_panic(&out);
    assert_eq!(out.status.code(), Some(1));
    let text = stderr(&out);
    assert_first_hundred_and_a_count(&text, arg(&file));
    assert!(text.contains(r#"<input name="in7" type="float" value="1" />"#), "short lines whole: {text}");

    let out = validate(dir, &["--format", "json"], &file);
    no_panic(&out);
    assert_eq!(out.status.code(), Some(1));
    assert_every_one(&out, &document);
}

#[test]
fn max_diagnostics_sets_how_many_are_shown_and_0_shows_all() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    let file = write(dir, "thousand.mtlx", wide_node(999, "\n", true));
    let name = arg(&file);

    let all = stderr(&validate(dir, &["--max-diagnostics", "0"], &file));
    assert_eq!(all.matches("error[MTLX-E203]").count(), 999, "{all}");
    assert_eq!(all.matches("error[MTLX-E401]").count(), 1, "{all}");
    assert!(!all.contains("not shown"), "{all}");

    let ten = validate(dir, &["--max-diagnostics", "10"], &file);
    assert_eq!(ten.status.code(), Some(1));
    let ten = stderr(&ten);
    assert_eq!(ten.matches("error[").count(), 10, "{ten}");
    let more = format!(
        "{name}: 990 more diagnostics not shown (MTLX-E203: 989, MTLX-E401: 1); --max-diagnostics 0 shows all\n{name}: invalid, 1000 errors\n"
    );
    assert!(ten.ends_with(&more), "{ten}");

    let one = stderr(&validate(dir, &["--max-diagnostics", "999"], &file));
    assert!(one.contains(&format!("{name}: 1 more diagnostic not shown (MTLX-E401: 1)")), "{one}");

    // Exactly as many as the limit: nothing more to count.
    let exact = stderr(&validate(dir, &["--max-diagnostics", "1000"], &file));
    assert_eq!(exact, all);

    // JSON holds every one whatever the limit.
    let out = validate(dir, &["--format", "json", "--max-diagnostics", "10"], &file);
    assert_eq!(json(&out)[0]["diagnostics"].as_array().unwrap().len(), 1000);
}

#[test]
fn a_long_line_is_cut_around_the_column_with_an_ellipsis() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    // One line: a run of nodes, one with a dangling connection, more nodes. The line is long; the window shows 40
    // characters before the span and 30 after it.
    let padding =
        |from: usize| (from..from + 20).map(|i| format!(r#"<wide name="k{i}" type="float" />"#)).collect::<String>();
    let left = format!(
        r#"<materialx version="1.39"><nodedef name="ND_wide" node="wide"><input name="in" type="float" value="0" /><output name="out" type="float" /></nodedef>{}<wide name="a" type="float"><input name="in" type="float" nodename=""#,
        padding(0)
    );
    let right = format!(r#"" /></wide>{}</materialx>"#, padding(20));
    let file = write(dir, "long.mtlx", format!("{left}missing{right}\n"));
    let out = validate(dir, &[], &file);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let text = stderr(&out);
    let column = left.chars().count() + 1;
    assert!(text.contains(&format!("long.mtlx:1:{column}")), "{text}");
    let before: String = left.chars().skip(left.chars().count() - 40).collect();
    let after: String = right.chars().take(30).collect();
    let expected_line = format!("1 │ …{before}missing{after}…");
    let caret_line = format!("  │ {}^^^^^^^ a/in", " ".repeat(41));
    assert!(text.lines().any(|l| l == expected_line), "{expected_line}\nin\n{text}");
    assert!(text.lines().any(|l| l == caret_line), "{caret_line}\nin\n{text}");
}

#[test]
fn labels_far_apart_on_one_long_line_each_get_a_window() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    // A cycle through a graph's interface, on one line: the diagnostic
    // points at the interface input and labels the two other members.
    let comment = format!("<!-- {} -->", "p".repeat(300));
    let document = format!(
        r#"<materialx version="1.39"><nodedef name="ND_wide" node="wide"><input name="in" type="float" value="0" /><output name="out" type="float" /></nodedef><nodegraph name="g"><input name="feedback" type="float" nodegraph="g" output="out" />{comment}<wide name="a" type="float"><input name="in" type="float" interfacename="feedback" /></wide>{comment}<output name="out" type="float" nodename="a" /></nodegraph></materialx>"#
    );
    let file = write(dir, "cycle.mtlx", format!("{document}\n"));
    let out = validate(dir, &[], &file);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let text = stderr(&out);
    let column = |what: &str| document.find(what).unwrap() + 1;
    for at in [r#"<input name="feedback""#, r#"<wide name="a""#, r#"<output name="out" type="float" nodename"#] {
        assert!(text.contains(&format!("cycle.mtlx:1:{}", column(at))), "{at} in\n{text}");
    }
    assert_eq!(text.matches("on the cycle").count(), 2, "{text}");
    let lines = source_lines(&text);
    assert_eq!(lines.len(), 3, "{text}");
    assert!(lines.iter().all(|l| l.starts_with('…') && l.chars().count() < 160), "{text}");
    assert!(lines.iter().filter(|l| l.ends_with('…')).count() == 2, "the last ends the line: {text}");
}

#[test]
fn many_files_are_reported_in_the_order_given() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    let nodedef = |value: &str| {
        format!(
            "<materialx version=\"1.39\">\n  <nodedef name=\"ND_c\" node=\"c\"><input name=\"in\" type=\"float\" value=\"{value}\" /><output name=\"out\" type=\"float\" /></nodedef>\n</materialx>\n"
        )
    };
    let (valid, invalid) = (nodedef("1"), nodedef("one"));
    // Some large, so that files finish out of order on several threads.
    let files: Vec<PathBuf> = (0..40)
        .map(|i| match i % 4 {
            0 => write(dir, &format!("f{i:02}.mtlx"), &invalid),
            1 => write(dir, &format!("f{i:02}.mtlx"), wide_node(20_000, "\n", false)),
            2 => write(dir, &format!("f{i:02}.mtlx"), "<materialx"),
            _ => write(dir, &format!("f{i:02}.mtlx"), &valid),
        })
        .collect();
    let names: Vec<&str> = files.iter().map(|f| arg(f)).collect();
    let library = dir.join("empty-library");
    std::fs::create_dir_all(&library).unwrap();
    let mut args = vec!["validate", "--format", "json", "--library", arg(&library)];
    args.extend(&names);
    let out = mtlx(&args);
    assert_eq!(out.status.code(), Some(2), "unreadable files make it 2");
    let report = json(&out);
    let entries = report.as_array().unwrap();
    assert_eq!(entries.len(), 40);
    for (i, entry) in entries.iter().enumerate() {
        assert_eq!(entry["file"], names[i]);
        assert_eq!(entry["ok"], i % 4 == 3, "{}", names[i]);
        let count = entry["diagnostics"].as_array().unwrap().len();
        assert_eq!(count, [1, 20_000, 1, 0][i % 4], "{}", names[i]);
    }

    args[2] = "text";
    let text = stderr(&mtlx(&args));
    let verdicts: Vec<&str> = text
        .lines()
        .filter(|l| names.iter().any(|n| l.starts_with(&format!("{n}: "))) && !l.contains("not shown"))
        .collect();
    let expected: Vec<String> = names
        .iter()
        .enumerate()
        .filter(|(i, _)| i % 4 != 2)
        .map(|(i, n)| {
            format!(
                "{n}: {}",
                if i % 4 == 3 {
                    "ok"
                } else if i % 4 == 1 {
                    "invalid, 20000 errors"
                } else {
                    "invalid, 1 error"
                }
            )
        })
        .collect();
    assert_eq!(verdicts, expected);
    assert!(text.len() < 40 * TEXT_BOUND / 4, "{} bytes", text.len());
}
