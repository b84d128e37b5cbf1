//! The pipeline: [`prepare`], then Algorithm 1, the objective, the regions and the sampling
//! check, timed stage by stage.

use super::check::lp_beside_hull;
use super::settings::{AnalysisError, AnalysisSettings, Objective, QualityFloor, FLOOR_SEEDS};
use crate::basis::{subpolytope_regions, BasisSettings, RegionBasis};
use crate::closure::Wrenches;
use crate::closure::{hull_analysis, ClosureSettings, HullAnalysis, LpAnalysis};
use crate::closure::{FlatHull, HullMethod};
use crate::math::Real;
use crate::objective::{region_outcome, search_regions, search_starts};
use crate::planar::boundary::{default_finger_width, default_spacing, sample_boundary, Boundary};
use crate::planar::kinematics::PosedModel;
use crate::planar::model::PlanarModel;
use crate::planar::wrench::{WrenchSpace, WrenchTable};
use crate::regions::{
    ball_regions, boundary_fraction, certified_points, contact_regions, verify_regions_observed,
    ContactRegion, GrownBy, RegionRule, Verification,
};
use crate::surface::{BodyGraph, ContactSurface, ContactWrenches};
use crate::synthesis::{
    find_grasp, improve_grasp, ContactPlan, Improvement, OmegaC, SearchOutcome, SearchSettings,
    Steering,
};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, PoisonError};
use std::time::{Duration, Instant};

/// Wall-clock time of each stage.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// Posing, sampling and tabulating wrenches.
    pub setup: Duration,
    /// Algorithm 1.
    pub synthesis: Duration,
    /// The objective after Algorithm 1: the hill climb on `Q` or the region search (which
    /// computes the regions of the grasp it settles on, so that `icr` is then near zero), with
    /// the region search's runs of Algorithm 1 from the seeds of its floor ([`FloorStarts`]).
    pub objective: Duration,
    /// Algorithm 2 on the final grasp, when the objective did not already compute its regions.
    pub icr: Duration,
    /// The LP cross-check of the final grasp, and Qhull's hull of Algorithm 1's grasp where its
    /// search handed out the small hull's (`synthesis::SearchOutcome::hull_built_by`): the two
    /// verdicts a report shows.
    pub lp: Duration,
    /// The sampling check.
    pub verify: Duration,
}

/// Everything [`analyze`] found.
#[derive(Clone, Debug)]
pub struct Analysis<'m> {
    /// The posed model.
    pub posed: PosedModel<'m>,
    /// `Ω`.
    pub boundary: Boundary,
    /// The wrench map.
    pub space: WrenchSpace,
    /// The tabulated wrenches.
    pub table: WrenchTable,
    /// The contact plan used.
    pub plan: ContactPlan,
    /// The search outcome (check `search.found`); its grasp and hull are the improved ones when
    /// an improvement ran.
    pub search: SearchOutcome,
    /// What the quality improvement did, when it ran.
    pub improvement: Option<Improvement>,
    /// The hull analysis of the initial grasp.
    pub initial_hull: HullAnalysis,
    /// The LP analysis of the final grasp.
    pub lp: LpAnalysis,
    /// `q_min` (the floor), when a grasp was found.
    pub min_quality: Option<Real>,
    /// `Q` of Algorithm 1's grasp (before the objective replaced it), when one was found.
    pub algorithm1_quality: Option<Real>,
    /// Where `min_quality` came from: a ratio (of what: `floor_base`) or an absolute value.
    pub floor: QualityFloor,
    /// What a ratio floor multiplied, when the floor is a ratio and a grasp was found.
    pub floor_base: Option<FloorBase>,
    /// Algorithm 1 from the seeds [`FLOOR_SEEDS`], for the region search (its ratio floor and
    /// more starts) when the analysis's own Algorithm 1 found a grasp.
    pub floor_starts: Option<FloorStarts>,
    /// The ICRs: empty when no grasp was found, or when the grasp's `Q` is below an absolute
    /// floor (see [`Analysis::below_floor`]).
    pub regions: Vec<ContactRegion>,
    /// Which facets the regions were computed from.
    pub region_basis: RegionBasisInfo,
    /// What the region search did, for [`Objective::Regions`].
    pub region_search: Option<RegionSearchReport>,
    /// The sampling check, when asked and a grasp was found.
    pub verification: Option<Verification>,
    /// Stage timings.
    pub timings: Timings,
}

