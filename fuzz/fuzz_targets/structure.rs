//! Structure-aware mutation, shared by every target (built with the
//! `structured` feature): the input is read as a MaterialX document with
//! mtlx itself, a few document-level edits chosen by the seed are applied,
//! and the document is written back as text. Inputs that do not read, and
//! one mutation in five, get libFuzzer's own byte mutations instead, so
//! that broken syntax keeps being explored too.
//!
//! The edits aim at what graph code gets wrong: duplicate, removed, moved
//! and renamed elements (to a sibling's name, or to a name that is not
//! valid), connections retargeted to any element of the document (cycles,
//! self-connections, dangling and cross-scope references), wrong types and
//! values, definition-related attributes added or dropped, node categories
//! swapped for other categories of the standard library, deeper nesting,
//! nodes wrapped in a new nodegraph, `xi:include` directives, and older
//! versions (so that upgrades run on odd documents).

use mtlx::types::StandardType;
use mtlx::{Document, ElementId, ElementKind, Position, WriteOptions, read_bytes, write_string};
use std::path::Path;
use std::sync::OnceLock;

/// What the standard library offers the mutations: node categories and
/// their definitions, so that swapped and added nodes find a nodedef.
struct Catalogue {
    nodedefs: Vec<Def>,
}

struct Def {
    name: String,
    category: String,
    /// `type` of the node: the single output's type, or `multioutput`.
    node_type: String,
    inputs: Vec<(String, String, Option<String>)>,
}

fn catalogue() -> &'static Catalogue {
    static CATALOGUE: OnceLock<Catalogue> = OnceLock::new();
    CATALOGUE.get_or_init(|| {
        let mut nodedefs = Vec::new();
        if let Some(lib) = crate::common::library() {
            for def in lib.children_of_kind(ElementId::ROOT, ElementKind::NodeDef) {
                let Some(category) = lib.attribute(def, "node") else { continue };
                let outputs: Vec<_> = lib.children_of_kind(def, ElementKind::Output).collect();
                let node_type = match outputs.as_slice() {
                    [one] => lib.attribute(*one, "type").unwrap_or("float").to_owned(),
                    [] => lib.attribute(def, "type").unwrap_or("float").to_owned(),
                    _ => "multioutput".to_owned(),
                };
                let inputs = lib
                    .children_of_kind(def, ElementKind::Input)
                    .map(|i| {
                        (
                            lib.name(i).to_owned(),
                            lib.attribute(i, "type").unwrap_or("float").to_owned(),
                            lib.attribute(i, "value").map(str::to_owned),
                        )
                    })
                    .collect();
                nodedefs.push(Def { name: lib.name(def).to_owned(), category: category.to_owned(), node_type, inputs });
            }
        }
        if nodedefs.is_empty() {
            // No library installed: a few standard categories by hand.
            for (category, ty) in [("constant", "float"), ("add", "color3"), ("image", "color3"), ("mix", "float")] {
                nodedefs.push(Def {
                    name: format!("ND_{category}_{ty}"),
                    category: category.into(),
                    node_type: ty.into(),
                    inputs: vec![("in1".into(), ty.into(), None), ("in2".into(), ty.into(), None)],
                });
            }
        }
        Catalogue { nodedefs }
    })
}

/// The types a mutation writes: every standard type, and names that no
/// type has.
fn type_names() -> &'static [&'static str] {
    static NAMES: OnceLock<Vec<&'static str>> = OnceLock::new();
    NAMES.get_or_init(|| {
        let mut names: Vec<&'static str> = StandardType::ALL.iter().map(|t| t.name()).collect();
        names.extend(["bogustype", ""]);
        names
    })
}

