//! `inherit`: the target exists and is of the same category (MaterialX's
//! "Invalid element inheritance"), and no chain comes back to itself ("Cycle
//! in element inheritance chain").
//!
//! Each element inherits from at most one other, so the chains form a
//! functional graph; one walk with three colours finds every cycle in
//! linear time. A chain that leaves the document for the data library is
//! not followed (the library is not validated here).

use super::Checker;
use crate::ElementRef;
use crate::diagnostic::Code;
use crate::document::ElementId;

/// `elements`: those with a non-empty `inherit`, in document order.
pub(super) fn check(c: &mut Checker<'_>, elements: &[ElementId]) {
    let doc = c.doc;
    if elements.is_empty() {
        return;
    }
    // The element each one inherits from, in the document, by arena index.
    let mut next: Vec<Option<ElementId>> = vec![None; doc.arena_len()];
    let mut any = false;
    for &id in elements {
        let Some(name) = doc.attribute(id, "inherit").filter(|n| !n.is_empty()) else { continue };
        any = true;
        match c.defs.resolve_top_level(ElementRef::local(id), name, doc.kind(id)) {
            Some(target) if doc.category(id) == target.element(doc).category() => {
                if !target.in_library {
                    next[id.index()] = Some(target.id);
                }
            }
            Some(target) => c.report_at(
                Code::InvalidInheritance,
                id,
                "inherit",
                format!(
                    "'{}' inherits from '{name}', a <{}>, not a <{}>",
                    doc.name(id),
                    target.element(doc).category(),
                    doc.category(id)
                ),
            ),
            None => c.report_at(
                Code::InvalidInheritance,
                id,
                "inherit",
                format!("'{}' inherits from '{name}', which does not exist", doc.name(id)),
            ),
        }
    }
    if !any {
        return;
    }
    const UNSEEN: u8 = 0;
    const ON_PATH: u8 = 1;
    const DONE: u8 = 2;
    let mut state = vec![UNSEEN; doc.arena_len()];
    let mut path = Vec::new();
    for &start in elements {
        if next[start.index()].is_none() || state[start.index()] != UNSEEN {
            continue;
        }
        path.clear();
        let mut cur = Some(start);
        while let Some(e) = cur {
            match state[e.index()] {
                UNSEEN => {
                    state[e.index()] = ON_PATH;
                    path.push(e);
                    cur = next[e.index()];
                }
                ON_PATH => {
                    let from = path.iter().position(|&p| p == e).unwrap_or(0);
                    report_cycle(c, &path[from..]);
                    break;
                }
                _ => break,
            }
        }
        for &p in &path {
            state[p.index()] = DONE;
        }
    }
}

fn report_cycle(c: &mut Checker<'_>, cycle: &[ElementId]) {
    let doc = c.doc;
    let Some(&first) = cycle.iter().min_by_key(|&&e| c.position(e)) else { return };
    let at = cycle.iter().position(|&e| e == first).unwrap_or(0);
    let mut names: Vec<&str> = cycle[at..].iter().chain(&cycle[..at]).map(|&e| doc.name(e)).collect();
    names.push(doc.name(first));
    let mut d = c
        .diagnostic(
            Code::InheritanceCycle,
            first,
            format!("'{}' inherits from itself: {}", doc.name(first), names.join(" -> ")),
        )
        .at_attribute(doc, "inherit");
    for &e in cycle.iter().filter(|&&e| e != first) {
        d = d.with_label(doc, e, "on the chain");
    }
    c.push(d);
}