/// What a ratio floor `q_min = R·Q₀` multiplies: where `Q₀` came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum FloorBase {
    /// `Q` of Algorithm 1's grasp at the analysis's seed: the paper's floor, for the objectives
    /// `first` and `quality` (and for the region search when no seed of [`FLOOR_SEEDS`] found a
    /// force-closure grasp).
    Algorithm1,
    /// The median `Q` of Algorithm 1's grasps from the seeds [`FLOOR_SEEDS`]
    /// ([`FloorStarts::median`]): the region search's floor, the same whatever the analysis's
    /// seed (`docs/regions.md` §4.6).
    StartsMedian,
}

/// Algorithm 1 run from every seed of [`FLOOR_SEEDS`], with the analysis's other search settings:
/// the median of their `Q` is the region search's ratio floor and their grasps join its starts,
/// so that neither moves with the analysis's seed (`docs/regions.md` §4.6).
#[derive(Clone, Debug, PartialEq)]
pub struct FloorStarts {
    /// One run a seed, in seed order.
    pub runs: Vec<FloorRun>,
}

/// One run of Algorithm 1 of [`FloorStarts`].
#[derive(Clone, Debug, PartialEq)]
pub struct FloorRun {
    /// Its seed.
    pub seed: u64,
    /// The force-closure grasp it found and its `Q` (on long chains without a hull, the
    /// certified lower bound Algorithm 1 reports), or `None` when it found none within the
    /// iteration bound.
    pub found: Option<(Vec<usize>, Real)>,
}

impl FloorStarts {
    /// Runs Algorithm 1 from every seed of [`FLOOR_SEEDS`] with `settings`' method, iteration
    /// bound and closure settings, on up to `threads` threads (the runs are independent, so the
    /// answer does not depend on how many). `known` is a run already made with `settings` (the
    /// analysis's own seed), taken as it is when its seed is one of them and `settings` asks for
    /// the same rule: Algorithm 1 is deterministic.
    ///
    /// The runs take `Ω_C` by the exact sign ([`OmegaC::Exact`], steered by Qhull), whatever
    /// `settings` asks: the default floor is their median, which must not move, and the margin
    /// of [`OmegaC::Margin`] changes Algorithm 1's course where a step meets a point on a
    /// critical hyperplane, which moves that median on 10 of the 15 shipped models, down on four
    /// (`docs/regions.md` §4.6).
    pub fn new<S, W>(
        table: &W,
        boundary: &S,
        plan: &ContactPlan,
        settings: &SearchSettings,
        known: Option<&SearchOutcome>,
        threads: usize,
    ) -> FloorStarts
    where
        S: ContactSurface + ?Sized,
        W: ContactWrenches,
    {
        let seeds: Vec<u64> = FLOOR_SEEDS.collect();
        let exact = settings.with_omega_c(OmegaC::Exact);
        let run = |seed: u64| {
            let found =
                |o: &SearchOutcome| o.force_closure().map(|f| (f.grasp.to_vec(), f.quality));
            match known {
                Some(o) if seed == settings.seed() && settings.omega_c() == OmegaC::Exact => {
                    found(o)
                }
                _ => found(&find_grasp(table, boundary, plan, &exact.with_seed(seed))),
            }
        };
        let next = AtomicUsize::new(0);
        let done = Mutex::new(vec![None; seeds.len()]);
        std::thread::scope(|s| {
            for _ in 0..threads.clamp(1, seeds.len()) {
                s.spawn(|| loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&seed) = seeds.get(k) else { break };
                    let r = run(seed);
                    done.lock().unwrap_or_else(PoisonError::into_inner)[k] = Some(r);
                });
            }
        });
        let done = done.into_inner().unwrap_or_else(PoisonError::into_inner);
        let runs = seeds
            .into_iter()
            .zip(done)
            .map(|(seed, found)| FloorRun {
                seed,
                found: found.expect("every seed is run"),
            })
            .collect();
        FloorStarts { runs }
    }

    /// The median `Q` of the runs that found a grasp (the mean of the two middle ones for an
    /// even count), `None` when none did.
    pub fn median(&self) -> Option<Real> {
        let mut q: Vec<Real> = self
            .runs
            .iter()
            .filter_map(|r| r.found.as_ref().map(|&(_, q)| q))
            .collect();
        q.sort_by(Real::total_cmp);
        let n = q.len();
        match n {
            0 => None,
            _ if n % 2 == 1 => Some(q[n / 2]),
            _ => Some(0.5 * (q[n / 2 - 1] + q[n / 2])),
        }
    }

    /// The grasps found, in seed order.
    pub fn grasps(&self) -> impl Iterator<Item = &[usize]> + '_ {
        self.runs
            .iter()
            .filter_map(|r| r.found.as_ref().map(|(g, _)| g.as_slice()))
    }
}

