//! Grade mode values against a [`CriteriaSet`].
use super::schema::{CooperHarperRange, CriteriaSet, LevelBound, Requirement};
use super::{AircraftClass, Category, FlightPhase, ModeValues, Oscillation};
use std::f64::consts::LN_2;

/// The Level meaning "worse than Level 3".
pub const WORSE_THAN_LEVEL_3: u8 = 4;

/// The mode order used in [`Assessment::worst_level_per_mode`] and the table.
const MODE_ORDER: &[&str] = &[
    "short_period",
    "phugoid",
    "dutch_roll",
    "roll",
    "spiral",
    "roll_spiral",
];

/// One requirement graded.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Entry {
    /// Requirement id from the criteria file.
    pub id: String,
    /// Paragraph of the source document.
    pub paragraph: String,
    /// Document, table/figure and page, e.g. "MIL-F-8785C Table IV, p. 13".
    pub source: String,
    /// Mode name.
    pub mode: String,
    /// Quantity name.
    pub quantity: String,
    /// Value of the quantity (None if unavailable, or infinite, e.g. the time
    /// to double of a convergent mode).
    pub value: Option<f64>,
    /// Unit of `value`, `margin` and the bounds.
    pub unit: String,
    /// 1, 2, 3, or 4 (= worse than Level 3); None = not evaluated (see `reason`).
    pub level: Option<u8>,
    /// Why there is no Level, or why the Level is 4 without a value.
    pub reason: Option<String>,
    /// Signed distance to the nearest bound of the achieved Level's region
    /// (positive = inside); for Level 4, the (negative) distance to the
    /// violated Level 3 bound. None if unbounded or not evaluated.
    pub margin: Option<f64>,
    /// `margin` divided by |binding bound| (None if the bound is 0 or absent).
    pub margin_ratio: Option<f64>,
    /// The bound that gives the margin, e.g. "Level 1 min zeta_sp 0.3".
    pub binding_bound: Option<String>,
    /// The bound that would have to be met to reach the next better Level.
    pub next_level_bound: Option<String>,
    /// Transcription status of the requirement ("C2", "C1-measured", ...).
    pub status: Option<String>,
    /// Caveats: equivalent values from real roots, adjustments, waivers.
    pub notes: Vec<String>,
}

/// The worst Level of one mode.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ModeLevel {
    /// Mode name.
    pub mode: String,
    /// Worst Level among its evaluated entries (None if none was evaluated).
    pub level: Option<u8>,
    /// Ids of the entries at that Level.
    pub driving: Vec<String>,
}

/// The result of [`assess`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Assessment {
    /// Criteria document id, e.g. "MIL-F-8785C".
    pub criteria: String,
    /// Criteria file.
    pub criteria_file: String,
    /// Class assessed ("III").
    pub class: String,
    /// Category assessed ("B").
    pub category: String,
    /// Flight Phase, if one was given.
    pub flight_phase: Option<String>,
    /// One entry per applicable requirement, in file order.
    pub entries: Vec<Entry>,
    /// Worst Level per mode, in pipeline order.
    pub worst_level_per_mode: Vec<ModeLevel>,
    /// Worst Level over all evaluated entries.
    pub overall_level: Option<u8>,
    /// Ids of the entries at the overall Level.
    pub overall_driving: Vec<String>,
    /// Cooper-Harper range of the overall Level (from the criteria file).
    pub cooper_harper: Option<CooperHarperRange>,
}

/// A quantity value, or why there is none.
#[derive(Clone)]
enum QValue {
    /// A value (may be +inf).
    Value(f64, Vec<String>),
    /// Not available: no Level.
    Missing(String),
    /// The mode is divergent or degenerate in a way worse than Level 3.
    Fail(String),
}

