//! The pipeline on spatial models (docs/spatial.md §15): `analysis::analyze_spatial` finds a
//! force-closure grasp on every shipped spatial model and PartNet-Mobility fixture, hull and LP
//! agreeing; its patches are connected on the surface graph, reachable, a finger width apart, and
//! keep the guarantee on grasps sampled from them, checked from the report's JSON alone by an
//! independent rebuild of each sample's pyramid.
use crate::common;
use crate::common::report_v2::{pyramid_rows, v3};

use chaingrasp::analysis::{
    analyze_spatial, AnalysisSettings, Objective, RadiusLimitReason, SpatialAnalysis,
};
use chaingrasp::closure::Wrenches;
use chaingrasp::closure::{hull_analysis, ClosureSettings, HullMethod};
use chaingrasp::planar::model::LoadOptions;
use chaingrasp::regions::verify_regions;
use chaingrasp::spatial::{
    analysis_report, auto_contacts, geodesic_radius, load_spatial_urdf, SpatialModel,
    SpatialSettings, MAX_HULL_ROWS,
};
use chaingrasp::surface::{ContactSurface, ContactWrenches};
use rand::{Rng, SeedableRng};
use serde_json::Value;
use std::collections::{HashSet, VecDeque};

fn model(name: &str) -> SpatialModel {
    let path = common::repo().join("models/spatial").join(name);
    load_spatial_urdf(&path, &LoadOptions::default()).unwrap()
}

fn settings(objective: Objective, candidates: Option<usize>, verify: usize) -> AnalysisSettings {
    AnalysisSettings::builder()
        .objective(objective)
        .candidates(candidates)
        .verify(verify)
        .build()
        .unwrap()
}

/// The grasp is force-closure by the method that decided, the LP agrees, and the contacts are
/// reachable samples of the plan's bodies standing a finger width apart in the world.
fn check_grasp(name: &str, a: &SpatialAnalysis<'_>) {
    let o = &a.outcome;
    assert!(
        o.search.found,
        "{name}: no grasp in {} iterations",
        o.search.iterations
    );
    assert!(o.search.hull.verdict.is_force_closure(), "{name}");
    assert_eq!(
        o.lp.verdict.verdict.is_force_closure(),
        o.search.hull.verdict.is_force_closure(),
        "{name}: hull and LP disagree"
    );
    assert!(o.search.hull.quality.unwrap() > 0.0, "{name}");
    let s = a.surface();
    let g = &o.search.grasp;
    assert_eq!(g.len(), o.plan.total_contacts(), "{name}");
    for (k, &i) in g.iter().enumerate() {
        assert!(a.prepared.reachable[i], "{name}: contact {k} is covered");
        for &j in &g[..k] {
            let d = (a.prepared.world[i] - a.prepared.world[j]).norm();
            assert!(d >= a.finger_width, "{name}: contacts {d} apart");
        }
    }
    assert!(s.fits(g));
}

#[test]
fn every_primitive_model_gets_a_force_closure_grasp_from_the_pipeline() {
    for (name, dim) in [
        ("box-lid.urdf", 7),
        ("pliers-3d.urdf", 7),
        ("door-handle.urdf", 8),
        ("drawer.urdf", 7),
        ("laptop.urdf", 7),
    ] {
        let m = model(name);
        let a = analyze_spatial(
            &m,
            &SpatialSettings::default(),
            &settings(Objective::First, None, 0),
        )
        .unwrap();
        assert_eq!(a.prepared.table.dim, dim, "{name}");
        assert_eq!(a.outcome.plan.per_body(), auto_contacts(&m).as_slice());
        // At 7–8 dimensions every figure is the hull's (docs/spatial.md §15).
        assert_eq!(a.outcome.search.hull.method, HullMethod::Qhull, "{name}");
        check_grasp(name, &a);
    }
}

