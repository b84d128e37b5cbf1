//! Find a force-closure grasp (Algorithm 1) and its independent contact regions (Algorithm 2),
//! then check the guarantee by sampling.
//!
//! Run: `cargo run --example find_regions`
use chaingrasp::{analyze, load_urdf, AnalysisSettings, LoadOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = load_urdf("models/pliers.urdf".as_ref(), &LoadOptions::default())?;
    let settings = AnalysisSettings::builder().seed(3).verify(500).build()?;
    let a = analyze(&model, &settings)?;
    let Some(found) = a.search.force_closure() else {
        println!("no FC grasp within {} iterations", a.search.iterations);
        return Ok(());
    };
    println!(
        "FC after {} iterations, Q = {:.5}",
        a.search.iterations, found.quality
    );
    for r in &a.regions {
        println!(
            "contact {} on {}: {} points",
            r.contact,
            model.bodies()[r.body].name,
            r.indices.len()
        );
    }
    let v = a.verification.expect("verify was asked");
    println!("{} sampled grasps, {} violations", v.samples, v.violations);
    Ok(())
}
