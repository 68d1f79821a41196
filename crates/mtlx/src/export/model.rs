//! The diagram model every renderer draws: nodes, nodegraph clusters and

use crate::connections::{self, Source};
use crate::definitions::ElementRef;
use crate::document::{Document, ElementId, ElementKind};
use crate::traverse::{self, TraverseError, Upstream, UpstreamOptions};
use rustc_hash::{FxHashMap, FxHashSet};

/// Index of a node in [`Diagram::nodes`].
pub type NodeIx = usize;
/// Index of a cluster in [`Diagram::clusters`].
pub type ClusterIx = usize;

/// What a diagram node stands for.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum NodeKind {
    /// A node (`<image>`, `<multiply>`, a material...).
    Node,
    /// An `<output>`: a root, or a functional graph's output.
    Output,
    /// An interface input of a nodegraph (or of the nodedef a functional
    /// graph implements).
    InterfaceInput,
}

impl NodeKind {
    /// The kind's name in SVG `data-kind` and JSON `kind`.
    pub fn name(self) -> &'static str {
        match self {
            NodeKind::Node => "node",
            NodeKind::Output => "output",
            NodeKind::InterfaceInput => "interface_input",
        }
    }
}

/// What a diagram edge stands for.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum EdgeKind {
    /// A traversal edge into an input of a node (`--.input-->`).
    Connection,
    /// A traversal edge from a node to the output it feeds (`-->`).
    Output,
    /// From an interface input to the inner node bound to it (`==.input==>`).
    Interface,
    /// From a functional graph's output to the node it implements, when
    /// descending into definitions (`-.->`).
    Definition,
}

impl EdgeKind {
    /// The kind's name in SVG `data-kind` and JSON `kind`.
    pub fn name(self) -> &'static str {
        match self {
            EdgeKind::Connection => "connection",
            EdgeKind::Output => "output",
            EdgeKind::Interface => "interface",
            EdgeKind::Definition => "definition",
        }
    }
}

/// An input of a node, as shown on hover and with `values`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PortInfo {
    /// The input's name.
    pub name: String,
    /// Its `type` attribute (empty when absent).
    pub ty: String,
    /// Its `value` attribute, if any.
    pub value: Option<String>,
    /// What it is bound to, as authored (`nodename=...`), if anything.
    pub binding: Option<String>,
}

/// A box of the diagram.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DiagramNode {
    /// The element's name path (its label).
    pub path: String,
    /// What it stands for.
    pub kind: NodeKind,
    /// Its category (`image`, `output`, `input`...).
    pub category: String,
    /// Its `type` attribute (empty when absent).
    pub ty: String,
    /// The innermost nodegraph that holds it.
    pub cluster: Option<ClusterIx>,
    /// Its inputs (nodes only), in document order.
    pub inputs: Vec<PortInfo>,
    /// Whether a walk started here.
    pub root: bool,
    /// Whether the element belongs to the data library.
    pub in_library: bool,
}

/// An arrow, from upstream to downstream.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct DiagramEdge {
    /// The upstream end.
    pub from: NodeIx,
    /// The downstream end.
    pub to: NodeIx,
    /// The name of the downstream input that makes the connection, if any.
    pub input: Option<String>,
    /// What the edge stands for.
    pub kind: EdgeKind,
}

/// A nodegraph, drawn as a box around its contents.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Cluster {
    /// The nodegraph's name path.
    pub path: String,
    /// The nodegraph that holds this one.
    pub parent: Option<ClusterIx>,
    /// Whether it implements a nodedef.
    pub functional: bool,
}

/// What to put in a diagram.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct DiagramOptions {
    /// Descend into the functional nodegraphs that implement nodes.
    pub into_definitions: bool,
    /// Show the values of unconnected inputs.
    pub values: bool,
}

option_setters!(DiagramOptions {
    with_into_definitions => into_definitions: bool,
    with_values => values: bool,
});

/// A diagram of the graph upstream of some roots. See the module docs.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Diagram {
    /// Boxes, in the order the walks first reached them.
    pub nodes: Vec<DiagramNode>,
    /// Arrows, in traversal order.
    pub edges: Vec<DiagramEdge>,
    /// Nodegraphs, each before the ones it holds.
    pub clusters: Vec<Cluster>,
    /// The nodes the walks started from.
    pub roots: Vec<NodeIx>,
    /// Whether unconnected input values are to be shown.
    pub show_values: bool,
    /// Walks stopped by a cycle (the diagram holds what came before).
    pub errors: Vec<TraverseError>,
}

