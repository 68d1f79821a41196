//! The part of a document one upgrade runs over, how it is walked, and
//! MaterialX's element operations (`addNode`, `addInput`, `copyContentFrom`,
//! `setInputValue`...) written on the document model.
//!
//! MaterialX reads every included file as a document of its own, upgrades
//! it, and only then imports its elements; the including document's upgrade
//! later runs over everything, imported elements included. A [`Scope`] is
//! one of those documents: the document's own file (every top-level element)
//! or one included file (the top-level elements that came through its
//! `xi:include` directive, directly or through nested includes). Look-ups at
//! document level see only the scope's elements, and elements an upgrade
//! adds at document level go where the included file's content ends, marked
//! as brought in by its directive, so they are written (or not) with it.
//!
//! Every operation here is infallible from the caller's side: an edit the
//! model refuses (a name already taken, say) is skipped, since MaterialX
//! would have thrown and the document would not have been read at all.

use crate::document::{Document, ElementId, ElementKind, Position};

/// One document, as MaterialX's upgrade sees it.
#[derive(Copy, Clone, Debug)]
pub(super) struct Scope {
    /// The `xi:include` directive the file came through; `None` for the
    /// document's own file.
    include: Option<ElementId>,
}

impl Scope {
    /// The document's own file, with everything imported into it.
    pub(super) fn document() -> Scope {
        Scope { include: None }
    }

    /// The file brought in by include directive `directive`.
    pub(super) fn included(directive: ElementId) -> Scope {
        Scope { include: Some(directive) }
    }

    /// Whether this is the document's own file.
    pub(super) fn is_document(self) -> bool {
        self.include.is_none()
    }

    /// Whether top-level element `id` belongs to the scope.
    pub(super) fn holds(self, doc: &Document, id: ElementId) -> bool {
        let Some(directive) = self.include else {
            return true;
        };
        let mut through = doc.included_by(id);
        while let Some(d) = through {
            if d == directive {
                return true;
            }
            through = doc.included_by(d);
        }
        false
    }

    /// Whether child `id` of `parent` is seen by the scope.
    fn sees(self, doc: &Document, parent: ElementId, id: ElementId) -> bool {
        !doc.kind(id).is_trivia() && (parent != ElementId::ROOT || self.holds(doc, id))
    }

    /// The children of `parent` the scope sees, trivia excluded.
    pub(super) fn children(self, doc: &Document, parent: ElementId) -> Vec<ElementId> {
        doc.children_with_trivia(parent).filter(|&c| self.sees(doc, parent, c)).collect()
    }

    /// The children of `parent` whose category is `category`.
    pub(super) fn children_of_category(self, doc: &Document, parent: ElementId, category: &str) -> Vec<ElementId> {
        doc.children_with_trivia(parent).filter(|&c| self.sees(doc, parent, c) && doc.category(c) == category).collect()
    }

    /// The children of `parent` of kind `kind`.
    pub(super) fn children_of_kind(self, doc: &Document, parent: ElementId, kind: ElementKind) -> Vec<ElementId> {
        doc.children_with_trivia(parent).filter(|&c| doc.kind(c) == kind && self.sees(doc, parent, c)).collect()
    }

    /// The child of `parent` called `name` (MaterialX's `getChild`).
    pub(super) fn child(self, doc: &Document, parent: ElementId, name: &str) -> Option<ElementId> {
        doc.child(parent, name).filter(|&c| self.sees(doc, parent, c))
    }

    /// The child of `parent` called `name`, if it is of kind `kind`
    /// (MaterialX's `getChildOfType`).
    pub(super) fn child_of_kind(
        self,
        doc: &Document,
        parent: ElementId,
        name: &str,
        kind: ElementKind,
    ) -> Option<ElementId> {
        self.child(doc, parent, name).filter(|&c| doc.kind(c) == kind)
    }

    /// A name free among `parent`'s children (MaterialX's `createValidChildName`).
    /// Names are kept unique across the whole document, even for an included
    /// file, so that every element stays addressable.
    pub(super) fn unique_name(self, doc: &Document, parent: ElementId, base: &str) -> String {
        doc.unique_child_name(parent, base)
    }

    /// Adds `<category name=...>` as the last child of `parent`, as
    /// MaterialX's `addChildOfCategory` appends; at document level in an
    /// included file, at the end of that file's content.
    pub(super) fn append(self, doc: &mut Document, parent: ElementId, category: &str, name: &str) -> Option<ElementId> {
        match self.include {
            Some(directive) if parent == ElementId::ROOT => {
                let id = doc.add_element(parent, category, name, Position::Before(directive)).ok()?;
                doc.set_include_origin(id, directive);
                Some(id)
            }
            _ => doc.add_element(parent, category, name, Position::Last).ok(),
        }
    }

