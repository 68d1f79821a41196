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

use super::port_scope;
use crate::document::{Document, ElementId, ElementKind};
use hashbrown::{Equivalent, HashMap};
use rustc_hash::FxBuildHasher;
use std::hash::{Hash, Hasher};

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

#[derive(Clone, Debug, PartialEq, Eq)]
struct Key {
    scope: ElementId,
    kind: RefKind,
    name: Box<str>,
}

impl Hash for Key {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.scope.hash(state);
        self.kind.hash(state);
        (*self.name).hash(state);
    }
}

/// A borrowed key, so look-ups need no allocation.
struct KeyRef<'a> {
    scope: ElementId,
    kind: RefKind,
    name: &'a str,
}

impl Hash for KeyRef<'_> {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.scope.hash(state);
        self.kind.hash(state);
        self.name.hash(state);
    }
}

impl Equivalent<Key> for KeyRef<'_> {
    fn equivalent(&self, key: &Key) -> bool {
        self.scope == key.scope && self.kind == key.kind && self.name == &*key.name
    }
}

/// Ports by the (scope, kind, name) their bindings refer to. See the module docs.
#[derive(Clone, Debug, Default)]
pub struct ConnectionIndex {
    ports: HashMap<Key, Vec<ElementId>, FxBuildHasher>,
}

/// The references a port makes: (kind, name) pairs.
fn references(doc: &Document, port: ElementId) -> impl Iterator<Item = (RefKind, &str)> {
    let attr = |k: &str| doc.attribute(port, k).filter(|v| !v.is_empty());
    let nodename = attr("nodename");
    let nodegraph = attr("nodegraph");
    let interfacename = attr("interfacename");
    let bare_output = if nodename.is_none() && nodegraph.is_none() { attr("output") } else { None };
    [
        nodename.map(|n| (RefKind::Node, n)),
        nodegraph.map(|n| (RefKind::Graph, n)),
        interfacename.map(|n| (RefKind::Interface, n)),
        bare_output.map(|n| (RefKind::DocumentOutput, n)),
    ]
    .into_iter()
    .flatten()
}

impl ConnectionIndex {
    /// Indexes every port of `doc`.
    pub fn build(doc: &Document) -> ConnectionIndex {
        let mut index = ConnectionIndex::default();
        for id in doc.all_elements() {
            index.add_port(doc, id);
        }
        index
    }

    /// The ports registered under (scope, kind, name).
    pub fn ports(&self, scope: ElementId, kind: RefKind, name: &str) -> &[ElementId] {
        self.ports.get(&KeyRef { scope, kind, name }).map_or(&[], Vec::as_slice)
    }

    /// Registers the references of `port` (a no-op for other elements).
    pub(crate) fn add_port(&mut self, doc: &Document, port: ElementId) {
        if !doc.kind(port).is_port() {
            return;
        }
        let Some(scope) = port_scope(doc, port) else { return };
        for (kind, name) in references(doc, port) {
            let key = KeyRef { scope, kind, name };
            match self.ports.get_mut(&key) {
                Some(list) => list.push(port),
                None => {
                    self.ports.insert(Key { scope, kind, name: name.into() }, vec![port]);
                }
            }
        }
    }

    /// Unregisters the references of `port`, as the document is now (call
    /// before the edit that changes them).
    pub(crate) fn remove_port(&mut self, doc: &Document, port: ElementId) {
        if !doc.kind(port).is_port() {
            return;
        }
        let Some(scope) = port_scope(doc, port) else { return };
        for (kind, name) in references(doc, port) {
            let key = KeyRef { scope, kind, name };
            if let Some(list) = self.ports.get_mut(&key) {
                list.retain(|&p| p != port);
            }
        }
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
