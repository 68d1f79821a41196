//! Reading value strings: the rules are described in the [`value`
//! module](super::value).

use super::value::{MAX_STRUCT_DEPTH, Value, ValueError, ValueProblem};
use super::{StandardType, StructType, TypeDesc};

/// Parses `text` as a value of `ty`; `strict` also rejects what MaterialX
/// accepts by ignoring part of the text.
pub(super) fn parse_value(ty: TypeDesc<'_>, text: &str, strict: bool) -> Result<Value, ValueError> {
    Parser { strict }.parse(ty, text, 0)
}

#[derive(Copy, Clone)]
struct Parser {
    strict: bool,
}

impl Parser {
    fn parse(self, ty: TypeDesc<'_>, text: &str, depth: usize) -> Result<Value, ValueError> {
        let fail = |problem| ValueError::new(ty.name(), text, problem);
        match ty {
            TypeDesc::Standard(t) => self.standard(t, text).map_err(fail),
            TypeDesc::Struct(s) => self.structure(s, text, depth),
            TypeDesc::Custom(_) => Ok(Value::String(text.to_owned())),
        }
    }

    fn standard(self, ty: StandardType, text: &str) -> Result<Value, ValueProblem> {
        use StandardType as T;
        Ok(match ty {
            T::Boolean => Value::Boolean(parse_bool(text)?),
            T::Integer => Value::Integer(self.integer(text)?),
            T::Float => Value::Float(self.float(text)?),
            T::Color3 => Value::Color3(self.vector(text)?),
            T::Color4 => Value::Color4(self.vector(text)?),
            T::Vector2 => Value::Vector2(self.vector(text)?),
            T::Vector3 => Value::Vector3(self.vector(text)?),
            T::Vector4 => Value::Vector4(self.vector(text)?),
            T::Matrix33 => {
                let flat: [f32; 9] = self.vector(text)?;
                Value::Matrix33(std::array::from_fn(|r| std::array::from_fn(|c| flat[r * 3 + c])))
            }
            T::Matrix44 => {
                let flat: [f32; 16] = self.vector(text)?;
                Value::Matrix44(std::array::from_fn(|r| std::array::from_fn(|c| flat[r * 4 + c])))
            }
            T::IntegerArray => {
                Value::IntegerArray(self.list(text)?.into_iter().map(|s| self.integer(s)).collect::<Result<_, _>>()?)
            }
            T::BooleanArray => {
                Value::BooleanArray(self.list(text)?.into_iter().map(parse_bool).collect::<Result<_, _>>()?)
            }
            T::FloatArray => {
                Value::FloatArray(self.list(text)?.into_iter().map(|s| self.float(s)).collect::<Result<_, _>>()?)
            }
            T::StringArray => Value::StringArray(self.list(text)?.into_iter().map(str::to_owned).collect()),
            T::Color3Array => Value::Color3Array(self.vector_array(text)?),
            T::Color4Array => Value::Color4Array(self.vector_array(text)?),
            T::Vector2Array => Value::Vector2Array(self.vector_array(text)?),
            T::Vector3Array => Value::Vector3Array(self.vector_array(text)?),
            T::Vector4Array => Value::Vector4Array(self.vector_array(text)?),
            T::String | T::Filename | T::Geomname | T::GeomnameArray => Value::String(text.to_owned()),
            T::Bsdf
            | T::Edf
            | T::Vdf
            | T::SurfaceShader
            | T::VolumeShader
            | T::DisplacementShader
            | T::LightShader
            | T::Material
            | T::MultiOutput
            | T::None => {
                if self.strict && !text.is_empty() {
                    return Err(ValueProblem::NotAValueType);
                }
                Value::String(text.to_owned())
            }
        })
    }

    fn integer(self, piece: &str) -> Result<i32, ValueProblem> {
        let (start, end) = scan_number(piece, false).ok_or_else(|| not_a_number(piece))?;
        self.check_rest(piece, end)?;
        piece[start..end]
            .parse::<i32>()
            .map_err(|_| ValueProblem::OutOfRange { token: piece.to_owned(), kind: "an integer" })
    }

