//! Grouping: sibling nodes into a new compound nodegraph, the reverse of

use super::namer::Namer;
use crate::connections::{self, Broken, RefKind, Referrers, Source, Target};
use crate::definitions::Definitions;
use crate::document::{Document, EditError, ElementId, ElementKind, Position};
use rustc_hash::{FxHashMap, FxHashSet};

/// Why a grouping was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum GroupError {
    /// No node was given.
    #[error("no nodes to group")]
    Empty,
    /// An element to group is not a node.
    #[error("'{0}' is not a node")]
    NotANode(String),
    /// Two elements to group are not in the same scope.
    #[error("'{first}' and '{other}' are not siblings")]
    NotSiblings {
        /// The first node's path.
        first: String,
        /// The path of the node in another scope.
        other: String,
    },
    /// The new graph's name is already used in the scope.
    #[error("the name '{name}' is already taken in '{scope}'")]
    NameTaken {
        /// The name.
        name: String,
        /// The scope's path ("" for the document).
        scope: String,
    },
    /// The new graph's name is not a valid MaterialX name.
    #[error("'{0}' is not a valid name")]
    InvalidName(String),
    /// A grouped node feeds an `<output>` of the scope with a type that no
    /// `dot` node passes on (a `material`): the output could only connect to
    /// the new graph by `nodegraph=`, which MaterialX rejects on outputs.
    #[error(
        "'{node}' feeds the output '{output}' of type {ty}, which must connect to a node of its scope, and no dot node passes a {ty} on"
    )]
    OutputNeedsNode {
        /// The grouped node's path.
        node: String,
        /// The output's path.
        output: String,
        /// The type.
        ty: String,
    },
    /// An edit failed.
    #[error(transparent)]
    Edit(#[from] EditError),
}

/// What a grouping made.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Grouped {
    /// The new nodegraph.
    pub graph: ElementId,
    /// Its interface inputs, one per source outside.
    pub inputs: Vec<ElementId>,
    /// Its outputs, one per node output used outside.
    pub outputs: Vec<ElementId>,
    /// The `dot` nodes made beside it, through which `<output>`s of the
    /// scope reach its outputs.
    pub dots: Vec<ElementId>,
}

/// Where a connection coming into the group comes from.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
enum Upstream {
    /// An output of a node left outside.
    Node(ElementId, Option<String>),
    /// An output of a nodegraph in the scope.
    GraphOutput(ElementId, ElementId),
    /// An interface input of the enclosing nodegraph, by name.
    Interface(String),
    /// A document-scope `<input>` named by an `interfacename` at document
    /// scope: no connection by our rules, but MaterialX reads the document
    /// as the graph element whose interface it names.
    DocumentInput(ElementId),
}

/// One interface input to make: where it connects, its type, and the inner
/// inputs it feeds.
struct Incoming {
    upstream: Upstream,
    ty: String,
    ports: Vec<ElementId>,
}

/// One output to make: the grouped node (and its output) it delivers, its
/// type, and the ports outside that consume it.
struct Outgoing {
    node: ElementId,
    output: Option<String>,
    ty: String,
    ports: Vec<ElementId>,
}

/// Whether `name` is a valid MaterialX element name (`[A-Za-z_][A-Za-z0-9_:]*`;
/// `:` for namespaced names).
pub(crate) fn is_valid_name(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_' || c == ':')
}

/// Moves sibling `nodes` into a new compound nodegraph `name` in their
/// scope; see the [module docs](crate::edit).
pub fn group(doc: &mut Document, nodes: &[ElementId], name: &str) -> Result<Grouped, GroupError> {
    group_with(doc, nodes, name, &mut Namer::new())
}

