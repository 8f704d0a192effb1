//! The whole chain for one flight condition: trim → linearise → modes → criteria,
//! plus the static checks. The CLI's `assess` and (later) the sweeps call this.

use crate::criteria::{
    self, AircraftClass, Category, CriteriaSet, FlightPhase, ModeValues, Oscillation,
};
use crate::eom::Context;
use crate::linearise::{self, Linearisation};
use crate::model::FlightModel;
use crate::modes::{self, ModeSet};
use crate::stability::{self, StaticStability};
use crate::trim::{self, TrimPoint, TrimSpec};
use serde::{Deserialize, Serialize};

/// How the aircraft class and flight-phase category were chosen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Classification {
    /// Aircraft class.
    pub class: String,
    /// Whether the class was inferred (not given).
    pub class_inferred: bool,
    /// The rule that inferred it.
    pub class_reason: String,
    /// Flight-phase category.
    pub category: String,
    /// Flight phase, if one was given.
    pub flight_phase: Option<String>,
    /// Whether the category was inferred.
    pub category_inferred: bool,
}

/// What the user asked for the classification.
#[derive(Debug, Clone, Default)]
pub struct ClassRequest {
    /// `--class`.
    pub class: Option<AircraftClass>,
    /// `--category`.
    pub category: Option<Category>,
    /// `--phase`.
    pub phase: Option<FlightPhase>,
}

/// Everything fq computes at one point.
#[derive(Debug, Clone, Serialize)]
pub struct PointResult {
    /// The trim.
    pub trim: TrimPoint,
    /// The linear models.
    pub linearisation: Linearisation,
    /// The modes.
    pub modes: ModeSet,
    /// The values the criteria read.
    pub mode_values: ModeValues,
    /// Static stability.
    pub statics: StaticStability,
    /// Class and category.
    pub classification: Classification,
    /// The graded requirements.
    pub assessment: criteria::Assessment,
}

/// Fill the criteria input from the named modes.
pub fn mode_values(m: &ModeSet) -> ModeValues {
    use crate::modes::ModeName as N;
    let osc = |name: N| {
        m.get(name).map(|x| Oscillation {
            wn_rad_s: x.wn_rad_s,
            zeta: x.zeta,
        })
    };
    let reals = |name: N| {
        let v: Vec<f64> = m.all(name).iter().map(|x| x.eigenvalue[0]).collect();
        (v.len() >= 2).then(|| [v[0], v[1]])
    };
    ModeValues {
        short_period: osc(N::ShortPeriod),
        short_period_real: reals(N::ShortPeriodReal),
        n_alpha_g_per_rad: Some(m.n_alpha_g_per_rad),
        phugoid: osc(N::Phugoid),
        phugoid_real: reals(N::PhugoidReal),
        dutch_roll: osc(N::DutchRoll),
        phi_beta: m.dutch_roll_phi_beta,
        roll_time_constant_s: m.get(N::Roll).map(|x| -1.0 / x.eigenvalue[0]),
        spiral_eigenvalue: m.get(N::Spiral).map(|x| x.eigenvalue[0]),
        roll_spiral: osc(N::RollSpiral),
    }
}

/// Decide class and category.
pub fn classify(
    ac: &dyn FlightModel,
    req: &ClassRequest,
) -> (AircraftClass, Category, Classification) {
    let (class, inferred, reason) = match req.class {
        Some(c) => (c, false, "given".to_string()),
        None => {
            let (c, r) = criteria::infer_class(ac.mass().mass);
            (c, true, r)
        }
    };
    let (category, cat_inferred) = match (req.category, req.phase) {
        (Some(c), _) => (c, false),
        (None, Some(p)) => (p.category(), false),
        (None, None) => (Category::B, true),
    };
    let cl = Classification {
        class: class.name().to_string(),
        class_inferred: inferred,
        class_reason: reason,
        category: category.name().to_string(),
        flight_phase: req.phase.map(|p| p.abbreviation().to_string()),
        category_inferred: cat_inferred,
    };
    (class, category, cl)
}

/// A trim linearised, its modes named and graded (no static checks).
#[derive(Debug, Clone)]
pub struct Graded {
    /// The linear models.
    pub linearisation: Linearisation,
    /// The modes.
    pub modes: ModeSet,
    /// The values the criteria read.
    pub mode_values: ModeValues,
    /// Class and category.
    pub classification: Classification,
    /// The graded requirements.
    pub assessment: criteria::Assessment,
}

/// Linearise a trim, name its modes and grade them: the part of [`analyse_trim`] that
/// uncertainty samples need (they skip the static checks).
pub fn grade_trim(
    ctx: &Context,
    trim: &TrimPoint,
    criteria_set: &CriteriaSet,
    req: &ClassRequest,
) -> crate::Result<Graded> {
    let linearisation = linearise::linearise(ctx, trim, &linearise::Options::default())?;
    let m = &ctx.model.metrics();
    let modes = modes::analyse(&linearisation, trim, m.wingspan, m.chord)?;
    let mode_values = mode_values(&modes);
    let (class, category, classification) = classify(ctx.model, req);
    let assessment = criteria::assess_phase(criteria_set, class, category, req.phase, &mode_values);
    Ok(Graded {
        linearisation,
        modes,
        mode_values,
        classification,
        assessment,
    })
}

/// Linearise, analyse and grade a converged trim.
pub fn analyse_trim(
    ctx: &Context,
    trim: TrimPoint,
    criteria_set: &CriteriaSet,
    req: &ClassRequest,
) -> crate::Result<PointResult> {
    let trim = trim.require_converged()?;
    let g = grade_trim(ctx, &trim, criteria_set, req)?;
    let statics = stability::static_stability(ctx, &trim, Some(&g.linearisation));
    let Graded {
        linearisation: lin,
        modes,
        mode_values: values,
        classification,
        assessment,
    } = g;
    Ok(PointResult {
        trim,
        linearisation: lin,
        modes,
        mode_values: values,
        statics,
        classification,
        assessment,
    })
}

/// Trim, then analyse. A trim that does not converge is an error carrying its diagnostics.
pub fn assess_point(
    ctx: &Context,
    spec: TrimSpec,
    criteria_set: &CriteriaSet,
    req: &ClassRequest,
) -> crate::Result<PointResult> {
    let t = trim::trim(ctx, spec)?;
    analyse_trim(ctx, t, criteria_set, req)
}
