//! Flattening: node instances into the contents of their functional

use super::group;
use super::namer::{self, Namer};
use crate::connections::{self, Referrers, Source, Target};
use crate::definitions::{Definitions, ElementRef};
use crate::document::{Document, EditError, ElementId, ElementKind, Position, Sym};
use rustc_hash::{FxHashMap, FxHashSet};
use std::rc::Rc;
use std::sync::Arc;

/// Attributes that bind a port: a value, or one connection (the
/// connections module's binding attributes).
const VALUE_OR_CONNECTION: [&str; 5] = connections::VALUE_OR_CONNECTION;
/// What a port's new binding replaces: a value, a connection, or a
/// geometric property standing for one.
const BINDING_OR_GEOMPROP: [&str; 6] = [
    VALUE_OR_CONNECTION[0],
    VALUE_OR_CONNECTION[1],
    VALUE_OR_CONNECTION[2],
    VALUE_OR_CONNECTION[3],
    VALUE_OR_CONNECTION[4],
    "defaultgeomprop",
];
/// Attributes that travel with a binding.
const QUALIFIERS: [&str; 3] = ["colorspace", "unit", "unittype"];
/// [`VALUE_OR_CONNECTION`] then [`QUALIFIERS`], by symbol, in that order.
/// (The symbols are the same in every document; a test checks that each
/// is its name's.)
const CARRIED: [(Sym, &str); 8] = [
    (Sym::NODENAME, VALUE_OR_CONNECTION[0]),
    (Sym::NODEGRAPH, VALUE_OR_CONNECTION[1]),
    (Sym::OUTPUT, VALUE_OR_CONNECTION[2]),
    (Sym::INTERFACENAME, VALUE_OR_CONNECTION[3]),
    (Sym::VALUE, VALUE_OR_CONNECTION[4]),
    (Sym::COLORSPACE, QUALIFIERS[0]),
    (Sym::UNIT, QUALIFIERS[1]),
    (Sym::UNITTYPE, QUALIFIERS[2]),
];

/// Why a flattening was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum FlattenError {
    /// The element to flatten is not a node.
    #[error("'{0}' is not a node")]
    NotANode(String),
    /// The node's implementation is not a nodegraph (or it has none).
    #[error("node '{0}' has no nodegraph implementation")]
    NotGraphImplemented(String),
    /// The element to dissolve is not a compound nodegraph.
    #[error("'{0}' is not a compound nodegraph")]
    NotCompound(String),
    /// A port asks for an output the implementation does not have.
    #[error("'{port}' asks for output '{output}' of '{node}', which its implementation '{graph}' does not have")]
    NoSuchOutput {
        /// The downstream port's path.
        port: String,
        /// The output it names.
        output: String,
        /// The node being flattened.
        node: String,
        /// The implementation graph.
        graph: String,
    },
    /// The implementation instantiates, directly or not, the node it implements.
    #[error("node '{node}' is implemented by '{graph}', which instantiates it again: flattening would never end")]
    Recursive {
        /// The node being flattened.
        node: String,
        /// The implementation graph.
        graph: String,
    },
    /// The flattened document would pass the element budget
    /// ([`Flattener::with_element_limit`]): definitions whose graphs hold
    /// several instances of the next definition down grow exponentially.
    #[error(
        "flattening '{node}' takes the document past {limit} elements: its definitions expand without bound in \
         practice (each level holding several instances of the next?)"
    )]
    TooLarge {
        /// The node whose expansion passed the budget.
        node: String,
        /// The budget, in element slots.
        limit: usize,
    },
    /// An edit failed.
    #[error(transparent)]
    Edit(#[from] EditError),
}

/// What a flattening did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FlattenSummary {
    /// Node instances replaced by their implementation's contents.
    pub nodes_flattened: usize,
    /// Compound nodegraphs dissolved into their parent scope.
    pub nodegraphs_dissolved: usize,
    /// Top-level elements created (copies, geometric-property nodes, outputs).
    pub elements_created: usize,
    /// Inputs bound to an interface input that carries no value, given
    /// their type's zero so the document stays valid.
    pub values_filled: usize,
}

