//! The files of a sweep: `points.csv`, `sweep.json`, the SVG maps and `index.html`,
//! written as one directory that appears whole or not at all.

use super::html::{self, HtmlSection};
use super::maps::{self, Boundary, Cell, MapGrid};
use super::{Point, RawSweep, SCHEMA_VERSION, Sweep};
use crate::criteria::CriteriaSet;
use crate::modes::ModeName;
use std::collections::{BTreeMap, HashMap};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The modes that get columns in `points.csv`, in this order.
pub const MODE_COLUMNS: [&str; 8] = [
    "short_period",
    "phugoid",
    "dutch_roll",
    "roll",
    "spiral",
    "roll_spiral",
    "short_period_real",
    "phugoid_real",
];

/// A number for the CSV: full precision (shortest round-trip form), empty if absent.
fn num(v: Option<f64>) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x}"),
        _ => String::new(),
    }
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Requirement ids graded anywhere in the sweep, in criteria-file order.
fn criteria_ids(s: &Sweep, criteria: &CriteriaSet) -> Vec<String> {
    let mut seen = std::collections::HashSet::new();
    for p in &s.points {
        if let Some(a) = &p.assessment {
            for e in &a.entries {
                seen.insert(e.id.as_str());
            }
        }
    }
    criteria
        .requirements
        .iter()
        .filter(|r| seen.contains(r.id.as_str()))
        .map(|r| r.id.clone())
        .collect()
}

/// `points.csv`: one row per grid point; empty cells where a value does not exist.
pub fn points_csv(s: &Sweep, criteria: &CriteriaSet) -> String {
    let parts = points_csv_parts(s, criteria);
    let mut out = String::with_capacity(parts.iter().map(String::len).sum());
    for p in &parts {
        out.push_str(p);
    }
    out
}

/// Points per piece of the files written in pieces (`points.csv`, `sweep.json`).
const CHUNK_POINTS: usize = 128;

/// Append a number as [`num`] writes it.
fn push_num(out: &mut String, v: Option<f64>) {
    if let Some(x) = v
        && x.is_finite()
    {
        let _ = write!(out, "{x}");
    }
}

/// Append a CSV field, quoted as [`csv_field`] quotes it.
fn push_field(out: &mut String, s: &str) {
    if s.contains([',', '"', '\n', '\r']) {
        out.push_str(&csv_field(s));
    } else {
        out.push_str(s);
    }
}

/// The requirement columns of `points.csv`.
struct IdColumns<'a> {
    /// An id's first column.
    column: HashMap<&'a str, usize>,
    /// Each column's id's first column (an id could be listed twice).
    first: Vec<usize>,
}

impl<'a> IdColumns<'a> {
    fn new(ids: &'a [String]) -> IdColumns<'a> {
        let mut column = HashMap::new();
        let first = ids
            .iter()
            .enumerate()
            .map(|(k, id)| *column.entry(id.as_str()).or_insert(k))
            .collect();
        IdColumns { column, first }
    }
}

/// One row of `points.csv` (with its newline).
fn csv_row<'a>(
    out: &mut String,
    p: &'a Point,
    sas: bool,
    columns: &[Option<ModeName>],
    ids: &IdColumns,
    slots: &mut Vec<Option<&'a crate::criteria::Entry>>,
) {
    let r = &p.raw;
    let t = r.trim.as_ref();
    let _ = write!(out, "{}", r.index);
    for v in [r.altitude_m, r.mach, r.tas_m_s, r.cas_m_s, r.eas_m_s] {
        out.push(',');
        push_num(out, Some(v));
    }
    out.push(',');
    push_field(out, &r.status);
    out.push(',');
    push_field(out, r.reason.as_deref().unwrap_or(""));
    out.push(',');
    if let Some(l) = p.overall_level() {
        let _ = write!(out, "{l}");
    }
    for v in [
        t.map(|t| t.alpha_rad),
        t.map(|t| t.theta_rad),
        t.map(|t| t.elevator_cmd),
        t.and_then(|t| t.throttle_cmd),
    ] {
        out.push(',');
        push_num(out, v);
    }
    out.push(',');
    if let Some(t) = t {
        out.push_str(if t.warm_start { "true" } else { "false" });
    }
    if sas {
        out.push(',');
        if let Some(l) = p.bare_overall_level {
            let _ = write!(out, "{l}");
        }
    }
    for &name in columns {
        // as Point::mode(column name)
        let md = name.and_then(|n| r.modes.as_ref().and_then(|m| m.get(n)));
        for v in [
            md.map(|x| x.eigenvalue[0]),
            md.map(|x| x.eigenvalue[1]),
            md.map(|x| x.wn_rad_s),
            md.filter(|x| x.is_oscillatory()).map(|x| x.zeta),
            md.map(|x| x.confidence),
        ] {
            out.push(',');
            push_num(out, v);
        }
    }
    // each id's first entry at the point, as `entries.iter().find(|e| e.id == id)`
    slots.clear();
    slots.resize(ids.first.len(), None);
    if let Some(a) = &p.assessment {
        for e in &a.entries {
            if let Some(&k) = ids.column.get(e.id.as_str())
                && slots[k].is_none()
            {
                slots[k] = Some(e);
            }
        }
    }
    for &k in &ids.first {
        let e = slots[k];
        out.push(',');
        push_num(out, e.and_then(|e| e.value));
        out.push(',');
        if let Some(l) = e.and_then(|e| e.level) {
            let _ = write!(out, "{l}");
        }
        out.push(',');
        push_num(out, e.and_then(|e| e.margin));
    }
    out.push('\n');
}

