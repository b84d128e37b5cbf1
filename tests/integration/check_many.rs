//! `analysis::check_many` refutes grasps by separating directions and takes the small hull's `Q`
//! where it serves: on random grasps of several shipped models (planar and spatial), and on grasps
//! near a force-closure one (where the small hull answers most), its verdict is Qhull's and its
//! `Q` Qhull's to a relative 1e-9, whatever the thread count.
use crate::common::{self, model_path};
use chaingrasp::analysis::{
    check_many, check_many_labelled, prepare, AnalysisSettings, ManyCheck, ManyMethod, Prepared,
};
use chaingrasp::closure::{hull_analysis, quick_closure, ClosureSettings, QuickClosure, Wrenches};
use chaingrasp::planar::model::{load_urdf, LoadOptions};
use chaingrasp::spatial::{
    auto_contacts, load_spatial_urdf, sample_surface, FrictionPyramid, PrimitiveTable,
    SpatialConfiguration, WrenchMap,
};
use chaingrasp::surface::{BodyGraph, ContactWrenches};
use chaingrasp::synthesis::{find_grasp, ContactPlan, SearchSettings};
use rand::{Rng, SeedableRng};
use std::collections::BTreeMap;

/// Random grasps of the automatic plan, then grasps with each contact of Algorithm 1's grasp
/// moved a few points along its body: `n` of each.
fn grasps(p: &Prepared<'_>, plan: &ContactPlan, n: usize, seed: u64) -> Vec<Vec<usize>> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let slots = plan.slots();
    let mut out: Vec<Vec<usize>> = (0..n)
        .map(|_| {
            slots
                .iter()
                .map(|&b| rng.random_range(p.boundary.body_range(b)))
                .collect()
        })
        .collect();
    let first = find_grasp(&p.table, &p.boundary, plan, &SearchSettings::default());
    assert!(first.found);
    let pts = p.boundary.points();
    for _ in 0..n {
        let g = first
            .grasp
            .iter()
            .map(|&i| {
                let r = p.boundary.body_range(pts[i].body);
                let j = i as i64 + rng.random_range(-6..=6);
                j.clamp(r.start as i64, r.end as i64 - 1) as usize
            })
            .collect();
        out.push(g);
    }
    out
}

#[test]
fn check_many_agrees_with_qhull_to_1e_9() {
    let closure = ClosureSettings::default();
    for name in [
        "paper-2link.urdf",
        "paper-3link.urdf",
        "paper-4link-a.urdf",
        "stapler.urdf",
        "toy-truck.urdf",
        "folding-ruler.urdf",
    ] {
        let model = load_urdf(&model_path(name), &LoadOptions::default()).unwrap();
        let p = prepare(&model, &AnalysisSettings::builder().build().unwrap()).unwrap();
        let plan = ContactPlan::auto(&BodyGraph::planar(&model));
        let n = if name == "folding-ruler.urdf" {
            60
        } else {
            300
        };
        let all = grasps(&p, &plan, n, 11);
        let many = check_many(&p.table, &all, &closure, 1);
        let (mut fc, mut served) = (0, 0);
        for (k, g) in all.iter().enumerate() {
            let w = p.table.grasp_primitives(g);
            let qhull = hull_analysis(Wrenches::new(&w, p.table.dim()), &closure);
            let want = qhull.quality.filter(|_| qhull.verdict.is_force_closure());
            let what = format!("{name}, grasp {k} {g:?}");
            match (many[k], want) {
                (Some(q), Some(qq)) => {
                    assert!(
                        (q - qq).abs() <= 1e-9 * qq,
                        "{what}: Q {q} against Qhull's {qq}"
                    );
                    fc += 1;
                }
                (None, None) => {}
                (got, want) => panic!("{what}: {got:?} against Qhull's {want:?}"),
            }
            match quick_closure(Wrenches::new(&w, p.table.dim()), &closure) {
                QuickClosure::ForceClosure(q) => {
                    assert_eq!(Some(q), many[k], "{what}");
                    served += 1;
                }
                QuickClosure::NotForceClosure => assert_eq!(many[k], None, "{what}"),
                _ => {}
            }
        }
        // Both answers occur, and the small hull answers for most force-closure grasps, so the
        // shortcut is what was checked.
        assert!(fc > 0 && fc < all.len(), "{name}: {fc} of {}", all.len());
        assert!(
            served * 2 >= fc,
            "{name}: the small hull served {served} of {fc}"
        );
        assert_eq!(
            check_many(&p.table, &all, &closure, 3),
            many,
            "{name}: threads"
        );
    }
}

