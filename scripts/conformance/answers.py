"""MaterialX's answers about one document, part by part. Element paths are
MaterialX name paths (`graph/node/input`).

Each part reads the document afresh, since flattening changes it and no
part may see another's changes. A part that raises is answered with
`{"error": message}` in its place, so one document MaterialX cannot handle
leaves the others' answers intact.
"""

import MaterialX as mx
import MaterialX.PyMaterialXGenGlsl as genglsl
import MaterialX.PyMaterialXGenShader as genshader

from . import reference
from .roots import graph_roots, is_compound
from .signature import root_signatures


def path_or_none(element):
    return element.getNamePath() if element is not None else None


def nodes(doc):
    """Every node of the document, nested ones included, in document order."""
    return [e for e in doc.traverseTree() if e.isA(mx.Node)]


def read_part(doc, path):
    """The version after reading (older documents are upgraded), every
    element but the document as `[path, category, type]` in document order,
    and the document written back after a read that kept its comments and
    blank lines."""
    listed = [[e.getNamePath(), e.getCategory(), e.getAttribute("type")] for e in doc.traverseTree() if e != doc]
    return {
        "version": doc.getVersionString(),
        "elements": listed,
        "xml": mx.writeToXmlString(reference.read_keeping_layout(path)),
    }


def validate_part(doc, _path):
    """`Document.validate()` against the standard libraries: whether it
    passes, and its messages one per line."""
    ok, report = doc.validate()
    return {"ok": bool(ok), "messages": [line for line in report.splitlines() if line.strip()]}


def nodedefs_part(doc, _path):
    """Node path -> the name of the nodedef `Node.getNodeDef()` picks, or
    null when it finds none."""
    answer = {}
    for node in nodes(doc):
        nodedef = node.getNodeDef()
        answer[node.getNamePath()] = nodedef.getName() if nodedef is not None else None
    return answer


def upstream_part(doc, _path):
    """Root path -> the edges `traverseGraph` yields from it, each
    `[upstream, connecting, downstream]` (null where an edge has none). A
    traversal MaterialX stops with an exception (a cycle) ends with the edge
    `["error", message, null]` after those it gave."""
    answer = {}
    for root in graph_roots(doc):
        edges = []
        try:
            for edge in root.traverseGraph():
                edges.append([
                    path_or_none(edge.getUpstreamElement()),
                    path_or_none(edge.getConnectingElement()),
                    path_or_none(edge.getDownstreamElement()),
                ])
        except Exception as stopped:
            edges.append(["error", str(stopped), None])
        answer[root.getNamePath()] = edges
    return answer


def downstream_part(doc, _path):
    """Node path -> the sorted paths of the ports `getDownstreamPorts` says
    it feeds."""
    return {node.getNamePath(): sorted(p.getNamePath() for p in node.getDownstreamPorts()) for node in nodes(doc)}


def ports_part(doc, _path):
    """Renderable element path -> the sorted paths of the public uniforms
    (the pixel stage's `PublicUniforms` block) of the GLSL shader MaterialX
    generates for it; `{"error": message}` where generation fails."""
    generator = genglsl.GlslShaderGenerator.create()
    context = genshader.GenContext(generator)
    context.registerSourceCodeSearchPath(reference.package_root())
    answer = {}
    for element in genshader.findRenderableElements(doc):
        try:
            shader = generator.generate(element.getName(), element, context)
            uniforms = shader.getStage("pixel").getUniformBlock("PublicUniforms")
            answer[element.getNamePath()] = sorted(uniforms[i].getPath() for i in range(uniforms.size()))
        except Exception as failed:
            answer[element.getNamePath()] = {"error": str(failed)}
    return answer


def flatten_part(doc, _path):
    """What each root must compute once flattened (its deep signature in
    the document as read), then how MaterialX's own `flattenSubgraphs` (of
    the document and of each compound nodegraph) fares: how many elements
    it leaves, whether the result validates, and how many roots then have
    their wanted signature."""
    wanted = root_signatures(doc, deep=True)
    doc.flattenSubgraphs()
    for graph in filter(is_compound, doc.getChildren()):
        graph.flattenSubgraphs()
    got = root_signatures(doc)
    return {
        "signatures": wanted,
        "materialx_elements": sum(1 for e in doc.traverseTree() if e != doc),
        "materialx_valid": bool(doc.validate()[0]),
        "materialx_roots_equal": sum(1 for root, h in wanted.items() if got.get(root) == h),
    }


# In the order they run; flattening, which changes its copy most, last.
PARTS = {
    "read": read_part,
    "validate": validate_part,
    "nodedefs": nodedefs_part,
    "upstream": upstream_part,
    "downstream": downstream_part,
    "ports": ports_part,
    "flatten": flatten_part,
}


def answers(path, library):
    """Every part's answer about the document at `path`, and the version of
    MaterialX that gave them."""
    result = {"materialx": mx.getVersionString()}
    for name, part in PARTS.items():
        doc = reference.read(path, library)
        try:
            result[name] = part(doc, path)
        except Exception as failed:
            result[name] = {"error": str(failed)}
    return result
