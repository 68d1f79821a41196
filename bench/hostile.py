#!/usr/bin/env python3
"""`mtlx validate` on hostile documents: time, peak memory and exit status.

Use:  python3 bench/hostile.py [--target DIR] [--no-build] [--keep DIR]
                               [--seconds 5] [--mib 1024]

Writes each hostile document into a temporary folder (or --keep DIR), runs
the release-built `mtlx validate` on it in text and in JSON, and checks
that each run exits 1 or 2, does not panic, takes under --seconds of wall
time and under --mib MiB of peak resident memory (the child's getrusage),
and that text output stays under --text-kib KiB. The CPU time (user +
system) is printed beside the wall time: on a busy machine the wall time
is mostly waiting.
Exits 1 when any run misses a limit. The figures go in docs/robustness.md.

The documents:
  billion-laughs     nested DTD entities referenced from a value
  deep-nesting       200 000 nested nodegraphs
  garbage            1 MiB of random bytes
  empty              an empty file
  unclosed           an element with no end tag
  include-cycle      two files that include each other
  include-escape     an include whose path climbs out of the document's tree
  huge-attribute     a 50 MB value, which does not parse as its type, on one line
  inputs-one-line    a node with 300 000 undeclared inputs, all on one line (its
                     category defined in the document, so that the count does
                     not depend on the libraries)
  inputs-many-lines  the same, one input a line
"""
import argparse
import os
import random
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
GNU_TIME = "/usr/bin/time"
HEADER = '<?xml version="1.0"?>\n'


def write(folder, name, data):
    path = os.path.join(folder, name)
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(path, mode) as f:
        f.write(data)
    return path


def many_inputs(separator, count=300_000):
    """A node of a category the document defines with one input, `in`, and
    `count` inputs it does not declare: one diagnostic each."""
    nodedef = '<nodedef name="ND_wide" node="wide"><input name="in" type="float" value="0" /><output name="out" type="float" /></nodedef>'
    inputs = separator.join(f'<input name="in{i}" type="float" value="1" />' for i in range(count))
    return (
        f'{HEADER}<materialx version="1.39">{separator}{nodedef}{separator}<wide name="a" type="float">{separator}'
        f"{inputs}{separator}</wide>{separator}</materialx>\n"
    )


def documents(folder):
    """(name, path) of every hostile document, written into `folder`."""
    laughs = ['<!ENTITY lol0 "lol">'] + [
        f'<!ENTITY lol{i} "{("&lol" + str(i - 1) + ";") * 10}">' for i in range(1, 10)
    ]
    depth = 200_000
    tree = os.path.join(folder, "tree")
    os.makedirs(tree, exist_ok=True)
    write(folder, "outside.mtlx", f'{HEADER}<materialx version="1.39" />\n')
    write(folder, "cycle_b.mtlx", f'{HEADER}<materialx version="1.39">\n  <xi:include href="cycle_a.mtlx" />\n</materialx>\n')
    rng = random.Random(19)
    return [
        ("billion-laughs", write(folder, "laughs.mtlx",
            f"{HEADER}<!DOCTYPE materialx [\n  " + "\n  ".join(laughs) + "\n]>\n"
            '<materialx version="1.39">\n  <constant name="c" type="string"><input name="value" type="string" value="&lol9;" /></constant>\n</materialx>\n')),
        ("deep-nesting", write(folder, "deep.mtlx",
            '<materialx version="1.39">' + '<nodegraph name="g">' * depth + "</nodegraph>" * depth + "</materialx>\n")),
        ("garbage", write(folder, "garbage.mtlx", bytes(rng.getrandbits(8) for _ in range(1 << 20)))),
        ("empty", write(folder, "empty.mtlx", "")),
        ("unclosed", write(folder, "unclosed.mtlx", f'{HEADER}<materialx version="1.39">\n  <add name="a" type="float">\n</materialx>\n')),
        ("include-cycle", write(folder, "cycle_a.mtlx", f'{HEADER}<materialx version="1.39">\n  <xi:include href="cycle_b.mtlx" />\n</materialx>\n')),
        ("include-escape", write(tree, "escape.mtlx", f'{HEADER}<materialx version="1.39">\n  <xi:include href="../../{os.path.basename(folder)}/outside.mtlx" />\n  <xi:include href="/etc/passwd" />\n</materialx>\n')),
        ("huge-attribute", write(folder, "huge.mtlx",
            f'{HEADER}<materialx version="1.39"><constant name="c" type="float"><input name="value" type="float" value="'
            + "x" * (50 << 20) + '" /></constant></materialx>\n')),
        ("inputs-one-line", write(folder, "inputs_line.mtlx", many_inputs(""))),
        ("inputs-many-lines", write(folder, "inputs_lines.mtlx", many_inputs("\n"))),
    ]