fn finite_osc(o: &Oscillation, what: &str) -> Result<Oscillation, QValue> {
    if o.wn_rad_s.is_finite() && o.zeta.is_finite() && o.wn_rad_s > 0.0 {
        Ok(*o)
    } else {
        Err(QValue::Missing(format!(
            "{what}: omega_n {} rad/s, zeta {} are not valid (need finite values, omega_n > 0)",
            o.wn_rad_s, o.zeta
        )))
    }
}

/// An equivalent oscillation from two real stable roots: ωn = √(λ1λ2), ζ = −(λ1+λ2)/(2ωn).
fn equivalent_from_real(r: [f64; 2], what: &str) -> Result<(Oscillation, String), QValue> {
    let [a, b] = r;
    if !(a.is_finite() && b.is_finite()) {
        return Err(QValue::Missing(format!(
            "{what}: real roots {a}, {b} are not finite"
        )));
    }
    if a < 0.0 && b < 0.0 {
        let wn = (a * b).sqrt();
        let zeta = -(a + b) / (2.0 * wn);
        Ok((
            Oscillation { wn_rad_s: wn, zeta },
            format!(
                "{what} is two real roots ({a:.4}, {b:.4} 1/s): equivalent omega_n = sqrt(l1 l2) = {wn:.4} rad/s, zeta = {zeta:.4}"
            ),
        ))
    } else {
        Err(QValue::Fail(format!(
            "{what} is two real roots ({a:.4}, {b:.4} 1/s) with one not negative: aperiodic divergence"
        )))
    }
}

fn osc_or_real(
    osc: Option<Oscillation>,
    real: Option<[f64; 2]>,
    what: &str,
) -> Result<(Oscillation, Vec<String>), QValue> {
    if let Some(o) = osc {
        return finite_osc(&o, what).map(|o| (o, Vec::new()));
    }
    if let Some(r) = real {
        return equivalent_from_real(r, what).map(|(o, n)| (o, vec![n]));
    }
    Err(QValue::Missing(format!("{what} not found")))
}

fn roll_spiral_note(v: &ModeValues) -> String {
    if v.roll_spiral.is_some() {
        " (the roll and spiral roots merged into a coupled roll-spiral oscillation: see 3.3.1.4)"
            .into()
    } else {
        String::new()
    }
}

/// The short period's and the phugoid's oscillation ([`osc_or_real`]) for one set of
/// mode values, each found (and its note written) once however many requirements read it
/// (five of the f16's entries read the short period's, whose equivalent from two real
/// roots has a note of five formatted numbers).
#[derive(Default)]
struct Oscillations {
    short_period: std::cell::OnceCell<Result<(Oscillation, Vec<String>), QValue>>,
    phugoid: std::cell::OnceCell<Result<(Oscillation, Vec<String>), QValue>>,
}

impl Oscillations {
    fn short_period(&self, v: &ModeValues) -> Result<(Oscillation, Vec<String>), QValue> {
        self.short_period
            .get_or_init(|| osc_or_real(v.short_period, v.short_period_real, "short period"))
            .clone()
    }

    fn phugoid(&self, v: &ModeValues) -> Result<(Oscillation, Vec<String>), QValue> {
        self.phugoid
            .get_or_init(|| osc_or_real(v.phugoid, v.phugoid_real, "phugoid"))
            .clone()
    }
}

