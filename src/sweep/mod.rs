//! Sweeps: the whole chain (trim → linearise → modes → criteria → statics) over an
//! altitude × speed grid, with modes tracked from point to point, and Level maps.
//!
//! The work is split in two so that a grid can be computed in shards on many machines
//! and joined: [`compute`] trims and analyses the points (rows of constant altitude in
//! parallel; along a row each trim is warm-started from the last converged point and
//! retried cold before the point is called untrimmable) and returns [`RawPoint`]s,
//! which serialise exactly; [`finish`] tracks the modes over the whole grid
//! ([`track`]), grades every point against the criteria and returns the [`Sweep`]
//! that [`output`] writes. The answer at a point depends only on its row, never on the
//! thread count or on which shard computed it.

pub mod grid;
pub mod html;
pub mod maps;
pub mod output;
pub mod track;

use crate::criteria::{self, AircraftClass, Category, CriteriaSet, FlightPhase};
use crate::eom::{Context, idx};
use crate::linearise;
use crate::modes::{self, ModeSet};
use crate::pipeline::{self, Classification};
use crate::stability::{self, StaticStability};
use crate::trim::{self, TrimPoint, TrimSpec, TrimStatus};
use grid::Grid;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The schema of `sweep.json`.
pub const SCHEMA_VERSION: &str = "fq-sweep/1";
/// The schema of a shard file (`shard.json`), joined by `fq sweep merge`.
pub const SHARD_SCHEMA_VERSION: &str = "fq-sweep-shard/1";

/// The trim at a point, in brief (SI; commands normalised).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrimSummary {
    /// Angle of attack, rad.
    pub alpha_rad: f64,
    /// Sideslip, rad.
    pub beta_rad: f64,
    /// Bank, rad.
    pub phi_rad: f64,
    /// Pitch attitude, rad.
    pub theta_rad: f64,
    /// Elevator command, normalised.
    pub elevator_cmd: f64,
    /// Aileron command, normalised.
    pub aileron_cmd: f64,
    /// Rudder command, normalised.
    pub rudder_cmd: f64,
    /// Throttle command of the running engines, 0..1 (None when the trim has no throttle).
    pub throttle_cmd: Option<f64>,
    /// Flight-path angle, rad.
    pub gamma_rad: f64,
    /// Body-axis normal load factor, g.
    pub load_factor_g: f64,
    /// Solver iterations.
    pub iterations: usize,
    /// Largest scaled residual.
    pub worst_residual_scaled: f64,
    /// Condition number of the scaled trim Jacobian.
    pub jacobian_condition: f64,
    /// Whether the converged trim started from a neighbour's solution (else cold).
    pub warm_start: bool,
}

/// One grid point as computed, before tracking and grading.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RawPoint {
    /// Row-major index in the grid.
    pub index: usize,
    /// Row (altitude) index.
    pub i_alt: usize,
    /// Column (speed) index.
    pub i_speed: usize,
    /// Geometric altitude, m.
    pub altitude_m: f64,
    /// True airspeed, m/s.
    pub tas_m_s: f64,
    /// Calibrated airspeed, m/s.
    pub cas_m_s: f64,
    /// Equivalent airspeed, m/s.
    pub eas_m_s: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure, Pa.
    pub qbar_pa: f64,
    /// `converged`, or why not: `saturated`, `no_equilibrium`, `singular`,
    /// `iteration_limit`, `non_finite`, `not_trimmable` (refused before solving) or
    /// `analysis_failed` (trimmed, but the linearisation or eigen-analysis failed, or
    /// with `--sas` the augmented modes could not be named).
    pub status: String,
    /// Short reason class for maps ("alpha limit", "thrust limit", "elevator limit", ...).
    pub reason: Option<String>,
    /// The failure in words (None when converged).
    pub detail: Option<String>,
    /// The trim (present when it converged).
    pub trim: Option<TrimSummary>,
    /// The modes as the classifier named them (present when analysed).
    pub modes: Option<ModeSet>,
    /// The scaled complex eigenvectors, one per mode of `modes`, for tracking.
    pub vectors: Vec<Vec<[f64; 2]>>,
    /// Static stability.
    pub statics: Option<StaticStability>,
    /// Largest relative error estimate of the linearisation.
    pub linearisation_error: Option<f64>,
    /// The linear models (only with `--matrices`).
    pub linear_models: Option<serde_json::Value>,
    /// With `--sas`: the bare aircraft's modes (`modes` are then the augmented ones).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bare_modes: Option<ModeSet>,
    /// With `--sas`: the closed loop's actuator, sensor and washout roots, [re, im] 1/s.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sas_extra_roots: Vec<[f64; 2]>,
}

