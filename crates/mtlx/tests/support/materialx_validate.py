#!/usr/bin/env python3
"""What MaterialX 1.39.5's Document::validate says of documents, for the
tests that check edited documents stay valid for MaterialX.

Reads JSON from stdin: a list of document paths. Writes JSON to stdout: one
entry per document, [OK, MESSAGE] (validate()'s answer, against the
package's standard data libraries, loaded once, as the oracle script
mx_oracle.py loads them), or {"error": MSG} when the document does not read.
"""
import json
import sys

import MaterialX as mx


def main():
    lib = mx.createDocument()
    mx.loadLibraries(mx.getDefaultDataLibraryFolders(), mx.getDefaultDataSearchPath(), lib)
    out = []
    for path in json.load(sys.stdin):
        doc = mx.createDocument()
        try:
            mx.readFromXmlFile(doc, path)
        except Exception as e:
            out.append({"error": str(e)})
            continue
        doc.setDataLibrary(lib)
        ok, message = doc.validate()
        out.append([bool(ok), message])
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
