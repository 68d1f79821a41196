//! Which node feeds a port, following the graph through nodegraph
//! boundaries: the relation upstream traversal walks, and its inverse.
//!
//! [`connection`](super::connection) says what a port's binding names;
//! [`connected_node`] says which *node* ends up feeding it, as MaterialX's
//! `getConnectedNode` does:
//! - an output is fed by the node its `nodename` names (outputs connect by
//!   `nodename` only; an `<output nodegraph=..>` feeds nothing);
//! - an input bound by `interfacename` to an interface input that is itself
//!   connected is fed by what feeds that interface input (out of a compound
//!   nodegraph). An interface input holding only a value ends nothing here:
//!   the input's own attributes decide, as below;
//! - an interface input of a nodegraph with a `nodename` is fed by that node
//!   of the graph's parent scope;
//! - an input connected to an output (a nodegraph's output named by
//!   `nodegraph` + `output`, or its first; an output child of the node named
//!   by `nodename`; failing both, the document-scope output named by
//!   `output`) is fed by the node behind that output (into a compound
//!   nodegraph);
//! - otherwise, the node named by `nodename` in the port's scope.
//!
//! Scopes are [`port_scope`]'s at every depth, so nested nodegraphs work the
//! same way as top-level ones (MaterialX looks some names up at document
//! scope only; for graphs at document scope the two agree).
//!
//! [`Referrers::ports_fed_by_node`] is the inverse: every port whose
//! connected node is a given node, found through the connection index.

use super::{PortBinding, RefKind, Referrers, port_scope};
use crate::document::{Document, ElementId, ElementKind};

fn nonempty<'a>(doc: &'a Document, id: ElementId, key: &str) -> Option<&'a str> {
    doc.attribute(id, key).filter(|v| !v.is_empty())
}

fn node_in(doc: &Document, scope: ElementId, name: &str) -> Option<ElementId> {
    doc.child_of_kind(scope, name, ElementKind::Node)
}

/// The node that feeds `port` (an input or output), following interface
/// inputs outwards and compound nodegraph outputs inwards; `None` for a port
/// bound to a value, to nothing, or to a name that resolves to no node. See
/// the module docs for the rules.
pub fn connected_node(doc: &Document, port: ElementId) -> Option<ElementId> {
    match doc.kind(port) {
        ElementKind::Output => output_node(doc, port),
        ElementKind::Input => input_node(doc, port),
        _ => None,
    }
}

/// An output's node: the one its `nodename` names in its scope.
fn output_node(doc: &Document, output: ElementId) -> Option<ElementId> {
    let scope = port_scope(doc, output)?;
    node_in(doc, scope, nonempty(doc, output, "nodename")?)
}

fn input_node(doc: &Document, input: ElementId) -> Option<ElementId> {
    let scope = port_scope(doc, input)?;
    let owner = doc.parent(input)?;
    let binding = PortBinding::of(doc, input);

    // Out of a compound nodegraph through a connected interface input. Each
    // step climbs one scope, so this ends.
    if let Some(name) = binding.interfacename {
        if doc.kind(scope) == ElementKind::NodeGraph {
            if let Some(interface) = doc.child_of_kind(scope, name, ElementKind::Input) {
                let outer = PortBinding::of(doc, interface);
                if outer.nodename.is_some() || outer.nodegraph.is_some() {
                    return input_node(doc, interface);
                }
            }
        }
    }

    // An interface input fed from the graph's parent scope.
    if doc.kind(owner) == ElementKind::NodeGraph {
        if let Some(node) = binding.nodename.and_then(|n| node_in(doc, scope, n)) {
            return Some(node);
        }
    }

    // Through an output, into a nodegraph.
    if let Some(output) = connected_output(doc, &binding, scope) {
        if let Some(node) = output_node(doc, output) {
            return Some(node);
        }
    }

    node_in(doc, scope, binding.nodename?)
}

/// The output an input is connected to, as MaterialX's
/// `PortElement::getConnectedOutput`: a nodegraph's (named or first), else
/// an output child of the node named by `nodename` (named or first), else
/// the document-scope output named by `output`.
fn connected_output(doc: &Document, binding: &PortBinding<'_>, scope: ElementId) -> Option<ElementId> {
    let output_name = binding.output;
    let pick = |owner: ElementId| match output_name {
        Some(name) => doc.child_of_kind(owner, name, ElementKind::Output),
        None => doc.children_of_kind(owner, ElementKind::Output).next(),
    };
    let found = if let Some(graph) = binding.nodegraph {
        doc.child_of_kind(scope, graph, ElementKind::NodeGraph).and_then(pick)
    } else if let Some(node) = binding.nodename {
        node_in(doc, scope, node).and_then(pick)
    } else {
        None
    };
    found.or_else(|| doc.child_of_kind(ElementId::ROOT, output_name?, ElementKind::Output))
}

