//! Criterion benches of every stage of the pipeline, on the paper-like models (CLI defaults) and
//! on the peer's generated chains (spacing 0.005, μ = 0.5, torque scale 1, two contacts per body).
//!
//! `cargo bench --bench pipeline` runs them all; pass criterion's options after `--`, e.g.
//! `cargo bench --bench pipeline -- --measurement-time 1 --warm-up-time 0.3 algorithm2`.
//! These are measurements, not tests: nothing here fails on timing.

mod common;

use chaingrasp::analysis::{analyze, AnalysisSettings};
use chaingrasp::closure::Wrenches;
use chaingrasp::closure::{hull_analysis, lp_verdict, small_hull_analysis, ClosureSettings};
use chaingrasp::objective::{search_regions, search_starts, RegionSearchSettings};
use chaingrasp::planar::boundary::{default_spacing, sample_boundary, CoveredPoints};
use chaingrasp::planar::kinematics::PosedModel;
use chaingrasp::planar::model::{load_urdf, LoadOptions, PlanarModel};
use chaingrasp::planar::wrench::{ContactModel, TorqueScale, WrenchSpace, WrenchTable};
use chaingrasp::regions::{contact_regions, RegionRule};
use chaingrasp::synthesis::{find_grasp, find_grasp_steered, OmegaC, SearchMethod, Steering};
use chaingrasp::Configuration;
use common::*;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use std::time::Duration;

/// A named problem: the model and the settings it runs with.
struct Case {
    name: String,
    model: PlanarModel,
    settings: AnalysisSettings,
}

fn cases() -> Vec<Case> {
    let mut v: Vec<Case> = PAPER_MODELS
        .iter()
        .map(|n| Case {
            name: n.to_string(),
            model: paper_model(n),
            settings: default_settings(SearchMethod::Paper, 1),
        })
        .collect();
    for links in [2, 4, 6] {
        let model = chain(links);
        let settings = peer_settings(&model, 0.005, SearchMethod::Paper, 1);
        v.push(Case {
            name: format!("chain-{links}"),
            model,
            settings,
        });
    }
    v
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
        .sample_size(20)
}

fn load_and_sample(c: &mut Criterion) {
    let mut g = c.benchmark_group("load_and_sample");
    for name in PAPER_MODELS {
        let path = model_path(name);
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                let m = load_urdf(&path, &LoadOptions::default()).unwrap();
                let posed = PosedModel::new(&m, &Configuration::new()).unwrap();
                let spacing = default_spacing(&m);
                black_box(sample_boundary(&posed, spacing).unwrap().len())
            })
        });
    }
    for links in [2, 6] {
        let model = chain(links);
        g.bench_function(BenchmarkId::from_parameter(format!("chain-{links}")), |b| {
            b.iter(|| {
                let posed = PosedModel::new(&model, &Configuration::new()).unwrap();
                black_box(sample_boundary(&posed, 0.005).unwrap().len())
            })
        });
    }
    g.finish();
}

fn wrench_table(c: &mut Criterion) {
    let mut g = c.benchmark_group("wrench_table");
    for case in cases() {
        let posed = PosedModel::new(&case.model, &Configuration::new()).unwrap();
        let spacing = if case.name.starts_with("chain") {
            0.005
        } else {
            default_spacing(&case.model)
        };
        let boundary = sample_boundary(&posed, spacing).unwrap();
        let scale = if case.name.starts_with("chain") {
            TorqueScale::Fixed(1.0)
        } else {
            TorqueScale::Auto
        };
        let space = WrenchSpace::new(&posed, scale).unwrap();
        g.bench_function(BenchmarkId::from_parameter(&case.name), |b| {
            b.iter(|| {
                black_box(
                    WrenchTable::new(
                        &space,
                        &boundary,
                        &ContactModel::point_with_friction(0.5).unwrap(),
                    )
                    .unwrap()
                    .dim(),
                )
            })
        });
    }
    g.finish();
}

