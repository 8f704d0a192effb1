//! Reading an SDSA set (TEXT directory or XML file) back as a table-driven
//! [`Aircraft`] that runs through fq's trim, linearisation and assessment.
//!
//! # Design
//! The set is read into [`Imported`], every value with the file and line it came from,
//! and checked there: every row complete and numeric, NaN and infinities refused, the
//! rows of each table on one rectangular α × Mach grid (the base rows, every β/q/p/r
//! series value and every control value at every grid point), at most one of β, q, p, r
//! (and of the three controls) non-zero per row, counts agreeing with the `N*` keys.
//! Every error is a [`ModelError`] located in the SDSA file (file, line; for XML the
//! element's line and the row number).
//!
//! The checked tables are then written out as an equivalent JSBSim FDM text and
//! compiled by the ordinary loader ([`Aircraft::from_xml_str`]), so the model is an
//! `Aircraft` like any other — same evaluator, same trim, same linearisation:
//! - coefficient `C = C₀(α, M) + Σ ΔC_x(α, M, x)` for x = β, q̂, p̂, r̂, elevator, rudder,
//!   aileron, with `ΔC_x = C(row) − C₀` taken from the rows; plus `C_α̂(M)·α̇c̄/2V` and
//!   `C_β̂(M)·β̇b/2V`. Linear interpolation between the sampled values, clamped at the
//!   ends (JSBSim's tables), which is how the export sampled them: at every sampled
//!   point the table model returns the sampled coefficient. Cross terms between two
//!   series (β with rudder, say) are not represented — SDSA's one-at-a-time layout
//!   carries none;
//! - CL, CD, CY as JSBSim's LIFT, DRAG, SIDE axes; Cl, Cm, Cn as body-axis moments about
//!   the reference point (AERORP at the set's reference point, CG at its offset);
//! - each engine a turbine whose steady thrust is the set's thrust table over Mach and
//!   throttle (`IdleThrust` = the table, `MilThrust` = 0, so FGTurbine's law gives the
//!   table), on a thruster at the set's position and thrust line; the free moment tables
//!   are added to the aerodynamic moments (they stay when an engine is stopped);
//! - mass, CG and inertia as one empty mass (no tanks or point masses: `--fuel` and
//!   `--pointmass` do not apply; `--mass` and `--cg-x` do).
//!
//! A generated text that the loader refused would be fq's bug, and says so.

use super::sdsa::{Counts, SdsaEngine};
use crate::error::{Location, ModelError};
use crate::model::Aircraft;
use crate::units::{DEG, FT, IN, LBF, LBM, SLUG};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The largest engine count an SDSA set may declare: a guard against a hostile `NEng`
/// (the generated model gets one engine element per engine), not a limit of fq's.
const MAX_SDSA_ENGINES: f64 = 64.0;

/// Input model format on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum InputFormat {
    /// A JSBSim FDM XML file.
    Jsbsim,
    /// An SDSA set: a TEXT directory (holding aero.cfg) or an XML file (root `<root xml_tb_version=...>`).
    Sdsa,
    /// A derivative set (`.toml`, `SCHEMA-derivatives.md`).
    Derivatives,
    /// AVL's stability-derivative output (`.st`, the ST command) with its `.mass` file.
    Avl,
    /// DAVE-ML (`.dml`): `fq check --checkdata`; an aircraft through a derivative-set TOML with `daveml`.
    Daveml,
}

/// Whether `path` looks like an SDSA set: a directory holding `aero.cfg`, or an XML file
/// whose root element is `<root>` (the Geodise XML Toolbox layout SDSA reads).
pub fn is_sdsa(path: &Path) -> bool {
    if path.is_dir() {
        return path.join("aero.cfg").is_file();
    }
    // only a regular file is looked into, and only its first 8 KiB (never a FIFO or a
    // device: the JSBSim loader then refuses those with a located error)
    if !std::fs::metadata(path).is_ok_and(|m| m.is_file()) {
        return false;
    }
    let mut bytes = Vec::with_capacity(8192);
    {
        use std::io::Read;
        let Ok(f) = std::fs::File::open(path) else {
            return false;
        };
        if f.take(8192).read_to_end(&mut bytes).is_err() {
            return false;
        }
    }
    let head = String::from_utf8_lossy(&bytes);
    let mut rest: &str = &head;
    // skip the declaration, comments and whitespace
    loop {
        rest = rest.trim_start();
        if let Some(r) = rest.strip_prefix("<?") {
            rest = r.split_once("?>").map(|x| x.1).unwrap_or("");
        } else if let Some(r) = rest.strip_prefix("<!--") {
            rest = r.split_once("-->").map(|x| x.1).unwrap_or("");
        } else {
            break;
        }
    }
    rest.starts_with("<root") && rest[5..].starts_with(|c: char| c.is_whitespace() || c == '>')
}

/// Load a model file: JSBSim, or SDSA, a derivative set (`.toml`) or AVL output (`.st`)
/// when asked or detected.
/// A JSBSim model is read within `max_model_bytes` (`--max-model-bytes`; default 64 MiB).
pub fn load_model_file(
    path: &Path,
    format: Option<InputFormat>,
    max_model_bytes: Option<u64>,
) -> crate::Result<Aircraft> {
    let jsbsim = || match max_model_bytes {
        Some(0) => Err(crate::Error::Invalid(
            "--max-model-bytes must be positive".into(),
        )),
        Some(n) => Aircraft::load_limited(path, n),
        None => Aircraft::load(path),
    };
    match format.or_else(|| crate::formats::detect(path)) {
        Some(InputFormat::Sdsa) => load(path),
        Some(InputFormat::Jsbsim) => jsbsim(),
        Some(f @ (InputFormat::Derivatives | InputFormat::Avl | InputFormat::Daveml)) => {
            crate::formats::load(path, f)
        }
        None if is_sdsa(path) => load(path),
        None => jsbsim(),
    }
}

/// Load an SDSA TEXT directory or XML file as a table-driven aircraft.
pub fn load(path: &Path) -> crate::Result<Aircraft> {
    let imp = if path.is_dir() {
        read_text(path)?
    } else {
        read_xml(path)?
    };
    build(&imp)
}

/// Where a value came from.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Loc {
    /// File.
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// Key, element path or row description.
    pub what: String,
}

impl Loc {
    fn new(file: &Path, line: usize, what: impl Into<String>) -> Self {
        Loc {
            file: file.to_path_buf(),
            line,
            what: what.into(),
        }
    }
    fn err(&self, msg: impl Into<String>, hint: impl Into<String>) -> crate::Error {
        let hint: String = hint.into();
        ModelError {
            location: Location {
                file: self.file.clone(),
                line: self.line,
                column: 1,
                element: self.what.clone(),
            },
            message: msg.into(),
            hint: (!hint.is_empty()).then_some(hint),
        }
        .into()
    }
}

/// A one-dimensional table over Mach.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table1 {
    /// Mach breakpoints.
    pub x: Vec<f64>,
    /// Values.
    pub v: Vec<f64>,
}

