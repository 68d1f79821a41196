//! Types and values: reading and printing every value type as MaterialX
//! 1.39.5 does, the type registry, and conformance over the corpus.

use crate::support;
use mtlx::types::{StandardType, TypeDesc, TypeRegistry, Value, ValueProblem, can_connect, parse, parse_strict};
use mtlx::{ReadOptions, read_str};
use proptest::collection::vec as v;
use proptest::prelude::*;
use std::sync::LazyLock;

pub(crate) const STRUCTS: &str = r#"<?xml version="1.0"?>
<materialx version="1.39">
  <typedef name="pair_t">
    <member name="ss" type="float" value="0.5"/>
    <member name="tt" type="float" value="0.25"/>
  </typedef>
  <typedef name="labelled_t">
    <member name="at" type="pair_t" value="{0.1;0.2}"/>
    <member name="label" type="string" value="x"/>
  </typedef>
  <typedef name="one_t">
    <member name="s" type="string"/>
  </typedef>
  <typedef name="mixed_t">
    <member name="flag" type="boolean"/>
    <member name="count" type="integer"/>
    <member name="tint" type="color3"/>
    <member name="weights" type="floatarray"/>
    <member name="names" type="stringarray"/>
    <member name="inner" type="labelled_t"/>
    <member name="label" type="string"/>
  </typedef>
  <typedef name="loose_t">
    <member name="u" type="undeclared_t"/>
  </typedef>
  <typedef name="opaque_t"/>
</materialx>
"#;

static REGISTRY: LazyLock<TypeRegistry> = LazyLock::new(|| {
    let doc = read_str(STRUCTS, "structs.mtlx", &ReadOptions::default()).expect("fixture reads");
    TypeRegistry::new(&doc)
});

/// What `text` reads as in the type called `ty`, printed as MaterialX prints
/// it, or `None` when it does not read.
fn canon(ty: &str, text: &str) -> Option<String> {
    REGISTRY.parse_value(ty, text).ok().map(|v| v.to_materialx_string())
}

fn std_type(name: &str) -> TypeDesc<'static> {
    TypeDesc::Standard(StandardType::from_name(name).expect("a standard type"))
}

// Expected outputs below are what MaterialX 1.39.5's
// `Value::createValueFromStrings(text, type)->getValueString()` returns.

#[test]
fn floats_read_like_a_cpp_stream() {
    let cases: &[(&str, Option<&str>)] = &[
        ("1.5x", Some("1.5")),
        (" 1.5", Some("1.5")),
        ("\t1", Some("1")),
        ("\n1", Some("1")),
        ("0x10", Some("0")),
        ("1e-50", Some("0")),
        ("1e-45", Some("1.4013e-45")),
        ("-0", Some("-0")),
        ("-0.0", Some("-0")),
        ("1.0e+2", Some("100")),
        ("1E5", Some("100000")),
        (".5", Some("0.5")),
        ("+.5", Some("0.5")),
        ("-.5", Some("-0.5")),
        ("5.", Some("5")),
        ("1.5.3", Some("1.5")),
        ("1e5e", Some("100000")),
        ("0.5f", Some("0.5")),
        ("00012", Some("12")),
        ("0.1 0.2", Some("0.1")),
        ("1,5", Some("1")),
        ("3.4028235e38", Some("3.40282e+38")),
        ("0.123456789", Some("0.123457")),
        ("16777216", Some("1.67772e+07")),
        ("1e-7", Some("1e-07")),
        ("3.4028236e38", None),
        ("1e40", None),
        ("inf", None),
        ("nan", None),
        ("", None),
        ("   ", None),
        ("1e", None),
        ("1e+", None),
        ("1ex", None),
        (".", None),
        ("e5", None),
        ("-", None),
        ("+-1", None),
    ];
    for (text, expected) in cases {
        assert_eq!(canon("float", text).as_deref(), *expected, "float {text:?}");
    }
}

