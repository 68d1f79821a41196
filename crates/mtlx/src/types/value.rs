//! Values: what a `value` attribute holds once parsed in its type.

use std::fmt::{self, Write as _};

/// How deeply struct values may nest before parsing gives up.
pub const MAX_STRUCT_DEPTH: usize = 64;

/// A parsed value.
///
/// Floats are `f32` and integers `i32`, as in MaterialX. A value does not
/// record its type name: `string`, `filename`, `geomname` and the types
/// MaterialX keeps as text are all [`Value::String`]. Equality is exact
/// component equality (so `0.5,0.5` and `0.5, 0.5` give equal values, as do
/// `1` and `1.0`; `0` equals `-0`). Parsing never yields NaN or infinity.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A `boolean`.
    Boolean(bool),
    /// An `integer`.
    Integer(i32),
    /// A `float`.
    Float(f32),
    /// A `color3`.
    Color3([f32; 3]),
    /// A `color4`.
    Color4([f32; 4]),
    /// A `vector2`.
    Vector2([f32; 2]),
    /// A `vector3`.
    Vector3([f32; 3]),
    /// A `vector4`.
    Vector4([f32; 4]),
    /// A `matrix33`, as its rows.
    Matrix33([[f32; 3]; 3]),
    /// A `matrix44`, as its rows.
    Matrix44([[f32; 4]; 4]),
    /// Text: `string`, `filename`, `geomname`, and every type MaterialX
    /// keeps as text (closures, shaders, opaque typedefs, unknown names).
    String(String),
    /// An `integerarray`.
    IntegerArray(Vec<i32>),
    /// A `booleanarray`.
    BooleanArray(Vec<bool>),
    /// A `floatarray`.
    FloatArray(Vec<f32>),
    /// A `color3array`.
    Color3Array(Vec<[f32; 3]>),
    /// A `color4array`.
    Color4Array(Vec<[f32; 4]>),
    /// A `vector2array`.
    Vector2Array(Vec<[f32; 2]>),
    /// A `vector3array`.
    Vector3Array(Vec<[f32; 3]>),
    /// A `vector4array`.
    Vector4Array(Vec<[f32; 4]>),
    /// A `stringarray`.
    StringArray(Vec<String>),
    /// A struct value: one value per member, in declaration order.
    Struct(Vec<Value>),
}

impl Value {
    /// The value printed exactly as MaterialX 1.39.5's `getValueString`
    /// prints it (six significant digits for floats: lossy, see the
    /// [module documentation](crate::types#values)).
    pub fn to_materialx_string(&self) -> String {
        let mut out = String::new();
        write_value(&mut out, self, FloatStyle::MaterialX);
        out
    }

    /// The boolean, if this is one.
    pub fn as_bool(&self) -> Option<bool> {
        match self {
            Value::Boolean(b) => Some(*b),
            _ => None,
        }
    }

    /// The integer, if this is one.
    pub fn as_integer(&self) -> Option<i32> {
        match self {
            Value::Integer(i) => Some(*i),
            _ => None,
        }
    }

    /// The float, if this is one.
    pub fn as_float(&self) -> Option<f32> {
        match self {
            Value::Float(f) => Some(*f),
            _ => None,
        }
    }

    /// The text, if this is a [`Value::String`].
    pub fn as_str(&self) -> Option<&str> {
        match self {
            Value::String(s) => Some(s),
            _ => None,
        }
    }

    /// The components of a float value, vector, color or matrix (row-major),
    /// or the items of a `floatarray` or vector array, flattened.
    pub fn components(&self) -> Option<&[f32]> {
        Some(match self {
            Value::Float(f) => std::slice::from_ref(f),
            Value::Color3(c) | Value::Vector3(c) => c,
            Value::Color4(c) | Value::Vector4(c) => c,
            Value::Vector2(c) => c,
            Value::Matrix33(m) => m.as_flattened(),
            Value::Matrix44(m) => m.as_flattened(),
            Value::FloatArray(a) => a,
            Value::Color3Array(a) | Value::Vector3Array(a) => a.as_flattened(),
            Value::Color4Array(a) | Value::Vector4Array(a) => a.as_flattened(),
            Value::Vector2Array(a) => a.as_flattened(),
            _ => return None,
        })
    }
}

/// Prints the value in MaterialX's format, with floats given as many digits
/// as they need to read back exactly (see the [module documentation](crate::types#values)).
impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut out = String::new();
        write_value(&mut out, self, FloatStyle::RoundTrip);
        f.write_str(&out)
    }
}

