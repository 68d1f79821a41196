//! Times flattening in-process, without a process start per run:
//! `flatten_timing LIBRARY_DIR REPEATS FILE` reads FILE against the
//! libraries and builds its name index once, then flattens every node
//! instance of a fresh copy REPEATS times, and prints, as JSON, the best
//! and the median time of the step (seconds) and how many nodes it
//! flattened. The copy is made outside the clock, as `mtlx flatten` starts
//! its clock on a document already read.

use mtlx::edit::Flattener;
use mtlx::{ReadOptions, read_file};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let usage = "usage: flatten_timing LIBRARY_DIR REPEATS FILE";
    let mut args = std::env::args().skip(1);
    let library = mtlx::library::load_shared(&[args.next().ok_or(usage)?.into()])?;
    let repeats: usize = args.next().ok_or(usage)?.parse()?;
    let path = args.next().ok_or(usage)?;
    let mut doc = read_file(&path, &ReadOptions::default())?;
    doc.set_library(Some(library));
    doc.index_names();
    let mut times = Vec::with_capacity(repeats.max(1));
    let mut flattened = 0;
    for _ in 0..repeats.max(1) {
        let mut copy = doc.clone();
        let start = Instant::now();
        let summary = Flattener::new().flatten_all_nodes(&mut copy)?;
        times.push(start.elapsed().as_secs_f64());
        flattened = summary.nodes_flattened;
        drop(std::hint::black_box(copy));
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    println!("{}", serde_json::json!({"best": times[0], "median": median, "nodes_flattened": flattened}));
    Ok(())
}
