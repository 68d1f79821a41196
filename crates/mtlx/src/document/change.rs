//! What an edit changes, as the document tells the tables derived from it.
//!
//! Every edit of a [`Document`] is described by one [`Change`], told twice
//! to each derived table that has been built: [`Phase::Before`] while the
//! document is still as it was (a table that must take something out does
//! it then, reading what is about to go), and [`Phase::After`] once the
//! edit is done (a table adds what is new, or decides it is stale). Each
//! table applies the change by its own rule, in its own module:
//!
//! - the name index ([`super::names`]) keeps itself right;
//! - the connection index ([`crate::connections`]) keeps itself right;
//! - the definition index ([`crate::definitions`]) says whether the change
//!   can alter what it records (it is then dropped, and rebuilt on its next
//!   use) or only its cache of candidate nodedefs;
//! - the type registry's library part ([`crate::types`]) says whether the
//!   change touches a typedef.
//!
//! The document itself knows none of these rules: it only describes what
//! it did. A data library attached to documents is never edited (it is
//! shared, see [`Document::set_library`]), so its tables are built once
//! and never told anything.

use super::{Document, ElementId};

/// One edit of a document, as its derived tables are told of it.
#[derive(Copy, Clone, Debug)]
pub(crate) enum Change<'a> {
    /// Attribute `name` of element `id` is set (added or changed) or
    /// removed, or moves among the element's attributes.
    Attribute {
        /// The element.
        id: ElementId,
        /// The attribute.
        name: &'a str,
    },
    /// Several attributes of element `id` change in one edit: those of
    /// `removed` are removed, then those of `set` set (a port rebound to a
    /// new feed).
    Rebound {
        /// The element.
        id: ElementId,
        /// The attributes removed.
        removed: &'a [&'a str],
        /// The attributes set, with their values.
        set: &'a [(&'a str, &'a str)],
    },
    /// Element `top` and its whole subtree are new: made, or copied, in
    /// place. Told after only: before, there is nothing to tell of.
    Added(ElementId),
    /// Element `top` and its whole subtree are removed.
    Removed(ElementId),
    /// Element `id` (with its subtree) moves from under `from` to under
    /// `to` (the same element when it only changes place among its
    /// siblings).
    Moved {
        /// The element.
        id: ElementId,
        /// Its parent before the move.
        from: ElementId,
        /// Its parent after the move.
        to: ElementId,
    },
    /// Element `id` takes another name.
    Renamed(ElementId),
    /// Element `id` takes another category, and it and its descendants
    /// possibly other kinds.
    Category(ElementId),
    /// The text of a comment or text element changes (no table reads it).
    Content,
    /// The data library is attached, replaced or detached.
    Library,
}

/// When a [`Change`] is told: see the [module docs](self).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum Phase {
    /// The document is still as it was.
    Before,
    /// The edit is done.
    After,
}

impl<'a> Change<'a> {
    /// The attributes the change sets or removes (none for a change that
    /// is not of attributes).
    pub(crate) fn attribute_names(&self) -> impl Iterator<Item = &'a str> + 'a {
        let (one, removed, set): (Option<&'a str>, &'a [&'a str], &'a [(&'a str, &'a str)]) = match *self {
            Change::Attribute { name, .. } => (Some(name), &[], &[]),
            Change::Rebound { removed, set, .. } => (None, removed, set),
            _ => (None, &[], &[]),
        };
        one.into_iter().chain(removed.iter().copied()).chain(set.iter().map(|&(k, _)| k))
    }
}

impl Document {
    /// Tells every derived table that has been built that `change` is about
    /// to happen.
    pub(crate) fn changing(&mut self, change: Change<'_>) {
        self.tell(Phase::Before, change);
    }

    /// Tells every derived table that has been built that `change` has
    /// happened, and counts the edit in the revision.
    pub(crate) fn changed(&mut self, change: Change<'_>) {
        self.revision += 1;
        self.tell(Phase::After, change);
    }

    /// Tells the name index alone, if it is built (the reader's elements
    /// are no edits, but an index built while includes are read must see
    /// them).
    #[inline]
    pub(crate) fn tell_names(&mut self, phase: Phase, change: Change<'_>) {
        let Document { elements, text, files, derived, .. } = self;
        if let Some(names) = derived.names.get_mut() {
            names.apply(super::names::Tree { elements, buffer: text.as_bytes(), files }, phase, change);
        }
    }

    fn tell(&mut self, phase: Phase, change: Change<'_>) {
        // Each table is looked at only when it is built: most edits of a
        // large flattening reach three of the four.
        self.tell_names(phase, change);
        if self.derived.connections.get().is_some() {
            // The cell is moved out and back whole, so the index can read
            // the document while it updates itself (`OnceLock::set` would
            // go through its `Once`: atomics and a call per edit).
            let mut cell = std::mem::take(&mut self.derived.connections);
            if let Some(index) = cell.get_mut() {
                index.apply(self, phase, change);
            }
            self.derived.connections = cell;
        }
        if self.derived.definitions.get().is_some() {
            use crate::definitions::{DefinitionIndex, Staleness};
            match DefinitionIndex::staleness(self, phase, change) {
                Staleness::None => {}
                Staleness::Candidates => {
                    if let Some(index) = self.derived.definitions.get_mut() {
                        index.forget_candidates();
                    }
                }
                Staleness::All => self.derived.definitions = Default::default(),
            }
        }
        if self.derived.library_types.get().is_some()
            && crate::types::TypeRegistry::library_part_is_stale(self, phase, change)
        {
            self.derived.library_types = Default::default();
        }
    }
}

#[cfg(test)]
mod tests;
