//! Support for bench/traverse_vs_materialx.py.
//!
//! `traverse_bench generate NODES OUT.mtlx` writes a synthetic document
//! (see `mtlx::synthetic`); `traverse_bench time FILE` reads it and times,
//! in process, upstream traversal from every root, the downstream ports of
//! every node, and the transitive downstream walk from every node, printing
//! one JSON object of seconds and counts.

use mtlx::ReadOptions;
use mtlx::synthetic::{SyntheticSpec, generate};
use mtlx::traverse::{Downstream, Upstream, UpstreamOptions, downstream_ports, roots};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.as_slice() {
        [cmd, nodes, out] if cmd == "generate" => {
            let spec = SyntheticSpec {
                nodes: nodes.parse()?,
                chain_length: 50,
                fan_out: 20,
                nesting: 0,
                ..SyntheticSpec::default()
            };
            std::fs::write(out, generate(&spec))?;
            eprintln!("{} nodes in {} groups", spec.node_count(), spec.groups());
        }
        [cmd, file] if cmd == "time" => time(file)?,
        _ => return Err("usage: traverse_bench generate NODES OUT | time FILE".into()),
    }
    Ok(())
}

fn time(file: &str) -> Result<(), Box<dyn std::error::Error>> {
    let start = Instant::now();
    let doc = mtlx::read_file(file, &ReadOptions::default())?;
    // The name index, which the first look-up would build, counts as
    // reading, as MaterialX fills its child maps while it reads.
    doc.index_names();
    let read = start.elapsed().as_secs_f64();

    let start = Instant::now();
    let roots = roots(&doc);
    let mut upstream_edges = 0usize;
    if let Some(&first) = roots.first() {
        let mut walk = Upstream::new(&doc, first, UpstreamOptions::default());
        for &root in &roots {
            walk.restart(root);
            upstream_edges += walk.by_ref().filter(Result::is_ok).count();
        }
    }
    let upstream = start.elapsed().as_secs_f64();

    let nodes: Vec<_> = doc.nodes().map(|n| n.id()).collect();
    let start = Instant::now();
    let ports: usize = nodes.iter().map(|&n| downstream_ports(&doc, n).len()).sum();
    let ports_time = start.elapsed().as_secs_f64();

    let start = Instant::now();
    let mut downstream_edges = 0usize;
    if let Some(&first) = nodes.first() {
        let mut walk = Downstream::new(&doc, first);
        for &node in &nodes {
            walk.restart(node);
            downstream_edges += walk.by_ref().filter(Result::is_ok).count();
        }
    }
    let downstream = start.elapsed().as_secs_f64();

    println!(
        "{{\"read\": {read}, \"roots\": {}, \"upstream\": {upstream}, \"upstream_edges\": {upstream_edges}, \
         \"nodes\": {}, \"ports\": {ports_time}, \"port_count\": {ports}, \
         \"downstream\": {downstream}, \"downstream_edges\": {downstream_edges}}}",
        roots.len(),
        nodes.len()
    );
    Ok(())
}
