//! Types and values: the standard MaterialX types, the typedefs a document
//! declares, and the values written in `value` attributes.
//!
//! - [`StandardType`] names every type MaterialX 1.39.5 knows without a
//!   typedef, with the facts code generation and validation need: component
//!   count, closure/shader/material classes, array element types.
//! - [`TypeRegistry`] is built once per document (its data library's typedefs
//!   first, then its own, as MaterialX's `Document::getTypeDef` looks them up)
//!   and answers [`TypeRegistry::resolve`] by hash lookup: a [`TypeDesc`] is a
//!   standard type, a 1.39 struct with `<member>`s ([`StructType`]) or an
//!   opaque custom typedef ([`CustomType`]).
//! - [`Value`] is one parsed value; [`parse`] reads a value string exactly as
//!   MaterialX's `Value::createValueFromStrings` does, and [`Value`]'s
//!   [`Display`](std::fmt::Display) prints it back in MaterialX's format.
//!   See [Values](#values) below for the parsing rules and where mtlx
//!   departs from MaterialX.
//! - [`enum_index`] and [`enum_value`] map the names of an input's `enum`
//!   attribute to values.
//!
//! For validation: [`TypeRegistry::parse_value`] errs exactly where MaterialX
//! reports "Invalid value", except for the types MaterialX keeps as text
//! (vector and color arrays), which mtlx checks too:
//! [`ValueError::materialx_accepts`] tells those apart. [`can_connect`]
//! decides "Mismatched types in port connection".
//!
//! ```
//! use mtlx::types::{TypeRegistry, Value};
//! use mtlx::{ReadOptions, read_str};
//! let text = r#"<materialx version="1.39">
//!   <typedef name="uv_t"><member name="u" type="float"/><member name="v" type="float"/></typedef>
//! </materialx>"#;
//! let doc = read_str(text, "uv.mtlx", &ReadOptions::default()).unwrap();
//! let types = TypeRegistry::new(&doc);
//! let tint = types.parse_value("color3", "1,0.5 0").unwrap();
//! assert_eq!(tint, Value::Color3([1.0, 0.5, 0.0]));
//! assert_eq!(tint.to_string(), "1, 0.5, 0");
//! assert_eq!(types.parse_value("uv_t", "{0.25;1}").unwrap().to_string(), "{0.25;1}");
//! let err = types.parse_value("color3", "1, 0.5").unwrap_err();
//! assert_eq!(err.to_string(), "invalid color3 value \"1, 0.5\": expected 3 components, found 2");
//! ```
//!
//! Nothing here reads or edits the document beyond building the registry; the
//! registry copies what it needs, so it does not borrow the document, but it
//! goes stale when typedefs are edited ([`TypeRegistry::is_current`]).
//!
//! ## Values
//! Values: what a `value` attribute holds once parsed in its type.
//!
//! ## How MaterialX 1.39.5 reads values
//! [`parse`] follows `Value::createValueFromStrings`
//! (`MaterialXCore/Value.cpp`), which reads numbers with C++ streams:
//!
//! - **Numbers** (`float`, `integer`, and each component or item): leading
//!   whitespace is skipped, then the longest number is read and *whatever
//!   follows is ignored*: `1.5x` is 1.5, `1,2` as a float is 1, an integer
//!   written `1.0` or `1e3` is 1, `0x10` is 0. A float has an optional sign,
//!   digits with an optional `.`, and an optional exponent; `inf`, `nan` and
//!   hexadecimal are not read. A float beyond the `f32` range (`1e40`) or an
//!   integer beyond `i32` is rejected; a float too small for `f32` becomes a
//!   subnormal or 0.
//! - **`boolean`**: exactly `true` or `false`; no other spelling and no
//!   surrounding space (`True`, `1`, `yes`, ` true` are rejected).
//! - **Vectors, colors and matrices**: the text is split at every comma *and
//!   every space*, empty pieces are dropped, and there must be exactly as many
//!   pieces as components: `1,2,3`, `1, 2, 3`, `1 2 3`, `,1,,2,3,` are all
//!   `1, 2, 3`, but `1, 2` and `1,2,3,4` are rejected for a `color3`. Tabs
//!   and newlines are not separators (a number may start with them, so
//!   `1,\n2,\n3` reads, but `1\t2\t3` does not). Matrices are row-major.
//! - **`integerarray`, `floatarray`, `booleanarray`, `stringarray`**: split
//!   at commas only, empty pieces dropped, each piece trimmed of spaces (only
//!   `' '`: tabs stay). The empty text is the empty array. A piece of spaces
//!   only is an empty string in a `stringarray` (`a, ,b` has three items) and
//!   an error in the others.
//! - **`string`, `filename`, `geomname`**, and every type MaterialX has no
//!   value class for (`geomnamearray`, the closures and shaders, `material`,
//!   opaque custom typedefs, unknown names): the text itself, untrimmed.
//! - **Structs** (typedefs with members): `{a;b;...}` with exactly one
//!   initializer per member; the first and last characters must be the
//!   braces (no surrounding space), `;` splits only outside nested braces, a
//!   trailing empty initializer is dropped (`{0.1;0.2;}` is two), and each
//!   initializer is read in its member's type, recursively.
//!
//! ## How MaterialX prints values
//! `getValueString` joins components and items with `", "`, prints booleans
//! `true`/`false`, integers in decimal, structs as `{a;b}` (an empty struct as
//! the empty string), and floats as C++'s `ostream << float` does with the
//! default precision 6: `%g`, six significant digits, trailing zeros dropped,
//! exponent form below 1e-4 or from 1e6 (`1`, `0.1`, `1e-07`, `1.23457e+06`,
//! `-0`). [`Value::to_materialx_string`] prints exactly that.
//!
//! Six digits are not enough to give every `f32` back: `0.123456789` prints
//! as `0.123457`, `16777216` as `1.67772e+07`. The [`Display`](fmt::Display)
//! of [`Value`] is MaterialX's format with the fewest significant digits
//! (six to nine) that read back to the same `f32`, so it equals
//! `to_materialx_string` whenever MaterialX's own printing is exact, and
//! reading what it prints always gives the value back. It differs in two
//! more places, where MaterialX's printing cannot be read back: a
//! `stringarray` whose first item is empty (MaterialX prints `, a` for
//! `["", "a"]`, which reads as `["a"]`; Display prints ` , a`), and a struct
//! whose last initializer prints empty (MaterialX prints `{a;}`, which has
//! one initializer; Display prints `{a;;}`).
//!
//! ## Where mtlx departs from MaterialX
//! - `color3array`, `color4array`, `vector2array`, `vector3array` and
//!   `vector4array` have no value class in MaterialX 1.39.5, which keeps them
//!   as text and accepts anything. mtlx reads them as flat lists of
//!   components with the separators of vectors (`0.1,0.2,0.3, 0.4,0.5,0.6`),
//!   whose count must be a multiple of the element's.
//! - A struct initializer that does not parse in its member's type (`{0.1;x}`
//!   for two floats) is an error here. MaterialX returns a struct holding a
//!   null member, which crashes its own printing.
//! - Nesting deeper than [`MAX_STRUCT_DEPTH`] is an error instead of a deep
//!   recursion.
//!
//! [`parse_strict`] also rejects what MaterialX accepts
//! by ignoring part of the text; see [`ValueProblem`] for its extra cases.