fn quantity_value(mode: &str, name: &str, v: &ModeValues, osc: &Oscillations) -> QValue {
    let val = |x: f64, notes: Vec<String>| QValue::Value(x, notes);
    match (mode, name) {
        ("short_period", "n_alpha") => match v.n_alpha_g_per_rad {
            Some(n) if n.is_finite() && n > 0.0 => val(n, Vec::new()),
            Some(n) => QValue::Missing(format!("n/alpha {n} g/rad is not a positive number")),
            None => QValue::Missing("n/alpha not given".into()),
        },
        ("short_period", q) => {
            let (o, notes) = match osc.short_period(v) {
                Ok(x) => x,
                Err(e) => return e,
            };
            match q {
                "zeta" => val(o.zeta, notes),
                "omega_n" => val(o.wn_rad_s, notes),
                "cap" => match v.n_alpha_g_per_rad {
                    Some(n) if n.is_finite() && n > 0.0 => val(super::cap(o.wn_rad_s, n), notes),
                    Some(n) => QValue::Missing(format!(
                        "CAP needs n/alpha > 0; n/alpha is {n} g/rad"
                    )),
                    None => QValue::Missing("CAP needs n/alpha, which was not given".into()),
                },
                _ => QValue::Missing(format!("no evaluator for short_period.{q}")),
            }
        }
        ("phugoid", q) => {
            let split = v.phugoid.is_none() && v.phugoid_real.is_some();
            match (q, osc.phugoid(v)) {
                ("zeta", Ok((o, n))) => val(o.zeta, n),
                ("zeta", Err(QValue::Fail(msg))) => QValue::Missing(format!(
                    "{msg}; a damping ratio is not defined, the phugoid is graded on its time to double"
                )),
                ("t_double", Ok((o, n))) => {
                    let sigma = -o.zeta * o.wn_rad_s;
                    val(if sigma > 0.0 { LN_2 / sigma } else { f64::INFINITY }, n)
                }
                ("t_double", Err(QValue::Fail(msg))) if split => {
                    let lmax = v
                        .phugoid_real
                        .map(|[a, b]| a.max(b))
                        .unwrap_or(f64::NAN);
                    if lmax.is_finite() && lmax > 0.0 {
                        val(LN_2 / lmax, vec![format!("{msg}: T2 = ln2/{lmax:.5}")])
                    } else {
                        QValue::Fail(format!("{msg}: neutral root"))
                    }
                }
                (_, Err(e)) => e,
                (q, Ok(_)) => QValue::Missing(format!("no evaluator for phugoid.{q}")),
            }
        }
        ("dutch_roll", q) => {
            let Some(o) = v.dutch_roll else {
                return QValue::Missing("Dutch roll not found".into());
            };
            let o = match finite_osc(&o, "Dutch roll") {
                Ok(o) => o,
                Err(e) => return e,
            };
            match q {
                "zeta" => val(o.zeta, Vec::new()),
                "omega_n" => val(o.wn_rad_s, Vec::new()),
                "zeta_omega_n" => val(o.zeta * o.wn_rad_s, Vec::new()),
                _ => QValue::Missing(format!("no evaluator for dutch_roll.{q}")),
            }
        }
        ("roll", "tau") => match v.roll_time_constant_s {
            Some(t) if t.is_finite() && t > 0.0 => val(t, Vec::new()),
            Some(t) if t.is_finite() => QValue::Fail(format!(
                "roll-mode time constant {t} s is not positive: divergent roll mode"
            )),
            Some(t) => QValue::Missing(format!("roll-mode time constant {t} is not finite")),
            None => QValue::Missing(format!("roll mode not found{}", roll_spiral_note(v))),
        },
        ("spiral", "t_double") => match v.spiral_eigenvalue {
            Some(l) if l.is_finite() => {
                if l > 0.0 {
                    val(LN_2 / l, Vec::new())
                } else {
                    val(
                        f64::INFINITY,
                        vec![format!("convergent spiral (lambda = {l} 1/s): no time to double")],
                    )
                }
            }
            Some(l) => QValue::Missing(format!("spiral eigenvalue {l} is not finite")),
            None => QValue::Missing(format!("spiral mode not found{}", roll_spiral_note(v))),
        },
        ("roll_spiral", "zeta_omega_n") => match v.roll_spiral {
            Some(o) if o.wn_rad_s.is_finite() && o.zeta.is_finite() => {
                val(o.zeta * o.wn_rad_s, Vec::new())
            }
            Some(_) => QValue::Missing("roll-spiral oscillation values are not finite".into()),
            None => QValue::Missing(
                "no coupled roll-spiral oscillation (roll and spiral roots are real): not applicable"
                    .into(),
            ),
        },
        (m, q) => QValue::Missing(format!("no evaluator for {m}.{q}")),
    }
}

