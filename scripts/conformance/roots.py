"""The elements that graph answers (traversal edges, signatures) start from."""

import MaterialX as mx


def is_compound(element):
    """A nodegraph of the document's own that implements no nodedef."""
    return element.isA(mx.NodeGraph) and not element.hasNodeDefString()


def graph_roots(doc):
    """In this order: outputs at document scope, the outputs of each
    compound nodegraph, material nodes at document scope. Only the
    document's own children count, never its data library's."""
    children = doc.getChildren()
    found = [c for c in children if c.isA(mx.Output)]
    for graph in filter(is_compound, children):
        found += graph.getOutputs()
    found += [c for c in children if c.isA(mx.Node) and c.getType() == "material"]
    return found