mod enums;
mod parse;
mod value;

pub use enums::{enum_index, enum_names, enum_value};
pub use value::{MAX_STRUCT_DEPTH, Value, ValueError, ValueProblem};

use crate::document::{Change, Document, ElementId, ElementKind, Phase};
use rustc_hash::FxHashMap;
use std::fmt;

/// A type MaterialX 1.39.5 knows by name, without a typedef.
///
/// These are the types of the standard libraries' typedefs (`stdlib_defs.mtlx`
/// and `pbrlib_defs.mtlx`), plus `booleanarray` (which MaterialX's value
/// classes support though no library declares it) and `multioutput` (the type
/// of a node with several outputs).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum StandardType {
    /// `boolean`: `true` or `false`.
    Boolean,
    /// `integer`: a 32-bit signed integer.
    Integer,
    /// `float`: a 32-bit float.
    Float,
    /// `color3`: three floats.
    Color3,
    /// `color4`: four floats.
    Color4,
    /// `vector2`: two floats.
    Vector2,
    /// `vector3`: three floats.
    Vector3,
    /// `vector4`: four floats.
    Vector4,
    /// `matrix33`: nine floats, row-major.
    Matrix33,
    /// `matrix44`: sixteen floats, row-major.
    Matrix44,
    /// `string`.
    String,
    /// `filename`: a string naming a file; connects only to `filename`.
    Filename,
    /// `geomname`: a string naming geometry.
    Geomname,
    /// `integerarray`.
    IntegerArray,
    /// `booleanarray`.
    BooleanArray,
    /// `floatarray`.
    FloatArray,
    /// `color3array`.
    Color3Array,
    /// `color4array`.
    Color4Array,
    /// `vector2array`.
    Vector2Array,
    /// `vector3array`.
    Vector3Array,
    /// `vector4array`.
    Vector4Array,
    /// `stringarray`.
    StringArray,
    /// `geomnamearray`.
    GeomnameArray,
    /// `BSDF`: a closure.
    Bsdf,
    /// `EDF`: a closure.
    Edf,
    /// `VDF`: a closure.
    Vdf,
    /// `surfaceshader`.
    SurfaceShader,
    /// `volumeshader`.
    VolumeShader,
    /// `displacementshader`.
    DisplacementShader,
    /// `lightshader`.
    LightShader,
    /// `material`.
    Material,
    /// `multioutput`: the type of a node with several outputs.
    MultiOutput,
    /// `none`.
    None,
}

