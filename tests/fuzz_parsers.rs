//! Fuzzing (issue 12) by proptest, with the case counts bounded so the whole file runs
//! in a few seconds: the CLI condition parsers (`fq::units::parse_quantity`,
//! `parse_speed`, `fq::sweep::grid::parse`) and the expression compiler (a random
//! `<function>` tree through `Builder::function`, `compile` and `run`). The property
//! is the project rule: no panic, no hang, and a value that is accepted is finite.
//! Crashes found are kept below as named regression tests.
use fq::model::load::{Builder, FUNCTION_OPS};
use fq::model::program::{Op, compile, run};
use fq::model::xml::parse_str;
use fq::units::{Dimension, SpeedSpec, parse_quantity, parse_speed};
use proptest::prelude::*;
use std::path::Path;

const DIMS: [Dimension; 6] = [
    Dimension::Length,
    Dimension::Angle,
    Dimension::Speed,
    Dimension::ClimbRate,
    Dimension::Mass,
    Dimension::LoadFactor,
];

/// A number as people and attackers write it: plain, exponent, huge, tiny, signed,
/// or a word Rust's float parser also accepts (inf, NaN).
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        1 => any::<f64>().prop_map(|v| format!("{v}")),
        1 => any::<f64>().prop_map(|v| format!("{v:e}")),
        1 => (-400i32..400, 1u32..10).prop_map(|(e, m)| format!("{m}e{e}")),
        // near the largest f64, where a unit factor above 1 overflows
        3 => (300i32..=308, 1u32..10).prop_map(|(e, m)| format!("{m}e{e}")),
        1 => Just("inf".to_string()),
        1 => Just("NaN".to_string()),
        1 => Just("-0".to_string()),
        1 => Just("1e308".to_string()),
        1 => Just(".".to_string()),
        1 => "[0-9.eE+-]{0,12}",
    ]
}

fn unit() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => prop::sample::select(vec![
            "", "m", "ft", "km", "in", "deg", "rad", "°", "m/s", "kt", "kts", "ktas", "ft/s",
            "fps", "km/h", "ft/min", "fpm", "kg", "lb", "lbs", "t", "g", "M", "mach", "kcas",
            "keas",
        ])
        .prop_map(str::to_string),
        1 => "\\PC{0,6}",
    ]
}

fn quantity() -> impl Strategy<Value = String> {
    prop_oneof![
        (number(), unit()).prop_map(|(n, u)| format!("{n}{u}")),
        "\\PC{0,16}",
    ]
}

fn speed_value(s: &SpeedSpec) -> f64 {
    match *s {
        SpeedSpec::Tas(v) | SpeedSpec::Cas(v) | SpeedSpec::Eas(v) | SpeedSpec::Mach(v) => v,
    }
}

/// A random function element: an operation from JSBSim's list with 0 to 4 operands,
/// leaves that are numbers (some not finite, some not numbers) or properties.
fn function_tree() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        number().prop_map(|n| format!("<v>{n}</v>")),
        prop::sample::select(vec!["aero/alpha-rad", "x", "-x", "velocities/vt-fps", ""])
            .prop_map(|p| format!("<p>{p}</p>")),
        Just("<pi/>".to_string()),
        Just(
            "<table><independentVar>x</independentVar><tableData>0 0\n1 1</tableData></table>"
                .to_string()
        ),
    ];
    leaf.prop_recursive(5, 48, 4, |inner| {
        (
            prop::sample::select(FUNCTION_OPS.to_vec()),
            prop::collection::vec(inner, 0..5),
        )
            .prop_map(|(op, kids)| format!("<{op}>{}</{op}>", kids.concat()))
    })
}

/// Compile and run a function text; a located error is fine, a panic is not.
fn eval_function(xml: &str) -> Option<f64> {
    let n = parse_str(xml, Path::new("f.xml")).ok()?;
    let mut b = Builder::default();
    b.reg.intern("x");
    let e = b.function(&n, Some("1")).ok()?;
    let mut values = vec![0.5; b.reg.len() + 1];
    let mut ops = Vec::new();
    let (mut d, mut m) = (0, 0);
    compile(&e, &mut ops, &mut d, &mut m);
    let slot = values.len() - 1;
    ops.push(Op::Store(slot as u32));
    let mut st = Vec::with_capacity(m + 1);
    run(&ops, &mut values, &mut st, &b.tables, m);
    Some(values[slot])
}

