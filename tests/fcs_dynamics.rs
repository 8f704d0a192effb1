//! Dynamic FCS filters as states of the linear model (`--fcs-dynamics`).
//!
//! - Each filter's state-space form: with every filter a state (`on`), a filter whose
//!   output nothing reads has its own roots (lag and washout −C1, lead-lag −C4/C3, the
//!   second order's the roots of C4 s² + C5 s + C6), exactly; `auto` leaves it out.
//! - Folding the filter states back (ż = 0, the states solved for: residualisation) gives
//!   the steady-state model of `off` (every filter at its DC gain), for filters in series
//!   in a loop through the aircraft: the outputs' formulas are the transfer functions'.
//! - The exact (dual-number) and finite-difference Jacobians of the augmented model agree.
//! - The shipped aircraft of the JSBSim cross-checks whose autopilots have filters (c172x,
//!   global5000, c310) get no filter state with `auto`: their autopilots are disengaged, so
//!   `tests/jsbsim_linear.rs` keeps comparing fq's steady-state FCS with FGLinearization's
//!   (which folds the FCS statically) without asking for `off`.
//! - The SAS design back in the nonlinear model: `fq sas` on the box wing writes its gains
//!   with the sensor and actuator `lag_filter`s and the yaw `washout_filter`;
//!   fq's trim and linearisation of the aircraft with that `<system>` reproduce every
//!   closed-loop root of the linear design, the rigid-body modes and the lag and washout
//!   roots.
mod common;

use fq::eom::{Context, FcsDynamics, JacobianMethod};
use fq::linearise::{self, Linearisation};
use fq::model::Aircraft;
use fq::trim::{self, TrimPoint, TrimSpec};
use nalgebra::DMatrix;
use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// A copy of the box wing in `dir` that loads `system` (a `<system>` element's text,
/// written as `fcs_test.xml`) and whose trim summers add `inputs` (channel, property).
fn boxwing_with(dir: &Path, system: &str, inputs: &[(&str, &str)]) -> PathBuf {
    std::os::unix::fs::symlink(format!("{ROOT}/data/Engines"), dir.join("Engines"))
        .expect("symlink");
    std::fs::write(dir.join("fcs_test.xml"), system).expect("write system");
    let mut xml = std::fs::read_to_string(format!("{ROOT}/data/boxwing.xml"))
        .expect("boxwing.xml")
        .replacen(
            "<flight_control",
            "<system file=\"fcs_test\"/>\n  <flight_control",
            1,
        );
    for (t, p) in inputs {
        let old = format!("<input>fcs/{t}-trim-cmd-norm</input>");
        assert_eq!(xml.matches(&old).count(), 1, "{old}");
        xml = xml.replace(&old, &format!("{old}\n        <input>{p}</input>"));
    }
    let path = dir.join("boxwing_fcs.xml");
    std::fs::write(&path, xml).expect("write model");
    path
}

/// Trim at the box wing's cruise (README: 12 880 m, Mach 0.76) and linearise.
fn linearise_at(
    ac: &Aircraft,
    fcs: FcsDynamics,
    jac: JacobianMethod,
) -> (TrimPoint, Linearisation) {
    let mut ctx = Context::new(ac).expect("context");
    ctx.fcs = fcs;
    ctx.jacobian = jac;
    let spec = TrimSpec::level(12_880.0, fq::units::SpeedSpec::Mach(0.76));
    let t = trim::trim(&ctx, spec).expect("trim runs");
    assert!(t.converged(), "{}", t.diagnostics());
    let lin = linearise::linearise(&ctx, &t, &linearise::Options::default()).expect("lin");
    (t, lin)
}

fn eigenvalues(a: &DMatrix<f64>) -> Vec<[f64; 2]> {
    a.complex_eigenvalues()
        .iter()
        .map(|c| [c.re, c.im])
        .collect()
}

/// Relative distance from `want` to the nearest of `got`.
fn nearest_rel(got: &[[f64; 2]], want: [f64; 2]) -> f64 {
    got.iter()
        .map(|g| (g[0] - want[0]).hypot(g[1] - want[1]))
        .fold(f64::INFINITY, f64::min)
        / want[0].hypot(want[1])
}

