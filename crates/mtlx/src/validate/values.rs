//! Values and units: `unittype` names a unittypedef and `unit` one of the
//! units that type's unitdefs declare (MaterialX's "Unit type definition
//! does not exist in document", "Unit definition does not exist in
//! document").

use super::Checker;
use crate::diagnostic::Code;
use crate::document::{Document, ElementId, ElementKind};
use rustc_hash::{FxHashMap, FxHashSet};

/// The unit types and units of a document and its library, gathered once.
#[derive(Default)]
pub(crate) struct UnitTable {
    types: FxHashSet<String>,
    units: FxHashMap<String, FxHashSet<String>>,
}

impl UnitTable {
    fn build(doc: &Document) -> UnitTable {
        let mut table = UnitTable::default();
        for d in doc.library().into_iter().chain([doc]) {
            for top in d.child_elements(d.root()) {
                match d.kind(top) {
                    ElementKind::UnitTypeDef => {
                        table.types.insert(d.name(top).to_owned());
                    }
                    ElementKind::UnitDef => {
                        let unittype = d.attribute(top, "unittype").unwrap_or("").to_owned();
                        let set = table.units.entry(unittype).or_default();
                        for unit in d.children_of_kind(top, ElementKind::Unit) {
                            set.insert(d.name(unit).to_owned());
                        }
                    }
                    _ => {}
                }
            }
        }
        table
    }
}

pub(super) fn check_units(c: &mut Checker<'_>, id: ElementId) {
    let doc = c.doc;
    if !doc.kind(id).is_value_element() {
        return;
    }
    let Some(unittype) = doc.attribute(id, "unittype").filter(|u| !u.is_empty()) else { return };
    let table = c.units.get_or_insert_with(|| UnitTable::build(doc));
    if !table.types.contains(unittype) {
        c.report_at(
            Code::NoSuchUnitType,
            id,
            "unittype",
            format!("'{}' has unittype '{unittype}', which no unittypedef defines", doc.name(id)),
        );
        return;
    }
    let Some(unit) = doc.attribute(id, "unit").filter(|u| !u.is_empty()) else { return };
    if !table.units.get(unittype).is_some_and(|s| s.contains(unit)) {
        c.report_at(
            Code::NoSuchUnit,
            id,
            "unit",
            format!("'{}' has unit '{unit}', which no unitdef of unit type '{unittype}' declares", doc.name(id)),
        );
    }
}