/// `points.csv` in pieces, one after the other: the header, then the rows in chunks
/// formatted in parallel (on the caller's rayon pool).
pub fn points_csv_parts(s: &Sweep, criteria: &CriteriaSet) -> Vec<String> {
    use rayon::prelude::*;
    let ids = criteria_ids(s, criteria);
    let mut head: Vec<String> = [
        "index",
        "alt_m",
        "mach",
        "tas_m_s",
        "cas_m_s",
        "eas_m_s",
        "status",
        "reason",
        "overall_level",
        "alpha_rad",
        "theta_rad",
        "elevator_cmd",
        "throttle_cmd",
        "warm_start",
    ]
    .iter()
    .map(|x| x.to_string())
    .collect();
    let sas = s.meta.sas.is_some();
    if sas {
        head.push("bare_overall_level".into());
    }
    for m in MODE_COLUMNS {
        for q in ["re", "im", "wn_rad_s", "zeta", "confidence"] {
            head.push(format!("{m}_{q}"));
        }
    }
    for id in &ids {
        for q in ["value", "level", "margin"] {
            head.push(format!("{id}_{q}"));
        }
    }
    let mut first = head.join(",");
    first.push('\n');
    let columns: Vec<Option<ModeName>> = MODE_COLUMNS.iter().map(|m| ModeName::parse(m)).collect();
    let id_col = IdColumns::new(&ids);
    let rows: Vec<String> = s
        .points
        .par_chunks(CHUNK_POINTS)
        .map(|pts| {
            let mut out = String::with_capacity(pts.len() * 1024);
            let mut slots = Vec::new();
            for p in pts {
                csv_row(&mut out, p, sas, &columns, &id_col, &mut slots);
            }
            out
        })
        .collect();
    let mut parts = Vec::with_capacity(rows.len() + 1);
    parts.push(first);
    parts.extend(rows);
    parts
}

/// One graded requirement at a point in `sweep.json`: what varies from point to point
/// (the requirement's paragraph, source, mode, quantity and unit are in the top-level
/// `requirements` table, under the same `id`).
#[derive(serde::Serialize)]
struct EntryWire<'a> {
    id: &'a str,
    value: Option<f64>,
    level: Option<u8>,
    margin: Option<f64>,
    margin_ratio: Option<f64>,
    binding_bound: Option<&'a str>,
    next_level_bound: Option<&'a str>,
    reason: Option<&'a str>,
    notes: &'a [String],
}

/// The criteria at a point in `sweep.json`.
#[derive(serde::Serialize)]
struct CriteriaWire<'a> {
    entries: Vec<EntryWire<'a>>,
    worst_level_per_mode: &'a [crate::criteria::ModeLevel],
    overall_level: Option<u8>,
    overall_driving: &'a [String],
}

/// One point of `sweep.json`.
#[derive(serde::Serialize)]
struct PointWire<'a> {
    index: usize,
    i_alt: usize,
    i_speed: usize,
    altitude_m: f64,
    tas_m_s: f64,
    cas_m_s: f64,
    eas_m_s: f64,
    mach: f64,
    qbar_pa: f64,
    status: &'a str,
    reason: Option<&'a str>,
    detail: Option<&'a str>,
    trim: Option<&'a super::TrimSummary>,
    modes: Option<&'a [crate::modes::Mode]>,
    mode_summary: Option<ModeSummaryWire>,
    approximations: Option<&'a [crate::modes::Approximation]>,
    mode_values: Option<&'a crate::criteria::ModeValues>,
    criteria: Option<CriteriaWire<'a>>,
    statics: Option<&'a crate::stability::StaticStability>,
    linearisation_error: Option<f64>,
    linear_models: Option<&'a serde_json::Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    bare: Option<BareWire<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sas_extra_roots: Option<&'a [[f64; 2]]>,
}

/// The mode set's summary at a point in `sweep.json` (fields in name order, as the
/// JSON object it replaces wrote them).
#[derive(serde::Serialize)]
struct ModeSummaryWire {
    cap: Option<f64>,
    dutch_roll_phi_beta: Option<f64>,
    max_eigen_residual: f64,
    n_alpha_g_per_rad: f64,
}

/// With `--sas`: the bare aircraft at a point.
#[derive(serde::Serialize)]
struct BareWire<'a> {
    overall_level: Option<u8>,
    modes: &'a [crate::modes::Mode],
}

