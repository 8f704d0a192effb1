//! Stability augmentation advice: the smallest gains of the classic feedback loops that
//! bring every requirement to a target Level with a margin.
//!
//! The linear model of a trim point (the eight rigid-body states u v w p q r φ θ that
//! the modes are computed on, then any FCS filter states the linearisation carries) is
//! augmented with first-order lags: one per surface
//! actuator that a loop drives (τ_a), one per sensed signal (τ_s), and a washout
//! s·τ_w/(1 + s·τ_w) on the yaw damper's yaw rate ([`Lags`], each settable; a lag of 0
//! is no state). The loops ([`Loop`]) are the classic ones:
//!
//! | loop | sensed | surface | law |
//! |---|---|---|---|
//! | `pitch-damper` | q (rad/s) | elevator | δe_cmd += K·q_s |
//! | `yaw-damper` | r (rad/s), washed out | rudder | δr_cmd += K·r_w |
//! | `roll-damper` | p (rad/s) | aileron | δa_cmd += K·p_s |
//! | `sideslip` | β (rad) | rudder | δr_cmd += K·β_s |
//! | `alpha` | α (rad) | elevator | δe_cmd += K·α_s |
//!
//! with gains in normalised command per SI unit, signed (the sign that damps depends on
//! the model's control signs; the design finds it). [`design`] minimises the gain norm
//! Σ(K_i/K_max,i)² subject to every requirement's relative margin to the target Level
//! ([`crate::criteria::margins_to_level`]) being at least the margin asked for, with
//! |K_i| ≤ K_max,i: a coarse grid gives a start, penalty Nelder–Mead searches refine it,
//! and from the feasible point a barrier Nelder–Mead, a coordinate-wise shrink and pair
//! moves (one gain smaller, another just large enough to stay feasible) lower the norm
//! (a local minimum; the search is deterministic).
//!
//! The modes of the augmented system are named by the same classifier as the bare
//! aircraft's ([`crate::modes::analyse`]): the eight roots in which the rigid-body
//! states participate most (participation factors |w_ki·v_ik|, independent of the
//! states' units) are kept, and the modal matrix V_r Λ V_r⁻¹ built from their
//! rigid-body components is what the classifier sees; the other roots (actuator,
//! sensor and washout roots) are reported apart with their rigid-body participation.
//! The split must be clean ([`MIN_RIGID_PARTICIPATION`]): a closed loop in which a mode
//! and a filter root have merged is refused rather than named by guesswork.
//! With zero gains the augmented modes are the bare ones (`tests/sas.rs`).

pub mod freq;
pub mod locus;
pub mod lqr;

use crate::criteria::{
    self, AircraftClass, Assessment, Category, CriteriaSet, FlightPhase, LevelMargin, ModeValues,
};
use crate::eom::idx;
use crate::linearise::Linearisation;
use crate::modes::{self, ModeSet};
use crate::trim::TrimPoint;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// The number of rigid-body states of the plant the modes are named on (u v w p q r φ θ).
pub const N_RIGID: usize = 8;

/// Default actuator lag τ_a, s: a first-order servo of 20 rad/s bandwidth (fq's default,
/// a typical figure for a hydraulic surface actuator; set it with `--actuator-lag`).
pub const DEFAULT_ACTUATOR_LAG_S: f64 = 0.05;
/// Default sensor lag τ_s, s: 50 rad/s (rate gyros, vanes; `--sensor-lag`).
pub const DEFAULT_SENSOR_LAG_S: f64 = 0.02;
/// Default yaw-damper washout time constant τ_w, s (`--washout`): long against the
/// Dutch-roll period, short against the spiral, so a steady turn's yaw rate is not opposed.
pub const DEFAULT_WASHOUT_S: f64 = 4.0;

/// A sensed signal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sensor {
    /// Pitch rate, rad/s.
    Q,
    /// Roll rate, rad/s.
    P,
    /// Yaw rate, rad/s.
    R,
    /// Sideslip, rad.
    Beta,
    /// Angle of attack, rad.
    Alpha,
}

impl Sensor {
    /// Every sensor, in the order of [`Plant::sensors`]' rows.
    pub const ALL: [Sensor; 5] = [Sensor::Q, Sensor::P, Sensor::R, Sensor::Beta, Sensor::Alpha];
    /// Row of [`Plant::sensors`].
    pub fn index(self) -> usize {
        match self {
            Sensor::Q => 0,
            Sensor::P => 1,
            Sensor::R => 2,
            Sensor::Beta => 3,
            Sensor::Alpha => 4,
        }
    }
    /// Name.
    pub fn as_str(self) -> &'static str {
        match self {
            Sensor::Q => "q",
            Sensor::P => "p",
            Sensor::R => "r",
            Sensor::Beta => "beta",
            Sensor::Alpha => "alpha",
        }
    }
    /// SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Sensor::Q | Sensor::P | Sensor::R => "rad/s",
            Sensor::Beta | Sensor::Alpha => "rad",
        }
    }
}

/// A surface command (normalised, as JSBSim's `fcs/*-cmd-norm`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Surface {
    /// Elevator command.
    Elevator,
    /// Aileron command.
    Aileron,
    /// Rudder command.
    Rudder,
}

impl Surface {
    /// Every surface, in the order of [`Plant::b`]'s columns.
    pub const ALL: [Surface; 3] = [Surface::Elevator, Surface::Aileron, Surface::Rudder];
    /// Column of [`Plant::b`].
    pub fn index(self) -> usize {
        match self {
            Surface::Elevator => 0,
            Surface::Aileron => 1,
            Surface::Rudder => 2,
        }
    }
    /// The linear model's input name.
    pub fn as_str(self) -> &'static str {
        match self {
            Surface::Elevator => "elevator_cmd",
            Surface::Aileron => "aileron_cmd",
            Surface::Rudder => "rudder_cmd",
        }
    }
}