impl StandardType {
    /// Every standard type, in declaration order.
    pub const ALL: [StandardType; 33] = [
        StandardType::Boolean,
        StandardType::Integer,
        StandardType::Float,
        StandardType::Color3,
        StandardType::Color4,
        StandardType::Vector2,
        StandardType::Vector3,
        StandardType::Vector4,
        StandardType::Matrix33,
        StandardType::Matrix44,
        StandardType::String,
        StandardType::Filename,
        StandardType::Geomname,
        StandardType::IntegerArray,
        StandardType::BooleanArray,
        StandardType::FloatArray,
        StandardType::Color3Array,
        StandardType::Color4Array,
        StandardType::Vector2Array,
        StandardType::Vector3Array,
        StandardType::Vector4Array,
        StandardType::StringArray,
        StandardType::GeomnameArray,
        StandardType::Bsdf,
        StandardType::Edf,
        StandardType::Vdf,
        StandardType::SurfaceShader,
        StandardType::VolumeShader,
        StandardType::DisplacementShader,
        StandardType::LightShader,
        StandardType::Material,
        StandardType::MultiOutput,
        StandardType::None,
    ];

    /// The type's name as written in documents (`color3`, `BSDF`...).
    pub fn name(self) -> &'static str {
        use StandardType::*;
        match self {
            Boolean => "boolean",
            Integer => "integer",
            Float => "float",
            Color3 => "color3",
            Color4 => "color4",
            Vector2 => "vector2",
            Vector3 => "vector3",
            Vector4 => "vector4",
            Matrix33 => "matrix33",
            Matrix44 => "matrix44",
            String => "string",
            Filename => "filename",
            Geomname => "geomname",
            IntegerArray => "integerarray",
            BooleanArray => "booleanarray",
            FloatArray => "floatarray",
            Color3Array => "color3array",
            Color4Array => "color4array",
            Vector2Array => "vector2array",
            Vector3Array => "vector3array",
            Vector4Array => "vector4array",
            StringArray => "stringarray",
            GeomnameArray => "geomnamearray",
            Bsdf => "BSDF",
            Edf => "EDF",
            Vdf => "VDF",
            SurfaceShader => "surfaceshader",
            VolumeShader => "volumeshader",
            DisplacementShader => "displacementshader",
            LightShader => "lightshader",
            Material => "material",
            MultiOutput => "multioutput",
            None => "none",
        }
    }

    /// The standard type called `name`. Names are case-sensitive, as in
    /// MaterialX (`BSDF`, not `bsdf`).
    pub fn from_name(name: &str) -> Option<StandardType> {
        use StandardType::*;
        Some(match name {
            "boolean" => Boolean,
            "integer" => Integer,
            "float" => Float,
            "color3" => Color3,
            "color4" => Color4,
            "vector2" => Vector2,
            "vector3" => Vector3,
            "vector4" => Vector4,
            "matrix33" => Matrix33,
            "matrix44" => Matrix44,
            "string" => String,
            "filename" => Filename,
            "geomname" => Geomname,
            "integerarray" => IntegerArray,
            "booleanarray" => BooleanArray,
            "floatarray" => FloatArray,
            "color3array" => Color3Array,
            "color4array" => Color4Array,
            "vector2array" => Vector2Array,
            "vector3array" => Vector3Array,
            "vector4array" => Vector4Array,
            "stringarray" => StringArray,
            "geomnamearray" => GeomnameArray,
            "BSDF" => Bsdf,
            "EDF" => Edf,
            "VDF" => Vdf,
            "surfaceshader" => SurfaceShader,
            "volumeshader" => VolumeShader,
            "displacementshader" => DisplacementShader,
            "lightshader" => LightShader,
            "material" => Material,
            "multioutput" => MultiOutput,
            "none" => None,
            _ => return Option::None,
        })
    }

    /// How many scalars one value holds: 3 for `color3`, 16 for `matrix44`,
    /// 1 for booleans, integers, floats and the string types. For an array
    /// type, the count of one element (3 for `color3array`). 0 for the types
    /// that have no values (closures, shaders, `material`, `multioutput`,
    /// `none`).
    pub fn component_count(self) -> usize {
        use StandardType::*;
        match self {
            Boolean | Integer | Float | String | Filename | Geomname => 1,
            IntegerArray | BooleanArray | FloatArray | StringArray | GeomnameArray => 1,
            Vector2 | Vector2Array => 2,
            Color3 | Vector3 | Color3Array | Vector3Array => 3,
            Color4 | Vector4 | Color4Array | Vector4Array => 4,
            Matrix33 => 9,
            Matrix44 => 16,
            Bsdf | Edf | Vdf | SurfaceShader | VolumeShader | DisplacementShader | LightShader | Material
            | MultiOutput | None => 0,
        }
    }

    /// Whether this is an array type (`floatarray`, `color3array`...).
    pub fn is_array(self) -> bool {
        self.element_type().is_some()
    }

    /// The element type of an array type (`color3` for `color3array`).
    pub fn element_type(self) -> Option<StandardType> {
        use StandardType::*;
        Some(match self {
            IntegerArray => Integer,
            BooleanArray => Boolean,
            FloatArray => Float,
            Color3Array => Color3,
            Color4Array => Color4,
            Vector2Array => Vector2,
            Vector3Array => Vector3,
            Vector4Array => Vector4,
            StringArray => String,
            GeomnameArray => Geomname,
            _ => return Option::None,
        })
    }

    /// The array type whose elements are of this type (`color3array` for
    /// `color3`); `None` when MaterialX has no such array type.
    pub fn array_type(self) -> Option<StandardType> {
        StandardType::ALL.into_iter().find(|t| t.element_type() == Some(self))
    }

    /// Whether this is a closure type: `BSDF`, `EDF` or `VDF`.
    pub fn is_closure(self) -> bool {
        matches!(self, StandardType::Bsdf | StandardType::Edf | StandardType::Vdf)
    }

    /// Whether this is a shader type: `surfaceshader`, `volumeshader`,
    /// `displacementshader` or `lightshader` (semantic `shader` in
    /// `stdlib_defs.mtlx`).
    pub fn is_shader(self) -> bool {
        use StandardType::*;
        matches!(self, SurfaceShader | VolumeShader | DisplacementShader | LightShader)
    }

    /// Whether this is the `material` type.
    pub fn is_material(self) -> bool {
        self == StandardType::Material
    }

    /// Whether values of this type can be written as text. Closures, shaders,
    /// `material`, `multioutput` and `none` have no values: ports of these
    /// types are only ever connected (the libraries give them `value=""`).
    pub fn is_value_type(self) -> bool {
        self.component_count() > 0
    }

    /// Whether the type has the `color` semantic in the standard library:
    /// `color3`, `color4` and their arrays.
    pub fn is_color(self) -> bool {
        use StandardType::*;
        matches!(self, Color3 | Color4 | Color3Array | Color4Array)
    }

    /// Whether this is `matrix33` or `matrix44`.
    pub fn is_matrix(self) -> bool {
        matches!(self, StandardType::Matrix33 | StandardType::Matrix44)
    }

    /// Whether values of this type are text: `string`, `filename` and
    /// `geomname`.
    pub fn is_string(self) -> bool {
        use StandardType::*;
        matches!(self, String | Filename | Geomname)
    }

    /// Parses `text` as a value of this type by MaterialX 1.39.5's rules
    /// (see [the module documentation](crate::types#values)).
    pub fn parse_value(self, text: &str) -> Result<Value, ValueError> {
        parse(TypeDesc::Standard(self), text)
    }
}

