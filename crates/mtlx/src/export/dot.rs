//! Graphviz DOT: one `digraph`, a `cluster_` subgraph per nodegraph (nested
//! as the nodegraphs are), boxes labelled by path, interface inputs rounded
//! and filled, edges labelled with the downstream input (bold from
//! interface inputs, dashed into definitions).
//!
//! Every identifier is a quoted DOT string, so DOT's keywords (`node`,
//! `edge`, `graph`, `subgraph`...) cannot clash; they are the same unique
//! identifiers as Mermaid's ([`Diagram::identifiers`]).

use super::model::{ClusterStep, Diagram, EdgeKind, NodeKind};
use super::{Direction, value_lines};
use std::fmt::Write;

/// The DOT text of `diagram`, ranks running in `direction`.
pub fn render(diagram: &Diagram, direction: Direction) -> String {
    let ids = diagram.identifiers(&[], |_| false);
    let members = diagram.members();
    let node_line = |i: usize| {
        let n = &diagram.nodes[i];
        let mut label = quote(&n.path);
        if diagram.show_values && n.kind == NodeKind::Node {
            for v in value_lines(n) {
                label.insert_str(label.len() - 1, &format!("\\n{}", escape(&v)));
            }
        }
        let style = match n.kind {
            NodeKind::Node if n.root => ", penwidth=2",
            NodeKind::Node => "",
            NodeKind::Output => ", style=filled, fillcolor=\"#11bb11\", fontcolor=white",
            NodeKind::InterfaceInput => ", style=\"rounded,filled\", fillcolor=\"#00bbbb\", fontcolor=white",
        };
        format!("{} [label={label}{style}];", quote(&ids.nodes[i]))
    };

    let mut out = String::new();
    let _ = writeln!(out, "digraph mtlx {{");
    let _ = writeln!(out, "  rankdir={};", direction.rankdir());
    let _ = writeln!(out, "  compound=true;");
    let _ = writeln!(out, "  node [shape=box, fontname=\"Helvetica\", fontsize=11];");
    let _ = writeln!(out, "  edge [fontname=\"Helvetica\", fontsize=9];");
    for step in diagram.cluster_walk() {
        match step {
            ClusterStep::Open { cluster: c, depth } => {
                let indent = "  ".repeat(depth + 1);
                let cluster = &diagram.clusters[c];
                let _ = writeln!(out, "{indent}subgraph {} {{", quote(&format!("cluster_{}", ids.clusters[c])));
                let _ = writeln!(out, "{indent}  label={};", quote(&cluster.path));
                let _ = writeln!(out, "{indent}  style={};", if cluster.functional { "dashed" } else { "rounded" });
            }
            ClusterStep::Close { cluster: c, depth } => {
                let indent = "  ".repeat(depth + 1);
                for &n in &members[c] {
                    let _ = writeln!(out, "{indent}  {}", node_line(n));
                }
                let _ = writeln!(out, "{indent}}}");
            }
        }
    }
    let top = diagram.clusters.len();
    for &n in &members[top] {
        let _ = writeln!(out, "  {}", node_line(n));
    }
    for e in &diagram.edges {
        let mut attrs = Vec::new();
        if let Some(input) = &e.input {
            attrs.push(format!("label={}", quote(&format!(".{input}"))));
        }
        match e.kind {
            EdgeKind::Interface => attrs.push("penwidth=2".to_owned()),
            EdgeKind::Definition => attrs.push("style=dashed".to_owned()),
            EdgeKind::Connection | EdgeKind::Output => {}
        }
        let attrs = if attrs.is_empty() { String::new() } else { format!(" [{}]", attrs.join(", ")) };
        let _ = writeln!(out, "  {} -> {}{attrs};", quote(&ids.nodes[e.from]), quote(&ids.nodes[e.to]));
    }
    out.push_str("}\n");
    out
}

/// `s` as a DOT quoted string.
fn quote(s: &str) -> String {
    format!("\"{}\"", escape(s))
}

fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' | '\r' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting() {
        assert_eq!(quote("node"), "\"node\"");
        assert_eq!(quote("a\"b\\c"), "\"a\\\"b\\\\c\"");
    }
}
