//! The sweep grid: `START:STOP:STEP<unit>` ranges of altitude and speed.
//!
//! The unit suffix follows the last number and applies to the whole range, with the
//! suffixes the single-point options know (`m`, `ft`, `km`; `m/s`, `kt`, `ft/s`, `km/h`,
//! `M` for Mach, `kcas`, `keas`). STOP is included when it falls on the grid (within
//! 1e-9 of a step). A single value (`--alt 5000m`) is a one-point range.

use crate::units::{self, Dimension, SpeedSpec};
use serde::{Deserialize, Serialize};

/// Largest grid accepted without `--force`.
pub const MAX_POINTS_WITHOUT_FORCE: usize = 1_000_000;

/// How the speeds of the grid are given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedKind {
    /// True airspeed.
    Tas,
    /// Calibrated airspeed.
    Cas,
    /// Equivalent airspeed.
    Eas,
    /// Mach number.
    Mach,
}

/// One axis of the grid, as given and in SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// The range as the user wrote it.
    pub text: String,
    /// The unit suffix as written (`m`, `ft`, `M`, `kcas`, ...).
    pub unit: String,
    /// The values in the user's unit, ascending.
    pub values: Vec<f64>,
    /// The values in SI (m, m/s; Mach for Mach).
    pub values_si: Vec<f64>,
}

/// The altitude × speed grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// Altitudes (rows), geometric, m.
    pub altitude: Axis,
    /// Speeds (columns).
    pub speed: Axis,
    /// How the speeds are specified.
    pub speed_kind: SpeedKind,
}

impl Grid {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.altitude.values.len() * self.speed.values.len()
    }
    /// Whether the grid is empty (never, for a parsed grid).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Row-major index of (altitude i, speed j).
    pub fn index(&self, i_alt: usize, i_speed: usize) -> usize {
        i_alt * self.speed.values.len() + i_speed
    }
    /// The speed specification of column j.
    pub fn speed_spec(&self, j: usize) -> SpeedSpec {
        let v = self.speed.values_si[j];
        match self.speed_kind {
            SpeedKind::Tas => SpeedSpec::Tas(v),
            SpeedKind::Cas => SpeedSpec::Cas(v),
            SpeedKind::Eas => SpeedSpec::Eas(v),
            SpeedKind::Mach => SpeedSpec::Mach(v),
        }
    }
    /// Axis label of the speed for plots, with its unit.
    pub fn speed_label(&self) -> String {
        let kind = match self.speed_kind {
            SpeedKind::Tas => "TAS",
            SpeedKind::Cas => "CAS",
            SpeedKind::Eas => "EAS",
            SpeedKind::Mach => "Mach",
        };
        if self.speed_kind == SpeedKind::Mach {
            kind.to_string()
        } else {
            let u = match self.speed.unit.to_ascii_lowercase().as_str() {
                "kcas" | "keas" | "kt" | "kts" | "ktas" => "kt".to_string(),
                "" => "m/s".to_string(),
                u => u.to_string(),
            };
            format!("{kind}, {u}")
        }
    }
}

/// Split `START:STOP:STEP<unit>` (or one value) into numbers and the unit suffix.
fn split_range(s: &str) -> Result<([f64; 3], String), String> {
    let s = s.trim();
    let parts: Vec<&str> = s.split(':').collect();
    let last = *parts.last().ok_or_else(|| format!("'{s}' is empty"))?;
    let end = last
        .char_indices()
        .find(|&(i, c)| {
            !(c.is_ascii_digit()
                || c == '.'
                || ((c == '-' || c == '+')
                    && (i == 0 || matches!(last.as_bytes()[i - 1], b'e' | b'E')))
                || ((c == 'e' || c == 'E')
                    && last[i + 1..]
                        .starts_with(|d: char| d.is_ascii_digit() || d == '-' || d == '+')
                    && i > 0))
        })
        .map(|(i, _)| i)
        .unwrap_or(last.len());
    let unit = last[end..].trim().to_string();
    let num = |t: &str| -> Result<f64, String> {
        let t = t.trim();
        let v: f64 = t
            .parse()
            .map_err(|_| format!("'{t}' in '{s}' is not a number"))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("'{t}' in '{s}' is not finite"))
        }
    };
    match parts.len() {
        1 => {
            let v = num(&last[..end])?;
            Ok(([v, v, 1.0], unit))
        }
        3 => {
            let a = num(parts[0])?;
            let b = num(parts[1])?;
            let c = num(&last[..end])?;
            Ok(([a, b, c], unit))
        }
        _ => Err(format!(
            "'{s}' is not START:STOP:STEP<unit> (e.g. 0:14000:140m) or one value"
        )),
    }
}

/// The values of a range in its own unit: START, START+STEP, ... up to STOP.
fn values(r: [f64; 3], text: &str) -> Result<Vec<f64>, String> {
    let [a, b, step] = r;
    if step.is_nan() || step <= 0.0 {
        return Err(format!("'{text}': the step must be positive"));
    }
    if b < a {
        return Err(format!(
            "'{text}': STOP {b} is below START {a} (ranges are ascending)"
        ));
    }
    let n = ((b - a) / step + 1e-9).floor();
    if !(n.is_finite() && n < 1e7) {
        return Err(format!("'{text}': more than 10^7 values on one axis"));
    }
    let n = n as usize + 1;
    Ok((0..n).map(|i| a + i as f64 * step).collect())
}

