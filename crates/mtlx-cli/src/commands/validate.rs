//! `mtlx validate`: check documents.

use crate::args::ValidateArgs;
use crate::common::{CliError, CliResult};

pub fn run(_args: ValidateArgs) -> CliResult {
    Err(CliError::Input("validate is not available yet".into()))
}
