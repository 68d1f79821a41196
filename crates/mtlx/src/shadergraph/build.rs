//! Building the graph: a depth-first walk upstream from the root that
//! creates each node after everything it reads, so creation order is a
//! topological order.
//!
//! A node implemented by a nodegraph becomes an *expansion*: a context in
//! which the graph's nodes are created, each `interfacename` of theirs
//! reading the instance's binding for that input. Contexts nest as deep as
//! functional graphs do; context [`TOP`] is the document itself, where
//! compound nodegraphs are simply crossed.

use super::publish::{is_editable, is_value_type};
use super::{
    GraphOutput, MAX_DEPTH, MAX_NODES, PublicInput, PublicKind, ShaderConnection, ShaderGraph, ShaderGraphError,
    ShaderInput, ShaderNode, ShaderOutput, TARGET,
};
use crate::connections::{self, Connection, Source};
use crate::definitions::{Definitions, ElementRef};
use crate::document::{Document, ElementId, ElementKind};
use crate::types::StandardType;
use rustc_hash::{FxHashMap, FxHashSet};

type Ctx = usize;

/// The document's own level.
const TOP: Ctx = 0;

/// A node implemented by a nodegraph, being expanded.
struct Expansion {
    /// The context the instance lives in.
    parent: Ctx,
    /// The node instance.
    instance: ElementRef,
    /// Its nodedef.
    nodedef: ElementRef,
    /// The nodegraph implementing it.
    graph: ElementRef,
    /// The instance's name in the graph: the prefix of its nodes' names.
    prefix: String,
    /// What the instance binds to each of its inputs, by name, once met.
    ports: FxHashMap<String, Feed>,
}

/// What an input reads.
#[derive(Clone, Debug)]
enum Feed {
    /// An output of a node of the graph.
    Out { node: usize, output: String },
    /// A public port.
    Public(usize),
    /// A value, and the element path it comes from.
    Value { value: Option<String>, path: String },
}

/// What a port's connection leads to.
enum Bound {
    /// A feed.
    Feed(Feed),
    /// An interface input with nothing behind it (a compound nodegraph's
    /// own input, not the root's): the input keeps the interface's value.
    Unbound(ElementRef),
    /// No connection.
    None,
}

/// What a node element became.
#[derive(Clone, Debug)]
enum Made {
    Node(usize),
    Expanded(Ctx),
    /// Elided: what its output carries.
    Elided(Feed),
}

enum State {
    InProgress,
    Done(Made),
}

pub(super) struct Builder<'a> {
    doc: &'a Document,
    defs: Definitions<'a>,
    nodes: Vec<ShaderNode>,
    public: Vec<PublicInput>,
    /// Index `c` holds context `c`; [`TOP`] has none.
    expansions: Vec<Option<Expansion>>,
    states: FxHashMap<(Ctx, ElementRef), State>,
    /// The geometric node of each geometric property, per context.
    geom_nodes: FxHashMap<Ctx, FxHashMap<String, usize>>,
    sockets: FxHashMap<String, usize>,
    names: FxHashSet<String>,
    root_node: Option<ElementRef>,
    root_graph: Option<ElementRef>,
    depth: usize,
    /// The nodegraph implementing each nodedef met, if any (the look-up
    /// resolves the target's inheritance each time).
    graph_implementations: FxHashMap<ElementRef, Option<ElementRef>>,
    /// The nodedef of each node element met: a node of a functional graph
    /// is made again in every expansion of that graph.
    nodedefs: FxHashMap<ElementRef, Option<ElementRef>>,
}

type Result<T> = std::result::Result<T, ShaderGraphError>;

/// A value as MaterialX prints it (`0.0, 0.0` reads back as `0, 0`); text
/// of a type without a standard reading is kept as written.
fn normalized(type_name: &str, value: Option<&str>) -> Option<String> {
    let text = value?;
    let printed = StandardType::from_name(type_name).and_then(|t| t.parse_value(text).ok()).map(|v| v.to_string());
    Some(printed.unwrap_or_else(|| text.to_owned()))
}

