//! A 10 × 10 box-wing sweep (data/boxwing.xml over seed 004's 0–14 000 m × 100–240 m/s):
//! compute (trim → linearise → modes → statics at every point, rows in parallel), finish
//! (mode tracking and criteria) and render (CSV, JSON, maps, HTML in memory; no disk).
//! Whole-command timings at 10², 30² and 100² points and 1 or 2 threads are in
//! `scripts/bench_sweep.sh`.
//!
//!     cargo bench --bench sweep

use criterion::{Criterion, criterion_group, criterion_main};
use fq::criteria::CriteriaSet;
use fq::eom::Context;
use fq::model::Aircraft;
use fq::pipeline::{self, ClassRequest};
use fq::sweep::{self, SweepMeta, grid};
use fq::trim::TrimSpec;
use fq::units::SpeedSpec;
use std::hint::black_box;
use std::path::Path;

/// The allocator the `fq` binary runs with (src/main.rs), so that these figures are its.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/boxwing.xml");
    let ac = Aircraft::load(&path).expect("box wing loads");
    let ctx = Context::new(&ac).expect("mass properties");
    let criteria = CriteriaSet::default_mil_f_8785c().expect("built-in criteria");
    let g = grid::parse(
        "0:14000:1555.5555555555557m",
        "100:240:15.555555555555555m/s",
        false,
    )
    .expect("grid");
    assert_eq!(g.len(), 100);
    let (_, _, classification) = pipeline::classify(&ac, &ClassRequest::default());
    let meta = SweepMeta {
        command: "bench".into(),
        model_path: path.display().to_string(),
        model_name: ac.name.clone(),
        mass_kg: ac.mass.mass,
        cg_m: ac.mass.cg,
        grid: g,
        classification,
        criteria_file: None,
        trim_type: "straight and level".into(),
        require: 1,
        matrices: false,
        sas: None,
    };
    let base = TrimSpec::level(0.0, SpeedSpec::Tas(100.0));
    let noop = |_: usize| {};
    c.bench_function("sweep10x10/compute/boxwing", |b| {
        b.iter(|| black_box(sweep::compute(&ctx, &meta, &base, None, &noop)))
    });
    let raw = sweep::compute(&ctx, &meta, &base, None, &noop);
    c.bench_function("sweep10x10/track+grade/boxwing", |b| {
        b.iter(|| black_box(sweep::finish(raw.clone(), &criteria).unwrap()))
    });
    let s = sweep::finish(raw.clone(), &criteria).unwrap();
    c.bench_function("sweep10x10/render/boxwing", |b| {
        b.iter(|| black_box(sweep::output::files(&s, &criteria)))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
