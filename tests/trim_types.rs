//! Every trim type converges to a scaled residual below 1e-9 (issue 3), on the box wing
//! (always) and on JSBSim's 737, A320 and global5000 (when the JSBSim package is there);
//! and requests that cannot be met end in "cannot trim", with the residuals, never in a
//! point that feeds a Level.
mod common;
use fq::eom::Context;
use fq::model::Aircraft;
use fq::trim::{Lateral, Manoeuvre, TrimSpec, TrimStatus, trim};
use fq::units::{FT, KT, SpeedSpec};

/// Issue 3: "the scaled nonlinear state derivative is below 1e-9 in every axis".
const RESIDUAL: f64 = 1e-9;

fn models() -> Vec<(String, Aircraft, f64, SpeedSpec)> {
    let mut v = vec![(
        "boxwing".to_string(),
        Aircraft::load(&common::repo("data/boxwing.xml")).unwrap(),
        12_880.0,
        SpeedSpec::Mach(0.76),
    )];
    if let Some(root) = common::jsbsim_root() {
        for (n, alt_ft, mach) in [
            ("737", 25_000.0, 0.7),
            ("A320", 25_000.0, 0.7),
            ("global5000", 30_000.0, 0.7),
        ] {
            let ac = Aircraft::load(&root.join(format!("aircraft/{n}/{n}.xml"))).unwrap();
            v.push((n.to_string(), ac, alt_ft * FT, SpeedSpec::Mach(mach)));
        }
    } else {
        assert!(!common::jsbsim_required(), "CI needs the JSBSim venv");
    }
    v
}

fn check(name: &str, what: &str, t: &fq::trim::TrimPoint) {
    assert!(t.converged(), "{name} {what}: {}", t.diagnostics());
    for r in &t.residuals {
        assert!(
            r.scaled.abs() < RESIDUAL,
            "{name} {what}: {} = {:e}",
            r.name,
            r.scaled
        );
    }
}

#[test]
fn every_trim_type_converges_tightly() {
    for (name, ac, alt, speed) in models() {
        let ctx = Context::new(&ac).unwrap();
        let base = TrimSpec::level(alt, speed);
        check(&name, "level", &trim(&ctx, base.clone()).unwrap());

        let mut s = base.clone();
        s.gamma = 2f64.to_radians();
        let t = trim(&ctx, s).unwrap();
        check(&name, "climb 2 deg", &t);
        assert!((t.gamma - 2f64.to_radians()).abs() < 1e-9);

        let mut s = base.clone();
        s.gamma = -1f64.to_radians();
        check(&name, "descent 1 deg", &trim(&ctx, s).unwrap());

        let mut s = base.clone();
        s.manoeuvre = Manoeuvre::Turn {
            rate: None,
            bank: 30f64.to_radians(),
        };
        let t = trim(&ctx, s).unwrap();
        check(&name, "turn 30 deg", &t);
        // Coordinated level turn: Stevens & Lewis, *Aircraft Control and Simulation* 2nd ed.,
        // eq. 3.6-5 with γ = 0: tan φ = G cos β / (cos α (1 − G tan α sin β)), G = ψ̇V/g;
        // and the specific force is g·sqrt(1 + G²) (centripetal ψ̇V, gravity g).
        let (alpha, beta) = (t.evaluation.alpha, t.evaluation.beta);
        let omega = t
            .variables
            .iter()
            .find(|v| v.name == "turn_rate")
            .unwrap()
            .value;
        let g = fq::eom::gravity(alt);
        let gg = omega * t.vt / g;
        let tan_phi = gg * beta.cos() / (alpha.cos() * (1.0 - gg * alpha.tan() * beta.sin()));
        assert!(
            (tan_phi - 30f64.to_radians().tan()).abs() < 1e-6,
            "{name} turn: tan(phi) {tan_phi} from G {gg}, beta {beta}"
        );
        let f = t.evaluation.force();
        let n = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt() / (ctx.body.mass * g);
        assert!(
            (n - (1.0 + gg * gg).sqrt()).abs() < 1e-6,
            "{name} turn: |f|/g = {n}"
        );

        let mut s = base.clone();
        s.manoeuvre = Manoeuvre::Pullup { load_factor: 1.2 };
        let t = trim(&ctx, s).unwrap();
        check(&name, "pull-up 1.2 g", &t);
        // The pull-up's n is normal to the flight path (q = (n − 1)·g/V at γ = 0, Nelson 2nd ed.
        // sec. 2.7); an accelerometer along body z then reads n·cos α (θ = α at the bottom).
        let nz = 1.2 * t.evaluation.alpha.cos();
        assert!(
            (t.load_factor - nz).abs() < 1e-6,
            "{name} pull-up n_z = {} vs {nz}",
            t.load_factor
        );

        if ac.n_engines() >= 2 {
            // One engine cannot hold cruise at altitude (a drift-down); engine-out is trimmed
            // at 3000 m and 150 m/s, a climb-out / holding condition.
            let low = TrimSpec::level(3000.0, SpeedSpec::Tas(150.0));
            for lat in [
                Lateral::Bank(0.0),
                Lateral::Bank(3f64.to_radians()),
                Lateral::Sideslip(0.0),
            ] {
                let mut s = low.clone();
                s.engines_out = vec![0];
                s.lateral = lat;
                let t = trim(&ctx, s).unwrap();
                check(&name, &format!("engine 1 out, {lat:?}"), &t);
                // The live engine's yawing moment must be balanced by the rudder.
                let rudder = t
                    .variables
                    .iter()
                    .find(|v| v.name == "rudder_cmd")
                    .unwrap()
                    .value;
                assert!(
                    rudder.abs() > 1e-3,
                    "{name}: engine-out needs rudder ({rudder})"
                );
            }
        }
    }
}

