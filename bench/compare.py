#!/usr/bin/env python3
"""mtlx against MaterialX 1.39.5, every area side by side in one run.

Set-up:  python3 -m pip install materialx==1.39.5
Use:     python3 bench/compare.py [--corpus DIR] [--rounds N] [--only AREA,...]
                                   [--nodes 50000] [--memory-nodes 100000] [--no-build]

Every area is timed on both sides on the same work, paired and
interleaved: each round times MaterialX, then mtlx, so that whatever else
the machine is doing weighs on both alike. Each side's best round counts,
and the ratio printed is MaterialX time / mtlx time (above 1: mtlx is
faster). MaterialX runs in this process through its Python bindings (the
work is in C++; one Python call per document and pass); mtlx runs in the
release-built example binaries of crates/mtlx/examples, which time their
own work in-process, so neither side pays for process start.

Areas:
  read        every .mtlx file of the corpus, libraries included, read from
              disk (MaterialX readFromXmlFile) / from memory (mtlx); then a
              --memory-nodes synthetic document read from disk on both
              sides, mtlx's name index included
  validate    every corpus document, read against the standard libraries
              first (not timed); then a synthetic document of --nodes nodes
              (SyntheticSpec::validation, valid on both sides), which
              MaterialX validates once
  traverse    upstream from every root of a 100 000-node synthetic document
              (traverseGraph / mtlx::traverse::Upstream), edge counts checked
  write       every corpus document written to a string
  flatten     bench/flatten_vs_materialx.py's document, when that script and
              `mtlx flatten` exist; and the whole process (libraries, read,
              flatten the document and each compound nodegraph, write) on
              50 000 nodes in 25 chained compound nodegraphs
  shadergraph every renderable element of every corpus document, read and
              built in-process (bench/shadergraph_vs_materialx.py: MaterialX
              generates GLSL, which includes building its shader graph)
  memory      peak resident memory per element of a --memory-nodes document
              read (and, on both sides, validated and traversed), each side
              in a child process whose peak comes from getrusage
              (RUSAGE_CHILDREN, in a small launcher process), less the peak
              of the same child on an empty document; and the times of the
              three steps at that size, once each in that fresh process (the
              read there is cold: it pays the process's first touch of its
              memory, which the paired rounds of the read area do not)

CORPUS defaults to $MTLX_CORPUS, else ../shared/corpus beside the repository.
"""
import argparse
import importlib.util
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

try:
    import MaterialX as mx
except ImportError:
    sys.exit("MaterialX's Python package is missing: python3 -m pip install materialx==1.39.5")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HERE = os.path.dirname(os.path.abspath(__file__))
AREAS = ["read", "validate", "traverse", "write", "flatten", "shadergraph", "memory"]


# ----- plumbing -------------------------------------------------------------

class Tools:
    """The release binaries mtlx's side runs."""

    def __init__(self, target, build):
        self.release = os.path.join(target, "release")
        if build:
            env = {**os.environ, "CARGO_TARGET_DIR": target}
            # Two builds: `--examples` would build no binary of mtlx-cli.
            for what in (["-p", "mtlx", "--examples"], ["-p", "mtlx-cli"]):
                subprocess.run(["cargo", "build", "--release", "-q", *what], cwd=ROOT, check=True, env=env)

    def example(self, name):
        exe = os.path.join(self.release, "examples", name)
        if not os.path.exists(exe):
            sys.exit(f"missing {exe}: cargo build --release -p mtlx --examples")
        return exe

    def cli(self):
        return os.path.join(self.release, "mtlx")

    def cli_has(self, command):
        cli = self.cli()
        if not os.path.exists(cli):
            return False
        run = subprocess.run([cli, command, "--help"], capture_output=True)
        return run.returncode == 0

    def run_json(self, name, *args):
        out = subprocess.run([self.example(name), *map(str, args)], check=True, capture_output=True, text=True)
        return json.loads(out.stdout)


def sibling_script(name):
    """A bench/ script of another area, as a module, if it exists."""
    path = os.path.join(HERE, name + ".py")
    if not os.path.exists(path):
        return None
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class Row:
    def __init__(self, area, workload, materialx, mtlx, target=None, note=""):
        self.area, self.workload, self.materialx, self.mtlx = area, workload, materialx, mtlx
        self.target, self.note = target, note

    @property
    def ratio(self):
        return self.materialx / self.mtlx if self.mtlx > 0 else float("inf")

    def line(self):
        if self.materialx == 0 and self.mtlx == 0:
            return f"{self.area:<12}{self.workload:<38}{'':>48}{self.note}"
        target = f">= {self.target:g}x" if self.target else ""
        verdict = "" if not self.target else ("met" if self.ratio >= self.target else "MISSED")
        return (f"{self.area:<12}{self.workload:<38}{self.materialx * 1e3:>11.1f}ms{self.mtlx * 1e3:>11.2f}ms"
                f"{self.ratio:>9.1f}x  {target:<8}{verdict:<7}{self.note}")


