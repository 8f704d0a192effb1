//! Every stage of one point: a cold trim, a warm trim (from the converged point, as a
//! sweep's neighbour), the linearisation, the eigen-analysis and naming, the criteria, the
//! linearisation with eigen-analysis together, and one whole assessed point (trim →
//! linearise → modes → criteria → static checks), on the box wing (data/boxwing.xml) and,
//! when the JSBSim package is there (`FQ_JSBSIM_ROOT` or the `.venv`), on the 737 and A320
//! (737 at the condition `scripts/bench_vs_jsbsim` times JSBSim at).
//!
//!     cargo bench --bench pipeline

use criterion::{Criterion, criterion_group, criterion_main};
use fq::criteria::CriteriaSet;
use fq::eom::Context;
use fq::model::Aircraft;
use fq::trim::TrimSpec;
use fq::units::{FT, SpeedSpec};
use std::hint::black_box;
use std::path::{Path, PathBuf};

#[path = "../tests/common/mod.rs"]
mod common;

/// The allocator the `fq` binary runs with (src/main.rs), so that these figures are its.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn bench(c: &mut Criterion) {
    let mut cases: Vec<(String, PathBuf, TrimSpec)> = vec![(
        "boxwing".into(),
        Path::new(env!("CARGO_MANIFEST_DIR")).join("data/boxwing.xml"),
        TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76)),
    )];
    if let Some(r) = common::jsbsim_root() {
        for (n, alt_ft, m) in [("737", 30_000.0, 0.78), ("A320", 35_000.0, 0.78)] {
            cases.push((
                n.into(),
                r.join(format!("aircraft/{n}/{n}.xml")),
                TrimSpec::level(alt_ft * FT, SpeedSpec::Mach(m)),
            ));
        }
    }
    let criteria = CriteriaSet::default_mil_f_8785c().expect("built-in criteria");
    for (name, path, spec) in cases {
        let ac = match Aircraft::load(&path) {
            Ok(a) => a,
            Err(e) => {
                eprintln!("pipeline bench: {name}: {e}");
                continue;
            }
        };
        let ctx = Context::new(&ac).expect("mass properties");
        c.bench_function(&format!("trim/{name}"), |b| {
            b.iter(|| black_box(fq::trim::trim(&ctx, spec.clone()).unwrap()))
        });
        let t = fq::trim::trim(&ctx, spec.clone()).unwrap();
        c.bench_function(&format!("trim_warm/{name}"), |b| {
            b.iter(|| black_box(fq::trim::trim_from(&ctx, spec.clone(), &t).unwrap()))
        });
        // a sweep's next point: 1 % faster, from this trim (chord steps with its Jacobian)
        let mut next = spec.clone();
        next.speed = SpeedSpec::Tas(spec.true_airspeed() * 1.01);
        c.bench_function(&format!("trim_neighbour/{name}"), |b| {
            b.iter(|| black_box(fq::trim::trim_from(&ctx, next.clone(), &t).unwrap()))
        });
        c.bench_function(&format!("linearise/{name}"), |b| {
            b.iter(|| black_box(fq::linearise::linearise(&ctx, &t, &Default::default()).unwrap()))
        });
        // the finite-difference paths (`--jacobian fd`), for comparison
        let mut ctx_fd = Context::new(&ac).expect("mass properties");
        ctx_fd.jacobian = fq::eom::JacobianMethod::FiniteDifference;
        c.bench_function(&format!("trim_fd/{name}"), |b| {
            b.iter(|| black_box(fq::trim::trim(&ctx_fd, spec.clone()).unwrap()))
        });
        c.bench_function(&format!("linearise_fd/{name}"), |b| {
            b.iter(|| {
                black_box(fq::linearise::linearise(&ctx_fd, &t, &Default::default()).unwrap())
            })
        });
        let lin = fq::linearise::linearise(&ctx, &t, &Default::default()).unwrap();
        let (span, chord) = (ac.metrics.wingspan, ac.metrics.chord);
        c.bench_function(&format!("modes/{name}"), |b| {
            b.iter(|| black_box(fq::modes::analyse(black_box(&lin), &t, span, chord).unwrap()))
        });
        let modes = fq::modes::analyse(&lin, &t, span, chord).unwrap();
        let req = fq::pipeline::ClassRequest::default();
        c.bench_function(&format!("criteria/{name}"), |b| {
            b.iter(|| {
                let v = fq::pipeline::mode_values(black_box(&modes));
                let (class, category, _) = fq::pipeline::classify(&ac, &req);
                black_box(fq::criteria::assess_phase(
                    &criteria, class, category, req.phase, &v,
                ))
            })
        });
        c.bench_function(&format!("linearise+modes/{name}"), |b| {
            b.iter(|| {
                let lin = fq::linearise::linearise(&ctx, &t, &Default::default()).unwrap();
                black_box(
                    fq::modes::analyse(&lin, &t, ac.metrics.wingspan, ac.metrics.chord).unwrap(),
                )
            })
        });
        c.bench_function(&format!("assess_point/{name}"), |b| {
            b.iter(|| {
                black_box(
                    fq::pipeline::assess_point(&ctx, spec.clone(), &criteria, &Default::default())
                        .unwrap(),
                )
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
