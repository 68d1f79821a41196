"""MaterialX documents in Python: read, validate, traverse, flatten, edit and
draw ``.mtlx`` files in process, with the answers of the ``mtlx`` command line.

    >>> import mtlx
    >>> doc = mtlx.read("material.mtlx")
    >>> [d.code for d in doc.validate()]
    []
    >>> doc.upstream("SR_brass")            # (upstream, connecting, downstream)
    [('image1', 'SR_brass/base_color', 'SR_brass'), ...]
    >>> doc.flatten()
    >>> doc.write("flat.mtlx")

Documents are read against MaterialX's standard data libraries: by default
those the repository's set-up script installs (``$MTLX_LIBRARY_PATH``, else
``~/.local/share/mtlx/libraries``), else those an installed ``materialx``
package ships (``MaterialX/libraries``); ``library=[folder, ...]`` replaces
them, as ``--library`` does.
"""

from __future__ import annotations

import importlib.util
import os
import warnings
from typing import Iterable, List, Optional, Sequence, Union

from . import _native
from ._native import (
    Attributes,
    ConnectionError,
    Diagnostic,
    Document,
    EditError,
    Element,
    FileReport,
    ForeignElementError,
    Graph,
    ReadError,
    ShaderGraph,
    ShaderGraphError,
    StaleElementError,
    TraverseError,
)

__all__ = [
    "Attributes",
    "ConnectionError",
    "Diagnostic",
    "Document",
    "EditError",
    "Element",
    "FileReport",
    "ForeignElementError",
    "Graph",
    "ReadError",
    "ShaderGraph",
    "ShaderGraphError",
    "StaleElementError",
    "TraverseError",
    "clear_library_cache",
    "default_libraries",
    "from_materialx",
    "read",
    "read_string",
    "validate_files",
]

PathLike = Union[str, "os.PathLike[str]"]

# Where the exception's position is unknown, it still has the attributes.
ReadError.line = None
ReadError.column = None
ReadError.path = None
TraverseError.edges = []


def _materialx_libraries() -> Optional[str]:
    """The ``libraries`` folder of an installed ``materialx`` package, found
    without importing it (importing MaterialX takes a while)."""
    try:
        spec = importlib.util.find_spec("MaterialX")
    except (ImportError, ValueError):
        return None
    if spec is None or not spec.submodule_search_locations:
        return None
    for location in spec.submodule_search_locations:
        folder = os.path.join(location, "libraries")
        if os.path.isfile(os.path.join(folder, "stdlib", "stdlib_defs.mtlx")):
            return folder
    return None


def default_libraries() -> List[str]:
    """The data-library folders used when ``library`` is not given: those of
    the command line's search (``$MTLX_LIBRARY_PATH``, else
    ``$XDG_DATA_HOME/mtlx/libraries``, where the set-up script installs them)
    that exist, else the ``libraries`` folder of an installed ``materialx``
    package; an empty list when there are none."""
    found = [str(d) for d in _native.default_library_dirs() if os.path.isdir(d)]
    if found:
        return found
    shipped = _materialx_libraries()
    return [shipped] if shipped else []


def _library_dirs(library: Optional[Union[PathLike, Iterable[PathLike]]]) -> List[str]:
    if library is None:
        found = default_libraries()
        if not found:
            looked = ", ".join(str(d) for d in _native.default_library_dirs())
            warnings.warn(
                f"no data libraries found (looked in {looked}, and for an installed materialx package); "
                "run the set-up script or pass library=[DIR]",
                RuntimeWarning,
                stacklevel=3,
            )
        return found
    # A list first: telling it from an os.PathLike (an abstract class) takes
    # longer than the rest of this, once per read.
    if not isinstance(library, (list, tuple)) and isinstance(library, (str, bytes, os.PathLike)):
        return [os.fsdecode(library)]
    dirs = []
    for folder in library:
        if not isinstance(folder, (str, bytes, os.PathLike)):
            raise TypeError(f"library folders are paths, not {type(folder).__name__}")
        dirs.append(os.fsdecode(folder))
    return dirs


def _paths(values: Optional[Iterable[PathLike]], what: str) -> List[str]:
    if values is None:
        return []
    if not isinstance(values, (list, tuple)) and isinstance(values, (str, bytes, os.PathLike)):
        return [os.fsdecode(values)]
    out = []
    for v in values:
        if not isinstance(v, (str, bytes, os.PathLike)):
            raise TypeError(f"{what} entries are paths, not {type(v).__name__}")
        out.append(os.fsdecode(v))
    return out


def read(
    path: PathLike,
    *,
    library: Optional[Iterable[PathLike]] = None,
    search_path: Optional[Iterable[PathLike]] = None,
) -> Document:
    """Reads the document in file ``path``, its ``xi:include``\\ s resolved
    (also through the folders of ``search_path``), against the data libraries
    of ``library`` (a list of folders laid out like MaterialX's
    ``libraries/``; by default :func:`default_libraries`). Documents older
    than 1.39 are upgraded, as MaterialX upgrades them.

    Raises :class:`ReadError` (a ``ValueError``) when the file cannot be read
    or is not well-formed; its ``line`` and ``column`` say where."""
    if not isinstance(path, (str, bytes, os.PathLike)):
        raise TypeError(f"path must be a str or os.PathLike, not {type(path).__name__}")
    return _native.read_file(os.fsdecode(path), _library_dirs(library), _paths(search_path, "search_path"))


def read_string(text: str, *, library: Optional[Iterable[PathLike]] = None) -> Document:
    """Reads a document from the XML ``text`` (see :func:`read`)."""
    if isinstance(text, bytes):
        text = text.decode("utf-8")
    if not isinstance(text, str):
        raise TypeError(f"text must be a str, not {type(text).__name__}")
    return _native.read_string(text, "<string>", _library_dirs(library))


def validate_files(
    paths: Sequence[PathLike],
    jobs: Optional[int] = None,
    *,
    library: Optional[Iterable[PathLike]] = None,
    strict: bool = False,
) -> List[FileReport]:
    """Validates many files in parallel (on ``jobs`` threads, all cores by
    default) against one load of the libraries, as ``mtlx validate FILE...``
    does: one :class:`FileReport` per file, in the order given. A file that
    cannot be read gets one ``MTLX-E000`` diagnostic instead of an exception."""
    if jobs is not None and (not isinstance(jobs, int) or isinstance(jobs, bool) or jobs < 1):
        raise ValueError(f"jobs must be a positive int or None, not {jobs!r}")
    return _native.validate_files(_paths(paths, "paths"), _library_dirs(library), jobs, bool(strict))


def clear_library_cache() -> None:
    """Forgets the data libraries loaded so far (they are loaded once per set
    of folders); the next read loads them again from disk."""
    _native.clear_library_cache()


def from_materialx(mx_doc, *, library: Optional[Iterable[PathLike]] = None) -> Document:
    """A :class:`Document` of a ``MaterialX.Document`` (through its XML)."""
    import MaterialX as mx

    if not isinstance(mx_doc, mx.Document):
        raise TypeError(f"expected a MaterialX.Document, not {type(mx_doc).__name__}")
    return read_string(mx.writeToXmlString(mx_doc), library=library)
