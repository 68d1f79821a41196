//! Every `value` and `default` attribute of the corpus documents and the
//! standard library files, read in its type: mtlx must accept what MaterialX
//! 1.39.5 accepts, reject what it rejects, print it as MaterialX prints it,
//! and read its own printing back to the same value.
//!
//! MaterialX's answers come from its Python bindings
//! (`support/materialx_values.py`); without them, only mtlx's own checks run
//! (after a loud note), except under `CI`, where their absence is a failure.
//!
//! Known departures, not counted as disagreements:
//! - `color3array`, `color4array` and `vector{2,3,4}array`: MaterialX keeps
//!   the text as it is; mtlx reads the components (and prints them with
//!   `", "`), so only acceptance is compared.

use crate::support;
use mtlx::types::{StandardType, TypeRegistry};
use mtlx::{Document, ReadOptions};
use std::path::{Path, PathBuf};

struct Sample {
    file: PathBuf,
    /// (element path, type, text) of each value.
    values: Vec<(String, String, String)>,
    registry: TypeRegistry,
}

fn element_path(doc: &Document, id: mtlx::ElementId) -> String {
    let mut parts = Vec::new();
    let mut at = Some(id);
    while let Some(e) = at {
        if e == doc.root() {
            break;
        }
        parts.push(doc.name(e).to_owned());
        at = doc.parent(e);
    }
    parts.reverse();
    parts.join("/")
}

fn sample(file: &Path, doc: &Document) -> Sample {
    let mut values = Vec::new();
    for id in doc.all_elements() {
        for attr in ["value", "default"] {
            if let Some(text) = doc.attribute(id, attr) {
                let ty = doc.attribute(id, "type").unwrap_or_default();
                values.push((format!("{}@{attr}", element_path(doc, id)), ty.to_owned(), text.to_owned()));
            }
        }
    }
    Sample { file: file.to_owned(), values, registry: TypeRegistry::new(doc) }
}

fn samples() -> Vec<Sample> {
    let Some(libraries) = support::corpus_libraries() else { return Vec::new() };
    let mut out = Vec::new();
    for file in mtlx::library::library_files(&libraries).expect("library files list") {
        let doc = mtlx::read_file(&file, &ReadOptions::default()).expect("a library file reads");
        out.push(sample(&file, &doc));
    }
    for file in support::corpus_documents() {
        // Documents that do not read are another module's concern.
        let Ok(mut doc) = mtlx::read_file(&file, &ReadOptions::default()) else { continue };
        doc.set_library(support::standard_library());
        out.push(sample(&file, &doc));
    }
    out
}

/// MaterialX's canonical strings for every sample's values, or `None` when
/// its Python bindings are not installed (a failure under `CI`).
fn materialx_answers(samples: &[Sample]) -> Option<Vec<Vec<serde_json::Value>>> {
    if !support::materialx::available("values are not compared with MaterialX") {
        return None;
    }
    let request: Vec<_> = samples
        .iter()
        .map(|s| {
            serde_json::json!({
                "file": s.file,
                "values": s.values.iter().map(|(_, t, v)| [t, v]).collect::<Vec<_>>(),
            })
        })
        .collect();
    let answer = support::materialx::run_script("materialx_values.py", serde_json::Value::from(request));
    Some(serde_json::from_value(answer).expect("one list of answers per file"))
}

fn kept_as_text_by_materialx(ty: &str) -> bool {
    StandardType::from_name(ty).is_some_and(|t| t.is_array() && t.component_count() > 1)
}

#[test]
fn corpus_values_read_and_print_as_materialx() {
    let samples = samples();
    if samples.is_empty() {
        return;
    }
    let answers = materialx_answers(&samples);
    let (mut total, mut compared, mut departures) = (0usize, 0usize, 0usize);
    let mut failures = Vec::new();
    for (index, s) in samples.iter().enumerate() {
        let file = support::short(&s.file);
        for (i, (path, ty, text)) in s.values.iter().enumerate() {
            total += 1;
            let ours = s.registry.parse_value(ty, text);
            if let Ok(value) = &ours {
                let again = s.registry.parse_value(ty, &value.to_string());
                if again.as_ref() != Ok(value) {
                    failures.push(format!("{file} {path} ({ty} {text:?}): printed {value} reads as {again:?}"));
                }
            }
            // Without MaterialX, whether a value is to be accepted is not
            // known: the corpus holds defaults MaterialX rejects too
            // (`"Nworld"` for a vector3, `""` for a float).
            let Some(answers) = &answers else { continue };
            let theirs = answers[index][i].as_str();
            compared += 1;
            if kept_as_text_by_materialx(ty) {
                departures += 1;
                if let Err(e) = &ours {
                    failures.push(format!("{file} {path}: MaterialX keeps {text:?} as text, mtlx rejects it: {e}"));
                }
                continue;
            }
            let ours = ours.as_ref().ok().map(|v| v.to_materialx_string());
            if ours.as_deref() != theirs {
                failures
                    .push(format!("{file} {path} ({ty} {text:?}): mtlx {ours:?}, MaterialX {:?}", answers[index][i]));
            }
        }
    }
    eprintln!(
        "values: {total} in {} files, {compared} compared with MaterialX, {departures} of types MaterialX keeps as text",
        samples.len()
    );
    assert!(total > 5000, "the corpus holds thousands of values, found {total}");
    assert!(failures.is_empty(), "{} disagreements:\n{}", failures.len(), failures.join("\n"));
}

