"""The type stubs describe what the package has, and every public name has
a docstring for help()."""

import ast
import pathlib

import mtlx

STUBS = pathlib.Path(mtlx.__file__).with_suffix(".pyi")


def stub_classes():
    tree = ast.parse(STUBS.read_text())
    return {
        node.name: [f.name for f in node.body if isinstance(f, ast.FunctionDef)]
        for node in tree.body
        if isinstance(node, ast.ClassDef)
    }, {node.name for node in tree.body if isinstance(node, ast.FunctionDef)}


def test_stubs_name_what_exists():
    classes, functions = stub_classes()
    for name, methods in classes.items():
        runtime = getattr(mtlx, name)
        for method in methods:
            if method.startswith("__") and method not in ("__getitem__", "__iter__", "__len__", "__contains__"):
                continue
            assert hasattr(runtime, method), f"{name}.{method} is in the stubs only"
    for name in functions:
        assert callable(getattr(mtlx, name)), name
    assert set(mtlx.__all__) <= set(classes) | functions
    assert (STUBS.parent / "py.typed").is_file()


def test_public_names_have_docstrings():
    for name in mtlx.__all__:
        assert getattr(mtlx, name).__doc__, name
    for method in ("validate", "upstream", "flatten", "to_string", "write", "shader_graph", "to_mermaid"):
        assert getattr(mtlx.Document, method).__doc__, method
