"""Edits, each the command line's, and what they do to element handles."""

import threading

import pytest

import mtlx
from conftest import FIXTURES

TINTED = FIXTURES / "tinted.mtlx"
GROUPING = FIXTURES / "grouping.mtlx"


def test_flatten_selectors_are_the_command_lines(cli, libraries):
    doc = mtlx.read(TINTED, library=libraries)
    done = doc.flatten(nodes=["tinted"])
    assert done["nodes_flattened"] == 1
    assert doc.to_string() == cli.text("flatten", TINTED, "--node", "tinted")
    doc = mtlx.read(TINTED, library=libraries)
    done = doc.flatten(nodegraphs=[doc["pattern"]])
    assert done["nodegraphs_dissolved"] == 1
    assert doc.to_string() == cli.text("flatten", TINTED, "--nodegraph", "pattern")


def test_flatten_refuses_bad_selectors_before_changing_anything():
    doc = mtlx.read(TINTED)
    before = doc.to_string()
    with pytest.raises(KeyError, match="no node 'nothing' in the document"):
        doc.flatten(nodes=["tinted", "nothing"])
    with pytest.raises(ValueError, match="'pattern' is not a node"):
        doc.flatten(nodes=["pattern"])
    with pytest.raises(TypeError):
        doc.flatten(nodes="tinted")
    assert doc.to_string() == before
    assert doc["tinted"].is_current


def test_group_is_mtlx_group(cli, libraries):
    doc = mtlx.read(GROUPING, library=libraries)
    graph = doc.group(["graph/one", "graph/doubled"], "inner")
    assert graph.path == "graph/inner" and graph.category == "nodegraph"
    assert doc.to_string() == cli.text("group", GROUPING, "--nodes", "graph/one,graph/doubled", "--name", "inner")
    with pytest.raises(KeyError):
        doc.group(["graph/one"], "again")


def test_group_refusal_is_an_edit_error():
    doc = mtlx.read(GROUPING)
    with pytest.raises(mtlx.EditError):
        doc.group(["graph/one"], "offset")


def test_interface_edits_are_mtlx_interfaces(cli, libraries):
    doc = mtlx.read(GROUPING, library=libraries)
    port = doc.publish_input("graph/offset/in2", "shift")
    assert port.path == "graph/shift"
    assert doc.to_string() == cli.text("interface", GROUPING, "--publish", "graph/offset/in2", "--as", "shift")
    assert doc.rename_port("graph/shift", "bias") == 1
    assert doc["graph/offset/in2"].get("interfacename") == "bias"
    assert doc.unpublish_input("graph/bias") == 1
    assert doc["graph/offset/in2"].value == "0.25"
    with pytest.raises(KeyError, match="no port"):
        doc.unpublish_input("graph/bias")
    with pytest.raises(mtlx.EditError):
        doc.publish_input("graph/offset/in1", "gain")  # the name is taken
    with pytest.raises(ValueError):
        doc.publish_input("no_slash")


def test_publish_is_mtlx_publish(cli, libraries):
    doc = mtlx.read(GROUPING, library=libraries)
    done = doc.publish("graph", "offset_gain", nodegroup="math", version="1.0")
    assert done["nodedef"].path == "ND_offset_gain"
    assert done["nodegraph"].get("nodedef") == "ND_offset_gain"
    assert done["instance"] is None
    want = cli.text("publish", GROUPING, "--nodegraph", "graph", "--node", "offset_gain", "--nodegroup", "math", "--version", "1.0")
    assert doc.to_string() == want
    with pytest.raises(mtlx.EditError):
        doc.publish("NG_offset_gain" if "NG_offset_gain" in doc else done["nodegraph"].path, "again")


def test_complete_and_minimize_are_mtlx_completes(cli, libraries):
    doc = mtlx.read(TINTED, library=libraries)
    added = doc.complete()
    assert added["inputs_added"] > 10
    assert doc.to_string() == cli.text("complete", TINTED)
    removed = doc.minimize()
    assert removed["inputs_removed"] >= added["inputs_added"]
    fresh = mtlx.read(TINTED, library=libraries)
    fresh.minimize()
    assert fresh.to_string() == cli.text("complete", TINTED, "--minimize")


def test_handles_go_stale_after_edits():
    doc = mtlx.read(TINTED)
    node = doc["tinted"]
    inp = doc["tinted/in"]
    attrs = inp.attributes
    doc.flatten()
    assert not node.is_current
    for action in (
        lambda: node.path,
        lambda: node.nodedef,
        lambda: inp.connection,
        lambda: attrs["nodename"],
        lambda: list(node),
        lambda: doc.upstream(node),
    ):
        with pytest.raises(mtlx.StaleElementError, match="edited since"):
            action()
    assert "stale" in repr(node)
    # looked up again, they answer
    assert doc["base"].is_current and doc["base"].path == "base"


def test_foreign_handles_are_refused():
    a, b = mtlx.read(TINTED), mtlx.read(TINTED)
    with pytest.raises(mtlx.ForeignElementError, match="another document"):
        b.upstream(a["tinted_material"])
    with pytest.raises(mtlx.ForeignElementError):
        b.flatten(nodes=[a["tinted"]])
    with pytest.raises(mtlx.ForeignElementError):
        b.group([a["base"]], "g")
    # neither document changed
    assert a.to_string() == b.to_string() == TINTED.read_text()


def test_dropped_documents_leave_working_handles():
    node = mtlx.read(TINTED)["pattern/noise"]  # the document is only held by its handles
    assert node.path == "pattern/noise"
    assert node.document["pattern"].category == "nodegraph"


def test_threads_share_a_document():
    doc = mtlx.read(TINTED)
    want = doc.upstream("tinted_material")
    results, errors = [], []

    def work():
        try:
            for _ in range(50):
                results.append(doc.upstream("tinted_material") == want and doc.validate() == [])
        except Exception as err:  # noqa: BLE001: any error fails the test below
            errors.append(err)

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors and len(results) == 200 and all(results)
