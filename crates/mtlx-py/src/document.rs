//! `mtlx.Document`: a document read with its data libraries, and every
//! operation of the command line on it.
//!
//! The document sits behind a lock so that the heavy work (validation,
//! walks, flattening, writing, drawing) runs with the GIL released. The
//! lock is only ever taken inside that work, or with the GIL held for a
//! moment and never across a release of it, so two Python threads cannot
//! deadlock on it.

use crate::edges::EdgePaths;
use crate::element::{ElementIter, PyElement, Target};
use crate::errors::{Failure, Outcome};
use crate::graph::PyGraph;
use crate::reports::{PyDiagnostic, PyShaderGraph};
use mtlx::edit::{Flattener, PublishOptions};
use mtlx::traverse::{Downstream, Edge, TraverseError, Upstream, UpstreamOptions};
use mtlx::{Document, ElementId, ElementKind, WriteOptions};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;
use std::sync::{RwLock, RwLockReadGuard, RwLockWriteGuard};

/// What the lock guards.
pub struct State {
    pub doc: Document,
    /// Bumped by every edit that can add, remove or move elements: element
    /// handles made before it are stale.
    pub generation: u64,
    /// Whether the document was edited here: written back, it then has its
    /// included content in place of `xi:include` directives, as the command
    /// line writes an edited document (an edit may have changed or moved
    /// what they brought in).
    pub edited: bool,
    /// Whether it was read from a string, not a file.
    pub from_text: bool,
}

impl State {
    /// Marks the document edited and its element handles stale, before an
    /// edit (even one refused part-way may have changed elements already).
    pub fn touch(&mut self) -> &mut Document {
        self.generation += 1;
        self.edited = true;
        &mut self.doc
    }
}

/// A MaterialX document, read by `mtlx.read` or `mtlx.read_string` with its
/// data libraries attached. `doc[path]` is the element at a name path; the
/// methods answer as the `mtlx` subcommands do (validate, upstream,
/// downstream, flatten, group, publish, complete, shader_graph, graph...).
/// In Jupyter it shows the diagram of its graph.
#[pyclass(module = "mtlx", name = "Document", frozen)]
pub struct PyDocument {
    state: RwLock<State>,
}

impl PyDocument {
    pub fn new(doc: Document, from_text: bool) -> PyDocument {
        PyDocument { state: RwLock::new(State { doc, generation: 0, edited: false, from_text }) }
    }

    pub fn read(&self) -> RwLockReadGuard<'_, State> {
        self.state.read().unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    pub fn write_lock(&self) -> RwLockWriteGuard<'_, State> {
        self.state.write().unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// Runs `f` on the document with the GIL released.
    fn reading<R: Send>(&self, py: Python<'_>, f: impl FnOnce(&State) -> Outcome<R> + Send) -> PyResult<R> {
        Ok(py.detach(|| f(&self.read()))?)
    }

    /// Runs the edit `f` with the GIL released, under one hold of the lock:
    /// `f` looks its arguments up, then calls [`State::touch`] before it
    /// changes anything.
    fn editing<R: Send>(&self, py: Python<'_>, f: impl FnOnce(&mut State) -> Outcome<R> + Send) -> PyResult<R> {
        Ok(py.detach(|| f(&mut self.write_lock()))?)
    }

    /// Handles on `ids`.
    fn handles(slf: &Bound<'_, Self>, ids: impl FnOnce(&Document) -> Vec<ElementId>) -> Vec<PyElement> {
        let doc = slf.clone().unbind();
        let state = slf.get().read();
        ids(&state.doc).into_iter().map(|id| PyElement::local(&doc, &state, id)).collect()
    }

    fn handle(slf: &Bound<'_, Self>, id: ElementId) -> PyElement {
        let state = slf.get().read();
        PyElement::local(&slf.clone().unbind(), &state, id)
    }

    fn text(state: &State, inline_includes: Option<bool>) -> String {
        let inline_includes = inline_includes.unwrap_or(state.edited);
        mtlx::write_string(&state.doc, &WriteOptions::default().with_inline_includes(inline_includes))
    }
}

/// The element `target` names, of one of `kinds` (`what` names them in
/// messages, as the command line's `traverse` does).
fn find_kind(state: &State, target: &Target, kinds: &[ElementKind], what: &str) -> Outcome<ElementId> {
    let id =
        target.find(state)?.ok_or_else(|| Failure::Key(format!("no element '{}' in the document", target.text())))?;
    if !kinds.contains(&state.doc.kind(id)) {
        return Err(Failure::Value(format!("'{}' is a {}, not {what}", target.text(), state.doc.category(id))));
    }
    Ok(id)
}