/// A classic feedback loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Loop {
    /// Pitch rate to elevator.
    PitchDamper,
    /// Yaw rate, through the washout, to rudder.
    YawDamper,
    /// Roll rate to aileron.
    RollDamper,
    /// Sideslip to rudder.
    Sideslip,
    /// Angle of attack to elevator.
    Alpha,
}

impl Loop {
    /// Every loop, in report order.
    pub const ALL: [Loop; 5] = [
        Loop::PitchDamper,
        Loop::YawDamper,
        Loop::RollDamper,
        Loop::Sideslip,
        Loop::Alpha,
    ];
    /// The CLI's name (`pitch-damper`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            Loop::PitchDamper => "pitch-damper",
            Loop::YawDamper => "yaw-damper",
            Loop::RollDamper => "roll-damper",
            Loop::Sideslip => "sideslip",
            Loop::Alpha => "alpha",
        }
    }
    /// The loop of a name, if it is one.
    pub fn parse(s: &str) -> Option<Loop> {
        Loop::ALL.into_iter().find(|l| l.as_str() == s.trim())
    }
    /// What it senses.
    pub fn sensor(self) -> Sensor {
        match self {
            Loop::PitchDamper => Sensor::Q,
            Loop::YawDamper => Sensor::R,
            Loop::RollDamper => Sensor::P,
            Loop::Sideslip => Sensor::Beta,
            Loop::Alpha => Sensor::Alpha,
        }
    }
    /// What it drives.
    pub fn surface(self) -> Surface {
        match self {
            Loop::PitchDamper | Loop::Alpha => Surface::Elevator,
            Loop::YawDamper | Loop::Sideslip => Surface::Rudder,
            Loop::RollDamper => Surface::Aileron,
        }
    }
    /// Whether the sensed signal goes through the washout.
    pub fn washed_out(self) -> bool {
        matches!(self, Loop::YawDamper)
    }
    /// Unit of the gain.
    pub fn gain_unit(self) -> String {
        format!("norm/({})", self.sensor().unit())
    }
    /// Default gain limit |K_max|: the gain at which the loop commands the whole surface
    /// range (1 normalised unit) for a sensed 5°/s of pitch or yaw rate, 10°/s of roll
    /// rate, or 5° of sideslip or angle of attack (fq's choice, `--gain-limit` sets it).
    pub fn default_limit(self) -> f64 {
        let deg = std::f64::consts::PI / 180.0;
        match self {
            Loop::RollDamper => 1.0 / (10.0 * deg),
            _ => 1.0 / (5.0 * deg),
        }
    }
}

impl std::fmt::Display for Loop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The lags of the augmentation, s (0 = no lag, no state).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Lags {
    /// First-order actuator lag τ_a of each surface a loop drives.
    pub actuator_s: f64,
    /// First-order lag τ_s of each sensed signal.
    pub sensor_s: f64,
    /// Washout time constant τ_w of the yaw damper (0 = no washout).
    pub washout_s: f64,
}

impl Default for Lags {
    fn default() -> Self {
        Lags {
            actuator_s: DEFAULT_ACTUATOR_LAG_S,
            sensor_s: DEFAULT_SENSOR_LAG_S,
            washout_s: DEFAULT_WASHOUT_S,
        }
    }
}

impl Lags {
    /// Checked: finite and not negative.
    pub fn check(&self) -> crate::Result<()> {
        for (name, v) in [
            ("actuator lag", self.actuator_s),
            ("sensor lag", self.sensor_s),
            ("washout time constant", self.washout_s),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(crate::Error::Invalid(format!(
                    "{name} {v} s: must be a finite number of seconds, 0 or more"
                )));
            }
        }
        Ok(())
    }
}

/// The linear plant the loops close around: ẋ = A x + B δ + G w_gust.
#[derive(Debug, Clone)]
pub struct Plant {
    /// A, n × n.
    pub a: DMatrix<f64>,
    /// B for the surface commands (elevator, aileron, rudder), n × 3, per normalised unit.
    pub b: DMatrix<f64>,
    /// G for the gusts (u, v, w), n × 3, per m/s.
    pub g: DMatrix<f64>,
    /// The sensed signals q, p, r, β, α as rows over the states, 5 × n.
    pub sensors: DMatrix<f64>,
    /// State names.
    pub states: Vec<String>,
}

impl Plant {
    /// The plant of a linearised trim point: the states u v w p q r φ θ of the full
    /// body-axis model (ψ and h left out, as for the modes), then its FCS filter states
    /// if it has any (`--fcs-dynamics`); β = v/V and α = (u₀ w − w₀ u)/V² linearised
    /// about the trim.
    pub fn from_point(lin: &Linearisation, trim: &TrimPoint) -> crate::Result<Plant> {
        let full = &lin.full;
        let need = ["u", "v", "w", "p", "q", "r", "phi", "theta"];
        for (i, n) in need.iter().enumerate() {
            if full.states.get(i).map(|s| s.name.as_str()) != Some(*n) {
                return Err(crate::Error::Invalid(format!(
                    "the linear model's state {i} is not {n}: fq sas needs the full body-axis form"
                )));
            }
        }
        let input = |name: &str| {
            full.inputs
                .iter()
                .position(|s| s.name == name)
                .ok_or_else(|| {
                    crate::Error::Invalid(format!("the linear model has no input {name}"))
                })
        };
        let cols_b = [
            input("elevator_cmd")?,
            input("aileron_cmd")?,
            input("rudder_cmd")?,
        ];
        let cols_g = [input("u_gust")?, input("v_gust")?, input("w_gust")?];
        let rows: Vec<usize> = (0..N_RIGID)
            .chain(crate::linearise::FULL.len()..full.a.nrows())
            .collect();
        let n = rows.len();
        let a = DMatrix::from_fn(n, n, |i, j| full.a[(rows[i], rows[j])]);
        let b = DMatrix::from_fn(n, 3, |i, j| full.b[(rows[i], cols_b[j])]);
        let g = DMatrix::from_fn(n, 3, |i, j| full.b[(rows[i], cols_g[j])]);
        let (u0, w0) = (trim.state[idx::U], trim.state[idx::W]);
        let v2 = u0 * u0 + trim.state[idx::V].powi(2) + w0 * w0;
        let vt = v2.sqrt();
        if !(vt.is_finite() && vt > 0.0) {
            return Err(crate::Error::Invalid(format!(
                "airspeed {vt} m/s at the trim: no sideslip or angle of attack to sense"
            )));
        }
        let mut s = DMatrix::zeros(5, n);
        s[(Sensor::Q.index(), 4)] = 1.0;
        s[(Sensor::P.index(), 3)] = 1.0;
        s[(Sensor::R.index(), 5)] = 1.0;
        s[(Sensor::Beta.index(), 1)] = 1.0 / vt;
        s[(Sensor::Alpha.index(), 0)] = -w0 / (u0 * u0 + w0 * w0);
        s[(Sensor::Alpha.index(), 2)] = u0 / (u0 * u0 + w0 * w0);
        let names = rows
            .iter()
            .map(|&i| full.states[i].name.to_string())
            .collect();
        Plant::new(a, b, g, s, names)
    }