const VALUES: &[&str] = &[
    "",
    "0",
    "1",
    "-1",
    "0.5",
    "1, 2",
    "1,2,3",
    "0.1, 0.2, 0.3, 0.4",
    "1, 2, 3, 4, 5",
    "1,0,0, 0,1,0, 0,0,1",
    "1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1",
    "nan",
    "inf",
    "-1e400",
    "1e39",
    "true",
    "false",
    "abc",
    "1, x",
    ",",
    " , ,",
    "1 2 3",
    "2147483648",
    "-2147483649",
    "image.png",
    "<UDIM>.exr",
];

const NAMES_INVALID: &[&str] =
    &["", "1st", "a b", "a/b", "a:b", "a.b", "-x", "ünïcode", "a&b", "trailing ", "_", "in1", "out", "default"];

/// Attributes whose presence or value changes what definitions and
/// connections mean, with values worth trying for each.
const ATTRIBUTES: &[(&str, &[&str])] = &[
    ("uniform", &["true", "false", "maybe", ""]),
    ("colorspace", &["srgb_texture", "lin_rec709", "acescg", "bogus", ""]),
    ("unit", &["meter", "inch", "degree", "bogus", ""]),
    ("unittype", &["distance", "angle", "bogus", ""]),
    ("defaultgeomprop", &["UV0", "Nworld", "Pobject", "bogus", ""]),
    ("channels", &["r", "rgb", "xyzw", "rrrr", "q", "", "rgbargba"]),
    ("default", &["0", "1, 1, 1", "", "x"]),
    ("enum", &["a,b,c", ""]),
    ("enumvalues", &["0,1,2", "1", ""]),
    ("target", &["genglsl", "genosl", "bogus", ""]),
    ("version", &["1.0", "2", "", "x"]),
    ("inherit", &["ND_add_float", "self", "missing", ""]),
    ("nodegroup", &["math", "texture2d", "pbr", ""]),
    ("geomprop", &["UV0", "", "bogus"]),
    ("fileprefix", &["tex/", "", "../"]),
    ("file", &["x.glsl", "", "/abs"]),
    ("function", &["mx_add", ""]),
    ("implname", &["IM_x", ""]),
    ("isdefaultversion", &["true", "false", "x"]),
    ("defaultinput", &["in1", "bg", "missing", ""]),
    ("interfacename", &["", "missing"]),
    ("value", &[]),
    ("nodedef", &[]),
];

/// A tiny deterministic generator: the seed decides every choice.
struct Rng(u64);

impl Rng {
    fn new(seed: u32) -> Rng {
        Rng(u64::from(seed) ^ 0x9e37_79b9_7f4a_7c15)
    }
    fn next(&mut self) -> u64 {
        // splitmix64
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        if n == 0 { 0 } else { (self.next() % n as u64) as usize }
    }
    fn chance(&mut self, one_in: usize) -> bool {
        self.below(one_in) == 0
    }
    fn pick<T: Copy>(&mut self, items: &[T]) -> Option<T> {
        if items.is_empty() { None } else { Some(items[self.below(items.len())]) }
    }
}

/// Names written in place of placeholders once the document is text: the
/// document model refuses duplicate and malformed names, the text does not.
struct Mutation {
    rng: Rng,
    renames: Vec<(String, String)>,
    includes: Vec<&'static str>,
}

const INCLUDES: &[&str] = &[
    "targets/genglsl.mtlx",
    "lights/lights_defs.mtlx",
    "nprlib/nprlib_defs.mtlx",
    "bxdf/lama/lama_add.mtlx",
    "pbrlib/pbrlib_ng.mtlx",
    "fuzz.mtlx",
    "missing.mtlx",
    "../outside.mtlx",
    "/etc/hostname",
    "",
];