/// A bound with its Level and side, for margins and descriptions.
#[derive(Clone, Copy)]
struct Side {
    level: u8,
    is_min: bool,
    value: f64,
    strict: bool,
    /// The file's value, if an adjustment raised it.
    base: Option<f64>,
}

impl Side {
    fn signed_distance(&self, v: f64) -> f64 {
        if self.is_min {
            v - self.value
        } else {
            self.value - v
        }
    }

    fn passes(&self, v: f64) -> bool {
        let d = self.signed_distance(v);
        if self.strict { d > 0.0 } else { d >= 0.0 }
    }

    fn describe(&self, symbol: &str, unit: &str) -> String {
        use std::fmt::Write;
        // one string, written in place
        let mut s = String::with_capacity(48);
        let _ = write!(
            s,
            "Level {} {} {} ",
            self.level,
            if self.is_min { "min" } else { "max" },
            symbol
        );
        push_num(&mut s, self.value);
        if unit != "1" {
            s.push(' ');
            s.push_str(unit);
        }
        if self.strict {
            s.push_str(" (strict)");
        }
        if let Some(b) = self.base {
            let _ = write!(s, " (raised from {b})");
        }
        s
    }
}

/// Numbers in messages: up to 4 significant digits, trailing zeros dropped.
fn fmt_num(x: f64) -> String {
    let mut s = String::new();
    push_num(&mut s, x);
    s
}

/// [`fmt_num`] appended to `s`.
fn push_num(s: &mut String, x: f64) {
    use std::fmt::Write;
    if !x.is_finite() {
        let _ = write!(s, "{x}");
        return;
    }
    if x == 0.0 {
        s.push('0');
        return;
    }
    let mag = x.abs().log10().floor() as i32;
    let decimals = (3 - mag).clamp(0, 8) as usize;
    let start = s.len();
    let _ = write!(s, "{x:.decimals$}");
    if s[start..].contains('.') {
        let keep = s[start..].trim_end_matches('0').trim_end_matches('.').len();
        s.truncate(start + keep);
    }
}

fn sides_of(levels: &[LevelBound]) -> Vec<Side> {
    let mut out = Vec::new();
    for l in levels {
        if let Some(m) = l.min {
            out.push(Side {
                level: l.level,
                is_min: true,
                value: m,
                strict: l.strict,
                base: None,
            });
        }
        if let Some(m) = l.max {
            out.push(Side {
                level: l.level,
                is_min: false,
                value: m,
                strict: l.strict,
                base: None,
            });
        }
    }
    out
}

/// The bounds of a requirement after the adjustments that apply to these values (e.g. the
/// |phi/beta| increment of Table VI's zeta_d*omega_d minimum); a note per adjustment.
fn effective_sides(
    set: &CriteriaSet,
    req: &Requirement,
    values: &ModeValues,
    notes: &mut Vec<String>,
) -> Vec<Side> {
    let mut sides = sides_of(&req.levels);
    for adj in set.adjustments_for(req) {
        let var = match (adj.mode.as_str(), adj.variable.as_str()) {
            ("dutch_roll", "omega_n_sq_phi_beta") => match (values.dutch_roll, values.phi_beta) {
                (Some(o), Some(pb)) if pb.is_finite() && o.wn_rad_s.is_finite() => {
                    Some(o.wn_rad_s * o.wn_rad_s * pb.abs())
                }
                _ => None,
            },
            _ => None,
        };
        let Some(var) = var else {
            notes.push(format!(
                "{} not applied: {} not available",
                adj.id, adj.variable
            ));
            continue;
        };
        if var <= adj.threshold {
            continue;
        }
        let excess = var - adj.threshold;
        for l in &req.levels {
            let raise = adj.slopes[usize::from(l.level - 1)] * excess;
            let base = l.min.unwrap_or(0.0);
            match sides.iter_mut().find(|s| s.level == l.level && s.is_min) {
                Some(s) => {
                    s.base = Some(s.value);
                    s.value += raise;
                }
                None => sides.push(Side {
                    level: l.level,
                    is_min: true,
                    value: base + raise,
                    strict: l.strict,
                    base: Some(base),
                }),
            }
        }
        notes.push(format!(
            "{}: {} = {} > {}, minimum raised ({}, {})",
            adj.id,
            adj.variable,
            fmt_num(var),
            fmt_num(adj.threshold),
            adj.paragraph,
            adj.table
                .as_deref()
                .map(|t| format!("Table {t}"))
                .unwrap_or_default()
        ));
    }
    sides
}