/// A binding of a port, captured before the edits that move it elsewhere.
#[derive(Debug, Clone, Default)]
struct Binding {
    /// Binding attributes and qualifiers, in a fixed order.
    attrs: Vec<(&'static str, String)>,
    /// A `defaultgeomprop` that stands for the port's value.
    geomprop: Option<String>,
}

impl Binding {
    fn of(doc: &Document, port: ElementId) -> Binding {
        // One pass over the port's few attributes, each matched by symbol
        // against the fixed list (whose symbols are the same in every
        // document), rather than a look-up of every name on the list.
        let mut found: [Option<&str>; CARRIED.len()] = [None; CARRIED.len()];
        for (sym, v) in doc.attribute_symbols(port) {
            let Some(at) = CARRIED.iter().position(|&(fixed, _)| fixed == sym) else { continue };
            // An empty reference binds nothing: never carry it along. A
            // repeated attribute counts once, as a look-up finds the first.
            if (v.is_empty() && sym != Sym::VALUE) || found[at].is_some() {
                continue;
            }
            found[at] = Some(v);
        }
        let mut attrs: Vec<(&'static str, String)> =
            CARRIED.iter().zip(found).filter_map(|(&(_, name), v)| Some((name, v?.to_owned()))).collect();
        // A connection wins; then a geometric property (a nodedef input may
        // carry both `value` and `defaultgeomprop`: the property is what
        // MaterialX uses); then the value.
        let connected = attrs.iter().any(|(k, _)| connections::BINDING_ATTRIBUTES.contains(k));
        let geomprop = if connected {
            None
        } else {
            doc.attribute(port, "defaultgeomprop").filter(|g| !g.is_empty()).map(str::to_owned)
        };
        if geomprop.is_some() {
            attrs.retain(|(k, _)| *k != "value");
        }
        Binding { attrs, geomprop }
    }

    /// Only the value and its qualifiers (what an unconnected output offers).
    fn value_only(mut self) -> Binding {
        self.attrs.retain(|(k, _)| *k == "value" || QUALIFIERS.contains(k));
        self
    }
}

/// What an output of a graph delivers.
#[derive(Debug, Clone)]
enum Feed {
    /// An output of a node of the graph (`output` for one of several).
    Node { name: String, output: Option<String> },
    /// An output of a nodegraph nested in the graph.
    Graph { name: String, output: String },
    /// No connection: a value, or nothing.
    Value(Binding),
}

impl Feed {
    fn of(doc: &Document, output: ElementId) -> Feed {
        match connections::connection(doc, output) {
            Ok(Some(c)) => match c.source {
                Source::Node { node, .. } => {
                    Feed::Node { name: doc.name(node).to_owned(), output: c.output_name.map(str::to_owned) }
                }
                Source::GraphOutput { graph, output } => {
                    Feed::Graph { name: doc.name(graph).to_owned(), output: doc.name(output).to_owned() }
                }
                Source::Interface { .. } | Source::DocumentOutput { .. } => {
                    Feed::Value(Binding::of(doc, output).value_only())
                }
            },
            Ok(None) | Err(_) => Feed::Value(Binding::of(doc, output).value_only()),
        }
    }
}

/// Whether flattening a node removes it.
#[derive(Copy, Clone, PartialEq, Eq, Debug)]
enum Keep {
    /// The node is replaced by its copy.
    Nothing,
    /// The node stays (a root); its downstream ports move to the copy.
    Node,
}

/// A functional graph, ready to be copied: its document, its items and
/// what each of its outputs delivers.
struct Template {
    doc: Arc<Document>,
    graph: ElementId,
    /// Nodes and nested nodegraphs, in order.
    items: Vec<ElementId>,
    /// Item name → its place in `items` (the last of a name, should two
    /// share one), for the new names of an expansion ([`Renames`]).
    item_index: FxHashMap<String, usize>,
    /// Output name → feed, and the first output's name.
    feeds: FxHashMap<String, Feed>,
    first_output: Option<String>,
    /// Whether the items hold definitions (a nodedef, an implementation, a
    /// functional nodegraph...), which a copy adds to the document.
    defines: bool,
    /// How many ports the items hold: what a copy may add to the
    /// connection index.
    ports: usize,
}

/// Flattens nodes and nodegraphs, remembering across calls the names it
/// issued, the graphs it has prepared for copying and the
/// geometric-property nodes it has made.
#[derive(Default)]
pub struct Flattener {
    namer: Namer,
    templates: FxHashMap<ElementRef, Rc<Template>>,
    defaults: FxHashMap<ElementRef, Rc<FxHashMap<String, Binding>>>,
    geom_nodes: FxHashMap<(ElementId, String, String), ElementId>,
    /// Nodes of the scope being flattened with their definition and
    /// graph implementation (or none), resolved before its first edit.
    resolved: FxHashMap<ElementId, Option<(ElementRef, ElementRef)>>,
    /// Set once a copy has brought definitions into the document: from
    /// then on every node is resolved when it is expanded.
    resolved_stale: bool,
    /// Namespace-qualified node categories: whether one of their nodedefs
    /// (or the plain category's) is graph-implemented. Like the next, it
    /// holds for one call (the document, and its definitions, may change
    /// between calls) until a copy brings definitions.
    graph_categories: FxHashMap<String, bool>,
    /// The same for categories without a namespace, by symbol (symbols
    /// are the document's own).
    graph_category_symbols: FxHashMap<Sym, bool>,
    /// For nodes made by flattening: the expansion they came from, to stop
    /// a definition that instantiates itself.
    chain_of: FxHashMap<ElementId, usize>,
    /// Expansions: (graph expanded, the expansion it happened in).
    chains: Vec<(ElementRef, Option<usize>)>,
    /// The most element slots the document may reach: set by
    /// [`Flattener::with_element_limit`], else on first use from the
    /// document's size (see [`DEFAULT_GROWTH`]).
    element_limit: Option<usize>,
    summary: FlattenSummary,
}

/// By default a flattening may take a document to this many times its
/// size, plus [`DEFAULT_HEADROOM`] elements: far beyond what real libraries
/// need (the corpus grows by at most a few times), and a stop, with an
/// error, for definitions that double at every level.
pub const DEFAULT_GROWTH: usize = 8;
/// See [`DEFAULT_GROWTH`].
pub const DEFAULT_HEADROOM: usize = 1_000_000;

impl Flattener {
    /// A flattener with no memory.
    pub fn new() -> Flattener {
        Flattener::default()
    }

    /// A flattener that refuses to take a document past `limit` element
    /// slots (removed elements count until the document is rebuilt).
    pub fn with_element_limit(limit: usize) -> Flattener {
        Flattener { element_limit: Some(limit), ..Flattener::default() }
    }

    /// What this flattener has done so far.
    pub fn summary(&self) -> FlattenSummary {
        self.summary
    }

