//! Collections and backdrops: a `collection` reference names a collection
//! ("Invalid collection string"), `includecollection` chains do not loop
//! ("Cycle in collection include chain"), and a backdrop `contains` only
//! elements of its scope ("Invalid element in contains string").

use super::Checker;
use crate::ElementRef;
use crate::diagnostic::Code;
use crate::document::{ElementId, ElementKind};

/// Elements that refer to geometry through a `collection` attribute
/// (MaterialX's GeomElement subclasses and the assignments of looks).
fn takes_collection(kind: ElementKind) -> bool {
    matches!(
        kind,
        ElementKind::GeomInfo
            | ElementKind::MaterialAssign
            | ElementKind::PropertyAssign
            | ElementKind::PropertySetAssign
            | ElementKind::VariantAssign
            | ElementKind::Visibility
    )
}

pub(super) fn check_collection_reference(c: &mut Checker<'_>, id: ElementId) {
    let doc = c.doc;
    if !takes_collection(doc.kind(id)) {
        return;
    }
    let Some(name) = doc.attribute(id, "collection").filter(|n| !n.is_empty()) else { return };
    if c.defs.resolve_top_level(ElementRef::local(id), name, ElementKind::Collection).is_none() {
        c.report_at(
            Code::NoSuchCollection,
            id,
            "collection",
            format!("'{}' refers to collection '{name}', which does not exist", doc.name(id)),
        );
    }
}

pub(super) fn check_backdrop(c: &mut Checker<'_>, backdrop: ElementId) {
    let doc = c.doc;
    let Some(contains) = doc.attribute(backdrop, "contains").filter(|n| !n.is_empty()) else { return };
    let scope = doc.parent(backdrop).unwrap_or(doc.root());
    for name in contains.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        let found =
            doc.child(scope, name).is_some_and(|e| matches!(doc.kind(e), ElementKind::Node | ElementKind::NodeGraph));
        if !found {
            c.report_at(
                Code::InvalidBackdropContains,
                backdrop,
                "contains",
                format!(
                    "the backdrop '{}' contains '{name}', which is no node or nodegraph of its scope",
                    doc.name(backdrop)
                ),
            );
        }
    }
}

/// `collections`: every collection, in document order.
pub(super) fn check_collection_cycles(c: &mut Checker<'_>, collections: &[ElementId]) {
    let doc = c.doc;
    if collections.is_empty() {
        return;
    }
    let includes = |e: ElementId| -> Vec<ElementId> {
        doc.attribute(e, "includecollection")
            .unwrap_or("")
            .split(',')
            .map(str::trim)
            .filter(|n| !n.is_empty())
            .filter_map(|n| doc.child_of_kind(doc.root(), n, ElementKind::Collection))
            .collect()
    };
    const UNSEEN: u8 = 0;
    const ON_PATH: u8 = 1;
    const DONE: u8 = 2;
    let mut state = vec![UNSEEN; doc.arena_len()];
    for &start in collections {
        if state[start.index()] != UNSEEN {
            continue;
        }
        // Iterative depth-first search: (collection, its includes, next).
        let mut stack: Vec<(ElementId, Vec<ElementId>, usize)> = vec![(start, includes(start), 0)];
        state[start.index()] = ON_PATH;
        while let Some((e, next, i)) = stack.last_mut() {
            if *i < next.len() {
                let w = next[*i];
                *i += 1;
                match state[w.index()] {
                    UNSEEN => {
                        state[w.index()] = ON_PATH;
                        let inc = includes(w);
                        stack.push((w, inc, 0));
                    }
                    ON_PATH => {
                        // `w` is on the path from the search's start, so it
                        // comes first in document order among the cycle's.
                        let closing = *e;
                        let message = if closing == w {
                            format!("the collection '{}' includes itself", doc.name(w))
                        } else {
                            format!("the collection '{}' includes itself through '{}'", doc.name(w), doc.name(closing))
                        };
                        let d = c
                            .diagnostic(Code::CollectionCycle, w, message)
                            .at_attribute(doc, "includecollection")
                            .with_label(doc, closing, "includes it back");
                        c.push(d);
                    }
                    _ => {}
                }
                continue;
            }
            state[e.index()] = DONE;
            stack.pop();
        }
    }
}