/// The facets the regions of a grasp were computed from (`docs/regions.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum RegionBasisInfo {
    /// No regions.
    None,
    /// The whole hull of the grasp's primitive wrenches (Algorithm 2).
    FullHull,
    /// The hull of a subset of `rows` of the grasp's `of` primitive wrenches, with `facets`
    /// facets (`docs/regions.md` §3); primitives outside it are unconstrained.
    SubPolytope {
        /// Primitive wrenches in the subset.
        rows: usize,
        /// Primitive wrenches of the grasp.
        of: usize,
        /// Facets of the subset's hull.
        facets: usize,
    },
    /// No facets at all: balls of radius `Q_lb − q_min` around each primitive (long chains when
    /// no sub-polytope reaches the floor).
    Balls,
}

/// What the region search did, and its evidence (`docs/regions.md` §4).
#[derive(Clone, Debug, PartialEq)]
pub struct RegionSearchReport {
    /// Candidate grasps evaluated (the deterministic count, unless time stopped it first).
    pub candidates: usize,
    /// The candidate budget.
    pub budget: usize,
    /// Work done: refused without a hull, hulls built, regions computed.
    pub counts: crate::objective::SearchCounts,
    /// The lattice phase: its resolution, the lattice optimum and the box bound.
    pub lattice: Option<crate::objective::LatticeEvidence>,
    /// The refinement (a finer lattice and its climbs, on top of the count), when it ran.
    pub refinement: Option<crate::objective::Refinement>,
    /// Whether the best grasp came late enough that more candidates would likely help.
    pub still_improving: bool,
    /// Moves kept.
    pub accepted: usize,
    /// The weakest region's share of its body's boundary for the best start grasp (Algorithm 1's,
    /// or the same after the hill climb on `Q`), at the floor.
    pub start_weakest: Real,
    /// Whether the wall-time budget stopped the search.
    pub stopped_by_time: bool,
    /// Candidates evaluated per second.
    pub rate: Real,
}

fn basis_info<W: ContactWrenches>(
    basis: &RegionBasis,
    full: bool,
    table: &W,
    grasp: &[usize],
) -> RegionBasisInfo {
    if full {
        RegionBasisInfo::FullHull
    } else {
        RegionBasisInfo::SubPolytope {
            rows: basis.rows.len(),
            of: grasp.len() * table.primitives_per_point(),
            facets: basis.facet_count(),
        }
    }
}

/// What a grasp's regions were grown from, kept so that their points can be certified with a
/// corner test ([`ContactWrenches::stand_ins`]).
#[derive(Clone, Debug)]
enum Grown {
    /// The grasp's whole hull (`SearchOutcome::hull`).
    Hull,
    /// A sub-polytope, with the rule applied on it.
    Basis(RegionBasis, RegionRule),
    /// Balls of radius `Q_lb − q_min`, `Q_lb` given.
    Balls(Real),
}

/// Each region's points whose pieces of surface pass its rule at their corners
/// (`docs/spatial.md` §14, Claim 3), by the zones `grown` of the regions.
fn certify<W: ContactWrenches>(
    table: &W,
    search: &SearchOutcome,
    regions: &[ContactRegion],
    grown: &Grown,
    rule: RegionRule,
    min_quality: Real,
) -> Vec<Vec<usize>> {
    let total = search.grasp.len() * table.primitives_per_point();
    let run = |by: GrownBy<'_>, rule: RegionRule| {
        certified_points(table, &search.grasp, regions, by, rule, min_quality)
    };
    match grown {
        Grown::Hull => run(
            GrownBy::Facets {
                hull: &FlatHull::from_analysis(&search.hull),
                rows: None,
                constrained: &search.hull.is_vertex,
            },
            rule,
        ),
        Grown::Basis(basis, rule) => run(
            GrownBy::Facets {
                hull: &FlatHull::from_analysis(&basis.hull),
                rows: Some(&basis.rows),
                constrained: &basis.constrained_rows(total),
            },
            *rule,
        ),
        Grown::Balls(bound) => run(GrownBy::Balls { bound: *bound }, rule),
    }
}

