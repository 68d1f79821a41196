//! The name index: (parent, name) to the element of that name in that
//! parent.
//!
//! An open-addressing table with linear probing whose slots are one `u64`
//! each: the upper half of the key's hash, and the element id. A look-up
//! touches one cache line of the table (the probe sequence is short at the
//! load kept here, at most a half) and then the candidate element, where a
//! general-purpose table touches a line of control bytes and another of
//! buckets: on large documents, where every look-up misses the cache, that
//! is half the cost of resolving a connection. The stored hash half gives
//! each slot's home, so growing and removing need no re-hashing.

use super::ElementId;

/// See the [module docs](self).
#[derive(Clone, Debug, Default)]
pub(crate) struct ChildIndex {
    /// 0: empty; else `tag << 32 | (id + 1)`.
    slots: Vec<u64>,
    len: usize,
}

#[inline]
fn tag_of(hash: u64) -> u32 {
    (hash >> 32) as u32
}

#[inline]
fn slot(tag: u32, id: ElementId) -> u64 {
    (u64::from(tag) << 32) | (id.index() as u64 + 1)
}

#[inline]
fn slot_id(s: u64) -> ElementId {
    ElementId::from_index((s as u32 as usize) - 1)
}

impl ChildIndex {
    #[inline]
    fn mask(&self) -> usize {
        self.slots.len().wrapping_sub(1)
    }

    #[inline]
    fn home(&self, tag: u32) -> usize {
        tag as usize & self.mask()
    }

    /// Room for `additional` more entries without growing.
    pub(crate) fn reserve(&mut self, additional: usize) {
        let needed = (self.len + additional).saturating_mul(2).next_power_of_two().max(16);
        if needed > self.slots.len() {
            self.rebuild(needed);
        }
    }

    fn rebuild(&mut self, capacity: usize) {
        let old = std::mem::replace(&mut self.slots, vec![0; capacity]);
        for s in old.into_iter().filter(|&s| s != 0) {
            self.place(s);
        }
    }

    fn place(&mut self, s: u64) {
        let mask = self.mask();
        let mut i = self.home((s >> 32) as u32);
        while self.slots[i] != 0 {
            i = (i + 1) & mask;
        }
        self.slots[i] = s;
    }

    /// The entry with hash `hash` for which `eq` holds.
    #[inline]
    pub(crate) fn find(&self, hash: u64, mut eq: impl FnMut(ElementId) -> bool) -> Option<ElementId> {
        if self.slots.is_empty() {
            return None;
        }
        let tag = tag_of(hash);
        let mask = self.mask();
        let mut i = self.home(tag);
        loop {
            let s = self.slots[i];
            if s == 0 {
                return None;
            }
            if (s >> 32) as u32 == tag && eq(slot_id(s)) {
                return Some(slot_id(s));
            }
            i = (i + 1) & mask;
        }
    }

    /// Adds `id` under `hash`; the caller knows no equal entry is present.
    pub(crate) fn insert(&mut self, hash: u64, id: ElementId) {
        if (self.len + 1) * 2 > self.slots.len() {
            self.rebuild((self.slots.len() * 2).max(16));
        }
        self.place(slot(tag_of(hash), id));
        self.len += 1;
    }

