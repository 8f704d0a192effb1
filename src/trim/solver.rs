//! A bounded Levenberg–Marquardt solver for the trim equations.
//!
//! Residuals are scaled to be dimensionless ([`Problem::scales`]); unknowns are
//! scaled by their range. Each step holds on its bound every unknown that the descent
//! direction would push out of the box (an active set) and solves for the others; the
//! step is projected onto the bounds. The Jacobian is exact
//! ([`Problem::jacobian_exact`], dual numbers) unless the context asks for finite
//! differences or the model gives no exact derivatives; then it is taken by central
//! differences (`fd::central`). A run whose exact steps stop lowering the cost goes on
//! with the columns through a kink by differences, then with every column by
//! differences, before it gives up (at a kink, such as a control on its clip, the exact
//! Jacobian's mean of the one-sided slopes can hold the iteration there); a new stage
//! that makes no progress on its first step, or a stalled step that holds a bound, moves
//! on at once. An unknown lying on its bound takes a one-sided column into the box
//! (there only the inside slope matters, and a clip in the model can make the exact one
//! zero). A straight flight or pull-up on wings level whose lateral residuals vanish with
//! the aileron, rudder and sideslip at zero (a symmetric model) is solved for its
//! longitudinal unknowns alone, those three held at exactly zero for as long as the
//! lateral residuals stay within 1e-3 of the tolerance (`run`). Several starting points
//! are tried when the first does not converge (cold start only). After each step of a cold run that lowered the cost, Broyden steps follow
//! on that step's Jacobian, corrected by each step's change of the residuals (`endgame`),
//! each one plain evaluation, for as long as each halves the largest residual; the next
//! exact Jacobian is taken where they stop. A warm start from a neighbour takes chord steps with the neighbour's
//! exact Jacobian first ([`solve_from`]). A model whose FCS reads accelerations is
//! evaluated as at a steady state (`Options::steady`): the accelerations are those of the
//! load that holds the state steady, in one pass, where its own evaluation solves a fixed
//! point; the result is confirmed with the model's own evaluation (`confirm`).

use super::{Problem, RESIDUALS, Residual, TrimPoint, TrimStatus, TrimVariable};
use nalgebra::{DMatrix, DVector};

/// Solver settings.
#[derive(Debug, Clone)]
pub struct Options {
    /// Scaled residual tolerance (every equation).
    pub tolerance: f64,
    /// Iteration limit per start.
    pub max_iterations: usize,
    /// Whether a cold run's steps are followed by Broyden steps (`endgame`); off, every
    /// step takes a fresh Jacobian (for comparison).
    pub endgame: bool,
    /// Whether the runs evaluate the model as at a steady state where it has such
    /// evaluations ([`crate::model::FlightModel::steady_evaluations`]; see `workspace`):
    /// an FCS that reads accelerations reads the steady load's in one pass. Off, every
    /// evaluation solves the model's fixed point (for comparison).
    pub steady: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tolerance: 1e-10,
            max_iterations: 100,
            endgame: true,
            steady: true,
        }
    }
}

struct Run {
    z: Vec<f64>,
    iterations: usize,
    status: TrimStatus,
    cost: f64,
}

fn scaled_residuals(
    p: &Problem,
    ws: &mut crate::model::Workspace,
    z: &[f64],
    eqs: &[usize],
    sc: &[f64; 9],
) -> Option<DVector<f64>> {
    let (r, _, _) = p.residuals_si(ws, z);
    let v = DVector::from_iterator(eqs.len(), eqs.iter().map(|&i| r[i] * sc[i]));
    v.iter().all(|x| x.is_finite()).then_some(v)
}

/// The scaled Jacobian (rows `eqs`, scaled by `sc`) from the SI residual columns of
/// [`Problem::jacobian_exact`].
fn scaled(cols: &[[f64; 9]], eqs: &[usize], sc: &[f64; 9]) -> DMatrix<f64> {
    DMatrix::from_fn(eqs.len(), cols.len(), |r, k| cols[k][eqs[r]] * sc[eqs[r]])
}

/// How a run takes its Jacobian; a run whose steps stall moves to the next.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum JacMode {
    /// Exact ([`Problem::jacobian_exact`]).
    Exact,
    /// Exact, with the columns through a kink at the point by central differences
    /// ([`Problem::jacobian_exact_kinked`]).
    ExactKinkedFd,
    /// Central differences for every column.
    Fd,
}

/// The scaled Jacobian at `z` in `mode` (central differences for every column when the
/// model gives no exact derivatives), and per unknown whether its exact column met a
/// kink at `z` (all false when no column is exact).
fn jacobian_kinked(
    p: &Problem,
    ws: &mut crate::model::Workspace,
    z: &[f64],
    eqs: &[usize],
    sc: &[f64; 9],
    mode: JacMode,
) -> Option<(DMatrix<f64>, Vec<bool>)> {
    let n = z.len();
    let mut j = DMatrix::zeros(eqs.len(), n);
    let mut by_fd = vec![true; n];
    let mut kinks = vec![false; n];
    if mode != JacMode::Fd
        && let Some((cols, kinked)) = p
            .jacobian_directions(ws, z)
            .or_else(|| p.jacobian_exact_kinked(ws, z))
    {
        let exact = scaled(&cols, eqs, sc);
        if exact.iter().all(|v| v.is_finite()) {
            j = exact;
            by_fd = if mode == JacMode::ExactKinkedFd {
                kinked.clone()
            } else {
                vec![false; n]
            };
            kinks = kinked;
        }
    }
    let mut zp = z.to_vec();
    for k in (0..n).filter(|&k| by_fd[k]) {
        let (lo, hi) = p.bounds[k];
        let h = 1e-6 * (hi - lo).max(1e-3);
        zp[k] = z[k] + h;
        let rp = scaled_residuals(p, ws, &zp, eqs, sc)?;
        zp[k] = z[k] - h;
        let rm = scaled_residuals(p, ws, &zp, eqs, sc)?;
        zp[k] = z[k];
        for (r, (&fp, &fm)) in rp.iter().zip(rm.iter()).enumerate() {
            j[(r, k)] = crate::fd::central(fp, fm, h);
        }
    }
    Some((j, kinks))
}