/// The regions of the grasp the search settled on, for the objectives that do not choose the
/// grasp for its regions: Algorithm 2 on the whole hull when it was built; on long chains
/// (no hull) the best sub-polytope (`docs/regions.md` §3), falling back to balls.
fn regions_of_grasp<S, W>(
    table: &W,
    boundary: &S,
    search: &SearchOutcome,
    rule: RegionRule,
    floor: Real,
    basis: &BasisSettings,
    closure: &ClosureSettings,
) -> (Vec<ContactRegion>, RegionBasisInfo, Grown)
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches,
{
    if search.hull.method == HullMethod::Qhull {
        let r = contact_regions(table, boundary, &search.grasp, &search.hull, rule, floor);
        return (r, RegionBasisInfo::FullHull, Grown::Hull);
    }
    // The sub-polytope is chosen once, for the primitive rule, and the asked rule is applied on
    // it: the paper rule then admits a subset of the primitive rule's points, contact by contact,
    // as it does on the whole hull.
    let outcome = region_outcome(
        table,
        boundary,
        &search.grasp,
        floor,
        RegionRule::Primitive,
        basis,
        closure,
    );
    match outcome {
        Some(o) => {
            let info = basis_info(&o.basis, o.full, table, &search.grasp);
            let (regions, used) = match rule {
                RegionRule::Primitive => (o.regions, rule),
                _ => {
                    match subpolytope_regions(table, boundary, &search.grasp, &o.basis, rule, floor)
                    {
                        Ok(r) => (r, rule),
                        Err(_) => (o.regions, RegionRule::Primitive),
                    }
                }
            };
            (regions, info, Grown::Basis(o.basis, used))
        }
        None => {
            let q = search.hull.quality.unwrap_or(0.0);
            (
                ball_regions(table, boundary, &search.grasp, q, floor),
                RegionBasisInfo::Balls,
                Grown::Balls(q),
            )
        }
    }
}

impl Analysis<'_> {
    /// Each region's share of its body's boundary, in contact order.
    pub fn region_fractions(&self) -> Vec<Real> {
        self.regions
            .iter()
            .map(|r| boundary_fraction(&self.boundary, r))
            .collect()
    }

    /// The weakest region: the smallest share of its body's boundary (fewest points on a tie),
    /// which sets how far a finger may land off target.
    pub fn weakest_region(&self) -> Option<usize> {
        weakest_region(&self.boundary, &self.regions)
    }

    /// `Some(Q)` when the grasp is force-closure but its quality is below an absolute floor, so
    /// that no region can carry the guarantee; `--objective regions` or `quality` may reach it.
    pub fn below_floor(&self) -> Option<Real> {
        below_floor(&self.search, self.min_quality, &self.regions)
    }
}

/// The weakest of `regions` on `surface`: the smallest share of its body's measure (fewest
/// samples on a tie), which sets how far a finger may land off target.
pub fn weakest_region<S: ContactSurface + ?Sized>(
    surface: &S,
    regions: &[ContactRegion],
) -> Option<usize> {
    let f: Vec<Real> = regions
        .iter()
        .map(|r| boundary_fraction(surface, r))
        .collect();
    (0..regions.len()).min_by(|&a, &b| {
        f[a].total_cmp(&f[b])
            .then(regions[a].indices.len().cmp(&regions[b].indices.len()))
    })
}

/// The posed model, `Ω`, the wrench map and the wrench table: what every stage after the model
/// reads.
#[derive(Clone, Debug)]
pub struct Prepared<'m> {
    /// The model at the configuration.
    pub posed: PosedModel<'m>,
    /// `Ω`.
    pub boundary: Boundary,
    /// The wrench map (paper eqs. 1–4).
    pub space: WrenchSpace,
    /// The wrenches of every point of `Ω`.
    pub table: WrenchTable,
}

/// Poses the model and builds `Ω`, the wrench map and the wrench table.
pub fn prepare<'m>(
    model: &'m PlanarModel,
    settings: &AnalysisSettings,
) -> Result<Prepared<'m>, AnalysisError> {
    let posed = PosedModel::new(model, &settings.configuration)?;
    let spacing = settings.spacing.unwrap_or_else(|| default_spacing(model));
    let finger_width = settings
        .finger_width
        .unwrap_or_else(|| default_finger_width(model));
    let boundary = sample_boundary(&posed, spacing)?
        .with_covered(settings.covered)
        .with_finger_width(finger_width);
    let space = WrenchSpace::new(&posed, settings.torque_scale)?;
    let table = WrenchTable::new(&space, &boundary, &settings.contact)?;
    Ok(Prepared {
        posed,
        boundary,
        space,
        table,
    })
}

/// What the objective did to Algorithm 1's grasp (which it replaces in place).
#[derive(Default)]
struct ObjectiveOutcome {
    improvement: Option<Improvement>,
    region_search: Option<RegionSearchReport>,
    /// Regions the objective already computed with its grasp (the region search).
    regions: Option<(Vec<ContactRegion>, RegionBasisInfo, Grown)>,
}

