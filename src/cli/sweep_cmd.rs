//! `fq sweep`: the whole chain over an altitude × speed grid; `fq sweep merge` joins shards.
use super::condition::{self, ConditionArgs};
use crate::criteria::{AircraftClass, Category, CriteriaSet, FlightPhase};
use crate::pipeline::{self, ClassRequest};
use crate::sweep::{self, SweepMeta, grid, output};
use crate::trim::{Lateral, Manoeuvre, TrimSpec};
use std::ffi::OsString;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// Arguments of `fq sweep`: parsed in two stages, since `fq sweep MODEL …` and
/// `fq sweep merge DIR…` share the subcommand name.
#[derive(Debug, Clone, clap::Args)]
#[command(disable_help_flag = true)]
pub struct SweepArgs {
    /// `MODEL --alt START:STOP:STEP<unit> --speed START:STOP:STEP<unit> --out DIR [options]`,
    /// or `merge DIR… --out DIR`; `fq sweep --help` lists every option.
    #[arg(
        trailing_var_arg = true,
        allow_hyphen_values = true,
        value_name = "ARGS"
    )]
    pub args: Vec<OsString>,
}

/// `fq sweep MODEL …`.
#[derive(Debug, Clone, clap::Parser)]
#[command(
    name = "fq sweep",
    about = "The whole chain (trim, linearise, modes, criteria, statics) over an altitude × speed grid: Level maps, points.csv, sweep.json and index.html in --out.",
    after_help = "Ranges: START:STOP:STEP<unit>, the unit after the last number applies to the whole range; STOP is included when it falls on the grid.\n\nExit codes: 0 every trimmed point at Level 1 (or at --require); 1 some point is worse; 2 error (bad input, or no point trims).\n\nSharding: fq sweep … --shard I/N --out part-I on N machines, then fq sweep merge part-* --out DIR gives exactly the unsharded output."
)]
pub struct SweepCli {
    /// The grid and the options of every point.
    #[command(flatten)]
    pub run: SweepRunArgs,
}

/// `fq sweep merge …`.
#[derive(Debug, Clone, clap::Parser)]
#[command(name = "fq sweep merge")]
pub struct MergeCli {
    /// What to merge.
    #[command(flatten)]
    pub merge: MergeArgs,
}

/// Arguments of `fq sweep merge`.
#[derive(Debug, Clone, clap::Args)]
pub struct MergeArgs {
    /// Shard directories (or their shard.json files), all N of them.
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Output directory (written whole, atomically).
    #[arg(long)]
    pub out: PathBuf,
}

/// Arguments of a sweep run.
#[derive(Debug, Clone, clap::Args)]
pub struct SweepRunArgs {
    /// Model and condition options; `--alt` and `--speed` take ranges `START:STOP:STEP<unit>`
    /// (0:14000:140m, 0:45000:500ft; 100:240:1.4m/s, 0.3:0.795:0.005M, 150:320:5kcas);
    /// `--mass` and `--cg-x` may take comma lists (one map set per loading).
    #[command(flatten)]
    pub condition: ConditionArgs,
    /// Aircraft class: I, II, II-L, II-C, III, IV (default: inferred from the mass).
    #[arg(long)]
    pub class: Option<String>,
    /// Flight phase: cruise, climb, takeoff, approach, landing, combat, ... (sets the category).
    #[arg(long)]
    pub phase: Option<String>,
    /// Flight-phase category A, B or C (default B, or from --phase).
    #[arg(long)]
    pub category: Option<String>,
    /// Criteria file (default: the built-in criteria/mil-f-8785c.toml).
    #[arg(long)]
    pub criteria: Option<PathBuf>,
    /// Exit 1 when any trimmed point has a requirement worse than this Level.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(1..=3))]
    pub require: u8,
    /// Output directory (required; written whole, atomically).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Compute only the I-th of N interleaved parts of the grid (rows of altitude
    /// r with r mod N = I), writing shard.json for `fq sweep merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Keep each point's linear matrices in sweep.json.
    #[arg(long)]
    pub matrices: bool,
    /// Run grids of more than 10^6 points.
    #[arg(long)]
    pub force: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Uncertain inputs (TOML, as `fq assess --uncertainty`): adds a P(Level 1) map and
    /// uncertainty.csv, from --samples samples at every trimmed point.
    #[arg(long)]
    pub uncertainty: Option<PathBuf>,
    /// Samples per point with --uncertainty.
    #[arg(long, default_value_t = 200)]
    pub samples: usize,
    /// Random seed with --uncertainty.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// A gains file (`fq-sas-gains/1`, written by `fq sas --out`): close its loops at
    /// every point, the same gains everywhere. The maps, points.csv and sweep.json are
    /// then the augmented aircraft's, with the bare Level beside them
    /// (`level_overall_bare.svg`, `bare_overall_level`); the exit code follows the
    /// augmented aircraft.
    #[arg(long, value_name = "GAINS.toml")]
    pub sas: Option<PathBuf>,
}