/// Whether unknown `k` at `zk` lies on its lower and on its upper bound, to `rel` of
/// its range.
fn bound_sides(p: &Problem, k: usize, zk: f64, rel: f64) -> (bool, bool) {
    let (lo, hi) = p.bounds[k];
    let tol = rel * (hi - lo);
    (zk <= lo + tol, zk >= hi - tol)
}

/// How close to a bound an unknown lies on it for the active set and the inward columns.
const ON_BOUND: f64 = 1e-12;

/// Whether unknown `k` at `zk` lies on a bound of its box (as the active set tests it).
fn on_bound(p: &Problem, k: usize, zk: f64) -> bool {
    let (lo, hi) = bound_sides(p, k, zk, ON_BOUND);
    lo || hi
}

/// The columns of the unknowns lying on a bound of their box whose exact column is zero
/// or met a kink (`kinked`), replaced by a one-sided difference into the box (`r` = the
/// scaled residuals at `z`); `false` if an evaluation is not finite.
///
/// On the bound only the derivative towards the inside of the box matters, and the
/// model often clips there too (a throttle command on 1 meets the FCS's clip at 1): the
/// exact derivative is then the clipped branch's, zero, or the mean of the two sides,
/// half the slope inside, and a Newton step that trusts it stays on the bound (the
/// c172x at 5000 ft, 185 ft/s from its first guess: the throttle column was zero at
/// 1). A smooth nonzero column is the inside slope already and is kept (an untrimmable
/// point's end holds three unknowns on their bounds: a difference each would be a
/// third more evaluations). A run that never reaches a bound is unchanged.
#[allow(clippy::too_many_arguments)]
fn inward_columns(
    p: &Problem,
    ws: &mut crate::model::Workspace,
    z: &[f64],
    r: &DVector<f64>,
    eqs: &[usize],
    sc: &[f64; 9],
    kinked: &[bool],
    j: &mut DMatrix<f64>,
) -> bool {
    let mut zp = z.to_vec();
    for k in 0..z.len() {
        let suspect =
            kinked.get(k).copied().unwrap_or(true) || j.column(k).iter().all(|v| *v == 0.0);
        if !on_bound(p, k, z[k]) || !suspect {
            continue;
        }
        let (lo, hi) = p.bounds[k];
        let mid = 0.5 * (lo + hi);
        let h = 1e-4 * (hi - lo).max(1e-3) * if z[k] > mid { -1.0 } else { 1.0 };
        zp[k] = z[k] + h;
        let Some(rp) = scaled_residuals(p, ws, &zp, eqs, sc) else {
            return false;
        };
        zp[k] = z[k];
        for (row, (&fp, &f0)) in rp.iter().zip(r.iter()).enumerate() {
            j[(row, k)] = (fp - f0) / h;
        }
    }
    true
}

fn project(p: &Problem, z: &mut [f64]) {
    for (k, zk) in z.iter_mut().enumerate() {
        let (lo, hi) = p.bounds[k];
        *zk = zk.clamp(lo, hi);
    }
}

/// Consecutive steps that lower the cost by less than [`STALL_REL`] (relative) after which
/// a run stops (or, with the exact Jacobian, switches to differences first). With at most
/// [`Options::max_iterations`] steps such a rate cannot reach the tolerance unless it
/// speeds up, which the Levenberg–Marquardt damping does within a step or two.
const STALL_STEPS: usize = 2;
/// See [`STALL_STEPS`].
const STALL_REL: f64 = 1e-6;

/// A symmetric flight's lateral balance ([`lateral_balance`]): the positions of its
/// unknowns, then of its equations.
type Lateral = (Vec<usize>, Vec<usize>);

/// The lateral balance of a flight that may be symmetric: the positions of the aileron,
/// rudder and sideslip among the unknowns, and of v̇, ṗ and ṙ among the equations (a
/// straight flight or pull-up on wings level, whose other unknowns and equations are
/// the longitudinal ones); `None` for any other problem (turns, a given sideslip).
fn lateral_balance(p: &Problem, eqs: &[usize]) -> Option<Lateral> {
    use super::Var;
    let vars: Vec<usize> = (0..p.vars.len())
        .filter(|&k| matches!(p.vars[k], Var::Aileron | Var::Rudder | Var::Beta))
        .collect();
    let rows: Vec<usize> = (0..eqs.len())
        .filter(|&i| matches!(eqs[i], 1 | 3 | 5))
        .collect();
    let longitudinal_rest = p
        .vars
        .iter()
        .all(|v| !matches!(v, Var::Phi | Var::TurnRate))
        && eqs.iter().all(|&e| e <= 6);
    (longitudinal_rest && vars.len() == 3 && rows.len() == 3).then_some((vars, rows))
}

