//! The results of an uncertainty study: probabilities of each Level with Wilson
//! intervals, the ranked drivers of each requirement, and the files (JSON, SVG
//! histograms and scatter, `index.html`).

use super::stats::{self, wilson};
use super::{QUANTITIES, SCHEMA_VERSION, Study};
use crate::criteria::CriteriaSet;
use plotters::prelude::*;
use serde::Serialize;

/// Confidence of the reported intervals.
pub const CONFIDENCE: f64 = 0.95;

/// A probability with its Wilson interval.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Probability {
    /// Samples in the class.
    pub count: usize,
    /// count / samples.
    pub p: f64,
    /// Wilson interval, low.
    pub low: f64,
    /// Wilson interval, high.
    pub high: f64,
}

fn prob(k: usize, n: usize) -> Probability {
    let (low, high) = wilson(k, n, CONFIDENCE);
    Probability {
        count: k,
        p: if n > 0 { k as f64 / n as f64 } else { f64::NAN },
        low,
        high,
    }
}

/// One input's influence on one requirement's value.
#[derive(Debug, Clone, Serialize)]
pub struct Driver {
    /// Input name.
    pub input: String,
    /// Spearman rank correlation of the input with the value.
    pub spearman: Option<f64>,
    /// First-order Sobol index (binning estimator).
    pub sobol_first_order: Option<f64>,
}

/// The probabilities and drivers of one requirement (or of the overall Level).
#[derive(Debug, Clone, Serialize)]
pub struct RequirementResult {
    /// Requirement id, or `overall`.
    pub id: String,
    /// Mode.
    pub mode: String,
    /// Level at the nominal point.
    pub nominal_level: Option<u8>,
    /// P(Level 1), P(Level 2), P(Level 3), P(worse than Level 3), over all samples.
    pub p_level: [Probability; 4],
    /// Samples that trimmed but where this requirement has no Level.
    pub not_evaluated: usize,
    /// Samples with no result at all (did not trim, or failed).
    pub failed: usize,
    /// Inputs ranked by |Sobol index| (then |Spearman|), largest first.
    pub drivers: Vec<Driver>,
}

/// The summary of a study.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Samples.
    pub samples: usize,
    /// Samples that trimmed and were graded.
    pub graded: usize,
    /// Samples without a result, by reason.
    pub failures: std::collections::BTreeMap<String, usize>,
    /// The overall Level and every requirement.
    pub requirements: Vec<RequirementResult>,
}

fn drivers(study: &Study, values: &[Option<f64>]) -> Vec<Driver> {
    let mut out: Vec<Driver> = study
        .spec
        .inputs
        .iter()
        .enumerate()
        .map(|(k, inp)| {
            let (x, y): (Vec<f64>, Vec<f64>) = study
                .samples
                .iter()
                .zip(values)
                .filter_map(|(s, v)| v.map(|v| (s.inputs[k], v)))
                .unzip();
            Driver {
                input: inp.name.clone(),
                spearman: stats::spearman(&x, &y),
                sobol_first_order: stats::sobol_first_order(&x, &y),
            }
        })
        .collect();
    out.sort_by(|a, b| {
        let key = |d: &Driver| {
            (
                d.sobol_first_order.unwrap_or(0.0),
                d.spearman.map(f64::abs).unwrap_or(0.0),
            )
        };
        let (ka, kb) = (key(a), key(b));
        kb.0.total_cmp(&ka.0).then(kb.1.total_cmp(&ka.1))
    });
    out
}

/// Summarise a study.
pub fn summary(study: &Study) -> Summary {
    let n = study.samples.len();
    let graded = study
        .samples
        .iter()
        .filter(|s| s.status == "converged")
        .count();
    let mut failures = std::collections::BTreeMap::new();
    for s in study.samples.iter().filter(|s| s.status != "converged") {
        *failures.entry(s.status.clone()).or_insert(0) += 1;
    }
    let tally = |levels: Vec<Option<u8>>, values: Vec<Option<f64>>, id: &str, mode: &str, nom| {
        let mut c = [0usize; 4];
        let mut not_eval = 0;
        for (s, l) in study.samples.iter().zip(&levels) {
            if s.status != "converged" {
                continue;
            }
            match l {
                Some(l) => c[(*l as usize).clamp(1, 4) - 1] += 1,
                None => not_eval += 1,
            }
        }
        RequirementResult {
            id: id.to_string(),
            mode: mode.to_string(),
            nominal_level: nom,
            p_level: [prob(c[0], n), prob(c[1], n), prob(c[2], n), prob(c[3], n)],
            not_evaluated: not_eval,
            failed: n - graded,
            drivers: drivers(study, &values),
        }
    };
    let mut reqs = Vec::new();
    // overall: the driver analysis uses the overall Level as the response
    reqs.push(tally(
        study.samples.iter().map(|s| s.overall_level).collect(),
        study
            .samples
            .iter()
            .map(|s| s.overall_level.map(f64::from))
            .collect(),
        "overall",
        "all",
        study.nominal.assessment.overall_level,
    ));
    for (k, id) in study.requirement_ids.iter().enumerate() {
        let e = study
            .nominal
            .assessment
            .entries
            .iter()
            .find(|e| &e.id == id);
        reqs.push(tally(
            study.samples.iter().map(|s| s.levels[k]).collect(),
            study.samples.iter().map(|s| s.values[k]).collect(),
            id,
            e.map(|e| e.mode.as_str()).unwrap_or(""),
            e.and_then(|e| e.level),
        ));
    }
    Summary {
        samples: n,
        graded,
        failures,
        requirements: reqs,
    }
}

