//! `mtlx.Element`: a handle on one element of a document (or of its data
//! library), and `mtlx.Attributes`, its attributes as an ordered mapping.
//!
//! A handle is the document, the element's id and the document's
//! generation when it was made. Edits that can add, remove or move elements
//! bump the generation, so a handle made before one refuses to answer
//! (`StaleElementError`) instead of reading whatever now has its id. Elements
//! of the data library are never edited and never go stale.

use crate::document::{PyDocument, State};
use crate::errors::{Failure, Outcome};
use mtlx::connections::{self, Source};
use mtlx::{Definitions, Document, ElementId, ElementKind, ElementRef};
use pyo3::exceptions::{PyKeyError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::PyString;
use std::sync::Arc;

/// Which document an element belongs to.
pub enum Owner {
    /// A document read from Python.
    Document(Py<PyDocument>),
    /// The data library attached to a document.
    Library(Arc<Document>),
}

/// An element of a document (or of its data library): a node, a nodegraph,
/// an input, a nodedef... Iterating gives its child elements, `element[name]`
/// one of them, `attributes` its attributes in order. Once the document is
/// edited in a way that can move elements (flatten, group...), it raises
/// `StaleElementError`: look the element up again by path.
#[pyclass(module = "mtlx", name = "Element", frozen)]
pub struct PyElement {
    pub owner: Owner,
    pub id: ElementId,
    pub generation: u64,
    /// The path when the handle was made, for messages about a stale one.
    pub path: String,
}

impl Owner {
    fn clone_ref(&self) -> Owner {
        match self {
            Owner::Document(doc) => Owner::Document(Python::attach(|py| doc.clone_ref(py))),
            Owner::Library(library) => Owner::Library(library.clone()),
        }
    }
}

impl PyElement {
    /// A handle on `id` of the document `doc` (whose state is `state`).
    pub fn local(doc: &Py<PyDocument>, state: &State, id: ElementId) -> PyElement {
        PyElement {
            owner: Owner::Document(Python::attach(|py| doc.clone_ref(py))),
            id,
            generation: state.generation,
            path: state.doc.path(id),
        }
    }

    /// A handle on `element`, of `doc` or of its data library.
    pub fn of_ref(doc: &Py<PyDocument>, state: &State, element: ElementRef) -> PyElement {
        match (element.in_library, state.doc.library_arc()) {
            (true, Some(library)) => PyElement {
                owner: Owner::Library(library.clone()),
                id: element.id,
                generation: 0,
                path: library.path(element.id),
            },
            _ => PyElement::local(doc, state, element.id),
        }
    }

    /// Runs `f` on the element's document and id, after checking that the
    /// handle still stands for the element it was made for.
    pub fn with<R>(&self, f: impl FnOnce(&Document, ElementId) -> R) -> PyResult<R> {
        match &self.owner {
            Owner::Library(library) => Ok(f(library, self.id)),
            Owner::Document(doc) => {
                let state = doc.get().read();
                self.check(&state)?;
                Ok(f(&state.doc, self.id))
            }
        }
    }

    /// Whether the handle is current in `state`.
    pub fn check(&self, state: &State) -> Outcome<()> {
        if state.generation == self.generation && state.doc.is_live(self.id) {
            Ok(())
        } else {
            Err(Failure::Stale(format!(
                "element '{}' belongs to a document edited since it was looked up; look it up again by path",
                self.path
            )))
        }
    }

    /// Handles on `ids` of the same owner.
    fn siblings(&self, ids: impl FnOnce(&Document, ElementId) -> Vec<ElementId>) -> PyResult<Vec<PyElement>> {
        match &self.owner {
            Owner::Library(library) => Ok(ids(library, self.id)
                .into_iter()
                .map(|id| PyElement { owner: self.owner.clone_ref(), id, generation: 0, path: library.path(id) })
                .collect()),
            Owner::Document(doc) => {
                let state = doc.get().read();
                self.check(&state)?;
                Ok(ids(&state.doc, self.id).into_iter().map(|id| PyElement::local(doc, &state, id)).collect())
            }
        }
    }

    /// A handle on a definition element `element`, seen from this one.
    fn of_def(&self, element: ElementRef) -> PyResult<PyElement> {
        match &self.owner {
            Owner::Library(library) => Ok(PyElement {
                owner: self.owner.clone_ref(),
                id: element.id,
                generation: 0,
                path: library.path(element.id),
            }),
            Owner::Document(doc) => {
                let state = doc.get().read();
                Ok(PyElement::of_ref(doc, &state, element))
            }
        }
    }

    /// Edits the element's document (`EditError` for the data library).
    fn edit<R>(&self, f: impl FnOnce(&mut Document, ElementId) -> Result<R, mtlx::EditError>) -> PyResult<R> {
        match &self.owner {
            Owner::Library(_) => {
                Err(Failure::Edit(format!("'{}' belongs to the data library, which is not edited", self.path)).into())
            }
            Owner::Document(doc) => {
                let mut state = doc.get().write_lock();
                self.check(&state)?;
                state.edited = true;
                f(&mut state.doc, self.id).map_err(|e| Failure::Edit(e.to_string()).into())
            }
        }
    }

    fn same_owner(&self, other: &PyElement) -> bool {
        match (&self.owner, &other.owner) {
            (Owner::Document(a), Owner::Document(b)) => a.is(b),
            (Owner::Library(a), Owner::Library(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}

/// Child elements that are MaterialX elements (no comments or blank lines).
fn children_of(doc: &Document, id: ElementId, kind: Option<ElementKind>) -> Vec<ElementId> {
    doc.children(id).filter(|&c| kind.is_none_or(|k| doc.kind(c) == k)).collect()
}

#[pymethods]
impl PyElement {
    /// The name path (`graph/node/input`).
    #[getter]
    fn path(&self) -> PyResult<String> {
        self.with(|doc, id| doc.path(id))
    }

    /// The name.
    #[getter]
    fn name(&self) -> PyResult<String> {
        self.with(|doc, id| doc.name(id).to_owned())
    }

    /// The category: the XML tag (`image`, `input`, `nodegraph`...).
    #[getter]
    fn category(&self) -> PyResult<String> {
        self.with(|doc, id| doc.category(id).to_owned())
    }

    /// The `type` attribute, "" if there is none.
    #[getter]
    #[pyo3(name = "type")]
    fn type_name(&self) -> PyResult<String> {
        self.with(|doc, id| doc.attribute(id, "type").unwrap_or("").to_owned())
    }

    /// The `value` attribute, or None.
    #[getter]
    fn value(&self) -> PyResult<Option<String>> {
        self.with(|doc, id| doc.attribute(id, "value").map(str::to_owned))
    }

    /// The nodedef this node (or nodegraph) resolves to, as MaterialX's
    /// `getNodeDef` picks it; None when none matches, or for other elements.
    #[getter]
    fn nodedef(&self) -> PyResult<Option<PyElement>> {
        let found = self.with(|doc, id| {
            let defs = Definitions::of(doc);
            match doc.kind(id) {
                ElementKind::Node => defs.nodedef(id),
                ElementKind::NodeGraph => defs.nodegraph_nodedef(ElementRef::local(id)),
                _ => None,
            }
        })?;
        found.map(|nd| self.of_def(nd)).transpose()
    }

    /// The parent element; None for an element at document scope.
    #[getter]
    fn parent(&self) -> PyResult<Option<PyElement>> {
        Ok(self.siblings(|doc, id| doc.parent(id).filter(|&p| p != ElementId::ROOT).into_iter().collect())?.pop())
    }

    /// The child elements, in document order (comments left out).
    #[getter]
    fn children(&self) -> PyResult<Vec<PyElement>> {
        self.siblings(|doc, id| children_of(doc, id, None))
    }

    /// The `<input>` children.
    #[getter]
    fn inputs(&self) -> PyResult<Vec<PyElement>> {
        self.siblings(|doc, id| children_of(doc, id, Some(ElementKind::Input)))
    }

    /// The `<output>` children.
    #[getter]
    fn outputs(&self) -> PyResult<Vec<PyElement>> {
        self.siblings(|doc, id| children_of(doc, id, Some(ElementKind::Output)))
    }

    /// The node children (of a nodegraph).
    fn nodes(&self) -> PyResult<Vec<PyElement>> {
        self.siblings(|doc, id| children_of(doc, id, Some(ElementKind::Node)))
    }

    /// The attributes, in the order they were written, as a mapping that
    /// reads and edits them.
    #[getter]
    fn attributes(slf: &Bound<'_, Self>) -> PyResult<Attributes> {
        let this = slf.get();
        this.with(|_, _| ())?;
        Ok(Attributes { element: slf.clone().unbind() })
    }

    /// What this port is connected to: the upstream node, the nodegraph
    /// output, the interface input or the document output its binding
    /// names; None when it has none. A binding that names nothing raises
    /// `ConnectionError`.
    #[getter]
    fn connection(&self) -> PyResult<Option<PyElement>> {
        let found = self.with(|doc, id| {
            if !matches!(doc.kind(id), ElementKind::Input | ElementKind::Output) {
                return Ok(None);
            }
            match connections::connection(doc, id) {
                Ok(None) => Ok(None),
                Ok(Some(c)) => Ok(Some(match c.source {
                    Source::Node { node, .. } => ElementRef::local(node),
                    Source::GraphOutput { output, .. } => ElementRef::local(output),
                    Source::Interface { input, .. } => input,
                    Source::DocumentOutput { output } => ElementRef::local(output),
                })),
                Err(broken) => Err(Failure::Connection(format!("'{}': {broken}", doc.path(id)))),
            }
        })??;
        // Seen from an element of the library, "local" is the library.
        found.map(|r| self.of_def(r)).transpose()
    }

    /// The line (1-based) of the element's start tag, or None if it was not read from a file.
    #[getter]
    fn line(&self) -> PyResult<Option<u32>> {
        self.with(|doc, id| doc.location(id).map(|(_, lc)| lc.line))
    }

    /// The column (1-based, in characters) of the element's start tag, or None.
    #[getter]
    fn column(&self) -> PyResult<Option<u32>> {
        self.with(|doc, id| doc.location(id).map(|(_, lc)| lc.column))
    }

    /// The document the element belongs to (None for an element of the data library).
    #[getter]
    fn document(&self, py: Python<'_>) -> Option<Py<PyDocument>> {
        match &self.owner {
            Owner::Document(doc) => Some(doc.clone_ref(py)),
            Owner::Library(_) => None,
        }
    }

    /// Whether the element belongs to the data library.
    #[getter]
    fn in_library(&self) -> bool {
        matches!(self.owner, Owner::Library(_))
    }

    /// Whether the handle still stands for its element (the document was not
    /// edited in a way that could move or remove elements since).
    #[getter]
    fn is_current(&self) -> bool {
        self.with(|_, _| ()).is_ok()
    }

    /// The value of attribute `name`, or `default`.
    #[pyo3(signature = (name, default=None))]
    fn get(&self, py: Python<'_>, name: &str, default: Option<Py<PyAny>>) -> PyResult<Py<PyAny>> {
        match self.with(|doc, id| doc.attribute(id, name).map(str::to_owned))? {
            Some(v) => Ok(PyString::new(py, &v).into_any().unbind()),
            None => Ok(default.unwrap_or_else(|| py.None())),
        }
    }

    /// Sets attribute `name` to `value` (added last when new).
    fn set_attribute(&self, name: &str, value: &str) -> PyResult<()> {
        self.edit(|doc, id| doc.set_attribute(id, name, value))
    }

    /// Removes attribute `name`; whether it was there.
    fn remove_attribute(&self, name: &str) -> PyResult<bool> {
        self.edit(|doc, id| doc.remove_attribute(id, name))
    }

    /// The child named `name` (`KeyError` if none).
    fn __getitem__(&self, name: &str) -> PyResult<PyElement> {
        let mut found = self.siblings(|doc, id| doc.child(id, name).into_iter().collect())?;
        found.pop().ok_or_else(|| PyKeyError::new_err(format!("no child '{name}' in '{}'", self.path)))
    }

    fn __contains__(&self, name: &str) -> PyResult<bool> {
        self.with(|doc, id| doc.child(id, name).is_some())
    }

    fn __iter__(&self) -> PyResult<ElementIter> {
        Ok(ElementIter { items: self.children()?.into_iter() })
    }

    fn __len__(&self) -> PyResult<usize> {
        self.with(|doc, id| doc.children(id).count())
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyElement>().is_ok_and(|o| {
            let o = o.get();
            self.same_owner(o) && self.id == o.id && self.generation == o.generation
        })
    }

    fn __hash__(&self) -> u64 {
        let owner = match &self.owner {
            Owner::Document(d) => d.as_ptr() as usize as u64,
            Owner::Library(l) => Arc::as_ptr(l) as usize as u64,
        };
        owner ^ ((self.id.index() as u64) << 20) ^ self.generation.rotate_left(40)
    }

    fn __repr__(&self) -> String {
        match self.with(|doc, id| (doc.path(id), doc.category(id).to_owned())) {
            Ok((path, category)) => format!("<mtlx.Element {category} '{path}'>"),
            Err(_) => format!("<mtlx.Element '{}' (stale)>", self.path),
        }
    }
}

/// Iterates over a list of element handles.
#[pyclass(module = "mtlx")]
pub struct ElementIter {
    pub items: std::vec::IntoIter<PyElement>,
}

#[pymethods]
impl ElementIter {
    fn __iter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __next__(&mut self) -> Option<PyElement> {
        self.items.next()
    }
}

/// The attributes of an element: an ordered mapping of names to string
/// values, read live from the document; assigning or deleting a key edits
/// the element.
#[pyclass(module = "mtlx", name = "Attributes", frozen, mapping)]
pub struct Attributes {
    element: Py<PyElement>,
}

impl Attributes {
    fn pairs(&self) -> PyResult<Vec<(String, String)>> {
        self.element.get().with(|doc, id| doc.attributes(id).map(|(k, v)| (k.to_owned(), v.to_owned())).collect())
    }
}

#[pymethods]
impl Attributes {
    fn __getitem__(&self, name: &str) -> PyResult<String> {
        self.element
            .get()
            .with(|doc, id| doc.attribute(id, name).map(str::to_owned))?
            .ok_or_else(|| PyKeyError::new_err(name.to_owned()))
    }

    fn __setitem__(&self, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let Ok(value) = value.cast::<PyString>() else {
            return Err(PyTypeError::new_err(format!(
                "attribute values are strings, not {}",
                value.get_type().name().map(|n| n.to_string()).unwrap_or_default()
            )));
        };
        self.element.get().set_attribute(name, &value.to_cow()?)
    }

    fn __delitem__(&self, name: &str) -> PyResult<()> {
        if self.element.get().remove_attribute(name)? { Ok(()) } else { Err(PyKeyError::new_err(name.to_owned())) }
    }

    fn __contains__(&self, name: &str) -> PyResult<bool> {
        self.element.get().with(|doc, id| doc.has_attribute(id, name))
    }

    fn __len__(&self) -> PyResult<usize> {
        self.element.get().with(|doc, id| doc.attributes(id).len())
    }

    fn __iter__(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let keys = self.keys()?;
        Ok(pyo3::types::PyList::new(py, keys)?.try_iter()?.into_any().unbind())
    }

    /// The names, in order.
    fn keys(&self) -> PyResult<Vec<String>> {
        Ok(self.pairs()?.into_iter().map(|(k, _)| k).collect())
    }

    /// The values, in order.
    fn values(&self) -> PyResult<Vec<String>> {
        Ok(self.pairs()?.into_iter().map(|(_, v)| v).collect())
    }

    /// The (name, value) pairs, in order.
    fn items(&self) -> PyResult<Vec<(String, String)>> {
        self.pairs()
    }

    /// The value of `name`, or `default`.
    #[pyo3(signature = (name, default=None))]
    fn get(&self, py: Python<'_>, name: &str, default: Option<Py<PyAny>>) -> PyResult<Py<PyAny>> {
        self.element.get().get(py, name, default)
    }

    fn __eq__(&self, py: Python<'_>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        let mine = pyo3::types::PyDict::new(py);
        for (k, v) in self.pairs()? {
            mine.set_item(k, v)?;
        }
        if let Ok(o) = other.cast::<Attributes>() {
            return Ok(self.pairs()? == o.get().pairs()?);
        }
        mine.as_any().eq(other)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let items: Vec<String> =
            self.pairs()?.iter().map(|(k, v)| format!("{}: {}", py_repr(py, k), py_repr(py, v))).collect();
        Ok(format!("Attributes({{{}}})", items.join(", ")))
    }
}

fn py_repr(py: Python<'_>, s: &str) -> String {
    PyString::new(py, s).repr().map(|r| r.to_string()).unwrap_or_else(|_| format!("'{s}'"))
}

/// An operation's target: a path, or an element handle of this document.
pub enum Target {
    Path(String),
    Element { id: ElementId, generation: u64, path: String },
}

impl Target {
    /// `arg` as a target of an operation of `doc`: a str path, or an
    /// `Element` of this very document.
    pub fn of(doc: &Bound<'_, PyDocument>, arg: &Bound<'_, PyAny>) -> PyResult<Target> {
        if let Ok(s) = arg.cast::<PyString>() {
            return Ok(Target::Path(s.to_cow()?.into_owned()));
        }
        if let Ok(e) = arg.cast::<PyElement>() {
            let e = e.get();
            return match &e.owner {
                Owner::Document(d) if d.is(doc) => {
                    Ok(Target::Element { id: e.id, generation: e.generation, path: e.path.clone() })
                }
                Owner::Document(_) => Err(Failure::Foreign(format!(
                    "element '{}' belongs to another document; look it up in this one by path",
                    e.path
                ))
                .into()),
                Owner::Library(_) => Err(Failure::Foreign(format!(
                    "element '{}' belongs to the data library, not to this document",
                    e.path
                ))
                .into()),
            };
        }
        Err(PyTypeError::new_err(format!(
            "expected an element path (str) or an mtlx.Element, not {}",
            arg.get_type().name().map(|n| n.to_string()).unwrap_or_default()
        )))
    }

    /// Targets for each item of a list of them (a single str is refused:
    /// it would be taken for a list of one-letter paths).
    pub fn list(doc: &Bound<'_, PyDocument>, args: &Bound<'_, PyAny>) -> PyResult<Vec<Target>> {
        if args.is_instance_of::<PyString>() {
            return Err(PyTypeError::new_err("expected a list of element paths or elements, not a str"));
        }
        args.try_iter()?.map(|item| Target::of(doc, &item?)).collect()
    }

    /// The element the target stands for in `state`, if it is there.
    pub fn find(&self, state: &State) -> Outcome<Option<ElementId>> {
        match self {
            Target::Path(path) => Ok(state.doc.find_path(path).filter(|&id| id != ElementId::ROOT)),
            Target::Element { id, generation, path } => {
                if state.generation == *generation && state.doc.is_live(*id) {
                    Ok(Some(*id))
                } else {
                    Err(Failure::Stale(format!(
                        "element '{path}' belongs to a document edited since it was looked up; look it up again by path"
                    )))
                }
            }
        }
    }

    /// The target's path, as given or as it was when looked up.
    pub fn text(&self) -> &str {
        match self {
            Target::Path(p) => p,
            Target::Element { path, .. } => path,
        }
    }
}
