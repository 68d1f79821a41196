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
document of 50 000 nodes (`SyntheticSpec::validation`, written by the
`scaling` example: compound nodegraphs of chains fed through interface
inputs, a texture through a uniform filename input, a material; valid on
both sides), which MaterialX validates once. bench/compare.py runs this
with every other area.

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


def synthetic_document(nodes, path):
    """Writes the document of SyntheticSpec::validation (crates/mtlx/src/synthetic.rs)
    with about `nodes` nodes to `path`, through the `scaling` example."""
    exe = os.path.join(target_dir(), "release", "examples", "scaling")
    subprocess.run([exe, "generate", str(nodes), path], check=True, capture_output=True)


def target_dir():
    return os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))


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
    exe = os.path.join(target_dir(), "release", "examples", "validate_timing")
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
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "mtlx", "--example", "validate_timing",
                    "--example", "scaling"], cwd=ROOT, check=True)
    with tempfile.TemporaryDirectory() as tmp:
        big = os.path.join(tmp, f"synthetic_{args.nodes}.mtlx")
        synthetic_document(args.nodes, big)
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
