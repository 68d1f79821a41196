"""The Python section of the interface contract, answer by answer the
command line's."""

import json
import os

import pytest

import mtlx
from conftest import FIXTURES


def test_validate_is_mtlx_validate_json(cli, libraries):
    for name in ("tinted.mtlx", "invalid.mtlx", "cycle.mtlx", "grouping.mtlx"):
        path = FIXTURES / name
        doc = mtlx.read(path, library=libraries)
        got = [d.to_dict() for d in doc.validate()]
        want = cli.json("validate", path)[0]["diagnostics"]
        assert got == want, name


def test_diagnostic_fields():
    doc = mtlx.read(FIXTURES / "invalid.mtlx")
    [d] = doc.validate()
    assert isinstance(d, mtlx.Diagnostic)
    assert d.severity == "error"
    assert d.code == "MTLX-E101"
    assert d.element == "sum/in1"
    assert (d.line, d.column) == (7, 46)
    assert "missing" in d.message
    assert "MTLX-E101" in str(d) and "sum/in1" in repr(d)
    assert mtlx.read(FIXTURES / "tinted.mtlx").validate() == []


def test_getitem_gives_elements():
    doc = mtlx.read(FIXTURES / "tinted.mtlx")
    e = doc["pattern/scaled_uv/in2"]
    assert isinstance(e, mtlx.Element)
    assert e.path == "pattern/scaled_uv/in2"
    assert e.name == "in2"
    assert e.category == "input"
    assert e.type == "float"
    assert doc["pattern"].type == ""
    with pytest.raises(KeyError):
        doc["pattern/nothing"]
    with pytest.raises(KeyError):
        doc[""]


def test_nodedef_resolution(cli, libraries):
    doc = mtlx.read(FIXTURES / "tinted.mtlx", library=libraries)
    info = cli.json("info", FIXTURES / "tinted.mtlx")
    for path, nodedef in info["nodedefs"].items():
        got = doc[path].nodedef
        assert (got.name if got else None) == nodedef, path
    nd = doc["surface"].nodedef
    assert nd.category == "nodedef" and nd.in_library
    assert doc["tinted"].nodedef.path == "ND_tint_color3"
    assert not doc["tinted"].nodedef.in_library
    assert doc["base/value"].nodedef is None


def test_upstream_is_mtlx_traverse_upstream(cli, libraries):
    doc = mtlx.read(FIXTURES / "tinted.mtlx", library=libraries)
    for root in ("tinted_material", "pattern/mask", "tinted"):
        want = cli.json("traverse", FIXTURES / "tinted.mtlx", "--upstream", root)["edges"]
        got = doc.upstream(root)
        assert [list(e) for e in got] == want, root
        assert all(isinstance(e, tuple) and len(e) == 3 for e in got)
    edges = doc.upstream("tinted_material")
    assert edges[0] == ("surface", "tinted_material/surfaceshader", "tinted_material")
    assert doc.upstream("pattern/mask")[0] == ("pattern/noise", None, "pattern/mask")


def test_upstream_into_definitions_is_mtlx_traverse_upstream(cli, libraries):
    # Inside definitions the walk meets elements of the data library too,
    # whose ids are those of another arena than the document's.
    doc = mtlx.read(FIXTURES / "tinted.mtlx", library=libraries)
    want = cli.json("traverse", FIXTURES / "tinted.mtlx", "--upstream", "tinted_material", "--into-definitions")
    got = doc.upstream("tinted_material", into_definitions=True)
    assert [list(e) for e in got] == want["edges"]
    # the walk went into the library's implementation of standard_surface
    assert len(got) > 2 * len(doc.upstream("tinted_material"))


def test_short_walk_in_a_large_document_is_mtlx_traverse_upstream(cli, libraries, tmp_path):
    # A walk of a few edges among many elements, and one over all of them:
    # each path is right whether or not the walk shares it between edges.
    chain = "\n".join(
        f'  <add name="n{i}" type="float"><input name="in1" type="float" '
        + (f'nodename="n{i - 1}"' if i else 'value="1"')
        + ' /><input name="in2" type="float" value="2" /></add>'
        for i in range(400)
    )
    text = f"""<?xml version="1.0"?>
<materialx version="1.39">
{chain}
  <output name="short" type="float" nodename="n2" />
  <output name="long" type="float" nodename="n399" />
</materialx>
"""
    path = tmp_path / "chain.mtlx"
    path.write_text(text)
    doc = mtlx.read(path, library=libraries)
    for root, count in (("short", 3), ("long", 400)):
        want = cli.json("traverse", path, "--upstream", root)["edges"]
        got = doc.upstream(root)
        assert len(got) == count, root
        assert [list(e) for e in got] == want, root
    assert doc.upstream("short")[1] == ("n1", "n2/in1", "n2")


