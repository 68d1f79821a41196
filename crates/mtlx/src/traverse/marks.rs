//! Per-element traversal state, reusable across walks at no cost.
//!
//! Each element's mark is stamped with the generation of the walk that set
//! it, so starting a new walk is one increment, not a clear: walking from
//! every root of a document stays linear in the edges walked.

use crate::definitions::ElementRef;

/// Where an element stands in the current walk.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum Mark {
    /// Not reached yet.
    Unseen,
    /// On the current path (being expanded).
    OnPath,
    /// Expanded completely.
    Done,
}

#[derive(Clone, Debug, Default)]
pub(crate) struct Marks {
    generation: u32,
    local: Vec<(u32, Mark)>,
    library: Vec<(u32, Mark)>,
}

impl Marks {
    /// Forgets every mark.
    pub(crate) fn reset(&mut self) {
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            // Wrapped: old stamps could look current.
            self.local.clear();
            self.library.clear();
            self.generation = 1;
        }
    }

    fn table(&mut self, element: ElementRef) -> &mut Vec<(u32, Mark)> {
        if element.in_library { &mut self.library } else { &mut self.local }
    }

    pub(crate) fn get(&self, element: ElementRef) -> Mark {
        let table = if element.in_library { &self.library } else { &self.local };
        match table.get(element.id.index()) {
            Some(&(generation, mark)) if generation == self.generation => mark,
            _ => Mark::Unseen,
        }
    }

    pub(crate) fn set(&mut self, element: ElementRef, mark: Mark) {
        let generation = self.generation;
        let index = element.id.index();
        let table = self.table(element);
        if table.len() <= index {
            table.resize(index + 1, (0, Mark::Unseen));
        }
        table[index] = (generation, mark);
    }
}