/// A set as read, with the location of every row, before the grid checks.
#[derive(Debug, Clone, Default)]
pub struct Imported {
    /// Where it was read from (the directory or the XML file).
    pub path: PathBuf,
    /// Name.
    pub name: String,
    /// S, b, c̄ (m², m, m).
    pub refs: [f64; 3],
    /// Reference point, structural frame, m.
    pub ref_point: [f64; 3],
    /// Mass, kg.
    pub mass: f64,
    /// CG minus reference point, body axes, m.
    pub cg: [f64; 3],
    /// Ixx Iyy Izz Ixy Ixz Iyz, kg·m².
    pub inertia: [f64; 6],
    /// Pilot eye minus reference point, body axes, m.
    pub eye: [f64; 3],
    /// Declared counts and where each was declared (NAlpha, NMach, Nbeta, Nq, Np, Nr,
    /// NElevator, NAileron, NRudder).
    pub counts: Option<(Counts, Vec<Loc>)>,
    /// Aero rows and their locations.
    pub aero: Vec<([f64; 12], Loc)>,
    /// Where the aero table is (for errors about missing rows).
    pub aero_loc: Loc,
    /// Control rows.
    pub ctrl: Vec<([f64; 11], Loc)>,
    /// Where the control table is.
    pub ctrl_loc: Loc,
    /// CLα̂, CDα̂, Cmα̂, CYβ̂, Clβ̂, Cnβ̂ over Mach.
    pub prim: [Table1; 6],
    /// Engines (position, thrust line; thrust and moment tables).
    pub engines: Vec<SdsaEngine>,
    /// Thrust-table Mach breakpoints.
    pub thrust_mach: Vec<f64>,
    /// Thrust-table throttle breakpoints.
    pub thrust_throttle: Vec<f64>,
    /// Notes for the model (`fq check` lists them).
    pub notes: Vec<String>,
}

// --------------------------------------------------------------------------------------
// TEXT

struct Cfg {
    path: PathBuf,
    entries: Vec<(String, Vec<String>, usize)>,
}

fn read_file(path: &Path, why: &str) -> crate::Result<String> {
    if path.exists() {
        // a regular file of at most 64 MiB (never a FIFO or a device)
        let b = crate::model::xml::read_bounded(
            path,
            crate::model::xml::DEFAULT_MAX_MODEL_BYTES,
            "an SDSA set file is at most 64 MiB; is this the right file?",
        )?;
        return String::from_utf8(b).map_err(|_| {
            Loc::new(path, 1, "").err(
                "not UTF-8 text",
                "write the file as plain ASCII or UTF-8 text",
            )
        });
    }
    match std::fs::read(path) {
        Ok(b) => String::from_utf8(b).map_err(|_| {
            Loc::new(path, 1, "").err(
                "not UTF-8 text",
                "write the file as plain ASCII or UTF-8 text",
            )
        }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(Loc::new(path, 1, "").err(
            format!("missing file: the SDSA TEXT set needs it ({why})"),
            "write the whole set with fq export sdsa, or add the file",
        )),
        Err(e) => Err(crate::Error::io(path, e)),
    }
}

impl Cfg {
    fn read(path: &Path, why: &str) -> crate::Result<Cfg> {
        let text = read_file(path, why)?;
        let mut entries = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let l = line.split('#').next().unwrap_or("").trim();
            if l.is_empty() {
                continue;
            }
            let (k, v) = match l.split_once('=') {
                Some((k, v)) => (k.trim(), v),
                None => {
                    let mut it = l.splitn(2, char::is_whitespace);
                    (it.next().unwrap_or(""), it.next().unwrap_or(""))
                }
            };
            entries.push((
                k.to_string(),
                v.split_whitespace().map(str::to_string).collect(),
                i + 1,
            ));
        }
        Ok(Cfg {
            path: path.to_path_buf(),
            entries,
        })
    }
    fn find(&self, key: &str) -> Option<&(String, Vec<String>, usize)> {
        self.entries.iter().find(|e| e.0.eq_ignore_ascii_case(key))
    }
    fn nums_opt(&self, key: &str, n: usize, what: &str) -> crate::Result<Option<Vec<f64>>> {
        let Some((k, v, line)) = self.find(key) else {
            return Ok(None);
        };
        let loc = Loc::new(&self.path, *line, k.clone());
        let vals = v
            .iter()
            .map(|t| parse_cell(t, &loc))
            .collect::<crate::Result<Vec<f64>>>()?;
        if n > 0 && vals.len() != n {
            return Err(loc.err(
                format!("{key} has {} value(s), expected {n} ({what})", vals.len()),
                format!("write `{key} = ` followed by {n} number(s)"),
            ));
        }
        Ok(Some(vals))
    }
    fn nums(&self, key: &str, n: usize, what: &str) -> crate::Result<Vec<f64>> {
        self.nums_opt(key, n, what)?.ok_or_else(|| {
            Loc::new(&self.path, 1, key).err(
                format!("no `{key}` in the file ({what})"),
                format!("add a line `{key} = ...`"),
            )
        })
    }
    fn num(&self, key: &str, what: &str) -> crate::Result<f64> {
        Ok(self.nums(key, 1, what)?[0])
    }
    fn loc(&self, key: &str) -> Loc {
        let line = self.find(key).map(|e| e.2).unwrap_or(1);
        Loc::new(&self.path, line, key)
    }
}

fn parse_cell(t: &str, loc: &Loc) -> crate::Result<f64> {
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(loc.err(
            format!("'{t}' is not a finite number"),
            "NaN and infinities are not allowed; give the value or leave the point out of the grid",
        )),
        Err(_) => Err(loc.err(
            format!("'{t}' is not a number"),
            "cells are numbers separated by spaces",
        )),
    }
}

/// Rows of a numeric text table with `N` columns; `#`/`%` comment lines and blank lines
/// skipped, and one header line of words before the first row.
fn read_rows<const N: usize>(
    path: &Path,
    why: &str,
    columns: &[&str; N],
) -> crate::Result<Vec<([f64; N], Loc)>> {
    let text = read_file(path, why)?;
    let mut rows = Vec::new();
    let mut header_seen = false;
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') || l.starts_with('%') {
            continue;
        }
        let toks: Vec<&str> = l
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|t| !t.is_empty())
            .collect();
        let loc = Loc::new(path, i + 1, format!("row {}", rows.len() + 1));
        let words = toks.iter().all(|t| t.parse::<f64>().is_err());
        if words && rows.is_empty() && !header_seen {
            header_seen = true;
            continue;
        }
        if toks.len() != N {
            return Err(loc.err(
                format!(
                    "the row has {} cells, expected {N} ({})",
                    toks.len(),
                    columns.join(" ")
                ),
                "every row holds the full state and all six coefficients",
            ));
        }
        let mut r = [0.0; N];
        for (k, t) in toks.iter().enumerate() {
            let mut l2 = loc.clone();
            l2.what = format!("row {}, column {} ({})", rows.len() + 1, k + 1, columns[k]);
            r[k] = parse_cell(t, &l2)?;
        }
        rows.push((r, loc));
    }
    Ok(rows)
}

fn read_1d(path: &Path, why: &str) -> crate::Result<(Table1, Loc)> {
    let rows = read_rows::<2>(path, why, &["Ma", "value"])?;
    let loc = Loc::new(path, rows.first().map(|r| r.1.line).unwrap_or(1), "");
    if rows.is_empty() {
        return Err(loc.err("no rows", "write one `Mach value` pair per line"));
    }
    let mut t = Table1::default();
    for (r, l) in &rows {
        if let Some(&last) = t.x.last()
            && r[0] <= last
        {
            return Err(l.err("Mach values must increase down the file", ""));
        }
        t.x.push(r[0]);
        t.v.push(r[1]);
    }
    Ok((t, loc))
}

