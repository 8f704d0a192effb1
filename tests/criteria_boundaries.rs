//! Every bound of the MIL-F-8785C criteria data: a value just inside and just
//! outside each bound gives the Level the specification gives.
//!
//! The numbers are typed here from the specification (via the research digest
//! "MIL-F-8785C requirements" (a reference note beside the seeds), which cites paragraph, table/figure and
//! page of the EverySpec scan), not read from `criteria/mil-f-8785c.toml`, so a
//! transcription error in the data file makes these tests fail.
use fq::criteria::{
    AircraftClass, AircraftClass::*, Category, Category::*, CriteriaSet, FlightPhase, ModeValues,
    Oscillation, assess, assess_phase,
};
use std::f64::consts::LN_2;

/// "Just inside / just outside" a bound: relative offset (absolute for a bound of 0).
const EPS_REL: f64 = 1e-6;
/// Tolerance on margins computed by hand from the spec numbers.
const MARGIN_TOL: f64 = 1e-9;

const ALL_CLASSES: &[AircraftClass] = &[I, IIL, IIC, III, IV];

fn above(b: f64) -> f64 {
    b + EPS_REL * b.abs().max(1.0)
}
fn below(b: f64) -> f64 {
    b - EPS_REL * b.abs().max(1.0)
}

fn set() -> CriteriaSet {
    CriteriaSet::default_mil_f_8785c().expect("the embedded MIL-F-8785C file loads")
}

fn osc(wn: f64, zeta: f64) -> Option<Oscillation> {
    Some(Oscillation { wn_rad_s: wn, zeta })
}

// Builders: ModeValues that set one quantity.
fn sp_zeta(z: f64) -> ModeValues {
    ModeValues {
        short_period: osc(3.0, z),
        n_alpha_g_per_rad: Some(20.0),
        ..Default::default()
    }
}
fn sp_omega(w: f64) -> ModeValues {
    ModeValues {
        short_period: osc(w, 0.5),
        n_alpha_g_per_rad: Some(20.0),
        ..Default::default()
    }
}
fn sp_cap(c: f64) -> ModeValues {
    // CAP = omega^2 / (n/alpha) with n/alpha = 10 g/rad.
    ModeValues {
        short_period: osc((c * 10.0).sqrt(), 0.5),
        n_alpha_g_per_rad: Some(10.0),
        ..Default::default()
    }
}
fn sp_nalpha(n: f64) -> ModeValues {
    ModeValues {
        short_period: osc(2.0, 0.5),
        n_alpha_g_per_rad: Some(n),
        ..Default::default()
    }
}
fn ph_zeta(z: f64) -> ModeValues {
    ModeValues {
        phugoid: osc(0.07, z),
        ..Default::default()
    }
}
fn ph_t2(t2: f64) -> ModeValues {
    // T2 = ln2 / (-zeta omega_n)  (MIL-F-8785C 6.2.1, p. 71).
    let wn = 0.07;
    ModeValues {
        phugoid: osc(wn, -LN_2 / (t2 * wn)),
        ..Default::default()
    }
}
fn dr_zeta(z: f64) -> ModeValues {
    ModeValues {
        dutch_roll: osc(1.5, z),
        ..Default::default()
    }
}
fn dr_zw(x: f64) -> ModeValues {
    ModeValues {
        dutch_roll: osc(2.0, x / 2.0),
        ..Default::default()
    }
}
fn dr_omega(w: f64) -> ModeValues {
    ModeValues {
        dutch_roll: osc(w, 0.3),
        ..Default::default()
    }
}
fn roll_tau(t: f64) -> ModeValues {
    ModeValues {
        roll_time_constant_s: Some(t),
        ..Default::default()
    }
}
fn spiral_t2(t2: f64) -> ModeValues {
    // T2 = ln2 / lambda for a divergent first-order mode.
    ModeValues {
        spiral_eigenvalue: Some(LN_2 / t2),
        ..Default::default()
    }
}
fn rs_zw(x: f64) -> ModeValues {
    ModeValues {
        roll_spiral: osc(1.0, x),
        ..Default::default()
    }
}

