//! The compiled model and its evaluation (the hot path).

use super::mass::{LB_TO_SLUG, M3, MassModel, structural_to_body};
use super::program::{Op, Registry, run};
use super::propulsion::{Engine, EngineAir};
use super::table::Table;
use super::{AirState, Controls, Evaluation, MassProperties, SteadyLoad, Workspace};
use crate::dual::{LANES, Scalar, Tangent, lane};
use crate::units::{FT, IN, LBF, LBM, PSF, SLUG};

/// Force or moment axis system of the `<axis>` elements.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Frame {
    /// DRAG, SIDE, LIFT (wind axes, drag and lift positive aft and up).
    Wind,
    /// X, Y, Z body axes.
    Body,
    /// AXIAL, SIDE, NORMAL (body, axial and normal positive aft and up).
    AxialNormal,
    /// Stability axes (X/Y/Z frame="STABILITY"; forces: drag and lift signs).
    Stability,
}

/// Built-in inputs set from the state and the controls on every evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum In {
    QbarPsf,
    QbarUwPsf,
    QbarUvPsf,
    AlphaRad,
    AlphaDeg,
    BetaRad,
    BetaDeg,
    MagBetaRad,
    MagBetaDeg,
    AlphaDot,
    BetaDot,
    AlphaDotDeg,
    BetaDotDeg,
    Bi2Vel,
    Ci2Vel,
    HbMac,
    HbCg,
    QbarArea,
    AlphaWing,
    Re,
    P,
    Q,
    R,
    U,
    V,
    W,
    Vt,
    VtKts,
    Mach,
    MachU,
    VcKts,
    VcFps,
    VeKts,
    VeFps,
    Rho,
    Sigma,
    TempR,
    PressPsf,
    SoundFps,
    DensityAlt,
    PressureAlt,
    HslFt,
    HaglFt,
    Phi,
    Theta,
    Psi,
    PhiDeg,
    ThetaDeg,
    PsiDeg,
    VNorth,
    VEast,
    VDown,
    Vg,
    Hdot,
    Gamma,
    GammaDeg,
    Elevator,
    Aileron,
    Rudder,
    PitchTrim,
    Flaps,
    Speedbrake,
    Gear,
    Throttle(usize),
    Mixture(usize),
    /// Accelerations: n-pilot x/y/z (0..3), N x/y/z at the CG (3..6), pilot
    /// acceleration ft/s² (6..9).
    Accel(usize),
    Zero,
}

/// Map a built-in property name to its input, if it is one.
pub fn builtin_input(name: &str) -> Option<In> {
    use In::*;
    Some(match name {
        "aero/qbar-psf" => QbarPsf,
        "aero/qbarUW-psf" => QbarUwPsf,
        "aero/qbarUV-psf" => QbarUvPsf,
        "aero/alpha-rad" => AlphaRad,
        "aero/alpha-deg" => AlphaDeg,
        "aero/beta-rad" => BetaRad,
        "aero/beta-deg" => BetaDeg,
        "aero/mag-beta-rad" => MagBetaRad,
        "aero/mag-beta-deg" => MagBetaDeg,
        "aero/alphadot-rad_sec" => AlphaDot,
        "aero/betadot-rad_sec" => BetaDot,
        "aero/alphadot-deg_sec" => AlphaDotDeg,
        "aero/betadot-deg_sec" => BetaDotDeg,
        "aero/bi2vel" => Bi2Vel,
        "aero/ci2vel" => Ci2Vel,
        "aero/h_b-mac-ft" => HbMac,
        "aero/h_b-cg-ft" => HbCg,
        "aero/qbar-area" => QbarArea,
        "aero/alpha-wing-rad" => AlphaWing,
        "aero/Re" => Re,
        "velocities/p-aero-rad_sec" | "velocities/p-rad_sec" => P,
        "velocities/q-aero-rad_sec" | "velocities/q-rad_sec" => Q,
        "velocities/r-aero-rad_sec" | "velocities/r-rad_sec" => R,
        "velocities/u-aero-fps" | "velocities/u-fps" => U,
        "velocities/v-aero-fps" | "velocities/v-fps" => V,
        "velocities/w-aero-fps" | "velocities/w-fps" => W,
        "velocities/vt-fps" => Vt,
        "velocities/vtrue-kts" => VtKts,
        "velocities/mach" => Mach,
        "velocities/machU" => MachU,
        "velocities/vc-kts" => VcKts,
        "velocities/vc-fps" => VcFps,
        "velocities/ve-kts" => VeKts,
        "velocities/ve-fps" => VeFps,
        "atmosphere/rho-slugs_ft3" => Rho,
        "atmosphere/sigma" => Sigma,
        "atmosphere/T-R" => TempR,
        "atmosphere/P-psf" => PressPsf,
        "atmosphere/a-fps" => SoundFps,
        "atmosphere/density-altitude" => DensityAlt,
        "atmosphere/pressure-altitude" => PressureAlt,
        "position/h-sl-ft" => HslFt,
        "position/h-agl-ft" => HaglFt,
        "attitude/phi-rad" | "attitude/roll-rad" => Phi,
        "attitude/theta-rad" | "attitude/pitch-rad" => Theta,
        "attitude/psi-rad" | "attitude/heading-true-rad" => Psi,
        "fcs/elevator-cmd-norm" => Elevator,
        "fcs/aileron-cmd-norm" => Aileron,
        "fcs/rudder-cmd-norm" => Rudder,
        "fcs/pitch-trim-cmd-norm" => PitchTrim,
        "fcs/flap-cmd-norm" => Flaps,
        "fcs/speedbrake-cmd-norm" => Speedbrake,
        "gear/gear-cmd-norm" => Gear,
        "fcs/roll-trim-cmd-norm"
        | "fcs/yaw-trim-cmd-norm"
        | "fcs/spoiler-cmd-norm"
        | "simulation/sim-time-sec" => Zero,
        "attitude/phi-deg" => PhiDeg,
        "attitude/theta-deg" => ThetaDeg,
        "attitude/psi-deg" => PsiDeg,
        "velocities/v-north-fps" => VNorth,
        "velocities/v-east-fps" => VEast,
        "velocities/v-down-fps" => VDown,
        "velocities/vg-fps" => Vg,
        "velocities/h-dot-fps" => Hdot,
        "flight-path/gamma-rad" => Gamma,
        "flight-path/gamma-deg" => GammaDeg,
        "accelerations/n-pilot-x-norm" => Accel(0),
        "accelerations/n-pilot-y-norm" => Accel(1),
        "accelerations/n-pilot-z-norm" => Accel(2),
        "accelerations/Nx" => Accel(3),
        "accelerations/Ny" => Accel(4),
        "accelerations/Nz" | "forces/load-factor" => Accel(5),
        "accelerations/a-pilot-x-ft_sec2" => Accel(6),
        "accelerations/a-pilot-y-ft_sec2" => Accel(7),
        "accelerations/a-pilot-z-ft_sec2" => Accel(8),
        "accelerations/udot-ft_sec2"
        | "accelerations/vdot-ft_sec2"
        | "accelerations/wdot-ft_sec2" => Zero,
        _ => {
            let idx = |base: &str| -> Option<usize> {
                let rest = name.strip_prefix(base)?;
                if rest.is_empty() {
                    return Some(0);
                }
                let n = rest.strip_prefix('[')?.strip_suffix(']')?;
                n.parse().ok()
            };
            if let Some(i) = idx("fcs/throttle-cmd-norm") {
                Throttle(i)
            } else if let Some(i) = idx("fcs/mixture-cmd-norm") {
                Mixture(i)
            } else {
                return None;
            }
        }
    })
}