/// Whether the lateral balance `lat` ([`lateral_balance`]) holds at `z` (residuals `r`)
/// as in symmetric flight: its unknowns exactly zero and its residuals within
/// [`CHORD_MARGIN`] of the tolerance, where the end game stops.
fn symmetric_at(lat: &Lateral, z: &[f64], r: &DVector<f64>, opt: &Options) -> bool {
    lat.0.iter().all(|&k| z[k] == 0.0) && lateral_small(lat, r, opt)
}

/// Whether the lateral residuals of `lat` in `r` are within [`CHORD_MARGIN`] of the
/// tolerance.
fn lateral_small(lat: &Lateral, r: &DVector<f64>, opt: &Options) -> bool {
    lat.1
        .iter()
        .all(|&i| r[i].abs() <= CHORD_MARGIN * opt.tolerance)
}

fn run(p: &Problem, ws: &mut crate::model::Workspace, z0: Vec<f64>, opt: &Options) -> Run {
    let eqs = p.equations();
    let sc = p.scales();
    let mut z = z0;
    project(p, &mut z);
    let Some(mut r) = scaled_residuals(p, ws, &z, &eqs, &sc) else {
        return Run {
            z,
            iterations: 0,
            status: TrimStatus::NonFinite,
            cost: f64::INFINITY,
        };
    };
    let mut cost = r.norm_squared();
    let mut lambda = 1e-3;
    let n = z.len();
    let mut stall = 0;
    // A symmetric flight of a symmetric model (the lateral unknowns zero, the lateral
    // residuals vanishing there) is solved for its longitudinal unknowns alone, the
    // lateral ones held at zero, for as long as the lateral residuals stay within
    // CHORD_MARGIN of the tolerance; a run that stalls so lets them go (and goes on as
    // any other). At zero the lateral columns meet the kinks of a symmetric model (an
    // |β|, the f16's differential tail about its elevator's breakpoint), whose mean
    // slopes couple them to the longitudinal equations: a step then moves them off zero
    // (the f16 at 20 000 ft, Mach 0.7 from its first guess: rudder -1.1e-3, β -5.9e-5),
    // the next one back across their kinks, and the end game stopped there for a second
    // Jacobian. Held, the f16 trims with one.
    let lateral = lateral_balance(p, &eqs);
    let mut sym = lateral.filter(|lat| symmetric_at(lat, &z, &r, opt));
    // when the exact Jacobian stops making progress, the columns through a kink by central
    // differences, then every column: at a kink the exact columns are the mean of the
    // one-sided slopes, which can hold the iteration on a control's clip (the c172x's
    // throttle at 5000 ft, 185 ft/s) or point it into a control limit that the
    // differences' wider stencil does not (the Boeing314 at 6000 ft, 110 KCAS). A run that
    // converges with exact columns alone is what it was before these stages existed.
    let mut mode = if p.ctx.jacobian == crate::eom::JacobianMethod::Exact {
        JacMode::Exact
    } else {
        JacMode::Fd
    };
    let mut it = 0;
    let mut finished = false;
    while it < opt.max_iterations {
        if r.amax() < opt.tolerance {
            break;
        }
        it += 1;
        let Some((mut j, kinked)) = jacobian_kinked(p, ws, &z, &eqs, &sc, mode) else {
            return Run {
                z,
                iterations: it,
                status: TrimStatus::NonFinite,
                cost,
            };
        };
        if mode != JacMode::Fd && !inward_columns(p, ws, &z, &r, &eqs, &sc, &kinked, &mut j) {
            return Run {
                z,
                iterations: it,
                status: TrimStatus::NonFinite,
                cost,
            };
        }
        // the active set: an unknown on a bound whose descent direction leaves the box is
        // held on it for this step (else the projected step of the others is computed as
        // if it moved, and the iteration creeps along the bound)
        if sym.as_ref().is_some_and(|lat| !lateral_small(lat, &r, opt)) {
            sym = None;
        }
        // the equations solved and the unknowns that may move: all of them, or the
        // longitudinal ones of a symmetric flight
        let (held_lat, rows): (&[usize], Vec<usize>) = match &sym {
            Some((vars, lat_rows)) => (
                vars,
                (0..r.len()).filter(|i| !lat_rows.contains(i)).collect(),
            ),
            None => (&[], (0..r.len()).collect()),
        };
        let selected = sym
            .is_some()
            .then(|| (j.select_rows(&rows), r.select_rows(&rows)));
        let (jr, rr) = match &selected {
            Some((jr, rr)) => (jr, rr),
            None => (&j, &r),
        };
        let g = jr.transpose() * rr;
        let free: Vec<usize> = (0..n)
            .filter(|&k| {
                let (lo, hi) = bound_sides(p, k, z[k], ON_BOUND);
                !(held_lat.contains(&k) || (lo && g[k] > 0.0) || (hi && g[k] < 0.0))
            })
            .collect();
        let movable = n - held_lat.len();
        let jf = jr.select_columns(&free);
        let jtf = jf.transpose();
        let gf = &jtf * rr;
        // first-order stationary on the box: no step of the free unknowns lowers the cost
        // to first order (a constrained minimum with the residuals not met)
        let stationary = free.is_empty() || gf.amax() <= 1e-13 * jf.amax() * rr.norm();
        let mut improved = false;
        // where this step starts (and its Jacobian was taken), kept when it is taken
        let mut z_start: Option<(Vec<f64>, DVector<f64>)> = None;
        if !stationary {
            let jtj = &jtf * &jf;
            let nf = free.len();
            for _ in 0..12 {
                let mut a = jtj.clone();
                for k in 0..nf {
                    a[(k, k)] += lambda * jtj[(k, k)].max(1e-12);
                }
                let Some(step) = a.lu().solve(&(-&gf)) else {
                    lambda *= 10.0;
                    continue;
                };
                let mut zn = z.clone();
                for (s, &k) in step.iter().zip(&free) {
                    zn[k] += s;
                }
                project(p, &mut zn);
                if let Some(rn) = scaled_residuals(p, ws, &zn, &eqs, &sc) {
                    let cn = rn.norm_squared();
                    if cn < cost {
                        let rel = (cost - cn) / cost.max(1e-300);
                        z_start =
                            Some((std::mem::replace(&mut z, zn), std::mem::replace(&mut r, rn)));
                        cost = cn;
                        lambda = (lambda / 10.0).max(1e-12);
                        improved = true;
                        stall = if rel < STALL_REL { stall + 1 } else { 0 };
                        break;
                    }
                }
                lambda *= 10.0;
            }
        }
        // Broyden steps on this step's Jacobian, each one plain evaluation where another
        // iteration needs a dual-number one, for as long as they halve the residual
        if let Some((zj, rj)) = &z_start
            && opt.endgame
            && mode == JacMode::Exact
            && free.len() == movable
            && rows.len() == movable
            && r.amax() >= opt.tolerance
            && endgame(
                p,
                ws,
                (&j, zj, rj, &kinked),
                (&free, &rows, sym.as_ref()),
                &mut z,
                &mut r,
                &mut cost,
                &mut it,
                opt,
            )
        {
            stall = 0;
        }
        // holding a bound (every untrimmable point's end), one stalled step is enough: the
        // next stage's differences are what could still move it
        let held = free.len() < movable;
        if !improved || stall >= STALL_STEPS || (held && stall > 0) {
            // the longitudinal unknowns alone make no progress: all of them from here,
            // in the next stage (at zero the exact lateral columns are the kinks' mean
            // slopes, which a run that could not trim without them does not need), or in
            // the last one again
            let released = sym.take().is_some();
            if released && mode == JacMode::Fd {
                stall = STALL_STEPS - 1;
                lambda = 1e-3;
                continue;
            }
            if mode != JacMode::Fd {
                mode = if mode == JacMode::Exact {
                    JacMode::ExactKinkedFd
                } else {
                    JacMode::Fd
                };
                // the new stage's first step must make progress: at a saturated end (the
                // common untrimmable point) each stage is then confirmed by one step, not
                // by STALL_STEPS of them
                stall = STALL_STEPS - 1;
                lambda = 1e-3;
                continue;
            }
            finished = true;
            break;
        }
    }
    let status = if r.amax() < opt.tolerance {
        TrimStatus::Converged
    } else if finished {
        saturation(p, &z).unwrap_or(TrimStatus::NoEquilibrium)
    } else {
        saturation(p, &z).unwrap_or(TrimStatus::IterationLimit)
    };
    Run {
        z,
        iterations: it,
        status,
        cost,
    }
}

