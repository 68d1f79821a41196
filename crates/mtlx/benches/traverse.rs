//! Traversal on a 100 000-node synthetic document: upstream from every
//! root, the downstream ports of every node, and the transitive downstream
//! walk from every node. Each is linear in what it yields.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mtlx::synthetic::{SyntheticSpec, generate_document};
use mtlx::traverse::{Downstream, Upstream, UpstreamOptions, downstream_ports, roots};
use mtlx::{Document, ElementId};
use std::hint::black_box;

fn document(nesting: usize) -> Document {
    let spec = SyntheticSpec { nodes: 100_000, chain_length: 50, fan_out: 20, nesting, ..SyntheticSpec::default() };
    generate_document(&spec).unwrap_or_else(|e| panic!("synthetic document: {e}"))
}

fn upstream_all(doc: &Document, roots: &[ElementId]) -> usize {
    let mut walk = Upstream::new(doc, roots[0], UpstreamOptions::default());
    let mut edges = 0;
    for &root in roots {
        walk.restart(root);
        edges += walk.by_ref().filter(Result::is_ok).count();
    }
    edges
}

fn downstream_all(doc: &Document, nodes: &[ElementId]) -> usize {
    let mut walk = Downstream::new(doc, nodes[0]);
    let mut edges = 0;
    for &node in nodes {
        walk.restart(node);
        edges += walk.by_ref().filter(Result::is_ok).count();
    }
    edges
}

fn bench(c: &mut Criterion) {
    for nesting in [0, 2] {
        let doc = document(nesting);
        let roots = roots(&doc);
        let nodes: Vec<ElementId> = doc.nodes().map(|n| n.id()).collect();
        // Build the connection index outside the timings (it is built once per document).
        let _ = downstream_ports(&doc, nodes[0]);

        let mut group = c.benchmark_group(format!("traverse_100k_nesting{nesting}"));
        group.sample_size(10);
        group.throughput(Throughput::Elements(upstream_all(&doc, &roots) as u64));
        group.bench_function("upstream_every_root", |b| b.iter(|| black_box(upstream_all(&doc, &roots))));
        group.throughput(Throughput::Elements(nodes.len() as u64));
        group.bench_function("downstream_ports_every_node", |b| {
            b.iter(|| black_box(nodes.iter().map(|&n| downstream_ports(&doc, n).len()).sum::<usize>()))
        });
        group.throughput(Throughput::Elements(downstream_all(&doc, &nodes) as u64));
        group.bench_function("downstream_walk_every_node", |b| b.iter(|| black_box(downstream_all(&doc, &nodes))));
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
