//! The criteria file format (see `criteria/README.md`), its loader and validator.
use super::{AircraftClass, Category, FlightPhase};
use crate::{Error, Result};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;
use toml::Spanned;

/// The default criteria file, embedded so the binary works from any directory.
const DEFAULT_MIL_F_8785C: &str = include_str!("../../criteria/mil-f-8785c.toml");
/// The name the embedded file is reported under.
const DEFAULT_FILE_NAME: &str = "criteria/mil-f-8785c.toml (embedded)";

/// A quantity a requirement may bound: the names the files use, and the unit
/// the file must state for it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Quantity {
    /// Mode name: `short_period`, `phugoid`, `dutch_roll`, `roll`, `spiral`, `roll_spiral`.
    pub mode: &'static str,
    /// Quantity name within the mode.
    pub name: &'static str,
    /// Unit as written in the files.
    pub unit: &'static str,
    /// Short symbol for tables and bound descriptions.
    pub symbol: &'static str,
    /// What it is and how fq computes it from [`super::ModeValues`].
    pub description: &'static str,
}

/// Every quantity the evaluator can compute. A file naming any other is rejected.
pub const QUANTITIES: &[Quantity] = &[
    Quantity {
        mode: "short_period",
        name: "zeta",
        unit: "1",
        symbol: "zeta_sp",
        description: "short-period damping ratio (from two real stable roots: -(l1+l2)/(2 sqrt(l1 l2)))",
    },
    Quantity {
        mode: "short_period",
        name: "omega_n",
        unit: "rad/s",
        symbol: "omega_sp",
        description: "short-period undamped natural frequency (from two real stable roots: sqrt(l1 l2))",
    },
    Quantity {
        mode: "short_period",
        name: "cap",
        unit: "1/(g*s^2)",
        symbol: "CAP",
        description: "omega_sp^2 / (n/alpha)",
    },
    Quantity {
        mode: "short_period",
        name: "n_alpha",
        unit: "g/rad",
        symbol: "n/alpha",
        description: "normal-acceleration sensitivity n/alpha",
    },
    Quantity {
        mode: "phugoid",
        name: "zeta",
        unit: "1",
        symbol: "zeta_p",
        description: "phugoid damping ratio",
    },
    Quantity {
        mode: "phugoid",
        name: "t_double",
        unit: "s",
        symbol: "T2_p",
        description: "phugoid time to double amplitude, ln2/(-zeta omega_n) or ln2/lambda_max; infinite if not divergent",
    },
    Quantity {
        mode: "dutch_roll",
        name: "zeta",
        unit: "1",
        symbol: "zeta_d",
        description: "Dutch-roll damping ratio",
    },
    Quantity {
        mode: "dutch_roll",
        name: "omega_n",
        unit: "rad/s",
        symbol: "omega_d",
        description: "Dutch-roll undamped natural frequency",
    },
    Quantity {
        mode: "dutch_roll",
        name: "zeta_omega_n",
        unit: "rad/s",
        symbol: "zeta_d*omega_d",
        description: "Dutch-roll zeta times omega_n (= -Re lambda)",
    },
    Quantity {
        mode: "roll",
        name: "tau",
        unit: "s",
        symbol: "tau_R",
        description: "roll-mode time constant -1/lambda_roll",
    },
    Quantity {
        mode: "spiral",
        name: "t_double",
        unit: "s",
        symbol: "T2_s",
        description: "spiral time to double amplitude ln2/lambda; infinite for a convergent spiral",
    },
    Quantity {
        mode: "roll_spiral",
        name: "zeta_omega_n",
        unit: "rad/s",
        symbol: "zeta_RS*omega_RS",
        description: "coupled roll-spiral oscillation zeta times omega_n",
    },
];

/// Variables an [`Adjustment`] may depend on: (mode, name, description).
const ADJUSTMENT_VARIABLES: &[(&str, &str, &str)] = &[(
    "dutch_roll",
    "omega_n_sq_phi_beta",
    "omega_nd^2 |phi/beta|_d, (rad/s)^2",
)];

