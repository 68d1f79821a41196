//! Synthetic documents of any size, for benchmarks and stress tests.
//!
//! [`generate`] writes a valid MaterialX 1.39 document (against the
//! standard libraries) made of independent *groups*, each exercising what
//! graph handling has to cope with:
//!
//! - a document-scope `constant` feeding a compound nodegraph `graph_<g>`
//!   through its interface input `in` (nodename link into the interface);
//! - inside it, optionally [`SyntheticSpec::nesting`] levels of nested
//!   compound nodegraphs `level1/level2/...`, each passing `in` down by
//!   `interfacename` and its result up through a `dot` bound by
//!   `nodegraph` + `output`;
//! - in the innermost graph, a *hub* node bound to the interface, a long
//!   chain of [`SyntheticSpec::chain_length`] nodes from it (every
//!   [`SyntheticSpec::functional_every`]-th one a `contrast`, which the
//!   standard library implements with a functional nodegraph), and a wide
//!   fan-out: [`SyntheticSpec::fan_out`] `add` nodes that all read the hub
//!   and fold the chain's end into one result, the graph's output `out`;
//! - with [`SyntheticSpec::textures`], a uniform `filename` interface input
//!   `file` passed through a `dot` into an `image`, which the hub reads as
//!   its second input;
//! - with [`SyntheticSpec::materials`], a `standard_surface` reading
//!   `graph_<g>/out` by `nodegraph` + `output`, and a `surfacematerial`.
//!
//! [`SyntheticSpec::validation`] is the shape the validation benchmarks use:
//! every node has a standard-library definition and every rule holds, so
//! the document validates with no diagnostic at all.
//!
//! The roots are `graph_<g>/out` (and `mat_<g>` with materials). Everything
//! is `float` but the shading nodes, so every connection type-checks.
//!
//! ```
//! use mtlx::synthetic::{SyntheticSpec, generate_document};
//! let doc = generate_document(&SyntheticSpec { nodes: 200, ..SyntheticSpec::default() }).unwrap();
//! assert!(doc.find_path("graph_0/out").is_some());
//! ```

use crate::document::Document;
use crate::xml::{ReadError, ReadOptions, read_str};
use std::fmt::Write;

/// The shape of a synthetic document. See the [module docs](self).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SyntheticSpec {
    /// About how many nodes in all: the document has as many whole groups as
    /// fit (at least one).
    pub nodes: usize,
    /// Nodes in each group's chain (at least one: the hub).
    pub chain_length: usize,
    /// Nodes reading each group's hub besides the chain.
    pub fan_out: usize,
    /// Compound nodegraphs nested inside each group's nodegraph.
    pub nesting: usize,
    /// Every how many chain nodes one is a functional-graph `contrast`
    /// (0: none).
    pub functional_every: usize,
    /// Whether each group ends in a shader and a material.
    pub materials: bool,
    /// Whether each group's innermost graph reads an image through a
    /// uniform filename interface input.
    pub textures: bool,
}

impl Default for SyntheticSpec {
    fn default() -> Self {
        SyntheticSpec {
            nodes: 1000,
            chain_length: 20,
            fan_out: 8,
            nesting: 1,
            functional_every: 5,
            materials: true,
            textures: false,
        }
    }
}

impl SyntheticSpec {
    /// About `nodes` nodes in groups of 100 (a chain of 90, a fan-out of 5,
    /// a texture, a material), which validate against the standard libraries
    /// with no diagnostic, for mtlx and MaterialX alike (no nested graphs:
    /// MaterialX looks up `nodegraph` bindings at document scope only).
    pub fn validation(nodes: usize) -> SyntheticSpec {
        SyntheticSpec {
            nodes,
            chain_length: 90,
            fan_out: 5,
            nesting: 0,
            functional_every: 10,
            materials: true,
            textures: true,
        }
    }

    /// Nodes in one group.
    pub fn nodes_per_group(&self) -> usize {
        1 + self.chain_length.max(1)
            + self.fan_out
            + self.nesting
            + if self.materials { 2 } else { 0 }
            + if self.textures { 2 } else { 0 }
    }

    /// How many groups the document has.
    pub fn groups(&self) -> usize {
        (self.nodes / self.nodes_per_group()).max(1)
    }

    /// How many nodes the document has.
    pub fn node_count(&self) -> usize {
        self.groups() * self.nodes_per_group()
    }
}

/// The document's XML text.
pub fn generate(spec: &SyntheticSpec) -> String {
    let mut out = String::with_capacity(spec.node_count() * 160);
    out.push_str("<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n");
    for g in 0..spec.groups() {
        group(spec, g, &mut out);
    }
    out.push_str("</materialx>\n");
    out
}

/// The document, read (no data library attached). Reading cannot fail on
/// generated text; the error is passed on rather than assumed away.
pub fn generate_document(spec: &SyntheticSpec) -> Result<Document, ReadError> {
    read_str(&generate(spec), "synthetic.mtlx", &ReadOptions::default())
}

