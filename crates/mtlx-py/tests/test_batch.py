"""validate_files, and MaterialX interop."""

import pytest

import mtlx
from conftest import FIXTURES, require_materialx


def test_validate_files_is_mtlx_validate(cli, libraries):
    files = [FIXTURES / n for n in ("tinted.mtlx", "invalid.mtlx", "malformed.mtlx", "cycle.mtlx")]
    reports = mtlx.validate_files(files, jobs=2, library=libraries)
    assert [r.to_dict() for r in reports] == cli.json("validate", *files)
    assert [r.ok for r in reports] == [True, False, False, False]
    assert reports[2].diagnostics[0].code == "MTLX-E000"
    assert (reports[2].diagnostics[0].line, reports[2].diagnostics[0].column) == (5, 3)
    assert reports[0].file == str(files[0])


def test_validate_files_strict_and_missing(tmp_path):
    reports = mtlx.validate_files([tmp_path / "absent.mtlx", FIXTURES / "tinted.mtlx"], strict=True)
    assert not reports[0].ok and reports[0].diagnostics[0].code == "MTLX-E000"
    assert reports[1].ok
    assert mtlx.validate_files([]) == []


def test_validate_files_arguments():
    with pytest.raises(ValueError):
        mtlx.validate_files([FIXTURES / "tinted.mtlx"], jobs=0)
    with pytest.raises(ValueError):
        mtlx.validate_files([FIXTURES / "tinted.mtlx"], jobs="2")
    with pytest.raises(TypeError):
        mtlx.validate_files([1])


def test_from_and_to_materialx(libraries):
    mx = require_materialx()
    mx_doc = mx.createDocument()
    mx.readFromXmlFile(mx_doc, str(FIXTURES / "tinted.mtlx"))
    doc = mtlx.from_materialx(mx_doc, library=libraries)
    assert doc["tinted"].nodedef.name == "ND_tint_color3"
    assert doc.upstream("tinted_material")[0] == ("surface", "tinted_material/surfaceshader", "tinted_material")
    back = doc.to_materialx()
    assert isinstance(back, mx.Document)
    assert back.getChild("tinted").getCategory() == "tint"
    assert mx.writeToXmlString(back) == mx.writeToXmlString(mx_doc)
    with pytest.raises(TypeError):
        mtlx.from_materialx("not a document")
