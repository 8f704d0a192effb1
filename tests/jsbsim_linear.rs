//! fq's modes against JSBSim's FGLinearization on the shipped aircraft, at the trimmed
//! points recorded by `scripts/jsbsim_linear_fixtures.py` in
//! `tests/fixtures/jsbsim/linear/*.json` (eigenvalues of JSBSim's longitudinal block
//! Vt, Alpha, Theta, Q and lateral block Beta, Phi, P, R).
//!
//! JSBSim's roots are named here by the textbook rule (longitudinal pairs by frequency;
//! lateral pair = Dutch roll; lateral real roots by magnitude), independently of fq's
//! eigenvector-based naming, which must agree.
//!
//! Tolerances, relative to |λ|, a few times the worst achieved over the 127 roots compared
//! (28 points on 10 aircraft: the f16 gives none, its lateral roots are EXPLAINED; the f16's,
//! Concorde's and J3Cub's longitudinal blocks have real short-period or phugoid roots in
//! JSBSim, which this test does not compare yet):
//! Dutch roll and roll [`TOL_FAST`]; short period [`TOL_SHORT_PERIOD`] (the box wing's 1.3e-3:
//! FGLinearization evaluates α̇ one pass behind, so its lift-α̇ term drops out,
//! data/published/README.md); phugoid [`TOL_PHUGOID`] and spiral [`TOL_SPIRAL`], which are
//! more sensitive to JSBSim's fixed 1e-4 step and its round-earth gravity.
//!
//! Also here: the f16's roots from fq's block-by-block eigen-decomposition against faer's
//! decomposition of the whole matrix ([`EIGEN_BLOCKS_AGREE`]).
mod common;
use fq::trim::trim;
use fq::units::FT;

/// Dutch roll and roll: worst 2.4e-5 (c172x).
const TOL_FAST: f64 = 1e-4;
/// Short period: worst 1.26e-3 (box wing), else 4e-5.
const TOL_SHORT_PERIOD: f64 = 4e-3;
/// Phugoid: worst 4.2e-3 (T38), else 1.2e-3.
const TOL_PHUGOID: f64 = 1.2e-2;
/// Spiral: worst 1.2e-3 (c172x).
const TOL_SPIRAL: f64 = 4e-3;

/// Differences that are understood and are not fq's error, with the reason.
const EXPLAINED: &[(&str, &str, &str)] = &[
    (
        "c172x",
        "phugoid",
        "one element differs: ∂V̇/∂V (JSBSim −0.0595 and −0.164 1/s at 5000 ft 185 ft/s and \
         3000 ft 130 ft/s; fq −0.0515 and −0.0393), every other element of the Vt-Alpha-Theta-Q \
         block agrees to 1e-4. JSBSim perturbs Vt by 1e-4 ft/s and re-converges the propeller \
         to its GetSteadyState tolerance (1e-4 lbf of thrust) at each perturbation, so its \
         thrust-speed derivative is noise at the level of the difference (the same effect \
         data/boxwing/README.md found in the box wing's speed column); the phugoid damping \
         follows that element",
    ),
    (
        "f16",
        "dutch_roll roll spiral short_period short_period_real phugoid phugoid_real",
        "the f16's pitch, roll and yaw channels close load-factor and rate loops through <pid> \
         components (fcs/g-load-pid, fcs/roll-rate-pid, fcs/yaw-load-pid). fq evaluates the FCS as a static map \
         and bypasses PIDs (noted at load), so its roots are the open-loop airframe's; \
         FGLinearization steps the PIDs two or three frames per perturbation without \
         resetting them (jsbsim-notes §c, consequence 2), which is neither open- nor \
         closed-loop. A PID is a dynamic state, outside a static-FCS linearisation",
    ),
];

type C = (f64, f64);

fn roots(v: &serde_json::Value) -> Vec<C> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| (r["re"].as_f64().unwrap(), r["im"].as_f64().unwrap()))
        .collect()
}

fn rel(a: C, b: C) -> f64 {
    ((a.0 - b.0).hypot(a.1 - b.1)) / b.0.hypot(b.1)
}