fn group(spec: &SyntheticSpec, g: usize, out: &mut String) {
    let _ = writeln!(
        out,
        "  <constant name=\"src_{g}\" type=\"float\">\n    <input name=\"value\" type=\"float\" value=\"0.5\" />\n  </constant>"
    );
    let _ = writeln!(out, "  <nodegraph name=\"graph_{g}\">");
    let _ = writeln!(out, "    <input name=\"in\" type=\"float\" nodename=\"src_{g}\" />");
    if spec.textures {
        let _ = writeln!(
            out,
            "    <input name=\"file\" type=\"filename\" uniform=\"true\" value=\"texture_{}.png\" />",
            g % 16
        );
    }
    level(spec, 0, 2, out);
    out.push_str("  </nodegraph>\n");
    if spec.materials {
        let _ = writeln!(
            out,
            "  <standard_surface name=\"shader_{g}\" type=\"surfaceshader\">\n    <input name=\"base\" type=\"float\" nodegraph=\"graph_{g}\" output=\"out\" />\n  </standard_surface>"
        );
        let _ = writeln!(
            out,
            "  <surfacematerial name=\"mat_{g}\" type=\"material\">\n    <input name=\"surfaceshader\" type=\"surfaceshader\" nodename=\"shader_{g}\" />\n  </surfacematerial>"
        );
    }
}

/// The content of the graph at nesting `depth` (its interface input `in`
/// already written), indented by `indent` levels.
fn level(spec: &SyntheticSpec, depth: usize, indent: usize, out: &mut String) {
    let pad = "  ".repeat(indent);
    if depth < spec.nesting {
        let inner = format!("level{}", depth + 1);
        let _ = writeln!(out, "{pad}<nodegraph name=\"{inner}\">");
        let _ = writeln!(out, "{pad}  <input name=\"in\" type=\"float\" interfacename=\"in\" />");
        if spec.textures {
            let _ = writeln!(
                out,
                "{pad}  <input name=\"file\" type=\"filename\" uniform=\"true\" interfacename=\"file\" />"
            );
        }
        level(spec, depth + 1, indent + 1, out);
        let _ = writeln!(out, "{pad}</nodegraph>");
        let _ = writeln!(
            out,
            "{pad}<dot name=\"pass\" type=\"float\">\n{pad}  <input name=\"in\" type=\"float\" nodegraph=\"{inner}\" output=\"out\" />\n{pad}</dot>"
        );
        let _ = writeln!(out, "{pad}<output name=\"out\" type=\"float\" nodename=\"pass\" />");
        return;
    }
    let hub_in2 = if spec.textures {
        let _ = writeln!(
            out,
            "{pad}<dot name=\"file_dot\" type=\"filename\">\n{pad}  <input name=\"in\" type=\"filename\" interfacename=\"file\" />\n{pad}</dot>"
        );
        let _ = writeln!(
            out,
            "{pad}<image name=\"img\" type=\"float\">\n{pad}  <input name=\"file\" type=\"filename\" nodename=\"file_dot\" />\n{pad}</image>"
        );
        "nodename=\"img\""
    } else {
        "value=\"1.0\""
    };
    let _ = writeln!(
        out,
        "{pad}<add name=\"n0\" type=\"float\">\n{pad}  <input name=\"in1\" type=\"float\" interfacename=\"in\" />\n{pad}  <input name=\"in2\" type=\"float\" {hub_in2} />\n{pad}</add>"
    );
    let chain = spec.chain_length.max(1);
    for k in 1..chain {
        let prev = k - 1;
        if spec.functional_every > 0 && k % spec.functional_every == 0 {
            let _ = writeln!(
                out,
                "{pad}<contrast name=\"n{k}\" type=\"float\">\n{pad}  <input name=\"in\" type=\"float\" nodename=\"n{prev}\" />\n{pad}  <input name=\"amount\" type=\"float\" value=\"1.1\" />\n{pad}</contrast>"
            );
        } else {
            let _ = writeln!(
                out,
                "{pad}<multiply name=\"n{k}\" type=\"float\">\n{pad}  <input name=\"in1\" type=\"float\" nodename=\"n{prev}\" />\n{pad}  <input name=\"in2\" type=\"float\" value=\"0.99\" />\n{pad}</multiply>"
            );
        }
    }
    let mut last = format!("n{}", chain - 1);
    for j in 0..spec.fan_out {
        let _ = writeln!(
            out,
            "{pad}<add name=\"f{j}\" type=\"float\">\n{pad}  <input name=\"in1\" type=\"float\" nodename=\"n0\" />\n{pad}  <input name=\"in2\" type=\"float\" nodename=\"{last}\" />\n{pad}</add>"
        );
        last = format!("f{j}");
    }
    let _ = writeln!(out, "{pad}<output name=\"out\" type=\"float\" nodename=\"{last}\" />");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_follow_the_spec() {
        let spec = SyntheticSpec { nodes: 1000, ..SyntheticSpec::default() };
        let doc = generate_document(&spec).unwrap();
        let nodes = doc.nodes().count();
        assert_eq!(nodes, spec.node_count());
        assert!(nodes <= 1000 && nodes > 1000 - spec.nodes_per_group());
        // Nesting puts the chain in level1.
        assert!(doc.find_path("graph_0/level1/n0").is_some());
        assert_eq!(doc.category(doc.find_path("graph_0/level1/n5").unwrap()), "contrast");
        assert!(doc.find_path("mat_0").is_some());
    }

    #[test]
    fn flat_groups_without_materials() {
        let spec = SyntheticSpec {
            nodes: 10,
            chain_length: 3,
            fan_out: 0,
            nesting: 0,
            functional_every: 0,
            materials: false,
            textures: false,
        };
        let doc = generate_document(&spec).unwrap();
        assert_eq!(spec.groups(), 2);
        assert_eq!(doc.attribute(doc.find_path("graph_1/out").unwrap(), "nodename"), Some("n2"));
        assert!(doc.find_path("shader_0").is_none());
    }
}
