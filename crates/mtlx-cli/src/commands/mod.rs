//! One module per subcommand.

mod flatten;
mod fmt;
mod info;
mod traverse;
mod validate;

use crate::args::{Cli, Command};
use crate::common::CliResult;

pub fn run(cli: Cli) -> CliResult {
    match cli.command {
        Command::Flatten(a) => flatten::run(a),
        Command::Fmt(a) => fmt::run(a),
        Command::Info(a) => info::run(a),
        Command::Traverse(a) => traverse::run(a),
        Command::Validate(a) => validate::run(a),
    }
}
