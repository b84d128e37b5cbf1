//! The default floor does not depend on the seed (`docs/regions.md` §4.6): for the region search,
//! a ratio floor multiplies the median `Q` of Algorithm 1's grasps from the fixed seeds
//! `FLOOR_SEEDS`, whatever the analysis's seed; an absolute floor is taken as given; the paper's
//! pipeline and the climb on `Q` keep `R·Q` of Algorithm 1's grasp at their seed.
use crate::common::model_path;
use chaingrasp::analysis::{prepare, FloorBase, FloorRun, FloorStarts, FLOOR_SEEDS};
use chaingrasp::planar::model::{load_urdf, LoadOptions};
use chaingrasp::surface::BodyGraph;
use chaingrasp::synthesis::{find_grasp, ContactPlan, OmegaC};
use chaingrasp::{analyze, AnalysisSettings, CoveredPoints, Objective, PlanarModel};

fn load(name: &str) -> PlanarModel {
    load_urdf(&model_path(name), &LoadOptions::default()).unwrap()
}

/// The region search at a small count (the floor does not depend on it), at `seed`.
fn regions(seed: u64) -> chaingrasp::AnalysisSettingsBuilder {
    AnalysisSettings::builder().seed(seed).candidates(Some(120))
}

/// `Q` of Algorithm 1's grasp at `seed` with the default settings and `Ω_C` by the exact sign,
/// the rule the floor's runs ask for by name (`OmegaC::Exact`, `docs/regions.md` §4.6):
/// computed apart from the region search's own runs.
fn algorithm1_quality(model: &PlanarModel, seed: u64) -> Option<f64> {
    let s = AnalysisSettings::default();
    let p = prepare(model, &s).unwrap();
    let plan = ContactPlan::auto(&BodyGraph::planar(model));
    let search = s.search().with_seed(seed).with_omega_c(OmegaC::Exact);
    find_grasp(&p.table, &p.boundary, &plan, &search)
        .force_closure()
        .map(|f| f.quality)
}

fn median(mut q: Vec<f64>) -> f64 {
    q.sort_by(f64::total_cmp);
    let n = q.len();
    if n % 2 == 1 {
        q[n / 2]
    } else {
        0.5 * (q[n / 2 - 1] + q[n / 2])
    }
}

/// On the two models where the seed moved the floor most (issue 34: paper-3link's floor was
/// 0.031, 0.178, 0.0050 and 0.172 at seeds 1–4), the default floor is one number at seeds inside
/// and outside `FLOOR_SEEDS`, and it is the median of Algorithm 1's `Q` over those seeds, by the
/// exact sign for `Ω_C`.
#[test]
fn default_floor_is_the_same_at_every_seed() {
    for name in ["paper-3link.urdf", "stapler.urdf"] {
        let model = load(name);
        let expected = median(
            FLOOR_SEEDS
                .filter_map(|seed| algorithm1_quality(&model, seed))
                .collect(),
        );
        let mut own = vec![];
        for seed in [1, 2, 3, 4, 23] {
            let a = analyze(&model, &regions(seed).build().unwrap()).unwrap();
            let floor = a.min_quality.unwrap();
            assert_eq!(
                a.floor_base,
                Some(FloorBase::StartsMedian),
                "{name} seed {seed}"
            );
            assert!(
                (floor - expected).abs() <= 1e-12 * expected,
                "{name} seed {seed}: floor {floor}, the median of seeds 1–10 is {expected}"
            );
            let starts = a.floor_starts.as_ref().unwrap();
            assert_eq!(starts.runs.len(), FLOOR_SEEDS.count());
            assert_eq!(starts.median(), Some(floor));
            // The guarantee's premise: the grasp handed to the regions reaches the floor.
            assert!(a.search.hull.quality.unwrap() >= floor * (1.0 - 1e-9));
            assert!(!a.regions.is_empty(), "{name} seed {seed}: no regions");
            own.push(a.algorithm1_quality.unwrap());
        }
        // The seeds' own grasps differ, which is what used to move the floor.
        assert!(
            own.iter().any(|&q| (q - own[0]).abs() > 1e-3 * own[0]),
            "{name}: {own:?}"
        );
    }
}

/// `--min-quality-ratio R` multiplies the same median, and the regions keep the guarantee.
#[test]
fn a_ratio_multiplies_the_median() {
    let model = load("paper-3link.urdf");
    let one = analyze(&model, &regions(2).build().unwrap()).unwrap();
    let s = regions(2)
        .min_quality_ratio(0.5)
        .verify(300)
        .build()
        .unwrap();
    let half = analyze(&model, &s).unwrap();
    let m = one.floor_starts.as_ref().unwrap().median().unwrap();
    assert_eq!(half.floor_base, Some(FloorBase::StartsMedian));
    assert!((half.min_quality.unwrap() - 0.5 * m).abs() <= 1e-12 * m);
    let v = half.verification.as_ref().unwrap();
    assert_eq!((v.samples, v.violations), (300, 0), "{v:?}");
}

