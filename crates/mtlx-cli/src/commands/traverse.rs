//! `mtlx traverse`: upstream and downstream walks.
//!
//! JSON, upstream: `{"root": PATH, "edges": [[UPSTREAM, CONNECTING|null,
//! DOWNSTREAM], ...]}`; downstream: `{"root": PATH, "ports": [PATH, ...],
//! "edges": [...]}`. A walk stopped by a cycle also carries `"error":
//! {"kind": "cycle", "message": TEXT, "path": [PATH, ...]}` and the run
//! exits 1. `--all-roots` / `--all-nodes` print an array of such objects.

use crate::args::{TextOrJson, TraverseArgs};
use crate::common::{CliError, CliResult, Outcome, locate};
use crate::output::print;
use mtlx::traverse::{self, Downstream, Edge, TraverseError, Upstream, UpstreamOptions};
use mtlx::{Document, ElementId, ElementKind};
use serde::Serialize;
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
    let options = UpstreamOptions::default().with_into_definitions(args.into_definitions);
    let walks: Vec<Walk> = if let Some(path) = &args.upstream {
        let root = locate(&doc, path, &[ElementKind::Output, ElementKind::Node])?;
        vec![upstream(&mut Upstream::new(&doc, root, options), root)]
    } else if let Some(path) = &args.downstream {
        let root = locate(&doc, path, &[ElementKind::Node, ElementKind::NodeGraph])?;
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
        let nodes: Vec<ElementId> = doc.nodes().map(|n| n.id()).collect();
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
            let json: Vec<WalkJson<'_>> = walks.iter().map(|w| WalkJson::of(doc, w)).collect();
            let mut out = if many {
                serde_json::to_string(&json)
            } else {
                json.first().map_or(Ok(String::new()), serde_json::to_string)
            }
            .map_err(|e| CliError::Output(e.into()))?;
            if !out.is_empty() {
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

/// One walk as `--format json` shows it: the root's path, the ports a
/// downstream walk starts from, each edge as `[upstream, connecting or
/// null, downstream]` paths, and the cycle that stopped it, if one did.
#[derive(Serialize)]
struct WalkJson<'w> {
    root: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    ports: Option<Vec<String>>,
    edges: Vec<(String, Option<String>, String)>,
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<CycleJson<'w>>,
}

#[derive(Serialize)]
struct CycleJson<'w> {
    kind: &'static str,
    message: String,
    path: &'w [String],
}

impl<'w> WalkJson<'w> {
    fn of(doc: &Document, walk: &'w Walk) -> WalkJson<'w> {
        let error = match &walk.error {
            Some(e @ TraverseError::Cycle { names, .. }) => {
                Some(CycleJson { kind: "cycle", message: e.to_string(), path: names })
            }
            _ => None,
        };
        WalkJson {
            root: doc.path(walk.root),
            ports: walk.ports.as_ref().map(|ports| ports.iter().map(|&p| doc.path(p)).collect()),
            edges: walk.edges.iter().map(|e| e.paths(doc)).collect(),
            error,
        }
    }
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