/// The `fuzz_mutator!` body: mutates `data[..size]` in place, returns the new size.
pub fn mutate(data: &mut [u8], size: usize, max_size: usize, seed: u32) -> usize {
    let mut m = Mutation { rng: Rng::new(seed), renames: Vec::new(), includes: Vec::new() };
    if m.rng.chance(5) {
        return libfuzzer_sys::fuzzer_mutate(data, size, max_size);
    }
    let options = crate::common::read_options();
    let Ok(mut doc) = read_bytes(data[..size].to_vec(), Path::new("fuzz.mtlx"), &options) else {
        return libfuzzer_sys::fuzzer_mutate(data, size, max_size);
    };
    let edits = 1 + m.rng.below(4);
    for _ in 0..edits {
        m.edit(&mut doc);
    }
    let mut text = write_string(&doc, &WriteOptions::default());
    for (placeholder, name) in &m.renames {
        // References to the renamed element follow it.
        text = text.replace(&format!("\"{placeholder}\""), &format!("\"{}\"", escape(name)));
    }
    for href in &m.includes {
        let directive = format!("<xi:include href=\"{href}\" />\n");
        let at = match m.rng.below(3) {
            0 => text.rfind("</nodegraph>"),
            1 => text.find("<materialx").and_then(|s| text[s..].find('>').map(|e| s + e + 1)),
            _ => text.rfind("</materialx>"),
        };
        if let Some(at) = at {
            text.insert_str(at, &directive);
        }
    }
    if text.len() > max_size || text.is_empty() {
        return libfuzzer_sys::fuzzer_mutate(data, size, max_size);
    }
    data[..text.len()].copy_from_slice(text.as_bytes());
    text.len()
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('"', "&quot;").replace('<', "&lt;")
}

impl Mutation {
    fn edit(&mut self, doc: &mut Document) {
        let elements: Vec<ElementId> = doc.all_elements().collect();
        match self.rng.below(20) {
            0 => self.duplicate(doc, &elements),
            1 => {
                if let Some(e) = self.rng.pick(&elements) {
                    let _ = doc.remove(e);
                }
            }
            2 => self.move_somewhere(doc, &elements),
            3 => self.rename(doc, &elements),
            4..=6 => self.retarget(doc, &elements),
            7 => self.retype(doc, &elements),
            8 => self.revalue(doc, &elements),
            9 | 10 => self.attribute(doc, &elements),
            11 => self.swap_category(doc, &elements),
            12 => self.nest(doc, &elements),
            13 => self.wrap(doc, &elements),
            14 => self.add_library_node(doc, &elements),
            15 => self.add_element(doc, &elements),
            16 | 17 => self.recursive_definition(doc, &elements),
            18 => {
                if let Some(href) = self.rng.pick(INCLUDES) {
                    self.includes.push(href);
                }
            }
            _ => {
                let v = self.rng.pick(&["1.36", "1.37", "1.38", "1.39", "1.40", "2.0", "1", "", "x"]).unwrap_or("");
                let _ = doc.set_attribute(ElementId::ROOT, "version", v);
            }
        }
    }

    fn containers(&self, doc: &Document, elements: &[ElementId]) -> Vec<ElementId> {
        let mut c = vec![ElementId::ROOT];
        c.extend(elements.iter().copied().filter(|&e| {
            matches!(doc.kind(e), ElementKind::NodeGraph | ElementKind::NodeDef | ElementKind::Node | ElementKind::Look)
        }));
        c
    }

    fn pick_container(&mut self, doc: &Document, elements: &[ElementId]) -> ElementId {
        if self.rng.chance(8) {
            // Anything at all may hold children.
            return self.rng.pick(elements).unwrap_or(ElementId::ROOT);
        }
        let c = self.containers(doc, elements);
        self.rng.pick(&c).unwrap_or(ElementId::ROOT)
    }

    fn of_kind(doc: &Document, elements: &[ElementId], kinds: &[ElementKind]) -> Vec<ElementId> {
        elements.iter().copied().filter(|&e| kinds.contains(&doc.kind(e))).collect()
    }

    fn placeholder(&mut self, target: String) -> String {
        let p = format!("fuzzrename{}x", self.renames.len());
        self.renames.push((p.clone(), target));
        p
    }