/// Runs the objective on Algorithm 1's grasp at the quality floor: nothing for
/// [`Objective::First`], the hill climb on `Q`, or the region search.
fn apply_objective<S, W>(
    (boundary, table): (&S, &W),
    search: &mut SearchOutcome,
    settings: &AnalysisSettings,
    (floor, region_starts): (Real, Option<&RegionStarts>),
    observe: &mut dyn FnMut(Progress),
) -> ObjectiveOutcome
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches,
{
    let closure = &settings.search.closure;
    let mut out = ObjectiveOutcome::default();
    match settings.objective {
        Objective::First => {}
        Objective::Quality => {
            let (grasp, hull, report) = improve_grasp(
                table,
                boundary,
                &search.grasp,
                &search.hull,
                settings.candidates(),
                settings.search.seed,
                closure,
            );
            search.grasp = grasp;
            search.hull = hull;
            out.improvement = Some(report);
        }
        Objective::Regions => {
            let rs = settings
                .region_search
                .around(floor, settings.candidates_for(table.dim()));
            // `floor_and_climb` gives them for every FC grasp under this objective.
            let Some((floor_starts, climbed)) = region_starts else {
                return out;
            };
            let mut starts = climbed.to_vec();
            // The fixed seeds' grasps, at least half of which reach a ratio floor of `R ≤ 1`,
            // so that the search runs from the same grasps whatever the seed.
            for g in floor_starts.grasps() {
                if !starts.iter().any(|s| s == g) {
                    starts.push(g.to_vec());
                }
            }
            let found = search_regions(table, boundary, &starts, &rs, &mut |p| {
                observe(Progress::RegionSearch {
                    done: p.done,
                    total: p.total,
                    best_weakest: p.best_weakest,
                })
            });
            if found.is_none() {
                // No start reached the floor, so the search did not run: the answer is still the
                // best grasp it was given, the climbed start when it beats Algorithm 1's, as
                // `--objective quality` would answer.
                let climbed = hull_analysis(
                    Wrenches::new(&table.grasp_primitives(&starts[1]), table.dim()),
                    closure,
                );
                let q = |h: &HullAnalysis| h.quality.filter(|_| h.verdict.is_force_closure());
                if q(&climbed).unwrap_or(Real::NEG_INFINITY)
                    > q(&search.hull).unwrap_or(Real::NEG_INFINITY)
                {
                    search.grasp = starts[1].clone();
                    search.hull = climbed;
                }
            }
            if let Some(found) = found {
                search.grasp = found.grasp.clone();
                search.hull = found.outcome.hull.clone();
                out.region_search = Some(RegionSearchReport {
                    candidates: found.candidates,
                    budget: settings.candidates_for(table.dim()),
                    accepted: found.accepted,
                    start_weakest: found.start_score.weakest,
                    stopped_by_time: found.stopped_by_time,
                    rate: found.rate(),
                    counts: found.counts,
                    lattice: found.lattice.clone(),
                    refinement: found.refinement.clone(),
                    still_improving: found.still_improving(),
                });
                let info = basis_info(
                    &found.outcome.basis,
                    found.outcome.full,
                    table,
                    &search.grasp,
                );
                out.regions = Some((
                    found.outcome.regions,
                    info,
                    Grown::Basis(found.outcome.basis, settings.rule),
                ));
            }
        }
    }
    out
}

/// The floor, the regions and where they came from: none when no grasp was found or its `Q` is
/// below an absolute floor.
fn final_regions<S, W>(
    (boundary, table): (&S, &W),
    search: &SearchOutcome,
    settings: &AnalysisSettings,
    floor: Option<Real>,
    chosen: Option<(Vec<ContactRegion>, RegionBasisInfo, Grown)>,
) -> (
    Option<Real>,
    Vec<ContactRegion>,
    RegionBasisInfo,
    Option<Grown>,
)
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches,
{
    match (search.found, search.hull.quality, floor) {
        (true, Some(q), Some(floor)) if q >= floor * (1.0 - 1e-12) => {
            let (regions, basis, grown) = chosen.unwrap_or_else(|| {
                regions_of_grasp(
                    table,
                    boundary,
                    search,
                    settings.rule,
                    floor,
                    &settings.basis,
                    &settings.search.closure,
                )
            });
            (Some(floor), regions, basis, Some(grown))
        }
        _ => (
            floor.filter(|_| search.found),
            vec![],
            RegionBasisInfo::None,
            None,
        ),
    }
}

/// A long stage of [`analyze_observed`] reporting how far it has come.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Progress {
    /// The sampling check: `done` of `total` grasps decided.
    Verify {
        /// Grasps decided so far.
        done: usize,
        /// Grasps to decide.
        total: usize,
    },
    /// The region search: `done` of `total` candidate grasps evaluated.
    RegionSearch {
        /// Candidates evaluated so far.
        done: usize,
        /// The candidate budget.
        total: usize,
        /// The best weakest region's share so far.
        best_weakest: Option<Real>,
    },
}