fn evaluate(
    set: &CriteriaSet,
    req: &Requirement,
    class: AircraftClass,
    values: &ModeValues,
    osc: &Oscillations,
) -> Entry {
    let info = req.quantity_info();
    let symbol = info.map(|q| q.symbol).unwrap_or(req.quantity.as_str());
    let mut entry = Entry {
        id: req.id.clone(),
        paragraph: req.paragraph.clone(),
        source: {
            let mut s = String::with_capacity(set.source.id.len() + 32);
            s.push_str(&set.source.id);
            s.push(' ');
            req.write_citation(&mut s);
            if s.len() == set.source.id.len() + 1 {
                // no citation: the source alone
                s.pop();
            }
            s
        },
        mode: req.mode.clone(),
        quantity: req.quantity.clone(),
        value: None,
        unit: req.unit.clone(),
        level: None,
        reason: None,
        margin: None,
        margin_ratio: None,
        binding_bound: None,
        next_level_bound: None,
        status: req.status.clone(),
        notes: Vec::new(),
    };
    let q = quantity_value(&req.mode, &req.quantity, values, osc);

    if req.forbidden {
        match q {
            QValue::Value(x, _) => {
                entry.value = x.is_finite().then_some(x);
                entry.level = Some(WORSE_THAN_LEVEL_3);
                entry.reason = Some(format!(
                    "the {} mode is present but not permitted here ({})",
                    req.mode, req.paragraph
                ));
                entry.binding_bound = Some(format!("no {} mode permitted", req.mode));
            }
            QValue::Missing(msg) | QValue::Fail(msg) => {
                entry.reason = Some(format!("{msg}; requirement met (the mode must not exist)"));
            }
        }
        return entry;
    }

    let (x, notes) = match q {
        QValue::Value(x, n) => (x, n),
        QValue::Missing(msg) => {
            entry.reason = Some(msg);
            return entry;
        }
        QValue::Fail(msg) => {
            entry.level = Some(WORSE_THAN_LEVEL_3);
            entry.reason = Some(msg);
            return entry;
        }
    };
    entry.notes = notes;
    entry.value = x.is_finite().then_some(x);

    // Effective bounds after adjustments (e.g. the |phi/beta| increment).
    let sides = effective_sides(set, req, values, &mut entry.notes);

    let passes_level = |k: u8| sides.iter().filter(|s| s.level == k).all(|s| s.passes(x));
    let mut level = WORSE_THAN_LEVEL_3;
    for k in (1..=3u8).rev() {
        if passes_level(k) {
            level = k;
        } else {
            break;
        }
    }

    // Waiver (e.g. Table VI note *: zeta_d = 0.7 suffices for Class III).
    if let Some(w) = &req.waiver
        && level > 1
        && w.classes.contains(&class.effective())
        && let QValue::Value(wv, _) = quantity_value(&req.mode, &w.quantity, values, osc)
        && wv >= w.min
    {
        entry.level = Some(1);
        entry.binding_bound = Some(format!(
            "waiver: {} {} >= {} ({})",
            req.mode,
            w.quantity,
            fmt_num(w.min),
            w.note
        ));
        entry.notes.push(format!(
            "met by waiver: {} = {} >= {}",
            w.quantity,
            fmt_num(wv),
            fmt_num(w.min)
        ));
        return entry;
    }

    entry.level = Some(level);
    let binding = if level <= 3 {
        sides
            .iter()
            .filter(|s| s.level >= level)
            .min_by(|a, b| a.signed_distance(x).total_cmp(&b.signed_distance(x)))
    } else {
        sides
            .iter()
            .filter(|s| s.level == 3 && !s.passes(x))
            .min_by(|a, b| a.signed_distance(x).total_cmp(&b.signed_distance(x)))
    };
    if let Some(b) = binding {
        let d = b.signed_distance(x);
        if d.is_finite() {
            entry.margin = Some(d);
            if b.value != 0.0 {
                entry.margin_ratio = Some(d / b.value.abs());
            }
        }
        entry.binding_bound = Some(b.describe(symbol, &req.unit));
    }
    if level >= 2 {
        let target = level - 1;
        if let Some(b) = sides
            .iter()
            .filter(|s| s.level == target && !s.passes(x))
            .min_by(|a, b| a.signed_distance(x).total_cmp(&b.signed_distance(x)))
        {
            let d = b.signed_distance(x);
            entry.next_level_bound = Some(format!(
                "{} (short by {})",
                b.describe(symbol, &req.unit),
                fmt_num(-d)
            ));
        }
    }
    entry
}

