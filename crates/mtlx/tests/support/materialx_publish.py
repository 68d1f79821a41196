#!/usr/bin/env python3
"""What MaterialX 1.39.5's Document::addNodeDefFromGraph makes of each
compound nodegraph, for the publishing conformance test.

Reads JSON from stdin: a list of document paths. Writes JSON to stdout: one
object per document, mapping the name of each document-scope nodegraph that
implements no nodedef to the nodedef MaterialX makes from it:
{"inputs": [[NAME, TYPE, VALUE|null], ...] (VALUE: the `value` attribute as written), "outputs": [[NAME, TYPE, VALUE|null], ...],
 "output_attributes": [PORT, ...]} (the ports left with an `output`
attribute), or {"error": MSG} when it throws. Each graph is published as
node category "pub_<graph>", nodedef "ND_pub_<graph>", graph "NG_pub_<graph>".
"""
import MaterialX as mx

from materialx_documents import answer_each_document


def ports(elements):
    return [[p.getName(), p.getType(), p.getAttribute("value") if p.hasAttribute("value") else None] for p in elements]


def publish(doc, graph):
    name = graph.getName()
    try:
        nodedef = doc.addNodeDefFromGraph(graph, "ND_pub_" + name, "pub_" + name, "NG_pub_" + name)
    except Exception as e:
        return {"error": str(e)}
    return {
        "inputs": ports(nodedef.getInputs()),
        "outputs": ports(nodedef.getOutputs()),
        "output_attributes": [p.getName() for p in nodedef.getChildren() if p.hasAttribute("output")],
    }


def publish_all(doc):
    graphs = [g for g in doc.getNodeGraphs() if not g.hasNodeDefString()]
    return {g.getName(): publish(doc, g) for g in graphs}


def main():
    answer_each_document(publish_all)


if __name__ == "__main__":
    main()
