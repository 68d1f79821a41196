//! SVG, laid out in layers: nodegraphs as boxes, each
//! node a box labelled with its path (and its category and type), ports on
//! its upstream side labelled with the input each edge feeds, outputs and
//! interface inputs coloured as in Mermaid.
//!
//! Every element of the drawing carries what it stands for, so that tools
//! and the HTML page can find it: `<g class="node" data-path=PATH
//! data-kind=KIND>` (with a `<title>` listing the node's inputs, shown on
//! hover), `<g class="edge" data-from=PATH data-to=PATH data-input=NAME
//! data-kind=KIND>` and `<g class="cluster" data-path=PATH>`.

use super::Direction;
use super::layout::{self, Layout, Point, Rect, Spacing};
use super::model::{Diagram, EdgeKind, NodeKind};
use super::value_lines;
use std::fmt::Write;

/// Text metrics: the drawing uses a monospace font, so widths follow from
/// character counts.
const CHAR: f64 = 7.2;
const LINE: f64 = 16.0;
const SMALL_CHAR: f64 = 6.1;
const PORT_ROW: f64 = 13.0;
const PAD: f64 = 8.0;

/// What a node box shows, line by line.
struct NodeText {
    title: String,
    subtitle: String,
    values: Vec<String>,
}

fn node_text(diagram: &Diagram, i: usize) -> NodeText {
    let n = &diagram.nodes[i];
    let subtitle = match n.kind {
        NodeKind::InterfaceInput => format!("input · {}", n.ty),
        _ if n.ty.is_empty() => n.category.clone(),
        _ => format!("{} · {}", n.category, n.ty),
    };
    let values = if diagram.show_values && n.kind == NodeKind::Node { value_lines(n) } else { Vec::new() };
    NodeText { title: n.path.clone(), subtitle, values }
}

fn text_width(s: &str, char_width: f64) -> f64 {
    s.chars().count() as f64 * char_width
}

/// Port labels of each node: the inputs of its incoming edges.
fn port_names(diagram: &Diagram) -> Vec<Vec<String>> {
    let mut out = vec![Vec::new(); diagram.nodes.len()];
    for e in &diagram.edges {
        if let Some(input) = &e.input {
            out[e.to].push(input.clone());
        }
    }
    out
}

/// Each node's size on screen.
fn sizes(diagram: &Diagram, direction: Direction) -> Vec<(f64, f64)> {
    let ports = port_names(diagram);
    (0..diagram.nodes.len())
        .map(|i| {
            let t = node_text(diagram, i);
            let lines = 2 + t.values.len();
            let content_w = std::iter::once(text_width(&t.title, CHAR))
                .chain(std::iter::once(text_width(&t.subtitle, SMALL_CHAR)))
                .chain(t.values.iter().map(|v| text_width(v, SMALL_CHAR)))
                .fold(0.0, f64::max);
            let content_h = lines as f64 * LINE - 2.0;
            let names = &ports[i];
            if names.is_empty() {
                (content_w + 2.0 * PAD, content_h + PAD)
            } else if direction.is_horizontal() {
                let column = names.iter().map(|n| text_width(n, SMALL_CHAR)).fold(0.0, f64::max) + PAD;
                let h = (content_h + PAD).max(names.len() as f64 * PORT_ROW + PAD);
                (content_w + column + 2.0 * PAD, h)
            } else {
                let row = names.iter().map(|n| text_width(n, SMALL_CHAR) + PAD).sum::<f64>();
                ((content_w + 2.0 * PAD).max(row + PAD), content_h + PAD + PORT_ROW)
            }
        })
        .collect()
}

/// The layout the SVG is drawn from.
pub(crate) fn layout_of(diagram: &Diagram, direction: Direction) -> Layout {
    layout::layout(diagram, &sizes(diagram, direction), direction, Spacing::default())
}