    fn float(self, piece: &str) -> Result<f32, ValueProblem> {
        let (start, end) = scan_number(piece, true).ok_or_else(|| not_a_number(piece))?;
        self.check_rest(piece, end)?;
        match piece[start..end].parse::<f32>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(ValueProblem::OutOfRange { token: piece.to_owned(), kind: "a float" }),
        }
    }

    /// Strict only: nothing but whitespace may follow a number.
    fn check_rest(self, piece: &str, end: usize) -> Result<(), ValueProblem> {
        let rest = &piece[end..];
        if self.strict && !rest.trim_matches(is_c_space).is_empty() {
            return Err(ValueProblem::IgnoredText { token: piece.to_owned(), ignored: rest.to_owned() });
        }
        Ok(())
    }

    /// A vector, color or matrix: pieces split at commas and spaces.
    fn vector<const N: usize>(self, text: &str) -> Result<[f32; N], ValueProblem> {
        let pieces = self.vector_pieces(text)?;
        if pieces.len() != N {
            return Err(ValueProblem::ComponentCount { expected: N, found: pieces.len() });
        }
        let mut out = [0.0; N];
        for (slot, piece) in out.iter_mut().zip(pieces) {
            *slot = self.float(piece)?;
        }
        Ok(out)
    }

    /// mtlx's reading of the vector and color arrays (kept as text by
    /// MaterialX): the components of all items in one list.
    fn vector_array<const N: usize>(self, text: &str) -> Result<Vec<[f32; N]>, ValueProblem> {
        let pieces = self.vector_pieces(text)?;
        if pieces.len() % N != 0 {
            return Err(ValueProblem::IncompleteItem { per_item: N, found: pieces.len() });
        }
        pieces
            .chunks_exact(N)
            .map(|chunk| {
                let mut item = [0.0; N];
                for (slot, piece) in item.iter_mut().zip(chunk) {
                    *slot = self.float(piece)?;
                }
                Ok(item)
            })
            .collect()
    }

    fn vector_pieces(self, text: &str) -> Result<Vec<&str>, ValueProblem> {
        if self.strict && !text.is_empty() && text.split(',').any(|p| p.trim_matches(' ').is_empty()) {
            return Err(ValueProblem::EmptyItem);
        }
        Ok(text.split([',', ' ']).filter(|p| !p.is_empty()).collect())
    }

    /// The items of `integerarray`, `floatarray`, `booleanarray` and
    /// `stringarray`: split at commas, empty pieces dropped, the rest trimmed
    /// of spaces.
    fn list(self, text: &str) -> Result<Vec<&str>, ValueProblem> {
        let mut items = Vec::new();
        for piece in text.split(',') {
            if piece.is_empty() {
                if self.strict && !text.is_empty() {
                    return Err(ValueProblem::EmptyItem);
                }
                continue;
            }
            items.push(piece.trim_matches(' '));
        }
        Ok(items)
    }

    fn structure(self, ty: StructType<'_>, text: &str, depth: usize) -> Result<Value, ValueError> {
        let fail = |problem| ValueError::new(ty.name(), text, problem);
        if depth >= MAX_STRUCT_DEPTH {
            return Err(fail(ValueProblem::TooDeep));
        }
        let inner =
            text.strip_prefix('{').and_then(|t| t.strip_suffix('}')).ok_or_else(|| fail(ValueProblem::NotBraced))?;
        let mut initializers = split_initializers(inner);
        if initializers.last() == Some(&"") {
            // `{a;}` is `{a}`; `{;}` is one empty initializer, which cannot
            // be written otherwise.
            let before = initializers.len().checked_sub(2).map(|i| initializers[i]);
            if self.strict && before.is_some_and(|p| !p.is_empty()) {
                return Err(fail(ValueProblem::EmptyItem));
            }
            initializers.pop();
        }
        if initializers.len() != ty.member_count() {
            return Err(fail(ValueProblem::MemberCount { expected: ty.member_count(), found: initializers.len() }));
        }
        let mut values = Vec::with_capacity(initializers.len());
        for (member, initializer) in ty.members().zip(initializers) {
            let parsed = match member.type_desc() {
                Some(member_ty) => self.parse(member_ty, initializer, depth + 1),
                None if self.strict => Err(ValueError::new(member.type_name(), initializer, ValueProblem::UnknownType)),
                None => Ok(Value::String(initializer.to_owned())),
            };
            values.push(parsed.map_err(|error| {
                fail(ValueProblem::Member { member: member.name().to_owned(), error: Box::new(error) })
            })?);
        }
        Ok(Value::Struct(values))
    }
}