fn usage(m: impl Into<String>) -> crate::Error {
    crate::Error::Usage(m.into())
}

fn parse_shard(s: &str) -> crate::Result<(usize, usize)> {
    let bad = || {
        usage(format!(
            "--shard {s}: expected I/N with 0 <= I < N, e.g. 3/32"
        ))
    };
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let i: usize = i.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if n == 0 || i >= n || n > 100_000 {
        return Err(bad());
    }
    Ok((i, n))
}

/// The command that makes the whole (unsharded) sweep: the arguments without
/// `--shard`, `--out` and `--threads`.
fn canonical_command(args: &[OsString]) -> String {
    let mut out = vec!["fq".to_string()];
    let mut skip = false;
    for a in args.iter().skip(1) {
        let s = a.to_string_lossy().to_string();
        if skip {
            skip = false;
            continue;
        }
        if ["--shard", "--out", "--threads"].contains(&s.as_str()) {
            skip = true;
            continue;
        }
        if ["--shard=", "--out=", "--threads="]
            .iter()
            .any(|p| s.starts_with(p))
        {
            continue;
        }
        let quoted =
            if s.is_empty() || s.contains(|c: char| c.is_whitespace() || "'\"$`\\".contains(c)) {
                format!("'{}'", s.replace('\'', "'\\''"))
            } else {
                s
            };
        out.push(quoted);
    }
    out.join(" ")
}

fn describe_trim(spec: &TrimSpec) -> String {
    let mut s = match spec.manoeuvre {
        Manoeuvre::Straight if spec.gamma.abs() > 0.0 => format!(
            "straight, flight-path angle {} deg",
            spec.gamma.to_degrees()
        ),
        Manoeuvre::Straight => "straight and level".to_string(),
        Manoeuvre::Turn { bank, rate: None } => {
            format!("steady coordinated turn, bank {} deg", bank.to_degrees())
        }
        Manoeuvre::Turn {
            bank,
            rate: Some(w),
        } => format!(
            "steady turn, bank {} deg, turn rate {} deg/s, sideslip balancing the side force",
            bank.to_degrees(),
            w.to_degrees()
        ),
        Manoeuvre::TurnRate { rate } => format!(
            "steady coordinated turn, turn rate {} deg/s",
            rate.to_degrees()
        ),
        Manoeuvre::TurnLoadFactor { load_factor } => {
            format!("steady coordinated turn at {load_factor} g")
        }
        Manoeuvre::Pullup { load_factor } => format!("symmetric pull-up at {load_factor} g"),
    };
    match spec.lateral {
        Lateral::Bank(b) if b.abs() > 0.0 => {
            s.push_str(&format!(", bank held {} deg", b.to_degrees()))
        }
        Lateral::Sideslip(b) => s.push_str(&format!(", sideslip held {} deg", b.to_degrees())),
        _ => {}
    }
    if !spec.engines_out.is_empty() {
        let e: Vec<String> = spec
            .engines_out
            .iter()
            .map(|e| (e + 1).to_string())
            .collect();
        s.push_str(&format!(", engine(s) {} out", e.join(", ")));
    }
    if spec.controls.flaps > 0.0 {
        s.push_str(&format!(", flaps {}", spec.controls.flaps));
    }
    if spec.controls.gear > 0.0 {
        s.push_str(", gear down");
    }
    s
}

fn split_list(s: &Option<String>) -> Vec<Option<String>> {
    match s {
        None => vec![None],
        Some(s) => s.split(',').map(|x| Some(x.trim().to_string())).collect(),
    }
}

