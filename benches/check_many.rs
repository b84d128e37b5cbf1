//! `analysis::check_many` on 10^4 grasps against a loop of one-grasp checks, on the paper-like
//! models (CLI defaults; random grasps of the automatic contact plan, seed 7):
//!
//! - `check_loop`: what Python's `chaingrasp.check` decides when called (a grasp shown not
//!   force-closure without Qhull gets no hull; every other grasp gets Qhull's);
//! - `check_grasp_loop`: `analysis::check_grasp`, what `chaingrasp check` runs (Qhull's hull and
//!   the LP test);
//! - `quick_closure_loop`: what `check_many` did before it refuted grasps without a hull, on one
//!   thread: one build of the small hull a grasp (`quick_closure`), Qhull for what it leaves;
//! - `check_many/1` and `check_many/N`: one thread and every core.
//!
//! Before the timings, each model's line says how many of the grasps each method decided
//! (`check_many_labelled` on one thread) and how many are force-closure.
//!
//! `cargo bench --bench check_many`; criterion's options after `--`. A measurement, not a test.

mod common;

use chaingrasp::analysis::{check_grasp, check_many, check_many_labelled, prepare};
use chaingrasp::closure::{
    clearly_not_force_closure, hull_analysis, quick_closure, QuickClosure, Wrenches,
};
use chaingrasp::surface::BodyGraph;
use chaingrasp::synthesis::{ContactPlan, SearchMethod};
use common::*;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use rand::{Rng, SeedableRng};
use std::hint::black_box;
use std::time::Duration;

const GRASPS: usize = 10_000;

fn bench(c: &mut Criterion) {
    let threads = std::thread::available_parallelism().map_or(1, usize::from);
    for name in PAPER_MODELS {
        let model = paper_model(name);
        let settings = default_settings(SearchMethod::Paper, 1);
        let p = prepare(&model, &settings).expect("shipped model prepares");
        let closure = settings.search().closure().clone();
        let slots = ContactPlan::auto(&BodyGraph::planar(&model)).slots();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let grasps: Vec<Vec<usize>> = (0..GRASPS)
            .map(|_| {
                slots
                    .iter()
                    .map(|&b| rng.random_range(p.boundary.body_range(b)))
                    .collect()
            })
            .collect();
        let d = p.table.dim();
        let mut decided = std::collections::BTreeMap::new();
        let mut fc = 0;
        for m in check_many_labelled(&p.table, &grasps, &closure, 1) {
            *decided.entry(m.method.label()).or_insert(0) += 1;
            fc += usize::from(m.quality.is_some());
        }
        println!("check_many/{name}: {GRASPS} grasps, {fc} force-closure; decided by {decided:?}");
        let mut g = c.benchmark_group(format!("check_many/{name}"));
        g.bench_function("check_loop", |b| {
            b.iter(|| {
                let n = grasps
                    .iter()
                    .filter(|g| {
                        let w = p.table.grasp_primitives(g);
                        !clearly_not_force_closure(Wrenches::new(&w, d), &closure)
                            && hull_analysis(Wrenches::new(&w, d), &closure)
                                .verdict
                                .is_force_closure()
                    })
                    .count();
                black_box(n)
            })
        });
        g.bench_function("check_grasp_loop", |b| {
            b.iter(|| {
                let n = grasps
                    .iter()
                    .filter(|g| {
                        check_grasp(&p.table, g, &closure)
                            .hull
                            .verdict
                            .is_force_closure()
                    })
                    .count();
                black_box(n)
            })
        });
        g.bench_function("quick_closure_loop", |b| {
            b.iter(|| {
                let n = grasps
                    .iter()
                    .filter(|g| {
                        let w = p.table.grasp_primitives(g);
                        match quick_closure(Wrenches::new(&w, d), &closure) {
                            QuickClosure::NotForceClosure => false,
                            QuickClosure::ForceClosure(_) => true,
                            _ => hull_analysis(Wrenches::new(&w, d), &closure)
                                .verdict
                                .is_force_closure(),
                        }
                    })
                    .count();
                black_box(n)
            })
        });
        for t in [1, threads] {
            g.bench_function(BenchmarkId::new("check_many", t), |b| {
                b.iter(|| black_box(check_many(&p.table, &grasps, &closure, t)))
            });
        }
        g.finish();
    }
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(5))
        .sample_size(10)
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench
}
criterion_main!(benches);