    /// A plant from its matrices (checked dimensions, finite entries).
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        g: DMatrix<f64>,
        sensors: DMatrix<f64>,
        states: Vec<String>,
    ) -> crate::Result<Plant> {
        let n = a.nrows();
        let ok = a.ncols() == n
            && b.shape() == (n, 3)
            && g.shape() == (n, 3)
            && sensors.shape() == (5, n)
            && states.len() == n;
        if !ok {
            return Err(crate::Error::Invalid(format!(
                "plant dimensions: A {:?}, B {:?}, G {:?}, sensors {:?}, {} names (need n×n, n×3, n×3, 5×n, n)",
                a.shape(),
                b.shape(),
                g.shape(),
                sensors.shape(),
                states.len()
            )));
        }
        if a.iter()
            .chain(b.iter())
            .chain(g.iter())
            .chain(sensors.iter())
            .any(|x| !x.is_finite())
        {
            return Err(crate::Error::Invalid(
                "plant matrices have non-finite entries".into(),
            ));
        }
        Ok(Plant {
            a,
            b,
            g,
            sensors,
            states,
        })
    }

    /// The gain sign that adds damping (or stiffness) in a loop, from the sign of the
    /// control derivative it acts through: −sign(M_δe) for the pitch damper and α loop,
    /// −sign(L_δa) for the roll damper, −sign(N_δr) for the yaw damper, +sign(N_δr) for
    /// the sideslip loop. +1 when the derivative is 0 (or the plant is not rigid-body).
    pub fn damping_sign(&self, l: Loop) -> f64 {
        if self.a.nrows() < N_RIGID {
            return 1.0;
        }
        let (row, col, flip) = match l {
            Loop::PitchDamper | Loop::Alpha => (4, 0, -1.0),
            Loop::RollDamper => (3, 1, -1.0),
            Loop::YawDamper => (5, 2, -1.0),
            Loop::Sideslip => (5, 2, 1.0),
        };
        let d = self.b[(row, col)];
        if d == 0.0 { 1.0 } else { flip * d.signum() }
    }
}

/// The airspeed of a trim point's state, m/s (√(u² + v² + w²), the air at rest).
pub fn trim_airspeed(trim: &TrimPoint) -> f64 {
    let (u, v, w) = (trim.state[idx::U], trim.state[idx::V], trim.state[idx::W]);
    (u * u + v * v + w * w).sqrt()
}

/// A loop with its gain.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LoopGain {
    /// The loop.
    #[serde(rename = "loop")]
    pub kind: Loop,
    /// Gain, normalised command per SI unit of the sensed signal.
    pub gain: f64,
}

/// The augmented, closed-loop linear system.
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    /// Closed-loop A over the plant states then the extra states.
    pub a: DMatrix<f64>,
    /// Gust inputs (u, v, w), per m/s.
    pub g: DMatrix<f64>,
    /// Number of plant states (the first rows).
    pub n_plant: usize,
    /// Names of the extra states.
    pub extra_states: Vec<String>,
    /// Row over the states of each surface's command (the loops' sum, before the actuator).
    pub command: [Option<nalgebra::RowDVector<f64>>; 3],
    /// Row over the states of each surface's command as it reaches the aircraft (after the actuator).
    pub applied: [Option<nalgebra::RowDVector<f64>>; 3],
    /// With one surface's loops broken at its actuator input: the column where the
    /// external command enters (and `command` of that surface is the returned signal).
    pub broken_input: Option<nalgebra::DVector<f64>>,
}