/// The turn identities below hold to the convergence of the trim (scaled residuals
/// < 1e-10): measured worst 1.1e-10 relative (turn rate from the zero-lateral-force
/// identity, on the box wing descending), 4.3e-12 (load factor normal to the path),
/// 7.4e-11 g (lateral specific force); the tolerances are a few times those, so a wrong
/// definition (bank = acos(1/n), ψ̇ = g·tan φ/V: 1e-3 and more) fails.
const TURN_RATE_IDENTITY_TOL: f64 = 5e-10;
/// See [`TURN_RATE_IDENTITY_TOL`].
const LOAD_FACTOR_TOL: f64 = 2e-11;
/// See [`TURN_RATE_IDENTITY_TOL`]; g.
const LATERAL_FORCE_TOL: f64 = 3e-10;

fn var(t: &fq::trim::TrimPoint, name: &str) -> f64 {
    t.variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no {name} among the trim variables"))
        .value
}

/// The exact turn kinematics at a trimmed state, from first principles (not from the
/// solver's equations): the velocity in the heading frame (ψ = 0) and the specific force.
/// Returns (turn rate from zero lateral specific force, load factor normal to the flight
/// path, lateral specific force / g).
fn turn_identities(ctx: &Context, t: &fq::trim::TrimPoint) -> (f64, f64, f64) {
    use fq::eom::idx;
    let x = &t.state;
    let (u, v, w) = (x[idx::U], x[idx::V], x[idx::W]);
    let (sf, cf) = x[idx::PHI].sin_cos();
    let (st, ct) = x[idx::THETA].sin_cos();
    // NED velocity with ψ = 0 (Stevens & Lewis 2nd ed., eq. 1.3-21's body-to-NED matrix).
    let vn = ct * u + sf * st * v + cf * st * w;
    let ve = cf * v - sf * w;
    let g = ctx
        .gravity
        .effective(t.spec.altitude, (vn * vn + ve * ve).sqrt());
    // Steady turn about the vertical: a = ψ̇ e_d × V = ψ̇ (−V_E, V_N, 0). Zero lateral
    // specific force, y_b · (a − g e_d) = 0 with y_b = (sφ sθ, cφ, sφ cθ), gives
    // ψ̇ = g sφ cθ / (cφ V_N − sφ sθ V_E).
    let psidot = g * sf * ct / (cf * vn - sf * st * ve);
    // Load factor normal to the flight path: the body specific force F/m minus its
    // component along the velocity.
    let m = ctx.body.mass;
    let f = t.evaluation.force();
    let fb = [f[0] / m, f[1] / m, f[2] / m];
    let vb = (u * u + v * v + w * w).sqrt();
    let along = (fb[0] * u + fb[1] * v + fb[2] * w) / vb;
    let f2 = fb[0] * fb[0] + fb[1] * fb[1] + fb[2] * fb[2];
    (psidot, (f2 - along * along).sqrt() / g, fb[1] / g)
}