/// Runs the pipeline. "No FC grasp within the iteration bound" is an outcome
/// (`search.found == false`), not an error.
pub fn analyze<'m>(
    model: &'m PlanarModel,
    settings: &AnalysisSettings,
) -> Result<Analysis<'m>, AnalysisError> {
    analyze_observed(model, settings, &mut |_| {})
}

/// [`analyze`], reporting the progress of its long stages to `observe`, so that a front end can
/// draw a progress bar.
pub fn analyze_observed<'m>(
    model: &'m PlanarModel,
    settings: &AnalysisSettings,
    observe: &mut dyn FnMut(Progress),
) -> Result<Analysis<'m>, AnalysisError> {
    let t0 = Instant::now();
    let p = prepare(model, settings)?;
    analyze_from(model, p, settings, observe, t0)
}

/// [`analyze`] on a model already prepared for these settings ([`prepare`] with the same
/// configuration, spacing, contact model and torque scale), so that runs sharing them (an
/// experiment's seeds, rules and ratios) pose, sample and tabulate once: the same analysis, with
/// `timings.setup` counting only the contact plan's checks.
pub fn analyze_prepared<'m>(
    model: &'m PlanarModel,
    prepared: Prepared<'m>,
    settings: &AnalysisSettings,
) -> Result<Analysis<'m>, AnalysisError> {
    analyze_from(model, prepared, settings, &mut |_| {}, Instant::now())
}

/// The stages after [`prepare`], timed from `t0`.
fn analyze_from<'m>(
    model: &'m PlanarModel,
    p: Prepared<'m>,
    settings: &AnalysisSettings,
    observe: &mut dyn FnMut(Progress),
    t0: Instant,
) -> Result<Analysis<'m>, AnalysisError> {
    Ok(stages(model, &p, settings, observe, t0)?.into_analysis(p, &settings.search.closure))
}

/// What the stages after a geometry's preparation found, the same for either geometry: an
/// [`Analysis`] without the prepared planar model (so that runs sharing one prepared model, an
/// experiment's rows, borrow it rather than each take a copy of its boundary and wrench table),
/// and what a spatial analysis found on its prepared model. The fields are [`Analysis`]'s.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The contact plan used.
    pub plan: ContactPlan,
    /// The search outcome ([`Analysis::search`]).
    pub search: SearchOutcome,
    /// What the quality improvement did, when it ran.
    pub improvement: Option<Improvement>,
    /// Qhull's hull analysis of the initial grasp where the search built it, or Algorithm 1's
    /// grasp's when that is the initial grasp; `None` otherwise, and then built when the outcome
    /// becomes an [`Analysis`] (only a report's picture reads it, so the experiments' rows do not
    /// pay for it).
    pub initial_hull: Option<HullAnalysis>,
    /// The LP analysis of the final grasp.
    pub lp: LpAnalysis,
    /// `q_min` (the floor), when a grasp was found.
    pub min_quality: Option<Real>,
    /// `Q` of Algorithm 1's grasp, when one was found.
    pub algorithm1_quality: Option<Real>,
    /// Where `min_quality` came from.
    pub floor: QualityFloor,
    /// What a ratio floor multiplied.
    pub floor_base: Option<FloorBase>,
    /// Algorithm 1 from the seeds [`FLOOR_SEEDS`], for the region search.
    pub floor_starts: Option<FloorStarts>,
    /// The ICRs ([`Analysis::regions`]).
    pub regions: Vec<ContactRegion>,
    /// For a geometry that certifies ([`ContactWrenches::certifies`], the spatial samples): each
    /// region's certified points, those whose every piece of surface passes the region's rule
    /// at its corners, in the region's order (`docs/spatial.md` §14). `None` for the planar
    /// outline, and when there are no regions.
    pub certified: Option<Vec<Vec<usize>>>,
    /// Which facets the regions were computed from.
    pub region_basis: RegionBasisInfo,
    /// What the region search did, for [`Objective::Regions`].
    pub region_search: Option<RegionSearchReport>,
    /// The sampling check, when asked and a grasp was found.
    pub verification: Option<Verification>,
    /// Stage timings.
    pub timings: Timings,
}

/// `Some(Q)` when the search found a force-closure grasp whose `Q` is below the floor
/// `min_quality`, so that no region carries the guarantee.
fn below_floor(
    search: &SearchOutcome,
    min_quality: Option<Real>,
    regions: &[ContactRegion],
) -> Option<Real> {
    let q = search.hull.quality?;
    let floor = min_quality?;
    (search.found && regions.is_empty() && q < floor).then_some(q)
}

