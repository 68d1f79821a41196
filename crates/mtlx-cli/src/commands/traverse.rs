//! `mtlx traverse`: upstream and downstream walks.
//!
//! JSON, upstream: `{"root": PATH, "edges": [[UPSTREAM, CONNECTING|null,
//! DOWNSTREAM], ...]}`; downstream: `{"root": PATH, "ports": [PATH, ...],
//! "edges": [...]}`. A walk stopped by a cycle also carries `"error":
//! {"kind": "cycle", "message": TEXT, "path": [PATH, ...]}` and the run
//! exits 1. `--all-roots` / `--all-nodes` print an array of such objects.

use crate::args::{TextOrJson, TraverseArgs};
use crate::common::{CliError, CliResult, Outcome};
use crate::output::print;
use mtlx::traverse::{self, Downstream, Edge, TraverseError, Upstream, UpstreamOptions};
use mtlx::{Document, ElementId, ElementKind};
use std::fmt::Write;

/// One walk's result.
struct Walk {
    root: ElementId,
    /// `Some` for downstream walks.
    ports: Option<Vec<ElementId>>,
    edges: Vec<Edge>,
    error: Option<TraverseError>,
}

pub fn run(args: TraverseArgs) -> CliResult {
    let doc = args.read.read_with_library(&args.file)?;
    let options = UpstreamOptions { into_definitions: args.into_definitions };
    let walks: Vec<Walk> = if let Some(path) = &args.upstream {
        let root = find(&doc, path, &[ElementKind::Output, ElementKind::Node], "an output or a node")?;
        vec![upstream(&mut Upstream::new(&doc, root, options), root)]
    } else if let Some(path) = &args.downstream {
        let root = find(&doc, path, &[ElementKind::Node, ElementKind::NodeGraph], "a node or a nodegraph")?;
        vec![downstream(&mut Downstream::new(&doc, root), root)]
    } else if args.all_roots {
        let roots = traverse::roots(&doc);
        let Some(&first) = roots.first() else {
            return finish(&doc, &args, &[], true);
        };
        let mut walk = Upstream::new(&doc, first, options);
        roots
            .iter()
            .map(|&root| {
                walk.restart(root);
                upstream(&mut walk, root)
            })
            .collect()
    } else {
        let nodes: Vec<ElementId> = doc.all_elements().filter(|&e| doc.kind(e) == ElementKind::Node).collect();
        let Some(&first) = nodes.first() else {
            return finish(&doc, &args, &[], true);
        };
        let mut walk = Downstream::new(&doc, first);
        nodes
            .iter()
            .map(|&node| {
                walk.restart(node);
                downstream(&mut walk, node)
            })
            .collect()
    };
    let many = args.all_roots || args.all_nodes;
    finish(&doc, &args, &walks, many)
}

fn find(doc: &Document, path: &str, kinds: &[ElementKind], what: &str) -> CliResult<ElementId> {
    let id = doc
        .find_path(path)
        .filter(|&id| id != ElementId::ROOT)
        .ok_or_else(|| CliError::Input(format!("no element '{path}' in the document")))?;
    if !kinds.contains(&doc.kind(id)) {
        return Err(CliError::Input(format!("'{path}' is a {}, not {what}", doc.category(id))));
    }
    Ok(id)
}

fn collect(steps: &mut dyn Iterator<Item = Result<Edge, TraverseError>>) -> (Vec<Edge>, Option<TraverseError>) {
    let mut edges = Vec::new();
    for step in steps {
        match step {
            Ok(edge) => edges.push(edge),
            Err(error) => return (edges, Some(error)),
        }
    }
    (edges, None)
}

fn upstream(walk: &mut Upstream<'_>, root: ElementId) -> Walk {
    let (edges, error) = collect(walk);
    Walk { root, ports: None, edges, error }
}

fn downstream(walk: &mut Downstream<'_>, root: ElementId) -> Walk {
    let ports = walk.ports().to_vec();
    let (edges, error) = collect(walk);
    Walk { root, ports: Some(ports), edges, error }
}

