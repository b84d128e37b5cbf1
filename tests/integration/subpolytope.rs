//! The sub-polytope region rule (conventions §7, `docs/regions.md` §2), the region search and the
//! long-chain bases, tested rather than assumed: grasps sampled from the regions are all FC with
//! quality ≥ q_min, checked with the real hull (Qhull) wherever it can be built.
use crate::common;
use chaingrasp::analysis::{analyze, AnalysisSettings};
use chaingrasp::basis::{
    basis_hull, score_regions, subpolytope_regions, BasisError, BasisSettings, Perimeters,
};
use chaingrasp::closure::Wrenches;
use chaingrasp::closure::{hull_analysis, ClosureSettings};
use chaingrasp::objective::{
    region_outcome, search_regions, search_starts, RegionSearchError, RegionSearchSettings,
};
use chaingrasp::planar::generate::{chain_model, ChainSpec};
use chaingrasp::planar::model::{load_urdf, LoadOptions};
use chaingrasp::regions::{
    body_perimeter, boundary_fraction, contact_regions, region_arc_length, verify_regions,
    RegionRule,
};
use chaingrasp::Objective;
use proptest::prelude::*;

fn real_hull(dim: usize) -> ClosureSettings {
    ClosureSettings::builder()
        .max_hull_dim(dim)
        .build()
        .unwrap()
}