impl Outcome {
    /// `Some(Q)` when the grasp is force-closure but its quality is below an absolute floor, so
    /// that no region can carry the guarantee ([`Analysis::below_floor`]).
    pub fn below_floor(&self) -> Option<Real> {
        below_floor(&self.search, self.min_quality, &self.regions)
    }

    /// The analysis of the model this outcome was computed on, with the closure settings it
    /// was computed with (for the initial grasp's hull, where it was not built).
    pub(crate) fn into_analysis<'m>(
        self,
        p: Prepared<'m>,
        closure: &ClosureSettings,
    ) -> Analysis<'m> {
        let Prepared {
            posed,
            boundary,
            space,
            table,
        } = p;
        let initial_hull = self.initial_hull.unwrap_or_else(|| {
            hull_analysis(
                Wrenches::new(&table.grasp_primitives(&self.search.initial), table.dim()),
                closure,
            )
        });
        Analysis {
            posed,
            boundary,
            space,
            table,
            plan: self.plan,
            search: self.search,
            improvement: self.improvement,
            initial_hull,
            lp: self.lp,
            min_quality: self.min_quality,
            algorithm1_quality: self.algorithm1_quality,
            floor: self.floor,
            floor_base: self.floor_base,
            floor_starts: self.floor_starts,
            regions: self.regions,
            region_basis: self.region_basis,
            region_search: self.region_search,
            verification: self.verification,
            timings: self.timings,
        }
    }
}

/// [`analyze_prepared`] on a prepared model that stays with the caller: the same outcome, timed
/// the same way.
pub(crate) fn analyze_shared(
    model: &PlanarModel,
    prepared: &Prepared<'_>,
    settings: &AnalysisSettings,
) -> Result<Outcome, AnalysisError> {
    stages(model, prepared, settings, &mut |_| {}, Instant::now())
}

/// The search settings of the analysis's own run of Algorithm 1. The region search (the default
/// objective) takes `Ω_C` by the exact sign ([`OmegaC::Exact`]): its grasp is one of the floor's
/// starts ([`FloorStarts::new`] reuses it at a seed of [`FLOOR_SEEDS`]), the grasp it reports as
/// Algorithm 1's, and with its climb two more starts of the search, all as before the margin
/// (`docs/regions.md` §4.6). The objectives `first` and `quality` run Algorithm 1 as a grasp
/// search of its own, with no bar depending on its course, so they keep the settings' rule
/// ([`OmegaC::Margin`] by default, conventions §4).
fn algorithm1_settings(settings: &AnalysisSettings) -> SearchSettings {
    match settings.objective {
        Objective::Regions => settings.search.with_omega_c(OmegaC::Exact),
        _ => settings.search.clone(),
    }
}

/// Gives `search` Qhull's hull where Algorithm 1 handed out the small hull's (the same to
/// round-off): the hull a report shows, and every later stage reads, is Qhull's, and its verdict
/// decides (conventions §4). Returns Qhull's hull of the first grasp where it is known without
/// another build: handed on by the search, or the final hull when the first grasp is the answer.
fn show_qhull<W: ContactWrenches>(
    table: &W,
    search: &mut SearchOutcome,
    closure: &ClosureSettings,
) -> Option<HullAnalysis> {
    if search.hull_built_by == Steering::SmallHull {
        search.hull = hull_analysis(
            Wrenches::new(&table.grasp_primitives(&search.grasp), table.dim()),
            closure,
        );
        search.hull_built_by = Steering::Qhull;
        search.found = search.hull.verdict.is_force_closure();
    }
    search
        .initial_hull
        .clone()
        .or_else(|| (search.initial == search.grasp).then(|| search.hull.clone()))
}

/// The region search's fixed-seed runs of Algorithm 1 and its climbed start.
type RegionStarts = (FloorStarts, [Vec<usize>; 2]);