impl Diagram {
    /// How many clusters enclose cluster `c` (0 for a top-level one).
    pub fn cluster_depth(&self, mut c: usize) -> usize {
        let mut depth = 0;
        while let Some(p) = self.clusters[c].parent {
            depth += 1;
            c = p;
        }
        depth
    }

    /// The diagram upstream of every root of `doc` ([`traverse::roots`]).
    pub fn of_document(doc: &Document, options: DiagramOptions) -> Diagram {
        Diagram::upstream(doc, &traverse::roots(doc), options)
    }

    /// The diagram upstream of `roots` (outputs or nodes of `doc`).
    pub fn upstream(doc: &Document, roots: &[ElementId], options: DiagramOptions) -> Diagram {
        let mut builder = Builder {
            doc,
            diagram: Diagram { show_values: options.values, ..Diagram::default() },
            nodes: FxHashMap::default(),
            clusters: FxHashMap::default(),
            edges: FxHashSet::default(),
        };
        let walk_options = UpstreamOptions { into_definitions: options.into_definitions };
        let Some(&first) = roots.first() else { return builder.diagram };
        let mut walk = Upstream::new(doc, first, walk_options);
        let mut clean = true;
        for &root in roots {
            // Edges the earlier walks drew are not walked again.
            if clean {
                walk.continue_from(root);
            } else {
                walk.restart(root);
                clean = true;
            }
            let (ix, new) = builder.node(ElementRef::local(root), None);
            // The flag tells whether `ix` is in `roots` already.
            if !builder.diagram.nodes[ix].root {
                builder.diagram.nodes[ix].root = true;
                builder.diagram.roots.push(ix);
            }
            if new {
                builder.interface_edges(ElementRef::local(root), ix);
            }
            for step in walk.by_ref() {
                match step {
                    Ok(edge) => builder.traversal_edge(edge),
                    Err(error) => {
                        builder.diagram.errors.push(error);
                        clean = false;
                    }
                }
            }
        }
        builder.diagram
    }

    /// The edges that end at each node, by node index.
    pub fn incoming(&self) -> Vec<Vec<usize>> {
        let mut out = vec![Vec::new(); self.nodes.len()];
        for (i, e) in self.edges.iter().enumerate() {
            out[e.to].push(i);
        }
        out
    }

    /// The nodes directly in each cluster (by cluster index), and those in
    /// no cluster (last entry).
    pub fn members(&self) -> Vec<Vec<NodeIx>> {
        let mut out = vec![Vec::new(); self.clusters.len() + 1];
        for (i, n) in self.nodes.iter().enumerate() {
            out[n.cluster.unwrap_or(self.clusters.len())].push(i);
        }
        out
    }

    /// The clusters directly in each cluster (by cluster index), and the
    /// top-level ones (last entry).
    pub fn cluster_children(&self) -> Vec<Vec<ClusterIx>> {
        let mut out = vec![Vec::new(); self.clusters.len() + 1];
        for (c, cluster) in self.clusters.iter().enumerate() {
            out[cluster.parent.unwrap_or(self.clusters.len())].push(c);
        }
        out
    }

    /// The clusters depth first, as the renderers nest them: each opens,
    /// then the clusters it holds open and close in order, then it closes.
    pub fn cluster_walk(&self) -> ClusterWalk {
        let mut children = self.cluster_children();
        let top = children.pop().unwrap_or_default();
        let stack = top.iter().rev().map(|&c| (c, 0, false)).collect();
        ClusterWalk { children, stack }
    }

    /// Identifiers for every cluster and node, unique together and free of
    /// reserved words, readable (derived from the path) where possible.
    /// `taken` are taken before any element's; `is_reserved` must not hold
    /// for a word that begins with `n_`.
    pub fn identifiers(&self, taken: &[&str], is_reserved: fn(&str) -> bool) -> Identifiers {
        let mut ids = IdAllocator::default();
        for t in taken {
            ids.used.insert((*t).to_owned());
        }
        let clusters = self.clusters.iter().map(|c| ids.allocate(&c.path, is_reserved)).collect();
        let nodes = self.nodes.iter().map(|n| ids.allocate(&n.path, is_reserved)).collect();
        Identifiers { clusters, nodes }
    }
}

/// One step of [`Diagram::cluster_walk`]; `depth` is how many clusters
/// enclose `cluster` (as [`Diagram::cluster_depth`]).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ClusterStep {
    /// The cluster begins: what it holds comes next.
    Open {
        /// The cluster.
        cluster: ClusterIx,
        /// Clusters around it.
        depth: usize,
    },
    /// The cluster ends: every cluster it holds has closed.
    Close {
        /// The cluster.
        cluster: ClusterIx,
        /// Clusters around it.
        depth: usize,
    },
}

