//! Flight-condition arguments shared by `trim`, `linearise` and `assess`, and their
//! translation into a checked [`TrimSpec`].

use crate::error::{Location, ModelError};
use crate::model::Aircraft;
use crate::trim::{Lateral, Manoeuvre, TrimSpec};
use crate::units::{self, Dimension, SpeedSpec};
use std::path::{Path, PathBuf};

/// Where the aircraft flies and how it is trimmed.
#[derive(Debug, Clone, clap::Args)]
pub struct ConditionArgs {
    /// JSBSim FDM XML file.
    pub model: PathBuf,
    /// Altitude: 12880m, 42000ft, 12.9km (geometric, above sea level).
    #[arg(long, allow_hyphen_values = true)]
    pub alt: Option<String>,
    /// Airspeed: 0.76M (Mach), 250kt or 230m/s (true), 140kcas, 140keas.
    #[arg(long)]
    pub speed: Option<String>,
    /// A JSBSim initial-condition file (reset*.xml) giving altitude, speed and flight-path angle.
    #[arg(long)]
    pub ic: Option<PathBuf>,
    /// Flight-path angle: 3deg (climb), -3deg (descent).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "climb_rate")]
    pub gamma: Option<String>,
    /// Rate of climb: 5m/s, 1000ft/min (negative for descent).
    #[arg(long, allow_hyphen_values = true)]
    pub climb_rate: Option<String>,
    /// Steady coordinated turn at this bank angle: 30deg.
    #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["load_factor", "pullup"])]
    pub bank: Option<String>,
    /// Steady coordinated level turn at this load factor: 1.5 or 1.5g (bank = acos(1/n)).
    #[arg(long, conflicts_with = "pullup")]
    pub load_factor: Option<String>,
    /// Symmetric pull-up at this load factor: 2g.
    #[arg(long)]
    pub pullup: Option<String>,
    /// Engine number (1-based) that is off; repeat for several.
    #[arg(long = "engine-out", value_name = "N")]
    pub engine_out: Vec<usize>,
    /// Straight flight holding this bank angle (sideslip solved): for engine-out balance.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "hold_sideslip")]
    pub hold_bank: Option<String>,
    /// Straight flight holding this sideslip (bank solved): for engine-out balance.
    #[arg(long, allow_hyphen_values = true)]
    pub hold_sideslip: Option<String>,
    /// Flap command, normalised 0..1.
    #[arg(long)]
    pub flaps: Option<f64>,
    /// Gear down.
    #[arg(long)]
    pub gear_down: bool,
    /// Mass override: 70000kg, 150000lb, 70t.
    #[arg(long)]
    pub mass: Option<String>,
    /// Gravity model: `standard` (flat Earth, g₀·(R/(R+h))²) or `jsbsim` (what JSBSim's
    /// rotating round Earth gives at the equator heading north, for comparisons with JSBSim).
    #[arg(long, value_enum, default_value = "standard")]
    pub gravity: GravityChoice,
    /// Fuel: every tank's contents as a fraction of what the model file loads (0 = empty).
    #[arg(long)]
    pub fuel: Option<f64>,
    /// A point mass's weight: N=MASS (N from 1, in file order), e.g. 2=8000kg; repeatable.
    #[arg(long = "pointmass", value_name = "N=MASS")]
    pub pointmass: Vec<String>,
    /// CG x override, structural frame (aft from the model origin): 16.8m, 640in.
    #[arg(long, allow_hyphen_values = true)]
    pub cg_x: Option<String>,
    /// Model format: `jsbsim` or `sdsa` (an SDSA TEXT directory or XML file); detected
    /// when absent (a directory holding aero.cfg, or an XML file with SDSA's `<root>`).
    #[arg(long, value_enum)]
    pub format: Option<crate::export::sdsa_read::InputFormat>,
}

/// Gravity model on the command line.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum GravityChoice {
    /// Flat Earth, inverse-square standard gravity.
    Standard,
    /// JSBSim's equatorial effective gravity.
    Jsbsim,
}