impl fmt::Display for StandardType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for StandardType {
    type Err = UnknownTypeName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        StandardType::from_name(s).ok_or_else(|| UnknownTypeName(s.to_owned()))
    }
}

/// The error of parsing a [`StandardType`] from a name that is not one.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("`{0}` is not a standard MaterialX type")]
pub struct UnknownTypeName(pub String);

/// Whether an output of type `upstream` may connect to an input of type
/// `downstream`.
///
/// MaterialX 1.39.5 (`PortElement::validate`, "Mismatched types in port
/// connection") requires the two type names to be equal; nothing converts
/// implicitly. In particular a `string` output does not feed a `filename`
/// input (nor the reverse), a `color3` does not feed a `vector3`, and a custom
/// type connects only to itself.
pub fn can_connect(upstream: &str, downstream: &str) -> bool {
    upstream == downstream
}

/// Parses `text` as a value of type `ty` by MaterialX 1.39.5's rules: what
/// `Value::createValueFromStrings` accepts, this accepts, and to the same
/// value (see [the module documentation](crate::types#values) for the rules and the few
/// deliberate differences).
pub fn parse(ty: TypeDesc<'_>, text: &str) -> Result<Value, ValueError> {
    parse::parse_value(ty, text, false)
}

/// Parses `text` as [`parse`] does, but also rejects what MaterialX accepts
/// while silently ignoring part of it: text after a number (`1.5x`, an
/// integer written `1.0`), empty list items (`1,,2`, a trailing comma or
/// `;`), a value on a closure or shader type, a member of an unknown type.
/// For lint-style checks; [`parse`] is the one to decide validity.
pub fn parse_strict(ty: TypeDesc<'_>, text: &str) -> Result<Value, ValueError> {
    parse::parse_value(ty, text, true)
}

/// Where a typedef was declared.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum TypeSource {
    /// In the document's data library ([`Document::library`]).
    Library,
    /// In the document itself.
    Document,
}

