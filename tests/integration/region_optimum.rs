//! The region search against the optimum: on boundaries coarse enough to score every grasp of
//! the contact plan (`tests/integration/common/enumerate.rs`), the default search reaches the optimum's
//! weakest region within 10 %, its box bound is never below the optimum, and its answer does not
//! depend on the thread count (`docs/regions.md` §4).
use crate::common;

use crate::common::enumerate;
use chaingrasp::analysis::{analyze, prepare, AnalysisSettings, Prepared};
use chaingrasp::closure::ClosureSettings;
use chaingrasp::objective::{search_regions, search_starts, RegionSearchSettings};
use chaingrasp::planar::model::{load_urdf, LoadOptions, PlanarModel};
use chaingrasp::regions::verify_regions;
use chaingrasp::surface::BodyGraph;
use chaingrasp::synthesis::ContactPlan;
use chaingrasp::Objective;

/// A model on a boundary whose largest body has about `points` points, with Algorithm 1's
/// grasp there (the floor is its `Q`) and the two starts `analyze` gives the search.
struct Coarse {
    model: PlanarModel,
    settings: AnalysisSettings,
    floor: f64,
    starts: [Vec<usize>; 2],
}

fn coarse(name: &str, points: f64) -> Coarse {
    let model = load_urdf(&common::model_path(name), &LoadOptions::default()).unwrap();
    let paper = AnalysisSettings::builder().objective(Objective::First);
    let default = prepare(&model, &paper.clone().build().unwrap()).unwrap();
    let most = (0..model.body_count())
        .map(|b| default.boundary.body_range(b).len())
        .max()
        .unwrap();
    let spacing = default.boundary.spacing() * most as f64 / points;
    let settings = paper.spacing(Some(spacing)).build().unwrap();
    let first = analyze(&model, &settings).unwrap();
    let found = first.search.force_closure().expect("an FC grasp");
    let floor = found.quality;
    let starts = search_starts(
        &first.table,
        &first.boundary,
        &first.search.grasp,
        &first.search.hull,
        1,
        &ClosureSettings::default(),
    );
    Coarse {
        model,
        settings,
        floor,
        starts,
    }
}

/// Every grasp of the model's automatic contact plan.
fn every_grasp(c: &Coarse, p: &Prepared<'_>) -> Vec<Vec<usize>> {
    let plan = ContactPlan::auto(&BodyGraph::planar(&c.model));
    let ranges: Vec<_> = (0..c.model.body_count())
        .map(|b| p.boundary.body_range(b))
        .collect();
    enumerate::grasps(&ranges, plan.per_body())
}

#[test]
fn the_default_search_reaches_nine_tenths_of_the_optimum_on_pliers_and_scissors() {
    for name in ["pliers.urdf", "scissors.urdf"] {
        let c = coarse(name, 12.0);
        let p = prepare(&c.model, &c.settings).unwrap();
        let all = every_grasp(&c, &p);
        let best = enumerate::optimum(&p.table, &p.boundary, &all, c.floor);
        assert!(best.above > 0, "{name}: some grasp reaches the floor");
        let rs = RegionSearchSettings::builder(c.floor)
            .seed(1)
            .build()
            .unwrap();
        let out = search_regions(&p.table, &p.boundary, &c.starts, &rs, &mut |_| {}).unwrap();
        let found = out.outcome.score.weakest;
        assert!(
            found >= 0.9 * best.weakest - 1e-12,
            "{name}: the search's weakest region {found} against the optimum {} ({} grasps)",
            best.weakest,
            all.len()
        );
        // The bound holds over every ICR set, so over the enumerated optimum too.
        let lattice = out
            .lattice
            .as_ref()
            .expect("a lattice on a coarse boundary");
        assert!(
            lattice.bound >= best.weakest * (1.0 - 1e-9),
            "{name}: bound {} below the optimum {}",
            lattice.bound,
            best.weakest
        );
        assert!(lattice.bound >= found * (1.0 - 1e-9));
        // The regions keep their guarantee under the real hull.
        let v = verify_regions(
            &p.table,
            out.regions(),
            c.floor,
            300,
            1,
            &ClosureSettings::default(),
        );
        assert_eq!(v.violations, 0, "{name}: {v:?}");
    }
}

#[test]
fn the_box_bound_is_never_below_the_enumerated_optimum() {
    // Lattices coarser than the boundary (a small budget) bound the optimum too: a region of n
    // points holds ⌊n / gap⌋ lattice points.
    for (name, points, budget) in [
        ("stapler.urdf", 10.0, 400),
        ("pliers.urdf", 10.0, 600),
        ("scissors.urdf", 9.0, 500),
        ("nutcracker.urdf", 9.0, 300),
    ] {
        let c = coarse(name, points);
        let p = prepare(&c.model, &c.settings).unwrap();
        let all = every_grasp(&c, &p);
        let best = enumerate::optimum(&p.table, &p.boundary, &all, c.floor);
        let rs = RegionSearchSettings::builder(c.floor)
            .candidates(budget)
            .build()
            .unwrap();
        let out = search_regions(&p.table, &p.boundary, &c.starts, &rs, &mut |_| {}).unwrap();
        let lattice = out.lattice.as_ref().expect("a lattice");
        assert!(
            lattice.bound >= best.weakest * (1.0 - 1e-9),
            "{name} at {budget} candidates (gaps {:?}): bound {} below the optimum {}",
            lattice.bodies,
            lattice.bound,
            best.weakest
        );
        if let Some(o) = lattice.optimum {
            assert!(o.weakest <= best.weakest + 1e-12 || o.weakest <= lattice.bound);
        }
    }
}

