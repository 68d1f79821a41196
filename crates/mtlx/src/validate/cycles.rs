//! Self-connections and cycles, anywhere in the document.
//!
//! MaterialX 1.39.5 finds a cycle only while traversing upstream from an
//! `<output>` ("Cycle in upstream path"), so a loop that feeds no output
//! validates there. Here the whole dependency graph is searched: its
//! vertices are nodes, nodegraph interface inputs and outputs, and
//! document-scope outputs; each connection (resolved by
//! [`crate::connections`]) is an edge from the downstream element to the
//! upstream one, so a loop through a compound nodegraph's interface is found
//! too. Tarjan's algorithm (iterative, so deep graphs do not overflow the
//! stack) finds every strongly connected component in linear time; each
//! component with more than one element is one diagnostic, showing one
//! cycle through its first element. An input connected to its own node is
//! reported as a self-connection instead.
//!
//! The port checks resolve every connection once and record its edge
//! ([`record`]); the graph is built from those, in compressed rows indexed
//! by document position, only when some edge points forward in the
//! document (otherwise document order is a topological order).

use super::Checker;
use crate::connections::Source;
use crate::diagnostic::Code;
use crate::document::{Document, ElementId, ElementKind};

/// How many elements of a cycle the message spells out.
const SHOWN: usize = 8;

pub(super) fn check(c: &mut Checker<'_>, elements: &[ElementId]) {
    for (node, port) in std::mem::take(&mut c.self_connections) {
        report_self_connection(c, node, port);
    }
    // When every edge points to an element earlier in the document (as in
    // documents written upstream first), document order is a topological
    // order: there is no cycle, and no graph to build.
    if c.edges.iter().all(|&(from, to)| c.position(to) < c.position(from)) {
        return;
    }
    let graph = build(c, elements.len());
    for component in strongly_connected(&graph) {
        report_cycle(c, &graph, elements, &component);
    }
}

/// Records the edge (or self-connection) that `port`, of `owner`, makes
/// by its connection to `source`.
pub(super) fn record(c: &mut Checker<'_>, port: ElementId, owner: ElementId, owner_kind: ElementKind, source: Source) {
    let doc = c.doc;
    let Some(upstream) = upstream_vertex(doc, source) else { return };
    // The vertices: nodes (for all their inputs), nodegraph interface
    // inputs and outputs, and document-scope outputs.
    match (doc.kind(port), owner_kind) {
        (ElementKind::Input, ElementKind::Node) if upstream == owner => c.self_connections.push((owner, port)),
        (ElementKind::Input, ElementKind::Node) => c.edges.push((owner, upstream)),
        (ElementKind::Output, ElementKind::NodeGraph | ElementKind::Document)
        | (ElementKind::Input, ElementKind::NodeGraph) => c.edges.push((port, upstream)),
        _ => {}
    }
}

/// The dependency graph, in compressed rows: vertex `v` is `elements[v]`,
/// its upstream vertices are `targets[starts[v]..starts[v + 1]]`.
struct Graph {
    starts: Vec<u32>,
    targets: Vec<u32>,
}

impl Graph {
    fn upstream(&self, v: u32) -> &[u32] {
        &self.targets[self.starts[v as usize] as usize..self.starts[v as usize + 1] as usize]
    }
    fn len(&self) -> usize {
        self.starts.len() - 1
    }
}

/// The graph over `n` vertices (vertex `v` the element at document
/// position `v + 1`) from the recorded edges, each vertex's in the order
/// they were recorded.
fn build(c: &mut Checker<'_>, n: usize) -> Graph {
    let edges = std::mem::take(&mut c.edges);
    let vertex = |id: ElementId| c.position(id).checked_sub(1);
    let mut starts = vec![0u32; n + 1];
    for &(from, to) in &edges {
        if let (Some(v), Some(_)) = (vertex(from), vertex(to)) {
            starts[v as usize + 1] += 1;
        }
    }
    for v in 0..n {
        starts[v + 1] += starts[v];
    }
    let mut next = starts.clone();
    let mut targets = vec![0u32; starts[n] as usize];
    for &(from, to) in &edges {
        if let (Some(v), Some(w)) = (vertex(from), vertex(to)) {
            targets[next[v as usize] as usize] = w;
            next[v as usize] += 1;
        }
    }
    Graph { starts, targets }
}

fn report_self_connection(c: &mut Checker<'_>, node: ElementId, port: ElementId) {
    let doc = c.doc;
    let d = c
        .diagnostic(
            Code::SelfConnection,
            port,
            format!("the input '{}' of node '{}' connects to the node itself", doc.name(port), doc.path(node)),
        )
        .at_attribute(doc, "nodename");
    c.push(d);
}

