#!/usr/bin/env python3
"""What MaterialX 1.39.5 makes of value strings, for the value conformance test.

Reads JSON from stdin: [{"file": PATH, "values": [[TYPE, TEXT], ...]}, ...].
Writes JSON to stdout: one list per file, one entry per value: the canonical
string (Value::createValueFromStrings(TEXT, TYPE, doc.getTypeDef(TYPE))
->getValueString()), null when MaterialX rejects the text, or {"error": MSG}
when it throws. Each file is read so that its typedefs (structs) are known.
"""
import json
import sys

import MaterialX as mx


def canonical(doc, type_name, text):
    try:
        value = mx.Value.createValueFromStrings(text, type_name, doc.getTypeDef(type_name))
    except Exception as e:  # MaterialX throws for malformed struct values
        return {"error": str(e)}
    return None if value is None else value.getValueString()


def main():
    out = []
    for entry in json.load(sys.stdin):
        doc = mx.createDocument()
        mx.readFromXmlFile(doc, entry["file"])
        out.append([canonical(doc, t, s) for t, s in entry["values"]])
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