/// The compiled model.
#[derive(Debug, Clone)]
pub struct Compiled {
    /// Property names.
    pub reg: std::sync::Arc<Registry>,
    /// Tables used by the programs (shared between clones: they never change).
    pub tables: std::sync::Arc<Vec<Table>>,
    /// Programs: before the engines, after the engines, the part that
    /// depends on `aero/cl-squared`, and the statements that do not affect
    /// forces or moments (run only with `Workspace::diagnostics`).
    pub ops: [Vec<Op>; 4],
    /// Phases 0 and 1 cut to what a pass of the acceleration fixed point after the
    /// first reruns (the statements that read, directly or not, an acceleration or a
    /// value of the pass before); the rest keep their values from the pass before.
    pub accel_ops: [Vec<Op>; 2],
    /// This model's version among all models compiled or changed in this process (a
    /// workspace's memo of a fixed point belongs to one: [`FixedPointMemo`]).
    pub generation: u64,
    /// Every property a statement of phases 0 to 2 or an engine writes, sorted (a held
    /// input on one of them turns the cut passes off).
    pub stmt_targets: Vec<usize>,
    /// Maximum stack depth of the programs.
    pub max_depth: usize,
    /// Initial property values.
    pub initial: Vec<f64>,
    /// Constants set once per workspace (metrics, mass).
    pub constants: Vec<(usize, f64)>,
    /// Initial values with the constants: where every evaluation starts.
    pub fresh: Vec<f64>,
    /// Dynamic inputs.
    pub inputs: Vec<(usize, In)>,
    /// Aerodynamic functions (their properties) per axis.
    pub axis: [Vec<usize>; 6],
    /// Functions with `apply_at_cg`.
    pub axis_cg: [Vec<usize>; 6],
    /// Force axis system.
    pub force_frame: Frame,
    /// Moment axis system.
    pub moment_frame: Frame,
    /// `aero_ref_pt_shift_x` function value (property), if any.
    pub rp_shift: Option<usize>,
    /// Engines.
    pub engines: Vec<Engine>,
    /// Index of `aero/cl-squared`.
    pub clsq: usize,
    /// Passes over the cl-squared part (1, or 3 if lift itself depends on it).
    pub clsq_passes: usize,
    /// Axis-function properties computed in the cl-squared part.
    pub phase2_axis: Vec<usize>,
    /// Mass model.
    pub mass_model: MassModel,
    /// Weight, lbs.
    pub weight_lbs: f64,
    /// CG, structural inches.
    pub cg_in: [f64; 3],
    /// JSBSim inertia matrix, slug·ft².
    pub j: M3,
    /// Wing area ft², span ft, chord ft.
    pub sw_bw_cbar: [f64; 3],
    /// Wing incidence, rad.
    pub incidence: f64,
    /// AERORP, structural inches.
    pub aero_rp_in: [f64; 3],
    /// Mass-dependent constant properties: (index, which).
    pub mass_props: Vec<(usize, usize)>,
    /// Outputs of dynamic FCS elements held at their value.
    pub held: Vec<usize>,
    /// Whether any statement reads accelerations (fixed-point passes).
    pub reads_accel: bool,
    /// Whether a statement reads a property written at or after it in a pass, so that
    /// the fixed point's passes also carry values from one pass to the next (then a
    /// [`super::Workspace::steady_load`] evaluation still solves the fixed point).
    pub back_reads: bool,
    /// EYEPOINT, structural inches.
    pub eye_in: [f64; 3],
    /// The pilot command properties the model reads.
    pub commands_read: Vec<String>,
    /// The dynamic filters' states, in file order.
    pub filters: Vec<FcsState>,
    /// The property that switches the filters to their states (1) from their steady
    /// state (0, its initial value); `None` without filters.
    pub fcs_flag: Option<usize>,
}

/// One state of a dynamic FCS filter (`lag_filter`, `washout_filter`,
/// `lead_lag_filter`, `second_order_filter`): at steady state unless a workspace turns
/// the states on ([`super::Workspace::fcs_on`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FcsState {
    /// The state's name: the component's property (`fcs/yaw-damper-washout`), with
    /// `[1]`, `[2]` for the two states of a second-order filter.
    pub name: String,
    /// Its unit, from the filter input's property name (JSBSim units; "" if unknown).
    pub unit: String,
    /// Property holding the state's value.
    pub(crate) z: usize,
    /// Property the evaluation writes the state's derivative to.
    pub(crate) rate: usize,
    /// Property holding the filter's input.
    pub(crate) input: usize,
    /// Whether the state is 0 at steady state (the second state of a second-order
    /// filter); otherwise it equals the input.
    pub(crate) steady_zero: bool,
}

/// Pressure of the US 1976 standard atmosphere at sea level, psf (JSBSim).
const P_SL_PSF: f64 = 2_116.228_08;
/// psf per inHg (JSBSim's 70.7180803).
const PSF_PER_INHG: f64 = 70.718_080_3;
/// Sea-level density, slug/ft³ (ISA 1.225 kg/m³).
const RHO_SL_SLUG: f64 = 1.225 / (SLUG / (FT * FT * FT));

type V3<S> = [S; 3];
type Mat<S> = [[S; 3]; 3];

fn lift3<S: Scalar>(m: &M3) -> Mat<S> {
    m.map(|r| r.map(S::cst))
}

fn tw2b<S: Scalar>(alpha: S, beta: S) -> Mat<S> {
    let (ca, sa, cb, sb) = (alpha.cos(), alpha.sin(), beta.cos(), beta.sin());
    [
        [ca * cb, -(ca * sb), -sa],
        [sb, cb, S::cst(0.0)],
        [sa * cb, -(sa * sb), ca],
    ]
}

fn mv<S: Scalar>(m: &Mat<S>, v: V3<S>) -> V3<S> {
    std::array::from_fn(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
}

fn mtv<S: Scalar>(m: &Mat<S>, v: V3<S>) -> V3<S> {
    std::array::from_fn(|i| m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2])
}

fn solve3<S: Scalar>(m: &Mat<S>, b: V3<S>) -> V3<S> {
    let det = |m: &Mat<S>| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(m);
    if d.re().abs() < 1e-300 {
        return [S::cst(0.0); 3];
    }
    std::array::from_fn(|c| {
        let mut mc = *m;
        for r in 0..3 {
            mc[r][c] = b[r];
        }
        det(&mc) / d
    })
}

fn cross<S: Scalar>(a: V3<S>, b: V3<S>) -> V3<S> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn add3<S: Scalar>(a: V3<S>, b: V3<S>) -> V3<S> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `structural_to_body` of a location that carries a derivative.
fn s2b<S: Scalar>(r_in: V3<S>, cg_in: [f64; 3]) -> V3<S> {
    [
        (S::cst(cg_in[0]) - r_in[0]) / 12.0,
        (r_in[1] - cg_in[1]) / 12.0,
        (S::cst(cg_in[2]) - r_in[2]) / 12.0,
    ]
}

/// A geopotential altitude (m) as a geometric one in ft (JSBSim's Earth radius for the
/// conversion is US76's, 6 356 766 m).
fn geometric_ft<S: Scalar>(h: S) -> S {
    let r = crate::atmosphere::EARTH_RADIUS;
    h * r / (S::cst(r) - h) / FT
}

/// Density altitude, ft (geometric), as FGStandardAtmosphere::CalculateDensityAltitude:
/// the shared standard atmosphere with JSBSim's constants
/// ([`crate::atmosphere::Standard::Jsbsim`]), density in slug/ft³.
fn density_altitude_ft<S: Scalar>(rho: S) -> S {
    let si = rho * (SLUG / (FT * FT * FT));
    geometric_ft(crate::atmosphere::Standard::Jsbsim.density_altitude(si))
}

/// Pressure altitude, ft (geometric), as FGStandardAtmosphere::CalculatePressureAltitude
/// (JSBSim's constants, as [`density_altitude_ft`]).
fn pressure_altitude_ft<S: Scalar>(p_pa: S) -> S {
    geometric_ft(crate::atmosphere::Standard::Jsbsim.pressure_altitude(p_pa))
}

/// A north-east-down vector in body axes, Euler angles (φ, θ, ψ).
fn mtv_t<S: Scalar>(e: V3<S>, v: V3<S>) -> V3<S> {
    mv(&l2b(e), v)
}

fn l2b<S: Scalar>(e: V3<S>) -> Mat<S> {
    let (sp, cp, st, ct, ss, cs) = (
        e[0].sin(),
        e[0].cos(),
        e[1].sin(),
        e[1].cos(),
        e[2].sin(),
        e[2].cos(),
    );
    [
        [ct * cs, ct * ss, -st],
        [sp * st * cs - cp * ss, sp * st * ss + cp * cs, sp * ct],
        [cp * st * cs + sp * ss, cp * st * ss - sp * cs, cp * ct],
    ]
}

/// Body velocity to north-east-down (no wind), Euler angles (φ, θ, ψ).
fn ned<S: Scalar>(e: V3<S>, v: V3<S>) -> V3<S> {
    mtv(&l2b(e), v)
}

