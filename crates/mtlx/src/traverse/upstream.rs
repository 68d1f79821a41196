//! Upstream traversal: MaterialX's `traverseGraph`.
//!
//! MaterialX's `GraphIterator` is a depth-first walk that yields an edge per
//! step and skips an edge it has yielded before. Each element's edges are
//! its authored inputs in order (an output has one, to its node), so an edge
//! can only repeat when its downstream element is expanded a second time;
//! and a second expansion yields nothing, since every edge of it was marked
//! in the first. Expanding each element once is therefore the same walk,
//! without the set of edges: linear in the edges yielded.
//!
//! The one difference is deliberate: MaterialX drops an element from its
//! cycle-detection path when the element's first edge is unconnected, and
//! then misses cycles through it (it stops only because edges are not
//! repeated). Here the path is the real one and every cycle the walk meets
//! is reported. On acyclic graphs the edges are identical.

use super::marks::{Mark, Marks};
use super::{Edge, TraverseError};
use crate::connections::connected_node;
use crate::definitions::{Definitions, ElementRef};
use crate::document::{Document, ElementId, ElementKind};

/// How an upstream walk treats definitions.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct UpstreamOptions {
    /// Descend into the functional nodegraph implementing a node: after the
    /// node's own inputs, an edge (with no connecting element) to each
    /// output of its implementation, and on up inside it. Inputs inside a
    /// definition bound to its interface end there (the node's own inputs
    /// carry those connections). Definition elements often live in the data
    /// library; their paths are then the library's.
    pub into_definitions: bool,
}

option_setters!(UpstreamOptions { with_into_definitions => into_definitions: bool });

/// Which edge of an element comes next.
#[derive(Copy, Clone, Debug)]
enum Cursor {
    /// An output's one edge, not taken yet.
    Output,
    /// A node's inputs, from this child on.
    Inputs(Option<ElementId>),
    /// The outputs of the functional graph implementing a node, from this
    /// child on (the child is in the graph's document).
    Definition { graph: ElementRef, next: Option<ElementId> },
    /// No edge left.
    Done,
}

#[derive(Copy, Clone, Debug)]
struct Frame {
    element: ElementRef,
    cursor: Cursor,
}

/// The upstream edges from one output or node, as an iterator of
/// `Result<Edge, TraverseError>` (after an error, it ends). See the
/// [module docs](super). The walk can be restarted from another root with
/// [`Upstream::restart`], reusing its memory.
pub struct Upstream<'a> {
    doc: &'a Document,
    options: UpstreamOptions,
    defs: Option<(Definitions<'a>, Option<Definitions<'a>>)>,
    stack: Vec<Frame>,
    marks: Marks,
}