    /// Flattens node instance `node`: replaces it by a copy of its
    /// functional nodegraph's contents (one level: nodes of the copy that
    /// are themselves implemented by nodegraphs stay as they are). Returns
    /// the top-level elements made.
    pub fn flatten_node(&mut self, doc: &mut Document, node: ElementId) -> Result<Vec<ElementId>, FlattenError> {
        if !doc.is_live(node) || doc.kind(node) != ElementKind::Node {
            return Err(FlattenError::NotANode(doc_path(doc, node)));
        }
        self.forget_categories();
        self.expand(doc, node, Keep::Nothing)?.ok_or_else(|| FlattenError::NotGraphImplemented(doc.path(node)))
    }

    /// Flattens every node whose implementation is a nodegraph, at document
    /// scope and in every compound nodegraph, recursively (the copies
    /// included), until none is left.
    pub fn flatten_all_nodes(&mut self, doc: &mut Document) -> Result<FlattenSummary, FlattenError> {
        let before = self.summary;
        self.forget_categories();
        let done = self.flatten_scopes(doc);
        // Resolutions hold for one scan only: never carry them to a later call.
        self.resolved.clear();
        done?;
        Ok(self.since(before))
    }

    fn flatten_scopes(&mut self, doc: &mut Document) -> Result<(), FlattenError> {
        let mut scopes = vec![ElementId::ROOT];
        while let Some(scope) = scopes.pop() {
            if !doc.is_live(scope) {
                continue;
            }
            let defs = Definitions::of(doc);
            let mut work: Vec<ElementId> = Vec::new();
            let mut kept: Vec<ElementId> = Vec::new();
            let mut inner: Vec<ElementId> = Vec::new();
            // One pass over the scope, keeping only the nodes that may be
            // graph-implemented: on a large document most are not, and
            // each child is looked at once.
            //
            // Their definitions are resolved here, before any edit of the
            // scope: the definitions' caches hold between edits only, and
            // what an expansion changes (copies, and the bindings of the
            // ports it reconnects) decides no other node's definition,
            // unless a copy brings definitions of its own (`resolved_stale`).
            self.resolved.clear();
            for c in doc.children_with_trivia(scope) {
                match doc.kind(c) {
                    ElementKind::Node if !self.may_be_graph_implemented(doc, c) => {}
                    ElementKind::Node
                        if !self.resolved_stale && {
                            let r = self.resolve(doc, c);
                            self.resolved.insert(c, r);
                            r.is_none()
                        } => {}
                    // A material node at document scope is a root: replacing
                    // it would lose the root. What feeds it is flattened, and
                    // what it feeds gets a flattened copy of it.
                    ElementKind::Node if scope == ElementId::ROOT && is_material(doc, c) => kept.push(c),
                    ElementKind::Node => work.push(c),
                    ElementKind::NodeGraph if !defs.is_functional(ElementRef::local(c)) => inner.push(c),
                    _ => {}
                }
            }
            let stale_before = self.resolved_stale;
            // The copies' ports go into the connection index: sized for
            // them once, not grown (and every key hashed again) step by step.
            let mut ports = 0;
            for n in &work {
                if let Some(&Some((_, graph))) = self.resolved.get(n) {
                    ports += self.template(doc, graph)?.ports;
                }
            }
            doc.reserve_connections(ports);
            // Stacks: the first child is handled first.
            work.reverse();
            scopes.extend(inner.into_iter().rev());
            for &root in &kept {
                if Referrers::of(doc).ports_on_node(root).next().is_some() {
                    if let Some(made) = self.expand(doc, root, Keep::Node)? {
                        work.extend(made.iter().rev().filter(|&&m| doc.kind(m) == ElementKind::Node));
                    }
                }
            }
            while let Some(n) = work.pop() {
                if !doc.is_live(n) {
                    continue;
                }
                let Some(made) = self.expand(doc, n, Keep::Nothing)? else {
                    continue;
                };
                for &m in made.iter().rev() {
                    match doc.kind(m) {
                        ElementKind::Node => work.push(m),
                        ElementKind::NodeGraph => scopes.push(m),
                        _ => {}
                    }
                }
            }
            if self.resolved_stale && !stale_before {
                // A copy brought definitions while the scope was worked
                // on: look at it again, nodes the scan passed over
                // included (this happens once).
                scopes.push(scope);
            }
        }
        Ok(())
    }

    /// Dissolves compound nodegraph `graph` into its parent scope.
    pub fn flatten_nodegraph(&mut self, doc: &mut Document, graph: ElementId) -> Result<FlattenSummary, FlattenError> {
        let compound = doc.is_live(graph)
            && doc.kind(graph) == ElementKind::NodeGraph
            && !Definitions::of(doc).is_functional(ElementRef::local(graph));
        if !compound {
            return Err(FlattenError::NotCompound(doc_path(doc, graph)));
        }
        let before = self.summary;
        self.dissolve(doc, graph)?;
        Ok(self.since(before))
    }

    /// Dissolves every compound nodegraph (nested ones first), leaving none.
    pub fn flatten_all_nodegraphs(&mut self, doc: &mut Document) -> Result<FlattenSummary, FlattenError> {
        let before = self.summary;
        // Decided once, before any edit: dissolving never makes or unmakes
        // a functional graph, and asking again after each removal would
        // rebuild the definition index every time.
        let graphs = compound_graphs_innermost_first(doc);
        for g in graphs {
            self.dissolve(doc, g)?;
        }
        Ok(self.since(before))
    }

    /// Drops what is known of which categories are graph-implemented.
    fn forget_categories(&mut self) {
        self.graph_categories.clear();
        self.graph_category_symbols.clear();
    }