fn sanitize(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '.' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Run `fq sweep` (or `fq sweep merge`).
pub fn run(a: &SweepArgs, raw_args: &[OsString]) -> crate::Result<i32> {
    use clap::Parser;
    let parsed = if a.args.first().is_some_and(|x| x == "merge") {
        MergeCli::try_parse_from(&a.args).map(|m| Err(m.merge))
    } else {
        let mut v = vec![OsString::from("fq sweep")];
        v.extend(a.args.iter().cloned());
        SweepCli::try_parse_from(v).map(Ok)
    };
    match parsed {
        Err(e) => {
            let code = if e.use_stderr() {
                super::EXIT_ERROR
            } else {
                super::EXIT_OK
            };
            let _ = e.print();
            Ok(code)
        }
        Ok(Err(m)) => merge(&m),
        Ok(Ok(cli)) => run_sweep(&cli.run, raw_args),
    }
}

fn run_sweep(r: &SweepRunArgs, raw_args: &[OsString]) -> crate::Result<i32> {
    let c = &r.condition;
    let out = r
        .out
        .clone()
        .ok_or_else(|| usage("fq sweep needs --out DIR for its maps and tables"))?;
    let alt = c.alt.as_deref().ok_or_else(|| {
        usage("fq sweep needs --alt START:STOP:STEP<unit>, e.g. --alt 0:14000:140m")
    })?;
    let speed = c.speed.as_deref().ok_or_else(|| {
        usage("fq sweep needs --speed START:STOP:STEP<unit>, e.g. --speed 100:240:1.4m/s")
    })?;
    if c.ic.is_some() {
        return Err(usage(
            "--ic gives one condition; a sweep takes --alt and --speed ranges",
        ));
    }
    if c.climb_rate.is_some() {
        return Err(usage(
            "--climb-rate gives a different flight-path angle at every speed; use --gamma in a sweep",
        ));
    }
    let g = grid::parse(alt, speed, r.force).map_err(usage)?;
    let unc = match &r.uncertainty {
        Some(p) => {
            if r.shard.is_some() {
                return Err(usage(
                    "--uncertainty with --shard is not supported yet: run the sweep unsharded",
                ));
            }
            if r.samples == 0 || r.samples > 1_000_000 {
                return Err(usage("--samples must be between 1 and 1 000 000"));
            }
            Some(crate::uncertainty::UncertaintySpec::load(p)?)
        }
        None => None,
    };
    let shard = r.shard.as_deref().map(parse_shard).transpose()?;
    let sas = match &r.sas {
        Some(f) => {
            if unc.is_some() {
                return Err(usage(
                    "--sas with --uncertainty is not supported: the uncertainty samples are of the bare aircraft",
                ));
            }
            let (lags, gains) = super::sas_cmd::read_gains_file(f, "--sas")?;
            Some(sweep::SweepSas {
                gains_file: f.display().to_string(),
                lags,
                gains,
            })
        }
        None => None,
    };
    let criteria = match &r.criteria {
        Some(p) => CriteriaSet::load(p)?,
        None => CriteriaSet::default_mil_f_8785c()?,
    };
    let req = ClassRequest {
        class: r.class.as_deref().map(AircraftClass::parse).transpose()?,
        category: r.category.as_deref().map(Category::parse).transpose()?,
        phase: r.phase.as_deref().map(FlightPhase::parse).transpose()?,
    };
    let masses = split_list(&c.mass);
    let cgs = split_list(&c.cg_x);
    let loadings: Vec<(Option<String>, Option<String>)> = masses
        .iter()
        .flat_map(|m| cgs.iter().map(move |x| (m.clone(), x.clone())))
        .collect();
    if shard.is_some() && loadings.len() > 1 {
        return Err(usage(
            "--shard runs one loading: give a single --mass and --cg-x per sharded sweep",
        ));
    }
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(n) = r.threads {
            if n == 0 || n > 4096 {
                return Err(usage("--threads must be between 1 and 4096"));
            }
            b = b.num_threads(n);
        }
        b.build()
            .map_err(|e| usage(format!("cannot start the worker threads: {e}")))?
    };
    let command = canonical_command(raw_args);
    let started = std::time::Instant::now();
    let mut files: Vec<(String, Vec<Vec<u8>>)> = Vec::new();
    let mut worst: Option<u8> = None;
    let mut any_trimmed = false;
    let mut lines = Vec::new();
    let mut index_links = Vec::new();
    for (k, (mass, cg)) in loadings.iter().enumerate() {
        let mut cargs = c.clone();
        cargs.mass = mass.clone();
        cargs.cg_x = cg.clone();
        // the base spec: options of every point, at the grid's first point
        cargs.alt = Some(format!("{}m", g.altitude.values_si[0]));
        cargs.speed = Some(format!("{}{}", g.speed.values[0], g.speed.unit));
        let ac = condition::load_model(&cargs)?;
        let (base, _) = condition::trim_spec(&cargs, &ac)?;
        let ctx = condition::context(&cargs, &ac)?;
        let (_, _, classification) = pipeline::classify(&ac, &req);
        let meta = SweepMeta {
            command: command.clone(),
            model_path: c.model.display().to_string(),
            model_name: ac.name.clone(),
            mass_kg: ac.mass.mass,
            cg_m: ac.mass.cg,
            grid: g.clone(),
            classification,
            criteria_file: r.criteria.as_ref().map(|p| p.display().to_string()),
            trim_type: describe_trim(&base),
            require: r.require,
            matrices: r.matrices,
            sas: sas.clone(),
        };
        let n_rows = sweep::shard_rows(g.altitude.values.len(), shard).len();
        let total = (n_rows * g.speed.values.len()) as u64;
        let bar = if std::io::stderr().is_terminal() {
            let b = indicatif::ProgressBar::new(total);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} points, {per_sec}, {eta} left",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            Some(b)
        } else {
            None
        };
        let tick = |n: usize| {
            if let Some(b) = &bar {
                b.set_position(n as u64);
            }
        };
        let raw = pool.install(|| sweep::compute(&ctx, &meta, &base, shard, &tick));
        if let Some(b) = &bar {
            b.finish_and_clear();
        }
        let prefix = if loadings.len() > 1 {
            let label = format!(
                "mass_{}_cg-x_{}",
                mass.as_deref()
                    .map(sanitize)
                    .unwrap_or_else(|| "model".into()),
                cg.as_deref()
                    .map(sanitize)
                    .unwrap_or_else(|| "model".into())
            );
            index_links.push((
                label.clone(),
                format!("{:.0} kg, CG x {:.3} m", ac.mass.mass, ac.mass.cg[0]),
            ));
            format!("{label}/")
        } else {
            String::new()
        };
        if shard.is_some() {
            lines.push(format!(
                "fq sweep shard {}: {} of {} points computed",
                r.shard.as_deref().unwrap_or(""),
                raw.points.len(),
                g.len()
            ));
            files.push((
                format!("{prefix}shard.json"),
                vec![output::shard_json(&raw).into_bytes()],
            ));
            any_trimmed = true;
            continue;
        }
        let t_compute = started.elapsed();
        // grading and rendering on the pool too (--threads)
        let s = pool.install(|| sweep::finish(raw, &criteria))?;
        let su = match &unc {
            Some(u) => Some(sweep_uncertainty(
                &s,
                &ac,
                ctx.gravity,
                &base,
                &criteria,
                &req,
                u,
                r,
                &pool,
            )?),
            None => None,
        };
        let t_finish = started.elapsed();
        any_trimmed |= s.n_trimmed() > 0;
        worst = worst.max(s.worst_level());
        lines.push(summary_line(&s));
        for (name, parts) in pool.install(|| output::files_with_parts(&s, &criteria, su.as_ref())) {
            files.push((format!("{prefix}{name}"), parts));
        }
        if std::env::var_os("FQ_SWEEP_TIMING").is_some() {
            let st = crate::sweep::stage_time::seconds();
            let parts: Vec<String> = crate::sweep::stage_time::NAMES
                .iter()
                .zip(st)
                .map(|(n, s)| format!("{n} {s:.3}"))
                .collect();
            errln!("timing: thread time by stage, s: {}", parts.join(", "));
            errln!(
                "timing: compute {:.3} s, track+grade {:.3} s, render {:.3} s",
                t_compute.as_secs_f64(),
                (t_finish - t_compute).as_secs_f64(),
                (started.elapsed() - t_finish).as_secs_f64()
            );
        }
        if k + 1 == loadings.len() {
            // The last sweep is not needed again: leave its many small allocations to
            // the process's exit instead of freeing them one by one (a tenth of a
            // second on a 10^4-point grid).
            std::mem::forget(s);
        }
    }
    if loadings.len() > 1 && shard.is_none() {
        files.push((
            "index.html".into(),
            vec![loadings_index(&command, &index_links).into_bytes()],
        ));
    }
    pool.install(|| output::write_dir_atomic_parts(&out, &files))?;
    for l in &lines {
        outln!("{l}");
    }
    outln!(
        "wrote {} ({} files) in {:.2} s",
        out.display(),
        files.len(),
        started.elapsed().as_secs_f64()
    );
    if shard.is_some() {
        return Ok(super::EXIT_OK);
    }
    exit_code(any_trimmed, worst, r.require)
}