/// The element `target` names, of kind `kind`, as the command line's
/// editing commands look their arguments up.
fn locate(state: &State, target: &Target, kind: ElementKind, what: &str) -> Outcome<ElementId> {
    match target.find(state)? {
        Some(id) if state.doc.kind(id) == kind => Ok(id),
        Some(_) => Err(Failure::Value(format!("'{}' is not a {what}", target.text()))),
        None => Err(Failure::Key(format!("no {what} '{}' in the document", target.text()))),
    }
}

/// The port `target` names (interface edits), as `mtlx interface` looks it up.
fn find_port(state: &State, target: &Target) -> Outcome<ElementId> {
    target.find(state)?.ok_or_else(|| Failure::Key(format!("no port '{}' in the document", target.text())))
}

/// Walks `steps` to the end or to a cycle.
fn walk(
    doc: &Document,
    root: ElementId,
    steps: &mut dyn Iterator<Item = Result<Edge, TraverseError>>,
) -> Outcome<EdgePaths> {
    let mut edges = Vec::new();
    for step in steps {
        match step {
            Ok(edge) => edges.push(edge),
            Err(error) => {
                let message = format!("{}: {error}", doc.path(root));
                return Err(Failure::Traverse { message, edges: EdgePaths::of(doc, &edges) });
            }
        }
    }
    Ok(EdgePaths::of(doc, &edges))
}

fn summary<'py>(py: Python<'py>, fields: &[(&str, usize)]) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (k, v) in fields {
        dict.set_item(k, v)?;
    }
    Ok(dict)
}

#[pymethods]
impl PyDocument {
    /// The file the document was read from, or None (read from a string).
    #[getter]
    fn path(&self) -> Option<String> {
        let state = self.read();
        state.doc.source_path().filter(|_| !state.from_text).map(|p| p.display().to_string())
    }

    /// The `version` attribute (after the upgrade on reading), or None.
    #[getter]
    fn version(&self) -> Option<String> {
        self.read().doc.version().map(str::to_owned)
    }

    /// Whether data libraries are attached (node definitions resolve to them).
    #[getter]
    fn has_library(&self) -> bool {
        self.read().doc.library().is_some()
    }

    /// The diagnostics of `mtlx validate` (errors and warnings), in its order.
    fn validate(&self, py: Python<'_>) -> PyResult<Vec<PyDiagnostic>> {
        self.reading(py, |state| Ok(mtlx::validate(&state.doc).iter().map(PyDiagnostic::from_library).collect()))
    }

    /// The element at name path `path` (`KeyError` if there is none).
    fn __getitem__(slf: &Bound<'_, Self>, path: &str) -> PyResult<PyElement> {
        let id = slf.get().read().doc.find_path(path).filter(|&id| id != ElementId::ROOT);
        match id {
            Some(id) => Ok(Self::handle(slf, id)),
            None => Err(pyo3::exceptions::PyKeyError::new_err(format!("no element '{path}' in the document"))),
        }
    }

    /// The element at `path`, or `default`.
    #[pyo3(signature = (path, default=None))]
    fn get(slf: &Bound<'_, Self>, path: &str, default: Option<Py<PyAny>>) -> PyResult<Py<PyAny>> {
        let id = slf.get().read().doc.find_path(path).filter(|&id| id != ElementId::ROOT);
        let py = slf.py();
        match id {
            Some(id) => Ok(Bound::new(py, Self::handle(slf, id))?.into_any().unbind()),
            None => Ok(default.unwrap_or_else(|| py.None())),
        }
    }

    fn __contains__(&self, path: &str) -> bool {
        self.read().doc.find_path(path).is_some_and(|id| id != ElementId::ROOT)
    }

    /// The elements at document scope, in order (comments left out).
    fn __iter__(slf: &Bound<'_, Self>) -> ElementIter {
        ElementIter { items: Self::handles(slf, |d| d.children(ElementId::ROOT).collect()).into_iter() }
    }

    fn __len__(&self) -> usize {
        self.read().doc.children(ElementId::ROOT).count()
    }

    /// Every element of the document in document order, as MaterialX's
    /// `traverseTree` (the document itself left out).
    fn elements(slf: &Bound<'_, Self>) -> Vec<PyElement> {
        Self::handles(slf, |d| d.all_elements().collect())
    }

