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

use super::Checker;
use crate::connections::{Source, connection};
use crate::diagnostic::Code;
use crate::document::{ElementId, ElementKind};

/// How many elements of a cycle the message spells out.
const SHOWN: usize = 8;

pub(super) fn check(c: &mut Checker<'_>, elements: &[ElementId]) {
    let graph = build(c, elements);
    for component in strongly_connected(&graph) {
        report_cycle(c, &graph, elements, &component);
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

fn build(c: &mut Checker<'_>, elements: &[ElementId]) -> Graph {
    let doc = c.doc;
    let vertex = |c: &Checker<'_>, id: ElementId| c.position(id).checked_sub(1);
    let mut starts = Vec::with_capacity(elements.len() + 1);
    let mut targets = Vec::new();
    for &id in elements {
        starts.push(targets.len() as u32);
        let owner_kind = doc.parent(id).map(|p| doc.kind(p));
        let ports: Vec<ElementId> = match (doc.kind(id), owner_kind) {
            (ElementKind::Node, _) => doc.children_of_kind(id, ElementKind::Input).collect(),
            (ElementKind::Output, Some(ElementKind::NodeGraph | ElementKind::Document))
            | (ElementKind::Input, Some(ElementKind::NodeGraph)) => vec![id],
            _ => continue,
        };
        for port in ports {
            let Some(upstream) = upstream_element(c, port) else { continue };
            if upstream == id && doc.kind(id) == ElementKind::Node {
                let d = c
                    .diagnostic(
                        Code::SelfConnection,
                        port,
                        format!(
                            "the input '{}' of node '{}' connects to the node itself",
                            doc.name(port),
                            doc.path(id)
                        ),
                    )
                    .at_attribute(doc, "nodename");
                c.push(d);
                continue;
            }
            if let Some(v) = vertex(c, upstream) {
                targets.push(v);
            }
        }
    }
    starts.push(targets.len() as u32);
    Graph { starts, targets }
}

/// The element a port's connection comes from, as a vertex of the graph.
fn upstream_element(c: &Checker<'_>, port: ElementId) -> Option<ElementId> {
    let doc = c.doc;
    match connection(doc, port).ok()??.source {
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