fn exit_code(any_trimmed: bool, worst: Option<u8>, require: u8) -> crate::Result<i32> {
    if !any_trimmed {
        return Err(usage(
            "no point of the grid trims: see points.csv and index.html in the output for the reasons",
        ));
    }
    Ok(if worst.unwrap_or(4) <= require {
        super::EXIT_OK
    } else {
        super::EXIT_WORSE
    })
}

fn summary_line(s: &sweep::Sweep) -> String {
    let mut counts = [0usize; 5];
    for p in &s.points {
        if let Some(l) = p.overall_level() {
            counts[l.min(4) as usize] += 1;
        }
    }
    let lv: Vec<String> = (1..=4)
        .filter(|&l| counts[l] > 0)
        .map(|l| {
            if l == 4 {
                format!("worse than 3 at {}", counts[l])
            } else {
                format!("Level {l} at {}", counts[l])
            }
        })
        .collect();
    format!(
        "fq sweep {}: {} x {} = {} points, {} trimmed; overall {}",
        s.meta.model_name,
        s.meta.grid.altitude.values.len(),
        s.meta.grid.speed.values.len(),
        s.points.len(),
        s.n_trimmed(),
        if lv.is_empty() {
            "no Level".to_string()
        } else {
            lv.join(", ")
        }
    )
}