/// The SVG text of `diagram`.
pub fn render(diagram: &Diagram, direction: Direction) -> String {
    let lay = layout_of(diagram, direction);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r##"<svg xmlns="http://www.w3.org/2000/svg" class="mtlx-graph" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.1} {h:.1}" font-family="ui-monospace, Menlo, Consolas, 'DejaVu Sans Mono', monospace" font-size="12">"##,
        w = lay.width,
        h = lay.height
    );
    out.push_str(
        r##"<defs><marker id="mtlx-arrow" viewBox="0 0 10 10" refX="10" refY="5" markerUnits="userSpaceOnUse" markerWidth="9" markerHeight="9" orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="#556"/></marker></defs>
"##,
    );
    out.push_str(r##"<rect class="background" width="100%" height="100%" fill="#fff"/>"##);
    out.push('\n');

    // Clusters, outer first so that inner ones are drawn over them.
    out.push_str("<g class=\"clusters\">\n");
    for (c, cluster) in diagram.clusters.iter().enumerate() {
        let r = lay.clusters[c];
        if r.w <= 0.0 {
            continue;
        }
        let depth = diagram.cluster_depth(c);
        let fill = if depth % 2 == 0 { "#eef2f8" } else { "#dde5f0" };
        let dash = if cluster.functional { r#" stroke-dasharray="6 3""# } else { "" };
        let _ = writeln!(
            out,
            r##"<g class="cluster" data-path="{p}"><rect x="{x:.1}" y="{y:.1}" width="{w:.1}" height="{h:.1}" rx="6" fill="{fill}" stroke="#8894a8"{dash}/><text x="{tx:.1}" y="{ty:.1}" fill="#334" font-weight="bold">{t}</text></g>"##,
            p = attr(&cluster.path),
            x = r.x,
            y = r.y,
            w = r.w,
            h = r.h,
            tx = r.x + 8.0,
            ty = r.y + 17.0,
            t = text(&cluster.path),
        );
    }
    out.push_str("</g>\n<g class=\"edges\">\n");
    for (e, edge) in diagram.edges.iter().enumerate() {
        let points = &lay.edges[e];
        let (width, dash) = match edge.kind {
            EdgeKind::Interface => ("2.5", ""),
            EdgeKind::Definition => ("1.4", r#" stroke-dasharray="5 3""#),
            EdgeKind::Connection | EdgeKind::Output => ("1.4", ""),
        };
        let _ = writeln!(
            out,
            r##"<g class="edge" data-from="{f}" data-to="{t}" data-input="{i}" data-kind="{k}"><path d="{d}" fill="none" stroke="#556" stroke-width="{width}"{dash} marker-end="url(#mtlx-arrow)"/></g>"##,
            f = attr(&diagram.nodes[edge.from].path),
            t = attr(&diagram.nodes[edge.to].path),
            i = attr(edge.input.as_deref().unwrap_or("")),
            k = edge.kind.name(),
            d = path_data(points, direction),
        );
    }
    out.push_str("</g>\n<g class=\"nodes\">\n");
    let ports = port_positions(diagram, &lay);
    for (i, node_ports) in ports.iter().enumerate() {
        draw_node(&mut out, diagram, i, lay.nodes[i], node_ports, direction);
    }
    out.push_str("</g>\n</svg>\n");
    out
}

/// Each node's ports: (input name, where its edge arrives).
fn port_positions(diagram: &Diagram, lay: &Layout) -> Vec<Vec<(String, Point)>> {
    let mut out = vec![Vec::new(); diagram.nodes.len()];
    for (e, edge) in diagram.edges.iter().enumerate() {
        if let (Some(input), Some(&p)) = (&edge.input, lay.edges[e].last()) {
            out[edge.to].push((input.clone(), p));
        }
    }
    out
}

fn draw_node(out: &mut String, diagram: &Diagram, i: usize, r: Rect, ports: &[(String, Point)], direction: Direction) {
    let n = &diagram.nodes[i];
    let t = node_text(diagram, i);
    let (fill, stroke, ink, rx) = match n.kind {
        NodeKind::Output => ("#11bb11", "#0a7a0a", "#fff", 3.0),
        NodeKind::InterfaceInput => ("#00bbbb", "#008080", "#fff", r.h.min(r.w) / 2.0),
        NodeKind::Node => ("#ffffff", "#445", "#112", 3.0),
    };
    let stroke_width = if n.root { 2.5 } else { 1.2 };
    let kind = n.kind.name();
    let _ = write!(out, r#"<g class="node" data-path="{}" data-kind="{kind}">"#, attr(&n.path));
    let _ = write!(out, "<title>{}</title>", text(&tooltip(diagram, i)));
    let _ = write!(
        out,
        r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" rx="{rx:.1}" fill="{fill}" stroke="{stroke}" stroke-width="{stroke_width}"/>"#,
        r.x, r.y, r.w, r.h
    );
    // Content sits away from the side the ports are on.
    let (mut x, mut y) = (r.x + PAD, r.y + 14.0);
    if !ports.is_empty() {
        match direction {
            Direction::TD => y += PORT_ROW,
            Direction::LR => x += ports.iter().map(|(n, _)| text_width(n, SMALL_CHAR)).fold(0.0, f64::max) + PAD,
            Direction::BT | Direction::RL => {}
        }
    }
    let _ = write!(out, r#"<text x="{x:.1}" y="{y:.1}" fill="{ink}">{}</text>"#, text(&t.title));
    let small_ink = if n.kind == NodeKind::Node { "#667" } else { ink };
    let mut line_y = y + LINE - 2.0;
    for line in std::iter::once(&t.subtitle).chain(&t.values) {
        let _ =
            write!(out, r#"<text x="{x:.1}" y="{line_y:.1}" fill="{small_ink}" font-size="10">{}</text>"#, text(line));
        line_y += LINE;
    }
    for (name, p) in ports {
        let (px, py, anchor) = match direction {
            Direction::TD => (p.x, p.y + 10.0, "middle"),
            Direction::BT => (p.x, p.y - 4.0, "middle"),
            Direction::LR => (p.x + 3.0, p.y + 3.0, "start"),
            Direction::RL => (p.x - 3.0, p.y + 3.0, "end"),
        };
        let _ = write!(
            out,
            r##"<circle cx="{:.1}" cy="{:.1}" r="2.5" fill="#556"/><text class="port" x="{px:.1}" y="{py:.1}" fill="#446" font-size="9" text-anchor="{anchor}">{}</text>"##,
            p.x,
            p.y,
            text(name)
        );
    }
    out.push_str("</g>\n");
}

/// The hover text of a node: its path, category and type, then each input
/// with its type and value or binding.
fn tooltip(diagram: &Diagram, i: usize) -> String {
    let n = &diagram.nodes[i];
    let mut s = format!("{} ({}{}{})", n.path, n.category, if n.ty.is_empty() { "" } else { " : " }, n.ty);
    for p in &n.inputs {
        let _ = write!(s, "\n  {} : {}", p.name, p.ty);
        if let Some(b) = &p.binding {
            let _ = write!(s, " <- {b}");
        } else if let Some(v) = &p.value {
            let _ = write!(s, " = {v}");
        }
    }
    s
}

/// SVG path data through `points`: straight across a layer, a curve
/// between layers (tangents along the rank axis).
fn path_data(points: &[Point], direction: Direction) -> String {
    let mut d = String::new();
    let Some(first) = points.first() else { return d };
    let _ = write!(d, "M{:.1},{:.1}", first.x, first.y);
    for pair in points.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        if direction.is_horizontal() {
            let mx = (a.x + b.x) / 2.0;
            let _ = write!(d, " C{mx:.1},{:.1} {mx:.1},{:.1} {:.1},{:.1}", a.y, b.y, b.x, b.y);
        } else {
            let my = (a.y + b.y) / 2.0;
            let _ = write!(d, " C{:.1},{my:.1} {:.1},{my:.1} {:.1},{:.1}", a.x, b.x, b.x, b.y);
        }
    }
    d
}

/// Text escaped for an XML attribute (control characters dropped: XML
/// cannot carry them).
fn attr(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\n' => out.push_str("&#10;"),
            c if (c as u32) < 32 && c != '\t' => {}
            c => out.push(c),
        }
    }
    out
}

/// Text escaped as XML character data.
fn text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            c if (c as u32) < 32 && c != '\t' && c != '\n' => {}
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping() {
        assert_eq!(attr("a<\"b\"&>"), "a&lt;&quot;b&quot;&amp;&gt;");
        assert_eq!(text("x<y&\u{1}"), "x&lt;y&amp;");
    }

    #[test]
    fn curves_run_along_the_rank_axis() {
        let pts = [Point { x: 0.0, y: 0.0 }, Point { x: 10.0, y: 20.0 }];
        assert_eq!(path_data(&pts, Direction::TD), "M0.0,0.0 C0.0,10.0 10.0,10.0 10.0,20.0");
        assert_eq!(path_data(&pts, Direction::LR), "M0.0,0.0 C5.0,0.0 5.0,20.0 10.0,20.0");
    }
}
