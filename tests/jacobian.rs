//! The exact Jacobian (dual numbers, `--jacobian exact`) against the Richardson finite
//! differences (`--jacobian fd`) on every cross-checked aircraft and point: the box wing's
//! cruise, take-off and landing points (tests/boxwing.rs) and every point of the JSBSim
//! linearisation fixtures (tests/fixtures/jsbsim/linear/*.json, tests/jsbsim_linear.rs).
//!
//! Each element of A, B and E must agree within the finite differences' own error estimate
//! (`fd::richardson`: the truncation term |J_h − J_2h| plus the non-smoothness term) plus
//! a rounding floor [`ROUNDING_FLOOR`] of max|A| (max|B| for B): the differences of f at a
//! step h carry about 1e-16·|f|/h of rounding, which the estimate does not include (the
//! same floor as tests/linearise_numerics.rs).
mod common;
use fq::eom::{Context, JacobianMethod};
use fq::linearise::{Linearisation, linearise};
use fq::model::Aircraft;
use fq::trim::{TrimPoint, TrimSpec, trim};
use fq::units::SpeedSpec;
use nalgebra::DMatrix;

/// Rounding floor, relative to the largest element: see the module doc. The worst
/// achieved excess over the error estimate is printed by each test.
const ROUNDING_FLOOR: f64 = 1e-9;

/// Compare one matrix; returns the worst |Δ|/(estimate + floor) seen.
fn agree(
    name: &str,
    what: &str,
    exact: &DMatrix<f64>,
    fd: &DMatrix<f64>,
    err: &DMatrix<f64>,
) -> f64 {
    let floor = ROUNDING_FLOOR * fd.amax().max(1e-300);
    let mut worst: f64 = 0.0;
    let mut at = (0, 0);
    for i in 0..fd.nrows() {
        for j in 0..fd.ncols() {
            let d = (exact[(i, j)] - fd[(i, j)]).abs();
            let allowed = err[(i, j)] + floor;
            assert!(
                d <= allowed,
                "{name}: {what}[{i},{j}] exact {:e} vs finite differences {:e} (error estimate {:e})",
                exact[(i, j)],
                fd[(i, j)],
                err[(i, j)]
            );
            if d / allowed > worst {
                worst = d / allowed;
                at = (i, j);
            }
        }
    }
    if worst > 0.5 {
        println!(
            "  {what}[{},{}]: exact {:e}, finite differences {:e}, estimate {:e}",
            at.0, at.1, exact[at], fd[at], err[at]
        );
    }
    worst
}

fn both(mut ctx: Context, t: &TrimPoint) -> (Linearisation, Linearisation) {
    ctx.jacobian = JacobianMethod::Exact;
    let ex = linearise(&ctx, t, &Default::default()).unwrap();
    ctx.jacobian = JacobianMethod::FiniteDifference;
    let fd = linearise(&ctx, t, &Default::default()).unwrap();
    (ex, fd)
}

fn check(name: &str, ex: &Linearisation, fd: &Linearisation) -> f64 {
    // the exact path was taken: one dual evaluation, plus the stencil's four evaluations
    // (and f0) only for the columns through a kink at the point, not the 77 of the stencil
    assert!(
        ex.evaluations < fd.evaluations,
        "{name}: the exact Jacobian fell back to finite differences ({} evaluations)",
        ex.evaluations
    );
    // A, B before E⁻¹ are not kept: compare A, B of the explicit form with the estimate
    // carried through E⁻¹ (linearise does so for a_error, b_error), and E itself (its
    // α̇, β̇ columns are taken at a fixed step; their error is not estimated, so E gets
    // the rounding floor of its largest element, 1)
    let no_estimate = DMatrix::zeros(fd.e.nrows(), fd.e.ncols());
    let we = agree(name, "E", &ex.e, &fd.e, &no_estimate);
    let wa = agree(name, "A", &ex.full.a, &fd.full.a, &fd.full.a_error);
    let wb = agree(name, "B", &ex.full.b, &fd.full.b, &fd.full.b_error);
    let mut dmax: f64 = 0.0;
    for (x, y) in ex.full.a.iter().zip(fd.full.a.iter()) {
        dmax = dmax.max((x - y).abs());
    }
    println!(
        "{name}: max|ΔA| = {:.2e} of max|A| = {:.2e}; worst |Δ|/(estimate+floor): A {wa:.2}, B {wb:.2}, E {we:.2}; evaluations {}",
        dmax / fd.full.a.amax(),
        fd.full.a.amax(),
        ex.evaluations
    );
    wa.max(wb)
}

