//! Numerics of the linearisation and eigen-analysis (issue 4): the step-halving check of
//! the error estimate, eigenpair residuals, the implicit α̇ form, the discrete form and the
//! gust columns. Models: the box wing (data/boxwing.xml) and, with the JSBSim package, the 737.
mod common;
use fq::eom::Context;
use fq::linearise::{Options, linearise};
use fq::model::Aircraft;
use fq::trim::{TrimSpec, trim};
use fq::units::{FT, SpeedSpec};

/// Eigenpairs from a backward-stable QR algorithm have ‖Av − λv‖/‖A‖ of the order of the
/// machine epsilon times n (Golub & Van Loan, 4th ed., sec. 7.5.6).
const EIGEN_RESIDUAL: f64 = 1e-12;

fn cases() -> Vec<(String, Aircraft, TrimSpec)> {
    let mut v = vec![(
        "boxwing".to_string(),
        Aircraft::load(&common::repo("data/boxwing.xml")).unwrap(),
        TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76)),
    )];
    if let Some(root) = common::jsbsim_root() {
        v.push((
            "737".into(),
            Aircraft::load(&root.join("aircraft/737/737.xml")).unwrap(),
            TrimSpec::level(30_000.0 * FT, SpeedSpec::Mach(0.78)),
        ));
    }
    v
}

#[test]
fn halving_the_steps_stays_within_the_error_estimate() {
    for (name, ac, spec) in cases() {
        let ctx = Context::new(&ac).unwrap();
        let t = trim(&ctx, spec).unwrap();
        let l1 = linearise(&ctx, &t, &Options::default()).unwrap();
        let l2 = linearise(
            &ctx,
            &t,
            &Options {
                step_scale: 0.5,
                ..Options::default()
            },
        )
        .unwrap();
        let (a1, a2, err) = (&l1.full.a, &l2.full.a, &l1.full.a_error);
        let scale = a1.amax();
        let mut worst: f64 = 0.0;
        for i in 0..a1.nrows() {
            for j in 0..a1.ncols() {
                let d = (a1[(i, j)] - a2[(i, j)]).abs();
                // round-off floor: the differences of f at a step h carry ~1e-16·|f|/h
                let floor = 1e-9 * scale;
                assert!(
                    d <= err[(i, j)] + floor,
                    "{name}: A[{i},{j}] changed by {d:e} on halving the steps; estimate {:e}",
                    err[(i, j)]
                );
                worst = worst.max(d / scale);
            }
        }
        println!(
            "{name}: largest change of A on halving the steps {worst:.2e} of max|A|; reported max relative error {:.2e}",
            l1.max_relative_error
        );
    }
}

#[test]
fn eigenpairs_satisfy_a_v_equals_lambda_v() {
    for (name, ac, spec) in cases() {
        let ctx = Context::new(&ac).unwrap();
        let t = trim(&ctx, spec).unwrap();
        let l = linearise(&ctx, &t, &Options::default()).unwrap();
        let m = fq::modes::analyse(&l, &t, ac.metrics.wingspan, ac.metrics.chord).unwrap();
        println!("{name}: max ‖Av − λv‖/‖A‖ = {:.2e}", m.max_eigen_residual);
        assert!(m.max_eigen_residual < EIGEN_RESIDUAL);
        // and on the full 10-state matrix too (heading and altitude included)
        let e = fq::modes::eigen::eigen(&l.full.a).unwrap();
        let r = fq::modes::eigen::residuals(&l.full.a, &e)
            .into_iter()
            .fold(0.0, f64::max);
        assert!(r < EIGEN_RESIDUAL, "{name}: full-matrix residual {r:e}");
    }
}

