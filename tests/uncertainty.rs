//! `fq assess --uncertainty`: a case with a known answer, reproducibility over thread
//! counts, samples that do not trim counted (never given a Level), and located errors.
//!
//! The known answer: the box wing at its seed-004 cruise point with one uncertain input,
//! the pitch-damping function `aero/coefficient/Cmq` scaled by a factor uniform on
//! [0.5, 1.5]. The short-period damping ratio rises monotonically with that factor, so
//! the Level-1 region of requirement 3.2.2.1.2-zeta-B (ζsp ≥ 0.30, MIL-F-8785C Table IV,
//! Category B) is the interval above one factor s*, found here by bisection on fq's own
//! deterministic chain; then P(Level 1) = (1.5 − s*)/1.0 exactly. This checks the
//! sampling and the counting, not the physics (s* comes from fq itself).
use fq::criteria::CriteriaSet;
use fq::eom::Context;
use fq::model::Aircraft;
use fq::pipeline::ClassRequest;
use fq::trim::TrimSpec;
use fq::uncertainty::{self, UncertaintySpec, output};
use fq::units::SpeedSpec;
use std::path::Path;
use std::process::Command;

const REQ: &str = "3.2.2.1.2-zeta-B";

fn boxwing() -> Aircraft {
    Aircraft::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("data/boxwing.xml"))
        .expect("box wing loads")
}

fn cruise() -> TrimSpec {
    TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76))
}

fn level_at(ac: &Aircraft, criteria: &CriteriaSet, scale: f64) -> Option<u8> {
    let mut a = ac.clone();
    a.perturb_function("aero/coefficient/Cmq", scale, 0.0)
        .unwrap();
    let ctx = Context::new(&a).unwrap();
    let r = fq::pipeline::assess_point(&ctx, cruise(), criteria, &ClassRequest::default()).ok()?;
    r.assessment.entries.iter().find(|e| e.id == REQ)?.level
}

fn spec_uniform() -> UncertaintySpec {
    UncertaintySpec::from_toml_str(
        r#"
[[input]]
name = "Cmq"
function = "aero/coefficient/Cmq"
distribution = "uniform"
min = 0.5
max = 1.5
"#,
        "known-answer.toml",
    )
    .unwrap()
}

#[test]
fn p_level_1_matches_the_closed_form_and_its_interval_shrinks_as_one_over_root_n() {
    let ac = boxwing();
    let criteria = CriteriaSet::default_mil_f_8785c().unwrap();
    // Level 1 at the top of the range, Level 2 at the bottom: the boundary is inside
    assert_eq!(level_at(&ac, &criteria, 1.5), Some(1));
    assert_eq!(level_at(&ac, &criteria, 0.5), Some(2));
    let (mut lo, mut hi) = (0.5, 1.5);
    for _ in 0..40 {
        let m = 0.5 * (lo + hi);
        if level_at(&ac, &criteria, m) == Some(1) {
            hi = m;
        } else {
            lo = m;
        }
    }
    let p_true = 1.5 - hi;
    let run = |n: usize| {
        let st = uncertainty::run(
            &ac,
            fq::eom::Gravity::Standard,
            &cruise(),
            &criteria,
            &ClassRequest::default(),
            spec_uniform(),
            n,
            7,
        )
        .unwrap();
        let s = output::summary(&st);
        s.requirements.iter().find(|r| r.id == REQ).unwrap().p_level[0]
    };
    let (a, b) = (run(400), run(1600));
    for p in [a, b] {
        assert!(
            p.low <= p_true && p_true <= p.high,
            "P(Level 1) {p_true} outside [{}, {}] (estimate {})",
            p.low,
            p.high,
            p.p
        );
    }
    // Wilson width ~ 2 z sqrt(p(1-p)/n): four times the samples, half the width (±15 %)
    let ratio = (a.high - a.low) / (b.high - b.low);
    assert!((ratio - 2.0).abs() < 0.3, "width ratio {ratio}");
    eprintln!(
        "P(Level 1) exact {p_true:.4}; N=400 {:.4} [{:.4}, {:.4}]; N=1600 {:.4} [{:.4}, {:.4}]",
        a.p, a.low, a.high, b.p, b.low, b.high
    );
}

