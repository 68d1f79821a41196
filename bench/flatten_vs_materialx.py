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


def chained_document(nodes, graphs, seed=7):
    """NODES nodes spread over GRAPHS compound nodegraphs, each fed by the
    one before it through its interface and feeding the next; inside each, a
    web of multiply, add, mix and contrast nodes (a quarter contrast, which
    is implemented by a nodegraph), each reading the node before it and one
    chosen at random; the last graph feeds a standard_surface material.
    Flattening has an instance to expand in every fourth node, at every
    nesting level MaterialX walks (the document and each compound graph)."""
    import random
    rng = random.Random(seed)
    per = max(4, nodes // graphs)
    lines = ['<?xml version="1.0"?>', '<materialx version="1.39">']
    for g in range(graphs):
        feed = f'nodegraph="ng{g - 1}" output="out"' if g else 'value="0.5, 0.5, 0.5"'
        lines.append(f'  <nodegraph name="ng{g}">')
        lines.append(f'    <input name="inp" type="color3" {feed} />')
        for i in range(per):
            category = rng.choice(["multiply", "add", "mix", "contrast"])
            def source(name):
                return f'nodename="{name}"' if name else 'interfacename="inp"'
            before = f"n{i - 1}" if i else None
            other = f"n{rng.randrange(i)}" if i else None
            if category == "mix":
                ports = (f'<input name="fg" type="color3" {source(before)} />'
                         f'<input name="bg" type="color3" {source(other)} />'
                         f'<input name="mix" type="float" value="0.3" />')
            elif category == "contrast":
                ports = (f'<input name="in" type="color3" {source(before)} />'
                         f'<input name="amount" type="color3" value="1.2, 1.2, 1.2" />')
            else:
                second = source(other) if rng.random() < 0.7 else 'value="0.9, 0.8, 0.7"'
                ports = (f'<input name="in1" type="color3" {source(before)} />'
                         f'<input name="in2" type="color3" {second} />')
            lines.append(f'    <{category} name="n{i}" type="color3">{ports}</{category}>')
        lines.append(f'    <output name="out" type="color3" nodename="n{per - 1}" />')
        lines.append('  </nodegraph>')
    lines.append('  <standard_surface name="surface" type="surfaceshader">')
    lines.append(f'    <input name="base_color" type="color3" nodegraph="ng{graphs - 1}" output="out" />')
    lines.append('  </standard_surface>')
    lines.append('  <surfacematerial name="material" type="material">')
    lines.append('    <input name="surfaceshader" type="surfaceshader" nodename="surface" />')
    lines.append('  </surfacematerial>')
    lines.append('</materialx>')
    return "\n".join(lines) + "\n"


def materialx_whole(path):
    """MaterialX as `mtlx flatten` works, as a whole: load the libraries,
    read, flatten the document and every compound nodegraph, write the
    result to a string. Seconds."""
    t0 = time.perf_counter()
    doc = materialx_read(path)
    doc.flattenSubgraphs()
    # The document's own children: with the library attached,
    # getNodeGraphs() lists the library's graphs too.
    for graph in doc.getChildren():
        if graph.isA(mx.NodeGraph) and not graph.hasNodeDefString():
            graph.flattenSubgraphs()
    mx.writeToXmlString(doc)
    return time.perf_counter() - t0


def ours_whole(exe, path, out):
    """`mtlx flatten FILE -o OUT` as a whole process. Seconds."""
    t0 = time.perf_counter()
    subprocess.run([exe, "flatten", path, "-o", out], check=True, capture_output=True)
    return time.perf_counter() - t0


def materialx_read(path):
    """The standard libraries loaded, the document read against them."""
    lib = mx.createDocument()
    mx.loadLibraries(mx.getDefaultDataLibraryFolders(), mx.getDefaultDataSearchPath(), lib)
    doc = mx.createDocument()
    mx.readFromXmlFile(doc, path)
    doc.setDataLibrary(lib)
    return doc


def materialx(path, out):
    t0 = time.perf_counter()
    doc = materialx_read(path)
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
