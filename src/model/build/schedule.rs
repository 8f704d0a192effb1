//! The statements in evaluation order, split into the programs one model evaluation
//! runs: before the engines, after them, after `aero/cl-squared` (iterated when lift
//! depends on it), and a diagnostics program for what no force, moment or engine needs.

use super::super::compiled::{Frame, In};
use super::super::load::Builder;
use super::super::program::{Op, compile};
use super::super::propulsion::{Engine, EngineKind};
use super::SURFACES;
use super::aerodynamics::AeroSection;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap, HashSet};

/// The compiled programs and how to run them.
pub(super) struct Schedule {
    /// Phase 0 (before the engines), 1 (after), 2 (after cl-squared), 3 (diagnostics).
    pub ops: [Vec<Op>; 4],
    /// The deepest evaluation stack any statement needs.
    pub max_depth: usize,
    /// Passes of phase 2 (3 when lift depends on cl-squared, else 1).
    pub clsq_passes: usize,
    /// Axis functions computed after cl-squared (zeroed before each pass).
    pub phase2_axis: Vec<usize>,
    /// Phases 0 and 1 cut to the statements an acceleration-fixed-point pass after the
    /// first must rerun (see [`accel_slice`]).
    pub accel_ops: [Vec<Op>; 2],
    /// Whether a statement reads a property written at or after it in a pass (an
    /// algebraic loop broken in file order, or an engine output read before the
    /// engines): passes of the acceleration fixed point then carry that value from one
    /// pass to the next (see [`accel_slice`]). Only computed when the FCS reads
    /// accelerations (false otherwise).
    pub back_reads: bool,
    /// The properties the statements of phases 0 to 2 and the engines write, sorted.
    pub targets: Vec<usize>,
}

