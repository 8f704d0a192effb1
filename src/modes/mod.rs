//! Modes: eigen-analysis of the linear model, mode quantities and names.
//!
//! The modes are computed on the rigid-body states u v w p q r φ θ of the full
//! model (heading and altitude are navigation states: ψ gives a zero root and is
//! left out; the density gradient with altitude is left out, as in the classical
//! analyses). Each eigenvector is scaled to comparable units (u/V, β = v/V,
//! α = w/V, p·b/2V, q·c̄/2V, r·b/2V, φ, θ) and its energy split between the
//! longitudinal and lateral-directional groups; the classic modes are then named
//! by group, frequency ordering and eigenvector content, with a confidence.

pub mod eigen;

use crate::linearise::Linearisation;
use crate::trim::TrimPoint;
use serde::{Deserialize, Serialize};

/// Indices, within the full linear model, of the states used for the modes.
const MODE_STATES: [usize; 8] = [0, 1, 2, 3, 4, 5, 6, 7];
/// Names of the scaled eigenvector components.
pub const CONTENT: [&str; 8] = [
    "u/V", "beta", "alpha", "p_hat", "q_hat", "r_hat", "phi", "theta",
];
const LON: [usize; 4] = [0, 2, 4, 7];
const LAT: [usize; 4] = [1, 3, 5, 6];
/// A confidence below this flags the mode as ambiguous.
pub const AMBIGUOUS: f64 = 0.6;
/// Roll and spiral: the eigenvector content (|p̂| + |β|)/(|r̂| + |φ|) names them when the
/// two roots' values differ by more than this factor; otherwise magnitude decides.
pub const ROLL_CONTENT_MARGIN: f64 = 2.0;

/// The name of a mode: the classical five, their non-classical forms, or none.
/// Serialised (and shown) as its snake_case name (`short_period`, `dutch_roll`, ...).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeName {
    /// Short-period oscillation.
    ShortPeriod,
    /// Phugoid oscillation.
    Phugoid,
    /// Dutch-roll oscillation.
    DutchRoll,
    /// Roll subsidence (real).
    Roll,
    /// Spiral (real).
    Spiral,
    /// Roll and spiral coupled into an oscillation (MIL-F-8785C 3.3.1.4).
    RollSpiral,
    /// The short period split into two real roots (one of them).
    ShortPeriodReal,
    /// The phugoid split into two real roots (one of them).
    PhugoidReal,
    /// Not named.
    Unassigned,
}

impl ModeName {
    /// Every name, in report order.
    pub const ALL: [ModeName; 9] = [
        ModeName::ShortPeriod,
        ModeName::Phugoid,
        ModeName::DutchRoll,
        ModeName::Roll,
        ModeName::Spiral,
        ModeName::RollSpiral,
        ModeName::ShortPeriodReal,
        ModeName::PhugoidReal,
        ModeName::Unassigned,
    ];
    /// The snake_case name.
    pub fn as_str(self) -> &'static str {
        match self {
            ModeName::ShortPeriod => "short_period",
            ModeName::Phugoid => "phugoid",
            ModeName::DutchRoll => "dutch_roll",
            ModeName::Roll => "roll",
            ModeName::Spiral => "spiral",
            ModeName::RollSpiral => "roll_spiral",
            ModeName::ShortPeriodReal => "short_period_real",
            ModeName::PhugoidReal => "phugoid_real",
            ModeName::Unassigned => "unassigned",
        }
    }
    /// The name for a snake_case string, if it is one.
    pub fn parse(s: &str) -> Option<ModeName> {
        ModeName::ALL.into_iter().find(|m| m.as_str() == s)
    }
}

impl std::fmt::Display for ModeName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for ModeName {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        ModeName::parse(s).ok_or_else(|| format!("'{s}' is not a mode name"))
    }
}

/// Comparison with a name read from data (a criteria file, a JSON document).
impl PartialEq<str> for ModeName {
    fn eq(&self, other: &str) -> bool {
        self.as_str() == other
    }
}

