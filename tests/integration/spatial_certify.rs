//! The guarantee between samples (docs/spatial.md §14, Claim 3): the margin `m_i` bounds how far
//! the transported pyramid's rows at any point of a sample's pieces lie from the sample's rows,
//! the transported pyramid is inscribed in the point's cone, certified samples keep their rule
//! with the margin, and grasps of random surface points on the certified samples' pieces keep
//! `Q ≥ q_min` (`--verify-surface`), while without the margin they need not.
use crate::common;

use approx::assert_abs_diff_eq;
use chaingrasp::analysis::{analyze_spatial, AnalysisSettings, Objective, SpatialAnalysis};
use chaingrasp::planar::model::{Configuration, LoadOptions};
use chaingrasp::spatial::{
    load_spatial_urdf, load_spatial_urdf_str, prepare_spatial, transported_forces, verify_surface,
    SpatialModel, SpatialSettings, WrenchMap,
};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A base, a carriage sliding on it and an arm turning on the carriage about a slanted axis: the
/// arm's path has a prismatic and a revolute joint, and its cylinder's facets turn the normal
/// within a sample's group.
const SLIDE_AND_TURN: &str = r#"<robot name="slide-and-turn">
  <link name="base"><collision><geometry><box size="0.4 0.3 0.1"/></geometry></collision></link>
  <link name="carriage"><collision><origin xyz="0 0 0.05"/><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="arm"><collision><origin xyz="0.05 0 0.1"/><geometry><cylinder radius="0.03" length="0.2"/></geometry></collision></link>
  <joint name="slide" type="prismatic"><parent link="base"/><child link="carriage"/><origin xyz="0 0 0.05"/><axis xyz="1 0 0"/><limit lower="-0.1" upper="0.1"/></joint>
  <joint name="turn" type="revolute"><parent link="carriage"/><child link="arm"/><origin xyz="0 0 0.1"/><axis xyz="0 0.6 0.8"/><limit lower="-1.5" upper="1.5"/></joint>
</robot>"#;

fn slide_and_turn() -> SpatialModel {
    load_spatial_urdf_str(SLIDE_AND_TURN, None, &LoadOptions::default()).unwrap()
}

fn shipped(name: &str) -> SpatialModel {
    let path = common::repo().join("models/spatial").join(name);
    load_spatial_urdf(&path, &LoadOptions::default()).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// For random surface points `x` on a sample's pieces, at random joint values: every row of
    /// the transported pyramid `w(x, R f_l)` lies within `m_i` of the sample's row `w(P_i, f_l)`,
    /// and every transported edge lies on `x`'s cone (normal part 1, tangential part `μ`).
    #[test]
    fn transported_rows_lie_within_the_margin(
        slide in -0.1f64..0.1,
        turn in -1.5f64..1.5,
        mu in 0.2f64..0.9,
        seed in any::<u64>(),
    ) {
        let model = slide_and_turn();
        let settings = SpatialSettings::builder()
            .joints(Configuration::new().with("slide", slide).with("turn", turn))
            .mu(mu)
            .spacing(Some(0.04))
            .build()
            .unwrap();
        let p = prepare_spatial(&model, &settings).unwrap();
        let map = WrenchMap::new(&p.posed, Some(p.torque_scale)).unwrap();
        let (s, t) = (&p.samples, &p.table);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        // Samples of every body, the arm's (both joints on its path) most.
        let arm = s.ranges[2].clone();
        let mut picks: Vec<usize> = (0..6).map(|_| rng.random_range(0..s.len())).collect();
        picks.extend((0..10).map(|_| rng.random_range(arm.clone())));
        for i in picks {
            let b = s.body[i];
            let m = t.margins[i];
            prop_assert!(m.is_finite() && m > 0.0, "sample {i}: margin {m}");
            let pose = &p.posed.body_poses[b];
            for _ in 0..8 {
                let (xb, nb) = s.draw_point(&model, i, &mut rng);
                // The point lies on the sample's pieces: within δ_i of it.
                prop_assert!((xb - s.points[i]).norm() <= s.delta[i] * (1.0 + 1e-12));
                let (x, nx) = (pose * xb, pose.rotation * nb);
                let forces = transported_forces(&p.pyramid, &t.normals[i], &t.tangents[i], &nx);
                prop_assert_eq!(forces.len(), t.per_point);
                for (l, f) in forces.iter().enumerate() {
                    let normal = f.dot(&nx);
                    assert_abs_diff_eq!(normal, 1.0, epsilon = 1e-9);
                    assert_abs_diff_eq!((f - normal * nx).norm(), mu, epsilon = 1e-9);
                    let w = map.wrench(b, &x, f);
                    let row = &t.rows_of(i)[l * t.dim..(l + 1) * t.dim];
                    let d = w.iter().zip(row).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
                    prop_assert!(
                        d <= m + 1e-9 * (1.0 + m),
                        "sample {i} edge {l}: rows {d} apart, margin {m}"
                    );
                }
            }
        }
    }
}