fn point_wire(p: &Point) -> PointWire<'_> {
    let r = &p.raw;
    PointWire {
        index: r.index,
        i_alt: r.i_alt,
        i_speed: r.i_speed,
        altitude_m: r.altitude_m,
        tas_m_s: r.tas_m_s,
        cas_m_s: r.cas_m_s,
        eas_m_s: r.eas_m_s,
        mach: r.mach,
        qbar_pa: r.qbar_pa,
        status: &r.status,
        reason: r.reason.as_deref(),
        detail: r.detail.as_deref(),
        trim: r.trim.as_ref(),
        modes: r.modes.as_ref().map(|m| m.modes.as_slice()),
        mode_summary: r.modes.as_ref().map(|m| ModeSummaryWire {
            cap: m.cap,
            dutch_roll_phi_beta: m.dutch_roll_phi_beta,
            max_eigen_residual: m.max_eigen_residual,
            n_alpha_g_per_rad: m.n_alpha_g_per_rad,
        }),
        approximations: r.modes.as_ref().map(|m| m.approximations.as_slice()),
        mode_values: p.mode_values.as_ref(),
        criteria: p.assessment.as_ref().map(|a| CriteriaWire {
            entries: a
                .entries
                .iter()
                .map(|e| EntryWire {
                    id: &e.id,
                    value: e.value,
                    level: e.level,
                    margin: e.margin,
                    margin_ratio: e.margin_ratio,
                    binding_bound: e.binding_bound.as_deref(),
                    next_level_bound: e.next_level_bound.as_deref(),
                    reason: e.reason.as_deref(),
                    notes: &e.notes,
                })
                .collect(),
            worst_level_per_mode: &a.worst_level_per_mode,
            overall_level: a.overall_level,
            overall_driving: &a.overall_driving,
        }),
        statics: r.statics.as_ref(),
        linearisation_error: r.linearisation_error,
        linear_models: r.linear_models.as_ref(),
        bare: r.bare_modes.as_ref().map(|b| BareWire {
            overall_level: p.bare_overall_level,
            modes: &b.modes,
        }),
        sas_extra_roots: r.bare_modes.as_ref().map(|_| r.sas_extra_roots.as_slice()),
    }
}

/// `sweep.json` (schema `fq-sweep/1`, documented in `src/report/SCHEMA.md`): compact
/// JSON at full precision.
pub fn sweep_json(s: &Sweep, criteria: &CriteriaSet) -> String {
    let w = sweep_wire(s, criteria, s.points.iter().map(point_wire).collect());
    serde_json::to_string(&w).unwrap_or_else(|e| {
        serde_json::json!({"schema_version": SCHEMA_VERSION, "error": e.to_string()}).to_string()
    })
}

/// The whole of `sweep.json`.
#[derive(serde::Serialize)]
struct SweepWire<'a> {
    schema_version: &'static str,
    fq_version: &'static str,
    request: &'a super::SweepMeta,
    conventions: serde_json::Value,
    requirements: Vec<serde_json::Value>,
    cooper_harper: Vec<serde_json::Value>,
    summary: serde_json::Value,
    /// The last field: [`sweep_json_parts`] relies on it.
    points: Vec<PointWire<'a>>,
}

/// `sweep.json` in pieces whose concatenation is [`sweep_json`]: the document up to
/// the points array, the points in chunks serialised in parallel (on the caller's
/// rayon pool), then the closing brackets.
pub fn sweep_json_parts(s: &Sweep, criteria: &CriteriaSet) -> Vec<Vec<u8>> {
    use rayon::prelude::*;
    let whole = || vec![sweep_json(s, criteria).into_bytes()];
    let Ok(mut head) = serde_json::to_vec(&sweep_wire(s, criteria, Vec::new())) else {
        return whole();
    };
    // compact JSON of the document with no points ends `"points":[]}`
    if !head.ends_with(b"\"points\":[]}") {
        return whole();
    }
    head.truncate(head.len() - 2);
    let chunks: Result<Vec<Vec<u8>>, serde_json::Error> = s
        .points
        .par_chunks(CHUNK_POINTS)
        .enumerate()
        .map(|(c, pts)| {
            let mut buf = Vec::with_capacity(pts.len() * 10 * 1024);
            for (i, p) in pts.iter().enumerate() {
                if c > 0 || i > 0 {
                    buf.push(b',');
                }
                serde_json::to_writer(&mut buf, &point_wire(p))?;
            }
            Ok(buf)
        })
        .collect();
    let Ok(chunks) = chunks else {
        return whole();
    };
    let mut parts = Vec::with_capacity(chunks.len() + 2);
    parts.push(head);
    parts.extend(chunks);
    parts.push(b"]}".to_vec());
    parts
}