#[derive(Clone, Copy)]
struct Kin<S> {
    uvw: V3<S>,
    vt: S,
    alpha: S,
    beta: S,
    qbar: S,
    qbar_uw: S,
    qbar_uv: S,
    rho: S,
    a: S,
    mach: S,
}

/// The pilot commands of one evaluation on a scalar type: the three surfaces carry
/// their own derivative; every running engine's throttle gets `throttle_d` (value 0)
/// added, the linearisation's common throttle input.
pub(crate) struct Ctl<'a, S> {
    pub(crate) base: &'a Controls,
    pub(crate) elevator: S,
    pub(crate) aileron: S,
    pub(crate) rudder: S,
    pub(crate) throttle_d: S,
}

impl<'a> Ctl<'a, f64> {
    fn plain(c: &'a Controls) -> Self {
        Ctl {
            base: c,
            elevator: c.elevator,
            aileron: c.aileron,
            rudder: c.rudder,
            throttle_d: 0.0,
        }
    }
}

impl<S: Scalar> Ctl<'_, S> {
    fn throttle(&self, i: usize) -> S {
        let t = self.base.throttle.get(i).copied().unwrap_or(0.0);
        if S::TANGENT && self.base.engine_running.get(i).copied().unwrap_or(true) {
            self.throttle_d + t
        } else {
            S::cst(t)
        }
    }
}

/// The workspace parts one evaluation on a scalar type uses.
struct Scratch<'a, S> {
    values: &'a mut Vec<S>,
    stack: &'a mut Vec<S>,
    extra: &'a [(usize, f64)],
    height_agl: Option<f64>,
    diagnostics: bool,
    earth_rate: [f64; 3],
    /// The filter states' values when they are on.
    fcs: Option<&'a [f64]>,
    /// With the states on, on dual numbers: the first state that gets a tangent lane
    /// (state `first + l` on lane `l`), the others and the air state constants.
    fcs_seed: Option<usize>,
}

impl<'a, S> Scratch<'a, S> {
    /// The scratch of a pass on dual numbers: `values` and `stack` taken out of `ws`, its
    /// settings, no diagnostics, and `seed` the first filter state on a lane.
    fn dual(
        ws: &'a Workspace,
        values: &'a mut Vec<S>,
        stack: &'a mut Vec<S>,
        seed: Option<usize>,
    ) -> Self {
        Scratch {
            values,
            stack,
            extra: &ws.extra,
            height_agl: ws.height_agl,
            diagnostics: false,
            earth_rate: ws.earth_rate,
            fcs: ws.fcs_on.then_some(ws.fcs_states.as_slice()),
            fcs_seed: seed,
        }
    }
}

/// Passes of the tangent fixed point of an FCS that reads accelerations before the
/// exact derivative gives up (and the caller falls back to finite differences).
const TANGENT_FIXED_POINT_PASSES: usize = 200;

/// The relative change of the tangents below which their fixed point counts as found
/// (between two passes' forces and moments, or between the accelerations' tangent a pass
/// was fed and the one it gave).
const TANGENT_SETTLED: f64 = 1e-13;

impl Compiled {
    /// Make every statement that writes property `idx` write `scale · value + offset`
    /// instead; a property that no statement writes (a constant) is patched in the
    /// initial values. Returns how many statements were changed (0 for a constant).
    pub fn perturb_property(&mut self, idx: usize, scale: f64, offset: f64) -> usize {
        self.generation = next_generation();
        let patch = |ops: &mut Vec<Op>| {
            let mut n = 0;
            let mut k = 0;
            while k < ops.len() {
                if ops[k] == Op::Store(idx as u32) {
                    ops.insert(k, Op::AddConst(offset));
                    ops.insert(k, Op::MulConst(scale));
                    k += 3;
                    n += 1;
                } else {
                    k += 1;
                }
            }
            n
        };
        let n: usize = self.ops.iter_mut().map(patch).sum();
        // the fixed point's cut passes rerun copies of some of those statements
        for ops in self.accel_ops.iter_mut() {
            patch(ops);
        }
        if n == 0 {
            for v in [&mut self.initial, &mut self.fresh] {
                if let Some(x) = v.get_mut(idx) {
                    *x = *x * scale + offset;
                }
            }
            for (i, c) in self.constants.iter_mut() {
                if *i == idx {
                    *c = *c * scale + offset;
                }
            }
        }
        n
    }
    /// Mass properties in SI.
    pub fn mass_si(&self) -> MassProperties {
        let k = SLUG * FT * FT;
        MassProperties {
            mass: self.weight_lbs * LBM,
            cg: self.cg_in.map(|v| v * IN),
            inertia: self.j.map(|r| r.map(|v| v * k)),
        }
    }

    /// Set the totals and refresh the mass-dependent constants.
    pub fn set_mass(&mut self, w: f64, cg: [f64; 3], j: M3) {
        self.generation = next_generation();
        self.weight_lbs = w;
        self.cg_in = cg;
        self.j = j;
        let vals = self.mass_values();
        for (i, which) in self.mass_props.clone() {
            if let Some(c) = self.constants.iter_mut().find(|(k, _)| *k == i) {
                c.1 = vals[which];
            }
        }
        self.fresh = self.initial.clone();
        for &(i, v) in &self.constants {
            if let Some(x) = self.fresh.get_mut(i) {
                *x = v;
            }
        }
    }

    /// inertia/weight-lbs, mass-slugs, cg-x/y/z-in, ixx, iyy, izz, ixy, ixz, iyz
    /// (JSBSim's property signs: ixy = −J12, ixz = +J13, iyz = −J23).
    pub fn mass_values(&self) -> [f64; 11] {
        let j = &self.j;
        [
            self.weight_lbs,
            self.weight_lbs * LB_TO_SLUG,
            self.cg_in[0],
            self.cg_in[1],
            self.cg_in[2],
            j[0][0],
            j[1][1],
            j[2][2],
            -j[0][1],
            j[0][2],
            -j[1][2],
        ]
    }

    /// The filter states' steady values after an evaluation at steady state with
    /// diagnostics on (each state equals its filter's input, a second-order filter's
    /// second state is 0).
    pub fn fcs_steady(&self, values: &[f64], out: &mut [f64]) {
        for (o, f) in out.iter_mut().zip(&self.filters) {
            *o = if f.steady_zero {
                0.0
            } else {
                values.get(f.input).copied().unwrap_or(0.0)
            };
        }
    }

    /// The filter states' derivatives after an evaluation with the states on.
    pub fn fcs_rates<S: Scalar>(&self, values: &[S], out: &mut [S]) {
        for (o, f) in out.iter_mut().zip(&self.filters) {
            *o = values.get(f.rate).copied().unwrap_or_default();
        }
    }