    /// Removes `id`, stored under `hash`, if it is there.
    pub(crate) fn remove(&mut self, hash: u64, id: ElementId) {
        if self.slots.is_empty() {
            return;
        }
        let target = slot(tag_of(hash), id);
        let mask = self.mask();
        let mut i = self.home(tag_of(hash));
        loop {
            let s = self.slots[i];
            if s == 0 {
                return;
            }
            if s == target {
                break;
            }
            i = (i + 1) & mask;
        }
        // Backward-shift deletion: pull later entries of the run into the
        // hole when their home allows, so no tombstones are needed.
        let mut j = i;
        loop {
            j = (j + 1) & mask;
            let s = self.slots[j];
            if s == 0 {
                break;
            }
            let home = self.home((s >> 32) as u32);
            // Whether `home` lies cyclically in (i, j]: then the entry stays.
            let stays = if i <= j { i < home && home <= j } else { i < home || home <= j };
            if !stays {
                self.slots[i] = s;
                i = j;
            }
        }
        self.slots[i] = 0;
        self.len -= 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn id(i: usize) -> ElementId {
        ElementId::from_index(i)
    }

    #[test]
    fn insert_find_remove_with_collisions() {
        let mut index = ChildIndex::default();
        // Hashes that share a home slot, and ones that wrap around the end.
        let hashes: Vec<u64> = (0..200u64).map(|i| ((i % 7) << 32) | ((15 - i % 3) << 32) | i).collect();
        for (i, &h) in hashes.iter().enumerate() {
            index.insert(h, id(i));
        }
        for (i, &h) in hashes.iter().enumerate() {
            assert_eq!(index.find(h, |e| e == id(i)), Some(id(i)));
        }
        for (i, &h) in hashes.iter().enumerate().filter(|(i, _)| i % 2 == 0) {
            index.remove(h, id(i));
        }
        for (i, &h) in hashes.iter().enumerate() {
            let expected = (i % 2 == 1).then_some(id(i));
            assert_eq!(index.find(h, |e| e == id(i)), expected, "entry {i}");
        }
        assert_eq!(index.len, 100);
    }

    #[test]
    fn wraps_around_the_end() {
        let mut index = ChildIndex::default();
        index.reserve(4);
        let last = (index.slots.len() as u64 - 1) << 32;
        for i in 0..5 {
            index.insert(last, id(i));
        }
        index.remove(last, id(0));
        for i in 1..5 {
            assert_eq!(index.find(last, |e| e == id(i)), Some(id(i)));
        }
        assert_eq!(index.find(last, |e| e == id(0)), None);
    }
}

/// The name look-ups of a document (scanned and indexed scopes alike)
/// against a brute-force answer, through reading with duplicates and a long
/// run of edits.
#[cfg(test)]
mod lookups {
    use crate::document::{Document, ElementId, Position};
    use crate::{ReadOptions, read_str};

    /// What `child` must answer: the first child of that name not flagged
    /// as a duplicate (there is at most one).
    fn expected(doc: &Document, parent: ElementId, name: &str) -> Option<ElementId> {
        let found: Vec<_> = doc.children(parent).filter(|&c| doc.name(c) == name && !doc.is_duplicate(c)).collect();
        assert!(found.len() <= 1, "two unflagged children called {name}");
        found.first().copied()
    }

    fn check(doc: &Document, names: &[String]) {
        let mut scopes = vec![doc.root()];
        scopes.extend(doc.all_elements());
        for &scope in &scopes {
            for name in names {
                assert_eq!(doc.child(scope, name), expected(doc, scope, name), "{name} in {}", doc.path(scope));
            }
            // Every name present is found, and duplicates only after the first.
            for c in doc.children(scope) {
                assert!(doc.child(scope, doc.name(c)).is_some());
            }
        }
    }

    #[test]
    fn lookups_match_a_scan_through_edits() {
        let mut text = String::from("<materialx version=\"1.39\">\n");
        // A wide scope and small ones, with repeated names in both.
        for g in 0..3 {
            text.push_str(&format!("<nodegraph name=\"g{g}\">\n"));
            for n in 0..(4 + g * 6) {
                text.push_str(&format!("<add name=\"n{}\" type=\"float\"><input name=\"in1\" type=\"float\"/><input name=\"in1\" type=\"float\"/></add>\n", n % 9));
            }
            text.push_str("</nodegraph>\n");
        }
        text.push_str("</materialx>\n");
        let mut doc = read_str(&text, "lookups.mtlx", &ReadOptions::default()).unwrap();
        let names: Vec<String> =
            (0..12).map(|i| format!("n{i}")).chain(["in1", "in2", "g0", "g1", "g2", "x"].map(String::from)).collect();
        check(&doc, &names);

        let mut state = 12345u64;
        let mut next = |n: usize| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 33) as usize % n.max(1)
        };
        for step in 0..400 {
            let elements: Vec<ElementId> = doc.all_elements().collect();
            if elements.len() < 10 {
                doc.add_element(doc.root(), "nodegraph", &format!("fresh{step}"), Position::Last).ok();
                continue;
            }
            let pick = elements[next(elements.len())];
            let scope = [doc.root()].into_iter().chain(elements.iter().copied()).nth(next(elements.len() + 1));
            let scope = scope.unwrap_or(doc.root());
            let name = &names[next(names.len())];
            match next(4) {
                0 => {
                    doc.add_element(scope, "add", name, Position::Last).ok();
                }
                1 => {
                    doc.rename(pick, name).ok();
                }
                2 => {
                    doc.move_element(pick, scope, Position::First).ok();
                }
                _ => {
                    doc.remove(pick).ok();
                }
            }
            if step % 20 == 0 {
                check(&doc, &names);
            }
        }
        check(&doc, &names);
    }
}