/// `--bank`, `--turn-rate` and `--load-factor` are one exact coordinated turn (zero lateral
/// specific force, all accelerations zero), seen from three given quantities: each gives
/// back the others' values, and the first-principles identities of `turn_identities` hold.
#[test]
fn bank_turn_rate_and_load_factor_are_one_exact_coordinated_turn() {
    let mut worst = [0.0f64; 3];
    for (name, ac, alt, speed) in models() {
        let ctx = Context::new(&ac).unwrap();
        for gamma_deg in [0.0, -2.0] {
            let mut base = TrimSpec::level(alt, speed);
            base.gamma = f64::to_radians(gamma_deg);
            let what = format!("{name} gamma {gamma_deg}");
            // 1. At a load factor: n normal to the flight path is exact.
            let mut s = base.clone();
            s.manoeuvre = Manoeuvre::TurnLoadFactor { load_factor: 1.5 };
            let t_n = trim(&ctx, s).unwrap();
            check(&name, &format!("{what} 1.5 g turn"), &t_n);
            let (w_id, n_id, ay) = turn_identities(&ctx, &t_n);
            let w_n = t_n.state_dot[fq::eom::idx::PSI];
            let phi_n = var(&t_n, "phi");
            worst[0] = worst[0].max((w_id - w_n).abs() / w_n);
            worst[1] = worst[1].max((n_id - 1.5).abs());
            worst[2] = worst[2].max(ay.abs());
            assert!((n_id - 1.5).abs() < LOAD_FACTOR_TOL, "{what}: n {n_id}");
            assert!(
                (w_id - w_n).abs() < TURN_RATE_IDENTITY_TOL * w_n,
                "{what}: psidot {w_n} vs {w_id}"
            );
            // bank = acos(1/n) is the α = 0 approximation only: in level flight the exact
            // bank differs (0.3° on the box wing at α 9°).
            assert!(
                gamma_deg != 0.0 || (phi_n - (1.0f64 / 1.5).acos()).abs() > 1e-4,
                "{what}: bank {phi_n} equals acos(1/n)"
            );
            // 2. At that bank: the same turn rate and load factor.
            let mut s = base.clone();
            s.manoeuvre = Manoeuvre::Turn {
                bank: phi_n,
                rate: None,
            };
            let t_b = trim(&ctx, s).unwrap();
            check(&name, &format!("{what} bank turn"), &t_b);
            let w_b = var(&t_b, "turn_rate");
            let (w_id, n_id, ay) = turn_identities(&ctx, &t_b);
            worst[0] = worst[0].max((w_id - w_b).abs() / w_b);
            worst[2] = worst[2].max(ay.abs());
            assert!(ay.abs() < LATERAL_FORCE_TOL, "{what}: a_y/g {ay}");
            assert!(
                (w_b - w_n).abs() < TURN_RATE_IDENTITY_TOL * w_n,
                "{what}: rate {w_b} vs {w_n}"
            );
            assert!(
                (w_id - w_b).abs() < TURN_RATE_IDENTITY_TOL * w_b,
                "{what}: bank turn psidot {w_b} vs {w_id} (load-factor turn {w_n})"
            );
            assert!(
                (n_id - 1.5).abs() < TURN_RATE_IDENTITY_TOL,
                "{what}: n {n_id}"
            );
            // 3. At that turn rate: the same bank.
            let mut s = base.clone();
            s.manoeuvre = Manoeuvre::TurnRate { rate: w_n };
            let t_w = trim(&ctx, s).unwrap();
            check(&name, &format!("{what} rate turn"), &t_w);
            let phi_w = var(&t_w, "phi");
            assert!(
                (phi_w - phi_n).abs() < TURN_RATE_IDENTITY_TOL,
                "{what}: bank {phi_w} vs {phi_n}"
            );
            assert!(
                (t_w.state_dot[fq::eom::idx::PSI] - w_n).abs() < 1e-12,
                "{what}: psidot"
            );
            let (_, _, ay) = turn_identities(&ctx, &t_w);
            worst[2] = worst[2].max(ay.abs());
            assert!(ay.abs() < LATERAL_FORCE_TOL, "{what}: a_y/g {ay}");
        }
    }
    println!(
        "worst: turn-rate identity {:.1e} relative, load factor {:.1e}, lateral specific force {:.1e} g",
        worst[0], worst[1], worst[2]
    );
}

