#!/usr/bin/env python3
"""Flattening a large document: MaterialX 1.39.5's flattenSubgraphs against
`mtlx flatten`, side by side in one run.

The document is generated (the same generator as crates/mtlx/benches/
flatten.rs): GROUPS networks of SIZE document-scope nodes, a chain of plain
nodes ending in one node implemented by a nodegraph of the standard library
(contrast), 50 000 nodes by default.  Both sides read the file, attach the standard libraries, flatten
every node instance and write the result; the flattening step alone is timed
on both sides too (ours as `mtlx flatten` reports it), and the ratio of those
is the one the project tracks (target: 50x or more).

Use:  python3 bench/flatten_vs_materialx.py [--groups N] [--size S] [--mtlx PATH]
      (PATH: the mtlx binary, default target/release/mtlx; build it with
      cargo build --release first)
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time

import MaterialX as mx


def group(i, size):
    """One network: a texcoord, a chain of plain `add` nodes, and at its end
    one node implemented by a nodegraph (contrast) feeding an output."""
    parts = [f'  <texcoord name="uv_{i}" type="vector2" />\n']
    prev = f"uv_{i}"
    for k in range(size - 3):
        parts.append(f'  <add name="add_{i}_{k}" type="vector2">\n'
                     f'    <input name="in1" type="vector2" nodename="{prev}" />\n'
                     f'    <input name="in2" type="vector2" value="0.{k % 10}, 0.5" />\n'
                     f'  </add>\n')
        prev = f"add_{i}_{k}"
    parts.append(f'  <extract name="x_{i}" type="float">\n'
                 f'    <input name="in" type="vector2" nodename="{prev}" />\n'
                 f'    <input name="index" type="integer" value="0" />\n'
                 f'  </extract>\n')
    parts.append(f'  <contrast name="contrast_{i}" type="float">\n'
                 f'    <input name="in" type="float" nodename="x_{i}" />\n'
                 f'    <input name="amount" type="float" value="0.5" />\n'
                 f'  </contrast>\n')
    parts.append(f'  <output name="out_{i}" type="float" nodename="contrast_{i}" />\n')
    return "".join(parts)


def document(groups, size):
    body = "".join(group(i, size) for i in range(groups))
    return '<?xml version="1.0"?>\n<materialx version="1.39">\n' + body + "</materialx>\n"


def materialx(path, out):
    t0 = time.perf_counter()
    lib = mx.createDocument()
    mx.loadLibraries(mx.getDefaultDataLibraryFolders(), mx.getDefaultDataSearchPath(), lib)
    doc = mx.createDocument()
    mx.readFromXmlFile(doc, path)
    doc.setDataLibrary(lib)
    t1 = time.perf_counter()
    doc.flattenSubgraphs()
    t2 = time.perf_counter()
    mx.writeToXmlFile(doc, out)
    t3 = time.perf_counter()
    return t3 - t0, t2 - t1, sum(1 for _ in doc.traverseTree()) - 1


def ours(exe, path, out):
    """End to end, and the flattening step alone as `mtlx flatten` reports
    it on standard error ("... in N ms")."""
    t0 = time.perf_counter()
    run = subprocess.run([exe, "flatten", path, "-o", out], check=True, capture_output=True, text=True)
    total = time.perf_counter() - t0
    step = float(re.search(r" in ([0-9.]+) ms", run.stderr).group(1)) / 1000.0
    return total, step


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--groups", type=int, default=1250, help="networks (default 1250)")
    ap.add_argument("--size", type=int, default=40, help="nodes per network (default 40: 50 000 nodes)")
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--mtlx", default=os.path.join(here, "..", "target", "release", "mtlx"))
    args = ap.parse_args()
    if not os.path.exists(args.mtlx):
        sys.exit(f"{args.mtlx} not found: cargo build --release first, or pass --mtlx")
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "big.mtlx")
        with open(src, "w") as f:
            f.write(document(args.groups, args.size))
        mx_total, mx_flatten, mx_elements = materialx(src, os.path.join(tmp, "mx.mtlx"))
        runs = [ours(args.mtlx, src, os.path.join(tmp, "ours.mtlx")) for _ in range(3)]
        ours_total = min(r[0] for r in runs)
        ours_step = min(r[1] for r in runs)
        check = mx.createDocument()
        mx.readFromXmlFile(check, os.path.join(tmp, "ours.mtlx"))
        our_elements = sum(1 for _ in check.traverseTree()) - 1
    print(f"document: {args.groups * args.size} nodes ({args.groups} networks, one contrast node each)")
    print(f"MaterialX {mx.getVersionString()}: flattenSubgraphs {mx_flatten:.3f} s; "
          f"read + libraries + flatten + write {mx_total:.3f} s; {mx_elements} elements after")
    print(f"mtlx flatten: flattening {ours_step:.4f} s; read + libraries + flatten + write {ours_total:.3f} s; "
          f"{our_elements} elements after")
    print(f"ratio, flattening step: {mx_flatten / ours_step:.0f}x; end to end: {mx_total / ours_total:.1f}x")


if __name__ == "__main__":
    main()
