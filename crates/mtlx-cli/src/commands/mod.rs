//! One module per subcommand.

mod complete;
mod flatten;
mod fmt;
mod graph;
mod group;
mod info;
mod interface;
mod lsp;
mod publish;
mod shadergraph;
mod traverse;
mod validate;

use crate::args::{Cli, Command};
use crate::common::CliResult;

pub fn run(cli: Cli) -> CliResult {
    match cli.command {
        Command::Complete(a) => complete::run(a),
        Command::Flatten(a) => flatten::run(a),
        Command::Fmt(a) => fmt::run(a),
        Command::Graph(a) => graph::run(a),
        Command::Group(a) => group::run(a),
        Command::Info(a) => info::run(a),
        Command::Interface(a) => interface::run(a),
        Command::Lsp(a) => lsp::run(a),
        Command::Publish(a) => publish::run(a),
        Command::Shadergraph(a) => shadergraph::run(a),
        Command::Traverse(a) => traverse::run(a),
        Command::Validate(a) => validate::run(a),
    }
}