def run(cli, args, give_up):
    """Exit status, wall seconds, CPU seconds, peak resident MiB, stdout and
    stderr sizes, stderr head. A run still going after `give_up` seconds is
    killed.

    The figures come from GNU time (`/usr/bin/time`) where it is installed:
    a child forked from this process would count the pages of the documents
    this process made among its own peak until it execs. Without it, from
    this process's wait4."""
    timed = os.path.exists(GNU_TIME)
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err, tempfile.NamedTemporaryFile("r") as stats:
        command = [GNU_TIME, "-q", "-o", stats.name, "-f", "%x %e %U %S %M", cli, *args] if timed else [cli, *args]
        start = time.perf_counter()
        child = subprocess.Popen(command, stdout=out, stderr=err)
        killer = threading.Timer(give_up, child.kill)
        killer.start()
        _, status, usage = os.wait4(child.pid, 0)
        killer.cancel()
        seconds = time.perf_counter() - start
        code = os.waitstatus_to_exitcode(status)
        cpu, mib = usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024
        figures = stats.read().split() if timed else []
        if len(figures) == 5:
            code, seconds, cpu, mib = int(figures[0]), float(figures[1]), float(figures[2]) + float(figures[3]), int(figures[4]) / 1024
        out_size, err_size = out.tell(), err.tell()
        err.seek(0)
        head = err.read(1 << 16).decode("utf-8", "replace")
    return code, seconds, cpu, mib, out_size, err_size, head


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--target", default=os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")))
    ap.add_argument("--no-build", action="store_true", help="use the binary as built")
    ap.add_argument("--keep", help="write the documents here and leave them")
    ap.add_argument("--seconds", type=float, default=5.0, help="wall-time limit per run (default 5)")
    ap.add_argument("--mib", type=float, default=1024.0, help="peak-memory limit per run (default 1024)")
    ap.add_argument("--text-kib", type=float, default=1024.0, help="text-output limit per run (default 1024)")
    opts = ap.parse_args()
    if not opts.no_build:
        env = {**os.environ, "CARGO_TARGET_DIR": opts.target}
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "mtlx-cli"], cwd=ROOT, check=True, env=env)
    cli = os.path.join(opts.target, "release", "mtlx")
    folder = opts.keep or tempfile.mkdtemp(prefix="mtlx-hostile-")
    os.makedirs(folder, exist_ok=True)
    failed = 0
    print(f"{'document':<18} {'format':<6} {'exit':>4} {'wall s':>7} {'CPU s':>6} {'peak MiB':>9} {'stdout':>10} {'stderr':>8}")
    for name, path in documents(folder):
        for fmt in ("text", "json"):
            code, seconds, cpu, mib, out_size, err_size, head = run(cli, ["validate", "--format", fmt, path], give_up=max(6 * opts.seconds, 30))
            problems = []
            if code not in (1, 2):
                problems.append(f"exit {code}")
            if "panicked" in head:
                problems.append("panic")
            if seconds >= opts.seconds:
                problems.append(f"over {opts.seconds:g} s")
            if mib >= opts.mib:
                problems.append(f"over {opts.mib:g} MiB")
            if fmt == "text" and err_size >= opts.text_kib * 1024:
                problems.append(f"text over {opts.text_kib:g} KiB")
            failed += bool(problems)
            note = "  FAIL: " + ", ".join(problems) if problems else ""
            print(f"{name:<18} {fmt:<6} {code:>4} {seconds:>7.2f} {cpu:>6.2f} {mib:>9.0f} {out_size:>10} {err_size:>8}{note}", flush=True)
    if not opts.keep:
        subprocess.run(["rm", "-rf", folder])
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