/// What a type name resolves to: a standard type, a struct typedef with
/// members, or an opaque custom typedef.
///
/// Borrowed from the [`TypeRegistry`] that resolved it; cheap to copy.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum TypeDesc<'r> {
    /// A standard type.
    Standard(StandardType),
    /// A typedef with `<member>` children (a 1.39 struct).
    Struct(StructType<'r>),
    /// A typedef without members: MaterialX keeps its values as text.
    Custom(CustomType<'r>),
}

impl<'r> TypeDesc<'r> {
    /// The type's name.
    pub fn name(self) -> &'r str {
        match self {
            TypeDesc::Standard(t) => t.name(),
            TypeDesc::Struct(s) => s.name(),
            TypeDesc::Custom(c) => c.name(),
        }
    }

    /// The standard type, if this is one.
    pub fn standard(self) -> Option<StandardType> {
        match self {
            TypeDesc::Standard(t) => Some(t),
            _ => None,
        }
    }

    /// The struct type, if this is one.
    pub fn as_struct(self) -> Option<StructType<'r>> {
        match self {
            TypeDesc::Struct(s) => Some(s),
            _ => None,
        }
    }

    /// Whether values of this type can be written as text: every type except
    /// the closures, shaders, `material`, `multioutput` and `none`.
    pub fn is_value_type(self) -> bool {
        match self {
            TypeDesc::Standard(t) => t.is_value_type(),
            _ => true,
        }
    }

    /// Parses `text` as a value of this type: [`parse`].
    pub fn parse_value(self, text: &str) -> Result<Value, ValueError> {
        parse(self, text)
    }

    /// Parses `text` as a value of this type: [`parse_strict`].
    pub fn parse_value_strict(self, text: &str) -> Result<Value, ValueError> {
        parse_strict(self, text)
    }

    /// Whether two value strings of this type mean the same value: both parse
    /// and the values are equal (`0.5,0.5` and `0.5, 0.5`, `1` and `1.0`),
    /// or, if either does not parse, the texts are identical. For "is this
    /// the default value" checks.
    pub fn same_value(self, a: &str, b: &str) -> bool {
        if a == b {
            return true;
        }
        match (parse(self, a), parse(self, b)) {
            (Ok(x), Ok(y)) => x == y,
            _ => false,
        }
    }
}

impl From<StandardType> for TypeDesc<'_> {
    fn from(t: StandardType) -> Self {
        TypeDesc::Standard(t)
    }
}

impl fmt::Display for TypeDesc<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A declared typedef in a [`TypeRegistry`].
#[derive(Copy, Clone)]
struct Entry<'r> {
    registry: &'r TypeRegistry,
    index: u32,
}

impl<'r> Entry<'r> {
    fn data(self) -> &'r TypeDefData {
        &self.registry.typedefs[self.index as usize]
    }
}

impl PartialEq for Entry<'_> {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.registry, other.registry) && self.index == other.index
    }
}

impl Eq for Entry<'_> {}

macro_rules! typedef_accessors {
    () => {
        /// The typedef's name.
        pub fn name(self) -> &'r str {
            &self.0.data().name
        }

        /// The `semantic` attribute (`color`, `shader`...), if set.
        pub fn semantic(self) -> Option<&'r str> {
            self.0.data().semantic.as_deref()
        }

        /// The `context` attribute, if set.
        pub fn context(self) -> Option<&'r str> {
            self.0.data().context.as_deref()
        }

        /// Where the typedef was declared, and its element there.
        pub fn declared_in(self) -> (TypeSource, ElementId) {
            let data = self.0.data();
            (data.source, data.element)
        }

        /// The registry the type was resolved in.
        pub fn registry(self) -> &'r TypeRegistry {
            self.0.registry
        }
    };
}

/// A struct type: a typedef with `<member>` children (MaterialX 1.39).
///
/// Its values are written `{m1;m2;...}`, one initializer per member in
/// declaration order, each in its member's type (structs nest).
#[derive(Copy, Clone, PartialEq, Eq)]
pub struct StructType<'r>(Entry<'r>);

impl<'r> StructType<'r> {
    typedef_accessors!();

    /// The members, in declaration order.
    pub fn members(self) -> impl ExactSizeIterator<Item = Member<'r>> + 'r {
        let registry = self.0.registry;
        let range = self.0.data().members.clone();
        range.map(move |index| Member { registry, index })
    }

    /// How many members the struct has (at least one).
    pub fn member_count(self) -> usize {
        self.0.data().members.len()
    }

    /// The member called `name`.
    pub fn member(self, name: &str) -> Option<Member<'r>> {
        self.members().find(|m| m.name() == name)
    }

    /// The struct's default value, made of its members' `value`s; `None` if
    /// a member has no value or one does not parse.
    pub fn default_value(self) -> Option<Value> {
        self.members().map(|m| m.default_value().and_then(Result::ok)).collect::<Option<Vec<_>>>().map(Value::Struct)
    }
}