/// Read a TEXT set (a directory).
pub fn read_text(dir: &Path) -> crate::Result<Imported> {
    let aero = Cfg::read(&dir.join("aero.cfg"), "reference geometry and table sizes")?;
    let gmas = Cfg::read(&dir.join("gmas.cfg"), "mass and inertia")?;
    let power = Cfg::read(&dir.join("power.cfg"), "engines")?;
    let mut imp = Imported {
        path: dir.to_path_buf(),
        name: dir
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_else(|| "sdsa".into()),
        ..Default::default()
    };
    imp.refs = [
        aero.num("S", "reference area, m^2")?,
        aero.num("B", "reference span, m")?,
        aero.num("MAC", "mean aerodynamic chord, m")?,
    ];
    for (k, v) in ["S", "B", "MAC"].iter().zip(imp.refs) {
        if v <= 0.0 {
            return Err(aero.loc(k).err(format!("{k} = {v} must be positive"), ""));
        }
    }
    if let Some(rp) = aero.nums_opt("ref_point", 3, "m, structural frame")? {
        imp.ref_point = [rp[0], rp[1], rp[2]];
    }
    let keys = [
        "NAlpha",
        "NMach",
        "Nbeta",
        "Nq",
        "Np",
        "Nr",
        "NElevator",
        "NAileron",
        "NRudder",
    ];
    let mut cv = Vec::new();
    let mut locs = Vec::new();
    for k in keys {
        let v = aero.num(k, "number of table values")?;
        if v < 0.0 || v.fract() != 0.0 {
            return Err(aero.loc(k).err(format!("{k} = {v} is not a count"), ""));
        }
        cv.push(v as usize);
        locs.push(aero.loc(k));
    }
    imp.counts = Some((
        Counts {
            alpha: cv[0],
            mach: cv[1],
            beta: cv[2],
            q: cv[3],
            p: cv[4],
            r: cv[5],
            elevator: cv[6],
            aileron: cv[7],
            rudder: cv[8],
        },
        locs,
    ));
    imp.mass = gmas.num("mass", "kg")?;
    if imp.mass <= 0.0 {
        return Err(gmas.loc("mass").err("the mass must be positive", ""));
    }
    let cg = gmas
        .nums_opt("cg", 3, "m, body axes from the reference point")?
        .unwrap_or(vec![0.0; 3]);
    imp.cg = [cg[0], cg[1], cg[2]];
    for (i, k) in ["Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"]
        .iter()
        .enumerate()
    {
        imp.inertia[i] = if i < 3 {
            gmas.num(k, "kg m^2")?
        } else {
            gmas.nums_opt(k, 1, "kg m^2")?.map(|v| v[0]).unwrap_or(0.0)
        };
    }
    check_inertia(&imp.inertia, |i| {
        gmas.loc(["Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"][i])
    })?;
    if let Some(e) = gmas.nums_opt("PilotEye", 3, "m")? {
        imp.eye = [e[0], e[1], e[2]];
    }
    let apath = dir.join("aero").join("aero.txt");
    imp.aero = read_rows(&apath, "the aerodynamic table", &super::sdsa::AERO_COLUMNS)?;
    imp.aero_loc = Loc::new(&apath, 1, "aero table");
    let cpath = dir.join("aero").join("ctrl.txt");
    imp.ctrl = read_rows(&cpath, "the control table", &super::sdsa::CTRL_COLUMNS)?;
    imp.ctrl_loc = Loc::new(&cpath, 1, "control table");
    let prim_files = [
        ("Czda_prim_ma.txt", true),
        ("Cxda_prim_ma.txt", false),
        ("Cmda_prim_ma.txt", true),
        ("Cydb_prim_ma.txt", false),
        ("Cldb_prim_ma.txt", false),
        ("Cndb_prim_ma.txt", false),
    ];
    for (k, (f, required)) in prim_files.iter().enumerate() {
        let p = dir.join("aero").join(f);
        if *required || p.is_file() {
            imp.prim[k] = read_1d(&p, "an alpha-dot or beta-dot derivative over Mach")?.0;
        }
    }
    if !dir.join("aero").join("alfamax.txt").is_file()
        && !dir.join("aero").join("Alfa_max.txt").is_file()
    {
        imp.notes
            .push("no aero/alfamax.txt (alpha max is not used by fq)".into());
    }
    // engines and thrust
    let ne = power.num("NEng", "number of engines")?;
    if ne < 0.0 || ne.fract() != 0.0 || ne > MAX_SDSA_ENGINES {
        return Err(power.loc("NEng").err(
            format!("NEng = {ne} is not an engine count (0..{MAX_SDSA_ENGINES})"),
            "",
        ));
    }
    let ne = ne as usize;
    if ne > 0 {
        let thrust = Cfg::read(&dir.join("thrust.cfg"), "thrust tables")?;
        let par2 = thrust.num("par2", "second variable code")?;
        if !key_eq(par2, 1.0) {
            return Err(thrust.loc("par2").err(
                format!(
                    "par2 = {par2}: fq reads thrust tables over Mach (par1 0) and throttle (par2 1)"
                ),
                "tabulate the thrust of each engine over Mach and throttle",
            ));
        }
        imp.thrust_mach = thrust.nums("Val1", 0, "Mach breakpoints")?;
        imp.thrust_throttle = thrust.nums("Val2", 0, "throttle breakpoints")?;
        for (k, v) in [("Val1", &imp.thrust_mach), ("Val2", &imp.thrust_throttle)] {
            if v.is_empty() || v.windows(2).any(|w| w[0] >= w[1]) {
                return Err(thrust
                    .loc(k)
                    .err(format!("{k} must be increasing and not empty"), ""));
            }
        }
        let (nm, nt) = (imp.thrust_mach.len(), imp.thrust_throttle.len());
        for e in 1..=ne {
            let g = power.nums(&format!("engine.{e}"), 5, "x y z m, pitch yaw deg")?;
            let tab = |key: &str, required: bool| -> crate::Result<Vec<Vec<f64>>> {
                let mut out = Vec::new();
                for t in 1..=nt {
                    let k = format!("{key}.{e}.{t}");
                    let row = if required {
                        Some(thrust.nums(&k, nm, "one value per Val1 Mach")?)
                    } else {
                        thrust.nums_opt(&k, nm, "one value per Val1 Mach")?
                    };
                    out.push(row.unwrap_or(vec![0.0; nm]));
                }
                Ok(out)
            };
            let th = tab("thrust", true)?;
            let moment = [
                tab("moment_x", false)?,
                tab("moment_y", false)?,
                tab("moment_z", false)?,
            ];
            imp.engines.push(SdsaEngine {
                pos: [g[0], g[1], g[2]],
                pitch_yaw_deg: [g[3], g[4]],
                thrust: th,
                moment,
            });
        }
    }
    Ok(imp)
}

// --------------------------------------------------------------------------------------
// XML

#[derive(Debug, Default)]
struct El {
    name: String,
    path: String,
    kind: String,
    size: Option<(usize, usize)>,
    text: String,
    line: usize,
    children: Vec<El>,
}

impl El {
    fn get(&self, p: &str) -> Option<&El> {
        let mut e = self;
        for part in p.split('/') {
            e = e.children.iter().find(|c| c.name == part)?;
        }
        Some(e)
    }
    fn loc(&self, file: &Path) -> Loc {
        Loc::new(file, self.line, self.path.clone())
    }
}

