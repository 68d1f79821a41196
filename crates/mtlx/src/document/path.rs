//! Name paths: `graph/node/input`, from the document down, as MaterialX's
//! `Element::getNamePath` prints them (the document itself is never part of one).

use super::{Document, ElementId, ElementKind};

impl Document {
    /// The name path of an element (`""` for the document).
    pub fn path(&self, id: ElementId) -> String {
        let mut names = Vec::new();
        let mut cur = Some(id);
        while let Some(c) = cur {
            if c == ElementId::ROOT {
                break;
            }
            names.push(self.name(c));
            cur = self.parent(c);
        }
        let mut out = String::with_capacity(names.iter().map(|n| n.len() + 1).sum());
        for (i, n) in names.iter().rev().enumerate() {
            if i > 0 {
                out.push('/');
            }
            out.push_str(n);
        }
        out
    }

    /// The element at name path `path` (`graph/node/input`); the empty path
    /// is the document. A leading `/` is allowed.
    pub fn find_path(&self, path: &str) -> Option<ElementId> {
        let mut cur = ElementId::ROOT;
        for part in path.trim_start_matches('/').split('/') {
            if part.is_empty() {
                continue;
            }
            cur = self.child(cur, part)?;
        }
        Some(cur)
    }
}

impl Document {
    /// The element at `path` that a user named (on a command line, in a
    /// script), if it is of one of `kinds` (any element when `kinds` is
    /// empty); the document itself (`""`) is never one. A nodegraph may
    /// also be named alone, without its path, when `kinds` admits one: the
    /// first nodegraph of that name at any depth.
    ///
    /// The errors say what was looked for, as every front end shows them:
    /// `no node 'x' in the document`, `'x' is an output, not a node`.
    pub fn lookup(&self, path: &str, kinds: &[ElementKind]) -> Result<ElementId, LookupError> {
        let by_name = || {
            (kinds.contains(&ElementKind::NodeGraph) && !path.contains('/'))
                .then(|| self.nodegraphs().find(|g| g.name() == path).map(|g| g.id()))
                .flatten()
        };
        let what = || kinds_name(kinds);
        match self.find_path(path).filter(|&e| e != ElementId::ROOT).or_else(by_name) {
            Some(e) if kinds.is_empty() || kinds.contains(&self.kind(e)) => Ok(e),
            Some(e) => Err(LookupError::WrongKind {
                path: path.to_owned(),
                category: self.category(e).to_owned(),
                what: what(),
            }),
            None => Err(LookupError::NotFound { path: path.to_owned(), what: what() }),
        }
    }
}

/// Why [`Document::lookup`] found no element to answer with.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum LookupError {
    /// No element has the path (or it is the document's own, `""`).
    #[error("no {what} '{path}' in the document")]
    NotFound {
        /// The path looked up.
        path: String,
        /// What was looked for: `node`, `output or node`, `element`...
        what: String,
    },
    /// The element at the path is of another kind.
    #[error("'{path}' is {} {category}, not {} {what}", article(category), article(what))]
    WrongKind {
        /// The path looked up.
        path: String,
        /// The category of the element found there.
        category: String,
        /// What was looked for.
        what: String,
    },
}

fn article(word: &str) -> &'static str {
    if word.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" }
}

/// How a message names the kinds looked for: `node`, `output or node`,
/// `port` for an input or an output, `element` for any.
fn kinds_name(kinds: &[ElementKind]) -> String {
    let mut sorted = kinds.to_vec();
    sorted.sort_by_key(|k| format!("{k:?}"));
    match sorted.as_slice() {
        [] => "element".to_owned(),
        [ElementKind::Input, ElementKind::Output] => "port".to_owned(),
        _ => kinds.iter().map(|k| format!("{k:?}").to_lowercase()).collect::<Vec<_>>().join(" or "),
    }
}

#[cfg(test)]
mod tests {
    use crate::document::edit::Position;
    use crate::{Document, ElementId};

    #[test]
    fn paths_round_trip() {
        let mut doc = Document::new();
        let g = doc.add_element(ElementId::ROOT, "nodegraph", "my_nodegraph", Position::Last).unwrap();
        let inner = doc.add_element(g, "nodegraph", "nodegraph1", Position::Last).unwrap();
        let n = doc.add_element(inner, "add", "node2", Position::Last).unwrap();
        assert_eq!(doc.path(n), "my_nodegraph/nodegraph1/node2");
        assert_eq!(doc.find_path("my_nodegraph/nodegraph1/node2"), Some(n));
        assert_eq!(doc.find_path("/my_nodegraph"), Some(g));
        assert_eq!(doc.find_path(""), Some(ElementId::ROOT));
        assert_eq!(doc.find_path("my_nodegraph/missing"), None);
        assert_eq!(doc.path(ElementId::ROOT), "");
    }

    #[test]
    fn lookups_name_what_they_looked_for() {
        use crate::ElementKind::{Input, Node, NodeGraph, Output};
        let mut doc = Document::new();
        let g = doc.add_element(ElementId::ROOT, "nodegraph", "outer", Position::Last).unwrap();
        let inner = doc.add_element(g, "nodegraph", "inner", Position::Last).unwrap();
        let n = doc.add_element(inner, "add", "sum", Position::Last).unwrap();
        let o = doc.add_element(inner, "output", "out", Position::Last).unwrap();
        assert_eq!(doc.lookup("outer/inner/sum", &[Node]), Ok(n));
        assert_eq!(doc.lookup("outer/inner/out", &[]), Ok(o));
        // A nodegraph may be named alone; nothing else may.
        assert_eq!(doc.lookup("inner", &[NodeGraph]), Ok(inner));
        assert!(doc.lookup("sum", &[Node]).is_err());
        let message = |path, kinds: &[crate::ElementKind]| doc.lookup(path, kinds).unwrap_err().to_string();
        assert_eq!(message("nonesuch", &[Node]), "no node 'nonesuch' in the document");
        assert_eq!(message("", &[]), "no element '' in the document");
        assert_eq!(message("outer/inner/out", &[Node]), "'outer/inner/out' is an output, not a node");
        assert_eq!(
            message("outer/inner/sum", &[Output, NodeGraph]),
            "'outer/inner/sum' is an add, not an output or nodegraph"
        );
        assert_eq!(message("outer", &[Output, Input]), "'outer' is a nodegraph, not a port");
    }
}
