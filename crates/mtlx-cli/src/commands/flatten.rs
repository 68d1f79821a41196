//! `mtlx flatten`: node instances into their functional nodegraphs'
//! contents, compound nodegraphs into their parent scope.
//!
//! With no selector every graph-implemented node is flattened, at every
//! scope, recursively. `--node` flattens only the instances named;
//! `--nodegraph` and `--all-nodegraphs` dissolve compound nodegraphs (after
//! the `--node` instances, when both are given). Every element named is
//! looked up before anything changes, so a bad name refuses the whole run.
//! The result is written with included content in place of `xi:include`
//! directives, since flattening may change what they brought in.

use crate::args::FlattenArgs;
use crate::common::{CliError, CliResult, Outcome};
use crate::output::emit;
use mtlx::edit::Flattener;
use mtlx::{Document, ElementId, ElementKind};

pub fn run(args: FlattenArgs) -> CliResult {
    let mut doc = args.read.read_with_library(&args.file)?;
    let nodes = args.nodes.iter().map(|p| find(&doc, p, "node")).collect::<CliResult<Vec<_>>>()?;
    let graphs = args.nodegraphs.iter().map(|p| find(&doc, p, "nodegraph")).collect::<CliResult<Vec<_>>>()?;
    let refused = |e: mtlx::edit::FlattenError| CliError::Refused(e.to_string());
    let mut flattener = Flattener::new();
    let started = std::time::Instant::now();
    let no_selector = nodes.is_empty() && graphs.is_empty() && !args.all_nodegraphs;
    if no_selector {
        flattener.flatten_all_nodes(&mut doc).map_err(refused)?;
    }
    for node in nodes {
        flattener.flatten_node(&mut doc, node).map_err(refused)?;
    }
    for graph in graphs {
        flattener.flatten_nodegraph(&mut doc, graph).map_err(refused)?;
    }
    if args.all_nodegraphs {
        flattener.flatten_all_nodegraphs(&mut doc).map_err(refused)?;
    }
    let elapsed = started.elapsed();
    let summary = flattener.summary();
    eprintln!(
        "mtlx: flattened {} node(s), dissolved {} nodegraph(s) in {:.3} ms",
        summary.nodes_flattened,
        summary.nodegraphs_dissolved,
        elapsed.as_secs_f64() * 1000.0
    );
    let text = mtlx::write_string(&doc, &mtlx::WriteOptions { inline_includes: true });
    emit(args.output.as_deref(), &text)?;
    Ok(Outcome::Done)
}

/// The element at `path`, or (for a nodegraph) the first nodegraph of that
/// name at any depth; refused (exit 1) when there is none.
fn find(doc: &Document, path: &str, what: &str) -> CliResult<ElementId> {
    let kind = if what == "node" { ElementKind::Node } else { ElementKind::NodeGraph };
    let found = doc.find_path(path).filter(|&e| e != ElementId::ROOT).or_else(|| {
        (kind == ElementKind::NodeGraph && !path.contains('/'))
            .then(|| doc.all_elements().find(|&e| doc.kind(e) == kind && doc.name(e) == path))
            .flatten()
    });
    match found {
        Some(e) if doc.kind(e) == kind => Ok(e),
        Some(_) => Err(CliError::Refused(format!("'{path}' is not a {what}"))),
        None => Err(CliError::Refused(format!(
            "no {what} '{path}' in {}",
            doc.source_path().map_or(String::new(), |p| p.display().to_string())
        ))),
    }
}