/// Each Broyden step of the end game ([`endgame`]) must bring the largest scaled residual
/// to at most this fraction, else the iteration takes a fresh Jacobian where it is (a
/// dual-number evaluation costs several plain ones: 5 on the box wing, 10 on the f16).
/// The f16 at 20 000 ft, Mach 0.7 from its first guess (throttle 0.6; its thrust is an
/// S-shaped function of the throttle, steepest near the trim's 0.31), its lateral
/// unknowns held at zero (`run`): one Levenberg-Marquardt step, then Broyden steps to
/// 1.7e-15: one dual-number evaluation. With the lateral unknowns free, two
/// Levenberg-Marquardt steps, then six Broyden steps (2.8e-2, 3.4e-3, 1.3e-4, 5.8e-7,
/// 9.8e-11, 1.8e-16): two dual-number evaluations. The end game before, chord steps on
/// a fixed Jacobian once a step cut the largest residual tenfold, took four
/// Levenberg-Marquardt steps (0.15, 0.11, 1.0e-2, 1.3e-4: the local slope at the
/// first step's throttle of 0.15 overshoots to 0.39) and six chord steps, to 3.7e-14.
const ENDGAME_RATE: f64 = 0.5;

/// The end game of a step of a cold run: Broyden steps from `z` (its residuals `r`) with
/// the Jacobian `j` (scaled, every unknown free) of the step that got there from `zj`
/// (residuals `rj`), with `kinked` its columns through a kink, solved on its square part
/// `rows` × `cols` (all of it, or a symmetric flight's longitudinal equations and
/// unknowns, `sym` its lateral balance held at zero), on to
/// [`CHORD_MARGIN`] of the tolerance. Each step's change of the residuals Δr corrects the
/// Jacobian along the step Δz (Broyden's update, J += (Δr − J·Δz)·Δzᵀ/|Δz|², starting
/// with the step from `zj` to `z`): the secant slopes where the one taken at `zj` has
/// gone stale (an S-shaped thrust curve far from the solution), and near it a faster
/// contraction than chord steps on `j` alone, which contract by the relative change of
/// the Jacobian (the box wing's cruise: one Levenberg-Marquardt step, then five Broyden
/// steps from 3.1e-5 to 1.8e-16, each about 300 times smaller, where it took two
/// Levenberg-Marquardt steps to 1.6e-6 and four chord steps to 4e-15). Each step that lowers the cost is kept (`z`, `r`, `cost`,
/// `it` updated); the end game stops at (and discards) one that does not, that contracts
/// by less than [`ENDGAME_RATE`], that leaves the box, that takes a held lateral
/// residual past [`CHORD_MARGIN`] of the tolerance, or that takes an unknown whose
/// column met a kink across (or off) its value at `zj`, where the kink is: on the other
/// side the mean of the one-sided slopes holds neither (an SDSA set's elevator table,
/// kinked at the first guess's 0 and flat below it: a chord step from +0.003 took the
/// elevator to -0.003, where it has no effect, and no start recovered). Returns whether
/// any step was kept.
#[allow(clippy::too_many_arguments)]
fn endgame(
    p: &Problem,
    ws: &mut crate::model::Workspace,
    (j, zj, rj, kinked): (&DMatrix<f64>, &[f64], &DVector<f64>, &[bool]),
    (cols, rows, sym): (&[usize], &[usize], Option<&Lateral>),
    z: &mut [f64],
    r: &mut DVector<f64>,
    cost: &mut f64,
    it: &mut usize,
    opt: &Options,
) -> bool {
    let eqs = p.equations();
    let sc = p.scales();
    // Broyden's update: each step's change of the residuals corrects the Jacobian along
    // that step (the secant condition J·Δz = Δr), starting with the step to z from zj
    let whole = cols.len() == z.len() && rows.len() == r.len();
    let mut jb = if whole {
        j.clone()
    } else {
        j.select_rows(rows).select_columns(cols)
    };
    // (the steps' vectors kept from step to step: the same operations as the expressions
    // `dr − jb·dz`, `miss·(dzᵀ/|dz|²)` and `lu.solve(−r)`, without their allocations)
    let mut jdz = DVector::zeros(rows.len());
    let mut broyden = |jb: &mut DMatrix<f64>, dz: &DVector<f64>, dr: &mut DVector<f64>| {
        let dd = dz.norm_squared();
        if dd > 0.0 && dd.is_finite() {
            jdz.gemv(1.0, &*jb, dz, 0.0);
            *dr -= &jdz;
            for (c, &d) in dz.iter().enumerate() {
                let w = d / dd;
                for (x, &m) in jb.column_mut(c).iter_mut().zip(dr.iter()) {
                    *x += m * w;
                }
            }
        }
    };
    let rows_of = |out: &mut DVector<f64>, v: &DVector<f64>, less: Option<&DVector<f64>>| {
        for (o, &i) in out.iter_mut().zip(rows) {
            *o = match less {
                Some(l) => v[i] - l[i],
                None => v[i],
            };
        }
    };
    let mut dr = DVector::zeros(rows.len());
    let dz0 = DVector::from_iterator(cols.len(), cols.iter().map(|&k| z[k] - zj[k]));
    rows_of(&mut dr, r, Some(rj));
    broyden(&mut jb, &dz0, &mut dr);
    let mut kept = false;
    let mut step = DVector::zeros(rows.len());
    let mut zn = z.to_vec();
    while r.amax() >= CHORD_MARGIN * opt.tolerance && *it < opt.max_iterations {
        rows_of(&mut step, r, None);
        step.neg_mut();
        if !jb.clone().lu().solve_mut(&mut step) {
            break;
        }
        zn.copy_from_slice(z);
        for (&k, s) in cols.iter().zip(step.iter()) {
            zn[k] += s;
        }
        let crosses = |k: usize| {
            let (was, now) = (z[k] - zj[k], zn[k] - zj[k]);
            if was == 0.0 {
                now != 0.0
            } else {
                now == 0.0 || (was > 0.0) != (now > 0.0)
            }
        };
        if !strictly_inside(p, &zn)
            || cols
                .iter()
                .any(|&k| kinked.get(k).copied().unwrap_or(true) && crosses(k))
        {
            break;
        }
        let Some(rn) = scaled_residuals(p, ws, &zn, &eqs, &sc) else {
            break;
        };
        let cn = rn.norm_squared();
        // a step that does not contract fast is not kept: the Jacobian no longer
        // describes the model here (a kink crossed), and such a step can still lower the
        // cost while it moves far (an SDSA set's elevator table, kinked at the trim's 0);
        // nor one of a symmetric flight whose lateral residuals grew
        if cn >= *cost
            || rn.amax() > ENDGAME_RATE * r.amax()
            || sym.is_some_and(|lat| !lateral_small(lat, &rn, opt))
        {
            break;
        }
        *it += 1;
        rows_of(&mut dr, &rn, Some(r));
        z.copy_from_slice(&zn);
        *r = rn;
        *cost = cn;
        kept = true;
        broyden(&mut jb, &step, &mut dr);
    }
    kept
}

