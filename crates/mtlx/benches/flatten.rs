//! Flattening a 50 000-node document: every graph-implemented node instance
//! replaced by its nodegraph's contents (`Flattener::flatten_all_nodes`), and
//! every compound nodegraph dissolved (`flatten_all_nodegraphs`).
//!
//! The document is generated exactly as `bench/flatten_vs_materialx.py`
//! generates it (1250 networks of 40 nodes: a chain of `add` nodes ending in
//! one `contrast`, which the standard library implements with a nodegraph),
//! so the numbers compare with MaterialX's `flattenSubgraphs` on the same
//! document. "indexed" starts from a document whose connection and
//! definition indexes are built (as after any earlier query); "as read"
//! includes building them.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use mtlx::edit::{flatten_all_nodegraphs, flatten_all_nodes};
use mtlx::{Definitions, Document, ReadOptions};
use std::fmt::Write;
use std::path::PathBuf;
use std::time::Duration;

const GROUPS: usize = 1250;
const SIZE: usize = 40;

fn libraries() -> Option<PathBuf> {
    common::corpus().map(|c| c.join("materialx-1.39.5/libraries"))
}

/// One network, as the Python script's `group`.
fn group(out: &mut String, i: usize, size: usize) {
    let _ = writeln!(out, "  <texcoord name=\"uv_{i}\" type=\"vector2\" />");
    let mut prev = format!("uv_{i}");
    for k in 0..size - 3 {
        let _ = write!(
            out,
            "  <add name=\"add_{i}_{k}\" type=\"vector2\">\n    <input name=\"in1\" type=\"vector2\" nodename=\"{prev}\" />\n    <input name=\"in2\" type=\"vector2\" value=\"0.{}, 0.5\" />\n  </add>\n",
            k % 10
        );
        prev = format!("add_{i}_{k}");
    }
    let _ = write!(
        out,
        "  <extract name=\"x_{i}\" type=\"float\">\n    <input name=\"in\" type=\"vector2\" nodename=\"{prev}\" />\n    <input name=\"index\" type=\"integer\" value=\"0\" />\n  </extract>\n"
    );
    let _ = write!(
        out,
        "  <contrast name=\"contrast_{i}\" type=\"float\">\n    <input name=\"in\" type=\"float\" nodename=\"x_{i}\" />\n    <input name=\"amount\" type=\"float\" value=\"0.5\" />\n  </contrast>\n"
    );
    let _ = writeln!(out, "  <output name=\"out_{i}\" type=\"float\" nodename=\"contrast_{i}\" />");
}

fn document(groups: usize, size: usize, in_graphs: bool) -> String {
    let mut out = String::from("<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n");
    for i in 0..groups {
        if in_graphs {
            let _ = writeln!(out, "<nodegraph name=\"graph_{i}\">");
        }
        group(&mut out, i, size);
        if in_graphs {
            out.push_str("</nodegraph>\n");
        }
    }
    out.push_str("</materialx>\n");
    out
}

fn bench_flatten(c: &mut Criterion) {
    let Some(libs) = libraries() else {
        eprintln!("SKIPPED: corpus libraries not found (set MTLX_CORPUS)");
        return;
    };
    let library = mtlx::library::load_shared(&[libs]).expect("the standard libraries read");
    let read = |text: &str| {
        let mut doc = mtlx::read_str(text, "big.mtlx", &ReadOptions::default()).expect("the document reads");
        doc.set_library(Some(library.clone()));
        doc
    };
    let flat = read(&document(GROUPS, SIZE, false));
    let mut indexed = flat.clone();
    let _ = Definitions::of(&indexed);
    indexed.index_connections();
    let _ = &mut indexed;
    let graphs = read(&document(GROUPS, SIZE, true));

    let mut group = c.benchmark_group("flatten_50k_nodes");
    group.sample_size(10).measurement_time(Duration::from_secs(10));
    group.bench_function("nodes, indexed", |b| {
        b.iter_batched(
            || indexed.clone(),
            |mut doc: Document| flatten_all_nodes(&mut doc).expect("flattens"),
            criterion::BatchSize::LargeInput,
        )
    });
    group.bench_function("nodes, as read", |b| {
        b.iter_batched(
            || flat.clone(),
            |mut doc: Document| flatten_all_nodes(&mut doc).expect("flattens"),
            criterion::BatchSize::LargeInput,
        )
    });
    group.bench_function("nodegraphs, as read", |b| {
        b.iter_batched(
            || graphs.clone(),
            |mut doc: Document| flatten_all_nodegraphs(&mut doc).expect("dissolves"),
            criterion::BatchSize::LargeInput,
        )
    });
    group.finish();
}

criterion_group!(benches, bench_flatten);
criterion_main!(benches);
