"""The command line of scripts/conformance-corpus."""

import argparse
import json
import pathlib
import sys

from . import answers, compare, layout, reference

USAGE = """\
Builds the conformance corpus from a MaterialX v1.39.5 checkout:

    git clone --depth 1 --branch v1.39.5 https://github.com/AcademySoftwareFoundation/MaterialX ../MaterialX
    python3 -m pip install materialx==1.39.5
    scripts/conformance-corpus ../MaterialX ../corpus
    MTLX_CORPUS="$PWD/../corpus" cargo test --workspace --locked

The output folder receives materialx-1.39.5/ (the checkout's libraries, resources and
LICENSE) and golden/ (MaterialX's answers about every resources/**/*.mtlx
document, as the conformance tests read them). Both are replaced whole;
nothing else in OUT is touched.

Exit status: 0 done (and, with --compare, equal), 1 the comparison found
differences, 2 a usage error, not a checkout, or the wrong materialx.
"""


def arguments(argv):
    parser = argparse.ArgumentParser(
        prog="conformance-corpus", description=USAGE, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument(
        "checkout", type=pathlib.Path, help="a MaterialX v1.39.5 checkout (holding libraries/ and resources/)"
    )
    parser.add_argument("out", type=pathlib.Path, help="the corpus folder to write (what MTLX_CORPUS will name)")
    parser.add_argument(
        "--compare",
        metavar="GOLDEN",
        type=pathlib.Path,
        help="then compare the answers written with those in GOLDEN (another corpus's golden/ folder), key by key",
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="name each document as it is answered")
    return parser.parse_args(argv)


def main(argv=None):
    args = arguments(argv)
    checkout, out = args.checkout.resolve(), args.out.resolve()
    try:
        reference.require_version()
        layout.check_checkout(checkout)
        layout.check_libraries_match(checkout)
        layout.check_apart(checkout, out)
        if args.compare is not None:
            check_reference(args.compare.resolve(), out / layout.GOLDEN)
    except (reference.WrongPackage, layout.BadLayout) as problem:
        print(f"conformance-corpus: {problem}", file=sys.stderr)
        return 2

    source, golden = build(checkout, out, args.verbose)
    print(f"wrote {source} and {golden}", file=sys.stderr)
    if args.compare is not None:
        return 1 if compare.compare(golden, args.compare.resolve(), sys.stdout) else 0
    return 0


def check_reference(reference_golden, golden):
    if not reference_golden.is_dir():
        raise layout.BadLayout(f"{reference_golden}: no such folder to compare with")
    if reference_golden == golden:
        raise layout.BadLayout(f"{reference_golden} is the folder about to be written: compare with another")


def build(checkout, out, verbose):
    """Copies the checkout and answers every document of the copy, each
    folder swapped in once complete."""
    source, golden = out / layout.SOURCE, out / layout.GOLDEN
    source_partial, golden_partial = layout.staging(source), layout.staging(golden)
    layout.copy_checkout(checkout, source_partial)
    library = reference.load_libraries()
    documents = layout.documents(source_partial)
    for number, document in enumerate(documents, 1):
        if verbose:
            print(f"[{number}/{len(documents)}] {document.relative_to(source_partial)}", file=sys.stderr)
        target = layout.golden_path(golden_partial, source_partial, document)
        target.parent.mkdir(parents=True, exist_ok=True)
        text = json.dumps(answers.answers(document, library), indent=1, sort_keys=True) + "\n"
        target.write_text(text, encoding="utf-8")
    layout.swap_in(source_partial, source)
    layout.swap_in(golden_partial, golden)
    print(f"{len(documents)} documents answered", file=sys.stderr)
    return source, golden
