//! `mtlx fmt`: the document as read, written back; `--check` over many
//! files says which ones would change.

use crate::args::FmtArgs;
use crate::batch;
use crate::common::{CliError, CliResult, Outcome};
use crate::output::{emit_document, print};

pub fn run(args: FmtArgs) -> CliResult {
    let options = mtlx::WriteOptions::default().with_inline_includes(args.inline_includes);
    if args.check {
        return check(&args, &options);
    }
    let [file] = args.files.as_slice() else {
        return Err(CliError::Usage("mtlx fmt writes one document; give one FILE, or use --check for many".into()));
    };
    let doc = args.read.read(file)?;
    emit_document(args.output.as_deref(), &doc, &options)?;
    Ok(Outcome::Done)
}

enum Checked {
    Unchanged,
    WouldChange,
    Unreadable(String),
}

/// Lists (on stdout) every file whose formatted text differs from what is
/// on disk; exit 1 if any does, 2 if any cannot be read.
fn check(args: &FmtArgs, options: &mtlx::WriteOptions) -> CliResult {
    if args.output.is_some() {
        return Err(CliError::Usage("--check writes nothing; it cannot take -o".into()));
    }
    // As for `validate`: many files keep every core busy already.
    let read_options = args.read.options().with_parallel(args.files.len() == 1);
    let results = batch::run(&args.files, "fmt --check", |file| {
        let bytes = match std::fs::read(file) {
            Ok(b) => b,
            Err(e) => return Checked::Unreadable(format!("{}: {e}", file.display())),
        };
        match mtlx::read_bytes(bytes.clone(), file, &read_options) {
            Ok(doc) if mtlx::write_string(&doc, options).as_bytes() == bytes.as_slice() => Checked::Unchanged,
            Ok(_) => Checked::WouldChange,
            Err(e) => Checked::Unreadable(e.to_string()),
        }
    });
    let mut listing = String::new();
    let (mut changed, mut unreadable) = (0, 0);
    for (file, result) in args.files.iter().zip(results) {
        match result {
            Checked::Unchanged => {}
            Checked::WouldChange => {
                changed += 1;
                listing.push_str(&format!("{}\n", file.display()));
            }
            Checked::Unreadable(message) => {
                unreadable += 1;
                eprintln!("mtlx: {message}");
            }
        }
    }
    print(&listing)?;
    if unreadable > 0 {
        return Err(CliError::Input(format!("{unreadable} of {} files could not be read", args.files.len())));
    }
    if changed > 0 {
        eprintln!("mtlx: {changed} of {} files would be reformatted", args.files.len());
        return Ok(Outcome::Refused);
    }
    Ok(Outcome::Done)
}
