//! The library API end to end: load the box wing, trim it at the seed-004 cruise point,
//! linearise, name the modes, grade them against MIL-F-8785C, then sweep a small grid.
//!
//!     cargo run --release --example assess
use fq::criteria::CriteriaSet;
use fq::eom::Context;
use fq::model::Aircraft;
use fq::pipeline::{self, ClassRequest};
use fq::trim::TrimSpec;
use fq::units::SpeedSpec;

fn main() -> fq::Result<()> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/boxwing.xml");
    let ac = Aircraft::load(&path)?;
    let ctx = Context::new(&ac)?;
    let criteria = CriteriaSet::default_mil_f_8785c()?;
    let spec = TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76));
    let r = pipeline::assess_point(&ctx, spec, &criteria, &ClassRequest::default())?;
    println!(
        "trimmed at alpha {:.3} deg",
        r.trim.evaluation.alpha.to_degrees()
    );
    for m in &r.modes.modes {
        println!(
            "{:<14} {:>10.5} {:+.5}i  wn {:.4} rad/s  zeta {:.3}  confidence {:.2}",
            m.name, m.eigenvalue[0], m.eigenvalue[1], m.wn_rad_s, m.zeta, m.confidence
        );
    }
    for e in &r.assessment.entries {
        println!("{:<24} {:<10} Level {:?}", e.id, e.paragraph, e.level);
    }
    println!("overall Level {:?}", r.assessment.overall_level);
    Ok(())
}
