//! The `mtlx` command line: a thin layer over the `mtlx` library.
//!
//! `main` parses the arguments, runs one subcommand and maps its outcome to
//! the exit status of the contract: 0 done, 1 the document is invalid or the
//! operation was refused for a reason found in it, 2 usage error, unreadable
//! file or malformed XML.

#![forbid(unsafe_code)]

mod args;
mod batch;
mod commands;
mod common;
mod output;

use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = args::parse();
    match commands::run(cli) {
        Ok(outcome) => outcome.exit_code(),
        Err(err) => {
            if err.is_broken_pipe() {
                return ExitCode::SUCCESS;
            }
            eprintln!("mtlx: {err}");
            err.exit_code()
        }
    }
}
