//! Algorithm 1 steered by the small hull goes Qhull's way: with the margin of `Ω_C`
//! (`synthesis::OmegaC::Margin`, conventions §4) the products `u · W` that round-off decided are
//! decided by the rule, so the two hulls, whose normals differ by round-off, give the same
//! course (the same grasps, iterations and final hull, the small hull's handed out where it
//! answered, Qhull's to round-off) on every shipped planar model up to 8-D
//! and on the shipped spatial models, at the paper's settings and at the default ones. Under the
//! exact sign (`OmegaC::Exact`, the default floor's rule) the two go other ways, which is why
//! that rule steers by Qhull.
use crate::common::{model_path, repo};
use chaingrasp::analysis::{analyze_spatial, prepare, AnalysisSettings};
use chaingrasp::closure::HullAnalysis;
use chaingrasp::planar::boundary::CoveredPoints;
use chaingrasp::planar::model::{load_urdf, LoadOptions};
use chaingrasp::spatial::{load_spatial_urdf, SpatialSettings};
use chaingrasp::surface::{BodyGraph, ContactSurface, ContactWrenches};
use chaingrasp::synthesis::{
    find_grasp, find_grasp_steered, ContactPlan, OmegaC, SearchOutcome, SearchSettings, Steering,
};
use chaingrasp::Objective;

/// Every shipped planar model up to 8-D (folding-ruler-10 is 12-D, where neither steps by a hull).
const MODELS: [&str; 14] = [
    "folding-ruler.urdf",
    "locking-pliers.urdf",
    "nutcracker.urdf",
    "pantograph.urdf",
    "paper-2link.urdf",
    "paper-3link.urdf",
    "paper-4link-a.urdf",
    "paper-4link-b.urdf",
    "pliers.urdf",
    "scissors.urdf",
    "slider-crank.urdf",
    "stapler.urdf",
    "toggle-clamp.urdf",
    "toy-truck.urdf",
];

/// The shipped spatial models.
const SPATIAL: [&str; 5] = [
    "box-lid.urdf",
    "door-handle.urdf",
    "drawer.urdf",
    "laptop.urdf",
    "pliers-3d.urdf",
];

/// Whether two runs took the same course: the same grasps, iterations, verdict and hull handed
/// out, the small hull's (where it answered) being Qhull's to round-off.
fn same_course(a: &SearchOutcome, b: &SearchOutcome) -> bool {
    a.initial == b.initial
        && a.grasp == b.grasp
        && a.iterations == b.iterations
        && a.found == b.found
        && same_hull(&a.hull, &b.hull)
}

/// The same hull analysis up to round-off: verdict, rank and vertices exactly, the same facets by
/// vertex set (in any order) with normals and offsets within `1e-9`, and `Q` within a relative
/// `1e-9` (the tolerance conventions §4 states). Bit for bit when both are Qhull's.
fn same_hull(a: &HullAnalysis, b: &HullAnalysis) -> bool {
    if a.verdict != b.verdict
        || a.rank != b.rank
        || a.is_vertex != b.is_vertex
        || a.method != b.method
        || a.facets.len() != b.facets.len()
    {
        return false;
    }
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-9;
    let facets_match = a.facets.iter().all(|f| {
        b.facets.iter().any(|g| {
            g.wrenches == f.wrenches
                && close(f.offset, g.offset)
                && f.normal.iter().zip(&g.normal).all(|(x, y)| close(*x, *y))
        })
    });
    let quality = match (a.quality, b.quality) {
        (Some(x), Some(y)) => (x - y).abs() <= 1e-9 * y.abs(),
        (x, y) => x == y,
    };
    facets_match && quality
}

