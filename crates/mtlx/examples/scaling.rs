//! Time and peak memory against document size.
//!
//! ```text
//! scaling [--library DIR] [--sizes 1000,10000,100000,1000000] [--json]
//! scaling generate NODES OUT.mtlx
//! scaling measure LIBRARY_DIR FILE [read|every]
//! ```
//!
//! The first form writes a synthetic document of each size
//! (`SyntheticSpec::validation`: valid against the standard libraries, so
//! validation does its full work and reports nothing), then measures each in
//! a fresh process (`measure`), so that every size's peak memory is its
//! own, and prints a table (or JSON lines with `--json`).
//!
//! `measure` loads the libraries, then reads FILE from disk, validates it,
//! walks upstream from every root, writes it to a string, builds the shader
//! graph of every renderable element and flattens every node instance (in
//! that order: flattening edits the document), timing each phase (wall time, and
//! CPU time, which the table shows: it is the steadier on a shared machine;
//! it is this thread's, so a file read on two threads, from a megabyte on,
//! has the wall total beside it). Peak memory is the
//! process's high-water mark (`VmHWM` in `/proc/self/status`) less its
//! resident size just before reading: what the document and the work on it
//! cost, the libraries excluded. `read_peak` is taken right after reading;
//! `peak` after all phases. The table's `total` is read + validate +
//! traverse (the one-million-node budget); the other phases stand beside it.
//!
//! Without a phase argument, `measure` stops after traversing (so that a
//! peak taken from outside, as bench/compare.py takes it, is that of read +
//! validate + traverse); with `read`, after reading (for the peak memory of
//! the document alone); with `every` (what the table runs) it goes on to
//! write, shader graphs and flattening. `generate` writes one document, for bench/compare.py
//! and MaterialX.

#![forbid(unsafe_code)]

use mtlx::edit::flatten_all_nodes;
use mtlx::shadergraph::{renderable_elements, shader_graph};
use mtlx::synthetic::{SyntheticSpec, generate};
use mtlx::traverse::{Upstream, UpstreamOptions, roots};
use mtlx::{ReadOptions, WriteOptions, read_file, validate, write_string};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("generate") => {
            let [_, nodes, out] = args.as_slice() else { return Err(USAGE.into()) };
            let spec = SyntheticSpec::validation(nodes.parse()?);
            std::fs::write(out, generate(&spec))?;
            eprintln!("{} nodes in {} groups", spec.node_count(), spec.groups());
            Ok(())
        }
        Some("measure") => {
            let (library, file, phases) = match args.as_slice() {
                [_, library, file] => (library, file, Phases::Core),
                [_, library, file, phase] if phase == "read" => (library, file, Phases::Read),
                [_, library, file, phase] if phase == "every" => (library, file, Phases::Every),
                _ => return Err(USAGE.into()),
            };
            let m = measure(Path::new(library), Path::new(file), phases)?;
            println!("{}", m.json());
            Ok(())
        }
        _ => sweep(&args),
    }
}

const USAGE: &str = "usage: scaling [--library DIR] [--sizes N,N,...] [--json] | generate NODES OUT | measure LIBRARY FILE [read|every]";

/// How far `measure` goes.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Phases {
    /// Reading only.
    Read,
    /// Read, validate, traverse.
    Core,
    /// Those, then write, shader graphs, flatten.
    Every,
}