/// Build the closed loop. With `broken = Some(surface)`, that surface's command is cut at
/// the actuator input: `broken_input` is where an external command enters, and
/// `command[surface]` is what the loops would have commanded (the loop transfer's output).
pub fn close(
    plant: &Plant,
    lags: &Lags,
    gains: &[LoopGain],
    broken: Option<Surface>,
) -> crate::Result<ClosedLoop> {
    lags.check()?;
    let n = plant.a.nrows();
    let mut names = Vec::new();
    let mut next = n;
    let mut used_surf = [false; 3];
    let mut used_sens = [false; 5];
    let mut washed = false;
    for lg in gains {
        used_surf[lg.kind.surface().index()] = true;
        used_sens[lg.kind.sensor().index()] = true;
        washed |= lg.kind.washed_out();
    }
    let mut act = [None; 3];
    if lags.actuator_s > 0.0 {
        for s in Surface::ALL {
            if used_surf[s.index()] {
                act[s.index()] = Some(next);
                names.push(format!("actuator_{}", s.as_str()));
                next += 1;
            }
        }
    }
    let mut sen = [None; 5];
    if lags.sensor_s > 0.0 {
        for s in Sensor::ALL {
            if used_sens[s.index()] {
                sen[s.index()] = Some(next);
                names.push(format!("sensor_{}", s.as_str()));
                next += 1;
            }
        }
    }
    let wo = if washed && lags.washout_s > 0.0 {
        names.push("washout_r".to_string());
        next += 1;
        Some(next - 1)
    } else {
        None
    };
    let big = next;
    let row_of_plant = |r: usize| {
        let mut v = nalgebra::RowDVector::zeros(big);
        for j in 0..n {
            v[j] = plant.sensors[(r, j)];
        }
        v
    };
    let unit = |i: usize| {
        let mut v = nalgebra::RowDVector::zeros(big);
        v[i] = 1.0;
        v
    };
    // The sensed signal of each sensor (the sensor state, or the plant output).
    let sensed: Vec<nalgebra::RowDVector<f64>> = Sensor::ALL
        .iter()
        .map(|s| match sen[s.index()] {
            Some(i) => unit(i),
            None => row_of_plant(s.index()),
        })
        .collect();
    let mut command: [Option<nalgebra::RowDVector<f64>>; 3] = [None, None, None];
    for lg in gains {
        let mut sig = sensed[lg.kind.sensor().index()].clone();
        if lg.kind.washed_out()
            && let Some(w) = wo
        {
            sig -= unit(w);
        }
        let c = command[lg.kind.surface().index()]
            .get_or_insert_with(|| nalgebra::RowDVector::zeros(big));
        *c += sig * lg.gain;
    }
    let mut m = DMatrix::zeros(big, big);
    for i in 0..n {
        for j in 0..n {
            m[(i, j)] = plant.a[(i, j)];
        }
    }
    let mut applied: [Option<nalgebra::RowDVector<f64>>; 3] = [None, None, None];
    let mut broken_input = None;
    for s in Surface::ALL {
        let k = s.index();
        let Some(c) = &command[k] else { continue };
        let is_broken = broken == Some(s);
        // What drives the actuator (or the aircraft, without one): the loops' command,
        // or nothing when broken (the external input enters instead).
        match act[k] {
            Some(ia) => {
                let ta = lags.actuator_s;
                m[(ia, ia)] = -1.0 / ta;
                if is_broken {
                    let mut col = nalgebra::DVector::zeros(big);
                    col[ia] = 1.0 / ta;
                    broken_input = Some(col);
                } else {
                    for j in 0..big {
                        m[(ia, j)] += c[j] / ta;
                    }
                }
                for i in 0..n {
                    m[(i, ia)] += plant.b[(i, k)];
                }
                applied[k] = Some(unit(ia));
            }
            None => {
                if is_broken {
                    let mut col = nalgebra::DVector::zeros(big);
                    for i in 0..n {
                        col[i] = plant.b[(i, k)];
                    }
                    broken_input = Some(col);
                } else {
                    for i in 0..n {
                        for j in 0..big {
                            m[(i, j)] += plant.b[(i, k)] * c[j];
                        }
                    }
                    applied[k] = Some(c.clone());
                }
            }
        }
    }
    if let Some(s) = broken
        && broken_input.is_none()
    {
        return Err(crate::Error::Invalid(format!(
            "no loop drives {}: nothing to break there",
            s.as_str()
        )));
    }
    for s in Sensor::ALL {
        if let Some(i) = sen[s.index()] {
            let ts = lags.sensor_s;
            for j in 0..n {
                m[(i, j)] += plant.sensors[(s.index(), j)] / ts;
            }
            m[(i, i)] -= 1.0 / ts;
        }
    }
    if let Some(w) = wo {
        let tw = lags.washout_s;
        let r = &sensed[Sensor::R.index()];
        for j in 0..big {
            m[(w, j)] += r[j] / tw;
        }
        m[(w, w)] -= 1.0 / tw;
    }
    let mut g = DMatrix::zeros(big, 3);
    for i in 0..n {
        for j in 0..3 {
            g[(i, j)] = plant.g[(i, j)];
        }
    }
    Ok(ClosedLoop {
        a: m,
        g,
        n_plant: n,
        extra_states: names,
        command,
        applied,
        broken_input,
    })
}

/// A root of the augmented system that is not one of the aircraft's modes.
pub use crate::modes::ExtraRoot;

/// The modes of a closed loop, named.
#[derive(Debug, Clone)]
pub struct AugmentedModes {
    /// The aircraft's modes (named by [`crate::modes::analyse`]; no hand-method
    /// approximations, which describe the bare aircraft).
    pub modes: ModeSet,
    /// The lag, sensor and washout roots.
    pub extra: Vec<ExtraRoot>,
    /// The smallest rigid-body participation among the roots kept as the aircraft's.
    pub min_rigid_participation: f64,
}

/// The rigid-body participation a root needs to be kept as one of the aircraft's modes;
/// every root left out must have at most 1 − this. A closed loop whose roots do not
/// split so (a roll mode merged with the washout root into one oscillation, say) is not
/// named or graded: [`augmented_modes`] refuses it, and the design treats it as infeasible.
pub use crate::modes::MIN_RIGID_PARTICIPATION;

/// Name the modes of a closed loop around a [`Plant::from_point`] plant.
pub fn augmented_modes(
    cl: &ClosedLoop,
    lin: &Linearisation,
    trim: &TrimPoint,
    wingspan: f64,
    chord: f64,
) -> crate::Result<AugmentedModes> {
    if cl.n_plant < N_RIGID {
        return Err(crate::Error::Invalid(format!(
            "the modes are named on {N_RIGID} rigid-body states; this plant has {}",
            cl.n_plant
        )));
    }
    let sp = modes::split_rigid(&cl.a, N_RIGID)?;
    let mut l = lin.clone();
    // the classifier sees the aircraft's roots only (any FCS states of the plant are in
    // the closed loop)
    let nf = crate::linearise::FULL.len();
    l.full.a = l.full.a.view((0, 0), (nf, nf)).into_owned();
    for i in 0..N_RIGID {
        for j in 0..N_RIGID {
            l.full.a[(i, j)] = sp.a[(i, j)];
        }
    }
    let mut modes = modes::analyse(&l, trim, wingspan, chord)?;
    modes.approximations.clear();
    let (extra, min_rigid) = (sp.extra, sp.min_rigid_participation);
    Ok(AugmentedModes {
        modes,
        extra,
        min_rigid_participation: min_rigid,
    })
}

