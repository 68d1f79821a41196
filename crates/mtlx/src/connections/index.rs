//! The downstream index: for every (scope, kind of reference, name), the
//! ports whose binding names it.
//!
//! Keys are what ports *say*, not what they resolve to, so renaming or
//! removing the element a port names never changes the index: only edits of
//! the ports themselves do (a binding attribute set or removed, a port added,
//! removed or moved to another scope). [`Document`]'s edit methods report
//! those to the index, which therefore stays right across edits without
//! being rebuilt. Queries then resolve each candidate port, which filters
//! out a name that now resolves elsewhere (or nowhere).
//!
//! The table stores no names, and no scopes. An entry is eight bytes: the
//! key's hash (its upper bits), kind, and first port; the scope is that
//! port's scope and the name the one its binding attribute holds, both
//! read from the document when a look-up compares keys. That is exact
//! because a registered port's binding and scope never change while it is
//! registered (the edits unregister it first, and register it again
//! after), and an entry whose last port leaves is removed. So building the
//! index allocates nothing per key, and the table of a document of 150 000
//! elements is half a megabyte: it stays in cache as it fills, where
//! twenty-four-byte entries made every insertion a miss. Where an entry
//! sits in the table is a function of its stored hash bits alone, so the
//! table grows without reading any key back from the document.
//!
//! Each entry's ports are kept in element-id order (document order for a
//! document as read), whether the index was built in one pass or kept up
//! through edits: the two agree. A key with several ports keeps them in a
//! side table, by its first port and kind.

use super::port_scope;
use crate::document::{Change, Document, ElementId, ElementKind, Phase, Sym};
use hashbrown::HashTable;
use rustc_hash::FxHashMap;
use std::hash::{BuildHasher, Hash, Hasher};

/// Which binding attribute a reference comes from.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RefKind {
    /// `nodename`.
    Node,
    /// `nodegraph`.
    Graph,
    /// `interfacename`.
    Interface,
    /// A bare `output`, naming a document-scope output.
    DocumentOutput,
}

impl RefKind {
    /// The symbol of the attribute that holds the name (the same in every
    /// document): keys are compared by reading it from their first port.
    fn attribute(self) -> Sym {
        match self {
            RefKind::Node => Sym::NODENAME,
            RefKind::Graph => Sym::NODEGRAPH,
            RefKind::Interface => Sym::INTERFACENAME,
            RefKind::DocumentOutput => Sym::OUTPUT,
        }
    }
}

/// One key: `word` holds the upper 29 bits of its hash, its kind (2 bits)
/// and whether it has several ports (1 bit); `first` is its first port in
/// id order, whose binding names the key.
#[derive(Copy, Clone, Debug)]
struct Entry {
    word: u32,
    first: ElementId,
}

const MULTI: u32 = 1;
const KIND_SHIFT: u32 = 1;
const TAG_MASK: u32 = !7;

impl Entry {
    fn new(tag: u32, kind: RefKind, first: ElementId) -> Entry {
        Entry { word: tag | (kind as u32) << KIND_SHIFT, first }
    }

    fn kind(self) -> RefKind {
        match (self.word >> KIND_SHIFT) & 3 {
            0 => RefKind::Node,
            1 => RefKind::Graph,
            2 => RefKind::Interface,
            _ => RefKind::DocumentOutput,
        }
    }

    fn is_multi(self) -> bool {
        self.word & MULTI != 0
    }
}

/// Ports by the (scope, kind, name) their bindings refer to. See the module docs.
#[derive(Clone, Debug, Default)]
pub struct ConnectionIndex {
    entries: HashTable<Entry>,
    /// The ports of keys with two or more, by the key's first port and
    /// kind (a port makes at most one reference of each kind, but may be
    /// the first port of keys of several kinds).
    several: FxHashMap<(ElementId, RefKind), Vec<ElementId>>,
}

/// The tag of key (scope, kind, name): the upper bits of its hash, as
/// entries keep them.
fn key_tag(scope: ElementId, kind: RefKind, name: &str) -> u32 {
    let mut h = rustc_hash::FxBuildHasher.build_hasher();
    scope.hash(&mut h);
    kind.hash(&mut h);
    name.hash(&mut h);
    (h.finish() >> 32) as u32 & TAG_MASK
}

/// Where the table places a key of tag `tag`: a function of the tag alone,
/// so that growing the table re-places every entry from the entry itself,
/// without reading its port's scope and name back from the document (one
/// cache miss or more per entry, which made growth a tenth of a large
/// flattening). The tag's 29 bits are mixed over all 64 (the table reads
/// both ends of the hash).
fn placement(tag: u32) -> u64 {
    let mut x = u64::from(tag >> 3).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    x ^= x >> 29;
    x = x.wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x ^ (x >> 32)
}

/// [`placement`] of an entry already in the table.
fn entry_placement(entry: &Entry) -> u64 {
    placement(entry.word & TAG_MASK)
}

