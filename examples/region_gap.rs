//! How close the region search comes to the best grasp: on a coarse boundary (few points per
//! body, so every grasp can be tried), every grasp of the contact plan is scored the way the
//! search scores its final grasp (FC with `Q ≥` the floor, regions from the best of the whole
//! hull and the sub-polytopes), and the best weakest region is compared with what
//! `search_regions` finds on the same boundary from the starts `analyze --objective regions`
//! uses (Algorithm 1's grasp and its Q-improved one).
//!
//! The optimum is over grasps for this region rule and basis choice: a better basis heuristic
//! could raise both numbers.
//!
//! Run: `cargo run --release --example region_gap [MODEL.urdf] [POINTS_PER_BODY] [SEEDS]`
//! (`SEEDS`: also the search's weakest region for seeds 1..=SEEDS, default 1).
use chaingrasp::analysis::{analyze, prepare, AnalysisSettings, Prepared};
use chaingrasp::basis::BasisSettings;
use chaingrasp::boundary::Boundary;
use chaingrasp::closure::{hull_analysis, ClosureSettings};
use chaingrasp::model::{load_urdf, LoadOptions};
use chaingrasp::objective::{region_outcome, search_regions, search_starts, RegionSearchSettings};
use chaingrasp::regions::RegionRule;
use chaingrasp::synthesis::ContactPlan;
use chaingrasp::wrench::WrenchTable;
use std::time::Instant;

/// Every grasp with `k` distinct points on each body of the plan, in order, as index lists.
fn grasps(per_body: &[std::ops::Range<usize>], counts: &[usize]) -> Vec<Vec<usize>> {
    let mut out = vec![vec![]];
    for (range, &k) in per_body.iter().zip(counts) {
        let mut next = vec![];
        for g in &out {
            for combo in combinations(range.clone(), k) {
                let mut h = g.clone();
                h.extend(combo);
                next.push(h);
            }
        }
        out = next;
    }
    out
}

fn combinations(range: std::ops::Range<usize>, k: usize) -> Vec<Vec<usize>> {
    if k == 0 {
        return vec![vec![]];
    }
    let items: Vec<usize> = range.collect();
    let mut out = vec![];
    for (i, &x) in items.iter().enumerate() {
        let rest = (items[i] + 1)..(items.last().map_or(x, |l| l + 1));
        for mut tail in combinations(rest, k - 1) {
            tail.insert(0, x);
            out.push(tail);
        }
    }
    out
}

/// The search's weakest region for seeds `1..=seeds` from the same starts, against `optimum`.
fn seed_spread(
    table: &WrenchTable,
    boundary: &Boundary,
    starts: &[Vec<usize>],
    floor: f64,
    seeds: u64,
    optimum: f64,
) -> Result<(), Box<dyn std::error::Error>> {
    let mut shares = vec![];
    for seed in 1..=seeds {
        let rs = RegionSearchSettings::builder(floor)
            .candidates(600)
            .seed(seed)
            .build()?;
        let out = search_regions(table, boundary, starts, &rs, &mut |_, _| {})
            .ok_or("no start grasp reaches the floor")?;
        shares.push(out.outcome.score.weakest);
    }
    let list: Vec<String> = shares.iter().map(|x| format!("{:.2}", 100.0 * x)).collect();
    let mean = shares.iter().sum::<f64>() / shares.len() as f64;
    println!(
        "seeds 1..={seeds}: {} % (mean {:.2}%, {:.0}% of the optimum)",
        list.join(" "),
        100.0 * mean,
        100.0 * mean / optimum
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(1).map_or("models/stapler.urdf", String::as_str);
    let points: f64 = args.get(2).map_or(Ok(16.0), |s| s.parse())?;
    let seeds: u64 = args.get(3).map_or(Ok(1), |s| s.parse())?;
    let model = load_urdf(path.as_ref(), &LoadOptions::default())?;
    // A spacing that gives the largest body about `points` boundary points, measured on the
    // default sampling (outlines of many pieces get more points than their perimeter suggests).
    let default = prepare(&model, &AnalysisSettings::builder().build()?)?;
    let most = (0..model.body_count())
        .map(|b| default.boundary.body_range(b).len())
        .max()
        .unwrap_or(1);
    let spacing = default.boundary.spacing() * most as f64 / points;
    let settings = AnalysisSettings::builder().spacing(Some(spacing)).build()?;
    let first = analyze(&model, &settings)?;
    let Some(found) = first.search.force_closure() else {
        println!("{path}: no force-closure grasp at this spacing");
        return Ok(());
    };
    let floor = found.quality;
    let Prepared {
        boundary, table, ..
    } = prepare(&model, &settings)?;
    let closure = ClosureSettings::default();
    let thorough = BasisSettings::default();
    let plan = ContactPlan::auto(&model);
    let ranges: Vec<_> = (0..model.body_count())
        .map(|b| boundary.body_range(b))
        .collect();
    let all = grasps(&ranges, plan.per_body());
    let t = Instant::now();
    let mut best = (f64::NEG_INFINITY, vec![]);
    // Grasps that reach the floor, and those of them whose weakest region is more than a point.
    let (mut above, mut wider) = (0, 0);
    for g in &all {
        let h = hull_analysis(&table.grasp_primitives(g), table.dim(), &closure);
        if !h.verdict.is_force_closure() || h.quality.is_none_or(|q| q < floor) {
            continue;
        }
        let Some(o) = region_outcome(
            &table,
            &boundary,
            g,
            floor,
            RegionRule::Primitive,
            &thorough,
            &closure,
        ) else {
            continue;
        };
        above += 1;
        if o.score.weakest > 0.0 {
            wider += 1;
        }
        if o.score.weakest > best.0 {
            best = (o.score.weakest, g.clone());
        }
    }
    let enumerate_ms = t.elapsed().as_secs_f64() * 1e3;
    let rs = RegionSearchSettings::builder(floor)
        .candidates(600)
        .seed(1)
        .rule(RegionRule::Primitive)
        .closure(closure.clone())
        .build()?;
    // The starts `analyze --objective regions` uses: Algorithm 1's grasp and its Q-improved one.
    let starts = search_starts(
        &table,
        &boundary,
        &first.search.grasp,
        &first.search.hull,
        1,
        &closure,
    );
    let t = Instant::now();
    let found = search_regions(&table, &boundary, &starts, &rs, &mut |_, _| {})
        .ok_or("no start grasp reaches the floor")?;
    let search_ms = t.elapsed().as_secs_f64() * 1e3;
    let searched = found.outcome.score.weakest;
    println!(
        "{path}: {} boundary points, {} grasps of the plan {:?}, floor q_min = {floor:.6}",
        boundary.len(),
        all.len(),
        plan.per_body()
    );
    println!(
        "optimum (all grasps): weakest region {:.2}% of its body's boundary, in {enumerate_ms:.0} ms",
        100.0 * best.0
    );
    println!(
        "{above} grasps reach the floor, {wider} of them with a weakest region of more than one point"
    );
    println!(
        "region search (600 candidates, seed 1): {:.2}%, in {search_ms:.0} ms; gap {:.2} points of share ({:.0}% of the optimum)",
        100.0 * searched,
        100.0 * (best.0 - searched),
        100.0 * searched / best.0
    );
    if seeds > 1 {
        seed_spread(&table, &boundary, &starts, floor, seeds, best.0)?;
    }
    Ok(())
}