    /// MaterialX's `addNode(category, name, type)`: a node with a `type`.
    pub(super) fn add_node(
        self,
        doc: &mut Document,
        graph: ElementId,
        category: &str,
        name: &str,
        type_name: &str,
    ) -> Option<ElementId> {
        if category.is_empty() {
            return None;
        }
        let node = self.append(doc, graph, category, name)?;
        doc.set_attribute(node, "type", type_name).ok()?;
        Some(node)
    }

    /// The nodes of the scope in MaterialX's `traverseTree` order.
    pub(super) fn walk(self) -> Walk {
        Walk { scope: self, current: None, done: false }
    }
}

/// A pre-order walk over a scope that tolerates edits between steps, as
/// MaterialX's `TreeIterator` does: each step looks at the tree as it is
/// now, so children added to the current element are visited, and so are
/// elements appended after it. The document itself comes first, for the
/// document's own file only (an included file's root is not part of this
/// model).
pub(super) struct Walk {
    scope: Scope,
    current: Option<ElementId>,
    done: bool,
}

impl Walk {
    /// The next element, or `None` when the walk is over.
    pub(super) fn next(&mut self, doc: &Document) -> Option<ElementId> {
        if self.done {
            return None;
        }
        let next = match self.current {
            None if self.scope.is_document() => Some(ElementId::ROOT),
            None => self.first_child(doc, ElementId::ROOT),
            Some(cur) => self.successor(doc, cur),
        };
        self.current = next;
        self.done = next.is_none();
        next
    }

    fn first_child(&self, doc: &Document, parent: ElementId) -> Option<ElementId> {
        let mut child = doc.first_child(parent);
        while let Some(c) = child {
            if self.scope.sees(doc, parent, c) {
                return Some(c);
            }
            child = doc.next_sibling(c);
        }
        None
    }

    fn successor(&self, doc: &Document, cur: ElementId) -> Option<ElementId> {
        if !doc.is_live(cur) {
            return None;
        }
        if let Some(c) = self.first_child(doc, cur) {
            return Some(c);
        }
        let mut at = cur;
        while at != ElementId::ROOT {
            let parent = doc.parent(at)?;
            let mut sibling = doc.next_sibling(at);
            while let Some(s) = sibling {
                if self.scope.sees(doc, parent, s) {
                    return Some(s);
                }
                sibling = doc.next_sibling(s);
            }
            at = parent;
        }
        None
    }
}

/// The `type` attribute, or `""` (MaterialX's `getType` on a typed element).
pub(super) fn type_of(doc: &Document, id: ElementId) -> &str {
    doc.attribute(id, "type").unwrap_or("")
}

/// An attribute's value, or `""` (MaterialX's `getAttribute`).
pub(super) fn attr<'a>(doc: &'a Document, id: ElementId, name: &str) -> &'a str {
    doc.attribute(id, name).unwrap_or("")
}

/// Sets an attribute; the model only refuses dead elements, which callers
/// never hold.
pub(super) fn set(doc: &mut Document, id: ElementId, name: &str, value: &str) {
    let _ = doc.set_attribute(id, name, value);
}

/// Removes an attribute if it is there.
pub(super) fn unset(doc: &mut Document, id: ElementId, name: &str) {
    let _ = doc.remove_attribute(id, name);
}

/// Renames an element; a taken name leaves it as it is (MaterialX throws).
pub(super) fn rename(doc: &mut Document, id: ElementId, name: &str) -> bool {
    doc.rename(id, name).is_ok()
}

/// Removes an element with its subtree.
pub(super) fn remove(doc: &mut Document, id: ElementId) {
    let _ = doc.remove(id);
}

/// The `<input>` child of `parent` called `name` (MaterialX's `getInput`).
pub(super) fn input(doc: &Document, parent: ElementId, name: &str) -> Option<ElementId> {
    doc.child_of_kind(parent, name, ElementKind::Input)
}

/// The `<output>` child of `parent` called `name`.
pub(super) fn output(doc: &Document, parent: ElementId, name: &str) -> Option<ElementId> {
    doc.child_of_kind(parent, name, ElementKind::Output)
}

/// The `<input>` children of `parent`, in order.
pub(super) fn inputs(doc: &Document, parent: ElementId) -> Vec<ElementId> {
    doc.children_of_kind(parent, ElementKind::Input).collect()
}

