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
//! The table stores no names. An entry holds the (scope, kind) of its key,
//! the key's hash and its ports; the name is the one its first port's
//! binding attribute holds, read from the document when a look-up compares
//! keys. That is exact because a registered port's binding never changes
//! while it is registered (the edits unregister it first, and register it
//! again after), and an entry whose last port leaves is removed. So building
//! the index allocates nothing per key, and most entries (one port each)
//! nothing at all.
//!
//! Each entry's ports are kept in element-id order (document order for a
//! document as read), whether the index was built in one pass or kept up
//! through edits: the two agree.

use super::port_scope;
use crate::document::{Document, ElementId, ElementKind};
use hashbrown::HashTable;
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
    /// The attribute that holds the name.
    fn attribute(self) -> &'static str {
        match self {
            RefKind::Node => "nodename",
            RefKind::Graph => "nodegraph",
            RefKind::Interface => "interfacename",
            RefKind::DocumentOutput => "output",
        }
    }
}

/// One key's ports, in element-id order: the first inline, and when there
/// are several, all of them in a vector of their own. 24 bytes an entry,
/// so the table of a large document stays small.
#[derive(Clone, Debug)]
struct Entry {
    /// The upper half of the key's hash, to tell keys apart without
    /// reading the document.
    tag: u32,
    scope: ElementId,
    kind: RefKind,
    /// The first port; the key's name is its binding attribute's value.
    first: ElementId,
    /// Every port (`first` included) when there are two or more (boxed:
    /// 8 bytes in every entry rather than a vector's 24).
    #[allow(clippy::box_collection)]
    all: Option<Box<Vec<ElementId>>>,
}

impl Entry {
    fn ports(&self) -> &[ElementId] {
        match &self.all {
            Some(all) => all,
            None => std::slice::from_ref(&self.first),
        }
    }

    /// Adds `port` in id order (no-op if it is there already).
    fn insert(&mut self, port: ElementId) {
        match &mut self.all {
            None if self.first == port => {}
            None => {
                let (a, b) = if self.first < port { (self.first, port) } else { (port, self.first) };
                self.all = Some(Box::new(vec![a, b]));
            }
            Some(all) => {
                // Ports registered in id order (a build, a copy) go last.
                if all.last().is_some_and(|&l| l < port) {
                    all.push(port);
                } else if let Err(at) = all.binary_search(&port) {
                    all.insert(at, port);
                }
            }
        }
        self.first = self.ports()[0];
    }

    /// Removes `port`; returns whether none is left.
    fn remove(&mut self, port: ElementId) -> bool {
        let Some(all) = &mut self.all else { return self.first == port };
        if let Ok(at) = all.binary_search(&port) {
            all.remove(at);
        }
        match all.len() {
            0 => return true,
            1 => {
                self.first = all[0];
                self.all = None;
            }
            _ => self.first = all[0],
        }
        false
    }
}

/// Ports by the (scope, kind, name) their bindings refer to. See the module docs.
#[derive(Clone, Debug, Default)]
pub struct ConnectionIndex {
    entries: HashTable<Entry>,
}

fn key_hash(scope: ElementId, kind: RefKind, name: &str) -> u64 {
    let mut h = rustc_hash::FxBuildHasher.build_hasher();
    scope.hash(&mut h);
    kind.hash(&mut h);
    name.hash(&mut h);
    h.finish()
}

fn tag(hash: u64) -> u32 {
    (hash >> 32) as u32
}

/// The name of `entry`'s key: its first port's binding.
fn name_of<'d>(doc: &'d Document, entry: &Entry) -> &'d str {
    doc.attribute(entry.first, entry.kind.attribute()).unwrap_or("")
}

/// The hash of `entry`'s key, recomputed (when the table grows).
fn entry_hash(doc: &Document, entry: &Entry) -> u64 {
    key_hash(entry.scope, entry.kind, name_of(doc, entry))
}

/// Whether `entry` is the key (scope, kind, name) of `doc`, whose hash is
/// `hash`. The tag, scope and kind are compared first, so the document is
/// read (for the name) only when the key almost surely matches.
fn is_key(doc: &Document, entry: &Entry, hash: u64, scope: ElementId, kind: RefKind, name: &str) -> bool {
    entry.tag == tag(hash) && entry.scope == scope && entry.kind == kind && name_of(doc, entry) == name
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
        index.entries.reserve(doc.arena_len() / 3, |e| entry_hash(doc, e));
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

    /// The ports registered under (scope, kind, name) in `doc` (the
    /// document the index belongs to), in element-id order.
    pub fn ports(&self, doc: &Document, scope: ElementId, kind: RefKind, name: &str) -> &[ElementId] {
        let hash = key_hash(scope, kind, name);
        self.entries.find(hash, |e| is_key(doc, e, hash, scope, kind, name)).map_or(&[], Entry::ports)
    }

    fn insert(&mut self, doc: &Document, scope: ElementId, kind: RefKind, name: &str, port: ElementId) {
        let hash = key_hash(scope, kind, name);
        match self.entries.entry(hash, |e| is_key(doc, e, hash, scope, kind, name), |e| entry_hash(doc, e)) {
            hashbrown::hash_table::Entry::Occupied(mut o) => o.get_mut().insert(port),
            hashbrown::hash_table::Entry::Vacant(v) => {
                v.insert(Entry { tag: tag(hash), scope, kind, first: port, all: None });
            }
        }
    }

    /// Registers the references of `port` (a no-op for other elements).
    pub(crate) fn add_port(&mut self, doc: &Document, port: ElementId) {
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
    pub(crate) fn remove_port(&mut self, doc: &Document, port: ElementId) {
        if !doc.kind(port).is_port() {
            return;
        }
        let Some(scope) = port_scope(doc, port) else { return };
        for_each_reference(doc, port, |kind, name| {
            let hash = key_hash(scope, kind, name);
            if let Ok(mut o) = self.entries.find_entry(hash, |e| is_key(doc, e, hash, scope, kind, name)) {
                if o.get_mut().remove(port) {
                    o.remove();
                }
            }
        });
    }

    /// Registers every port in the subtree of `top`.
    pub(crate) fn add_subtree(&mut self, doc: &Document, top: ElementId) {
        for id in doc.descendants(top) {
            self.add_port(doc, id);
        }
    }

    /// Unregisters every port in the subtree of `top`.
    pub(crate) fn remove_subtree(&mut self, doc: &Document, top: ElementId) {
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
