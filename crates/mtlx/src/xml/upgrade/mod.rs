//! Version upgrades: documents older than 1.39 are brought up to 1.39 on
//! reading, each step as MaterialX 1.39.5's `Document::upgradeVersion`
//! does it, so that the upgraded document writes back byte for byte as
//! MaterialX writes it.
//!
//! The steps are chained from the document's version: 1.22 → 1.23 → ... →
//! 1.26 → 1.34 → 1.35 → 1.36 (`early`), 1.37 (`to_1_37`), 1.38
//! (`to_1_38`) and 1.39 (`to_1_39`). A version no step starts from (1.30,
//! say, or one that does not parse) is left as it is, as MaterialX leaves it;
//! so is a document at 1.39 or later, or without a version (MaterialX takes a
//! missing version to be the current one).
//!
//! Included files are upgraded first, each from its own version and over its
//! own elements only (`scope::Scope`), nested includes before the files
//! that include them; then the document's own upgrade runs over everything,
//! as MaterialX upgrades each included document before importing it and then
//! upgrades the whole. The upgrade uses the document alone: it runs before
//! any data library is attached, as in MaterialX.
//!
//! Invariants kept: element ids of untouched elements stay valid; edits go
//! through the model's edit API; nothing here panics on any input (an edit
//! the model refuses, where MaterialX would throw, is skipped).

mod early;
mod query;
mod scope;
mod to_1_37;
mod to_1_38;
mod to_1_39;

use crate::document::{Document, ElementId, ElementKind};
use scope::Scope;

/// One upgrade step: the minor version it starts from, the one it reaches,
/// and the edit.
type Step = (i32, i32, fn(&mut Document, Scope));

/// The version documents are brought to.
const CURRENT: (i32, i32) = (1, 39);

/// Upgrades `doc` in place to 1.39 if it is older: its included files each
/// from their own version, then the document from its version.
pub fn upgrade_document(doc: &mut Document) {
    for (directive, version) in included_files(doc) {
        if let Some(version) = version {
            upgrade_scope(doc, Scope::included(directive), version_numbers(&version));
        }
    }
    let Some(version) = doc.version() else { return };
    let from = version_numbers(version);
    if upgrade_scope(doc, Scope::document(), from) {
        let _ = doc.set_attribute(ElementId::ROOT, "version", &format!("{}.{}", CURRENT.0, CURRENT.1));
        // A MaterialX document holds `version` as its first attribute (it is
        // set when the document is made, before any attribute is read).
        let _ = doc.move_attribute(ElementId::ROOT, "version", 0);
    }
}

/// Runs the steps from version `from` over `scope`; returns whether the
/// chain reached 1.39 (MaterialX sets the new version only then).
fn upgrade_scope(doc: &mut Document, scope: Scope, from: (i32, i32)) -> bool {
    if from >= CURRENT {
        return false;
    }
    let (major, mut minor) = from;
    if major != 1 {
        return false;
    }
    // In order, each starting where the one before ends, as MaterialX
    // chains them.
    let steps: [Step; 10] = [
        (22, 23, early::to_1_23),
        (23, 24, early::to_1_24),
        (24, 25, early::to_1_25),
        (25, 26, early::to_1_26),
        (26, 34, early::to_1_34),
        (34, 35, early::to_1_35),
        (35, 36, early::to_1_36),
        (36, 37, to_1_37::upgrade),
        (37, 38, to_1_38::upgrade),
        (38, 39, to_1_39::upgrade),
    ];
    for (step_from, step_to, step) in steps {
        if minor == step_from {
            step(doc, scope);
            minor = step_to;
        }
    }
    (major, minor) == CURRENT
}

/// Every include directive with the version written in its file, nested
/// includes before the directives that brought them in.
fn included_files(doc: &Document) -> Vec<(ElementId, Option<String>)> {
    // A document read from one file has no include directives to look for.
    if doc.files().len() <= 1 {
        return Vec::new();
    }
    let directives: Vec<ElementId> = doc.children_of_kind(ElementId::ROOT, ElementKind::Include).collect();
    if directives.is_empty() {
        return Vec::new();
    }
    // The file of each directive: that of the first element it brought in.
    let mut files = Vec::with_capacity(directives.len());
    for &directive in &directives {
        let version = doc
            .children_with_trivia(ElementId::ROOT)
            .find(|&c| c != directive && doc.included_by(c) == Some(directive))
            .and_then(|c| doc.origin(c))
            .and_then(|o| doc.file(o.file).version().map(str::to_owned));
        let mut depth = 0usize;
        let mut through = doc.included_by(directive);
        while let Some(d) = through {
            depth += 1;
            through = doc.included_by(d);
        }
        files.push((depth, directive, version));
    }
    // Deepest first; stable, so files at one depth keep document order.
    files.sort_by_key(|f| std::cmp::Reverse(f.0));
    files.into_iter().map(|(_, d, v)| (d, v)).collect()
}

/// A version string as MaterialX's `getVersionIntegers` reads it:
/// `major.minor` (empty parts skipped), or `major` alone; each part read as
/// `std::stoi` does (leading blanks, a sign, digits, anything after
/// ignored); anything else is 0.0.
fn version_numbers(version: &str) -> (i32, i32) {
    let parts: Vec<&str> = version.split('.').filter(|p| !p.is_empty()).collect();
    let parsed = match parts.as_slice() {
        [major, minor] => stoi(major).zip(stoi(minor)),
        [major] => stoi(major).map(|m| (m, 0)),
        _ => None,
    };
    parsed.unwrap_or((0, 0))
}

/// C++'s `std::stoi`: `None` where it would throw.
pub(super) fn stoi(text: &str) -> Option<i32> {
    let text = text.trim_start_matches([' ', '\t', '\n', '\r', '\x0b', '\x0c']);
    let (sign, rest) = match text.as_bytes().first() {
        Some(b'-') => (-1i64, &text[1..]),
        Some(b'+') => (1, &text[1..]),
        _ => (1, text),
    };
    let digits = rest.bytes().take_while(u8::is_ascii_digit).count();
    if digits == 0 {
        return None;
    }
    let magnitude: i64 = rest[..digits].parse().ok()?;
    i32::try_from(sign * magnitude).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn versions_parse_as_materialx_reads_them() {
        assert_eq!(version_numbers("1.38"), (1, 38));
        assert_eq!(version_numbers("1"), (1, 0));
        assert_eq!(version_numbers("1..37"), (1, 37));
        assert_eq!(version_numbers(" 1.36abc"), (1, 36));
        assert_eq!(version_numbers("1.38.1"), (0, 0));
        assert_eq!(version_numbers("abc"), (0, 0));
        assert_eq!(version_numbers(""), (0, 0));
        assert_eq!(version_numbers("1.99999999999"), (0, 0));
        assert_eq!(stoi("-3x"), Some(-3));
    }
}