/// Grade the mode values against every requirement that applies to the Class
/// and Category (general requirements only: see [`assess_phase`]).
pub fn assess(
    criteria: &CriteriaSet,
    class: AircraftClass,
    category: Category,
    values: &ModeValues,
) -> Assessment {
    assess_phase(criteria, class, category, None, values)
}

/// As [`assess`], and with a Flight Phase, phase-specific requirements (e.g.
/// Table VI's CO/GA row for Class IV) replace the general ones on the same quantity.
pub fn assess_phase(
    criteria: &CriteriaSet,
    class: AircraftClass,
    category: Category,
    phase: Option<FlightPhase>,
    values: &ModeValues,
) -> Assessment {
    let osc = Oscillations::default();
    let entries: Vec<Entry> = criteria
        .applicable(class, category, phase)
        .into_iter()
        .map(|r| evaluate(criteria, r, class, values, &osc))
        .collect();

    let mut modes: Vec<String> = MODE_ORDER.iter().map(|s| s.to_string()).collect();
    for e in &entries {
        if !modes.contains(&e.mode) {
            modes.push(e.mode.clone());
        }
    }
    let mut worst_level_per_mode = Vec::new();
    for m in modes {
        let of_mode: Vec<&Entry> = entries.iter().filter(|e| e.mode == m).collect();
        if of_mode.is_empty() {
            continue;
        }
        let level = of_mode.iter().filter_map(|e| e.level).max();
        let driving = of_mode
            .iter()
            .filter(|e| level.is_some() && e.level == level)
            .map(|e| e.id.clone())
            .collect();
        worst_level_per_mode.push(ModeLevel {
            mode: m,
            level,
            driving,
        });
    }
    let overall_level = entries.iter().filter_map(|e| e.level).max();
    let overall_driving = entries
        .iter()
        .filter(|e| overall_level.is_some() && e.level == overall_level)
        .map(|e| e.id.clone())
        .collect();
    let cooper_harper = overall_level.and_then(|l| criteria.cooper_harper_for(l).cloned());
    Assessment {
        criteria: criteria.source.id.clone(),
        criteria_file: criteria.file.clone(),
        class: class.to_string(),
        category: category.to_string(),
        flight_phase: phase.map(|p| p.to_string()),
        entries,
        worst_level_per_mode,
        overall_level,
        overall_driving,
        cooper_harper,
    }
}

