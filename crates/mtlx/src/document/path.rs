//! Name paths: `graph/node/input`, from the document down, as MaterialX's
//! `Element::getNamePath` prints them (the document itself is never part of one).

use super::{Document, ElementId};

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
}