def interleaved(rounds, materialx, mtlx):
    """Best MaterialX time, best mtlx time, and the median of the rounds'
    own ratios, over `rounds` rounds of (MaterialX, mtlx)."""
    best, [(ours, median)] = interleaved_variants(rounds, materialx, mtlx)
    return best, ours, median


def interleaved_variants(rounds, materialx, *variants):
    """Best MaterialX time, and for each mtlx variant its best time and the
    median of the rounds' own ratios, over `rounds` rounds of (MaterialX,
    then each variant in turn)."""
    a, bs = [], [[] for _ in variants]
    for _ in range(rounds):
        a.append(materialx())
        for b, variant in zip(bs, variants):
            b.append(variant())
    return min(a), [(min(b), statistics.median(x / y for x, y in zip(a, b))) for b in bs]


def corpus_paths(corpus):
    base = os.path.join(corpus, "materialx-1.39.5")
    libraries = os.path.join(base, "libraries")
    resources = sorted(os.path.join(d, f) for d, _, fs in os.walk(os.path.join(base, "resources"))
                       for f in fs if f.endswith(".mtlx"))
    library_files = sorted(os.path.join(d, f) for d, _, fs in os.walk(libraries) for f in fs if f.endswith(".mtlx"))
    return libraries, resources, library_files


def materialx_library(library_dir):
    library = mx.createDocument()
    mx.loadLibraries([os.path.basename(library_dir)], mx.FileSearchPath(os.path.dirname(library_dir)), library)
    return library


# ----- areas ----------------------------------------------------------------

def area_read(ctx):
    files = ctx.resources + ctx.library_files
    repeats = 3

    reader = sibling_script("read_vs_materialx")

    def theirs():
        return reader.time_materialx(files, repeats)

    exe = ctx.tools.example("read_timing")

    def ours(path):
        out = subprocess.run([exe, "--path", path, str(repeats), *files], check=True, capture_output=True, text=True)
        return float(out.stdout)

    # Reading builds no name index; the second row adds the first look-up
    # by name, which builds it (MaterialX fills its child maps as it reads).
    a, [(fast, fast_median), (indexed, indexed_median)] = interleaved_variants(
        ctx.rounds, theirs, lambda: ours("fast"), lambda: ours("indexed"))
    size = sum(os.path.getsize(f) for f in files) / 1e6
    rows = [
        Row("read", f"corpus + libraries ({len(files)} files, {size:.1f} MB)", a, fast, 10,
            f"median of rounds {fast_median:.1f}x"),
        Row("read", "the same + first look-up by name", a, indexed, None, f"median of rounds {indexed_median:.1f}x"),
    ]

    # One large document, read from disk on both sides, name index included.
    with tempfile.TemporaryDirectory() as tmp:
        big = os.path.join(tmp, "read.mtlx")
        subprocess.run([ctx.tools.example("scaling"), "generate", str(ctx.memory_nodes), big], check=True,
                       capture_output=True)

        # Five passes per side and round (the best counts), as one pass
        # of either is long enough to be caught by a slow moment.
        passes = 5

        def ours_big():
            out = subprocess.run([exe, "--disk", "--path", "indexed", str(passes), big], check=True,
                                 capture_output=True, text=True)
            return float(out.stdout)

        a, b, median = interleaved(ctx.rounds, lambda: reader.time_materialx([big], passes), ours_big)
        size = os.path.getsize(big) / 1e6
        rows.append(Row("read", f"{ctx.memory_nodes} nodes from disk + look-up", a, b, 10,
                        f"{size:.1f} MB; median of rounds {median:.1f}x"))
    return rows


