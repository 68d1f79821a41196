//! `mtlx group`: sibling nodes into a new compound nodegraph.
//!
//! Every path is looked up before anything changes, so one bad path
//! refuses the whole run. The result is written with included content in
//! place of `xi:include` directives, since grouping may move what they
//! brought in.

use crate::args::GroupArgs;
use crate::common::{CliError, CliResult, Outcome};
use crate::output::emit;
use mtlx::{Document, ElementId, ElementKind};

pub fn run(args: GroupArgs) -> CliResult {
    let mut doc = args.read.read_with_library(&args.file)?;
    let nodes = args
        .nodes
        .iter()
        .map(|p| p.trim())
        .filter(|p| !p.is_empty())
        .map(|p| locate(&doc, p, ElementKind::Node, "node"))
        .collect::<CliResult<Vec<_>>>()?;
    let grouped = mtlx::edit::group(&mut doc, &nodes, &args.name).map_err(|e| CliError::Refused(e.to_string()))?;
    eprintln!(
        "mtlx: grouped {} node(s) into '{}': {} interface input(s), {} output(s)",
        nodes.len(),
        doc.path(grouped.graph),
        grouped.inputs.len(),
        grouped.outputs.len()
    );
    write(&doc, args.output.as_deref())
}

/// The element of kind `kind` at `path`; refused (exit 1) when there is none.
pub fn locate(doc: &Document, path: &str, kind: ElementKind, what: &str) -> CliResult<ElementId> {
    match doc.find_path(path).filter(|&e| e != ElementId::ROOT) {
        Some(e) if doc.kind(e) == kind => Ok(e),
        Some(_) => Err(CliError::Refused(format!("'{path}' is not a {what}"))),
        None => Err(CliError::Refused(format!("no {what} '{path}' in the document"))),
    }
}

/// Writes the edited document (includes inlined) to `output` or stdout.
pub fn write(doc: &Document, output: Option<&std::path::Path>) -> CliResult {
    let text = mtlx::write_string(doc, &mtlx::WriteOptions { inline_includes: true });
    emit(output, &text)?;
    Ok(Outcome::Done)
}