fn level_of(
    set: &CriteriaSet,
    class: AircraftClass,
    cat: Category,
    phase: Option<FlightPhase>,
    v: &ModeValues,
    mode: &str,
    quantity: &str,
) -> Option<u8> {
    let a = assess_phase(set, class, cat, phase, v);
    let hits: Vec<_> = a
        .entries
        .iter()
        .filter(|e| e.mode == mode && e.quantity == quantity)
        .collect();
    assert_eq!(
        hits.len(),
        1,
        "exactly one {mode}.{quantity} entry for {class} {cat}: {hits:?}"
    );
    hits[0].level
}

/// One bound: where the number is in the spec, and the Levels either side of it.
struct Case {
    cite: &'static str,
    classes: &'static [AircraftClass],
    categories: &'static [Category],
    mode: &'static str,
    quantity: &'static str,
    build: fn(f64) -> ModeValues,
    bound: f64,
    is_min: bool,
    inside: u8,
    outside: u8,
}

fn check(cases: &[Case]) {
    let set = set();
    for c in cases {
        let (inside, outside) = if c.is_min {
            (above(c.bound), below(c.bound))
        } else {
            (below(c.bound), above(c.bound))
        };
        for &class in c.classes {
            for &cat in c.categories {
                let li = level_of(
                    &set,
                    class,
                    cat,
                    None,
                    &(c.build)(inside),
                    c.mode,
                    c.quantity,
                );
                let lo = level_of(
                    &set,
                    class,
                    cat,
                    None,
                    &(c.build)(outside),
                    c.mode,
                    c.quantity,
                );
                assert_eq!(
                    li,
                    Some(c.inside),
                    "{}: {}.{} = {inside} (just inside {}) for Class {class} Cat {cat}",
                    c.cite,
                    c.mode,
                    c.quantity,
                    c.bound
                );
                assert_eq!(
                    lo,
                    Some(c.outside),
                    "{}: {}.{} = {outside} (just outside {}) for Class {class} Cat {cat}",
                    c.cite,
                    c.mode,
                    c.quantity,
                    c.bound
                );
            }
        }
    }
}

macro_rules! case {
    ($cite:expr, $classes:expr, $cats:expr, $mode:expr, $q:expr, $build:expr, $bound:expr, $side:ident, $in:expr, $out:expr) => {
        Case {
            cite: $cite,
            classes: $classes,
            categories: $cats,
            mode: $mode,
            quantity: $q,
            build: $build,
            bound: $bound,
            is_min: stringify!($side) == "min",
            inside: $in,
            outside: $out,
        }
    };
}

#[test]
fn phugoid_3_2_1_2() {
    const P: &str = "MIL-F-8785C 3.2.1.2, p. 12";
    check(&[
        case!(
            P,
            ALL_CLASSES,
            &[A, B, C],
            "phugoid",
            "zeta",
            ph_zeta,
            0.04,
            min,
            1,
            2
        ),
        // zeta_p >= 0 for Level 2; Level 3 is judged on T2 only (the zeta entry has no Level 3 bound).
        case!(
            P,
            ALL_CLASSES,
            &[A, B, C],
            "phugoid",
            "zeta",
            ph_zeta,
            0.0,
            min,
            2,
            3
        ),
        // Level 3: T2 >= 55 s; T2 adds nothing at Levels 1 and 2.
        case!(
            P,
            ALL_CLASSES,
            &[A, B, C],
            "phugoid",
            "t_double",
            ph_t2,
            55.0,
            min,
            1,
            4
        ),
    ]);
}