/// One requirement's distance to a target Level (see [`margins_to_level`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LevelMargin {
    /// Requirement id.
    pub id: String,
    /// Mode name.
    pub mode: String,
    /// Signed distance to the nearest bound of the target Level's region over the bound's
    /// size (positive = inside; +inf for an unbounded side such as the T2 of a convergent
    /// spiral); a waiver that applies counts when it gives more. `None`: not evaluated (the
    /// mode or quantity is missing, or a forbidden mode is absent). −1 for a mode worse
    /// than Level 3 without a value (aperiodic divergence, a forbidden mode present).
    pub margin_ratio: Option<f64>,
    /// Why there is no margin, when there is none.
    pub reason: Option<String>,
}

/// For every requirement that applies, the relative margin to the region of `level`
/// (that Level or better): the smallest of (value − min)/|min| and (max − value)/|max|
/// over the bounds of `level` and of the worse Levels (the regions are nested as in
/// [`assess`]), after the adjustments. A bound of 0 is scaled by the largest nonzero
/// bound on the same side of the requirement (1 if there is none). Strictness is
/// ignored: a positive margin is inside either way. For optimisers that need a
/// continuous distance where [`Entry::margin`] measures within the achieved Level.
pub fn margins_to_level(
    criteria: &CriteriaSet,
    class: AircraftClass,
    category: Category,
    phase: Option<FlightPhase>,
    values: &ModeValues,
    level: u8,
) -> Vec<LevelMargin> {
    let osc = Oscillations::default();
    criteria
        .applicable(class, category, phase)
        .into_iter()
        .map(|req| {
            let (margin_ratio, reason) = margin_to_level(criteria, req, class, values, level, &osc);
            LevelMargin {
                id: req.id.clone(),
                mode: req.mode.clone(),
                margin_ratio,
                reason,
            }
        })
        .collect()
}

fn margin_to_level(
    set: &CriteriaSet,
    req: &Requirement,
    class: AircraftClass,
    values: &ModeValues,
    level: u8,
    osc: &Oscillations,
) -> (Option<f64>, Option<String>) {
    let q = quantity_value(&req.mode, &req.quantity, values, osc);
    if req.forbidden {
        return match q {
            QValue::Value(..) => (
                Some(-1.0),
                Some(format!("the {} mode is present", req.mode)),
            ),
            QValue::Missing(m) | QValue::Fail(m) => (None, Some(m)),
        };
    }
    let x = match q {
        QValue::Value(x, _) => x,
        QValue::Missing(m) => return (None, Some(m)),
        QValue::Fail(m) => return (Some(-1.0), Some(m)),
    };
    let mut notes = Vec::new();
    let sides = effective_sides(set, req, values, &mut notes);
    let scale = |s: &Side| {
        if s.value != 0.0 {
            s.value.abs()
        } else {
            let m = sides
                .iter()
                .filter(|o| o.is_min == s.is_min)
                .map(|o| o.value.abs())
                .fold(0.0, f64::max);
            if m > 0.0 { m } else { 1.0 }
        }
    };
    let mut m = sides
        .iter()
        .filter(|s| s.level >= level)
        .map(|s| s.signed_distance(x) / scale(s))
        .fold(f64::INFINITY, f64::min);
    if let Some(w) = &req.waiver
        && w.classes.contains(&class.effective())
        && let QValue::Value(wv, _) = quantity_value(&req.mode, &w.quantity, values, osc)
    {
        let s = if w.min != 0.0 { w.min.abs() } else { 1.0 };
        m = m.max((wv - w.min) / s);
    }
    (Some(m), None)
}

fn level_text(l: Option<u8>) -> String {
    match l {
        Some(WORSE_THAN_LEVEL_3) => ">3".into(),
        Some(l) => l.to_string(),
        None => "n/a".into(),
    }
}