#[test]
fn integers_read_like_a_cpp_stream() {
    let cases: &[(&str, Option<&str>)] = &[
        ("7", Some("7")),
        (" 7", Some("7")),
        ("\t5", Some("5")),
        (" -5", Some("-5")),
        ("+7", Some("7")),
        ("-0", Some("0")),
        ("00012", Some("12")),
        ("1.0", Some("1")),
        ("1e3", Some("1")),
        ("0x10", Some("0")),
        ("1x", Some("1")),
        ("2147483647", Some("2147483647")),
        ("-2147483648", Some("-2147483648")),
        ("2147483648", None),
        ("3000000000", None),
        ("-", None),
        ("+-1", None),
        ("- 5", None),
        ("", None),
        ("x", None),
    ];
    for (text, expected) in cases {
        assert_eq!(canon("integer", text).as_deref(), *expected, "integer {text:?}");
    }
}

#[test]
fn booleans_are_exactly_true_or_false() {
    assert_eq!(canon("boolean", "true").as_deref(), Some("true"));
    assert_eq!(canon("boolean", "false").as_deref(), Some("false"));
    for text in ["True", " true", "true ", "1", "0", "yes", ""] {
        assert_eq!(canon("boolean", text), None, "boolean {text:?}");
    }
}

#[test]
fn vectors_colors_and_matrices() {
    let cases: &[(&str, &str, Option<&str>)] = &[
        ("color3", "1 2 3", Some("1, 2, 3")),
        ("color3", ",1,,2,3,", Some("1, 2, 3")),
        ("color3", "1,\n2,\n3", Some("1, 2, 3")),
        ("color3", "1,2,3 ", Some("1, 2, 3")),
        ("color3", "1 ,2, 3x", Some("1, 2, 3")),
        ("color3", "  1  2  3  ", Some("1, 2, 3")),
        ("color3", "0.123456789,1e-7,16777216", Some("0.123457, 1e-07, 1.67772e+07")),
        ("color3", "1\t2\t3", None),
        ("color3", "1,2", None),
        ("color3", "1,2,3,4", None),
        ("color3", "1,2,x", None),
        ("color3", "1;2;3", None),
        ("color3", "1,2,3e", None),
        ("color4", "0.1, 0.2, 0.3, 1", Some("0.1, 0.2, 0.3, 1")),
        ("vector2", "0.5,0.5", Some("0.5, 0.5")),
        ("vector2", "0.5", None),
        ("vector3", "0, 1, 0", Some("0, 1, 0")),
        ("vector4", "1,2,3,4", Some("1, 2, 3, 4")),
        ("matrix33", "1,2,3,4,5,6,7,8,9", Some("1, 2, 3, 4, 5, 6, 7, 8, 9")),
        ("matrix33", "1,0,0, 0,1,0, 0,0", None),
        ("matrix44", "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1", Some("1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1")),
    ];
    for (ty, text, expected) in cases {
        assert_eq!(canon(ty, text).as_deref(), *expected, "{ty} {text:?}");
    }
    // Row-major.
    let m = parse(std_type("matrix33"), "1,2,3,4,5,6,7,8,9").unwrap();
    assert_eq!(m, Value::Matrix33([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]]));
}

#[test]
fn arrays_split_at_commas() {
    let cases: &[(&str, &str, Option<&str>)] = &[
        ("floatarray", "1, 2 ,3", Some("1, 2, 3")),
        ("floatarray", "", Some("")),
        ("floatarray", "1 2 3", Some("1")),
        ("floatarray", "1,,2", Some("1, 2")),
        ("floatarray", "1\t,2", Some("1, 2")),
        ("floatarray", "1, 2x", Some("1, 2")),
        ("floatarray", "1, ,2", None),
        ("floatarray", " ", None),
        ("integerarray", "1,2", Some("1, 2")),
        ("integerarray", "1.5,2", Some("1, 2")),
        ("integerarray", ",", Some("")),
        ("integerarray", "1 2", Some("1")),
        ("integerarray", " ", None),
        ("booleanarray", "true,false", Some("true, false")),
        ("booleanarray", " true , false", Some("true, false")),
        ("booleanarray", "true,,false", Some("true, false")),
        ("booleanarray", ",", Some("")),
        ("booleanarray", "true, 1", None),
        ("booleanarray", " ", None),
        ("stringarray", "a, ,b", Some("a, , b")),
        ("stringarray", " a,b ", Some("a, b")),
        ("stringarray", ",a", Some("a")),
        ("stringarray", "a\t, b", Some("a\t, b")),
        ("stringarray", "", Some("")),
        ("stringarray", ",", Some("")),
        ("stringarray", " ", Some("")),
        ("stringarray", "a,,b", Some("a, b")),
        ("stringarray", " , a", Some(", a")),
        ("stringarray", "a , ", Some("a, ")),
    ];
    for (ty, text, expected) in cases {
        assert_eq!(canon(ty, text).as_deref(), *expected, "{ty} {text:?}");
    }
    assert_eq!(REGISTRY.parse_value("stringarray", " "), Ok(Value::StringArray(vec![String::new()])));
}