    fn since(&self, before: FlattenSummary) -> FlattenSummary {
        FlattenSummary {
            nodes_flattened: self.summary.nodes_flattened - before.nodes_flattened,
            nodegraphs_dissolved: self.summary.nodegraphs_dissolved - before.nodegraphs_dissolved,
            elements_created: self.summary.elements_created - before.elements_created,
            values_filled: self.summary.values_filled - before.values_filled,
        }
    }

    // ----- node instances -------------------------------------------------

    /// Replaces `node` by its implementation's contents; `None` when its
    /// implementation is not a nodegraph.
    /// With [`Keep::Node`], the node stays where it is and only what it
    /// feeds is reconnected to the copy.
    fn expand(
        &mut self,
        doc: &mut Document,
        node: ElementId,
        keep: Keep,
    ) -> Result<Option<Vec<ElementId>>, FlattenError> {
        let resolved = match self.resolved.remove(&node) {
            Some(pre) if !self.resolved_stale => pre,
            _ => self.resolve(doc, node),
        };
        let Some((nodedef, graph)) = resolved else {
            return Ok(None);
        };
        let chain = self.chain_of.get(&node).copied();
        if self.chain_contains(chain, graph) {
            return Err(FlattenError::Recursive { node: doc.path(node), graph: graph.element(doc).path() });
        }
        let limit = *self
            .element_limit
            .get_or_insert_with(|| doc.arena_len().saturating_mul(DEFAULT_GROWTH).saturating_add(DEFAULT_HEADROOM));
        let template = self.template(doc, graph)?;
        let defaults = self.defaults(doc, nodedef);
        let scope = doc.parent(node).unwrap_or(ElementId::ROOT);
        // The instance's bindings, by input name (a node has a few inputs).
        let bindings: Vec<(String, Binding)> = doc
            .children_of_kind(node, ElementKind::Input)
            .map(|i| (doc.name(i).to_owned(), Binding::of(doc, i)))
            .collect();
        let bound = Bound { own: &bindings, defaults: &defaults };

        // Where each downstream port is to be reconnected, decided before
        // anything changes, so a bad request refuses the whole step.
        let mut downstream = Vec::new();
        for port in Referrers::of(doc).ports_on_node(node).collect::<Vec<_>>() {
            let wanted = connections::connection(doc, port).ok().flatten().and_then(|c| c.output_name);
            let feed = match wanted {
                Some(o) => template.feeds.get(o),
                None => template.first_output.as_ref().and_then(|o| template.feeds.get(o)),
            };
            let Some(feed) = feed else {
                return Err(FlattenError::NoSuchOutput {
                    port: doc.path(port),
                    output: wanted.unwrap_or("").to_owned(),
                    node: doc.path(node),
                    graph: template.doc.path(template.graph),
                });
            };
            downstream.push((port, feed));
        }

        // Fresh names for every copy first (free in the scope and among
        // themselves), so each copy is written once, its connections to the
        // others and to the interface already in their final form.
        let mut names: Vec<String> = Vec::with_capacity(template.items.len());
        for &item in &template.items {
            let old = template.doc.name(item);
            // A template has a few items: the names issued are scanned.
            let name = self.namer.fresh_where(doc, scope, old, |n| !names.iter().any(|issued| issued == n));
            names.push(name);
        }
        let renamed = Renames { items: Some(&template.item_index), names: &names };
        let tdoc: &Document = &template.doc;
        let mut made = Vec::with_capacity(template.items.len());
        // Ports bound to a geometric property: bound after the copies, as
        // that makes a node of its own.
        let mut later: FxHashSet<ElementId> = FxHashSet::default();
        let mut filled = 0;
        for (&item, name) in template.items.iter().zip(&names) {
            let is_graph = tdoc.kind(item) == ElementKind::NodeGraph;
            let copy = doc.copy_from_rewriting(tdoc, item, scope, name, Position::Before(node), &mut |port, out| {
                // A node's ports and a nested graph's interface inputs live
                // in the scope; a nested graph's outputs look inside it.
                let kind = tdoc.kind(port);
                let wired = tdoc.parent(port) == Some(item)
                    && (kind == ElementKind::Input || (kind == ElementKind::Output && !is_graph));
                wired && rewired(tdoc, port, renamed, bound, &mut later, &mut filled, out)
            })?;
            made.push(copy);
        }
        self.summary.values_filled += filled;
        if template.defines {
            // What a category may resolve to has changed too.
            self.resolved_stale = true;
            self.forget_categories();
        }
        if !later.is_empty() {
            for (&item, &copy) in template.items.iter().zip(&made) {
                let pairs: Vec<(ElementId, ElementId)> =
                    tdoc.children(item).zip(doc.children_with_trivia(copy)).collect();
                for (source, port) in pairs {
                    if later.contains(&source) {
                        let wanted = tdoc.attribute(source, "interfacename").unwrap_or("");
                        if let Some(binding) = bound.get(wanted) {
                            self.bind(doc, port, binding, scope, node)?;
                        }
                    }
                }
            }
        }

        for (port, feed) in downstream {
            connect_to_feed(doc, port, feed, renamed)?;
        }
        if doc.arena_len() > limit {
            return Err(FlattenError::TooLarge { node: doc.path(node), limit });
        }
        if keep == Keep::Nothing {
            doc.remove(node)?;
        }

        let expansion = self.chains.len();
        self.chains.push((graph, chain));
        for &m in &made {
            self.chain_of.insert(m, expansion);
            if doc.kind(m) == ElementKind::NodeGraph {
                for inner in doc.descendants(m).filter(|&e| doc.kind(e) == ElementKind::Node).collect::<Vec<_>>() {
                    self.chain_of.insert(inner, expansion);
                }
            }
        }
        if keep == Keep::Nothing {
            self.chain_of.remove(&node);
        }
        self.summary.nodes_flattened += 1;
        self.summary.elements_created += made.len();
        Ok(Some(made))
    }