/// A plain-text table of the entries (requirement, paragraph, value, Level,
/// margin, binding bound), then the worst Level per mode and overall.
pub fn format_table(a: &Assessment) -> String {
    let mut rows: Vec<[String; 7]> = vec![[
        "Requirement".into(),
        "Paragraph".into(),
        "Source".into(),
        "Value".into(),
        "Level".into(),
        "Margin".into(),
        "Binding bound / reason".into(),
    ]];
    for e in &a.entries {
        let unit = if e.unit == "1" {
            String::new()
        } else {
            format!(" {}", e.unit)
        };
        let value = match (e.value, e.level) {
            (Some(v), _) => format!("{}{}", fmt_num(v), unit),
            (None, Some(_)) if e.reason.is_none() => "inf".into(),
            _ => "-".into(),
        };
        let margin = e
            .margin
            .map(|m| format!("{}{}{}", if m >= 0.0 { "+" } else { "" }, fmt_num(m), unit))
            .unwrap_or_else(|| "-".into());
        let src = e
            .source
            .split_once(' ')
            .map(|(_, s)| s)
            .unwrap_or(&e.source);
        let what = match (&e.binding_bound, &e.reason) {
            (Some(b), _) => b.clone(),
            (None, Some(r)) => r.clone(),
            (None, None) => String::new(),
        };
        rows.push([
            e.id.clone(),
            e.paragraph.clone(),
            src.to_string(),
            value,
            level_text(e.level),
            margin,
            what,
        ]);
    }
    let mut widths = [0usize; 7];
    for r in &rows {
        for (i, c) in r.iter().enumerate() {
            widths[i] = widths[i].max(c.chars().count());
        }
    }
    let mut out = format!(
        "{} criteria, Class {}, Category {}{}\n",
        a.criteria,
        a.class,
        a.category,
        a.flight_phase
            .as_deref()
            .map(|p| format!(", phase {p}"))
            .unwrap_or_default()
    );
    for (ri, r) in rows.iter().enumerate() {
        let mut line = String::new();
        for (i, c) in r.iter().enumerate() {
            if i == 6 {
                line.push_str(c);
            } else {
                let pad = widths[i] - c.chars().count();
                let right = matches!(i, 3 | 5);
                if right {
                    line.push_str(&" ".repeat(pad));
                    line.push_str(c);
                } else {
                    line.push_str(c);
                    line.push_str(&" ".repeat(pad));
                }
                line.push_str("  ");
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
        if ri == 0 {
            let total: usize = widths[..6].iter().map(|w| w + 2).sum::<usize>() + widths[6];
            out.push_str(&"-".repeat(total));
            out.push('\n');
        }
    }
    out.push('\n');
    for m in &a.worst_level_per_mode {
        out.push_str(&format!(
            "{:<13} Level {}{}\n",
            m.mode,
            level_text(m.level),
            if m.driving.is_empty() {
                String::new()
            } else {
                format!("  ({})", m.driving.join(", "))
            }
        ));
    }
    out.push_str(&format!(
        "{:<13} Level {}",
        "overall",
        level_text(a.overall_level)
    ));
    if let Some(ch) = &a.cooper_harper {
        out.push_str(&format!(
            "  (Cooper-Harper {}-{}, {})",
            fmt_num(ch.min),
            fmt_num(ch.max),
            ch.source
        ));
    }
    out.push('\n');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn number_formatting() {
        assert_eq!(fmt_num(0.30), "0.3");
        assert_eq!(fmt_num(58.25), "58.25");
        assert_eq!(fmt_num(-0.0123456), "-0.01235");
        assert_eq!(fmt_num(1234.6), "1235");
    }

    #[test]
    fn real_stable_roots_give_an_equivalent_overdamped_oscillation() {
        // For (s - a)(s - b) = s^2 - (a+b)s + ab: omega_n^2 = ab, 2 zeta omega_n = -(a+b).
        let r = equivalent_from_real([-1.0, -4.0], "x");
        let Ok((o, _)) = r else {
            panic!("expected an equivalent oscillation")
        };
        assert!((o.wn_rad_s - 2.0).abs() < 1e-12);
        assert!((o.zeta - 1.25).abs() < 1e-12);
        assert!(matches!(
            equivalent_from_real([-1.0, 0.5], "x"),
            Err(QValue::Fail(_))
        ));
    }
}
