//! Probe: the default pipeline's regions beside the sub-polytope regions of the same grasp.
use chaingrasp::analysis::{analyze, AnalysisSettings};
use chaingrasp::basis::{choose_basis, final_hull, score_regions, BasisSettings, Perimeters};
use chaingrasp::closure::ClosureSettings;
use chaingrasp::model::{load_urdf, LoadOptions};
use chaingrasp::regions::{verify_regions, RegionRule};
use std::time::Instant;

fn main() {
    let mut paths: Vec<_> = std::fs::read_dir("models")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .collect();
    paths.sort();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let ratio: f64 = args.first().map_or(1.0, |a| a.parse().unwrap());
    let models: Vec<chaingrasp::PlanarModel> = if let Some(n) = args.get(1) {
        n.split(',')
            .map(|n| {
                chaingrasp::generate::chain_model(&chaingrasp::generate::ChainSpec::new(
                    n.parse().unwrap(),
                ))
                .unwrap()
            })
            .collect()
    } else {
        paths
            .iter()
            .map(|p| load_urdf(p, &LoadOptions::default()).unwrap())
            .collect()
    };
    let fullmax: usize = args.get(2).map_or(12, |a| a.parse().unwrap());
    for model in models {
        let s = AnalysisSettings::builder()
            .min_quality_ratio(ratio)
            .build()
            .unwrap();
        let a = analyze(&model, &s).unwrap();
        let per = Perimeters::new(&a.boundary);
        let d0 = score_regions(&a.boundary, &per, &a.regions);
        let closure = ClosureSettings::default();
        let t = Instant::now();
        let full = final_hull(&a.table, &a.search.grasp, fullmax, &closure);
        let q = full.quality.unwrap();
        let c = choose_basis(
            &a.table,
            &a.boundary,
            &per,
            &a.search.grasp,
            Some(&full),
            RegionRule::Primitive,
            ratio * q,
            &BasisSettings::builder()
                .full_hull_max_dim(fullmax)
                .build()
                .unwrap(),
            &closure,
        )
        .unwrap();
        let el = t.elapsed();
        let real = ClosureSettings::builder().max_hull_dim(14).build().unwrap();
        let v = verify_regions(
            &a.table,
            &c.regions,
            ratio * q,
            if a.table.dim() <= 12 { 300 } else { 0 },
            1,
            &real,
        );
        println!(
            "{:20} q={:.5} {} d={} default weakest {:.4} ({} pts) | basis weakest {:.4} ({} pts) total {:.3} rows {}/{} full {} hulls {} {:?} viol {} minq/qmin {:.4}",
            model.name(),
            q,
            full.method.label(),
            a.table.dim(),
            d0.weakest,
            d0.weakest_points,
            c.score.weakest,
            c.score.weakest_points,
            c.score.total,
            c.basis.rows.len(),
            a.search.grasp.len() * 2,
            c.full,
            c.hulls,
            el,
            v.violations,
            v.min_quality / (ratio * q)
        );
    }
}