/// Look a quantity up by mode and name.
pub(crate) fn find_quantity(mode: &str, name: &str) -> Option<&'static Quantity> {
    QUANTITIES.iter().find(|q| q.mode == mode && q.name == name)
}

/// The bounds one Level puts on a quantity (absent = no constraint at that Level).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LevelBound {
    /// 1, 2 or 3.
    pub level: u8,
    /// Lower bound, in the quantity's unit.
    pub min: Option<f64>,
    /// Upper bound, in the quantity's unit.
    pub max: Option<f64>,
    /// Strict inequalities ("greater than", "exceed") instead of inclusive.
    pub strict: bool,
}

/// An alternative way to satisfy a requirement, for some Classes: if the named
/// quantity of the same mode reaches `min`, the requirement is met at every Level.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Waiver {
    /// Classes it applies to.
    pub classes: Vec<AircraftClass>,
    /// Quantity (same mode) whose value is compared.
    pub quantity: String,
    /// The value that suffices.
    pub min: f64,
    /// Citation / explanation.
    pub note: String,
}

/// One requirement: a quantity of a mode, for some Classes and Categories,
/// with bounds for Levels 1, 2 and 3.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Requirement {
    /// Unique id within the file.
    pub id: String,
    /// Paragraph of the source document, e.g. "3.2.2.1.2".
    pub paragraph: String,
    /// Table, if any ("IV").
    pub table: Option<String>,
    /// Figure, if any ("3").
    pub figure: Option<String>,
    /// Page of the source document.
    pub page: Option<String>,
    /// Mode name (see [`QUANTITIES`]).
    pub mode: String,
    /// Quantity name (see [`QUANTITIES`]).
    pub quantity: String,
    /// Unit of the bounds.
    pub unit: String,
    /// Classes it applies to (II expanded to II-L and II-C).
    pub classes: Vec<AircraftClass>,
    /// Categories it applies to.
    pub categories: Vec<Category>,
    /// If not empty, it applies only in these Flight Phases and then replaces
    /// the general requirement on the same mode and quantity.
    pub flight_phases: Vec<FlightPhase>,
    /// Confidence tag of the transcription ("C2", "C1-measured", ...).
    pub status: Option<String>,
    /// Free text: caveats, notes of the table.
    pub note: Option<String>,
    /// The mode must not exist at all (a violation is worse than Level 3).
    pub forbidden: bool,
    /// Bounds for Levels 1, 2, 3, in that order (empty if `forbidden`).
    pub levels: Vec<LevelBound>,
    /// Alternative satisfaction, if any.
    pub waiver: Option<Waiver>,
    /// 1-based line of the requirement in its file.
    pub line: usize,
}

impl Requirement {
    /// "Table IV, p. 13", "Figure 3, p. 16", "p. 23".
    pub fn citation(&self) -> String {
        let mut s = String::new();
        self.write_citation(&mut s);
        s
    }

    /// [`Requirement::citation`] appended to `s` (one string, no temporaries: the
    /// assessment of a point cites every requirement).
    pub(crate) fn write_citation(&self, s: &mut String) {
        let parts = [
            ("Table ", &self.table),
            ("Figure ", &self.figure),
            ("p. ", &self.page),
        ];
        let mut first = true;
        for (label, part) in parts {
            if let Some(p) = part {
                if !first {
                    s.push_str(", ");
                }
                first = false;
                s.push_str(label);
                s.push_str(p);
            }
        }
    }

    /// Does it apply to this Class and Category (ignoring Flight Phases)?
    pub fn applies_to(&self, class: AircraftClass, category: Category) -> bool {
        self.classes.contains(&class.effective()) && self.categories.contains(&category)
    }

    /// The registry entry of its quantity.
    pub fn quantity_info(&self) -> Option<&'static Quantity> {
        find_quantity(&self.mode, &self.quantity)
    }
}