/// The box wing's Cmα̇ = −52.4 and CLα̇ = 6.75 (seed 004, eqs. 14–19) are large: dropping the
/// implicit form loses the short period the paper computed by hand (−0.432 ± 1.29i).
#[test]
fn dropping_the_implicit_alpha_dot_form_changes_the_short_period() {
    let ac = Aircraft::load(&common::repo("data/boxwing.xml")).unwrap();
    let ctx = Context::new(&ac).unwrap();
    let t = trim(&ctx, TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76))).unwrap();
    let sp = |implicit: bool| {
        let l = linearise(
            &ctx,
            &t,
            &Options {
                implicit,
                ..Options::default()
            },
        )
        .unwrap();
        let m = fq::modes::analyse(&l, &t, ac.metrics.wingspan, ac.metrics.chord).unwrap();
        m.get(fq::modes::ModeName::ShortPeriod).unwrap().eigenvalue
    };
    let with = sp(true);
    let without = sp(false);
    println!("short period with the implicit form {with:?}, without {without:?}");
    let paper = [-0.432, 1.29];
    let d = |a: [f64; 2]| (a[0] - paper[0]).hypot(a[1] - paper[1]) / paper[0].hypot(paper[1]);
    assert!(d(with) < 1e-3, "with the implicit form: {with:?}");
    // Without it the short-period damping σ moves by more than 5 % (a Level boundary can be
    // crossed by that: Table IV's 0.30 against the box wing's 0.318).
    assert!(
        (without[0] - paper[0]).abs() > 0.05 * paper[0].abs(),
        "dropping it should move the damping by more than 5 %: {without:?}"
    );
}

#[test]
fn discrete_form_has_the_exponential_eigenvalues() {
    let ac = Aircraft::load(&common::repo("data/boxwing.xml")).unwrap();
    let ctx = Context::new(&ac).unwrap();
    let t = trim(&ctx, TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76))).unwrap();
    let l = linearise(&ctx, &t, &Options::default()).unwrap();
    let dt = 0.05;
    let d = l.longitudinal.discretise(dt);
    let ec = fq::modes::eigen::eigen(&l.longitudinal.a).unwrap();
    let ed = fq::modes::eigen::eigen(&d.a).unwrap();
    // z = exp(λ dt) (zero-order hold; Franklin, Powell & Workman, Digital Control, eq. 4.58)
    for &(re, im) in &ec.values {
        let (zr, zi) = (
            (re * dt).exp() * (im * dt).cos(),
            (re * dt).exp() * (im * dt).sin(),
        );
        let best = ed
            .values
            .iter()
            .map(|&(a, b)| (a - zr).hypot(b - zi))
            .fold(f64::INFINITY, f64::min);
        assert!(
            best < 1e-10,
            "no discrete eigenvalue near exp({re}+{im}i · dt)"
        );
    }
}

/// A gust w_g changes the air-relative velocity only: at a wings-level trim with zero body
/// rates, ∂ẋ/∂w_g = −∂ẋ/∂w in the force and moment rows (the kinematic terms of those rows,
/// q·u and p·v, do not involve w).
#[test]
fn gust_columns_mirror_the_velocity_columns() {
    let ac = Aircraft::load(&common::repo("data/boxwing.xml")).unwrap();
    let ctx = Context::new(&ac).unwrap();
    let t = trim(&ctx, TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76))).unwrap();
    let l = linearise(&ctx, &t, &Options::default()).unwrap();
    let f = &l.full;
    let wg = f.inputs.iter().position(|s| s.name == "w_gust").unwrap();
    let ug = f.inputs.iter().position(|s| s.name == "u_gust").unwrap();
    for (row, name) in f.states.iter().enumerate().take(6) {
        let (a_w, b_w) = (f.a[(row, 2)], f.b[(row, wg)]);
        let (a_u, b_u) = (f.a[(row, 0)], f.b[(row, ug)]);
        let tol = 1e-6 * (a_w.abs() + a_u.abs() + 1e-9);
        assert!(
            (a_w + b_w).abs() < tol.max(1e-9),
            "{}: A_w {a_w:e} vs B_wg {b_w:e}",
            name.name
        );
        assert!(
            (a_u + b_u).abs() < tol.max(1e-9),
            "{}: A_u {a_u:e} vs B_ug {b_u:e}",
            name.name
        );
    }
}