/// The equations-of-motion context for the arguments.
pub fn context<'a>(
    args: &ConditionArgs,
    ac: &'a Aircraft,
) -> crate::Result<crate::eom::Context<'a>> {
    let mut ctx = crate::eom::Context::new(ac)?;
    ctx.gravity = match args.gravity {
        GravityChoice::Standard => crate::eom::Gravity::Standard,
        GravityChoice::Jsbsim => crate::eom::Gravity::JsbsimEquator,
    };
    Ok(ctx)
}

fn usage(msg: impl Into<String>) -> crate::Error {
    crate::Error::Usage(msg.into())
}

fn q(s: &str, d: Dimension, flag: &str) -> crate::Result<f64> {
    if d == Dimension::Length && s.trim().to_ascii_lowercase().ends_with("in") {
        let v = &s.trim()[..s.trim().len() - 2];
        return v
            .parse::<f64>()
            .map(|x| x * units::IN)
            .map_err(|_| usage(format!("--{flag} {s}: not a number")));
    }
    units::parse_quantity(s, d).map_err(|e| usage(format!("--{flag} {e}")))
}

/// An initial condition read from a JSBSim reset file.
#[derive(Debug, Clone, PartialEq)]
pub struct InitialCondition {
    /// Altitude, m.
    pub altitude: f64,
    /// Speed.
    pub speed: SpeedSpec,
    /// Flight-path angle, rad.
    pub gamma: f64,
    /// The file.
    pub path: PathBuf,
}

/// Read a JSBSim initial-condition file (`<initialize>` with altitude, vt/vc/ve/mach/ubody, gamma).
pub fn read_ic(path: &Path) -> crate::Result<InitialCondition> {
    use quick_xml::events::Event;
    let text = std::fs::read_to_string(path).map_err(|e| crate::Error::io(path, e))?;
    let mut reader = quick_xml::Reader::from_str(&text);
    let mut stack: Vec<(String, Option<String>)> = Vec::new();
    let mut alt = None;
    let mut speed = None;
    let mut gamma = 0.0;
    let mut uvw = [None, None, None];
    let loc = |pos: usize, el: &str| {
        let line = text[..pos.min(text.len())].matches('\n').count() + 1;
        Location {
            file: path.to_path_buf(),
            line,
            column: 1,
            element: el.to_string(),
        }
    };
    loop {
        let pos = reader.buffer_position() as usize;
        match reader.read_event() {
            Err(e) => {
                return Err(ModelError {
                    location: loc(pos, ""),
                    message: format!("not well-formed XML: {e}"),
                    hint: None,
                }
                .into());
            }
            Ok(Event::Eof) => break,
            Ok(Event::Start(s)) => {
                let name = s.name().as_ref().to_string();
                let unit = s
                    .attributes()
                    .flatten()
                    .find(|a| a.key.as_ref() == "unit")
                    .map(|a| a.value.to_string());
                stack.push((name, unit));
            }
            Ok(Event::End(_)) => {
                stack.pop();
            }
            Ok(Event::Text(t)) => {
                let Some((name, unit)) = stack.last() else {
                    continue;
                };
                let raw = t.as_ref().trim().to_string();
                if raw.is_empty() {
                    continue;
                }
                let bad = |m: String| -> crate::Error {
                    ModelError {
                        location: loc(pos, name),
                        message: m,
                        hint: Some("use a number with a unit= attribute JSBSim knows".into()),
                    }
                    .into()
                };
                let v: f64 = raw
                    .parse()
                    .map_err(|_| bad(format!("'{raw}' is not a number")))?;
                if !v.is_finite() {
                    return Err(bad(format!("'{raw}' is not finite")));
                }
                let unit_or = |default: &str| unit.clone().unwrap_or_else(|| default.to_string());
                let conv = |default: &str| -> crate::Result<f64> {
                    let u = unit_or(default);
                    units::jsbsim_factor(&u)
                        .map(|f| v * f)
                        .ok_or_else(|| bad(format!("unknown unit '{u}'")))
                };
                match name.as_str() {
                    "altitude" | "altitudeMSL" => alt = Some(conv("FT")?),
                    "vt" => speed = Some(SpeedSpec::Tas(conv("FT/SEC")?)),
                    "vc" => speed = Some(SpeedSpec::Cas(conv("KTS")?)),
                    "ve" => speed = Some(SpeedSpec::Eas(conv("KTS")?)),
                    "mach" => speed = Some(SpeedSpec::Mach(v)),
                    "ubody" => uvw[0] = Some(conv("FT/SEC")?),
                    "vbody" => uvw[1] = Some(conv("FT/SEC")?),
                    "wbody" => uvw[2] = Some(conv("FT/SEC")?),
                    "gamma" => gamma = conv("DEG")?,
                    _ => {}
                }
            }
            Ok(_) => {}
        }
    }
    if speed.is_none() && uvw[0].is_some() {
        let v: f64 = uvw
            .iter()
            .map(|c| c.unwrap_or(0.0).powi(2))
            .sum::<f64>()
            .sqrt();
        speed = Some(SpeedSpec::Tas(v));
    }
    let missing = |what: &str| -> crate::Error {
        ModelError {
            location: Location {
                file: path.to_path_buf(),
                line: 1,
                column: 1,
                element: "initialize".into(),
            },
            message: format!("no {what} in the initial-condition file"),
            hint: Some(format!("add <{what}> or give it on the command line")),
        }
        .into()
    };
    Ok(InitialCondition {
        altitude: alt.ok_or_else(|| missing("altitude"))?,
        speed: speed.ok_or_else(|| missing("vt, vc, ve or mach"))?,
        gamma,
        path: path.to_path_buf(),
    })
}