/// The iterator of [`Diagram::cluster_walk`].
#[derive(Clone, Debug)]
pub struct ClusterWalk {
    /// The clusters directly in each cluster.
    children: Vec<Vec<ClusterIx>>,
    /// Clusters still to open or close, with their depth and whether they
    /// are to close: the next on top.
    stack: Vec<(ClusterIx, usize, bool)>,
}

impl Iterator for ClusterWalk {
    type Item = ClusterStep;

    fn next(&mut self) -> Option<ClusterStep> {
        let (cluster, depth, closing) = self.stack.pop()?;
        if closing {
            return Some(ClusterStep::Close { cluster, depth });
        }
        self.stack.push((cluster, depth, true));
        self.stack.extend(self.children[cluster].iter().rev().map(|&k| (k, depth + 1, false)));
        Some(ClusterStep::Open { cluster, depth })
    }
}

/// Identifiers of a diagram's clusters and nodes (see [`Diagram::identifiers`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Identifiers {
    /// By cluster index.
    pub clusters: Vec<String>,
    /// By node index.
    pub nodes: Vec<String>,
}

/// Hands out identifiers: the path with every character other than an
/// ASCII letter, digit or `_` made `_` (and `n` before a leading digit),
/// `n_` before a reserved word, then `_2`, `_3`... on a collision (`a/b_c`
/// and `a_b/c` both come out `a_b_c`).
#[derive(Default)]
struct IdAllocator {
    used: FxHashSet<String>,
}

impl IdAllocator {
    fn allocate(&mut self, path: &str, is_reserved: fn(&str) -> bool) -> String {
        let mut base: String =
            path.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
        if base.is_empty() || base.starts_with(|c: char| c.is_ascii_digit()) {
            base.insert(0, 'n');
        }
        if is_reserved(&base) {
            base.insert_str(0, "n_");
        }
        let mut candidate = base.clone();
        let mut k = 2;
        while self.used.contains(&candidate) {
            candidate = format!("{base}_{k}");
            k += 1;
        }
        self.used.insert(candidate.clone());
        candidate
    }
}

struct Builder<'a> {
    doc: &'a Document,
    diagram: Diagram,
    nodes: FxHashMap<ElementRef, NodeIx>,
    clusters: FxHashMap<ElementRef, ClusterIx>,
    edges: FxHashSet<DiagramEdge>,
}

impl Builder<'_> {
    /// The diagram node of `element`, and whether it is new. `cluster`
    /// overrides the cluster (for a nodedef's input, the graph's).
    fn node(&mut self, element: ElementRef, cluster: Option<ElementRef>) -> (NodeIx, bool) {
        if let Some(&ix) = self.nodes.get(&element) {
            return (ix, false);
        }
        let d = element.doc(self.doc);
        let id = element.id;
        let kind = match d.kind(id) {
            ElementKind::Output => NodeKind::Output,
            ElementKind::Input => NodeKind::InterfaceInput,
            _ => NodeKind::Node,
        };
        let holder = cluster.or_else(|| d.parent(id).map(|p| ElementRef { in_library: element.in_library, id: p }));
        let cluster = holder.and_then(|h| self.cluster(h));
        let inputs = if kind == NodeKind::Node {
            d.children_of_kind(id, ElementKind::Input).map(|i| port_info(d, i)).collect()
        } else {
            Vec::new()
        };
        let node = DiagramNode {
            path: d.path(id),
            kind,
            category: d.category(id).to_owned(),
            ty: d.attribute(id, "type").unwrap_or("").to_owned(),
            cluster,
            inputs,
            root: false,
            in_library: element.in_library,
        };
        let ix = self.diagram.nodes.len();
        self.diagram.nodes.push(node);
        self.nodes.insert(element, ix);
        (ix, true)
    }

    /// The cluster of nodegraph `graph` (created with its parents), or
    /// `None` when `graph` is not a nodegraph.
    fn cluster(&mut self, graph: ElementRef) -> Option<ClusterIx> {
        if let Some(&ix) = self.clusters.get(&graph) {
            return Some(ix);
        }
        let d = graph.doc(self.doc);
        if d.kind(graph.id) != ElementKind::NodeGraph {
            return None;
        }
        let parent = d.parent(graph.id).and_then(|p| self.cluster(ElementRef { in_library: graph.in_library, id: p }));
        let functional = crate::definitions::Definitions::of(d).is_functional(ElementRef::local(graph.id));
        let ix = self.diagram.clusters.len();
        self.diagram.clusters.push(Cluster { path: d.path(graph.id), parent, functional });
        self.clusters.insert(graph, ix);
        Some(ix)
    }

    fn push_edge(&mut self, edge: DiagramEdge) {
        if self.edges.insert(edge.clone()) {
            self.diagram.edges.push(edge);
        }
    }

    fn traversal_edge(&mut self, edge: traverse::Edge) {
        let (to, _) = self.node(edge.downstream, None);
        let (from, new) = self.node(edge.upstream, None);
        let (input, kind) = match edge.connecting {
            Some(c) => (Some(c.doc(self.doc).name(c.id).to_owned()), EdgeKind::Connection),
            None if self.diagram.nodes[to].kind == NodeKind::Output => (None, EdgeKind::Output),
            None => (None, EdgeKind::Definition),
        };
        self.push_edge(DiagramEdge { from, to, input, kind });
        if new {
            self.interface_edges(edge.upstream, from);
        }
    }

    /// The edges into `element` (diagram node `ix`) from the interface
    /// inputs its inputs are bound to; for an interface input itself bound
    /// to the enclosing graph's interface (a nested nodegraph), the edge
    /// from that one. Each interface input drawn is expanded in turn; each
    /// step climbs one nodegraph, so this ends.
    fn interface_edges(&mut self, element: ElementRef, ix: NodeIx) {
        let d = element.doc(self.doc);
        // A node's edges are labelled with its input; an interface input's
        // edge to the one it is bound to is not.
        let (ports, labelled): (Vec<ElementId>, bool) = match d.kind(element.id) {
            ElementKind::Node => (d.children_of_kind(element.id, ElementKind::Input).collect(), true),
            ElementKind::Input => (vec![element.id], false),
            _ => return,
        };
        let wrap = |r: ElementRef| ElementRef { in_library: element.in_library || r.in_library, id: r.id };
        for port in ports {
            let Ok(Some(conn)) = connections::connection(d, port) else { continue };
            let Source::Interface { graph, input: interface } = conn.source else { continue };
            let name = labelled.then(|| d.name(port).to_owned());
            let graph = ElementRef { in_library: element.in_library, id: graph };
            let interface = wrap(interface);
            let (from, new) = self.node(interface, Some(graph));
            self.push_edge(DiagramEdge { from, to: ix, input: name, kind: EdgeKind::Interface });
            if new {
                self.interface_edges(interface, from);
            }
        }
    }
}