/// Eigenvalues of JSBSim's A restricted to the rigid-body states (no Rpm, heading, position).
fn coupled_roots(p: &serde_json::Value) -> Vec<C> {
    let names: Vec<&str> = p["x_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    let keep: Vec<usize> = ["Vt", "Alpha", "Theta", "Q", "Beta", "Phi", "P", "R"]
        .iter()
        .map(|n| names.iter().position(|x| x == n).unwrap())
        .collect();
    let a = &p["A"];
    let m = nalgebra::DMatrix::from_fn(keep.len(), keep.len(), |i, j| {
        a[keep[i]][keep[j]].as_f64().unwrap()
    });
    fq::modes::eigen::eigen(&m).unwrap().values
}

#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the JSBSim venv: scripts/setup_venv.sh or FQ_JSBSIM_ROOT"
)]
fn modes_agree_with_fglinearization() {
    let Some(root) = common::jsbsim_root_or_skip("jsbsim_linear") else {
        return;
    };
    let mut failures = Vec::new();
    let mut compared = 0;
    for (name, fx, ac) in common::jsbsim_fixture_models(&root, "linear") {
        let ac = match ac {
            Ok(a) => a,
            Err(e) => {
                failures.push(format!("{name}: does not load: {e}"));
                continue;
            }
        };
        let ctx = common::jsbsim_context(&ac);
        for p in fx["points"].as_array().unwrap() {
            let c = &p["condition"];
            let mut spec = common::fixture_spec(c);
            // FGTrim tFull holds β at its IC value (0) and trims bank with v̇ (jsbsim-notes §d).
            spec.lateral = fq::trim::Lateral::Sideslip(0.0);
            let alt = spec.altitude;
            let t = trim(&ctx, spec).unwrap();
            if !t.converged() {
                failures.push(format!(
                    "{name} at {c}: fq did not trim:\n{}",
                    t.diagnostics()
                ));
                continue;
            }
            let lin = fq::linearise::linearise(&ctx, &t, &Default::default()).unwrap();
            let m = fq::modes::analyse(&lin, &t, ac.metrics.wingspan, ac.metrics.chord).unwrap();
            let mut lon = roots(&p["eig_longitudinal"]);
            let lat = roots(&p["eig_lateral"]);
            lon.retain(|r| r.1 >= 0.0);
            let mut lon_osc: Vec<C> = lon.iter().copied().filter(|r| r.1 > 0.0).collect();
            lon_osc.sort_by(|a, b| b.0.hypot(b.1).total_cmp(&a.0.hypot(a.1)));
            let dr: Vec<C> = lat.iter().copied().filter(|r| r.1 > 0.0).collect();
            let mut lat_real: Vec<C> = lat.iter().copied().filter(|r| r.1 == 0.0).collect();
            lat_real.sort_by(|a, b| b.0.abs().total_cmp(&a.0.abs()));
            let mut expect: Vec<(&str, C, f64)> = Vec::new();
            let mut lon_real: Vec<C> = lon.iter().copied().filter(|r| r.1 == 0.0).collect();
            lon_real.sort_by(|a, b| b.0.abs().total_cmp(&a.0.abs()));
            let mag = |r: &C| r.0.hypot(r.1);
            match (lon_osc.len(), lon_real.len()) {
                (2, _) => {
                    expect.push(("short_period", lon_osc[0], TOL_SHORT_PERIOD));
                    expect.push(("phugoid", lon_osc[1], TOL_PHUGOID));
                }
                // non-classical: one pair and two real roots; the pair is the phugoid when it
                // is the slower, else the short period, and the reals are the other mode split
                (1, 2) if mag(&lon_osc[0]) < mag(&lon_real[1]) => {
                    expect.push(("short_period_real", lon_real[0], TOL_SHORT_PERIOD));
                    expect.push(("short_period_real", lon_real[1], TOL_SHORT_PERIOD));
                    expect.push(("phugoid", lon_osc[0], TOL_PHUGOID));
                }
                (1, 2) => {
                    expect.push(("short_period", lon_osc[0], TOL_SHORT_PERIOD));
                    expect.push(("phugoid_real", lon_real[0], TOL_PHUGOID));
                    expect.push(("phugoid_real", lon_real[1], TOL_PHUGOID));
                }
                // both split: the two fast reals are the short period, the two slow the phugoid
                (0, 4) => {
                    expect.push(("short_period_real", lon_real[0], TOL_SHORT_PERIOD));
                    expect.push(("short_period_real", lon_real[1], TOL_SHORT_PERIOD));
                    expect.push(("phugoid_real", lon_real[2], TOL_PHUGOID));
                    expect.push(("phugoid_real", lon_real[3], TOL_PHUGOID));
                }
                (o, r) => failures.push(format!(
                    "{name} at {c}: JSBSim's longitudinal block has {o} pairs and {r} real roots: not named"
                )),
            }
            if dr.len() == 1 {
                expect.push(("dutch_roll", dr[0], TOL_FAST));
            }
            if lat_real.len() == 2 {
                expect.push(("roll", lat_real[0], TOL_FAST));
                expect.push(("spiral", lat_real[1], TOL_SPIRAL));
            }
            // The block roots name the modes; the value compared is JSBSim's root of its coupled
            // rigid-body matrix (Vt Alpha Theta Q Beta Phi P R) nearest to each block root, since
            // fq's modes come from its coupled matrix too. For symmetric jets the two coincide;
            // propeller torque and gyroscopic terms couple the axes of the c172x and J3Cub.
            let coupled = coupled_roots(p);
            for (mode, block_root, tol) in expect {
                let jr = coupled
                    .iter()
                    .copied()
                    .filter(|r| r.1 >= 0.0)
                    .min_by(|a, b| rel(*a, block_root).total_cmp(&rel(*b, block_root)))
                    .unwrap_or(block_root);
                if let Some((_, _, why)) = EXPLAINED
                    .iter()
                    .find(|(a, ms, _)| *a == name && ms.split(' ').any(|x| x == mode))
                {
                    println!("{name:<11} {mode:<13} not compared: {}", &why[..60]);
                    continue;
                }
                compared += 1;
                // a split mode has two roots under one name: the one nearest JSBSim's
                let Some(fm) = m.modes.iter().filter(|x| x.name == mode).min_by(|a, b| {
                    rel((a.eigenvalue[0], a.eigenvalue[1].abs()), jr)
                        .total_cmp(&rel((b.eigenvalue[0], b.eigenvalue[1].abs()), jr))
                }) else {
                    failures.push(format!(
                        "{name} at {c}: fq names no {mode} (JSBSim root {jr:?}); fq modes: {:?}",
                        m.modes
                            .iter()
                            .map(|x| (&x.name, x.eigenvalue))
                            .collect::<Vec<_>>()
                    ));
                    continue;
                };
                let fr = (fm.eigenvalue[0], fm.eigenvalue[1].abs());
                let e = rel(fr, jr);
                println!(
                    "{name:<11} {:>7.0} ft {:<14} {mode:<13} jsbsim {:>10.5} {:+9.5}i  fq {:>10.5} {:+9.5}i  rel {e:.2e}",
                    alt / FT,
                    format!("{}", c["speed"]).replace('"', ""),
                    jr.0,
                    jr.1,
                    fr.0,
                    fr.1
                );
                if e > tol {
                    failures.push(format!(
                        "{name} at {c}: {mode} fq {fr:?} vs JSBSim {jr:?} (rel {e:.3e} > {tol})"
                    ));
                }
            }
        }
    }
    println!("compared {compared} roots");
    assert!(compared >= 40, "too few roots compared ({compared})");
    assert!(
        failures.is_empty(),
        "{} disagreements:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The c310 (piston twin, constant-speed propellers) and the DHC6 (turboprop twin with a
/// torque limiter): fq's modes against JSBSim 1.3.3's rigid-body linear model with its
/// engines at steady state at every perturbed state (the airframe held while they settle:
/// scripts/jsbsim_held_linear_fixtures.py, tests/fixtures/jsbsim/held_linear/). The point is
/// fq's trim (committed beside the fixture, made by the command the fixture records), which
/// is an equilibrium of JSBSim too (residual accelerations ≤ 2.7e-4 ft/s² recorded).
/// FGLinearization is no reference for these two: its per-perturbation GetSteadyState does
/// not settle their propellers, and its trims are no equilibrium with steady engines.
/// Each of fq's roots is matched to the nearest of JSBSim's eight (u w q θ v p r φ; fq's ψ
/// and h roots are left out, as the fixture drops those states).
#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the JSBSim venv: scripts/setup_venv.sh or FQ_JSBSIM_ROOT"
)]
fn propeller_twins_modes_match_jsbsim_held() {
    let root = common::jsbsim_root_or_skip("propeller_twins_modes_match_jsbsim_held")
        .expect("JSBSim root");
    let mut failures = Vec::new();
    let mut n = 0;
    for f in common::fixtures_in("jsbsim/held_linear") {
        let doc: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&f).expect("read")).expect("json");
        let ac = doc["aircraft"].as_str().expect("aircraft");
        let model = root.join(doc["model_file"].as_str().expect("model_file"));
        for p in doc["points"].as_array().expect("points") {
            let made_by = p["point_made_by"].as_str().expect("command");
            let args: Vec<&str> = made_by
                .split_whitespace()
                .skip(3) // "fq trim <file>"
                .collect();
            let out = std::process::Command::new(env!("CARGO_BIN_EXE_fq"))
                .arg("linearise")
                .arg(&model)
                .args(&args)
                .output()
                .expect("fq runs");
            assert!(
                out.status.success(),
                "{made_by}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let lin: serde_json::Value =
                serde_json::from_slice(&out.stdout).expect("fq-linear json");
            let js: Vec<[f64; 2]> = p["eigenvalues"]
                .as_array()
                .expect("eigenvalues")
                .iter()
                .map(|z| [z[0].as_f64().expect("re"), z[1].as_f64().expect("im")])
                .collect();
            for m in lin["modes"].as_array().expect("modes") {
                let name = m["name"].as_str().expect("name");
                let l = [
                    m["eigenvalue"][0].as_f64().expect("re"),
                    m["eigenvalue"][1].as_f64().expect("im").abs(),
                ];
                let (d, near) = js
                    .iter()
                    .map(|z| {
                        let d = ((l[0] - z[0]).powi(2) + (l[1] - z[1].abs()).powi(2)).sqrt();
                        (d / (z[0] * z[0] + z[1] * z[1]).sqrt(), *z)
                    })
                    .min_by(|a, b| a.0.total_cmp(&b.0))
                    .expect("roots");
                let tol = if p["point"] == "c310-0" {
                    HELD_TOL_C310_0
                } else {
                    HELD_TOL
                };
                println!(
                    "{ac:<5} {:<8} {name:<18} fq {:>10.5} {:+.5}i  JSBSim {:>10.5} {:+.5}i  rel {d:.2e}",
                    p["point"].as_str().unwrap_or("?"),
                    l[0],
                    l[1],
                    near[0],
                    near[1].abs()
                );
                n += 1;
                if d > tol {
                    failures.push(format!("{made_by}: {name} rel {d:.3e} > {tol}"));
                }
            }
        }
    }
    assert!(n >= 30, "only {n} roots compared");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every root at five of the six points, relative to JSBSim's: measured worst 1.4e-4 (the
