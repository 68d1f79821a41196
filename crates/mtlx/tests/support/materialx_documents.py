"""What the MaterialX scripts beside this file share: the request they read
(a JSON list of document paths on stdin) and the answer they write (a JSON
list on stdout, one entry per document)."""
import json
import sys

import MaterialX as mx


def answer_each_document(answer):
    """Reads each document of the request with MaterialX and writes
    answer(doc) for it, or {"error": MSG} for a document that does not read."""
    out = []
    for path in json.load(sys.stdin):
        doc = mx.createDocument()
        try:
            mx.readFromXmlFile(doc, path)
        except Exception as e:
            out.append({"error": str(e)})
            continue
        out.append(answer(doc))
    json.dump(out, sys.stdout)
