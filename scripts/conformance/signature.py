"""The semantic signature of what a root computes: a hash that ignores
element names and the order elements are written in, so that a document
and its flattened, grouped or completed forms can be compared root by root.

The Rust tests compute the same hash over mtlx's own model
(crates/mtlx/tests/support/signature.rs); every text hashed below must be
spelled exactly as there, since the two meet only in the golden answers.

What gets hashed:

- a node: `(category type nodedef name=H ...)` over the union of the inputs
  it declares and those of its nodedef, sorted by name; `nodedef` is `?`
  when MaterialX finds none. An input the node leaves out hashes as its
  nodedef default. A multi-output node's hash carries `.output` for the
  output a port is connected to; a single-output node's does not, so naming
  its one output or not is alike.
- a port connected to a node: `node:` + the node's hash, hashed again; to
  a nodegraph or document output: that output's hash, so that passing a
  value through a graph's boundary changes nothing.
- a port bound to an interface input: what that interface input carries.
- a value: `v:type:value`, the value's comma-separated parts trimmed, an
  empty numeric value as its type's zero and an empty boolean as false (as
  the shader generators take them).
- a `defaultgeomprop`: the geometric-property node it implies (the
  geompropdef's category, with its `space` and `index`), hashed as an
  explicit node of that kind would be.

Deep, a node whose nodedef is implemented by a nodegraph hashes as that
nodegraph's output, each interface input bound to the hash of what the
instance gives it: what the node computes once it is flattened away.

An element met again while its own hash is being computed (a cycle) hashes
as the text `cycle`.
"""

import hashlib

import MaterialX as mx

from .roots import graph_roots

CYCLE = "cycle"

# Numeric types by their number of components: an empty value is that many
# zeros.
COMPONENTS = {"float": 1, "integer": 1, "vector2": 2, "vector3": 3, "vector4": 4, "color3": 3, "color4": 4}


def digest(text):
    """The first 16 hex digits of the SHA-1 of the UTF-8 text."""
    return hashlib.sha1(text.encode("utf-8")).hexdigest()[:16]


def value_text(type_name, value):
    if not value.strip():
        if type_name in COMPONENTS:
            return ",".join("0" for _ in range(COMPONENTS[type_name]))
        if type_name == "boolean":
            return "false"
    return ",".join(part.strip() for part in value.split(","))


def value_term(type_name, value):
    return f"v:{type_name}:{value_text(type_name, value)}"


def root_signatures(doc, deep=False):
    """Root name path -> signature, for every root of `doc`. One hasher
    serves all roots, so what one root reaches is hashed once."""
    hasher = Hasher(doc, deep)
    return {root.getNamePath(): hasher.of(root, ()) for root in graph_roots(doc)}


class Hasher:
    """Signatures over one document. `bindings` is the context of a
    nodegraph being expanded in place of a node (deep only): a sorted tuple
    of (interface input name, hash) pairs, empty outside any expansion."""

    def __init__(self, doc, deep):
        self.doc = doc
        self.deep = deep
        self.done = {}

    def of(self, element, bindings):
        key = (element.getNamePath(), element.getCategory(), bindings)
        if key in self.done:
            return self.done[key]
        self.done[key] = CYCLE
        if element.isA(mx.Input) or element.isA(mx.Output):
            result = self.of_port(element, bindings)
        elif element.isA(mx.Node):
            result = self.of_node(element, None, bindings)
        else:
            result = digest(element.getCategory())
        self.done[key] = result
        return result

    def of_port(self, port, bindings):
        is_input = port.isA(mx.Input)
        if is_input and port.hasInterfaceName():
            interface_name = port.getInterfaceName()
            if bindings:
                bound = [h for name, h in bindings if name == interface_name]
                return bound[0] if bound else digest("unbound:" + interface_name)
            interface = port.getInterfaceInput()
            if interface is not None:
                return self.of(interface, bindings)
        output = port.getConnectedOutput()
        if output is not None:
            owner = output.getParent()
            if owner.isA(mx.NodeGraph) or owner.isA(mx.Document):
                return self.of(output, bindings)
            return self.from_node(owner, output.getName(), bindings)
        node = port.getConnectedNode()
        if node is not None:
            named = port.getOutputString() if port.hasOutputString() else None
            return self.from_node(node, named, bindings)
        if is_input and port.hasDefaultGeomPropString():
            return digest(self.implied_node(port.getDefaultGeomPropString(), port.getType()))
        return digest(value_term(port.getType(), port.getValueString()))

    def from_node(self, node, output_name, bindings):
        """What a port connected to (output `output_name` of) `node` receives."""
        nodedef = node.getNodeDef()
        graph = nodedef.getImplementation() if (self.deep and nodedef) else None
        if graph is None or not graph.isA(mx.NodeGraph):
            return digest("node:" + self.of_node(node, output_name, bindings))
        inner = []
        for declared in nodedef.getActiveInputs():
            given = node.getInput(declared.getName())
            h = self.of(given, bindings) if given is not None else digest(self.default_term(declared))
            inner.append((declared.getName(), h))
        if output_name:
            output = graph.getOutput(output_name)
        else:
            outputs = graph.getOutputs()
            output = outputs[0] if outputs else None
        if output is None:
            return digest(f"missing-output:{output_name}")
        return self.of(output, tuple(sorted(inner)))

    def of_node(self, node, output_name, bindings):
        nodedef = node.getNodeDef()
        declared = {i.getName(): i for i in nodedef.getActiveInputs()} if nodedef else {}
        terms = [node.getCategory(), node.getType(), nodedef.getName() if nodedef else "?"]
        for name in sorted({i.getName() for i in node.getInputs()} | set(declared)):
            given = node.getInput(name)
            if given is not None:
                terms.append(f"{name}={self.of(given, bindings)}")
            elif nodedef is not None and nodedef.getActiveInput(name) is not None:
                terms.append(f"{name}={digest(self.default_term(nodedef.getActiveInput(name)))}")
        h = digest("(" + " ".join(terms) + ")")
        if node.getType() == "multioutput" and output_name:
            return f"{h}.{output_name}"
        return h

    def default_term(self, declared):
        """The text a nodedef input's default hashes from."""
        if declared.hasDefaultGeomPropString():
            return self.implied_node(declared.getDefaultGeomPropString(), declared.getType())
        return value_term(declared.getType(), declared.getValueString())

    def implied_node(self, geomprop_name, type_name):
        """The text a `defaultgeomprop` hashes from: `node:` and the hash of
        the node it stands for, its `space` and `index` those of the
        geompropdef where it sets them, its nodedef's defaults otherwise."""
        geomprop = self.doc.getGeomPropDef(geomprop_name)
        if geomprop is None:
            return "geomprop:" + geomprop_name
        category = geomprop.getGeomProp()
        candidates = [nd for nd in self.doc.getMatchingNodeDefs(category) if nd.getType() == type_name]
        nodedef = candidates[0] if candidates else None
        terms = [category, type_name, nodedef.getName() if nodedef else "?"]
        declared = sorted(nodedef.getActiveInputs(), key=lambda i: i.getName()) if nodedef else []
        for decl in declared:
            name = decl.getName()
            if name == "space" and geomprop.hasAttribute("space"):
                term = "v:string:" + geomprop.getAttribute("space")
            elif name == "index" and geomprop.hasAttribute("index"):
                term = "v:integer:" + geomprop.getAttribute("index")
            else:
                term = self.default_term(decl)
            terms.append(f"{name}={digest(term)}")
        return "node:" + digest("(" + " ".join(terms) + ")")