/// spiral and the c310's fast real root), most ≤ 2e-5.
const HELD_TOL: f64 = 5e-4;
/// The c310 at 5000 ft, 200 ft/s: phugoid 1.9e-3 and the slow real short-period root 1.8e-3.
/// There JSBSim's own reference is less sure: its engines settle in 35-57 s instead of 7 s,
/// and its phugoid moves by 6e-4 relative between the step h and h/2 (the fixture's
/// `eigenvalues_half_step`), against 1e-5 at the other points.
const HELD_TOL_C310_0: f64 = 5e-3;

/// The f16's rigid-body roots from the block-by-block eigen-decomposition
/// (`fq::modes::eigen::eigen`: at its symmetric trim the roll rate drives u̇, ẇ and q̇
/// through the flaperons' mean slopes, and no longitudinal state drives a lateral one)
/// against faer's decomposition of the whole 8 × 8 matrix, as fq took it before the
/// blocks (README "Speed"): both are rounding of the same roots. Measured worst 4.1e-13
/// relative to |λ| (the phugoid), at 20 000 ft, Mach 0.7.
const EIGEN_BLOCKS_AGREE: f64 = 2e-12;

#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the jsbsim venv: scripts/setup_venv.sh, then touch build.rs"
)]
fn the_f16_roots_by_blocks_are_the_whole_matrix_roots() {
    let Some(root) = common::jsbsim_root_or_skip("jsbsim_linear") else {
        return;
    };
    let ac = fq::model::Aircraft::load(&root.join("aircraft/f16/f16.xml")).unwrap();
    let ctx = fq::eom::Context::new(&ac).unwrap();
    let spec = fq::trim::TrimSpec::level(20_000.0 * FT, fq::units::SpeedSpec::Mach(0.7));
    let t = trim(&ctx, spec).unwrap();
    assert!(t.converged(), "{}", t.diagnostics());
    let lin = fq::linearise::linearise(&ctx, &t, &Default::default()).unwrap();
    // u v w p q r φ θ, the states the modes are named from
    let a = nalgebra::DMatrix::from_fn(8, 8, |i, j| lin.full.a[(i, j)]);
    let blocks = fq::modes::eigen::eigen(&a).unwrap();
    let whole = faer::Mat::<f64>::from_fn(8, 8, |i, j| a[(i, j)])
        .eigenvalues()
        .unwrap();
    assert_eq!(blocks.values.len(), whole.len());
    let mut worst: f64 = 0.0;
    for &(re, im) in &blocks.values {
        let nearest = whole
            .iter()
            .map(|w| (w.re - re).hypot(w.im - im))
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(nearest / re.hypot(im));
    }
    println!("f16: roots by blocks and whole within {worst:.1e} of |λ|");
    assert!(worst < EIGEN_BLOCKS_AGREE, "{worst:e}");
    // the longitudinal roots' vectors are exactly zero on β, p, r and φ: the blocks were
    // taken apart (the whole decomposition leaves 1e-15 there)
    let longitudinal = blocks
        .vectors
        .iter()
        .filter(|v| [1, 3, 5, 6].iter().all(|&i| v[i] == (0.0, 0.0)))
        .count();
    assert_eq!(longitudinal, 4, "the f16's A did not split into its blocks");
}