/// The region search's fixed-seed runs of Algorithm 1 ([`FloorStarts`]) and its climbed start
/// ([`search_starts`]), for the default objective on an FC grasp (else neither). The climbed
/// start depends only on Algorithm 1's grasp, so with more than one thread it is climbed beside
/// the floor's runs: the same answer, sooner.
fn floor_and_climb<S, W>(
    (boundary, table): (&S, &W),
    plan: &ContactPlan,
    search: &SearchOutcome,
    search_settings: &SearchSettings,
    settings: &AnalysisSettings,
) -> Option<RegionStarts>
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches,
{
    if settings.objective != Objective::Regions || !search.found {
        return None;
    }
    let threads = settings.region_search.threads();
    let climb = || {
        search_starts(
            table,
            boundary,
            &search.grasp,
            &search.hull,
            settings.search.seed,
            &settings.search.closure,
        )
    };
    let floor = || {
        FloorStarts::new(
            table,
            boundary,
            plan,
            search_settings,
            Some(search),
            threads,
        )
    };
    let (floor_starts, climbed) = if threads > 1 {
        std::thread::scope(|s| {
            let climbing = s.spawn(climb);
            let floor_starts = floor();
            match climbing.join() {
                Ok(c) => (floor_starts, c),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        })
    } else {
        (floor(), climb())
    };
    Some((floor_starts, climbed))
}

/// The stages after [`prepare`] on `p`, timed from `t0`.
fn stages(
    model: &PlanarModel,
    p: &Prepared<'_>,
    settings: &AnalysisSettings,
    observe: &mut dyn FnMut(Progress),
    t0: Instant,
) -> Result<Outcome, AnalysisError> {
    let plan = settings.contacts.plan(model)?;
    let graph = BodyGraph::planar(model);
    stages_on(&graph, plan, (&p.boundary, &p.table), settings, observe, t0)
}

/// The stages after the geometry's preparation, on any sample set and its wrenches (the geometry
/// seam, `ARCHITECTURE.md`): the contact plan checked against `graph`, Algorithm 1, the floor, the
/// objective, the regions, the LP beside the hull and the sampling check, timed from `t0`.
pub(crate) fn stages_on<S, W>(
    graph: &BodyGraph,
    plan: ContactPlan,
    (boundary, table): (&S, &W),
    settings: &AnalysisSettings,
    observe: &mut dyn FnMut(Progress),
    t0: Instant,
) -> Result<Outcome, AnalysisError>
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches,
{
    plan.validate(graph, boundary, table.primitives_per_point())?;
    let t1 = Instant::now();
    let search_settings = algorithm1_settings(settings);
    let mut search = find_grasp(table, boundary, &plan, &search_settings);
    let t_algorithm1 = Instant::now();
    let closure = &settings.search.closure;
    let initial_hull = show_qhull(table, &mut search, closure);
    let t_shown = Instant::now();
    // The region search's floor and starts come from fixed seeds; the other objectives keep the
    // paper's floor, `R·Q` of the grasp they start from.
    let region_starts = floor_and_climb(
        (boundary, table),
        &plan,
        &search,
        &search_settings,
        settings,
    );
    let (floor, floor_base) = match (settings.floor, search.force_closure()) {
        (QualityFloor::Absolute(q), _) => (Some(q), None),
        (QualityFloor::Ratio(r), Some(found)) => {
            match region_starts.as_ref().and_then(|(f, _)| f.median()) {
                Some(m) => (Some(r * m), Some(FloorBase::StartsMedian)),
                None => (Some(r * found.quality), Some(FloorBase::Algorithm1)),
            }
        }
        (QualityFloor::Ratio(_), None) => (None, None),
    };
    let algorithm1_quality = search.hull.quality.filter(|_| search.found);
    let objective = match (search.found, floor) {
        (true, Some(floor)) => apply_objective(
            (boundary, table),
            &mut search,
            settings,
            (floor, region_starts.as_ref()),
            observe,
        ),
        _ => ObjectiveOutcome::default(),
    };
    let t2 = Instant::now();
    let (min_quality, regions, region_basis, grown) = final_regions(
        (boundary, table),
        &search,
        settings,
        floor,
        objective.regions,
    );
    let certified = match (&grown, min_quality) {
        (Some(grown), Some(q)) if table.certifies() => {
            Some(certify(table, &search, &regions, grown, settings.rule, q))
        }
        _ => None,
    };
    let t3 = Instant::now();
    let lp = lp_beside_hull(table, &search.grasp, &search.hull, closure);
    let t4 = Instant::now();
    let verification = match (settings.verify, min_quality) {
        (n, Some(q)) if n > 0 && !regions.is_empty() => Some(verify_regions_observed(
            table,
            &regions,
            q,
            n,
            settings.search.seed,
            closure,
            &mut |done| observe(Progress::Verify { done, total: n }),
        )),
        _ => None,
    };
    let t5 = Instant::now();
    Ok(Outcome {
        plan,
        search,
        improvement: objective.improvement,
        initial_hull,
        lp,
        min_quality,
        algorithm1_quality,
        floor: settings.floor,
        floor_base,
        floor_starts: region_starts.map(|(f, _)| f),
        regions,
        certified,
        region_basis,
        region_search: objective.region_search,
        verification,
        timings: Timings {
            setup: t1 - t0,
            synthesis: t_algorithm1 - t1,
            objective: t2 - t_shown,
            icr: t3 - t2,
            lp: (t4 - t3) + (t_shown - t_algorithm1),
            verify: t5 - t4,
        },
    })
}