/// A pyramid of many edges gives a grasp more rows than the analysis builds hulls of
/// (`spatial::MAX_HULL_ROWS`): every stage decides without the hull, as above the hull's
/// dimension, the patches still keep the guarantee, and the report says why there is no hull.
/// Before the limit, Algorithm 1 on the box lid with 24 edges ran for minutes in Qhull's merging.
#[test]
fn a_pyramid_of_many_edges_is_decided_without_the_hull() {
    let m = model("box-lid.urdf");
    let spatial = SpatialSettings::builder().cone_edges(24).build().unwrap();
    let a = analyze_spatial(&m, &spatial, &settings(Objective::First, None, 200)).unwrap();
    let rows = a.outcome.plan.total_contacts() * 24;
    assert!(rows > MAX_HULL_ROWS, "{rows} rows");
    assert_eq!(a.outcome.search.hull.method, HullMethod::LpBound);
    assert!(a.settings.search().closure().max_hull_dim() < a.prepared.table.dim);
    check_grasp("box-lid, 24 edges", &a);
    let v = a.outcome.verification.as_ref().unwrap();
    assert_eq!((v.samples, v.violations), (200, 0));
    let r: Value = serde_json::from_str(&chaingrasp::report::to_json(&analysis_report(
        &a, &spatial, "test", false,
    )))
    .unwrap();
    let why = r["grasp"]["hull_not_tried"].as_str().unwrap();
    assert!(why.contains(&format!("{rows} rows")), "{why}");
    assert_eq!(r["grasp"]["hull"]["method"], "lp-bound");

    // With the default eight edges the same model's grasps have their hulls, and no such note.
    let spatial = SpatialSettings::default();
    let a = analyze_spatial(&m, &spatial, &settings(Objective::First, None, 0)).unwrap();
    assert_eq!(a.outcome.search.hull.method, HullMethod::Qhull);
    let r: Value = serde_json::from_str(&chaingrasp::report::to_json(&analysis_report(
        &a, &spatial, "test", false,
    )))
    .unwrap();
    assert!(r["grasp"].get("hull_not_tried").is_none());
}

/// Samples reachable from the contact's over the surface graph without leaving the patch.
fn connected(a: &SpatialAnalysis<'_>, patch: &[usize]) -> bool {
    let inside: HashSet<usize> = patch.iter().copied().collect();
    let mut seen = HashSet::from([patch[0]]);
    let mut queue = VecDeque::from([patch[0]]);
    while let Some(i) = queue.pop_front() {
        for &j in a.prepared.samples.neighbors(i) {
            if inside.contains(&j) && seen.insert(j) {
                queue.push_back(j);
            }
        }
    }
    seen.len() == inside.len()
}