    /// The nodes at document scope.
    fn nodes(slf: &Bound<'_, Self>) -> Vec<PyElement> {
        Self::handles(slf, |d| d.children_of_kind(ElementId::ROOT, ElementKind::Node).collect())
    }

    /// The nodegraphs at document scope.
    fn nodegraphs(slf: &Bound<'_, Self>) -> Vec<PyElement> {
        Self::handles(slf, |d| d.children_of_kind(ElementId::ROOT, ElementKind::NodeGraph).collect())
    }

    /// The material nodes (type `material`) at document scope.
    fn materials(slf: &Bound<'_, Self>) -> Vec<PyElement> {
        Self::handles(slf, |d| {
            d.children_of_kind(ElementId::ROOT, ElementKind::Node)
                .filter(|&n| d.attribute(n, "type") == Some("material"))
                .collect()
        })
    }

    /// The nodedefs the document itself declares.
    fn nodedefs(slf: &Bound<'_, Self>) -> Vec<PyElement> {
        Self::handles(slf, |d| d.children_of_kind(ElementId::ROOT, ElementKind::NodeDef).collect())
    }

    /// The outputs at document scope.
    fn outputs(slf: &Bound<'_, Self>) -> Vec<PyElement> {
        Self::handles(slf, |d| d.children_of_kind(ElementId::ROOT, ElementKind::Output).collect())
    }

    /// The roots, where evaluation starts: document-scope outputs, outputs of
    /// compound nodegraphs at document scope, material nodes.
    fn roots(slf: &Bound<'_, Self>) -> Vec<PyElement> {
        Self::handles(slf, mtlx::traverse::roots)
    }

