//! The package's exceptions, and the one error type the work done without
//! the GIL returns (Python objects can only be made once it is held again).
//!
//! Messages are the command line's: the library's error types print them.

use pyo3::exceptions::{PyKeyError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    mtlx,
    ReadError,
    PyValueError,
    "A file could not be read, or is not well-formed MaterialX XML. `line` and `column` (1-based, or None) say where; `path` names the file."
);
pyo3::create_exception!(
    mtlx,
    EditError,
    PyValueError,
    "An edit (flatten, group, interface, publish, complete, an attribute) was refused for a reason found in the document; the document is as it was, unless the message says otherwise."
);
pyo3::create_exception!(
    mtlx,
    TraverseError,
    PyValueError,
    "A graph walk stopped, at a cycle: `edges` holds the edges found before it."
);
pyo3::create_exception!(
    mtlx,
    ShaderGraphError,
    PyValueError,
    "No shader-generation graph could be built for the element."
);
pyo3::create_exception!(
    mtlx,
    ConnectionError,
    PyValueError,
    "A port's binding (nodename, nodegraph, output, interfacename) refers to nothing."
);
pyo3::create_exception!(
    mtlx,
    StaleElementError,
    PyRuntimeError,
    "The element belongs to a document that was edited (or whose element was removed) since it was looked up: look it up again by path."
);
pyo3::create_exception!(
    mtlx,
    ForeignElementError,
    PyValueError,
    "The element belongs to another document (or to the data library) than the one asked."
);

/// Why an operation failed, kept as plain data until the GIL is held.
#[derive(Debug)]
pub enum Failure {
    /// A file could not be read or parsed.
    Read(mtlx::ReadError),
    /// A missing library folder, an unwritable output: a `ReadError`
    /// without a position, or an `OSError`.
    Io(std::io::Error),
    /// A library folder given that does not exist.
    Library(String),
    /// No element at that path (`KeyError`).
    Key(String),
    /// An element of the wrong kind for the operation (`ValueError`).
    Value(String),
    /// An argument of the wrong type (`TypeError`).
    Type(String),
    /// An edit refused.
    Edit(String),
    /// A walk stopped at a cycle, with the edges found before it.
    Traverse { message: String, edges: crate::edges::EdgePaths },
    /// No shader graph.
    ShaderGraph(String),
    /// A broken binding.
    Connection(String),
    /// An element of an edited document.
    Stale(String),
    /// An element of another document.
    Foreign(String),
}

pub type Outcome<T> = Result<T, Failure>;

impl From<mtlx::ReadError> for Failure {
    fn from(e: mtlx::ReadError) -> Self {
        Failure::Read(e)
    }
}

impl From<std::io::Error> for Failure {
    fn from(e: std::io::Error) -> Self {
        Failure::Io(e)
    }
}

impl From<Failure> for PyErr {
    fn from(failure: Failure) -> PyErr {
        match failure {
            Failure::Read(e) => read_error(&e),
            Failure::Library(message) => positioned(ReadError::new_err(message.clone()), None, None, None),
            Failure::Io(e) => e.into(),
            Failure::Key(m) => PyKeyError::new_err(m),
            Failure::Value(m) => PyValueError::new_err(m),
            Failure::Type(m) => PyTypeError::new_err(m),
            Failure::Edit(m) => EditError::new_err(m),
            Failure::Traverse { message, edges } => {
                let err = TraverseError::new_err(message);
                Python::attach(|py| {
                    if let Ok(edges) = edges.to_list(py) {
                        let _ = err.value(py).setattr("edges", edges);
                    }
                });
                err
            }
            Failure::ShaderGraph(m) => ShaderGraphError::new_err(m),
            Failure::Connection(m) => ConnectionError::new_err(m),
            Failure::Stale(m) => StaleElementError::new_err(m),
            Failure::Foreign(m) => ForeignElementError::new_err(m),
        }
    }
}

/// A `ReadError` with the library error's message, file and position.
fn read_error(e: &mtlx::ReadError) -> PyErr {
    let (line, column) = e.line_col().map_or((None, None), |(l, c)| (Some(l), Some(c)));
    let path = match e {
        mtlx::ReadError::Io { path, .. } | mtlx::ReadError::Syntax { path, .. } => Some(path.display().to_string()),
        _ => None,
    };
    positioned(ReadError::new_err(e.to_string()), line, column, path)
}

fn positioned(err: PyErr, line: Option<u32>, column: Option<u32>, path: Option<String>) -> PyErr {
    Python::attach(|py| {
        let value = err.value(py);
        let _ = value.setattr("line", line);
        let _ = value.setattr("column", column);
        let _ = value.setattr("path", path);
    });
    err
}
