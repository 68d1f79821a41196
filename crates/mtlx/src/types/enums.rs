//! Enumerations: an input's `enum` attribute names its allowed values
//! (`enum="constant,clamp,periodic,mirror"`), and `enumvalues`, when present,
//! gives the value each name stands for, in the input's type.

use super::value::{Value, ValueError, ValueProblem};
use super::{StandardType, TypeDesc, parse};

/// The names of an `enum` attribute: split at commas and trimmed of spaces,
/// as MaterialX's shader generators read them. Empty names are skipped.
pub fn enum_names(enum_attr: &str) -> impl Iterator<Item = &str> + '_ {
    enum_attr.split(',').map(|n| n.trim_matches(' ')).filter(|n| !n.is_empty())
}

/// The position of `name` among the names of `enum_attr`.
pub fn enum_index(enum_attr: &str, name: &str) -> Option<usize> {
    enum_names(enum_attr).position(|n| n == name)
}

/// The value the enum name `name` stands for in an input of type `ty`.
///
/// With an `enumvalues` attribute, its item at `name`'s position, read as an
/// array of `ty` (`enumvalues="0,0, 1,1"` for a `vector2` holds two items).
/// Without one, the position itself as an `integer`, which is what
/// MaterialX's shader generators substitute for a string enum.
///
/// An error when `name` is not among the names, when `enumvalues` does not
/// parse, or when it has no item at that position.
pub fn enum_value(
    ty: TypeDesc<'_>,
    enum_attr: &str,
    enumvalues: Option<&str>,
    name: &str,
) -> Result<Value, ValueError> {
    let fail = |problem| ValueError::new(ty.name(), name, problem);
    let index = enum_index(enum_attr, name)
        .ok_or_else(|| fail(ValueProblem::NotInEnum { name: name.to_owned(), names: enum_attr.to_owned() }))?;
    let Some(values) = enumvalues else {
        return Ok(Value::Integer(index as i32));
    };
    let missing = || fail(ValueProblem::NotInEnum { name: name.to_owned(), names: enum_attr.to_owned() });
    let standard = ty.standard();
    let array = standard.and_then(StandardType::array_type);
    match (standard, array) {
        (Some(element), Some(array)) => {
            let items = parse(TypeDesc::Standard(array), values)?;
            item(&items, element, index).ok_or_else(missing)
        }
        // Matrices and types without an array form: one item only.
        _ if index == 0 => parse(ty, values),
        _ => Err(missing()),
    }
}

/// Item `index` of an array value, as a value of the element type.
fn item(array: &Value, element: StandardType, index: usize) -> Option<Value> {
    Some(match array {
        Value::IntegerArray(a) => Value::Integer(*a.get(index)?),
        Value::BooleanArray(a) => Value::Boolean(*a.get(index)?),
        Value::FloatArray(a) => Value::Float(*a.get(index)?),
        Value::StringArray(a) => Value::String(a.get(index)?.clone()),
        Value::Color3Array(a) if element == StandardType::Color3 => Value::Color3(*a.get(index)?),
        Value::Color3Array(a) | Value::Vector3Array(a) => Value::Vector3(*a.get(index)?),
        Value::Color4Array(a) if element == StandardType::Color4 => Value::Color4(*a.get(index)?),
        Value::Color4Array(a) | Value::Vector4Array(a) => Value::Vector4(*a.get(index)?),
        Value::Vector2Array(a) => Value::Vector2(*a.get(index)?),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_indexes() {
        let names = "constant, clamp,periodic ,,mirror";
        assert_eq!(enum_names(names).collect::<Vec<_>>(), ["constant", "clamp", "periodic", "mirror"]);
        assert_eq!(enum_index(names, "periodic"), Some(2));
        assert_eq!(enum_index(names, "Periodic"), None);
    }

    #[test]
    fn values() {
        let float = TypeDesc::Standard(StandardType::Float);
        assert_eq!(enum_value(float, "low,high", Some("0.25, 4"), "high"), Ok(Value::Float(4.0)));
        let v2 = TypeDesc::Standard(StandardType::Vector2);
        assert_eq!(enum_value(v2, "a,b", Some("0,0, 1,2"), "b"), Ok(Value::Vector2([1.0, 2.0])));
        let string = TypeDesc::Standard(StandardType::String);
        assert_eq!(enum_value(string, "a,b,c", None, "c"), Ok(Value::Integer(2)));
        let err = enum_value(string, "a,b", None, "z").unwrap_err();
        assert!(matches!(err.problem(), ValueProblem::NotInEnum { .. }));
        assert!(enum_value(float, "a,b", Some("1"), "b").is_err(), "no second item");
        assert!(enum_value(float, "a,b", Some("1, x"), "a").is_err(), "enumvalues do not parse");
        let m33 = TypeDesc::Standard(StandardType::Matrix33);
        assert!(enum_value(m33, "id", Some("1,0,0,0,1,0,0,0,1"), "id").is_ok());
    }
}