/// The name of `entry`'s key: its first port's binding.
fn name_of(doc: &Document, entry: Entry) -> &str {
    doc.attribute_by_symbol(entry.first, entry.kind().attribute()).unwrap_or("")
}

/// Whether `entry` is the key (scope, kind, name) of `doc`, whose tag is
/// `tag`. The tag and kind are compared first, so the document is read
/// (for the scope and name) only when the key almost surely matches.
fn is_key(doc: &Document, entry: Entry, tag: u32, scope: ElementId, kind: RefKind, name: &str) -> bool {
    entry.word & TAG_MASK == tag
        && entry.kind() == kind
        && port_scope(doc, entry.first) == Some(scope)
        && name_of(doc, entry) == name
}

/// Calls `each` with the references `port` makes, as (kind, name), from one
/// pass over its attributes. Inlined, and with no array of options
/// returned: building the index calls this for every port, and handing a
/// binding back through memory cost a store-forwarding stall per field,
/// half the build.
#[inline(always)]
fn for_each_reference<'d>(doc: &'d Document, port: ElementId, mut each: impl FnMut(RefKind, &'d str)) {
    let b = super::PortBinding::of(doc, port);
    if let Some(n) = b.nodename {
        each(RefKind::Node, n);
    }
    if let Some(n) = b.nodegraph {
        each(RefKind::Graph, n);
    }
    if let Some(n) = b.interfacename {
        each(RefKind::Interface, n);
    }
    if let Some(n) = b.bare_output() {
        each(RefKind::DocumentOutput, n);
    }
}

impl ConnectionIndex {
    /// Indexes every port of `doc`.
    pub fn build(doc: &Document) -> ConnectionIndex {
        let mut index = ConnectionIndex::default();
        // Room for a reference per three elements (a node and its two
        // inputs, one of them connected), so most documents are indexed
        // without the table growing.
        index.entries.reserve(doc.arena_len() / 3, entry_placement);
        // In arena order, which is id order: each entry's ports come out
        // sorted, and the walk reads the arena front to back.
        for i in 1..doc.arena_len() {
            let port = ElementId::from_index(i);
            if doc.kind(port).is_port() && doc.is_live(port) {
                index.add_port(doc, port);
            }
        }
        index
    }

    /// Makes room for `additional` more keys, so that an edit expected to
    /// add many (flattening) does not grow the table step by step.
    pub(crate) fn reserve(&mut self, additional: usize) {
        self.entries.reserve(additional, entry_placement);
    }

    /// Every key (scope, kind, name) with its ports, sorted: for tests
    /// comparing an index kept through edits with one built fresh.
    #[cfg(test)]
    pub(crate) fn listing(&self, doc: &Document) -> Vec<(ElementId, RefKind, String, Vec<ElementId>)> {
        let mut out: Vec<_> = self
            .entries
            .iter()
            .map(|&e| {
                let scope = port_scope(doc, e.first).unwrap_or(ElementId::ROOT);
                let name = name_of(doc, e).to_owned();
                let ports = self.ports(doc, scope, e.kind(), &name).to_vec();
                (scope, e.kind(), name, ports)
            })
            .collect();
        out.sort();
        out
    }

    /// The ports registered under (scope, kind, name) in `doc` (the
    /// document the index belongs to), in element-id order.
    pub fn ports(&self, doc: &Document, scope: ElementId, kind: RefKind, name: &str) -> &[ElementId] {
        let tag = key_tag(scope, kind, name);
        match self.entries.find(placement(tag), |&e| is_key(doc, e, tag, scope, kind, name)) {
            None => &[],
            Some(e) if e.is_multi() => self.several.get(&(e.first, kind)).map_or(&[], Vec::as_slice),
            Some(e) => std::slice::from_ref(&e.first),
        }
    }

    fn insert(&mut self, doc: &Document, scope: ElementId, kind: RefKind, name: &str, port: ElementId) {
        let tag = key_tag(scope, kind, name);
        let found = self.entries.entry(placement(tag), |&e| is_key(doc, e, tag, scope, kind, name), entry_placement);
        let mut occupied = match found {
            hashbrown::hash_table::Entry::Occupied(o) => o,
            hashbrown::hash_table::Entry::Vacant(v) => {
                v.insert(Entry::new(tag, kind, port));
                return;
            }
        };
        let entry = occupied.get_mut();
        if !entry.is_multi() {
            if entry.first == port {
                return;
            }
            let (a, b) = if entry.first < port { (entry.first, port) } else { (port, entry.first) };
            entry.word |= MULTI;
            entry.first = a;
            self.several.insert((a, kind), vec![a, b]);
            return;
        }
        // Ports registered in id order (a build, a copy) go last, in place:
        // the key's first port, which keys the side table, stays.
        if port > entry.first {
            if let Some(all) = self.several.get_mut(&(entry.first, kind)) {
                if all.last().is_some_and(|&l| l < port) {
                    all.push(port);
                } else if let Err(at) = all.binary_search(&port) {
                    all.insert(at, port);
                }
            }
            return;
        }
        let Some(mut all) = self.several.remove(&(entry.first, kind)) else { return };
        if let Err(at) = all.binary_search(&port) {
            all.insert(at, port);
        }
        entry.first = all[0];
        self.several.insert((all[0], kind), all);
    }