/// MaterialX's `removeInput`: removes the child called `name` if it is an input.
pub(super) fn remove_input(doc: &mut Document, parent: ElementId, name: &str) {
    if let Some(i) = input(doc, parent, name) {
        remove(doc, i);
    }
}

/// MaterialX's `addInput(name, type)` (and `addOutput`): a port with a
/// `type`, appended. Refused if the name is taken.
pub(super) fn add_port(
    doc: &mut Document,
    parent: ElementId,
    category: &str,
    name: &str,
    type_name: &str,
) -> Option<ElementId> {
    let port = doc.add_element(parent, category, name, Position::Last).ok()?;
    set(doc, port, "type", type_name);
    Some(port)
}

/// MaterialX's `setInputValue(name, value)`: the input called `name` (added
/// with the default type `color3` if missing) gets `type` and then `value`.
pub(super) fn set_input_value(
    doc: &mut Document,
    node: ElementId,
    name: &str,
    type_name: &str,
    value: &str,
) -> Option<ElementId> {
    let port = match input(doc, node, name) {
        Some(i) => i,
        None => add_port(doc, node, "input", name, "color3")?,
    };
    set(doc, port, "type", type_name);
    set(doc, port, "value", value);
    Some(port)
}

/// MaterialX's `copyContentFrom`: `dest` takes `source`'s attributes (all
/// of them, in order, replacing its own) and a copy of its children.
pub(super) fn copy_content(doc: &mut Document, source: ElementId, dest: ElementId) {
    let names: Vec<String> = doc.attributes(dest).map(|(k, _)| k.to_owned()).collect();
    for name in names {
        unset(doc, dest, &name);
    }
    let attrs: Vec<(String, String)> = doc.attributes(source).map(|(k, v)| (k.to_owned(), v.to_owned())).collect();
    for (k, v) in attrs {
        set(doc, dest, &k, &v);
    }
    // Children, iteratively: (source child, destination parent).
    let mut work: Vec<(ElementId, ElementId)> = doc.children_with_trivia(source).map(|c| (c, dest)).collect();
    work.reverse();
    while let Some((s, parent)) = work.pop() {
        let kind = doc.kind(s);
        let copy = if kind.is_trivia() {
            let content = doc.content(s).to_owned();
            let category = doc.category(s).to_owned();
            doc.add_trivia(parent, kind, &category, &content, Position::Last).ok()
        } else {
            let category = doc.category(s).to_owned();
            let name = doc.name(s).to_owned();
            doc.add_element(parent, &category, &name, Position::Last).ok()
        };
        let Some(copy) = copy else { continue };
        let attrs: Vec<(String, String)> = doc.attributes(s).map(|(k, v)| (k.to_owned(), v.to_owned())).collect();
        for (k, v) in attrs {
            set(doc, copy, &k, &v);
        }
        let mut grandchildren: Vec<(ElementId, ElementId)> = doc.children_with_trivia(s).map(|c| (c, copy)).collect();
        grandchildren.reverse();
        work.extend(grandchildren);
    }
}

/// `copyInputWithBindings` of MaterialX's upgrade: input `source_name` of
/// `source_node`, if there, is copied onto input `dest_name` of `dest_node`
/// (added with the source's type if missing).
pub(super) fn copy_input_with_bindings(
    doc: &mut Document,
    source_node: ElementId,
    source_name: &str,
    dest_node: ElementId,
    dest_name: &str,
) {
    let Some(source) = input(doc, source_node, source_name) else {
        return;
    };
    let dest = match input(doc, dest_node, dest_name) {
        Some(d) => d,
        None => {
            let type_name = type_of(doc, source).to_owned();
            match add_port(doc, dest_node, "input", dest_name, &type_name) {
                Some(d) => d,
                None => return,
            }
        }
    };
    copy_content(doc, source, dest);
}

/// Places `id` just before `anchor` among their common parent's children
/// (MaterialX's `setChildIndex` to the anchor's index).
pub(super) fn move_before(doc: &mut Document, id: ElementId, anchor: ElementId) {
    if let Some(parent) = doc.parent(anchor) {
        if doc.parent(id) == Some(parent) {
            let _ = doc.move_element(id, parent, Position::Before(anchor));
        }
    }
}

/// MaterialX's `PortElement::setConnectedNode` as 1.39.5 runs it on an
/// input: the port names the node, and loses any value, nodegraph or
/// interface name it had (its `output` and `channels` stay).
pub(super) fn set_connected_node(doc: &mut Document, port: ElementId, node_name: &str) {
    for key in ["value", "nodegraph", "interfacename"] {
        unset(doc, port, key);
    }
    set(doc, port, "nodename", node_name);
}