/// A rule that raises a requirement's minimum with another variable:
/// min_eff = (min or 0) + slope_level · (variable − threshold) when variable > threshold.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Adjustment {
    /// Unique id.
    pub id: String,
    /// Paragraph.
    pub paragraph: String,
    /// Table, if any.
    pub table: Option<String>,
    /// Page.
    pub page: Option<String>,
    /// Mode of the adjusted quantity.
    pub mode: String,
    /// Adjusted quantity (its minimum is raised).
    pub quantity: String,
    /// Variable name (e.g. `omega_n_sq_phi_beta`).
    pub variable: String,
    /// Threshold of the variable.
    pub threshold: f64,
    /// Slopes for Levels 1, 2, 3.
    pub slopes: [f64; 3],
    /// 1-based line in its file.
    pub line: usize,
}

/// The Cooper-Harper rating range that corresponds to a Level.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CooperHarperRange {
    /// Level (4 = worse than Level 3).
    pub level: u8,
    /// Lowest (best) rating.
    pub min: f64,
    /// Highest rating.
    pub max: f64,
    /// Where the mapping comes from.
    pub source: String,
}

/// The `[source]` table of a criteria file.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SourceInfo {
    /// Short id, e.g. "MIL-F-8785C".
    pub id: String,
    /// Title.
    #[serde(default)]
    pub title: String,
    /// Date of the document.
    #[serde(default)]
    pub date: String,
    /// What it supersedes.
    #[serde(default)]
    pub supersedes: Option<String>,
    /// Which copy was transcribed.
    #[serde(default)]
    pub copy: Option<String>,
}

/// A validated criteria file.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CriteriaSet {
    /// The document.
    pub source: SourceInfo,
    /// The file it was read from.
    pub file: String,
    /// All requirements, in file order.
    pub requirements: Vec<Requirement>,
    /// Minimum-raising rules.
    pub adjustments: Vec<Adjustment>,
    /// Cooper-Harper range of each Level.
    pub cooper_harper: Vec<CooperHarperRange>,
}

// ---------------------------------------------------------------------------
// Raw (file) types
// ---------------------------------------------------------------------------

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    source: SourceInfo,
    #[serde(default)]
    cooper_harper: Vec<Spanned<RawCooperHarper>>,
    #[serde(default)]
    requirement: Vec<Spanned<RawRequirement>>,
    #[serde(default)]
    adjustment: Vec<Spanned<RawAdjustment>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCooperHarper {
    level: u8,
    min: f64,
    max: f64,
    #[serde(default)]
    source: String,
}

#[derive(Deserialize, Clone)]
#[serde(untagged)]
enum RawPage {
    Number(i64),
    Text(String),
}