    fn kin<S: Scalar>(&self, s: &AirState<S>) -> Kin<S> {
        let uvw = s.uvw.map(|v| v / FT);
        let (u, v, w) = (uvw[0], uvw[1], uvw[2]);
        let muw = u * u + w * w;
        let vt2 = muw + v * v;
        let vt = vt2.sqrt();
        let (mut alpha, mut beta) = (S::cst(0.0), S::cst(0.0));
        if vt.re() > 0.001 {
            beta = v.atan2(muw.sqrt());
            if muw.re() >= 1e-6 {
                alpha = w.atan2(u);
            }
        }
        let rho = s.air.density / (SLUG / (FT * FT * FT));
        let a = s.air.sound_speed / FT;
        Kin {
            uvw,
            vt,
            alpha,
            beta,
            qbar: rho * 0.5 * vt2,
            qbar_uw: rho * 0.5 * muw,
            qbar_uv: rho * 0.5 * (u * u + v * v),
            rho,
            a,
            mach: if a.re() > 0.0 { vt / a } else { S::cst(0.0) },
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn input<S: Scalar>(
        &self,
        what: In,
        k: &Kin<S>,
        s: &AirState<S>,
        c: &Ctl<S>,
        h_agl: f64,
        acc: &[S; 9],
    ) -> S {
        let [sw, bw, cbar] = self.sw_bw_cbar;
        let (ph, th) = (s.euler[0], s.euler[1]);
        let down = |r: [f64; 3]| {
            -th.sin() * r[0] + ph.sin() * th.cos() * r[1] + ph.cos() * th.cos() * r[2]
        };
        let r2d = 180.0 / std::f64::consts::PI;
        let kt = crate::units::KT / FT; // fps per knot
        let zero = S::cst(0.0);
        match what {
            In::QbarPsf => k.qbar,
            In::QbarUwPsf => k.qbar_uw,
            In::QbarUvPsf => k.qbar_uv,
            In::AlphaRad => k.alpha,
            In::AlphaDeg => k.alpha * r2d,
            In::BetaRad => k.beta,
            In::BetaDeg => k.beta * r2d,
            In::MagBetaRad => k.beta.abs(),
            In::MagBetaDeg => k.beta.abs() * r2d,
            In::AlphaDot => s.alpha_dot,
            In::BetaDot => s.beta_dot,
            In::AlphaDotDeg => s.alpha_dot * r2d,
            In::BetaDotDeg => s.beta_dot * r2d,
            In::Bi2Vel => {
                if k.vt.re() != 0.0 {
                    S::cst(bw) / (k.vt * 2.0)
                } else {
                    zero
                }
            }
            In::Ci2Vel => {
                if k.vt.re() != 0.0 {
                    S::cst(cbar) / (k.vt * 2.0)
                } else {
                    zero
                }
            }
            In::HbMac => {
                if bw > 0.0 {
                    let rp = structural_to_body(self.aero_rp_in, self.cg_in);
                    (S::cst(h_agl) - down(rp)) / bw
                } else {
                    zero
                }
            }
            In::HbCg => {
                if bw > 0.0 {
                    S::cst(h_agl / bw)
                } else {
                    zero
                }
            }
            In::QbarArea => k.qbar * sw,
            In::AlphaWing => k.alpha + self.incidence,
            In::Re => {
                let nu = if s.air.density.re() > 0.0 {
                    s.air.viscosity / s.air.density / (FT * FT)
                } else {
                    zero
                };
                if nu.re() > 0.0 {
                    k.vt * cbar / nu
                } else {
                    zero
                }
            }
            In::P => s.pqr[0],
            In::Q => s.pqr[1],
            In::R => s.pqr[2],
            In::U => k.uvw[0],
            In::V => k.uvw[1],
            In::W => k.uvw[2],
            In::Vt => k.vt,
            In::VtKts => k.vt / kt,
            In::Mach => k.mach,
            In::MachU => {
                if k.a.re() > 0.0 {
                    k.uvw[0] / k.a
                } else {
                    zero
                }
            }
            In::VcKts | In::VcFps => {
                let p = s.air.pressure;
                let qc = crate::atmosphere::impact_pressure_s(k.mach, p);
                let p0 = P_SL_PSF * PSF;
                let rho0 = crate::atmosphere::RHO0;
                let vc = (((qc / p0 + 1.0).powc(1.0 / 3.5) - 1.0) * (7.0 * p0 / rho0))
                    .max_s(zero)
                    .sqrt()
                    / FT;
                if matches!(what, In::VcKts) {
                    vc / kt
                } else {
                    vc
                }
            }
            In::VeKts | In::VeFps => {
                let ve = (k.qbar * 2.0 / RHO_SL_SLUG).sqrt();
                if matches!(what, In::VeKts) {
                    ve / kt
                } else {
                    ve
                }
            }
            In::Rho => k.rho,
            In::Sigma => k.rho / RHO_SL_SLUG,
            In::TempR => s.air.temperature * 1.8,
            In::PressPsf => s.air.pressure / PSF,
            In::SoundFps => k.a,
            In::DensityAlt => density_altitude_ft(k.rho),
            In::PressureAlt => pressure_altitude_ft(s.air.pressure),
            In::HslFt => s.altitude / FT,
            In::HaglFt => S::cst(h_agl),
            In::Phi => s.euler[0],
            In::Theta => s.euler[1],
            In::Psi => s.euler[2],
            In::PhiDeg => s.euler[0] * r2d,
            In::ThetaDeg => s.euler[1] * r2d,
            In::PsiDeg => s.euler[2] * r2d,
            In::VNorth | In::VEast | In::VDown | In::Vg | In::Hdot | In::Gamma | In::GammaDeg => {
                let n = ned(s.euler, k.uvw);
                let vg = (n[0] * n[0] + n[1] * n[1]).sqrt();
                match what {
                    In::VNorth => n[0],
                    In::VEast => n[1],
                    In::VDown => n[2],
                    In::Vg => vg,
                    In::Hdot => -n[2],
                    In::Gamma => (-n[2]).atan2(vg),
                    _ => (-n[2]).atan2(vg) * r2d,
                }
            }
            In::Elevator => c.elevator,
            In::Aileron => c.aileron,
            In::Rudder => c.rudder,
            In::PitchTrim => S::cst(c.base.pitch_trim),
            In::Flaps => S::cst(c.base.flaps),
            In::Speedbrake => S::cst(c.base.speedbrake),
            In::Gear => S::cst(c.base.gear),
            In::Throttle(i) => c.throttle(i),
            In::Mixture(_) => S::cst(1.0),
            In::Accel(i) => acc.get(i).copied().unwrap_or(zero),
            In::Zero => zero,
        }
    }

    fn sums<S: Scalar>(&self, v: &[S]) -> (V3<S>, V3<S>, V3<S>) {
        let s = |ids: &Vec<usize>| {
            ids.iter()
                .map(|&i| v.get(i).copied().unwrap_or_default())
                .fold(S::cst(-0.0), |a, b| a + b)
        };
        (
            [s(&self.axis[0]), s(&self.axis[1]), s(&self.axis[2])],
            [s(&self.axis[3]), s(&self.axis[4]), s(&self.axis[5])],
            [
                s(&self.axis_cg[0]),
                s(&self.axis_cg[1]),
                s(&self.axis_cg[2]),
            ],
        )
    }

    fn to_body<S: Scalar>(&self, f: V3<S>, frame: Frame, alpha: S, tw: &Mat<S>) -> V3<S> {
        match frame {
            Frame::Body => f,
            Frame::Wind => mv(tw, [-f[0], f[1], -f[2]]),
            Frame::AxialNormal => [-f[0], f[1], -f[2]],
            Frame::Stability => {
                let (ca, sa) = (alpha.cos(), alpha.sin());
                let g = [-f[0], f[1], -f[2]];
                [ca * g[0] - sa * g[2], g[1], sa * g[0] + ca * g[2]]
            }
        }
    }

    fn moment_to_body<S: Scalar>(&self, m: V3<S>, alpha: S, tw: &Mat<S>) -> V3<S> {
        match self.moment_frame {
            Frame::Body | Frame::AxialNormal => m,
            Frame::Wind => mv(tw, m),
            Frame::Stability => {
                let (ca, sa) = (alpha.cos(), alpha.sin());
                [ca * m[0] - sa * m[2], m[1], sa * m[0] + ca * m[2]]
            }
        }
    }

    fn start<S: Scalar>(&self, values: &mut Vec<S>) {
        // every evaluation starts from the model's initial values: no state
        // (latches, feedback loops) carries over from the previous call
        values.clear();
        values.extend(self.fresh.iter().map(|&v| S::cst(v)));
    }

    /// One evaluation. Models whose FCS reads accelerations (load factor,
    /// pilot accelerations) are solved for the fixed point where the
    /// accelerations are those of the computed forces (gravity excluded, as
    /// JSBSim's body accelerations; Earth rotation neglected).
    pub fn evaluate(&self, ws: &mut Workspace, s: &AirState, c: &Controls) -> Evaluation {
        let (ev, _) = self.evaluate_f64(ws, s, c);
        ev
    }

    /// [`Compiled::evaluate`], also returning the accelerations its last pass read.
    fn evaluate_f64(
        &self,
        ws: &mut Workspace,
        s: &AirState,
        c: &Controls,
    ) -> (Evaluation, [f64; 9]) {
        // (taken: a load belongs to one evaluation, so none outlives its state)
        let load = ws.steady_load.take();
        let memo = ws.fixed_point_memo.take();
        // the fixed point of the same inputs as the last evaluation in this workspace:
        // that evaluation again, bit for bit (the trim's last residual and the Jacobian at
        // its solution evaluate the same point; ws.values still hold its passes)
        let key = (self.reads_accel
            && !self.back_reads
            && self.steady_load(ws.steady, load.as_ref()).is_none())
        .then(|| memo_key(self.generation, s, c, ws, load.as_ref()));
        if let (Some(k), Some(m)) = (&key, &memo)
            && *k == m.key
        {
            let out = (m.ev, m.acc);
            ws.fixed_point_memo = memo;
            return out;
        }
        if ws.values.len() == self.fresh.len() {
            ws.values.copy_from_slice(&self.fresh);
        } else {
            ws.values = self.fresh.clone();
        }
        let ctl = Ctl::plain(c);
        let k = self.kin(s);
        let mut sc = Scratch {
            values: &mut ws.values,
            stack: &mut ws.stack,
            extra: &ws.extra,
            height_agl: ws.height_agl,
            diagnostics: ws.diagnostics,
            earth_rate: ws.earth_rate,
            fcs: ws.fcs_on.then_some(ws.fcs_states.as_slice()),
            fcs_seed: None,
        };
        let load_acc = |l: &SteadyLoad, earth: [f64; 3]| {
            self.accelerations_of(l.force.map(|t| t.v), l.moment.map(|t| t.v), s, earth)
        };
        if let Some(l) = self.steady_load(ws.steady, load.as_ref()) {
            // a steady state: the accelerations are the load's, one pass
            let acc = load_acc(l, sc.earth_rate);
            return (self.evaluate_once(&mut sc, s, &ctl, &k, &acc, false), acc);
        }
        // the fixed point starts from the steady load's accelerations when there is one
        // (near a trim, within the state's accelerations of the fixed point: two passes
        // there, where a start from zero takes five on the f16)
        let mut acc = match (&load, self.reads_accel) {
            (Some(l), true) => load_acc(l, sc.earth_rate),
            _ => [0.0; 9],
        };
        let mut ev = self.evaluate_once(&mut sc, s, &ctl, &k, &acc, false);
        if self.reads_accel {
            let cut = self.cut_passes(&sc);
            // the fixed point acc = G(acc), G = the accelerations of the forces computed
            // with acc: plain iteration accelerated by Anderson mixing of depth 1 (a secant
            // step along the last two residuals), dropped for a step whenever the residual
            // grew. The result is the pass at an acc whose residual |G(acc) - acc| met the
            // tolerance: a pass is a function of acc alone (and the state), so the pass
            // that showed it is that evaluation. A model whose passes carry values from one
            // to the next (`back_reads`) also takes the plain pass at G(acc), as with plain
            // iteration.
            let mut prev: Option<([f64; 9], [f64; 9], f64)> = None;
            for _ in 0..50 {
                let g = self.accelerations(&ev, s, sc.earth_rate);
                let f: [f64; 9] = std::array::from_fn(|i| g[i] - acc[i]);
                let d = f.iter().map(|x| x.abs()).fold(0.0, f64::max);
                let done = d < 1e-14 * (1.0 + g.iter().map(|x| x.abs()).fold(0.0, f64::max));
                if done && !self.back_reads {
                    break;
                }
                let mut next = g;
                if let (false, Some((xp, gp, dp))) = (done, prev) {
                    let df: [f64; 9] = std::array::from_fn(|i| f[i] - (gp[i] - xp[i]));
                    let dd: f64 = df.iter().map(|x| x * x).sum();
                    let gamma = f.iter().zip(df.iter()).map(|(a, b)| a * b).sum::<f64>() / dd;
                    if d < dp && dd > 0.0 && gamma.is_finite() {
                        next = std::array::from_fn(|i| g[i] - gamma * (g[i] - gp[i]));
                    }
                }
                prev = Some((acc, g, d));
                acc = next;
                ev = self.evaluate_once(&mut sc, s, &ctl, &k, &acc, cut);
                if done {
                    break;
                }
            }
        }
        if let Some(key) = key {
            ws.fixed_point_memo = Some(Box::new(FixedPointMemo { key, ev, acc }));
        }
        (ev, acc)
    }

    /// One evaluation on dual numbers: the forces and moments with their derivatives
    /// along the tangent lanes of `s` and of the controls (see [`crate::dual::lane`]).
    /// The values are [`Compiled::evaluate`]'s. An FCS that reads accelerations is
    /// differentiated at its fixed point in one pass with the accelerations on lanes of
    /// their own and the implicit function theorem
    /// ([`Compiled::fixed_point_tangent_implicit`]), or, where that cannot serve (or
    /// [`Workspace::iterate_tangent`] asks), by iterating the tangent (the derivative of
    /// the converged iterate); `None` if that does not settle (the caller then takes
    /// finite differences).
    pub fn evaluate_dual(
        &self,
        ws: &mut Workspace,
        s: &AirState<Tangent>,
        c: &Controls,
    ) -> Option<Evaluation<Tangent>> {
        let load = ws.steady_load.take();
        let steady = self.steady_load(ws.steady, load.as_ref()).copied();
        let mut acc_f = [0.0; 9];
        if self.reads_accel && steady.is_none() {
            let s0 = s.re();
            // the f64 fixed point starts from the load's accelerations too
            ws.steady_load = load;
            acc_f = self.evaluate_f64(ws, &s0, c).1;
        }
        let seed = if ws.fcs_on { ws.fcs_seed } else { None };
        let ctl = if seed.is_some() {
            // the filter states carry the lanes: the controls are constants
            Ctl {
                base: c,
                elevator: Tangent::cst(c.elevator),
                aileron: Tangent::cst(c.aileron),
                rudder: Tangent::cst(c.rudder),
                throttle_d: Tangent::cst(0.0),
            }
        } else if let Some(t) = ws.control_tangents {
            // the caller's tangents for the elevator, aileron, rudder and throttle
            let with = |v: f64, d: &Tangent| Tangent { v, d: d.d };
            Ctl {
                base: c,
                elevator: with(c.elevator, &t[0]),
                aileron: with(c.aileron, &t[1]),
                rudder: with(c.rudder, &t[2]),
                throttle_d: with(0.0, &t[3]),
            }
        } else {
            Ctl {
                base: c,
                elevator: Tangent::var(c.elevator, lane::ELEVATOR),
                aileron: Tangent::var(c.aileron, lane::AILERON),
                rudder: Tangent::var(c.rudder, lane::RUDDER),
                throttle_d: Tangent::var(0.0, lane::THROTTLE),
            }
        };
        if self.reads_accel
            && steady.is_none()
            && !self.back_reads
            && !ws.iterate_tangent
            && let Some(ev) = self.fixed_point_tangent_implicit(ws, s, &ctl, &acc_f, seed)
        {
            ws.dual_passes = 1;
            return Some(ev);
        }
        let mut dvalues = std::mem::take(&mut ws.dvalues);
        let mut dstack = std::mem::take(&mut ws.dstack);
        if self.reads_accel && steady.is_none() {
            // the f64 passes carry every value from one pass to the next (a statement may
            // read a value a later one writes): start where they ended
            dvalues.clear();
            dvalues.extend(ws.values.iter().map(|&v| Tangent::cst(v)));
        } else {
            self.start(&mut dvalues);
        }
        let k = self.kin(s);
        let mut sc = Scratch::dual(ws, &mut dvalues, &mut dstack, seed);
        if let Some(load) = steady {
            // a steady state: the accelerations are the load's (with its tangents), one pass
            let acc = self.accelerations_of(load.force, load.moment, s, sc.earth_rate);
            let ev = self.evaluate_once(&mut sc, s, &ctl, &k, &acc, false);
            ws.dvalues = dvalues;
            ws.dstack = dstack;
            ws.dual_passes = 1;
            return Some(ev);
        }
        let mut acc = acc_f.map(Tangent::cst);
        let mut ev = self.evaluate_once(&mut sc, s, &ctl, &k, &acc, false);
        let mut passes = 1;
        let mut settled = !self.reads_accel;
        if self.reads_accel {
            let cut = self.cut_passes(&sc);
            // the tangent of the fixed point: T = G_acc·T + G_x·ẋ, iterated from T = 0 at
            // the converged values, carrying the values from pass to pass as the f64
            // passes do (each pass one dual evaluation); settled when neither the
            // accelerations' nor the forces' and moments' derivatives change
            let tangents = |ev: &Evaluation<Tangent>| -> [[f64; LANES]; 6] {
                let (f, m) = (ev.force(), ev.moment());
                [f[0].d, f[1].d, f[2].d, m[0].d, m[1].d, m[2].d]
            };
            let mut last = tangents(&ev);
            // the first pass had the accelerations' tangent 0; the second, `first`
            let zero = [[0.0; LANES]; 9];
            let mut first = zero;
            // the accelerations the program reads (bit i: row i), and the tangent the last
            // pass was fed on them
            let read = self.read_accelerations();
            let mut fed = zero;
            for pass in 0..TANGENT_FIXED_POINT_PASSES {
                let g = self.accelerations(&ev, s, sc.earth_rate);
                let mut x: [[f64; LANES]; 9] = std::array::from_fn(|i| g[i].d);
                // the last pass gave back the tangent it was fed (the extrapolated one, as a
                // rule): the fixed point, as a pass is a function of the tangent it is fed
                // (the values carried are the converged ones), and that pass's forces are
                // the answer
                if !self.back_reads && reproduces(&fed, &x, read) {
                    settled = true;
                    break;
                }
                if pass == 0 {
                    first = x;
                } else if pass == 1
                    && let Some(xs) = self.extrapolate_tangent(&zero, &first, &x)
                {
                    x = xs;
                }
                acc = std::array::from_fn(|i| Tangent {
                    v: acc_f[i],
                    d: x[i],
                });
                fed = x;
                ev = self.evaluate_once(&mut sc, s, &ctl, &k, &acc, cut);
                passes += 1;
                let now = tangents(&ev);
                let mut diff: f64 = 0.0;
                let mut size: f64 = 0.0;
                for (a, b) in now.iter().flatten().zip(last.iter().flatten()) {
                    diff = diff.max((a - b).abs());
                    size = size.max(a.abs());
                }
                last = now;
                if diff <= TANGENT_SETTLED * size {
                    settled = true;
                    break;
                }
            }
        }
        ws.dvalues = dvalues;
        ws.dstack = dstack;
        ws.dual_passes = passes;
        settled.then_some(ev)
    }

    /// One steady pass on [`crate::dual::Narrow`] numbers (see
    /// [`crate::model::FlightModel::evaluate_narrow`]): the accelerations an FCS reads
    /// are those of `load`, as [`Compiled::evaluate_dual`] takes them in a steady
    /// workspace. `None` with the FCS filters on, or where the model reads accelerations
    /// and the workspace is not steady (or its passes carry values: no steady pass).
    pub fn evaluate_narrow(
        &self,
        ws: &mut Workspace,
        s: &AirState<crate::dual::Narrow>,
        c: &Controls,
        ctl: &[crate::dual::Narrow; 4],
        load: &super::NarrowLoad,
    ) -> Option<Evaluation<crate::dual::Narrow>> {
        use crate::dual::Narrow;
        // (the steady pass: what `steady_load` allows)
        let steady = ws.steady && !self.back_reads;
        if ws.fcs_on || (self.reads_accel && !steady) {
            return None;
        }
        let ctl = Ctl {
            base: c,
            elevator: ctl[0],
            aileron: ctl[1],
            rudder: ctl[2],
            throttle_d: ctl[3],
        };
        let mut values = std::mem::take(&mut ws.nvalues);
        let mut stack = std::mem::take(&mut ws.nstack);
        self.start(&mut values);
        let k = self.kin(s);
        let mut sc = Scratch::dual(ws, &mut values, &mut stack, None);
        let acc = if self.reads_accel {
            self.accelerations_of(load.0, load.1, s, sc.earth_rate)
        } else {
            [Narrow::cst(0.0); 9]
        };
        let ev = self.evaluate_once(&mut sc, s, &ctl, &k, &acc, false);
        ws.nvalues = values;
        ws.nstack = stack;
        Some(ev)
    }

    /// [`Compiled::evaluate_dual`]'s derivative at the acceleration fixed point in one
    /// pass: the accelerations the program reads are fed at their converged values
    /// `acc_f` on lanes of their own ([`crate::dual::Wide`]), so that the pass gives the
    /// accelerations' derivatives G_x along the [`Tangent`] lanes and G_a along their
    /// own. The fixed point a = G(x, a) then has da/dx = (I − G_a)⁻¹·G_x (the implicit
    /// function theorem), and every output y of the pass dy/dx = y_x + y_a·da/dx: what
    /// the tangent passes of the iteration converge to, in one pass where they take three
    /// (one whole and two cut, with an extrapolation between). `None`, for the iteration
    /// to take over, when the program reads more accelerations than there are lanes for
    /// ([`crate::dual::ACCEL_LANES`]), when I − G_a is singular, or when a kink at the
    /// point moves with the accelerations ([`crate::dual::take_wide_coupled`]: there a
    /// lane's branch depends on its total tangent, which this pass does not see); the
    /// pass's kinks and jumps are then left out of the record. A kink whose result is the
    /// same on either branch (a switch between branches equal in every tangent, as the
    /// f16's rudder `aerosurface_scale` at its yaw loop's 0 in exactly symmetric flight,
    /// whose key moves with n_y) does not stop it: its key is recorded with the
    /// accelerations' share added ([`crate::dual::drain_wide_kinks`]).
    fn fixed_point_tangent_implicit(
        &self,
        ws: &mut Workspace,
        s: &AirState<Tangent>,
        ctl: &Ctl<'_, Tangent>,
        acc_f: &[f64; 9],
        seed: Option<usize>,
    ) -> Option<Evaluation<Tangent>> {
        use crate::dual::{ACCEL_LANES, Wide};
        use nalgebra::SMatrix;
        let read = self.read_accelerations();
        // the rows read, in order (one lane each)
        let mut slots = [0usize; ACCEL_LANES];
        let mut n = 0;
        for i in (0..9).filter(|&i| read & (1 << i) != 0) {
            if n == ACCEL_LANES {
                return None;
            }
            slots[n] = i;
            n += 1;
        }
        let rows = &slots[..n];
        if rows.is_empty() {
            return None;
        }
        let sw = s.map(Tangent::widen);
        let ctlw = Ctl {
            base: ctl.base,
            elevator: ctl.elevator.widen(),
            aileron: ctl.aileron.widen(),
            rudder: ctl.rudder.widen(),
            throttle_d: ctl.throttle_d.widen(),
        };
        let mut acc = acc_f.map(Wide::cst);
        for (j, &i) in rows.iter().enumerate() {
            acc[i] = Wide::var(acc_f[i], LANES + j);
        }
        let mut wvalues = std::mem::take(&mut ws.wvalues);
        let mut wstack = std::mem::take(&mut ws.wstack);
        // the f64 passes carry every value from one pass to the next: start where they
        // ended, as the iteration does
        wvalues.clear();
        wvalues.extend(ws.values.iter().map(|&v| Wide::cst(v)));
        let k = self.kin(&sw);
        let before = crate::dual::take_record();
        crate::dual::take_wide_coupled();
        crate::dual::drain_wide_kinks(|_| {});
        let ev = {
            let mut sc = Scratch::dual(ws, &mut wvalues, &mut wstack, seed);
            self.evaluate_once(&mut sc, &sw, &ctlw, &k, &acc, false)
        };
        let coupled = crate::dual::take_wide_coupled();
        let mine = crate::dual::take_record();
        crate::dual::merge_record(before);
        let out = (|| {
            if coupled {
                return None;
            }
            let g = self.accelerations(&ev, &sw, ws.earth_rate);
            // (I − G_a)·T = G_x on the read rows (the unused rows and columns of the
            // fixed-size system an identity)
            let mut a = SMatrix::<f64, ACCEL_LANES, ACCEL_LANES>::identity();
            let mut b = SMatrix::<f64, ACCEL_LANES, LANES>::zeros();
            for (r, &i) in rows.iter().enumerate() {
                for c in 0..rows.len() {
                    a[(r, c)] -= g[i].d[LANES + c];
                }
                for l in 0..LANES {
                    b[(r, l)] = g[i].d[l];
                }
            }
            let t = a.lu().solve(&b)?;
            t.iter().all(|v| v.is_finite()).then_some(t)
        })();
        let result = out.map(|t| {
            crate::dual::merge_record(mine);
            // a tangent's total on the Tangent lanes: its own, plus the accelerations' share
            let total = |d: &[f64; crate::dual::WIDE_LANES]| -> [f64; LANES] {
                std::array::from_fn(|l| {
                    let mut x = d[l];
                    for j in 0..n {
                        x += d[LANES + j] * t[(j, l)];
                    }
                    x
                })
            };
            // the kinks whose keys move with the accelerations, with their share
            crate::dual::drain_wide_kinks(|k| crate::dual::record_kink_tangent(&total(k)));
            let project = |y: Wide| Tangent {
                v: y.v,
                d: total(&y.d),
            };
            if ws.fcs_on {
                // what fcs_rates_dual reads
                ws.dvalues.clear();
                ws.dvalues.extend(wvalues.iter().map(|&y| project(y)));
            }
            Evaluation {
                aero_force: ev.aero_force.map(project),
                aero_moment: ev.aero_moment.map(project),
                prop_force: ev.prop_force.map(project),
                prop_moment: ev.prop_moment.map(project),
                alpha: project(ev.alpha),
                beta: project(ev.beta),
                vt: project(ev.vt),
                qbar: project(ev.qbar),
                mach: project(ev.mach),
            }
        });
        // (what a pass that could not serve kept)
        crate::dual::drain_wide_kinks(|_| {});
        ws.wvalues = wvalues;
        ws.wstack = wstack;
        result
    }

    /// The accelerations the program reads (`In::Accel`), bit `i` for row `i` of
    /// [`Compiled::accelerations`].
    fn read_accelerations(&self) -> u16 {
        self.inputs.iter().fold(0, |m, &(_, w)| match w {
            In::Accel(i) => m | (1 << i),
            _ => m,
        })
    }

    /// The fixed point of the accelerations' tangents from three iterates `x0`, `x1`,
    /// `x2` of [`Compiled::evaluate_dual`]'s tangent passes, or `None` (then the passes
    /// go on as they are).
    ///
    /// One pass maps the tangent fed in to the one out affinely, X ↦ M·X + B, with the
    /// same M for every lane (the pass is linear in the tangents at fixed values), and
    /// only the accelerations the program reads enter it. On those rows
    /// M = D₁·D₀⁺ (D₀ = x1 − x0, D₁ = x2 − x1, least squares over the lanes) and the
    /// fixed point is (I − M)⁻¹·(x2 − M·x1). The plain iteration converges only linearly
    /// (the f16's g-load loop: a factor 0.013 a pass, eight passes to 1e-13); the pass
    /// fed the extrapolated tangent confirms it when it gives that tangent back
    /// ([`TANGENT_SETTLED`]): one full pass and two cut ones in all.
    fn extrapolate_tangent(
        &self,
        x0: &[[f64; LANES]; 9],
        x1: &[[f64; LANES]; 9],
        x2: &[[f64; LANES]; 9],
    ) -> Option<[[f64; LANES]; 9]> {
        use nalgebra::DMatrix;
        let read = self.read_accelerations();
        let rows: Vec<usize> = (0..9).filter(|&i| read & (1 << i) != 0).collect();
        let r = rows.len();
        if r == 0 {
            return None;
        }
        let m_of = |x: &[[f64; LANES]; 9]| DMatrix::from_fn(r, LANES, |i, l| x[rows[i]][l]);
        let (a0, a1, a2) = (m_of(x0), m_of(x1), m_of(x2));
        let d0 = &a1 - &a0;
        let d1 = &a2 - &a1;
        let svd = d0.clone().svd(true, true);
        let smax = svd.singular_values.max();
        if smax.is_nan() || smax <= 0.0 || svd.singular_values.min() <= 1e-10 * smax {
            // a read acceleration that no lane moves (or two that move together): the
            // lanes do not determine M
            return None;
        }
        let pinv = svd.pseudo_inverse(0.0).ok()?;
        let m = &d1 * pinv;
        let b = &a2 - &m * &a1;
        let fixed = (DMatrix::identity(r, r) - &m).lu().solve(&b)?;
        if !fixed.iter().all(|v| v.is_finite()) {
            return None;
        }
        let mut out = *x2;
        for (i, &row) in rows.iter().enumerate() {
            for l in 0..LANES {
                out[row][l] = fixed[(i, l)];
            }
        }
        Some(out)
    }

    /// Pilot and CG accelerations of an evaluation (see `In::Accel`).
    fn accelerations<S: Scalar>(
        &self,
        ev: &Evaluation<S>,
        s: &AirState<S>,
        earth_ned: [f64; 3],
    ) -> [S; 9] {
        self.accelerations_of(ev.force(), ev.moment(), s, earth_ned)
    }

    /// Pilot and CG accelerations under body force `force` (N) and moment `moment`
    /// (N·m, about the CG).
    fn accelerations_of<S: Scalar>(
        &self,
        force: [S; 3],
        moment: [S; 3],
        s: &AirState<S>,
        earth_ned: [f64; 3],
    ) -> [S; 9] {
        let g = crate::units::G0 / FT;
        let m = self.weight_lbs * LB_TO_SLUG;
        if m <= 0.0 {
            return [S::cst(0.0); 9];
        }
        let f = force.map(|v| v / LBF);
        let mo = moment.map(|v| v / (LBF * FT));
        let a = f.map(|v| v / m);
        // Euler's equations in inertial rates: J ω̇ = M − ω × Jω
        let we = mtv_t(s.euler, earth_ned.map(S::cst));
        let w = add3(s.pqr, we);
        let j = lift3::<S>(&self.j);
        let jw = mv(&j, w);
        let rhs = {
            let c = cross(w, jw);
            [mo[0] - c[0], mo[1] - c[1], mo[2] - c[2]]
        };
        let wdot = solve3(&j, rhs);
        let r = structural_to_body(self.eye_in, self.cg_in).map(S::cst);
        let t1 = cross(wdot, r);
        let t2 = cross(w, cross(w, r));
        let ap = [
            a[0] + t1[0] + t2[0],
            a[1] + t1[1] + t2[1],
            a[2] + t1[2] + t2[2],
        ];
        [
            ap[0] / g,
            ap[1] / g,
            ap[2] / g,
            a[0] / g,
            a[1] / g,
            -a[2] / g,
            ap[0],
            ap[1],
            ap[2],
        ]
    }

    /// The load a steady evaluation reads its accelerations from: `load` when the
    /// workspace asks for one (`steady`), the FCS reads accelerations and one pass is
    /// the whole fixed point's function (no value carried between passes).
    fn steady_load<'a>(
        &self,
        steady: bool,
        load: Option<&'a SteadyLoad>,
    ) -> Option<&'a SteadyLoad> {
        (steady && self.reads_accel && !self.back_reads)
            .then_some(load)
            .flatten()
    }

