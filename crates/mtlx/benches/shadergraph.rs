//! Shader-generation graphs of every renderable element of the corpus
//! (`$MTLX_CORPUS`, else `../shared/corpus` beside the repository), the
//! documents read and their libraries attached beforehand.

mod common;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mtlx::shadergraph::{renderable_elements, shader_graph};
use mtlx::{Document, ElementId, ReadOptions};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let Some(corpus) = common::corpus() else {
        eprintln!("SKIPPED: no corpus (set MTLX_CORPUS)");
        return;
    };
    let library = mtlx::library::load_shared(&[corpus.join("materialx-1.39.5/libraries")]).expect("libraries");
    let mut docs: Vec<(Document, Vec<ElementId>)> = Vec::new();
    for path in common::mtlx_files(&corpus.join("materialx-1.39.5/resources")) {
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
