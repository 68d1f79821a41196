//! Validation: every corpus document (read once, against the standard
//! libraries), and synthetic documents of 10 000 and 100 000 nodes
//! (`SyntheticSpec::validation`, valid throughout), whose times should grow
//! linearly.

mod common;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use mtlx::synthetic::{SyntheticSpec, generate};
use mtlx::{Document, ReadOptions, read_file, read_str, validate};
use std::path::Path;
use std::sync::Arc;

fn library(corpus: &Path) -> Arc<Document> {
    mtlx::library::load_shared(&[corpus.join("materialx-1.39.5/libraries")]).expect("the standard libraries read")
}

fn bench_validate(c: &mut Criterion) {
    let Some(corpus) = common::corpus() else {
        eprintln!("SKIPPED: corpus not found (set MTLX_CORPUS)");
        return;
    };
    let library = library(&corpus);
    let paths = common::mtlx_files(&corpus.join("materialx-1.39.5/resources"));
    let docs: Vec<Document> = paths
        .iter()
        .filter_map(|p| read_file(p, &ReadOptions::default()).ok())
        .map(|mut d| {
            d.set_library(Some(library.clone()));
            d
        })
        .collect();

    let mut group = c.benchmark_group("validate");
    group.sample_size(20);
    group.throughput(Throughput::Elements(docs.len() as u64));
    group.bench_function("corpus", |b| {
        b.iter(|| {
            // The definition and connection indexes are built by the first
            // run and reused, as MaterialX reuses its document cache.
            for doc in &docs {
                std::hint::black_box(validate(doc));
            }
        })
    });
    for nodes in [10_000usize, 100_000] {
        // The shape bench/compare.py validates with MaterialX too: no diagnostic.
        let text = generate(&SyntheticSpec::validation(nodes));
        let mut doc = read_str(&text, "synthetic.mtlx", &ReadOptions::default()).expect("synthetic document");
        doc.set_library(Some(library.clone()));
        group.throughput(Throughput::Elements(nodes as u64));
        group.sample_size(10);
        group.bench_with_input(BenchmarkId::new("synthetic_nodes", nodes), &doc, |b, doc| {
            b.iter(|| std::hint::black_box(validate(doc)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench_validate);
criterion_main!(benches);
