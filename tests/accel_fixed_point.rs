//! The acceleration fixed point of an FCS that reads accelerations (the f16's g-command
//! loop; the Camel's, after its engine) reruns, after its first pass, only the statements
//! that read an acceleration or a value of the pass before (`Compiled::accel_ops`). Those passes must give what the
//! whole program gives, to the bit: the reference here is the same evaluation with
//! `Workspace::diagnostics` on, which runs every pass whole (the diagnostics program
//! writes nothing a force reads, so the values must be the same, not merely close).
mod common;
use fq::eom::{Context, derivative, jacobian};
use fq::model::{Aircraft, FlightModel};
use fq::trim::{TrimSpec, trim};
use fq::units::{FT, SpeedSpec};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The state derivative and exact Jacobian at `x`, once with the cut passes and once with
/// whole ones (`diagnostics`), asserted the same to the bit.
fn same_both_ways(ctx: &Context, x: &fq::eom::StateVec, c: &fq::model::Controls, what: &str) {
    let mut fast = ctx.model.workspace();
    let mut full = ctx.model.workspace();
    full.diagnostics = true;
    let (a, ea) = derivative(ctx, &mut fast, x, c, 0.0, 0.0, [0.0; 3]);
    let (b, eb) = derivative(ctx, &mut full, x, c, 0.0, 0.0, [0.0; 3]);
    assert_eq!(a, b, "{what}: state derivative");
    assert_eq!(ea.force(), eb.force(), "{what}: force");
    assert_eq!(ea.moment(), eb.moment(), "{what}: moment");
    let ja = jacobian(ctx, &mut fast, x, c);
    let jb = jacobian(ctx, &mut full, x, c);
    assert!(ja.is_some(), "{what}: no exact Jacobian");
    assert_eq!(ja, jb, "{what}: exact Jacobian");
    // the tangent iteration's passes after the first are cut too
    fast.iterate_tangent = true;
    full.iterate_tangent = true;
    let ja = jacobian(ctx, &mut fast, x, c);
    let jb = jacobian(ctx, &mut full, x, c);
    assert!(ja.is_some(), "{what}: no iterated exact Jacobian");
    assert!(fast.dual_passes() > 1, "{what}: no tangent iteration");
    assert_eq!(ja, jb, "{what}: iterated exact Jacobian");
}

/// The f16 at the benchmark point (scripts/bench_vs_jsbsim) and a transonic one; the
/// Camel (its cut is in the program after the engines) at a fleet-ladder point.
fn fixed_point_cases() -> [(&'static str, f64, SpeedSpec); 3] {
    [
        ("f16", 20_000.0 * FT, SpeedSpec::Mach(0.70)),
        ("f16", 30_000.0 * FT, SpeedSpec::Mach(0.85)),
        ("Camel", 3_000.0 * FT, SpeedSpec::Cas(70.0 * fq::units::KT)),
    ]
}

#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the jsbsim venv: scripts/setup_venv.sh, then touch build.rs"
)]
fn cut_fixed_point_passes_equal_whole_ones_to_the_bit() {
    let Some(root) = common::jsbsim_root_or_skip("accel_fixed_point") else {
        return;
    };
    let cases = fixed_point_cases();
    for (name, h, speed) in cases {
        let ac = Aircraft::load(&root.join(format!("aircraft/{name}/{name}.xml"))).unwrap();
        let whole = ac.program_sizes();
        let cut = ac.accel_program_sizes();
        // the cut is a real cut (otherwise this test compares a program with itself)
        assert!(
            cut[0] + cut[1] > 0 && cut[0] + cut[1] < (whole[0] + whole[1]) / 2,
            "{name}: cut programs {cut:?} of {whole:?}"
        );
        let ctx = common::jsbsim_context(&ac);
        let t = trim(&ctx, TrimSpec::level(h, speed)).unwrap();
        assert!(t.converged(), "{name} {h} m {speed:?}: {:?}", t.status);
        // the trim, and a state off it in every axis (pitch rate, sideslip, roll rate)
        let mut off = t.state;
        for (k, d) in [(1, 3.0), (3, 0.2), (4, 0.05), (5, -0.1), (2, 4.0)] {
            off[k] += d;
        }
        for x in [t.state, off] {
            same_both_ways(&ctx, &x, &t.controls, &format!("{name} {h} m {speed:?}"));
        }
    }
}

