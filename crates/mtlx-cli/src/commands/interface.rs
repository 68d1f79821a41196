//! `mtlx interface`: publish an inner input on a compound nodegraph's
//! interface, unpublish an interface input, or rename an interface port
//! with every reference to it.

use crate::args::InterfaceArgs;
use crate::common::{CliError, CliResult, locate, write_edited};
use mtlx::ElementKind;
use mtlx::edit::{publish_input, rename_port, unpublish_input};

pub fn run(args: InterfaceArgs) -> CliResult {
    let mut doc = args.read.read_with_library(&args.file)?;
    let refused = |e: mtlx::edit::InterfaceError| CliError::Refused(e.to_string());
    if let Some(path) = &args.publish {
        // GRAPH/NODE/INPUT: the input may be one the node leaves to its definition.
        let (node_path, input) = path
            .rsplit_once('/')
            .ok_or_else(|| CliError::Refused(format!("'{path}' is not the path of a node's input")))?;
        let node = locate(&doc, node_path, &[ElementKind::Node])?;
        let iface = publish_input(&mut doc, node, input, args.as_name.as_deref()).map_err(refused)?;
        eprintln!("mtlx: published '{path}' as '{}'", doc.path(iface));
    } else if let Some(path) = &args.unpublish {
        let iface = locate(&doc, path, &PORTS)?;
        let n = unpublish_input(&mut doc, iface).map_err(refused)?;
        eprintln!("mtlx: unpublished '{path}'; {n} input(s) got its value back");
    } else if let (Some(path), Some(to)) = (&args.rename, &args.to) {
        let p = locate(&doc, path, &PORTS)?;
        let n = rename_port(&mut doc, p, to).map_err(refused)?;
        eprintln!("mtlx: renamed '{path}' to '{to}'; {n} reference(s) followed");
    }
    write_edited(&doc, args.output.as_deref())
}

const PORTS: [ElementKind; 2] = [ElementKind::Input, ElementKind::Output];
