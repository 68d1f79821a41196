//! Each node's nodedef, and what the checks ask of nodedefs, computed once
//! per run.
//!
//! The answer is [`Definitions::nodedef_match`]'s with rough matches (as
//! MaterialX's validation asks), reached faster for the many nodes of a
//! large document:
//! - the candidates of a [`CandidateKey`] (built by the definitions; no
//!   target is asked for) come from the definition index's cache once per
//!   run, and are found again by the category's symbol (a document seldom
//!   uses one category with several types) before any hashing;
//! - each candidate's active inputs are a table of (name, type), so the
//!   exact input match of a node compares strings and does not look the
//!   inputs up in the library.

use super::attrs::Attrs;
use crate::definitions::{CandidateKey, Definitions, ElementRef, NodeDefMatch, NodeFacts, same_str};
use crate::document::{Document, ElementId, ElementKind};
use rustc_hash::{FxHashMap, FxHashSet};

/// The outputs of a nodedef, inherited ones included, as node checks need them.
#[derive(Copy, Clone, Debug)]
pub(crate) enum OutputShape<'a> {
    /// No output.
    None,
    /// One output, of this type ("" when it has none).
    One(&'a str),
    /// This many outputs (more than one).
    Many(usize),
}

/// What the checks ask of one nodedef.
pub(crate) struct NodeDefFacts<'a> {
    nodedef: ElementRef,
    pub(crate) outputs: OutputShape<'a>,
    /// Each name with an active input, and that input's `type`.
    inputs: Box<[(&'a str, Option<&'a str>)]>,
    /// The names whose active input is uniform (usually none).
    uniform_inputs: Box<[&'a str]>,
}

impl<'a> NodeDefFacts<'a> {
    fn of(doc: &'a Document, defs: Definitions<'a>, nodedef: ElementRef) -> NodeDefFacts<'a> {
        let outputs = match defs.active_outputs(nodedef).as_slice() {
            [] => OutputShape::None,
            [only] => OutputShape::One(only.element(doc).type_name().unwrap_or("")),
            many => OutputShape::Many(many.len()),
        };
        // The inputs `active_input` finds: along the inheritance chain, each
        // link's inputs that its name finds there (named, and not a later
        // sibling of the same name), unless an earlier link had the name.
        let mut active: Vec<ElementRef> = Vec::new();
        let mut seen: FxHashSet<&str> = FxHashSet::default();
        let chain = defs.inheritance_chain(nodedef);
        for link in &chain {
            let d = link.doc(doc);
            for input in d.children_of_kind(link.id, ElementKind::Input) {
                let name = d.name(input);
                if d.is_duplicate(input) || name.is_empty() || (chain.len() > 1 && !seen.insert(name)) {
                    continue;
                }
                active.push(ElementRef { in_library: link.in_library, id: input });
            }
        }
        let inputs = active.iter().map(|i| (i.element(doc).name(), i.element(doc).type_name())).collect();
        let uniform_inputs = active
            .iter()
            .filter(|i| i.element(doc).attribute("uniform") == Some("true"))
            .map(|i| i.element(doc).name())
            .collect();
        NodeDefFacts { nodedef, outputs, inputs, uniform_inputs }
    }

    /// [`Definitions::inputs_match_exactly`]: every input of `node` is an
    /// active input here, of the same type.
    fn inputs_match_exactly(&self, doc: &Document, node: ElementId) -> bool {
        doc.children_of_kind(node, ElementKind::Input).all(|input| {
            let name = doc.name(input);
            self.inputs
                .iter()
                .find(|(n, _)| same_str(n, name))
                .is_some_and(|&(_, declared)| declared == doc.attribute(input, "type"))
        })
    }

    /// Whether the active input `name` is uniform.
    pub(crate) fn declares_uniform(&self, name: &str) -> bool {
        self.uniform_inputs.iter().any(|n| same_str(n, name))
    }
}

