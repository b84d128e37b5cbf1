//! Sweep a joint angle and print the grasp quality and region sizes at each value.
//!
//! Run: `cargo run --example sweep_joint`
use chaingrasp::{analyze, load_urdf, AnalysisSettings, Configuration, LoadOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = load_urdf("models/scissors.urdf".as_ref(), &LoadOptions::default())?;
    println!("pivot  Q        region points");
    for k in 0..=4 {
        let angle = -0.3 + 0.15 * k as f64;
        let settings = AnalysisSettings::builder()
            .configuration(Configuration::new().with("pivot", angle))
            .build()?;
        let a = analyze(&model, &settings)?;
        let sizes: Vec<usize> = a.regions.iter().map(|r| r.indices.len()).collect();
        println!(
            "{angle:+.2}  {:.5}  {sizes:?}",
            a.search.hull.quality.unwrap_or(f64::NAN)
        );
    }
    Ok(())
}
