"""Shared by the tests: our fixtures, the conformance corpus, and the `mtlx`
command line (the Python package must give its answers)."""

import json
import os
import pathlib
import shutil
import subprocess

import pytest

import mtlx

HERE = pathlib.Path(__file__).resolve().parent
FIXTURES = HERE / "fixtures"
REPO = HERE.parent.parent.parent


def under_ci():
    return bool(os.environ.get("CI"))


def missing(what):
    """Skips loudly, or fails under CI, where nothing may be missing."""
    if under_ci():
        pytest.fail(f"{what} is missing (required under CI)")
    pytest.skip(f"SKIPPED: {what} is missing")


def require_materialx():
    """MaterialX's Python package (1.39.5), or a loud skip."""
    try:
        import MaterialX
    except ImportError:
        missing("MaterialX's Python package (pip install materialx==1.39.5)")
    return MaterialX


def corpus_root():
    """$MTLX_CORPUS, else ../shared/corpus beside the repository."""
    env = os.environ.get("MTLX_CORPUS")
    return pathlib.Path(env) if env else REPO.parent / "shared" / "corpus"


@pytest.fixture(scope="session")
def corpus():
    root = corpus_root()
    if not (root / "materialx-1.39.5").is_dir():
        missing(f"the conformance corpus at {root} (set MTLX_CORPUS)")
    return root


@pytest.fixture(scope="session")
def libraries():
    """The data-library folders of these tests: the defaults."""
    dirs = mtlx.default_libraries()
    if not dirs:
        missing("the standard data libraries (run scripts/setup, or install materialx)")
    return dirs


def cli_binary():
    """The `mtlx` binary: $MTLX_BIN, else the newest one cargo built."""
    env = os.environ.get("MTLX_BIN")
    if env:
        return pathlib.Path(env)
    targets = [pathlib.Path(os.environ["CARGO_TARGET_DIR"])] if os.environ.get("CARGO_TARGET_DIR") else []
    targets.append(REPO / "target")
    found = [t / p / "mtlx" for t in targets for p in ("release", "debug") if (t / p / "mtlx").is_file()]
    if not found:
        on_path = shutil.which("mtlx")
        return pathlib.Path(on_path) if on_path else None
    return max(found, key=lambda p: p.stat().st_mtime)


class Cli:
    """Runs the command line with the tests' libraries."""

    def __init__(self, binary, libraries):
        self.binary = binary
        self.libraries = libraries

    def run(self, *args, check=True):
        lib = [a for d in self.libraries for a in ("--library", str(d))]
        command, rest = args[0], [str(a) for a in args[1:]]
        done = subprocess.run(
            [str(self.binary), command, *rest, *lib], capture_output=True, text=True, check=False
        )
        if check and done.returncode not in (0, 1):
            raise AssertionError(f"mtlx {' '.join(map(str, args))} exited {done.returncode}: {done.stderr}")
        return done

    def json(self, *args):
        # exit 2 too: `validate` reports unreadable files in its JSON
        return json.loads(self.run(*args, "--format", "json", check=False).stdout)

    def text(self, *args):
        return self.run(*args).stdout


@pytest.fixture(scope="session")
def cli(libraries):
    binary = cli_binary()
    if binary is None or not binary.is_file():
        missing("the mtlx binary (cargo build, or set MTLX_BIN)")
    return Cli(binary, libraries)


@pytest.fixture
def fixture():
    return lambda name: str(FIXTURES / name)


@pytest.fixture
def tinted(libraries):
    return mtlx.read(FIXTURES / "tinted.mtlx", library=libraries)
