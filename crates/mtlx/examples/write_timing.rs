//! Times writing documents in-process, for bench/compare.py:
//! `write_timing REPEATS FILE...` reads every FILE (not timed), then prints
//! the best time per pass, in seconds, over REPEATS passes that each write
//! every document to a string, and the bytes one pass writes, as JSON.

#![forbid(unsafe_code)]

use mtlx::{ReadOptions, WriteOptions, read_file, write_string};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let repeats: usize = args.next().ok_or("usage: write_timing REPEATS FILE...")?.parse()?;
    let options = ReadOptions::default().with_allow_outside_includes(true);
    // Unreadable files are skipped, as MaterialX's side skips them.
    let docs: Vec<_> = args.filter_map(|p| read_file(&p, &options).ok()).collect();
    let mut best = f64::INFINITY;
    let mut bytes = 0;
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        bytes = docs.iter().map(|d| std::hint::black_box(write_string(d, &WriteOptions::default())).len()).sum();
        best = best.min(start.elapsed().as_secs_f64());
    }
    println!("{}", serde_json::json!({"seconds": best, "bytes": bytes, "documents": docs.len()}));
    Ok(())
}