/// The f16, its trim at the benchmark point (20 000 ft, M 0.70) and a state off it (pitch
/// rate +0.05 rad/s, side velocity +2 m/s), where the fixed point takes several passes;
/// `None` without the JSBSim venv.
fn f16_off_trim() -> Option<(Aircraft, fq::trim::TrimPoint, fq::eom::StateVec)> {
    let root = common::jsbsim_root_or_skip("accel_fixed_point")?;
    let ac = Aircraft::load(&root.join("aircraft/f16/f16.xml")).unwrap();
    let ctx = common::jsbsim_context(&ac);
    let t = trim(&ctx, TrimSpec::level(20_000.0 * FT, SpeedSpec::Mach(0.70))).unwrap();
    assert!(t.converged(), "{:?}", t.status);
    let mut x = t.state;
    x[4] += 0.05;
    x[1] += 2.0;
    Some((ac, t, x))
}

/// A workspace remembers its last fixed point (`Workspace`'s memo), so that the same
/// inputs again skip the passes. Whatever came before in a workspace, an evaluation gives
/// what a fresh workspace gives, to the bit: the same state again (the memo), a control
/// 1e-9 away, the diagnostics switched on, an evaluation in steady mode between, the
/// exact Jacobian after a repeat (its dual passes start from the values the memo kept),
/// and a property read after a repeat. The f16 off its trim (pitch rate, sideslip), where
/// the fixed point takes several passes.
#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the jsbsim venv: scripts/setup_venv.sh, then touch build.rs"
)]
fn a_workspace_gives_what_a_fresh_one_gives_whatever_came_before() {
    let Some((ac, t, x)) = f16_off_trim() else {
        return;
    };
    let ctx = common::jsbsim_context(&ac);
    let c = t.controls.clone();
    let mut c2 = c.clone();
    c2.elevator = c.elevator * (1.0 + 1e-9);
    let fresh = |x: &fq::eom::StateVec, c: &fq::model::Controls, diag: bool| {
        let mut ws = ctx.model.workspace();
        ws.diagnostics = diag;
        let (d, e) = derivative(&ctx, &mut ws, x, c, 0.0, 0.0, [0.0; 3]);
        let pos = ac.property(&ws, "fcs/elevator-pos-rad");
        (d, e.force(), e.moment(), pos)
    };
    let mut ws = ctx.model.workspace();
    let in_ws = |ws: &mut fq::model::Workspace, x: &fq::eom::StateVec, c: &fq::model::Controls| {
        let (d, e) = derivative(&ctx, ws, x, c, 0.0, 0.0, [0.0; 3]);
        (
            d,
            e.force(),
            e.moment(),
            ac.property(ws, "fcs/elevator-pos-rad"),
        )
    };
    let want = fresh(&x, &c, false);
    let want2 = fresh(&x, &c2, false);
    assert_ne!(want.1, want2.1, "1e-9 of the elevator moves the force");
    assert_eq!(in_ws(&mut ws, &x, &c), want, "first");
    assert_eq!(in_ws(&mut ws, &x, &c), want, "the same again");
    assert_eq!(in_ws(&mut ws, &x, &c2), want2, "a control 1e-9 away");
    assert_eq!(in_ws(&mut ws, &x, &c), want, "back");
    ws.diagnostics = true;
    assert_eq!(
        in_ws(&mut ws, &x, &c),
        fresh(&x, &c, true),
        "diagnostics on"
    );
    ws.diagnostics = false;
    ws.steady = ctx.model.steady_evaluations();
    assert!(ws.steady, "the f16 has steady evaluations");
    in_ws(&mut ws, &t.state, &c);
    ws.steady = false;
    assert_eq!(in_ws(&mut ws, &x, &c), want, "after a steady evaluation");
    assert_eq!(in_ws(&mut ws, &x, &c), want, "and again");
    let mut fresh_ws = ctx.model.workspace();
    let j = jacobian(&ctx, &mut ws, &x, &c);
    assert!(j.is_some());
    assert_eq!(
        j,
        jacobian(&ctx, &mut fresh_ws, &x, &c),
        "Jacobian after a repeat"
    );
    assert_eq!(in_ws(&mut ws, &x, &c), want, "after the Jacobian");
}