/// The FC grasp Algorithm 1 finds with seed 1, as primitive wrenches.
fn fc_wrenches(case: &Case) -> (Vec<f64>, usize) {
    let (boundary, table, plan) = setup(&case.model, &case.settings);
    let out = find_grasp(&table, &boundary, &plan, case.settings.search());
    assert!(out.found, "{}: no FC grasp", case.name);
    (table.grasp_primitives(&out.grasp), table.dim())
}

fn hull_and_lp(c: &mut Criterion) {
    let closure = ClosureSettings::default();
    let mut hull = c.benchmark_group("hull_test");
    let cases = cases();
    let grasps: Vec<_> = cases.iter().map(fc_wrenches).collect();
    for (case, (w, d)) in cases.iter().zip(&grasps) {
        hull.bench_function(BenchmarkId::from_parameter(&case.name), |b| {
            b.iter(|| black_box(hull_analysis(Wrenches::new(w, *d), &closure).facets.len()))
        });
    }
    hull.finish();
    let mut small = c.benchmark_group("small_hull_test");
    for (case, (w, d)) in cases.iter().zip(&grasps) {
        small.bench_function(BenchmarkId::from_parameter(&case.name), |b| {
            b.iter(|| {
                black_box(
                    small_hull_analysis(Wrenches::new(w, *d), &closure)
                        .facets
                        .len(),
                )
            })
        });
    }
    small.finish();
    let mut lp = c.benchmark_group("lp_test");
    for (case, (w, d)) in cases.iter().zip(&grasps) {
        lp.bench_function(BenchmarkId::from_parameter(&case.name), |b| {
            b.iter(|| black_box(lp_verdict(Wrenches::new(w, *d), &closure).margin))
        });
    }
    lp.finish();
}

fn searches(c: &mut Criterion) {
    for (group, method) in [
        ("algorithm1", SearchMethod::Paper),
        ("random_search", SearchMethod::Random),
    ] {
        let mut g = c.benchmark_group(group);
        for case in cases() {
            if method == SearchMethod::Paper && case.name == "chain-6" {
                // Algorithm 1 needs a hull per iteration: seconds here (see BENCHMARKS.md).
                continue;
            }
            let s = settings_for(&case, method);
            let (boundary, table, plan) = setup(&case.model, &s);
            g.bench_function(BenchmarkId::from_parameter(&case.name), |b| {
                // Seeds 1..=16 in turn, so the time is the mean over seeds.
                let mut seed = 0u64;
                b.iter(|| {
                    seed = seed % 16 + 1;
                    let search = s.search().with_seed(seed);
                    black_box(find_grasp(&table, &boundary, &plan, &search).iterations)
                })
            });
        }
        g.finish();
    }
}

/// Algorithm 1 per iteration (per grasp tried): seeds 1, 2, ... in turn, the time over the
/// iterations they took.
fn algorithm1_per_iteration(c: &mut Criterion) {
    let mut g = c.benchmark_group("algorithm1_per_iteration");
    for case in cases() {
        if case.name == "chain-6" {
            continue;
        }
        let (boundary, table, plan) = setup(&case.model, &case.settings);
        g.bench_function(BenchmarkId::from_parameter(&case.name), |b| {
            b.iter_custom(|iters| {
                let (mut done, mut seed) = (0u64, 0u64);
                let t = std::time::Instant::now();
                while done < iters {
                    seed += 1;
                    let search = case.settings.search().with_seed(seed);
                    done += find_grasp(&table, &boundary, &plan, &search).iterations as u64;
                }
                t.elapsed().mul_f64(iters as f64 / done as f64)
            })
        });
    }
    g.finish();
}