    /// Whether a fixed-point pass after the first may run the cut programs
    /// ([`Compiled::accel_ops`]): not when the diagnostics program runs (it may write
    /// what phase 0 reads) or a held input overrides a statement's value.
    fn cut_passes<S: Scalar>(&self, sc: &Scratch<S>) -> bool {
        !(sc.diagnostics || (sc.fcs.is_some() && !self.filters.is_empty()))
            && sc
                .extra
                .iter()
                .all(|(i, _)| self.stmt_targets.binary_search(i).is_err())
    }

    /// One pass of the model. `cut`: a pass of the acceleration fixed point after the
    /// first, on the values the pass before left (see [`Compiled::accel_ops`]).
    fn evaluate_once<S: Scalar>(
        &self,
        sc: &mut Scratch<S>,
        s: &AirState<S>,
        c: &Ctl<S>,
        k: &Kin<S>,
        acc: &[S; 9],
        cut: bool,
    ) -> Evaluation<S> {
        let prog = if cut { &self.accel_ops } else { &self.ops[..2] };
        let k = *k;
        let h_agl = sc.height_agl.map(|h| h / FT).unwrap_or(1.0e6);
        for &(i, what) in &self.inputs {
            let v = self.input(what, &k, s, c, h_agl, acc);
            if let Some(x) = sc.values.get_mut(i) {
                *x = v;
            }
        }
        for &(i, v) in sc.extra {
            if let Some(x) = sc.values.get_mut(i) {
                *x = S::cst(v);
            }
        }
        if let (Some(z), Some(flag)) = (sc.fcs, self.fcs_flag) {
            if let Some(x) = sc.values.get_mut(flag) {
                *x = S::cst(1.0);
            }
            for (k, (f, &v)) in self.filters.iter().zip(z).enumerate() {
                let l = sc.fcs_seed.and_then(|first| k.checked_sub(first));
                if let Some(x) = sc.values.get_mut(f.z) {
                    *x = match l {
                        Some(l) if l < LANES => S::lane(v, l),
                        _ => S::cst(v),
                    };
                }
            }
        }
        let values = &mut *sc.values;
        let stack = &mut *sc.stack;
        let ws_extra = sc.extra;
        // inertial body rates for the propellers' gyroscopic moments
        let pqr_i = if self.engines.is_empty()
            || sc.earth_rate.iter().all(|v| v.abs() < f64::MIN_POSITIVE)
        {
            s.pqr
        } else {
            let we = mtv_t(s.euler, sc.earth_rate.map(S::cst));
            add3(s.pqr, we)
        };
        stack.clear();
        run(&prog[0], values, stack, &self.tables, self.max_depth);
        // engines
        let zero = S::cst(0.0);
        let mut pf = [zero; 3];
        let mut pm = [zero; 3];
        for (e_i, e) in self.engines.iter().enumerate() {
            let r = structural_to_body(e.loc_in, self.cg_in).map(S::cst);
            let w = cross(s.pqr, r);
            let v_axis = (k.uvw[0] + w[0]) * e.dir[0]
                + (k.uvw[1] + w[1]) * e.dir[1]
                + (k.uvw[2] + w[2]) * e.dir[2];
            let air = EngineAir {
                rho: k.rho,
                sigma: k.rho / RHO_SL_SLUG,
                p_inhg: s.air.pressure / PSF / PSF_PER_INHG,
                v_fps: v_axis,
                p_pa: s.air.pressure,
                pt_pa: s.air.pressure
                    + crate::atmosphere::impact_pressure_s(k.mach, s.air.pressure),
                t_k: s.air.temperature,
                a_fps: k.a,
            };
            let running = c.base.engine_running.get(e_i).copied().unwrap_or(true);
            let out = e.outputs(values, &air, running);
            for (k, &i) in e.outs.iter().enumerate() {
                values[i] = out[k];
            }
            // held inputs win over the engine model (see Aircraft::set_input)
            for &(i, v) in ws_extra.iter() {
                if let Some(x) = values.get_mut(i) {
                    *x = S::cst(v);
                }
            }
            let t = values[e.outs[0]];
            let f = e.dir.map(|d| t * d);
            let v_local = add3(k.uvw, w);
            let r_act = s2b(e.acting_location(v_local, values[e.outs[5]]), self.cg_in);
            let mut m = cross(r_act, f);
            let mp = e.propeller_moment(values[e.outs[7]], values[e.outs[4]], pqr_i);
            for i in 0..3 {
                m[i] = m[i] + mp[i];
            }
            for i in 0..3 {
                pf[i] = pf[i] + f[i];
                pm[i] = pm[i] + m[i];
            }
        }
        stack.clear();
        run(&prog[1], values, stack, &self.tables, self.max_depth);
        let tw = tw2b(k.alpha, k.beta);
        let mut sums = self.sums(values);
        if !self.ops[2].is_empty() {
            for &i in &self.phase2_axis {
                values[i] = zero;
            }
            sums = self.sums(values);
            for _ in 0..self.clsq_passes {
                // JSBSim: the lift of the total aerodynamic force in wind axes;
                // with DRAG/SIDE/LIFT axes that is the LIFT sum itself
                let lift = if self.force_frame == Frame::Wind {
                    sums.0[2] + sums.2[2]
                } else {
                    let fb = self.to_body(sums.0, self.force_frame, k.alpha, &tw);
                    let fcg = self.to_body(sums.2, self.force_frame, k.alpha, &tw);
                    let tot = add3(fb, fcg);
                    -mtv(&tw, tot)[2]
                };
                let sw = self.sw_bw_cbar[0];
                if k.qbar.re() > 1.0 && sw > 0.0 {
                    let cl = lift / (k.qbar * sw);
                    values[self.clsq] = cl * cl;
                }
                stack.clear();
                run(&self.ops[2], values, stack, &self.tables, self.max_depth);
                sums = self.sums(values);
            }
        }
        if sc.diagnostics || (sc.fcs.is_some() && !self.filters.is_empty()) {
            // (the filters' derivatives are in the diagnostics program: no force reads them)
            run(&self.ops[3], values, stack, &self.tables, self.max_depth);
        }
        let (fnat, mnat, fcg) = sums;
        let fb = self.to_body(fnat, self.force_frame, k.alpha, &tw);
        let fbcg = self.to_body(fcg, self.force_frame, k.alpha, &tw);
        let mut r = structural_to_body(self.aero_rp_in, self.cg_in).map(S::cst);
        if let Some(i) = self.rp_shift {
            let d = values.get(i).copied().unwrap_or_default() * self.sw_bw_cbar[2];
            r[0] = r[0] - d;
        }
        let mrp = self.moment_to_body(mnat, k.alpha, &tw);
        let rxf = cross(r, fb);
        let moment = add3(mrp, rxf);
        let force = add3(fb, fbcg);
        let nm = LBF * FT;
        Evaluation {
            aero_force: force.map(|v| v * LBF),
            aero_moment: moment.map(|v| v * nm),
            prop_force: pf.map(|v| v * LBF),
            prop_moment: pm.map(|v| v * nm),
            alpha: k.alpha,
            beta: k.beta,
            vt: k.vt * FT,
            qbar: k.qbar * PSF,
            mach: k.mach,
        }
    }
}

