"""Reading: files, strings, libraries, and every way reading can fail."""

import os
import pathlib

import pytest

import mtlx
from conftest import FIXTURES


def test_read_file_with_default_libraries():
    doc = mtlx.read(FIXTURES / "tinted.mtlx")
    assert isinstance(doc, mtlx.Document)
    assert doc.has_library
    assert doc.version == "1.39"
    assert doc.path.endswith("tinted.mtlx")
    # the standard library resolves the standard nodes
    assert doc["surface"].nodedef.name == "ND_standard_surface_surfaceshader"


def test_read_takes_str_and_pathlike(libraries):
    a = mtlx.read(str(FIXTURES / "tinted.mtlx"), library=libraries)
    b = mtlx.read(pathlib.Path(FIXTURES / "tinted.mtlx"), library=[pathlib.Path(d) for d in libraries])
    assert a.to_string() == b.to_string()


def test_read_string_is_read(libraries):
    text = (FIXTURES / "tinted.mtlx").read_text()
    doc = mtlx.read_string(text, library=libraries)
    assert doc.path is None
    assert doc.to_string() == text
    assert doc["tinted"].nodedef.name == "ND_tint_color3"


def test_library_replaces_the_defaults(tmp_path):
    # An empty library folder: nothing resolves, not even standard nodes.
    doc = mtlx.read(FIXTURES / "tinted.mtlx", library=[tmp_path])
    assert doc["surface"].nodedef is None
    # the document's own definitions still do
    assert doc["tinted"].nodedef.name == "ND_tint_color3"


def test_library_is_one_folder_or_a_list_or_tuple_of_them(libraries, tmp_path):
    # one folder, as a str or a path: an empty one, where nothing resolves
    for one in (tmp_path, str(tmp_path)):
        assert mtlx.read(FIXTURES / "tinted.mtlx", library=one)["surface"].nodedef is None
    for many in (list(libraries), tuple(libraries), [pathlib.Path(d) for d in libraries]):
        assert mtlx.read(FIXTURES / "tinted.mtlx", library=many)["surface"].nodedef.in_library
    # includes looked up in one folder, or in a tuple of them
    for search_path in (FIXTURES / "parts", (str(FIXTURES / "parts"),)):
        doc = mtlx.read(FIXTURES / "including.mtlx", library=libraries, search_path=search_path)
        assert doc["colour"].category == "constant"


def test_missing_library_folder_is_a_read_error(tmp_path):
    with pytest.raises(mtlx.ReadError, match="library folder not found"):
        mtlx.read(FIXTURES / "tinted.mtlx", library=[tmp_path / "nowhere"])


def test_malformed_xml_raises_read_error_with_position():
    with pytest.raises(mtlx.ReadError) as caught:
        mtlx.read(FIXTURES / "malformed.mtlx")
    err = caught.value
    assert isinstance(err, ValueError)
    assert (err.line, err.column) == (5, 3)
    assert "</constnt> closes <constant>" in str(err)
    assert err.path.endswith("malformed.mtlx")


def test_malformed_string_raises_read_error_with_position():
    with pytest.raises(mtlx.ReadError) as caught:
        mtlx.read_string('<?xml version="1.0"?>\n<materialx version="1.39">\n  <constant name="c" type="float"\n')
    assert caught.value.line == 4 or caught.value.line == 3
    assert caught.value.column is not None


def test_missing_file_raises_read_error(tmp_path):
    with pytest.raises(mtlx.ReadError) as caught:
        mtlx.read(tmp_path / "absent.mtlx")
    assert caught.value.line is None and caught.value.column is None
    assert "absent.mtlx" in str(caught.value)


def test_not_materialx_raises_read_error():
    with pytest.raises(mtlx.ReadError):
        mtlx.read_string("<html><body/></html>")


def test_wrong_argument_types():
    with pytest.raises(TypeError):
        mtlx.read(42)
    with pytest.raises(TypeError):
        mtlx.read_string(None)
    with pytest.raises(TypeError):
        mtlx.read(FIXTURES / "tinted.mtlx", library=[1, 2])
    with pytest.raises(TypeError):
        mtlx.read(FIXTURES / "tinted.mtlx", search_path=[3.5])


def test_search_path_finds_includes(libraries):
    with pytest.raises(mtlx.ReadError):
        mtlx.read(FIXTURES / "including.mtlx", library=libraries)
    doc = mtlx.read(FIXTURES / "including.mtlx", library=libraries, search_path=[FIXTURES / "parts"])
    assert doc["colour"].category == "constant"
    # written back as read: the include directive, not what it brought in
    assert '<xi:include href="colour.mtlx" />' in doc.to_string()
    assert 'name="colour"' in doc.to_string(inline_includes=True)


def test_no_libraries_anywhere_warns(monkeypatch, tmp_path):
    monkeypatch.setenv("MTLX_LIBRARY_PATH", str(tmp_path / "none"))
    monkeypatch.setattr(mtlx, "_materialx_libraries", lambda: None)
    assert mtlx.default_libraries() == []
    with pytest.warns(RuntimeWarning, match="no data libraries found"):
        doc = mtlx.read(FIXTURES / "tinted.mtlx")
    assert not doc.has_library


def test_default_libraries_follow_the_library_path(monkeypatch, libraries):
    monkeypatch.setenv("MTLX_LIBRARY_PATH", os.pathsep.join(libraries))
    assert mtlx.default_libraries() == list(libraries)


def test_materialx_package_libraries_are_the_fallback(monkeypatch, tmp_path):
    pytest.importorskip("MaterialX")
    monkeypatch.setenv("MTLX_LIBRARY_PATH", str(tmp_path / "none"))
    found = mtlx.default_libraries()
    assert len(found) == 1 and found[0].endswith(os.path.join("MaterialX", "libraries"))
    assert mtlx.read(FIXTURES / "tinted.mtlx")["surface"].nodedef is not None
