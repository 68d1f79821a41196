//! `mtlx lsp [--library DIR]... [--search-path DIR]...`: the language
//! server, over standard input and output, until the client says `exit`.
//! The exit status is the protocol's: 0 after `shutdown`, 1 without it.

use crate::args::LspArgs;
use crate::common::{CliError, CliResult, Outcome};

pub fn run(args: LspArgs) -> CliResult {
    let missing: Vec<String> =
        args.read.library.iter().filter(|d| !d.is_dir()).map(|d| d.display().to_string()).collect();
    if !missing.is_empty() {
        return Err(CliError::Input(format!("library folder not found: {}", missing.join(", "))));
    }
    let config = mtlx_lsp::Config {
        library: args.read.library.clone(),
        search_path: args.read.search_path.clone(),
        ..mtlx_lsp::Config::default()
    };
    match mtlx_lsp::serve_stdio(config) {
        Ok(true) => Ok(Outcome::Done),
        Ok(false) => Ok(Outcome::Refused),
        Err(e) => Err(CliError::Input(format!("language server: {e}"))),
    }
}