/// Order the statements (dependencies first, file order otherwise; loops broken in
/// file order, with a note), give each its phase, keep what the forces need, compile.
pub(super) fn schedule(
    b: &mut Builder,
    aero: &AeroSection,
    engines: &[Engine],
    engine_out: &HashSet<usize>,
    inputs: &[(usize, In)],
    clsq: usize,
    gear_pos: usize,
) -> Schedule {
    let n = b.stmts.len();
    let mut writers: HashMap<usize, Vec<usize>> = HashMap::new();
    for (k, s) in b.stmts.iter().enumerate() {
        writers.entry(s.target).or_default().push(k);
    }
    let reads: Vec<Vec<usize>> = b
        .stmts
        .iter()
        .map(|s| {
            let mut r = Vec::new();
            s.expr.reads(&mut r);
            r.sort_unstable();
            r.dedup();
            r
        })
        .collect();
    let mut succ: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut indeg = vec![0usize; n];
    for k in 0..n {
        let mut deps: Vec<usize> = Vec::new();
        for r in &reads[k] {
            if let Some(ws) = writers.get(r) {
                deps.extend(ws.iter().copied().filter(|&w| w != k));
            }
        }
        if let Some(ws) = writers.get(&b.stmts[k].target)
            && let Some(p) = ws.iter().position(|&w| w == k)
            && p > 0
        {
            deps.push(ws[p - 1]);
        }
        deps.sort_unstable();
        deps.dedup();
        for d in deps {
            succ[d].push(k);
            indeg[k] += 1;
        }
    }
    let mut heap: BinaryHeap<Reverse<usize>> =
        (0..n).filter(|&k| indeg[k] == 0).map(Reverse).collect();
    let mut done = vec![false; n];
    let mut order = Vec::with_capacity(n);
    let mut broken = 0usize;
    while order.len() < n {
        let k = match heap.pop() {
            Some(Reverse(k)) => k,
            None => {
                broken += 1;
                match (0..n).find(|&k| !done[k]) {
                    Some(k) => k,
                    None => break,
                }
            }
        };
        if done[k] {
            continue;
        }
        done[k] = true;
        order.push(k);
        for &s in &succ[k] {
            indeg[s] = indeg[s].saturating_sub(1);
            if indeg[s] == 0 && !done[s] {
                heap.push(Reverse(s));
            }
        }
    }
    if broken > 0 {
        b.notes.push(format!(
            "{broken} feedback loop(s) among FCS/system properties: evaluated in file order; the values read before they are written are the initial ones (as in a fresh JSBSim frame)"
        ));
    }
    // phases: 0 before the engines, 1 after them, 2 depending on aero/cl-squared
    let mut phase = vec![0u8; n];
    let mut prop_phase: HashMap<usize, u8> = HashMap::new();
    for &e in engine_out {
        prop_phase.insert(e, 1);
    }
    prop_phase.insert(clsq, 2);
    for &k in &order {
        let mut p = 0u8;
        for r in &reads[k] {
            p = p.max(prop_phase.get(r).copied().unwrap_or(0));
        }
        phase[k] = p;
        let t = b.stmts[k].target;
        let e = prop_phase.entry(t).or_insert(0);
        *e = (*e).max(p);
    }
    // what the forces, moments and engines need; the rest (autopilots,
    // instruments) goes to the diagnostics program
    let mut needed_props: HashSet<usize> = HashSet::new();
    for l in aero.axis.iter().chain(aero.axis_cg.iter()) {
        needed_props.extend(l.iter().copied());
    }
    needed_props.extend(aero.rp_shift);
    // the standard surface positions are always computed (trim reports them)
    for sname in SURFACES {
        for form in ["rad", "deg", "norm"] {
            if let Some(i) = b.reg.get(&format!("fcs/{sname}-pos-{form}")) {
                needed_props.insert(i);
            }
        }
    }
    needed_props.insert(gear_pos);
    for e in engines {
        needed_props.extend(engine_reads(e));
    }
    let mut needed = vec![false; n];
    loop {
        let mut changed = false;
        for &k in order.iter().rev() {
            if !needed[k] && needed_props.contains(&b.stmts[k].target) {
                needed[k] = true;
                changed = true;
                needed_props.extend(reads[k].iter().copied());
            }
        }
        if !changed {
            break;
        }
    }
    let accel_inputs: HashSet<usize> = inputs
        .iter()
        .filter(|x| matches!(x.1, In::Accel(_)))
        .map(|x| x.0)
        .collect();
    let inputs: HashSet<usize> = inputs.iter().map(|x| x.0).collect();
    let (rerun, back_reads) = accel_slice(
        b,
        &order,
        &reads,
        &phase,
        &needed,
        engines,
        engine_out,
        &accel_inputs,
        &inputs,
    );
    let mut ops: [Vec<Op>; 4] = Default::default();
    let mut accel_ops: [Vec<Op>; 2] = Default::default();
    let mut max_depth = 0;
    for &k in &order {
        let s = &b.stmts[k];
        let prog = &mut ops[if needed[k] { phase[k] as usize } else { 3 }];
        let mut depth = 0;
        compile(&s.expr, prog, &mut depth, &mut max_depth);
        prog.push(Op::Store(s.target as u32));
        if rerun[k] && phase[k] < 2 {
            let prog = &mut accel_ops[phase[k] as usize];
            let mut depth = 0;
            compile(&s.expr, prog, &mut depth, &mut max_depth);
            prog.push(Op::Store(s.target as u32));
        }
    }
    // does lift (or any body force) itself depend on cl-squared?
    let lift_dep = b.stmts.iter().enumerate().any(|(k, s)| {
        phase[k] == 2
            && (aero.lift_targets.contains(&s.target)
                || (aero.force_frame != Frame::Wind && aero.axis_stmt_targets.contains(&s.target)))
    });
    let clsq_passes = if lift_dep { 3 } else { 1 };
    // axis functions computed after cl-squared: zeroed before the lift that
    // cl-squared comes from is summed, so no value of a previous call leaks in
    let phase2_axis: Vec<usize> = b
        .stmts
        .iter()
        .enumerate()
        .filter(|(k, s)| phase[*k] == 2 && aero.axis_stmt_targets.contains(&s.target))
        .map(|(_, s)| s.target)
        .collect();
    if lift_dep {
        b.notes
            .push("lift depends on aero/cl-squared: solved by 3 fixed-point passes".into());
    }

    let mut targets: Vec<usize> = (0..n)
        .filter(|&k| needed[k])
        .map(|k| b.stmts[k].target)
        .chain(engine_out.iter().copied())
        .collect();
    targets.sort_unstable();
    targets.dedup();
    Schedule {
        ops,
        max_depth,
        clsq_passes,
        phase2_axis,
        accel_ops,
        back_reads,
        targets,
    }
}