proptest! {
    // 2 000 cases of each parser take well under a second; the expression cases
    // (parse, compile, run) about 2 s.
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn parse_quantity_accepts_only_finite_values(s in quantity()) {
        for d in DIMS {
            if let Ok(v) = parse_quantity(&s, d) {
                prop_assert!(v.is_finite(), "{s:?} as {d:?} gave {v}");
            }
        }
    }

    #[test]
    fn parse_speed_accepts_only_finite_positive_speeds(s in quantity()) {
        if let Ok(v) = parse_speed(&s) {
            let x = speed_value(&v);
            prop_assert!(x.is_finite() && x > 0.0, "{s:?} gave {v:?}");
        }
    }

    #[test]
    fn grid_parse_never_panics_and_stays_finite(
        a in (number(), number(), number(), unit()),
        v in (number(), number(), number(), unit()),
        single in any::<bool>(),
    ) {
        let alt = if single { format!("{}{}", a.0, a.3) } else { format!("{}:{}:{}{}", a.0, a.1, a.2, a.3) };
        let spd = format!("{}:{}:{}{}", v.0, v.1, v.2, v.3);
        if let Ok(g) = fq::sweep::grid::parse(&alt, &spd, false) {
            prop_assert!(g.altitude.values_si.iter().all(|h| h.is_finite()), "{alt:?}");
            prop_assert!(g.speed.values_si.iter().all(|s| s.is_finite() && *s > 0.0), "{spd:?}");
        }
    }
}

/// XML built from the tokens that make readers go wrong: entity declarations and
/// references, character references (some out of range), CDATA, comments, processing
/// instructions, CR line ends, unbalanced tags.
fn xml_soup() -> impl Strategy<Value = String> {
    let token = prop_oneof![
        prop::sample::select(vec![
            "<a>",
            "</a>",
            "<b x='1'>",
            "</b>",
            "<c/>",
            "<![CDATA[",
            "]]>",
            "<!--",
            "-->",
            "&#",
            "&#x",
            ";",
            "&a;",
            "&lt;",
            "&#1114112;",
            "&#xD800;",
            "&#0;",
            "&",
            "<?pi?>",
            "<!DOCTYPE a [<!ENTITY a \"x&a;y\">]>",
            "<!ENTITY",
            "\r",
            "\r\n",
            "\n",
            "1",
            "\u{feff}",
            "\u{e9}",
            "'",
            "\"",
            "=",
            "<",
            ">",
        ])
        .prop_map(str::to_string),
        "\\PC{0,4}",
    ];
    prop::collection::vec(token, 0..40).prop_map(|v| v.concat())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1500, ..ProptestConfig::default() })]

    #[test]
    fn xml_reader_never_panics(src in xml_soup()) {
        match parse_str(&src, Path::new("soup.xml")) {
            Ok(n) => prop_assert!(n.line >= 1),
            // every error is located at a real position of the text
            Err(e) => prop_assert!(e.location.line >= 1 && e.location.column >= 1, "{e}"),
        }
    }

    #[test]
    fn expression_compiler_never_panics(f in function_tree()) {
        let _ = eval_function(&format!("<function>{f}</function>"));
    }
}

// ---- regressions found by the fuzzing above (each failed before its fix)

/// `1e308km` is a finite number with a known unit, but 1e308 × 1000 m overflows:
/// parse_quantity returned Ok(inf), which `--alt 1e308km` fed to the atmosphere.
/// Found by `parse_quantity_accepts_only_finite_values` once the number strategy
/// included exponents near the f64 limit (minimal failing input `1e308t`).
#[test]
fn regression_overflowing_unit_factor_is_an_error() {
    assert!(parse_quantity("1e308km", Dimension::Length).is_err());
    assert!(parse_quantity("1e308t", Dimension::Mass).is_err());
    // a factor below 1 cannot overflow: a huge speed is parsed, and the CLI range-checks it
    assert!(parse_speed("1e308kt").is_ok());
}