/// Everything fixed while the gains vary.
#[derive(Debug, Clone)]
pub struct Problem<'a> {
    /// The plant.
    pub plant: Plant,
    /// The lags.
    pub lags: Lags,
    /// The loops, with their gain limits |K_max|.
    pub loops: Vec<(Loop, f64)>,
    /// The bare linearisation (for the classifier).
    pub lin: &'a Linearisation,
    /// The trim.
    pub trim: &'a TrimPoint,
    /// Wing span, m.
    pub wingspan: f64,
    /// Mean chord, m.
    pub chord: f64,
    /// Criteria.
    pub criteria: &'a CriteriaSet,
    /// Class.
    pub class: AircraftClass,
    /// Category.
    pub category: Category,
    /// Flight phase.
    pub phase: Option<FlightPhase>,
    /// Target Level (1..3).
    pub target_level: u8,
    /// Required relative margin to the target Level's bounds (0.1 = 10 %).
    pub margin: f64,
}

/// A closed loop graded.
#[derive(Debug, Clone)]
pub struct Graded {
    /// The gains.
    pub gains: Vec<LoopGain>,
    /// The named modes and the extra roots.
    pub modes: AugmentedModes,
    /// What the criteria read.
    pub values: ModeValues,
    /// The graded requirements.
    pub assessment: Assessment,
    /// Relative margin of each requirement to the target Level.
    pub margins: Vec<LevelMargin>,
}

impl Graded {
    /// The ids of the requirements not evaluated on this closed loop (no margin to the
    /// target): on the bare aircraft, the ones a design does not hold against it.
    pub fn unevaluated(&self) -> Vec<String> {
        self.margins
            .iter()
            .filter(|m| m.margin_ratio.is_none())
            .map(|m| m.id.clone())
            .collect()
    }
}

impl Problem<'_> {
    /// The gains for scaled values z_i = K_i/K_max,i.
    pub fn gains(&self, z: &[f64]) -> Vec<LoopGain> {
        self.loops
            .iter()
            .zip(z)
            .map(|(&(kind, lim), &zi)| LoopGain {
                kind,
                gain: zi * lim,
            })
            .collect()
    }
    /// Close the loops at these gains, name the modes and grade them.
    pub fn grade(&self, gains: &[LoopGain]) -> crate::Result<Graded> {
        let cl = close(&self.plant, &self.lags, gains, None)?;
        self.grade_closed(&cl, gains)
    }
    /// Name the modes of a closed loop built some other way (the LQR design's) and
    /// grade them; `gains` is what [`Graded::gains`] records (empty for a state feedback).
    pub fn grade_closed(&self, cl: &ClosedLoop, gains: &[LoopGain]) -> crate::Result<Graded> {
        let modes = augmented_modes(cl, self.lin, self.trim, self.wingspan, self.chord)?;
        let values = crate::pipeline::mode_values(&modes.modes);
        let assessment = criteria::assess_phase(
            self.criteria,
            self.class,
            self.category,
            self.phase,
            &values,
        );
        let margins = criteria::margins_to_level(
            self.criteria,
            self.class,
            self.category,
            self.phase,
            &values,
            self.target_level,
        );
        Ok(Graded {
            gains: gains.to_vec(),
            modes,
            values,
            assessment,
            margins,
        })
    }
    /// How far a graded closed loop is from meeting the target with the margin: 0 when
    /// it does. A requirement not evaluated counts as failed unless it is not evaluated
    /// on the bare aircraft either (`bare_missing`: not applicable there, e.g. 3.3.1.4
    /// with real roll and spiral roots); an unstable extra root counts as failed.
    pub fn violation(&self, g: &Graded, bare_missing: &[String]) -> f64 {
        self.violation_at(g, bare_missing, self.margin)
    }
    fn violation_at(&self, g: &Graded, bare_missing: &[String], margin: f64) -> f64 {
        let mut v = 0.0;
        for m in &g.margins {
            match m.margin_ratio {
                Some(r) => {
                    let r = r.clamp(-10.0, 10.0);
                    if r < margin {
                        v += (margin - r).powi(2);
                    }
                }
                None if bare_missing.contains(&m.id) => {}
                None => v += 1.0,
            }
        }
        for x in &g.modes.extra {
            if x.eigenvalue[0] >= 0.0 {
                v += (1.0 + x.eigenvalue[0]).powi(2);
            }
        }
        v
    }
    /// The requirements short of the target with the margin, with their margins.
    pub fn short(&self, g: &Graded, bare_missing: &[String]) -> Vec<(String, Option<f64>)> {
        g.margins
            .iter()
            .filter(|m| match m.margin_ratio {
                Some(r) => r < self.margin,
                None => !bare_missing.contains(&m.id),
            })
            .map(|m| (m.id.clone(), m.margin_ratio))
            .collect()
    }
}

/// The result of [`design`].
#[derive(Debug, Clone)]
pub struct Design {
    /// The bare aircraft graded through the same path (zero gains, no loops).
    pub bare: Graded,
    /// The advised gains graded (or, when `reached` is false, the least infeasible found).
    pub augmented: Graded,
    /// Whether every requirement reaches the target Level with the margin.
    pub reached: bool,
    /// The requirements that do not (empty when `reached`), with their margins.
    pub short: Vec<(String, Option<f64>)>,
    /// Σ(K_i/K_max,i)² of the gains.
    pub norm2: f64,
    /// Closed loops graded during the search.
    pub evaluations: usize,
}

/// A closed loop's (Σz², violation) at scaled gains z.
type EvalFn<'a> = dyn FnMut(&[f64]) -> crate::Result<(f64, f64)> + 'a;

