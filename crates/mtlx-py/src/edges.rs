//! The edges of a walk for Python: a list of (upstream, connecting input
//! or None, downstream) path tuples.
//!
//! A node is the upstream end of the edge into each port it feeds and the
//! downstream end of the edge from each of its inputs, so a long walk
//! names far fewer elements than it has edge ends (80 000 edges of the
//! large benchmark document name 130 000 elements at 240 000 ends). There,
//! each element's path is built and made a Python string once, and its
//! edges take references to it.

use mtlx::traverse::{Edge, path_of};
use mtlx::{Document, ElementRef};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyString, PyTuple};

/// An edge as positions in [`EdgePaths::paths`].
type Ends = (u32, Option<u32>, u32);

/// No path yet for this element (in [`EdgePaths::slots`]).
const NONE_YET: u32 = u32::MAX;

/// The edges of a walk by the paths of their elements, gathered without the
/// GIL; [`EdgePaths::to_list`] makes the Python objects.
#[derive(Debug)]
pub struct EdgePaths {
    paths: Vec<String>,
    edges: Vec<Ends>,
}

impl EdgePaths {
    /// The paths of `edges`, walked in `doc` (their elements may be in its
    /// data library).
    pub fn of(doc: &Document, edges: &[Edge]) -> EdgePaths {
        let mut out = EdgePaths { paths: Vec::new(), edges: Vec::with_capacity(edges.len()) };
        // Where each element of the document has its path in `paths`,
        // by id: a table as long as the document, worth filling only when
        // the walk is long against it (a short walk in a large document
        // builds its few repeated paths again instead). Library elements,
        // met only inside definitions, always get a path of their own.
        let mut slots = if edges.len().saturating_mul(16) >= doc.arena_len() {
            vec![NONE_YET; doc.arena_len()]
        } else {
            Vec::new()
        };
        for edge in edges {
            let mut slot = |element: ElementRef| out_slot(&mut out.paths, &mut slots, doc, element);
            let ends = (slot(edge.upstream), edge.connecting.map(&mut slot), slot(edge.downstream));
            out.edges.push(ends);
        }
        out
    }

    /// The edges as a list of path tuples.
    pub fn to_list<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let strings: Vec<Bound<'py, PyAny>> = self.paths.iter().map(|p| PyString::new(py, p).into_any()).collect();
        let none = py.None().into_bound(py);
        let string = |slot: u32| strings.get(slot as usize).unwrap_or(&none);
        let tuples = self
            .edges
            .iter()
            .map(|&(upstream, connecting, downstream)| {
                PyTuple::new(py, [string(upstream), connecting.map_or(&none, string), string(downstream)])
            })
            .collect::<PyResult<Vec<_>>>()?;
        PyList::new(py, tuples)
    }
}

/// The position in `paths` of `element`'s path, added now unless `slots`
/// (empty, or one entry per element of `doc`) has it already.
fn out_slot(paths: &mut Vec<String>, slots: &mut [u32], doc: &Document, element: ElementRef) -> u32 {
    // A walk has fewer edge ends than u32 positions: its list of tuples
    // would not fit in memory long before.
    let next = u32::try_from(paths.len()).unwrap_or(NONE_YET - 1);
    let known = (!element.in_library).then(|| slots.get_mut(element.id.index())).flatten();
    match known {
        Some(&mut slot) if slot != NONE_YET => slot,
        known => {
            if let Some(slot) = known {
                *slot = next;
            }
            paths.push(path_of(doc, element));
            next
        }
    }
}
