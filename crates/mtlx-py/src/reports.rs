//! Results as Python objects: diagnostics, validation reports of files,
//! shader graphs.

use mtlx::diagnostic::Code;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::Value;

/// One problem found in a document, as `mtlx validate --format json`
/// reports it.
#[pyclass(module = "mtlx", name = "Diagnostic", frozen, get_all, eq)]
#[derive(Clone, PartialEq)]
pub struct PyDiagnostic {
    /// "error" or "warning".
    pub severity: String,
    /// The rule's stable code (`MTLX-E101`).
    pub code: String,
    /// What is wrong.
    pub message: String,
    /// The path of the element at fault, or None for the document.
    pub element: Option<String>,
    /// The 1-based line, or None.
    pub line: Option<u32>,
    /// The 1-based column (characters), or None.
    pub column: Option<u32>,
}

impl PyDiagnostic {
    pub fn from_library(d: &mtlx::diagnostic::Diagnostic) -> PyDiagnostic {
        PyDiagnostic {
            severity: d.severity.as_str().to_owned(),
            code: d.code.as_str().to_owned(),
            message: d.message.clone(),
            element: d.path.clone(),
            line: d.line(),
            column: d.column(),
        }
    }

    /// The one diagnostic `mtlx validate` gives a file it cannot read.
    pub fn unreadable(e: &mtlx::ReadError) -> PyDiagnostic {
        let (line, column) = e.line_col().map_or((None, None), |(l, c)| (Some(l), Some(c)));
        PyDiagnostic {
            severity: "error".to_owned(),
            code: Code::Unreadable.as_str().to_owned(),
            message: e.to_string(),
            element: None,
            line,
            column,
        }
    }

    pub fn is_error(&self) -> bool {
        self.severity == "error"
    }
}

#[pymethods]
impl PyDiagnostic {
    /// The diagnostic as the dict of `mtlx validate --format json`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("severity", &self.severity)?;
        d.set_item("code", &self.code)?;
        d.set_item("message", &self.message)?;
        d.set_item("element", &self.element)?;
        d.set_item("line", self.line)?;
        d.set_item("column", self.column)?;
        Ok(d)
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        (&self.severity, &self.code, &self.message, &self.element, self.line, self.column).hash(&mut h);
        h.finish()
    }

    /// `error[MTLX-E101] graph/node/in: message (line 8, column 5)`.
    fn __str__(&self) -> String {
        let element = self.element.as_deref().map(|e| format!("{e}: ")).unwrap_or_default();
        let place = match (self.line, self.column) {
            (Some(l), Some(c)) => format!(" (line {l}, column {c})"),
            (Some(l), None) => format!(" (line {l})"),
            _ => String::new(),
        };
        format!("{}[{}] {element}{}{place}", self.severity, self.code, self.message)
    }

    fn __repr__(&self) -> String {
        format!(
            "Diagnostic(severity={:?}, code={:?}, message={:?}, element={:?}, line={:?}, column={:?})",
            self.severity, self.code, self.message, self.element, self.line, self.column
        )
    }
}

/// The validation of one file by `mtlx.validate_files`, as an entry of
/// `mtlx validate --format json`.
#[pyclass(module = "mtlx", name = "FileReport", frozen, get_all)]
pub struct PyFileReport {
    /// The file as given.
    pub file: String,
    /// False when an error is present (with `strict`, when anything is).
    pub ok: bool,
    /// Its diagnostics; one `MTLX-E000` when it could not be read.
    pub diagnostics: Vec<PyDiagnostic>,
}

#[pymethods]
impl PyFileReport {
    /// The report as the dict of `mtlx validate --format json`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("file", &self.file)?;
        d.set_item("ok", self.ok)?;
        let list = PyList::empty(py);
        for diag in &self.diagnostics {
            list.append(diag.to_dict(py)?)?;
        }
        d.set_item("diagnostics", list)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!("<mtlx.FileReport '{}' ok={} diagnostics={}>", self.file, self.ok, self.diagnostics.len())
    }
}