/// Filters whose output nothing reads, fed by the pitch rate.
const UNUSED_FILTERS: &str = r#"<?xml version="1.0"?>
<system name="unused filters">
  <channel name="filters">
    <lag_filter name="test/lag">
      <input>velocities/q-rad_sec</input>
      <c1>7.5</c1>
    </lag_filter>
    <washout_filter name="test/washout">
      <input>velocities/q-rad_sec</input>
      <c1>0.4</c1>
    </washout_filter>
    <lead_lag_filter name="test/leadlag">
      <input>velocities/q-rad_sec</input>
      <c1>2.0</c1> <c2>3.0</c2> <c3>0.5</c3> <c4>4.0</c4>
    </lead_lag_filter>
    <second_order_filter name="test/second">
      <input>velocities/q-rad_sec</input>
      <c1>0.0</c1> <c2>0.0</c2> <c3>36.0</c3> <c4>2.0</c4> <c5>4.8</c5> <c6>72.0</c6>
    </second_order_filter>
  </channel>
</system>
"#;

/// `on` makes every filter a state with its own roots (the filters feed nothing, so A is
/// block-triangular and the roots are exactly the filters'): lag −7.5, washout −0.4,
/// lead-lag −C4/C3 = −8, second order the roots of 2 s² + 4.8 s + 72 (−1.2 ± 5.88i).
/// The exact and the finite-difference paths both; `auto` keeps none (10 states, the
/// same A as `off`, bit for bit).
#[test]
fn unused_filters_have_their_own_roots_and_auto_drops_them() {
    // eigenvalues of a block-triangular matrix: rounding only
    const ROOT_REL_TOL: f64 = 1e-9;
    let dir = tempfile::tempdir().expect("tempdir");
    let ac = Aircraft::load(&boxwing_with(dir.path(), UNUSED_FILTERS, &[])).expect("loads");
    let names: Vec<&str> = ac.fcs_states().iter().map(|s| s.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "test/lag",
            "test/washout",
            "test/leadlag",
            "test/second[1]",
            "test/second[2]"
        ]
    );
    assert_eq!(ac.fcs_states()[0].unit, "rad/s");
    let wd = (72.0f64 / 2.0 - (4.8f64 / 4.0).powi(2)).sqrt();
    let want = [
        [-7.5, 0.0],
        [-0.4, 0.0],
        [-8.0, 0.0],
        [-1.2, wd],
        [-1.2, -wd],
    ];
    for jac in [JacobianMethod::Exact, JacobianMethod::FiniteDifference] {
        let (t, lin) = linearise_at(&ac, FcsDynamics::On, jac);
        assert_eq!(lin.full.states.len(), 15, "{jac:?}");
        assert_eq!(lin.full.states[10].name, "test/lag");
        assert_eq!(lin.full.states[10].unit, "rad/s");
        let got = eigenvalues(&lin.full.a);
        for w in want {
            let e = nearest_rel(&got, w);
            eprintln!("{jac:?}: filter root {w:?}: rel {e:.2e}");
            assert!(e < ROOT_REL_TOL, "{jac:?} {w:?}: {e}");
        }
        // the modes see them apart from the aircraft's
        let m = fq::modes::analyse(&lin, &t, ac.metrics.wingspan, ac.metrics.chord).expect("modes");
        assert_eq!(m.fcs_roots.len(), 4, "{:?}", m.fcs_roots);
        let (_, off) = linearise_at(&ac, FcsDynamics::Off, jac);
        let (_, auto) = linearise_at(&ac, FcsDynamics::Auto, jac);
        assert_eq!(auto.full.states.len(), 10);
        assert_eq!(
            auto.full.a, off.full.a,
            "{jac:?}: auto keeps no unused filter"
        );
    }
}

