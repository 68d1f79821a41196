//! `mtlx graph`: a diagram of the graph upstream of one root or of every
//! root, as Mermaid (the graph-handling document's notation), Graphviz DOT,
//! SVG, a self-contained HTML page, or the diagram model as JSON.
//!
//! A walk stopped by a cycle still draws what it reached; the cycle is
//! reported and the run exits 1.

use crate::args::{GraphArgs, GraphDirection, GraphFormat};
use crate::common::{CliResult, Outcome, locate};
use crate::output::emit;
use mtlx::ElementKind;
use mtlx::export::{Diagram, DiagramOptions, Direction, dot, html, json, mermaid, svg};

pub fn run(args: GraphArgs) -> CliResult {
    let doc = args.read.read_with_library(&args.file)?;
    let options = DiagramOptions::default().with_into_definitions(args.into_definitions).with_values(args.values);
    let diagram = match &args.root {
        Some(path) => {
            let root = locate(&doc, path, &[ElementKind::Output, ElementKind::Node])?;
            Diagram::upstream(&doc, &[root], options)
        }
        None => Diagram::of_document(&doc, options),
    };
    let direction = match args.direction {
        GraphDirection::Td => Direction::TD,
        GraphDirection::Lr => Direction::LR,
        GraphDirection::Bt => Direction::BT,
        GraphDirection::Rl => Direction::RL,
    };
    let text = match args.format {
        GraphFormat::Mermaid => mermaid::render(&diagram, direction),
        GraphFormat::Dot => dot::render(&diagram, direction),
        GraphFormat::Svg => svg::render(&diagram, direction),
        GraphFormat::Html => {
            let title = args.file.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
            html::render(&diagram, direction, &title)
        }
        GraphFormat::Json => json::render(&diagram),
    };
    emit(args.output.as_deref(), &text)?;
    for error in &diagram.errors {
        eprintln!("mtlx: {error}");
    }
    Ok(if diagram.errors.is_empty() { Outcome::Done } else { Outcome::Refused })
}