/// The document of `sweep.json` around the given points.
fn sweep_wire<'a>(
    s: &'a Sweep,
    criteria: &CriteriaSet,
    points: Vec<PointWire<'a>>,
) -> SweepWire<'a> {
    let mut status = BTreeMap::new();
    let mut levels = BTreeMap::new();
    for p in &s.points {
        *status.entry(p.raw.status.clone()).or_insert(0usize) += 1;
        if let Some(l) = p.overall_level() {
            *levels.entry(l.to_string()).or_insert(0usize) += 1;
        }
    }
    let ids = criteria_ids(s, criteria);
    let requirements: Vec<serde_json::Value> = criteria
        .requirements
        .iter()
        .filter(|r| ids.contains(&r.id))
        .map(|r| {
            serde_json::json!({
                "id": r.id,
                "paragraph": r.paragraph,
                "source": format!("{} {}", criteria.source.id, r.citation()),
                "mode": r.mode,
                "quantity": r.quantity,
                "unit": r.unit,
                "status": r.status,
            })
        })
        .collect();
    let cooper_harper: Vec<serde_json::Value> = (1..=4u8)
        .filter_map(|l| {
            criteria
                .cooper_harper_for(l)
                .and_then(|c| serde_json::to_value(c).ok())
        })
        .collect();
    SweepWire {
        schema_version: SCHEMA_VERSION,
        fq_version: env!("CARGO_PKG_VERSION"),
        request: &s.meta,
        conventions: serde_json::json!({
            "units": "SI: m, kg, s, N, Pa; angles rad, rates rad/s, unless a field name says otherwise",
            "mode_content_order": crate::modes::CONTENT,
            "eigenvalues": "[re, im] in 1/s; a complex pair is reported once, with im > 0",
            "grid_order": "points are row-major: index = i_alt * n_speed + i_speed",
        }),
        requirements,
        cooper_harper,
        summary: serde_json::json!({
            "n_points": s.points.len(),
            "n_trimmed": s.n_trimmed(),
            "status_counts": status,
            "overall_level_counts": levels,
            "worst_level": s.worst_level(),
            "tracking": {"seeds": s.tracking_seeds, "renamed": s.tracking_renamed},
        }),
        points,
    }
}

/// The shard file of a partial sweep (`shard.json`), read back by `fq sweep merge`.
pub fn shard_json(r: &RawSweep) -> String {
    serde_json::to_string(r).unwrap_or_else(|e| {
        serde_json::json!({"schema_version": super::SHARD_SCHEMA_VERSION, "error": e.to_string()})
            .to_string()
    })
}

fn map_grid(s: &Sweep) -> MapGrid {
    MapGrid {
        alt_m: s.meta.grid.altitude.values_si.clone(),
        speed: s.meta.grid.speed.values.clone(),
        speed_label: s.meta.grid.speed_label(),
    }
}

fn untrimmed(p: &Point) -> Option<Cell> {
    if p.assessment.is_some() {
        None
    } else {
        let reason = p.raw.reason.clone().unwrap_or_else(|| p.raw.status.clone());
        Some(Cell::Untrimmed {
            // the legend says "not trimmed: …" unless the reason says otherwise
            reason: if p.raw.status == "analysis_failed" {
                format!("{}{reason}", super::maps::TRIMMED_NOT_ANALYSED)
            } else {
                reason
            },
        })
    }
}

/// The non-classical regime shown on a mode's map, if the point has one.
fn regime(p: &Point, mode: &str) -> Option<String> {
    let alt: &[&str] = match mode {
        "short_period" => &["short_period_real"],
        "phugoid" => &["phugoid_real"],
        "roll" | "spiral" => &["roll_spiral"],
        _ => &[],
    };
    if p.mode(mode).is_some() {
        return None;
    }
    alt.iter()
        .find(|a| p.mode(a).is_some())
        .map(|a| a.to_string())
}

fn cells(s: &Sweep, f: impl Fn(&Point) -> Cell) -> Vec<Cell> {
    s.points
        .iter()
        .map(|p| untrimmed(p).unwrap_or_else(|| f(p)))
        .collect()
}

/// Level boundaries of a quantity from the requirements that apply.
fn boundaries(criteria: &CriteriaSet, s: &Sweep, mode: &str, quantity: &str) -> Vec<Boundary> {
    let Ok((class, category, phase)) = super::class_selection(&s.meta.classification) else {
        return Vec::new();
    };
    criteria
        .level_bounds(class, category, phase, mode, quantity)
        .into_iter()
        .map(|(value, level, w, paragraph)| Boundary {
            value,
            label: format!("Level {level} {w} {value} ({paragraph})"),
        })
        .collect()
}

/// One map: file name, title, caption and the SVG.
pub struct MapFile {
    /// File name.
    pub file: String,
    /// Title.
    pub title: String,
    /// What it shows and how to read it.
    pub caption: String,
    /// The SVG.
    pub svg: String,
}

/// One map still to be drawn.
type MapJob<'a> = Box<dyn Fn() -> MapFile + Send + Sync + 'a>;