/// Patches of the default objective (at a small candidate count, for the test's time): one a
/// contact, each connected on the surface graph, of reachable samples of the contact's body, the
/// contact's own first; a finger width apart; the shares the areas' sums; `--verify` finds no
/// violation; and grasps of one sample a patch, rebuilt from the report's JSON alone, are
/// force-closure with `Q ≥ q_min` by an independent hull.
#[test]
fn patches_keep_the_guarantee_checked_from_the_report_alone() {
    // The region search on one model (its floor's ten runs of Algorithm 1 are the cost), the
    // patches of Algorithm 1's grasp (Algorithm 2 on the whole hull) on two more.
    for (name, objective) in [
        ("laptop.urdf", Objective::Regions),
        ("box-lid.urdf", Objective::First),
        ("drawer.urdf", Objective::First),
    ] {
        let m = model(name);
        let spatial = SpatialSettings::default();
        let candidates = (objective == Objective::Regions).then_some(30);
        let a = analyze_spatial(&m, &spatial, &settings(objective, candidates, 100)).unwrap();
        check_grasp(name, &a);
        let o = &a.outcome;
        let floor = o.min_quality.unwrap();
        assert!(
            o.search.hull.quality.unwrap() >= floor * (1.0 - 1e-12),
            "{name}"
        );
        assert_eq!(o.regions.len(), o.search.grasp.len(), "{name}");
        let s = a.surface();
        for (k, r) in o.regions.iter().enumerate() {
            assert_eq!(
                r.indices[0], o.search.grasp[k],
                "{name}: patch {k} starts at its contact"
            );
            assert!(r.indices.iter().all(|&i| a.prepared.reachable[i]), "{name}");
            assert!(r.indices.iter().all(|&i| s.body(i) == r.body), "{name}");
            assert!(
                connected(&a, &r.indices),
                "{name}: patch {k} is not connected"
            );
        }
        let v = o.verification.as_ref().unwrap();
        assert_eq!((v.samples, v.violations), (100, 0), "{name}");
        let check = verify_regions(
            &a.prepared.table,
            &o.regions,
            floor,
            100,
            7,
            &ClosureSettings::default(),
        );
        assert_eq!(check.violations, 0, "{name}");

        let text = chaingrasp::report::to_json(&analysis_report(&a, &spatial, "asked for", false));
        let r: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(r["schema"], "chaingrasp/report-v2");
        let patches = r["icrs"].as_array().unwrap();
        assert_eq!(patches.len(), o.regions.len());
        assert_eq!(patches.iter().filter(|p| p["weakest"] == true).count(), 1);
        let w = r["settings"]["finger_width"].as_f64().unwrap();
        if let Some(sep) = r["icr_separation"].as_f64() {
            assert!(sep >= w, "{name}: patches {sep} apart, fingers {w}");
        }
        let bodies = r["model"]["bodies"].as_array().unwrap();
        for p in patches {
            let areas: f64 = p["areas"]
                .as_array()
                .unwrap()
                .iter()
                .map(|a| a.as_f64().unwrap())
                .sum();
            let body = bodies.iter().find(|b| b["name"] == p["body"]).unwrap();
            let share = areas / body["surface_area"].as_f64().unwrap();
            assert!(
                (share - p["area_fraction"].as_f64().unwrap()).abs() < 1e-12,
                "{name}"
            );
            assert!(p["geodesic_radius"].as_f64().unwrap() >= 0.0);
        }
        let contacts = r["grasp"]["contacts"].as_array().unwrap();
        let q_min = r["objective"]["floor"].as_f64().unwrap();
        let dim = r["wrench_space"]["dimension"].as_u64().unwrap() as usize;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for _ in 0..60 {
            let mut rows = vec![];
            for p in patches {
                let k = p["contact"].as_u64().unwrap() as usize;
                let at = rng.random_range(0..p["points"].as_array().unwrap().len());
                rows.extend(pyramid_rows(
                    &r,
                    v3(&p["points"][at]),
                    v3(&p["normals"][at]),
                    v3(&p["tangents"][at]),
                    contacts[k]["path"].as_array().unwrap(),
                ));
            }
            let h = hull_analysis(Wrenches::new(&rows, dim), &ClosureSettings::default());
            assert!(
                h.verdict.is_force_closure(),
                "{name}: a sampled grasp is not FC"
            );
            let q = h.quality.unwrap();
            assert!(
                q >= q_min * (1.0 - 1e-9),
                "{name}: Q {q} below the floor {q_min}"
            );
        }
    }
}

/// Every PartNet-Mobility fixture gets a force-closure grasp through the pipeline (hull and LP
/// agreeing, or the LP deciding above the hull's dimension, labelled).
#[test]
fn every_partnet_fixture_gets_a_force_closure_grasp() {
    let dir = common::repo().join("../shared/fixtures/partnet");
    if !dir.is_dir() {
        eprintln!("skipped: the PartNet-Mobility fixtures (../shared/fixtures/partnet beside the checkout) are not here");
        return;
    }
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.ok()?.path().join("mobility.urdf");
            p.is_file().then_some(p)
        })
        .collect();
    files.sort();
    assert!(!files.is_empty());
    for path in files {
        let name = path.display().to_string();
        let m = load_spatial_urdf(&path, &LoadOptions::default()).unwrap();
        let a = analyze_spatial(
            &m,
            &SpatialSettings::default(),
            &settings(Objective::First, None, 0),
        )
        .unwrap();
        check_grasp(&name, &a);
        let expected = if a.prepared.table.dim <= chaingrasp::spatial::DEFAULT_MAX_HULL_DIM {
            HullMethod::Qhull
        } else {
            HullMethod::LpBound
        };
        assert_eq!(a.outcome.search.hull.method, expected, "{name}");
    }
}