#[test]
fn short_period_damping_3_2_2_1_2_table_iv() {
    const T: &str = "MIL-F-8785C 3.2.2.1.2, Table IV, p. 13";
    let sp = "short_period";
    check(&[
        // Categories A and C: L1 0.35-1.30, L2 0.25-2.00, L3 >= 0.15 (no maximum).
        case!(
            T,
            ALL_CLASSES,
            &[A, C],
            sp,
            "zeta",
            sp_zeta,
            0.35,
            min,
            1,
            2
        ),
        case!(
            T,
            ALL_CLASSES,
            &[A, C],
            sp,
            "zeta",
            sp_zeta,
            1.30,
            max,
            1,
            2
        ),
        case!(
            T,
            ALL_CLASSES,
            &[A, C],
            sp,
            "zeta",
            sp_zeta,
            0.25,
            min,
            2,
            3
        ),
        case!(
            T,
            ALL_CLASSES,
            &[A, C],
            sp,
            "zeta",
            sp_zeta,
            2.00,
            max,
            2,
            3
        ),
        case!(
            T,
            ALL_CLASSES,
            &[A, C],
            sp,
            "zeta",
            sp_zeta,
            0.15,
            min,
            3,
            4
        ),
        // Category B: L1 0.30-2.00, L2 0.20-2.00, L3 >= 0.15.
        case!(T, ALL_CLASSES, &[B], sp, "zeta", sp_zeta, 0.30, min, 1, 2),
        case!(T, ALL_CLASSES, &[B], sp, "zeta", sp_zeta, 2.00, max, 1, 3),
        case!(T, ALL_CLASSES, &[B], sp, "zeta", sp_zeta, 0.20, min, 2, 3),
        case!(T, ALL_CLASSES, &[B], sp, "zeta", sp_zeta, 0.15, min, 3, 4),
    ]);
}

#[test]
fn short_period_frequency_3_2_2_1_1_figure_1_category_a() {
    const F: &str = "MIL-F-8785C 3.2.2.1.1, Figure 1, p. 14";
    let sp = "short_period";
    check(&[
        // CAP lines printed at the right edge: 0.28 / 3.6 (Level 1), 0.16 / 10.0 (Level 2), 0.16 (Level 3).
        case!(F, ALL_CLASSES, &[A], sp, "cap", sp_cap, 0.28, min, 1, 2),
        case!(F, ALL_CLASSES, &[A], sp, "cap", sp_cap, 3.6, max, 1, 2),
        case!(F, ALL_CLASSES, &[A], sp, "cap", sp_cap, 0.16, min, 2, 4),
        case!(F, ALL_CLASSES, &[A], sp, "cap", sp_cap, 10.0, max, 2, 3),
        // Horizontal floors: omega_nsp >= 1.0 (Level 1), >= 0.6 (Level 2), none for Level 3.
        case!(
            F,
            ALL_CLASSES,
            &[A],
            sp,
            "omega_n",
            sp_omega,
            1.0,
            min,
            1,
            2
        ),
        case!(
            F,
            ALL_CLASSES,
            &[A],
            sp,
            "omega_n",
            sp_omega,
            0.6,
            min,
            2,
            3
        ),
    ]);
}

#[test]
fn short_period_frequency_3_2_2_1_1_figure_2_category_b() {
    const F: &str = "MIL-F-8785C 3.2.2.1.1, Figure 2, p. 15";
    let sp = "short_period";
    check(&[
        case!(F, ALL_CLASSES, &[B], sp, "cap", sp_cap, 0.085, min, 1, 2),
        case!(F, ALL_CLASSES, &[B], sp, "cap", sp_cap, 3.6, max, 1, 2),
        case!(F, ALL_CLASSES, &[B], sp, "cap", sp_cap, 0.038, min, 2, 4),
        case!(F, ALL_CLASSES, &[B], sp, "cap", sp_cap, 10.0, max, 2, 3),
    ]);
    // Figure 2 has no omega or n/alpha floors: no such entries in Category B.
    let set = set();
    let a = assess(&set, III, B, &sp_omega(0.01));
    assert!(
        a.entries
            .iter()
            .all(|e| !(e.mode == sp && (e.quantity == "omega_n" || e.quantity == "n_alpha")))
    );
}

