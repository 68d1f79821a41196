//! `mtlx fmt`: the document as read, written back.

use crate::args::FmtArgs;
use crate::common::{CliResult, Outcome};
use crate::output::emit;

pub fn run(args: FmtArgs) -> CliResult {
    let doc = args.read.read(&args.file)?;
    let options = mtlx::WriteOptions { inline_includes: args.inline_includes };
    let text = mtlx::write_string(&doc, &options);
    emit(args.output.as_deref(), &text)?;
    Ok(Outcome::Done)
}