/// `true` or `false`, exactly.
fn parse_bool(piece: &str) -> Result<bool, ValueProblem> {
    match piece {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(ValueProblem::NotABoolean { token: piece.to_owned() }),
    }
}

fn not_a_number(piece: &str) -> ValueProblem {
    ValueProblem::NotANumber { token: piece.to_owned() }
}

/// C's `isspace` in the classic locale, which a C++ stream skips before a
/// number.
fn is_c_space(c: char) -> bool {
    matches!(c, ' ' | '\t' | '\n' | '\x0b' | '\x0c' | '\r')
}

/// The span of the number a C++ stream reads at the start of `piece`, after
/// skipping whitespace: an optional sign and digits, and for a float an
/// optional fraction and exponent. `None` where the stream fails: no digit
/// before the exponent, or an exponent marker without digits (`1e`, `1e+`),
/// which the stream has already consumed when it finds it incomplete.
fn scan_number(piece: &str, float: bool) -> Option<(usize, usize)> {
    let bytes = piece.as_bytes();
    let start = piece.len() - piece.trim_start_matches(is_c_space).len();
    let mut i = start;
    let digits = |i: &mut usize| {
        let from = *i;
        while *i < bytes.len() && bytes[*i].is_ascii_digit() {
            *i += 1;
        }
        *i - from
    };
    if matches!(bytes.get(i), Some(b'+' | b'-')) {
        i += 1;
    }
    let mut mantissa = digits(&mut i);
    if float {
        if bytes.get(i) == Some(&b'.') {
            i += 1;
            mantissa += digits(&mut i);
        }
        if mantissa > 0 && matches!(bytes.get(i), Some(b'e' | b'E')) {
            i += 1;
            if matches!(bytes.get(i), Some(b'+' | b'-')) {
                i += 1;
            }
            if digits(&mut i) == 0 {
                return None;
            }
        }
    }
    (mantissa > 0).then_some((start, i))
}

/// The initializers of a struct value (the text between its braces): split
/// at the `;`s outside nested braces.
fn split_initializers(inner: &str) -> Vec<&str> {
    let mut pieces = Vec::new();
    let mut depth = 0usize;
    let mut from = 0;
    for (i, b) in inner.bytes().enumerate() {
        match b {
            b'{' => depth += 1,
            b'}' => depth = depth.saturating_sub(1),
            b';' if depth == 0 => {
                pieces.push(&inner[from..i]);
                from = i + 1;
            }
            _ => {}
        }
    }
    pieces.push(&inner[from..]);
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scans_like_a_stream() {
        assert_eq!(scan_number("1.5x", true), Some((0, 3)));
        assert_eq!(scan_number(" \n-.5", true), Some((2, 5)));
        assert_eq!(scan_number("1e5e", true), Some((0, 3)));
        assert_eq!(scan_number("1.5.3", true), Some((0, 3)));
        assert_eq!(scan_number("1e", true), None);
        assert_eq!(scan_number("1e+", true), None);
        assert_eq!(scan_number(".", true), None);
        assert_eq!(scan_number("e5", true), None);
        assert_eq!(scan_number("+-1", true), None);
        assert_eq!(scan_number("1.0", false), Some((0, 1)));
        assert_eq!(scan_number("0x10", false), Some((0, 1)));
        assert_eq!(scan_number("-", false), None);
    }

    #[test]
    fn splits_initializers_outside_braces() {
        assert_eq!(split_initializers("{1;2};hi"), ["{1;2}", "hi"]);
        assert_eq!(split_initializers(""), [""]);
        assert_eq!(split_initializers(";"), ["", ""]);
    }
}