#[test]
fn short_period_frequency_3_2_2_1_1_figure_3_category_c() {
    const F: &str = "MIL-F-8785C 3.2.2.1.1, Figure 3, p. 16";
    const FM: &str = "MIL-F-8785C 3.2.2.1.1, Figure 3, p. 16 (floor measured from the figure, digest section 3.1)";
    let sp = "short_period";
    let small: &[AircraftClass] = &[I, IIC, IV];
    let large: &[AircraftClass] = &[IIL, III];
    check(&[
        case!(F, ALL_CLASSES, &[C], sp, "cap", sp_cap, 0.16, min, 1, 2),
        case!(F, ALL_CLASSES, &[C], sp, "cap", sp_cap, 3.6, max, 1, 2),
        case!(F, ALL_CLASSES, &[C], sp, "cap", sp_cap, 0.096, min, 2, 4),
        case!(F, ALL_CLASSES, &[C], sp, "cap", sp_cap, 10.0, max, 2, 3),
        // Classes I, II-C, IV: omega >= 0.87 (L1, measured), >= 0.6 (L2), > 0.6 (L3, printed note).
        case!(FM, small, &[C], sp, "omega_n", sp_omega, 0.87, min, 1, 2),
        case!(F, small, &[C], sp, "omega_n", sp_omega, 0.6, min, 2, 4),
        // n/alpha >= 2.7 (L1) and >= 1.7 (L2), both measured; Level 3 extends below n/alpha = 1.
        case!(FM, small, &[C], sp, "n_alpha", sp_nalpha, 2.7, min, 1, 2),
        case!(FM, small, &[C], sp, "n_alpha", sp_nalpha, 1.7, min, 2, 3),
        // Classes II-L, III: omega >= 0.7 (L1), >= 0.4 (L2), no L3 floor; n/alpha >= 2.0 (L1), >= 1.0 (L2).
        case!(FM, large, &[C], sp, "omega_n", sp_omega, 0.7, min, 1, 2),
        case!(FM, large, &[C], sp, "omega_n", sp_omega, 0.4, min, 2, 3),
        case!(FM, large, &[C], sp, "n_alpha", sp_nalpha, 2.0, min, 1, 2),
        case!(FM, large, &[C], sp, "n_alpha", sp_nalpha, 1.0, min, 2, 3),
    ]);
}

