//! From an FDM file to a compiled [`Aircraft`].
//!
//! As JSBSim hands each top-level element to the model that owns it, each section has
//! its loader here: [`metrics`], [`mass_balance`], [`propulsion`], [`fcs`] and
//! [`aerodynamics`] fill one [`Builder`] (the property registry, tables and
//! statements); [`constants`] adds what the model reads as constants, [`resolve`]
//! decides where every property read comes from, and [`schedule`] orders and compiles
//! the statements into the programs one evaluation runs.

mod aerodynamics;
mod constants;
mod fcs;
mod mass_balance;
mod metrics;
mod propulsion;
mod resolve;
mod schedule;

use super::compiled::Compiled;
use super::load::{Builder, resolve_includes};
use super::program::edit_distance;
use super::xml::{Budget, Node, parse_file_within, parse_str_within};
use super::{Aircraft, Metrics};
use crate::error::ModelError;
use crate::units::{FT, IN};
use std::path::Path;

const TOP_LEVEL: &[&str] = &[
    "fileheader",
    "metrics",
    "mass_balance",
    "ground_reactions",
    "external_reactions",
    "buoyant_forces",
    "propulsion",
    "system",
    "autopilot",
    "flight_control",
    "aerodynamics",
    "input",
    "output",
    "ic",
    "documentation",
];

const SURFACES: &[&str] = &[
    "left-aileron",
    "right-aileron",
    "elevator",
    "rudder",
    "flap",
    "speedbrake",
    "spoiler",
];

fn unknown_element(node: &Node, parent: &str, known: &[&str]) -> ModelError {
    let near = known
        .iter()
        .map(|k| (edit_distance(&node.name, k), *k))
        .filter(|(d, _)| *d <= 3)
        .min_by_key(|(d, _)| *d);
    let msg = format!("unknown element <{}> in <{parent}>", node.name);
    match near {
        Some((_, k)) => node.error_hint(msg, format!("did you mean <{k}>?")),
        None => node.error_hint(msg, format!("expected one of: {}", known.join(", "))),
    }
}

/// Load and compile within the default limits ([`Budget::default`]).
pub fn build(path: &Path) -> Result<Aircraft, ModelError> {
    build_within(path, &mut Budget::default())
}

/// Load and compile FDM XML text; `path` names it in errors and sets the directory
/// includes are searched from (every file read charged to the default budget).
pub fn build_str(text: &str, path: &Path) -> Result<Aircraft, ModelError> {
    let mut budget = Budget::default();
    let root = parse_str_within(text, path, &mut budget)?;
    build_root(root, path, &mut budget)
}

/// Load and compile, every file read charged to `budget`.
pub fn build_within(path: &Path, budget: &mut Budget) -> Result<Aircraft, ModelError> {
    let root = parse_file_within(path, budget)?;
    build_root(root, path, budget)
}

fn build_root(mut root: Node, path: &Path, budget: &mut Budget) -> Result<Aircraft, ModelError> {
    if root.name != "fdm_config" {
        return Err(root.error(format!(
            "root element is <{}>, expected <fdm_config> (a JSBSim aircraft file)",
            root.name
        )));
    }
    let ac_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let jsb_root = ac_dir
        .parent()
        .and_then(Path::parent)
        .filter(|r| r.join("engine").is_dir())
        .map(Path::to_path_buf);
    let canon = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
    resolve_includes(
        &mut root,
        &ac_dir,
        jsb_root.as_deref(),
        &mut vec![canon],
        budget,
    )?;
    for c in &root.children {
        if !TOP_LEVEL.contains(&c.name.as_str()) {
            return Err(unknown_element(c, "fdm_config", TOP_LEVEL));
        }
    }
    let name = root.attr("name").unwrap_or("").to_string();

    // the sections, in the order JSBSim reads them
    let mut b = Builder::default();
    let met = metrics::load(&root, &mut b)?;
    let (mb, mut mass_model) = mass_balance::load(&root)?;
    let (engines, infos) = propulsion::load(&root, &mut b, &mut mass_model)?;
    fcs::load(&root, &mut b, &engines)?;
    mass_balance::check(mb, &mass_model)?;
    let aero = aerodynamics::load(&root, &mut b)?;
    let gear_pos = fcs::link_surfaces(&root, &mut b);
    let clsq = b.reg.intern("aero/cl-squared");

    // where each property comes from, then the programs
    let (constants, mass_props) = constants::constants(&mut b, &met, &mass_model);
    let res = resolve::resolve(&mut b, &engines, &constants, clsq, gear_pos)?;
    let sched = schedule::schedule(
        &mut b,
        &aero,
        &engines,
        &res.engine_out,
        &res.inputs,
        clsq,
        gear_pos,
    );

    // initial values: declared ones; JSBSim's FGFCS starts with the gear down
    let mut initial = vec![0.0; b.reg.len()];
    for (&i, &v) in &b.declared {
        initial[i] = v;
    }
    if !res.written.contains(&gear_pos) {
        initial[gear_pos] = 1.0;
    }
    let (w, cg, j) = mass_model.totals();
    let metrics = Metrics {
        wing_area: met.sw * FT * FT,
        wingspan: met.bw * FT,
        chord: met.cbar * FT,
        aero_rp: met.aero_rp_in.map(|v| v * IN),
    };
    let mut compiled = Compiled {
        reg: std::sync::Arc::new(b.reg),
        tables: std::sync::Arc::new(b.tables),
        ops: sched.ops,
        accel_ops: sched.accel_ops,
        generation: super::compiled::next_generation(),
        back_reads: sched.back_reads,
        stmt_targets: sched.targets,
        max_depth: sched.max_depth,
        fresh: initial.clone(),
        initial,
        constants,
        inputs: res.inputs,
        axis: aero.axis,
        axis_cg: aero.axis_cg,
        force_frame: aero.force_frame,
        moment_frame: aero.moment_frame,
        rp_shift: aero.rp_shift,
        engines,
        clsq,
        clsq_passes: sched.clsq_passes,
        phase2_axis: sched.phase2_axis,
        mass_model,
        weight_lbs: w,
        cg_in: cg,
        j,
        sw_bw_cbar: [met.sw, met.bw, met.cbar],
        incidence: met.iw,
        aero_rp_in: met.aero_rp_in,
        mass_props,
        held: b.held.clone(),
        reads_accel: res.reads_accel,
        eye_in: met.eye_in,
        commands_read: res.commands_read,
        filters: b.filters.clone(),
        fcs_flag: b.fcs_flag,
    };
    compiled.set_mass(w, cg, j);
    let mass = compiled.mass_si();
    Ok(Aircraft {
        name,
        path: path.to_path_buf(),
        metrics,
        mass,
        engines: infos,
        notes: b.notes,
        alpha_limits: aero.alpha_limits,
        model: compiled,
    })
}