    fn duplicate(&mut self, doc: &mut Document, elements: &[ElementId]) {
        let Some(src) = self.rng.pick(elements) else { return };
        let snapshot = doc.clone();
        let parent = if self.rng.chance(3) {
            self.pick_container(doc, elements)
        } else {
            doc.parent(src).unwrap_or(ElementId::ROOT)
        };
        let name = doc.unique_child_name(parent, doc.name(src));
        let pos = if doc.parent(src) == Some(parent) { Position::After(src) } else { Position::Last };
        if let Ok(copy) = doc.copy_from(&snapshot, src, parent, &name, pos)
            && self.rng.chance(2)
        {
            // The copy keeps the original's name: a duplicate in one scope.
            let p = self.placeholder(snapshot.name(src).to_owned());
            let _ = doc.rename(copy, &p);
        }
    }

    fn move_somewhere(&mut self, doc: &mut Document, elements: &[ElementId]) {
        let Some(e) = self.rng.pick(elements) else { return };
        let target = self.pick_container(doc, elements);
        let pos = match self.rng.below(3) {
            0 => Position::First,
            1 => match self.rng.pick(&doc.children(target).collect::<Vec<_>>()) {
                Some(s) => Position::Before(s),
                None => Position::Last,
            },
            _ => Position::Last,
        };
        if doc.parent(e) != Some(target) && doc.child(target, doc.name(e)).is_some() {
            let name = doc.unique_child_name(target, doc.name(e));
            let _ = doc.rename(e, &name);
        }
        let _ = doc.move_element(e, target, pos);
    }

    fn rename(&mut self, doc: &mut Document, elements: &[ElementId]) {
        let Some(e) = self.rng.pick(elements) else { return };
        let target = if self.rng.chance(2) {
            let parent = doc.parent(e).unwrap_or(ElementId::ROOT);
            let siblings: Vec<_> = doc.child_elements(parent).filter(|&s| s != e).collect();
            match self.rng.pick(&siblings) {
                Some(s) => doc.name(s).to_owned(),
                None => return,
            }
        } else if self.rng.chance(3) {
            // Another element's name anywhere: references may now resolve elsewhere.
            match self.rng.pick(elements) {
                Some(o) => doc.name(o).to_owned(),
                None => return,
            }
        } else {
            self.rng.pick(NAMES_INVALID).unwrap_or("").to_owned()
        };
        let p = self.placeholder(target);
        let _ = doc.rename(e, &p);
    }

    fn retarget(&mut self, doc: &mut Document, elements: &[ElementId]) {
        let ports = Self::of_kind(doc, elements, &[ElementKind::Input, ElementKind::Output]);
        let Some(port) = self.rng.pick(&ports) else { return };
        let attr =
            self.rng.pick(&["nodename", "nodename", "nodegraph", "output", "interfacename"]).unwrap_or("nodename");
        let candidates = match attr {
            "nodename" => Self::of_kind(doc, elements, &[ElementKind::Node]),
            "nodegraph" => Self::of_kind(doc, elements, &[ElementKind::NodeGraph]),
            "output" => Self::of_kind(doc, elements, &[ElementKind::Output]),
            _ => Self::of_kind(doc, elements, &[ElementKind::Input]),
        };
        let value = match self.rng.below(8) {
            0 => String::new(),
            1 => "nowhere".to_owned(),
            2 => {
                // Its own node (or graph): a self-connection.
                match doc.parent(port) {
                    Some(p) => doc.name(p).to_owned(),
                    None => return,
                }
            }
            3 => {
                let _ = doc.remove_attribute(port, attr);
                return;
            }
            _ => match self.rng.pick(&candidates) {
                Some(c) => doc.name(c).to_owned(),
                None => "nowhere".to_owned(),
            },
        };
        let _ = doc.set_attribute(port, attr, &value);
        if self.rng.chance(2) {
            let _ = doc.remove_attribute(port, "value");
        }
        if attr == "nodegraph" && self.rng.chance(2) {
            let _ = doc.remove_attribute(port, "nodename");
        }
    }