#[test]
fn dutch_roll_3_3_1_1_table_vi() {
    const T: &str = "MIL-F-8785C 3.3.1.1, Table VI, p. 22";
    let dr = "dutch_roll";
    let i_iv: &[AircraftClass] = &[I, IV];
    let ii_iii: &[AircraftClass] = &[IIL, IIC, III];
    let small_c: &[AircraftClass] = &[I, IIC, IV];
    let large_c: &[AircraftClass] = &[IIL, III];
    check(&[
        // Min zeta_d: A 0.19, B and C 0.08 (Level 1); 0.02 (Level 2); 0 (Level 3).
        case!(T, ALL_CLASSES, &[A], dr, "zeta", dr_zeta, 0.19, min, 1, 2),
        case!(
            T,
            ALL_CLASSES,
            &[B, C],
            dr,
            "zeta",
            dr_zeta,
            0.08,
            min,
            1,
            2
        ),
        case!(
            T,
            ALL_CLASSES,
            &[A, B, C],
            dr,
            "zeta",
            dr_zeta,
            0.02,
            min,
            2,
            3
        ),
        case!(
            T,
            ALL_CLASSES,
            &[A, B, C],
            dr,
            "zeta",
            dr_zeta,
            0.0,
            min,
            3,
            4
        ),
        // Min zeta_d omega_nd: A 0.35; B 0.15; C I/II-C/IV 0.15; C II-L/III 0.10 (Level 1);
        // 0.05 (Level 2); '-' (Level 3, read as 0).
        case!(
            T,
            ALL_CLASSES,
            &[A],
            dr,
            "zeta_omega_n",
            dr_zw,
            0.35,
            min,
            1,
            2
        ),
        case!(
            T,
            ALL_CLASSES,
            &[B],
            dr,
            "zeta_omega_n",
            dr_zw,
            0.15,
            min,
            1,
            2
        ),
        case!(T, small_c, &[C], dr, "zeta_omega_n", dr_zw, 0.15, min, 1, 2),
        case!(T, large_c, &[C], dr, "zeta_omega_n", dr_zw, 0.10, min, 1, 2),
        case!(
            T,
            ALL_CLASSES,
            &[A, B, C],
            dr,
            "zeta_omega_n",
            dr_zw,
            0.05,
            min,
            2,
            3
        ),
        // Min omega_nd: A I/IV 1.0, A II/III 0.4, B all 0.4, C I/II-C/IV 1.0, C II-L/III 0.4 (L1); 0.4 (L2, L3).
        case!(T, i_iv, &[A], dr, "omega_n", dr_omega, 1.0, min, 1, 2),
        case!(T, i_iv, &[A], dr, "omega_n", dr_omega, 0.4, min, 2, 4),
        case!(T, ii_iii, &[A], dr, "omega_n", dr_omega, 0.4, min, 1, 4),
        case!(
            T,
            ALL_CLASSES,
            &[B],
            dr,
            "omega_n",
            dr_omega,
            0.4,
            min,
            1,
            4
        ),
        case!(T, small_c, &[C], dr, "omega_n", dr_omega, 1.0, min, 1, 2),
        case!(T, small_c, &[C], dr, "omega_n", dr_omega, 0.4, min, 2, 4),
        case!(T, large_c, &[C], dr, "omega_n", dr_omega, 0.4, min, 1, 4),
    ]);
}

#[test]
fn dutch_roll_table_vi_minimums_are_strict() {
    // 3.3.1.1 (p. 21-22): omega_nd and zeta_d "shall exceed the minimum values in table VI".
    let set = set();
    let at = level_of(&set, III, B, None, &dr_omega(0.4), "dutch_roll", "omega_n");
    assert_eq!(
        at,
        Some(4),
        "omega_nd = 0.4 exactly does not exceed 0.4 (Table VI, p. 22)"
    );
}

#[test]
fn dutch_roll_co_ga_row_for_class_iv() {
    // Table VI, p. 22, Level 1, Category A (CO and GA), Class IV: min zeta_d 0.4, zeta_d omega_nd '-', omega_nd 1.0.
    let set = set();
    let co = Some(FlightPhase::CO);
    assert_eq!(
        level_of(&set, IV, A, co, &dr_zeta(above(0.4)), "dutch_roll", "zeta"),
        Some(1)
    );
    assert_eq!(
        level_of(&set, IV, A, co, &dr_zeta(below(0.4)), "dutch_roll", "zeta"),
        Some(2)
    );
    // Without the phase the general Category A row (0.19) applies.
    assert_eq!(
        level_of(&set, IV, A, None, &dr_zeta(0.3), "dutch_roll", "zeta"),
        Some(1)
    );
    // zeta_d omega_nd has no Level 1 minimum in CO/GA, 0.05 at Level 2.
    assert_eq!(
        level_of(&set, IV, A, co, &dr_zw(0.06), "dutch_roll", "zeta_omega_n"),
        Some(1)
    );
    assert_eq!(
        level_of(&set, IV, A, co, &dr_zw(0.04), "dutch_roll", "zeta_omega_n"),
        Some(3)
    );
    // The CO/GA row is for Class IV only: Class I in CO keeps the general row.
    assert_eq!(
        level_of(&set, I, A, co, &dr_zeta(0.3), "dutch_roll", "zeta"),
        Some(1)
    );
}