/// The region search per candidate grasp (`--objective regions` at the floor `Q` of Algorithm 1's
/// grasp, 600 candidates from its two starts, seeds in turn): the time over the candidates
/// evaluated.
fn region_search_per_candidate(c: &mut Criterion) {
    let mut g = c.benchmark_group("region_search_per_candidate");
    for case in cases() {
        if case.name.starts_with("chain") {
            continue;
        }
        let (boundary, table, plan) = setup(&case.model, &case.settings);
        let closure = ClosureSettings::default();
        let found = find_grasp(&table, &boundary, &plan, case.settings.search());
        let q = found.hull.quality.expect("FC");
        let starts = search_starts(&table, &boundary, &found.grasp, &found.hull, 1, &closure);
        g.bench_function(BenchmarkId::from_parameter(&case.name), |b| {
            b.iter_custom(|iters| {
                let (mut done, mut seed) = (0u64, 0u64);
                let t = std::time::Instant::now();
                while done < iters {
                    seed += 1;
                    let rs = RegionSearchSettings::builder(q)
                        .candidates(600)
                        .seed(seed)
                        .build()
                        .expect("valid");
                    let out = search_regions(&table, &boundary, &starts, &rs, &mut |_| {});
                    done += out.map_or(600, |o| o.candidates) as u64;
                }
                t.elapsed().mul_f64(iters as f64 / done as f64)
            })
        });
    }
    g.finish();
}

/// Algorithm 1 as the paper runs it (`--objective first --covered allow --finger-width 0`) on the
/// paper models, seeds 0–9 in turn (the time is the mean over those seeds): `margin-small` is
/// the default (`Ω_C` by the margin, steered by the small hull), `margin-qhull` the same rule
/// steered by Qhull at every step (the same course, `tests/integration/synthesis_steering.rs`,
/// so the ratio of the two is the small hull's gain alone), and `exact-qhull` Algorithm 1 as
/// the default floor runs it (`OmegaC::Exact`), another course wherever a step met a point on a
/// critical hyperplane.
fn algorithm1_steering(c: &mut Criterion) {
    let mut g = c.benchmark_group("algorithm1_steering");
    for name in PAPER_MODELS {
        let model = paper_model(name);
        let settings = AnalysisSettings::builder()
            .objective(chaingrasp::Objective::First)
            .covered(CoveredPoints::Allow)
            .finger_width(Some(0.0))
            .build()
            .expect("valid settings");
        let (boundary, table, plan) = setup(&model, &settings);
        for (label, rule, steering) in [
            ("margin-small", OmegaC::Margin, Steering::SmallHull),
            ("margin-qhull", OmegaC::Margin, Steering::Qhull),
            ("exact-qhull", OmegaC::Exact, Steering::Qhull),
        ] {
            let search = settings.search().with_omega_c(rule);
            g.bench_function(BenchmarkId::new(label, name), |b| {
                let mut seed = 9u64;
                b.iter(|| {
                    seed = (seed + 1) % 10;
                    let s = search.with_seed(seed);
                    black_box(find_grasp_steered(&table, &boundary, &plan, &s, steering).iterations)
                })
            });
        }
    }
    g.finish();
}

fn settings_for(case: &Case, method: SearchMethod) -> AnalysisSettings {
    if case.name.starts_with("chain") {
        peer_settings(&case.model, 0.005, method, 1)
    } else {
        default_settings(method, 1)
    }
}

fn algorithm2(c: &mut Criterion) {
    let mut g = c.benchmark_group("algorithm2");
    for case in cases() {
        let (boundary, table, plan) = setup(&case.model, &case.settings);
        let out = find_grasp(&table, &boundary, &plan, case.settings.search());
        let q = out.hull.quality.unwrap();
        g.bench_function(BenchmarkId::from_parameter(&case.name), |b| {
            b.iter(|| {
                black_box(
                    contact_regions(
                        &table,
                        &boundary,
                        &out.grasp,
                        &out.hull,
                        RegionRule::Primitive,
                        q,
                    )
                    .len(),
                )
            })
        });
    }
    g.finish();
}

fn whole_analysis(c: &mut Criterion) {
    let mut g = c.benchmark_group("analysis");
    for case in cases() {
        if case.name == "chain-6" {
            continue;
        }
        g.bench_function(BenchmarkId::from_parameter(&case.name), |b| {
            b.iter(|| black_box(analyze(&case.model, &case.settings).unwrap().regions.len()))
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = config();
    targets = load_and_sample, wrench_table, hull_and_lp, searches, algorithm1_per_iteration,
        algorithm1_steering, region_search_per_candidate, algorithm2, whole_analysis
}
criterion_main!(benches);