impl<'a> Referrers<'a> {
    /// Every port whose [`connected_node`] is `node`, ordered by element id
    /// (document order for a document as read): the ports naming it by
    /// `nodename` (node inputs, nodegraph outputs and interface inputs, and
    /// document-scope outputs), and the ports that reach it through those:
    /// inputs bound by `nodegraph` + `output` to a nodegraph output it feeds,
    /// by a bare `output` to a document-scope output it feeds, and by
    /// `interfacename` to an interface input it feeds, at any depth.
    ///
    /// The one link not found is MaterialX's last resort of an input whose
    /// `nodename` + `output` name a node without that output child and a
    /// document-scope output of that name instead.
    pub fn ports_fed_by_node(self, node: ElementId) -> Vec<ElementId> {
        let doc = self.doc;
        if doc.kind(node) != ElementKind::Node {
            return Vec::new();
        }
        let scope = doc.parent(node).unwrap_or(ElementId::ROOT);
        let mut found: Vec<ElementId> = Vec::new();
        let fed = |p: ElementId| connected_node(doc, p) == Some(node);
        found.extend(self.referring(scope, RefKind::Node, doc.name(node)).iter().copied().filter(|&p| fed(p)));
        self.pass_through(&mut found, fed);
        found.sort_unstable();
        found.dedup();
        found
    }

    /// Every port bound by `nodegraph` to nodegraph `graph` (to any of its
    /// outputs), and the ports reaching those through interface inputs they
    /// feed, ordered by element id.
    pub fn ports_fed_by_graph(self, graph: ElementId) -> Vec<ElementId> {
        let doc = self.doc;
        if doc.kind(graph) != ElementKind::NodeGraph {
            return Vec::new();
        }
        let mut found: Vec<ElementId> = self.ports_on_graph(graph).collect();
        // What an interface input fed by the graph passes on is fed by the
        // same inner node.
        let inner: Vec<(ElementId, Option<ElementId>)> = found.iter().map(|&p| (p, connected_node(doc, p))).collect();
        for (port, node) in inner {
            let mut more = vec![port];
            self.pass_through(&mut more, |p| node.is_some() && connected_node(doc, p) == node);
            found.extend(more.into_iter().skip(1));
        }
        found.sort_unstable();
        found.dedup();
        found
    }

