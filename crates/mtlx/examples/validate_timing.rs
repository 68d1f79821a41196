//! Times validation in-process, for bench/validate_vs_materialx.py:
//! `validate_timing LIBRARY_DIR REPEATS FILE...` reads every FILE against
//! the libraries, then prints, as JSON, the best time of REPEATS runs of
//! `validate` on each (seconds) and how many errors it found.

use mtlx::{ReadOptions, read_file, validate};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let usage = "usage: validate_timing LIBRARY_DIR REPEATS FILE...";
    let mut args = std::env::args().skip(1);
    let library = mtlx::library::load_shared(&[args.next().ok_or(usage)?.into()])?;
    let repeats: usize = args.next().ok_or(usage)?.parse()?;
    let mut results = serde_json::Map::new();
    for path in args {
        let mut doc = read_file(&path, &ReadOptions::default())?;
        doc.set_library(Some(library.clone()));
        let mut best = f64::INFINITY;
        let mut errors = 0;
        for _ in 0..repeats.max(1) {
            let start = Instant::now();
            let diagnostics = std::hint::black_box(validate(&doc));
            best = best.min(start.elapsed().as_secs_f64());
            errors = diagnostics.iter().filter(|d| d.is_error()).count();
        }
        results.insert(path, serde_json::json!({"seconds": best, "errors": errors}));
    }
    println!("{}", serde_json::Value::Object(results));
    Ok(())
}