fn port_info(d: &Document, input: ElementId) -> PortInfo {
    let binding = ["interfacename", "nodegraph", "nodename", "output"]
        .iter()
        .filter_map(|k| d.attribute(input, k).filter(|v| !v.is_empty()).map(|v| format!("{k}={v}")))
        .collect::<Vec<_>>();
    PortInfo {
        name: d.name(input).to_owned(),
        ty: d.attribute(input, "type").unwrap_or("").to_owned(),
        value: d.attribute(input, "value").map(str::to_owned),
        binding: (!binding.is_empty()).then(|| binding.join(" ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn never(_: &str) -> bool {
        false
    }

    #[test]
    fn identifiers_never_collide() {
        let mut ids = IdAllocator::default();
        let a = ids.allocate("a/b_c", never);
        let b = ids.allocate("a_b/c", never);
        let c = ids.allocate("a_b_c_2", never);
        assert_eq!(a, "a_b_c");
        assert_eq!(b, "a_b_c_2");
        assert_ne!(c, a);
        assert_ne!(c, b);
        assert_eq!(ids.allocate("1st", never), "n1st");
        assert_eq!(ids.allocate("", never), "n");
        assert_eq!(ids.allocate("x y-z", never), "x_y_z");
    }

    #[test]
    fn cluster_walk_nests_depth_first_in_cluster_order() {
        let cluster = |path: &str, parent| Cluster { path: path.to_owned(), parent, functional: false };
        let diagram = Diagram {
            clusters: vec![cluster("a", None), cluster("a/b", Some(0)), cluster("c", None), cluster("a/d", Some(0))],
            ..Diagram::default()
        };
        let open = |cluster, depth| ClusterStep::Open { cluster, depth };
        let close = |cluster, depth| ClusterStep::Close { cluster, depth };
        let steps: Vec<ClusterStep> = diagram.cluster_walk().collect();
        assert_eq!(
            steps,
            [open(0, 0), open(1, 1), close(1, 1), open(3, 1), close(3, 1), close(0, 0), open(2, 0), close(2, 0)]
        );
        assert_eq!(Diagram::default().cluster_walk().count(), 0);
    }

    #[test]
    fn reserved_identifiers_are_escaped() {
        let mut ids = IdAllocator::default();
        assert_eq!(ids.allocate("end", |s| s == "end"), "n_end");
        assert_eq!(ids.allocate("n/end", |s| s == "end"), "n_end_2");
        assert_eq!(ids.allocate("g/end", |s| s == "end"), "g_end");
    }
}