    fn retype(&mut self, doc: &mut Document, elements: &[ElementId]) {
        let typed: Vec<_> = elements.iter().copied().filter(|&e| doc.has_attribute(e, "type")).collect();
        let e = if self.rng.chance(6) { self.rng.pick(elements) } else { self.rng.pick(&typed) };
        let Some(e) = e else { return };
        let mut names: Vec<String> = type_names().iter().map(|t| t.to_string()).collect();
        // Types the document itself defines.
        names.extend(doc.children_of_kind(ElementId::ROOT, ElementKind::TypeDef).map(|t| doc.name(t).to_owned()));
        let t = names[self.rng.below(names.len())].clone();
        let _ = doc.set_attribute(e, "type", &t);
    }

    fn revalue(&mut self, doc: &mut Document, elements: &[ElementId]) {
        let ports = Self::of_kind(doc, elements, &[ElementKind::Input, ElementKind::Token, ElementKind::GeomProp]);
        let Some(e) = self.rng.pick(&ports) else { return };
        let value = if self.rng.chance(12) {
            // Long lists: arity far off, and size.
            vec!["1"; 1 + self.rng.below(4000)].join(",")
        } else {
            self.rng.pick(VALUES).unwrap_or("").to_owned()
        };
        let _ = doc.set_attribute(e, "value", &value);
    }

    fn attribute(&mut self, doc: &mut Document, elements: &[ElementId]) {
        let Some(e) = self.rng.pick(elements) else { return };
        let Some((name, values)) = self.rng.pick(ATTRIBUTES) else { return };
        if self.rng.chance(3) {
            let _ = doc.remove_attribute(e, name);
            return;
        }
        if name == "nodedef" || (name == "inherit" && self.rng.chance(2)) {
            let defs = &catalogue().nodedefs;
            let def = &defs[self.rng.below(defs.len())];
            let _ = doc.set_attribute(e, name, &def.name);
            return;
        }
        let value = match self.rng.pick(values) {
            Some(v) => v.to_owned(),
            None => self.rng.pick(VALUES).unwrap_or("").to_owned(),
        };
        let _ = doc.set_attribute(e, name, &value);
        if self.rng.chance(4) {
            // A `nodedef` attribute naming a definition, right or wrong.
            let defs = &catalogue().nodedefs;
            let def = &defs[self.rng.below(defs.len())];
            let _ = doc.set_attribute(e, "nodedef", &def.name);
        }
    }

    fn swap_category(&mut self, doc: &mut Document, elements: &[ElementId]) {
        let nodes = Self::of_kind(doc, elements, &[ElementKind::Node]);
        let Some(node) = self.rng.pick(&nodes) else { return };
        if self.rng.chance(10) {
            // A structural tag: the node becomes something else entirely.
            let c = self.rng.pick(&["nodegraph", "input", "output", "nodedef", "bogus_node"]).unwrap_or("bogus_node");
            let _ = doc.change_category(node, c);
            return;
        }
        let defs = &catalogue().nodedefs;
        let def = &defs[self.rng.below(defs.len())];
        let _ = doc.set_category(node, &def.category);
        if self.rng.chance(2) {
            let _ = doc.set_attribute(node, "type", &def.node_type);
        }
    }

    fn nest(&mut self, doc: &mut Document, elements: &[ElementId]) {
        let mut parent = self.pick_container(doc, elements);
        let depth = if self.rng.chance(16) { 250 + self.rng.below(20) } else { 1 + self.rng.below(4) };
        let category = self.rng.pick(&["nodegraph", "nodegraph", "input", "nodedef", "look"]).unwrap_or("nodegraph");
        for _ in 0..depth {
            let name = doc.unique_child_name(parent, "nested1");
            match doc.add_element(parent, category, &name, Position::Last) {
                Ok(child) => parent = child,
                Err(_) => return,
            }
        }
        if let Some(e) = self.rng.pick(elements) {
            let _ = doc.move_element(e, parent, Position::Last);
        }
    }