#[test]
fn dutch_roll_phi_beta_increment() {
    // 3.3.1.1, p. 22: when omega_nd^2 |phi/beta|_d > 20 (rad/s)^2 the minimum zeta_d omega_nd is
    // increased by 0.014 (L1), 0.009 (L2), 0.005 (L3) times (omega_nd^2 |phi/beta|_d - 20).
    // omega = 2 rad/s, |phi/beta| = 10: omega^2 |phi/beta| = 40, excess 20.
    let set = set();
    let excess = 2.0f64 * 2.0 * 10.0 - 20.0;
    let l1 = 0.15 + 0.014 * excess; // Category B base 0.15 (Table VI)
    let l2 = 0.05 + 0.009 * excess;
    let l3 = 0.0 + 0.005 * excess;
    let v = |zw: f64| ModeValues {
        dutch_roll: osc(2.0, zw / 2.0),
        phi_beta: Some(10.0),
        ..Default::default()
    };
    for (bound, inside, outside) in [(l1, 1, 2), (l2, 2, 3), (l3, 3, 4)] {
        assert_eq!(
            level_of(
                &set,
                IIL,
                B,
                None,
                &v(above(bound)),
                "dutch_roll",
                "zeta_omega_n"
            ),
            Some(inside)
        );
        assert_eq!(
            level_of(
                &set,
                IIL,
                B,
                None,
                &v(below(bound)),
                "dutch_roll",
                "zeta_omega_n"
            ),
            Some(outside)
        );
    }
    // At omega^2 |phi/beta| <= 20 nothing changes: omega 2, |phi/beta| 5 -> 20.
    let v20 = ModeValues {
        dutch_roll: osc(2.0, above(0.15) / 2.0),
        phi_beta: Some(5.0),
        ..Default::default()
    };
    assert_eq!(
        level_of(&set, IIL, B, None, &v20, "dutch_roll", "zeta_omega_n"),
        Some(1)
    );
}

#[test]
fn dutch_roll_class_iii_zeta_0_7_is_the_most_required() {
    // Table VI note *, p. 22: "a zeta_d of 0.7 is the maximum required for Class III".
    // Category A, omega 0.45, zeta 0.72: zeta omega = 0.324 < 0.35 (Level 1 min).
    let set = set();
    let v = ModeValues {
        dutch_roll: osc(0.45, 0.72),
        ..Default::default()
    };
    assert_eq!(
        level_of(&set, III, A, None, &v, "dutch_roll", "zeta_omega_n"),
        Some(1)
    );
    assert_eq!(
        level_of(&set, IIL, A, None, &v, "dutch_roll", "zeta_omega_n"),
        Some(2)
    );
    let v = ModeValues {
        dutch_roll: osc(0.45, 0.69),
        ..Default::default()
    };
    assert_eq!(
        level_of(&set, III, A, None, &v, "dutch_roll", "zeta_omega_n"),
        Some(2)
    );
}

#[test]
fn roll_mode_3_3_1_2_table_vii() {
    const T: &str = "MIL-F-8785C 3.3.1.2, Table VII, p. 23";
    let i_iv: &[AircraftClass] = &[I, IV];
    let ii_iii: &[AircraftClass] = &[IIL, IIC, III];
    let small_c: &[AircraftClass] = &[I, IIC, IV];
    let large_c: &[AircraftClass] = &[IIL, III];
    check(&[
        case!(T, i_iv, &[A], "roll", "tau", roll_tau, 1.0, max, 1, 2),
        case!(T, i_iv, &[A], "roll", "tau", roll_tau, 1.4, max, 2, 3),
        case!(T, ii_iii, &[A], "roll", "tau", roll_tau, 1.4, max, 1, 2),
        case!(T, ii_iii, &[A], "roll", "tau", roll_tau, 3.0, max, 2, 3),
        case!(
            T,
            ALL_CLASSES,
            &[B],
            "roll",
            "tau",
            roll_tau,
            1.4,
            max,
            1,
            2
        ),
        case!(
            T,
            ALL_CLASSES,
            &[B],
            "roll",
            "tau",
            roll_tau,
            3.0,
            max,
            2,
            3
        ),
        case!(T, small_c, &[C], "roll", "tau", roll_tau, 1.0, max, 1, 2),
        case!(T, small_c, &[C], "roll", "tau", roll_tau, 1.4, max, 2, 3),
        case!(T, large_c, &[C], "roll", "tau", roll_tau, 1.4, max, 1, 2),
        case!(T, large_c, &[C], "roll", "tau", roll_tau, 3.0, max, 2, 3),
        case!(
            T,
            ALL_CLASSES,
            &[A, B, C],
            "roll",
            "tau",
            roll_tau,
            10.0,
            max,
            3,
            4
        ),
    ]);
    // "no greater than": tau_R equal to the maximum meets it.
    let set = set();
    assert_eq!(
        level_of(&set, III, B, None, &roll_tau(1.4), "roll", "tau"),
        Some(1)
    );
}