impl RawPage {
    fn text(&self) -> String {
        match self {
            RawPage::Number(n) => n.to_string(),
            RawPage::Text(s) => s.clone(),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRequirement {
    id: String,
    paragraph: String,
    #[serde(default)]
    table: Option<String>,
    #[serde(default)]
    figure: Option<String>,
    #[serde(default)]
    page: Option<RawPage>,
    mode: String,
    quantity: String,
    unit: String,
    classes: Vec<String>,
    categories: Vec<String>,
    #[serde(default)]
    flight_phases: Vec<String>,
    #[serde(default)]
    status: Option<String>,
    #[serde(default)]
    note: Option<String>,
    #[serde(default)]
    forbidden: bool,
    #[serde(default)]
    levels: Vec<Spanned<RawLevel>>,
    #[serde(default)]
    waiver: Option<Spanned<RawWaiver>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLevel {
    level: i64,
    #[serde(default)]
    min: Option<f64>,
    #[serde(default)]
    max: Option<f64>,
    #[serde(default)]
    strict: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWaiver {
    classes: Vec<String>,
    quantity: String,
    min: f64,
    #[serde(default)]
    note: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAdjustment {
    id: String,
    paragraph: String,
    #[serde(default)]
    table: Option<String>,
    #[serde(default)]
    page: Option<RawPage>,
    mode: String,
    quantity: String,
    variable: String,
    threshold: f64,
    slopes: Vec<Spanned<RawSlope>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSlope {
    level: i64,
    slope: f64,
}

// ---------------------------------------------------------------------------
// Loading
// ---------------------------------------------------------------------------

/// Builds `file:line: message` errors.
struct Ctx<'a> {
    file: &'a str,
    text: &'a str,
}

impl Ctx<'_> {
    fn line_of(&self, offset: usize) -> usize {
        let end = offset.min(self.text.len());
        self.text.as_bytes()[..end]
            .iter()
            .filter(|b| **b == b'\n')
            .count()
            + 1
    }

    fn err(&self, line: usize, msg: impl std::fmt::Display) -> Error {
        Error::Criteria {
            file: self.file.to_string(),
            line: Some(line),
            message: msg.to_string(),
        }
    }
}

fn parse_classes(ctx: &Ctx, line: usize, raw: &[String]) -> Result<Vec<AircraftClass>> {
    if raw.is_empty() {
        return Err(ctx.err(line, "classes is empty (use [\"all\"])"));
    }
    let mut out = Vec::new();
    for s in raw {
        if s.trim().eq_ignore_ascii_case("all") {
            out.extend(AircraftClass::DISTINCT);
            continue;
        }
        let c = AircraftClass::parse(s).map_err(|e| ctx.err(line, e))?;
        match c {
            AircraftClass::II => {
                out.push(AircraftClass::IIL);
                out.push(AircraftClass::IIC);
            }
            c => out.push(c),
        }
    }
    out.sort();
    out.dedup();
    Ok(out)
}

fn parse_categories(ctx: &Ctx, line: usize, raw: &[String]) -> Result<Vec<Category>> {
    if raw.is_empty() {
        return Err(ctx.err(line, "categories is empty (use [\"A\", \"B\", \"C\"])"));
    }
    let mut out = Vec::new();
    for s in raw {
        match s.trim().to_ascii_uppercase().as_str() {
            "ALL" => out.extend(Category::ALL),
            "A" => out.push(Category::A),
            "B" => out.push(Category::B),
            "C" => out.push(Category::C),
            _ => {
                return Err(ctx.err(
                    line,
                    format!("unknown category {s:?}: expected A, B, C or all"),
                ));
            }
        }
    }
    out.sort();
    out.dedup();
    Ok(out)
}

fn parse_level_number(ctx: &Ctx, line: usize, level: i64) -> Result<u8> {
    match level {
        1..=3 => Ok(level as u8),
        _ => Err(ctx.err(line, format!("level {level} is not 1, 2 or 3"))),
    }
}

fn known_quantities() -> String {
    QUANTITIES
        .iter()
        .map(|q| format!("{}.{}", q.mode, q.name))
        .collect::<Vec<_>>()
        .join(", ")
}

fn build_requirement(ctx: &Ctx, sp: Spanned<RawRequirement>) -> Result<Requirement> {
    let line = ctx.line_of(sp.span().start);
    let r = sp.into_inner();
    if r.id.trim().is_empty() {
        return Err(ctx.err(line, "requirement id is empty"));
    }
    if r.paragraph.trim().is_empty() {
        return Err(ctx.err(line, format!("requirement {}: paragraph is empty", r.id)));
    }
    let Some(q) = find_quantity(&r.mode, &r.quantity) else {
        return Err(ctx.err(
            line,
            format!(
                "requirement {}: unknown quantity {}.{} (known: {})",
                r.id,
                r.mode,
                r.quantity,
                known_quantities()
            ),
        ));
    };
    if r.unit != q.unit {
        return Err(ctx.err(
            line,
            format!(
                "requirement {}: unit {:?} for {}.{}, expected {:?}",
                r.id, r.unit, r.mode, r.quantity, q.unit
            ),
        ));
    }
    let classes = parse_classes(ctx, line, &r.classes)?;
    let categories = parse_categories(ctx, line, &r.categories)?;
    let mut flight_phases = Vec::new();
    for p in &r.flight_phases {
        flight_phases.push(FlightPhase::parse(p).map_err(|e| ctx.err(line, e))?);
    }
    for p in &flight_phases {
        if !categories.contains(&p.category()) {
            return Err(ctx.err(
                line,
                format!(
                    "requirement {}: flight phase {} is Category {}, not among its categories",
                    r.id,
                    p,
                    p.category()
                ),
            ));
        }
    }

    let mut levels: Vec<Option<LevelBound>> = vec![None; 3];
    if r.forbidden && !r.levels.is_empty() {
        return Err(ctx.err(
            line,
            format!(
                "requirement {}: forbidden = true and levels are exclusive",
                r.id
            ),
        ));
    }
    for lv in r.levels {
        let lline = ctx.line_of(lv.span().start);
        let raw = lv.into_inner();
        let level = parse_level_number(ctx, lline, raw.level)?;
        for (name, v) in [("min", raw.min), ("max", raw.max)] {
            if let Some(x) = v
                && !x.is_finite()
            {
                return Err(ctx.err(
                    lline,
                    format!("requirement {}: Level {level} {name} is not finite", r.id),
                ));
            }
        }
        if let (Some(lo), Some(hi)) = (raw.min, raw.max)
            && (lo > hi || (raw.strict && lo >= hi))
        {
            return Err(ctx.err(
                lline,
                format!(
                    "requirement {}: Level {level} min {lo} > max {hi} (empty region)",
                    r.id
                ),
            ));
        }
        let slot = &mut levels[usize::from(level - 1)];
        if slot.is_some() {
            return Err(ctx.err(
                lline,
                format!("requirement {}: Level {level} given twice", r.id),
            ));
        }
        *slot = Some(LevelBound {
            level,
            min: raw.min,
            max: raw.max,
            strict: raw.strict,
        });
    }
    let levels: Vec<LevelBound> = if r.forbidden {
        Vec::new()
    } else {
        let mut out = Vec::new();
        for (i, l) in levels.into_iter().enumerate() {
            match l {
                Some(l) => out.push(l),
                None => {
                    return Err(ctx.err(
                        line,
                        format!(
                            "requirement {}: Level {} missing (write {{ level = {} }} if that Level adds no bound)",
                            r.id,
                            i + 1,
                            i + 1
                        ),
                    ));
                }
            }
        }
        // A better Level must not be looser than a worse one where both bound the same side.
        for w in out.windows(2) {
            let (better, worse) = (&w[0], &w[1]);
            if let (Some(b), Some(wo)) = (better.min, worse.min)
                && b < wo
            {
                return Err(ctx.err(
                    line,
                    format!(
                        "requirement {}: contradictory bounds: Level {} min {} is below Level {} min {}",
                        r.id, better.level, b, worse.level, wo
                    ),
                ));
            }
            if let (Some(b), Some(wo)) = (better.max, worse.max)
                && b > wo
            {
                return Err(ctx.err(
                    line,
                    format!(
                        "requirement {}: contradictory bounds: Level {} max {} is above Level {} max {}",
                        r.id, better.level, b, worse.level, wo
                    ),
                ));
            }
        }
        if out.iter().all(|l| l.min.is_none() && l.max.is_none()) {
            return Err(ctx.err(
                line,
                format!(
                    "requirement {}: no Level has a bound (a bound is missing)",
                    r.id
                ),
            ));
        }
        out
    };

    let waiver = match r.waiver {
        None => None,
        Some(w) => {
            let wline = ctx.line_of(w.span().start);
            let w = w.into_inner();
            if find_quantity(&r.mode, &w.quantity).is_none() {
                return Err(ctx.err(
                    wline,
                    format!(
                        "requirement {}: waiver names unknown quantity {}.{} (known: {})",
                        r.id,
                        r.mode,
                        w.quantity,
                        known_quantities()
                    ),
                ));
            }
            if !w.min.is_finite() {
                return Err(ctx.err(
                    wline,
                    format!("requirement {}: waiver min is not finite", r.id),
                ));
            }
            Some(Waiver {
                classes: parse_classes(ctx, wline, &w.classes)?,
                quantity: w.quantity,
                min: w.min,
                note: w.note,
            })
        }
    };

    Ok(Requirement {
        id: r.id,
        paragraph: r.paragraph,
        table: r.table,
        figure: r.figure,
        page: r.page.map(|p| p.text()),
        mode: r.mode,
        quantity: r.quantity,
        unit: r.unit,
        classes,
        categories,
        flight_phases,
        status: r.status,
        note: r.note,
        forbidden: r.forbidden,
        levels,
        waiver,
        line,
    })
}

fn build_adjustment(ctx: &Ctx, sp: Spanned<RawAdjustment>) -> Result<Adjustment> {
    let line = ctx.line_of(sp.span().start);
    let a = sp.into_inner();
    if find_quantity(&a.mode, &a.quantity).is_none() {
        return Err(ctx.err(
            line,
            format!(
                "adjustment {}: unknown quantity {}.{} (known: {})",
                a.id,
                a.mode,
                a.quantity,
                known_quantities()
            ),
        ));
    }
    if !ADJUSTMENT_VARIABLES
        .iter()
        .any(|(m, v, _)| *m == a.mode && *v == a.variable)
    {
        let known: Vec<String> = ADJUSTMENT_VARIABLES
            .iter()
            .map(|(m, v, d)| format!("{m}.{v} ({d})"))
            .collect();
        return Err(ctx.err(
            line,
            format!(
                "adjustment {}: unknown variable {}.{} (known: {})",
                a.id,
                a.mode,
                a.variable,
                known.join(", ")
            ),
        ));
    }
    if !a.threshold.is_finite() {
        return Err(ctx.err(
            line,
            format!("adjustment {}: threshold is not finite", a.id),
        ));
    }
    let mut slopes: [Option<f64>; 3] = [None; 3];
    for s in a.slopes {
        let sline = ctx.line_of(s.span().start);
        let s = s.into_inner();
        let level = parse_level_number(ctx, sline, s.level)?;
        if !s.slope.is_finite() || s.slope < 0.0 {
            return Err(ctx.err(
                sline,
                format!(
                    "adjustment {}: Level {level} slope must be finite and >= 0",
                    a.id
                ),
            ));
        }
        let slot = &mut slopes[usize::from(level - 1)];
        if slot.is_some() {
            return Err(ctx.err(
                sline,
                format!("adjustment {}: Level {level} given twice", a.id),
            ));
        }
        *slot = Some(s.slope);
    }
    let mut out = [0.0; 3];
    for (i, s) in slopes.iter().enumerate() {
        match s {
            Some(v) => out[i] = *v,
            None => {
                return Err(ctx.err(
                    line,
                    format!("adjustment {}: Level {} slope missing", a.id, i + 1),
                ));
            }
        }
    }
    Ok(Adjustment {
        id: a.id,
        paragraph: a.paragraph,
        table: a.table,
        page: a.page.map(|p| p.text()),
        mode: a.mode,
        quantity: a.quantity,
        variable: a.variable,
        threshold: a.threshold,
        slopes: out,
        line,
    })
}

/// Every (class, category) of a general requirement group is covered exactly
/// once; phase-specific ones must not overlap each other.
fn check_coverage(ctx: &Ctx, reqs: &[Requirement]) -> Result<()> {
    let mut groups: BTreeMap<(String, String, bool), Vec<&Requirement>> = BTreeMap::new();
    for r in reqs {
        groups
            .entry((
                r.mode.clone(),
                r.quantity.clone(),
                r.flight_phases.is_empty(),
            ))
            .or_default()
            .push(r);
    }
    for ((mode, quantity, general), group) in &groups {
        let mut cats: Vec<Category> = group.iter().flat_map(|r| r.categories.clone()).collect();
        cats.sort();
        cats.dedup();
        for cat in cats {
            for class in AircraftClass::DISTINCT {
                if *general {
                    let hits: Vec<&&Requirement> =
                        group.iter().filter(|r| r.applies_to(class, cat)).collect();
                    match hits.as_slice() {
                        [] => {
                            let first = group
                                .iter()
                                .find(|r| r.categories.contains(&cat))
                                .map(|r| r.line)
                                .unwrap_or(1);
                            return Err(ctx.err(
                                first,
                                format!(
                                    "{mode}.{quantity}: no requirement for Class {class} Category {cat} (a Level is missing for that Class/Category)"
                                ),
                            ));
                        }
                        [_] => {}
                        [a, b, ..] => {
                            return Err(ctx.err(
                                b.line,
                                format!(
                                    "{mode}.{quantity}: requirements {} (line {}) and {} overlap for Class {class} Category {cat}",
                                    a.id, a.line, b.id
                                ),
                            ));
                        }
                    }
                } else {
                    let hits: Vec<&&Requirement> =
                        group.iter().filter(|r| r.applies_to(class, cat)).collect();
                    for (i, a) in hits.iter().enumerate() {
                        for b in &hits[i + 1..] {
                            if a.flight_phases.iter().any(|p| b.flight_phases.contains(p)) {
                                return Err(ctx.err(
                                    b.line,
                                    format!(
                                        "{mode}.{quantity}: requirements {} (line {}) and {} overlap for Class {class} Category {cat} in a shared flight phase",
                                        a.id, a.line, b.id
                                    ),
                                ));
                            }
                        }
                    }
                }
            }
        }
    }
    Ok(())
}

impl CriteriaSet {
    /// The embedded MIL-F-8785C file (`criteria/mil-f-8785c.toml`).
    pub fn default_mil_f_8785c() -> Result<Self> {
        Self::from_toml_str(DEFAULT_MIL_F_8785C, DEFAULT_FILE_NAME)
    }

    /// The text of the embedded MIL-F-8785C file.
    pub fn default_mil_f_8785c_text() -> &'static str {
        DEFAULT_MIL_F_8785C
    }

    /// Read and validate a criteria file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Parse and validate criteria text; `file` names it in errors.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self> {
        let ctx = Ctx { file, text };
        let raw: RawFile = toml::from_str(text).map_err(|e| {
            let line = e.span().map(|s| ctx.line_of(s.start)).unwrap_or(1);
            ctx.err(line, e.message())
        })?;
        if raw.source.id.trim().is_empty() {
            return Err(ctx.err(1, "[source] id is empty"));
        }
        let mut requirements = Vec::new();
        for r in raw.requirement {
            let r = build_requirement(&ctx, r)?;
            if let Some(prev) = requirements.iter().find(|p: &&Requirement| p.id == r.id) {
                return Err(ctx.err(
                    r.line,
                    format!("requirement id {} already used on line {}", r.id, prev.line),
                ));
            }
            requirements.push(r);
        }
        if requirements.is_empty() {
            return Err(ctx.err(1, "no [[requirement]] in the file"));
        }
        check_coverage(&ctx, &requirements)?;
        let mut adjustments = Vec::new();
        for a in raw.adjustment {
            adjustments.push(build_adjustment(&ctx, a)?);
        }
        let mut cooper_harper: Vec<CooperHarperRange> = Vec::new();
        for c in raw.cooper_harper {
            let line = ctx.line_of(c.span().start);
            let c = c.into_inner();
            if !(1..=4).contains(&c.level) {
                return Err(ctx.err(line, format!("cooper_harper level {} is not 1-4", c.level)));
            }
            if !(c.min.is_finite() && c.max.is_finite())
                || c.min > c.max
                || c.min < 1.0
                || c.max > 10.0
            {
                return Err(ctx.err(
                    line,
                    format!(
                        "cooper_harper Level {}: range {}-{} is not within 1-10 with min <= max",
                        c.level, c.min, c.max
                    ),
                ));
            }
            if cooper_harper.iter().any(|p| p.level == c.level) {
                return Err(ctx.err(line, format!("cooper_harper Level {} given twice", c.level)));
            }
            if let Some(p) = cooper_harper
                .iter()
                .find(|p| p.level < c.level && p.max > c.min)
            {
                return Err(ctx.err(
                    line,
                    format!(
                        "cooper_harper Level {} ({}-{}) overlaps Level {} ({}-{})",
                        c.level, c.min, c.max, p.level, p.min, p.max
                    ),
                ));
            }
            cooper_harper.push(CooperHarperRange {
                level: c.level,
                min: c.min,
                max: c.max,
                source: c.source,
            });
        }
        Ok(CriteriaSet {
            source: raw.source,
            file: file.to_string(),
            requirements,
            adjustments,
            cooper_harper,
        })
    }

    /// The requirements that apply to a Class, Category and (optionally) Flight
    /// Phase, in file order: the general ones, with those on the same mode and
    /// quantity replaced by phase-specific ones when the phase matches.
    pub fn applicable(
        &self,
        class: AircraftClass,
        category: Category,
        phase: Option<FlightPhase>,
    ) -> Vec<&Requirement> {
        let specific: Vec<&Requirement> = match phase {
            None => Vec::new(),
            Some(p) => self
                .requirements
                .iter()
                .filter(|r| r.flight_phases.contains(&p) && r.applies_to(class, category))
                .collect(),
        };
        let mut out = Vec::new();
        for r in &self.requirements {
            if !r.applies_to(class, category) {
                continue;
            }
            if r.flight_phases.is_empty() {
                match specific
                    .iter()
                    .find(|s| s.mode == r.mode && s.quantity == r.quantity)
                {
                    Some(s) => {
                        if !out.iter().any(|o: &&Requirement| o.id == s.id) {
                            out.push(*s);
                        }
                    }
                    None => out.push(r),
                }
            } else if specific.iter().any(|s| s.id == r.id)
                && !out.iter().any(|o: &&Requirement| o.id == r.id)
            {
                out.push(r);
            }
        }
        out
    }

    /// The finite Level bounds that the requirements applying to a Class, Category and
    /// Flight Phase put on one quantity of one mode, each value once, in file order:
    /// (value, Level, `"min"` or `"max"`, paragraph). For drawing boundaries on plots.
    pub fn level_bounds(
        &self,
        class: AircraftClass,
        category: Category,
        phase: Option<FlightPhase>,
        mode: &str,
        quantity: &str,
    ) -> Vec<(f64, u8, &'static str, String)> {
        let mut out: Vec<(f64, u8, &'static str, String)> = Vec::new();
        for r in self.applicable(class, category, phase) {
            if r.mode != mode || r.quantity != quantity {
                continue;
            }
            for b in &r.levels {
                for (v, w) in [(b.min, "min"), (b.max, "max")] {
                    if let Some(v) = v.filter(|v| v.is_finite())
                        && !out
                            .iter()
                            .any(|x| (x.0 - v).abs() <= 1e-12 * v.abs().max(1.0))
                    {
                        out.push((v, b.level, w, r.paragraph.clone()));
                    }
                }
            }
        }
        out
    }

    /// The Cooper-Harper range of a Level, if the file gives one.
    pub fn cooper_harper_for(&self, level: u8) -> Option<&CooperHarperRange> {
        self.cooper_harper.iter().find(|c| c.level == level)
    }

    /// The adjustments that raise this requirement's minimum.
    pub fn adjustments_for(&self, req: &Requirement) -> Vec<&Adjustment> {
        self.adjustments
            .iter()
            .filter(|a| a.mode == req.mode && a.quantity == req.quantity)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_file_is_valid() {
        let set = CriteriaSet::default_mil_f_8785c();
        assert!(set.is_ok(), "{:?}", set.err());
    }
}