impl fmt::Debug for StructType<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("StructType")
            .field("name", &self.name())
            .field("members", &self.members().collect::<Vec<_>>())
            .finish()
    }
}

/// An opaque custom type: a typedef without members. MaterialX 1.39.5 keeps
/// its values as plain text.
#[derive(Copy, Clone, PartialEq, Eq)]
pub struct CustomType<'r>(Entry<'r>);

impl<'r> CustomType<'r> {
    typedef_accessors!();
}

impl fmt::Debug for CustomType<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("CustomType").field("name", &self.name()).finish()
    }
}

/// One `<member>` of a struct typedef.
#[derive(Copy, Clone)]
pub struct Member<'r> {
    registry: &'r TypeRegistry,
    index: u32,
}

impl<'r> Member<'r> {
    fn data(self) -> &'r MemberData {
        &self.registry.members[self.index as usize]
    }

    /// The member's name.
    pub fn name(self) -> &'r str {
        &self.data().name
    }

    /// The member's `type` attribute.
    pub fn type_name(self) -> &'r str {
        &self.data().type_name
    }

    /// The member's type, if it resolves.
    pub fn type_desc(self) -> Option<TypeDesc<'r>> {
        self.registry.resolve(self.type_name())
    }

    /// The member's `value` attribute: its default, as written.
    pub fn default_text(self) -> Option<&'r str> {
        self.data().default.as_deref()
    }

    /// The member's default, parsed in its type; `None` if it has none.
    pub fn default_value(self) -> Option<Result<Value, ValueError>> {
        let text = self.default_text()?;
        Some(self.registry.parse_value(self.type_name(), text))
    }
}

impl fmt::Debug for Member<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Member")
            .field("name", &self.name())
            .field("type", &self.type_name())
            .field("default", &self.default_text())
            .finish()
    }
}

#[derive(Clone, Debug)]
struct TypeDefData {
    name: String,
    semantic: Option<String>,
    context: Option<String>,
    source: TypeSource,
    element: ElementId,
    members: std::ops::Range<u32>,
}

#[derive(Clone, Debug)]
struct MemberData {
    name: String,
    type_name: String,
    default: Option<String>,
}

/// Every type a document can name: the standard types, and the typedefs of
/// the document and its data library.
///
/// Built once per document in time linear in its top-level elements;
/// [`resolve`](TypeRegistry::resolve) is a hash lookup. Lookup follows
/// MaterialX 1.39.5's `Document::getTypeDef`: the data library's typedefs are
/// searched before the document's, and of two typedefs with one name the
/// first wins. A typedef that takes a standard type's name (the libraries
/// declare `float`, `color3`...) resolves to the standard type. Only
/// top-level typedefs count, as in MaterialX.
///
/// The registry holds copies, not borrows: it stays usable while the
/// document is edited, but does not see the edits (see
/// [`is_current`](TypeRegistry::is_current)).
#[derive(Clone, Debug, Default)]
pub struct TypeRegistry {
    typedefs: Vec<TypeDefData>,
    members: Vec<MemberData>,
    by_name: FxHashMap<String, u32>,
    revision: Option<u64>,
}

impl TypeRegistry {
    /// The registry of `doc`: the standard types, then the typedefs of
    /// `doc`'s data library, then `doc`'s own.
    pub fn new(doc: &Document) -> TypeRegistry {
        // The library's part is made once per library (attaching it makes
        // it): finding its typedefs means scanning its thousands of
        // top-level elements, where a document has a few.
        let mut registry = match doc.library() {
            Some(library) => TypeRegistry::library_part(library).clone(),
            None => TypeRegistry::default(),
        };
        registry.add_typedefs(doc, TypeSource::Document);
        registry.revision = Some(doc.revision());
        registry
    }

    /// The registry of `library`'s own typedefs, as the data library of
    /// other documents: built once, and kept in `library` until an edit of
    /// it makes it stale ([`TypeRegistry::library_part_is_stale`]).
    pub(crate) fn library_part(library: &Document) -> &TypeRegistry {
        library.derived.library_types.get_or_init(|| {
            let mut part = TypeRegistry::default();
            part.add_typedefs(library, TypeSource::Library);
            part
        })
    }

    /// Whether `change` (told in `phase`, see [`crate::document::Change`])
    /// makes [`TypeRegistry::library_part`] of `doc` stale: it reads the
    /// document's top-level typedefs, in order, and their members.
    pub(crate) fn library_part_is_stale(doc: &Document, phase: Phase, change: Change<'_>) -> bool {
        let typed = |id: ElementId| matches!(doc.kind(id), ElementKind::TypeDef | ElementKind::Member);
        match (phase, change) {
            (Phase::After, Change::Attribute { id, .. } | Change::Rebound { id, .. })
            | (Phase::After, Change::Added(id) | Change::Renamed(id))
            | (Phase::Before, Change::Removed(id) | Change::Moved { id, .. }) => typed(id),
            (Phase::After, Change::Category(_)) => true,
            _ => false,
        }
    }