/// The properties an engine model reads (besides the air data).
pub(super) fn engine_reads(e: &Engine) -> Vec<usize> {
    let mut r = vec![e.throttle, e.reverser, e.advance];
    match &e.kind {
        EngineKind::Turbine(t) => r.extend([t.idle, t.mil, t.aug].into_iter().flatten()),
        EngineKind::Piston(p, _) => r.push(p.mixture),
        EngineKind::Turboprop(t, _) => r.extend(t.power_vc),
        _ => {}
    }
    r
}

/// Which statements of phases 0 and 1 a pass of the acceleration fixed point after
/// the first must rerun, when the passes carry every value from one to the next and
/// the diagnostics program does not run (`Compiled::evaluate_once`).
///
/// The others compute what they computed in the pass before, to the bit: they read
/// nothing that changed. A statement is rerun when it reads an acceleration input, a
/// property a rerun statement or engine writes, or a property written at or after it
/// in the pass (in the first pass it read the initial value, in the next the last
/// pass's); and every writer of a property one rerun statement writes is rerun, so
/// that the writes keep their order, as is every statement that overwrites an input (the
/// pass sets the inputs first). Engines (between phases 0 and 1) and phase 2
/// (the cl-squared part, iterated within a pass) are always rerun. Also whether any
/// run statement reads a property written at or after it in the pass (the second pass
/// then reads the first's value where the first read the initial one).
#[allow(clippy::too_many_arguments)]
fn accel_slice(
    b: &Builder,
    order: &[usize],
    reads: &[Vec<usize>],
    phase: &[u8],
    needed: &[bool],
    engines: &[Engine],
    engine_out: &HashSet<usize>,
    accel_inputs: &HashSet<usize>,
    inputs: &HashSet<usize>,
) -> (Vec<bool>, bool) {
    let n = b.stmts.len();
    if accel_inputs.is_empty() {
        // no fixed point: one pass, nothing to cut
        return (vec![false; n], false);
    }
    // the rank of each run statement in a pass: phase 0, the engines, phase 1, phase 2
    let mut run: Vec<usize> = order.iter().copied().filter(|&k| needed[k]).collect();
    run.sort_by_key(|&k| phase[k]);
    let mut rank = vec![usize::MAX; n];
    let engine_rank = run.iter().take_while(|&&k| phase[k] == 0).count();
    for (r, &k) in run.iter().enumerate() {
        rank[k] = if phase[k] == 0 { r } else { r + 1 };
    }
    let mut last_write: HashMap<usize, usize> = HashMap::new();
    let mut writers: HashMap<usize, Vec<usize>> = HashMap::new();
    for &k in &run {
        let t = b.stmts[k].target;
        let e = last_write.entry(t).or_insert(0);
        *e = (*e).max(rank[k]);
        writers.entry(t).or_default().push(k);
    }
    for &p in engine_out {
        let e = last_write.entry(p).or_insert(0);
        *e = (*e).max(engine_rank);
    }
    let back_reads = run.iter().any(|&k| {
        reads[k]
            .iter()
            .any(|p| last_write.get(p).is_some_and(|&w| w >= rank[k]))
    });
    let engine_inputs: HashSet<usize> = engines.iter().flat_map(engine_reads).collect();
    let mut rerun = vec![false; n];
    // the statements whose value may change from pass to pass (their target is in
    // changed_props)
    let mut changes = vec![false; n];
    let mut changed_props: HashSet<usize> = accel_inputs.clone();
    for &k in &run {
        if phase[k] == 2 {
            rerun[k] = true;
            changes[k] = true;
            changed_props.insert(b.stmts[k].target);
        }
        // every pass sets the inputs first: a statement that overwrites one must write
        // again after it (if it reads nothing that changed, its value is what it was and
        // its readers need not rerun; if it does, they must, below)
        if inputs.contains(&b.stmts[k].target) {
            rerun[k] = true;
        }
    }
    loop {
        let mut changed = false;
        if engine_inputs.iter().any(|p| changed_props.contains(p)) {
            for &p in engine_out {
                changed |= changed_props.insert(p);
            }
        }
        for &k in &run {
            if changes[k] {
                continue;
            }
            let hit = reads[k].iter().any(|p| {
                changed_props.contains(p) || last_write.get(p).is_some_and(|&w| w >= rank[k])
            });
            if hit {
                rerun[k] = true;
                changes[k] = true;
                changed = true;
                let t = b.stmts[k].target;
                changed_props.insert(t);
                for &w in writers.get(&t).into_iter().flatten() {
                    rerun[w] = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    (rerun, back_reads)
}
