//! `mtlx publish`: a compound nodegraph becomes a nodedef and a functional
//! nodegraph implementing it; `--replace` puts an instance of the new node
//! in the graph's place.

use crate::args::PublishArgs;
use crate::commands::group::write;
use crate::common::{CliError, CliResult};
use mtlx::edit::PublishOptions;
use mtlx::{Document, ElementId, ElementKind};

pub fn run(args: PublishArgs) -> CliResult {
    let mut doc = args.read.read_with_library(&args.file)?;
    let graph = find_graph(&doc, &args.nodegraph)?;
    let options = PublishOptions {
        category: args.category,
        nodedef: args.nodedef,
        nodegroup: args.nodegroup,
        version: args.version,
        doc: args.doc,
        replace: args.replace,
    };
    let published = mtlx::edit::publish(&mut doc, graph, &options).map_err(|e| CliError::Refused(e.to_string()))?;
    eprintln!(
        "mtlx: published nodedef '{}' implemented by '{}'{}",
        doc.path(published.nodedef),
        doc.path(published.graph),
        published.instance.map_or(String::new(), |i| format!("; '{}' is now an instance", doc.path(i)))
    );
    write(&doc, args.output.as_deref())
}

/// The nodegraph at `path`, or the first nodegraph of that name at any depth.
fn find_graph(doc: &Document, path: &str) -> CliResult<ElementId> {
    let found = doc.find_path(path).filter(|&e| e != ElementId::ROOT).or_else(|| {
        (!path.contains('/'))
            .then(|| doc.all_elements().find(|&e| doc.kind(e) == ElementKind::NodeGraph && doc.name(e) == path))
            .flatten()
    });
    match found {
        Some(e) if doc.kind(e) == ElementKind::NodeGraph => Ok(e),
        Some(_) => Err(CliError::Refused(format!("'{path}' is not a nodegraph"))),
        None => Err(CliError::Refused(format!("no nodegraph '{path}' in the document"))),
    }
}
