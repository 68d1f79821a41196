#!/usr/bin/env python3
"""Traversal, mtlx against MaterialX 1.39.5, on the same synthetic document
in one run.

Set-up:  python3 -m pip install materialx==1.39.5
         cargo build --release -p mtlx-cli --example traverse_bench -p mtlx
Use:     python3 bench/traverse_vs_materialx.py [--nodes 100000] [--target DIR]

The document (crates/mtlx/src/synthetic.rs: chains of 50 nodes with a hub
read by 20 more, a compound nodegraph per group, functional `contrast`
nodes, a shader and a material per group; no nested graphs, which
MaterialX does not traverse) is walked by both sides:
  upstream    traverseGraph from every root (compound nodegraph outputs and
              materials), every edge visited; the edge counts must agree
  ports       the downstream ports of every node (Node.getDownstreamPorts).
              MaterialX's call costs time proportional to the document, so
              over every node of a large document it would run for many
              minutes: it is timed on an evenly spaced sample of nodes
              (--sample) and scaled to all of them, marked "est."
  end to end  the whole run, reading included: MaterialX reading and
              walking every root in Python, against `mtlx traverse FILE
              --all-roots --format json` (process start, library loading and
              JSON output included)
In-process times compare like with like (no reading on either side). Ratios
are MaterialX time / mtlx time.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import MaterialX as mx

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def materialx_roots(doc):
    """The roots mtlx's `traverse::roots` walks from, in its order: the
    document's own outputs, the outputs of its own compound nodegraphs, its
    material nodes.

    The document's own children, not `doc.getNodeGraphs()`: once a data
    library is attached (`setDataLibrary`), that also lists the library's
    nodegraphs. A nodegraph is compound unless it has a `nodedef` or an
    `<implementation nodegraph=...>` of the document names it (functional,
    as the project's rules define it: the library's
    NG_standard_surface_surfaceshader_100 has no `nodedef` and is bound by
    implementations only). Implementations are gathered once rather than
    asked per graph through `getNodeDef()`, which scans every
    implementation, the library's too, on each call.
    """
    own = doc.getChildren()
    implemented = {e.getNodeGraph() for e in own if e.isA(mx.Implementation) and e.getNodeGraph()}
    out = [e for e in own if e.isA(mx.Output)]
    for ng in own:
        if ng.isA(mx.NodeGraph) and not ng.hasNodeDefString() and ng.getName() not in implemented:
            out.extend(ng.getOutputs())
    out.extend(e for e in own if e.isA(mx.Node) and e.getType() == "material")
    return out


def time_materialx(path, sample):
    t = time.perf_counter()
    doc = mx.createDocument()
    mx.readFromXmlFile(doc, path)
    read = time.perf_counter() - t

    roots = materialx_roots(doc)
    t = time.perf_counter()
    edges = 0
    for r in roots:
        for _ in r.traverseGraph():
            edges += 1
    upstream = time.perf_counter() - t

    nodes = [e for e in doc.traverseTree() if e.isA(mx.Node)]
    step = max(1, len(nodes) // sample) if sample else 1
    chosen = nodes[::step]
    t = time.perf_counter()
    ports = 0
    for n in chosen:
        ports += len(n.getDownstreamPorts())
    scale = len(nodes) / len(chosen) if chosen else 1.0
    ports_time = (time.perf_counter() - t) * scale
    return {"read": read, "roots": len(roots), "upstream": upstream, "upstream_edges": edges,
            "nodes": len(nodes), "ports": ports_time, "port_count": ports, "port_scale": scale,
            "sampled": len(chosen)}


def end_to_end_materialx(path):
    t = time.perf_counter()
    doc = mx.createDocument()
    mx.readFromXmlFile(doc, path)
    result = []
    for r in materialx_roots(doc):
        result.append([[e.getUpstreamElement().getNamePath(),
                        e.getConnectingElement().getNamePath() if e.getConnectingElement() else None,
                        e.getDownstreamElement().getNamePath()] for e in r.traverseGraph()])
    json.dumps(result)
    return time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nodes", type=int, default=100000)
    ap.add_argument("--target", default=os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")))
    ap.add_argument("--sample", type=int, default=1000,
                    help="nodes whose MaterialX downstream ports are timed (0: all)")
    ap.add_argument("--library", help="data-library folder for `mtlx traverse` (default: its own discovery)")
    args = ap.parse_args()
    release = os.path.join(args.target, "release")
    helper = os.path.join(release, "examples", "traverse_bench")
    cli = os.path.join(release, "mtlx")
    for exe in (helper, cli):
        if not os.path.exists(exe):
            sys.exit(f"missing {exe}: cargo build --release -p mtlx-cli -p mtlx --example traverse_bench")

    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "synthetic.mtlx")
        subprocess.run([helper, "generate", str(args.nodes), path], check=True)
        print(f"MaterialX {mx.getVersionString()}; document: {os.path.getsize(path) / 1e6:.1f} MB")

        theirs = time_materialx(path, args.sample)
        ours = json.loads(subprocess.run([helper, "time", path], check=True, capture_output=True, text=True).stdout)
        if (theirs["upstream_edges"], theirs["roots"]) != (ours["upstream_edges"], ours["roots"]):
            sys.exit(f"the walks differ: MaterialX {theirs['roots']} roots, {theirs['upstream_edges']} edges; "
                     f"mtlx {ours['roots']} roots, {ours['upstream_edges']} edges")
        if theirs["sampled"] == theirs["nodes"] and ours["port_count"] < theirs["port_count"]:
            sys.exit(f"mtlx finds fewer downstream ports ({ours['port_count']} < {theirs['port_count']})")

        mx_e2e = end_to_end_materialx(path)
        command = [cli, "traverse", path, "--all-roots", "--format", "json"]
        if args.library:
            command += ["--library", args.library]
        t = time.perf_counter()
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        cli_e2e = time.perf_counter() - t

    sampled = theirs["sampled"] < theirs["nodes"]
    where = f" on {theirs['sampled']} sampled nodes" if sampled else ""
    print(f"{theirs['nodes']} nodes, {theirs['roots']} roots, {theirs['upstream_edges']} upstream edges; "
          f"downstream ports: MaterialX {theirs['port_count']}{where}, mtlx {ours['port_count']} on all")
    rows = [
        ("read (for reference)", theirs["read"], ours["read"]),
        ("upstream, every root", theirs["upstream"], ours["upstream"]),
        ("downstream ports, every node" + (" (est.)" if sampled else ""), theirs["ports"], ours["ports"]),
        ("end to end: read + every root + JSON", mx_e2e, cli_e2e),
    ]
    print(f"{'':40} {'MaterialX':>11} {'mtlx':>11} {'ratio':>8}")
    for name, a, b in rows:
        print(f"{name:40} {a * 1e3:9.1f}ms {b * 1e3:9.1f}ms {a / b:7.1f}x")
    print(f"mtlx only: transitive downstream from every node: {ours['downstream'] * 1e3:.1f}ms "
          f"for {ours['downstream_edges']} edges")


if __name__ == "__main__":
    main()