#[test]
fn vector_arrays_are_flat_component_lists() {
    // MaterialX keeps these as text; mtlx reads them (documented departure).
    assert_eq!(
        REGISTRY.parse_value("color3array", "0.1,0.2,0.3, 0.4,0.5,0.6"),
        Ok(Value::Color3Array(vec![[0.1, 0.2, 0.3], [0.4, 0.5, 0.6]]))
    );
    assert_eq!(REGISTRY.parse_value("vector2array", ""), Ok(Value::Vector2Array(vec![])));
    let err = REGISTRY.parse_value("color3array", "1,2,3,4").unwrap_err();
    assert_eq!(err.problem(), &ValueProblem::IncompleteItem { per_item: 3, found: 4 });
    assert!(err.materialx_accepts() && !err.is_strict_only());
    assert!(!REGISTRY.parse_value("color3", "1,2,3,4").unwrap_err().materialx_accepts());
    assert!(REGISTRY.parse_value("vector4array", "1,2,3,x").is_err());
}

#[test]
fn text_types_keep_the_text() {
    for (ty, text) in [("string", " x "), ("filename", " x"), ("geomname", "/a/b"), ("geomnamearray", "a,b")] {
        assert_eq!(REGISTRY.parse_value(ty, text), Ok(Value::String(text.to_owned())), "{ty}");
    }
    // Types without values are kept as text, like MaterialX; strict rejects text.
    assert_eq!(REGISTRY.parse_value("BSDF", "x"), Ok(Value::String("x".into())));
    assert_eq!(REGISTRY.parse_value("surfaceshader", ""), Ok(Value::String(String::new())));
    assert!(REGISTRY.parse_value_strict("BSDF", "x").is_err());
    assert!(REGISTRY.parse_value_strict("material", "").is_ok());
    assert_eq!(REGISTRY.parse_value("opaque_t", "{x}"), Ok(Value::String("{x}".into())));
}

#[test]
fn struct_values() {
    let cases: &[(&str, &str, Option<&str>)] = &[
        ("pair_t", "{0.1;0.2}", Some("{0.1;0.2}")),
        ("pair_t", "{ 0.1 ; 0.2 }", Some("{0.1;0.2}")),
        ("pair_t", "{0.1;0.2;}", Some("{0.1;0.2}")),
        ("pair_t", "{0.1x;0.2}", Some("{0.1;0.2}")),
        ("pair_t", " {0.1;0.2}", None),
        ("pair_t", "{0.1;0.2} ", None),
        ("pair_t", "{0.1;0.2;;}", None),
        ("pair_t", "{0.1}", None),
        ("pair_t", "{0.1;0.2;0.3}", None),
        ("pair_t", "0.1;0.2", None),
        ("pair_t", "{}", None),
        // MaterialX crashes on these two (a null member); mtlx rejects them.
        ("pair_t", "{0.1;x}", None),
        ("pair_t", "{;0.2}", None),
        ("labelled_t", "{{1;2};hi}", Some("{{1;2};hi}")),
        ("labelled_t", "{{1;2}; hi }", Some("{{1;2}; hi }")),
        ("labelled_t", "{{1;2};}", None),
        ("labelled_t", "{{1;2}}", None),
        ("labelled_t", "{{1;2} ;hi}", None),
        ("labelled_t", "{ {1;2};hi}", None),
        ("one_t", "{a}", Some("{a}")),
        ("one_t", "{;}", Some("{}")),
        ("one_t", "{a;}", Some("{a}")),
        ("one_t", "{ a b }", Some("{ a b }")),
        ("one_t", "{}", None),
    ];
    for (ty, text, expected) in cases {
        assert_eq!(canon(ty, text).as_deref(), *expected, "{ty} {text:?}");
    }
    let err = REGISTRY.parse_value("pair_t", "{0.1;x}").unwrap_err();
    let ValueProblem::Member { member, error } = err.problem() else { panic!("{err}") };
    assert_eq!(member, "tt");
    assert_eq!(error.problem(), &ValueProblem::NotANumber { token: "x".into() });
    assert_eq!(
        err.to_string(),
        "invalid pair_t value \"{0.1;x}\": member `tt`: invalid float value \"x\": `x` is not a number"
    );
    // A member of an undeclared type is kept as text, except when strict.
    assert_eq!(REGISTRY.parse_value("loose_t", "{q}"), Ok(Value::Struct(vec![Value::String("q".into())])));
    assert!(REGISTRY.parse_value_strict("loose_t", "{q}").is_err());
}