    /// A registry of the standard types only.
    pub fn standard() -> TypeRegistry {
        TypeRegistry::default()
    }

    fn add_typedefs(&mut self, doc: &Document, source: TypeSource) {
        for id in doc.children_of_kind(doc.root(), ElementKind::TypeDef) {
            let name = doc.name(id);
            if name.is_empty() || StandardType::from_name(name).is_some() || self.by_name.contains_key(name) {
                continue;
            }
            let start = self.members.len() as u32;
            for member in doc.children_of_kind(id, ElementKind::Member) {
                self.members.push(MemberData {
                    name: doc.name(member).to_owned(),
                    type_name: doc.attribute(member, "type").unwrap_or_default().to_owned(),
                    default: doc.attribute(member, "value").map(str::to_owned),
                });
            }
            let end = self.members.len() as u32;
            let nonempty = |attr: &str| doc.attribute(id, attr).filter(|v| !v.is_empty()).map(str::to_owned);
            self.by_name.insert(name.to_owned(), self.typedefs.len() as u32);
            self.typedefs.push(TypeDefData {
                name: name.to_owned(),
                semantic: nonempty("semantic"),
                context: nonempty("context"),
                source,
                element: id,
                members: start..end,
            });
        }
    }

    /// Whether the registry was built from `doc` as it is now (no edit since).
    pub fn is_current(&self, doc: &Document) -> bool {
        self.revision == Some(doc.revision())
    }

