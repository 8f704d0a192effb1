//! `fq sas`: stability augmentation advice.
//!
//! - The seed-004 box wing at its cruise (Level 3 in roll, Level 2 in phugoid and
//!   Dutch-roll ζω) reaches Level 1 in every requirement with the advised gains, graded
//!   by fq's criteria on the closed loop.
//! - With zero gains the augmented system's named modes are the bare ones: the lag,
//!   sensor and washout states do not confuse the classifier.
//! - A published yaw damper with washout: the Boeing 747 of MathWorks' case study.
//! - Halving the actuator lag: the gains and margins move little.
use fq::criteria::{AircraftClass, Category, CriteriaSet};
use fq::eom::Context;
use fq::linearise::{self, Linearisation};
use fq::model::{Aircraft, FlightModel};
use fq::sas::{self, Lags, Loop, LoopGain, Plant, Problem};
use fq::trim::{self, TrimPoint, TrimSpec};
use nalgebra::DMatrix;

fn boxwing() -> (Aircraft, TrimPoint, Linearisation) {
    let ac = Aircraft::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/boxwing.xml"
    )))
    .expect("box wing loads");
    let (t, lin) = {
        let ctx = Context::new(&ac).expect("context");
        let spec = TrimSpec::level(12_880.0, fq::units::SpeedSpec::Mach(0.76));
        let t = trim::trim(&ctx, spec).expect("trim runs");
        assert!(t.converged(), "{}", t.diagnostics());
        let lin = linearise::linearise(&ctx, &t, &linearise::Options::default()).expect("lin");
        (t, lin)
    };
    (ac, t, lin)
}

fn problem<'a>(
    ac: &Aircraft,
    t: &'a TrimPoint,
    lin: &'a Linearisation,
    criteria: &'a CriteriaSet,
    lags: Lags,
    loops: &[Loop],
) -> Problem<'a> {
    Problem {
        plant: Plant::from_point(lin, t).expect("plant"),
        lags,
        loops: loops.iter().map(|&l| (l, l.default_limit())).collect(),
        lin,
        trim: t,
        wingspan: ac.metrics().wingspan,
        chord: ac.metrics().chord,
        criteria,
        class: AircraftClass::III,
        category: Category::B,
        phase: None,
        target_level: 1,
        margin: 0.10,
    }
}

fn level_of(a: &fq::criteria::Assessment, id: &str) -> Option<u8> {
    a.entries.iter().find(|e| e.id == id).and_then(|e| e.level)
}

/// The box wing's bare Levels are seed 004's (Table 2; fq's `tests/criteria_seed004.rs`),
/// and the advised gains bring roll, phugoid and Dutch roll, and every other
/// requirement, to Level 1 with the 10 % margin.
#[test]
fn boxwing_reaches_level_1_with_the_advised_gains() {
    let (ac, t, lin) = boxwing();
    let criteria = CriteriaSet::default_mil_f_8785c().expect("criteria");
    let p = problem(&ac, &t, &lin, &criteria, Lags::default(), &Loop::ALL);
    let d = sas::design(&p).expect("design runs");
    let bare = &d.bare.assessment;
    assert_eq!(level_of(bare, "3.3.1.2-tau-B"), Some(3));
    assert_eq!(level_of(bare, "3.2.1.2-phugoid-zeta"), Some(2));
    assert_eq!(level_of(bare, "3.3.1.1-zetaomega-B"), Some(2));
    assert!(d.reached, "not reached: short {:?}", d.short);
    let aug = &d.augmented.assessment;
    for id in [
        "3.3.1.2-tau-B",
        "3.2.1.2-phugoid-zeta",
        "3.3.1.1-zetaomega-B",
        "3.3.1.1-zeta-BC",
    ] {
        assert_eq!(level_of(aug, id), Some(1), "{id}");
    }
    assert_eq!(aug.overall_level, Some(1));
    // The margins hold: every evaluated requirement is at least 10 % inside Level 1.
    for m in &d.augmented.margins {
        if let Some(r) = m.margin_ratio {
            assert!(r >= 0.10, "{}: margin {r}", m.id);
        }
    }
    // The closed loop is graded again from the gains alone: the same Levels.
    let again = p.grade(&d.augmented.gains).expect("grade");
    assert_eq!(again.assessment.overall_level, Some(1));
    for g in &d.augmented.gains {
        eprintln!("gain {} = {:+.5} {}", g.kind, g.gain, g.kind.gain_unit());
    }
    for m in &d.augmented.modes.modes.modes {
        eprintln!(
            "augmented {} {:?} zeta {:.4} conf {:.2}",
            m.name, m.eigenvalue, m.zeta, m.confidence
        );
    }
    for e in &aug.entries {
        eprintln!("{} {:?} L{:?}", e.id, e.value, e.level);
    }
    // Every gain within its limit.
    for (g, &(_, lim)) in d.augmented.gains.iter().zip(&p.loops) {
        assert!(g.gain.abs() <= lim, "{} {} > {lim}", g.kind, g.gain);
    }
}

