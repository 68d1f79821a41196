//! Times reading documents in-process, for bench/read_vs_materialx.py:
//! `read_timing REPEATS FILE...` prints the best time per pass, in seconds,
//! over REPEATS passes that each read every FILE from memory.

use mtlx::{ReadOptions, read_bytes};
use std::path::PathBuf;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let repeats: usize = args.next().ok_or("usage: read_timing REPEATS FILE...")?.parse()?;
    let files: Vec<(PathBuf, Vec<u8>)> =
        args.map(|p| std::fs::read(&p).map(|b| (PathBuf::from(p), b))).collect::<Result<_, _>>()?;
    let options = ReadOptions { allow_outside_includes: true, ..ReadOptions::default() };
    let mut best = f64::INFINITY;
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        for (path, bytes) in &files {
            std::hint::black_box(read_bytes(bytes.clone(), path, &options).ok());
        }
        best = best.min(start.elapsed().as_secs_f64());
    }
    println!("{best}");
    Ok(())
}