/// Scaled grid values of the starting search, a fraction of each gain limit.
const GRID: [f64; 7] = [-0.5, -0.15, -0.04, 0.0, 0.04, 0.15, 0.5];
/// Penalty weights of the successive Nelder–Mead searches.
const PENALTIES: [f64; 4] = [1e2, 1e4, 1e6, 1e8];
/// Nelder–Mead iterations per penalty weight.
const NM_ITERATIONS: usize = 300;
/// What an infeasible point costs in the barrier search (more than any feasible Σz² ≤ n).
const BARRIER: f64 = 1e6;
/// How far inside the margin the penalty search aims (relative to the bounds).
const SEARCH_MARGIN_EXTRA: f64 = 2e-3;
/// Rounds of pair moves (each over every ordered pair of gains and fraction).
const PAIR_ROUNDS: usize = 6;
/// Fractions by which a pair move shrinks one gain.
const PAIR_FRACTIONS: [f64; 2] = [0.1, 0.03];
/// Bisection steps of a pair move's compensating gain.
const PAIR_BISECTIONS: usize = 10;
/// Bisection steps of the coordinate-wise shrink.
const SHRINK_STEPS: usize = 30;

/// Find the smallest gains (in Σ(K_i/K_max,i)²) that bring every requirement to the
/// target Level with the margin; see the module doc for the method.
pub fn design(p: &Problem) -> crate::Result<Design> {
    if !(1..=3).contains(&p.target_level) {
        return Err(crate::Error::Invalid(format!(
            "target Level {}: must be 1, 2 or 3",
            p.target_level
        )));
    }
    if !(p.margin.is_finite() && (0.0..1.0).contains(&p.margin)) {
        return Err(crate::Error::Invalid(format!(
            "margin {}: must be at least 0 and below 100 %",
            p.margin
        )));
    }
    if p.loops.is_empty() {
        return Err(crate::Error::Invalid("no loops to design".into()));
    }
    for &(l, lim) in &p.loops {
        if !(lim.is_finite() && lim > 0.0) {
            return Err(crate::Error::Invalid(format!(
                "gain limit of {l} is {lim}: must be a positive number"
            )));
        }
    }
    let bare = p.grade(&[])?;
    let bare_missing = bare.unevaluated();
    let n = p.loops.len();
    let mut evals = 0usize;
    // The penalty search aims a little inside the margin (a penalty minimum lies on the
    // infeasible side of its constraints); feasibility is then judged at the margin itself.
    let mut evals_search = 0usize;
    let mut search = |z: &[f64]| -> crate::Result<(f64, f64)> {
        evals_search += 1;
        let g = p.grade(&p.gains(z))?;
        Ok((
            z.iter().map(|x| x * x).sum::<f64>(),
            p.violation_at(&g, &bare_missing, p.margin + SEARCH_MARGIN_EXTRA),
        ))
    };
    // 1. Grid start: the feasible point of least norm, else the least infeasible.
    let mut best: Option<(Vec<f64>, f64, f64)> = None;
    let total = GRID.len().pow(n as u32);
    for code in 0..total {
        let mut c = code;
        let z: Vec<f64> = (0..n)
            .map(|_| {
                let v = GRID[c % GRID.len()];
                c /= GRID.len();
                v
            })
            .collect();
        let (f, v) = match search(&z) {
            Ok(x) => x,
            Err(crate::Error::Numerical { .. }) => continue,
            Err(e) => return Err(e),
        };
        let better = match &best {
            None => true,
            Some((_, bf, bv)) => (v, f) < (*bv, *bf) && !(*bv == 0.0 && v > 0.0),
        };
        if better {
            best = Some((z, f, v));
        }
    }
    let Some((mut z, _, _)) = best else {
        return Err(crate::Error::numerical(
            crate::error::NumericalKind::Search,
            "no closed loop of the starting grid could be analysed",
        ));
    };
    // 2. Penalty Nelder–Mead in the box |z_i| <= 1.
    for &mu in &PENALTIES {
        let mut obj = |x: &[f64]| -> f64 {
            let xc: Vec<f64> = x.iter().map(|v| v.clamp(-1.0, 1.0)).collect();
            let out = x
                .iter()
                .map(|v| (v.abs() - 1.0).max(0.0).powi(2))
                .sum::<f64>()
                * 1e3;
            match search(&xc) {
                Ok((f, v)) => f + mu * v + out,
                Err(_) => f64::INFINITY,
            }
        };
        z = nelder_mead(&mut obj, &z, 0.05, NM_ITERATIONS);
        for v in &mut z {
            *v = v.clamp(-1.0, 1.0);
        }
    }
    let mut eval = |z: &[f64]| -> crate::Result<(f64, f64)> {
        evals += 1;
        let g = p.grade(&p.gains(z))?;
        Ok((
            z.iter().map(|x| x * x).sum::<f64>(),
            p.violation(&g, &bare_missing),
        ))
    };
    // 3. If still short, scale up along the ray; then shrink each gain in turn.
    let feasible = |x: &[f64], ev: &mut EvalFn| ev(x).map(|(_, v)| v == 0.0).unwrap_or(false);
    if !feasible(&z, &mut eval) {
        let zmax = z.iter().map(|v| v.abs()).fold(0.0, f64::max);
        if zmax > 0.0 {
            let top: Vec<f64> = z.iter().map(|v| v / zmax).collect();
            if feasible(&top, &mut eval) {
                let (mut lo, mut hi) = (zmax, 1.0);
                for _ in 0..SHRINK_STEPS {
                    let mid = 0.5 * (lo + hi);
                    let x: Vec<f64> = top.iter().map(|v| v * mid).collect();
                    if feasible(&x, &mut eval) {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                z = top.iter().map(|v| v * hi).collect();
            }
        }
    }
    // 4. From a feasible point: a barrier Nelder–Mead (an infeasible point never beats a
    //    feasible one), which can trade one gain against another along an active
    //    constraint where the coordinate shrink cannot; then the shrink.
    if feasible(&z, &mut eval) {
        let mut barrier = |x: &[f64]| -> f64 {
            if x.iter().any(|v| v.abs() > 1.0) {
                return f64::INFINITY;
            }
            match eval(x) {
                Ok((f, v)) if v > 0.0 => BARRIER + f + v,
                Ok((f, _)) => f,
                Err(_) => f64::INFINITY,
            }
        };
        let zb = nelder_mead(&mut barrier, &z, 0.02, NM_ITERATIONS);
        if barrier(&zb) < barrier(&z) {
            z = zb;
        }
    }
    // 5. Shrink each gain alone; then pair moves (one gain smaller by a fraction, another
    //    larger just enough to stay feasible, kept when the norm falls: what an active
    //    constraint shared by two loops needs, e.g. the Dutch-roll zeta*omega_n held by
    //    both the yaw and the roll damper); then the shrink again.
    if feasible(&z, &mut eval) {
        for stage in 0..2 {
            for _pass in 0..2 {
                for i in 0..n {
                    if z[i] == 0.0 {
                        continue;
                    }
                    let mut x = z.clone();
                    x[i] = 0.0;
                    if feasible(&x, &mut eval) {
                        z = x;
                        continue;
                    }
                    let (mut lo, mut hi) = (0.0, 1.0);
                    for _ in 0..SHRINK_STEPS {
                        let mid = 0.5 * (lo + hi);
                        let mut x = z.clone();
                        x[i] *= mid;
                        if feasible(&x, &mut eval) {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    z[i] *= hi;
                }
            }

            if stage == 1 {
                break;
            }
            for _round in 0..PAIR_ROUNDS {
                let mut improved = false;
                for &frac in &PAIR_FRACTIONS {
                    for i in 0..n {
                        if z[i] == 0.0 {
                            continue;
                        }
                        for j in 0..n {
                            if j == i {
                                continue;
                            }
                            let mut x = z.clone();
                            x[i] *= 1.0 - frac;
                            let saving = z[i] * z[i] - x[i] * x[i];
                            let top = (z[j] * z[j] + saving).sqrt().min(1.0);
                            let signs: &[f64] = if z[j] > 0.0 {
                                &[1.0]
                            } else if z[j] < 0.0 {
                                &[-1.0]
                            } else {
                                &[1.0, -1.0]
                            };
                            for &sg in signs {
                                x[j] = sg * top;
                                if !feasible(&x, &mut eval) {
                                    continue;
                                }
                                let (mut lo, mut hi) = (z[j].abs(), top);
                                for _ in 0..PAIR_BISECTIONS {
                                    let mid = 0.5 * (lo + hi);
                                    x[j] = sg * mid;
                                    if feasible(&x, &mut eval) {
                                        hi = mid;
                                    } else {
                                        lo = mid;
                                    }
                                }
                                x[j] = sg * hi;
                                let nx: f64 = x.iter().map(|v| v * v).sum();
                                let nz: f64 = z.iter().map(|v| v * v).sum();
                                if nx < nz * (1.0 - 1e-9) {
                                    z = x.clone();
                                    improved = true;
                                }
                                break;
                            }
                        }
                    }
                }
                if !improved {
                    break;
                }
            }
        }
    }
    let augmented = p.grade(&p.gains(&z))?;
    evals += 1 + evals_search;
    let short = p.short(&augmented, &bare_missing);
    let reached = p.violation(&augmented, &bare_missing) == 0.0;
    Ok(Design {
        bare,
        augmented,
        reached,
        short,
        norm2: z.iter().map(|x| x * x).sum(),
        evaluations: evals,
    })
}

/// Nelder–Mead minimisation from `x0` with initial simplex step `step` (standard
/// coefficients 1, 2, 0.5, 0.5); deterministic.
fn nelder_mead(f: &mut dyn FnMut(&[f64]) -> f64, x0: &[f64], step: f64, iters: usize) -> Vec<f64> {
    let n = x0.len();
    let mut pts: Vec<Vec<f64>> = vec![x0.to_vec()];
    for i in 0..n {
        let mut p = x0.to_vec();
        p[i] += if p[i] > 0.5 { -step } else { step };
        pts.push(p);
    }
    let mut vals: Vec<f64> = pts.iter().map(|p| f(p)).collect();
    for _ in 0..iters {
        let mut idx: Vec<usize> = (0..=n).collect();
        idx.sort_by(|&a, &b| vals[a].total_cmp(&vals[b]));
        pts = idx.iter().map(|&i| pts[i].clone()).collect();
        vals = idx.iter().map(|&i| vals[i]).collect();
        let spread = (vals[n] - vals[0]).abs();
        let size = pts
            .iter()
            .skip(1)
            .map(|p| {
                p.iter()
                    .zip(&pts[0])
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        if spread.is_finite() && spread < 1e-12 && size < 1e-9 {
            break;
        }
        let cen: Vec<f64> = (0..n)
            .map(|j| pts[..n].iter().map(|p| p[j]).sum::<f64>() / n as f64)
            .collect();
        let along =
            |t: f64| -> Vec<f64> { (0..n).map(|j| cen[j] + t * (pts[n][j] - cen[j])).collect() };
        let xr = along(-1.0);
        let fr = f(&xr);
        if fr < vals[0] {
            let xe = along(-2.0);
            let fe = f(&xe);
            if fe < fr {
                pts[n] = xe;
                vals[n] = fe;
            } else {
                pts[n] = xr;
                vals[n] = fr;
            }
        } else if fr < vals[n - 1] {
            pts[n] = xr;
            vals[n] = fr;
        } else {
            let (xc, fc) = if fr < vals[n] {
                let x = along(-0.5);
                let v = f(&x);
                (x, v)
            } else {
                let x = along(0.5);
                let v = f(&x);
                (x, v)
            };
            if fc < vals[n].min(fr) {
                pts[n] = xc;
                vals[n] = fc;
            } else {
                for i in 1..=n {
                    let p: Vec<f64> = (0..n)
                        .map(|j| pts[0][j] + 0.5 * (pts[i][j] - pts[0][j]))
                        .collect();
                    vals[i] = f(&p);
                    pts[i] = p;
                }
            }
        }
    }
    let best = (0..=n)
        .min_by(|&a, &b| vals[a].total_cmp(&vals[b]))
        .unwrap_or(0);
    pts[best].clone()
}

/// A design with everything `fq sas` reports about it.
#[derive(Debug, Clone)]
pub struct Advice {
    /// The gains and the bare and augmented gradings.
    pub design: Design,
    /// Each surface's margins, broken at its actuator, at the design gains.
    pub margins: Vec<freq::LoopMargins>,
    /// Surface activity per unit gust at the design gains.
    pub gust: Vec<freq::GustActivity>,
    /// Each loop's root locus.
    pub loci: Vec<locus::Locus>,
    /// The LQR design for comparison ([`lqr`]; `None` when only given gains are graded,
    /// or when no LQR closed loop could be analysed, with the reason in `lqr_error`).
    pub lqr: Option<lqr::LqrDesign>,
    /// Why there is no LQR design, when one was asked for and failed.
    pub lqr_error: Option<String>,
}

/// Samples of each root locus.
pub const LOCUS_POINTS: usize = 61;

/// Design the gains, then their margins, gust activity and root loci.
pub fn advise(p: &Problem) -> crate::Result<Advice> {
    let design = design(p)?;
    let gains = &design.augmented.gains;
    let margins = freq::margins(&p.plant, &p.lags, gains)?;
    let gust = freq::gust_activity(&p.plant, &p.lags, gains)?;
    let loci = (0..p.loops.len())
        .map(|i| locus::locus(p, gains, i, LOCUS_POINTS))
        .collect::<crate::Result<Vec<_>>>()?;
    let bare_missing = design.bare.unevaluated();
    let (lqr, lqr_error) = match lqr::design(p, &bare_missing) {
        Ok(d) => (Some(d), None),
        // The comparison never stops the advice: why it failed is reported instead.
        Err(e) => (None, Some(e.to_string())),
    };
    Ok(Advice {
        design,
        margins,
        gust,
        loci,
        lqr,
        lqr_error,
    })
}

/// Schema of the gains file that `fq sas --out` writes and `fq assess --sas` reads.
pub const GAINS_SCHEMA: &str = "fq-sas-gains/1";

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GainsFileRaw {
    schema: String,
    lags: Lags,
    #[serde(rename = "loop")]
    loops: Vec<GainEntryRaw>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GainEntryRaw {
    name: String,
    sensor: String,
    surface: String,
    gain: f64,
    unit: String,
}

/// Read a gains file (`fq-sas-gains/1`): its lags and loop gains, checked (known loops,
/// each once, sensor, surface and unit as the loop's, finite gains, valid lags).
pub fn read_gains(text: &str, file: &str) -> crate::Result<(Lags, Vec<LoopGain>)> {
    let raw: GainsFileRaw = toml::from_str(text)
        .map_err(|e| crate::Error::Invalid(format!("{file}: not a gains file: {e}")))?;
    if raw.schema != GAINS_SCHEMA {
        return Err(crate::Error::Invalid(format!(
            "{file}: schema {:?}, expected {GAINS_SCHEMA:?}",
            raw.schema
        )));
    }
    raw.lags
        .check()
        .map_err(|e| crate::Error::Invalid(format!("{file}: [lags]: {e}")))?;
    let mut gains: Vec<LoopGain> = Vec::new();
    for (i, e) in raw.loops.iter().enumerate() {
        let at = format!("{file}: [[loop]] {}", i + 1);
        let kind = Loop::parse(&e.name)
            .ok_or_else(|| crate::Error::Invalid(format!("{at}: unknown loop {:?}", e.name)))?;
        if gains.iter().any(|g| g.kind == kind) {
            return Err(crate::Error::Invalid(format!(
                "{at}: {kind} is given twice"
            )));
        }
        if e.sensor != kind.sensor().as_str()
            || e.surface != kind.surface().as_str()
            || e.unit != kind.gain_unit()
        {
            return Err(crate::Error::Invalid(format!(
                "{at}: {kind} senses {} and drives {} with gains in {}; the file says {}, {}, {}",
                kind.sensor().as_str(),
                kind.surface().as_str(),
                kind.gain_unit(),
                e.sensor,
                e.surface,
                e.unit
            )));
        }
        if !e.gain.is_finite() {
            return Err(crate::Error::Invalid(format!(
                "{at}: gain {} is not finite",
                e.gain
            )));
        }
        gains.push(LoopGain { kind, gain: e.gain });
    }
    if gains.is_empty() {
        return Err(crate::Error::Invalid(format!("{file}: no [[loop]]")));
    }
    Ok((raw.lags, gains))
}

/// Grade given gains (no design): the same report as [`advise`], with `reached` saying
/// whether these gains meet the target with the margin. The problem's loops must be the
/// gains' loops, in the same order.
pub fn evaluate(p: &Problem, gains: &[LoopGain]) -> crate::Result<Advice> {
    if gains.len() != p.loops.len() || gains.iter().zip(&p.loops).any(|(g, l)| g.kind != l.0) {
        return Err(crate::Error::Invalid(
            "the gains' loops are not the problem's loops".into(),
        ));
    }
    let bare = p.grade(&[])?;
    let bare_missing = bare.unevaluated();
    let augmented = p.grade(gains)?;
    let short = p.short(&augmented, &bare_missing);
    let reached = p.violation(&augmented, &bare_missing) == 0.0;
    let norm2 = gains
        .iter()
        .zip(&p.loops)
        .map(|(g, &(_, lim))| (g.gain / lim).powi(2))
        .sum();
    let design = Design {
        bare,
        augmented,
        reached,
        short,
        norm2,
        evaluations: 2,
    };
    let margins = freq::margins(&p.plant, &p.lags, gains)?;
    let gust = freq::gust_activity(&p.plant, &p.lags, gains)?;
    let loci = (0..p.loops.len())
        .map(|i| locus::locus(p, gains, i, LOCUS_POINTS))
        .collect::<crate::Result<Vec<_>>>()?;
    Ok(Advice {
        design,
        margins,
        gust,
        loci,
        lqr: None,
        lqr_error: None,
    })
}
