#!/usr/bin/env python3
"""The mtlx Python package against MaterialX 1.39.5's Python package, in one
process, on the same work: what a Python user sees of each.

Set-up:  python3 -m pip install materialx==1.39.5 ./crates/mtlx-py
Use:     python3 bench/python_vs_materialx.py [--corpus DIR] [--rounds N]
                                              [--nodes 50000] [--graphs 25]
                                              [--only read,validate,traverse,flatten]

Each area is timed on both sides, paired and interleaved: every round
times MaterialX, then mtlx, so that whatever else the machine does weighs
on both alike; each side's best round counts, and the ratio is MaterialX
time / mtlx time (above 1: mtlx is faster); the median of the rounds' own
ratios is printed beside it. Both sides read against the corpus's standard
libraries, loaded once beforehand (not timed).

Each timed call is the work alone, as timeit times it: Python's garbage
collector is off while the clock runs; what the call returns is released
after the clock stops; and between calls (not timed) the garbage is
collected and glibc's malloc is made to finish what it defers from frees
(it consolidates freed small blocks at a later large allocation), so that
neither side's clock runs while the other side's documents are tidied
away. Documents read beforehand have their name index built, as
MaterialX builds its child maps while it reads (docs/performance.md:
the index counts as reading).

Areas, on the corpus (every .mtlx document of its resources) and on one
large document (NODES nodes in GRAPHS chained compound nodegraphs, a
quarter of them contrast, which a nodegraph implements: the document of
bench/flatten_vs_materialx.py's whole-process row):
  read       readFromXmlFile + setDataLibrary / mtlx.read
  validate   read and validate / mtlx.read + Document.validate
  traverse   upstream from every material node, each edge's three elements
             taken (traverseGraph / Document.upstream, a list of path
             tuples), documents read beforehand; edge counts must agree
  flatten    flattenSubgraphs of the document and of each compound
             nodegraph / Document.flatten, on documents read beforehand
"""
import argparse
import gc
import os
import statistics
import sys
import tempfile
import time

try:
    import MaterialX as mx
except ImportError:
    sys.exit("MaterialX's Python package is missing: python3 -m pip install materialx==1.39.5")
import mtlx

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGETS = {"read": 5, "validate": 10, "traverse": 10, "flatten": 30}


def settle():
    """Collects Python's garbage, and has glibc's malloc consolidate the
    small blocks freed so far: it does that at the next large allocation,
    for at most 10 000 blocks each, so the first side to allocate after the
    other freed a corpus of documents would pay for it on its clock. (One
    block of 64 KiB, allocated and freed again and again, so as not to
    sweep the caches either.)"""
    gc.collect()
    for _ in range(64):
        bytearray(1 << 16)


def timed(prepare, run):
    """Seconds `run(prepare())` takes: the work alone (see the module's notes)."""
    arg = prepare()
    settle()
    gc.disable()
    try:
        start = time.perf_counter()
        result = run(arg)
        elapsed = time.perf_counter() - start
    finally:
        gc.enable()
    del result, arg
    settle()
    return elapsed


def paired(rounds, theirs, ours):
    """Best time of each side over `rounds` interleaved rounds, and the
    median of the rounds' own ratios (MaterialX / mtlx). Each side is a pair
    of callables: `prepare()` (not timed) returns what `run` takes."""
    best = [float("inf"), float("inf")]
    ratios = []
    for _ in range(rounds):
        round_times = [timed(*side) for side in (theirs, ours)]
        best = [min(b, t) for b, t in zip(best, round_times)]
        ratios.append(round_times[0] / round_times[1] if round_times[1] > 0 else float("inf"))
    return best[0], best[1], statistics.median(ratios)


def materialx_library(folder):
    library = mx.createDocument()
    mx.loadLibraries([os.path.basename(folder)], mx.FileSearchPath(os.path.dirname(folder)), library)
    return library


def mx_read(path, library):
    doc = mx.createDocument()
    mx.readFromXmlFile(doc, path)
    doc.setDataLibrary(library)
    return doc


def mx_materials(doc):
    return [n for n in doc.getNodes() if n.getType() == "material"]


def mx_edges(doc):
    count = 0
    for material in mx_materials(doc):
        for edge in material.traverseGraph():
            edge.getUpstreamElement(), edge.getConnectingElement(), edge.getDownstreamElement()
            count += 1
    return count


def mtlx_edges(doc):
    return sum(len(doc.upstream(m)) for m in doc.materials())


def mtlx_read_indexed(path, libs):
    """A document read, with its name index built (any look-up by name does it)."""
    doc = mtlx.read(path, library=libs)
    doc.get("name index")
    return doc