#[test]
fn spiral_3_3_1_3_table_viii() {
    const T: &str = "MIL-F-8785C 3.3.1.3, Table VIII, p. 23";
    check(&[
        case!(
            T,
            ALL_CLASSES,
            &[A, C],
            "spiral",
            "t_double",
            spiral_t2,
            12.0,
            min,
            1,
            2
        ),
        case!(
            T,
            ALL_CLASSES,
            &[B],
            "spiral",
            "t_double",
            spiral_t2,
            20.0,
            min,
            1,
            2
        ),
        case!(
            T,
            ALL_CLASSES,
            &[A, B, C],
            "spiral",
            "t_double",
            spiral_t2,
            8.0,
            min,
            2,
            3
        ),
        case!(
            T,
            ALL_CLASSES,
            &[A, B, C],
            "spiral",
            "t_double",
            spiral_t2,
            4.0,
            min,
            3,
            4
        ),
    ]);
    // A convergent spiral meets Table VIII.
    let set = set();
    let v = ModeValues {
        spiral_eigenvalue: Some(-0.01),
        ..Default::default()
    };
    assert_eq!(
        level_of(&set, I, A, None, &v, "spiral", "t_double"),
        Some(1)
    );
}

#[test]
fn coupled_roll_spiral_3_3_1_4() {
    const P: &str = "MIL-F-8785C 3.3.1.4, p. 23";
    check(&[
        case!(
            P,
            ALL_CLASSES,
            &[B, C],
            "roll_spiral",
            "zeta_omega_n",
            rs_zw,
            0.5,
            min,
            1,
            2
        ),
        case!(
            P,
            ALL_CLASSES,
            &[B, C],
            "roll_spiral",
            "zeta_omega_n",
            rs_zw,
            0.3,
            min,
            2,
            3
        ),
        case!(
            P,
            ALL_CLASSES,
            &[B, C],
            "roll_spiral",
            "zeta_omega_n",
            rs_zw,
            0.15,
            min,
            3,
            4
        ),
    ]);
    // Not permitted in "more than gentle maneuvering" phases (CO, GA): applied to Category A.
    let set = set();
    assert_eq!(
        level_of(
            &set,
            IV,
            A,
            None,
            &rs_zw(0.9),
            "roll_spiral",
            "zeta_omega_n"
        ),
        Some(4)
    );
    // Absent: listed with no Level and a reason, not dropped.
    let a = assess(&set, IV, A, &ModeValues::default());
    let e = a
        .entries
        .iter()
        .find(|e| e.mode == "roll_spiral")
        .expect("roll-spiral entry listed");
    assert_eq!(e.level, None);
    assert!(e.reason.is_some());
}

