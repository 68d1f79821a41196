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
use crate::common::{CliError, CliResult, locate, write_edited};
use mtlx::ElementKind;
use mtlx::edit::Flattener;

pub fn run(args: FlattenArgs) -> CliResult {
    let mut doc = args.read.read_with_library(&args.file)?;
    let nodes = args.nodes.iter().map(|p| locate(&doc, p, &[ElementKind::Node])).collect::<CliResult<Vec<_>>>()?;
    let graphs =
        args.nodegraphs.iter().map(|p| locate(&doc, p, &[ElementKind::NodeGraph])).collect::<CliResult<Vec<_>>>()?;
    let refused = |e: mtlx::edit::FlattenError| CliError::Refused(e.to_string());
    let mut flattener = Flattener::new();
    // Part of reading, for the timing below: MaterialX fills its child maps
    // as it reads.
    doc.index_names();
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
    write_edited(&doc, args.output.as_deref())
}