/// Every map of a sweep (drawn in parallel on the caller's rayon pool, listed in a
/// fixed order).
pub fn maps(s: &Sweep, criteria: &CriteriaSet) -> Vec<MapFile> {
    use rayon::prelude::*;
    let g = &map_grid(s);
    let mut jobs: Vec<MapJob> = Vec::new();
    let level_cell = |level: Option<u8>, regime: Option<String>| Cell::Trimmed { level, regime };
    let augmented = s.meta.sas.as_ref().map(|a| a.gains_file.as_str());
    jobs.push(Box::new(move || {
        let overall = cells(s, |p| level_cell(p.overall_level(), None));
        let title = match augmented {
            Some(_) => format!(
                "{}: overall Level, augmented (worst requirement)",
                s.meta.model_name
            ),
            None => format!("{}: overall Level (worst requirement)", s.meta.model_name),
        };
        MapFile {
            file: "level_overall.svg".into(),
            svg: maps::level_map_svg(g, &title, &overall),
            title,
            caption: match augmented {
                Some(f) => format!("The augmented aircraft (the loops of {f} closed at every point, the same gains everywhere): the worst MIL-F-8785C Level over every graded requirement; points that do not trim, or whose augmented modes cannot be named, are shown by reason and never given a Level. The per-mode maps below are the augmented aircraft's too."),
                None => "The worst MIL-F-8785C Level over every graded requirement at each trimmed point; points that do not trim are shown by reason and never given a Level.".into(),
            },
        }
    }));
    if augmented.is_some() {
        jobs.push(Box::new(move || {
            let bare = cells(s, |p| level_cell(p.bare_overall_level, None));
            let title = format!(
                "{}: overall Level, bare aircraft (worst requirement)",
                s.meta.model_name
            );
            MapFile {
                file: "level_overall_bare.svg".into(),
                svg: maps::level_map_svg(g, &title, &bare),
                title,
                caption: "The same points without the augmentation, for comparison with the augmented map above.".into(),
            }
        }));
    }
    for (mode, label) in [
        ("short_period", "short period"),
        ("phugoid", "phugoid"),
        ("dutch_roll", "Dutch roll"),
        ("roll", "roll mode"),
        ("spiral", "spiral"),
    ] {
        jobs.push(Box::new(move || {
            let c = cells(s, |p| {
                let rg = regime(p, mode);
                let lvl = match &rg {
                    Some(r) if r == "roll_spiral" => p.mode_level("roll_spiral"),
                    _ => p.mode_level(mode),
                };
                level_cell(lvl, rg)
            });
            let title = format!("{}: {label} Level", s.meta.model_name);
            MapFile {
                file: format!("level_{mode}.svg"),
                svg: maps::level_map_svg(g, &title, &c),
                title,
                caption: format!("Worst Level of the {label} requirements, with modes tracked from point to point; where the classical {label} does not exist its non-classical replacement is named."),
            }
        }));
    }
    jobs.push(Box::new(move || {
        let cap_level = |p: &Point| {
            p.assessment.as_ref().and_then(|a| {
                a.entries
                    .iter()
                    .filter(|e| e.quantity == "cap")
                    .filter_map(|e| e.level)
                    .max()
            })
        };
        let c = cells(s, |p| level_cell(cap_level(p), None));
        let title = format!("{}: CAP Level", s.meta.model_name);
        MapFile {
            file: "level_cap.svg".into(),
            svg: maps::level_map_svg(g, &title, &c),
            title,
            caption: "Level of the control anticipation parameter CAP = omega_sp^2/(n/alpha) (MIL-F-8785C 3.2.2.1.1, Figures 1-3).".into(),
        }
    }));

    type Getter = Box<dyn Fn(&Point) -> Option<f64> + Send + Sync>;
    /// file, what, unit label, value, (mode, quantity) of its Level bounds
    type Contour<'a> = (
        &'a str,
        &'a str,
        &'a str,
        Getter,
        Option<(&'a str, &'a str)>,
    );
    let osc = |name: &'static str, f: fn(&crate::modes::Mode) -> f64| -> Getter {
        Box::new(move |p: &Point| p.mode(name).filter(|m| m.is_oscillatory()).map(f))
    };
    let contours: Vec<Contour> = vec![
        (
            "contour_wn_sp.svg",
            "short-period natural frequency",
            "omega_n,sp, rad/s",
            osc("short_period", |m| m.wn_rad_s),
            None,
        ),
        (
            "contour_zeta_sp.svg",
            "short-period damping ratio",
            "zeta_sp",
            osc("short_period", |m| m.zeta),
            Some(("short_period", "zeta")),
        ),
        (
            "contour_cap.svg",
            "control anticipation parameter",
            "CAP, 1/(g s^2)",
            Box::new(|p: &Point| p.raw.modes.as_ref().and_then(|m| m.cap)),
            Some(("short_period", "cap")),
        ),
        (
            "contour_zeta_ph.svg",
            "phugoid damping ratio",
            "zeta_ph",
            osc("phugoid", |m| m.zeta),
            Some(("phugoid", "zeta")),
        ),
        (
            "contour_zeta_d.svg",
            "Dutch-roll damping ratio",
            "zeta_d",
            osc("dutch_roll", |m| m.zeta),
            Some(("dutch_roll", "zeta")),
        ),
        (
            "contour_zeta_wn_d.svg",
            "Dutch-roll zeta times omega_n",
            "zeta_d omega_n,d, rad/s",
            osc("dutch_roll", |m| m.zeta * m.wn_rad_s),
            Some(("dutch_roll", "zeta_omega_n")),
        ),
        (
            "contour_t_r.svg",
            "roll-mode time constant",
            "T_R, s",
            Box::new(|p: &Point| {
                p.mode("roll")
                    .filter(|m| m.eigenvalue[0] < 0.0)
                    .map(|m| -1.0 / m.eigenvalue[0])
            }),
            Some(("roll", "tau")),
        ),
        (
            "contour_t2_s.svg",
            "spiral time to double amplitude",
            "T2,s, s",
            Box::new(|p: &Point| p.mode("spiral").and_then(|m| m.t_double_s)),
            Some(("spiral", "t_double")),
        ),
    ];
    for (file, what, unit, get, q) in contours {
        jobs.push(Box::new(move || {
            let values: Vec<Option<f64>> = s
                .points
                .iter()
                .map(|p| {
                    if p.assessment.is_some() {
                        get(p).filter(|v| v.is_finite())
                    } else {
                        None
                    }
                })
                .collect();
            let c = cells(s, |_| level_cell(None, None));
            let b = q
                .map(|(m, qn)| boundaries(criteria, s, m, qn))
                .unwrap_or_default();
            let title = format!("{}: {what}", s.meta.model_name);
            let mut caption = format!(
                "{what} ({unit}) at each trimmed point; blank where the mode does not exist or the value is not defined"
            );
            if q.is_none() {
                caption.push_str(
                    "; its Level bounds depend on n/alpha, so they are drawn on the CAP map instead",
                );
            } else {
                caption.push_str("; the Level boundaries of the requirements that apply are drawn and labelled (unadjusted bounds)");
            }
            if file == "contour_t2_s.svg" {
                caption.push_str("; a convergent spiral has no time to double and is left blank");
            }
            caption.push('.');
            MapFile {
                file: file.into(),
                svg: maps::contour_map_svg(g, &title, unit, &values, &c, &b),
                title,
                caption,
            }
        }));
    }
    jobs.par_iter().map(|job| job()).collect()
}