/// The element a connection comes from, as a vertex of the graph (the port
/// checks resolve every connection once and record this).
pub(super) fn upstream_vertex(doc: &Document, source: Source) -> Option<ElementId> {
    match source {
        Source::Node { node, .. } => Some(node),
        Source::GraphOutput { output, .. } | Source::DocumentOutput { output } => Some(output),
        // A functional graph's interface is its nodedef's, outside the graph
        // of dependencies; a compound graph's interface inputs are vertices.
        Source::Interface { input, .. } => {
            (!input.in_library && doc.kind(input.id) == ElementKind::Input).then_some(input.id)
        }
    }
}

/// Tarjan's strongly connected components with more than one vertex,
/// iteratively.
fn strongly_connected(graph: &Graph) -> Vec<Vec<u32>> {
    const UNSEEN: u32 = u32::MAX;
    let n = graph.len();
    let mut index = vec![UNSEEN; n];
    let mut low = vec![0u32; n];
    let mut on_stack = vec![false; n];
    let mut stack: Vec<u32> = Vec::new();
    // (vertex, next edge to look at)
    let mut calls: Vec<(u32, usize)> = Vec::new();
    let mut counter = 0u32;
    let mut components = Vec::new();
    for root in 0..n as u32 {
        if index[root as usize] != UNSEEN || graph.upstream(root).is_empty() {
            continue;
        }
        calls.push((root, 0));
        index[root as usize] = counter;
        low[root as usize] = counter;
        counter += 1;
        stack.push(root);
        on_stack[root as usize] = true;
        while let Some(&mut (v, ref mut edge)) = calls.last_mut() {
            let edges = graph.upstream(v);
            if *edge < edges.len() {
                let w = edges[*edge];
                *edge += 1;
                if index[w as usize] == UNSEEN {
                    index[w as usize] = counter;
                    low[w as usize] = counter;
                    counter += 1;
                    stack.push(w);
                    on_stack[w as usize] = true;
                    calls.push((w, 0));
                } else if on_stack[w as usize] {
                    low[v as usize] = low[v as usize].min(index[w as usize]);
                }
                continue;
            }
            calls.pop();
            if let Some(&(parent, _)) = calls.last() {
                low[parent as usize] = low[parent as usize].min(low[v as usize]);
            }
            if low[v as usize] == index[v as usize] {
                let mut component = Vec::new();
                while let Some(w) = stack.pop() {
                    on_stack[w as usize] = false;
                    component.push(w);
                    if w == v {
                        break;
                    }
                }
                if component.len() > 1 {
                    components.push(component);
                }
            }
        }
    }
    components
}

/// One cycle through the component's first vertex, found breadth first
/// inside the component: `[v, u1, ..., uk]` where each is fed by the next
/// and `uk` is fed by `v`.
fn cycle_through(graph: &Graph, component: &[u32], start: u32) -> Vec<u32> {
    use rustc_hash::FxHashMap;
    let members: rustc_hash::FxHashSet<u32> = component.iter().copied().collect();
    let mut parent: FxHashMap<u32, u32> = FxHashMap::default();
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(v) = queue.pop_front() {
        for &w in graph.upstream(v) {
            if w == start {
                let mut path = vec![v];
                let mut cur = v;
                while cur != start {
                    cur = parent[&cur];
                    path.push(cur);
                }
                path.reverse();
                return path;
            }
            if members.contains(&w) && !parent.contains_key(&w) {
                parent.insert(w, v);
                queue.push_back(w);
            }
        }
    }
    vec![start]
}

fn report_cycle(c: &mut Checker<'_>, graph: &Graph, elements: &[ElementId], component: &[u32]) {
    let doc = c.doc;
    let Some(&start) = component.iter().min() else { return };
    let cycle = cycle_through(graph, component, start);
    let mut names: Vec<String> = cycle.iter().take(SHOWN).map(|&v| doc.path(elements[v as usize])).collect();
    if cycle.len() > SHOWN {
        names.push("...".to_owned());
    }
    names.push(doc.path(elements[start as usize]));
    let first = elements[start as usize];
    let mut d =
        c.diagnostic(Code::Cycle, first, format!("'{}' depends on itself: {}", doc.path(first), names.join(" <- ")));
    for &v in cycle.iter().skip(1).take(SHOWN) {
        d = d.with_label(doc, elements[v as usize], "on the cycle");
    }
    if component.len() > cycle.len() {
        d = d.with_note(format!("{} elements depend on each other here, through more than one cycle", component.len()));
    }
    c.push(d);
}