#[derive(Copy, Clone, PartialEq, Eq)]
enum FloatStyle {
    /// `%.6g`, as MaterialX.
    MaterialX,
    /// The shortest `%.Ng` (N from 6 to 9) that reads back exactly.
    RoundTrip,
}

/// MaterialX's `ARRAY_PREFERRED_SEPARATOR`.
const SEPARATOR: &str = ", ";

fn write_value(out: &mut String, value: &Value, style: FloatStyle) {
    match value {
        Value::Boolean(b) => out.push_str(if *b { "true" } else { "false" }),
        Value::Integer(i) => {
            let _ = write!(out, "{i}");
        }
        Value::Float(x) => write_float(out, *x, style),
        Value::Color3(c) | Value::Vector3(c) => write_floats(out, c, style),
        Value::Color4(c) | Value::Vector4(c) => write_floats(out, c, style),
        Value::Vector2(c) => write_floats(out, c, style),
        Value::Matrix33(m) => write_floats(out, m.as_flattened(), style),
        Value::Matrix44(m) => write_floats(out, m.as_flattened(), style),
        Value::String(s) => out.push_str(s),
        Value::IntegerArray(a) => {
            for (i, x) in a.iter().enumerate() {
                if i > 0 {
                    out.push_str(SEPARATOR);
                }
                let _ = write!(out, "{x}");
            }
        }
        Value::BooleanArray(a) => {
            for (i, b) in a.iter().enumerate() {
                if i > 0 {
                    out.push_str(SEPARATOR);
                }
                out.push_str(if *b { "true" } else { "false" });
            }
        }
        Value::FloatArray(a) => write_floats(out, a, style),
        Value::Color3Array(a) | Value::Vector3Array(a) => write_floats(out, a.as_flattened(), style),
        Value::Color4Array(a) | Value::Vector4Array(a) => write_floats(out, a.as_flattened(), style),
        Value::Vector2Array(a) => write_floats(out, a.as_flattened(), style),
        Value::StringArray(items) => {
            for (i, s) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str(SEPARATOR);
                } else if s.is_empty() && style == FloatStyle::RoundTrip {
                    // MaterialX drops an empty first piece when reading, so
                    // an empty first item needs a space to survive.
                    out.push(' ');
                }
                out.push_str(s);
            }
        }
        Value::Struct(members) => {
            if members.is_empty() {
                return;
            }
            out.push('{');
            let mut last_start = out.len();
            for (i, m) in members.iter().enumerate() {
                if i > 0 {
                    out.push(';');
                }
                last_start = out.len();
                write_value(out, m, style);
            }
            if style == FloatStyle::RoundTrip && out.len() == last_start {
                // MaterialX drops an empty last initializer when reading.
                out.push(';');
            }
            out.push('}');
        }
    }
}

fn write_floats(out: &mut String, xs: &[f32], style: FloatStyle) {
    for (i, x) in xs.iter().enumerate() {
        if i > 0 {
            out.push_str(SEPARATOR);
        }
        write_float(out, *x, style);
    }
}

fn write_float(out: &mut String, x: f32, style: FloatStyle) {
    match style {
        FloatStyle::MaterialX => format_g(out, f64::from(x), 6),
        FloatStyle::RoundTrip => {
            let start = out.len();
            for precision in 6..9 {
                format_g(out, f64::from(x), precision);
                if out[start..].parse::<f32>().is_ok_and(|y| y.to_bits() == x.to_bits()) {
                    return;
                }
                out.truncate(start);
            }
            // Nine significant digits always identify an f32.
            format_g(out, f64::from(x), 9);
        }
    }
}

/// C's `printf("%.{precision}g", x)`, which is what `ostream << float`
/// produces at that precision in the default float field: style `e` when
/// the decimal exponent X (after rounding) is below -4 or at least the
/// precision, else style `f` with `precision - 1 - X` decimals, then trailing
/// zeros and a bare point removed. Rust's formatting rounds exactly (ties to
/// even), as glibc does.
fn format_g(out: &mut String, x: f64, precision: usize) {
    if !x.is_finite() {
        // Never produced by parsing; printed as C would.
        out.push_str(if x.is_nan() {
            "nan"
        } else if x > 0.0 {
            "inf"
        } else {
            "-inf"
        });
        return;
    }
    if x == 0.0 {
        out.push_str(if x.is_sign_negative() { "-0" } else { "0" });
        return;
    }
    let precision = precision.max(1);
    let scientific = format!("{:.*e}", precision - 1, x);
    let (mantissa, exponent) = scientific.split_once('e').unwrap_or((&scientific, "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    if exponent < -4 || exponent >= precision as i32 {
        out.push_str(strip_fraction_zeros(mantissa));
        out.push('e');
        out.push(if exponent < 0 { '-' } else { '+' });
        let _ = write!(out, "{:02}", exponent.unsigned_abs());
    } else {
        let decimals = (precision as i32 - 1 - exponent) as usize;
        let fixed = format!("{x:.decimals$}");
        out.push_str(strip_fraction_zeros(&fixed));
    }
}

fn strip_fraction_zeros(s: &str) -> &str {
    if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { s }
}

/// A value string that does not parse in its type.
///
/// Its [`Display`](fmt::Display) is a self-contained message:
/// ``invalid color3 value "1, 2": expected 3 components, found 2``.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ValueError {
    type_name: String,
    text: String,
    problem: ValueProblem,
}