/// The meta table of the page.
fn meta_rows(s: &Sweep) -> Vec<(String, String)> {
    let m = &s.meta;
    let g = &m.grid;
    let c = &m.classification;
    let mut rows = vec![
        (
            "model".into(),
            format!("{} ({})", m.model_name, m.model_path),
        ),
        ("mass".into(), format!("{:.1} kg", m.mass_kg)),
        (
            "CG (structural x, y, z)".into(),
            format!("{:.4} m, {:.4} m, {:.4} m", m.cg_m[0], m.cg_m[1], m.cg_m[2]),
        ),
        (
            "altitudes".into(),
            format!(
                "{} ({} values, {:.0} m to {:.0} m)",
                g.altitude.text,
                g.altitude.values.len(),
                g.altitude.values_si.first().copied().unwrap_or(f64::NAN),
                g.altitude.values_si.last().copied().unwrap_or(f64::NAN)
            ),
        ),
        (
            "speeds".into(),
            format!(
                "{} ({} values, {})",
                g.speed.text,
                g.speed.values.len(),
                g.speed_label()
            ),
        ),
        ("trim".into(), m.trim_type.clone()),
        (
            "class and category".into(),
            format!(
                "Class {}{}, Category {}{}{}",
                c.class,
                if c.class_inferred {
                    format!(" (inferred: {})", c.class_reason)
                } else {
                    String::new()
                },
                c.category,
                c.flight_phase
                    .as_deref()
                    .map(|p| format!(", Flight Phase {p}"))
                    .unwrap_or_default(),
                if c.category_inferred {
                    " (assumed)"
                } else {
                    ""
                }
            ),
        ),
        (
            "criteria".into(),
            m.criteria_file
                .clone()
                .unwrap_or_else(|| "MIL-F-8785C (built in)".into()),
        ),
        (
            "points".into(),
            format!("{} of {} trimmed and graded", s.n_trimmed(), s.points.len()),
        ),
        (
            "worst Level".into(),
            s.worst_level()
                .map(|l| {
                    if l == 4 {
                        "worse than Level 3".to_string()
                    } else {
                        format!("Level {l}")
                    }
                })
                .unwrap_or_else(|| "none graded".into()),
        ),
        ("fq".into(), env!("CARGO_PKG_VERSION").into()),
    ];
    if let Some(a) = &m.sas {
        rows.insert(
            rows.len() - 1,
            (
                "stability augmentation".into(),
                format!(
                    "{}: {} (lags: actuator {} s, sensor {} s, washout {} s); the maps are the augmented aircraft's",
                    a.gains_file,
                    a.gains
                        .iter()
                        .map(|g| format!("{} {:+.5} {}", g.kind, g.gain, g.kind.gain_unit()))
                        .collect::<Vec<_>>()
                        .join(", "),
                    a.lags.actuator_s,
                    a.lags.sensor_s,
                    a.lags.washout_s
                ),
            ),
        );
    }
    rows
}

/// `index.html`: every map inline, with the model, the options and the command.
pub fn index_html(s: &Sweep, maps: &[MapFile]) -> String {
    let sections: Vec<HtmlSection> = maps
        .iter()
        .map(|m| HtmlSection {
            title: m.title.clone(),
            svg: m.svg.clone(),
            caption: format!("{} ({})", m.caption, m.file),
        })
        .collect();
    let mut status = BTreeMap::new();
    for p in &s.points {
        if p.assessment.is_none() {
            let key = format!(
                "{}: {}",
                p.raw.status,
                p.raw.reason.clone().unwrap_or_default()
            );
            *status.entry(key).or_insert(0usize) += 1;
        }
    }
    let mut notes = vec![format!(
        "Modes tracked from point to point by eigenvector similarity (MAC) and eigenvalue continuity from {} seed point(s); {} mode name(s) changed by tracking.",
        s.tracking_seeds.len(),
        s.tracking_renamed
    )];
    for (k, n) in status {
        let mut line = String::new();
        let _ = write!(line, "{n} point(s) not graded: {k}");
        notes.push(line);
    }
    notes.push(
        "Data: points.csv (one row per point) and sweep.json (schema fq-sweep/1, full precision)."
            .into(),
    );
    html::page(
        &format!("fq sweep: {}", s.meta.model_name),
        &meta_rows(s),
        &s.meta.command,
        &sections,
        &notes,
    )
}

