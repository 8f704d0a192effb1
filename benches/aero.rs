//! One full `Aircraft::evaluate` (FCS, aerodynamics, propulsion), and one exact-Jacobian
//! evaluation on dual numbers (`Aircraft::evaluate_dual`, 16 tangent lanes; and
//! `eom::jacobian`, which adds the atmosphere's and the rigid body's derivatives), for the box wing
//! (`data/boxwing.xml`) and for c172x and the 737 from the JSBSim package (`FQ_JSBSIM_ROOT`, or the `.venv` of
//! `scripts/setup_venv.sh`), falling back to `tests/fixtures/models/tiny.xml`
//! when the package is not there. And the trim's Levenberg–Marquardt columns at a level
//! trim (the box wing at 12 880 m, Mach 0.76; the JSBSim aircraft at 20 000 ft, Mach 0.7),
//! both ways: one steady pass with a lane per unknown (`Problem::jacobian_directions`,
//! what the trim takes) and chained from the model's 16-lane Jacobian
//! (`Problem::jacobian_exact_kinked`), with the f16 added from the JSBSim package.
//!
//!     cargo bench --bench aero

use criterion::{Criterion, criterion_group, criterion_main};
use fq::model::{AirState, Aircraft, Controls};
use std::hint::black_box;
use std::path::{Path, PathBuf};

#[path = "../tests/common/mod.rs"]
mod common;

/// The allocator the `fq` binary runs with (src/main.rs), so that these figures are its.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn bench(c: &mut Criterion) {
    let mut models: Vec<(String, PathBuf)> = vec![(
        "boxwing".into(),
        Path::new(env!("CARGO_MANIFEST_DIR")).join("data/boxwing.xml"),
    )];
    match common::jsbsim_root() {
        Some(r) => {
            for n in ["c172x", "737", "f16"] {
                models.push((n.to_string(), r.join(format!("aircraft/{n}/{n}.xml"))));
            }
        }
        None => {
            eprintln!("aero bench: no JSBSim root; using tests/fixtures/models/tiny.xml");
            models.push((
                "tiny".into(),
                Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/models/tiny.xml"),
            ));
        }
    }
    for (name, path) in models {
        let ac = match Aircraft::load(&path) {
            Ok(a) => a,
            Err(e) => {
                eprintln!("aero bench: {name}: {e}");
                continue;
            }
        };
        let mut ws = ac.workspace();
        let h = 2000.0;
        let s = AirState {
            altitude: h,
            uvw: [60.0, 0.5, 3.0],
            pqr: [0.01, 0.02, -0.01],
            alpha_dot: 0.0,
            beta_dot: 0.0,
            euler: [0.0, 0.05, 0.0],
            air: fq::atmosphere::isa(h),
        };
        let mut ctl = Controls {
            elevator: -0.1,
            aileron: 0.05,
            rudder: 0.02,
            ..ac.controls()
        };
        ctl.set_throttles(0.7);
        c.bench_function(&format!("evaluate {name}"), |b| {
            b.iter(|| black_box(ac.evaluate(&mut ws, black_box(&s), black_box(&ctl))))
        });
        // the same state on dual numbers, one lane per air-state scalar
        use fq::dual::{Tangent, lane};
        let v = |x: f64, l: usize| Tangent::var(x, l);
        let alt = v(h, lane::H);
        let sd = AirState {
            altitude: alt,
            uvw: [
                v(60.0, lane::UVW),
                v(0.5, lane::UVW + 1),
                v(3.0, lane::UVW + 2),
            ],
            pqr: [
                v(0.01, lane::PQR),
                v(0.02, lane::PQR + 1),
                v(-0.01, lane::PQR + 2),
            ],
            alpha_dot: v(0.0, lane::ALPHA_DOT),
            beta_dot: v(0.0, lane::BETA_DOT),
            euler: [
                v(0.0, lane::EULER),
                v(0.05, lane::EULER + 1),
                v(0.0, lane::EULER + 2),
            ],
            air: fq::atmosphere::isa_s(alt),
        };
        c.bench_function(&format!("evaluate_dual {name}"), |b| {
            b.iter(|| black_box(ac.evaluate_dual(&mut ws, black_box(&sd), black_box(&ctl))))
        });
        if let Ok(ctx) = fq::eom::Context::new(&ac) {
            let x = fq::eom::state_from_wind(61.0, 0.05, 0.008, [0.0, 0.05, 0.0], [0.0; 3], h);
            c.bench_function(&format!("jacobian {name}"), |b| {
                b.iter(|| black_box(fq::eom::jacobian(&ctx, &mut ws, black_box(&x), &ctl)))
            });
            let spec = if name == "boxwing" {
                fq::trim::TrimSpec::level(12_880.0, fq::units::SpeedSpec::Mach(0.76))
            } else {
                fq::trim::TrimSpec::level(20_000.0 * fq::units::FT, fq::units::SpeedSpec::Mach(0.7))
            };
            if let (Ok(t), Ok(p)) = (
                fq::trim::trim(&ctx, spec.clone()),
                fq::trim::Problem::new(&ctx, spec),
            ) {
                let z: Vec<f64> = t.variables.iter().map(|v| v.value).collect();
                let mut ws = ac.workspace();
                // the solver's setting (an FCS that reads accelerations reads the steady load's)
                ws.steady = true;
                c.bench_function(&format!("trim columns by direction {name}"), |b| {
                    b.iter(|| black_box(p.jacobian_directions(&mut ws, black_box(&z))))
                });
                c.bench_function(&format!("trim columns chained {name}"), |b| {
                    b.iter(|| black_box(p.jacobian_exact_kinked(&mut ws, black_box(&z))))
                });
            }
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