#[test]
fn the_search_gives_the_same_grasp_on_one_thread_and_on_three() {
    let c = coarse("stapler.urdf", 20.0);
    let p = prepare(&c.model, &c.settings).unwrap();
    let run = |threads| {
        let rs = RegionSearchSettings::builder(c.floor)
            .candidates(3000)
            .threads(threads)
            .build()
            .unwrap();
        search_regions(&p.table, &p.boundary, &c.starts, &rs, &mut |_| {}).unwrap()
    };
    let (one, three) = (run(1), run(3));
    assert_eq!(one.grasp, three.grasp);
    assert_eq!(one.outcome.regions, three.outcome.regions);
    assert_eq!(one.counts, three.counts, "the work counted is the same too");
    assert_eq!(
        one.lattice,
        three.lattice.map(|mut l| {
            l.elapsed = one.lattice.as_ref().unwrap().elapsed;
            l
        })
    );
}

/// In 7-D and above a second thread decides the candidates a search expects to score next
/// (`docs/regions.md` §4.7): on the folding ruler (8-D) one thread and two follow the same
/// course, move for move, to the same grasp, regions and counts.
#[test]
fn deciding_ahead_on_a_second_thread_keeps_the_course() {
    let c = coarse("folding-ruler.urdf", 20.0);
    let p = prepare(&c.model, &c.settings).unwrap();
    assert!(p.table.dim() >= 7);
    let run = |threads| {
        let rs = RegionSearchSettings::builder(c.floor)
            .candidates(800)
            .threads(threads)
            .build()
            .unwrap();
        search_regions(&p.table, &p.boundary, &c.starts, &rs, &mut |_| {}).unwrap()
    };
    let (one, two) = (run(1), run(2));
    assert!(one.accepted > 0, "the climbs kept moves");
    assert_eq!(one.decided_ahead, 0);
    assert!(
        two.decided_ahead > 100,
        "{} decided ahead",
        two.decided_ahead
    );
    assert_eq!(one.grasp, two.grasp);
    assert_eq!(one.outcome.regions, two.outcome.regions);
    assert_eq!(one.counts, two.counts, "the work counted is the same too");
    assert_eq!(
        (one.candidates, one.accepted, one.best_found_at),
        (two.candidates, two.accepted, two.best_found_at)
    );
}

/// The refinement (`docs/regions.md` §4.1, step 5) only ever raises the answer: with it, the
/// search's grasp is the one without it unless the refinement's ranks above, its candidates are
/// counted on top of the count, and its lattice is finer than the first. On the scissors at the
/// default count, the first lattice (10 × 9 points) leads the climbs to a smaller weakest region
/// than the finer one does, so there the refinement is what finds the answer.
#[test]
fn the_refinement_only_ever_raises_the_answer() {
    let model = load_urdf(
        &common::model_path("scissors.urdf"),
        &LoadOptions::default(),
    )
    .unwrap();
    let settings = AnalysisSettings::builder()
        .objective(Objective::First)
        .build()
        .unwrap();
    let first = analyze(&model, &settings).unwrap();
    // The default floor (the median `Q` of Algorithm 1 from the seeds 1–10) and its starts.
    let default = analyze(&model, &AnalysisSettings::default()).unwrap();
    let floor = default.min_quality.expect("a floor");
    let mut starts = search_starts(
        &first.table,
        &first.boundary,
        &first.search.grasp,
        &first.search.hull,
        1,
        &ClosureSettings::default(),
    )
    .to_vec();
    starts.extend(
        default
            .floor_starts
            .iter()
            .flat_map(|f| f.grasps())
            .map(<[usize]>::to_vec),
    );
    let mut improved = 0;
    for seed in [1, 2] {
        let run = |refine| {
            let rs = RegionSearchSettings::builder(floor)
                .seed(seed)
                .refine(refine)
                .build()
                .unwrap();
            search_regions(&first.table, &first.boundary, &starts, &rs, &mut |_| {}).unwrap()
        };
        let (without, with) = (run(false), run(true));
        assert!(without.refinement.is_none());
        let r = with.refinement.as_ref().expect("a finer lattice fits");
        let coarse = with.lattice.as_ref().unwrap();
        assert_eq!(without.lattice.as_ref().unwrap().grasps, coarse.grasps);
        assert!(r.lattice.grasps > coarse.grasps, "{r:?}");
        assert_eq!(with.candidates, without.candidates + r.candidates);
        if r.improved {
            improved += 1;
            assert!(with.outcome.score.weakest >= without.outcome.score.weakest);
            assert!(
                with.outcome.score.better_than(&without.outcome.score)
                    || with.grasp != without.grasp
            );
        } else {
            assert_eq!(with.grasp, without.grasp, "seed {seed}");
            assert_eq!(with.outcome.regions, without.outcome.regions);
        }
        let v = verify_regions(
            &first.table,
            with.regions(),
            floor,
            300,
            1,
            &ClosureSettings::default(),
        );
        assert_eq!(v.violations, 0, "seed {seed}: {v:?}");
    }
    assert!(
        improved >= 1,
        "the finer lattice found a better grasp at seed 1 or 2"
    );
}