fn parse_xml_tree(path: &Path) -> crate::Result<El> {
    use quick_xml::events::Event;
    let text = read_file(path, "the SDSA XML input")?;
    let starts: Vec<usize> = std::iter::once(0)
        .chain(text.match_indices('\n').map(|(i, _)| i + 1))
        .collect();
    let line_of = |pos: usize| starts.partition_point(|&s| s <= pos);
    let mut reader = quick_xml::Reader::from_str(&text);
    let mut stack: Vec<El> = Vec::new();
    let mut root: Option<El> = None;
    let open = |s: &quick_xml::events::BytesStart,
                line: usize,
                parent: Option<&El>|
     -> crate::Result<El> {
        let name = s.name().as_ref().to_string();
        let path_s = match parent {
            Some(p) => format!("{}/{name}", p.path),
            None => name.clone(),
        };
        let mut el = El {
            name,
            path: path_s,
            line,
            ..Default::default()
        };
        for a in s.attributes().flatten() {
            let v = a.value.to_string();
            match a.key.as_ref() {
                "type" => el.kind = v,
                "size" => {
                    let d: Vec<usize> = v
                        .split_whitespace()
                        .filter_map(|x| x.parse().ok())
                        .collect();
                    if d.len() != 2 {
                        return Err(Loc::new(path, line, el.path.clone()).err(
                            format!("size=\"{v}\" is not two counts"),
                            "the Geodise layout writes size=\"rows cols\"",
                        ));
                    }
                    el.size = Some((d[0], d[1]));
                }
                _ => {}
            }
        }
        Ok(el)
    };
    loop {
        let pos = reader.buffer_position() as usize;
        let ev = reader.read_event().map_err(|e| {
            Loc::new(path, line_of(pos), "").err(format!("not well-formed XML: {e}"), "")
        })?;
        match ev {
            Event::Start(s) => {
                let el = open(&s, line_of(pos), stack.last())?;
                stack.push(el);
            }
            Event::Empty(s) => {
                let el = open(&s, line_of(pos), stack.last())?;
                match stack.last_mut() {
                    Some(p) => p.children.push(el),
                    None => root = Some(el),
                }
            }
            Event::Text(t) => {
                if let Some(p) = stack.last_mut() {
                    p.text.push_str(t.as_ref());
                }
            }
            Event::End(_) => {
                let Some(el) = stack.pop() else { break };
                match stack.last_mut() {
                    Some(p) => p.children.push(el),
                    None => root = Some(el),
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if !stack.is_empty() {
        return Err(Loc::new(path, starts.len(), stack[0].name.clone())
            .err("the file ends inside an element", ""));
    }
    let root = root.ok_or_else(|| Loc::new(path, 1, "").err("no root element", ""))?;
    if root.name != "root" {
        return Err(root.loc(path).err(
            format!(
                "root element is <{}>, expected <root> (SDSA's XML input)",
                root.name
            ),
            "",
        ));
    }
    Ok(root)
}

/// A double element's numbers, its declared size (rows, columns) and where it is.
type Doubles = (Vec<f64>, (usize, usize), Loc);

struct XmlReader<'a> {
    root: &'a El,
    file: &'a Path,
    missing: Vec<(Loc, String)>,
}

impl XmlReader<'_> {
    /// The numbers of a double element (reshaped by the caller), or record it as missing.
    fn doubles(&mut self, p: &str, what: &str) -> crate::Result<Option<Doubles>> {
        let Some(e) = self.root.get(p) else {
            self.missing.push((
                Loc::new(self.file, self.root.line, p),
                format!("no <{p}> ({what})"),
            ));
            return Ok(None);
        };
        let loc = e.loc(self.file);
        let vals = e
            .text
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|t| !t.is_empty())
            .map(|t| parse_cell(t, &loc))
            .collect::<crate::Result<Vec<f64>>>()?;
        let size = e.size.unwrap_or((1, vals.len()));
        let n = size.0 * size.1;
        if vals.len() < n || n == 0 {
            self.missing.push((
                loc,
                format!(
                    "{p} ({what}) holds {} of the {}x{} numbers its size declares",
                    vals.len(),
                    size.0,
                    size.1
                ),
            ));
            return Ok(None);
        }
        Ok(Some((vals[..n].to_vec(), size, e.loc(self.file))))
    }
    fn scalar(&mut self, p: &str, what: &str) -> crate::Result<Option<f64>> {
        Ok(self.doubles(p, what)?.map(|v| v.0[0]))
    }
    fn one_d(&mut self, p: &str, what: &str) -> crate::Result<Option<Table1>> {
        let x = self.doubles(&format!("{p}/X"), what)?;
        let v = self.doubles(&format!("{p}/Values"), what)?;
        let (Some(x), Some(v)) = (x, v) else {
            return Ok(None);
        };
        if x.0.len() != v.0.len() {
            return Err(v.2.err(
                format!("{p}: X has {} values, Values {}", x.0.len(), v.0.len()),
                "",
            ));
        }
        if x.0.windows(2).any(|w| w[0] >= w[1]) {
            return Err(x.2.err(format!("{p}/X must increase"), ""));
        }
        Ok(Some(Table1 { x: x.0, v: v.0 }))
    }
}

fn rows_of<const N: usize>(
    vals: &[f64],
    size: (usize, usize),
    loc: &Loc,
    name: &str,
) -> crate::Result<Vec<([f64; N], Loc)>> {
    if size.1 != N {
        return Err(loc.err(format!("{name} has {} columns, expected {N}", size.1), ""));
    }
    let n = size.0;
    Ok((0..n)
        .map(|i| {
            let r: [f64; N] = std::array::from_fn(|c| vals[c * n + i]);
            let mut l = loc.clone();
            l.what = format!("{} row {}", loc.what, i + 1);
            (r, l)
        })
        .collect())
}

/// Read an XML set.
pub fn read_xml(path: &Path) -> crate::Result<Imported> {
    let root = parse_xml_tree(path)?;
    let mut x = XmlReader {
        root: &root,
        file: path,
        missing: Vec::new(),
    };
    let mut imp = Imported {
        path: path.to_path_buf(),
        name: path
            .file_stem()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_else(|| "sdsa".into()),
        ..Default::default()
    };
    let s = x.scalar("Aero/Ref/S", "reference area, m^2")?;
    let b = x.scalar("Aero/Ref/B", "reference span, m")?;
    let c = x.scalar("Aero/Ref/MAC", "mean aerodynamic chord, m")?;
    imp.refs = [s.unwrap_or(0.0), b.unwrap_or(0.0), c.unwrap_or(0.0)];
    let ckeys = [
        ("Aero/Tables/AeroTable/NAlpha", 0),
        ("Aero/Tables/AeroTable/NMach", 1),
        ("Aero/Tables/AeroTable/Nbeta", 2),
        ("Aero/Tables/AeroTable/Nq", 3),
        ("Aero/Tables/AeroTable/Np", 4),
        ("Aero/Tables/AeroTable/Nr", 5),
        ("Aero/Tables/CtrlTable/NElevator", 6),
        ("Aero/Tables/CtrlTable/NAileron", 7),
        ("Aero/Tables/CtrlTable/NRudder", 8),
    ];
    let mut cv = [0usize; 9];
    let mut clocs = Vec::new();
    let mut counts_ok = true;
    for (p, i) in ckeys {
        match x.doubles(p, "a table count")? {
            Some((v, _, l)) => {
                cv[i] = v[0].max(0.0) as usize;
                clocs.push(l);
            }
            None => counts_ok = false,
        }
    }
    if counts_ok {
        imp.counts = Some((
            Counts {
                alpha: cv[0],
                mach: cv[1],
                beta: cv[2],
                q: cv[3],
                p: cv[4],
                r: cv[5],
                elevator: cv[6],
                aileron: cv[7],
                rudder: cv[8],
            },
            clocs,
        ));
    }
    let at = x.doubles(
        "Aero/Tables/AeroTable/Table",
        "the aerodynamic table, Nrows x 12",
    )?;
    let ct = x.doubles(
        "Aero/Tables/CtrlTable/Table",
        "the control table, Nrows x 11",
    )?;
    let mt = x.doubles("GeoMass/Masses/Table", "mass and inertia, 1 x 10")?;
    let eye: Vec<Option<f64>> = ["X", "Y", "Z"]
        .iter()
        .map(|k| x.scalar(&format!("GeoMass/PilotEye/{k}"), "pilot eye, m"))
        .collect::<crate::Result<_>>()?;
    let prim_paths = [
        ("Aero/CZAlphaPrim", -1.0, true),
        ("Aero/CXAlphaPrim", -1.0, false),
        ("Aero/CMAlphaPrim", 1.0, true),
        ("Aero/CYBetaPrim", 1.0, false),
        ("Aero/CLBetaPrim", 1.0, false),
        ("Aero/CNBetaPrim", 1.0, false),
    ];
    for (k, (p, sign, required)) in prim_paths.iter().enumerate() {
        let before = x.missing.len();
        let t = x.one_d(p, "an alpha-dot or beta-dot derivative over Mach")?;
        if !required {
            x.missing.truncate(before);
        }
        if let Some(mut t) = t {
            t.v.iter_mut().for_each(|v| *v *= sign);
            imp.prim[k] = t;
        }
    }
    let ne = x.scalar("PowerUnit/Engines/NEng", "number of engines")?;
    if !x.missing.is_empty() {
        let (loc, _) = x.missing[0].clone();
        let list: Vec<String> = x
            .missing
            .iter()
            .map(|(l, m)| format!("line {}: {m}", l.line))
            .collect();
        return Err(loc.err(
            format!(
                "the SDSA XML input lacks what fq needs: {}",
                list.join("; ")
            ),
            "fill these elements (fq export sdsa --layout xml writes a complete file)",
        ));
    }
    let (at, ct, mt) = (
        at.unwrap_or_default(),
        ct.unwrap_or_default(),
        mt.unwrap_or_default(),
    );
    imp.aero = rows_of::<12>(&at.0, at.1, &at.2, "AeroTable/Table")?;
    imp.aero_loc = at.2.clone();
    imp.ctrl = rows_of::<11>(&ct.0, ct.1, &ct.2, "CtrlTable/Table")?;
    imp.ctrl_loc = ct.2.clone();
    if mt.0.len() < 10 {
        return Err(mt.2.err("GeoMass/Masses/Table needs 10 values", ""));
    }
    imp.mass = mt.0[0];
    imp.cg = [mt.0[1], mt.0[2], mt.0[3]];
    imp.inertia = [mt.0[4], mt.0[5], mt.0[6], mt.0[7], mt.0[8], mt.0[9]];
    imp.eye = [
        eye[0].unwrap_or(0.0),
        eye[1].unwrap_or(0.0),
        eye[2].unwrap_or(0.0),
    ];
    for (k, v) in ["S", "B", "MAC"].iter().zip(imp.refs) {
        if v <= 0.0 {
            let l = root
                .get(&format!("Aero/Ref/{k}"))
                .map(|e| e.loc(path))
                .unwrap_or_default();
            return Err(l.err(format!("Aero/Ref/{k} = {v} must be positive"), ""));
        }
    }
    if imp.mass <= 0.0 {
        return Err(mt.2.err(
            "the mass (first value of GeoMass/Masses/Table) must be positive",
            "",
        ));
    }
    check_inertia(&imp.inertia, |_| mt.2.clone())?;
    let ne = ne.unwrap_or(0.0);
    if ne < 0.0 || ne.fract() != 0.0 || ne > MAX_SDSA_ENGINES {
        let l = root
            .get("PowerUnit/Engines/NEng")
            .map(|e| e.loc(path))
            .unwrap_or_default();
        return Err(l.err(format!("NEng = {ne} is not an engine count"), ""));
    }
    let ne = ne as usize;
    if ne > 0 {
        let Some((ep, esize, el)) =
            x.doubles("PowerUnit/Engines/EngProp", "engine positions, NEng x 11")?
        else {
            let (l, m) = x.missing[0].clone();
            return Err(l.err(m, ""));
        };
        if esize.0 != ne || esize.1 < 5 {
            return Err(el.err(
                format!("EngProp is {}x{}, expected {ne}x11", esize.0, esize.1),
                "",
            ));
        }
        let par2 = x.scalar("PowerUnit/Thrust/par2", "thrust table second variable")?;
        let v1 = x.doubles("PowerUnit/Thrust/Val1", "thrust Mach breakpoints")?;
        let v2 = x.doubles("PowerUnit/Thrust/Val2", "thrust throttle breakpoints")?;
        let tt = x.doubles("PowerUnit/Thrust/Table", "thrust table Npar2 x Npar1")?;
        if let Some((l, m)) = x.missing.first().cloned() {
            return Err(l.err(m, ""));
        }
        let (v1, v2, tt) = (
            v1.unwrap_or_default(),
            v2.unwrap_or_default(),
            tt.unwrap_or_default(),
        );
        if !par2.is_some_and(|v| key_eq(v, 1.0)) {
            let l = root
                .get("PowerUnit/Thrust/par2")
                .map(|e| e.loc(path))
                .unwrap_or_default();
            return Err(l.err(
                format!(
                    "thrust table over par2 = {}: fq reads thrust over Mach (par1 0) and throttle (par2 1)",
                    par2.unwrap_or(f64::NAN)
                ),
                "tabulate each engine's thrust over Mach and throttle (fq export sdsa does)",
            ));
        }
        let (nm, nt) = (v1.0.len(), v2.0.len());
        for (v, l) in [(&v1.0, &v1.2), (&v2.0, &v2.2)] {
            if v.windows(2).any(|w| w[0] >= w[1]) {
                return Err(l.err("thrust breakpoints must increase", ""));
            }
        }
        let reshape =
            |vals: &[f64], size: (usize, usize), l: &Loc| -> crate::Result<Vec<Vec<f64>>> {
                if size != (nt, nm) {
                    return Err(l.err(
                        format!(
                            "table is {}x{}, expected {nt}x{nm} (Npar2 x Npar1)",
                            size.0, size.1
                        ),
                        "",
                    ));
                }
                Ok((0..nt)
                    .map(|i| (0..nm).map(|j| vals[j * nt + i]).collect())
                    .collect())
            };
        let common = reshape(&tt.0, tt.1, &tt.2)?;
        for e in 0..ne {
            let g: [f64; 5] = std::array::from_fn(|c| ep[c * ne + e]);
            let base = format!("PowerUnit/Engine{}", e + 1);
            let mut eng = SdsaEngine {
                pos: [g[0], g[1], g[2]],
                pitch_yaw_deg: [g[3], g[4]],
                thrust: common.clone(),
                moment: std::array::from_fn(|_| vec![vec![0.0; nm]; nt]),
            };
            if root.get(&base).is_some() {
                if let Some((v, sz, l)) = x.doubles(&format!("{base}/Thrust"), "engine thrust")? {
                    eng.thrust = reshape(&v, sz, &l)?;
                }
                for (a, ax) in ["MomentX", "MomentY", "MomentZ"].iter().enumerate() {
                    if let Some((v, sz, l)) =
                        x.doubles(&format!("{base}/{ax}"), "engine free moment")?
                    {
                        eng.moment[a] = reshape(&v, sz, &l)?;
                    }
                }
                if let Some((l, m)) = x.missing.first().cloned() {
                    return Err(l.err(m, ""));
                }
            }
            imp.engines.push(eng);
        }
        imp.thrust_mach = v1.0;
        imp.thrust_throttle = v2.0;
    }
    Ok(imp)
}

// --------------------------------------------------------------------------------------
// Grid checks and the generated model

/// One series: sorted breakpoints (0 included) and the increments `[value][alpha][mach][coef]`.
struct Series {
    prop: &'static str,
    has_points: bool,
    values: Vec<f64>,
    inc: Vec<Vec<Vec<[f64; 6]>>>,
}

struct Grid {
    alpha: Vec<f64>,
    mach: Vec<f64>,
    base: Vec<Vec<[f64; 6]>>,
    series: Vec<Series>,
}

/// Refuse an inertia no rigid body has, located in the set: a principal moment (Ixx,
/// Iyy, Izz) that is not positive and finite, or a tensor, products included, that is not
/// positive definite. The generated model's loader would refuse either, but its error
/// points into the generated XML, not at the user's line. `at(i)` locates value `i` of
/// Ixx Iyy Izz Ixy Ixz Iyz.
fn check_inertia(j: &[f64; 6], at: impl Fn(usize) -> Loc) -> crate::Result<()> {
    for (i, k) in ["Ixx", "Iyy", "Izz"].iter().enumerate() {
        if !(j[i] > 0.0 && j[i].is_finite()) {
            return Err(at(i).err(
                format!(
                    "{k} = {} kg m^2: a moment of inertia must be positive",
                    j[i]
                ),
                "give the aircraft's inertia about its CG in body axes",
            ));
        }
    }
    let t = [
        [j[0], -j[3], -j[4]],
        [-j[3], j[1], -j[5]],
        [-j[4], -j[5], j[2]],
    ];
    if !crate::model::mass::positive_definite(&t) {
        return Err(at(4).err(
            format!(
                "the inertia tensor (Ixx {:e}, Iyy {:e}, Izz {:e}, Ixy {:e}, Ixz {:e}, Iyz {:e} kg m^2) is not positive definite: no rigid body has it",
                j[0], j[1], j[2], j[3], j[4], j[5]
            ),
            "check the products of inertia (|Ixz| must be below sqrt(Ixx Izz))",
        ));
    }
    Ok(())
}

fn sorted_unique(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = v.collect();
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| key_eq(*a, *b));
    v
}

