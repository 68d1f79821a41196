//! `mtlx publish`: a compound nodegraph becomes a nodedef and a functional
//! nodegraph implementing it; `--replace` puts an instance of the new node
//! in the graph's place.

use crate::args::PublishArgs;
use crate::common::{CliError, CliResult, locate, write_edited};
use mtlx::ElementKind;
use mtlx::edit::PublishOptions;

pub fn run(args: PublishArgs) -> CliResult {
    let mut doc = args.read.read_with_library(&args.file)?;
    let graph = locate(&doc, &args.nodegraph, &[ElementKind::NodeGraph])?;
    let options = PublishOptions::new(args.category)
        .with_nodedef(args.nodedef)
        .with_nodegroup(args.nodegroup)
        .with_version(args.version)
        .with_doc(args.doc)
        .with_replace(args.replace);
    let published = mtlx::edit::publish(&mut doc, graph, &options).map_err(|e| CliError::Refused(e.to_string()))?;
    eprintln!(
        "mtlx: published nodedef '{}' implemented by '{}'{}",
        doc.path(published.nodedef),
        doc.path(published.graph),
        published.instance.map_or(String::new(), |i| format!("; '{}' is now an instance", doc.path(i)))
    );
    write_edited(&doc, args.output.as_deref())
}