/// As [`group`], issuing fresh names from `namer`.
pub fn group_with(
    doc: &mut Document,
    nodes: &[ElementId],
    name: &str,
    namer: &mut Namer,
) -> Result<Grouped, GroupError> {
    let (scope, members) = check(doc, nodes, name)?;
    let set: FxHashSet<ElementId> = members.iter().copied().collect();
    let incoming = plan_incoming(doc, &members, &set);
    let outgoing = plan_outgoing(doc, &members, &set);
    check_dots(doc, &outgoing)?;

    let first = members[0];
    let graph = doc.add_element(scope, "nodegraph", name, Position::Before(first))?;
    for &m in &members {
        doc.move_element(m, graph, Position::Last)?;
    }

    let mut inputs = Vec::with_capacity(incoming.len());
    for inc in &incoming {
        let base = match &inc.upstream {
            Upstream::Interface(x) => x.clone(),
            Upstream::DocumentInput(source) => doc.name(*source).to_owned(),
            _ => doc.name(inc.ports[0]).to_owned(),
        };
        let iname = namer.fresh(doc, graph, &base);
        let input = doc.add_element(graph, "input", &iname, Position::Before(first))?;
        doc.set_attribute(input, "type", &inc.ty)?;
        match &inc.upstream {
            Upstream::Node(node, output) => {
                let n = doc.name(*node).to_owned();
                let target = Target::Node { node: &n, output: output.as_deref() };
                connections::connect(doc, input, target)?;
            }
            Upstream::GraphOutput(g, o) => {
                let (g, o) = (doc.name(*g).to_owned(), doc.name(*o).to_owned());
                connections::connect(doc, input, Target::GraphOutput { graph: &g, output: &o })?;
            }
            Upstream::Interface(x) => connections::connect(doc, input, Target::Interface(x))?,
            Upstream::DocumentInput(source) => copy_document_input(doc, *source, input)?,
        }
        for &port in &inc.ports {
            connections::connect(doc, port, Target::Interface(&iname))?;
        }
        inputs.push(input);
    }

    let mut outputs = Vec::with_capacity(outgoing.len());
    let mut dots = Vec::new();
    let single = outgoing.len() == 1;
    for out in &outgoing {
        let base = if single {
            "out".to_owned()
        } else {
            format!("{}_{}", doc.name(out.node), out.output.as_deref().unwrap_or("out"))
        };
        let oname = namer.fresh(doc, graph, &base);
        let output = doc.add_element(graph, "output", &oname, Position::Last)?;
        doc.set_attribute(output, "type", &out.ty)?;
        let n = doc.name(out.node).to_owned();
        connections::connect(doc, output, Target::Node { node: &n, output: out.output.as_deref() })?;
        // An `<output>` connects to a node of its scope only (`nodegraph=`
        // on an output is invalid for MaterialX too): outputs reach the
        // graph through one `dot`, the identity node, beside it.
        let mut dot: Option<String> = None;
        for &port in &out.ports {
            if doc.kind(port) == ElementKind::Output {
                let dot_name = match &dot {
                    Some(d) => d.clone(),
                    None => {
                        let d = namer.fresh(doc, scope, &format!("{name}_{oname}"));
                        let node = doc.add_element(scope, "dot", &d, Position::After(graph))?;
                        doc.set_attribute(node, "type", &out.ty)?;
                        let input = doc.add_element(node, "input", "in", Position::Last)?;
                        doc.set_attribute(input, "type", &out.ty)?;
                        connections::connect(doc, input, Target::GraphOutput { graph: name, output: &oname })?;
                        dots.push(node);
                        dot = Some(d.clone());
                        d
                    }
                };
                connections::connect(doc, port, Target::Node { node: &dot_name, output: None })?;
            } else {
                connections::connect(doc, port, Target::GraphOutput { graph: name, output: &oname })?;
            }
        }
        outputs.push(output);
    }
    Ok(Grouped { graph, inputs, outputs, dots })
}