    /// The nodedef of `node` and its implementation, when that is a nodegraph.
    fn resolve(&mut self, doc: &Document, node: ElementId) -> Option<(ElementRef, ElementRef)> {
        if !self.may_be_graph_implemented(doc, node) {
            return None;
        }
        let defs = Definitions::of(doc);
        let nodedef = defs.nodedef(node)?;
        let graph = defs.implementation(nodedef, "")?;
        (graph.doc(doc).kind(graph.id) == ElementKind::NodeGraph).then_some((nodedef, graph))
    }

    /// Whether any definition the node could resolve to is implemented by a
    /// nodegraph: decided once per category, so the many nodes of a large
    /// document whose category has none (`add`, `multiply`...) cost one
    /// look-up instead of a full nodedef match each. A node naming its
    /// nodedef is always looked at.
    fn may_be_graph_implemented(&mut self, doc: &Document, node: ElementId) -> bool {
        // By symbol, and no allocation when the answer is known: this runs
        // for every node of the document.
        if doc.attribute_by_symbol(node, Sym::NODEDEF).is_some_and(|n| !n.is_empty()) {
            return true;
        }
        let category = doc.category(node);
        let Some(namespace) = Definitions::namespace_of(doc, node) else {
            // Most nodes have no namespace: their category's symbol is the key.
            let symbol = doc.category_symbol(node);
            if let Some(&known) = self.graph_category_symbols.get(&symbol) {
                return known;
            }
            let any = category_has_graph(doc, category);
            self.graph_category_symbols.insert(symbol, any);
            return any;
        };
        let qualified = format!("{namespace}:{category}");
        if let Some(&known) = self.graph_categories.get(&qualified) {
            return known;
        }
        let any = category_has_graph(doc, &qualified) || category_has_graph(doc, category);
        self.graph_categories.insert(qualified, any);
        any
    }

    fn chain_contains(&self, mut chain: Option<usize>, graph: ElementRef) -> bool {
        while let Some(c) = chain {
            let (g, parent) = self.chains[c];
            if g == graph {
                return true;
            }
            chain = parent;
        }
        false
    }

    /// The graph prepared for copying. A graph of the data library is
    /// copied from the library itself; one of the document is first copied
    /// once into a document of its own, so copies can be taken from it
    /// while the document changes.
    fn template(&mut self, doc: &Document, graph: ElementRef) -> Result<Rc<Template>, FlattenError> {
        if let Some(t) = self.templates.get(&graph) {
            return Ok(Rc::clone(t));
        }
        let (tdoc, id) = match (graph.in_library, doc.library_arc()) {
            (true, Some(lib)) => (Arc::clone(lib), graph.id),
            _ => {
                let mut scratch = Document::new();
                scratch.set_library(doc.library_arc().cloned());
                let id = scratch.copy_from(doc, graph.id, ElementId::ROOT, doc.name(graph.id), Position::Last)?;
                (Arc::new(scratch), id)
            }
        };
        let items: Vec<ElementId> =
            tdoc.children(id).filter(|&c| matches!(tdoc.kind(c), ElementKind::Node | ElementKind::NodeGraph)).collect();
        let mut feeds = FxHashMap::default();
        let mut first_output = None;
        for o in tdoc.children_of_kind(id, ElementKind::Output) {
            first_output.get_or_insert_with(|| tdoc.name(o).to_owned());
            feeds.entry(tdoc.name(o).to_owned()).or_insert_with(|| Feed::of(&tdoc, o));
        }
        let defines = items.iter().any(|&item| tdoc.holds_definitions(item));
        let item_index = items.iter().enumerate().map(|(i, &item)| (tdoc.name(item).to_owned(), i)).collect();
        let ports = items.iter().flat_map(|&item| tdoc.descendants(item)).filter(|&e| tdoc.kind(e).is_port()).count();
        let t = Rc::new(Template { doc: tdoc, graph: id, items, item_index, feeds, first_output, defines, ports });
        self.templates.insert(graph, Rc::clone(&t));
        Ok(t)
    }

    /// The default binding of every input of a nodedef (inherited ones included).
    fn defaults(&mut self, doc: &Document, nodedef: ElementRef) -> Rc<FxHashMap<String, Binding>> {
        if let Some(d) = self.defaults.get(&nodedef) {
            return Rc::clone(d);
        }
        let defs = Definitions::of(doc);
        let map: FxHashMap<String, Binding> = defs
            .active_inputs(nodedef)
            .into_iter()
            .map(|decl| {
                let d = decl.doc(doc);
                (d.name(decl.id).to_owned(), Binding::of(d, decl.id))
            })
            .collect();
        let map = Rc::new(map);
        self.defaults.insert(nodedef, Rc::clone(&map));
        map
    }