#[test]
fn impossible_requests_end_in_cannot_trim() {
    let ac = Aircraft::load(&common::repo("data/boxwing.xml")).unwrap();
    let ctx = Context::new(&ac).unwrap();
    // Faster than the thrust allows: 450 m/s at sea level (the reconstruction has no drag
    // rise, so it takes this much; 400 m/s still trims).
    let t = trim(&ctx, TrimSpec::level(0.0, SpeedSpec::Tas(450.0))).unwrap();
    assert!(
        !t.converged(),
        "450 m/s at sea level should not trim: {}",
        t.diagnostics()
    );
    assert!(matches!(
        t.status,
        TrimStatus::Saturated { .. } | TrimStatus::NoEquilibrium | TrimStatus::IterationLimit
    ));
    assert!(
        t.worst_residual()
            .is_some_and(|r| r.scaled.abs() > RESIDUAL)
    );
    // A descent steeper than the glide at idle (L/D 23 gives about −2.5°, data/boxwing/README.md).
    let mut s = TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76));
    s.gamma = -6f64.to_radians();
    let t = trim(&ctx, s).unwrap();
    assert!(
        matches!(&t.status, TrimStatus::Saturated { variables } if variables.iter().any(|v| v == "throttle_cmd")),
        "{}",
        t.diagnostics()
    );
    // A climb the aircraft cannot hold.
    let mut s = TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76));
    s.gamma = 25f64.to_radians();
    let t = trim(&ctx, s).unwrap();
    assert!(!t.converged(), "a 25 deg climb should not trim");
    // Slower than the lift (or the alpha range of the model) allows.
    let t = trim(&ctx, TrimSpec::level(12_880.0, SpeedSpec::Cas(60.0 * KT))).unwrap();
    assert!(!t.converged(), "60 kt CAS at 12.9 km should not trim");
    // A failed trim never feeds a Level.
    let c = fq::criteria::CriteriaSet::default_mil_f_8785c().unwrap();
    let r = fq::pipeline::analyse_trim(&ctx, t, &c, &Default::default());
    // the error carries the solver's status, not only its text
    match r {
        Err(fq::Error::Trim(f)) => {
            assert!(
                !matches!(f.status, fq::trim::TrimStatus::Converged),
                "{f:?}"
            );
            assert!(
                f.diagnostics.contains("residuals (scaled; SI)"),
                "{}",
                f.diagnostics
            );
        }
        other => panic!("expected a trim failure, got {other:?}"),
    }
}

/// The bound on a held lateral residual (scaled): the solver holds the lateral unknowns
/// only while v̇, ṗ and ṙ stay within its end game's margin, CHORD_MARGIN (1e-3) times
/// the tolerance (1e-10) (`trim::solver`).
const HELD_LATERAL_RESIDUAL: f64 = 1e-13;

/// Level, a 2° climb and a 1.2 g pull-up of `ac` trim with the aileron, rudder and
/// sideslip at exactly 0 and the lateral residuals within [`HELD_LATERAL_RESIDUAL`].
fn assert_trims_exactly_symmetric(name: &str, ac: &Aircraft, alt: f64, speed: SpeedSpec) {
    let ctx = Context::new(ac).unwrap();
    let base = TrimSpec::level(alt, speed);
    let mut climb = base.clone();
    climb.gamma = 2f64.to_radians();
    let mut pullup = base.clone();
    pullup.manoeuvre = Manoeuvre::Pullup { load_factor: 1.2 };
    for (what, s) in [
        ("level", base),
        ("climb 2 deg", climb),
        ("pull-up 1.2 g", pullup),
    ] {
        let t = trim(&ctx, s).unwrap();
        check(name, what, &t);
        for v in ["aileron_cmd", "rudder_cmd", "beta"] {
            assert_eq!(var(&t, v), 0.0, "{name} {what}: {v}");
        }
        for r in t
            .residuals
            .iter()
            .filter(|r| ["v_dot", "p_dot", "r_dot"].contains(&r.name))
        {
            assert!(
                r.scaled.abs() <= HELD_LATERAL_RESIDUAL,
                "{name} {what}: {} = {:e}",
                r.name,
                r.scaled
            );
        }
    }
}

/// A straight flight or pull-up on wings level of a symmetric model trims for its
/// longitudinal unknowns alone (`trim::solver`): the aileron, rudder and sideslip are held
/// at exactly 0, and the lateral residuals there, what the model gives at zero, stay
/// within the hold's condition ([`HELD_LATERAL_RESIDUAL`]): the box wing, and the 737,
/// A320 and global5000 with the JSBSim package (required in CI, as in the tests above).
#[test]
fn a_symmetric_flight_trims_exactly_symmetric() {
    for (name, ac, alt, speed) in models() {
        assert_trims_exactly_symmetric(&name, &ac, alt, speed);
    }
}