#[test]
fn struct_nesting_is_bounded() {
    let mut text = String::new();
    for _ in 0..10_000 {
        text.push('{');
    }
    let err = REGISTRY.parse_value("labelled_t", &text).unwrap_err();
    assert_eq!(err.problem(), &ValueProblem::NotBraced);
    // A self-referencing struct nests until the limit.
    let doc = read_str(
        "<materialx version=\"1.39\"><typedef name=\"r\"><member name=\"m\" type=\"r\"/></typedef></materialx>",
        "r.mtlx",
        &ReadOptions::default(),
    )
    .unwrap();
    let registry = TypeRegistry::new(&doc);
    let deep = format!("{}{}", "{".repeat(200), "}".repeat(200));
    let err = registry.parse_value("r", &deep).unwrap_err();
    let mut problem = err.problem();
    while let ValueProblem::Member { error, .. } = problem {
        problem = error.problem();
    }
    assert_eq!(problem, &ValueProblem::TooDeep);
}

#[test]
fn strict_rejects_what_materialx_ignores() {
    let strict = |ty: &str, text: &str| REGISTRY.parse_value_strict(ty, text);
    for (ty, text) in [
        ("float", "1.5x"),
        ("integer", "1.0"),
        ("floatarray", "1,,2"),
        ("floatarray", "1,2,"),
        ("color3", ",1,2,3"),
        ("pair_t", "{0.1;0.2;}"),
        ("pair_t", "{0.1x;0.2}"),
        ("undeclared", "x"),
    ] {
        let err = strict(ty, text).unwrap_err();
        assert!(err.is_strict_only(), "{ty} {text:?}: {err}");
        assert!(REGISTRY.parse_value(ty, text).is_ok(), "{ty} {text:?} is accepted when not strict");
    }
    for (ty, text) in [
        ("float", " 1.5 "),
        ("color3", "1 2 3"),
        ("color3", "1, 2, 3"),
        ("floatarray", ""),
        ("one_t", "{;}"),
        ("labelled_t", "{{1;2};;}"),
    ] {
        assert!(strict(ty, text).is_ok(), "{ty} {text:?}");
    }
    let err = parse_strict(std_type("color3"), "1,2").unwrap_err();
    assert!(!err.is_strict_only());
}

#[test]
fn error_values_describe_the_problem() {
    let err = REGISTRY.parse_value("color3", "1, 2").unwrap_err();
    assert_eq!(err.type_name(), "color3");
    assert_eq!(err.text(), "1, 2");
    assert_eq!(err.to_string(), "invalid color3 value \"1, 2\": expected 3 components, found 2");
    let err = REGISTRY.parse_value("float", "1e40").unwrap_err();
    assert!(matches!(err.problem(), ValueProblem::OutOfRange { .. }), "{err}");
    let err = REGISTRY.parse_value("boolean", "yes").unwrap_err();
    assert_eq!(err.problem(), &ValueProblem::NotABoolean { token: "yes".into() });
}

#[test]
fn same_value_compares_parsed_values() {
    assert!(REGISTRY.same_value("vector2", "0.5,0.5", "0.5, 0.5"));
    assert!(REGISTRY.same_value("float", "1", "1.0"));
    assert!(!REGISTRY.same_value("float", "1", "1.5"));
    assert!(!REGISTRY.same_value("color3", "1,2", "1, 2"), "invalid values compare as text");
    assert!(REGISTRY.same_value("color3", "1,2", "1,2"));
}