/// One graded grid point.
#[derive(Debug, Clone, Serialize)]
pub struct Point {
    /// The point as computed (modes renamed by tracking).
    #[serde(flatten)]
    pub raw: RawPoint,
    /// The values the criteria read.
    pub mode_values: Option<criteria::ModeValues>,
    /// The graded requirements.
    pub assessment: Option<criteria::Assessment>,
    /// With `--sas`: the bare aircraft's overall Level (`assessment` is the augmented one).
    pub bare_overall_level: Option<u8>,
}

impl Point {
    /// Worst Level over the evaluated requirements (None if untrimmed or none evaluated).
    pub fn overall_level(&self) -> Option<u8> {
        self.assessment.as_ref().and_then(|a| a.overall_level)
    }
    /// Worst Level of a mode.
    pub fn mode_level(&self, mode: &str) -> Option<u8> {
        self.assessment.as_ref().and_then(|a| {
            a.worst_level_per_mode
                .iter()
                .find(|m| m.mode == mode)
                .and_then(|m| m.level)
        })
    }
    /// A mode by its (tracked) name.
    pub fn mode(&self, name: &str) -> Option<&modes::Mode> {
        self.raw.modes.as_ref().and_then(|m| m.get_named(name))
    }
}

/// What a sweep was asked for: everything needed to finish it (also from shards).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepMeta {
    /// The command that makes the (whole, unsharded) sweep.
    pub command: String,
    /// The model file as given.
    pub model_path: String,
    /// The model's name.
    pub model_name: String,
    /// Mass used, kg.
    pub mass_kg: f64,
    /// CG used, structural frame, m.
    pub cg_m: [f64; 3],
    /// The grid.
    pub grid: Grid,
    /// How Class and Category were chosen.
    pub classification: Classification,
    /// The criteria file (`None`: the built-in MIL-F-8785C).
    pub criteria_file: Option<String>,
    /// The trim type and options, in words.
    pub trim_type: String,
    /// The Level every point must meet for exit code 0.
    pub require: u8,
    /// Whether the linear matrices are kept per point.
    pub matrices: bool,
    /// With `--sas GAINS.toml`: the loops closed at every point (the maps and Levels are
    /// then the augmented aircraft's, and each point also carries the bare Level).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sas: Option<SweepSas>,
}

/// The stability augmentation a sweep closes at every point (`fq sweep --sas`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSas {
    /// The gains file, as given.
    pub gains_file: String,
    /// Its lags.
    pub lags: crate::sas::Lags,
    /// Its loops and gains (fixed over the grid: no scheduling).
    pub gains: Vec<crate::sas::LoopGain>,
}

/// The computed points of a sweep or a shard of one.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RawSweep {
    /// `fq-sweep-shard/1`.
    pub schema_version: String,
    /// The request.
    pub meta: SweepMeta,
    /// Which shard (I, N), if sharded.
    pub shard: Option<(usize, usize)>,
    /// The points computed, by index.
    pub points: Vec<RawPoint>,
}

/// A finished sweep: every point graded, modes tracked.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The request.
    pub meta: SweepMeta,
    /// Every grid point, row-major.
    pub points: Vec<Point>,
    /// Points where mode tracking started.
    pub tracking_seeds: Vec<usize>,
    /// Modes renamed by tracking.
    pub tracking_renamed: usize,
}

impl Sweep {
    /// Number of points that trimmed and were analysed.
    pub fn n_trimmed(&self) -> usize {
        self.points
            .iter()
            .filter(|p| p.assessment.is_some())
            .count()
    }
    /// The worst overall Level over the trimmed points.
    pub fn worst_level(&self) -> Option<u8> {
        self.points.iter().filter_map(|p| p.overall_level()).max()
    }
}