/// The box wing's cruise and the take-off and landing points of tests/boxwing.rs
/// (data/boxwing/reference.json), labelled.
fn boxwing_points() -> Vec<(String, TrimSpec)> {
    let mut specs = vec![(
        "cruise".to_string(),
        TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76)),
    )];
    let reference = common::fixture_repo("data/boxwing/reference.json");
    for p in reference["jsbsim"]["take_off_landing"].as_array().unwrap() {
        let mut spec = TrimSpec::level(
            p["h_m"].as_f64().unwrap(),
            SpeedSpec::Tas(p["vt_ms"].as_f64().unwrap()),
        );
        spec.controls.flaps = p["flaps_deg"].as_f64().unwrap() / 40.0;
        spec.controls.gear = p["gear"].as_f64().unwrap();
        specs.push((p["name"].as_str().unwrap().to_string(), spec));
    }
    specs
}

/// Every point of the JSBSim linearisation fixtures, trimmed as tests/jsbsim_linear.rs
/// does (JSBSim's gravity, sideslip held at 0), that converges: `f(label, aircraft,
/// trim, whether it is the f16's [`SWITCH_POINT`])`.
fn for_each_fixture_trim(
    root: &std::path::Path,
    mut f: impl FnMut(&str, &Aircraft, &TrimPoint, bool),
) {
    for (name, fx, ac) in common::jsbsim_fixture_models(root, "linear") {
        let Ok(ac) = ac else { continue };
        for p in fx["points"].as_array().unwrap() {
            let mut spec = common::fixture_spec(&p["condition"]);
            spec.lateral = fq::trim::Lateral::Sideslip(0.0);
            let ctx = common::jsbsim_context(&ac);
            let t = trim(&ctx, spec).unwrap();
            if !t.converged() {
                continue;
            }
            let on_switch = name == SWITCH_POINT.0
                && p["condition"]["speed"]["mach"].as_f64() == Some(SWITCH_POINT.1);
            f(&format!("{name} at {}", p["condition"]), &ac, &t, on_switch);
        }
    }
}

#[test]
fn exact_jacobian_matches_finite_differences_on_the_box_wing() {
    let ac = Aircraft::load(&common::repo("data/boxwing.xml")).unwrap();
    let specs = boxwing_points();
    for (label, spec) in specs {
        let ctx = Context::new(&ac).unwrap();
        let t = trim(&ctx, spec).unwrap();
        assert!(t.converged(), "{label}: {}", t.diagnostics());
        let (ex, fd) = both(Context::new(&ac).unwrap(), &t);
        check(&format!("boxwing {label}"), &ex, &fd);
    }
}

#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the jsbsim venv: scripts/setup_venv.sh, then touch build.rs"
)]
fn exact_jacobian_matches_finite_differences_on_the_jsbsim_aircraft() {
    let Some(root) = common::jsbsim_root_or_skip("jacobian") else {
        return;
    };
    let mut points = 0;
    for_each_fixture_trim(&root, |name, ac, t, on_switch| {
        if on_switch {
            return;
        }
        let (ex, fd) = both(common::jsbsim_context(ac), t);
        check(name, &ex, &fd);
        points += 1;
    });
    assert!(points > 0);
    println!("{points} points compared");
}