/// Parse an altitude range (`0:14000:140m`, `0:45000:500ft`).
pub fn parse_altitudes(s: &str) -> Result<Axis, String> {
    let (r, unit) = split_range(s)?;
    let vals = values(r, s)?;
    let si = vals
        .iter()
        .map(|v| units::parse_quantity(&format!("{v}{unit}"), Dimension::Length))
        .collect::<Result<Vec<f64>, String>>()?;
    let (lo, hi) = crate::atmosphere::VALID_ALTITUDE_M;
    if let Some(h) = si.iter().find(|h| !(lo..=hi).contains(*h)) {
        return Err(format!(
            "'{s}': altitude {h} m is outside the standard atmosphere fq models ({} km to {} km)",
            lo / 1000.0,
            hi / 1000.0
        ));
    }
    Ok(Axis {
        text: s.to_string(),
        unit,
        values: vals,
        values_si: si,
    })
}

/// Parse a speed range (`100:240:1.4m/s`, `0.3:0.795:0.005M`, `150:320:5kcas`).
pub fn parse_speeds(s: &str) -> Result<(Axis, SpeedKind), String> {
    let (r, unit) = split_range(s)?;
    let vals = values(r, s)?;
    let mut kind = None;
    let mut si = Vec::with_capacity(vals.len());
    for v in &vals {
        let spec = units::parse_speed(&format!("{v}{unit}"))?;
        let (k, x) = match spec {
            SpeedSpec::Tas(x) => (SpeedKind::Tas, x),
            SpeedSpec::Cas(x) => (SpeedKind::Cas, x),
            SpeedSpec::Eas(x) => (SpeedKind::Eas, x),
            SpeedSpec::Mach(x) => (SpeedKind::Mach, x),
        };
        if !(x.is_finite() && x > 0.0) {
            return Err(format!("'{s}': every speed must be positive and finite"));
        }
        if k == SpeedKind::Mach && x > 10.0 || k != SpeedKind::Mach && x > 3500.0 {
            return Err(format!(
                "'{s}': speed {v}{unit} is beyond any flight envelope"
            ));
        }
        kind = Some(k);
        si.push(x);
    }
    let kind = kind.ok_or_else(|| format!("'{s}' has no values"))?;
    Ok((
        Axis {
            text: s.to_string(),
            unit,
            values: vals,
            values_si: si,
        },
        kind,
    ))
}

/// Parse both ranges and check the grid's size.
pub fn parse(alt: &str, speed: &str, force: bool) -> Result<Grid, String> {
    let altitude = parse_altitudes(alt).map_err(|e| format!("--alt {e}"))?;
    let (speed, speed_kind) = parse_speeds(speed).map_err(|e| format!("--speed {e}"))?;
    let g = Grid {
        altitude,
        speed,
        speed_kind,
    };
    if g.len() > MAX_POINTS_WITHOUT_FORCE && !force {
        return Err(format!(
            "the grid has {} points (more than {MAX_POINTS_WITHOUT_FORCE}); give --force to run it anyway",
            g.len()
        ));
    }
    Ok(g)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn includes_stop_on_the_grid() {
        let a = parse_altitudes("0:14000:140m").unwrap();
        assert_eq!(a.values.len(), 101);
        assert_eq!(a.values_si.last().copied(), Some(14000.0));
        // 0.3:0.795:0.005 has 100 values; binary fractions make the last 0.795 ± 1 ulp
        let (s, k) = parse_speeds("0.3:0.795:0.005M").unwrap();
        assert_eq!(k, SpeedKind::Mach);
        assert_eq!(s.values.len(), 100);
        assert!((s.values_si[99] - 0.795).abs() < 1e-12);
        // STOP off the grid is not included
        let a = parse_altitudes("0:1000:300m").unwrap();
        assert_eq!(a.values, vec![0.0, 300.0, 600.0, 900.0]);
    }

    #[test]
    fn units_apply_to_the_whole_range() {
        let a = parse_altitudes("0:45000:500ft").unwrap();
        assert_eq!(a.values.len(), 91);
        assert!((a.values_si[90] - 45000.0 * 0.3048).abs() < 1e-9);
        let (s, k) = parse_speeds("150:320:5kcas").unwrap();
        assert_eq!(k, SpeedKind::Cas);
        assert!((s.values_si[0] - 150.0 * 1852.0 / 3600.0).abs() < 1e-12);
        let (s, k) = parse_speeds("100:240:1.4m/s").unwrap();
        assert_eq!(k, SpeedKind::Tas);
        assert_eq!(s.values.len(), 101);
    }

    #[test]
    fn bad_ranges_are_refused() {
        for bad in [
            "0:14000:0m",
            "14000:0:140m",
            "0:14000:-5m",
            "0:14000m",
            "a:b:cm",
            "0:1e400:1m",
            "0:14000:140parsec",
            "",
        ] {
            assert!(parse_altitudes(bad).is_err(), "{bad} accepted");
        }
        assert!(parse_speeds("0:200:10m/s").is_err(), "zero speed accepted");
        let e = parse("0:10000:1m", "1:1000:0.1m/s", false).unwrap_err();
        assert!(e.contains("--force"), "{e}");
    }

    #[test]
    fn single_values_are_one_point_ranges() {
        let g = parse("12880m", "0.76M", false).unwrap();
        assert_eq!(g.len(), 1);
        assert_eq!(g.speed_spec(0), SpeedSpec::Mach(0.76));
    }
}
