//! The geometry seam carries the spatial geometry: Algorithm 1, the climb on `Q`, Algorithm 2
//! (the per-primitive rule over the surface graph) and the region search, written once and
//! reading the geometry through `ContactSurface` and `ContactWrenches`, run on a shipped spatial
//! model's samples and pyramid rows, and what they find is confirmed by the spatial stage's own
//! verdict (`spatial::decide_grasp`) and by grasps sampled from the regions.
use crate::common;

use chaingrasp::closure::{ClosureSettings, HullMethod};
use chaingrasp::objective::{search_regions, search_starts, RegionSearchSettings};
use chaingrasp::planar::model::LoadOptions;
use chaingrasp::regions::{
    body_perimeter, boundary_fraction, contact_regions, region_arc_length, verify_regions,
    ContactRegion, RegionRule,
};
use chaingrasp::spatial::{
    auto_contacts, decide_grasp, load_spatial_urdf, reachability, sample_surface, BodyMeshes,
    FrictionPyramid, GraspDecision, PrimitiveTable, SpatialConfiguration, SpatialModel,
    SurfaceSamples, WrenchMap, DEFAULT_MAX_FACETS,
};
use chaingrasp::surface::{BodyGraph, ContactSurface, ContactWrenches, Covered};
use chaingrasp::synthesis::{find_grasp, ContactPlan, SearchMethod, SearchSettings};
use rand::{Rng, SeedableRng};

/// The box with its hinged lid, closed, sampled, with its pyramid rows (8 edges, `μ = 0.5`) and
/// which samples a finger reaches (the box's top, under the lid, is covered).
struct Spatial {
    model: SpatialModel,
    samples: SurfaceSamples,
    table: PrimitiveTable,
    reachable: Vec<bool>,
}

fn box_lid() -> Spatial {
    let path = common::repo().join("models/spatial/box-lid.urdf");
    let model = load_spatial_urdf(&path, &LoadOptions::default()).unwrap();
    let samples = sample_surface(&model, None).unwrap();
    let posed = model.pose(&SpatialConfiguration::zero(&model)).unwrap();
    let map = WrenchMap::new(&posed, None).unwrap();
    let table = PrimitiveTable::new(&map, &samples, &FrictionPyramid::new(0.5, 8).unwrap());
    let meshes = BodyMeshes::new(&model).unwrap();
    let reachable = reachability(&posed, &samples, &meshes, samples.spacing);
    Spatial {
        model,
        samples,
        table,
        reachable,
    }
}

/// The spatial model's bodies as the contact plan reads them.
fn graph(model: &SpatialModel) -> BodyGraph {
    let bodies = model
        .bodies
        .iter()
        .map(|b| (b.name.clone(), b.links.clone()))
        .collect();
    let joints: Vec<(usize, usize)> = model.joints.iter().map(|j| (j.parent, j.child)).collect();
    BodyGraph::new(bodies, &joints, model.wrench_dim())
}

fn decide(s: &Spatial, grasp: &[usize]) -> GraspDecision {
    decide_grasp(
        &s.table,
        grasp,
        &ClosureSettings::default(),
        DEFAULT_MAX_FACETS,
    )
    .unwrap()
}

/// Algorithm 1 as the pipeline runs it (seed 1) on the box with its lid: a grasp the spatial
/// verdict confirms force-closure, by hull and LP alike.
fn algorithm_1(s: &Spatial) -> (Vec<usize>, GraspDecision, ContactPlan) {
    let surface = Covered::new(&s.samples, &s.reachable);
    let plan = ContactPlan::from_counts(auto_contacts(&s.model));
    plan.validate(&graph(&s.model), &surface, s.table.per_point)
        .unwrap();
    let found = find_grasp(&s.table, &surface, &plan, &SearchSettings::default());
    assert!(found.found, "Algorithm 1: {} iterations", found.iterations);
    let d = decide(s, &found.grasp);
    assert!(d.is_force_closure() && d.methods_agree());
    assert_eq!(d.method(), HullMethod::Qhull);
    // The search's own hull is the verdict's: the same rows, the same Q (within a relative
    // `1e-9` where the search handed out the small hull's, conventions §4).
    let (q, dq) = (found.hull.quality.unwrap(), d.quality().unwrap());
    assert!((q - dq).abs() <= 1e-9 * dq, "Q {q} vs the verdict's {dq}");
    (found.grasp, d, plan)
}