/// Algorithm 1's grasp with its patches at half its `Q`: at `q_min = Q` the contact's own sample
/// meets the closest facet with equality, and no piece around it can be certified.
fn analyze<'m>(model: &'m SpatialModel, spatial: &SpatialSettings) -> SpatialAnalysis<'m> {
    let settings = AnalysisSettings::builder()
        .objective(Objective::First)
        .min_quality_ratio(0.5)
        .build()
        .unwrap();
    analyze_spatial(model, spatial, &settings).unwrap()
}

/// Certified samples are patch samples, in the patch's order, and each is certified with a
/// margin at least its own (the margin the report writes beside it).
fn check_certified(name: &str, a: &SpatialAnalysis<'_>) -> usize {
    let o = &a.outcome;
    let certified = o.certified.as_ref().expect("spatial patches are certified");
    assert_eq!(certified.len(), o.regions.len(), "{name}");
    for (c, r) in certified.iter().zip(&o.regions) {
        let mut at = 0;
        for &i in c {
            let k = r.indices[at..].iter().position(|&j| j == i);
            assert!(
                k.is_some(),
                "{name}: certified sample {i} not in its patch, in order"
            );
            at += k.unwrap() + 1;
        }
    }
    let shares = a.certified_shares();
    for (k, share) in shares.iter().enumerate() {
        assert!(*share <= a.region_shares()[k] + 1e-12, "{name}: patch {k}");
    }
    certified.iter().map(Vec::len).sum()
}

/// `--verify-surface` on every shipped spatial model: grasps of surface points on the certified
/// samples' pieces are force-closure with `Q ≥ q_min`, and the check draws grasps on most of
/// them (a patch whose every sample fails its margin has nothing to draw on).
#[test]
fn surface_grasps_on_certified_pieces_keep_the_floor_on_the_shipped_models() {
    let mut drawn = 0;
    for name in [
        "box-lid.urdf",
        "drawer.urdf",
        "laptop.urdf",
        "pliers-3d.urdf",
        "door-handle.urdf",
    ] {
        let m = shipped(name);
        let a = analyze(&m, &SpatialSettings::default());
        let certified = check_certified(name, &a);
        let v = a
            .verify_surface_seeded(300, 7, &mut |_| {})
            .expect("patches");
        assert_eq!(v.violations, 0, "{name}: {v:?}");
        assert_eq!(v.samples, 300, "{name}");
        assert!(
            v.min_quality >= a.outcome.min_quality.unwrap() * (1.0 - 1e-9),
            "{name}"
        );
        // Patches with certified samples draw on their pieces.
        drawn += a.outcome.regions.len() - v.empty_patches.len();
        eprintln!("{name}: {certified} certified samples, {v:?}");
    }
    assert!(drawn >= 3, "only {drawn} patches had a certified sample");
}

/// The same on a one-joint PartNet-Mobility object, where the fixtures are beside the checkout.
#[test]
fn surface_grasps_keep_the_floor_on_a_partnet_object() {
    let path = common::repo().join("../shared/fixtures/partnet/box-100189/mobility.urdf");
    if !path.is_file() {
        eprintln!("skipped: the PartNet-Mobility fixtures (../shared/fixtures/partnet beside the checkout) are not here");
        return;
    }
    let m = load_spatial_urdf(&path, &LoadOptions::default()).unwrap();
    let a = analyze(&m, &SpatialSettings::default());
    check_certified("box-100189", &a);
    let v = a
        .verify_surface_seeded(200, 3, &mut |_| {})
        .expect("patches");
    assert_eq!(v.violations, 0, "{v:?}");
    eprintln!("box-100189: {v:?}");
}

/// The margin matters: at a coarse spacing a sample stands for a large piece of surface, and
/// taking every patch sample as certified (every margin forced to 0) lets grasps of surface
/// points fall below `q_min`, while the certified samples' pieces do not. Whether one grasp's
/// patches show the first depends on the grasp Algorithm 1 finds (whose course the rule of
/// `Ω_C` decides, conventions §4: at seed 1 the margin's grasp shows none), so it is asked of
/// five seeds together, and the second of each.
#[test]
fn without_the_margin_surface_grasps_fall_below_the_floor() {
    let m = shipped("box-lid.urdf");
    let spatial = SpatialSettings::builder()
        .spacing(Some(0.05))
        .build()
        .unwrap();
    let mut fell = 0;
    for seed in 1..=5 {
        let settings = AnalysisSettings::builder()
            .objective(Objective::First)
            .min_quality_ratio(0.5)
            .seed(seed)
            .build()
            .unwrap();
        let a = analyze_spatial(&m, &spatial, &settings).unwrap();
        let q = a.outcome.min_quality.unwrap();
        let all: Vec<Vec<usize>> = a
            .outcome
            .regions
            .iter()
            .map(|r| r.indices.clone())
            .collect();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let closure = &a.settings.search().closure().clone();
        let unmargined = verify_surface(&a.prepared, &all, &all, q, 600, &mut rng, closure);
        let certified = a.outcome.certified.clone().unwrap();
        let with = verify_surface(&a.prepared, &all, &certified, q, 600, &mut rng, closure);
        assert_eq!(with.violations, 0, "seed {seed}: {with:?}");
        eprintln!("seed {seed}: without margins: {unmargined:?}; with: {with:?}");
        fell += unmargined.violations;
    }
    assert!(
        fell > 0,
        "no grasp of surface points fell below the floor without the margins"
    );
}
