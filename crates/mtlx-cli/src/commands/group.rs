//! `mtlx group`: sibling nodes into a new compound nodegraph.
//!
//! Every path is looked up before anything changes, so one bad path
//! refuses the whole run. The result is written with included content in
//! place of `xi:include` directives, since grouping may move what they
//! brought in.

use crate::args::GroupArgs;
use crate::common::{CliError, CliResult, locate, write_edited};
use mtlx::ElementKind;

pub fn run(args: GroupArgs) -> CliResult {
    let mut doc = args.read.read_with_library(&args.file)?;
    let nodes = args
        .nodes
        .iter()
        .map(|p| p.trim())
        .filter(|p| !p.is_empty())
        .map(|p| locate(&doc, p, &[ElementKind::Node]))
        .collect::<CliResult<Vec<_>>>()?;
    let grouped = mtlx::edit::group(&mut doc, &nodes, &args.name).map_err(|e| CliError::Refused(e.to_string()))?;
    eprintln!(
        "mtlx: grouped {} node(s) into '{}': {} interface input(s), {} output(s)",
        nodes.len(),
        doc.path(grouped.graph),
        grouped.inputs.len(),
        grouped.outputs.len()
    );
    write_edited(&doc, args.output.as_deref())
}