/// A pitch damper through a lag, a lead-lag and a second-order filter in series, and a
/// yaw damper through a washout and a lag: all on loops, so `auto` keeps all six states.
const LOOP_FILTERS: &str = r#"<?xml version="1.0"?>
<system name="filters in loops">
  <channel name="pitch">
    <lag_filter name="test/q-lag">
      <input>velocities/q-rad_sec</input>
      <c1>20</c1>
    </lag_filter>
    <lead_lag_filter name="test/q-leadlag">
      <input>test/q-lag</input>
      <c1>0.5</c1> <c2>2.0</c2> <c3>0.1</c3> <c4>1.0</c4>
    </lead_lag_filter>
    <second_order_filter name="test/q-second">
      <input>test/q-leadlag</input>
      <c1>0.01</c1> <c2>0.3</c2> <c3>400</c3> <c4>1</c4> <c5>20</c5> <c6>400</c6>
    </second_order_filter>
    <pure_gain name="test/elevator">
      <input>test/q-second</input>
      <gain>0.4</gain>
    </pure_gain>
  </channel>
  <channel name="yaw">
    <washout_filter name="test/r-washout">
      <input>velocities/r-rad_sec</input>
      <c1>0.25</c1>
    </washout_filter>
    <lag_filter name="test/r-lag">
      <input>test/r-washout</input>
      <c1>15</c1>
    </lag_filter>
    <pure_gain name="test/rudder">
      <input>test/r-lag</input>
      <gain>-1.5</gain>
    </pure_gain>
  </channel>
</system>
"#;

fn loop_model(dir: &Path) -> Aircraft {
    Aircraft::load(&boxwing_with(
        dir,
        LOOP_FILTERS,
        &[("pitch", "test/elevator"), ("yaw", "test/rudder")],
    ))
    .expect("loads")
}

/// Folding the states back: with ż = 0 solved for z (A' = A_rr − A_rz A_zz⁻¹ A_zr,
/// B' = B_r − A_rz A_zz⁻¹ B_z) the model with the filter states is the `off` model (every
/// filter at its DC gain): the state-space outputs of the lag, lead-lag, second-order and
/// washout filters have the transfer functions' DC gains, and the augmented Jacobian is
/// that of the same nonlinear model. Exact path: agreement to rounding (2e-12 of max|A|
/// is a few times what it achieves); the finite-difference path to its truncation error
/// (1e-6).
#[test]
fn residualised_filter_states_give_the_steady_state_model() {
    const EXACT_REL_TOL: f64 = 2e-12;
    const FD_REL_TOL: f64 = 1e-6;
    let dir = tempfile::tempdir().expect("tempdir");
    let ac = loop_model(dir.path());
    for (jac, tol) in [
        (JacobianMethod::Exact, EXACT_REL_TOL),
        (JacobianMethod::FiniteDifference, FD_REL_TOL),
    ] {
        let (_, on) = linearise_at(&ac, FcsDynamics::Auto, jac);
        let names: Vec<&str> = on.full.states[10..]
            .iter()
            .map(|s| s.name.as_str())
            .collect();
        assert_eq!(
            names,
            [
                "test/q-lag",
                "test/q-leadlag",
                "test/q-second[1]",
                "test/q-second[2]",
                "test/r-washout",
                "test/r-lag"
            ],
            "{jac:?}"
        );
        let (_, off) = linearise_at(&ac, FcsDynamics::Off, jac);
        let (n, nr) = (on.full.a.nrows(), 10);
        let a = &on.full.a;
        let b = &on.full.b;
        let azz = a.view((nr, nr), (n - nr, n - nr)).into_owned();
        let azz_inv = azz.try_inverse().expect("A_zz invertible");
        let arz = a.view((0, nr), (nr, n - nr)).into_owned();
        let fold = &arz * &azz_inv;
        let a_fold = a.view((0, 0), (nr, nr)) - &fold * a.view((nr, 0), (n - nr, nr));
        let b_fold = b.view((0, 0), (nr, b.ncols())) - &fold * b.view((nr, 0), (n - nr, b.ncols()));
        let scale = off.full.a.amax();
        let da = (&a_fold - &off.full.a).amax() / scale;
        let db = (&b_fold - &off.full.b).amax() / off.full.b.amax();
        eprintln!("{jac:?}: folded vs off: A {da:.2e}, B {db:.2e} (relative to max)");
        assert!(da < tol && db < tol, "{jac:?}: A {da}, B {db}");
        // the loops act through the filters: the states change the roots
        let r_on = eigenvalues(&on.full.a);
        let r_off = eigenvalues(&off.full.a);
        assert!(r_on.len() == r_off.len() + 6);
    }
}