/// Algorithm 1 by the small hull and by Qhull under `rule` from seeds 0–9 (0–3 on the 8-D
/// folding ruler) on every shipped planar model, at the paper's settings (covered points
/// allowed, no finger width) and at the default ones: the runs that went other ways, and the
/// iterations in all.
fn planar_courses(rule: OmegaC) -> (Vec<String>, usize, (usize, usize)) {
    let mut differ = vec![];
    let (mut steps, mut found, mut handed) = (0, 0, 0);
    for name in MODELS {
        let model = load_urdf(&model_path(name), &LoadOptions::default()).unwrap();
        let plan = ContactPlan::auto(&BodyGraph::planar(&model));
        for (covered, width) in [
            (CoveredPoints::Allow, Some(0.0)),
            (CoveredPoints::Exclude, None),
        ] {
            let settings = AnalysisSettings::builder()
                .covered(covered)
                .finger_width(width)
                .build()
                .unwrap();
            let p = prepare(&model, &settings).unwrap();
            let seeds = if name == "folding-ruler.urdf" {
                0..4
            } else {
                0..10
            };
            for seed in seeds {
                let s = settings.search().with_seed(seed).with_omega_c(rule);
                let (small, qhull) = both(&p.table, &p.boundary, &plan, &s);
                if !same_course(&small, &qhull) {
                    differ.push(format!("{name}, {covered:?}, seed {seed}"));
                }
                assert_eq!(qhull.hull_built_by, Steering::Qhull);
                found += usize::from(small.found);
                handed += usize::from(small.hull_built_by == Steering::SmallHull);
                steps += qhull.iterations;
            }
        }
    }
    (differ, steps, (handed, found))
}

/// The same search steered by the small hull and by Qhull.
fn both<S, W>(
    table: &W,
    surface: &S,
    plan: &ContactPlan,
    s: &SearchSettings,
) -> (SearchOutcome, SearchOutcome)
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches + ?Sized,
{
    (
        find_grasp_steered(table, surface, plan, s, Steering::SmallHull),
        find_grasp_steered(table, surface, plan, s, Steering::Qhull),
    )
}

#[test]
fn the_small_hull_steers_algorithm_1_as_qhull_does_with_the_margin() {
    let (differ, steps, (handed, found)) = planar_courses(OmegaC::Margin);
    assert!(differ.is_empty(), "other courses: {differ:?}");
    // The comparison is worth something only if the courses had steps to differ in, and the
    // hulls handed out are worth comparing only if most are the small hull's.
    assert!(steps > 200, "{steps} iterations in all");
    assert!(
        2 * handed > found,
        "{handed} of {found} grasps handed out by the small hull"
    );
}

/// Without the margin the small hull's last bits decide points on critical hyperplanes otherwise
/// than Qhull's, so the exact rule must steer by Qhull to be Algorithm 1 as it ran before.
#[test]
fn without_the_margin_the_two_hulls_steer_apart() {
    let (differ, _, _) = planar_courses(OmegaC::Exact);
    assert!(
        !differ.is_empty(),
        "the exact sign needs no Qhull steering after all"
    );
}

#[test]
fn the_small_hull_steers_as_qhull_does_on_the_spatial_models() {
    let mut steps = 0;
    for name in SPATIAL {
        let path = repo().join("models/spatial").join(name);
        let m = load_spatial_urdf(&path, &LoadOptions::default()).unwrap();
        let settings = AnalysisSettings::builder()
            .objective(Objective::First)
            .build()
            .unwrap();
        let a = analyze_spatial(&m, &SpatialSettings::default(), &settings).unwrap();
        let surface = a.surface();
        for seed in 0..10 {
            let s = a.settings.search().with_seed(seed);
            assert_eq!(s.omega_c(), OmegaC::Margin, "the default rule");
            let (small, qhull) = both(&a.prepared.table, &surface, &a.outcome.plan, &s);
            assert!(same_course(&small, &qhull), "{name}, seed {seed}");
            // `find_grasp` is the small hull's course under the default rule.
            let default = find_grasp(&a.prepared.table, &surface, &a.outcome.plan, &s);
            assert!(same_course(&default, &small), "{name}, seed {seed}");
            steps += small.iterations;
        }
    }
    assert!(steps > 50, "{steps} iterations in all");
}
