//! A large valid document for validation benchmarks and the linear-time
//! test: `graphs` compound nodegraphs of `per_graph` nodes each, every one a
//! chain fed through an interface input, with an image whose uniform file
//! comes through a `dot`, and a document-scope chain that adds the graphs'
//! outputs together into one output. Every node has a standard-library
//! definition, so the document validates with no diagnostic.

use std::fmt::Write;

/// The document, with about `nodes` nodes in all.
pub fn synthetic_document(nodes: usize) -> String {
    let per_graph = 100;
    let graphs = (nodes / (per_graph + 1)).max(1);
    let mut out = String::with_capacity(nodes * 200);
    out.push_str("<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n");
    for g in 0..graphs {
        let _ = writeln!(out, "  <nodegraph name=\"graph{g}\">");
        out.push_str("    <input name=\"scale\" type=\"float\" value=\"0.5\" />\n");
        out.push_str("    <input name=\"file\" type=\"filename\" uniform=\"true\" value=\"texture.png\" />\n");
        out.push_str("    <dot name=\"file_dot\" type=\"filename\">\n      <input name=\"in\" type=\"filename\" interfacename=\"file\" />\n    </dot>\n");
        out.push_str("    <image name=\"img\" type=\"float\">\n      <input name=\"file\" type=\"filename\" nodename=\"file_dot\" />\n    </image>\n");
        for n in 0..per_graph.saturating_sub(2) {
            let _ = writeln!(out, "    <multiply name=\"n{n}\" type=\"float\">");
            if n == 0 {
                out.push_str("      <input name=\"in1\" type=\"float\" nodename=\"img\" />\n");
            } else {
                let _ = writeln!(out, "      <input name=\"in1\" type=\"float\" nodename=\"n{}\" />", n - 1);
            }
            out.push_str("      <input name=\"in2\" type=\"float\" interfacename=\"scale\" />\n    </multiply>\n");
        }
        let _ = writeln!(
            out,
            "    <output name=\"out\" type=\"float\" nodename=\"n{}\" />\n  </nodegraph>",
            per_graph.saturating_sub(3)
        );
        let _ = writeln!(out, "  <add name=\"sum{g}\" type=\"float\">");
        let _ = writeln!(out, "    <input name=\"in1\" type=\"float\" nodegraph=\"graph{g}\" output=\"out\" />");
        if g > 0 {
            let _ = writeln!(out, "    <input name=\"in2\" type=\"float\" nodename=\"sum{}\" />", g - 1);
        }
        out.push_str("  </add>\n");
    }
    let _ = writeln!(out, "  <output name=\"result\" type=\"float\" nodename=\"sum{}\" />", graphs - 1);
    out.push_str("</materialx>\n");
    out
}