/// A perturbed function (`Aircraft::perturb_function`, the uncertainty studies' knob) is
/// perturbed in the fixed point's cut passes too: the f16 with its horizontal-tail lift
/// `aero/coefficient/CLDh` (downstream of its g-command loop) scaled by 1.3 gives, at
/// and off its trim, what whole passes give, to the bit, and not what the unperturbed
/// model gives. A workspace that last evaluated the unperturbed model at the same
/// inputs gives the perturbed model's evaluation (its memo belongs to the model it was
/// made with: `Compiled::generation`).
#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the jsbsim venv: scripts/setup_venv.sh, then touch build.rs"
)]
fn a_perturbed_function_is_perturbed_in_the_cut_passes() {
    let Some((ac, t, off)) = f16_off_trim() else {
        return;
    };
    let ctx = common::jsbsim_context(&ac);
    let mut perturbed = ac.clone();
    perturbed
        .perturb_function("aero/coefficient/CLDh", 1.3, 0.0)
        .unwrap();
    let ctx_p = common::jsbsim_context(&perturbed);
    for x in [t.state, off] {
        same_both_ways(&ctx_p, &x, &t.controls, "f16 with CLDh x 1.3");
        let mut ws = ctx.model.workspace();
        let (d0, _) = derivative(&ctx, &mut ws, &x, &t.controls, 0.0, 0.0, [0.0; 3]);
        // the same workspace, the perturbed model: not the memo of the other one
        let (d1, _) = derivative(&ctx_p, &mut ws, &x, &t.controls, 0.0, 0.0, [0.0; 3]);
        let mut fresh = ctx_p.model.workspace();
        let (d2, _) = derivative(&ctx_p, &mut fresh, &x, &t.controls, 0.0, 0.0, [0.0; 3]);
        assert_eq!(d1, d2, "a workspace of the unperturbed model");
        assert_ne!(d0, d2, "the perturbation moves the state derivative");
    }
}

/// A statement that overwrites an input (here an FCS function writing the pitch-trim
/// command, which every pass sets first) is rerun by the cut passes even though it reads
/// no acceleration: otherwise the passes after the first would see the input's value
/// where the first saw the statement's. The tiny aircraft
/// (`tests/fixtures/models/tiny.xml`) with a load-factor term in its pitch channel.
#[test]
fn a_statement_overwriting_an_input_is_rerun_by_the_cut_passes() {
    let xml = std::fs::read_to_string(format!("{ROOT}/tests/fixtures/models/tiny.xml"))
        .unwrap()
        .replacen(
            r#"<channel name="Pitch">"#,
            r#"<channel name="Pitch">
      <fcs_function name="trim schedule">
        <function><product><value>0.002</value><property>velocities/u-fps</property></product></function>
        <output>fcs/pitch-trim-cmd-norm</output>
      </fcs_function>
      <pure_gain name="nz term">
        <input>accelerations/n-pilot-z-norm</input>
        <gain>-0.05</gain>
      </pure_gain>"#,
            1,
        )
        .replacen(
            "<input>fcs/pitch-trim-cmd-norm</input>",
            "<input>fcs/pitch-trim-cmd-norm</input>\n        <input>fcs/nz-term</input>",
            1,
        );
    assert!(xml.contains("fcs/nz-term</input>") && xml.contains("trim schedule"));
    let path = std::path::PathBuf::from(format!("{ROOT}/tests/fixtures/models/tiny_nz.xml"));
    let ac = Aircraft::from_xml_str(&xml, &path).unwrap();
    let sizes = ac.accel_program_sizes();
    assert!(sizes[0] + sizes[1] > 0, "no cut program: {sizes:?}");
    let ctx = Context::new(&ac).unwrap();
    let t = trim(&ctx, TrimSpec::level(1000.0, SpeedSpec::Tas(60.0))).unwrap();
    assert!(t.converged(), "{:?}", t.status);
    // the trim command the schedule writes is not the control's (0): the case matters
    let mut ws = ac.workspace();
    ws.diagnostics = true;
    let _ = derivative(&ctx, &mut ws, &t.state, &t.controls, 0.0, 0.0, [0.0; 3]);
    let trim_cmd = ac.property(&ws, "fcs/pitch-trim-cmd-norm").unwrap();
    assert!(trim_cmd.abs() > 0.05, "pitch trim command {trim_cmd}");
    let mut off = t.state;
    off[4] += 0.05;
    off[2] += 2.0;
    for x in [t.state, off] {
        same_both_ways(&ctx, &x, &t.controls, "tiny with a load-factor term");
    }
}

