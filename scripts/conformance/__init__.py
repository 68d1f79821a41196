"""Builds the conformance corpus the tests read: MaterialX 1.39.5's data
libraries and test documents, and MaterialX's own answers about each
document, computed with the `materialx` Python package (its reference C++
library through the bindings).

Modules: `reference` (the package, its libraries, reading a document),
`roots` (which elements a graph answer starts from), `signature` (the
semantic hash of what a root computes), `answers` (every part of a
document's answers), `layout` (the corpus folder), `compare` (answers
against another set), `cli` (the command line).
"""