impl PartialEq<&str> for ModeName {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

impl PartialEq<String> for ModeName {
    fn eq(&self, other: &String) -> bool {
        self.as_str() == other
    }
}

/// One mode: a complex pair (reported once, with the positive imaginary part) or a real root.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Mode {
    /// The mode's name.
    pub name: ModeName,
    /// Eigenvalue [re, im], 1/s.
    pub eigenvalue: [f64; 2],
    /// Natural frequency, rad/s.
    pub wn_rad_s: f64,
    /// Damping ratio (1 or −1 for real roots' sign of stability).
    pub zeta: f64,
    /// Damped frequency, rad/s (oscillatory modes).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damped_freq_rad_s: Option<f64>,
    /// Period, s (oscillatory modes).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub period_s: Option<f64>,
    /// Time constant −1/λ, s (stable real roots).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_constant_s: Option<f64>,
    /// Time to half amplitude, s (stable modes).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_half_s: Option<f64>,
    /// Time to double amplitude, s (unstable modes).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_double_s: Option<f64>,
    /// Cycles to half amplitude (stable oscillatory modes).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cycles_to_half: Option<f64>,
    /// Confidence of the name, 0..1.
    pub confidence: f64,
    /// Whether the name is uncertain (confidence below [`AMBIGUOUS`]).
    pub ambiguous: bool,
    /// Fraction of the scaled eigenvector's energy in the longitudinal states.
    pub longitudinal_fraction: f64,
    /// Scaled eigenvector magnitudes, in the order of [`CONTENT`], largest = 1.
    pub content: [f64; 8],
    /// Why it was named so.
    pub reason: String,
    /// The scaled complex eigenvector [re, im] in the order of [`CONTENT`] (unit 2-norm);
    /// used to track modes from point to point (not written in reports).
    #[serde(skip)]
    pub vector: Vec<[f64; 2]>,
}

impl Mode {
    fn new(l: (f64, f64), content: [f64; 8], lon_frac: f64) -> Mode {
        let (re, im) = l;
        let wn = (re * re + im * im).sqrt();
        let osc = im.abs() > 1e-12 * wn.max(1e-300);
        let ln2 = std::f64::consts::LN_2;
        let (t_half, t_double) = if re < 0.0 {
            (Some(ln2 / -re), None)
        } else if re > 0.0 {
            (None, Some(ln2 / re))
        } else {
            (None, None)
        };
        Mode {
            name: ModeName::Unassigned,
            eigenvalue: [re, im.abs()],
            wn_rad_s: wn,
            zeta: if wn > 0.0 { -re / wn } else { 0.0 },
            damped_freq_rad_s: osc.then_some(im.abs()),
            period_s: osc.then(|| 2.0 * std::f64::consts::PI / im.abs()),
            time_constant_s: (!osc && re < 0.0).then(|| -1.0 / re),
            t_half_s: t_half,
            t_double_s: t_double,
            cycles_to_half: if osc {
                t_half.map(|t| t * im.abs() / (2.0 * std::f64::consts::PI))
            } else {
                None
            },
            confidence: 0.0,
            ambiguous: true,
            longitudinal_fraction: lon_frac,
            content,
            reason: String::new(),
            vector: Vec::new(),
        }
    }
    /// Whether this is an oscillatory mode.
    pub fn is_oscillatory(&self) -> bool {
        self.damped_freq_rad_s.is_some()
    }
    fn name(&mut self, name: ModeName, conf: f64, reason: String) {
        self.name = name;
        self.confidence = conf.clamp(0.0, 1.0);
        self.ambiguous = self.confidence < AMBIGUOUS;
        self.reason = reason;
    }
}

/// A classic hand-method estimate beside the exact root.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Approximation {
    /// Which mode.
    pub mode: String,
    /// The method (e.g. "short-period approximation: 2×2 (α, q) block").
    pub method: String,
    /// Estimated eigenvalue [re, im], 1/s.
    pub eigenvalue: [f64; 2],
    /// Estimated ωn, rad/s.
    pub wn_rad_s: f64,
    /// Estimated ζ.
    pub zeta: f64,
}

/// All the modes of one linear model.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ModeSet {
    /// Named and unassigned modes.
    pub modes: Vec<Mode>,
    /// Hand-method approximations.
    pub approximations: Vec<Approximation>,
    /// |φ/β| of the Dutch roll (rad/rad), if found.
    pub dutch_roll_phi_beta: Option<f64>,
    /// n/α, g/rad.
    pub n_alpha_g_per_rad: f64,
    /// Control anticipation parameter ωsp²/(n/α), 1/(s²·g), if the short period is oscillatory.
    pub cap: Option<f64>,
    /// Largest ‖A v − λ v‖/‖A‖ over the eigenpairs.
    pub max_eigen_residual: f64,
    /// The roots of the FCS filter states of the linear model (empty without them): the
    /// roots the rigid-body states participate least in ([`split_rigid`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fcs_roots: Vec<ExtraRoot>,
}

