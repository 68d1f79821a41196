//! Graph editing operations: changes of a document's graphs that keep the
//! meaning of every root that survives them.
//!
//! Each operation is built from the document's edit primitives
//! ([`Document::add_element`], [`Document::set_attribute`],
//! [`Document::move_element`], [`Document::copy_from`]...), which keep the
//! name and connection indexes right, and asks [`crate::connections`] and
//! [`crate::definitions`] whatever it needs to know about ports and
//! definitions.
//!
//! - [`flatten`]: node instances into their functional nodegraphs'
//!   contents; compound nodegraphs into their parent scope.
//! - [`mod@group`]: sibling nodes into a new compound nodegraph.
//! - [`interface`]: publishing, unpublishing and renaming interface ports.
//! - [`mod@publish`]: a compound nodegraph into a nodedef and its functional graph.
//! - [`mod@complete`]: every input of each node's definition, or (minimising) none
//!   that only repeats its default.
//! - [`Namer`]: fresh names for elements that move into a scope.
//!
//! [`Document::add_element`]: crate::Document::add_element
//! [`Document::set_attribute`]: crate::Document::set_attribute
//! [`Document::move_element`]: crate::Document::move_element
//! [`Document::copy_from`]: crate::Document::copy_from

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
