//! Work over many files: in parallel (rayon), with a progress bar on a
//! terminal (indicatif), results kept in the order the files were given.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Below this many files a progress bar is only flicker.
const PROGRESS_THRESHOLD: usize = 20;

/// Runs `work` on every file, in parallel, and returns the results in the
/// order of `files`. A progress bar goes to standard error when it is a
/// terminal and the batch is large enough to need one.
pub fn run<T: Send>(files: &[PathBuf], what: &str, work: impl Fn(&PathBuf) -> T + Sync) -> Vec<T> {
    let progress = progress_bar(files.len(), what);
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

/// Runs `work` on every file, in parallel, and hands each result to
/// `consume` in the order of `files` as soon as it and every one before it
/// are ready, so that output starts with the first file and the results
/// held at once are about as many as the threads (files are taken in
/// order). `consume` runs on one thread at a time, whichever finished the
/// result next in line. Its first error stops the run: files not started
/// are skipped, and the error is returned.
pub fn for_each_in_order<T: Send, E: Send>(
    files: &[PathBuf],
    what: &str,
    work: impl Fn(&PathBuf) -> T + Sync,
    consume: impl FnMut(&PathBuf, T) -> Result<(), E> + Send,
) -> Result<(), E> {
    struct Queue<T, E> {
        /// The index of the next result to consume.
        next: usize,
        /// Results ready before their turn.
        ready: BTreeMap<usize, T>,
        /// Whether a thread is consuming (it takes every result that comes
        /// in line meanwhile).
        consuming: bool,
        error: Option<E>,
    }
    let progress = progress_bar(files.len(), what);
    let queue = Mutex::new(Queue { next: 0, ready: BTreeMap::new(), consuming: false, error: None });
    let consume = Mutex::new(consume);
    let taken = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    // A poisoned lock only means another thread panicked; its data is whole.
    let lock = || queue.lock().unwrap_or_else(|e| e.into_inner());
    let worker = || {
        loop {
            let index = taken.fetch_add(1, Ordering::Relaxed);
            let Some(file) = files.get(index) else { break };
            if stop.load(Ordering::Relaxed) {
                break;
            }
            let result = work(file);
            if let Some(bar) = &progress {
                bar.inc(1);
            }
            let mut q = lock();
            q.ready.insert(index, result);
            if q.consuming || q.error.is_some() {
                continue;
            }
            q.consuming = true;
            loop {
                let at = q.next;
                let Some(result) = q.ready.remove(&at) else { break };
                q.next += 1;
                drop(q);
                let mut consume = consume.lock().unwrap_or_else(|e| e.into_inner());
                let done = match &progress {
                    Some(bar) => bar.suspend(|| consume(&files[at], result)),
                    None => consume(&files[at], result),
                };
                drop(consume);
                q = lock();
                if let Err(e) = done {
                    stop.store(true, Ordering::Relaxed);
                    q.error.get_or_insert(e);
                    q.ready.clear();
                    break;
                }
            }
            q.consuming = false;
        }
    };
    let threads = rayon::current_num_threads().clamp(1, files.len().max(1));
    (0..threads).into_par_iter().for_each(|_| worker());
    if let Some(bar) = progress {
        bar.finish_and_clear();
    }
    match queue.into_inner().unwrap_or_else(|e| e.into_inner()).error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// A progress bar on standard error, when it is a terminal and `count`
/// files are enough to need one.
fn progress_bar(count: usize, what: &str) -> Option<ProgressBar> {
    if count < PROGRESS_THRESHOLD || !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = ProgressBar::with_draw_target(Some(count as u64), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} {elapsed_precise} ({eta})") {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_prefix(what.to_owned());
    Some(bar)
}