impl ModeSet {
    /// The first mode of a name.
    pub fn get(&self, name: ModeName) -> Option<&Mode> {
        self.modes.iter().find(|m| m.name == name)
    }
    /// The first mode of a name given as text (from data); `None` also for a string
    /// that is no mode name.
    pub fn get_named(&self, name: &str) -> Option<&Mode> {
        ModeName::parse(name).and_then(|n| self.get(n))
    }
    /// All modes of a name.
    pub fn all(&self, name: ModeName) -> Vec<&Mode> {
        self.modes.iter().filter(|m| m.name == name).collect()
    }
}

fn approx_from(mode: &str, method: &str, l: (f64, f64)) -> Approximation {
    let wn = (l.0 * l.0 + l.1 * l.1).sqrt();
    Approximation {
        mode: mode.into(),
        method: method.into(),
        eigenvalue: [l.0, l.1.abs()],
        wn_rad_s: wn,
        zeta: if wn > 0.0 { -l.0 / wn } else { 0.0 },
    }
}

fn roots2(a: f64, b: f64, c: f64, d: f64) -> [(f64, f64); 2] {
    // eigenvalues of [[a, b], [c, d]]
    let tr = a + d;
    let det = a * d - b * c;
    let disc = tr * tr / 4.0 - det;
    if disc >= 0.0 {
        let s = disc.sqrt();
        [(tr / 2.0 + s, 0.0), (tr / 2.0 - s, 0.0)]
    } else {
        let s = (-disc).sqrt();
        [(tr / 2.0, s), (tr / 2.0, -s)]
    }
}

/// A root of a model with states beyond the rigid body's (FCS filters, SAS lags) that is
/// not one of the aircraft's modes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ExtraRoot {
    /// Eigenvalue [re, im], 1/s.
    pub eigenvalue: [f64; 2],
    /// Share of the rigid-body states in its participation factors, 0..1.
    pub rigid_participation: f64,
}

/// The rigid-body states' share a root needs to be kept as one of the aircraft's modes;
/// every root left out must have at most 1 − this. A model whose roots do not split so
/// (a roll mode merged with a washout root into one oscillation, say) is not named:
/// [`split_rigid`] refuses it.
pub const MIN_RIGID_PARTICIPATION: f64 = 2.0 / 3.0;

/// The aircraft's roots of a model whose first `n_rigid` states are the rigid body's and
/// the others filter, lag or actuator states.
#[derive(Debug, Clone)]
pub struct RigidSplit {
    /// V_r Λ V_r⁻¹ over the rigid-body states: the `n_rigid` roots in which they
    /// participate most, with their eigenvectors' rigid-body parts (what the classifier
    /// reads).
    pub a: nalgebra::DMatrix<f64>,
    /// The other roots (im ≥ 0), by real part.
    pub extra: Vec<ExtraRoot>,
    /// The smallest rigid-body participation among the roots kept.
    pub min_rigid_participation: f64,
    /// Largest ‖A v − λ v‖/‖A‖ over the eigenpairs of the whole model.
    pub max_eigen_residual: f64,
}