/// `check_many_labelled` against Qhull grasp by grasp: the same verdict, `Q` within a relative
/// `1e-9`, the same qualities (bit for bit) on 1 and 2 threads; returns how many grasps each
/// method decided on one thread, and how many were force-closure.
fn labelled_against_qhull<W: ContactWrenches>(
    what: &str,
    table: &W,
    grasps: &[Vec<usize>],
) -> (BTreeMap<&'static str, usize>, usize) {
    let closure = ClosureSettings::default();
    let one = check_many_labelled(table, grasps, &closure, 1);
    let two = check_many_labelled(table, grasps, &closure, 2);
    let quality = |c: &[ManyCheck]| c.iter().map(|c| c.quality).collect::<Vec<_>>();
    assert_eq!(quality(&one), quality(&two), "{what}: 1 and 2 threads");
    assert_eq!(
        quality(&one),
        check_many(table, grasps, &closure, 2),
        "{what}"
    );
    let mut methods = BTreeMap::new();
    let mut fc = 0;
    for (k, (g, c)) in grasps.iter().zip(&one).enumerate() {
        let w = table.grasp_primitives(g);
        let qhull = hull_analysis(Wrenches::new(&w, table.dim()), &closure);
        let want = qhull.quality.filter(|_| qhull.verdict.is_force_closure());
        match (c.quality, want) {
            (Some(q), Some(qq)) => {
                assert!(
                    (q - qq).abs() <= 1e-9 * qq,
                    "{what}, grasp {k} {g:?}: Q {q} against Qhull's {qq}"
                );
                fc += 1;
            }
            (None, None) => {}
            (got, want) => panic!("{what}, grasp {k} {g:?}: {got:?} against Qhull's {want:?}"),
        }
        // A grasp refuted without a hull is one no hull finds force-closure (checked above);
        // and a force-closure answer comes from a hull.
        if c.quality.is_some() {
            assert!(
                matches!(c.method, ManyMethod::SmallHull | ManyMethod::Qhull),
                "{what}, grasp {k}: {:?}",
                c.method
            );
        }
        *methods.entry(c.method.label()).or_insert(0) += 1;
    }
    (methods, fc)
}

#[test]
fn refuted_grasps_are_the_hulls_not_force_closure_ones_on_any_thread_count() {
    for name in [
        "paper-2link.urdf",
        "paper-3link.urdf",
        "paper-4link-a.urdf",
        "paper-4link-b.urdf",
        "stapler.urdf",
        "toy-truck.urdf",
        "slider-crank.urdf",
    ] {
        let model = load_urdf(&model_path(name), &LoadOptions::default()).unwrap();
        let p = prepare(&model, &AnalysisSettings::builder().build().unwrap()).unwrap();
        let plan = ContactPlan::auto(&BodyGraph::planar(&model));
        let all = grasps(&p, &plan, 400, 23);
        let (methods, fc) = labelled_against_qhull(name, &p.table, &all);
        // Both answers occur, and the learnt directions refute grasps: the shortcut that
        // was checked is taken.
        assert!(fc > 0 && fc < all.len(), "{name}: {fc} of {}", all.len());
        assert!(
            methods.get("separator").copied().unwrap_or(0) * 10 >= all.len(),
            "{name}: {methods:?}"
        );
    }
}

#[test]
fn check_many_agrees_with_qhull_on_a_spatial_model() {
    let path = common::repo().join("models/spatial/box-lid.urdf");
    let model = load_spatial_urdf(&path, &LoadOptions::default()).unwrap();
    let samples = sample_surface(&model, None).unwrap();
    let posed = model.pose(&SpatialConfiguration::zero(&model)).unwrap();
    let map = WrenchMap::new(&posed, None).unwrap();
    let table = PrimitiveTable::new(&map, &samples, &FrictionPyramid::new(0.5, 4).unwrap());
    let plan = auto_contacts(&model);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let all: Vec<Vec<usize>> = (0..400)
        .map(|_| {
            plan.iter()
                .enumerate()
                .flat_map(|(b, &k)| vec![b; k])
                .map(|b| rng.random_range(samples.ranges[b].clone()))
                .collect()
        })
        .collect();
    let (methods, fc) = labelled_against_qhull("box-lid", &table, &all);
    assert!(fc > 0 && fc < all.len(), "box-lid: {fc} of {}", all.len());
    assert!(methods.contains_key("separator"), "box-lid: {methods:?}");
}
