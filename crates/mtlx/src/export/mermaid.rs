//! Mermaid flowcharts in the notation of the graph-handling document:
//!
//! ```text
//! graph TD;
//!   subgraph Document [Document]
//!     subgraph surf_graph_graph [surf_graph_graph]
//!       surf_graph_graph_default_shader[surf_graph_graph/default_shader]
//!       surf_graph_graph_input([surf_graph_graph/input])
//!     end
//!   end
//!   surf_graph_graph_input([surf_graph_graph/input]) ==.base_color==> surf_graph_graph_default_shader[surf_graph_graph/default_shader]
//!   style surf_graph_graph_input fill:#0bb,color:#fff
//! ```
//!
//! Nodes are labelled with their path, interface inputs are stadiums
//! (`([...])`) with a thick edge labelled by the inner input, other edges
//! carry the downstream input's name, outputs and interface inputs are
//! styled, one `subgraph` per nodegraph (nested as the nodegraphs are).
//!
//! Every node is declared inside its innermost subgraph before any edge:
//! Mermaid puts a node in the first subgraph that closes around a mention
//! of it, so declaring first and drawing edges after all subgraphs keeps
//! each node in its own nodegraph. Identifiers come from the path
//! ([`Diagram::identifiers`]): unique, and never one of Mermaid's keywords.
//! Labels and edge texts outside the plain path alphabet are quoted, with
//! Mermaid's `#...;` entities for the characters that would break them.

use super::model::{ClusterStep, Diagram, EdgeKind, Identifiers, NodeKind};
use super::{Direction, value_lines};
use std::fmt::Write;

/// Fill of outputs, as in the graph-handling document.
pub const OUTPUT_STYLE: &str = "fill:#1b1,color:#fff";
/// Fill of interface inputs, as in the graph-handling document.
pub const INTERFACE_STYLE: &str = "fill:#0bb,color:#fff";

/// The identifier of the subgraph around the whole document.
const DOCUMENT_ID: &str = "Document";

/// Words Mermaid's flowchart grammar reads as keywords (compared without
/// case): an identifier equal to one of them is renamed.
const KEYWORDS: &[&str] = &[
    "end",
    "graph",
    "flowchart",
    "flowchart-elk",
    "subgraph",
    "style",
    "linkstyle",
    "classdef",
    "class",
    "click",
    "call",
    "href",
    "callback",
    "default",
    "interpolate",
    "direction",
    "acctitle",
    "accdescr",
    "tb",
    "td",
    "bt",
    "rl",
    "lr",
    "_self",
    "_blank",
    "_parent",
    "_top",
];

/// Whether `id` is a Mermaid keyword. Words that merely begin with one
/// (`endpoint`, `graph_x`) are fine: the browser test renders them.
pub fn is_reserved(id: &str) -> bool {
    KEYWORDS.contains(&id.to_ascii_lowercase().as_str())
}

/// The Mermaid identifiers of `diagram`'s clusters and nodes.
pub fn identifiers(diagram: &Diagram) -> Identifiers {
    diagram.identifiers(&[DOCUMENT_ID], is_reserved)
}