    fn wrap(&mut self, doc: &mut Document, elements: &[ElementId]) {
        let graphs: Vec<_> =
            std::iter::once(ElementId::ROOT).chain(Self::of_kind(doc, elements, &[ElementKind::NodeGraph])).collect();
        let Some(scope) = self.rng.pick(&graphs) else { return };
        let nodes: Vec<_> = doc.children_of_kind(scope, ElementKind::Node).collect();
        if nodes.is_empty() {
            return;
        }
        let start = self.rng.below(nodes.len());
        let count = 1 + self.rng.below(4);
        let name = doc.unique_child_name(scope, "wrapped1");
        let Ok(graph) = doc.add_element(scope, "nodegraph", &name, Position::Before(nodes[start])) else { return };
        let mut last = None;
        for &n in nodes.iter().skip(start).take(count) {
            if doc.move_element(n, graph, Position::Last).is_ok() {
                last = Some(n);
            }
        }
        if let (Some(n), true) = (last, self.rng.chance(2)) {
            let ty = doc.attribute(n, "type").unwrap_or("float").to_owned();
            let node_name = doc.name(n).to_owned();
            if let Ok(out) = doc.add_element(graph, "output", "out", Position::Last) {
                let _ = doc.set_attribute(out, "type", &ty);
                let _ = doc.set_attribute(out, "nodename", &node_name);
            }
        }
    }

    fn add_library_node(&mut self, doc: &mut Document, elements: &[ElementId]) {
        let graphs: Vec<_> =
            std::iter::once(ElementId::ROOT).chain(Self::of_kind(doc, elements, &[ElementKind::NodeGraph])).collect();
        let Some(scope) = self.rng.pick(&graphs) else { return };
        let defs = &catalogue().nodedefs;
        let def = &defs[self.rng.below(defs.len())];
        let name = doc.unique_child_name(scope, &format!("{}1", def.category));
        let Ok(node) = doc.add_element(scope, &def.category, &name, Position::Last) else { return };
        let _ = doc.set_attribute(node, "type", &def.node_type);
        let nodes: Vec<_> = doc.children_of_kind(scope, ElementKind::Node).filter(|&n| n != node).collect();
        for (input, ty, value) in &def.inputs {
            if !self.rng.chance(2) {
                continue;
            }
            let Ok(i) = doc.add_element(node, "input", input, Position::Last) else { continue };
            let _ = doc.set_attribute(i, "type", ty);
            match (self.rng.pick(&nodes), value) {
                (Some(up), _) if self.rng.chance(2) => {
                    let up_name = doc.name(up).to_owned();
                    let _ = doc.set_attribute(i, "nodename", &up_name);
                }
                (_, Some(v)) => {
                    let _ = doc.set_attribute(i, "value", v);
                }
                _ => {}
            }
        }
        // Something downstream of it, so that traversals reach it.
        let ports = Self::of_kind(doc, elements, &[ElementKind::Input, ElementKind::Output]);
        if let Some(p) = self.rng.pick(&ports)
            && self.rng.chance(2)
        {
            let _ = doc.set_attribute(p, "nodename", &name);
        }
    }

