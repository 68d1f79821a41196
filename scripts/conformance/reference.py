"""The `materialx` package the answers come from: its version, its data
libraries, and reading a document against them."""

import pathlib

import MaterialX as mx

VERSION = "1.39.5"


class WrongPackage(Exception):
    pass


def require_version():
    """The answers are MaterialX 1.39.5's; another release answers otherwise
    (validation messages, upgrades, generated uniforms)."""
    found = mx.getVersionString()
    if found != VERSION:
        raise WrongPackage(
            f"the materialx package here is {found}, the corpus needs {VERSION}: "
            f"python3 -m pip install materialx=={VERSION}"
        )


def package_root():
    """The folder holding the package's `libraries/`: the search path of its
    data libraries and of the shader source code they name."""
    return mx.getDefaultDataSearchPath()


def package_libraries():
    return pathlib.Path(package_root().asString()) / "libraries"


def load_libraries():
    """The standard data libraries in one document, shared by every
    document's reads (as `setDataLibrary` means them to be)."""
    library = mx.createDocument()
    mx.loadLibraries(mx.getDefaultDataLibraryFolders(), package_root(), library)
    return library


def read(path, library):
    """A document as MaterialX reads it (upgraded to 1.39 when older), its
    definitions looked up in `library` too."""
    doc = mx.createDocument()
    mx.readFromXmlFile(doc, str(path), mx.FileSearchPath())
    doc.setDataLibrary(library)
    return doc


def read_keeping_layout(path):
    """A document read with its comments and blank lines kept, alone: what
    writing it back losslessly must give."""
    options = mx.XmlReadOptions()
    options.readComments = True
    options.readNewlines = True
    doc = mx.createDocument()
    mx.readFromXmlFile(doc, str(path), mx.FileSearchPath(), options)
    return doc