#[test]
fn margins_are_signed_distances_to_the_binding_bound() {
    let set = set();
    // Category B short period zeta 0.36: Level 1 (Table IV, p. 13: 0.30-2.00); nearest bound min 0.30.
    let a = assess(&set, III, B, &sp_zeta(0.36));
    let e = a
        .entries
        .iter()
        .find(|e| e.id.starts_with("3.2.2.1.2"))
        .expect("Table IV entry");
    assert_eq!(e.level, Some(1));
    let m = e.margin.expect("finite margin");
    assert!((m - (0.36 - 0.30)).abs() < MARGIN_TOL, "margin {m}");
    let r = e.margin_ratio.expect("ratio");
    assert!((r - 0.06 / 0.30).abs() < MARGIN_TOL, "ratio {r}");
    assert!(
        e.binding_bound
            .as_deref()
            .is_some_and(|b| b.contains("Level 1 min") && b.contains("0.3"))
    );
    assert!(e.next_level_bound.is_none());

    // zeta 0.22: Level 2 (min 0.20); next Level needs min 0.30, short by 0.08.
    let a = assess(&set, III, B, &sp_zeta(0.22));
    let e = a
        .entries
        .iter()
        .find(|e| e.id.starts_with("3.2.2.1.2"))
        .expect("Table IV entry");
    assert_eq!(e.level, Some(2));
    assert!((e.margin.expect("margin") - 0.02).abs() < MARGIN_TOL);
    assert!(
        e.next_level_bound
            .as_deref()
            .is_some_and(|b| b.contains("Level 1 min") && b.contains("0.08"))
    );

    // zeta 0.10: worse than Level 3 (min 0.15): margin -0.05.
    let a = assess(&set, III, B, &sp_zeta(0.10));
    let e = a
        .entries
        .iter()
        .find(|e| e.id.starts_with("3.2.2.1.2"))
        .expect("Table IV entry");
    assert_eq!(e.level, Some(4));
    assert!((e.margin.expect("margin") + 0.05).abs() < MARGIN_TOL);

    // Roll tau 2.0 s, Category B: Level 2 (Table VII, p. 23: max 3.0), margin +1.0.
    let a = assess(&set, III, B, &roll_tau(2.0));
    let e = a
        .entries
        .iter()
        .find(|e| e.mode == "roll")
        .expect("roll entry");
    assert_eq!(e.level, Some(2));
    assert!((e.margin.expect("margin") - 1.0).abs() < MARGIN_TOL);
}

#[test]
fn nothing_is_dropped_when_modes_are_missing() {
    // Class III, Category B applicable requirements, by the spec: phugoid zeta and T2 (3.2.1.2),
    // CAP (Figure 2), zeta_sp (Table IV), Dutch roll zeta, zeta omega, omega (Table VI),
    // tau_R (Table VII), spiral T2 (Table VIII), roll-spiral (3.3.1.4): 10 entries.
    let set = set();
    let a = assess(&set, III, B, &ModeValues::default());
    assert_eq!(
        a.entries.len(),
        10,
        "{:#?}",
        a.entries.iter().map(|e| &e.id).collect::<Vec<_>>()
    );
    assert!(
        a.entries
            .iter()
            .all(|e| e.level.is_none() && e.reason.is_some())
    );
    assert_eq!(a.overall_level, None);
}

#[test]
fn divergent_modes_are_worse_than_level_3() {
    let set = set();
    // A divergent roll mode (negative time constant) cannot meet Table VII.
    assert_eq!(
        level_of(&set, I, A, None, &roll_tau(-2.0), "roll", "tau"),
        Some(4)
    );
    // A short period split into real roots with one unstable: no Level 3 damping (Table IV).
    let v = ModeValues {
        short_period_real: Some([-2.0, 0.3]),
        ..Default::default()
    };
    assert_eq!(
        level_of(&set, I, A, None, &v, "short_period", "zeta"),
        Some(4)
    );
    // Two stable real roots -1 and -4: equivalent zeta = 5/(2*2) = 1.25, Cat A Level 1 (max 1.30, Table IV).
    let v = ModeValues {
        short_period_real: Some([-1.0, -4.0]),
        ..Default::default()
    };
    assert_eq!(
        level_of(&set, I, A, None, &v, "short_period", "zeta"),
        Some(1)
    );
}