/// Which rows a shard computes: row r belongs to shard r mod N.
pub fn shard_rows(n_rows: usize, shard: Option<(usize, usize)>) -> Vec<usize> {
    match shard {
        None => (0..n_rows).collect(),
        Some((i, n)) => (0..n_rows).filter(|r| r % n == i).collect(),
    }
}

/// The status word and the short reason class of a trim that stopped (for maps and tables).
pub fn reason_class(status: &TrimStatus) -> (String, String) {
    match status {
        TrimStatus::Converged => ("converged".into(), String::new()),
        TrimStatus::Saturated { variables } => {
            let what: Vec<String> = variables
                .iter()
                .map(|v| match v.as_str() {
                    "alpha" => "alpha limit".to_string(),
                    "throttle_cmd" => "thrust limit".to_string(),
                    "beta" => "sideslip limit".to_string(),
                    "phi" => "bank limit".to_string(),
                    "theta" => "pitch limit".to_string(),
                    other => format!("{} limit", other.trim_end_matches("_cmd")),
                })
                .collect();
            ("saturated".into(), what.join(" + "))
        }
        TrimStatus::NoEquilibrium => ("no_equilibrium".into(), "no equilibrium".into()),
        TrimStatus::Singular => ("singular".into(), "singular".into()),
        TrimStatus::IterationLimit => ("iteration_limit".into(), "iteration limit".into()),
        TrimStatus::NonFinite => ("non_finite".into(), "non-finite model output".into()),
    }
}

fn summary(t: &TrimPoint, warm: bool) -> TrimSummary {
    let var = |n: &str| t.variables.iter().find(|v| v.name == n).map(|v| v.value);
    TrimSummary {
        alpha_rad: t.evaluation.alpha,
        beta_rad: t.evaluation.beta,
        phi_rad: t.state[idx::PHI],
        theta_rad: t.state[idx::THETA],
        elevator_cmd: t.controls.elevator,
        aileron_cmd: t.controls.aileron,
        rudder_cmd: t.controls.rudder,
        throttle_cmd: var("throttle_cmd"),
        gamma_rad: t.gamma,
        load_factor_g: t.load_factor,
        iterations: t.iterations,
        worst_residual_scaled: t.worst_residual().map(|r| r.scaled.abs()).unwrap_or(0.0),
        jacobian_condition: t.jacobian_condition,
        warm_start: warm,
    }
}

fn base_point(g: &Grid, i: usize, j: usize) -> RawPoint {
    let h = g.altitude.values_si[i];
    let air = crate::atmosphere::isa(h);
    let tas = crate::atmosphere::tas_of(g.speed_spec(j), &air);
    RawPoint {
        index: g.index(i, j),
        i_alt: i,
        i_speed: j,
        altitude_m: h,
        tas_m_s: tas,
        cas_m_s: crate::atmosphere::cas_from_tas(tas, &air),
        eas_m_s: crate::atmosphere::eas_from_tas(tas, &air),
        mach: tas / air.sound_speed,
        qbar_pa: 0.5 * air.density * tas * tas,
        status: String::new(),
        reason: None,
        detail: None,
        trim: None,
        modes: None,
        vectors: Vec::new(),
        statics: None,
        linearisation_error: None,
        linear_models: None,
        bare_modes: None,
        sas_extra_roots: Vec::new(),
    }
}

/// Thread time spent per stage of [`compute`] since the process started, summed over
/// the sweep's threads (nanoseconds), for `FQ_SWEEP_TIMING=1` (`fq sweep` prints it):
/// warm trims that converged, cold trims that converged, cold trims that did not
/// (the untrimmable points: every start tried), warm trims that did not converge
/// (then retried cold), linearisation, eigen-analysis and naming, static checks.
pub mod stage_time {
    use std::sync::atomic::{AtomicU64, Ordering};
    use std::time::Instant;