    /// A functional nodegraph that holds a node of its own nodedef, or of
    /// another document nodedef (recursion through several definitions).
    fn recursive_definition(&mut self, doc: &mut Document, elements: &[ElementId]) {
        let nodedefs: Vec<_> = doc.children_of_kind(ElementId::ROOT, ElementKind::NodeDef).collect();
        let graphs: Vec<_> = doc.children_of_kind(ElementId::ROOT, ElementKind::NodeGraph).collect();
        let nodedef = match self.rng.pick(&nodedefs) {
            Some(nd) if !self.rng.chance(3) => nd,
            _ => {
                let name = doc.unique_child_name(ElementId::ROOT, "ND_fuzzrec1");
                let Ok(nd) = doc.add_element(ElementId::ROOT, "nodedef", &name, Position::First) else { return };
                let _ = doc.set_attribute(nd, "node", "fuzzrec");
                if let Ok(out) = doc.add_element(nd, "output", "out", Position::Last) {
                    let _ = doc.set_attribute(out, "type", "float");
                }
                nd
            }
        };
        let graph = match self.rng.pick(&graphs) {
            Some(g) if !self.rng.chance(3) => g,
            _ => {
                let name = doc.unique_child_name(ElementId::ROOT, "NG_fuzzrec1");
                let Ok(g) = doc.add_element(ElementId::ROOT, "nodegraph", &name, Position::Last) else { return };
                g
            }
        };
        let nd_name = doc.name(nodedef).to_owned();
        let _ = doc.set_attribute(graph, "nodedef", &nd_name);
        // The node inside: of this nodedef, or of another of the document's.
        let inner_def = if self.rng.chance(2) { nodedef } else { self.rng.pick(&nodedefs).unwrap_or(nodedef) };
        let category = doc.attribute(inner_def, "node").unwrap_or("fuzzrec").to_owned();
        let ty = doc
            .children_of_kind(inner_def, ElementKind::Output)
            .next()
            .and_then(|o| doc.attribute(o, "type"))
            .unwrap_or("float")
            .to_owned();
        let name = doc.unique_child_name(graph, "again1");
        let Ok(inner) = doc.add_element(graph, &category, &name, Position::First) else { return };
        let _ = doc.set_attribute(inner, "type", &ty);
        let existing = doc.children_of_kind(graph, ElementKind::Output).next();
        let out = match existing {
            Some(o) => Some(o),
            None => doc.add_element(graph, "output", "out", Position::Last).ok(),
        };
        if let Some(out) = out {
            let _ = doc.set_attribute(out, "type", &ty);
            let _ = doc.set_attribute(out, "nodename", &name);
        }
        // And an instance at the top, read by an output, so walks start there.
        let top_name = doc.unique_child_name(ElementId::ROOT, "instance1");
        if let Ok(top) = doc.add_element(ElementId::ROOT, &category, &top_name, Position::Last) {
            let _ = doc.set_attribute(top, "type", &ty);
            let out_name = doc.unique_child_name(ElementId::ROOT, "result1");
            if let Ok(o) = doc.add_element(ElementId::ROOT, "output", &out_name, Position::Last) {
                let _ = doc.set_attribute(o, "type", &ty);
                let _ = doc.set_attribute(o, "nodename", &top_name);
            }
        }
        let _ = elements;
    }

    fn add_element(&mut self, doc: &mut Document, elements: &[ElementId]) {
        let parent = self.pick_container(doc, elements);
        let category = self
            .rng
            .pick(&[
                "input",
                "output",
                "nodegraph",
                "nodedef",
                "implementation",
                "typedef",
                "member",
                "token",
                "look",
                "materialassign",
                "collection",
                "geominfo",
                "geomprop",
                "unitdef",
                "unit",
                "unittypedef",
                "variantset",
                "variant",
                "backdrop",
                "surfacematerial",
                "standard_surface",
            ])
            .unwrap_or("input");
        let name = doc.unique_child_name(parent, &format!("{category}1"));
        if let Ok(e) = doc.add_element(parent, category, &name, Position::Last) {
            if self.rng.chance(2) {
                let t = self.rng.pick(type_names()).unwrap_or("float");
                let _ = doc.set_attribute(e, "type", t);
            }
            if category == "nodedef" {
                let node = self.rng.pick(&catalogue().nodedefs.iter().map(|d| d.category.as_str()).collect::<Vec<_>>());
                let _ = doc.set_attribute(e, "node", node.unwrap_or("add"));
            }
        }
    }
}
