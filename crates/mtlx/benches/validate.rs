//! Validation: every corpus document (read once, against the standard
//! libraries), and synthetic documents of 10 000 and 100 000 nodes, whose
//! times should grow linearly.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use mtlx::{Document, ReadOptions, read_file, read_str, validate};
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[path = "support/synthetic.rs"]
mod synthetic;

fn corpus() -> Option<PathBuf> {
    let dir = std::env::var_os("MTLX_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus"));
    dir.join("materialx-1.39.5").is_dir().then_some(dir)
}

fn mtlx_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            mtlx_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "mtlx") {
            out.push(path);
        }
    }
}

fn library(corpus: &Path) -> Arc<Document> {
    mtlx::library::load_shared(&[corpus.join("materialx-1.39.5/libraries")]).expect("the standard libraries read")
}

fn bench_validate(c: &mut Criterion) {
    let Some(corpus) = corpus() else {
        eprintln!("SKIPPED: corpus not found (set MTLX_CORPUS)");
        return;
    };
    let library = library(&corpus);
    let mut paths = Vec::new();
    mtlx_files(&corpus.join("materialx-1.39.5/resources"), &mut paths);
    paths.sort();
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
        let text = synthetic::synthetic_document(nodes);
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