/// The default initial-condition file of a model: `<dir>/<stem>/reset00.xml` or `<dir>/reset00.xml`.
pub fn default_ic(model: &Path) -> Option<PathBuf> {
    let dir = model.parent().unwrap_or(Path::new("."));
    let stem = model.file_stem()?;
    [dir.join(stem).join("reset00.xml"), dir.join("reset00.xml")]
        .into_iter()
        .find(|p| p.is_file())
}

/// Load the model and apply the mass overrides.
pub fn load_model(args: &ConditionArgs) -> crate::Result<Aircraft> {
    let mut ac = crate::export::sdsa_read::load_model_file(&args.model, args.format)?;
    let mut points = Vec::new();
    for pm in &args.pointmass {
        let (n, m) = pm
            .split_once('=')
            .ok_or_else(|| usage(format!("--pointmass {pm}: expected N=MASS, e.g. 2=8000kg")))?;
        let n: usize = n
            .trim()
            .parse()
            .ok()
            .filter(|&n| n >= 1)
            .ok_or_else(|| usage(format!("--pointmass {pm}: N is a number from 1")))?;
        points.push((n - 1, q(m, Dimension::Mass, "pointmass")?));
    }
    if args.fuel.is_some() || !points.is_empty() {
        ac.set_loading(args.fuel, &points)?;
    }
    let mass = match &args.mass {
        Some(m) => {
            let m = q(m, Dimension::Mass, "mass")?;
            if m.is_nan() || m <= 0.0 {
                return Err(usage("--mass must be positive"));
            }
            Some(m)
        }
        None => None,
    };
    let cg_x = args
        .cg_x
        .as_deref()
        .map(|x| q(x, Dimension::Length, "cg-x"))
        .transpose()?;
    if mass.is_some() || cg_x.is_some() {
        // Moves the model's own CG and mass too, so the moments are transferred to the new CG.
        ac.set_mass_override(mass, cg_x);
    }
    Ok(ac)
}