/// `--min-quality` is the floor as given, with no base; the fixed seeds still run, as starts.
#[test]
fn an_absolute_floor_is_taken_as_given() {
    let model = load("stapler.urdf");
    let s = regions(5).min_quality(Some(0.02)).build().unwrap();
    let a = analyze(&model, &s).unwrap();
    assert_eq!(a.min_quality, Some(0.02));
    assert_eq!(a.floor_base, None);
    assert!(a.floor_starts.is_some());
    assert!(a.search.hull.quality.unwrap() >= 0.02);
}

/// The paper's pipeline (`--objective first --covered allow --finger-width 0`) and the climb on
/// `Q` keep the paper's floor, `R·Q` of Algorithm 1's grasp at their own seed, and run nothing
/// from other seeds.
#[test]
fn the_paper_pipeline_keeps_its_floor() {
    let model = load("paper-3link.urdf");
    for seed in [1, 2] {
        let paper = AnalysisSettings::builder()
            .objective(Objective::First)
            .covered(CoveredPoints::Allow)
            .finger_width(Some(0.0))
            .seed(seed)
            .min_quality_ratio(0.8)
            .build()
            .unwrap();
        let quality = AnalysisSettings::builder()
            .objective(Objective::Quality)
            .candidates(Some(50))
            .seed(seed)
            .build()
            .unwrap();
        for (s, r) in [(paper, 0.8), (quality, 1.0)] {
            let a = analyze(&model, &s).unwrap();
            let q1 = a.algorithm1_quality.unwrap();
            assert_eq!(a.min_quality, Some(r * q1), "seed {seed}");
            assert_eq!(a.floor_base, Some(FloorBase::Algorithm1));
            assert!(a.floor_starts.is_none());
        }
    }
}

/// The floor's runs take `Ω_C` by the exact sign whatever rule the search settings ask for, and
/// a run made by another rule is not reused as one of them: the default floor stays the median
/// of Algorithm 1 as it ran before the margin (`docs/regions.md` §4.6), although the margin,
/// the default of a grasp search of its own, takes another course on this model.
#[test]
fn the_floor_runs_take_the_exact_sign_whatever_the_rule_asked() {
    let model = load("stapler.urdf");
    let s = AnalysisSettings::default();
    let p = prepare(&model, &s).unwrap();
    let plan = ContactPlan::auto(&BodyGraph::planar(&model));
    let margin = s.search().with_omega_c(OmegaC::Margin).with_seed(1);
    let found = |o: chaingrasp::synthesis::SearchOutcome| {
        o.force_closure().map(|f| (f.grasp.to_vec(), f.quality))
    };
    let known = find_grasp(&p.table, &p.boundary, &plan, &margin);
    let starts = FloorStarts::new(&p.table, &p.boundary, &plan, &margin, Some(&known), 2);
    let mut other_course = false;
    for run in &starts.runs {
        let rule = |r| {
            found(find_grasp(
                &p.table,
                &p.boundary,
                &plan,
                &margin.with_seed(run.seed).with_omega_c(r),
            ))
        };
        assert_eq!(run.found, rule(OmegaC::Exact), "seed {}", run.seed);
        other_course |= run.found != rule(OmegaC::Margin);
    }
    assert!(
        other_course,
        "the margin took Algorithm 1's course at every seed"
    );
}

/// The median over the seeds that found a grasp: the middle one, the mean of the middle two, and
/// none when no seed found one.
#[test]
fn the_median_skips_seeds_without_a_grasp() {
    let runs = |q: &[Option<f64>]| FloorStarts {
        runs: q
            .iter()
            .enumerate()
            .map(|(k, q)| FloorRun {
                seed: k as u64 + 1,
                found: q.map(|q| (vec![k], q)),
            })
            .collect(),
    };
    assert_eq!(
        runs(&[Some(0.3), None, Some(0.1), Some(0.2)]).median(),
        Some(0.2)
    );
    assert_eq!(
        runs(&[Some(0.4), Some(0.1), None, Some(0.2), Some(0.3)]).median(),
        Some(0.25)
    );
    assert_eq!(runs(&[None, None]).median(), None);
    let some = runs(&[None, Some(0.1), Some(0.2)]);
    let grasps: Vec<&[usize]> = some.grasps().collect();
    assert_eq!(grasps, [&[1usize][..], &[2][..]]);
}