/// The trim's exact Jacobian gives the same trim as its central differences, to the
/// trim's convergence: both stop with every scaled residual below 1e-10, so the states and
/// controls agree to that times the Jacobian's condition number. [`TRIM_AGREEMENT`] is a
/// few times the worst achieved (printed) over the box wing's cruise and two c172x points.
#[test]
fn exact_and_finite_difference_trims_agree() {
    /// Worst achieved 1.9e-9 (relative: c172x's throttle at 5000 ft, 185 ft/s, where the
    /// trim Jacobian's condition number is 286 and the residuals stop below 1e-10).
    const TRIM_AGREEMENT: f64 = 1e-8;
    let mut cases = vec![(
        Aircraft::load(&common::repo("data/boxwing.xml")).unwrap(),
        TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76)),
    )];
    if let Some(root) = common::jsbsim_root() {
        let c172 = root.join("aircraft/c172x/c172x.xml");
        for (alt_ft, v_fps) in [(5000.0, 185.0), (3000.0, 130.0)] {
            cases.push((
                Aircraft::load(&c172).unwrap(),
                TrimSpec::level(
                    alt_ft * fq::units::FT,
                    SpeedSpec::Tas(v_fps * fq::units::FT),
                ),
            ));
        }
    }
    let mut worst: f64 = 0.0;
    for (ac, spec) in cases {
        let mut ctx = Context::new(&ac).unwrap();
        let te = trim(&ctx, spec.clone()).unwrap();
        ctx.jacobian = JacobianMethod::FiniteDifference;
        let tf = trim(&ctx, spec).unwrap();
        assert!(te.converged() && tf.converged());
        let pairs = te.state.iter().zip(tf.state.iter()).chain(
            [(&te.controls.elevator, &tf.controls.elevator)]
                .into_iter()
                .chain(te.controls.throttle.iter().zip(tf.controls.throttle.iter())),
        );
        for (a, b) in pairs {
            let d = (a - b).abs() / (1.0 + b.abs());
            assert!(d <= TRIM_AGREEMENT, "{}: {a} vs {b}", ac.name);
            worst = worst.max(d);
        }
    }
    println!("trims: worst relative difference exact vs fd {worst:.2e}");
}

/// The f16 trims at exactly Mach 0.9, on its FCS switches `velocities/mach gt 0.9`
/// (leading- and trailing-edge flap schedules). Mach rises with the square of a sideslip
/// velocity, so every point of the finite-difference stencil in v (and p, r) flips the
/// switches while the trim point itself does not; the flaps change ∂Y/∂v but not Y at
/// β = 0, so the stencil's error estimate does not see the flip, and its ∂v̇/∂v is the
/// other configuration's (−0.2139435 against −0.2139452 1/s). The exact Jacobian is the
/// trim configuration's: the limit of the finite differences of the points just
/// below ([`exact_jacobian_is_continuous_across_the_f16_switch`]).
const SWITCH_POINT: (&str, f64) = ("f16", 0.9);

/// On the f16's switch (see [`SWITCH_POINT`]) the exact Jacobian agrees with the finite
/// differences at the point in every column but those of v, p and r (whose stencils flip
/// the switch: Mach moves with their square), and in those columns with the limit from
/// below: the finite differences at Mach 0.9 − Δ and 0.9 − 2Δ extrapolated to 0.9, to
/// within one step's change plus their error estimate and the rounding floor. Δ = 1e-4
/// keeps those stencils' points (u ± 2·1e-5·V moves Mach by 1.8e-5) on one side.
#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the jsbsim venv: scripts/setup_venv.sh, then touch build.rs"
)]
fn exact_jacobian_is_continuous_across_the_f16_switch() {
    const DELTA_MACH: f64 = 1e-4;
    // FULL-state columns of v, p and r
    const FLIPPED: [usize; 3] = [1, 3, 5];
    let Some(root) = common::jsbsim_root_or_skip("jacobian") else {
        return;
    };
    let ac = Aircraft::load(&root.join("aircraft/f16/f16.xml")).unwrap();
    let lin = |m: f64| {
        let mut spec = TrimSpec::level(30_000.0 * fq::units::FT, SpeedSpec::Mach(m));
        spec.lateral = fq::trim::Lateral::Sideslip(0.0);
        let t = trim(&common::jsbsim_context(&ac), spec).unwrap();
        assert!(t.converged());
        both(common::jsbsim_context(&ac), &t)
    };
    let (b1, b1_fd) = lin(SWITCH_POINT.1 - DELTA_MACH);
    let (_, b2_fd) = lin(SWITCH_POINT.1 - 2.0 * DELTA_MACH);
    let (on, on_fd) = lin(SWITCH_POINT.1);
    check("f16 below the switch", &b1, &b1_fd);
    let floor = ROUNDING_FLOOR * on.full.a.amax();
    let mut worst: f64 = 0.0;
    for i in 0..on.full.a.nrows() {
        for j in 0..on.full.a.ncols() {
            let x = on.full.a[(i, j)];
            let (reference, allowed) = if FLIPPED.contains(&j) {
                let (l1, l2) = (b1_fd.full.a[(i, j)], b2_fd.full.a[(i, j)]);
                (
                    2.0 * l1 - l2,
                    (l1 - l2).abs() + b1_fd.full.a_error[(i, j)] + floor,
                )
            } else {
                (on_fd.full.a[(i, j)], on_fd.full.a_error[(i, j)] + floor)
            };
            let d = (x - reference).abs();
            assert!(
                d <= allowed,
                "A[{i},{j}] on the switch {x:e}, reference {reference:e} (allowed {allowed:e})"
            );
            worst = worst.max(d / allowed);
        }
    }
    println!("f16 on the switch: worst |Δ|/allowed {worst:.2}");
}