    /// What the type name `name` means; `None` if it is neither a standard
    /// type nor declared by a typedef.
    pub fn resolve(&self, name: &str) -> Option<TypeDesc<'_>> {
        if let Some(t) = StandardType::from_name(name) {
            return Some(TypeDesc::Standard(t));
        }
        let index = *self.by_name.get(name)?;
        let entry = Entry { registry: self, index };
        Some(if entry.data().members.is_empty() {
            TypeDesc::Custom(CustomType(entry))
        } else {
            TypeDesc::Struct(StructType(entry))
        })
    }

    /// The declared (non-standard) types, library ones first, in
    /// declaration order.
    pub fn typedefs(&self) -> impl ExactSizeIterator<Item = TypeDesc<'_>> + '_ {
        (0..self.typedefs.len() as u32).map(move |index| {
            let entry = Entry { registry: self, index };
            if entry.data().members.is_empty() {
                TypeDesc::Custom(CustomType(entry))
            } else {
                TypeDesc::Struct(StructType(entry))
            }
        })
    }

    /// Parses `text` as a value of the type called `type_name`, as
    /// MaterialX's `createValueFromStrings(text, type, doc.getTypeDef(type))`
    /// does: a name that does not resolve is kept as text, like MaterialX.
    pub fn parse_value(&self, type_name: &str, text: &str) -> Result<Value, ValueError> {
        match self.resolve(type_name) {
            Some(ty) => parse(ty, text),
            None => Ok(Value::String(text.to_owned())),
        }
    }

    /// Parses as [`parse_strict`]; a type name that does not resolve is an
    /// error.
    pub fn parse_value_strict(&self, type_name: &str, text: &str) -> Result<Value, ValueError> {
        match self.resolve(type_name) {
            Some(ty) => parse_strict(ty, text),
            None => Err(ValueError::new(type_name, text, ValueProblem::UnknownType)),
        }
    }

    /// Whether two value strings of the type called `type_name` mean the
    /// same value ([`TypeDesc::same_value`]); for a name that does not
    /// resolve, whether the texts are identical.
    pub fn same_value(&self, type_name: &str, a: &str, b: &str) -> bool {
        match self.resolve(type_name) {
            Some(ty) => ty.same_value(a, b),
            None => a == b,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ReadOptions, read_str};

    #[test]
    fn names_round_trip() {
        for t in StandardType::ALL {
            assert_eq!(StandardType::from_name(t.name()), Some(t));
            assert_eq!(t.name().parse::<StandardType>(), Ok(t));
        }
        assert_eq!(StandardType::from_name("bsdf"), None);
        assert_eq!(StandardType::from_name("color2"), None);
        assert!("matrix".parse::<StandardType>().is_err());
    }

    #[test]
    fn facts() {
        assert_eq!(StandardType::Matrix44.component_count(), 16);
        assert_eq!(StandardType::Color3Array.component_count(), 3);
        assert_eq!(StandardType::Bsdf.component_count(), 0);
        assert!(StandardType::Edf.is_closure() && !StandardType::Edf.is_shader());
        assert!(StandardType::LightShader.is_shader());
        assert!(StandardType::Material.is_material());
        assert!(!StandardType::SurfaceShader.is_value_type());
        assert!(!StandardType::None.is_value_type());
        assert!(StandardType::Filename.is_value_type());
        assert_eq!(StandardType::Vector3Array.element_type(), Some(StandardType::Vector3));
        assert_eq!(StandardType::Color4.array_type(), Some(StandardType::Color4Array));
        assert_eq!(StandardType::Matrix33.array_type(), None);
        assert!(StandardType::Color3Array.is_color() && !StandardType::Vector3.is_color());
    }

    #[test]
    fn connections_need_equal_type_names() {
        assert!(can_connect("color3", "color3"));
        assert!(!can_connect("string", "filename"));
        assert!(!can_connect("filename", "string"));
        assert!(!can_connect("color3", "vector3"));
        assert!(can_connect("texcoord_struct", "texcoord_struct"));
    }

    const STRUCTS: &str = r#"<?xml version="1.0"?>
<materialx version="1.39">
  <typedef name="texcoord_struct">
    <member name="ss" type="float" value="0.5"/>
    <member name="tt" type="float" value="0.5"/>
  </typedef>
  <typedef name="group_struct">
    <member name="a" type="texcoord_struct" value="{0.1;0.1}"/>
    <member name="label" type="string"/>
  </typedef>
  <typedef name="opaque_t" semantic="thing"/>
  <typedef name="opaque_t"><member name="x" type="float"/></typedef>
  <typedef name="float"><member name="x" type="float"/></typedef>
</materialx>
"#;

    #[test]
    fn registry_resolves_typedefs() {
        let doc = read_str(STRUCTS, "structs.mtlx", &ReadOptions::default()).unwrap();
        let registry = TypeRegistry::new(&doc);
        assert!(registry.is_current(&doc));
        assert_eq!(registry.resolve("float"), Some(TypeDesc::Standard(StandardType::Float)));
        assert_eq!(registry.resolve("nothing"), None);
        let TypeDesc::Struct(tc) = registry.resolve("texcoord_struct").unwrap() else { panic!() };
        assert_eq!(tc.name(), "texcoord_struct");
        let members: Vec<_> = tc.members().map(|m| (m.name(), m.type_name(), m.default_text())).collect();
        assert_eq!(members, [("ss", "float", Some("0.5")), ("tt", "float", Some("0.5"))]);
        assert_eq!(tc.default_value(), Some(Value::Struct(vec![Value::Float(0.5), Value::Float(0.5)])));
        let TypeDesc::Struct(group) = registry.resolve("group_struct").unwrap() else { panic!() };
        assert_eq!(group.member("a").unwrap().type_desc(), Some(TypeDesc::Struct(tc)));
        assert_eq!(group.default_value(), None, "label has no default");
        // The first of two typedefs with one name wins.
        let TypeDesc::Custom(opaque) = registry.resolve("opaque_t").unwrap() else { panic!() };
        assert_eq!(opaque.semantic(), Some("thing"));
        assert_eq!(registry.typedefs().count(), 3);
        assert_eq!(
            registry.parse_value("group_struct", "{{1;2};hi}"),
            Ok(Value::Struct(vec![
                Value::Struct(vec![Value::Float(1.0), Value::Float(2.0)]),
                Value::String("hi".into())
            ]))
        );
        assert_eq!(registry.parse_value("opaque_t", "{x}"), Ok(Value::String("{x}".into())));
        assert_eq!(registry.parse_value("mystery", "a,b"), Ok(Value::String("a,b".into())));
        assert!(registry.parse_value_strict("mystery", "a,b").is_err());
        assert!(registry.same_value("texcoord_struct", "{0.5;1}", "{ 0.5 ; 1.0 }"));
    }

    #[test]
    fn library_typedefs_come_first() {
        let lib = read_str(
            "<materialx version=\"1.39\"><typedef name=\"t\" semantic=\"lib\"/></materialx>",
            "lib.mtlx",
            &ReadOptions::default(),
        )
        .unwrap();
        let mut doc = read_str(
            "<materialx version=\"1.39\"><typedef name=\"t\" semantic=\"doc\"/><typedef name=\"u\"/></materialx>",
            "doc.mtlx",
            &ReadOptions::default(),
        )
        .unwrap();
        doc.set_library(Some(std::sync::Arc::new(lib)));
        let registry = TypeRegistry::new(&doc);
        let TypeDesc::Custom(t) = registry.resolve("t").unwrap() else { panic!() };
        assert_eq!(t.semantic(), Some("lib"));
        assert_eq!(t.declared_in().0, TypeSource::Library);
        let TypeDesc::Custom(u) = registry.resolve("u").unwrap() else { panic!() };
        assert_eq!(u.declared_in().0, TypeSource::Document);
    }
}