/// The largest difference of two trims' unknowns, as a fraction of each unknown's range.
fn worst_unknown(a: &fq::trim::TrimPoint, b: &fq::trim::TrimPoint) -> f64 {
    a.variables
        .iter()
        .zip(&b.variables)
        .map(|(p, q)| (p.value - q.value).abs() / (p.max - p.min))
        .fold(0.0, f64::max)
}

/// The trim of a model whose FCS reads accelerations evaluates it as at a steady state
/// (`Workspace::steady`: the accelerations of the load that holds the state steady, one
/// pass) instead of solving the fixed point in every evaluation (five passes on the f16).
/// It must reach the trim the fixed point reaches (`solver::Options::steady` off), and
/// there the two evaluations must agree; off the trim they differ, or the comparison
/// would check nothing.
///
/// Measured (2026-12-24): the f16's unknowns agree to 5.6e-17 of their ranges or closer
/// (the rounding of the solution) and the Camel's to 3.1e-15 (its engine's balance is
/// solved again in every pass of the fixed point), and at the trim the steady and fixed-point forces are the
/// same to the bit but for the side force, near zero, whose last bits differ (3.3e-26 of
/// the largest force); tolerances SAME_TRIM and SAME_FORCE are several times those. Off
/// the trim (w + 4 m/s) the f16's differ by 4-5e-4; the Camel's accelerations feed
/// nothing there, so only its trim is compared.
#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the jsbsim venv: scripts/setup_venv.sh, then touch build.rs"
)]
fn steady_trims_reach_the_fixed_point_trim() {
    use fq::trim::Problem;
    use fq::trim::solver::{Options, solve};
    const SAME_TRIM: f64 = 1e-14;
    const SAME_FORCE: f64 = 1e-24;
    let Some(root) = common::jsbsim_root_or_skip("accel_fixed_point") else {
        return;
    };
    let mut climb = TrimSpec::level(20_000.0 * FT, SpeedSpec::Mach(0.70));
    climb.gamma = 5f64.to_radians();
    let cases = [
        ("f16", TrimSpec::level(20_000.0 * FT, SpeedSpec::Mach(0.70))),
        ("f16", climb),
        ("f16", TrimSpec::level(30_000.0 * FT, SpeedSpec::Mach(0.85))),
        (
            "Camel",
            TrimSpec::level(3_000.0 * FT, SpeedSpec::Cas(70.0 * fq::units::KT)),
        ),
    ];
    for (name, spec) in cases {
        let ac = Aircraft::load(&root.join(format!("aircraft/{name}/{name}.xml"))).unwrap();
        assert!(ac.steady_evaluations(), "{name}: no steady evaluations");
        let ctx = common::jsbsim_context(&ac);
        let what = format!("{name} {:.0} m {:?}", spec.altitude, spec.speed);
        let p = Problem::new(&ctx, spec).unwrap();
        let steady = solve(&p, &Options::default(), None);
        let fixed = solve(
            &p,
            &Options {
                steady: false,
                ..Options::default()
            },
            None,
        );
        assert!(steady.converged() && fixed.converged(), "{what}");
        let d = worst_unknown(&steady, &fixed);
        assert!(d < SAME_TRIM, "{what}: unknowns differ by {d:e} of range");
        // at the trim the steady evaluation is the model's own; off it, it is not
        let force = |x: &fq::eom::StateVec, on: bool| {
            let mut ws = ctx.model.workspace();
            ws.steady = on;
            derivative(&ctx, &mut ws, x, &steady.controls, 0.0, 0.0, [0.0; 3])
                .1
                .force()
        };
        let gap = |x: &fq::eom::StateVec| {
            let (a, b) = (force(x, true), force(x, false));
            let size = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            (0..3).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max) / size
        };
        let at = gap(&steady.state);
        assert!(
            at < SAME_FORCE,
            "{what}: steady and fixed-point forces differ by {at:e}"
        );
        let mut off = steady.state;
        off[2] += 4.0; // w, m/s: about 2 degrees of angle of attack
        let away = gap(&off);
        if name == "f16" {
            assert!(away > 1e-5, "{what}: off the trim only {away:e}");
        }
        eprintln!("{what}: unknowns {d:.2e}, forces at the trim {at:.2e}, off it {away:.2e}");
    }
}