/// A small deterministic generator, so that failures reproduce.
struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Texts for every type MaterialX has a value class for: numbers printed in
/// several ways, and short strings over the characters that matter to the
/// readers.
fn generated_texts() -> Vec<(String, String)> {
    const TYPES: [&str; 15] = [
        "boolean",
        "integer",
        "float",
        "color3",
        "color4",
        "vector2",
        "vector3",
        "vector4",
        "matrix33",
        "integerarray",
        "booleanarray",
        "floatarray",
        "stringarray",
        "pair_t",
        "labelled_t",
    ];
    const ALPHABET: &[u8] = b"0123456789.,;e+- E\tx{}";
    let mut rng = XorShift(0x9e37_79b9_7f4a_7c15);
    let mut out = Vec::new();
    let float = |rng: &mut XorShift| -> String {
        let x = f32::from_bits(rng.next() as u32);
        let x = if x.is_finite() { x } else { 1.5 };
        match rng.below(4) {
            0 => format!("{x}"),
            1 => format!("{x:e}"),
            2 => format!("{:.9}", x),
            _ => format!("{}", (rng.below(2_000_001) as f64 - 1e6) / 10f64.powi(rng.below(8) as i32)),
        }
    };
    for _ in 0..4000 {
        let ty = TYPES[rng.below(TYPES.len())];
        let text = match (ty, rng.below(3)) {
            // Well-formed struct values only: MaterialX crashes on members
            // that do not read.
            ("pair_t", _) => format!("{{{};{}}}", float(&mut rng), float(&mut rng)),
            ("labelled_t", _) => format!("{{{{{};{}}};{}}}", float(&mut rng), float(&mut rng), float(&mut rng)),
            (_, 0) => {
                let n = rng.below(18);
                let bytes: Vec<u8> = (0..n).map(|_| ALPHABET[rng.below(ALPHABET.len() - 2)]).collect();
                String::from_utf8(bytes).unwrap()
            }
            ("boolean" | "booleanarray", _) => {
                let n = 1 + rng.below(3);
                let items: Vec<_> = (0..n).map(|_| ["true", "false", " true", "True"][rng.below(4)]).collect();
                items.join([",", ", ", ",,"][rng.below(3)])
            }
            _ => {
                let n = 1 + rng.below(5);
                let items: Vec<_> = (0..n).map(|_| float(&mut rng)).collect();
                items.join([",", ", ", " ", " , "][rng.below(4)])
            }
        };
        out.push((ty.to_owned(), text));
    }
    out
}

#[test]
fn generated_values_read_and_print_as_materialx() {
    let Some(_) = support::corpus() else { return };
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("structs.mtlx");
    std::fs::write(&file, super::STRUCTS).unwrap();
    let doc = mtlx::read_file(&file, &ReadOptions::default()).unwrap();
    let texts = generated_texts();
    let s = Sample {
        file: file.clone(),
        values: texts.into_iter().map(|(t, v)| (String::new(), t, v)).collect(),
        registry: TypeRegistry::new(&doc),
    };
    let Some(answers) = materialx_answers(std::slice::from_ref(&s)) else { return };
    let mut failures = Vec::new();
    let mut accepted = 0;
    for (i, (_, ty, text)) in s.values.iter().enumerate() {
        let ours = s.registry.parse_value(ty, text).ok().map(|v| v.to_materialx_string());
        accepted += usize::from(ours.is_some());
        let theirs = answers[0][i].as_str();
        if ours.as_deref() != theirs {
            failures.push(format!("{ty} {text:?}: mtlx {ours:?}, MaterialX {:?}", answers[0][i]));
        }
    }
    eprintln!("generated values: {} compared with MaterialX, {accepted} accepted", s.values.len());
    assert!(failures.is_empty(), "{} disagreements:\n{}", failures.len(), failures.join("\n"));
}