#[test]
fn the_whole_grasp_as_basis_gives_algorithm_2s_regions() {
    for name in ["paper-3link.urdf", "toy-truck.urdf", "pliers.urdf"] {
        let model = load_urdf(&common::model_path(name), &LoadOptions::default()).unwrap();
        for ratio in [1.0, 0.5] {
            let s = AnalysisSettings::builder()
                .objective(Objective::First)
                .min_quality_ratio(ratio)
                .build()
                .unwrap();
            let a = analyze(&model, &s).unwrap();
            let q_min = a.min_quality.unwrap();
            let rows: Vec<usize> = (0..a.search.grasp.len() * 2).collect();
            let b = basis_hull(
                &a.table,
                &a.search.grasp,
                &rows,
                &ClosureSettings::default(),
            );
            for rule in [RegionRule::Primitive, RegionRule::Paper] {
                let sub =
                    subpolytope_regions(&a.table, &a.boundary, &a.search.grasp, &b, rule, q_min)
                        .unwrap();
                let full = contact_regions(
                    &a.table,
                    &a.boundary,
                    &a.search.grasp,
                    &a.search.hull,
                    rule,
                    q_min,
                );
                assert_eq!(sub, full, "{name} R={ratio} {rule:?}");
            }
            // A ball larger than the polytope is refused.
            let err = subpolytope_regions(
                &a.table,
                &a.boundary,
                &a.search.grasp,
                &b,
                RegionRule::Primitive,
                a.search.hull.quality.unwrap() * 1.01,
            );
            assert!(matches!(err, Err(BasisError::TooSmall { .. })), "{err:?}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    /// conventions §7 with an arbitrary subset S: whenever Q(conv(S)) ≥ q_min, sampled grasps from
    /// the sub-polytope regions are FC with quality ≥ q_min (real hull), for both rules.
    #[test]
    fn any_subset_containing_the_ball_keeps_the_guarantee(
        angles in prop::collection::vec(-1.2f64..1.2, 1..4),
        mu in 0.2f64..0.9,
        seed in 0u64..1000,
        keep in prop::collection::vec(any::<bool>(), 24),
        paper in any::<bool>(),
        ratio in 0.05f64..0.8,
    ) {
        let model = common::chain(&angles, 0.3, 0.07);
        let s = AnalysisSettings::builder().objective(Objective::First).mu(mu).seed(seed).build().unwrap();
        let a = analyze(&model, &s).unwrap();
        prop_assume!(a.search.found);
        let total = a.search.grasp.len() * a.table.primitives_per_point();
        let rows: Vec<usize> = (0..total).filter(|&r| keep[r % keep.len()]).collect();
        prop_assume!(rows.len() > a.table.dim());
        let b = basis_hull(&a.table, &a.search.grasp, &rows, &ClosureSettings::default());
        // A subset whose hull is not force-closure has no regions to check: others are drawn.
        prop_assume!(b.quality().is_some());
        let qs = b.quality().unwrap();
        let q_min = ratio * qs;
        let rule = if paper { RegionRule::Paper } else { RegionRule::Primitive };
        let regions = subpolytope_regions(&a.table, &a.boundary, &a.search.grasp, &b, rule, q_min).unwrap();
        let v = verify_regions(&a.table, &regions, q_min, 150, seed, &ClosureSettings::default());
        prop_assert_eq!(v.violations, 0, "{:?}", v);
    }
}

#[test]
fn region_search_beats_the_first_grasp_and_keeps_the_floor() {
    for name in ["paper-2link.urdf", "pliers.urdf", "toy-truck.urdf"] {
        let model = load_urdf(&common::model_path(name), &LoadOptions::default()).unwrap();
        let a = common::paper_pipeline(&model);
        let q0 = a.search.hull.quality.unwrap();
        let per = Perimeters::new(&a.boundary);
        let before = score_regions(&a.boundary, &per, &a.regions);
        let settings = RegionSearchSettings::builder(q0)
            .candidates(150)
            .seed(3)
            .build()
            .unwrap();
        let mut last = 0;
        let out = search_regions(
            &a.table,
            &a.boundary,
            std::slice::from_ref(&a.search.grasp),
            &settings,
            &mut |p| {
                // The total is the count, and on 4-D models the refinement's on top of it once
                // it starts.
                assert!(p.done >= last && p.done <= p.total && p.total >= 150);
                last = p.done;
            },
        )
        .unwrap();
        let refined = out.refinement.as_ref().map_or(0, |r| r.candidates);
        assert_eq!(out.candidates, 150 + refined);
        assert_eq!(last, out.candidates, "the last report is the whole count");
        assert!(!out.stopped_by_time);
        let after = out.outcome.score;
        assert!(
            after.weakest > before.weakest,
            "{name}: {after:?} vs {before:?}"
        );
        // The grasp reaches the floor; its regions keep it (real hull).
        let h = hull_analysis(
            Wrenches::new(&a.table.grasp_primitives(&out.grasp), a.table.dim()),
            &ClosureSettings::default(),
        );
        assert!(h.verdict.is_force_closure() && h.quality.unwrap() >= q0);
        let v = verify_regions(&a.table, out.regions(), q0, 600, 1, &real_hull(10));
        assert_eq!(v.violations, 0, "{name}: {v:?}");
        assert!(v.min_quality >= q0 * (1.0 - 1e-9));
        // Sizes agree with the score.
        for r in out.regions() {
            let f = boundary_fraction(&a.boundary, r);
            let p = body_perimeter(&a.boundary, r.body);
            assert!((f - region_arc_length(&a.boundary, r) / p).abs() < 1e-12);
            assert!(f >= after.weakest - 1e-12);
        }
        // Deterministic for a seed.
        let again = search_regions(
            &a.table,
            &a.boundary,
            std::slice::from_ref(&a.search.grasp),
            &settings,
            &mut |_| {},
        )
        .unwrap();
        assert_eq!(again.grasp, out.grasp);
        assert_eq!(again.outcome.regions, out.outcome.regions);
    }
}

#[test]
fn the_region_search_leaves_the_stapler_s_local_optimum_and_keeps_the_floor() {
    // With the floor at Algorithm 1's own Q, no grasp one contact move away from the starts
    // improves their regions: a climb alone stays at 1.06 % (3 points; BENCHMARKS.md). The
    // lattice gives other starting points, and 600 candidates end far above it, on every seed
    // tried.
    let model = load_urdf(&common::model_path("stapler.urdf"), &LoadOptions::default()).unwrap();
    let a = common::paper_pipeline(&model);
    let q0 = a.search.hull.quality.unwrap();
    let closure = ClosureSettings::default();
    let starts = search_starts(
        &a.table,
        &a.boundary,
        &a.search.grasp,
        &a.search.hull,
        1,
        &closure,
    );
    for seed in [1, 2, 3] {
        let settings = RegionSearchSettings::builder(q0)
            .candidates(600)
            .seed(seed)
            .build()
            .unwrap();
        let mut last = 0;
        let out = search_regions(&a.table, &a.boundary, &starts, &settings, &mut |p| {
            assert!(p.done >= last, "reports in order");
            last = p.done;
        })
        .unwrap();
        let refined = out.refinement.as_ref().map_or(0, |r| r.candidates);
        assert_eq!((out.candidates, last), (600 + refined, 600 + refined));
        let (start, after) = (out.start_score, out.outcome.score);
        // Where the start is the climb's local optimum (below 2 %), the search ends far above
        // it; from any start, it never ends below it.
        assert!(
            after.weakest >= 0.05
                && after.weakest >= start.weakest
                && (start.weakest >= 0.02 || after.weakest > 4.0 * start.weakest.max(0.0106)),
            "seed {seed}: {after:?} from {start:?}"
        );
        // The grasp reaches the floor, and grasps sampled from its regions keep it (real hull).
        let h = hull_analysis(
            Wrenches::new(&a.table.grasp_primitives(&out.grasp), a.table.dim()),
            &closure,
        );
        assert!(h.verdict.is_force_closure() && h.quality.unwrap() >= q0);
        // Every contact stays on the body it had in the starts.
        for (g, s) in out.grasp.iter().zip(&a.search.grasp) {
            assert_eq!(a.boundary.points()[*g].body, a.boundary.points()[*s].body);
        }
        let v = verify_regions(&a.table, out.regions(), q0, 1000, seed, &real_hull(10));
        assert_eq!(v.violations, 0, "seed {seed}: {v:?}");
        assert!(v.min_quality >= q0 * (1.0 - 1e-9));
        // The same seed, the same grasp and regions.
        let again = search_regions(&a.table, &a.boundary, &starts, &settings, &mut |_| {}).unwrap();
        assert_eq!(again.grasp, out.grasp);
        assert_eq!(again.outcome.regions, out.outcome.regions);
    }
}

#[test]
fn a_time_budget_stops_the_region_search_after_its_starts() {
    let model = load_urdf(&common::model_path("pliers.urdf"), &LoadOptions::default()).unwrap();
    let a = common::paper_pipeline(&model);
    let q0 = a.search.hull.quality.unwrap();
    let settings = RegionSearchSettings::builder(q0)
        .time_budget(Some(std::time::Duration::from_nanos(1)))
        .build()
        .unwrap();
    let out = search_regions(
        &a.table,
        &a.boundary,
        std::slice::from_ref(&a.search.grasp),
        &settings,
        &mut |_| {},
    )
    .unwrap();
    // The start is always scored; nothing after it fits in the budget.
    assert!(out.stopped_by_time);
    assert_eq!(out.candidates, 1);
    assert_eq!(out.grasp, a.search.grasp);
    let v = verify_regions(&a.table, out.regions(), q0, 300, 1, &real_hull(10));
    assert_eq!(v.violations, 0, "{v:?}");
}

#[test]
fn region_search_settings_are_validated() {
    assert_eq!(
        RegionSearchSettings::builder(0.0).build(),
        Err(RegionSearchError::Floor { value: 0.0 })
    );
    assert!(RegionSearchSettings::builder(f64::NAN).build().is_err());
    assert_eq!(
        RegionSearchSettings::builder(0.1).candidates(0).build(),
        Err(RegionSearchError::Candidates { value: 0 })
    );
    assert!(RegionSearchSettings::builder(0.1)
        .time_budget(Some(std::time::Duration::ZERO))
        .build()
        .is_err());
}

#[test]
fn grown_bases_on_long_chains_keep_the_guarantee_with_the_real_hull() {
    // Above the old hull dimension (10) the default pipeline's regions are the contacts alone;
    // the grown sub-polytopes give regions, checked with the real hull (dimension ≤ 12).
    for links in [6, 8, 10] {
        let model = chain_model(&ChainSpec::new(links)).unwrap();
        // Covered points allowed: the generated links overlap at their hinges, and this grasp is
        // the one whose grown basis stops short of every row.
        let s = AnalysisSettings::builder()
            .objective(Objective::First)
            .min_quality_ratio(0.5)
            .covered(chaingrasp::CoveredPoints::Allow)
            .build()
            .unwrap();
        let a = analyze(&model, &s).unwrap();
        assert!(a.search.found);
        let q_min = a.min_quality.unwrap();
        // The whole hull never tried: the grown bases alone.
        let only_grown = BasisSettings::builder()
            .whole_hull_facets(0)
            .build()
            .unwrap();
        let o = region_outcome(
            &a.table,
            &a.boundary,
            &a.search.grasp,
            q_min,
            RegionRule::Primitive,
            &only_grown,
            &ClosureSettings::builder().max_hull_dim(2).build().unwrap(),
        )
        .unwrap();
        assert!(!o.full);
        assert!(o.basis.quality().unwrap() >= q_min);
        let v = verify_regions(&a.table, &o.regions, q_min, 300, 1, &real_hull(12));
        assert_eq!(v.violations, 0, "{links} links: {v:?}");
        assert_eq!(v.undecided, 0);
        if links == 10 {
            assert!(
                o.regions.iter().all(|r| r.indices.len() >= 3),
                "every region ≥ 3 points"
            );
        }
    }
}