#[test]
fn standard_type_facts() {
    use StandardType as T;
    for t in [T::Bsdf, T::Edf, T::Vdf] {
        assert!(t.is_closure() && !t.is_shader() && !t.is_value_type(), "{t}");
    }
    for t in [T::SurfaceShader, T::DisplacementShader, T::VolumeShader, T::LightShader] {
        assert!(t.is_shader() && !t.is_closure() && !t.is_value_type(), "{t}");
    }
    assert!(T::Material.is_material() && !T::Material.is_value_type());
    assert!(!T::MultiOutput.is_value_type() && !T::None.is_value_type());
    for t in T::ALL {
        assert_eq!(t.is_array(), t.name().ends_with("array"), "{t}");
        if let Some(element) = t.element_type() {
            assert_eq!(element.array_type(), Some(t));
            assert_eq!(format!("{element}array"), t.name());
        }
    }
    assert!(!can_connect("string", "filename"));
    assert!(can_connect("surfaceshader", "surfaceshader"));
}

#[test]
fn library_typedefs_resolve() {
    let Some(library) = support::standard_library() else { return };
    let mut doc = read_str("<materialx version=\"1.39\"/>", "empty.mtlx", &ReadOptions::default()).unwrap();
    doc.set_library(Some(library));
    let registry = TypeRegistry::new(&doc);
    // Every library typedef names a standard type.
    assert_eq!(registry.typedefs().count(), 0, "{:?}", registry.typedefs().collect::<Vec<_>>());
    assert_eq!(registry.resolve("color3"), Some(std_type("color3")));
}

// Print then parse is the identity.

fn finite_f32() -> impl Strategy<Value = f32> {
    any::<f32>().prop_filter("finite", |x| x.is_finite())
}

fn floats<const N: usize>() -> impl Strategy<Value = [f32; N]> {
    proptest::array::uniform(finite_f32())
}

/// Items a `stringarray` can hold: no comma, no space at either end.
fn array_item() -> impl Strategy<Value = String> {
    "([^, ]{1,3}( [^, ]{1,3})?)?"
}

/// A string a struct member can hold: no `;` or braces.
fn member_text() -> impl Strategy<Value = String> {
    "[^;{}]{0,6}"
}

fn standard_value() -> impl Strategy<Value = (&'static str, Value)> {
    prop_oneof![
        any::<bool>().prop_map(|b| ("boolean", Value::Boolean(b))),
        any::<i32>().prop_map(|i| ("integer", Value::Integer(i))),
        finite_f32().prop_map(|x| ("float", Value::Float(x))),
        floats::<3>().prop_map(|c| ("color3", Value::Color3(c))),
        floats::<4>().prop_map(|c| ("color4", Value::Color4(c))),
        floats::<2>().prop_map(|c| ("vector2", Value::Vector2(c))),
        floats::<3>().prop_map(|c| ("vector3", Value::Vector3(c))),
        floats::<4>().prop_map(|c| ("vector4", Value::Vector4(c))),
        proptest::array::uniform3(floats::<3>()).prop_map(|m| ("matrix33", Value::Matrix33(m))),
        proptest::array::uniform4(floats::<4>()).prop_map(|m| ("matrix44", Value::Matrix44(m))),
        ".*".prop_map(|s| ("string", Value::String(s))),
        ".*".prop_map(|s| ("filename", Value::String(s))),
        v(any::<i32>(), 0..5).prop_map(|a| ("integerarray", Value::IntegerArray(a))),
        v(any::<bool>(), 0..5).prop_map(|a| ("booleanarray", Value::BooleanArray(a))),
        v(finite_f32(), 0..5).prop_map(|a| ("floatarray", Value::FloatArray(a))),
        v(floats::<3>(), 0..4).prop_map(|a| ("color3array", Value::Color3Array(a))),
        v(floats::<4>(), 0..4).prop_map(|a| ("color4array", Value::Color4Array(a))),
        v(floats::<2>(), 0..4).prop_map(|a| ("vector2array", Value::Vector2Array(a))),
        v(floats::<3>(), 0..4).prop_map(|a| ("vector3array", Value::Vector3Array(a))),
        v(floats::<4>(), 0..4).prop_map(|a| ("vector4array", Value::Vector4Array(a))),
        v(array_item(), 0..5).prop_map(|a| ("stringarray", Value::StringArray(a))),
    ]
}

