//! Types, values and units.
//!
//! - A `type` is a standard type or declared by a typedef (MaterialX does not
//!   check; here it is a warning).
//! - A `value` parses as its type, by [`crate::types`], which reads values as
//!   MaterialX's `createValueFromStrings` does ("Invalid value"). Where
//!   MaterialX reads a value only in part (`1.5x`, `1,,2`), or accepts what
//!   mtlx's reader refuses (a vector array whose length is no multiple of
//!   its item's), the value is a warning instead.
//! - `unittype` names a unittypedef and `unit` one of the units that type's
//!   unitdefs declare (MaterialX's "Unit type definition does not exist in
//!   document", "Unit definition does not exist in document").

use super::Checker;
use super::attrs::Attrs;
use crate::diagnostic::Code;
use crate::document::{Document, ElementId, ElementKind};
use crate::types::{TypeRegistry, ValueProblem};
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
            for top in d.children(d.root()) {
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

/// Elements whose `type` names the type of something.
fn is_typed(kind: ElementKind) -> bool {
    kind.is_value_element() || matches!(kind, ElementKind::Node | ElementKind::GeomPropDef)
}

pub(super) fn check_type_and_value(c: &mut Checker<'_>, registry: &TypeRegistry, id: ElementId, attrs: &Attrs<'_>) {
    let doc = c.doc;
    let kind = doc.kind(id);
    if !is_typed(kind) {
        return;
    }
    let Some(type_name) = attrs.type_attr().filter(|t| !t.is_empty()) else { return };
    let Some(ty) = registry.resolve(type_name) else {
        c.report_at(
            Code::UnknownType,
            id,
            "type",
            format!(
                "'{}' is of type '{type_name}', which is neither a standard type nor declared by a typedef",
                doc.name(id)
            ),
        );
        return;
    };
    if !kind.is_value_element() {
        return;
    }
    let Some(text) = attrs.value() else { return };
    // The strict reading only refuses more than the lenient one: a value it
    // accepts has nothing to report, and most values are such.
    if ty.parse_value_strict(text).is_ok() {
        return;
    }
    match ty.parse_value(text) {
        Err(e) if !e.materialx_accepts() => {
            c.report_at(
                Code::InvalidValue,
                id,
                "value",
                format!("'{}' has value {text:?}, which is no {type_name}: {}", doc.name(id), e),
            );
        }
        Err(e) => c.report_at(
            Code::SloppyValue,
            id,
            "value",
            format!(
                "'{}' has value {text:?}, which MaterialX accepts but is no well-formed {type_name}: {e}",
                doc.name(id)
            ),
        ),
        Ok(_) => {
            if let Err(e) = ty.parse_value_strict(text) {
                // An empty value on a shader or closure input is how
                // MaterialX writes "not connected".
                let empty_shader = text.is_empty() && matches!(e.problem(), ValueProblem::NotAValueType);
                if !empty_shader {
                    c.report_at(
                        Code::SloppyValue,
                        id,
                        "value",
                        format!("'{}' has value {text:?}, which MaterialX reads only in part: {e}", doc.name(id)),
                    );
                }
            }
        }
    }
}