/// Each patch's radius limit is what it says, checked on its own: the sample lies outside the
/// patch at the stated graph distance or farther from the contact (so the patch's radius is at
/// most it), and it is covered, or within a finger width of another contact, or the grasp with
/// the patch's contact moved there alone is not force-closure or below `q_min` by an independent
/// Qhull build. The report carries the same limits.
#[test]
fn radius_limits_are_true_bounds() {
    let mut limits_seen = 0;
    for name in [
        "laptop.urdf",
        "box-lid.urdf",
        "drawer.urdf",
        "pliers-3d.urdf",
    ] {
        let m = model(name);
        let spatial = SpatialSettings::default();
        let a = analyze_spatial(&m, &spatial, &settings(Objective::First, None, 0)).unwrap();
        let o = &a.outcome;
        let q_min = o.min_quality.unwrap();
        let h = a.prepared.samples.spacing;
        let limits = a.radius_limits(2.0 * h, 16);
        let report = analysis_report(&a, &spatial, "test", false);
        let patches = report.icrs.as_ref().unwrap();
        assert_eq!(limits.len(), o.regions.len(), "{name}");
        let s = a.surface();
        let grasp = &o.search.grasp;
        for ((r, limit), p) in o.regions.iter().zip(&limits).zip(patches) {
            let start = a.prepared.samples.ranges[r.body].start;
            assert_eq!(
                p.radius_limit.as_ref().map(|l| l.index + start),
                limit.map(|l| l.sample),
                "{name}"
            );
            let Some(l) = limit else { continue };
            limits_seen += 1;
            assert!(
                !r.indices.contains(&l.sample),
                "{name}: the limit is in the patch"
            );
            assert_eq!(s.body(l.sample), r.body, "{name}");
            assert!(l.distance <= 2.0 * h * (1.0 + 1e-12), "{name}");
            assert!(
                p.geodesic_radius <= l.distance * (1.0 + 1e-12),
                "{name}: radius {} beyond its limit {}",
                p.geodesic_radius,
                l.distance
            );
            // A graph path is at least the straight line.
            let straight = (a.prepared.samples.points[l.sample]
                - a.prepared.samples.points[r.indices[0]])
                .norm();
            assert!(straight <= l.distance * (1.0 + 1e-12), "{name}");
            match l.reason {
                RadiusLimitReason::Covered => assert!(!s.reachable(l.sample), "{name}"),
                RadiusLimitReason::Finger { other } => {
                    assert_ne!(other, r.contact);
                    assert!(!s.apart(l.sample, grasp[other]), "{name}");
                }
                RadiusLimitReason::Quality { quality } => {
                    let mut moved = grasp.clone();
                    moved[r.contact] = l.sample;
                    let t = &a.prepared.table;
                    let hull = hull_analysis(
                        Wrenches::new(&t.grasp_primitives(&moved), t.dim()),
                        &ClosureSettings::default(),
                    );
                    assert_eq!(hull.method, HullMethod::Qhull, "{name}");
                    match quality {
                        None => assert!(!hull.verdict.is_force_closure(), "{name}"),
                        Some(q) => {
                            assert!(hull.verdict.is_force_closure(), "{name}");
                            assert!(q < q_min, "{name}");
                            approx::assert_relative_eq!(
                                hull.quality.unwrap(),
                                q,
                                max_relative = 1e-9
                            );
                        }
                    }
                }
                _ => unreachable!("a reason this test does not know"),
            }
        }
    }
    assert!(
        limits_seen > 0,
        "no patch had a limit: the test checked nothing"
    );
}