/// The memo tables of one run.
#[derive(Default)]
pub(crate) struct Resolver<'a> {
    /// Candidate lists: each nodedef with the index of its facts, or
    /// [`NO_FACTS`] until a node is matched against it (most nodes stop at
    /// the first candidate).
    sets: Vec<Box<[(ElementRef, u32)]>>,
    /// The candidate list of each key: the definition index's entry, with
    /// the facts indices beside it. The index's cache answers the same
    /// question, but behind a lock, a revision stamp and an `Arc` clone;
    /// asking it on every miss of `by_category` (a document that
    /// alternates a category's types) made validation some 6 % slower.
    by_key: FxHashMap<CandidateKey<'a>, u32>,
    /// By category symbol: the last key of that category and its list.
    by_category: Vec<Option<(CandidateKey<'a>, u32)>>,
    facts: Vec<NodeDefFacts<'a>>,
    facts_of: FxHashMap<ElementRef, u32>,
    /// The nearest namespace of the last parent of a node resolved.
    parent_namespace: Option<(ElementId, Option<&'a str>)>,
}

/// A node not resolved yet, in the codes of [`Resolver::nodedef_match`].
pub(crate) const UNRESOLVED: u32 = u32::MAX;
/// A node without a definition.
pub(crate) const NO_NODEDEF: u32 = u32::MAX - 1;
/// In a candidate list: facts not computed yet.
const NO_FACTS: u32 = u32::MAX;

impl<'a> Resolver<'a> {
    /// The match a code stands for.
    pub(crate) fn decode(&self, code: u32) -> Option<NodeDefMatch> {
        let facts = self.facts_of_code(code)?;
        Some(NodeDefMatch { nodedef: facts.nodedef, exact: code & 1 == 1 })
    }

    /// The facts of the nodedef a code stands for.
    pub(crate) fn facts_of_code(&self, code: u32) -> Option<&NodeDefFacts<'a>> {
        if code >= NO_NODEDEF {
            return None;
        }
        self.facts.get((code >> 1) as usize)
    }

    fn encode(facts: u32, exact: bool) -> u32 {
        (facts << 1) | u32::from(exact)
    }

    fn facts_index(&mut self, doc: &'a Document, defs: Definitions<'a>, nodedef: ElementRef) -> u32 {
        if let Some(&index) = self.facts_of.get(&nodedef) {
            return index;
        }
        let index = self.facts.len() as u32;
        self.facts.push(NodeDefFacts::of(doc, defs, nodedef));
        self.facts_of.insert(nodedef, index);
        index
    }

    /// The nodedef of `node` (in `doc`), whose attributes are `attrs`, as
    /// `defs.nodedef_match(node, "", true)`, as a code for [`Resolver::decode`].
    pub(crate) fn nodedef_match(
        &mut self,
        doc: &'a Document,
        defs: Definitions<'a>,
        node: ElementId,
        attrs: &Attrs<'a>,
    ) -> u32 {
        if let Some(name) = attrs.nodedef() {
            return match defs.nodedef_named(ElementRef::local(node), name) {
                Some(nodedef) => Self::encode(self.facts_index(doc, defs, nodedef), true),
                None => NO_NODEDEF,
            };
        }
        let namespace = attrs.namespace().or_else(|| {
            let parent = doc.parent(node)?;
            match self.parent_namespace {
                Some((p, ns)) if p == parent => ns,
                _ => {
                    let ns = Definitions::namespace_of(doc, parent);
                    self.parent_namespace = Some((parent, ns));
                    ns
                }
            }
        });
        let node_facts = NodeFacts {
            nodedef: None,
            namespace,
            node_type: attrs.type_name(),
            version: attrs.version().unwrap_or(""),
        };
        let key = defs.candidate_key(ElementRef::local(node), node_facts);
        let set = self.candidates(doc, defs, node, key) as usize;
        let mut rough = NO_NODEDEF;
        for k in 0..self.sets[set].len() {
            let (nodedef, mut facts) = self.sets[set][k];
            if facts == NO_FACTS {
                facts = self.facts_index(doc, defs, nodedef);
                self.sets[set][k].1 = facts;
            }
            if self.facts[facts as usize].inputs_match_exactly(doc, node) {
                return Self::encode(facts, true);
            }
            if rough == NO_NODEDEF {
                rough = Self::encode(facts, false);
            }
        }
        rough
    }

    /// The index of the candidate list for `key` (that of `node`).
    fn candidates(&mut self, doc: &'a Document, defs: Definitions<'a>, node: ElementId, key: CandidateKey<'a>) -> u32 {
        let slot = doc.category_symbol(node).0 as usize;
        if let Some(Some((last, set))) = self.by_category.get(slot) {
            if *last == key {
                return *set;
            }
        }
        let set = match self.by_key.get(&key) {
            Some(&set) => set,
            None => {
                let survivors = defs.candidates_for(&key, "");
                let list: Box<[(ElementRef, u32)]> = survivors.iter().map(|&nd| (nd, NO_FACTS)).collect();
                let set = self.sets.len() as u32;
                self.sets.push(list);
                self.by_key.insert(key, set);
                set
            }
        };
        if self.by_category.len() <= slot {
            self.by_category.resize(slot + 1, None);
        }
        self.by_category[slot] = Some((key, set));
        set
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ReadOptions, read_str};

    #[test]
    fn the_tables_answer_as_active_input_does() {
        // Duplicate names, an input named like an output, inheritance that
        // overrides, adds and reaches past a link.
        let text = r#"<materialx version="1.39">
  <nodedef name="ND_base" node="thing">
    <input name="a" type="float" uniform="true" />
    <input name="b" type="float" />
    <output name="c" type="float" />
    <input name="c" type="color3" />
    <input name="b" type="vector2" uniform="true" />
  </nodedef>
  <nodedef name="ND_middle" node="thing" inherit="ND_base">
    <input name="b" type="color3" />
    <input name="c" type="vector3" uniform="true" />
  </nodedef>
  <nodedef name="ND_derived" node="thing" inherit="ND_middle">
    <input name="d" type="float" />
    <output name="out" type="float" />
  </nodedef>
</materialx>"#;
        let doc = read_str(text, "t.mtlx", &ReadOptions::default()).unwrap();
        let defs = Definitions::of(&doc);
        for nd_name in ["ND_base", "ND_middle", "ND_derived"] {
            let nodedef = ElementRef::local(doc.child(doc.root(), nd_name).unwrap());
            let facts = NodeDefFacts::of(&doc, defs, nodedef);
            for name in ["a", "b", "c", "d", "out", ""] {
                let declared = defs.active_input(nodedef, name);
                let from_table = facts.inputs.iter().find(|(n, _)| *n == name).map(|&(_, t)| t);
                assert_eq!(from_table, declared.map(|d| d.element(&doc).type_name()), "{nd_name} {name}");
                let uniform = declared.is_some_and(|d| d.element(&doc).attribute("uniform") == Some("true"));
                assert_eq!(facts.declares_uniform(name), uniform, "{nd_name} {name}");
            }
        }
    }
}