def test_upstream_bad_roots():
    doc = mtlx.read(FIXTURES / "tinted.mtlx")
    with pytest.raises(KeyError, match="no element 'nothing' in the document"):
        doc.upstream("nothing")
    with pytest.raises(ValueError, match="'pattern' is a nodegraph, not an output or a node"):
        doc.upstream("pattern")
    with pytest.raises(TypeError):
        doc.upstream(3)


def test_upstream_cycle_raises_with_the_edges_before_it():
    doc = mtlx.read(FIXTURES / "cycle.mtlx")
    with pytest.raises(mtlx.TraverseError, match="cycle") as caught:
        doc.upstream("out")
    assert caught.value.edges[0] == ("a", None, "out")


@pytest.mark.parametrize("all_nodegraphs", [False, True])
def test_flatten_is_mtlx_flatten(cli, libraries, all_nodegraphs):
    path = FIXTURES / "tinted.mtlx"
    doc = mtlx.read(path, library=libraries)
    doc.flatten(all_nodegraphs=all_nodegraphs)
    want = cli.text("flatten", path, *(["--all-nodegraphs"] if all_nodegraphs else []))
    assert doc.to_string() == want
    if all_nodegraphs:
        assert "pattern" not in doc
    else:
        assert "tinted" not in doc
    assert [d for d in doc.validate() if d.severity == "error"] == []


def test_to_string_is_mtlx_fmt(cli, libraries):
    for name in ("tinted.mtlx", "invalid.mtlx", "grouping.mtlx"):
        doc = mtlx.read(FIXTURES / name, library=libraries)
        assert doc.to_string() == cli.text("fmt", FIXTURES / name)


def test_write_is_atomic_and_complete(tmp_path):
    doc = mtlx.read(FIXTURES / "tinted.mtlx")
    target = tmp_path / "out.mtlx"
    target.write_text("old")
    doc.write(target)
    assert target.read_text() == doc.to_string()
    assert [p.name for p in tmp_path.iterdir()] == ["out.mtlx"]
    doc.write(str(tmp_path / "again.mtlx"))
    assert mtlx.read(tmp_path / "again.mtlx").to_string() == doc.to_string()
    with pytest.raises(OSError):
        doc.write(tmp_path / "no" / "such" / "folder.mtlx")


def test_shader_graph_public_inputs(cli, libraries):
    doc = mtlx.read(FIXTURES / "tinted.mtlx", library=libraries)
    want = cli.json("shadergraph", FIXTURES / "tinted.mtlx", "--element", "tinted_material")
    graph = doc.shader_graph("tinted_material")
    assert graph.public_inputs == want["public_inputs"]
    assert graph.to_dict() == want
    assert "surface/specular_roughness" in graph.public_inputs
    with pytest.raises(KeyError):
        doc.shader_graph("nothing")
    with pytest.raises(mtlx.ShaderGraphError):
        doc.shader_graph("pattern")


def test_to_mermaid_is_mtlx_graph(cli, libraries):
    doc = mtlx.read(FIXTURES / "tinted.mtlx", library=libraries)
    assert doc.to_mermaid() == cli.text("graph", FIXTURES / "tinted.mtlx", "--format", "mermaid")
    assert doc.to_mermaid("tinted_material") == cli.text(
        "graph", FIXTURES / "tinted.mtlx", "--format", "mermaid", "--root", "tinted_material"
    )
    assert doc.to_mermaid(root="pattern/mask").startswith("flowchart TD") or "graph" in doc.to_mermaid("pattern/mask")


def test_notebook_display():
    doc = mtlx.read(FIXTURES / "tinted.mtlx")
    svg = doc._repr_svg_()
    assert svg.lstrip().startswith("<svg") or svg.lstrip().startswith("<?xml")
    assert "pattern/noise" in svg
    html = doc._repr_html_()
    assert "<svg" in html