/// With every loop present and every gain 0 the augmented system's named modes are
/// the bare aircraft's: same names, roots to a relative 1e-11 (the bare roots come from
/// the 8×8 rigid-body matrix, the augmented ones from the 17-state closed loop and its
/// modal reduction; achieved 2.4e-12), and the extra roots are the lags' own.
#[test]
fn zero_gains_leave_the_bare_modes_and_names() {
    /// Relative agreement of the roots (round-off of two eigen-decompositions).
    const ROOT_REL_TOL: f64 = 1e-11;
    let (ac, t, lin) = boxwing();
    let criteria = CriteriaSet::default_mil_f_8785c().expect("criteria");
    let p = problem(&ac, &t, &lin, &criteria, Lags::default(), &Loop::ALL);
    let zero: Vec<LoopGain> = Loop::ALL
        .iter()
        .map(|&kind| LoopGain { kind, gain: 0.0 })
        .collect();
    let g = p.grade(&zero).expect("grade");
    let bare = fq::modes::analyse(&lin, &t, ac.metrics().wingspan, ac.metrics().chord)
        .expect("bare modes");
    assert_eq!(g.modes.modes.modes.len(), bare.modes.len());
    let mut worst: f64 = 0.0;
    for b in &bare.modes {
        let a = g
            .modes
            .modes
            .get(b.name)
            .unwrap_or_else(|| panic!("{} missing on the augmented system", b.name));
        let d = (a.eigenvalue[0] - b.eigenvalue[0]).hypot(a.eigenvalue[1] - b.eigenvalue[1]);
        assert!(
            d <= ROOT_REL_TOL * b.wn_rad_s,
            "{}: {:?} vs {:?}",
            b.name,
            a.eigenvalue,
            b.eigenvalue
        );
        worst = worst.max(d / b.wn_rad_s);
    }
    eprintln!("zero gains: worst relative root difference {worst:.1e}");
    // 3 actuators, 5 sensors, 1 washout: their roots -1/tau, with no rigid participation.
    assert_eq!(g.modes.extra.len(), 9);
    for x in &g.modes.extra {
        assert!(x.rigid_participation < 1e-9, "{x:?}");
        let r = x.eigenvalue[0];
        let lags = Lags::default();
        let expect = [
            -1.0 / lags.actuator_s,
            -1.0 / lags.sensor_s,
            -1.0 / lags.washout_s,
        ];
        assert!(
            expect.iter().any(|e| (r - e).abs() < 1e-9 * e.abs()),
            "extra root {r} is none of {expect:?}"
        );
    }
    assert_eq!(
        g.assessment.overall_level,
        fq::criteria::assess(&criteria, AircraftClass::III, Category::B, &{
            fq::pipeline::mode_values(&bare)
        })
        .overall_level
    );
}

