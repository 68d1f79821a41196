//! The attributes validation reads, taken from an element in one pass.
//!
//! Most checks ask an element for a handful of attributes by name; asked one
//! by one, each question compares the name and scans the element's
//! attributes again, and validating a large document asked tens of them per
//! port. [`AttrKeys`] maps the symbols of the names validation cares about
//! to slots once per run, and [`Attrs::read`] fills every slot in a single
//! scan, comparing integers.

use crate::connections::PortBinding;
use crate::document::{Document, ElementId, Sym};

/// The attributes read, one slot each.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
#[repr(u8)]
enum Slot {
    Type,
    Value,
    Nodename,
    Nodegraph,
    Output,
    Interfacename,
    Uniform,
    Nodedef,
    Version,
    Namespace,
    Inherit,
    Defaultgeomprop,
    Unit,
    Unittype,
    Collection,
}

const SLOTS: [(Slot, &str); 15] = [
    (Slot::Type, "type"),
    (Slot::Value, "value"),
    (Slot::Nodename, "nodename"),
    (Slot::Nodegraph, "nodegraph"),
    (Slot::Output, "output"),
    (Slot::Interfacename, "interfacename"),
    (Slot::Uniform, "uniform"),
    (Slot::Nodedef, "nodedef"),
    (Slot::Version, "version"),
    (Slot::Namespace, "namespace"),
    (Slot::Inherit, "inherit"),
    (Slot::Defaultgeomprop, "defaultgeomprop"),
    (Slot::Unit, "unit"),
    (Slot::Unittype, "unittype"),
    (Slot::Collection, "collection"),
];

/// No slot: an attribute validation does not read through [`Attrs`].
const NONE: u8 = u8::MAX;

/// Which slot each attribute symbol of one document fills.
pub(crate) struct AttrKeys {
    /// By symbol index; [`NONE`] for other attributes.
    slots: Vec<u8>,
}

impl AttrKeys {
    pub(crate) fn of(doc: &Document) -> AttrKeys {
        let mut slots = Vec::new();
        for (slot, name) in SLOTS {
            // A name no element carries has no symbol: its slot stays empty.
            let Some(Sym(sym)) = doc.attribute_symbol(name) else { continue };
            let index = sym as usize;
            if slots.len() <= index {
                slots.resize(index + 1, NONE);
            }
            slots[index] = slot as u8;
        }
        AttrKeys { slots }
    }
}

/// The attributes of one element that validation reads, as
/// [`Document::attribute`] would answer them (present, possibly empty).
#[derive(Copy, Clone, Debug, Default)]
pub(crate) struct Attrs<'a> {
    values: [Option<&'a str>; SLOTS.len()],
}

impl<'a> Attrs<'a> {
    /// The attributes of `id`, in one scan of its attribute records.
    pub(crate) fn read(doc: &'a Document, keys: &AttrKeys, id: ElementId) -> Attrs<'a> {
        let mut attrs = Attrs::default();
        for (Sym(sym), value) in doc.attribute_symbols(id) {
            let slot = keys.slots.get(sym as usize).copied().unwrap_or(NONE);
            if let Some(v) = attrs.values.get_mut(slot as usize) {
                // The first of two same-named attributes counts, as in
                // `Document::attribute`.
                v.get_or_insert(value);
            }
        }
        attrs
    }

    fn get(&self, slot: Slot) -> Option<&'a str> {
        self.values[slot as usize]
    }

    fn non_empty(&self, slot: Slot) -> Option<&'a str> {
        self.get(slot).filter(|v| !v.is_empty())
    }

    /// `type`, "" when absent.
    pub(crate) fn type_name(&self) -> &'a str {
        self.get(Slot::Type).unwrap_or("")
    }
    pub(crate) fn type_attr(&self) -> Option<&'a str> {
        self.get(Slot::Type)
    }
    pub(crate) fn value(&self) -> Option<&'a str> {
        self.get(Slot::Value)
    }
    /// The binding attributes, as [`PortBinding::of`] reads them.
    pub(crate) fn binding(&self) -> PortBinding<'a> {
        PortBinding {
            interfacename: self.non_empty(Slot::Interfacename),
            nodegraph: self.non_empty(Slot::Nodegraph),
            nodename: self.non_empty(Slot::Nodename),
            output: self.non_empty(Slot::Output),
        }
    }
    pub(crate) fn has_interfacename(&self) -> bool {
        self.get(Slot::Interfacename).is_some()
    }
    pub(crate) fn uniform(&self) -> Option<&'a str> {
        self.get(Slot::Uniform)
    }
    pub(crate) fn nodedef(&self) -> Option<&'a str> {
        self.non_empty(Slot::Nodedef)
    }
    pub(crate) fn version(&self) -> Option<&'a str> {
        self.get(Slot::Version)
    }
    pub(crate) fn namespace(&self) -> Option<&'a str> {
        self.non_empty(Slot::Namespace)
    }
    pub(crate) fn inherit(&self) -> Option<&'a str> {
        self.non_empty(Slot::Inherit)
    }
    pub(crate) fn defaultgeomprop(&self) -> Option<&'a str> {
        self.non_empty(Slot::Defaultgeomprop)
    }
    pub(crate) fn has_unit_or_unittype(&self) -> bool {
        self.get(Slot::Unit).is_some() || self.get(Slot::Unittype).is_some()
    }
    pub(crate) fn has_collection(&self) -> bool {
        self.get(Slot::Collection).is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ReadOptions, read_str};

    #[test]
    fn one_scan_answers_as_attribute_lookups_do() {
        let text = r#"<materialx version="1.39">
  <nodegraph name="g" namespace="ns">
    <add name="a" type="float" version="1.0"><input name="in1" type="float" nodename="" output="o" collection="c" uniform="true"/></add>
  </nodegraph>
</materialx>"#;
        let doc = read_str(text, "t.mtlx", &ReadOptions::default()).unwrap();
        let keys = AttrKeys::of(&doc);
        for id in doc.all_elements() {
            let a = Attrs::read(&doc, &keys, id);
            let non_empty = |k: &str| doc.attribute(id, k).filter(|v| !v.is_empty());
            assert_eq!(a.type_attr(), doc.attribute(id, "type"));
            assert_eq!(a.value(), doc.attribute(id, "value"));
            assert_eq!(a.binding().nodename, non_empty("nodename"));
            assert_eq!(a.binding().output, non_empty("output"));
            assert_eq!(a.uniform(), doc.attribute(id, "uniform"));
            assert_eq!(a.version(), doc.attribute(id, "version"));
            assert_eq!(a.namespace(), non_empty("namespace"));
            assert_eq!(a.has_collection(), doc.has_attribute(id, "collection"));
        }
        let input = doc.find_path("g/a/in1").unwrap();
        let a = Attrs::read(&doc, &keys, input);
        assert_eq!((a.binding().nodename, a.binding().output, a.uniform()), (None, Some("o"), Some("true")));
        assert!(a.has_collection() && !a.has_interfacename());
    }
}