/// The Mermaid text of `diagram`, flowing in `direction`.
pub fn render(diagram: &Diagram, direction: Direction) -> String {
    let ids = identifiers(diagram);
    let shapes: Vec<String> = diagram
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let mut label = n.path.clone();
            let values = if diagram.show_values && n.kind == NodeKind::Node { value_lines(n) } else { Vec::new() };
            let text = if values.is_empty() && is_plain(&label) {
                label
            } else {
                label = quote(&label);
                for v in values {
                    label.insert_str(label.len() - 1, &format!("<br/>{}", escape(&v)));
                }
                label
            };
            match n.kind {
                NodeKind::InterfaceInput => format!("{}([{}])", ids.nodes[i], text),
                _ => format!("{}[{}]", ids.nodes[i], text),
            }
        })
        .collect();

    let mut out = String::new();
    let _ = writeln!(out, "graph {};", direction.mermaid());
    let _ = writeln!(out, "  subgraph {DOCUMENT_ID} [{DOCUMENT_ID}]");
    let members = diagram.members();
    // Clusters are written depth first, children before the loose nodes.
    for step in diagram.cluster_walk() {
        match step {
            ClusterStep::Open { cluster: c, depth } => {
                let indent = "  ".repeat(depth + 2);
                let path = &diagram.clusters[c].path;
                let label = if is_plain(path) { path.clone() } else { quote(path) };
                let _ = writeln!(out, "{indent}subgraph {} [{}]", ids.clusters[c], label);
            }
            ClusterStep::Close { cluster: c, depth } => {
                let indent = "  ".repeat(depth + 2);
                for &n in &members[c] {
                    let _ = writeln!(out, "{indent}  {}", shapes[n]);
                }
                let _ = writeln!(out, "{indent}end");
            }
        }
    }
    let top = diagram.clusters.len();
    for &n in &members[top] {
        let _ = writeln!(out, "    {}", shapes[n]);
    }
    let _ = writeln!(out, "  end");

    for e in &diagram.edges {
        let arrow = arrow(e.kind, e.input.as_deref());
        let _ = writeln!(out, "  {} {} {}", shapes[e.from], arrow, shapes[e.to]);
    }
    for (i, n) in diagram.nodes.iter().enumerate() {
        let style = match n.kind {
            NodeKind::Output => OUTPUT_STYLE,
            NodeKind::InterfaceInput => INTERFACE_STYLE,
            NodeKind::Node => continue,
        };
        let _ = writeln!(out, "  style {} {}", ids.nodes[i], style);
    }
    out
}

/// The arrow of an edge: `--.input-->`, `==.input==>`, `-->`, `-.->`, or the
/// `-->|".input"|` form when the name needs quoting.
fn arrow(kind: EdgeKind, input: Option<&str>) -> String {
    let thick = kind == EdgeKind::Interface;
    match input {
        Some(name) if is_word(name) => {
            if thick {
                format!("==.{name}==>")
            } else {
                format!("--.{name}-->")
            }
        }
        Some(name) => {
            let head = if thick { "==>" } else { "-->" };
            format!("{head}|{}|", quote(&format!(".{name}")))
        }
        None if kind == EdgeKind::Definition => "-.->".to_owned(),
        None if thick => "==>".to_owned(),
        None => "-->".to_owned(),
    }
}

/// Names that stand unquoted in an edge text.
fn is_word(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Labels that stand unquoted between brackets: a path of plain names.
fn is_plain(s: &str) -> bool {
    s.starts_with(|c: char| c.is_ascii_alphanumeric() || c == '_') && s.split('/').all(is_word)
}

/// `s` as a quoted Mermaid string.
fn quote(s: &str) -> String {
    format!("\"{}\"", escape(s))
}

/// Mermaid's entity escapes for text inside a quoted string.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '#' => out.push_str("#35;"),
            '"' => out.push_str("#quot;"),
            '<' => out.push_str("#lt;"),
            '>' => out.push_str("#gt;"),
            '&' => out.push_str("#amp;"),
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
    fn arrows() {
        assert_eq!(arrow(EdgeKind::Connection, Some("in1")), "--.in1-->");
        assert_eq!(arrow(EdgeKind::Interface, Some("file")), "==.file==>");
        assert_eq!(arrow(EdgeKind::Output, None), "-->");
        assert_eq!(arrow(EdgeKind::Definition, None), "-.->");
        assert_eq!(arrow(EdgeKind::Connection, Some("a-b")), "-->|\".a-b\"|");
        assert_eq!(arrow(EdgeKind::Interface, Some("a\"b")), "==>|\".a#quot;b\"|");
    }

    #[test]
    fn labels_are_quoted_only_when_needed() {
        assert!(is_plain("graph/node_1"));
        assert!(!is_plain("a b"));
        assert!(!is_plain("a//b"));
        assert!(!is_plain("/a"));
        assert_eq!(quote("a<b>#\"c"), "\"a#lt;b#gt;#35;#quot;c\"");
    }

    #[test]
    fn keywords_are_reserved_in_any_case() {
        for word in ["end", "END", "End", "graph", "subgraph", "style", "class", "classDef", "click"] {
            assert!(is_reserved(word), "{word}");
        }
        assert!(!is_reserved("endpoint"));
        assert!(!is_reserved("graph_end"));
        assert!(!is_reserved("my_node"));
    }
}