/// The shader-generation graph of a renderable element, as `mtlx
/// shadergraph --format json` reports it.
#[pyclass(module = "mtlx", name = "ShaderGraph", frozen)]
pub struct PyShaderGraph {
    graph: mtlx::shadergraph::ShaderGraph,
    json: Value,
}

impl PyShaderGraph {
    pub fn new(graph: mtlx::shadergraph::ShaderGraph) -> PyShaderGraph {
        let json = serde_json::to_value(&graph).unwrap_or(Value::Null);
        PyShaderGraph { graph, json }
    }
}

#[pymethods]
impl PyShaderGraph {
    /// The path of the element it was built from.
    #[getter]
    fn element(&self) -> &str {
        &self.graph.element
    }

    /// The element paths of the public ports: those MaterialX 1.39.5's GLSL
    /// generator publishes as public uniforms.
    #[getter]
    fn public_inputs(&self) -> Vec<String> {
        self.graph.public_paths().map(str::to_owned).collect()
    }

    /// The public ports in full: dicts of `path`, `name` (the uniform's),
    /// `type`, `value` and `kind` (what made the port public).
    #[getter]
    fn public_ports<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let kinds = serde_json::to_value(self.graph.public_inputs.iter().map(|p| p.kind).collect::<Vec<_>>())
            .unwrap_or(Value::Null);
        self.graph
            .public_inputs
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let d = PyDict::new(py);
                d.set_item("path", &p.path)?;
                d.set_item("name", &p.name)?;
                d.set_item("type", &p.type_name)?;
                d.set_item("value", &p.value)?;
                d.set_item("kind", kinds.get(i).and_then(Value::as_str))?;
                Ok(d)
            })
            .collect()
    }

    /// The private ports: every node input that does not read a public
    /// port, as dicts of `node`, `input`, `type`, `value`, `connection`
    /// (`NODE.OUTPUT` or None) and `path` (where its binding comes from).
    #[getter]
    fn private_ports<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let mut out = Vec::new();
        for node in &self.graph.nodes {
            for input in node.inputs.iter().filter(|i| !i.public) {
                let d = PyDict::new(py);
                d.set_item("node", &node.name)?;
                d.set_item("input", &input.name)?;
                d.set_item("type", &input.type_name)?;
                d.set_item("value", &input.value)?;
                d.set_item("connection", input.connection.as_ref().map(|c| format!("{}.{}", c.node_name, c.output)))?;
                d.set_item("path", &input.path)?;
                out.push(d);
            }
        }
        Ok(out)
    }

    /// The nodes, upstream first, as dicts (`name`, `category`, `nodedef`,
    /// `inputs`, `outputs`) as in the JSON of `mtlx shadergraph`.
    #[getter]
    fn nodes(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        json_to_py(py, &self.json["nodes"])
    }

    /// The roots, as dicts.
    #[getter]
    fn outputs(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        json_to_py(py, &self.json["outputs"])
    }

    /// The whole graph as the JSON object of `mtlx shadergraph --format json`.
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        json_to_py(py, &self.json)
    }

    fn __len__(&self) -> usize {
        self.graph.nodes.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<mtlx.ShaderGraph '{}': {} nodes, {} public inputs>",
            self.graph.element,
            self.graph.nodes.len(),
            self.graph.public_inputs.len()
        )
    }
}

/// A JSON value as the Python value `json.loads` would give.
pub fn json_to_py(py: Python<'_>, value: &Value) -> PyResult<Py<PyAny>> {
    Ok(match value {
        Value::Null => py.None(),
        Value::Bool(b) => pyo3::types::PyBool::new(py, *b).to_owned().into_any().unbind(),
        Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any().unbind(),
            (None, Some(f)) => f.into_pyobject(py)?.into_any().unbind(),
            (None, None) => py.None(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any().unbind(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(json_to_py(py, item)?)?;
            }
            list.into_any().unbind()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, json_to_py(py, v)?)?;
            }
            dict.into_any().unbind()
        }
    })
}