    /// Gives `port` the binding `binding`, replacing its own; a geometric
    /// property becomes a connection to its node in `scope`.
    fn bind(
        &mut self,
        doc: &mut Document,
        port: ElementId,
        binding: &Binding,
        scope: ElementId,
        before: ElementId,
    ) -> Result<(), FlattenError> {
        let set: Vec<(&str, &str)> = binding.attrs.iter().map(|(k, v)| (*k, v.as_str())).collect();
        connections::rebind(doc, port, &BINDING_OR_GEOMPROP, &set)?;
        if let Some(geomprop) = &binding.geomprop {
            let ty = doc.attribute(port, "type").unwrap_or("").to_owned();
            // With no such geompropdef there is nothing to compute it with,
            // and a node input may not carry `defaultgeomprop` (MaterialX:
            // "Invalid defaultgeomprop on non-definition input"): the port
            // is left to get a zero value below.
            if let Some(node) = self.geom_node(doc, scope, geomprop, &ty, before)? {
                let name = doc.name(node).to_owned();
                connections::connect(doc, port, Target::Node { node: &name, output: None })?;
            }
        }
        // A node input must bind something ("Node input binds no value or
        // connection"), and a numeric value must parse: an interface input
        // that carries nothing passes on its type's zero, as MaterialX's
        // shader generation reads a missing value.
        if !VALUE_OR_CONNECTION.iter().any(|k| doc.has_attribute(port, k)) {
            let zero = zero_value(doc.attribute(port, "type").unwrap_or(""));
            doc.set_attribute(port, "value", zero)?;
            if !zero.is_empty() {
                self.summary.values_filled += 1;
            }
        }
        Ok(())
    }

    /// The node that computes geometric property `name` as type `ty` in
    /// `scope`, made (before `before`) on first use: the category its
    /// `<geompropdef>` names, with its `space` and `index` where the node's
    /// definition declares them.
    fn geom_node(
        &mut self,
        doc: &mut Document,
        scope: ElementId,
        name: &str,
        ty: &str,
        before: ElementId,
    ) -> Result<Option<ElementId>, FlattenError> {
        let key = (scope, name.to_owned(), ty.to_owned());
        if let Some(&node) = self.geom_nodes.get(&key) {
            if doc.is_live(node) {
                return Ok(Some(node));
            }
        }
        let defs = Definitions::of(doc);
        let Some(gpd) = defs.geompropdef(name) else {
            return Ok(None);
        };
        let g = gpd.element(doc);
        let Some(category) = g.nonempty("geomprop").map(str::to_owned) else {
            return Ok(None);
        };
        let ty = if ty.is_empty() { g.type_name().unwrap_or("").to_owned() } else { ty.to_owned() };
        let nodedef = defs.nodedefs_for(&category).find(|&nd| defs.nodedef_type(nd) == ty);
        let mut inputs = Vec::new();
        for input in ["space", "index"] {
            let Some(value) = g.attribute(input) else {
                continue;
            };
            let Some(decl) = nodedef.and_then(|nd| defs.active_input(nd, input)) else {
                continue;
            };
            let decl_type = decl.element(doc).type_name().unwrap_or("string").to_owned();
            inputs.push((input, decl_type, value.to_owned()));
        }
        let node_name = self.namer.fresh(doc, scope, &format!("geomNode_{name}"));
        let node = doc.add_element(scope, &category, &node_name, Position::Before(before))?;
        doc.set_attribute(node, "type", &ty)?;
        for (input, decl_type, value) in inputs {
            let i = doc.add_element(node, "input", input, Position::Last)?;
            doc.set_attribute(i, "type", &decl_type)?;
            doc.set_attribute(i, "value", &value)?;
        }
        self.geom_nodes.insert(key, node);
        self.summary.elements_created += 1;
        Ok(Some(node))
    }

    // ----- compound nodegraphs --------------------------------------------

