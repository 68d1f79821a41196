"""Pythonic views: elements, their attributes and connections, iteration."""

import pytest

import mtlx
from conftest import FIXTURES


@pytest.fixture
def doc():
    return mtlx.read(FIXTURES / "tinted.mtlx")


def test_document_scope_views(doc):
    assert [e.name for e in doc.nodes()] == ["base", "tinted", "surface", "tinted_material"]
    assert [e.name for e in doc.nodegraphs()] == ["NG_tint_color3", "pattern"]
    assert [e.name for e in doc.materials()] == ["tinted_material"]
    assert [e.name for e in doc.nodedefs()] == ["ND_tint_color3"]
    assert [e.path for e in doc.roots()] == ["pattern/mask", "tinted_material"]
    assert [e.name for e in doc] == ["ND_tint_color3", "NG_tint_color3", "pattern", "base", "tinted", "surface", "tinted_material"]
    assert len(doc) == 7
    assert doc.elements()[0].path == "ND_tint_color3"
    assert len(doc.elements()) == 28
    assert "pattern/noise" in doc and "pattern/none" not in doc
    assert doc.get("pattern/none") is None and doc.get("pattern/none", 5) == 5
    assert doc.get("pattern/noise").category == "noise2d"
    assert repr(doc).startswith("<mtlx.Document '") and "tinted.mtlx" in repr(doc)


def test_element_tree(doc):
    graph = doc["pattern"]
    assert [c.name for c in graph] == ["scale", "uv", "scaled_uv", "noise", "mask"]
    assert len(graph) == 5
    assert [i.name for i in graph.inputs] == ["scale"]
    assert [o.name for o in graph.outputs] == ["mask"]
    assert [n.name for n in graph.nodes()] == ["uv", "scaled_uv", "noise"]
    assert graph["noise"].path == "pattern/noise"
    assert "noise" in graph
    with pytest.raises(KeyError):
        graph["nope"]
    assert graph["noise"].parent == graph
    assert graph.parent is None
    assert graph["noise"].document is not None
    assert repr(graph["noise"]) == "<mtlx.Element noise2d 'pattern/noise'>"
    assert (graph.line, graph.column) == (18, 3)
    assert graph["scale"].value == "4.0"


def test_elements_compare_and_hash(doc):
    a, b = doc["pattern/noise"], doc["pattern/noise"]
    assert a == b and hash(a) == hash(b)
    assert a != doc["pattern/uv"]
    assert len({a, b, doc["pattern/uv"]}) == 2
    other = mtlx.read(FIXTURES / "tinted.mtlx")
    assert a != other["pattern/noise"]


def test_attributes_are_an_ordered_live_mapping(doc):
    inp = doc["tinted/amount"]
    attrs = inp.attributes
    assert list(attrs) == ["name", "type", "nodegraph", "output"] or list(attrs) == ["type", "nodegraph", "output"]
    assert attrs["nodegraph"] == "pattern"
    assert dict(attrs.items())["output"] == "mask"
    assert attrs.get("value") is None and attrs.get("value", "x") == "x"
    assert "type" in attrs and "value" not in attrs
    assert len(attrs) == len(attrs.keys()) == len(attrs.values())
    with pytest.raises(KeyError):
        attrs["value"]
    attrs["doc"] = "the mask"
    assert list(attrs)[-1] == "doc" and inp.get("doc") == "the mask"
    del attrs["doc"]
    assert "doc" not in attrs
    with pytest.raises(KeyError):
        del attrs["doc"]
    with pytest.raises(TypeError):
        attrs["value"] = 0.5
    assert attrs == {k: v for k, v in attrs.items()}
    assert "'nodegraph': 'pattern'" in repr(attrs)
    # an attribute edit moves no element: handles stay current
    assert inp.is_current
    assert "the mask" not in doc.to_string()


def test_attribute_edits_are_written(doc):
    doc["surface/specular_roughness"].set_attribute("value", "0.35")
    assert 'name="specular_roughness" type="float" value="0.35"' in doc.to_string()
    assert doc["surface/specular_roughness"].remove_attribute("value")
    assert not doc["surface/specular_roughness"].remove_attribute("value")
    # `name` renames, and a taken name is refused
    with pytest.raises(mtlx.EditError, match="already taken"):
        doc["surface"].set_attribute("name", "base")
    doc["surface"].attributes["name"] = "shader"
    assert doc["tinted_material/surfaceshader"].get("nodename") == "surface"
    assert "shader" in doc and "surface" not in doc


def test_connections(doc):
    assert doc["tinted/in"].connection == doc["base"]
    assert doc["tinted/amount"].connection == doc["pattern/mask"]
    assert doc["pattern/scaled_uv/in2"].connection == doc["pattern/scale"]
    assert doc["pattern/mask"].connection == doc["pattern/noise"]
    assert doc["surface/specular_roughness"].connection is None
    assert doc["base"].connection is None
    # inside a functional graph the interface is the nodedef's
    iface = doc["NG_tint_color3/scaled/in1"].connection
    assert iface.path == "ND_tint_color3/in"


def test_broken_connection_raises():
    doc = mtlx.read(FIXTURES / "invalid.mtlx")
    with pytest.raises(mtlx.ConnectionError, match="no node 'missing'"):
        doc["sum/in1"].connection


def test_library_elements(doc):
    nd = doc["surface"].nodedef
    assert nd.in_library and nd.document is None
    assert nd["base_color"].type == "color3"
    assert nd.is_current
    with pytest.raises(mtlx.EditError, match="data library"):
        nd.set_attribute("doc", "x")
    with pytest.raises(mtlx.ForeignElementError):
        doc.upstream(nd)


def test_downstream(cli, libraries):
    path = FIXTURES / "tinted.mtlx"
    doc = mtlx.read(path, library=libraries)
    for root in ("pattern", "base", "pattern/uv", "tinted"):
        want = cli.json("traverse", path, "--downstream", root)
        assert doc.downstream_ports(root) == want["ports"], root
        assert [list(e) for e in doc.downstream(root)] == want["edges"], root
    assert doc.downstream_ports("pattern") == ["tinted/amount"]
    with pytest.raises(ValueError, match="not a node or a nodegraph"):
        doc.downstream("pattern/mask")


def test_elements_as_targets(doc):
    assert doc.upstream(doc["tinted_material"]) == doc.upstream("tinted_material")
    assert doc.shader_graph(doc["tinted_material"]).public_inputs == doc.shader_graph("tinted_material").public_inputs
