//! Downstream traversal, through the document's connection index.
//!
//! Connections are stored on the downstream port, so going downstream needs
//! the reverse index [`crate::connections::Referrers`] keeps (built once per
//! document, kept right by every edit). The ports a node feeds are exactly
//! the connecting elements of the upstream edges whose upstream element is
//! that node ([`Downstream::ports_fed_by_node`](crate::connections::Referrers::ports_fed_by_node)):
//! the downstream edges are the upstream edges read the other way.
//!
//! From each such port the walk takes the edge to the port's node and goes
//! on down from there, depth first, ports in element order, each node
//! expanded once. A port that is an output ends its branch with the edge
//! (node, no connecting element, output), as upstream traversal starts from
//! it; an interface input adds no edge of its own, as upstream traversal
//! goes straight through it (the inner ports it feeds are among the node's
//! ports already).

use super::marks::{Mark, Marks};
use super::{Edge, TraverseError};
use crate::connections::{self, connected_node};
use crate::definitions::ElementRef;
use crate::document::{Document, ElementId, ElementKind};

/// The ports `element` feeds directly: for a node, every input or output
/// whose connected node it is (by `nodename`, through the outputs of
/// compound nodegraphs it feeds, and through interface inputs); for a
/// nodegraph, every port bound to one of its outputs by `nodegraph`, and
/// what those pass on through interface inputs. Ordered by element id
/// (document order for a document as read). Empty for other elements.
pub fn downstream_ports(doc: &Document, element: ElementId) -> Vec<ElementId> {
    let index = connections::Referrers::of(doc);
    match doc.kind(element) {
        ElementKind::Node => index.ports_fed_by_node(element),
        ElementKind::NodeGraph => index.ports_fed_by_graph(element),
        _ => Vec::new(),
    }
}

struct Frame {
    /// The node being expanded, or the nodegraph the walk starts from.
    element: ElementId,
    ports: Vec<ElementId>,
    next: usize,
}

/// The downstream edges from a node or nodegraph, as an iterator of
/// `Result<Edge, TraverseError>` (after an error, it ends); see
/// [`crate::traverse`]. [`Downstream::restart`] walks again from another
/// element, reusing memory.
pub struct Downstream<'a> {
    doc: &'a Document,
    stack: Vec<Frame>,
    marks: Marks,
    root_ports: Vec<ElementId>,
}

impl<'a> Downstream<'a> {
    /// The walk from `root`, a node or a nodegraph (any other element has no
    /// downstream edges).
    pub fn new(doc: &'a Document, root: ElementId) -> Downstream<'a> {
        let mut walk = Downstream { doc, stack: Vec::new(), marks: Marks::default(), root_ports: Vec::new() };
        walk.restart(root);
        walk
    }

    /// Starts over from `root`.
    pub fn restart(&mut self, root: ElementId) {
        self.stack.clear();
        self.marks.reset();
        self.root_ports = downstream_ports(self.doc, root);
        self.marks.set(ElementRef::local(root), Mark::OnPath);
        self.stack.push(Frame { element: root, ports: self.root_ports.clone(), next: 0 });
    }

    /// The ports the root feeds directly (see [`downstream_ports`]).
    pub fn ports(&self) -> &[ElementId] {
        &self.root_ports
    }
}

impl Iterator for Downstream<'_> {
    type Item = Result<Edge, TraverseError>;

    fn next(&mut self) -> Option<Self::Item> {
        let doc = self.doc;
        loop {
            let frame = self.stack.last_mut()?;
            let Some(&port) = frame.ports.get(frame.next) else {
                let done = frame.element;
                self.marks.set(ElementRef::local(done), Mark::Done);
                self.stack.pop();
                continue;
            };
            frame.next += 1;
            // For a node, its own id; for a nodegraph at the root, the inner
            // node behind the output the port names.
            let upstream = if doc.kind(frame.element) == ElementKind::Node {
                frame.element
            } else {
                match connected_node(doc, port) {
                    Some(node) => node,
                    None => continue,
                }
            };
            let Some(owner) = doc.parent(port) else {
                continue;
            };
            let up = ElementRef::local(upstream);
            match (doc.kind(port), doc.kind(owner)) {
                (ElementKind::Output, _) => {
                    return Some(Ok(Edge { upstream: up, connecting: None, downstream: ElementRef::local(port) }));
                }
                (ElementKind::Input, ElementKind::Node) => {
                    let edge = Edge {
                        upstream: up,
                        connecting: Some(ElementRef::local(port)),
                        downstream: ElementRef::local(owner),
                    };
                    match self.marks.get(ElementRef::local(owner)) {
                        Mark::Done => return Some(Ok(edge)),
                        Mark::Unseen => {
                            self.marks.set(ElementRef::local(owner), Mark::OnPath);
                            let ports = connections::Referrers::of(doc).ports_fed_by_node(owner);
                            self.stack.push(Frame { element: owner, ports, next: 0 });
                            return Some(Ok(edge));
                        }
                        Mark::OnPath => {
                            let mut path: Vec<ElementRef> =
                                self.stack.iter().map(|f| ElementRef::local(f.element)).collect();
                            path.push(ElementRef::local(owner));
                            self.stack.clear();
                            return Some(Err(TraverseError::cycle(doc, path)));
                        }
                    }
                }
                // An interface input passes its connection on; the ports it
                // feeds are among the frame's ports already.
                _ => continue,
            }
        }
    }
}

impl std::iter::FusedIterator for Downstream<'_> {}