/// A fresh [`Compiled::generation`].
pub(crate) fn next_generation() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// The last fixed-point evaluation in a workspace ([`Workspace`]'s memo): its inputs bit
/// for bit ([`memo_key`]), its result and the accelerations its last pass read.
#[derive(Debug, Clone)]
pub(crate) struct FixedPointMemo {
    key: Vec<u64>,
    ev: Evaluation,
    acc: [f64; 9],
}

/// Everything a fixed-point evaluation ([`Compiled::evaluate_f64`] without a steady
/// load in use) depends on, bit for bit: the model's generation, the air state, the
/// controls, the workspace's settings and inputs, and the load its fixed point starts
/// from.
fn memo_key(
    generation: u64,
    s: &AirState,
    c: &Controls,
    ws: &Workspace,
    load: Option<&SteadyLoad>,
) -> Vec<u64> {
    let mut k = Vec::with_capacity(64);
    k.push(generation);
    let a = &s.air;
    k.extend(
        [s.altitude, s.alpha_dot, s.beta_dot]
            .iter()
            .chain(&s.uvw)
            .chain(&s.pqr)
            .chain(&s.euler)
            .chain(&[
                a.temperature,
                a.pressure,
                a.density,
                a.sound_speed,
                a.viscosity,
            ])
            .chain(&[c.elevator, c.aileron, c.rudder, c.pitch_trim, c.flaps])
            .chain(&[c.speedbrake, c.gear])
            .chain(&ws.earth_rate)
            .map(|v| v.to_bits()),
    );
    k.push(c.throttle.len() as u64);
    k.extend(c.throttle.iter().map(|v| v.to_bits()));
    k.push(c.engine_running.len() as u64);
    k.extend(c.engine_running.iter().map(|&r| u64::from(r)));
    k.push(u64::from(ws.diagnostics) | u64::from(ws.fcs_on) << 1 | u64::from(ws.steady) << 2);
    k.push(ws.height_agl.map_or(u64::MAX, f64::to_bits));
    if ws.fcs_on {
        k.push(ws.fcs_states.len() as u64);
        k.extend(ws.fcs_states.iter().map(|v| v.to_bits()));
    }
    k.push(ws.extra.len() as u64);
    for &(i, v) in &ws.extra {
        k.extend([i as u64, v.to_bits()]);
    }
    match load {
        Some(l) => k.extend(l.force.iter().chain(&l.moment).map(|t| t.v.to_bits())),
        None => k.push(u64::MAX),
    }
    k
}

/// Whether the tangents `out` a pass gave on the read rows (`read`, bit `i` for row `i`)
/// are those it was fed, `fed`, to [`TANGENT_SETTLED`] of their largest.
fn reproduces(fed: &[[f64; LANES]; 9], out: &[[f64; LANES]; 9], read: u16) -> bool {
    let (mut diff, mut size) = (0.0f64, 0.0f64);
    for i in (0..9).filter(|&i| read & (1 << i) != 0) {
        for (a, b) in out[i].iter().zip(&fed[i]) {
            diff = diff.max((a - b).abs());
            size = size.max(a.abs());
        }
    }
    diff <= TANGENT_SETTLED * size
}