/// The static checks' slopes from the trim's exact Jacobian (`stability::static_stability`:
/// dCm/dCL, Cnβ, Clβ; and the linearisation's n/α) against central differences: the
/// slopes at steps [`STATIC_STEP`] and half of it, Richardson-extrapolated (the h²
/// truncation term removed), for the slopes the Jacobian gives exactly. Cnβ and Clβ
/// where a key that kinks at the point moves along β (symmetric flight on most models)
/// come from the linearisation's one-sided derivatives (`sideslip_aero_slopes`): against
/// the differences at h, h/2 and h/4 with the h and h² terms removed (through the kink
/// the 737's, for one, carry an h term). Measured worst: 2.0e-12 relative to the slope
/// over 57 exact slopes and 3.1e-12 over 58 one-sided ones, at the box wing's six points
/// and the JSBSim fixtures' points, against up to 3.5e-9 (exact) and 4.1e-5 (one-sided:
/// the J3Cub's Clβ) for the difference at [`STATIC_STEP`] alone, what the static checks
/// reported before; [`STATIC_AGREEMENT`] is three times the worst. n/α against the
/// `--jacobian fd` central difference at 1e-5 rad (no extrapolation): measured worst
/// 5.2e-12; [`N_ALPHA_AGREEMENT`] five times that.
/// Neither n/α nor the one-sided slopes at the f16's [`SWITCH_POINT`]: there the difference is wrong, −12.1 g/rad against
/// the exact +18.26. Its trim sits at Mach 0.90000000000000002, and the stencil's point at
/// α + 1e-5 at the same airspeed rounds to Mach 0.90000000000000013, past the FCS's
/// `mach gt 0.9` flap switch, so the lift jumps between the stencil's two points (the
/// exact slope is the trim configuration's; before the exact n/α, `fq assess` reported
/// the wrong one there).
const STATIC_STEP: f64 = 1e-4;
const STATIC_AGREEMENT: f64 = 1e-11;
const N_ALPHA_AGREEMENT: f64 = 2.5e-11;