fn fq(args: &[&str], threads: &str) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fq"))
        .args(args)
        .env("RAYON_NUM_THREADS", threads)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("fq runs")
}

#[test]
fn the_same_seed_gives_the_same_numbers_on_any_thread_count() {
    let args = [
        "assess",
        "data/boxwing.xml",
        "--uncertainty",
        "data/boxwing/uncertainty.toml",
        "--samples",
        "300",
        "--seed",
        "42",
        "--json",
        "--samples-out",
    ];
    let (a, b) = (fq(&args, "1"), fq(&args, "2"));
    assert!(
        !a.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&a.stderr)
    );
    assert_eq!(a.stdout, b.stdout);
    let v: serde_json::Value = serde_json::from_slice(&a.stdout).unwrap();
    assert_eq!(v["schema_version"], "fq-uncertainty/1");
    // exactly the fields src/report/SCHEMA-uncertainty.md documents
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "confidence",
            "fq_version",
            "nominal_overall_level",
            "quantity_names",
            "requirement_ids",
            "samples",
            "schema_version",
            "seed",
            "specification",
            "summary"
        ]
    );
    let mut sk: Vec<&str> = v["summary"]
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    sk.sort();
    assert_eq!(sk, ["failures", "graded", "requirements", "samples"]);
    assert_eq!(v["samples"].as_array().unwrap().len(), 300);
    // a different seed gives different samples
    let mut other = args;
    other[7] = "43";
    assert_ne!(fq(&other, "2").stdout, a.stdout);
}

#[test]
fn samples_that_do_not_trim_are_counted_and_never_graded() {
    // mass x U[1, 3] at cruise: the heavy samples exceed the box wing's alpha/thrust limits
    let spec = UncertaintySpec::from_toml_str(
        "[[input]]\nname = \"m\"\nquantity = \"mass\"\ndistribution = \"uniform\"\nmin = 1.0\nmax = 3.0\n",
        "heavy.toml",
    )
    .unwrap();
    let ac = boxwing();
    let criteria = CriteriaSet::default_mil_f_8785c().unwrap();
    let st = uncertainty::run(
        &ac,
        fq::eom::Gravity::Standard,
        &cruise(),
        &criteria,
        &ClassRequest::default(),
        spec,
        200,
        1,
    )
    .unwrap();
    let s = output::summary(&st);
    assert!(s.graded < 200 && s.graded > 0, "graded {}", s.graded);
    let failed: usize = s.failures.values().sum();
    assert_eq!(failed, 200 - s.graded);
    for r in &s.requirements {
        let counted: usize =
            r.p_level.iter().map(|p| p.count).sum::<usize>() + r.not_evaluated + r.failed;
        assert_eq!(counted, 200, "{}", r.id);
    }
    for sm in st.samples.iter().filter(|x| x.status != "converged") {
        assert!(sm.overall_level.is_none() && sm.levels.iter().all(Option::is_none));
    }
}

#[test]
fn an_unknown_function_is_a_located_error() {
    let d = tempfile::tempdir().unwrap();
    let f = d.path().join("u.toml");
    std::fs::write(
        &f,
        "[[input]]\nname = \"x\"\nfunction = \"aero/coefficient/Cmqq\"\ndistribution = \"normal\"\nmean = 1\nsd = 0.1\n",
    )
    .unwrap();
    let o = fq(
        &[
            "assess",
            "data/boxwing.xml",
            "--uncertainty",
            f.to_str().unwrap(),
        ],
        "2",
    );
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("Cmqq") && e.contains("did you mean"), "{e}");
}
