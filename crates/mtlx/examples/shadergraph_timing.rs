//! Times shader-generation graphs in-process, for
//! bench/shadergraph_vs_materialx.py: `shadergraph_timing LIBRARY_DIR
//! REPEATS FILE...` loads the libraries once, then, REPEATS times, reads
//! every FILE from memory, attaches the libraries and builds the shader
//! graph of each of its renderable elements. It prints, as JSON, the best
//! pass in seconds, how many graphs a pass built and how many documents or
//! elements were refused.
//!
//! Reading is inside the timing because MaterialX's side reads each
//! document too (its generator works on a document it has just read).

use mtlx::shadergraph::{renderable_elements, shader_graph};
use mtlx::{ReadOptions, read_bytes};
use std::path::PathBuf;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let usage = "usage: shadergraph_timing LIBRARY_DIR REPEATS FILE...";
    let mut args = std::env::args().skip(1);
    let library = mtlx::library::load_shared(&[args.next().ok_or(usage)?.into()])?;
    let repeats: usize = args.next().ok_or(usage)?.parse()?;
    let files: Vec<(PathBuf, Vec<u8>)> =
        args.map(|p| std::fs::read(&p).map(|b| (PathBuf::from(p), b))).collect::<Result<_, _>>()?;
    let options = ReadOptions::default();
    let mut best = f64::INFINITY;
    let (mut graphs, mut refused) = (0usize, 0usize);
    for _ in 0..repeats.max(1) {
        (graphs, refused) = (0, 0);
        let start = Instant::now();
        for (path, bytes) in &files {
            let Ok(mut doc) = read_bytes(bytes.clone(), path, &options) else {
                refused += 1;
                continue;
            };
            doc.set_library(Some(library.clone()));
            for element in renderable_elements(&doc) {
                match shader_graph(&doc, element) {
                    Ok(graph) => {
                        std::hint::black_box(graph);
                        graphs += 1;
                    }
                    Err(_) => refused += 1,
                }
            }
        }
        best = best.min(start.elapsed().as_secs_f64());
    }
    println!("{}", serde_json::json!({"seconds": best, "graphs": graphs, "refused": refused}));
    Ok(())
}