/// Whether every unknown lies inside its box and off its bounds (by [`at_bound`]): where
/// chord steps may go ([`chord`], [`endgame`]).
fn strictly_inside(p: &Problem, z: &[f64]) -> bool {
    z.iter()
        .enumerate()
        .all(|(k, &zk)| !at_bound(p, k, zk) && zk >= p.bounds[k].0 && zk <= p.bounds[k].1)
}

/// Whether unknown `k` at `zk` is reported saturated (within 1e-9 of its range of a
/// bound).
fn at_bound(p: &Problem, k: usize, zk: f64) -> bool {
    let (lo, hi) = bound_sides(p, k, zk, 1e-9);
    lo || hi
}

fn saturation(p: &Problem, z: &[f64]) -> Option<TrimStatus> {
    let vars: Vec<String> = (0..z.len())
        .filter(|&k| at_bound(p, k, z[k]))
        .map(|k| p.vars[k].name_unit().0.to_string())
        .collect();
    (!vars.is_empty()).then_some(TrimStatus::Saturated { variables: vars })
}

/// Chord steps to the trim from a neighbour's solution `z0` with the neighbour's exact
/// Jacobian `cols` (SI residual columns per unknown, [`Problem::jacobian_exact`]): each step
/// solves with that fixed matrix and costs one plain evaluation, against a dual-number
/// evaluation for a Newton step. Near a neighbour the iteration contracts by about the
/// relative change of the Jacobian a step (the box wing's sweep, 1.4 m/s apart: 6 to 8
/// steps from its first residual to 1e-13, about 0.03 a step).
/// `None` (the caller then runs Levenberg–Marquardt from `z0`) unless every residual
/// meets the tolerance with every unknown inside its box; each step must at least
/// halve the largest residual ([`CHORD_RATE`]), for at most [`CHORD_STEPS`] steps.
fn chord(
    p: &Problem,
    ws: &mut crate::model::Workspace,
    z0: &[f64],
    cols: &[[f64; 9]],
    opt: &Options,
) -> Option<Run> {
    let eqs = p.equations();
    let sc = p.scales();
    let n = z0.len();
    if eqs.len() != n || cols.len() != n {
        return None;
    }
    let j = scaled(cols, &eqs, &sc);
    if !j.iter().all(|v| v.is_finite()) {
        return None;
    }
    let lu = j.lu();
    let mut z = z0.to_vec();
    if !strictly_inside(p, &z) {
        return None;
    }
    let mut r = scaled_residuals(p, ws, &z, &eqs, &sc)?;
    let mut it = 0;
    // on to well below the tolerance, as a Newton run's last quadratic step goes
    while r.amax() >= CHORD_MARGIN * opt.tolerance && it < CHORD_STEPS {
        let step = lu.solve(&(-&r))?;
        let zn: Vec<f64> = z.iter().zip(step.iter()).map(|(a, b)| a + b).collect();
        if !strictly_inside(p, &zn) {
            return None;
        }
        let rn = scaled_residuals(p, ws, &zn, &eqs, &sc)?;
        if rn.amax() > CHORD_RATE * r.amax() {
            // no longer contracting: rounding, or too far from the neighbour
            break;
        }
        z = zn;
        r = rn;
        it += 1;
    }
    (r.amax() < opt.tolerance).then(|| Run {
        z,
        iterations: it,
        status: TrimStatus::Converged,
        cost: r.norm_squared(),
    })
}