fn pair() -> impl Strategy<Value = Value> {
    (finite_f32(), finite_f32()).prop_map(|(a, b)| Value::Struct(vec![Value::Float(a), Value::Float(b)]))
}

fn labelled() -> impl Strategy<Value = Value> {
    (pair(), member_text()).prop_map(|(p, s)| Value::Struct(vec![p, Value::String(s)]))
}

fn struct_value() -> impl Strategy<Value = (&'static str, Value)> {
    prop_oneof![
        pair().prop_map(|s| ("pair_t", s)),
        labelled().prop_map(|s| ("labelled_t", s)),
        member_text().prop_map(|s| ("one_t", Value::Struct(vec![Value::String(s)]))),
        (
            any::<bool>(),
            any::<i32>(),
            floats::<3>(),
            v(finite_f32(), 0..3),
            v("[^, ;{}]{0,3}", 0..3),
            labelled(),
            member_text(),
        )
            .prop_map(|(flag, count, tint, weights, names, inner, label)| {
                (
                    "mixed_t",
                    Value::Struct(vec![
                        Value::Boolean(flag),
                        Value::Integer(count),
                        Value::Color3(tint),
                        Value::FloatArray(weights),
                        Value::StringArray(names),
                        inner,
                        Value::String(label),
                    ]),
                )
            }),
    ]
}

/// Bitwise equality, so that `-0` and `0` are told apart.
fn same_bits(a: &Value, b: &Value) -> bool {
    a == b && format!("{a:?}") == format!("{b:?}")
}

proptest! {
    #[test]
    fn print_then_parse_is_identity((ty, value) in prop_oneof![standard_value(), struct_value()]) {
        let printed = value.to_string();
        let parsed = REGISTRY.parse_value(ty, &printed);
        prop_assert!(
            parsed.as_ref().is_ok_and(|p| same_bits(p, &value)),
            "{ty}: {value:?} printed {printed:?} read back as {parsed:?}"
        );
        // What mtlx prints is also clean by the strict rules.
        prop_assert!(REGISTRY.parse_value_strict(ty, &printed).is_ok(), "{ty}: {printed:?}");
    }

    #[test]
    fn materialx_printing_settles((ty, value) in prop_oneof![standard_value(), struct_value()]) {
        // MaterialX's printing loses precision (six digits) and a leading
        // empty `stringarray` item (one per round: `, , ` reads as two
        // items); read back and printed again, the text soon stops changing.
        let mut printed = value.to_materialx_string();
        let mut settled = false;
        for _ in 0..8 {
            let Ok(again) = REGISTRY.parse_value(ty, &printed) else {
                settled = true;
                break;
            };
            let next = again.to_materialx_string();
            if next == printed {
                settled = true;
                break;
            }
            printed = next;
        }
        prop_assert!(settled, "{ty}: {value:?} keeps changing; last {printed:?}");
    }

    #[test]
    fn parsing_never_panics(text in ".{0,24}", index in 0..StandardType::ALL.len()) {
        let _ = parse(TypeDesc::Standard(StandardType::ALL[index]), &text);
        let _ = parse_strict(TypeDesc::Standard(StandardType::ALL[index]), &text);
        for ty in ["pair_t", "labelled_t", "mixed_t", "one_t"] {
            let _ = REGISTRY.parse_value(ty, &text);
            let _ = REGISTRY.parse_value_strict(ty, &text);
        }
    }

    #[test]
    fn printed_text_reads_back(text in "[-+0-9., e{};a-z]{0,24}", index in 0..StandardType::ALL.len()) {
        // Whatever reads, its printing reads to the same value.
        let ty = TypeDesc::Standard(StandardType::ALL[index]);
        if let Ok(value) = parse(ty, &text) {
            let printed = value.to_string();
            prop_assert_eq!(parse(ty, &printed), Ok(value), "{} {:?}", ty, printed);
        }
    }
}

mod conformance;
