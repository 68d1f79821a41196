//! Names and document structure: valid names (the specification's
//! `[A-Za-z_][A-Za-z0-9_]*`), unique sibling names, no nested documents,
//! no document-scope inputs, a supported version, no document-scope node
//! or compound nodegraph named like a data library element.
//!
//! MaterialX 1.39.5's `isValidName` also accepts `:` and a leading digit;
//! here `:` is an error (a namespace qualifies references, never a name) and
//! a leading digit a warning. MaterialX drops the second of two siblings
//! with the same name on reading; the model keeps both and this reports it.

use super::Checker;
use crate::diagnostic::Code;
use crate::document::{ElementId, ElementKind, parse_version};

/// The version MaterialX 1.39.5 writes and reads.
const CURRENT: (u32, u32) = (1, 39);

pub(super) fn check_document(c: &mut Checker<'_>) {
    let doc = c.doc;
    let root = doc.root();
    let Some(version) = doc.version() else { return };
    match parse_version(version) {
        None | Some((0, _)) => c.report_at(
            Code::UnsupportedVersion,
            root,
            "version",
            format!("the document version '{version}' is not a MaterialX version"),
        ),
        Some(v) if v > CURRENT => c.report_at(
            Code::FutureVersion,
            root,
            "version",
            format!("the document version {version} is newer than {}.{}, the newest this reads", CURRENT.0, CURRENT.1),
        ),
        Some(_) => {}
    }
}

/// The first character of `name` that names may not hold.
fn invalid_char(name: &str) -> Option<char> {
    // Most names are valid ASCII: checked as bytes, without decoding characters.
    if name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_') {
        return None;
    }
    name.chars().find(|&ch| !(ch.is_ascii_alphanumeric() || ch == '_'))
}

pub(super) fn check_element(c: &mut Checker<'_>, id: ElementId) {
    let doc = c.doc;
    let name = doc.name(id);
    if name.is_empty() {
        c.report(Code::InvalidName, id, format!("the <{}> element has an empty name", doc.category(id)));
    } else if let Some(bad) = invalid_char(name) {
        c.report(Code::InvalidName, id, format!("the name '{name}' holds {}, which names may not", describe_char(bad)));
    } else if name.starts_with(|ch: char| ch.is_ascii_digit()) {
        c.report(Code::NameLeadingDigit, id, format!("the name '{name}' starts with a digit"));
    }
    if doc.is_duplicate(id) {
        let parent = doc.parent(id).unwrap_or(doc.root());
        let mut d = c.diagnostic(
            Code::DuplicateName,
            id,
            format!("{} has two children named '{name}' (MaterialX keeps only the first)", c.describe(parent)),
        );
        if let Some(first) = doc.child(parent, name) {
            d = d.with_label(doc, first, "the first one");
        }
        c.push(d);
    }
    if doc.category(id) == "materialx" {
        c.report(
            Code::NestedDocument,
            id,
            "a <materialx> element inside the document (MaterialX ignores it and everything in it)",
        );
    }
    if doc.parent(id) == Some(doc.root()) && !name.is_empty() {
        // MaterialX looks a document-scope name up in the data library
        // first: a connection to a node named `material` (a typedef) finds
        // the typedef and fails ("Invalid port connection"). Functional
        // graphs are never named by a connection, and library files brought
        // in by an include repeat the library's names by design.
        let named_by_connections = match doc.kind(id) {
            ElementKind::Node => true,
            ElementKind::NodeGraph => !doc.has_attribute(id, "nodedef"),
            _ => false,
        };
        if named_by_connections
            && doc.included_by(id).is_none()
            && let Some(library) = doc.library()
            && let Some(other) = library.child(library.root(), name)
        {
            c.report(
                Code::LibraryNameTaken,
                id,
                format!(
                    "'{name}' is also the name of the data library's <{}>: MaterialX resolves a connection to \
                     '{name}' to that element, not to this {}",
                    library.category(other),
                    doc.category(id)
                ),
            );
        }
    }
    if doc.kind(id) == ElementKind::Input && doc.parent(id) == Some(doc.root()) {
        c.report(
            Code::DocumentInput,
            id,
            format!("the <input> '{name}' is at document scope; only nodegraphs have interface inputs"),
        );
    }
}

fn describe_char(ch: char) -> String {
    match ch {
        ' ' => "a space".to_owned(),
        '\t' => "a tab".to_owned(),
        _ => format!("'{ch}'"),
    }
}
