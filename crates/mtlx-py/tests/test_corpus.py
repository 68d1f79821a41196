"""Conformance over MaterialX 1.39.5's own documents, through the Python
API: every answer against MaterialX's (corpus/golden), where mtlx parts
ways on purpose only as the library's own conformance tests list."""

import json
import pathlib
import sys

import pytest

import mtlx
from conftest import missing, require_materialx

# mtlx is stricter than MaterialX on these, on purpose (docs/validation.md):
# the error codes it reports instead of passing them.
STRICTER = {
    "Materials/TestSuite/stdlib/nodegraphs/cascade_nodegraphs.mtlx": {"MTLX-E101"},
    "Materials/TestSuite/stdlib/nodegraphs/top_level_input.mtlx": {"MTLX-E009", "MTLX-E112"},
}

# Public shader ports where mtlx parts ways with MaterialX (docs/shadergraph.md).
PORT_EXCEPTIONS = {
    # MaterialX keys shader nodes by name (#2768) and loses a ramp4's inputs.
    ("Materials/TestSuite/pbrlib/surfaceshader/mapped_surfaceshader.mtlx", "MappedShaderMaterial"),
    ("Materials/TestSuite/pbrlib/surfaceshader/mapped_surfaceshader.mtlx", "UnitMappedShaderMaterial"),
    # interfacename at document scope: the binding is broken, mtlx refuses.
    ("Materials/TestSuite/stdlib/nodegraphs/top_level_input.mtlx", "surfacematerial"),
}


def documents(corpus):
    src = corpus / "materialx-1.39.5"
    for path in sorted((src / "resources").glob("**/*.mtlx")):
        rel = path.relative_to(src)
        golden = json.loads((corpus / "golden" / rel.with_suffix(".json")).read_text())
        yield path, str(rel.relative_to("resources")), golden


@pytest.fixture(scope="module")
def corpus_docs(corpus, libraries):
    docs = [(p, short, g, mtlx.read(p, library=libraries)) for p, short, g in documents(corpus)]
    assert len(docs) > 150, f"only {len(docs)} corpus documents"
    return docs


def test_nodedefs_are_materialxs(corpus_docs):
    checked, failures = 0, []
    for _, short, golden, doc in corpus_docs:
        for path, want in golden["nodedefs"].items():
            nodedef = doc[path].nodedef
            checked += 1
            if (nodedef.name if nodedef else None) != want:
                failures.append(f"{short}: {path}: {nodedef!r}, MaterialX {want}")
    assert checked > 1000
    assert not failures, "\n".join(failures)


def test_upstream_edges_are_materialxs(corpus_docs):
    checked, failures = 0, []
    for _, short, golden, doc in corpus_docs:
        mine = {}
        for root in doc.roots():
            try:
                mine[root.path] = [list(e) for e in doc.upstream(root)]
            except mtlx.TraverseError as err:
                mine[root.path] = [list(e) for e in err.edges] + [["error", str(err), None]]
        for root, want in golden["upstream"].items():
            checked += 1
            got = mine.get(root)
            # MaterialX's cycle message is its own; the edges before it must agree.
            if want and want[-1][0] == "error":
                if got is None or got[:-1] != want[:-1] or got[-1][0] != "error":
                    failures.append(f"{short}: {root}: {got}, MaterialX {want}")
            elif got != want:
                failures.append(f"{short}: {root}: {got}, MaterialX {want}")
        assert set(mine) == set(golden["upstream"]), short
    assert checked > 500
    assert not failures, "\n".join(failures)


def test_validation_verdicts_are_materialxs(corpus_docs):
    failures = []
    for _, short, golden, doc in corpus_docs:
        errors = {d.code for d in doc.validate() if d.severity == "error"}
        if short in STRICTER:
            assert golden["validate"]["ok"], f"{short} is listed as stricter, but MaterialX rejects it too"
            if errors != STRICTER[short]:
                failures.append(f"{short}: expected exactly {STRICTER[short]}, got {errors}")
        elif (not errors) != golden["validate"]["ok"]:
            failures.append(f"{short}: mtlx errors {errors}, MaterialX ok={golden['validate']['ok']}")
    assert not failures, "\n".join(failures)


def test_public_shader_ports_are_materialxs(corpus_docs):
    checked, failures = 0, []
    for _, short, golden, doc in corpus_docs:
        for element, want in (golden.get("ports") or {}).items():
            if not isinstance(want, list) or (short, element) in PORT_EXCEPTIONS:
                continue
            checked += 1
            try:
                got = set(doc.shader_graph(element).public_inputs)
            except mtlx.ShaderGraphError as err:
                failures.append(f"{short}: {element}: {err}")
                continue
            want = set(want)
            # MaterialX's GLSL image node adds uniforms of its own, with no path.
            if "" not in got:
                want.discard("")
            if got != want:
                failures.append(f"{short}: {element}: missing {want - got}, extra {got - want}")
    assert checked > 800
    assert not failures, "\n".join(failures)


def test_flatten_keeps_every_roots_meaning(corpus, corpus_docs, libraries):
    """Each root of each flattened document computes what MaterialX says
    it must: the project's own signer (scripts/conformance, the one that
    writes the golden answers) on the flattened document, read by
    MaterialX, against the golden deep signatures."""
    mx = require_materialx()
    scripts = pathlib.Path(__file__).resolve().parents[3] / "scripts"
    sys.path.insert(0, str(scripts))
    try:
        from conformance import reference, signature
    finally:
        sys.path.remove(str(scripts))
    library = reference.load_libraries()
    checked, failures = 0, []
    for path, short, golden, _ in corpus_docs:
        want = (golden.get("flatten") or {}).get("signatures")
        if not want:
            continue
        doc = mtlx.read(path, library=libraries)
        doc.flatten()
        flat = mx.createDocument()
        mx.readFromXmlString(flat, doc.to_string())
        flat.setDataLibrary(library)
        got = signature.root_signatures(flat)
        checked += len(want)
        failures += [f"{short}: {root}" for root, sig in want.items() if got.get(root) != sig]
    assert checked > 900
    assert not failures, "\n".join(failures)


def test_python_answers_are_the_command_lines(cli, corpus_docs):
    """Over a sample of the corpus, the package's answers are byte for byte
    those of the binary (the package is a layer over the same library)."""
    for path, short, _, doc in corpus_docs[::10]:
        assert doc.to_string() == cli.text("fmt", path), short
        report = cli.json("validate", path)[0]
        assert [d.to_dict() for d in doc.validate()] == report["diagnostics"], short
        for root in doc.roots()[:3]:
            walk = cli.json("traverse", path, "--upstream", root.path)
            if "error" not in walk:
                assert [list(e) for e in doc.upstream(root)] == walk["edges"], f"{short}: {root.path}"