    /// The stages, in the order of [`NAMES`].
    pub const WARM: usize = 0;
    /// See [`WARM`].
    pub const COLD: usize = 1;
    /// See [`WARM`].
    pub const COLD_FAILED: usize = 2;
    /// See [`WARM`].
    pub const WARM_FAILED: usize = 3;
    /// See [`WARM`].
    pub const LINEARISE: usize = 4;
    /// See [`WARM`].
    pub const MODES: usize = 5;
    /// See [`WARM`].
    pub const STATICS: usize = 6;
    /// The stages' names.
    pub const NAMES: [&str; 7] = [
        "trim warm",
        "trim cold",
        "trim cold, not trimmed",
        "trim warm, not trimmed",
        "linearise",
        "modes",
        "statics",
    ];
    static NS: [AtomicU64; 7] = [const { AtomicU64::new(0) }; 7];

    /// Add the time since `t0` to stage `k`.
    pub fn add(k: usize, t0: Instant) {
        NS[k].fetch_add(t0.elapsed().as_nanos() as u64, Ordering::Relaxed);
    }

    /// Seconds per stage so far.
    pub fn seconds() -> [f64; 7] {
        std::array::from_fn(|k| NS[k].load(Ordering::Relaxed) as f64 * 1e-9)
    }
}

/// Analyse one converged trim into the point.
fn analyse_into(ctx: &Context, t: &TrimPoint, warm: bool, meta: &SweepMeta, p: &mut RawPoint) {
    let keep_matrices = meta.matrices;
    p.trim = Some(summary(t, warm));
    let t0 = std::time::Instant::now();
    let lin = linearise::linearise(ctx, t, &linearise::Options::default());
    stage_time::add(stage_time::LINEARISE, t0);
    let t0 = std::time::Instant::now();
    let lin = match lin {
        Ok(l) => l,
        Err(e) => {
            p.status = "analysis_failed".into();
            p.reason = Some("linearisation failed".into());
            p.detail = Some(e.to_string());
            return;
        }
    };
    let m = &ctx.model.metrics();
    let analysed = modes::analyse(&lin, t, m.wingspan, m.chord).and_then(|ms| match &meta.sas {
        None => Ok((ms, None)),
        Some(sas) => augment(&lin, t, m.wingspan, m.chord, sas).map(|(aug, extra)| {
            p.sas_extra_roots = extra;
            (aug, Some(ms))
        }),
    });
    match analysed {
        Ok((ms, bare)) => {
            p.vectors = ms.modes.iter().map(|m| m.vector.clone()).collect();
            p.modes = Some(ms);
            p.bare_modes = bare;
        }
        Err(e) => {
            p.status = "analysis_failed".into();
            p.reason = Some(match (&meta.sas, &e) {
                (
                    Some(_),
                    crate::Error::Numerical {
                        kind: crate::error::NumericalKind::Coupled,
                        ..
                    },
                ) => "augmented modes coupled".into(),
                _ => "eigen-analysis failed".into(),
            });
            p.detail = Some(e.to_string());
            return;
        }
    }
    stage_time::add(stage_time::MODES, t0);
    let t0 = std::time::Instant::now();
    p.status = "converged".into();
    p.statics = Some(stability::static_stability(ctx, t, Some(&lin)));
    stage_time::add(stage_time::STATICS, t0);
    p.linearisation_error = Some(lin.max_relative_error);
    if keep_matrices {
        p.linear_models = serde_json::to_value(&lin).ok();
    }
}

/// The augmented aircraft's modes at a point (the classifier's names) and its extra roots.
fn augment(
    lin: &linearise::Linearisation,
    t: &TrimPoint,
    wingspan: f64,
    chord: f64,
    sas: &SweepSas,
) -> crate::Result<(ModeSet, Vec<[f64; 2]>)> {
    let plant = crate::sas::Plant::from_point(lin, t)?;
    let cl = crate::sas::close(&plant, &sas.lags, &sas.gains, None)?;
    let aug = crate::sas::augmented_modes(&cl, lin, t, wingspan, chord)?;
    Ok((aug.modes, aug.extra.iter().map(|x| x.eigenvalue).collect()))
}

