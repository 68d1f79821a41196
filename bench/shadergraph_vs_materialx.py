#!/usr/bin/env python3
"""Shader-generation graphs, mtlx against MaterialX 1.39.5's GLSL shader
generation, over every renderable element of the corpus, in one run.

Set-up:  python3 -m pip install materialx==1.39.5
Use:     python3 bench/shadergraph_vs_materialx.py [--corpus DIR] [--target DIR] [--rounds N] [--no-build]

Both sides work in-process, the libraries loaded once outside the timing;
one pass reads every corpus document, attaches the libraries and builds
the shader of each renderable element:
  MaterialX   readFromXmlFile, setDataLibrary, then
              GlslShaderGenerator.generate(name, element, context) for each
              of findRenderableElements(doc). This builds its ShaderGraph
              and then emits GLSL, which mtlx does not do (MaterialX's
              Python bindings offer no way to build the graph alone), so the
              ratio flatters mtlx by the cost of emission.
  mtlx        the `shadergraph_timing` example: read_bytes from memory,
              set_library, then shadergraph::shader_graph for each of
              shadergraph::renderable_elements(doc).
Rounds are interleaved (MaterialX, then mtlx); each side's best counts.
Ratios are MaterialX time / mtlx time.
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import time

import MaterialX as mx
import MaterialX.PyMaterialXGenShader as gs
import MaterialX.PyMaterialXGenGlsl as gl

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def materialx_pass(paths, lib, gen, search):
    """One pass over `paths`: seconds taken, shaders generated."""
    count = 0
    t = time.perf_counter()
    for path in paths:
        doc = mx.createDocument()
        mx.readFromXmlFile(doc, path)
        doc.setDataLibrary(lib)
        ctx = gs.GenContext(gen)
        ctx.registerSourceCodeSearchPath(search)
        for el in gs.findRenderableElements(doc):
            try:
                gen.generate(el.getName(), el, ctx)
                count += 1
            except Exception:
                pass
    return time.perf_counter() - t, count


def mtlx_pass(exe, library, paths, repeats=3):
    """The example's best of `repeats` passes: seconds, graphs built, refusals."""
    out = subprocess.run([exe, library, str(repeats), *paths], check=True, capture_output=True, text=True)
    result = json.loads(out.stdout)
    return result["seconds"], result["graphs"], result["refused"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--corpus", default=os.environ.get("MTLX_CORPUS", os.path.join(ROOT, "..", "shared", "corpus")))
    ap.add_argument("--target", default=os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")))
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--no-build", action="store_true")
    args = ap.parse_args()
    if not args.no_build:
        env = {**os.environ, "CARGO_TARGET_DIR": args.target}
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "mtlx", "--example", "shadergraph_timing"],
                       cwd=ROOT, check=True, env=env)
    exe = os.path.join(args.target, "release", "examples", "shadergraph_timing")
    if not os.path.exists(exe):
        sys.exit(f"missing {exe}: cargo build --release -p mtlx --example shadergraph_timing")
    base = os.path.join(args.corpus, "materialx-1.39.5")
    library = os.path.join(base, "libraries")
    docs = sorted(glob.glob(os.path.join(base, "resources", "**", "*.mtlx"), recursive=True))
    if not docs:
        sys.exit(f"no corpus documents under {base}")

    # MaterialX reads its libraries from its own package: the GLSL sources
    # its generator needs sit beside the .mtlx files there (the same 1.39.5
    # definitions as the corpus's libraries, which mtlx reads).
    search = mx.getDefaultDataSearchPath()
    lib = mx.createDocument()
    mx.loadLibraries(mx.getDefaultDataLibraryFolders(), search, lib)
    gen = gl.GlslShaderGenerator.create()

    theirs = ours = float("inf")
    for _ in range(args.rounds):
        t, shaders = materialx_pass(docs, lib, gen, search)
        theirs = min(theirs, t)
        t, graphs, refused = mtlx_pass(exe, library, docs)
        ours = min(ours, t)
    print(f"MaterialX {mx.getVersionString()}: {len(docs)} documents, {shaders} shaders generated; "
          f"mtlx: {graphs} shader graphs, {refused} refused")
    print(f"{'':28}{'MaterialX':>12}{'mtlx':>12}{'ratio':>8}")
    print(f"{'read + every element':28}{theirs:>11.3f}s{ours:>11.3f}s{theirs / ours:>7.1f}x")
    print(f"{'per shader':28}{theirs / max(shaders, 1) * 1e6:>10.0f}us{ours / max(graphs, 1) * 1e6:>10.0f}us")


if __name__ == "__main__":
    main()