/// Split the roots of `a` into the aircraft's and the others by participation factors
/// |w_ki·v_ik| (independent of the states' units): the `n_rigid` roots in which the
/// first `n_rigid` states participate most are the aircraft's (conjugate pairs kept
/// together). The split must be clean ([`MIN_RIGID_PARTICIPATION`]), else an error.
pub fn split_rigid(a: &nalgebra::DMatrix<f64>, n_rigid: usize) -> crate::Result<RigidSplit> {
    use nalgebra::{Complex, DMatrix};
    type C = Complex<f64>;
    let nb = a.nrows();
    let e = eigen::eigen(a)?;
    let max_res = eigen::residuals(a, &e).into_iter().fold(0.0, f64::max);
    let v = DMatrix::<C>::from_fn(nb, nb, |i, k| C::new(e.vectors[k][i].0, e.vectors[k][i].1));
    let w = v.clone().try_inverse().ok_or_else(|| {
        crate::Error::numerical(
            crate::error::NumericalKind::Defective,
            "the eigenvectors are not independent (a defective root)",
        )
    })?;
    let part: Vec<f64> = (0..nb)
        .map(|k| {
            let p: Vec<f64> = (0..nb).map(|i| (w[(k, i)] * v[(i, k)]).norm()).collect();
            let tot: f64 = p.iter().sum();
            let rig: f64 = p[..n_rigid].iter().sum();
            if tot > 0.0 { rig / tot } else { 0.0 }
        })
        .collect();
    let is_complex = |k: usize| {
        let (re, im) = e.values[k];
        im.abs() > 1e-12 * re.hypot(im).max(1e-300)
    };
    let mut order: Vec<usize> = (0..nb).collect();
    order.sort_by(|&a, &b| part[b].total_cmp(&part[a]));
    let mut chosen: Vec<usize> = Vec::new();
    for &k in &order {
        if chosen.len() == n_rigid {
            break;
        }
        if chosen.contains(&k) {
            continue;
        }
        if is_complex(k) {
            let (re, im) = e.values[k];
            let partner = (0..nb)
                .filter(|&j| j != k && !chosen.contains(&j) && is_complex(j))
                .min_by(|&a, &b| {
                    let d = |j: usize| (e.values[j].0 - re).hypot(e.values[j].1 + im);
                    d(a).total_cmp(&d(b))
                });
            if let Some(j) = partner
                && chosen.len() + 2 <= n_rigid
            {
                chosen.push(k);
                chosen.push(j);
            }
        } else {
            chosen.push(k);
        }
    }
    if chosen.len() != n_rigid {
        return Err(crate::Error::numerical(
            crate::error::NumericalKind::Coupled,
            format!("could not pick {n_rigid} aircraft roots out of {nb} (conjugate pairs split)"),
        ));
    }
    let min_kept = chosen.iter().map(|&k| part[k]).fold(1.0, f64::min);
    let max_other = (0..nb)
        .filter(|k| !chosen.contains(k))
        .map(|k| part[k])
        .fold(0.0, f64::max);
    if min_kept < MIN_RIGID_PARTICIPATION || max_other > 1.0 - MIN_RIGID_PARTICIPATION {
        return Err(crate::Error::numerical(
            crate::error::NumericalKind::Coupled,
            format!(
                "an aircraft mode and a lag or filter root are coupled (rigid-body participation {min_kept:.2} kept, {max_other:.2} left out; a clean split needs at least {MIN_RIGID_PARTICIPATION:.2} and at most {:.2}): the modes cannot be named",
                1.0 - MIN_RIGID_PARTICIPATION
            ),
        ));
    }
    let vr = DMatrix::<C>::from_fn(n_rigid, n_rigid, |i, j| v[(i, chosen[j])]);
    let vr_inv = vr.clone().try_inverse().ok_or_else(|| {
        crate::Error::numerical(
            crate::error::NumericalKind::Defective,
            "the aircraft roots' rigid-body eigenvector parts are not independent",
        )
    })?;
    let lam = DMatrix::<C>::from_fn(n_rigid, n_rigid, |i, j| {
        if i == j {
            C::new(e.values[chosen[i]].0, e.values[chosen[i]].1)
        } else {
            C::new(0.0, 0.0)
        }
    });
    let ar = &vr * lam * vr_inv;
    let mut extra: Vec<ExtraRoot> = (0..nb)
        .filter(|k| !chosen.contains(k))
        // one of each conjugate pair; a root with a rounding-level imaginary part is real
        // (a repeated real root, the SAS's five equal sensor lags, can come back as a pair
        // −50 ± 2.4e-14i: both are kept, as the real roots they are)
        .filter(|&k| !is_complex(k) || e.values[k].1 > 0.0)
        .map(|k| ExtraRoot {
            eigenvalue: [
                e.values[k].0,
                if is_complex(k) { e.values[k].1 } else { 0.0 },
            ],
            rigid_participation: part[k],
        })
        .collect();
    extra.sort_by(|a, b| a.eigenvalue[0].total_cmp(&b.eigenvalue[0]));
    Ok(RigidSplit {
        a: DMatrix::from_fn(n_rigid, n_rigid, |i, j| ar[(i, j)].re),
        extra,
        min_rigid_participation: min_kept,
        max_eigen_residual: max_res,
    })
}