/// Compute one row of constant altitude, speeds ascending, each trim warm-started
/// from the last converged point of the row and retried cold if that fails.
fn compute_row(
    ctx: &Context,
    g: &Grid,
    base: &TrimSpec,
    i: usize,
    meta: &SweepMeta,
    done: &AtomicUsize,
    tick: &(dyn Fn(usize) + Sync),
) -> Vec<RawPoint> {
    let mut out = Vec::with_capacity(g.speed.values.len());
    let mut last: Option<TrimPoint> = None;
    for j in 0..g.speed.values.len() {
        let mut p = base_point(g, i, j);
        let mut spec = base.clone();
        spec.altitude = g.altitude.values_si[i];
        spec.speed = g.speed_spec(j);
        let t0 = std::time::Instant::now();
        let warm = last
            .as_ref()
            .and_then(|l| trim::trim_from(ctx, spec.clone(), l).ok());
        let warm = match warm {
            Some(t) if t.converged() => {
                stage_time::add(stage_time::WARM, t0);
                Some(t)
            }
            Some(_) => {
                stage_time::add(stage_time::WARM_FAILED, t0);
                None
            }
            None => None,
        };
        let t0 = std::time::Instant::now();
        let attempt = match warm {
            Some(t) => Ok((t, true)),
            None => {
                let t = trim::trim(ctx, spec).map(|t| (t, false));
                let ok = matches!(&t, Ok((t, _)) if t.converged());
                let stage = if ok {
                    stage_time::COLD
                } else {
                    stage_time::COLD_FAILED
                };
                stage_time::add(stage, t0);
                t
            }
        };
        match attempt {
            Ok((t, warm)) if t.converged() => {
                analyse_into(ctx, &t, warm, meta, &mut p);
                last = Some(t);
            }
            Ok((t, _)) => {
                let (status, reason) = reason_class(&t.status);
                p.status = status;
                p.reason = Some(reason);
                p.detail = Some(t.diagnostics());
            }
            Err(e) => {
                p.status = "not_trimmable".into();
                p.reason = Some("condition refused".into());
                p.detail = Some(e.to_string());
            }
        }
        out.push(p);
        tick(done.fetch_add(1, Ordering::Relaxed) + 1);
    }
    out
}

/// Compute the points of a grid (or of one shard of it: interleaved rows), in parallel.
/// `tick(n)` is called with the number of points done so far.
pub fn compute(
    ctx: &Context,
    meta: &SweepMeta,
    base: &TrimSpec,
    shard: Option<(usize, usize)>,
    tick: &(dyn Fn(usize) + Sync),
) -> RawSweep {
    let g = &meta.grid;
    let rows = shard_rows(g.altitude.values.len(), shard);
    let done = AtomicUsize::new(0);
    let mut points: Vec<RawPoint> = rows
        .par_iter()
        .flat_map_iter(|&i| compute_row(ctx, g, base, i, meta, &done, tick))
        .collect();
    points.sort_by_key(|p| p.index);
    RawSweep {
        schema_version: SHARD_SCHEMA_VERSION.into(),
        meta: meta.clone(),
        shard,
        points,
    }
}

/// The class, category and phase that a sweep's classification names.
pub fn class_selection(
    c: &Classification,
) -> crate::Result<(AircraftClass, Category, Option<FlightPhase>)> {
    Ok((
        AircraftClass::parse(&c.class)?,
        Category::parse(&c.category)?,
        c.flight_phase
            .as_deref()
            .map(FlightPhase::parse)
            .transpose()?,
    ))
}

/// Recompute the quantities of a mode set that depend on the names (after tracking).
fn refresh_names(ms: &mut ModeSet) {
    ms.dutch_roll_phi_beta = ms.get(crate::modes::ModeName::DutchRoll).and_then(|m| {
        let b = m.vector.get(1).map(|c| c[0].hypot(c[1]))?;
        let p = m.vector.get(6).map(|c| c[0].hypot(c[1]))?;
        (b > 0.0).then(|| p / b)
    });
    let n_alpha = ms.n_alpha_g_per_rad;
    ms.cap = ms
        .get(crate::modes::ModeName::ShortPeriod)
        .map(|m| m.wn_rad_s.powi(2) / n_alpha);
}