/// At most this many chord steps ([`chord`]).
const CHORD_STEPS: usize = 12;
/// Each chord step must bring the largest scaled residual to at most this fraction.
const CHORD_RATE: f64 = 0.5;
/// Chord steps go on to this fraction of the tolerance (or until they stop contracting).
const CHORD_MARGIN: f64 = 1e-3;

/// Solve a trim problem from a neighbour's solution `z0` (warm): chord steps with the
/// neighbour's exact Jacobian `chord_cols` when given (each step one plain evaluation,
/// on to 1e-3 of the tolerance), else (or when they do not converge) one
/// Levenberg–Marquardt run from `z0`.
pub fn solve_from(
    p: &Problem,
    opt: &Options,
    z0: Vec<f64>,
    chord_cols: Option<&[[f64; 9]]>,
) -> TrimPoint {
    if let Some(cols) = chord_cols
        && p.ctx.jacobian == crate::eom::JacobianMethod::Exact
    {
        let mut ws = workspace(p, opt);
        if let Some(run) = chord(p, &mut ws, &z0, cols, opt) {
            let mut it = run.iterations;
            let run = confirm(p, &mut ws, run, &mut it, opt);
            return finish(p, &mut ws, run, it, opt);
        }
    }
    solve(p, opt, Some(z0))
}

/// Solve a trim problem from `start` (warm) or from a set of automatic guesses (cold).
pub fn solve(p: &Problem, opt: &Options, start: Option<Vec<f64>>) -> TrimPoint {
    let mut ws = workspace(p, opt);
    let starts: Vec<Vec<f64>> = match start {
        Some(z) => vec![z],
        None => {
            let mut v = Vec::new();
            // (1°, 0.75): the DHC6 at 6000 ft, 120 KCAS, where the others run into its torque
            // limiter's plateau (thrust flat in throttle) and stop on a singular Jacobian.
            for (a, t) in [
                (3.0, 0.6),
                (0.0, 0.3),
                (8.0, 0.9),
                (-2.0, 0.1),
                (14.0, 1.0),
                (1.0, 0.75),
            ] {
                v.push(p.initial_guess(f64::to_radians(a), t));
            }
            v
        }
    };
    let mut best: Option<Run> = None;
    let mut total_it = 0;
    for z0 in starts {
        let r = run(p, &mut ws, z0, opt);
        total_it += r.iterations;
        let done = matches!(r.status, TrimStatus::Converged);
        let better = match &best {
            None => true,
            Some(b) => done || r.cost < b.cost,
        };
        if better {
            best = Some(r);
        }
        if done {
            break;
        }
    }
    let best = best.unwrap_or(Run {
        z: p.initial_guess(0.0, 0.5),
        iterations: 0,
        status: TrimStatus::NonFinite,
        cost: f64::INFINITY,
    });
    let best = confirm(p, &mut ws, best, &mut total_it, opt);
    finish(p, &mut ws, best, total_it, opt)
}