#[test]
fn algorithm_1_finds_a_force_closure_grasp_of_a_spatial_model_through_the_seam() {
    let s = box_lid();
    assert_eq!(s.table.dim(), 7);
    assert_eq!(s.table.primitives_per_point(), 8);
    let (grasp, d, plan) = algorithm_1(&s);
    // Every contact on its slot's body, on a sample a finger reaches, all different.
    for (k, &b) in plan.slots().iter().enumerate() {
        assert_eq!(s.samples.body[grasp[k]], b);
        assert!(s.reachable[grasp[k]], "contact {k}");
    }
    let mut distinct = grasp.clone();
    distinct.sort_unstable();
    distinct.dedup();
    assert_eq!(distinct.len(), grasp.len());
    // The covered samples (the box's top, under the lid) exist, so reachability was asked.
    assert!(s.reachable.iter().any(|r| !r));
    // The random restarts carry over too, and the climb on Q raises the quality.
    let random = SearchSettings::default().with_method(SearchMethod::Random);
    let surface = Covered::new(&s.samples, &s.reachable);
    let restarts = find_grasp(&s.table, &surface, &plan, &random);
    assert!(restarts.found);
    assert!(decide(&s, &restarts.grasp).is_force_closure());
    let hull = decide(&s, &grasp).hull;
    let [_, climbed] = search_starts(
        &s.table,
        &surface,
        &grasp,
        &hull,
        1,
        &ClosureSettings::default(),
    );
    let c = decide(&s, &climbed);
    assert!(c.is_force_closure());
    assert!(
        c.quality().unwrap() > d.quality().unwrap(),
        "the climb moved"
    );
}

/// `samples` grasps of one point drawn from each region, decided by the spatial verdict: every
/// one force-closure with `Q ≥ q_min` (to round-off). Returns the smallest `Q` met.
fn sampled_quality(s: &Spatial, regions: &[ContactRegion], q_min: f64, samples: usize) -> f64 {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut worst = f64::INFINITY;
    for _ in 0..samples {
        let g: Vec<usize> = regions
            .iter()
            .map(|r| r.indices[rng.random_range(0..r.indices.len())])
            .collect();
        let d = decide(s, &g);
        assert!(d.is_force_closure(), "{g:?}");
        let q = d.quality().unwrap();
        assert!(q >= q_min * (1.0 - 1e-9), "{g:?}: Q = {q} < {q_min}");
        worst = worst.min(q);
    }
    worst
}

#[test]
fn algorithm_2_grows_regions_over_the_surface_graph_that_keep_the_guarantee() {
    let s = box_lid();
    let (grasp, d, _) = algorithm_1(&s);
    let surface = Covered::new(&s.samples, &s.reachable);
    let q = d.quality().unwrap();
    let q_min = 0.5 * q;
    let regions = contact_regions(
        &s.table,
        &surface,
        &grasp,
        &d.hull,
        RegionRule::Primitive,
        q_min,
    );
    assert_eq!(regions.len(), grasp.len());
    for (k, r) in regions.iter().enumerate() {
        assert_eq!((r.contact, r.indices[0]), (k, grasp[k]));
        assert!(r.indices.iter().all(|&i| s.samples.body[i] == r.body));
        assert!(r.indices.iter().all(|&i| s.reachable[i]));
        // Grown along the surface graph: each point after the contact neighbours an earlier one.
        for (n, &i) in r.indices.iter().enumerate().skip(1) {
            assert!(
                r.indices[..n]
                    .iter()
                    .any(|&j| s.samples.neighbors(j).contains(&i)),
                "contact {k}: sample {i} joined without a neighbour"
            );
        }
        // Measured by area: the region's samples' areas over its body's.
        let area: f64 = r.indices.iter().map(|&i| s.samples.area[i]).sum();
        let body: f64 = s.samples.area[s.samples.ranges[r.body].clone()]
            .iter()
            .sum();
        assert!((region_arc_length(&surface, r) - area).abs() <= 1e-12 * body);
        assert!((body_perimeter(&surface, r.body) - body).abs() <= 1e-12 * body);
        assert!((boundary_fraction(&surface, r) - area / body).abs() < 1e-12);
    }
    // Not the contacts alone, so the sampling below tests the regions' guarantee.
    for r in &regions {
        assert!(
            r.indices.len() > 1,
            "contact {}: {:?}",
            r.contact,
            r.indices
        );
    }
    let worst = sampled_quality(&s, &regions, q_min, 200);
    assert!(worst < q, "the samples moved the grasp: {worst} vs {q}");
    // The library's own sampling check agrees.
    let v = verify_regions(
        &s.table,
        &regions,
        q_min,
        200,
        3,
        &ClosureSettings::default(),
    );
    assert_eq!((v.violations, v.undecided), (0, 0));
    assert!(v.min_quality >= q_min * (1.0 - 1e-9));
}