fn loadings_index(command: &str, links: &[(String, String)]) -> String {
    let esc = crate::sweep::html::esc;
    let mut s = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>fq sweep: loadings</title></head><body>\n<h1>fq sweep: one map set per loading</h1>\n<ul>\n",
    );
    for (dir, what) in links {
        s.push_str(&format!(
            "<li><a href=\"{}/index.html\">{}</a>: {}</li>\n",
            esc(dir),
            esc(dir),
            esc(what)
        ));
    }
    s.push_str(&format!(
        "</ul>\n<pre>{}</pre>\n</body></html>\n",
        esc(command)
    ));
    s
}

fn read_shard(p: &Path) -> crate::Result<sweep::RawSweep> {
    let file = if p.is_dir() {
        p.join("shard.json")
    } else {
        p.to_path_buf()
    };
    let text = super::condition::read_input_text(&file, "fq sweep merge")?;
    let raw: sweep::RawSweep = serde_json::from_str(&text).map_err(|e| {
        usage(format!(
            "{}:{}:{}: not an fq sweep shard: {e}",
            file.display(),
            e.line(),
            e.column()
        ))
    })?;
    if raw.schema_version != sweep::SHARD_SCHEMA_VERSION {
        return Err(usage(format!(
            "{}: schema {} is not {}",
            file.display(),
            raw.schema_version,
            sweep::SHARD_SCHEMA_VERSION
        )));
    }
    Ok(raw)
}

fn merge(m: &MergeArgs) -> crate::Result<i32> {
    let shards = m
        .shards
        .iter()
        .map(|p| read_shard(p))
        .collect::<crate::Result<Vec<_>>>()?;
    let raw = sweep::merge(shards)?;
    let criteria = match &raw.meta.criteria_file {
        Some(p) => CriteriaSet::load(Path::new(p))?,
        None => CriteriaSet::default_mil_f_8785c()?,
    };
    let require = raw.meta.require;
    let s = sweep::finish(raw, &criteria)?;
    let files = output::files(&s, &criteria);
    output::write_dir_atomic(&m.out, &files)?;
    outln!("{}", summary_line(&s));
    outln!("wrote {} ({} files)", m.out.display(), files.len());
    exit_code(s.n_trimmed() > 0, s.worst_level(), require)
}

/// Run the uncertainty study at every trimmed point of a sweep.
#[allow(clippy::too_many_arguments)]
fn sweep_uncertainty(
    s: &sweep::Sweep,
    ac: &crate::model::Aircraft,
    gravity: crate::eom::Gravity,
    base: &TrimSpec,
    criteria: &CriteriaSet,
    req: &ClassRequest,
    u: &crate::uncertainty::UncertaintySpec,
    r: &SweepRunArgs,
    pool: &rayon::ThreadPool,
) -> crate::Result<output::SweepUncertainty> {
    let g = &s.meta.grid;
    let mut points = Vec::with_capacity(s.points.len());
    for p in &s.points {
        if p.assessment.is_none() {
            points.push(None);
            continue;
        }
        let mut spec = base.clone();
        spec.altitude = g.altitude.values_si[p.raw.i_alt];
        spec.speed = g.speed_spec(p.raw.i_speed);
        let st = pool.install(|| {
            crate::uncertainty::run(
                ac,
                gravity,
                &spec,
                criteria,
                req,
                u.clone(),
                r.samples,
                r.seed,
            )
        });
        points.push(st.ok().map(|st| crate::uncertainty::output::summary(&st)));
    }
    Ok(output::SweepUncertainty {
        file: u.file.clone(),
        samples: r.samples,
        seed: r.seed,
        points,
    })
}