def area_validate(ctx):
    library = materialx_library(ctx.library_dir)
    docs = []
    for path in ctx.resources:
        doc = mx.createDocument()
        mx.readFromXmlFile(doc, path)
        doc.setDataLibrary(library)
        docs.append(doc)
    repeats = 3

    def theirs():
        total = 0.0
        for doc in docs:
            best = float("inf")
            for _ in range(repeats):
                start = time.perf_counter()
                doc.validate()
                best = min(best, time.perf_counter() - start)
            total += best
        return total

    def ours():
        results = ctx.tools.run_json("validate_timing", ctx.library_dir, repeats, *ctx.resources)
        return sum(r["seconds"] for r in results.values())

    a, b, median = interleaved(ctx.rounds, theirs, ours)
    rows = [Row("validate", f"corpus ({len(docs)} documents)", a, b, 10, f"median of rounds {median:.1f}x")]

    with tempfile.TemporaryDirectory() as tmp:
        big = os.path.join(tmp, "validation.mtlx")
        subprocess.run([ctx.tools.example("scaling"), "generate", str(ctx.nodes), big], check=True,
                       capture_output=True)
        doc = mx.createDocument()
        mx.readFromXmlFile(doc, big)
        doc.setDataLibrary(library)
        # One MaterialX run of a large document takes long: it runs once,
        # between two of mtlx's.
        first = ctx.tools.run_json("validate_timing", ctx.library_dir, 3, big)[big]
        start = time.perf_counter()
        ok, message = doc.validate()
        theirs_big = time.perf_counter() - start
        second = ctx.tools.run_json("validate_timing", ctx.library_dir, 3, big)[big]
        ours_big = min(first["seconds"], second["seconds"])
        valid = ok and first["errors"] == 0
        rows.append(Row("validate", f"synthetic, {ctx.nodes} nodes", theirs_big, ours_big, 50,
                        "" if valid else "NOT VALID ON BOTH SIDES: " + message[:80]))
    return rows


def area_traverse(ctx):
    script = sibling_script("traverse_vs_materialx")
    nodes = 100_000
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "traverse.mtlx")
        subprocess.run([ctx.tools.example("traverse_bench"), "generate", str(nodes), path], check=True,
                       capture_output=True)
        theirs_runs, ours_runs = [], []
        for _ in range(ctx.rounds):
            theirs_runs.append(script.time_materialx(path, 200))
            ours_runs.append(ctx.tools.run_json("traverse_bench", "time", path))
        t, o = theirs_runs[0], ours_runs[0]
        if (t["upstream_edges"], t["roots"]) != (o["upstream_edges"], o["roots"]):
            sys.exit(f"the walks differ: MaterialX {t['roots']} roots, {t['upstream_edges']} edges; "
                     f"mtlx {o['roots']} roots, {o['upstream_edges']} edges")

    def best(runs, key):
        return min(r[key] for r in runs)

    edges = t["upstream_edges"]
    return [
        Row("traverse", f"upstream from every root ({edges} edges)", best(theirs_runs, "upstream"),
            best(ours_runs, "upstream"), 10),
        Row("traverse", "read + upstream from every root", best(theirs_runs, "read") + best(theirs_runs, "upstream"),
            best(ours_runs, "read") + best(ours_runs, "upstream"), 10, f"{nodes} nodes, {t['roots']} roots"),
        Row("traverse", "downstream ports of every node (est.)", best(theirs_runs, "ports"),
            best(ours_runs, "ports"), None, f"MaterialX on {t['sampled']} sampled nodes, scaled"),
    ]


def area_write(ctx):
    docs = []
    for path in ctx.resources:
        doc = mx.createDocument()
        try:
            mx.readFromXmlFile(doc, path)
        except mx.Exception:
            continue
        docs.append(doc)
    repeats = 3

    def theirs():
        best = float("inf")
        for _ in range(repeats):
            start = time.perf_counter()
            for doc in docs:
                mx.writeToXmlString(doc)
            best = min(best, time.perf_counter() - start)
        return best

    def ours():
        return ctx.tools.run_json("write_timing", repeats, *ctx.resources)["seconds"]

    a, b, median = interleaved(ctx.rounds, theirs, ours)
    return [Row("write", f"corpus ({len(docs)} documents)", a, b, None, f"median of rounds {median:.1f}x")]