/// The largest difference of two Jacobians' entries, each as a fraction of the largest
/// entry of its row (rows of ẋ span m/s² to rad/s², and an entry of 1e-20 beside one of
/// 1e2 is rounding).
fn worst_by_row(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(ra, rb)| {
            let scale = ra.iter().chain(rb).fold(0.0f64, |m, v| m.max(v.abs()));
            ra.iter()
                .zip(rb)
                .map(|(x, y)| {
                    if scale > 0.0 {
                        (x - y).abs() / scale
                    } else {
                        0.0
                    }
                })
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// The rows of an exact Jacobian: ∂ẋ/∂x, ∂ẋ/∂u, ∂ẋ/∂gust, ∂ẋ/∂α̇, ∂ẋ/∂β̇ side by side,
/// then the aerodynamic force and moment rows.
fn rows(j: &fq::eom::Jacobian) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = (0..fq::eom::N_STATES)
        .map(|i| {
            let mut r = j.dx[i].to_vec();
            r.extend_from_slice(&j.du[i]);
            r.extend_from_slice(&j.dgust[i]);
            r.push(j.d_alpha_dot[i]);
            r.push(j.d_beta_dot[i]);
            r
        })
        .collect();
    out.extend(j.aero_dx.iter().map(|r| r.to_vec()));
    out
}

/// How far the implicit fixed-point tangent may be from the iterated one, as a fraction of
/// each row's largest entry. The iteration's last pass is fed the extrapolated fixed point
/// and must give it back to 1e-13 (`TANGENT_SETTLED`); the two agree to rounding: the
/// worst measured is 4.9e-16 (the f16's one-sided derivatives at its trim, 20 000 ft,
/// Mach 0.70).
const IMPLICIT_AGREEMENT: f64 = 2e-15;

/// The derivative of the acceleration fixed point in one pass (the accelerations on lanes
/// of their own, the implicit function theorem: `Compiled::evaluate_dual`) is the one the
/// tangent iteration converges to (`Workspace::iterate_tangent`): the exact Jacobian, the
/// one-sided derivatives along ±v, ±w (through the f16's Mach 0.70 breakpoint and its
/// |β|), at and off the trims of the f16 and the Camel, to [`IMPLICIT_AGREEMENT`] of each
/// row's largest entry; and it takes one pass where the iteration takes two or more. (The
/// f22 reads accelerations too, but its passes carry values from one to the next, and it
/// takes the iteration.)
#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the jsbsim venv: scripts/setup_venv.sh, then touch build.rs"
)]
fn the_one_pass_fixed_point_tangent_is_the_iterated_one() {
    let Some(root) = common::jsbsim_root_or_skip("accel_fixed_point") else {
        return;
    };
    let cases = fixed_point_cases();
    let mut worst = 0.0f64;
    for (name, h, speed) in cases {
        let ac = Aircraft::load(&root.join(format!("aircraft/{name}/{name}.xml"))).unwrap();
        let ctx = common::jsbsim_context(&ac);
        let t = trim(&ctx, TrimSpec::level(h, speed)).unwrap();
        assert!(t.converged(), "{name}: {:?}", t.status);
        let mut off = t.state;
        for (k, d) in [(1, 3.0), (3, 0.2), (4, 0.05), (5, -0.1), (2, 4.0)] {
            off[k] += d;
        }
        for (x, at) in [(t.state, "trim"), (off, "off the trim")] {
            let what = format!("{name} {h:.0} m {speed:?} {at}");
            let mut one = ctx.model.workspace();
            let mut iter = ctx.model.workspace();
            iter.iterate_tangent = true;
            let a = jacobian(&ctx, &mut one, &x, &t.controls).expect("exact Jacobian");
            assert_eq!(one.dual_passes(), 1, "{what}: implicit passes");
            let b = jacobian(&ctx, &mut iter, &x, &t.controls).expect("iterated Jacobian");
            assert!(
                iter.dual_passes() >= 2,
                "{what}: iterated passes {}",
                iter.dual_passes()
            );
            assert_eq!(a.f0, b.f0, "{what}: the values are the same pass's");
            // the one pass records each kink once, with its key's total tangent; the
            // iteration records the keys of every pass it makes, the first one's (without
            // the accelerations' share) and the extrapolated last one's, whose lanes carry
            // the rounding of that share: at the f16's trim (exactly symmetric) its record
            // adds q, θ, elevator and throttle through the yaw loop's key, from the n_y
            // share's 1e-21 on those lanes, where the one pass's key is zero
            assert_eq!(
                a.kinked & !b.kinked,
                0,
                "{what}: kinked lanes {:b} {:b}",
                a.kinked,
                b.kinked
            );
            let e = worst_by_row(&rows(&a), &rows(&b));
            assert!(e <= IMPLICIT_AGREEMENT, "{what}: Jacobian off by {e:.2e}");
            worst = worst.max(e);
            // one-sided along ±v and ±w
            let dir = |k: usize, s: f64| {
                let mut dx = [0.0; fq::eom::N_STATES];
                dx[k] = s;
                fq::eom::Direction {
                    dx,
                    alpha_dot: 0.0,
                    beta_dot: 0.0,
                    du: [0.0; 4],
                }
            };
            let dirs = [dir(1, 1.0), dir(1, -1.0), dir(2, 1.0), dir(2, -1.0)];
            let sa = fq::eom::one_sided_derivatives(&ctx, &mut one, &x, &t.controls, &dirs)
                .expect("one-sided");
            assert_eq!(one.dual_passes(), 1, "{what}: implicit one-sided passes");
            let sb = fq::eom::one_sided_derivatives(&ctx, &mut iter, &x, &t.controls, &dirs)
                .expect("iterated one-sided");
            assert_eq!(sa.jumps, sb.jumps, "{what}: jumps");
            let cols = |s: &fq::eom::OneSidedDerivatives| -> Vec<Vec<f64>> {
                (0..fq::eom::N_STATES)
                    .map(|i| s.xdot.iter().map(|d| d[i]).collect())
                    .chain((0..6).map(|i| s.aero.iter().map(|d| d[i]).collect()))
                    .collect()
            };
            let e = worst_by_row(&cols(&sa), &cols(&sb));
            assert!(e <= IMPLICIT_AGREEMENT, "{what}: one-sided off by {e:.2e}");
            worst = worst.max(e);
        }
    }
    println!("implicit against iterated fixed-point tangent: worst {worst:.2e} of a row's largest");
}

