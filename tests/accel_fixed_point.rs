//! The acceleration fixed point of an FCS that reads accelerations (the f16's g-command
//! loop) reruns, after its first pass, only the statements that read an acceleration or
//! a value of the pass before (`Compiled::accel_ops`). Those passes must give what the
//! whole program gives, to the bit: the reference here is the same evaluation with
//! `Workspace::diagnostics` on, which runs every pass whole (the diagnostics program
//! writes nothing a force reads, so the values must be the same, not merely close).
mod common;
use fq::eom::{derivative, jacobian};
use fq::model::Aircraft;
use fq::trim::{TrimSpec, trim};
use fq::units::{FT, SpeedSpec};

#[test]
fn cut_fixed_point_passes_equal_whole_ones_to_the_bit() {
    let Some(root) = common::jsbsim_root_or_skip("accel_fixed_point") else {
        return;
    };
    let ac = Aircraft::load(&root.join("aircraft/f16/f16.xml")).unwrap();
    let whole = ac.program_sizes();
    let cut = ac.accel_program_sizes();
    // the cut is a real cut (otherwise this test compares a program with itself)
    assert!(
        cut[0] + cut[1] > 0 && cut[0] + cut[1] < (whole[0] + whole[1]) / 2,
        "f16: cut programs {cut:?} of {whole:?}"
    );
    let ctx = common::jsbsim_context(&ac);
    // the benchmark point (scripts/bench_vs_jsbsim) and a transonic one
    for (h_ft, mach) in [(20_000.0, 0.70), (30_000.0, 0.85)] {
        let t = trim(&ctx, TrimSpec::level(h_ft * FT, SpeedSpec::Mach(mach))).unwrap();
        assert!(t.converged(), "f16 {h_ft} ft M {mach}: {:?}", t.status);
        // the trim, and a state off it in every axis (pitch rate, sideslip, roll rate)
        let mut off = t.state;
        for (k, d) in [(1, 3.0), (3, 0.2), (4, 0.05), (5, -0.1), (2, 4.0)] {
            off[k] += d;
        }
        for x in [t.state, off] {
            let mut fast = ac.workspace();
            let mut full = ac.workspace();
            full.diagnostics = true;
            let (a, ea) = derivative(&ctx, &mut fast, &x, &t.controls, 0.0, 0.0, [0.0; 3]);
            let (b, eb) = derivative(&ctx, &mut full, &x, &t.controls, 0.0, 0.0, [0.0; 3]);
            assert_eq!(a, b, "f16 {h_ft} ft M {mach}: state derivative");
            assert_eq!(ea.force(), eb.force());
            assert_eq!(ea.moment(), eb.moment());
            let ja = jacobian(&ctx, &mut fast, &x, &t.controls);
            let jb = jacobian(&ctx, &mut full, &x, &t.controls);
            assert!(ja.is_some(), "f16 {h_ft} ft M {mach}: no exact Jacobian");
            assert_eq!(ja, jb, "f16 {h_ft} ft M {mach}: exact Jacobian");
        }
    }
}