def mx_flatten(doc):
    doc.flattenSubgraphs()
    for graph in doc.getNodeGraphs():
        if not graph.hasNodeDefString():
            graph.flattenSubgraphs()


def measure(name, files, rounds, mx_lib, libs, areas):
    """The `areas` over `files`; a list of (area, workload, MaterialX s,
    mtlx s, median ratio)."""
    rows = []
    if "read" in areas:
        t = paired(rounds, (lambda: None, lambda _: [mx_read(f, mx_lib) for f in files]),
                   (lambda: None, lambda _: [mtlx.read(f, library=libs) for f in files]))
        rows.append(("read", name, *t))
    if "validate" in areas:
        t = paired(rounds, (lambda: None, lambda _: [mx_read(f, mx_lib).validate() for f in files]),
                   (lambda: None, lambda _: [mtlx.read(f, library=libs).validate() for f in files]))
        rows.append(("validate", name, *t))
    if "traverse" in areas:
        theirs = [mx_read(f, mx_lib) for f in files]
        ours = [mtlx_read_indexed(f, libs) for f in files]
        counts = (sum(mx_edges(d) for d in theirs), sum(mtlx_edges(d) for d in ours))
        if counts[0] != counts[1]:
            print(f"note: {name}: MaterialX walks {counts[0]} edges, mtlx {counts[1]}", file=sys.stderr)
        t = paired(rounds, (lambda: theirs, lambda docs: [mx_edges(d) for d in docs]),
                   (lambda: ours, lambda docs: [mtlx_edges(d) for d in docs]))
        rows.append(("traverse", f"{name}, {counts[1]} edges", *t))
        del theirs, ours
    if "flatten" in areas:
        t = paired(rounds,
                   (lambda: [mx_read(f, mx_lib) for f in files], lambda docs: [mx_flatten(d) for d in docs]),
                   (lambda: [mtlx_read_indexed(f, libs) for f in files], lambda docs: [d.flatten() for d in docs]))
        rows.append(("flatten", name, *t))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--corpus", default=os.environ.get("MTLX_CORPUS", os.path.join(ROOT, "..", "shared", "corpus")))
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--nodes", type=int, default=50000)
    ap.add_argument("--graphs", type=int, default=25)
    ap.add_argument("--only", default=",".join(TARGETS), help="areas to time, comma-separated (default: all)")
    args = ap.parse_args()
    areas = set(args.only.split(","))
    if not areas <= set(TARGETS):
        sys.exit(f"unknown areas: {', '.join(sorted(areas - set(TARGETS)))} (known: {', '.join(TARGETS)})")

    base = os.path.join(args.corpus, "materialx-1.39.5")
    library = os.path.join(base, "libraries")
    files = sorted(os.path.join(d, f) for d, _, fs in os.walk(os.path.join(base, "resources"))
                   for f in fs if f.endswith(".mtlx"))
    if not files:
        sys.exit(f"no corpus at {args.corpus} (--corpus or MTLX_CORPUS)")
    mx_lib = materialx_library(library)
    libs = [library]
    mtlx.read(files[0], library=libs)  # loads the library once, as MaterialX's is

    rows = measure(f"corpus ({len(files)} documents)", files, args.rounds, mx_lib, libs, areas)
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from flatten_vs_materialx import chained_document
    with tempfile.TemporaryDirectory() as tmp:
        big = os.path.join(tmp, "chained.mtlx")
        with open(big, "w") as out:
            out.write(chained_document(args.nodes, args.graphs))
        workload = f"{args.nodes} nodes, {args.graphs} chained nodegraphs"
        rows += measure(workload, [big], max(1, args.rounds // 2), mx_lib, libs, areas)

    print(f"MaterialX {mx.getVersionString()} and mtlx, best of {args.rounds} paired rounds "
          f"(large document: {max(1, args.rounds // 2)})")
    print(f"{'area':<10}{'workload':<48}{'MaterialX':>12}{'mtlx':>12}{'ratio':>9}{'median':>9}  target")
    missed = 0
    for area, workload, theirs, ours, median in rows:
        ratio = theirs / ours if ours > 0 else float("inf")
        verdict = "met" if ratio >= TARGETS[area] else "MISSED"
        missed += verdict == "MISSED"
        print(f"{area:<10}{workload:<48}{theirs * 1e3:>10.1f}ms{ours * 1e3:>10.2f}ms{ratio:>8.1f}x{median:>8.1f}x  "
              f">= {TARGETS[area]}x {verdict}")
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