impl ValueError {
    pub(crate) fn new(type_name: &str, text: &str, problem: ValueProblem) -> ValueError {
        ValueError { type_name: type_name.to_owned(), text: text.to_owned(), problem }
    }

    /// The name of the type the text was parsed as.
    pub fn type_name(&self) -> &str {
        &self.type_name
    }

    /// The text that did not parse.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// What is wrong with it.
    pub fn problem(&self) -> &ValueProblem {
        &self.problem
    }

    /// Whether MaterialX 1.39.5 accepts the text all the same: the problem
    /// is one only [`parse_strict`](super::parse_strict) reports.
    pub fn is_strict_only(&self) -> bool {
        match &self.problem {
            ValueProblem::IgnoredText { .. }
            | ValueProblem::EmptyItem
            | ValueProblem::NotAValueType
            | ValueProblem::UnknownType => true,
            ValueProblem::Member { error, .. } => error.is_strict_only(),
            _ => false,
        }
    }

    /// Whether MaterialX 1.39.5 reads the text without complaint: the
    /// problem is one only [`parse_strict`](super::parse_strict) reports, or
    /// the type is one MaterialX keeps as text (`color3array`,
    /// `vector2array`... which mtlx reads and checks), here or in a struct
    /// member. A validator matching MaterialX's "Invalid value" reports only
    /// the errors where this is `false`.
    pub fn materialx_accepts(&self) -> bool {
        if self.is_strict_only() {
            return true;
        }
        match &self.problem {
            ValueProblem::Member { error, .. } => error.materialx_accepts(),
            _ => {
                super::StandardType::from_name(&self.type_name).is_some_and(|t| t.is_array() && t.component_count() > 1)
            }
        }
    }
}

impl fmt::Display for ValueError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid {} value {:?}: {}", self.type_name, self.text, self.problem)
    }
}

impl std::error::Error for ValueError {}