/// The solver's workspace: steady evaluations ([`crate::model::Workspace::steady`]) when
/// the model has them. An FCS that reads accelerations then reads those of the load that
/// holds the state steady, in one pass, where the model's own evaluation solves for the
/// accelerations of its forces by a fixed point (the f16's g-load loop: five passes).
/// The residuals vanish at the same points: where they do, the forces are that load.
fn workspace(p: &Problem, opt: &Options) -> crate::model::Workspace {
    let mut ws = p.ctx.model.workspace();
    ws.steady = opt.steady && p.ctx.model.steady_evaluations();
    ws
}

/// A run made with steady evaluations, confirmed with the model's own: the workspace
/// leaves steady mode, and a run that converged but whose residuals the model's own
/// evaluation does not hold to the tolerance goes on from its end with them (the
/// iterations added to `total`). The trims of the fleet confirm at once: the two
/// evaluations agree to the rounding of the fixed point's tolerance there.
fn confirm(
    p: &Problem,
    ws: &mut crate::model::Workspace,
    r: Run,
    total: &mut usize,
    opt: &Options,
) -> Run {
    if !ws.steady {
        return r;
    }
    ws.steady = false;
    ws.steady_load = None;
    if !matches!(r.status, TrimStatus::Converged) {
        return r;
    }
    let (eqs, sc) = (p.equations(), p.scales());
    let held = scaled_residuals(p, ws, &r.z, &eqs, &sc).is_some_and(|v| v.amax() < opt.tolerance);
    if held {
        return r;
    }
    let again = run(p, ws, r.z, opt);
    *total += again.iterations;
    again
}