/// The exact augmented Jacobian against the Richardson stencil's, column by column,
/// within 20 times the stencil's own error estimate plus 1e-9 of max|A| (the
/// rigid-body matrices' cross-check in tests/jacobian.rs uses the same form).
#[test]
fn exact_and_finite_difference_augmented_jacobians_agree() {
    const EST_FACTOR: f64 = 20.0;
    const FLOOR_REL: f64 = 1e-9;
    let dir = tempfile::tempdir().expect("tempdir");
    let ac = loop_model(dir.path());
    let (_, ex) = linearise_at(&ac, FcsDynamics::On, JacobianMethod::Exact);
    let (_, fd) = linearise_at(&ac, FcsDynamics::On, JacobianMethod::FiniteDifference);
    assert_eq!(ex.full.a.shape(), fd.full.a.shape());
    let scale = ex.full.a.amax();
    let mut worst: f64 = 0.0;
    for i in 0..ex.full.a.nrows() {
        for j in 0..ex.full.a.ncols() {
            let d = (ex.full.a[(i, j)] - fd.full.a[(i, j)]).abs();
            let allowed = EST_FACTOR * fd.full.a_error[(i, j)] + FLOOR_REL * scale;
            worst = worst.max(d / allowed);
            assert!(
                d <= allowed,
                "A[{}, {}]: exact {} fd {} (allowed {allowed})",
                ex.full.states[i].name,
                ex.full.states[j].name,
                ex.full.a[(i, j)],
                fd.full.a[(i, j)]
            );
        }
    }
    eprintln!("worst |exact − fd| / allowed: {worst:.2e}");
}

fn fq(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_fq"))
        .args(args)
        .current_dir(ROOT)
        .output()
        .expect("fq runs")
}

/// `doc` against the committed JSON Schema `schemas/NAME.schema.json`.
fn validate(name: &str, doc: &serde_json::Value) {
    let s: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{ROOT}/schemas/{name}.schema.json")).expect("schema"),
    )
    .expect("schema JSON");
    let v = jsonschema::validator_for(&s).expect("a valid JSON Schema");
    let errors: Vec<String> = v
        .iter_errors(doc)
        .map(|e| format!("{e} at {}", e.instance_path()))
        .collect();
    assert!(errors.is_empty(), "{name}: {errors:?}");
}

fn roots_of(v: &serde_json::Value) -> Vec<(String, [f64; 2])> {
    v.as_array()
        .expect("array")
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
}