def area_flatten(ctx):
    script = sibling_script("flatten_vs_materialx")
    if script is None or not ctx.tools.cli_has("flatten"):
        return [Row("flatten", "(not available in this build)", 0, 0, 50, "hook: bench/flatten_vs_materialx.py")]
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "flatten.mtlx")
        with open(path, "w") as f:
            f.write(script.document(1250, 40))
        theirs, ours = [], []
        for _ in range(max(1, ctx.rounds // 2)):
            theirs.append(script.materialx(path, os.path.join(tmp, "mx_out.mtlx"))[1])
            ours.append(script.ours(ctx.tools.cli(), path, os.path.join(tmp, "out.mtlx"))[1])
        # The whole process on nested graphs: 12 500 contrast instances in
        # 25 chained compound nodegraphs, paired round by round.
        chained = os.path.join(tmp, "chained.mtlx")
        with open(chained, "w") as f:
            f.write(script.chained_document(50000, 25))
        out = os.path.join(tmp, "chained_out.mtlx")
        whole, whole_ours, median = interleaved(
            max(1, ctx.rounds // 2), lambda: script.materialx_whole(chained),
            lambda: script.ours_whole(ctx.tools.cli(), chained, out))
    return [
        Row("flatten", "50 000 nodes, every node instance", min(theirs), min(ours), 50),
        Row("flatten", "whole process, 25 chained nodegraphs", whole, whole_ours, 50,
            f"median of rounds {median:.1f}x"),
    ]


def area_shadergraph(ctx):
    script = sibling_script("shadergraph_vs_materialx")
    if script is None:
        return [Row("shadergraph", "(not available in this build)", 0, 0, None,
                    "hook: bench/shadergraph_vs_materialx.py")]
    import MaterialX.PyMaterialXGenGlsl as gl
    # MaterialX's generator needs the GLSL sources of its own package (see
    # the script); the definitions are the same 1.39.5 ones.
    search = mx.getDefaultDataSearchPath()
    library = mx.createDocument()
    mx.loadLibraries(mx.getDefaultDataLibraryFolders(), search, library)
    gen = gl.GlslShaderGenerator.create()
    exe = ctx.tools.example("shadergraph_timing")
    a, b, median = interleaved(ctx.rounds, lambda: script.materialx_pass(ctx.resources, library, gen, search)[0],
                               lambda: script.mtlx_pass(exe, ctx.library_dir, ctx.resources)[0])
    return [Row("shadergraph", "corpus, every renderable element", a, b, None,
                f"MaterialX also emits GLSL; median of rounds {median:.1f}x")]


# ----- memory ---------------------------------------------------------------

def materialx_child(library_dir, path, phases):
    """Run in a child process: load the libraries, read `path`, and (with
    phases "all") validate it and walk upstream from every root; print times."""
    library = materialx_library(library_dir)
    out = {}
    start = time.perf_counter()
    doc = mx.createDocument()
    mx.readFromXmlFile(doc, path)
    out["read"] = time.perf_counter() - start
    out["elements"] = sum(1 for _ in doc.traverseTree()) - 1
    if phases == "all":
        doc.setDataLibrary(library)
        start = time.perf_counter()
        out["valid"] = doc.validate()[0]
        out["validate"] = time.perf_counter() - start
        # The roots are those mtlx's `measure` walks (`traverse::roots`), by
        # the traverse area's own rule. Not `doc.getNodeGraphs()`: with the
        # data library attached it also lists the library's nodegraphs, and
        # the one without a `nodedef` attribute
        # (NG_standard_surface_surfaceshader_100, functional through its
        # `<implementation>`s) added a root and 69 edges mtlx never walks.
        roots_of = sibling_script("traverse_vs_materialx").materialx_roots
        start = time.perf_counter()
        edges = 0
        for root in roots_of(doc):
            for _ in root.traverseGraph():
                edges += 1
        out["traverse"] = time.perf_counter() - start
        out["upstream_edges"] = edges
    print(json.dumps(out))


# Run by a fresh, small interpreter: Linux keeps a process's peak resident
# size across exec, so a child forked from this (large) process would start
# from this one's size. The launcher runs the command and reports its peak
# from getrusage(RUSAGE_CHILDREN).
LAUNCHER = """
import json, resource, subprocess, sys
run = subprocess.run(sys.argv[1:], capture_output=True, text=True)
if run.returncode:
    sys.exit(run.stderr)
print(json.dumps({"stdout": run.stdout, "peak": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024}))
"""


def peak_of(command):
    """Run `command`; its standard output (JSON) and its peak resident set
    in bytes."""
    run = subprocess.run([sys.executable, "-S", "-c", LAUNCHER, *command], capture_output=True, text=True)
    if run.returncode:
        sys.exit(f"{command[0]} failed: {run.stderr}")
    out = json.loads(run.stdout)
    return json.loads(out["stdout"]), out["peak"]


def area_memory(ctx):
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        empty = os.path.join(tmp, "empty.mtlx")
        with open(empty, "w") as f:
            f.write('<?xml version="1.0"?>\n<materialx version="1.39" />\n')
        path = os.path.join(tmp, "memory.mtlx")
        subprocess.run([ctx.tools.example("scaling"), "generate", str(ctx.memory_nodes), path], check=True,
                       capture_output=True)
        scaling = ctx.tools.example("scaling")
        me = [sys.executable, os.path.abspath(__file__), "--materialx-child", ctx.library_dir]
        for phases in ["read", "all"]:
            _, mx_base = peak_of(me + [empty, phases])
            theirs, mx_peak = peak_of(me + [path, phases])
            only = ["read"] if phases == "read" else []
            _, rs_base = peak_of([scaling, "measure", ctx.library_dir, empty, *only])
            ours, rs_peak = peak_of([scaling, "measure", ctx.library_dir, path, *only])
            elements = theirs["elements"]
            a = (mx_peak - mx_base) / elements
            b = (rs_peak - rs_base) / elements
            what = "read" if phases == "read" else "read + validate + traverse"
            rows.append(MemoryRow(what, elements, a, b, ours["read_peak" if phases == "read" else "peak"] / elements))
            if phases == "all":
                # One read in a fresh process per side: first-touch page
                # faults weigh on it (docs/performance.md); the paired,
                # repeated read of the same document is the read area's.
                rows.append(Row("scaling", f"{ctx.memory_nodes} nodes: read, cold", theirs["read"], ours["read"],
                                None, "one fresh process per side"))
                rows.append(Row("scaling", f"{ctx.memory_nodes} nodes: validate", theirs["validate"],
                                ours["validate"], 50))
                rows.append(Row("scaling", f"{ctx.memory_nodes} nodes: traverse", theirs["traverse"],
                                ours["traverse"], 10,
                                f"{ours['upstream_edges']} edges" if theirs["upstream_edges"] == ours["upstream_edges"]
                                else f"EDGE COUNTS DIFFER: {theirs['upstream_edges']} / {ours['upstream_edges']}"))
    return rows


class MemoryRow:
    def __init__(self, what, elements, materialx, mtlx, self_reported):
        self.what, self.elements, self.materialx, self.mtlx, self.self_reported = (
            what, elements, materialx, mtlx, self_reported)

    def line(self):
        share = self.mtlx / self.materialx if self.materialx else float("inf")
        verdict = "met" if share <= 1 / 3 else "MISSED"
        return (f"{'memory':<12}{f'peak per element, {self.what}':<38}{self.materialx:>11.0f} B{self.mtlx:>11.0f} B"
                f"{share:>9.2f}   <= 0.33  {verdict:<7}{self.elements} elements; mtlx VmHWM {self.self_reported:.0f} B")


# ----- main -----------------------------------------------------------------

class Context:
    pass


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--materialx-child":
        materialx_child(*sys.argv[2:5])
        return
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--corpus", default=os.environ.get("MTLX_CORPUS", os.path.join(ROOT, "..", "shared", "corpus")))
    ap.add_argument("--target", default=os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")))
    ap.add_argument("--rounds", type=int, default=5, help="interleaved rounds per area (default 5)")
    ap.add_argument("--only", default=",".join(AREAS), help="areas, comma-separated: " + ",".join(AREAS))
    ap.add_argument("--nodes", type=int, default=50_000, help="nodes of the synthetic validation document")
    ap.add_argument("--memory-nodes", type=int, default=100_000, help="nodes of the memory document")
    ap.add_argument("--no-build", action="store_true", help="use the binaries as built")
    args = ap.parse_args()

    ctx = Context()
    ctx.library_dir, ctx.resources, ctx.library_files = corpus_paths(args.corpus)
    if not ctx.resources:
        sys.exit(f"no corpus under {args.corpus}")
    ctx.tools = Tools(args.target, not args.no_build)
    ctx.rounds, ctx.nodes, ctx.memory_nodes = args.rounds, args.nodes, args.memory_nodes

    print(f"MaterialX {mx.getVersionString()}; {os.cpu_count()} CPUs; load average "
          f"{os.getloadavg()[0]:.1f}; {args.rounds} rounds")
    print(f"{'area':<12}{'workload':<38}{'MaterialX':>13}{'mtlx':>13}{'ratio':>10}  {'target':<8}")
    for area in args.only.split(","):
        if area not in AREAS:
            sys.exit(f"unknown area {area}: {','.join(AREAS)}")
        for row in globals()["area_" + area](ctx):
            print(row.line(), flush=True)


if __name__ == "__main__":
    main()