fn sweep(args: &[String]) -> Result<()> {
    let mut library: Option<PathBuf> = None;
    let mut sizes = vec![1_000usize, 10_000, 100_000, 1_000_000];
    let mut json = false;
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--library" => library = Some(it.next().ok_or(USAGE)?.into()),
            "--sizes" => {
                sizes = it.next().ok_or(USAGE)?.split(',').map(str::parse).collect::<std::result::Result<_, _>>()?
            }
            "--json" => json = true,
            _ => return Err(USAGE.into()),
        }
    }
    let library = match library {
        Some(dir) => dir,
        None => {
            mtlx::library::default_library_dirs().into_iter().next().ok_or("no data library found: --library DIR")?
        }
    };
    let exe = std::env::current_exe()?;
    let dir = std::env::temp_dir();
    if !json {
        println!(
            "{:>9} {:>10} {:>9} {:>9} {:>9} {:>9} {:>9} {:>10} {:>9} {:>9} {:>11} {:>9}",
            "nodes",
            "elements",
            "read",
            "validate",
            "traverse",
            "total",
            "ns/elem",
            "peak MB",
            "B/elem",
            "write",
            "shadergraph",
            "flatten"
        );
    }
    for &n in &sizes {
        let file = dir.join(format!("mtlx-scaling-{}-{n}.mtlx", std::process::id()));
        std::fs::write(&file, generate(&SyntheticSpec::validation(n)))?;
        let out = Command::new(&exe).arg("measure").arg(&library).arg(&file).arg("every").output();
        std::fs::remove_file(&file).ok();
        let out = out?;
        if !out.status.success() {
            return Err(format!("measuring {n} nodes failed: {}", String::from_utf8_lossy(&out.stderr)).into());
        }
        let line = String::from_utf8(out.stdout)?;
        if json {
            print!("{line}");
            continue;
        }
        let m: serde_json::Value = serde_json::from_str(&line)?;
        let f = |k: &str| m[k].as_f64().unwrap_or(f64::NAN);
        let total = f("read_cpu") + f("validate_cpu") + f("traverse_cpu");
        println!(
            "{:>9} {:>10} {:>7.1}ms {:>7.1}ms {:>7.1}ms {:>7.1}ms {:>9.0} {:>10.1} {:>9.0} {:>7.1}ms {:>9.1}ms {:>7.1}ms  (wall {:.1}ms)",
            f("nodes"),
            f("elements"),
            f("read_cpu") * 1e3,
            f("validate_cpu") * 1e3,
            f("traverse_cpu") * 1e3,
            total * 1e3,
            total * 1e9 / f("elements"),
            f("peak") / 1e6,
            f("peak") / f("elements"),
            f("write_cpu") * 1e3,
            f("shadergraph_cpu") * 1e3,
            f("flatten_cpu") * 1e3,
            (f("read") + f("validate") + f("traverse")) * 1e3,
        );
    }
    Ok(())
}

struct Measurement {
    nodes: usize,
    elements: usize,
    bytes: u64,
    diagnostics: usize,
    edges: usize,
    /// (wall, cpu) seconds of each phase.
    read: (f64, f64),
    validate: (f64, f64),
    traverse: (f64, f64),
    write: (f64, f64),
    shadergraph: (f64, f64),
    flatten: (f64, f64),
    /// Shader graphs built, and node instances flattened.
    graphs: usize,
    flattened: usize,
    read_peak: u64,
    /// After read, validate and traverse.
    peak: u64,
    /// After every phase that ran.
    every_peak: u64,
}

impl Measurement {
    fn json(&self) -> String {
        serde_json::json!({
            "nodes": self.nodes,
            "elements": self.elements,
            "bytes": self.bytes,
            "diagnostics": self.diagnostics,
            "upstream_edges": self.edges,
            "read": self.read.0,
            "validate": self.validate.0,
            "traverse": self.traverse.0,
            "read_cpu": self.read.1,
            "validate_cpu": self.validate.1,
            "traverse_cpu": self.traverse.1,
            "write": self.write.0,
            "shadergraph": self.shadergraph.0,
            "flatten": self.flatten.0,
            "write_cpu": self.write.1,
            "shadergraph_cpu": self.shadergraph.1,
            "flatten_cpu": self.flatten.1,
            "shader_graphs": self.graphs,
            "flattened": self.flattened,
            "read_peak": self.read_peak,
            "peak": self.peak,
            "every_peak": self.every_peak,
        })
        .to_string()
    }
}