/// What makes a value string invalid.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ValueProblem {
    /// A piece that does not start with a number.
    #[error("`{token}` is not a number")]
    NotANumber {
        /// The piece, as written.
        token: String,
    },
    /// A number that does not fit the type (`f32` or `i32`).
    #[error("`{token}` is out of range for {kind}")]
    OutOfRange {
        /// The piece, as written.
        token: String,
        /// `a float` or `an integer`.
        kind: &'static str,
    },
    /// A boolean that is not `true` or `false`.
    #[error("`{token}` is not `true` or `false`")]
    NotABoolean {
        /// The piece, as written.
        token: String,
    },
    /// A vector, color or matrix with the wrong number of components.
    #[error("expected {expected} components, found {found}")]
    ComponentCount {
        /// The type's component count.
        expected: usize,
        /// How many pieces the text has.
        found: usize,
    },
    /// A vector array whose component count is not a multiple of its
    /// element's.
    #[error("expected a multiple of {per_item} components, found {found}")]
    IncompleteItem {
        /// Components per item.
        per_item: usize,
        /// How many pieces the text has.
        found: usize,
    },
    /// A struct value not written `{...}`.
    #[error("a struct value is written `{{member;member...}}`")]
    NotBraced,
    /// A struct value with the wrong number of initializers.
    #[error("expected {expected} initializers, found {found}")]
    MemberCount {
        /// How many members the struct has.
        expected: usize,
        /// How many initializers the text has.
        found: usize,
    },
    /// A struct initializer that does not parse in its member's type.
    #[error("member `{member}`: {error}")]
    Member {
        /// The member's name.
        member: String,
        /// Why its initializer does not parse.
        error: Box<ValueError>,
    },
    /// Structs nested deeper than [`MAX_STRUCT_DEPTH`].
    #[error("structs nest more than {MAX_STRUCT_DEPTH} deep")]
    TooDeep,
    /// Strict only: text after a number, which MaterialX ignores.
    #[error("`{ignored}` after the number in `{token}` would be ignored")]
    IgnoredText {
        /// The piece, as written.
        token: String,
        /// The part of it MaterialX ignores.
        ignored: String,
    },
    /// Strict only: an empty item (`1,,2`, a leading or trailing comma, a
    /// trailing `;` in a struct), which MaterialX drops.
    #[error("an empty item would be dropped")]
    EmptyItem,
    /// Strict only: text on a type that has no values (a closure, shader,
    /// `material`, `multioutput` or `none`), which MaterialX keeps as a
    /// string.
    #[error("values of this type cannot be written as text")]
    NotAValueType,
    /// Strict only: a type name that is neither standard nor declared.
    #[error("the type is neither a standard type nor declared by a typedef")]
    UnknownType,
    /// A name that is not among an input's `enum` names.
    #[error("`{name}` is not one of the enum names `{names}`")]
    NotInEnum {
        /// The name looked up.
        name: String,
        /// The `enum` attribute.
        names: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    fn g(x: f64, p: usize) -> String {
        let mut s = String::new();
        format_g(&mut s, x, p);
        s
    }

    #[test]
    fn format_g_matches_printf() {
        // Expected strings are C's printf("%.6g").
        assert_eq!(g(0.1f32 as f64, 6), "0.1");
        assert_eq!(g(1.0, 6), "1");
        assert_eq!(g(1e-7f32 as f64, 6), "1e-07");
        assert_eq!(g(1234567.0, 6), "1.23457e+06");
        assert_eq!(g(123456.0, 6), "123456");
        assert_eq!(g(999999.5, 6), "1e+06");
        assert_eq!(g(0.0001, 6), "0.0001");
        assert_eq!(g(0.00001, 6), "1e-05");
        assert_eq!(g(-0.0, 6), "-0");
        assert_eq!(g(1e10, 6), "1e+10");
        assert_eq!(g(3.4028234663852886e38, 6), "3.40282e+38");
        assert_eq!(g(1.401298464324817e-45, 6), "1.4013e-45");
        assert_eq!(g(0.125, 2), "0.12");
        assert_eq!(g(9.9999996, 6), "10");
        assert_eq!(g(1e100, 6), "1e+100");
    }

    #[test]
    fn round_trip_floats_use_few_digits() {
        assert_eq!(Value::Float(0.1).to_string(), "0.1");
        // The f32 nearest 0.123456789 needs eight digits; MaterialX prints six.
        let x: f32 = "0.123456789".parse().unwrap();
        assert_eq!(Value::Float(x).to_string(), "0.12345679");
        assert_eq!(Value::Float(x).to_materialx_string(), "0.123457");
        assert_eq!(Value::Float(16777216.0).to_string(), "16777216");
        assert_eq!(Value::Float(16777216.0).to_materialx_string(), "1.67772e+07");
        assert_eq!(Value::Float(1e-7).to_string(), "1e-07");
    }

    #[test]
    fn lists_and_structs_print_as_materialx() {
        assert_eq!(Value::Color3([1.0, 0.5, 0.0]).to_string(), "1, 0.5, 0");
        assert_eq!(Value::BooleanArray(vec![true, false]).to_string(), "true, false");
        assert_eq!(Value::IntegerArray(vec![]).to_string(), "");
        let m = Value::Matrix33([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]]);
        assert_eq!(m.to_string(), "1, 2, 3, 4, 5, 6, 7, 8, 9");
        let s = Value::Struct(vec![Value::Float(0.5), Value::Struct(vec![Value::Integer(1)])]);
        assert_eq!(s.to_string(), "{0.5;{1}}");
        assert_eq!(Value::Struct(vec![]).to_string(), "");
    }

    #[test]
    fn display_keeps_what_materialx_printing_loses() {
        let items = Value::StringArray(vec![String::new(), "a".into()]);
        assert_eq!(items.to_materialx_string(), ", a");
        assert_eq!(items.to_string(), " , a");
        let s = Value::Struct(vec![Value::String("a".into()), Value::String(String::new())]);
        assert_eq!(s.to_materialx_string(), "{a;}");
        assert_eq!(s.to_string(), "{a;;}");
    }

    #[test]
    fn error_messages() {
        let e = ValueError::new("color3", "1, 2", ValueProblem::ComponentCount { expected: 3, found: 2 });
        assert_eq!(e.to_string(), "invalid color3 value \"1, 2\": expected 3 components, found 2");
        assert!(!e.is_strict_only());
    }
}