impl<'a> Upstream<'a> {
    /// The walk from `root` (an output or a node; any other element has no
    /// upstream edges).
    pub fn new(doc: &'a Document, root: ElementId, options: UpstreamOptions) -> Upstream<'a> {
        let defs = options.into_definitions.then(|| (Definitions::of(doc), doc.library().map(Definitions::of)));
        let mut walk = Upstream { doc, options, defs, stack: Vec::new(), marks: Marks::default() };
        walk.restart(root);
        walk
    }

    /// Starts over from `root`.
    pub fn restart(&mut self, root: ElementId) {
        self.stack.clear();
        self.marks.reset();
        let root = ElementRef::local(root);
        self.marks.set(root, Mark::OnPath);
        let frame = self.frame(root);
        self.stack.push(frame);
    }

    /// Walks on from another root, keeping what earlier walks expanded: an
    /// element already done ends an edge but is not walked again, so the
    /// walks from many roots cost the union of their graphs rather than the
    /// sum, and yield each edge of the union once (diagrams of every root).
    /// After a walk stopped by a cycle, use [`Upstream::restart`] instead.
    pub fn continue_from(&mut self, root: ElementId) {
        self.stack.clear();
        let root = ElementRef::local(root);
        if self.marks.get(root) == Mark::Done {
            return;
        }
        self.marks.set(root, Mark::OnPath);
        let frame = self.frame(root);
        self.stack.push(frame);
    }

    /// The options of the walk.
    pub fn options(&self) -> UpstreamOptions {
        self.options
    }

    fn frame(&self, element: ElementRef) -> Frame {
        let d = element.doc(self.doc);
        let cursor = match d.kind(element.id) {
            ElementKind::Output => Cursor::Output,
            ElementKind::Node => Cursor::Inputs(d.first_child(element.id)),
            _ => Cursor::Done,
        };
        Frame { element, cursor }
    }

    /// The functional graph implementing node `node`, when descending.
    fn definition(&self, node: ElementRef) -> Option<ElementRef> {
        let (own, lib) = self.defs?;
        if node.in_library {
            let found = lib?.node_graph_implementation(ElementRef::local(node.id))?;
            Some(ElementRef::library(found.id))
        } else {
            own.node_graph_implementation(node)
        }
    }

    /// The next edge of the top frame: (connecting, upstream), or `None`
    /// when the frame is exhausted.
    fn next_edge(&mut self) -> Option<(Option<ElementRef>, ElementRef)> {
        let frame = *self.stack.last()?;
        let element = frame.element;
        let d = element.doc(self.doc);
        let wrap = |id: ElementId| ElementRef { in_library: element.in_library, id };
        let mut cursor = frame.cursor;
        let found = loop {
            match cursor {
                Cursor::Done => break None,
                Cursor::Output => {
                    cursor = Cursor::Done;
                    if let Some(node) = connected_node(d, element.id) {
                        break Some((None, wrap(node)));
                    }
                }
                Cursor::Inputs(None) => {
                    cursor = match self.definition(element) {
                        Some(graph) => Cursor::Definition { graph, next: graph.doc(self.doc).first_child(graph.id) },
                        None => Cursor::Done,
                    };
                }
                Cursor::Inputs(Some(child)) => {
                    cursor = Cursor::Inputs(d.next_sibling(child));
                    if d.kind(child) == ElementKind::Input {
                        if let Some(node) = connected_node(d, child) {
                            break Some((Some(wrap(child)), wrap(node)));
                        }
                    }
                }
                Cursor::Definition { next: None, .. } => cursor = Cursor::Done,
                Cursor::Definition { graph, next: Some(child) } => {
                    let gd = graph.doc(self.doc);
                    cursor = Cursor::Definition { graph, next: gd.next_sibling(child) };
                    if gd.kind(child) == ElementKind::Output {
                        break Some((None, ElementRef { in_library: graph.in_library, id: child }));
                    }
                }
            }
        };
        if let Some(top) = self.stack.last_mut() {
            top.cursor = cursor;
        }
        found
    }
}

impl Iterator for Upstream<'_> {
    type Item = Result<Edge, TraverseError>;

    fn next(&mut self) -> Option<Self::Item> {
        loop {
            let downstream = self.stack.last()?.element;
            let Some((connecting, upstream)) = self.next_edge() else {
                self.marks.set(downstream, Mark::Done);
                self.stack.pop();
                continue;
            };
            let edge = Edge { upstream, connecting, downstream };
            match self.marks.get(upstream) {
                Mark::Done => return Some(Ok(edge)),
                Mark::Unseen => {
                    self.marks.set(upstream, Mark::OnPath);
                    let frame = self.frame(upstream);
                    self.stack.push(frame);
                    return Some(Ok(edge));
                }
                Mark::OnPath => {
                    // As MaterialX, the edge closing the cycle is not yielded.
                    let mut path: Vec<ElementRef> = self.stack.iter().map(|f| f.element).collect();
                    path.push(upstream);
                    self.stack.clear();
                    return Some(Err(TraverseError::cycle(self.doc, path)));
                }
            }
        }
    }
}

impl std::iter::FusedIterator for Upstream<'_> {}

/// Every upstream edge from `root`, or the cycle that stopped the walk.
pub fn upstream_edges(doc: &Document, root: ElementId, options: UpstreamOptions) -> Result<Vec<Edge>, TraverseError> {
    Upstream::new(doc, root, options).collect()
}