fn finish(
    p: &Problem,
    ws: &mut crate::model::Workspace,
    run: Run,
    iterations: usize,
    opt: &Options,
) -> TrimPoint {
    let z = run.z;
    let eqs = p.equations();
    let sc = p.scales();
    // the condition number first: with differences it evaluates the model at perturbed
    // points, and the surfaces below are read from the workspace's last evaluation, which
    // must be the one at z
    let mut exact = None;
    let parts = (p.ctx.jacobian == crate::eom::JacobianMethod::Exact)
        .then(|| p.jacobian_exact_parts(ws, &z))
        .flatten()
        .map(|(cols, _, model)| {
            // what `jacobian_kinked` computes in `JacMode::Exact`, keeping the parts
            let j = scaled(&cols, &eqs, &sc);
            (j, cols, model)
        })
        .filter(|(j, _, _)| j.iter().all(|v| v.is_finite()));
    let cond = match parts {
        Some((j, cols, model)) => {
            let (x, c) = p.assemble(&z);
            // (the Jacobian's evaluation at z solved the fixed point, if the model has one)
            let seed = ws.fixed_point_seed();
            exact = Some(std::sync::Arc::new(super::TrimJacobian::new(
                p, x, c, model, cols, seed,
            )));
            Some(j)
        }
        // no finite exact Jacobian: by differences (with `--jacobian fd` the exact one
        // is still taken for the condition number when the model gives it)
        None if p.ctx.jacobian == crate::eom::JacobianMethod::Exact => {
            jacobian_kinked(p, ws, &z, &eqs, &sc, JacMode::Fd).map(|(j, _)| j)
        }
        None => jacobian_kinked(p, ws, &z, &eqs, &sc, JacMode::Exact).map(|(j, _)| j),
    };
    let cond = cond
        .map(|j| {
            let s = j.singular_values();
            let max = s.max();
            let min = s.min();
            if min > 0.0 { max / min } else { f64::INFINITY }
        })
        .unwrap_or(f64::NAN);
    let (r, xd, ev) = p.residuals_si(ws, &z);
    let (x, c) = p.assemble(&z);
    let residuals = eqs
        .iter()
        .map(|&i| Residual {
            name: RESIDUALS[i].0,
            value_si: r[i],
            unit: RESIDUALS[i].1,
            scaled: r[i] * sc[i],
        })
        .collect();
    let variables = p
        .vars
        .iter()
        .enumerate()
        .map(|(k, v)| {
            let (name, unit) = v.name_unit();
            TrimVariable {
                name,
                value: z[k],
                unit,
                min: p.bounds[k].0,
                max: p.bounds[k].1,
                saturated: at_bound(p, k, z[k]),
            }
        })
        .collect();
    // A converged trim stays converged whatever the conditioning (the residuals are met; the
    // condition number is reported). A failed one with a singular Jacobian says so: some
    // unknown has no effect on any equation.
    let status = match run.status {
        TrimStatus::NoEquilibrium | TrimStatus::IterationLimit if !cond.is_finite() => {
            TrimStatus::Singular
        }
        s => s,
    };
    let surfaces = [
        "fcs/elevator-pos-rad",
        "fcs/left-aileron-pos-rad",
        "fcs/right-aileron-pos-rad",
        "fcs/rudder-pos-rad",
        "fcs/flap-pos-deg",
    ]
    .iter()
    .filter_map(|n| p.ctx.model.property(ws, n).map(|v| (n.to_string(), v)))
    .collect();
    let g = crate::eom::gravity(p.spec.altitude);
    TrimPoint {
        spec: p.spec.clone(),
        status,
        iterations,
        residuals,
        variables,
        jacobian_condition: cond,
        state: x,
        controls: c,
        state_dot: xd,
        evaluation: ev,
        vt: ev.vt,
        mach: ev.mach,
        qbar: ev.qbar,
        gamma: crate::eom::flight_path_angle(&x, &xd),
        load_factor: -ev.force()[2] / (p.ctx.body.mass * g),
        surfaces,
        tolerance: opt.tolerance,
        exact,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eom::Context;
    use crate::model::Aircraft;
    use crate::trim::{Problem, TrimSpec};
    use crate::units::SpeedSpec;

    /// An unknown on its bound (the throttle on 1) takes the slope just inside the box:
    /// its column agrees with a central difference 1e-3 inside to 1.0e-3 relative
    /// (the residuals' curvature over that distance; the one-sided step is 1e-4); the
    /// other columns stay the exact ones. (On the box wing the exact column there is
    /// already the inside slope; on the c172x at 5000 ft, 185 ft/s it was zero, the
    /// case this is for: 18 -> 11 iterations from its first guess, `fq trim`.)
    const INSIDE_SLOPE: f64 = 3e-3;

    /// The end game's Broyden steps against fresh Jacobians every step (Newton), from the
    /// same first guesses: the box wing's cruise (12 880 m, Mach 0.76) and its climb at
    /// 3° (9000 m, Mach 0.7). The end game goes on to [`CHORD_MARGIN`] of the tolerance
    /// (measured 1.8e-16 at the cruise and 5.8e-16 in the climb, in 6 iterations each);
    /// against Newton held to that same 1e-13 the two trims agree to [`SAME_TRIM`] of
    /// each unknown's range (measured 4.8e-15 at the cruise, 3.7e-15 in the climb).
    const SAME_TRIM: f64 = 2e-14;

    #[test]
    fn the_end_game_reaches_the_newton_trim_and_below() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/boxwing.xml");
        let ac = Aircraft::load(&path).unwrap();
        let ctx = Context::new(&ac).unwrap();
        let mut climb = TrimSpec::level(9_000.0, SpeedSpec::Mach(0.7));
        climb.gamma = 3f64.to_radians();
        for spec in [TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76)), climb] {
            let p = Problem::new(&ctx, spec).unwrap();
            let on = Options::default();
            let off = Options {
                endgame: false,
                tolerance: CHORD_MARGIN * on.tolerance,
                ..Options::default()
            };
            let (a, b) = (solve(&p, &on, None), solve(&p, &off, None));
            assert!(a.converged() && b.converged());
            let worst = |t: &TrimPoint| {
                t.residuals
                    .iter()
                    .map(|r| r.scaled.abs())
                    .fold(0.0, f64::max)
            };
            eprintln!(
                "end game {} iterations, worst {:.1e}; Newton {} iterations, worst {:.1e}",
                a.iterations,
                worst(&a),
                b.iterations,
                worst(&b)
            );
            assert!(worst(&a) < CHORD_MARGIN * on.tolerance, "{}", worst(&a));
            let mut d: f64 = 0.0;
            for (k, (va, vb)) in a.variables.iter().zip(&b.variables).enumerate() {
                let (lo, hi) = p.bounds[k];
                d = d.max((va.value - vb.value).abs() / (hi - lo));
            }
            eprintln!("largest difference {d:.1e} of the range");
            assert!(d < SAME_TRIM, "{d}");
        }
    }

    #[test]
    fn an_unknown_on_its_bound_takes_the_slope_inside_the_box() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/boxwing.xml");
        let ac = Aircraft::load(&path).unwrap();
        let ctx = Context::new(&ac).unwrap();
        let p = Problem::new(&ctx, TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76))).unwrap();
        let k = p
            .vars
            .iter()
            .position(|v| *v == crate::trim::Var::Throttle)
            .unwrap();
        let eqs = p.equations();
        let sc = p.scales();
        let mut ws = ctx.model.workspace();
        let mut z = p.initial_guess(0.03, 0.5);
        z[k] = p.bounds[k].1;
        let (exact, _) = jacobian_kinked(&p, &mut ws, &z, &eqs, &sc, JacMode::Exact).unwrap();
        let r = scaled_residuals(&p, &mut ws, &z, &eqs, &sc).unwrap();
        let mut inward = exact.clone();
        // as if its column met a kink (a clip at the bound)
        let mut kinked = vec![false; z.len()];
        kinked[k] = true;
        assert!(inward_columns(
            &p,
            &mut ws,
            &z,
            &r,
            &eqs,
            &sc,
            &kinked,
            &mut inward
        ));
        // the slope well inside, by a central difference at 1 - 1e-3
        let mut zi = z.clone();
        let h = 1e-6;
        zi[k] = z[k] - 1e-3 + h;
        let rp = scaled_residuals(&p, &mut ws, &zi, &eqs, &sc).unwrap();
        zi[k] = z[k] - 1e-3 - h;
        let rm = scaled_residuals(&p, &mut ws, &zi, &eqs, &sc).unwrap();
        let inside = (rp - rm) / (2.0 * h);
        let col = inward.column(k);
        for i in 0..eqs.len() {
            if inside[i].abs() > 1e-9 * inside.amax() {
                assert!(
                    (col[i] - inside[i]).abs() <= INSIDE_SLOPE * inside[i].abs(),
                    "row {i}: {} against {}",
                    col[i],
                    inside[i]
                );
            }
        }
        // the other columns are untouched
        for j in (0..z.len()).filter(|&j| j != k) {
            assert_eq!(inward.column(j), exact.column(j));
        }
    }
}