/// The Boeing 747 yaw damper with washout of MathWorks' Control System Toolbox case study
/// "Yaw Damper for a 747 Jet Transport" (Control System Toolbox Getting Started Guide,
/// Design Case Studies, p. 10-15; the model of Franklin, Powell & Emami-Naeini's 747 at
/// Mach 0.8, 40 000 ft): states β, r, p, φ; yaw rate to rudder through the washout
/// s/(s + 0.2) (time constant 5 s), no actuator or sensor lag; "the maximum damping [of
/// the Dutch-roll branch of the root locus of −H·sys11] is about ζ = 0.3". fq's locus of
/// the same loop peaks at ζ 0.313 (K = 2.45 rad/rad/s here). The gain the case study then
/// picks is not quoted in the sources found, so only ζ_max is compared.
#[test]
fn b747_yaw_damper_root_locus_peaks_at_the_published_damping() {
    /// "about ζ = 0.3": one significant figure, so ±0.05; achieved 0.013.
    const PUBLISHED_ZETA_MAX: f64 = 0.3;
    const PUBLISHED_ROUNDING: f64 = 0.05;
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            -0.0558, -0.9968, 0.0802, 0.0415, //
            0.598, -0.115, -0.0318, 0.0, //
            -3.05, 0.388, -0.4650, 0.0, //
            0.0, 0.0805, 1.0, 0.0,
        ],
    );
    // Inputs: elevator (none), aileron (the case study's second column), rudder.
    let b = DMatrix::from_row_slice(
        4,
        3,
        &[
            0.0, 0.0, 0.00729, //
            0.0, 0.00775, -0.475, //
            0.0, 0.143, 0.153, //
            0.0, 0.0, 0.0,
        ],
    );
    let mut s = DMatrix::zeros(5, 4);
    s[(fq::sas::Sensor::R.index(), 1)] = 1.0;
    s[(fq::sas::Sensor::P.index(), 2)] = 1.0;
    s[(fq::sas::Sensor::Beta.index(), 0)] = 1.0;
    let plant = Plant::new(
        a,
        b,
        DMatrix::zeros(4, 3),
        s,
        ["beta", "r", "p", "phi"]
            .iter()
            .map(|x| x.to_string())
            .collect(),
    )
    .expect("plant");
    let lags = Lags {
        actuator_s: 0.0,
        sensor_s: 0.0,
        washout_s: 5.0,
    };
    let gains = [LoopGain {
        kind: Loop::YawDamper,
        gain: 0.0,
    }];
    let ks: Vec<f64> = (0..=2000).map(|i| i as f64 * 0.005).collect();
    let roots = sas::locus::roots_along(&plant, &lags, &gains, 0, &ks).expect("locus");
    let (mut zmax, mut kmax) = (0.0, 0.0);
    for (k, rs) in ks.iter().zip(&roots) {
        for r in rs {
            if r[1] > 0.3 {
                let z = -r[0] / r[0].hypot(r[1]);
                if z > zmax {
                    zmax = z;
                    kmax = *k;
                }
            }
        }
    }
    eprintln!("747 yaw damper: zeta_max {zmax:.4} at K {kmax:.3}");
    assert!(
        (zmax - PUBLISHED_ZETA_MAX).abs() <= PUBLISHED_ROUNDING,
        "zeta_max {zmax}"
    );
    // At K = 0 the Dutch roll is the case study's open-loop pair (damp(sys): -0.0329 ± 0.947i).
    let dr0 = roots[0]
        .iter()
        .find(|r| r[1] > 0.3)
        .expect("open-loop Dutch roll");
    assert!(
        (dr0[0] + 0.0329).abs() < 1e-3 && (dr0[1] - 0.9467).abs() < 1e-3,
        "{dr0:?}"
    );
}

/// Halving the actuator lag (0.05 s → 0.025 s) leaves the advice nearly unchanged: both
/// reach Level 1, the gains move by at most 0.0033 of their limits (the pitch damper,
/// 0.944 → 0.982 norm/(rad/s)) and the phase margins by at most 0.2° (figures printed with
/// --nocapture; the README has them).
#[test]
fn halving_the_actuator_lag_changes_gains_and_margins_little() {
    /// Largest change of any |K|/Kmax between the two designs (achieved 0.0033).
    const GAIN_SHIFT_TOL: f64 = 0.015;
    /// Largest change of any finite phase margin, degrees (achieved 0.18).
    const PHASE_SHIFT_TOL_DEG: f64 = 1.0;
    let (ac, t, lin) = boxwing();
    let criteria = CriteriaSet::default_mil_f_8785c().expect("criteria");
    let base = Lags::default();
    let half = Lags {
        actuator_s: base.actuator_s / 2.0,
        ..base
    };
    let mut out = Vec::new();
    for lags in [base, half] {
        let p = problem(&ac, &t, &lin, &criteria, lags, &Loop::ALL);
        let d = sas::design(&p).expect("design");
        assert!(d.reached, "lags {lags:?}: short {:?}", d.short);
        let m = sas::freq::margins(&p.plant, &p.lags, &d.augmented.gains).expect("margins");
        let z: Vec<f64> = d
            .augmented
            .gains
            .iter()
            .zip(&p.loops)
            .map(|(g, &(_, lim))| g.gain / lim)
            .collect();
        eprintln!("actuator lag {} s:", lags.actuator_s);
        for g in &d.augmented.gains {
            eprintln!("  {} {:+.5}", g.kind, g.gain);
        }
        for x in &m {
            eprintln!(
                "  {}: GM {:?} dB at {:?}, PM {:?} deg at {:?}",
                x.surface.as_str(),
                x.gain_margin_db,
                x.gain_margin_rad_s,
                x.phase_margin_deg,
                x.phase_margin_rad_s
            );
        }
        out.push((z, m));
    }
    let (z0, m0) = &out[0];
    let (z1, m1) = &out[1];
    for (a, b) in z0.iter().zip(z1) {
        assert!((a - b).abs() <= GAIN_SHIFT_TOL, "{z0:?} vs {z1:?}");
    }
    for (a, b) in m0.iter().zip(m1) {
        if let (Some(x), Some(y)) = (a.phase_margin_deg, b.phase_margin_deg) {
            assert!(
                (x - y).abs() <= PHASE_SHIFT_TOL_DEG,
                "{}: {x} vs {y}",
                a.surface.as_str()
            );
        }
    }
}

