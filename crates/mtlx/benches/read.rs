//! Reading: the MaterialX 1.39.5 libraries and example documents, from
//! memory: the reader (its fast scanner), the reader and the name index
//! that the first look-up by name builds, its quick-xml path alone, and
//! quick-xml's raw tokenizer on the same bytes (the floor a reader built on
//! quick-xml could approach); and a synthetic document of 100 000 nodes,
//! read from disk on one thread and on two (`ReadOptions::parallel`).

mod common;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mtlx::{ReadOptions, WriteOptions, read_bytes, write_string};
use std::path::PathBuf;

fn bench_read(c: &mut Criterion) {
    let Some(corpus) = common::corpus() else {
        eprintln!("SKIPPED: corpus not found (set MTLX_CORPUS)");
        return;
    };
    let paths = common::mtlx_files(&corpus.join("materialx-1.39.5"));
    let files: Vec<(PathBuf, Vec<u8>)> =
        paths.into_iter().filter_map(|p| std::fs::read(&p).ok().map(|b| (p, b))).collect();
    let bytes: u64 = files.iter().map(|(_, b)| b.len() as u64).sum();
    // Includes are resolved from disk; documents that include others read
    // their includes as part of the work, as they would in use.
    let options = ReadOptions::default().with_allow_outside_includes(true);

    let mut group = c.benchmark_group("read");
    group.throughput(Throughput::Bytes(bytes));
    group.sample_size(20);
    group.bench_function("corpus_and_libraries", |b| {
        b.iter(|| {
            for (path, text) in &files {
                let doc = read_bytes(text.clone(), path, &options);
                std::hint::black_box(doc.ok());
            }
        })
    });
    // Reading builds no name index: the first look-up by name does.
    group.bench_function("corpus_and_libraries_then_name_index", |b| {
        b.iter(|| {
            for (path, text) in &files {
                let doc = read_bytes(text.clone(), path, &options);
                std::hint::black_box(doc.ok().inspect(mtlx::Document::index_names));
            }
        })
    });
    // The quick-xml path alone, which reads what the fast scanner declines.
    group.bench_function("corpus_and_libraries_quick_xml_path", |b| {
        b.iter(|| {
            for (path, text) in &files {
                let doc = mtlx::internals::read_bytes_quick_xml(text.clone(), path, &options);
                std::hint::black_box(doc.ok());
            }
        })
    });
    group.bench_function("quick_xml_tokenize_only", |b| {
        b.iter(|| {
            for (_, text) in &files {
                let mut reader = quick_xml::Reader::from_reader(text.as_slice());
                let mut buf = Vec::new();
                loop {
                    match reader.read_event_into(&mut buf) {
                        Ok(quick_xml::events::Event::Eof) | Err(_) => break,
                        Ok(e) => {
                            if let quick_xml::events::Event::Start(s) | quick_xml::events::Event::Empty(s) = &e {
                                for a in s.attributes().flatten() {
                                    std::hint::black_box(a.value);
                                }
                            }
                        }
                    }
                    buf.clear();
                }
            }
        })
    });
    let docs: Vec<_> = files.iter().filter_map(|(p, t)| read_bytes(t.clone(), p, &options).ok()).collect();
    group.bench_function("write_all", |b| {
        b.iter(|| {
            for doc in &docs {
                std::hint::black_box(write_string(doc, &WriteOptions::default()));
            }
        })
    });
    group.finish();

    c.bench_function("load_standard_libraries", |b| {
        let dir = corpus.join("materialx-1.39.5/libraries");
        b.iter(|| std::hint::black_box(mtlx::library::load_libraries(std::slice::from_ref(&dir)).ok()))
    });
}

fn bench_read_large(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("mtlx-bench-read-{}", std::process::id()));
    let path = dir.join("large.mtlx");
    let spec = mtlx::synthetic::SyntheticSpec { nodes: 100_000, ..Default::default() };
    if std::fs::create_dir_all(&dir).and_then(|()| std::fs::write(&path, mtlx::synthetic::generate(&spec))).is_err() {
        eprintln!("SKIPPED: no temporary folder to write the large document to");
        return;
    }
    let bytes = std::fs::metadata(&path).map_or(0, |m| m.len());
    let mut group = c.benchmark_group("read_large");
    group.throughput(Throughput::Bytes(bytes));
    group.sample_size(20);
    for (name, parallel) in [("100k_nodes_one_thread", false), ("100k_nodes_two_threads", true)] {
        let options = ReadOptions::default().with_parallel(parallel);
        group.bench_function(name, |b| {
            b.iter(|| std::hint::black_box(mtlx::read_file(&path, &options).ok().inspect(mtlx::Document::index_names)))
        });
    }
    group.finish();
    std::fs::remove_dir_all(&dir).ok();
}

criterion_group!(benches, bench_read, bench_read_large);
criterion_main!(benches);
