//! Shader-generation graphs of every renderable element of the corpus
//! (`$MTLX_CORPUS`, else `../shared/corpus` beside the repository), the
//! documents read and their libraries attached beforehand.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mtlx::shadergraph::{renderable_elements, shader_graph};
use mtlx::{Document, ElementId, ReadOptions};
use std::hint::black_box;
use std::path::{Path, PathBuf};

fn corpus() -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = std::env::var_os("MTLX_CORPUS").map(PathBuf::from).unwrap_or_else(|| root.join("../shared/corpus"));
    dir.join("materialx-1.39.5").is_dir().then_some(dir)
}

fn documents(corpus: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut pending = vec![corpus.join("materialx-1.39.5/resources")];
    while let Some(dir) = pending.pop() {
        for entry in std::fs::read_dir(&dir).into_iter().flatten().flatten() {
            let path = entry.path();
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|e| e == "mtlx") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

fn bench(c: &mut Criterion) {
    let Some(corpus) = corpus() else {
        eprintln!("SKIPPED: no corpus (set MTLX_CORPUS)");
        return;
    };
    let library = mtlx::library::load_shared(&[corpus.join("materialx-1.39.5/libraries")]).expect("libraries");
    let mut docs: Vec<(Document, Vec<ElementId>)> = Vec::new();
    for path in documents(&corpus) {
        let Ok(mut doc) = mtlx::read_file(&path, &ReadOptions::default()) else { continue };
        doc.set_library(Some(library.clone()));
        let elements = renderable_elements(&doc);
        docs.push((doc, elements));
    }
    let count: usize = docs.iter().map(|(_, e)| e.len()).sum();
    let mut group = c.benchmark_group("shadergraph_corpus");
    group.sample_size(20);
    group.throughput(Throughput::Elements(count as u64));
    group.bench_function("every_renderable_element", |b| {
        b.iter(|| {
            let mut nodes = 0;
            for (doc, elements) in &docs {
                for &e in elements {
                    nodes += shader_graph(doc, e).map_or(0, |g| g.nodes.len());
                }
            }
            black_box(nodes)
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
