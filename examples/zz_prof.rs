use fq::eom::Context;
use fq::model::Aircraft;
use fq::trim::TrimSpec;
use fq::units::SpeedSpec;
fn main() -> fq::Result<()> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/boxwing.xml");
    let ac = Aircraft::load(&path)?;
    let ctx = Context::new(&ac)?;
    let spec = TrimSpec::level(12_880.0, SpeedSpec::Tas(230.0));
    let t = fq::trim::trim(&ctx, spec.clone())?;
    let which = std::env::args().nth(1).unwrap_or_default();
    if std::env::args().nth(2).is_some() {
        faer::set_global_parallelism(faer::Par::Seq);
    }
    let l = fq::linearise::linearise(&ctx, &t, &Default::default())?;
    let t0 = std::time::Instant::now();
    let n = 20000;
    let mut last = None;
    for _ in 0..n {
        match which.as_str() {
            "modes" => {
                last = fq::modes::analyse(&l, &t, 30.0, 5.0).ok();
            }
            _ => {}
        }
    }
    eprintln!(
        "{} us {:?}",
        t0.elapsed().as_secs_f64() / n as f64 * 1e6,
        last.map(|m| m.modes[0].eigenvalue)
    );
    Ok(())
}