/// The f16 is the case the hold is for: from its first guess the mean slopes of its kinks
/// at zero aileron moved the lateral unknowns off zero and back, its trim took a second
/// Jacobian, and ended 1e-20 off symmetry (this test fails so). Where the model is not
/// symmetric the hold does not apply and the trim solves the lateral balance: the c172x's
/// propeller torque needs aileron and rudder (and an engine out needs rudder, above).
#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the jsbsim venv: scripts/setup_venv.sh, then touch build.rs"
)]
fn the_f16_trims_exactly_symmetric_and_the_c172x_does_not() {
    let Some(root) = common::jsbsim_root_or_skip("trim_types") else {
        return;
    };
    let f16 = Aircraft::load(&root.join("aircraft/f16/f16.xml")).unwrap();
    assert_trims_exactly_symmetric("f16", &f16, 20_000.0 * FT, SpeedSpec::Mach(0.7));
    let ac = Aircraft::load(&root.join("aircraft/c172x/c172x.xml")).unwrap();
    let ctx = Context::new(&ac).unwrap();
    let t = trim(
        &ctx,
        TrimSpec::level(5000.0 * FT, SpeedSpec::Tas(185.0 * FT)),
    )
    .unwrap();
    check("c172x", "level", &t);
    assert!(
        var(&t, "aileron_cmd").abs() > 1e-3,
        "c172x: torque needs aileron"
    );
    assert!(
        var(&t, "rudder_cmd").abs() > 1e-3,
        "c172x: torque needs rudder"
    );
}

/// The trim's Levenberg–Marquardt columns from one steady pass with a lane per unknown
/// (`Problem::jacobian_directions`) against the same columns chained from the model's
/// sixteen-lane Jacobian (`Problem::jacobian_exact_kinked`): the same derivatives,
/// rounded differently (a forward-mode pass along each unknown's direction, against the
/// Jacobian's lanes summed along it). Measured worst 5.1e-16 of a column's largest
/// residual derivative (f16, c172x, 737, box wing; at the first guess and at the trim).
const DIRECTIONS_AGREE: f64 = 2e-15;

fn assert_directions_agree(name: &str, ac: &Aircraft, spec: TrimSpec) {
    let ctx = Context::new(ac).unwrap();
    let t = trim(&ctx, spec.clone()).unwrap();
    check(name, "level", &t);
    let p = fq::trim::Problem::new(&ctx, spec).unwrap();
    let solved: Vec<f64> = t.variables.iter().map(|v| v.value).collect();
    for (at, z) in [
        ("first guess", p.initial_guess(3f64.to_radians(), 0.6)),
        ("trim", solved),
    ] {
        let mut ws = ac.workspace();
        // the solver's setting (an FCS that reads accelerations reads the steady load's)
        ws.steady = true;
        let (dir, dir_kinked) = p
            .jacobian_directions(&mut ws, &z)
            .unwrap_or_else(|| panic!("{name} {at}: no pass with a lane per unknown"));
        let (chain, chain_kinked) = p.jacobian_exact_kinked(&mut ws, &z).unwrap();
        let mut worst: f64 = 0.0;
        for (k, (a, b)) in dir.iter().zip(&chain).enumerate() {
            let size = b.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
            for (x, y) in a.iter().zip(b) {
                worst = worst.max((x - y).abs() / size);
            }
            // a direction that meets a kink moves a kinked lane of the chained Jacobian
            assert!(
                !dir_kinked[k] || chain_kinked[k],
                "{name} {at}: unknown {k} kinked by direction only"
            );
        }
        assert!(
            worst < DIRECTIONS_AGREE,
            "{name} {at}: columns differ by {worst:e}"
        );
        println!(
            "{name} {at}: worst {worst:.1e}, kinked {dir_kinked:?} (chained {chain_kinked:?})"
        );
    }
}

#[test]
fn the_trim_columns_by_direction_are_the_chained_ones() {
    let bw = Aircraft::load(&common::repo("data/boxwing.xml")).unwrap();
    assert_directions_agree(
        "boxwing",
        &bw,
        TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76)),
    );
}

#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the jsbsim venv: scripts/setup_venv.sh, then touch build.rs"
)]
fn the_trim_columns_by_direction_are_the_chained_ones_on_jsbsim_aircraft() {
    let Some(root) = common::jsbsim_root_or_skip("trim_types") else {
        return;
    };
    for (n, spec) in [
        ("f16", TrimSpec::level(20_000.0 * FT, SpeedSpec::Mach(0.7))),
        (
            "c172x",
            TrimSpec::level(5000.0 * FT, SpeedSpec::Tas(185.0 * FT)),
        ),
        ("737", TrimSpec::level(30_000.0 * FT, SpeedSpec::Mach(0.78))),
    ] {
        let ac = Aircraft::load(&root.join(format!("aircraft/{n}/{n}.xml"))).unwrap();
        assert_directions_agree(n, &ac, spec);
    }
}