/// The tiny aircraft with its pitch-trim command written from the pilot's load factors:
/// 1e-3·n_z·|n_y| (a kink at n_y = 0, on the accelerations' own lanes), plus 1e-6 of each
/// of `more` (further accelerations read).
fn tiny_with_load_factors(more: &[&str]) -> Aircraft {
    let path = std::path::PathBuf::from(format!("{ROOT}/tests/fixtures/models/tiny_ny.xml"));
    Aircraft::from_xml_str(&tiny_load_factor_xml(more), &path).unwrap()
}

/// The XML of [`tiny_with_load_factors`].
fn tiny_load_factor_xml(more: &[&str]) -> String {
    let extra: String = more
        .iter()
        .map(|p| format!("<product><value>1e-6</value><property>{p}</property></product>"))
        .collect();
    let xml = std::fs::read_to_string(format!("{ROOT}/tests/fixtures/models/tiny.xml"))
        .unwrap()
        .replacen(
            r#"<channel name="Pitch">"#,
            &format!(
                r#"<channel name="Pitch">
      <fcs_function name="load factor trim">
        <function><sum>
          <product><value>1e-3</value><property>accelerations/n-pilot-z-norm</property>
            <abs><property>accelerations/n-pilot-y-norm</property></abs></product>
          {extra}
        </sum></function>
        <output>fcs/pitch-trim-cmd-norm</output>
      </fcs_function>"#
            ),
            1,
        );
    assert!(xml.contains("load factor trim"));
    xml
}

/// [`tiny_with_load_factors`] (reading n_z and |n_y|) with a first-order lag (10 rad/s)
/// between its pitch-trim sum and its elevator: a dynamic FCS state on the load-factor
/// loop.
fn tiny_with_load_factors_and_lag() -> Aircraft {
    let xml = tiny_load_factor_xml(&[]).replacen(
        r#"<aerosurface_scale name="Elevator Control">
        <input>fcs/pitch-trim-sum</input>"#,
        r#"<lag_filter name="elevator lag">
        <input>fcs/pitch-trim-sum</input>
        <c1>10</c1>
      </lag_filter>
      <aerosurface_scale name="Elevator Control">
        <input>fcs/elevator-lag</input>"#,
        1,
    );
    assert!(xml.contains("elevator lag"));
    let path = std::path::PathBuf::from(format!("{ROOT}/tests/fixtures/models/tiny_lag.xml"));
    Aircraft::from_xml_str(&xml, &path).unwrap()
}

