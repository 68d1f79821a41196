//! Graph editing operations: changes of a document's graphs that keep the
//! meaning of every root that survives them.
//!
//! Each operation is built from the document's edit primitives
//! ([`Document::add_element`], [`Document::set_attribute`],
//! [`Document::move_element`], [`Document::copy_from`]...), which keep the
//! name and connection indexes right, changes connections through
//! [`crate::connections`], and asks it and [`Definitions`](crate::Definitions)
//! whatever it needs to know about ports and definitions.
//!
//! - [`flatten_node`], [`flatten_all_nodes`], [`flatten_nodegraph`],
//!   [`Flattener`]: node instances into their functional nodegraphs'
//!   contents; compound nodegraphs into their parent scope.
//! - [`group()`]: sibling nodes into a new compound nodegraph.
//! - [`publish_input`], [`unpublish_input`], [`rename_port`]: publishing,
//!   unpublishing and renaming interface ports.
//! - [`publish()`]: a compound nodegraph into a nodedef and its functional graph.
//! - [`complete()`], [`minimize`]: every input of each node's definition, or
//!   (minimising) none that only repeats its default.
//! - [`Namer`]: fresh names for elements that move into a scope.
//!
//! [`Document::add_element`]: crate::Document::add_element
//! [`Document::set_attribute`]: crate::Document::set_attribute
//! [`Document::move_element`]: crate::Document::move_element
//! [`Document::copy_from`]: crate::Document::copy_from
//!
//! ## Flattening
//! Flattening: node instances into the contents of their functional
//! nodegraphs, and compound nodegraphs into their parent scope.
//!
//! Both operations keep the meaning of every root that survives (what flows
//! into it), and leave no residue: no `output=""`, no `interfacename=""`, no
//! interface element of a dissolved graph.
//!
//! **Flattening a node instance** `N` in scope `S`, implemented by graph `G`:
//! 1. Every node (and nested nodegraph) of `G` is copied into `S` just before
//!    `N`, under its own name if `S` has it free, else a fresh one
//!    ([`Namer`]); connections between the copies follow the renames.
//! 2. Each copied input bound to `G`'s interface (`interfacename="x"`) takes
//!    `N`'s binding for `x` (its value, or its connection, with its
//!    `colorspace`, `unit` and `unittype`), or the definition's default for
//!    `x` when `N` leaves it out. A `defaultgeomprop` becomes the
//!    geometric-property node its `<geompropdef>` describes (`UV0` is a
//!    `texcoord` with `index` 0, `Nworld` a `normal` with `space` world...),
//!    one per scope, geometric property and type.
//! 3. Every port connected to `N` is reconnected to what feeds the output of
//!    `G` it asked for (`output=`, or `G`'s first output).
//! 4. `N` is removed.
//!
//! [`Flattener::flatten_all_nodes`] repeats this at document scope and in
//! every compound nodegraph, the copies included, until no node has a
//! nodegraph implementation. Functional graphs themselves are definitions
//! and are left alone.
//!
//! **Dissolving a compound nodegraph** `H` into its parent scope `S`: its
//! nodes move to `S` (renamed where `S` has the name taken), every inner
//! input bound to `H`'s interface takes that interface input's binding, and
//! every port connected to an output of `H` is reconnected to what feeds it.
//! At document scope each output of `H` is kept as a document-scope
//! `<output>` named `H_output`, so that what `H` computed stays a root.
//!
//! Every look-up goes through [`crate::connections`] (what a port is
//! connected to, who is connected to an element) and
//! [`Definitions`](crate::Definitions) (nodedefs, implementations, geompropdefs); every
//! change goes through the document's edit primitives, which keep the
//! indexes right, so each step costs what it touches and flattening a whole
//! document is linear in its size (plus what the copies add).
//!
//! ## Grouping
//! Grouping: sibling nodes into a new compound nodegraph, the reverse of
//! dissolving one ([`flatten_nodegraph`]).
//!
//! The nodes move, names kept, into a nodegraph made in their scope just
//! before the first of them. Every connection that crosses the new boundary
//! goes through its interface:
//! - **coming in**: an input of a grouped node connected to something left
//!   outside (a sibling node or nodegraph output, or an interface input of
//!   the enclosing nodegraph) is bound by `interfacename` to a new interface
//!   input, which takes the connection. Inputs fed by the same source share
//!   one interface input; an `interfacename="x"` binding to the enclosing
//!   graph's interface becomes an interface input bound to `x` in turn. At
//!   document scope, where `interfacename` names nothing by our rules but a
//!   document-scope `<input>` for MaterialX, the interface input takes what
//!   that `<input>` holds, so the binding still reads it, validly.
//! - **going out**: every port outside that is connected to a grouped node
//!   (a sibling's input, a document or enclosing-graph output, another
//!   nodegraph's interface input) is reconnected by `nodegraph` + `output`
//!   to a new output of the graph, one per node output, shared by all of
//!   its consumers. An `<output>` of the scope may only connect to a node
//!   (MaterialX's validation rejects `nodegraph=` on an output), so outputs
//!   go through a `dot` node (the identity) made beside the graph, one per
//!   graph output.
//!
//! Values stay on the inner inputs, so what each node computes is exactly
//! what it computed before, and so is every root downstream. New port names
//! come from the [`Namer`]: an interface input is named after the first
//! input it feeds (or the enclosing interface input it passes on), an
//! output `out` when the group has one, else after its node (`mix1_out`,
//! `split_outr`).
//!
//! ## Interfaces
//! Editing a compound nodegraph's interface: publishing an inner input,
//! unpublishing an interface input, renaming an interface port.
//!
//! - [`publish_input`]: a new interface input takes the inner input's type
//!   and value (with its `colorspace`, `unit` and `unittype`), and the inner
//!   input is bound to it by `interfacename`. An input the node leaves out
//!   is published with its definition's default. Only an unconnected input
//!   can be published (MaterialX's `addInterfaceName` likewise acts only on
//!   unconnected inputs); one whose default is a geometric property cannot
//!   (no interface input may carry `defaultgeomprop`).
//! - [`unpublish_input`]: every inner port bound to the interface input gets
//!   its value back and loses its `interfacename` entirely; the interface
//!   input goes. MaterialX's `removeInterfaceName` leaves
//!   `interfacename=""`, which validation then rejects; nothing is left here.
//!   An interface input connected from outside cannot be unpublished (the
//!   connection has no meaning inside), nor one with no value to give back.
//! - [`rename_port`]: an interface input or output is renamed, and every
//!   reference to it follows: the `interfacename` of each inner port bound to
//!   the input, the `output` of each port outside connected to the output.
//!   MaterialX's `modifyInterfaceName` updates one inner input only.
//!
//! Functional nodegraphs take their interface from their nodedef and are
//! refused: edit the nodedef.
//!
//! ## Publishing
//! Publishing a definition: a compound nodegraph becomes a nodedef and a
//! functional nodegraph that implements it, as MaterialX's
//! `Document::addNodeDefFromGraph` makes them, but valid.
//!
//! - The nodedef `ND` (`<nodedef node=CATEGORY>`, with `nodegroup`,
//!   `version` and `doc` when asked for) goes at document scope. Its inputs
//!   are the graph's interface inputs and its outputs the graph's outputs,
//!   in order, each with its attributes (type, value, colorspace, uniform,
//!   ui hints...) but none of its connections: `nodename`, `nodegraph`,
//!   `output`, `interfacename`, `channels`, and no `xpos`/`ypos`. (MaterialX
//!   keeps `output`, so an output connected to a node's named output leaves
//!   `output="..."` on the nodedef, which its validation rejects.)
//! - The functional graph (`NG_` + the nodedef's name without its `ND_`, or
//!   a fresh variant) is a copy of the graph with `nodedef=ND`, its children
//!   without `xpos`/`ypos`, and no interface inputs of its own: inner inputs
//!   keep their `interfacename`, which now names the nodedef's inputs.
//! - With `replace`, the original graph gives way to an instance of the new
//!   node in its place, of the same name: each of its interface inputs that
//!   was connected becomes an input of the instance carrying the connection
//!   (the values are the nodedef's defaults, so the instance leaves them
//!   out), and every port connected to one of its outputs is reconnected to
//!   the instance (by `output` when it has several).
//!
//! ## Completing
//! Completing and minimising node instances.
//!
//! **Completing** gives every node (at document scope, in compound
//! nodegraphs and in the document's functional nodegraphs) every input its
//! definition declares and the node leaves out, with the definition's type
//! and default value (and its `colorspace`, `unit` and `unittype`, which
//! travel with a value). Two kinds of input are left out, because no value
//! written on the instance would mean what the definition means:
//! - an input whose default is a `defaultgeomprop` (`UV0`, `Nworld`...): the
//!   default is a geometric property computed per point, and only the
//!   definition may say so (`defaultgeomprop` on an instance is invalid).
//!   MaterialX's `addInputsFromNodeDef` gives these inputs an empty value,
//!   which turns a texture lookup at the surface's coordinates into one at
//!   (0, 0);
//! - an input whose declaration has no value at all: an instance input must
//!   bind something, and any value would be a new meaning.
//!
//! A node of type `multioutput` also gets every output its definition
//! declares and it leaves out, as `<output name=... type=...>`: MaterialX
//! 1.39 documents carry them on such instances (`separate3`, hair and
//! conductor nodes of the corpus), and MaterialX looks an `output=` name up
//! among the instance's own outputs as soon as it has one: completed, an
//! instance resolves every output name on itself. A node with a single
//! output gets none: no
//! port may name it (`output=` on a node that is not `multioutput` is an
//! error), and MaterialX would read a port naming no output as naming the
//! instance's first one.
//!
//! Nodegraphs gain nothing: a compound nodegraph has no definition, and a
//! functional one takes its interface from its nodedef. Inputs of its own
//! would be a second, competing declaration, which validation rejects, and
//! it already has every output of its nodedef, or both validations reject
//! it; an output added there would connect to nothing inside.
//!
//! **Minimising** is the reverse: every unconnected input of a node whose
//! value is its definition's default, compared as values of its type (`1`
//! and `1.0` are the same float; `0.5,0.5` and `0.5, 0.5` the same vector),
//! with the same `colorspace`, `unit` and `unittype`, is removed; so is
//! every output of a `multioutput` node that only repeats its declaration
//! (its name and type, nothing else). So `minimize(complete(doc))` is
//! `minimize(doc)`.

mod complete;
mod flatten;
mod group;
mod interface;
mod namer;
mod publish;

pub use complete::{CompleteSummary, complete, complete_node, minimize};
pub use flatten::{
    FlattenError, FlattenSummary, Flattener, flatten_all_nodegraphs, flatten_all_nodes, flatten_node, flatten_nodegraph,
};
pub use group::{GroupError, Grouped, group};
pub use interface::{InterfaceError, publish_input, rename_port, unpublish_input};
pub use namer::Namer;
pub use publish::{PublishError, PublishOptions, Published, publish};