    /// Unregisters `port` from the key (scope, kind, name).
    fn remove(&mut self, doc: &Document, scope: ElementId, kind: RefKind, name: &str, port: ElementId) {
        let tag = key_tag(scope, kind, name);
        let Ok(mut o) = self.entries.find_entry(placement(tag), |&e| is_key(doc, e, tag, scope, kind, name)) else {
            return;
        };
        let entry = o.get_mut();
        if !entry.is_multi() {
            if entry.first == port {
                o.remove();
            }
            return;
        }
        // A port other than the first leaves in place while two or more
        // stay (the side table's key, the first port, is the same).
        if port != entry.first {
            let Some(all) = self.several.get_mut(&(entry.first, kind)) else { return };
            if let Ok(at) = all.binary_search(&port) {
                all.remove(at);
            }
            if all.len() > 1 {
                return;
            }
        }
        let Some(mut all) = self.several.remove(&(entry.first, kind)) else { return };
        if let Ok(at) = all.binary_search(&port) {
            all.remove(at);
        }
        match all.len() {
            0 => {
                o.remove();
            }
            1 => {
                entry.first = all[0];
                entry.word &= !MULTI;
            }
            _ => {
                entry.first = all[0];
                self.several.insert((all[0], kind), all);
            }
        }
    }

    /// Keeps the index right across `change` (see
    /// [`crate::document::Document`]'s edits): a port is taken out before
    /// an edit that may change what it refers to or where it looks (a
    /// binding attribute set or removed, its subtree removed, moved to
    /// another parent, or recategorised) and registered again after it.
    /// Renames change nothing: keys are what ports say, not what they
    /// resolve to.
    pub(crate) fn apply(&mut self, doc: &Document, phase: Phase, change: Change<'_>) {
        match change {
            Change::Attribute { id, .. } | Change::Rebound { id, .. }
                if change.attribute_names().any(is_binding_attribute) =>
            {
                match phase {
                    Phase::Before => self.remove_port(doc, id),
                    Phase::After => self.add_port(doc, id),
                }
            }
            Change::Added(top) if phase == Phase::After => self.add_subtree(doc, top),
            Change::Removed(top) if phase == Phase::Before => self.remove_subtree(doc, top),
            Change::Moved { id, from, to } if from != to => match phase {
                Phase::Before => self.remove_subtree(doc, id),
                Phase::After => self.add_subtree(doc, id),
            },
            Change::Category(id) => match phase {
                Phase::Before => self.remove_subtree(doc, id),
                Phase::After => self.add_subtree(doc, id),
            },
            _ => {}
        }
    }

    /// Registers the references of `port` (a no-op for other elements).
    fn add_port(&mut self, doc: &Document, port: ElementId) {
        if !doc.kind(port).is_port() {
            return;
        }
        // Most ports of a large document hold a value: their scope (a walk
        // to the parent) is looked up only when they refer to something.
        let mut scope = None;
        for_each_reference(doc, port, |kind, name| {
            if let Some(s) = *scope.get_or_insert_with(|| port_scope(doc, port)) {
                self.insert(doc, s, kind, name, port);
            }
        });
    }

    /// Unregisters the references of `port`, as the document is now (call
    /// before the edit that changes them).
    fn remove_port(&mut self, doc: &Document, port: ElementId) {
        if !doc.kind(port).is_port() {
            return;
        }
        let Some(scope) = port_scope(doc, port) else { return };
        for_each_reference(doc, port, |kind, name| self.remove(doc, scope, kind, name, port));
    }

    /// Registers every port in the subtree of `top`.
    fn add_subtree(&mut self, doc: &Document, top: ElementId) {
        for id in doc.descendants(top) {
            self.add_port(doc, id);
        }
    }

    /// Unregisters every port in the subtree of `top`.
    fn remove_subtree(&mut self, doc: &Document, top: ElementId) {
        for id in doc.descendants(top) {
            if matches!(doc.kind(id), ElementKind::Input | ElementKind::Output) {
                self.remove_port(doc, id);
            }
        }
    }
}

/// The attributes by which a port refers to what feeds it.
pub const BINDING_ATTRIBUTES: [&str; 4] = ["nodename", "nodegraph", "output", "interfacename"];

/// Whether changing attribute `name` can change what a port refers to.
pub(crate) fn is_binding_attribute(name: &str) -> bool {
    BINDING_ATTRIBUTES.contains(&name)
}