/// A state of the tiny aircraft at 1000 m, 60 m/s forward and 3 m/s down: symmetric
/// (n_y = 0 exactly), or `off` it with 1 m/s of side velocity and a roll rate of 0.1
/// rad/s; and its controls with the elevator at 0.01.
fn tiny_state(ac: &Aircraft, off: bool) -> (fq::eom::StateVec, fq::model::Controls) {
    let mut x = [0.0; fq::eom::N_STATES];
    x[fq::eom::idx::U] = 60.0;
    x[fq::eom::idx::W] = 3.0;
    x[fq::eom::idx::H] = 1000.0;
    if off {
        x[fq::eom::idx::V] = 1.0;
        x[fq::eom::idx::P] = 0.1;
    }
    let mut c = ac.controls();
    c.elevator = 0.01;
    (x, c)
}

/// With the dynamic FCS states on (`eom::jacobian_fcs`: the air-state lanes, then the
/// filter states' lanes), the one pass gives the iteration's derivatives too: the tiny
/// aircraft with a lag on its load-factor loop, off its kink, to [`IMPLICIT_AGREEMENT`]
/// of each row's largest entry.
#[test]
fn the_one_pass_serves_the_fcs_states_too() {
    let ac = tiny_with_load_factors_and_lag();
    assert_eq!(ac.fcs_states().len(), 1, "the lag's state");
    let ctx = Context::new(&ac).unwrap();
    let (x, c) = tiny_state(&ac, true);
    // the lag away from its steady state
    let z = [0.02];
    let mut one = ac.workspace();
    let mut iter = ac.workspace();
    iter.iterate_tangent = true;
    let (ja, fa) = fq::eom::jacobian_fcs(&ctx, &mut one, &x, &c, &z).unwrap();
    assert_eq!(one.dual_passes(), 1, "implicit passes");
    let (jb, fb) = fq::eom::jacobian_fcs(&ctx, &mut iter, &x, &c, &z).unwrap();
    assert!(iter.dual_passes() >= 2, "iterated passes");
    let all = |j: &fq::eom::Jacobian, f: &fq::eom::FcsJacobian| -> Vec<Vec<f64>> {
        let mut r = rows(j);
        for (i, rate) in f.rate_dx.iter().enumerate() {
            let mut row = rate.to_vec();
            row.extend_from_slice(&f.rate_du[i]);
            row.extend_from_slice(&f.rate_dz[i]);
            r.push(row);
        }
        r.extend((0..fq::eom::N_STATES).map(|i| f.dx_dz.iter().map(|c| c[i]).collect()));
        r
    };
    assert_eq!(fa.rate0, fb.rate0, "the rates are the same pass's");
    assert_ne!(fa.dx_dz[0][fq::eom::idx::Q], 0.0, "the lag moves q̇");
    let e = worst_by_row(&all(&ja, &fa), &all(&jb, &fb));
    println!("tiny with a lag: implicit against iterated {e:.2e} of a row's largest");
    assert!(e <= IMPLICIT_AGREEMENT, "off by {e:.2e}");
}