/// A yaw damper alone at K = 0.69 norm/(rad/s) merges the box wing's roll root (−0.277
/// 1/s) with the 4 s washout's root (−0.25 1/s) into one slow oscillation (rigid-body
/// participation 0.55). Before the separation rule the classifier was handed an
/// actuator root (−19.8 1/s) as "roll" and graded τ_R 0.05 s Level 1; now that closed
/// loop is refused, and the yaw damper alone does not claim a Level-1 roll mode.
#[test]
fn a_mode_merged_with_the_washout_root_is_not_named() {
    let (ac, t, lin) = boxwing();
    let criteria = CriteriaSet::default_mil_f_8785c().expect("criteria");
    let p = problem(
        &ac,
        &t,
        &lin,
        &criteria,
        Lags::default(),
        &[Loop::YawDamper],
    );
    let merged = p.grade(&[LoopGain {
        kind: Loop::YawDamper,
        gain: 0.6895,
    }]);
    assert!(
        matches!(
            merged,
            Err(fq::Error::Numerical {
                kind: fq::error::NumericalKind::Coupled,
                ..
            })
        ),
        "{:?}",
        merged.map(|g| g.assessment.overall_level)
    );
    let d = sas::design(&p).expect("design runs");
    assert!(!d.reached);
    assert_eq!(level_of(&d.augmented.assessment, "3.3.1.2-tau-B"), Some(3));
    assert!(d.short.iter().any(|(id, _)| id == "3.3.1.2-tau-B"));
    for r in &d.augmented.modes.extra {
        assert!(
            r.rigid_participation <= 1.0 - sas::MIN_RIGID_PARTICIPATION,
            "{r:?}"
        );
    }
}

fn fq(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_fq"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("fq runs")
}

/// `fq sas data/boxwing.xml --out <dir>/sas` (exit 0 asserted): the output directory.
fn sas_out(dir: &std::path::Path) -> std::path::PathBuf {
    let out = dir.join("sas");
    let o = fq(&[
        "sas",
        "data/boxwing.xml",
        "--out",
        out.to_str().expect("utf-8 path"),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    out
}

fn sas_schema() -> serde_json::Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/schemas/fq-sas-1.schema.json"
    ))
    .expect("schema file");
    serde_json::from_str(&text).expect("schema is JSON")
}

fn validate_sas(doc: &serde_json::Value, what: &str) {
    let s = sas_schema();
    let v = jsonschema::validator_for(&s).expect("a valid JSON Schema");
    let errors: Vec<String> = v
        .iter_errors(doc)
        .take(20)
        .map(|e| format!("  at {}: {}", e.instance_path(), e))
        .collect();
    assert!(errors.is_empty(), "{what}:\n{}", errors.join("\n"));
    assert_eq!(doc["schema_version"], "fq-sas/1");
}