/// The share limit is the share of the contact's component among the samples a single move
/// keeps at the floor, flooded here again without a budget and without trusting the patch's
/// own samples: so it bounds every sound patch of the grasp, the reported one included.
#[test]
fn share_limits_are_true_bounds() {
    let mut limits_seen = 0;
    for name in ["drawer.urdf", "box-lid.urdf"] {
        let m = model(name);
        let spatial = SpatialSettings::default();
        let a = analyze_spatial(&m, &spatial, &settings(Objective::First, None, 0)).unwrap();
        let o = &a.outcome;
        let q_min = o.min_quality.unwrap();
        let limits = a.share_limits(0.01, 48);
        let report = analysis_report(&a, &spatial, "test", false);
        let patches = report.icrs.as_ref().unwrap();
        let (s, samples, t) = (a.surface(), &a.prepared.samples, &a.prepared.table);
        let grasp = &o.search.grasp;
        let shares = a.region_shares();
        for (((r, limit), p), share) in o.regions.iter().zip(&limits).zip(patches).zip(&shares) {
            assert_eq!(
                p.share_limit.as_ref().map(|l| l.area_fraction),
                limit.map(|l| l.area_fraction),
                "{name}"
            );
            let Some(l) = limit else { continue };
            limits_seen += 1;
            assert!(l.area_fraction < 0.01, "{name}");
            assert!(*share <= l.area_fraction * (1.0 + 1e-12), "{name}");
            let passes = |i: usize| {
                if !s.reachable(i)
                    || (0..grasp.len()).any(|j| j != r.contact && !s.apart(i, grasp[j]))
                {
                    return false;
                }
                let mut moved = grasp.clone();
                moved[r.contact] = i;
                let hull = hull_analysis(
                    Wrenches::new(&t.grasp_primitives(&moved), t.dim()),
                    &ClosureSettings::default(),
                );
                hull.verdict.is_force_closure() && hull.quality.unwrap() >= q_min * (1.0 - 1e-9)
            };
            let contact = grasp[r.contact];
            let mut seen = HashSet::from([contact]);
            let mut queue = VecDeque::from([contact]);
            let mut component = Vec::new();
            while let Some(i) = queue.pop_front() {
                if i != contact && !passes(i) {
                    continue;
                }
                component.push(i);
                queue.extend(samples.neighbors(i).iter().filter(|&&j| seen.insert(j)));
            }
            assert!(
                r.indices.iter().all(|i| component.contains(i)),
                "{name}: a patch sample outside the component"
            );
            let area: f64 = component.iter().map(|&i| samples.area[i]).sum();
            approx::assert_relative_eq!(
                area / s.body_measure(r.body),
                l.area_fraction,
                max_relative = 1e-9
            );
            assert_eq!(component.len(), l.samples, "{name}");
        }
    }
    assert!(
        limits_seen > 0,
        "no patch had a share limit: the test checked nothing"
    );
}

/// The aim point is the patch's sample with the largest geodesic radius in the patch, found
/// again here by measuring the radius from every sample; it is never worse than the contact.
#[test]
fn the_aim_point_has_the_largest_radius_in_its_patch() {
    let m = model("laptop.urdf");
    let spatial = SpatialSettings::default();
    let a = analyze_spatial(&m, &spatial, &settings(Objective::First, None, 0)).unwrap();
    let report = analysis_report(&a, &spatial, "test", false);
    let samples = &a.prepared.samples;
    let mut better = 0;
    for (r, p) in a.outcome.regions.iter().zip(report.icrs.as_ref().unwrap()) {
        let start = samples.ranges[r.body].start;
        let radii: Vec<f64> = r
            .indices
            .iter()
            .map(|&i| geodesic_radius(samples, i, &r.indices))
            .collect();
        let best = radii.iter().copied().fold(0.0, f64::max);
        assert!(r.indices.contains(&(p.aim.index + start)));
        assert_eq!(p.aim.radius, best);
        assert_eq!(
            geodesic_radius(samples, p.aim.index + start, &r.indices),
            best
        );
        assert!(p.aim.radius >= p.geodesic_radius);
        if p.aim.radius > p.geodesic_radius {
            better += 1;
        }
    }
    assert!(
        better > 0,
        "no patch's aim beats its contact: the test shows nothing"
    );
}