    fn dissolve(&mut self, doc: &mut Document, graph: ElementId) -> Result<(), FlattenError> {
        let scope = doc.parent(graph).unwrap_or(ElementId::ROOT);
        let items: Vec<ElementId> = doc
            .children_with_trivia(graph)
            .filter(|&c| !matches!(doc.kind(c), ElementKind::Input | ElementKind::Output | ElementKind::Token))
            .collect();
        let inputs: Vec<ElementId> = doc.children_of_kind(graph, ElementKind::Input).collect();
        let outputs: Vec<ElementId> = doc.children_of_kind(graph, ElementKind::Output).collect();

        // Everything that is connected through the graph's boundary, found
        // before anything changes.
        let ds = Referrers::of(doc);
        let mut bound = Vec::new();
        for &i in &inputs {
            let binding = Binding::of(doc, i);
            for port in ds.ports_on_interface_input(i) {
                bound.push((port, binding.clone()));
            }
        }
        let mut outside = Vec::new();
        for (k, &o) in outputs.iter().enumerate() {
            outside.extend(ds.ports_on_graph_output(o).map(|p| (p, k)));
        }
        // A `nodename` naming the graph is no connection (MaterialX
        // validation lets it pass while a graph of that name exists, but
        // connects nothing through it): once the graph is gone it would
        // dangle, so it goes, with its `output`.
        let dangling = group::node_references_to_graph(doc, scope, graph);
        // Items whose name the parent scope already uses, and who refers to them.
        let mut renames = Vec::new();
        for &item in &items {
            let kind = doc.kind(item);
            if kind.is_trivia() || doc.name(item).is_empty() || !namer::is_taken(doc, scope, doc.name(item)) {
                continue;
            }
            let refs: Vec<(ElementId, &'static str)> = match kind {
                ElementKind::Node => ds.ports_on_node(item).map(|p| (p, "nodename")).collect(),
                ElementKind::NodeGraph => ds.ports_on_graph(item).map(|p| (p, "nodegraph")).collect(),
                _ => Vec::new(),
            };
            renames.push((item, refs));
        }

        for (item, refs) in renames {
            let new = self
                .namer
                .fresh_where(doc, scope, doc.name(item), |n| doc.child(graph, n).is_none_or(|other| other == item));
            doc.rename(item, &new)?;
            for (port, attr) in refs {
                connections::retarget(doc, port, attr, &new)?;
            }
        }
        let feeds: Vec<Feed> = outputs.iter().map(|&o| Feed::of(doc, o)).collect();
        for &item in &items {
            doc.move_element(item, scope, Position::Before(graph))?;
        }
        for (port, binding) in bound {
            self.bind(doc, port, &binding, scope, graph)?;
        }
        let none = Renames::NONE;
        for port in dangling {
            connections::disconnect_node(doc, port)?;
        }
        for (port, k) in outside {
            connect_to_feed(doc, port, &feeds[k], none)?;
        }
        if scope == ElementId::ROOT {
            // What the graph computed stays a root of the document.
            let graph_name = doc.name(graph).to_owned();
            for (&o, feed) in outputs.iter().zip(&feeds) {
                let name = self.namer.fresh(doc, scope, &format!("{graph_name}_{}", doc.name(o)));
                let ty = doc.attribute(o, "type").map(str::to_owned);
                let out = doc.add_element(scope, "output", &name, Position::Before(graph))?;
                if let Some(ty) = ty {
                    doc.set_attribute(out, "type", &ty)?;
                }
                connect_to_feed(doc, out, feed, none)?;
                self.summary.elements_created += 1;
            }
        }
        doc.remove(graph)?;
        self.summary.nodegraphs_dissolved += 1;
        Ok(())
    }
}

/// The attributes the copy of template port `port` gets: its connections
/// to other copies renamed, and a binding to the interface replaced by what
/// the instance (or the definition's default) binds there, as
/// [`Flattener::bind`] would leave it, into `out` (empty on entry).
/// `false` when the copy is the port as it is. A binding to a geometric
/// property is left for `bind` (`later`).
fn rewired<'a>(
    tdoc: &'a Document,
    port: ElementId,
    renamed: Renames<'a>,
    bound: Bound<'a>,
    later: &mut FxHashSet<ElementId>,
    filled: &mut usize,
    out: &mut Vec<(&'a str, &'a str)>,
) -> bool {
    let mut changed = false;
    out.extend(tdoc.attributes(port).map(
        |(k, v)| match renamed.get(v).filter(|_| k == "nodename" || k == "nodegraph") {
            Some(new) => {
                changed = true;
                (k, new)
            }
            None => (k, v),
        },
    ));
    let interface = if tdoc.kind(port) == ElementKind::Input { tdoc.attribute(port, "interfacename") } else { None };
    let Some(wanted) = interface else {
        return changed;
    };
    match bound.get(wanted) {
        // Bound to nothing the definition declares: keep the port's own
        // value, drop the dangling reference.
        None => out.retain(|(k, _)| *k != "interfacename"),
        Some(binding) if binding.geomprop.is_some() => {
            later.insert(port);
            return changed;
        }
        Some(binding) => {
            out.retain(|(k, _)| !VALUE_OR_CONNECTION.contains(k) && *k != "defaultgeomprop");
            for (k, v) in &binding.attrs {
                match out.iter_mut().find(|(existing, _)| existing == k) {
                    Some(slot) => slot.1 = v,
                    None => out.push((k, v)),
                }
            }
            if !out.iter().any(|(k, _)| VALUE_OR_CONNECTION.contains(k)) {
                let ty = out.iter().find(|(k, _)| *k == "type").map_or("", |(_, v)| *v);
                let zero = zero_value(ty);
                out.push(("value", zero));
                if !zero.is_empty() {
                    *filled += 1;
                }
            }
        }
    }
    true
}

/// What an instance binds to each input of its definition: its own
/// bindings, else the definition's defaults.
#[derive(Copy, Clone)]
struct Bound<'b> {
    /// The instance's inputs (a few), by name.
    own: &'b [(String, Binding)],
    defaults: &'b FxHashMap<String, Binding>,
}

impl<'b> Bound<'b> {
    fn get(self, input: &str) -> Option<&'b Binding> {
        self.own.iter().find(|(name, _)| name == input).map(|(_, b)| b).or_else(|| self.defaults.get(input))
    }
}

/// The names the copies of one expansion got: a template item's name (as
/// the template's index finds it) to its copy's.
#[derive(Copy, Clone)]
struct Renames<'r> {
    items: Option<&'r FxHashMap<String, usize>>,
    names: &'r [String],
}

impl<'r> Renames<'r> {
    /// No renames (a dissolved graph's nodes keep their feeds' names).
    const NONE: Renames<'static> = Renames { items: None, names: &[] };

    /// The new name of the item called `old`, if it was copied.
    fn get(self, old: &str) -> Option<&'r str> {
        let i = *self.items?.get(old)?;
        self.names.get(i).map(String::as_str)
    }
}

/// Whether a nodedef for node category `category` (qualified or not) is
/// implemented by a nodegraph.
fn category_has_graph(doc: &Document, category: &str) -> bool {
    let defs = Definitions::of(doc);
    defs.nodedefs_for(category)
        .any(|nd| defs.implementation(nd, "").is_some_and(|i| i.doc(doc).kind(i.id) == ElementKind::NodeGraph))
}

