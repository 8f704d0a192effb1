//! Warm starts and the reuse of a trim's final Jacobian (issue 15): a sweep's neighbour
//! trims by chord steps with the last point's exact Jacobian, and the linearisation at a
//! trim takes the model's Jacobian from the trim's last evaluation.
//!
//! The references are fq's own other paths, not external data: a cold trim of the same
//! condition (the chord steps must reach the same equilibrium) and the linearisation
//! with the Jacobian evaluated afresh (the reuse must not change a bit).
mod common;
use fq::eom::Context;
use fq::model::Aircraft;
use fq::trim::{TrimSpec, trim, trim_from};
use fq::units::SpeedSpec;

/// Chord steps go on to 1e-3 of the solver's 1e-10 tolerance (`CHORD_MARGIN` in
/// `src/trim/solver.rs`); here they end at 4.7e-14 after 6 steps (the box-wing sweep's
/// median is 1e-14). Before the chord steps, warm Levenberg–Marquardt trims of the
/// box-wing sweep ended at a median 2.5e-11, far above this bound.
const CHORD_RESIDUAL: f64 = 1e-13;

/// Two trims of one condition that both meet their tolerance agree to about the
/// residual over the Jacobian's scale: the chord's unknowns and the cold run's differ
/// by at most 4.5e-12 of their range here (the throttle; the others 8e-14 or less).
const SAME_TRIM: f64 = 2e-11;

fn boxwing() -> Aircraft {
    Aircraft::load(&common::repo("data/boxwing.xml")).unwrap()
}

#[test]
fn a_neighbours_chord_steps_reach_the_cold_trim() {
    let ac = boxwing();
    let ctx = Context::new(&ac).unwrap();
    let first = trim(&ctx, TrimSpec::level(12_000.0, SpeedSpec::Tas(230.0))).unwrap();
    assert!(first.converged(), "{}", first.diagnostics());
    assert!(first.exact.is_some(), "the trim keeps its exact Jacobian");
    // the box-wing sweep's step, 1.4 m/s
    let next = TrimSpec::level(12_000.0, SpeedSpec::Tas(231.4));
    let warm = trim_from(&ctx, next.clone(), &first).unwrap();
    let cold = trim(&ctx, next).unwrap();
    assert!(warm.converged() && cold.converged());
    let worst = warm
        .residuals
        .iter()
        .map(|r| r.scaled.abs())
        .fold(0.0, f64::max);
    assert!(
        worst < CHORD_RESIDUAL,
        "warm start's worst scaled residual {worst:e} (chord steps go below {CHORD_RESIDUAL:e})"
    );
    for (a, b) in warm.variables.iter().zip(&cold.variables) {
        let scale = (b.max - b.min).max(1e-3);
        assert!(
            (a.value - b.value).abs() <= SAME_TRIM * scale,
            "{}: warm {} cold {}",
            a.name,
            a.value,
            b.value
        );
    }
}

#[test]
fn the_linearisation_reuses_the_trims_jacobian_bit_for_bit() {
    let ac = boxwing();
    let ctx = Context::new(&ac).unwrap();
    let t = trim(&ctx, TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76))).unwrap();
    let j = t.exact.as_ref().expect("exact Jacobian kept");
    assert!(j.model_at(&ctx, &t.state, &t.controls).is_some());
    let reused = fq::linearise::linearise(&ctx, &t, &Default::default()).unwrap();
    let mut fresh_trim = t.clone();
    fresh_trim.exact = None;
    let fresh = fq::linearise::linearise(&ctx, &fresh_trim, &Default::default()).unwrap();
    for (a, b) in [
        (&reused.full.a, &fresh.full.a),
        (&reused.full.b, &fresh.full.b),
        (&reused.full.a_error, &fresh.full.a_error),
        (&reused.full.b_error, &fresh.full.b_error),
    ] {
        assert_eq!(a.shape(), b.shape());
        for (x, y) in a.iter().zip(b.iter()) {
            assert_eq!(x.to_bits(), y.to_bits(), "{x:e} vs {y:e}");
        }
    }
    assert_eq!(reused.evaluations, fresh.evaluations);
}

#[test]
fn the_kept_jacobian_is_refused_for_another_mass_or_state() {
    let ac = boxwing();
    let ctx = Context::new(&ac).unwrap();
    let t = trim(&ctx, TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76))).unwrap();
    let j = t.exact.as_ref().unwrap();
    let mut heavier = Context::new(&ac).unwrap();
    heavier.body.mass *= 1.01;
    assert!(j.model_at(&heavier, &t.state, &t.controls).is_none());
    let mut x = t.state;
    x[0] += 1e-9;
    assert!(j.model_at(&ctx, &x, &t.controls).is_none());
    let mut c = t.controls.clone();
    c.elevator += 1e-12;
    assert!(j.model_at(&ctx, &t.state, &c).is_none());
    let other = boxwing();
    let ctx_other = Context::new(&other).unwrap();
    assert!(j.model_at(&ctx_other, &t.state, &t.controls).is_none());
}