/// Where the one pass cannot serve, the tangent iteration does, and gives what it gives
/// when asked for (`Workspace::iterate_tangent`), to the bit: the tiny aircraft whose
/// pitch trim reads |n_y| at a symmetric state (n_y = 0 exactly: a kink whose key is an
/// acceleration, so each lane's branch depends on the fixed point's share of its
/// tangent), and the same aircraft reading five accelerations (one more than there are
/// lanes for, `fq::dual::ACCEL_LANES`). Off the kink, with two accelerations read, the
/// one pass serves and agrees with the iteration to [`IMPLICIT_AGREEMENT`].
#[test]
fn the_tangent_iteration_serves_where_the_one_pass_cannot() {
    let two = tiny_with_load_factors(&[]);
    let five = tiny_with_load_factors(&[
        "accelerations/n-pilot-x-norm",
        "accelerations/Nx",
        "accelerations/Ny",
    ]);
    for (ac, off, one_pass, what) in [
        (&two, false, false, "|n_y| at n_y = 0"),
        (&five, true, false, "five accelerations read"),
        (&two, true, true, "|n_y| off its kink"),
    ] {
        let ctx = Context::new(ac).unwrap();
        let (x, c) = tiny_state(ac, off);
        let mut ws = ac.workspace();
        let mut iter = ac.workspace();
        iter.iterate_tangent = true;
        let a = jacobian(&ctx, &mut ws, &x, &c).expect("exact Jacobian");
        let b = jacobian(&ctx, &mut iter, &x, &c).expect("iterated Jacobian");
        assert!(iter.dual_passes() >= 2, "{what}: iterated passes");
        if one_pass {
            assert_eq!(ws.dual_passes(), 1, "{what}: passes");
            let e = worst_by_row(&rows(&a), &rows(&b));
            assert!(e <= IMPLICIT_AGREEMENT, "{what}: off by {e:.2e}");
            assert_ne!(
                a.dx[fq::eom::idx::W],
                [0.0; fq::eom::N_STATES],
                "{what}: ∂ẇ/∂x"
            );
        } else {
            assert_eq!(ws.dual_passes(), iter.dual_passes(), "{what}: passes");
            assert_eq!(a, b, "{what}: the iteration's Jacobian");
        }
    }
}

/// A statement that overwrites an input and reads an acceleration (the tiny aircraft's
/// pitch-trim command written from its load factors, `tiny_with_load_factors`) changes
/// from pass to pass, so the cut passes rerun its readers too: they give what whole passes
/// give, to the bit, and so do the exact Jacobians. (They did not: the statement was
/// rerun for overwriting an input, and a statement rerun for that reason was taken to
/// keep its value, so the elevator that reads it kept the first pass's; off the trim the
/// fixed point then stopped at the second pass's load factor, q̇ off by 1.1 %.)
#[test]
fn an_input_overwritten_from_an_acceleration_reruns_its_readers() {
    let ac = tiny_with_load_factors(&[]);
    let ctx = Context::new(&ac).unwrap();
    for off in [false, true] {
        let (x, c) = tiny_state(&ac, off);
        same_both_ways(
            &ctx,
            &x,
            &c,
            "tiny with its pitch trim from its load factors",
        );
    }
}

/// The linearisation at a trim starts from the trim's own Jacobian and acceleration fixed
/// point (`TrimJacobian::fixed_point_at`, `Workspace::adopt_fixed_point`): the one-sided
/// columns' evaluation at the trim then does not solve the fixed point again. The result
/// must be what a linearisation that computes everything itself gives, to the bit (the
/// trim handed over without them).
#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the jsbsim venv: scripts/setup_venv.sh, then touch build.rs"
)]
fn the_trims_fixed_point_handed_to_the_linearisation_changes_nothing() {
    let Some(root) = common::jsbsim_root_or_skip("accel_fixed_point") else {
        return;
    };
    for (what, alt, speed) in fixed_point_cases() {
        let ac = Aircraft::load(&root.join(format!("aircraft/{what}/{what}.xml"))).unwrap();
        let ctx = common::jsbsim_context(&ac);
        let t = trim(&ctx, TrimSpec::level(alt, speed)).unwrap();
        assert!(t.converged(), "{what}: {}", t.diagnostics());
        assert!(
            t.exact
                .as_ref()
                .and_then(|j| j.fixed_point_at(&ctx, &t.state, &t.controls))
                .is_some(),
            "{what}: the trim kept no fixed point to hand over"
        );
        let opt = fq::linearise::Options::default();
        let handed = fq::linearise::linearise(&ctx, &t, &opt).unwrap();
        let mut alone = t.clone();
        alone.exact = None;
        let own = fq::linearise::linearise(&ctx, &alone, &opt).unwrap();
        assert_eq!(handed.full.a, own.full.a, "{what}: A");
        assert_eq!(handed.full.b, own.full.b, "{what}: B");
        assert_eq!(handed.e, own.e, "{what}: E");
        assert_eq!(
            handed.full.a_error, own.full.a_error,
            "{what}: A's error estimate"
        );
        assert_eq!(
            handed.sideslip_aero_slopes, own.sideslip_aero_slopes,
            "{what}: slopes"
        );
    }
}
