//! Region sizes of the two ICR rules on every shipped model, as a Markdown table: the same grasp
//! (same seed) analysed with `--rule paper` and `--rule primitive`, for R = 1 and R = 0.5.
//!
//! Run: `cargo run --example rule_table`
use chaingrasp::regions::region_arc_length;
use chaingrasp::{analyze, load_urdf, AnalysisSettings, LoadOptions, Objective, RegionRule};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut paths: Vec<_> = std::fs::read_dir("models")?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .collect();
    paths.sort();
    println!("| model | R | paper: points | primitive: points | paper: arc length | primitive: arc length | gain (points) |");
    println!("|---|---|---:|---:|---:|---:|---:|");
    for path in paths {
        let model = load_urdf(&path, &LoadOptions::default())?;
        for ratio in [1.0, 0.5] {
            let mut points = vec![];
            let mut arcs = vec![];
            for rule in [RegionRule::Paper, RegionRule::Primitive] {
                let s = AnalysisSettings::builder()
                    .objective(Objective::First)
                    .rule(rule)
                    .min_quality_ratio(ratio)
                    .build()?;
                let a = analyze(&model, &s)?;
                points.push(a.regions.iter().map(|r| r.indices.len()).sum::<usize>());
                arcs.push(
                    a.regions
                        .iter()
                        .map(|r| region_arc_length(&a.boundary, r))
                        .sum::<f64>(),
                );
            }
            println!(
                "| {} | {ratio} | {} | {} | {:.4} | {:.4} | {:.1}× |",
                model.name(),
                points[0],
                points[1],
                arcs[0],
                arcs[1],
                points[1] as f64 / points[0].max(1) as f64
            );
        }
    }
    Ok(())
}