/// All files of a finished sweep: (name, bytes).
pub fn files(s: &Sweep, criteria: &CriteriaSet) -> Vec<(String, Vec<u8>)> {
    files_with(s, criteria, None)
}

/// The probability of Level 1 at every point of a sweep, from an uncertainty study run at
/// each trimmed point (`fq sweep --uncertainty`).
#[derive(Debug, Clone)]
pub struct SweepUncertainty {
    /// The uncertainty file.
    pub file: String,
    /// Samples per point.
    pub samples: usize,
    /// Seed.
    pub seed: u64,
    /// Per point (None where the nominal point did not trim): the summary.
    pub points: Vec<Option<crate::uncertainty::output::Summary>>,
}

fn uncertainty_csv(s: &Sweep, u: &SweepUncertainty) -> String {
    let ids: Vec<String> = u
        .points
        .iter()
        .flatten()
        .next()
        .map(|x| x.requirements.iter().map(|r| r.id.clone()).collect())
        .unwrap_or_default();
    let mut out = String::from("index,alt_m,tas_m_s,mach,samples,graded");
    for id in &ids {
        let _ = write!(out, ",{id}_p1,{id}_p1_low,{id}_p1_high");
    }
    out.push('\n');
    for (p, x) in s.points.iter().zip(&u.points) {
        let _ = write!(
            out,
            "{},{},{},{}",
            p.raw.index, p.raw.altitude_m, p.raw.tas_m_s, p.raw.mach
        );
        match x {
            Some(x) => {
                let _ = write!(out, ",{},{}", x.samples, x.graded);
                for id in &ids {
                    match x.requirements.iter().find(|r| &r.id == id) {
                        Some(r) => {
                            let q = r.p_level[0];
                            let _ = write!(out, ",{},{},{}", num(Some(q.p)), q.low, q.high);
                        }
                        None => out.push_str(",,,"),
                    }
                }
            }
            None => {
                out.push_str(",,");
                for _ in &ids {
                    out.push_str(",,,");
                }
            }
        }
        out.push('\n');
    }
    out
}

/// As [`files`], with the P(Level 1) map and table when `u` is given.
pub fn files_with(
    s: &Sweep,
    criteria: &CriteriaSet,
    u: Option<&SweepUncertainty>,
) -> Vec<(String, Vec<u8>)> {
    files_with_parts(s, criteria, u)
        .into_iter()
        .map(|(name, parts)| (name, parts.concat()))
        .collect()
}

/// As [`files_with`], each file in pieces to be written one after the other (for
/// [`write_dir_atomic_parts`]); made in parallel on the caller's rayon pool.
pub fn files_with_parts(
    s: &Sweep,
    criteria: &CriteriaSet,
    u: Option<&SweepUncertainty>,
) -> Vec<(String, Vec<Vec<u8>>)> {
    let ((mut maps, csv), json) = rayon::join(
        || rayon::join(|| maps(s, criteria), || points_csv_parts(s, criteria)),
        || sweep_json_parts(s, criteria),
    );
    let mut extra = Vec::new();
    if let Some(u) = u {
        let g = map_grid(s);
        let values: Vec<Option<f64>> = u
            .points
            .iter()
            .map(|x| {
                x.as_ref()
                    .and_then(|x| x.requirements.first())
                    .map(|r| r.p_level[0].p)
            })
            .collect();
        let c = cells(s, |_| Cell::Trimmed {
            level: None,
            regime: None,
        });
        let b = [
            Boundary {
                value: 0.5,
                label: "P(Level 1) = 0.5".into(),
            },
            Boundary {
                value: 0.95,
                label: "P(Level 1) = 0.95".into(),
            },
        ];
        let title = format!("{}: probability of Level 1 (overall)", s.meta.model_name);
        maps.insert(
            1.min(maps.len()),
            MapFile {
                file: "p_level1_overall.svg".into(),
                svg: maps::contour_map_svg(&g, &title, "P(Level 1)", &values, &c, &b),
                title,
                caption: format!(
                    "The probability that every requirement is at Level 1, from {} samples per trimmed point of the inputs in {} (seed {}); per-requirement probabilities with 95 % Wilson intervals in uncertainty.csv.",
                    u.samples, u.file, u.seed
                ),
            },
        );
        extra.push((
            "uncertainty.csv".to_string(),
            vec![uncertainty_csv(s, u).into_bytes()],
        ));
    }
    let mut f = vec![
        (
            "points.csv".to_string(),
            csv.into_iter().map(String::into_bytes).collect(),
        ),
        ("sweep.json".to_string(), json),
        (
            "index.html".to_string(),
            vec![index_html(s, &maps).into_bytes()],
        ),
    ];
    for m in maps {
        f.push((m.file, vec![m.svg.into_bytes()]));
    }
    f.extend(extra);
    f
}