/// The scope and the nodes in document order, or why they cannot be grouped.
fn check(doc: &Document, nodes: &[ElementId], name: &str) -> Result<(ElementId, Vec<ElementId>), GroupError> {
    let &first = nodes.first().ok_or(GroupError::Empty)?;
    for &n in nodes {
        if !doc.is_live(n) || doc.kind(n) != ElementKind::Node {
            let path = if doc.is_live(n) { doc.path(n) } else { format!("{n:?}") };
            return Err(GroupError::NotANode(path));
        }
    }
    let scope = doc.parent(first).unwrap_or(ElementId::ROOT);
    if let Some(&other) = nodes.iter().find(|&&n| doc.parent(n) != Some(scope)) {
        return Err(GroupError::NotSiblings { first: doc.path(first), other: doc.path(other) });
    }
    if !is_valid_name(name) {
        return Err(GroupError::InvalidName(name.to_owned()));
    }
    if doc.child(scope, name).is_some() {
        let scope_path = if scope == ElementId::ROOT { String::new() } else { doc.path(scope) };
        return Err(GroupError::NameTaken { name: name.to_owned(), scope: scope_path });
    }
    let set: FxHashSet<ElementId> = nodes.iter().copied().collect();
    let members = doc.children(scope).filter(|c| set.contains(c)).collect();
    Ok((scope, members))
}

/// The connections coming into the group, one entry per source, in the
/// order the inner inputs meet them.
fn plan_incoming(doc: &Document, members: &[ElementId], set: &FxHashSet<ElementId>) -> Vec<Incoming> {
    let mut incoming: Vec<Incoming> = Vec::new();
    let mut by_source: FxHashMap<(Upstream, String), usize> = FxHashMap::default();
    for &m in members {
        for input in doc.children_of_kind(m, ElementKind::Input) {
            let c = match connections::connection(doc, input) {
                Ok(Some(c)) => c,
                Ok(None) => continue,
                Err(Broken::NoSuchInterfaceInput { .. }) => {
                    // At document scope MaterialX reads the name as a
                    // document-scope `<input>`; left as it is, the binding
                    // would name an input of the new graph, so carry what
                    // MaterialX reads instead.
                    if let Some(source) = connections::document_scope_interface_input(doc, input) {
                        let ty = doc.attribute(input, "type").unwrap_or("").to_owned();
                        push_incoming(&mut incoming, &mut by_source, Upstream::DocumentInput(source), ty, input);
                    }
                    continue;
                }
                Err(_) => continue,
            };
            let upstream = match c.source {
                Source::Node { node, .. } if set.contains(&node) => continue,
                Source::Node { node, .. } => Upstream::Node(node, c.output_name.map(str::to_owned)),
                Source::GraphOutput { graph, output } => Upstream::GraphOutput(graph, output),
                Source::Interface { input: interface, .. } => {
                    Upstream::Interface(interface.element(doc).name().to_owned())
                }
                // A bare `output` names a document-scope output from any depth.
                Source::DocumentOutput { .. } => continue,
            };
            let ty = doc.attribute(input, "type").unwrap_or("").to_owned();
            push_incoming(&mut incoming, &mut by_source, upstream, ty, input);
        }
    }
    incoming
}

/// Records that inner input `port` (of type `ty`) is fed by `upstream`:
/// one interface input per source and type.
fn push_incoming(
    incoming: &mut Vec<Incoming>,
    by_source: &mut FxHashMap<(Upstream, String), usize>,
    upstream: Upstream,
    ty: String,
    port: ElementId,
) {
    let key = (upstream.clone(), ty.clone());
    match by_source.get(&key) {
        Some(&k) => incoming[k].ports.push(port),
        None => {
            by_source.insert(key, incoming.len());
            incoming.push(Incoming { upstream, ty, ports: vec![port] });
        }
    }
}