/// A column through a kink at the point comes from one-sided derivatives (issue 15:
/// `one_sided_columns` in `src/linearise/mod.rs`, one dual-number evaluation for up to
/// eight columns), and a gust column through a kink from its velocity's state column
/// (`gust_from_state`), where the Richardson stencil took four evaluations a column. The
/// `--jacobian fd` path takes every column by the stencil: every element of A and B must
/// agree within the stencil's own error estimate (its truncation is the difference) plus
/// the rounding floor of tests/jacobian.rs ([`ROUNDING_FLOOR`] of the matrix's largest
/// element). The kinked lanes: u, v, w, r, aileron and rudder on the global5000 at
/// 41 000 ft, M 0.80; h, u, v, w on the f16 at 20 000 ft, M 0.70; v, r, aileron and
/// rudder on the 737 at 30 000 ft, M 0.78. Measured (2026-12-24), the largest difference
/// as a fraction of that allowance: 0.658, 0.789 and 0.870; WITHIN_ESTIMATE is the
/// allowance itself. The evaluation counts (`fq bench`, the README) are pinned: the
/// exact Jacobian and one one-sided evaluation (the global5000's two more ask whether
/// its FCS filters reach the aircraft), where the stencil made them 28, 18 and 18.
const WITHIN_ESTIMATE: f64 = 1.0;
/// tests/jacobian.rs's rounding floor, relative to a matrix's largest element: the
/// differences of f at a step h carry about 1e-16·|f|/h of rounding, which the stencil's
/// estimate does not include.
const ROUNDING_FLOOR: f64 = 1e-9;

#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the jsbsim venv: scripts/setup_venv.sh, then touch build.rs"
)]
fn columns_through_a_kink_match_the_stencil_within_its_estimate() {
    let Some(root) =
        common::jsbsim_root_or_skip("columns_through_a_kink_match_the_stencil_within_its_estimate")
    else {
        return;
    };
    let uvw: &[&str] = &["u", "v", "w"];
    for (name, alt_ft, mach, states, evaluations) in [
        ("global5000", 41_000.0, 0.80, uvw, 4),
        ("737", 30_000.0, 0.78, &["v"][..], 2),
        ("f16", 20_000.0, 0.70, uvw, 2),
    ] {
        let ac = Aircraft::load(&root.join(format!("aircraft/{name}/{name}.xml"))).unwrap();
        let ctx = Context::new(&ac).unwrap();
        let t = trim(&ctx, TrimSpec::level(alt_ft * FT, SpeedSpec::Mach(mach))).unwrap();
        let exact = linearise(&ctx, &t, &Options::default()).unwrap();
        let mut ctx_fd = Context::new(&ac).unwrap();
        ctx_fd.jacobian = fq::eom::JacobianMethod::FiniteDifference;
        let fd = linearise(&ctx_fd, &t, &Options::default()).unwrap();
        assert_eq!(exact.evaluations, evaluations, "{name}: evaluations");
        let mut worst: f64 = 0.0;
        // the stencil's estimate plus tests/jacobian.rs's rounding floor (1e-9 of the
        // matrix's largest element: the estimate does not include rounding)
        let mut compare = |m: &nalgebra::DMatrix<f64>,
                           f: &nalgebra::DMatrix<f64>,
                           e: &nalgebra::DMatrix<f64>,
                           c: usize| {
            let floor = ROUNDING_FLOOR * f.amax().max(1e-300);
            for r in 0..m.nrows() {
                let d = (m[(r, c)] - f[(r, c)]).abs();
                worst = worst.max(d / (e[(r, c)] + floor));
            }
        };
        for c in 0..exact.full.a.ncols() {
            compare(&exact.full.a, &fd.full.a, &fd.full.a_error, c);
        }
        for c in 0..exact.full.b.ncols() {
            compare(&exact.full.b, &fd.full.b, &fd.full.b_error, c);
        }
        // the gust columns named exist (the kinked velocities' gusts follow from them)
        for &st in states {
            let g = format!("{st}_gust");
            assert!(exact.full.inputs.iter().any(|s| s.name == g), "{name}: {g}");
        }
        eprintln!("{name}: worst {worst:.3} of the stencil's estimate");
        assert!(
            worst <= WITHIN_ESTIMATE,
            "{name}: kinked columns differ by {worst} of the stencil's estimate"
        );
    }
}
