#!/usr/bin/env python3
"""Validation speed, mtlx against MaterialX 1.39.5, on the same files in one run.

For each document, both sides read it against the standard libraries first
(not timed), then validate it REPEATS times; the best time counts. MaterialX's
side is `Document.validate()` through its Python bindings (the work is in
C++; the call overhead is one call per run). mtlx's side is
`mtlx::validate` in the `validate_timing` example, built in release mode.
Both reuse their document's definition indexes across runs (MaterialX's
document cache, mtlx's derived tables).

Two workloads: every corpus document (times summed), and a synthetic
document of 50 000 nodes written by this script (compound nodegraphs of
chains fed through interface inputs; every node has a standard definition),
which MaterialX validates once (a run takes it tens of seconds).

Usage:  python3 bench/validate_vs_materialx.py [--corpus DIR] [--repeats N] [--nodes N]
Needs:  python3 -m pip install materialx==1.39.5
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

try:
    import MaterialX as mx
except ImportError:
    sys.exit("MaterialX's Python package is missing: python3 -m pip install materialx==1.39.5")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def synthetic_document(nodes, per_graph=100):
    """The same shape as crates/mtlx/benches/support/synthetic.rs."""
    graphs = max(nodes // (per_graph + 1), 1)
    out = ['<?xml version="1.0"?>\n<materialx version="1.39">\n']
    for g in range(graphs):
        out.append(f'  <nodegraph name="graph{g}">\n')
        out.append('    <input name="scale" type="float" value="0.5" />\n')
        out.append('    <input name="file" type="filename" uniform="true" value="texture.png" />\n')
        out.append('    <dot name="file_dot" type="filename">\n      <input name="in" type="filename" interfacename="file" />\n    </dot>\n')
        out.append('    <image name="img" type="float">\n      <input name="file" type="filename" nodename="file_dot" />\n    </image>\n')
        for n in range(per_graph - 2):
            upstream = "img" if n == 0 else f"n{n - 1}"
            out.append(f'    <multiply name="n{n}" type="float">\n')
            out.append(f'      <input name="in1" type="float" nodename="{upstream}" />\n')
            out.append('      <input name="in2" type="float" interfacename="scale" />\n    </multiply>\n')
        out.append(f'    <output name="out" type="float" nodename="n{per_graph - 3}" />\n  </nodegraph>\n')
        out.append(f'  <add name="sum{g}" type="float">\n')
        out.append(f'    <input name="in1" type="float" nodegraph="graph{g}" output="out" />\n')
        if g > 0:
            out.append(f'    <input name="in2" type="float" nodename="sum{g - 1}" />\n')
        out.append('  </add>\n')
    out.append(f'  <output name="result" type="float" nodename="sum{graphs - 1}" />\n</materialx>\n')
    return "".join(out)


def materialx_times(library_dir, files, repeats):
    library = mx.createDocument()
    mx.loadLibraries([os.path.basename(library_dir)], mx.FileSearchPath(os.path.dirname(library_dir)), library)
    if not library.getNodeDefs():
        mx.loadLibraries(mx.getDefaultDataLibraryFolders(), mx.getDefaultDataSearchPath(), library)
    results = {}
    for path in files:
        doc = mx.createDocument()
        mx.readFromXmlFile(doc, path)
        doc.setDataLibrary(library)
        best = float("inf")
        ok = True
        for _ in range(repeats):
            start = time.perf_counter()
            ok, _ = doc.validate()
            best = min(best, time.perf_counter() - start)
        results[path] = {"seconds": best, "ok": ok}
    return results


def mtlx_times(library_dir, files, repeats):
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "mtlx", "--example", "validate_timing"], cwd=ROOT, check=True)
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    exe = os.path.join(target, "release", "examples", "validate_timing")
    out = subprocess.run([exe, library_dir, str(repeats), *files], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--corpus", default=os.environ.get("MTLX_CORPUS", os.path.join(ROOT, "..", "shared", "corpus")))
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--nodes", type=int, default=50_000)
    args = parser.parse_args()

    base = os.path.join(args.corpus, "materialx-1.39.5")
    library_dir = os.path.join(base, "libraries")
    corpus = sorted(
        os.path.join(d, f) for d, _, fs in os.walk(os.path.join(base, "resources")) for f in fs if f.endswith(".mtlx")
    )
    with tempfile.TemporaryDirectory() as tmp:
        big = os.path.join(tmp, f"synthetic_{args.nodes}.mtlx")
        with open(big, "w") as f:
            f.write(synthetic_document(args.nodes))
        files = corpus + [big]
        ours = mtlx_times(library_dir, files, args.repeats)
        theirs = materialx_times(library_dir, corpus, args.repeats)
        # One MaterialX run of the large document takes tens of seconds.
        theirs.update(materialx_times(library_dir, [big], 1))

    def total(results, paths):
        return sum(results[p]["seconds"] for p in paths)

    corpus_mx, corpus_ours = total(theirs, corpus), total(ours, corpus)
    big_mx, big_ours = theirs[big]["seconds"], ours[big]["seconds"]
    print(f"{'workload':<28}{'MaterialX':>14}{'mtlx':>14}{'ratio':>10}")
    print(f"{'corpus (%d documents)' % len(corpus):<28}{corpus_mx * 1e3:>12.2f}ms{corpus_ours * 1e3:>12.2f}ms{corpus_mx / corpus_ours:>9.1f}x")
    print(f"{'synthetic (%d nodes)' % args.nodes:<28}{big_mx * 1e3:>12.2f}ms{big_ours * 1e3:>12.2f}ms{big_mx / big_ours:>9.1f}x")
    disagree = [p for p in corpus if theirs[p]["ok"] != (ours[p]["errors"] == 0)]
    if disagree:
        print(f"verdicts differ on {len(disagree)} corpus documents (the stricter rules, see docs/validation.md)")
    if not theirs[big]["ok"] or ours[big]["errors"]:
        print("warning: the synthetic document is not valid on both sides")


if __name__ == "__main__":
    main()
