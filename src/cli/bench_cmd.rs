//! `fq bench` (hidden): the in-process cost of one point by stage, for
//! `scripts/bench_vs_jsbsim`. Each stage is run in a loop long enough to time
//! (at least `--min-sample-ms`); a sample is the mean over that loop, and the figure
//! printed is the median over `--repeats` samples. Prints JSON.

use super::condition::{self, ConditionArgs};
use crate::criteria::CriteriaSet;
use crate::model::{AirState, Controls};
use crate::pipeline::{self, ClassRequest};
use std::hint::black_box;
use std::time::Instant;

/// Arguments of `fq bench`.
#[derive(Debug, Clone, clap::Args)]
pub struct BenchArgs {
    /// The condition.
    #[command(flatten)]
    pub condition: ConditionArgs,
    /// Samples per stage (the median is reported).
    #[arg(long, default_value_t = 7)]
    pub repeats: usize,
    /// Shortest sample, ms (a stage is repeated inside a sample until it lasts this long).
    #[arg(long, default_value_t = 20.0)]
    pub min_sample_ms: f64,
}

/// Median of a non-empty sample (0 when empty).
fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Seconds per call of `f`: the median over `repeats` samples of the mean over a loop
/// lasting at least `min_s`.
fn time_it(repeats: usize, min_s: f64, mut f: impl FnMut()) -> (f64, Vec<f64>) {
    // calibrate the loop length on one call (which also warms caches)
    let t0 = Instant::now();
    f();
    let one = t0.elapsed().as_secs_f64().max(1e-9);
    let inner = ((min_s / one).ceil() as usize).clamp(1, 10_000_000);
    let samples: Vec<f64> = (0..repeats.max(1))
        .map(|_| {
            let t = Instant::now();
            for _ in 0..inner {
                f();
            }
            t.elapsed().as_secs_f64() / inner as f64
        })
        .collect();
    (median(samples.clone()), samples)
}

/// Run `fq bench`.
pub fn run(a: &BenchArgs) -> crate::Result<i32> {
    let t_load = Instant::now();
    let ac = condition::load_model(&a.condition)?;
    let load_s = t_load.elapsed().as_secs_f64();
    let (spec, _) = condition::trim_spec(&a.condition, &ac)?;
    let ctx = condition::context(&a.condition, &ac)?;
    let criteria = CriteriaSet::default_mil_f_8785c()?;
    let req = ClassRequest::default();
    let (r, m) = (a.repeats, a.min_sample_ms * 1e-3);

    let t = crate::trim::trim(&ctx, spec.clone())?.require_converged()?;
    let lin = crate::linearise::linearise(&ctx, &t, &Default::default())?;
    let (b, c) = (ac.metrics.wingspan, ac.metrics.chord);
    let modes = crate::modes::analyse(&lin, &t, b, c)?;

    // one model evaluation at the trim, alternating with one at a forward speed one ulp
    // higher: a workspace gives a repeated fixed point (an FCS that reads accelerations)
    // from its memo, and this times the evaluation
    let mut ws = ac.workspace();
    let s: AirState = crate::eom::air_state(&t.state, [0.0; 3], 0.0, 0.0);
    let mut s_next = s;
    s_next.uvw[0] = s.uvw[0].next_up();
    let ctl: Controls = t.controls.clone();
    let mut flip = false;
    let (eval, _) = time_it(r, m, || {
        flip = !flip;
        let at = if flip { &s_next } else { &s };
        black_box(ac.evaluate(&mut ws, black_box(at), black_box(&ctl)));
    });
    // one exact Jacobian at the trim (a dual-number evaluation and the rigid body), the
    // same way
    let mut x_next = t.state;
    x_next[crate::eom::idx::U] = t.state[crate::eom::idx::U].next_up();
    let (jacobian, _) = time_it(r, m, || {
        flip = !flip;
        let at = if flip { &x_next } else { &t.state };
        black_box(crate::eom::jacobian(
            &ctx,
            &mut ws,
            black_box(at),
            black_box(&ctl),
        ));
    });
    let (trim_cold, _) = time_it(r, m, || {
        black_box(crate::trim::trim(&ctx, spec.clone()).ok());
    });
    let (trim_warm, _) = time_it(r, m, || {
        black_box(crate::trim::trim_from(&ctx, spec.clone(), &t).ok());
    });
    // a sweep's warm start: from the trim 1 % slower (true airspeed), as a sweep's next
    // speed starts from the last (the box-wing sweep's grid is 1.4 m/s, 0.6 to 1.4 %)
    let mut spec_next = spec.clone();
    spec_next.speed = crate::units::SpeedSpec::Tas(spec.true_airspeed() * 1.01);
    let (trim_neighbour, _) = time_it(r, m, || {
        black_box(crate::trim::trim_from(&ctx, spec_next.clone(), &t).ok());
    });
    let (linearise, _) = time_it(r, m, || {
        black_box(crate::linearise::linearise(&ctx, &t, &Default::default()).ok());
    });
    let (modes_s, _) = time_it(r, m, || {
        black_box(crate::modes::analyse(&lin, &t, b, c).ok());
    });
    let (crit, _) = time_it(r, m, || {
        let v = pipeline::mode_values(black_box(&modes));
        let (class, category, _) = pipeline::classify(&ac, &req);
        black_box(crate::criteria::assess_phase(
            &criteria, class, category, req.phase, &v,
        ));
    });
    let (statics, _) = time_it(r, m, || {
        black_box(crate::stability::static_stability(
            &ctx,
            black_box(&t),
            Some(&lin),
        ));
    });
    // the whole point as `fq assess` computes it: trim -> linearise -> modes -> criteria
    // (and the static checks)
    let (point, point_samples) = time_it(r, m, || {
        black_box(pipeline::assess_point(&ctx, spec.clone(), &criteria, &req).ok());
    });
    // the finite-difference paths (`--jacobian fd`) under the same load, for comparison
    let mut ctx_fd = condition::context(&a.condition, &ac)?;
    ctx_fd.jacobian = crate::eom::JacobianMethod::FiniteDifference;
    let (trim_cold_fd, _) = time_it(r, m, || {
        black_box(crate::trim::trim(&ctx_fd, spec.clone()).ok());
    });
    let (linearise_fd, _) = time_it(r, m, || {
        black_box(crate::linearise::linearise(&ctx_fd, &t, &Default::default()).ok());
    });
    let (point_fd, _) = time_it(r, m, || {
        black_box(pipeline::assess_point(&ctx_fd, spec.clone(), &criteria, &req).ok());
    });
    let v = serde_json::json!({
        "schema_version": "fq-bench/1",
        "model": ac.path,
        "repeats": r,
        "min_sample_ms": a.min_sample_ms,
        "trim_converged": t.converged(),
        "linearisation_evaluations": lin.evaluations,
        "load_s": load_s,
        "median_s": {
            "evaluate": eval,
            "trim_cold": trim_cold,
            "trim_warm": trim_warm,
            "trim_neighbour": trim_neighbour,
            "linearise": linearise,
            "modes": modes_s,
            "criteria": crit,
            "statics": statics,
            "point": point,
            "jacobian": jacobian,
            "trim_cold_fd": trim_cold_fd,
            "linearise_fd": linearise_fd,
            "point_fd": point_fd,
        },
        "point_samples_s": point_samples,
    });
    outln!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    Ok(super::EXIT_OK)
}