impl<'a> Builder<'a> {
    pub(super) fn new(doc: &'a Document) -> Builder<'a> {
        Builder {
            doc,
            defs: Definitions::of(doc),
            nodes: Vec::new(),
            public: Vec::new(),
            expansions: vec![None],
            states: FxHashMap::default(),
            geom_nodes: FxHashMap::default(),
            sockets: FxHashMap::default(),
            names: FxHashSet::default(),
            root_node: None,
            root_graph: None,
            depth: 0,
            graph_implementations: FxHashMap::default(),
            nodedefs: FxHashMap::default(),
        }
    }

    pub(super) fn build(mut self, element: ElementId) -> Result<ShaderGraph> {
        let doc = self.doc;
        let root = ElementRef::local(element);
        let mut outputs = Vec::new();
        match doc.kind(element) {
            ElementKind::Node => {
                self.root_node = Some(root);
                let nodedef = self.nodedef(root)?;
                for out in self.defs.active_outputs(nodedef) {
                    let o = out.element(doc);
                    let feed = self.node_output(TOP, root, Some(o.name()))?;
                    outputs.push(self.graph_output(o.name(), o.type_name().unwrap_or(""), doc.path(element), feed));
                }
            }
            ElementKind::Output => {
                if let Some(parent) = doc.parent(element).filter(|&p| doc.kind(p) == ElementKind::NodeGraph) {
                    self.root_graph = Some(ElementRef::local(parent));
                }
                let feed = self.port_feed(TOP, root)?;
                let o = doc.element(element);
                outputs.push(self.graph_output(o.name(), o.type_name().unwrap_or(""), doc.path(element), feed));
            }
            _ => return Err(ShaderGraphError::NotRenderable(doc.path(element))),
        }
        let mut graph =
            ShaderGraph { element: doc.path(element), nodes: self.nodes, public_inputs: self.public, outputs };
        prune(&mut graph);
        Ok(graph)
    }

    fn graph_output(&self, name: &str, type_name: &str, path: String, feed: Feed) -> GraphOutput {
        let (connection, value) = match feed {
            Feed::Out { node, output } => (Some(self.upstream(node, output)), None),
            Feed::Public(p) => (None, self.public[p].value.clone()),
            Feed::Value { value, .. } => (None, value),
        };
        GraphOutput { name: name.to_owned(), type_name: type_name.to_owned(), path, connection, value }
    }

    fn upstream(&self, node: usize, output: String) -> ShaderConnection {
        ShaderConnection { node, node_name: self.nodes[node].name.clone(), output }
    }

    /// Whether context `ctx` or one it nests in is an expansion of `graph`.
    fn expanding(&self, mut ctx: Ctx, graph: ElementRef) -> bool {
        while let Some(Some(e)) = self.expansions.get(ctx) {
            if e.graph == graph {
                return true;
            }
            ctx = e.parent;
        }
        false
    }

    fn path(&self, r: ElementRef) -> String {
        r.doc(self.doc).path(r.id)
    }

    fn nodedef(&mut self, node: ElementRef) -> Result<ElementRef> {
        let defs = self.defs;
        let nodedef =
            *self.nodedefs.entry(node).or_insert_with(|| defs.nodedef_match(node, "", false).map(|m| m.nodedef));
        nodedef.ok_or_else(|| ShaderGraphError::NoNodeDef(self.path(node)))
    }

    fn unique_name(&mut self, wanted: String) -> String {
        if self.names.insert(wanted.clone()) {
            return wanted;
        }
        let mut n = 2;
        loop {
            let candidate = format!("{wanted}_{n}");
            if self.names.insert(candidate.clone()) {
                return candidate;
            }
            n += 1;
        }
    }

    fn node_name(&mut self, ctx: Ctx, node: ElementRef) -> String {
        let wanted = match &self.expansions[ctx] {
            None => self.path(node),
            Some(e) => format!("{}/{}", e.prefix, node.doc(self.doc).name(node.id)),
        };
        self.unique_name(wanted)
    }

    /// Creates (once per context) what node element `node` becomes.
    fn make(&mut self, ctx: Ctx, node: ElementRef) -> Result<Made> {
        match self.states.get(&(ctx, node)) {
            Some(State::Done(made)) => return Ok(made.clone()),
            Some(State::InProgress) => return Err(ShaderGraphError::Cycle(self.path(node))),
            None => {}
        }
        if self.depth >= MAX_DEPTH {
            return Err(ShaderGraphError::TooDeep(self.path(node)));
        }
        if self.nodes.len() + self.expansions.len() >= MAX_NODES {
            return Err(ShaderGraphError::TooLarge(self.path(node)));
        }
        self.depth += 1;
        self.states.insert((ctx, node), State::InProgress);
        let made = self.create(ctx, node);
        self.depth -= 1;
        let made = made?;
        self.states.insert((ctx, node), State::Done(made.clone()));
        Ok(made)
    }

    fn create(&mut self, ctx: Ctx, node: ElementRef) -> Result<Made> {
        let doc = self.doc;
        let defs = self.defs;
        let nodedef = self.nodedef(node)?;
        let nd = nodedef.element(doc);
        let category = nd.attribute("node").unwrap_or_else(|| node.doc(doc).category(node.id));
        let graph = *self.graph_implementations.entry(nodedef).or_insert_with(|| {
            defs.implementation(nodedef, TARGET).filter(|i| i.doc(doc).kind(i.id) == ElementKind::NodeGraph)
        });
        if let Some(graph) = graph {
            // A graph that instantiates itself, directly or through other
            // definitions, would expand without end: each expansion is a new
            // context, so the in-progress mark does not see it.
            if self.expanding(ctx, graph) {
                return Err(ShaderGraphError::Cycle(self.path(node)));
            }
            let prefix = self.node_name(ctx, node);
            let c = self.expansions.len();
            self.expansions.push(Some(Expansion {
                parent: ctx,
                instance: node,
                nodedef,
                graph,
                prefix,
                ports: FxHashMap::default(),
            }));
            // MaterialX builds every input of the instance, used inside or not.
            for decl in defs.active_inputs(nodedef) {
                self.instance_port(c, decl)?;
            }
            return Ok(Made::Expanded(c));
        }
        let elided_input = match category {
            "constant" => Some("value"),
            "dot" if defs.active_input(nodedef, "in").and_then(|d| d.element(doc).type_name()) == Some("filename") => {
                Some("in")
            }
            _ => None,
        };
        if let Some(decl) = elided_input.and_then(|name| defs.active_input(nodedef, name)) {
            return Ok(Made::Elided(self.input_feed(ctx, node, decl)?));
        }

        let decls = defs.active_inputs(nodedef);
        let mut feeds = Vec::with_capacity(decls.len());
        for &decl in &decls {
            feeds.push(self.input_feed(ctx, node, decl)?);
        }
        let index = self.nodes.len();
        let name = self.node_name(ctx, node);
        let is_root = ctx == TOP && self.root_node == Some(node);
        let mut inputs = Vec::with_capacity(decls.len());
        for (i, (decl, feed)) in decls.into_iter().zip(feeds).enumerate() {
            let d = decl.element(doc);
            let (input_name, type_name) = (d.name(), d.type_name().unwrap_or(""));
            let mut input = ShaderInput {
                name: input_name.to_owned(),
                type_name: type_name.to_owned(),
                value: None,
                connection: None,
                public: false,
                path: None,
            };
            match feed {
                Feed::Out { node: up, output } => input.connection = Some(self.upstream(up, output)),
                Feed::Public(p) => self.read_public(&mut input, p, (index, i)),
                Feed::Value { value, path } => {
                    let publish = if is_root {
                        true
                    } else if ctx == TOP {
                        is_editable(nd.name(), category, input_name, type_name)
                    } else {
                        // Inside an expansion, only file textures' files.
                        type_name == "filename"
                    };
                    if publish {
                        let path = if is_root { self.root_input_path(node, decl, path) } else { path };
                        let kind = match (is_root, ctx == TOP) {
                            (true, _) => PublicKind::RootInput,
                            (false, true) => PublicKind::NodeInput,
                            (false, false) => PublicKind::FileInput,
                        };
                        let uniform = format!("{}_{}", node.doc(doc).name(node.id), input_name);
                        let p = self.add_public(path, uniform, type_name, value, kind);
                        self.read_public(&mut input, p, (index, i));
                    } else {
                        input.value = normalized(type_name, value.as_deref());
                        input.path = Some(path);
                    }
                }
            }
            inputs.push(input);
        }
        let outputs = self.shader_outputs(nodedef);
        self.nodes.push(ShaderNode {
            name,
            category: node.doc(doc).category(node.id).to_owned(),
            nodedef: Some(nd.name().to_owned()),
            source: Some(self.path(node)),
            inputs,
            outputs,
        });
        Ok(Made::Node(index))
    }

    fn add_public(
        &mut self,
        path: String,
        name: String,
        type_name: &str,
        value: Option<String>,
        kind: PublicKind,
    ) -> usize {
        let value = normalized(type_name, value.as_deref());
        self.public.push(PublicInput { path, name, type_name: type_name.to_owned(), value, kind, readers: Vec::new() });
        self.public.len() - 1
    }

    fn read_public(&mut self, input: &mut ShaderInput, port: usize, reader: (usize, usize)) {
        let p = &mut self.public[port];
        p.readers.push(reader);
        input.public = true;
        input.value = p.value.clone();
        input.path = Some(p.path.clone());
    }

    /// The path MaterialX gives an unconnected input of the root node: the
    /// input's own when authored; otherwise a shader node's
    /// `node/input`, any other node's nodedef input path.
    fn root_input_path(&self, node: ElementRef, decl: ElementRef, fed: String) -> String {
        let d = node.doc(self.doc);
        let name = decl.element(self.doc).name();
        if d.child_of_kind(node.id, name, ElementKind::Input).is_some()
            || d.attribute(node.id, "type") == Some("surfaceshader")
        {
            fed
        } else {
            self.path(decl)
        }
    }

    /// What input `decl` (of `node`'s definition) of node `node` reads in
    /// context `ctx`.
    fn input_feed(&mut self, ctx: Ctx, node: ElementRef, decl: ElementRef) -> Result<Feed> {
        let doc = self.doc;
        let d = node.doc(doc);
        let de = decl.element(doc);
        let name = de.name();
        let geomprop = de.nonempty("defaultgeomprop");
        let Some(input) = d.child_of_kind(node.id, name, ElementKind::Input) else {
            if let Some(gp) = geomprop {
                return self.geom_feed(ctx, gp, de.type_name().unwrap_or(""), node, name);
            }
            return Ok(Feed::Value {
                value: de.attribute("value").map(str::to_owned),
                path: format!("{}/{}", d.path(node.id), name),
            });
        };
        let port = ElementRef { in_library: node.in_library, id: input };
        match self.bound(ctx, port)? {
            Bound::Feed(feed) => Ok(feed),
            // MaterialX gives an input not connected by `nodename` its
            // definition's geometric default even when it has a value.
            _ if geomprop.is_some() => {
                self.geom_feed(ctx, geomprop.unwrap_or_default(), de.type_name().unwrap_or(""), node, name)
            }
            Bound::Unbound(iface) => {
                let ie = iface.element(doc);
                if let Some(gp) = ie.nonempty("defaultgeomprop") {
                    return self.geom_feed(ctx, gp, ie.type_name().unwrap_or(""), node, name);
                }
                Ok(Feed::Value { value: ie.attribute("value").map(str::to_owned), path: self.path(iface) })
            }
            Bound::None => Ok(Feed::Value {
                value: d.attribute(input, "value").or_else(|| de.attribute("value")).map(str::to_owned),
                path: d.path(input),
            }),
        }
    }

    /// What the connection of `port` (an input or output) leads to.
    fn bound(&mut self, ctx: Ctx, port: ElementRef) -> Result<Bound> {
        let d = port.doc(self.doc);
        let connection = connections::connection(d, port.id)
            .map_err(|problem| ShaderGraphError::Broken { port: d.path(port.id), problem })?;
        match connection {
            Some(c) => self.source_feed(ctx, port.in_library, &c),
            None => Ok(Bound::None),
        }
    }

    fn source_feed(&mut self, ctx: Ctx, in_library: bool, c: &Connection<'_>) -> Result<Bound> {
        // Connections are resolved within the port's own document.
        let frame = |id: ElementId| ElementRef { in_library, id };
        let output_name = c.output_name.map(str::to_owned);
        Ok(match c.source {
            Source::Interface { graph, input } => {
                let input = if in_library { ElementRef::library(input.id) } else { input };
                self.interface_feed(ctx, frame(graph), input)?
            }
            Source::Node { node, .. } => Bound::Feed(self.node_output(ctx, frame(node), output_name.as_deref())?),
            Source::GraphOutput { output, .. } | Source::DocumentOutput { output } => {
                Bound::Feed(self.port_feed(ctx, frame(output))?)
            }
        })
    }

    /// What interface input `iface` of `graph` carries in context `ctx`:
    /// the instance's binding inside an expansion; what the interface input
    /// is connected to (through the interfaces of nested compound graphs);
    /// the root's interface socket; else the interface input itself,
    /// unbound.
    fn interface_feed(&mut self, ctx: Ctx, graph: ElementRef, iface: ElementRef) -> Result<Bound> {
        if self.expansions[ctx].as_ref().is_some_and(|e| e.graph == graph) {
            return self.instance_port(ctx, iface).map(Bound::Feed);
        }
        let d = iface.doc(self.doc);
        let own = d.parent(iface.id).is_some_and(|p| d.kind(p) == ElementKind::NodeGraph);
        if own {
            match self.bound(ctx, iface)? {
                Bound::None => {}
                found => return Ok(found),
            }
        }
        if ctx == TOP && self.root_graph == Some(graph) {
            let e = iface.element(self.doc);
            let p = match self.sockets.get(e.name()) {
                Some(&p) => p,
                None => {
                    let value = e.attribute("value").map(str::to_owned);
                    let p = self.add_public(
                        self.path(iface),
                        e.name().to_owned(),
                        e.type_name().unwrap_or(""),
                        value,
                        PublicKind::Interface,
                    );
                    self.sockets.insert(e.name().to_owned(), p);
                    p
                }
            };
            return Ok(Bound::Feed(Feed::Public(p)));
        }
        Ok(Bound::Unbound(iface))
    }

    /// What the instance expanded in context `c` binds to its input named
    /// like `decl`: resolved in the instance's own context, and public when
    /// that is the top level and nothing is connected.
    fn instance_port(&mut self, c: Ctx, decl: ElementRef) -> Result<Feed> {
        let doc = self.doc;
        let name = decl.element(doc).name();
        let Some(e) = self.expansions[c].as_ref() else { unreachable_top() };
        if let Some(feed) = e.ports.get(name) {
            return Ok(feed.clone());
        }
        let (parent, instance, nodedef) = (e.parent, e.instance, e.nodedef);
        let decl = self.defs.active_input(nodedef, name).unwrap_or(decl);
        let mut feed = self.input_feed(parent, instance, decl)?;
        let type_name = decl.element(doc).type_name().unwrap_or("");
        if let Feed::Value { value, path } = &feed {
            let is_root = self.root_node == Some(instance);
            let publish = match (is_root, parent == TOP) {
                (true, _) => true,
                (false, true) => is_value_type(type_name),
                (false, false) => type_name == "filename",
            };
            if publish {
                let path = if is_root { self.root_input_path(instance, decl, path.clone()) } else { path.clone() };
                let kind = match (is_root, parent == TOP) {
                    (true, _) => PublicKind::RootInput,
                    (false, true) => PublicKind::GraphNodeInput,
                    (false, false) => PublicKind::FileInput,
                };
                let uniform = format!("{}_{}", instance.doc(doc).name(instance.id), name);
                feed = Feed::Public(self.add_public(path, uniform, type_name, value.clone(), kind));
            }
        }
        if let Some(e) = self.expansions[c].as_mut() {
            e.ports.insert(name.to_owned(), feed.clone());
        }
        Ok(feed)
    }

    /// What output `output_name` (default: the first) of node `node` carries.
    fn node_output(&mut self, ctx: Ctx, node: ElementRef, output_name: Option<&str>) -> Result<Feed> {
        match self.make(ctx, node)? {
            Made::Node(i) => {
                let output = output_name.map_or_else(|| self.first_output(i), str::to_owned);
                Ok(Feed::Out { node: i, output })
            }
            Made::Expanded(c) => {
                let Some(e) = self.expansions[c].as_ref() else { unreachable_top() };
                let graph = e.graph;
                let gd = graph.doc(self.doc);
                let output = match output_name {
                    Some(o) => gd.child_of_kind(graph.id, o, ElementKind::Output),
                    None => gd.children_of_kind(graph.id, ElementKind::Output).next(),
                }
                .ok_or_else(|| ShaderGraphError::NoGraphOutput {
                    graph: gd.path(graph.id),
                    output: output_name.unwrap_or("").to_owned(),
                })?;
                self.port_feed(c, ElementRef { in_library: graph.in_library, id: output })
            }
            Made::Elided(feed) => Ok(feed),
        }
    }

    /// What an output element carries.
    fn port_feed(&mut self, ctx: Ctx, port: ElementRef) -> Result<Feed> {
        match self.bound(ctx, port)? {
            Bound::Feed(feed) => Ok(feed),
            Bound::Unbound(iface) => Ok(Feed::Value {
                value: iface.element(self.doc).attribute("value").map(str::to_owned),
                path: self.path(iface),
            }),
            Bound::None => Ok(Feed::Value {
                value: port.element(self.doc).attribute("value").map(str::to_owned),
                path: self.path(port),
            }),
        }
    }

    /// The geometric node `geomprop_<NAME>` of context `ctx` (one per
    /// context, as MaterialX makes one per shader graph).
    fn geom_feed(&mut self, ctx: Ctx, geomprop: &str, type_name: &str, node: ElementRef, input: &str) -> Result<Feed> {
        if let Some(&i) = self.geom_nodes.get(&ctx).and_then(|made| made.get(geomprop)) {
            return Ok(Feed::Out { node: i, output: self.first_output(i) });
        }
        let doc = self.doc;
        let problem = |problem: String| ShaderGraphError::GeomProp {
            name: geomprop.to_owned(),
            port: format!("{}/{}", node.doc(doc).path(node.id), input),
            problem,
        };
        let def = self.defs.geompropdef(geomprop).ok_or_else(|| problem("no such geompropdef".to_owned()))?;
        let gpd = def.element(doc);
        let category = gpd.nonempty("geomprop").unwrap_or("");
        let nd_name = format!("ND_{category}_{type_name}");
        let nodedef = self
            .defs
            .nodedef_named(ElementRef::local(ElementId::ROOT), &nd_name)
            .ok_or_else(|| problem(format!("no nodedef '{nd_name}'")))?;
        let gpd_path = gpd.path();
        let index = self.nodes.len();
        let mut inputs = Vec::new();
        for (i, decl) in self.defs.active_inputs(nodedef).into_iter().enumerate() {
            let de = decl.element(doc);
            let (name, ty) = (de.name(), de.type_name().unwrap_or(""));
            let set = match name {
                "space" | "index" => gpd.nonempty(name),
                _ => None,
            };
            let mut shader_input = ShaderInput {
                name: name.to_owned(),
                type_name: ty.to_owned(),
                value: normalized(ty, set.or_else(|| de.attribute("value"))),
                connection: None,
                public: false,
                path: set.map(|_| gpd_path.clone()),
            };
            if set.is_some() && ctx == TOP && is_editable(&nd_name, category, name, ty) {
                let uniform = format!("geomprop_{geomprop}_{name}");
                let p =
                    self.add_public(gpd_path.clone(), uniform, ty, shader_input.value.clone(), PublicKind::GeomProp);
                self.read_public(&mut shader_input, p, (index, i));
            }
            inputs.push(shader_input);
        }
        let outputs = self.shader_outputs(nodedef);
        let wanted = match &self.expansions[ctx] {
            None => format!("geomprop_{geomprop}"),
            Some(e) => format!("{}/geomprop_{geomprop}", e.prefix),
        };
        let name = self.unique_name(wanted);
        self.nodes.push(ShaderNode {
            name,
            category: category.to_owned(),
            nodedef: Some(nd_name),
            source: None,
            inputs,
            outputs,
        });
        self.geom_nodes.entry(ctx).or_default().insert(geomprop.to_owned(), index);
        Ok(Feed::Out { node: index, output: self.first_output(index) })
    }

    fn first_output(&self, node: usize) -> String {
        self.nodes[node].outputs.first().map_or_else(|| "out".to_owned(), |o| o.name.clone())
    }

    /// The outputs nodes of definition `nodedef` get.
    fn shader_outputs(&self, nodedef: ElementRef) -> Vec<ShaderOutput> {
        let doc = self.doc;
        let outputs = self.defs.active_outputs(nodedef).into_iter().map(|o| {
            let o = o.element(doc);
            ShaderOutput { name: o.name().to_owned(), type_name: o.type_name().unwrap_or("").to_owned() }
        });
        outputs.collect()
    }
}

/// Context [`TOP`] is never an expansion; every other one is.
fn unreachable_top() -> ! {
    unreachable!("an expansion context always holds its expansion")
}

/// Drops the nodes that feed no root (those that only fed an input of a
/// graph-implemented node that its graph does not use), renumbering
/// connections and readers. Public inputs stay: MaterialX publishes them.
fn prune(graph: &mut ShaderGraph) {
    let mut used = vec![false; graph.nodes.len()];
    let mut stack: Vec<usize> = graph.outputs.iter().filter_map(|o| o.connection.as_ref().map(|c| c.node)).collect();
    while let Some(n) = stack.pop() {
        if std::mem::replace(&mut used[n], true) {
            continue;
        }
        stack.extend(graph.nodes[n].inputs.iter().filter_map(|i| i.connection.as_ref().map(|c| c.node)));
    }
    if used.iter().all(|&u| u) {
        return;
    }
    let mut renumber = vec![usize::MAX; used.len()];
    let mut kept = 0;
    for (i, &u) in used.iter().enumerate() {
        if u {
            renumber[i] = kept;
            kept += 1;
        }
    }
    let nodes = std::mem::take(&mut graph.nodes);
    graph.nodes = nodes.into_iter().enumerate().filter(|(i, _)| used[*i]).map(|(_, n)| n).collect();
    let fix = |c: &mut Option<ShaderConnection>| {
        if let Some(u) = c {
            u.node = renumber[u.node];
        }
    };
    for node in &mut graph.nodes {
        for input in &mut node.inputs {
            fix(&mut input.connection);
        }
    }
    for output in &mut graph.outputs {
        fix(&mut output.connection);
    }
    for port in &mut graph.public_inputs {
        port.readers.retain(|&(n, _)| used[n]);
        for reader in &mut port.readers {
            reader.0 = renumber[reader.0];
        }
    }
}