fn pct(p: &Probability) -> String {
    format!(
        "{:5.1} % [{:.1}, {:.1}]",
        100.0 * p.p,
        100.0 * p.low,
        100.0 * p.high
    )
}

/// The text table: P(Level) per requirement with the 95 % Wilson interval, and the
/// leading driver.
pub fn text(study: &Study, s: &Summary) -> String {
    let mut out = format!(
        "Uncertainty: {} samples ({} sampling, seed {}), {} graded{}\n  inputs: {}\n\n",
        s.samples,
        match study.spec.sampling {
            super::Sampling::Random => "random",
            super::Sampling::LatinHypercube => "Latin-hypercube",
        },
        study.seed,
        s.graded,
        if s.failures.is_empty() {
            String::new()
        } else {
            format!(
                "; no Level: {}",
                s.failures
                    .iter()
                    .map(|(k, v)| format!("{v} {k}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        },
        study
            .spec
            .inputs
            .iter()
            .map(|i| i.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    out.push_str(&format!(
        "  {:<26} {:>7}  {:<24} {:<24} {:<24} {:<24} {:>8}  {}\n",
        "Requirement",
        "nominal",
        "P(Level 1) [95 % CI]",
        "P(Level 2)",
        "P(Level 3)",
        "P(worse)",
        "no Level",
        "leading driver (Sobol S1, Spearman)"
    ));
    for r in &s.requirements {
        let lead = r
            .drivers
            .first()
            .filter(|d| d.sobol_first_order.is_some() || d.spearman.is_some())
            .map(|d| {
                format!(
                    "{} ({}, {})",
                    d.input,
                    d.sobol_first_order
                        .map(|v| format!("{v:.2}"))
                        .unwrap_or_else(|| "-".into()),
                    d.spearman
                        .map(|v| format!("{v:+.2}"))
                        .unwrap_or_else(|| "-".into())
                )
            })
            .unwrap_or_else(|| "- (no spread in its value)".into());
        let none = r.not_evaluated + r.failed;
        out.push_str(&format!(
            "  {:<26} {:>7}  {:<24} {:<24} {:<24} {:<24} {:>6.1} %  {}\n",
            r.id,
            r.nominal_level.map(|l| l.to_string()).unwrap_or("-".into()),
            pct(&r.p_level[0]),
            pct(&r.p_level[1]),
            pct(&r.p_level[2]),
            pct(&r.p_level[3]),
            100.0 * none as f64 / s.samples.max(1) as f64,
            lead
        ));
    }
    out
}

/// The JSON (schema `fq-uncertainty/1`): the specification, the nominal Levels, the
/// summary and, with `with_samples`, every sample.
pub fn json(study: &Study, s: &Summary, with_samples: bool) -> String {
    #[derive(Serialize)]
    struct Wire<'a> {
        schema_version: &'static str,
        fq_version: &'static str,
        confidence: f64,
        seed: u64,
        specification: &'a super::UncertaintySpec,
        requirement_ids: &'a [String],
        quantity_names: Vec<&'static str>,
        nominal_overall_level: Option<u8>,
        summary: &'a Summary,
        samples: Option<&'a [super::Sample]>,
    }
    let w = Wire {
        schema_version: SCHEMA_VERSION,
        fq_version: env!("CARGO_PKG_VERSION"),
        confidence: CONFIDENCE,
        seed: study.seed,
        specification: &study.spec,
        requirement_ids: &study.requirement_ids,
        quantity_names: QUANTITIES.iter().map(|q| q.0).collect(),
        nominal_overall_level: study.nominal.assessment.overall_level,
        summary: s,
        samples: with_samples.then_some(study.samples.as_slice()),
    };
    serde_json::to_string_pretty(&w).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

const LEVEL_COLORS: [RGBColor; 4] = [
    RGBColor(60, 160, 60),
    RGBColor(230, 180, 40),
    RGBColor(220, 100, 80),
    RGBColor(140, 30, 30),
];

fn de<E: std::fmt::Display>(e: E) -> String {
    format!("drawing failed: {e}")
}

/// Level boundaries of a quantity from the criteria that apply at the nominal point.
fn bounds(study: &Study, criteria: &CriteriaSet, mode: &str, quantity: &str) -> Vec<(f64, String)> {
    let Ok((class, category, phase)) = crate::sweep::class_selection(&study.nominal.classification)
    else {
        return Vec::new();
    };
    criteria
        .level_bounds(class, category, phase, mode, quantity)
        .into_iter()
        .map(|(v, level, w, _)| (v, format!("L{level} {w}")))
        .collect()
}

/// A histogram of one quantity over the graded samples, with its Level boundaries.
pub fn histogram_svg(study: &Study, criteria: &CriteriaSet, q: usize) -> Result<String, String> {
    let (_, label, mode, quantity) = QUANTITIES[q];
    let v: Vec<f64> = study
        .samples
        .iter()
        .filter_map(|s| s.quantities[q])
        .filter(|x| x.is_finite())
        .collect();
    if v.len() < 2 {
        return Err(format!("{label}: fewer than two samples have it"));
    }
    let lo = v.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let b = bounds(study, criteria, mode, quantity);
    let span = (hi - lo).max(1e-9 * hi.abs().max(1.0));
    let (x0, x1) = (lo - 0.05 * span, hi + 0.05 * span);
    let nb = ((v.len() as f64).sqrt().ceil() as usize).clamp(5, 60);
    let w = (x1 - x0) / nb as f64;
    let mut counts = vec![0usize; nb];
    for x in &v {
        counts[(((x - x0) / w) as usize).min(nb - 1)] += 1;
    }
    let ymax = *counts.iter().max().unwrap_or(&1) as f64 * 1.1;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (640, 400)).into_drawing_area();
        root.fill(&WHITE).map_err(de)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{label}: {} samples", v.len()), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, 0.0..ymax)
            .map_err(de)?;
        chart
            .configure_mesh()
            .x_desc(label)
            .y_desc("samples")
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(de)?;
        chart
            .draw_series(counts.iter().enumerate().map(|(i, &c)| {
                let a = x0 + i as f64 * w;
                Rectangle::new(
                    [(a, 0.0), (a + w, c as f64)],
                    RGBColor(90, 120, 190).filled(),
                )
            }))
            .map_err(de)?;
        for (x, name) in b.iter().filter(|(x, _)| *x >= x0 && *x <= x1) {
            chart
                .draw_series(LineSeries::new(
                    [(*x, 0.0), (*x, ymax)],
                    RGBColor(200, 30, 30).stroke_width(2),
                ))
                .map_err(de)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("{name} {x}"),
                    (*x, ymax * 0.95),
                    ("sans-serif", 12).into_font().color(&RGBColor(160, 0, 0)),
                )))
                .map_err(de)?;
        }
        let nom = super::quantities(&study.nominal.modes)[q];
        if let Some(x) = nom.filter(|x| *x >= x0 && *x <= x1) {
            chart
                .draw_series(LineSeries::new(
                    [(x, 0.0), (x, ymax)],
                    BLACK.stroke_width(1),
                ))
                .map_err(de)?
                .label("nominal")
                .legend(|(a, y)| PathElement::new([(a, y), (a + 16, y)], BLACK));
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(de)?;
        }
        root.present().map_err(de)?;
    }
    Ok(svg)
}

/// Scatter of the two leading drivers of a requirement, coloured by its Level.
pub fn scatter_svg(study: &Study, s: &Summary, id: &str) -> Result<String, String> {
    let r = s
        .requirements
        .iter()
        .find(|r| r.id == id)
        .ok_or_else(|| format!("no requirement {id}"))?;
    if study.spec.inputs.len() < 2 || r.drivers.len() < 2 {
        return Err("needs two uncertain inputs".into());
    }
    let col = |name: &str| study.spec.inputs.iter().position(|i| i.name == name);
    let (a, b) = (
        col(&r.drivers[0].input).ok_or("driver not found")?,
        col(&r.drivers[1].input).ok_or("driver not found")?,
    );
    let k = study.requirement_ids.iter().position(|x| x == id);
    let pts: Vec<(f64, f64, Option<u8>)> = study
        .samples
        .iter()
        .map(|sm| {
            let l = match k {
                Some(k) => sm.levels[k],
                None => sm.overall_level,
            };
            (sm.inputs[a], sm.inputs[b], l)
        })
        .collect();
    let rng = |f: fn(&(f64, f64, Option<u8>)) -> f64| {
        let lo = pts.iter().map(f).fold(f64::INFINITY, f64::min);
        let hi = pts.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
        let m = (hi - lo).max(1e-12) * 0.05;
        (lo - m)..(hi + m)
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (640, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(de)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("{id}: Level against its two leading drivers"),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(rng(|p| p.0), rng(|p| p.1))
            .map_err(de)?;
        chart
            .configure_mesh()
            .x_desc(study.spec.inputs[a].name.as_str())
            .y_desc(study.spec.inputs[b].name.as_str())
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(de)?;
        for (li, c) in LEVEL_COLORS.iter().enumerate() {
            let lv = li as u8 + 1;
            let sel: Vec<(f64, f64)> = pts
                .iter()
                .filter(|p| p.2 == Some(lv))
                .map(|p| (p.0, p.1))
                .collect();
            if sel.is_empty() {
                continue;
            }
            chart
                .draw_series(sel.iter().map(|&(x, y)| Circle::new((x, y), 2, c.filled())))
                .map_err(de)?
                .label(if lv == 4 {
                    "worse than Level 3".to_string()
                } else {
                    format!("Level {lv}")
                })
                .legend(move |(x, y)| Circle::new((x + 6, y), 4, c.filled()));
        }
        let none: Vec<(f64, f64)> = pts
            .iter()
            .filter(|p| p.2.is_none())
            .map(|p| (p.0, p.1))
            .collect();
        if !none.is_empty() {
            chart
                .draw_series(none.iter().map(|&(x, y)| Cross::new((x, y), 3, BLACK)))
                .map_err(de)?
                .label("no Level (not trimmed or not evaluated)")
                .legend(|(x, y)| Cross::new((x + 6, y), 4, BLACK));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(de)?;
        root.present().map_err(de)?;
    }
    Ok(svg)
}

/// Every file of a study's output directory.
pub fn files(
    study: &Study,
    s: &Summary,
    criteria: &CriteriaSet,
    model: &str,
    command: &str,
    with_samples: bool,
) -> Vec<(String, Vec<u8>)> {
    let mut files = vec![(
        "uncertainty.json".to_string(),
        json(study, s, with_samples).into_bytes(),
    )];
    let mut sections = Vec::new();
    let mut notes = Vec::new();
    for (q, (name, label, _, _)) in QUANTITIES.iter().enumerate() {
        match histogram_svg(study, criteria, q) {
            Ok(svg) => {
                sections.push(crate::sweep::html::HtmlSection {
                    title: format!("Histogram: {label}"),
                    svg: svg.clone(),
                    caption: format!("hist_{name}.svg; red lines: the Level boundaries of the requirements on it that apply; black: the nominal value."),
                });
                files.push((format!("hist_{name}.svg"), svg.into_bytes()));
            }
            Err(why) => notes.push(format!("hist_{name}.svg not drawn: {why}")),
        }
    }
    // the scatter for the requirement whose P(Level 1) is lowest but not 0 or 1 (the most
    // uncertain one), else the overall Level
    let pick = s
        .requirements
        .iter()
        .skip(1)
        .filter(|r| r.p_level[0].p > 0.0 && r.p_level[0].p < 1.0)
        .min_by(|a, b| {
            (a.p_level[0].p - 0.5)
                .abs()
                .total_cmp(&(b.p_level[0].p - 0.5).abs())
        })
        .map(|r| r.id.clone())
        .unwrap_or_else(|| "overall".into());
    match scatter_svg(study, s, &pick) {
        Ok(svg) => {
            sections.push(crate::sweep::html::HtmlSection {
                title: format!("{pick}: the two leading drivers"),
                svg: svg.clone(),
                caption: "scatter.svg; each sample coloured by its Level on this requirement (the one whose P(Level 1) is nearest 50 %).".into(),
            });
            files.push(("scatter.svg".to_string(), svg.into_bytes()));
        }
        Err(why) => notes.push(format!("scatter.svg not drawn: {why}")),
    }
    let t = &study.nominal.trim;
    let meta = vec![
        ("model".to_string(), model.to_string()),
        (
            "condition".to_string(),
            format!(
                "{:.0} m, Mach {:.4}, TAS {:.2} m/s",
                t.spec.altitude, t.mach, t.vt
            ),
        ),
        ("uncertainty file".to_string(), study.spec.file.clone()),
        ("samples".to_string(), s.samples.to_string()),
        ("seed".to_string(), study.seed.to_string()),
        (
            "nominal overall Level".to_string(),
            study
                .nominal
                .assessment
                .overall_level
                .map(|l| l.to_string())
                .unwrap_or("-".into()),
        ),
    ];
    notes.push("Data: uncertainty.json (schema fq-uncertainty/1).".into());
    let page = crate::sweep::html::page_with_text(
        "fq assess: flying qualities under uncertainty",
        &meta,
        command,
        Some((
            "Probability of each Level (95 % Wilson intervals)",
            &text(study, s),
        )),
        &sections,
        &notes,
    );
    files.push(("index.html".to_string(), page.into_bytes()));
    files
}
