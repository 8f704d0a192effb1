//! `fq check MODEL`: load a JSBSim model and print what fq made of it.

use crate::model::Aircraft;
use std::path::Path;

const AXES: [&str; 6] = ["DRAG/X", "SIDE/Y", "LIFT/Z", "ROLL", "PITCH", "YAW"];

/// The pilot commands fq drives, with the JSBSim property each sets.
const COMMANDS: [(&str, &str); 7] = [
    ("elevator", "fcs/elevator-cmd-norm"),
    ("aileron", "fcs/aileron-cmd-norm"),
    ("rudder", "fcs/rudder-cmd-norm"),
    ("pitch trim", "fcs/pitch-trim-cmd-norm"),
    ("flaps", "fcs/flap-cmd-norm"),
    ("speedbrake", "fcs/speedbrake-cmd-norm"),
    ("gear", "gear/gear-cmd-norm"),
];

/// Print the summary; returns the exit code (0) or the load error.
pub fn run(
    model: &Path,
    format: Option<crate::export::sdsa_read::InputFormat>,
    max_model_bytes: Option<u64>,
) -> crate::Result<i32> {
    let ac = crate::export::sdsa_read::load_model_file(model, format, max_model_bytes)?;
    out!("{}", summary(&ac));
    Ok(super::EXIT_OK)
}

/// The summary text (geometry, mass, controls, engines, aero terms, notes).
pub fn summary(ac: &Aircraft) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    let m = &ac.metrics;
    let _ = writeln!(o, "model      {} ({})", ac.name, ac.path.display());
    let _ = writeln!(
        o,
        "geometry   S = {:.3} m², b = {:.3} m, c̄ = {:.4} m",
        m.wing_area, m.wingspan, m.chord
    );
    let _ = writeln!(
        o,
        "           AERORP (structural x aft, y right, z up) = ({:.4}, {:.4}, {:.4}) m",
        m.aero_rp[0], m.aero_rp[1], m.aero_rp[2]
    );
    let ms = &ac.mass;
    let _ = writeln!(
        o,
        "mass       {:.2} kg, CG (structural) = ({:.4}, {:.4}, {:.4}) m",
        ms.mass, ms.cg[0], ms.cg[1], ms.cg[2]
    );
    let j = &ms.inertia;
    let _ = writeln!(
        o,
        "inertia    Ixx = {:.1}, Iyy = {:.1}, Izz = {:.1}, Ixz = {:.1}, Ixy = {:.1}, Iyz = {:.1} kg·m² (body axes, about the CG)",
        j[0][0], j[1][1], j[2][2], -j[0][2], -j[0][1], -j[1][2]
    );
    if let Some((lo, hi)) = ac.alpha_limits {
        let _ = writeln!(
            o,
            "alpha      limits {:.2}° .. {:.2}°",
            lo.to_degrees(),
            hi.to_degrees()
        );
    }
    let read = ac.commands_read();
    let used: Vec<&str> = COMMANDS
        .iter()
        .filter(|(_, p)| read.iter().any(|r| r == p))
        .map(|(n, _)| *n)
        .collect();
    let _ = writeln!(
        o,
        "controls   {}",
        if used.is_empty() {
            "none".to_string()
        } else {
            used.join(", ")
        }
    );
    let held = ac.held_properties();
    if !held.is_empty() {
        let _ = writeln!(o, "           held FCS states: {}", held.join(", "));
    }
    if ac.engines.is_empty() {
        let _ = writeln!(o, "engines    none");
    }
    for (i, e) in ac.engines.iter().enumerate() {
        let _ = writeln!(o, "engine {i}   {} ({} + {})", e.name, e.kind, e.thruster);
    }
    let terms = ac.aero_terms();
    for (k, axis) in AXES.iter().enumerate() {
        let names = ac.aero_term_names(k);
        let _ = writeln!(
            o,
            "aero {:<7} {:>2} terms  {}",
            axis,
            terms[k],
            names.join(" ")
        );
    }
    let (ops, props) = ac.program_size();
    let _ = writeln!(o, "program    {ops} ops over {props} properties");
    if !ac.notes.is_empty() {
        let _ = writeln!(o, "notes ({}):", ac.notes.len());
        for n in &ac.notes {
            let _ = writeln!(o, "  - {n}");
        }
    }
    o
}