fn same(a: &[f64; 6], b: &[f64; 6]) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= 1e-9 * (1.0 + x.abs().max(y.abs())))
}

/// Grid values are the same when they agree to 1e-12 (they come from the same text).
fn key_eq(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs())
}

fn idx(v: &[f64], x: f64) -> Option<usize> {
    v.iter().position(|&y| key_eq(y, x))
}

/// A series row: value, α index, Mach index, coefficients, where.
type SeriesPoint = (f64, usize, usize, [f64; 6], Loc);

#[allow(clippy::too_many_arguments)]
fn series_of<const N: usize>(
    rows: &[([f64; N], Loc)],
    cols: std::ops::Range<usize>,
    names: &[&'static str],
    props: &[&'static str],
    grid_alpha: &[f64],
    grid_mach: &[f64],
    base: &[Vec<[f64; 6]>],
    table: &Loc,
    file_what: &str,
) -> crate::Result<Vec<Series>> {
    let nv = cols.len();
    let mut points: Vec<Vec<SeriesPoint>> = vec![Vec::new(); nv];
    for (r, l) in rows {
        let nz: Vec<usize> = (0..nv).filter(|&k| r[cols.start + k] != 0.0).collect();
        let c: [f64; 6] = std::array::from_fn(|k| r[N - 6 + k]);
        let (Some(i), Some(j)) = (idx(grid_alpha, r[0]), idx(grid_mach, r[1])) else {
            return Err(l.err(
                format!(
                    "alpha {} / Ma {} is not on the grid of the base rows (alpha {:?}, Ma {:?})",
                    r[0], r[1], grid_alpha, grid_mach
                ),
                "every row of a table must lie on one rectangular alpha x Mach grid",
            ));
        };
        match nz.len() {
            0 => {
                if !same(&c, &base[i][j]) {
                    return Err(l.err(
                        format!("{file_what} row with all of {} zero disagrees with the base row at alpha {}, Ma {}", names.join(", "), r[0], r[1]),
                        "a zero row repeats the base coefficients",
                    ));
                }
            }
            1 => {
                let k = nz[0];
                points[k].push((r[cols.start + k], i, j, c, l.clone()));
            }
            _ => {
                return Err(l.err(
                    format!(
                        "more than one of {} is non-zero in this row",
                        names.join(", ")
                    ),
                    "SDSA varies them one at a time",
                ));
            }
        }
    }
    let (na, nm) = (grid_alpha.len(), grid_mach.len());
    let mut out = Vec::new();
    for k in 0..nv {
        let mut values = sorted_unique(points[k].iter().map(|p| p.0).chain(std::iter::once(0.0)));
        if values.len() < 2 {
            values.push(values[0] + 1.0);
        }
        let mut inc: Vec<Vec<Vec<Option<[f64; 6]>>>> = vec![vec![vec![None; nm]; na]; values.len()];
        for (v, i, j, c, l) in &points[k] {
            let vi = idx(&values, *v).unwrap_or(0);
            let d: [f64; 6] = std::array::from_fn(|q| c[q] - base[*i][*j][q]);
            if let Some(old) = inc[vi][*i][*j]
                && !same(&old, &d)
            {
                return Err(l.err(
                    format!(
                        "a second, different row for {} = {v} at alpha {}, Ma {}",
                        names[k], grid_alpha[*i], grid_mach[*j]
                    ),
                    "",
                ));
            }
            inc[vi][*i][*j] = Some(d);
        }
        let zero_i = idx(&values, 0.0);
        let has_points = !points[k].is_empty();
        let mut full = Vec::new();
        for (vi, plane) in inc.iter().enumerate() {
            let mut p2 = Vec::new();
            for (i, row) in plane.iter().enumerate() {
                let mut r2 = Vec::new();
                for (j, c) in row.iter().enumerate() {
                    match c {
                        Some(c) => r2.push(*c),
                        None if Some(vi) == zero_i || !has_points => r2.push([0.0; 6]),
                        None => {
                            let v = values[vi];
                            // located at the first row of that series value
                            let at = points[k]
                                .iter()
                                .find(|p| key_eq(p.0, v))
                                .map(|p| &p.4)
                                .unwrap_or(table);
                            return Err(at.err(
                                format!(
                                    "no row for {} = {v} at alpha {}, Ma {}: the {file_what} grid is not rectangular",
                                    names[k], grid_alpha[i], grid_mach[j]
                                ),
                                "every series value needs a row at every alpha and Mach of the base grid",
                            ));
                        }
                    }
                }
                p2.push(r2);
            }
            full.push(p2);
        }
        out.push(Series {
            prop: props[k],
            has_points,
            values,
            inc: full,
        });
    }
    Ok(out)
}

fn grid(imp: &Imported) -> crate::Result<Grid> {
    let base_rows: Vec<&([f64; 12], Loc)> = imp
        .aero
        .iter()
        .filter(|(r, _)| r[2] == 0.0 && r[3] == 0.0 && r[4] == 0.0 && r[5] == 0.0)
        .collect();
    if base_rows.is_empty() {
        return Err(imp.aero_loc.err(
            "no base rows (beta = q = p = r = 0) in the aerodynamic table",
            "the table needs a row with beta = q = p = r = 0 at every alpha and Mach",
        ));
    }
    let alpha = sorted_unique(base_rows.iter().map(|r| r.0[0]));
    let mach = sorted_unique(base_rows.iter().map(|r| r.0[1]));
    let (na, nm) = (alpha.len(), mach.len());
    let mut base: Vec<Vec<Option<[f64; 6]>>> = vec![vec![None; nm]; na];
    for (r, l) in &base_rows {
        let (i, j) = (
            idx(&alpha, r[0]).unwrap_or(0),
            idx(&mach, r[1]).unwrap_or(0),
        );
        let c: [f64; 6] = std::array::from_fn(|k| r[6 + k]);
        if let Some(old) = base[i][j]
            && !same(&old, &c)
        {
            return Err(l.err(
                format!(
                    "a second, different base row at alpha {}, Ma {}",
                    r[0], r[1]
                ),
                "",
            ));
        }
        base[i][j] = Some(c);
    }
    let mut b2 = Vec::new();
    for (i, row) in base.iter().enumerate() {
        let mut r2 = Vec::new();
        for (j, c) in row.iter().enumerate() {
            r2.push(c.ok_or_else(|| {
                // located at a row of the same alpha and Mach (or alpha), else the table
                let at = imp
                    .aero
                    .iter()
                    .find(|(r, _)| key_eq(r[0], alpha[i]) && key_eq(r[1], mach[j]))
                    .or_else(|| imp.aero.iter().find(|(r, _)| key_eq(r[0], alpha[i])))
                    .map(|x| &x.1)
                    .unwrap_or(&imp.aero_loc);
                at.err(
                    format!(
                        "no base row (beta = q = p = r = 0) at alpha {}, Ma {}: the grid is not rectangular",
                        alpha[i], mach[j]
                    ),
                    "give a base row at every combination of the alpha and Mach values used",
                )
            })?);
        }
        b2.push(r2);
    }
    let mut series = series_of::<12>(
        &imp.aero,
        2..6,
        &["beta", "q", "p", "r"],
        &[
            "aero/beta-deg",
            "aero/fq-sdsa/qhat",
            "aero/fq-sdsa/phat",
            "aero/fq-sdsa/rhat",
        ],
        &alpha,
        &mach,
        &b2,
        &imp.aero_loc,
        "aerodynamic table",
    )?;
    if imp.ctrl.is_empty() {
        return Err(imp.ctrl_loc.err(
            "the control table has no rows: fq needs the elevator, rudder and aileron effects to trim",
            "give rows varying elevator, rudder and aileron one at a time",
        ));
    }
    series.extend(series_of::<11>(
        &imp.ctrl,
        2..5,
        &["elevator", "rudder", "aileron"],
        &[
            "fcs/elevator-cmd-norm",
            "fcs/rudder-cmd-norm",
            "fcs/aileron-cmd-norm",
        ],
        &alpha,
        &mach,
        &b2,
        &imp.ctrl_loc,
        "control table",
    )?);
    for s in series.iter().skip(4) {
        if !s.has_points {
            let name = s
                .prop
                .trim_start_matches("fcs/")
                .trim_end_matches("-cmd-norm");
            return Err(imp.ctrl_loc.err(
                format!("no rows for the {name} in the control table"),
                "vary each of elevator, rudder and aileron in the control table",
            ));
        }
    }
    if let Some((c, locs)) = &imp.counts {
        let count = |k: usize| {
            series[k]
                .values
                .iter()
                .filter(|v| **v != 0.0 && series[k].has_points)
                .count()
        };
        // series order: beta q p r elevator rudder aileron
        let real = [
            na,
            nm,
            count(0),
            count(1),
            count(2),
            count(3),
            count(4),
            count(6),
            count(5),
        ];
        let declared = [
            c.alpha, c.mach, c.beta, c.q, c.p, c.r, c.elevator, c.aileron, c.rudder,
        ];
        let names = [
            "NAlpha",
            "NMach",
            "Nbeta",
            "Nq",
            "Np",
            "Nr",
            "NElevator",
            "NAileron",
            "NRudder",
        ];
        for k in 0..9 {
            // counts that include the zero value (as CEASIOMpy writes them) are accepted too
            if declared[k] != real[k] && !(k >= 2 && declared[k] == real[k] + 1) {
                return Err(locs[k].err(
                    format!(
                        "{} = {} but the tables hold {} value(s)",
                        names[k], declared[k], real[k]
                    ),
                    "make the count agree with the rows",
                ));
            }
        }
    }
    Ok(Grid {
        alpha,
        mach,
        base: b2,
        series,
    })
}

fn pad(v: &[f64]) -> Vec<f64> {
    let mut v = v.to_vec();
    if v.len() == 1 {
        v.push(v[0] + 1.0);
    }
    v
}

/// A 2-D α × Mach `<tableData>` body (padded to two breakpoints per axis).
fn table2(o: &mut String, alpha: &[f64], mach: &[f64], f: &dyn Fn(usize, usize) -> f64) {
    let (pa, pm) = (pad(alpha), pad(mach));
    let _ = write!(o, "\n      ");
    for m in &pm {
        let _ = write!(o, " {}", super::sdsa::num(*m));
    }
    for (i, a) in pa.iter().enumerate() {
        let _ = write!(o, "\n      {}", super::sdsa::num(*a));
        for j in 0..pm.len() {
            let _ = write!(o, " {:e}", f(i.min(alpha.len() - 1), j.min(mach.len() - 1)));
        }
    }
    o.push('\n');
}

fn table_mach(o: &mut String, x: &[f64], v: &[f64]) {
    let (px, n) = (pad(x), x.len());
    let _ = write!(
        o,
        "<table><independentVar lookup=\"row\">velocities/mach</independentVar><tableData>"
    );
    for (i, m) in px.iter().enumerate() {
        let _ = write!(o, "\n {} {:e}", super::sdsa::num(*m), v[i.min(n - 1)]);
    }
    let _ = write!(o, "\n</tableData></table>");
}

/// Escape text for the generated JSBSim XML (content and attributes).
pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The equivalent JSBSim FDM text of a checked set.
fn generate(imp: &Imported, g: &Grid) -> String {
    let mut o = String::new();
    let rp = imp.ref_point;
    let body_to_struct = |b: [f64; 3]| [rp[0] - b[0], rp[1] + b[1], rp[2] - b[2]];
    let inch = |p: [f64; 3]| {
        format!(
            "<x>{:e}</x><y>{:e}</y><z>{:e}</z>",
            p[0] / IN,
            p[1] / IN,
            p[2] / IN
        )
    };
    let _ = writeln!(o, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        o,
        "<!-- generated by fq from the SDSA set {}; not meant for editing -->",
        esc(&imp.path.display().to_string()).replace("--", "-")
    );
    let _ = writeln!(
        o,
        "<fdm_config name=\"{}\" version=\"2.0\" release=\"fq-sdsa\">",
        esc(&imp.name)
    );
    let [s, b, c] = imp.refs;
    let _ = writeln!(
        o,
        "<metrics><wingarea unit=\"FT2\">{:e}</wingarea><wingspan unit=\"FT\">{:e}</wingspan><chord unit=\"FT\">{:e}</chord>",
        s / (FT * FT),
        b / FT,
        c / FT
    );
    let _ = writeln!(
        o,
        "<location name=\"AERORP\" unit=\"IN\">{}</location>",
        inch(rp)
    );
    let _ = writeln!(
        o,
        "<location name=\"EYEPOINT\" unit=\"IN\">{}</location></metrics>",
        inch(body_to_struct(imp.eye))
    );
    let j = imp.inertia;
    let sl = SLUG * FT * FT;
    let _ = writeln!(
        o,
        "<mass_balance><ixx unit=\"SLUG*FT2\">{:e}</ixx><iyy unit=\"SLUG*FT2\">{:e}</iyy><izz unit=\"SLUG*FT2\">{:e}</izz><ixy unit=\"SLUG*FT2\">{:e}</ixy><ixz unit=\"SLUG*FT2\">{:e}</ixz><iyz unit=\"SLUG*FT2\">{:e}</iyz>",
        j[0] / sl,
        j[1] / sl,
        j[2] / sl,
        j[3] / sl,
        -j[4] / sl,
        j[5] / sl
    );
    let _ = writeln!(
        o,
        "<emptywt unit=\"LBS\">{:e}</emptywt><location name=\"CG\" unit=\"IN\">{}</location></mass_balance>",
        imp.mass / LBM,
        inch(body_to_struct(imp.cg))
    );
    let _ = writeln!(o, "<propulsion>");
    for (e, eng) in imp.engines.iter().enumerate() {
        let _ = writeln!(
            o,
            "<engine name=\"sdsa-engine-{}\"><turbine_engine name=\"sdsa-engine-{}\"><milthrust unit=\"LBS\">1</milthrust>",
            e + 1,
            e + 1
        );
        let _ = write!(
            o,
            "<function name=\"IdleThrust\"><table><independentVar lookup=\"row\">fcs/throttle-pos-norm[{e}]</independentVar><independentVar lookup=\"column\">velocities/mach</independentVar><tableData>"
        );
        table2(&mut o, &imp.thrust_throttle, &imp.thrust_mach, &|i, jm| {
            eng.thrust[i][jm] / LBF
        });
        let _ = writeln!(
            o,
            "</tableData></table></function><function name=\"MilThrust\"><value>0</value></function></turbine_engine>"
        );
        let _ = writeln!(
            o,
            "<thruster name=\"direct\"><location unit=\"IN\">{}</location><orient unit=\"DEG\"><roll>0</roll><pitch>{:e}</pitch><yaw>{:e}</yaw></orient><direct name=\"direct\"/></thruster></engine>",
            inch(body_to_struct(eng.pos)),
            eng.pitch_yaw_deg[0],
            eng.pitch_yaw_deg[1]
        );
    }
    let _ = writeln!(o, "</propulsion>");
    let _ = writeln!(o, "<aerodynamics>");
    for (n, rate, k) in [
        ("qhat", "velocities/q-aero-rad_sec", "aero/ci2vel"),
        ("phat", "velocities/p-aero-rad_sec", "aero/bi2vel"),
        ("rhat", "velocities/r-aero-rad_sec", "aero/bi2vel"),
        ("adhat", "aero/alphadot-rad_sec", "aero/ci2vel"),
        ("bdhat", "aero/betadot-rad_sec", "aero/bi2vel"),
    ] {
        let _ = writeln!(
            o,
            "<function name=\"aero/fq-sdsa/{n}\"><product><property>{rate}</property><property>{k}</property></product></function>"
        );
    }
    let axes = [
        ("LIFT", 0, "", 0, "adhat"),
        ("DRAG", 1, "", 1, "adhat"),
        (
            "PITCH",
            2,
            "<property>metrics/cbarw-ft</property>",
            2,
            "adhat",
        ),
        ("SIDE", 3, "", 3, "bdhat"),
        ("ROLL", 4, "<property>metrics/bw-ft</property>", 4, "bdhat"),
        ("YAW", 5, "<property>metrics/bw-ft</property>", 5, "bdhat"),
    ];
    for (axis, k, len, pk, rate) in axes {
        let _ = writeln!(
            o,
            "<axis name=\"{axis}\"><function name=\"aero/fq-sdsa/{}\"><product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property>{len}<sum>",
            super::sdsa::COEFFS[k]
        );
        let _ = write!(
            o,
            "<table><independentVar lookup=\"row\">aero/alpha-deg</independentVar><independentVar lookup=\"column\">velocities/mach</independentVar><tableData>"
        );
        table2(&mut o, &g.alpha, &g.mach, &|i, j| g.base[i][j][k]);
        let _ = writeln!(o, "</tableData></table>");
        for s in &g.series {
            let _ = write!(
                o,
                "<table><independentVar lookup=\"row\">aero/alpha-deg</independentVar><independentVar lookup=\"column\">velocities/mach</independentVar><independentVar lookup=\"table\">{}</independentVar>",
                s.prop
            );
            for (vi, v) in s.values.iter().enumerate() {
                let _ = write!(o, "<tableData breakPoint=\"{}\">", super::sdsa::num(*v));
                table2(&mut o, &g.alpha, &g.mach, &|i, j| s.inc[vi][i][j][k]);
                let _ = write!(o, "</tableData>");
            }
            let _ = writeln!(o, "</table>");
        }
        let t = &imp.prim[pk];
        if !t.x.is_empty() {
            let _ = write!(o, "<product><property>aero/fq-sdsa/{rate}</property>");
            table_mach(&mut o, &t.x, &t.v);
            let _ = writeln!(o, "</product>");
        }
        let _ = writeln!(o, "<value>0</value></sum></product></function>");
        // engines' free moments (lbf ft), body axes: ROLL x, PITCH y, YAW z
        if let Some(a) = ["ROLL", "PITCH", "YAW"].iter().position(|x| *x == axis) {
            for (e, eng) in imp.engines.iter().enumerate() {
                // rounding residue of r x F (a jet's thrust has no free moment)
                if eng.moment[a].iter().flatten().all(|v| v.abs() < 1e-6) {
                    continue;
                }
                let _ = write!(
                    o,
                    "<function name=\"aero/fq-sdsa/engine{}-moment-{a}\"><table><independentVar lookup=\"row\">fcs/throttle-pos-norm[{e}]</independentVar><independentVar lookup=\"column\">velocities/mach</independentVar><tableData>",
                    e + 1
                );
                table2(&mut o, &imp.thrust_throttle, &imp.thrust_mach, &|i, jm| {
                    eng.moment[a][i][jm] / (LBF * FT)
                });
                let _ = writeln!(o, "</tableData></table></function>");
            }
        }
        let _ = writeln!(o, "</axis>");
    }
    let _ = writeln!(o, "</aerodynamics>\n</fdm_config>");
    o
}

/// Check a read set and build the table model.
pub fn build(imp: &Imported) -> crate::Result<Aircraft> {
    let g = grid(imp)?;
    let text = generate(imp, &g);
    let vpath = imp.path.clone();
    let mut ac = Aircraft::from_xml_str(&text, &vpath).map_err(|e| {
        crate::Error::Internal(format!(
            "fq's generated model of the SDSA set {} did not load (a bug in fq, please report it): {e}",
            imp.path.display()
        ))
    })?;
    ac.notes.retain(|n| !n.contains("turbine"));
    ac.notes.extend(imp.notes.iter().cloned());
    ac.notes.push(format!(
        "table model of the SDSA set {} ({} alpha x {} Mach; coefficients interpolated linearly, clamped at the ends)",
        imp.path.display(),
        g.alpha.len(),
        g.mach.len()
    ));
    let _ = DEG;
    Ok(ac)
}