/// Gives the new interface input `input` what the document-scope
/// `<input>` `source` holds (its value and qualifiers, or its connection to
/// a document-scope node): from the graph's interface, the inner bindings
/// then read what MaterialX read through the document's. The document's
/// `<input>` stays, for whatever else names it.
fn copy_document_input(doc: &mut Document, source: ElementId, input: ElementId) -> Result<(), EditError> {
    let attrs: Vec<(String, String)> = doc
        .attributes(source)
        .filter(|(k, _)| !matches!(*k, "type" | "interfacename" | "xpos" | "ypos"))
        .map(|(k, v)| (k.to_owned(), v.to_owned()))
        .collect();
    // Whatever binding the document's input has comes along, as one update.
    let attrs: Vec<(&str, &str)> = attrs.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
    connections::rebind(doc, input, &[], &attrs)
}

/// The connections going out of the group, one entry per node output.
fn plan_outgoing(doc: &Document, members: &[ElementId], set: &FxHashSet<ElementId>) -> Vec<Outgoing> {
    let ds = Referrers::of(doc);
    let mut outgoing: Vec<Outgoing> = Vec::new();
    let mut by_output: FxHashMap<(ElementId, Option<String>), usize> = FxHashMap::default();
    for &m in members {
        for port in ds.ports_on_node(m) {
            if doc.parent(port).is_some_and(|owner| set.contains(&owner)) {
                continue;
            }
            // Which output of the node the port reads (every port found is connected to it).
            let Ok(Some(connection)) = connections::connection(doc, port) else { continue };
            let output = connection.output_name.map(str::to_owned);
            let key = (m, output.clone());
            match by_output.get(&key) {
                Some(&k) => outgoing[k].ports.push(port),
                None => {
                    let ty = output_type(doc, m, output.as_deref(), port);
                    by_output.insert(key, outgoing.len());
                    outgoing.push(Outgoing { node: m, output, ty, ports: vec![port] });
                }
            }
        }
    }
    outgoing
}

/// Every `<output>` consumer can reach the graph through a `dot` of its type.
fn check_dots(doc: &Document, outgoing: &[Outgoing]) -> Result<(), GroupError> {
    let defs = Definitions::of(doc);
    for out in outgoing {
        let Some(&port) = out.ports.iter().find(|&&p| doc.kind(p) == ElementKind::Output) else { continue };
        if !defs.nodedefs_for("dot").any(|nd| defs.nodedef_type(nd) == out.ty) {
            return Err(GroupError::OutputNeedsNode {
                node: doc.path(out.node),
                output: doc.path(port),
                ty: out.ty.clone(),
            });
        }
    }
    Ok(())
}

/// The type node `node` delivers on `output`: its own type for a
/// single-output node, else the type of that output (the instance's
/// `<output>`, or its definition's), else the consumer's type.
fn output_type(doc: &Document, node: ElementId, output: Option<&str>, consumer: ElementId) -> String {
    let own = doc.attribute(node, "type").unwrap_or("");
    if own != "multioutput" && !own.is_empty() {
        return own.to_owned();
    }
    if let Some(o) = output {
        if let Some(t) = doc.child_of_kind(node, o, ElementKind::Output).and_then(|e| doc.attribute(e, "type")) {
            return t.to_owned();
        }
        let defs = Definitions::of(doc);
        if let Some(decl) = defs.nodedef(node).and_then(|nd| defs.active_output(nd, o)) {
            if let Some(t) = decl.element(doc).type_name() {
                return t.to_owned();
            }
        }
    }
    doc.attribute(consumer, "type").unwrap_or("").to_owned()
}

/// The ports of `scope` whose `nodename` names `graph`, when no node of
/// the scope has that name: no connection (MaterialX finds no node by that
/// name), but one once a node takes the name or the graph's contents move
/// out, so a graph being dissolved or replaced drops them
/// ([`connections::disconnect_node`]).
pub(crate) fn node_references_to_graph(doc: &Document, scope: ElementId, graph: ElementId) -> Vec<ElementId> {
    if doc.child_of_kind(scope, doc.name(graph), ElementKind::Node).is_some() {
        return Vec::new();
    }
    Referrers::of(doc).referring(scope, RefKind::Node, doc.name(graph)).to_vec()
}
