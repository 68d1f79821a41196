//! `mtlx complete`: every node gets every input of its definition with its
//! default value (and a `multioutput` node every output); `--minimize` drops
//! each unconnected input that only repeats its default, and each output
//! that only repeats its declaration.

use crate::args::CompleteArgs;
use crate::common::{CliError, CliResult, write_edited};

pub fn run(args: CompleteArgs) -> CliResult {
    let mut doc = args.read.read_with_library(&args.file)?;
    if doc.library().is_none() {
        eprintln!("mtlx: warning: without data libraries only the document's own definitions are known");
    }
    let failed = |e: mtlx::EditError| CliError::Refused(e.to_string());
    if args.minimize {
        let s = mtlx::edit::minimize(&mut doc).map_err(failed)?;
        eprintln!(
            "mtlx: removed {} input(s) and {} output(s) from {} node(s)",
            s.inputs_removed, s.outputs_removed, s.nodes_changed
        );
    } else {
        let s = mtlx::edit::complete(&mut doc).map_err(failed)?;
        eprintln!(
            "mtlx: added {} input(s) and {} output(s) to {} node(s); {} input(s) whose default is a geometric property left to the definition",
            s.inputs_added, s.outputs_added, s.nodes_changed, s.geomprop_defaults_left_out
        );
    }
    write_edited(&doc, args.output.as_deref())
}
