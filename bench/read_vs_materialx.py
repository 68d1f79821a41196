#!/usr/bin/env python3
"""Reading, side by side: MaterialX 1.39.5's readFromXmlFile against mtlx's
reader, on the same files, in one run, and the ratio.

Both sides read every file of the corpus (libraries and example documents)
in-process, repeatedly; the best pass of each counts. mtlx reads from
memory (the file bytes are loaded before timing) and MaterialX from disk
(it offers no in-memory reader that resolves includes), which spares
mtlx the system calls; each mtlx pass copies every file's bytes, as a read
from the page cache would. Reading builds no name index, which the first
look-up by name does (MaterialX fills its child maps while it reads): the
script times that too.

    python3 -m pip install materialx==1.39.5
    python3 bench/read_vs_materialx.py [CORPUS] [--repeats N] [--rounds N]

CORPUS defaults to $MTLX_CORPUS, else ../shared/corpus beside the repository.
"""
import argparse
import os
import pathlib
import subprocess
import sys
import time

REPO = pathlib.Path(__file__).resolve().parent.parent


def corpus_files(corpus):
    root = corpus / "materialx-1.39.5"
    return sorted(str(p) for p in root.rglob("*.mtlx"))


def time_materialx(files, repeats):
    import MaterialX as mx

    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        for f in files:
            doc = mx.createDocument()
            try:
                mx.readFromXmlFile(doc, f)
            except mx.Exception:
                pass
        best = min(best, time.perf_counter() - start)
    return best


def build_mtlx():
    subprocess.run(
        ["cargo", "build", "--quiet", "--release", "-p", "mtlx", "--example", "read_timing"],
        cwd=REPO,
        check=True,
    )
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "release" / "examples" / "read_timing"


def time_mtlx(exe, files, repeats, path="fast"):
    out = subprocess.run(
        [str(exe), "--path", path, str(repeats), *files], check=True, capture_output=True, text=True
    )
    return float(out.stdout.strip())


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    default = os.environ.get("MTLX_CORPUS") or str(REPO.parent / "shared" / "corpus")
    parser.add_argument("corpus", nargs="?", default=default)
    parser.add_argument("--repeats", type=int, default=10)
    parser.add_argument("--rounds", type=int, default=3, help="interleaved rounds; the best of each side counts")
    args = parser.parse_args()
    files = corpus_files(pathlib.Path(args.corpus))
    if not files:
        sys.exit(f"no .mtlx files under {args.corpus}")
    size = sum(os.path.getsize(f) for f in files)
    exe = build_mtlx()
    # Interleave them so machine noise falls on all alike.
    mx_times, rs_times, ix_times, qx_times, tok_times, scan_times = [], [], [], [], [], []
    for _ in range(max(1, args.rounds)):
        mx_times.append(time_materialx(files, args.repeats))
        rs_times.append(time_mtlx(exe, files, args.repeats))
        ix_times.append(time_mtlx(exe, files, args.repeats, "indexed"))
        qx_times.append(time_mtlx(exe, files, args.repeats, "quick-xml"))
        tok_times.append(time_mtlx(exe, files, args.repeats, "tokenize"))
        scan_times.append(time_mtlx(exe, files, args.repeats, "scan"))
    mx_best, rs_best = min(mx_times), min(rs_times)
    print(f"files: {len(files)}, {size / 1e6:.2f} MB")
    print(f"MaterialX readFromXmlFile: {mx_best * 1e3:8.2f} ms")
    print(f"mtlx read:                 {rs_best * 1e3:8.2f} ms")
    print(f"ratio (MaterialX / mtlx):  {mx_best / rs_best:8.1f}x")
    print("for reference, in the same run:")
    print(f"  mtlx read + first look-up by name (builds the name index): {min(ix_times) * 1e3:8.2f} ms"
          f" ({mx_best / min(ix_times):.1f}x)")
    print(f"  mtlx, quick-xml path only:     {min(qx_times) * 1e3:8.2f} ms")
    print(f"  quick-xml tokenizer + attributes, nothing built: {min(tok_times) * 1e3:8.2f} ms")
    print(f"  mtlx's own scanner alone, nothing built:         {min(scan_times) * 1e3:8.2f} ms")


if __name__ == "__main__":
    main()
