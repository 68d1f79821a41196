//! Work over many files: in parallel (rayon), with a progress bar on a
//! terminal (indicatif), results kept in the order the files were given.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use std::io::IsTerminal;
use std::path::PathBuf;

/// Below this many files a progress bar is only flicker.
const PROGRESS_THRESHOLD: usize = 20;

/// Runs `work` on every file, in parallel, and returns the results in the
/// order of `files`. A progress bar goes to standard error when it is a
/// terminal and the batch is large enough to need one.
pub fn run<T: Send>(files: &[PathBuf], what: &str, work: impl Fn(&PathBuf) -> T + Sync) -> Vec<T> {
    let progress = if files.len() >= PROGRESS_THRESHOLD && std::io::stderr().is_terminal() {
        let bar = ProgressBar::with_draw_target(Some(files.len() as u64), ProgressDrawTarget::stderr());
        if let Ok(style) = ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} {elapsed_precise} ({eta})") {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_prefix(what.to_owned());
        Some(bar)
    } else {
        None
    };
    let results = files
        .par_iter()
        .map(|file| {
            let result = work(file);
            if let Some(bar) = &progress {
                bar.inc(1);
            }
            result
        })
        .collect();
    if let Some(bar) = progress {
        bar.finish_and_clear();
    }
    results
}