/// `fq sas` on the box wing at its cruise grading the committed design
/// `tests/fixtures/sas/boxwing_cruise_gains.toml` (what `fq sas data/boxwing.xml --out`
/// designed with the default lags, kept so that these checks of the system file and the
/// closed loop do not follow the optimiser's last bits: its Nelder-Mead search can move
/// to another local optimum on a 1e-13 change of the trim; the design itself is checked
/// by `tests/sas.rs`), and the box wing loading its `sas_system.xml` (trim summers adding
/// `fq-sas/*-cmd-norm`): the design's `sas.json` and the augmented model's path.
fn sas_model(dir: &Path) -> (serde_json::Value, PathBuf) {
    let design = dir.join("design");
    let o = fq(&[
        "sas",
        "data/boxwing.xml",
        "--gains",
        "tests/fixtures/sas/boxwing_cruise_gains.toml",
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
    let system = std::fs::read_to_string(design.join("sas_system.xml")).expect("system");
    assert!(system.contains("<lag_filter") && system.contains("<washout_filter"));
    let model = dir.join("model");
    std::fs::create_dir(&model).expect("mkdir");
    let path = boxwing_with(
        &model,
        &system,
        &[
            ("pitch", "fq-sas/elevator-cmd-norm"),
            ("roll", "fq-sas/aileron-cmd-norm"),
            ("yaw", "fq-sas/rudder-cmd-norm"),
        ],
    );
    (doc, path)
}

/// The same augmented box wing in JSBSim 1.3.3: its closed-loop roots identified from a
/// time simulation by `scripts/sas_jsbsim_fcs_roots.py` (FGLinearization cannot carry
/// filter states; the script fits the one-step map of small-perturbation trajectories at
/// 1/1200 s with Euler integrators and the filters' Tustin states, and takes
/// log(eig)/dt), fixture `tests/fixtures/jsbsim/sas_fcs_roots.json`, against the roots of
/// fq's full augmented model without ψ (h kept: the density gradient is in JSBSim's
/// dynamics, and moves the phugoid's frequency by 16 % from the design's, which leaves h
/// out). Every root within 1 % (the issue's figure; achieved: spiral 5.3e-3, the others
/// at most 1.9e-3, the five 50 rad/s and three 19 rad/s lag roots at most 5.8e-4) except
/// the altitude root (|λ| < 2e-3 1/s: fq's −7.5e-4 against JSBSim's −8.4e-4, set by the
/// gravity and density gradients of JSBSim's round Earth; not compared).
#[test]
fn jsbsim_time_simulation_has_the_same_closed_loop_roots() {
    const ROOT_REL_TOL: f64 = 1e-2;
    const ALTITUDE_ROOT_BELOW: f64 = 2e-3;
    let fixture: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{ROOT}/tests/fixtures/jsbsim/sas_fcs_roots.json"))
            .expect("fixture"),
    )
    .expect("fixture JSON");
    let js: Vec<[f64; 2]> = fixture["roots"]
        .as_array()
        .expect("roots")
        .iter()
        .map(|r| {
            [
                r[0].as_f64().unwrap_or(f64::NAN),
                r[1].as_f64().unwrap_or(f64::NAN),
            ]
        })
        .collect();
    let dir = tempfile::tempdir().expect("tempdir");
    let (doc, path) = sas_model(dir.path());
    assert_eq!(
        fixture["gains"], doc["gains"],
        "the fixture is of this design"
    );
    let ac = Aircraft::load(&path).expect("loads");
    let (_, lin) = linearise_at(&ac, FcsDynamics::Auto, JacobianMethod::Exact);
    let keep: Vec<usize> = (0..lin.full.a.nrows())
        .filter(|&i| lin.full.states[i].name != "psi")
        .collect();
    let a = DMatrix::from_fn(keep.len(), keep.len(), |i, j| {
        lin.full.a[(keep[i], keep[j])]
    });
    let ours = eigenvalues(&a);
    assert_eq!(ours.len(), js.len());
    let mut worst: f64 = 0.0;
    for z in ours {
        let e = nearest_rel(&js, z);
        let skip = z[0].hypot(z[1]) < ALTITUDE_ROOT_BELOW;
        eprintln!(
            "fq {z:?}: JSBSim nearest rel {e:.2e}{}",
            if skip {
                " (altitude root, not compared)"
            } else {
                ""
            }
        );
        if !skip {
            worst = worst.max(e);
        }
    }
    eprintln!("worst relative root error against JSBSim {worst:.2e}");
    assert!(worst <= ROOT_REL_TOL, "{worst}");
}

/// The SAS design with its lags back in the nonlinear model (issue 18): `fq sas` on the box
/// wing at its cruise (12 880 m, Mach 0.76, the default lags: actuators 0.05 s, sensors
/// 0.02 s, washout 4 s) writes `sas_system.xml`; the box wing loading it (its trim summers
/// adding `fq-sas/*-cmd-norm`, as `tests/sas.rs` wires the static design), trimmed and
/// linearised by `fq linearise` with the filters as states (`auto`), has every closed-loop
/// root of the linear design: the eight aircraft roots (the same names) and the actuator,
/// sensor and washout roots. Tolerance 5e-9 of |λ| (achieved 1e-9 class, the
/// linearisation's own accuracy, as the static check; the issue asks for 1 %).
#[test]
fn the_sas_system_with_its_lags_reproduces_the_linear_design() {
    const ROOT_REL_TOL: f64 = 5e-9;
    let dir = tempfile::tempdir().expect("tempdir");
    let (doc, path) = sas_model(dir.path());
    let mut worst: f64 = 0.0;
    for jac in ["exact", "fd"] {
        let o = fq(&[
            "linearise",
            path.to_str().expect("path"),
            "--alt",
            "12880m",
            "--speed",
            "0.76M",
            "--jacobian",
            jac,
            "--json",
        ]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let lin: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
        validate("fq-linear-2", &lin);
        let got = roots_of(&lin["modes"]);
        let got_extra: Vec<[f64; 2]> = lin["mode_summary"]["fcs_roots"]
            .as_array()
            .expect("fcs_roots")
            .iter()
            .map(|r| {
                [
                    r["eigenvalue"][0].as_f64().unwrap_or(f64::NAN),
                    r["eigenvalue"][1].as_f64().unwrap_or(f64::NAN),
                ]
            })
            .collect();
        let want = roots_of(&doc["augmented_modes"]);
        let want_extra: Vec<[f64; 2]> = doc["extra_roots"]
            .as_array()
            .expect("extra_roots")
            .iter()
            .map(|r| {
                [
                    r["eigenvalue"][0].as_f64().unwrap_or(f64::NAN),
                    r["eigenvalue"][1].as_f64().unwrap_or(f64::NAN),
                ]
            })
            .collect();
        assert_eq!(got.len(), want.len(), "{jac}: aircraft roots");
        assert_eq!(
            got_extra.len(),
            want_extra.len(),
            "{jac}: lag and washout roots"
        );
        for (name, w) in &want {
            let (gname, g) = got
                .iter()
                .min_by(|a, b| {
                    let d = |x: &[f64; 2]| (x[0] - w[0]).hypot(x[1] - w[1]);
                    d(&a.1).total_cmp(&d(&b.1))
                })
                .expect("roots");
            let e = (g[0] - w[0]).hypot(g[1] - w[1]) / w[0].hypot(w[1]);
            eprintln!("{jac}: {name}: design {w:?}, fq nonlinear {gname} {g:?}, rel {e:.2e}");
            assert_eq!(name, gname, "the nearest root has another name");
            worst = worst.max(e);
        }
        for w in &want_extra {
            let e = nearest_rel(&got_extra, *w);
            eprintln!("{jac}: lag/washout root {w:?}: rel {e:.2e}");
            worst = worst.max(e);
        }
    }
    eprintln!("worst relative root error {worst:.2e}");
    assert!(worst <= ROOT_REL_TOL, "{worst}");
    // the assessment of the augmented aircraft carries the filter roots, and its report
    // validates; `off` folds the filters (the static gains' loop: another roll root)
    let o = fq(&[
        "assess",
        path.to_str().expect("path"),
        "--alt",
        "12880m",
        "--speed",
        "0.76M",
        "--class",
        "III",
        "--json",
    ]);
    assert!(
        o.status.code().is_some_and(|c| c <= 1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let rep: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    validate("fq-report-2", &rep);
    assert_eq!(
        rep["mode_summary"]["fcs_roots"].as_array().map(Vec::len),
        doc["extra_roots"].as_array().map(Vec::len)
    );
    let o = fq(&[
        "linearise",
        path.to_str().expect("path"),
        "--alt",
        "12880m",
        "--speed",
        "0.76M",
        "--fcs-dynamics",
        "off",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0));
    let off: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    validate("fq-linear-2", &off);
    assert!(off["mode_summary"].get("fcs_roots").is_none());
    assert_eq!(
        off["linear_models"]["full_body"]["states"]
            .as_array()
            .map(Vec::len),
        Some(10)
    );
}

/// The doublet responses of a model with filter states: the nonlinear simulation
/// integrates the filters (from their steady state at the trim) as the linear model
/// carries them, so the two agree at small amplitude as for a bare aircraft: within 2 %
/// of each output's peak at 1 % of full elevator or rudder (achieved 6.8e-3, the speed
/// response to the elevator; the second-order terms and the one-step α̇ lag, as in
/// tests/report_render.rs, which allows 5 %).
#[test]
fn doublet_responses_integrate_the_filter_states() {
    const REL_TOL: f64 = 0.02;
    use fq::report::response::{self, Envelope, Input};
    let dir = tempfile::tempdir().expect("tempdir");
    let ac = loop_model(dir.path());
    let ctx = Context::new(&ac).expect("context");
    let spec = TrimSpec::level(12_880.0, fq::units::SpeedSpec::Mach(0.76));
    let t = trim::trim(&ctx, spec).expect("trim runs");
    let lin = linearise::linearise(&ctx, &t, &linearise::Options::default()).expect("lin");
    let m = fq::modes::analyse(&lin, &t, ac.metrics.wingspan, ac.metrics.chord).expect("modes");
    assert_eq!(lin.full.states.len(), 16);
    for input in [Input::Elevator, Input::Rudder] {
        let (mut d, _) = response::default_doublet(input, &m);
        d.amplitude = 0.01;
        let resp = response::simulate(&ctx, &t, &lin.full, d, 8.0, 0.01, &Envelope::default())
            .expect("inputs and outputs exist");
        assert!(resp.nonlinear_stop.is_none(), "{:?}", resp.nonlinear_stop);
        for k in 0..4 {
            let peak = resp.linear.iter().map(|y| y[k].abs()).fold(0.0, f64::max);
            let diff = resp
                .linear
                .iter()
                .zip(&resp.nonlinear)
                .map(|(a, b)| (a[k] - b[k]).abs())
                .fold(0.0, f64::max);
            eprintln!(
                "{input:?} {:?}: peak {peak:.4e}, max |linear - nonlinear| {diff:.3e} ({:.2e} of peak)",
                resp.outputs[k],
                diff / peak
            );
            assert!(peak > 0.0);
            assert!(
                diff < REL_TOL * peak,
                "{:?}: {diff} vs {peak}",
                resp.outputs[k]
            );
        }
    }
}

/// The reference aircraft with autopilot filters: `on` makes them states (so they are
/// there), `auto` none (the autopilots are off: a switch cuts their outputs), and the
/// `auto` model is the `off` one bit for bit: what `tests/jsbsim_linear.rs` compares with
/// FGLinearization.
#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the JSBSim venv: scripts/setup_venv.sh or FQ_JSBSIM_ROOT"
)]
fn disengaged_autopilot_filters_of_shipped_aircraft_add_no_state() {
    let Some(root) = common::jsbsim_root_or_skip("disengaged_autopilot_filters") else {
        return;
    };
    for (name, vt) in [("c172x", 50.0), ("global5000", 130.0), ("c310", 60.0)] {
        let ac = Aircraft::load(&root.join(format!("aircraft/{name}/{name}.xml"))).expect(name);
        let mut ctx = Context::new(&ac).expect("context");
        let spec = TrimSpec::level(1500.0, fq::units::SpeedSpec::Tas(vt));
        let t = trim::trim(&ctx, spec).expect("trim runs");
        assert!(t.converged(), "{name}: {}", t.diagnostics());
        let mut lin = |f: FcsDynamics| {
            ctx.fcs = f;
            linearise::linearise(&ctx, &t, &linearise::Options::default()).expect("lin")
        };
        let on = lin(FcsDynamics::On);
        let auto = lin(FcsDynamics::Auto);
        let off = lin(FcsDynamics::Off);
        eprintln!(
            "{name}: on {:?}",
            on.full.states[10..]
                .iter()
                .map(|s| &s.name)
                .collect::<Vec<_>>()
        );
        assert!(on.full.states.len() > 10, "{name} has autopilot filters");
        assert_eq!(auto.full.states.len(), 10, "{name}");
        assert_eq!(auto.full.a, off.full.a, "{name}");
        assert_eq!(auto.full.b, off.full.b, "{name}");
    }
}