/// Returns the worst relative disagreement of (the statics, n/α), and how many slopes
/// were compared exact and one-sided.
fn static_slopes_agree(
    name: &str,
    ctx: Context,
    t: &TrimPoint,
    on_switch: bool,
) -> (f64, f64, usize, usize) {
    use fq::stability::{static_stability, static_stability_fd};
    let ctx = &ctx;
    let exact = t.exact_wind_slopes(ctx);
    let (lx, lf) = both(ctx.clone(), t);
    let ex = static_stability(ctx, t, Some(&lx));
    // Cnβ and Clβ through a kink at β = 0: the linearisation's one-sided derivatives
    let sided = exact.1.is_none() && lx.sideslip_aero_slopes.is_some();
    let d1 = static_stability_fd(ctx, t, STATIC_STEP);
    let d2 = static_stability_fd(ctx, t, STATIC_STEP / 2.0);
    let d4 = static_stability_fd(ctx, t, STATIC_STEP / 4.0);
    let value = |s: &fq::stability::StaticStability, id: &str| {
        s.checks.iter().find(|c| c.id == id).unwrap().value
    };
    let mut worst: f64 = 0.0;
    let (mut exact_n, mut sided_n) = (0, 0);
    for (id, on) in [
        ("dcm_dcl", exact.0.is_some()),
        ("cn_beta", exact.1.is_some() || sided),
        ("cl_beta", exact.1.is_some() || sided),
    ] {
        let (e, a, b) = (value(&ex, id), value(&d1, id), value(&d2, id));
        if !on {
            // differenced: the same stencil as static_stability_fd at the default step
            assert_eq!(e.to_bits(), a.to_bits(), "{name} {id}");
            continue;
        }
        let one_sided = id != "dcm_dcl" && sided;
        if one_sided && on_switch {
            // the stencil's points at β ± h round to Mach 0.90000000000000013 (their
            // velocity components recomposed), past the flap switch, as n/α's do
            println!("{name} {id}: one-sided {e}, differenced {a} (the switch point)");
            continue;
        }
        // through the kink central differences may carry an h term besides h² (an odd
        // function such as β·|β|: the 737's side force from its drag table's |β|, turned
        // from wind to body axes): both removed from the steps h, h/2 and h/4; a smooth
        // slope has the h² term alone
        let r = if one_sided {
            (8.0 * value(&d4, id) - 6.0 * b + a) / 3.0
        } else {
            (4.0 * b - a) / 3.0
        };
        let rel = (e - r).abs() / r.abs();
        let how = if one_sided { "one-sided" } else { "exact" };
        println!(
            "{name} {id}: {how} {e:.12e}, extrapolated {r:.12e} ({rel:.1e}); at h alone {:.1e}",
            (a - r).abs() / r.abs()
        );
        assert!(
            rel <= STATIC_AGREEMENT,
            "{name} {id}: {e} against {r} ({rel:.2e})"
        );
        worst = worst.max(rel);
        if one_sided {
            sided_n += 1;
        } else {
            exact_n += 1;
        }
    }
    let (nx, nf) = (lx.n_alpha_g_per_rad, lf.n_alpha_g_per_rad);
    if on_switch {
        println!("{name} n/alpha: exact {nx}, differenced {nf} (the switch point)");
        return (worst, 0.0, exact_n, sided_n);
    }
    let rel_n = (nx - nf).abs() / nf.abs();
    assert!(
        rel_n <= N_ALPHA_AGREEMENT,
        "{name} n/alpha: {nx} against {nf} ({rel_n:.2e})"
    );
    (worst, rel_n, exact_n, sided_n)
}

#[test]
fn exact_static_slopes_match_extrapolated_differences() {
    let ac = Aircraft::load(&common::repo("data/boxwing.xml")).unwrap();
    let (mut worst, mut worst_n, mut exact, mut sided) = (0.0f64, 0.0f64, 0, 0);
    let mut tally = |(w, n, k, s): (f64, f64, usize, usize)| {
        worst = worst.max(w);
        worst_n = worst_n.max(n);
        exact += k;
        sided += s;
    };
    for (label, spec) in boxwing_points() {
        let ctx = Context::new(&ac).unwrap();
        let t = trim(&ctx, spec).unwrap();
        assert!(t.converged(), "{label}: {}", t.diagnostics());
        tally(static_slopes_agree(
            &format!("boxwing {label}"),
            ctx,
            &t,
            false,
        ));
    }
    let root = common::jsbsim_root();
    if root.is_none() {
        println!(
            "JSBSim fixtures not compared: no jsbsim venv (the box wing's points only, no one-sided slopes)"
        );
    }
    let fixtures = root.is_some();
    if let Some(root) = root {
        for_each_fixture_trim(&root, |name, ac, t, on_switch| {
            tally(static_slopes_agree(
                name,
                common::jsbsim_context(ac),
                t,
                on_switch,
            ));
        });
    }
    println!(
        "{exact} exact and {sided} one-sided slopes compared; worst {worst:.2e}, n/alpha worst {worst_n:.2e}"
    );
    assert!(exact > 0);
    // the symmetric fixtures' Cnβ and Clβ must come from the one-sided derivatives: were
    // they differenced again, the bit-for-bit branch above would pass them unnoticed
    if fixtures {
        assert!(sided > 0, "no one-sided Cnβ/Clβ on the JSBSim fixtures");
    }
}