/// Names a directory must contain (one of) for fq to replace it.
const FQ_MARKERS: [&str; 6] = [
    "sweep.json",
    "sas.json",
    "shard.json",
    "report.json",
    "index.html",
    "fq-export.txt",
];

fn unique(dir: &Path, stem: &str, what: &str) -> PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    let k = COUNTER.fetch_add(1, Ordering::Relaxed);
    dir.join(format!(
        ".{stem}.fq-{what}-{}-{nanos}-{k}",
        std::process::id()
    ))
}

/// Write a whole directory: every file into a fresh temporary directory beside the
/// target, then renamed into place, so that a reader sees the old set or the new one,
/// never a mix, and files of an earlier run are gone. An existing target is replaced
/// only if it is empty or an fq output (it holds one of `sweep.json`, `sas.json`, `shard.json`, `fq-export.txt`,
/// `report.json`, `index.html`). On failure the old directory is left as it was and
/// no temporary files remain.
pub fn write_dir_atomic(target: &Path, files: &[(String, Vec<u8>)]) -> crate::Result<()> {
    let files: Vec<(&str, Vec<&[u8]>)> = files
        .iter()
        .map(|(name, bytes)| (name.as_str(), vec![bytes.as_slice()]))
        .collect();
    write_pieces_atomic(target, &files)
}

/// As [`write_dir_atomic`], each file given in pieces written one after the other;
/// the files are written in parallel (on the caller's rayon pool).
pub fn write_dir_atomic_parts(
    target: &Path,
    files: &[(String, Vec<Vec<u8>>)],
) -> crate::Result<()> {
    let files: Vec<(&str, Vec<&[u8]>)> = files
        .iter()
        .map(|(name, parts)| (name.as_str(), parts.iter().map(Vec::as_slice).collect()))
        .collect();
    write_pieces_atomic(target, &files)
}

fn write_pieces_atomic(target: &Path, files: &[(&str, Vec<&[u8]>)]) -> crate::Result<()> {
    use rayon::prelude::*;
    use std::io::Write as _;
    let parent = target
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let stem = target
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_else(|| "out".into());
    std::fs::create_dir_all(parent).map_err(|e| crate::Error::io(parent, e))?;
    // One look at the target, from one handle: another run may move it aside at
    // any moment (between an `exists()` and an `is_dir()` it did, in CI), so a
    // target that vanishes while we look is treated as absent, and the listing that
    // decides "empty or an fq output" comes from the one opened directory.
    match std::fs::read_dir(target) {
        Ok(entries) => {
            let names: Vec<String> = entries
                .flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect();
            if !names.is_empty() && !names.iter().any(|n| FQ_MARKERS.contains(&n.as_str())) {
                return Err(crate::Error::Invalid(format!(
                    "--out {}: the directory exists and is not an fq output; remove it or choose another",
                    target.display()
                )));
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(_) if std::fs::symlink_metadata(target).is_ok_and(|m| !m.is_dir()) => {
            return Err(crate::Error::Invalid(format!(
                "--out {}: exists and is not a directory",
                target.display()
            )));
        }
        Err(_) if !target.exists() => {}
        Err(e) => return Err(crate::Error::io(target, e)),
    }
    let tmp = unique(parent, &stem, "new");
    let result = (|| -> crate::Result<()> {
        std::fs::create_dir(&tmp).map_err(|e| crate::Error::io(&tmp, e))?;
        for (name, _) in files {
            let p = tmp.join(name);
            if let Some(d) = p.parent() {
                std::fs::create_dir_all(d).map_err(|e| crate::Error::io(d, e))?;
            }
        }
        files
            .par_iter()
            .try_for_each(|(name, pieces)| -> crate::Result<()> {
                let p = tmp.join(name);
                let mut f = std::fs::File::create(&p).map_err(|e| crate::Error::io(&p, e))?;
                for b in pieces {
                    f.write_all(b).map_err(|e| crate::Error::io(&p, e))?;
                }
                Ok(())
            })?;
        // Move the old set aside, the new one in; retry if another run got in between.
        for _ in 0..50 {
            let old = unique(parent, &stem, "old");
            let moved_old = match std::fs::rename(target, &old) {
                Ok(()) => true,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => false,
                Err(e) => return Err(crate::Error::io(target, e)),
            };
            match std::fs::rename(&tmp, target) {
                Ok(()) => {
                    if moved_old {
                        let _ = std::fs::remove_dir_all(&old);
                    }
                    return Ok(());
                }
                Err(_) if target.exists() => {
                    // Another writer put its set in place after we moved ours aside.
                    if moved_old {
                        let _ = std::fs::remove_dir_all(&old);
                    }
                    continue;
                }
                Err(e) => {
                    if moved_old {
                        let _ = std::fs::rename(&old, target);
                    }
                    return Err(crate::Error::io(target, e));
                }
            }
        }
        Err(crate::Error::Invalid(format!(
            "--out {}: other runs kept replacing the directory; try again",
            target.display()
        )))
    })();
    if result.is_err() {
        let _ = std::fs::remove_dir_all(&tmp);
    }
    result
}