/// Turn the arguments into a trim specification (and say where the condition came from).
pub fn trim_spec(args: &ConditionArgs, ac: &Aircraft) -> crate::Result<(TrimSpec, String)> {
    let ic_path = args.ic.clone().or_else(|| {
        if args.alt.is_none() && args.speed.is_none() {
            default_ic(&args.model)
        } else {
            None
        }
    });
    let ic = ic_path.as_deref().map(read_ic).transpose()?;
    let altitude = match (&args.alt, &ic) {
        (Some(a), _) => q(a, Dimension::Length, "alt")?,
        (None, Some(ic)) => ic.altitude,
        (None, None) => {
            return Err(usage(
                "no altitude: give --alt (e.g. --alt 12880m) or --ic reset.xml",
            ));
        }
    };
    let speed = match (&args.speed, &ic) {
        (Some(s), _) => units::parse_speed(s).map_err(|e| usage(format!("--speed {e}")))?,
        (None, Some(ic)) => ic.speed,
        (None, None) => {
            return Err(usage(
                "no speed: give --speed (e.g. --speed 0.76M or 250kt) or --ic reset.xml",
            ));
        }
    };
    let source = match &ic {
        Some(ic) if args.alt.is_none() || args.speed.is_none() => {
            format!("initial condition {}", ic.path.display())
        }
        _ => "command line".to_string(),
    };
    let mut spec = TrimSpec::level(altitude, speed);
    let vt = spec.true_airspeed();
    spec.gamma = match (&args.gamma, &args.climb_rate) {
        (Some(g), _) => q(g, Dimension::Angle, "gamma")?,
        (None, Some(rc)) => {
            let rc = q(rc, Dimension::ClimbRate, "climb-rate")?;
            if rc.abs() >= vt {
                return Err(usage(format!(
                    "--climb-rate {rc} m/s is not below the airspeed {vt:.1} m/s"
                )));
            }
            (rc / vt).asin()
        }
        (None, None) => ic.as_ref().map(|i| i.gamma).unwrap_or(0.0),
    };
    if spec.gamma.abs() > 80f64.to_radians() {
        return Err(usage("the flight-path angle must be within ±80°"));
    }
    if let Some(b) = &args.bank {
        let bank = q(b, Dimension::Angle, "bank")?;
        if bank.abs() >= 85f64.to_radians() {
            return Err(usage("--bank must be within ±85°"));
        }
        spec.manoeuvre = Manoeuvre::Turn { bank, rate: None };
    }
    if let Some(n) = &args.load_factor {
        let n = q(n, Dimension::LoadFactor, "load-factor")?;
        if n.is_nan() || n < 1.0 {
            return Err(usage("--load-factor of a level turn must be at least 1"));
        }
        spec.manoeuvre = Manoeuvre::Turn {
            rate: None,
            bank: (1.0 / n).acos(),
        };
    }
    if let Some(n) = &args.pullup {
        let n = q(n, Dimension::LoadFactor, "pullup")?;
        if !(n.is_finite() && n > 0.0 && n < 15.0) {
            return Err(usage("--pullup load factor must be between 0 and 15 g"));
        }
        spec.manoeuvre = Manoeuvre::Pullup { load_factor: n };
    }
    if let Some(b) = &args.hold_bank {
        spec.lateral = Lateral::Bank(q(b, Dimension::Angle, "hold-bank")?);
    }
    if let Some(b) = &args.hold_sideslip {
        spec.lateral = Lateral::Sideslip(q(b, Dimension::Angle, "hold-sideslip")?);
    }
    for &e in &args.engine_out {
        if e == 0 || e > ac.n_engines() {
            return Err(usage(format!(
                "--engine-out {e}: the model has {} engine(s), numbered from 1",
                ac.n_engines()
            )));
        }
        spec.engines_out.push(e - 1);
    }
    if let Some(f) = args.flaps {
        if !(0.0..=1.0).contains(&f) {
            return Err(usage("--flaps is a normalised command from 0 to 1"));
        }
        spec.controls.flaps = f;
    }
    spec.controls.gear = if args.gear_down { 1.0 } else { 0.0 };
    Ok((spec, source))
}