    /// The edges of `mtlx traverse --upstream` from the output or node
    /// `root` (a path or an Element), in MaterialX's `traverseGraph` order:
    /// (upstream, connecting input or None, downstream) paths. A cycle
    /// raises `TraverseError`, whose `edges` are those found before it.
    #[pyo3(signature = (root, *, into_definitions=false))]
    fn upstream<'py>(
        slf: &Bound<'py, Self>,
        root: &Bound<'py, PyAny>,
        into_definitions: bool,
    ) -> PyResult<Bound<'py, PyList>> {
        let target = Target::of(slf, root)?;
        let edges = slf.get().reading(slf.py(), |state| {
            let root = find_kind(state, &target, &[ElementKind::Output, ElementKind::Node], "an output or a node")?;
            walk(
                &state.doc,
                root,
                &mut Upstream::new(
                    &state.doc,
                    root,
                    UpstreamOptions::default().with_into_definitions(into_definitions),
                ),
            )
        })?;
        edges.to_list(slf.py())
    }

    /// The edges of `mtlx traverse --downstream` from the node or nodegraph
    /// `root`: on downstream from the ports that connect to it to the end.
    fn downstream<'py>(slf: &Bound<'py, Self>, root: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyList>> {
        let target = Target::of(slf, root)?;
        let edges = slf.get().reading(slf.py(), |state| {
            let root =
                find_kind(state, &target, &[ElementKind::Node, ElementKind::NodeGraph], "a node or a nodegraph")?;
            walk(&state.doc, root, &mut Downstream::new(&state.doc, root))
        })?;
        edges.to_list(slf.py())
    }

    /// The `ports` of `mtlx traverse --downstream`: the paths of the inputs
    /// and outputs that connect directly to the node or nodegraph `root`.
    fn downstream_ports(slf: &Bound<'_, Self>, root: &Bound<'_, PyAny>) -> PyResult<Vec<String>> {
        let target = Target::of(slf, root)?;
        slf.get().reading(slf.py(), |state| {
            let root =
                find_kind(state, &target, &[ElementKind::Node, ElementKind::NodeGraph], "a node or a nodegraph")?;
            Ok(Downstream::new(&state.doc, root).ports().iter().map(|&p| state.doc.path(p)).collect())
        })
    }

    /// Flattens the document as `mtlx flatten` does: with no selector every
    /// node implemented by a nodegraph is replaced by its contents, at every
    /// scope; `nodes` flattens only those instances, `nodegraphs` dissolves
    /// those compound nodegraphs into their parent scope, and
    /// `all_nodegraphs` dissolves every one (`--all-nodegraphs`). Every
    /// element named is looked up before anything changes. Returns counts
    /// of what was done. Element handles made before it are stale after it.
    #[pyo3(signature = (all_nodegraphs=false, *, nodes=None, nodegraphs=None))]
    fn flatten<'py>(
        slf: &Bound<'py, Self>,
        all_nodegraphs: bool,
        nodes: Option<&Bound<'py, PyAny>>,
        nodegraphs: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let nodes = nodes.map(|n| Target::list(slf, n)).transpose()?.unwrap_or_default();
        let graphs = nodegraphs.map(|g| Target::list(slf, g)).transpose()?.unwrap_or_default();
        let done = slf.get().editing(slf.py(), |state| {
            let nodes =
                nodes.iter().map(|t| locate(state, t, ElementKind::Node, "node")).collect::<Outcome<Vec<_>>>()?;
            let graphs = graphs
                .iter()
                .map(|t| locate(state, t, ElementKind::NodeGraph, "nodegraph"))
                .collect::<Outcome<Vec<_>>>()?;
            let doc = state.touch();
            let refused = |e: mtlx::edit::FlattenError| Failure::Edit(e.to_string());
            let mut flattener = Flattener::new();
            if nodes.is_empty() && graphs.is_empty() && !all_nodegraphs {
                flattener.flatten_all_nodes(doc).map_err(refused)?;
            }
            for &node in &nodes {
                flattener.flatten_node(doc, node).map_err(refused)?;
            }
            for &graph in &graphs {
                flattener.flatten_nodegraph(doc, graph).map_err(refused)?;
            }
            if all_nodegraphs {
                flattener.flatten_all_nodegraphs(doc).map_err(refused)?;
            }
            Ok(flattener.summary())
        })?;
        summary(
            slf.py(),
            &[
                ("nodes_flattened", done.nodes_flattened),
                ("nodegraphs_dissolved", done.nodegraphs_dissolved),
                ("elements_created", done.elements_created),
                ("values_filled", done.values_filled),
            ],
        )
    }

    /// Moves the sibling `nodes` into a new compound nodegraph `name` in
    /// their scope, as `mtlx group` does; returns the new nodegraph.
    fn group(slf: &Bound<'_, Self>, nodes: &Bound<'_, PyAny>, name: &str) -> PyResult<PyElement> {
        let targets = Target::list(slf, nodes)?;
        let graph = slf.get().editing(slf.py(), |state| {
            let ids =
                targets.iter().map(|t| locate(state, t, ElementKind::Node, "node")).collect::<Outcome<Vec<_>>>()?;
            mtlx::edit::group(state.touch(), &ids, name).map(|g| g.graph).map_err(|e| Failure::Edit(e.to_string()))
        })?;
        Ok(Self::handle(slf, graph))
    }

    /// Publishes input `input` (a `GRAPH/NODE/INPUT` path; the input may be
    /// one the node leaves to its definition) on its compound nodegraph's
    /// interface, as `mtlx interface --publish`; returns the interface input.
    #[pyo3(signature = (input, as_name=None))]
    fn publish_input(slf: &Bound<'_, Self>, input: &str, as_name: Option<&str>) -> PyResult<PyElement> {
        let Some((node_path, input_name)) = input.rsplit_once('/') else {
            return Err(Failure::Value(format!("'{input}' is not the path of a node's input")).into());
        };
        let node_target = Target::Path(node_path.to_owned());
        let iface = slf.get().editing(slf.py(), |state| {
            let node = locate(state, &node_target, ElementKind::Node, "node")?;
            mtlx::edit::publish_input(state.touch(), node, input_name, as_name)
                .map_err(|e| Failure::Edit(e.to_string()))
        })?;
        Ok(Self::handle(slf, iface))
    }

    /// Removes interface input `port` (`mtlx interface --unpublish`); the
    /// inputs bound to it get its value back. Returns how many did.
    fn unpublish_input(slf: &Bound<'_, Self>, port: &Bound<'_, PyAny>) -> PyResult<usize> {
        let target = Target::of(slf, port)?;
        slf.get().editing(slf.py(), |state| {
            let id = find_port(state, &target)?;
            mtlx::edit::unpublish_input(state.touch(), id).map_err(|e| Failure::Edit(e.to_string()))
        })
    }

    /// Renames interface port `port` to `new_name` with every reference to
    /// it (`mtlx interface --rename`); returns how many references followed.
    fn rename_port(slf: &Bound<'_, Self>, port: &Bound<'_, PyAny>, new_name: &str) -> PyResult<usize> {
        let target = Target::of(slf, port)?;
        slf.get().editing(slf.py(), |state| {
            let id = find_port(state, &target)?;
            mtlx::edit::rename_port(state.touch(), id, new_name).map_err(|e| Failure::Edit(e.to_string()))
        })
    }

    /// Publishes compound nodegraph `nodegraph` as a definition of node
    /// `category`, as `mtlx publish` does (MaterialX's
    /// `addNodeDefFromGraph`): a nodedef (`nodedef`, default
    /// `ND_<category>`) and a functional nodegraph implementing it; with
    /// `replace`, an instance of the new node takes the graph's place.
    /// Returns a dict of the new `nodedef`, `nodegraph` and `instance` (or None).
    #[pyo3(signature = (nodegraph, category, *, nodedef=None, nodegroup=None, version=None, doc=None, replace=false))]
    #[allow(clippy::too_many_arguments)]
    fn publish<'py>(
        slf: &Bound<'py, Self>,
        nodegraph: &Bound<'py, PyAny>,
        category: String,
        nodedef: Option<String>,
        nodegroup: Option<String>,
        version: Option<String>,
        doc: Option<String>,
        replace: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let target = Target::of(slf, nodegraph)?;
        let options = PublishOptions::new(category)
            .with_nodedef(nodedef)
            .with_nodegroup(nodegroup)
            .with_version(version)
            .with_doc(doc)
            .with_replace(replace);
        let published = slf.get().editing(slf.py(), |state| {
            let graph = locate(state, &target, ElementKind::NodeGraph, "nodegraph")?;
            mtlx::edit::publish(state.touch(), graph, &options).map_err(|e| Failure::Edit(e.to_string()))
        })?;
        let out = PyDict::new(slf.py());
        out.set_item("nodedef", Self::handle(slf, published.nodedef))?;
        out.set_item("nodegraph", Self::handle(slf, published.graph))?;
        out.set_item("instance", published.instance.map(|i| Self::handle(slf, i)))?;
        Ok(out)
    }

    /// Gives every node and nodegraph every input and output of its
    /// definition with the definition's defaults (`mtlx complete`).
    fn complete<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        let s = slf
            .get()
            .editing(slf.py(), |state| mtlx::edit::complete(state.touch()).map_err(|e| Failure::Edit(e.to_string())))?;
        summary(
            slf.py(),
            &[
                ("nodes_changed", s.nodes_changed),
                ("inputs_added", s.inputs_added),
                ("outputs_added", s.outputs_added),
                ("geomprop_defaults_left_out", s.geomprop_defaults_left_out),
            ],
        )
    }

    /// Drops each unconnected input whose value equals its definition's
    /// default, and each output that only repeats its declaration
    /// (`mtlx complete --minimize`).
    fn minimize<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        let s = slf
            .get()
            .editing(slf.py(), |state| mtlx::edit::minimize(state.touch()).map_err(|e| Failure::Edit(e.to_string())))?;
        summary(
            slf.py(),
            &[
                ("nodes_changed", s.nodes_changed),
                ("inputs_removed", s.inputs_removed),
                ("outputs_removed", s.outputs_removed),
            ],
        )
    }

    /// The document as `mtlx fmt` writes it: comments, blank lines,
    /// attribute order and `xi:include` references kept. Once it was
    /// edited here, included content is written in place of the
    /// directives, as the editing commands write it; `inline_includes`
    /// decides either way.
    #[pyo3(signature = (*, inline_includes=None))]
    fn to_string(&self, py: Python<'_>, inline_includes: Option<bool>) -> PyResult<String> {
        self.reading(py, |state| Ok(Self::text(state, inline_includes)))
    }

    /// Writes `to_string()` to `path` atomically (a temporary file in the same
    /// folder, then a rename).
    #[pyo3(signature = (path, *, inline_includes=None))]
    fn write(&self, py: Python<'_>, path: PathBuf, inline_includes: Option<bool>) -> PyResult<()> {
        self.reading(py, |state| {
            let inline_includes = inline_includes.unwrap_or(state.edited);
            Ok(mtlx::write_file(&state.doc, &WriteOptions::default().with_inline_includes(inline_includes), &path)?)
        })
    }

    /// The shader-generation graph of the renderable element `element` (a
    /// material node, a shader node or an output), as `mtlx shadergraph`.
    fn shader_graph(slf: &Bound<'_, Self>, element: &Bound<'_, PyAny>) -> PyResult<PyShaderGraph> {
        let target = Target::of(slf, element)?;
        let graph = slf.get().reading(slf.py(), |state| {
            let id = target
                .find(state)?
                .ok_or_else(|| Failure::Key(format!("no element '{}' in the document", target.text())))?;
            mtlx::shadergraph::shader_graph(&state.doc, id).map_err(|e| Failure::ShaderGraph(e.to_string()))
        })?;
        Ok(PyShaderGraph::new(graph))
    }

    /// The elements MaterialX's `findRenderableElements` offers.
    fn renderable_elements(slf: &Bound<'_, Self>) -> Vec<PyElement> {
        Self::handles(slf, mtlx::shadergraph::renderable_elements)
    }

    /// A diagram of the graph upstream of `root` (an output or a node; by
    /// default every root), as `mtlx graph` draws it.
    #[pyo3(signature = (root=None, *, into_definitions=false, values=false))]
    fn graph(
        slf: &Bound<'_, Self>,
        root: Option<&Bound<'_, PyAny>>,
        into_definitions: bool,
        values: bool,
    ) -> PyResult<PyGraph> {
        let target = root.map(|r| Target::of(slf, r)).transpose()?;
        slf.get().reading(slf.py(), |state| {
            let options =
                mtlx::export::DiagramOptions::default().with_into_definitions(into_definitions).with_values(values);
            let diagram = match &target {
                Some(t) => {
                    let id = find_kind(state, t, &[ElementKind::Output, ElementKind::Node], "an output or a node")?;
                    mtlx::export::Diagram::upstream(&state.doc, &[id], options)
                }
                None => mtlx::export::Diagram::of_document(&state.doc, options),
            };
            let title = state
                .doc
                .source_path()
                .and_then(|p| p.file_name())
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
            Ok(PyGraph::new(diagram, title))
        })
    }

    /// What `mtlx graph --format mermaid` prints (of `root`, or of every root).
    #[pyo3(signature = (root=None, *, direction="TD"))]
    fn to_mermaid(slf: &Bound<'_, Self>, root: Option<&Bound<'_, PyAny>>, direction: &str) -> PyResult<String> {
        Self::graph(slf, root, false, false)?.to_mermaid(slf.py(), direction)
    }

    /// What `mtlx graph --format dot` prints.
    #[pyo3(signature = (root=None, *, direction="TD"))]
    fn to_dot(slf: &Bound<'_, Self>, root: Option<&Bound<'_, PyAny>>, direction: &str) -> PyResult<String> {
        Self::graph(slf, root, false, false)?.to_dot(slf.py(), direction)
    }

    /// What `mtlx graph --format svg` prints.
    #[pyo3(signature = (root=None, *, direction="TD"))]
    fn to_svg(slf: &Bound<'_, Self>, root: Option<&Bound<'_, PyAny>>, direction: &str) -> PyResult<String> {
        Self::graph(slf, root, false, false)?.to_svg(slf.py(), direction)
    }

    /// What `mtlx graph --format html` prints: a page with the diagram.
    #[pyo3(signature = (root=None, *, direction="TD"))]
    fn to_html(slf: &Bound<'_, Self>, root: Option<&Bound<'_, PyAny>>, direction: &str) -> PyResult<String> {
        Self::graph(slf, root, false, false)?.to_html(slf.py(), direction)
    }

    /// The diagram of every root, for Jupyter.
    fn _repr_svg_(slf: &Bound<'_, Self>) -> PyResult<String> {
        Self::graph(slf, None, false, false)?.to_svg(slf.py(), "TD")
    }

    /// The diagram of every root in a scrolling box, for Jupyter.
    fn _repr_html_(slf: &Bound<'_, Self>) -> PyResult<String> {
        Self::graph(slf, None, false, false)?._repr_html_(slf.py())
    }

    /// This document as a `MaterialX.Document` of MaterialX's Python
    /// package (through its XML, included content in place; the data
    /// libraries are not attached: see its `setDataLibrary`).
    fn to_materialx(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let text = self.to_string(py, Some(true))?;
        let mx = py.import("MaterialX")?;
        let mx_doc = mx.call_method0("createDocument")?;
        mx.call_method1("readFromXmlString", (&mx_doc, text))?;
        Ok(mx_doc.unbind())
    }

    fn __repr__(&self) -> String {
        let state = self.read();
        let name = state.doc.source_path().map_or_else(|| "<string>".to_owned(), |p| p.display().to_string());
        format!("<mtlx.Document '{name}': {} elements>", state.doc.all_elements().count())
    }
}