fn measure(library: &Path, file: &Path, phases: Phases) -> Result<Measurement> {
    let library = mtlx::library::load_shared(&[library.to_path_buf()])?;
    let bytes = std::fs::metadata(file)?.len();
    let baseline = status_kib("VmRSS:").ok_or("no /proc/self/status")?;
    // Start the high-water mark afresh (Linux: writing 5 to clear_refs); if
    // that is refused, the mark so far is at most the libraries' loading.
    std::fs::write("/proc/self/clear_refs", "5").ok();

    let clock = Clock::start();
    let mut doc = read_file(file, &ReadOptions::default())?;
    // The name index, which the first look-up would build, counts as
    // reading, as MaterialX fills its child maps while it reads.
    doc.index_names();
    let read = clock.elapsed();
    let read_peak = status_kib("VmHWM:").unwrap_or(0).saturating_sub(baseline) * 1024;
    doc.set_library(Some(library));
    if phases == Phases::Read {
        return Ok(Measurement {
            nodes: 0,
            elements: doc.element_count(),
            bytes,
            diagnostics: 0,
            edges: 0,
            read,
            validate: (0.0, 0.0),
            traverse: (0.0, 0.0),
            write: (0.0, 0.0),
            shadergraph: (0.0, 0.0),
            flatten: (0.0, 0.0),
            graphs: 0,
            flattened: 0,
            read_peak,
            peak: read_peak,
            every_peak: read_peak,
        });
    }

    let clock = Clock::start();
    let diagnostics = validate(&doc).len();
    let validate = clock.elapsed();

    let clock = Clock::start();
    let roots = roots(&doc);
    let mut edges = 0;
    if let Some(&first) = roots.first() {
        let mut walk = Upstream::new(&doc, first, UpstreamOptions::default());
        for &root in &roots {
            walk.restart(root);
            edges += walk.by_ref().filter(std::result::Result::is_ok).count();
        }
    }
    let traverse = clock.elapsed();
    let peak = status_kib("VmHWM:").unwrap_or(0).saturating_sub(baseline) * 1024;
    let nodes = doc.nodes().count();
    let elements = doc.element_count();
    let mut m = Measurement {
        nodes,
        elements,
        bytes,
        diagnostics,
        edges,
        read,
        validate,
        traverse,
        write: (0.0, 0.0),
        shadergraph: (0.0, 0.0),
        flatten: (0.0, 0.0),
        graphs: 0,
        flattened: 0,
        read_peak,
        peak,
        every_peak: peak,
    };
    if phases == Phases::Core {
        return Ok(m);
    }

    let clock = Clock::start();
    std::hint::black_box(write_string(&doc, &WriteOptions::default()));
    m.write = clock.elapsed();

    let clock = Clock::start();
    m.graphs = renderable_elements(&doc).into_iter().filter(|&e| shader_graph(&doc, e).is_ok()).count();
    m.shadergraph = clock.elapsed();

    let clock = Clock::start();
    m.flattened = flatten_all_nodes(&mut doc)?.nodes_flattened;
    m.flatten = clock.elapsed();
    m.every_peak = status_kib("VmHWM:").unwrap_or(0).saturating_sub(baseline) * 1024;
    Ok(m)
}

/// A clock of both wall time and this thread's CPU time (Linux's
/// `/proc/thread-self/schedstat`, in nanoseconds): on a shared machine the
/// CPU time is the steadier measure.
struct Clock {
    wall: Instant,
    cpu: Option<u64>,
}

impl Clock {
    fn start() -> Clock {
        Clock { wall: Instant::now(), cpu: cpu_ns() }
    }

    /// (wall, cpu) seconds since the start; CPU time is wall time where the
    /// system does not tell it.
    fn elapsed(&self) -> (f64, f64) {
        let wall = self.wall.elapsed().as_secs_f64();
        let cpu = match (self.cpu, cpu_ns()) {
            (Some(a), Some(b)) => b.saturating_sub(a) as f64 * 1e-9,
            _ => wall,
        };
        (wall, cpu)
    }
}

fn cpu_ns() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat").ok()?.split_whitespace().next()?.parse().ok()
}

/// A `kB` field of `/proc/self/status`.
fn status_kib(field: &str) -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(field))?;
    line[field.len()..].trim().trim_end_matches("kB").trim().parse().ok()
}