fn finish(doc: &Document, args: &TraverseArgs, walks: &[Walk], many: bool) -> CliResult {
    let text = match args.format {
        TextOrJson::Json => {
            let mut out = String::new();
            if many {
                out.push('[');
                for (i, walk) in walks.iter().enumerate() {
                    out.push_str(if i == 0 { "\n" } else { ",\n" });
                    write_json(doc, walk, &mut out);
                }
                out.push_str(if walks.is_empty() { "]\n" } else { "\n]\n" });
            } else if let Some(walk) = walks.first() {
                write_json(doc, walk, &mut out);
                out.push('\n');
            }
            out
        }
        TextOrJson::Text => {
            let mut out = String::new();
            for walk in walks {
                write_text(doc, walk, &mut out);
            }
            out
        }
    };
    print(&text)?;
    let mut refused = false;
    for walk in walks {
        if let Some(error) = &walk.error {
            eprintln!("mtlx: {}: {error}", doc.path(walk.root));
            refused = true;
        }
    }
    Ok(if refused { Outcome::Refused } else { Outcome::Done })
}

fn json_string(out: &mut String, s: &str) {
    // Writing a str to JSON cannot fail.
    out.push_str(&serde_json::to_string(s).unwrap_or_default());
}

fn json_edge(doc: &Document, edge: &Edge, out: &mut String) {
    let (up, connecting, down) = edge.paths(doc);
    out.push('[');
    json_string(out, &up);
    out.push_str(", ");
    match connecting {
        Some(c) => json_string(out, &c),
        None => out.push_str("null"),
    }
    out.push_str(", ");
    json_string(out, &down);
    out.push(']');
}

/// One walk as a JSON object, on a few lines (one per edge) so large
/// results stay readable and diffable.
fn write_json(doc: &Document, walk: &Walk, out: &mut String) {
    out.push_str("{\"root\": ");
    json_string(out, &doc.path(walk.root));
    if let Some(ports) = &walk.ports {
        out.push_str(", \"ports\": [");
        for (i, &port) in ports.iter().enumerate() {
            if i > 0 {
                out.push_str(", ");
            }
            json_string(out, &doc.path(port));
        }
        out.push(']');
    }
    out.push_str(", \"edges\": [");
    for (i, edge) in walk.edges.iter().enumerate() {
        out.push_str(if i == 0 { "\n  " } else { ",\n  " });
        json_edge(doc, edge, out);
    }
    out.push_str(if walk.edges.is_empty() { "]" } else { "\n]" });
    if let Some(TraverseError::Cycle { names, .. }) = &walk.error {
        out.push_str(", \"error\": {\"kind\": \"cycle\", \"message\": ");
        json_string(out, &walk.error.as_ref().map(ToString::to_string).unwrap_or_default());
        out.push_str(", \"path\": [");
        for (i, name) in names.iter().enumerate() {
            if i > 0 {
                out.push_str(", ");
            }
            json_string(out, name);
        }
        out.push_str("]}");
    }
    out.push('}');
}

fn write_text(doc: &Document, walk: &Walk, out: &mut String) {
    let root = doc.path(walk.root);
    let direction = if walk.ports.is_some() { "downstream" } else { "upstream" };
    let _ = writeln!(out, "{direction} of {root}:");
    if let Some(ports) = &walk.ports {
        let _ = writeln!(out, "  ports ({}):", ports.len());
        for &port in ports {
            let _ = writeln!(out, "    {}", doc.path(port));
        }
    }
    let _ = writeln!(out, "  edges ({}):", walk.edges.len());
    for edge in &walk.edges {
        let (up, connecting, down) = edge.paths(doc);
        match connecting {
            Some(c) => {
                let _ = writeln!(out, "    {up} --[{c}]--> {down}");
            }
            None => {
                let _ = writeln!(out, "    {up} --> {down}");
            }
        }
    }
    if let Some(error) = &walk.error {
        let _ = writeln!(out, "  stopped: {error}");
    }
}
