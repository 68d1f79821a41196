#!/usr/bin/env python3
"""What MaterialX 1.39.5's Document::validate says of documents, for the
tests that check edited documents stay valid for MaterialX.

Reads JSON from stdin: a list of document paths. Writes JSON to stdout: one
entry per document, [OK, MESSAGE] (validate()'s answer, against the
package's standard data libraries, loaded once, as the oracle script
mx_oracle.py loads them), or {"error": MSG} when the document does not read.
"""
import MaterialX as mx

from materialx_documents import answer_each_document


def main():
    lib = mx.createDocument()
    mx.loadLibraries(mx.getDefaultDataLibraryFolders(), mx.getDefaultDataSearchPath(), lib)

    def validate(doc):
        doc.setDataLibrary(lib)
        ok, message = doc.validate()
        return [bool(ok), message]

    answer_each_document(validate)


if __name__ == "__main__":
    main()