/// Reconnects `port` to what `feed` delivers, names passed through `renamed`.
fn connect_to_feed(doc: &mut Document, port: ElementId, feed: &Feed, renamed: Renames<'_>) -> Result<(), FlattenError> {
    // One rebinding per port: what fed it goes, what the feed delivers
    // comes, and the connection index is updated once.
    let mapped = |n: &str| renamed.get(n).unwrap_or(n).to_owned();
    match feed {
        Feed::Node { name, output } => {
            let name = mapped(name);
            connections::connect_instead_of_value(doc, port, Target::Node { node: &name, output: output.as_deref() })?;
        }
        Feed::Graph { name, output } => {
            let name = mapped(name);
            connections::connect_instead_of_value(doc, port, Target::GraphOutput { graph: &name, output })?;
        }
        Feed::Value(binding) => {
            let set: Vec<(&str, &str)> = binding.attrs.iter().map(|(k, v)| (*k, v.as_str())).collect();
            connections::rebind(doc, port, &VALUE_OR_CONNECTION, &set)?;
            // A graph output fed by nothing delivers its type's zero (as
            // shader generation reads it); a node input must still bind
            // something, so it gets that zero.
            if !VALUE_OR_CONNECTION.iter().any(|k| doc.has_attribute(port, k)) {
                match doc.kind(port) {
                    ElementKind::Input => {
                        let zero = zero_value(doc.attribute(port, "type").unwrap_or(""));
                        doc.set_attribute(port, "value", zero)?;
                    }
                    // A document output left with nothing to deliver: whoever
                    // reads it gets the zero it now stands for (an input may
                    // not read an output that connects to no node).
                    ElementKind::Output if doc.parent(port) == Some(ElementId::ROOT) => {
                        let readers: Vec<ElementId> = Referrers::of(doc).ports_on_document_output(port).collect();
                        for reader in readers {
                            connections::rebind(doc, reader, &["output"], &[])?;
                            if doc.kind(reader) == ElementKind::Input {
                                let zero = zero_value(doc.attribute(reader, "type").unwrap_or(""));
                                doc.set_attribute(reader, "value", zero)?;
                            }
                        }
                    }
                    _ => {}
                }
            }
        }
    }
    Ok(())
}

/// Every compound nodegraph at document scope or nested in one, each after
/// the compound graphs inside it.
fn compound_graphs_innermost_first(doc: &Document) -> Vec<ElementId> {
    let defs = Definitions::of(doc);
    let compound = |g: ElementId| doc.kind(g) == ElementKind::NodeGraph && !defs.is_functional(ElementRef::local(g));
    let mut out = Vec::new();
    // (graph, children done)
    let mut stack: Vec<(ElementId, bool)> =
        doc.children(ElementId::ROOT).filter(|&g| compound(g)).map(|g| (g, false)).collect();
    stack.reverse();
    while let Some((g, done)) = stack.pop() {
        if done {
            out.push(g);
            continue;
        }
        stack.push((g, true));
        let inner: Vec<ElementId> = doc.children(g).filter(|&c| compound(c)).collect();
        stack.extend(inner.into_iter().rev().map(|c| (c, false)));
    }
    out
}

/// The value a port of type `ty` holds when nothing is bound: zero for
/// numbers and tuples, false for booleans, empty for strings and others.
fn zero_value(ty: &str) -> &'static str {
    match ty {
        "float" | "integer" => "0",
        "boolean" => "false",
        "vector2" | "color2" | "integer2" => "0, 0",
        "vector3" | "color3" | "integer3" => "0, 0, 0",
        "vector4" | "color4" | "integer4" => "0, 0, 0, 0",
        "matrix33" => "0, 0, 0, 0, 0, 0, 0, 0, 0",
        "matrix44" => "0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0",
        _ => "",
    }
}

fn is_material(doc: &Document, node: ElementId) -> bool {
    doc.attribute(node, "type") == Some("material")
}

fn doc_path(doc: &Document, id: ElementId) -> String {
    if doc.is_live(id) { doc.path(id) } else { format!("{id:?}") }
}

/// Flattens node instance `node` (see [`Flattener::flatten_node`]).
pub fn flatten_node(doc: &mut Document, node: ElementId) -> Result<Vec<ElementId>, FlattenError> {
    Flattener::new().flatten_node(doc, node)
}

/// Flattens every graph-implemented node (see [`Flattener::flatten_all_nodes`]).
pub fn flatten_all_nodes(doc: &mut Document) -> Result<FlattenSummary, FlattenError> {
    Flattener::new().flatten_all_nodes(doc)
}

/// Dissolves one compound nodegraph (see [`Flattener::flatten_nodegraph`]).
pub fn flatten_nodegraph(doc: &mut Document, graph: ElementId) -> Result<FlattenSummary, FlattenError> {
    Flattener::new().flatten_nodegraph(doc, graph)
}

/// Dissolves every compound nodegraph (see [`Flattener::flatten_all_nodegraphs`]).
pub fn flatten_all_nodegraphs(doc: &mut Document) -> Result<FlattenSummary, FlattenError> {
    Flattener::new().flatten_all_nodegraphs(doc)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_carried_attribute_has_its_names_symbol_in_its_lists_order() {
        let doc = Document::new();
        let names: Vec<&str> = CARRIED.iter().map(|&(_, name)| name).collect();
        let listed: Vec<&str> = VALUE_OR_CONNECTION.iter().chain(&QUALIFIERS).copied().collect();
        assert_eq!(names, listed);
        for (sym, name) in CARRIED {
            assert_eq!(doc.attribute_symbol(name), Some(sym), "{name}");
        }
    }
}