#[test]
fn the_region_search_runs_on_a_spatial_model_without_a_lattice() {
    let s = box_lid();
    let (grasp, d, _) = algorithm_1(&s);
    let surface = Covered::new(&s.samples, &s.reachable);
    assert!(surface.curves().is_none());
    // Half of Algorithm 1's `Q`: at `Q` itself the regions are a sample or two.
    let floor = 0.5 * d.quality().unwrap();
    let starts = search_starts(
        &s.table,
        &surface,
        &grasp,
        &d.hull,
        1,
        &ClosureSettings::default(),
    );
    let run = |threads| {
        let settings = RegionSearchSettings::builder(floor)
            .candidates(300)
            .threads(threads)
            .build()
            .unwrap();
        search_regions(&s.table, &surface, &starts, &settings, &mut |_| {})
            .expect("the starts reach the floor")
    };
    let found = run(1);
    // On two threads the box lid (7-D) decides candidates ahead of their turn on the second
    // (`docs/regions.md` §4.7): the same course, answer and counts.
    let two = run(2);
    assert!(two.decided_ahead > 0);
    assert_eq!(
        (&two.grasp, &two.outcome.regions, two.counts),
        (&found.grasp, &found.outcome.regions, found.counts)
    );
    assert_eq!(
        (two.candidates, two.accepted, two.best_found_at),
        (found.candidates, found.accepted, found.best_found_at)
    );
    // The samples have no curves to lay a lattice on: the search took its random grasps.
    assert!(found.lattice.is_none());
    assert_eq!(found.candidates, 300);
    let d = decide(&s, &found.grasp);
    assert!(d.is_force_closure() && d.quality().unwrap() >= floor * (1.0 - 1e-9));
    // The climbs moved the contacts over the surface to larger regions.
    assert!(found.accepted > 0);
    assert!(found.outcome.score.better_than(&found.start_score));
    sampled_quality(&s, found.regions(), floor, 100);
}

/// Algorithm 1 steers by each sample's normal-force wrench, which the seam takes as the mean of
/// its primitive wrenches: on the pyramid that is the wrench of the normal force itself (the
/// edges' tangential parts cancel), computed here by the spatial wrench map.
#[test]
fn the_mean_of_a_samples_pyramid_is_its_normal_force_wrench() {
    let s = box_lid();
    let posed = s.model.pose(&SpatialConfiguration::zero(&s.model)).unwrap();
    let map = WrenchMap::new(&posed, None).unwrap();
    for i in (0..s.samples.len()).step_by(37) {
        let want = map.wrench(s.samples.body[i], &s.table.points[i], &s.table.normals[i]);
        let got = s.table.normal_wrench(i);
        let scale = want.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
        for (a, b) in got.iter().zip(&want) {
            assert!(
                (a - b).abs() <= 1e-12 * scale,
                "sample {i}: {got:?} vs {want:?}"
            );
        }
    }
}