    /// Extends `found` with the ports that reach the ones in it through
    /// nodegraph outputs, document-scope outputs and interface inputs,
    /// keeping those `keep` accepts.
    fn pass_through(self, found: &mut Vec<ElementId>, keep: impl Fn(ElementId) -> bool) {
        let doc = self.doc;
        // Built on the first candidate: most nodes feed no pass-through port.
        let mut seen: Option<rustc_hash::FxHashSet<ElementId>> = None;
        let mut next = 0;
        while next < found.len() {
            let port = found[next];
            next += 1;
            let Some(owner) = doc.parent(port) else {
                continue;
            };
            let candidates: &[ElementId] = match (doc.kind(port), doc.kind(owner)) {
                (ElementKind::Output, ElementKind::NodeGraph) => {
                    let scope = doc.parent(owner).unwrap_or(ElementId::ROOT);
                    self.referring(scope, RefKind::Graph, doc.name(owner))
                }
                (ElementKind::Output, ElementKind::Document) => {
                    self.referring(ElementId::ROOT, RefKind::DocumentOutput, doc.name(port))
                }
                (ElementKind::Input, ElementKind::NodeGraph) => {
                    self.referring(owner, RefKind::Interface, doc.name(port))
                }
                _ => &[],
            };
            for &candidate in candidates {
                let seen = seen.get_or_insert_with(|| found.iter().copied().collect());
                if keep(candidate) && seen.insert(candidate) {
                    found.push(candidate);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ReadOptions, read_str};

    const DOC: &str = r#"<?xml version="1.0"?>
<materialx version="1.39">
  <constant name="src" type="float" />
  <nodegraph name="NG">
    <input name="fed" type="float" nodename="src" />
    <input name="held" type="float" value="1" />
    <input name="both" type="float" value="1" />
    <add name="add" type="float">
      <input name="in1" type="float" interfacename="fed" />
      <input name="in2" type="float" interfacename="held" nodename="mul" />
    </add>
    <multiply name="mul" type="float" />
    <output name="out" type="float" nodename="add" />
    <output name="second" type="float" nodename="mul" />
    <output name="via_graph" type="float" nodegraph="NG" />
  </nodegraph>
  <separate3 name="sep" type="multioutput" />
  <dot name="d1" type="float">
    <input name="in" type="float" nodegraph="NG" />
  </dot>
  <dot name="d2" type="float">
    <input name="in" type="float" nodegraph="NG" output="second" />
  </dot>
  <dot name="d3" type="float">
    <input name="in" type="float" nodename="sep" output="outr" />
  </dot>
  <output name="top" type="float" nodename="d1" />
  <dot name="d4" type="float">
    <input name="in" type="float" output="top" />
  </dot>
  <dot name="d5" type="float">
    <input name="in" type="float" value="0" />
    <input name="gone" type="float" nodename="missing" />
  </dot>
</materialx>
"#;

    fn doc() -> Document {
        read_str(DOC, "feed.mtlx", &ReadOptions::default()).unwrap()
    }

    fn fed(doc: &Document, port: &str) -> Option<String> {
        let id = doc.find_path(port).unwrap_or_else(|| panic!("no {port}"));
        connected_node(doc, id).map(|n| doc.path(n))
    }

    #[test]
    fn connected_node_crosses_graph_boundaries() {
        let doc = doc();
        // Out through a connected interface input.
        assert_eq!(fed(&doc, "NG/fed").as_deref(), Some("src"));
        assert_eq!(fed(&doc, "NG/add/in1").as_deref(), Some("src"));
        // A value-only interface input leaves the port's own nodename.
        assert_eq!(fed(&doc, "NG/add/in2").as_deref(), Some("NG/mul"));
        // Into a graph: its first output, or the one named.
        assert_eq!(fed(&doc, "d1/in").as_deref(), Some("NG/add"));
        assert_eq!(fed(&doc, "d2/in").as_deref(), Some("NG/mul"));
        // A multi-output node without output children is fed as a whole.
        assert_eq!(fed(&doc, "d3/in").as_deref(), Some("sep"));
        // A bare output names a document output: the node behind it.
        assert_eq!(fed(&doc, "d4/in").as_deref(), Some("d1"));
        // Outputs connect by nodename only.
        assert_eq!(fed(&doc, "NG/out").as_deref(), Some("NG/add"));
        assert_eq!(fed(&doc, "NG/via_graph"), None);
        // Values, nothing, and names of nothing.
        assert_eq!(fed(&doc, "NG/held"), None);
        assert_eq!(fed(&doc, "d5/in"), None);
        assert_eq!(fed(&doc, "d5/gone"), None);
        assert_eq!(fed(&doc, "sep"), None);
    }

    #[test]
    fn ports_fed_by_node_invert_connected_node() {
        let doc = doc();
        let index = Referrers::of(&doc);
        let paths = |node: &str| -> Vec<String> {
            let id = doc.find_path(node).unwrap();
            index.ports_fed_by_node(id).into_iter().map(|p| doc.path(p)).collect()
        };
        assert_eq!(paths("src"), ["NG/fed", "NG/add/in1"]);
        assert_eq!(paths("NG/add"), ["NG/out", "d1/in"]);
        assert_eq!(paths("NG/mul"), ["NG/add/in2", "NG/second", "d2/in"]);
        assert_eq!(paths("d1"), ["top", "d4/in"]);
        assert_eq!(paths("sep"), ["d3/in"]);
        // Every port of the document is fed by the node it lists as fed.
        for port in doc.all_elements().filter(|&e| doc.kind(e).is_port()) {
            if let Some(node) = connected_node(&doc, port) {
                assert!(index.ports_fed_by_node(node).contains(&port), "{}", doc.path(port));
            }
        }
        let graph = doc.find_path("NG").unwrap();
        let by_graph: Vec<String> = index.ports_fed_by_graph(graph).into_iter().map(|p| doc.path(p)).collect();
        // NG/via_graph names a graph NG inside NG: there is none.
        assert_eq!(by_graph, ["d1/in", "d2/in"]);
    }
}