/// Analyse the modes of a linearisation at a trim point.
pub fn analyse(
    lin: &Linearisation,
    trim: &TrimPoint,
    wingspan: f64,
    chord: f64,
) -> crate::Result<ModeSet> {
    let full = &lin.full;
    let n = MODE_STATES.len();
    let n_fcs = full.a.nrows().saturating_sub(crate::linearise::FULL.len());
    let (a, fcs_roots, fcs_res) = if n_fcs > 0 {
        // FCS states after ψ and h: the aircraft's roots by participation, the filters'
        // apart (ψ and h left out, as without them)
        let keep: Vec<usize> = MODE_STATES
            .iter()
            .copied()
            .chain(crate::linearise::FULL.len()..full.a.nrows())
            .collect();
        let big =
            nalgebra::DMatrix::from_fn(keep.len(), keep.len(), |i, j| full.a[(keep[i], keep[j])]);
        let sp = split_rigid(&big, n)?;
        (sp.a, sp.extra, sp.max_eigen_residual)
    } else {
        let a = nalgebra::DMatrix::from_fn(n, n, |i, j| full.a[(MODE_STATES[i], MODE_STATES[j])]);
        (a, Vec::new(), 0.0)
    };
    let e = eigen::eigen(&a)?;
    let max_res = eigen::residuals(&a, &e).into_iter().fold(fcs_res, f64::max);
    let vt = trim.vt;
    // scale factors for the components u v w p q r phi theta -> CONTENT order
    let scale = [
        1.0 / vt,
        1.0 / vt,
        1.0 / vt,
        wingspan / (2.0 * vt),
        chord / (2.0 * vt),
        wingspan / (2.0 * vt),
        1.0,
        1.0,
    ];

    let mut modes = Vec::new();
    let mut phi_beta = Vec::new();
    for (k, &(re, im)) in e.values.iter().enumerate() {
        if im < 0.0 {
            continue; // the conjugate is reported
        }
        let v = &e.vectors[k];
        let mag: Vec<f64> = (0..n).map(|i| (v[i].0.hypot(v[i].1)) * scale[i]).collect();
        let el: f64 = LON.iter().map(|&i| mag[i] * mag[i]).sum();
        let ea: f64 = LAT.iter().map(|&i| mag[i] * mag[i]).sum();
        let lon_frac = if el + ea > 0.0 { el / (el + ea) } else { 0.5 };
        let mx = mag.iter().cloned().fold(0.0, f64::max).max(1e-300);
        let content: [f64; 8] = std::array::from_fn(|i| mag[i] / mx);
        // |phi/beta| unscaled: phi (rad) / (v/V) (rad)
        let pb = (v[6].0.hypot(v[6].1)) / ((v[1].0.hypot(v[1].1)) / vt).max(1e-300);
        phi_beta.push(pb);
        let mut mode = Mode::new((re, im), content, lon_frac);
        let sv: Vec<[f64; 2]> = (0..n)
            .map(|i| [v[i].0 * scale[i], v[i].1 * scale[i]])
            .collect();
        let sn = sv
            .iter()
            .map(|c| c[0] * c[0] + c[1] * c[1])
            .sum::<f64>()
            .sqrt()
            .max(1e-300);
        mode.vector = sv.iter().map(|c| [c[0] / sn, c[1] / sn]).collect();
        modes.push((mode, pb));
    }
    let mut lon: Vec<usize> = (0..modes.len())
        .filter(|&i| modes[i].0.longitudinal_fraction >= 0.5)
        .collect();
    let mut lat: Vec<usize> = (0..modes.len())
        .filter(|&i| modes[i].0.longitudinal_fraction < 0.5)
        .collect();
    let wn = |i: usize, m: &Vec<(Mode, f64)>| m[i].0.wn_rad_s;
    lon.sort_by(|&a, &b| wn(b, &modes).total_cmp(&wn(a, &modes)));
    lat.sort_by(|&a, &b| wn(b, &modes).total_cmp(&wn(a, &modes)));

    // Longitudinal.
    let purity = |m: &Mode| (2.0 * (m.longitudinal_fraction - 0.5)).abs();
    let lon_osc: Vec<usize> = lon
        .iter()
        .copied()
        .filter(|&i| modes[i].0.is_oscillatory())
        .collect();
    let lon_real: Vec<usize> = lon
        .iter()
        .copied()
        .filter(|&i| !modes[i].0.is_oscillatory())
        .collect();
    // alpha share vs u share: short period is alpha-dominated, phugoid u/theta-dominated.
    let alpha_share = |m: &Mode| m.content[2] / (m.content[2] + m.content[0]).max(1e-300);
    if lon_osc.len() >= 2 {
        let (sp, ph) = (lon_osc[0], lon_osc[1]);
        let sep = 1.0 - modes[ph].0.wn_rad_s / modes[sp].0.wn_rad_s;
        let c_sp =
            purity(&modes[sp].0) * (0.5 + 0.5 * sep) * (0.5 + 0.5 * alpha_share(&modes[sp].0));
        let c_ph = purity(&modes[ph].0)
            * (0.5 + 0.5 * sep)
            * (0.5 + 0.5 * (1.0 - alpha_share(&modes[ph].0)));
        let r = format!(
            "longitudinal pair with the higher frequency ({:.3} vs {:.3} rad/s), alpha share {:.2}",
            modes[sp].0.wn_rad_s,
            modes[ph].0.wn_rad_s,
            alpha_share(&modes[sp].0)
        );
        modes[sp].0.name(ModeName::ShortPeriod, c_sp, r);
        let r = format!(
            "longitudinal pair with the lower frequency, u/V and theta dominant (alpha share {:.2})",
            alpha_share(&modes[ph].0)
        );
        modes[ph].0.name(ModeName::Phugoid, c_ph, r);
    } else if lon_osc.len() == 1 {
        let k = lon_osc[0];
        let share = alpha_share(&modes[k].0);
        if share > 0.5 {
            let c = purity(&modes[k].0) * share;
            modes[k].0.name(
                ModeName::ShortPeriod,
                c,
                format!("only longitudinal pair; alpha-dominated (alpha share {share:.2})"),
            );
            for &i in &lon_real {
                let s = 1.0 - alpha_share(&modes[i].0);
                let c = purity(&modes[i].0) * s;
                modes[i].0.name(
                    ModeName::PhugoidReal,
                    c,
                    "the phugoid has split into real roots: u/V and theta dominant".into(),
                );
            }
        } else {
            let c = purity(&modes[k].0) * (1.0 - share);
            modes[k].0.name(
                ModeName::Phugoid,
                c,
                format!("only longitudinal pair; u/V and theta dominant (alpha share {share:.2})"),
            );
            for &i in &lon_real {
                let s = alpha_share(&modes[i].0);
                let c = purity(&modes[i].0) * s;
                modes[i].0.name(
                    ModeName::ShortPeriodReal,
                    c,
                    "the short period has split into two real roots: alpha dominant".into(),
                );
            }
        }
    } else {
        for (j, &i) in lon_real.iter().enumerate() {
            if j < 2 {
                let s = alpha_share(&modes[i].0);
                let c = purity(&modes[i].0) * s;
                modes[i].0.name(
                    ModeName::ShortPeriodReal,
                    c,
                    "all longitudinal roots real: the two fastest".into(),
                );
            } else {
                let s = 1.0 - alpha_share(&modes[i].0);
                let c = purity(&modes[i].0) * s;
                modes[i].0.name(
                    ModeName::PhugoidReal,
                    c,
                    "all longitudinal roots real: the two slowest".into(),
                );
            }
        }
    }

    // Lateral-directional.
    let lat_osc: Vec<usize> = lat
        .iter()
        .copied()
        .filter(|&i| modes[i].0.is_oscillatory())
        .collect();
    let lat_real: Vec<usize> = lat
        .iter()
        .copied()
        .filter(|&i| !modes[i].0.is_oscillatory())
        .collect();
    let beta_share = |m: &Mode| m.content[1] / (m.content[1] + m.content[6]).max(1e-300);
    let mut dr_found = false;
    for &k in &lat_osc {
        let m = &modes[k].0;
        let bs = beta_share(m);
        // |phi/beta| large with beta small and no two real lateral roots: roll-spiral coupling
        let beta_rel = m.content[1];
        if !dr_found && (beta_rel > 0.2 || lat_real.len() >= 2) {
            let c = purity(m) * (0.5 + 0.5 * beta_rel.min(1.0));
            let r = format!(
                "lateral pair with sideslip content {:.2} (beta/max), |phi/beta| {:.2}",
                beta_rel, modes[k].1
            );
            modes[k].0.name(ModeName::DutchRoll, c, r);
            dr_found = true;
        } else if lat_real.len() < 2 {
            let c = purity(m) * (1.0 - bs);
            modes[k].0.name(ModeName::RollSpiral, c, "lateral pair dominated by roll and bank with little sideslip: the roll and spiral roots have merged".into());
        }
    }
    if lat_real.len() >= 2 {
        // Roll and spiral are named by eigenvector content: the roll mode is roll rate and
        // sideslip, the spiral yaw rate and bank (scaled components). The candidates are the
        // fastest and the slowest lateral real roots; magnitude breaks a tie, i.e. when the
        // two contents are within a factor ROLL_CONTENT_MARGIN of each other.
        let (fast, slow) = (lat_real[0], lat_real[lat_real.len() - 1]);
        let content =
            |m: &Mode| (m.content[3] + m.content[1]) / (m.content[5] + m.content[6]).max(1e-300);
        let (c_fast, c_slow) = (content(&modes[fast].0), content(&modes[slow].0));
        let by_content_swapped = c_slow > ROLL_CONTENT_MARGIN * c_fast;
        let by_content_agrees = c_fast > ROLL_CONTENT_MARGIN * c_slow;
        let (ro, sp) = if by_content_swapped {
            (slow, fast)
        } else {
            (fast, slow)
        };
        let (f, note) = if by_content_agrees {
            (1.0, "")
        } else if by_content_swapped {
            (
                0.75,
                "; named by eigenvector content, against the magnitude ordering",
            )
        } else {
            (
                0.5,
                "; the eigenvector contents do not separate them: named by magnitude",
            )
        };
        let ratio = modes[slow].0.wn_rad_s / modes[fast].0.wn_rad_s.max(1e-300);
        let sep = 1.0 - ratio;
        let c_ro = purity(&modes[ro].0) * (0.5 + 0.5 * sep) * f;
        let c_sp = purity(&modes[sp].0) * (0.5 + 0.5 * sep) * f;
        let r = format!(
            "lateral real root with roll-rate and sideslip content {:.3} (vs yaw rate and bank; the other root {:.3}), |λ| {:.4} vs {:.4}{note}",
            content(&modes[ro].0),
            content(&modes[sp].0),
            modes[ro].0.wn_rad_s,
            modes[sp].0.wn_rad_s
        );
        modes[ro].0.name(ModeName::Roll, c_ro, r);
        let r = format!(
            "lateral real root with yaw-rate and bank content (roll rate and sideslip {:.3} against the roll mode's {:.3}), |λ| {:.4}{note}",
            content(&modes[sp].0),
            content(&modes[ro].0),
            modes[sp].0.wn_rad_s
        );
        modes[sp].0.name(ModeName::Spiral, c_sp, r);
        for &i in &lat_real[1..lat_real.len() - 1] {
            modes[i].0.reason = "an extra lateral real root".into();
        }
    } else if lat_real.len() == 1 && !lat_osc.iter().any(|&k| modes[k].0.name == "roll_spiral") {
        let k = lat_real[0];
        let c = purity(&modes[k].0) * 0.5;
        let name = if modes[k].0.wn_rad_s > 0.05 {
            ModeName::Roll
        } else {
            ModeName::Spiral
        };
        modes[k].0.name(
            name,
            c,
            "single lateral real root, named by its magnitude only".into(),
        );
    }

    let dr_pb = modes
        .iter()
        .find(|(m, _)| m.name == "dutch_roll")
        .map(|(_, pb)| *pb);
    let mut out: Vec<Mode> = modes.into_iter().map(|(m, _)| m).collect();
    out.sort_by(|a, b| {
        a.longitudinal_fraction
            .total_cmp(&b.longitudinal_fraction)
            .reverse()
            .then(b.wn_rad_s.total_cmp(&a.wn_rad_s))
    });

    // Hand-method approximations from the stability-axis forms.
    let mut approximations = Vec::new();
    let lo = &lin.longitudinal.a; // V alpha q theta
    let r = roots2(lo[(1, 1)], lo[(1, 2)], lo[(2, 1)], lo[(2, 2)]);
    approximations.push(approx_from(
        "short_period",
        "short-period approximation: the (alpha, q) block of the longitudinal matrix",
        r[0],
    ));
    let g = crate::eom::gravity(trim.spec.altitude);
    let ev = &trim.evaluation;
    let (sa, ca) = ev.alpha.sin_cos();
    let lift = ev.aero_force[0] * sa - ev.aero_force[2] * ca;
    let drag = -ev.aero_force[0] * ca - ev.aero_force[2] * sa;
    if lift.abs() > 0.0 {
        let wn = std::f64::consts::SQRT_2 * g / vt;
        let zeta = drag / lift / std::f64::consts::SQRT_2;
        approximations.push(Approximation {
            mode: "phugoid".into(),
            method: "Lanchester: wn = sqrt(2) g/V, zeta = (CD/CL)/sqrt(2)".into(),
            eigenvalue: [-zeta * wn, wn * (1.0 - zeta * zeta).max(0.0).sqrt()],
            wn_rad_s: wn,
            zeta,
        });
    }
    let la = &lin.lateral.a; // beta p_s r_s phi
    approximations.push(approx_from(
        "roll",
        "roll approximation (Etkin & Reid 3rd ed., eq. 6.8,8): lambda = L_p (T_R = -1/L_p)",
        (la[(1, 1)], 0.0),
    ));
    // Roll and spiral together: the second-order approximation of McRuer et al. (1973) as
    // given by Etkin & Reid, Dynamics of Flight: Stability and Control, 3rd ed. (Wiley,
    // 1996), sec. 6.8, eqs. (6.8,9)-(6.8,11): the side force of gravity gives the yaw rate
    // it would with no sideslip (0 = -u0 r + g φ), Y_p and Y_r neglected, the rolling and
    // yawing moment equations kept whole (primed derivatives). With r = gφ/V and the yawing
    // equation solved for β, φ obeys λ² − a λ − b = 0 with
    // a = L_p + L_β (g/V − N_p)/N_β and b = (g/V)(L_r − L_β N_r/N_β).
    // Etkin & Reid's B747 example gives λ_s = −0.00734 and λ_R = −0.597 (sec. 6.8).
    let (lb, lp, lr) = (la[(1, 0)], la[(1, 1)], la[(1, 2)]);
    let (nb, np, nr) = (la[(2, 0)], la[(2, 1)], la[(2, 2)]);
    if nb.abs() > 0.0 {
        let gv = g / vt;
        let a2 = lp + lb * (gv - np) / nb;
        let b2 = gv * (lr - lb * nr / nb);
        // companion matrix of λ² − a λ − b: [[0, 1], [b, a]]
        let r = roots2(0.0, 1.0, b2, a2);
        const METHOD: &str = "roll-spiral approximation (McRuer et al. 1973; Etkin & Reid 3rd ed., eqs. 6.8,9-6.8,11): lambda^2 - (L_p + L_beta (g/V - N_p)/N_beta) lambda - (g/V)(L_r - L_beta N_r/N_beta) = 0";
        if r[0].1 == 0.0 {
            let spiral = if r[0].0.abs() < r[1].0.abs() {
                r[0]
            } else {
                r[1]
            };
            approximations.push(approx_from("spiral", METHOD, spiral));
        } else {
            approximations.push(approx_from("roll_spiral", METHOD, r[0]));
        }
    }
    let r = roots2(la[(0, 0)], la[(0, 2)], la[(2, 0)], la[(2, 2)]);
    approximations.push(approx_from(
        "dutch_roll",
        "Dutch-roll approximation: the (beta, r) block of the lateral matrix",
        r[0],
    ));

    let n_alpha = lin.n_alpha_g_per_rad;
    let cap = out
        .iter()
        .find(|m| m.name == "short_period")
        .map(|m| m.wn_rad_s.powi(2) / n_alpha);
    Ok(ModeSet {
        modes: out,
        approximations,
        dutch_roll_phi_beta: dr_pb,
        n_alpha_g_per_rad: n_alpha,
        cap,
        max_eigen_residual: max_res,
        fcs_roots,
    })
}