/// `fq sas data/boxwing.xml --json`: exit 0 (Level 1 reached), a document that validates
/// against `schemas/fq-sas-1.schema.json`; `--out` writes the same document, the gains
/// file and one root locus per loop.
#[test]
fn cli_run_validates_against_the_schema_and_writes_its_directory() {
    let o = fq(&["sas", "data/boxwing.xml", "--json"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    validate_sas(&doc, "fq sas data/boxwing.xml --json");
    assert_eq!(doc["reached"], true);
    assert_eq!(doc["bare_level"], 3);
    assert_eq!(doc["augmented_level"], 1);
    let dir = tempfile::tempdir().expect("tempdir");
    let out = sas_out(dir.path());
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sas.json")).expect("sas.json"))
            .expect("JSON");
    validate_sas(&written, "sas.json");
    let gains: toml::Value =
        toml::from_str(&std::fs::read_to_string(out.join("gains.toml")).expect("gains.toml"))
            .expect("gains.toml is TOML");
    assert_eq!(gains["schema"].as_str(), Some("fq-sas-gains/1"));
    assert_eq!(gains["loop"].as_array().map(|a| a.len()), Some(5));
    for l in Loop::ALL {
        let svg = std::fs::read_to_string(out.join(format!("locus_{}.svg", l.as_str())))
            .expect("locus svg");
        assert!(svg.starts_with("<svg") && svg.contains("Root locus"), "{l}");
    }
}

/// No gains within the limits: the yaw damper alone cannot fix the roll mode. Exit 1, the
/// requirement named, and the document still validates.
#[test]
fn cli_says_so_when_the_target_cannot_be_reached() {
    let o = fq(&["sas", "data/boxwing.xml", "--loops", "yaw-damper", "--json"]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    validate_sas(&doc, "fq sas --loops yaw-damper --json");
    assert_eq!(doc["reached"], false);
    let short: Vec<&str> = doc["short"]
        .as_array()
        .expect("short")
        .iter()
        .filter_map(|p| p[0].as_str())
        .collect();
    assert!(short.contains(&"3.3.1.2-tau-B"), "{short:?}");
    let o = fq(&["sas", "data/boxwing.xml", "--loops", "yaw-damper"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("NOT REACHED"), "{text}");
    // Bad input is exit 2.
    let o = fq(&["sas", "data/boxwing.xml", "--loops", "pitch"]);
    assert_eq!(o.status.code(), Some(2));
    let o = fq(&["sas", "data/boxwing.xml", "--margin", "150%"]);
    assert_eq!(o.status.code(), Some(2));
}

/// Every field of `schemas/fq-sas-1.schema.json` is named in `src/report/SCHEMA-sas.md`.
#[test]
fn every_sas_schema_field_is_documented() {
    fn names(s: &serde_json::Value, out: &mut std::collections::BTreeSet<String>) {
        if let serde_json::Value::Object(m) = s {
            if let Some(serde_json::Value::Object(p)) = m.get("properties") {
                for (k, v) in p {
                    out.insert(k.clone());
                    names(v, out);
                }
            }
            for k in ["items", "anyOf"] {
                if let Some(v) = m.get(k) {
                    match v {
                        serde_json::Value::Array(a) => a.iter().for_each(|x| names(x, out)),
                        x => names(x, out),
                    }
                }
            }
        }
    }
    let doc = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/src/report/SCHEMA-sas.md"
    ))
    .expect("SCHEMA-sas.md");
    let documented: std::collections::BTreeSet<&str> = doc
        .split('`')
        .skip(1)
        .step_by(2)
        .flat_map(|span| span.split(|c: char| !(c.is_alphanumeric() || c == '_')))
        .filter(|w| !w.is_empty())
        .collect();
    let mut all = std::collections::BTreeSet::new();
    names(&sas_schema(), &mut all);
    let missing: Vec<&String> = all
        .iter()
        .filter(|n| !documented.contains(n.as_str()))
        .collect();
    assert!(missing.is_empty(), "not documented: {missing:?}");
}

/// The gains file closes the loop in `fq assess --sas` (bare and augmented side by side;
/// the exit code follows the augmented aircraft) and in `fq sas --gains` (no design: the
/// same gains graded, the same Levels); a file that does not match its loops is refused.
#[test]
fn the_gains_file_closes_the_loop_in_assess_and_sas() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = sas_out(dir.path());
    let gains = out.join("gains.toml");
    let g = gains.to_str().expect("utf-8 path");
    let o = fq(&["assess", "data/boxwing.xml", "--sas", g]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{text}");
    assert!(text.contains("Stability augmentation"), "{text}");
    assert!(
        text.contains("overall: bare Level 3, augmented Level 1"),
        "{text}"
    );
    // Without --sas the same command is Level 3: exit 1.
    assert_eq!(fq(&["assess", "data/boxwing.xml"]).status.code(), Some(1));
    let o = fq(&["sas", "data/boxwing.xml", "--gains", g, "--json"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    validate_sas(&doc, "fq sas --gains");
    assert_eq!(doc["augmented_level"], 1);
    assert_eq!(doc["evaluations"], 2);
    // A loop whose sensor does not match its name.
    let bad = dir.path().join("bad.toml");
    let text = std::fs::read_to_string(&gains).expect("gains").replacen(
        "sensor = \"q\"",
        "sensor = \"p\"",
        1,
    );
    std::fs::write(&bad, text).expect("write");
    let o = fq(&[
        "assess",
        "data/boxwing.xml",
        "--sas",
        bad.to_str().expect("path"),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("pitch-damper senses q"), "{err}");
}

/// The gains as a JSBSim `<system>` back in the nonlinear model, in fq: the static design
/// (no actuator, sensor or washout states, which fq's FCS holds at their DC gain;
/// committed as `tests/fixtures/sas/boxwing_cruise_static_gains.toml`, what
/// `fq sas data/boxwing.xml --actuator-lag 0 --sensor-lag 0 --washout 0` designed, so that
/// the check does not follow the optimiser's last bits) written by `fq sas --gains --out`
/// as `sas_system.xml`, loaded by a copy of the box wing whose trim
/// summers add `fq-sas/*-cmd-norm`; fq's trim and linearisation of that XML give the
/// linear design's roots to 5e-9 of |λ| (achieved 7.3e-10, the linearisation's own
/// accuracy; the issue asks for 1 %).
#[test]
fn the_system_file_in_the_nonlinear_model_reproduces_the_static_design() {
    const ROOT_REL_TOL: f64 = 5e-9;
    let dir = tempfile::tempdir().expect("tempdir");
    let design = dir.path().join("design");
    let o = fq(&[
        "sas",
        "data/boxwing.xml",
        "--gains",
        "tests/fixtures/sas/boxwing_cruise_static_gains.toml",
        "--out",
        design.to_str().expect("path"),
    ]);
    assert!(
        o.status.code().is_some_and(|c| c <= 1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(design.join("sas.json")).expect("sas.json"))
            .expect("JSON");
    let model = dir.path().join("model");
    std::fs::create_dir(&model).expect("mkdir");
    std::os::unix::fs::symlink(
        concat!(env!("CARGO_MANIFEST_DIR"), "/data/Engines"),
        model.join("Engines"),
    )
    .expect("symlink");
    std::fs::copy(design.join("sas_system.xml"), model.join("sas_system.xml")).expect("copy");
    let mut xml = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/data/boxwing.xml"))
        .expect("boxwing.xml")
        .replacen(
            "<flight_control",
            "<system file=\"sas_system\"/>\n  <flight_control",
            1,
        );
    for (t, s) in [
        ("pitch", "elevator"),
        ("roll", "aileron"),
        ("yaw", "rudder"),
    ] {
        let old = format!("<input>fcs/{t}-trim-cmd-norm</input>");
        assert_eq!(xml.matches(&old).count(), 1, "{old}");
        xml = xml.replace(
            &old,
            &format!("{old}\n        <input>fq-sas/{s}-cmd-norm</input>"),
        );
    }
    let path = model.join("boxwing_sas.xml");
    std::fs::write(&path, xml).expect("write");
    let o = fq(&[
        "linearise",
        path.to_str().expect("path"),
        "--alt",
        "12880m",
        "--speed",
        "0.76M",
        "--json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let lin: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let roots = |modes: &serde_json::Value| -> Vec<(String, [f64; 2])> {
        modes
            .as_array()
            .expect("modes")
            .iter()
            .map(|m| {
                (
                    m["name"].as_str().unwrap_or("").to_string(),
                    [
                        m["eigenvalue"][0].as_f64().unwrap_or(f64::NAN),
                        m["eigenvalue"][1].as_f64().unwrap_or(f64::NAN),
                    ],
                )
            })
            .collect()
    };
    let want = roots(&doc["augmented_modes"]);
    let got = roots(&lin["modes"]);
    let mut worst: f64 = 0.0;
    for (name, w) in &want {
        let (gname, g) = got
            .iter()
            .min_by(|a, b| {
                let d = |x: &[f64; 2]| (x[0] - w[0]).hypot(x[1] - w[1]);
                d(&a.1).total_cmp(&d(&b.1))
            })
            .expect("roots");
        let e = (g[0] - w[0]).hypot(g[1] - w[1]) / w[0].hypot(w[1]);
        eprintln!("{name}: design {w:?}, fq nonlinear {gname} {g:?}, rel {e:.2e}");
        assert_eq!(name, gname, "the nearest root has another name");
        worst = worst.max(e);
    }
    eprintln!("worst relative root error {worst:.2e}");
    assert!(worst <= ROOT_REL_TOL, "{worst}");
    // The loops act: the bare roll mode (tau 3.6 s) is not what the augmented XML gives.
    let roll = got.iter().find(|(n, _)| n == "roll").expect("roll");
    assert!(roll.1[0] < -0.5, "{roll:?}");
}

/// The same check in JSBSim 1.3.3 (FGLinearization of the augmented XML, the box wing's
/// Vt column recomputed as in data/boxwing/jsbsim_check.py): `scripts/sas_jsbsim_check.py`
/// matches every root of fq's static linear design within 5e-4 (achieved 1.3e-4; the issue
/// asks for 1 %).
#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the jsbsim venv: scripts/setup_venv.sh, then touch build.rs"
)]
fn jsbsim_linearises_the_system_file_to_the_static_design() {
    let o = std::process::Command::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.venv/bin/python"))
        .args([
            "scripts/sas_jsbsim_check.py",
            "--fq",
            env!("CARGO_BIN_EXE_fq"),
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("python runs");
    let out = String::from_utf8_lossy(&o.stdout);
    eprintln!("{out}{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(out.contains("PASS"), "{out}");
}

/// The LQR comparison on the box wing (the issue: "an LQR design (as in seed 003) with
/// weights chosen from the level boundaries, for comparison"): the state weight ρ is the
/// smallest that meets every requirement at Level 1 with the 10 % margin, so just below
/// it the target is missed; the Riccati solution is the stabilising one (every closed-loop
/// root in the left half-plane) and solves the equation to its residual, measured 4.1e-14
/// ([`TOL_RICCATI`] 1e-12; the closed forms are checked in `fq::sas::lqr`'s unit tests).
/// The README's other LQR figures (ρ 150, the gain norms, the gust activity) are `fq sas`'s
/// text output at the box-wing cruise; this test guards the target and the least ρ only.
#[test]
fn lqr_comparison_meets_the_target_at_the_least_state_weight() {
    let (ac, t, lin) = boxwing();
    let criteria = CriteriaSet::default_mil_f_8785c().expect("criteria");
    let p = problem(&ac, &t, &lin, &criteria, Lags::default(), &Loop::ALL);
    let bare = p.grade(&[]).expect("bare");
    let bare_missing = bare.unevaluated();
    let d = sas::lqr::design(&p, &bare_missing).expect("LQR design");
    println!(
        "LQR: rho {:.6e}, level {:?}, residual {:.2e}, {} evaluations, K {}",
        d.rho, d.graded.assessment.overall_level, d.riccati_residual, d.evaluations, d.k
    );
    assert!(d.reached, "short: {:?}", d.short);
    assert_eq!(d.graded.assessment.overall_level, Some(1));
    assert!(d.riccati_residual < TOL_RICCATI, "{}", d.riccati_residual);
    assert_eq!(d.k.shape(), (3, 11));
    for m in &d.graded.modes.modes.modes {
        assert!(m.eigenvalue[0] < 0.0, "{} {:?}", m.name, m.eigenvalue);
    }
    for x in &d.graded.modes.extra {
        assert!(x.eigenvalue[0] < 0.0, "{:?}", x.eigenvalue);
    }
    let (_, below, _) = sas::lqr::evaluate_at(&p, d.rho * (1.0 - RHO_STEP_BELOW)).expect("LQR");
    assert!(
        p.violation(&below, &bare_missing) > 0.0,
        "the target is still met at rho {} below the least",
        d.rho * (1.0 - RHO_STEP_BELOW)
    );
}

/// See [`lqr_comparison_meets_the_target_at_the_least_state_weight`].
const TOL_RICCATI: f64 = 1e-12;
/// How far below the least ρ the target must be missed: the bisection leaves the bracket
/// at ln(10^0.5)/2^24 ≈ 7e-8 in ln ρ, so 1e-4 is well outside it.
const RHO_STEP_BELOW: f64 = 1e-4;

/// `fq assess --sas GAINS.toml --json` and `--out`: the report carries the augmented
/// aircraft as `"sas"` (its `document` an `fq-sas/1` document that validates), `report.md`
/// shows it, `sas.json` is written, and the augmented Level is the one `fq sas` reported.
#[test]
fn assess_sas_json_and_out_carry_the_augmented_aircraft() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = sas_out(dir.path());
    let g = out.join("gains.toml");
    let g = g.to_str().expect("utf-8");
    let o = fq(&["assess", "data/boxwing.xml", "--sas", g, "--json"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert_eq!(doc["overall_level"], 3, "the bare report is unchanged");
    let report_schema: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/schemas/fq-report-2.schema.json"
        ))
        .expect("schema file"),
    )
    .expect("schema is JSON");
    let v = jsonschema::validator_for(&report_schema).expect("a valid JSON Schema");
    let errors: Vec<String> = v
        .iter_errors(&doc)
        .take(10)
        .map(|e| e.to_string())
        .collect();
    assert!(errors.is_empty(), "fq-report/2 with sas: {errors:?}");
    assert_eq!(doc["sas"]["gains_file"], g);
    validate_sas(
        &doc["sas"]["document"],
        "fq assess --sas --json: sas.document",
    );
    assert_eq!(doc["sas"]["document"]["augmented_level"], 1);
    assert_eq!(doc["sas"]["document"]["bare_level"], 3);
    assert!(doc["sas"]["document"]["lqr"].is_null());
    let rep = dir.path().join("report");
    let o = fq(&[
        "assess",
        "data/boxwing.xml",
        "--sas",
        g,
        "--out",
        rep.to_str().expect("utf-8"),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(rep.join("sas.json")).expect("sas.json"))
            .expect("JSON");
    validate_sas(&written, "report/sas.json");
    let md = std::fs::read_to_string(rep.join("report.md")).expect("report.md");
    assert!(md.contains("## Stability augmentation"), "{md}");
    assert!(
        md.contains("overall: bare Level 3, augmented Level 1"),
        "{md}"
    );
}

/// `fq sweep --sas GAINS.toml`: the loops closed at every point of a small grid around the
/// design point. At the design point itself (12 880 m, M 0.76) the sweep's augmented and
/// bare overall Levels are those `fq sas` reported there (1 and 3); every point carries
/// both, the bare map is drawn, and sweep.json says what was closed.
#[test]
fn sweep_sas_maps_the_augmented_aircraft_beside_the_bare_one() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = sas_out(dir.path());
    let g = out.join("gains.toml");
    let sw = dir.path().join("sweep");
    let o = fq(&[
        "sweep",
        "data/boxwing.xml",
        "--alt",
        "12380:13380:500m",
        "--speed",
        "0.72:0.80:0.04M",
        "--class",
        "III",
        "--sas",
        g.to_str().expect("utf-8"),
        "--out",
        sw.to_str().expect("utf-8"),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(sw.join("level_overall_bare.svg").is_file());
    let csv = std::fs::read_to_string(sw.join("points.csv")).expect("points.csv");
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).expect(n);
    let (c_alt, c_mach, c_lvl, c_bare) = (
        col("alt_m"),
        col("mach"),
        col("overall_level"),
        col("bare_overall_level"),
    );
    let mut at_design = None;
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        assert!(!f[c_bare].is_empty(), "a point without its bare Level: {l}");
        let alt: f64 = f[c_alt].parse().expect("alt");
        let mach: f64 = f[c_mach].parse().expect("mach");
        if (alt - 12_880.0).abs() < 1e-6 && (mach - 0.76).abs() < 1e-9 {
            at_design = Some((f[c_lvl].to_string(), f[c_bare].to_string()));
        }
    }
    assert_eq!(
        at_design,
        Some(("1".to_string(), "3".to_string())),
        "design point (augmented, bare)"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(sw.join("sweep.json")).expect("json"))
            .expect("JSON");
    let sas = &json["request"]["sas"];
    assert_eq!(sas["gains"].as_array().map(|a| a.len()), Some(5), "{sas}");
    let p0 = &json["points"][0];
    assert!(p0["bare"]["overall_level"].is_number(), "{p0}");
    assert!(p0["sas_extra_roots"].is_array(), "{p0}");
}
