//! `mtlx.Graph`: a diagram of a document's graph (upstream of some roots),
//! drawn as `mtlx graph` draws it, and shown by Jupyter.

use crate::reports::json_to_py;
use mtlx::export::{Diagram, Direction, dot, html, json, mermaid, svg};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A diagram of a document's graph upstream of some roots (`Document.graph`),
/// drawn as `mtlx graph` draws it: Mermaid, DOT, SVG, HTML; Jupyter shows it.
#[pyclass(module = "mtlx", name = "Graph", frozen)]
pub struct PyGraph {
    diagram: Diagram,
    title: String,
}

impl PyGraph {
    pub fn new(diagram: Diagram, title: String) -> PyGraph {
        PyGraph { diagram, title }
    }

    fn render(&self, py: Python<'_>, direction: &str, f: fn(&Diagram, Direction) -> String) -> PyResult<String> {
        let direction = parse_direction(direction)?;
        Ok(py.detach(|| f(&self.diagram, direction)))
    }
}

fn parse_direction(direction: &str) -> PyResult<Direction> {
    match direction.to_ascii_uppercase().as_str() {
        "TD" | "TB" => Ok(Direction::TD),
        "LR" => Ok(Direction::LR),
        "BT" => Ok(Direction::BT),
        "RL" => Ok(Direction::RL),
        _ => Err(PyValueError::new_err(format!("direction must be TD, LR, BT or RL, not {direction:?}"))),
    }
}

#[pymethods]
impl PyGraph {
    /// Mermaid, in the notation of the graph-handling document.
    #[pyo3(signature = (direction="TD"))]
    pub fn to_mermaid(&self, py: Python<'_>, direction: &str) -> PyResult<String> {
        self.render(py, direction, mermaid::render)
    }

    /// Graphviz DOT.
    #[pyo3(signature = (direction="TD"))]
    pub fn to_dot(&self, py: Python<'_>, direction: &str) -> PyResult<String> {
        self.render(py, direction, dot::render)
    }

    /// A standalone SVG picture.
    #[pyo3(signature = (direction="TD"))]
    pub fn to_svg(&self, py: Python<'_>, direction: &str) -> PyResult<String> {
        self.render(py, direction, svg::render)
    }

    /// A self-contained HTML page (pan, zoom, tooltips).
    #[pyo3(signature = (direction="TD"))]
    pub fn to_html(&self, py: Python<'_>, direction: &str) -> PyResult<String> {
        let direction = parse_direction(direction)?;
        Ok(py.detach(|| html::render(&self.diagram, direction, &self.title)))
    }

    /// The diagram model, as `mtlx graph --format json` prints it.
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        json_to_py(py, &json::to_value(&self.diagram))
    }

    /// The walks stopped by a cycle (the diagram holds what came before).
    #[getter]
    fn errors(&self) -> Vec<String> {
        self.diagram.errors.iter().map(ToString::to_string).collect()
    }

    fn __len__(&self) -> usize {
        self.diagram.nodes.len()
    }

    fn _repr_svg_(&self, py: Python<'_>) -> PyResult<String> {
        self.to_svg(py, "TD")
    }

    /// The SVG picture in a box that scrolls when it is wide.
    pub fn _repr_html_(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!("<div style=\"overflow:auto;max-height:48em\">{}</div>", self.to_svg(py, "TD")?))
    }

    fn __repr__(&self) -> String {
        format!(
            "<mtlx.Graph: {} nodes, {} edges, {} nodegraphs>",
            self.diagram.nodes.len(),
            self.diagram.edges.len(),
            self.diagram.clusters.len()
        )
    }
}