/// Join raw points (all of a grid), track the modes and grade every point.
pub fn finish(mut raw: RawSweep, criteria_set: &CriteriaSet) -> crate::Result<Sweep> {
    let meta = raw.meta.clone();
    let g = &meta.grid;
    let n = g.len();
    raw.points.sort_by_key(|p| p.index);
    if raw.points.len() != n || raw.points.iter().enumerate().any(|(k, p)| p.index != k) {
        return Err(crate::Error::Invalid(format!(
            "the sweep has {} of its {n} points (a shard is missing or repeated)",
            raw.points.len()
        )));
    }
    // Restore the eigenvectors onto the modes (moved out of the points, not copied:
    // tracking hands them back), then track.
    let mut sets: Vec<Option<Vec<modes::Mode>>> = raw
        .points
        .iter_mut()
        .map(|p| {
            let vectors = &p.vectors;
            p.modes.as_mut().map(|ms| {
                let mut v = std::mem::take(&mut ms.modes);
                for (m, vec) in v.iter_mut().zip(vectors) {
                    m.vector.clone_from(vec);
                }
                v
            })
        })
        .collect();
    let summary = track::track(g.altitude.values.len(), g.speed.values.len(), &mut sets);
    let (class, category, phase) = class_selection(&meta.classification)?;
    // Grading is independent from point to point: in parallel (on the caller's rayon
    // pool), in grid order.
    let points = raw
        .points
        .into_par_iter()
        .zip(sets)
        .with_min_len(64)
        .map(|(mut p, tracked)| {
            let (mut mv, mut asm) = (None, None);
            if let (Some(ms), Some(t)) = (p.modes.as_mut(), tracked) {
                ms.modes = t;
                refresh_names(ms);
                let values = pipeline::mode_values(ms);
                asm = Some(criteria::assess_phase(
                    criteria_set,
                    class,
                    category,
                    phase,
                    &values,
                ));
                mv = Some(values);
            }
            let bare_overall_level = p.bare_modes.as_ref().and_then(|b| {
                criteria::assess_phase(
                    criteria_set,
                    class,
                    category,
                    phase,
                    &pipeline::mode_values(b),
                )
                .overall_level
            });
            Point {
                raw: p,
                mode_values: mv,
                assessment: asm,
                bare_overall_level,
            }
        })
        .collect();
    Ok(Sweep {
        meta,
        points,
        tracking_seeds: summary.seeds,
        tracking_renamed: summary.renamed,
    })
}

/// Merge shards into one raw sweep: same request, every point exactly once.
pub fn merge(shards: Vec<RawSweep>) -> crate::Result<RawSweep> {
    let mut it = shards.into_iter();
    let Some(mut first) = it.next() else {
        return Err(crate::Error::Invalid(
            "fq sweep merge: no shard given".into(),
        ));
    };
    let n_shards = first.shard.map(|s| s.1);
    let mut seen: Vec<Option<usize>> = vec![first.shard.map(|s| s.0)];
    for s in it {
        if s.meta != first.meta {
            return Err(crate::Error::Invalid(
                "fq sweep merge: the shards come from different sweeps (model, grid or options differ)"
                    .into(),
            ));
        }
        if s.shard.map(|x| x.1) != n_shards {
            return Err(crate::Error::Invalid(
                "fq sweep merge: the shards were cut into different numbers of parts".into(),
            ));
        }
        let id = s.shard.map(|x| x.0);
        if seen.contains(&id) {
            return Err(crate::Error::Invalid(format!(
                "fq sweep merge: shard {} is given twice",
                id.map(|i| i.to_string())
                    .unwrap_or_else(|| "(unsharded)".into())
            )));
        }
        seen.push(id);
        first.points.extend(s.points);
    }
    if let Some(n) = n_shards {
        let missing: Vec<String> = (0..n)
            .filter(|i| !seen.contains(&Some(*i)))
            .map(|i| format!("{i}/{n}"))
            .collect();
        if !missing.is_empty() {
            return Err(crate::Error::Invalid(format!(
                "fq sweep merge: shard(s) {} missing",
                missing.join(", ")
            )));
        }
    }
    first.shard = None;
    first.points.sort_by_key(|p| p.index);
    Ok(first)
}
