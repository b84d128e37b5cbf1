//! The pipeline on a spatial model (docs/spatial.md §15): the stages of `pipeline.rs`, written once
//! for both geometries, run through the geometry seam on `Ω` at the configuration
//! ([`PosedSurface`]) and its pyramid rows ([`crate::spatial::PrimitiveTable`]). Nothing here
//! searches or grows regions: it chooses the spatial contact plan and the spatial finger width,
//! and hands the rest to the stages the plane runs.

use super::pipeline::{stages_on, weakest_region, Outcome, Progress};
use super::settings::{AnalysisError, AnalysisSettings};
use crate::basis::BasisSettings;
use crate::closure::{
    lp_verdict, small_hull_refusal, ClosureSettings, ClosureVerdict, HullMethod, Wrenches,
};
use crate::math::Real;
use crate::objective::{default_candidates, DEFAULT_CANDIDATES};
use crate::planar::boundary::CoveredPoints;
use crate::regions::boundary_fraction;
use crate::spatial::nearest_first;
use crate::spatial::{
    auto_contacts, prepare_spatial, verify_surface_observed, PosedSurface, PreparedSpatial,
    SpatialModel, SpatialSettings, SurfaceVerification, MAX_HULL_ROWS,
};
use crate::surface::{ContactSurface, ContactWrenches};
use crate::synthesis::ContactPlan;
use std::ops::ControlFlow;
use std::time::Instant;

/// Everything [`analyze_spatial`] found on a prepared spatial model.
#[derive(Clone, Debug)]
pub struct SpatialAnalysis<'m> {
    /// The model posed, sampled, with reachability and its wrench table.
    pub prepared: PreparedSpatial<'m>,
    /// The finger width used (conventions §9, docs/spatial.md §15).
    pub finger_width: Real,
    /// What covered samples were.
    pub covered: CoveredPoints,
    /// The settings the stages ran with: those given, with the geometry's closure tests,
    /// sub-polytope choice and default candidate count (docs/spatial.md §15).
    pub settings: AnalysisSettings,
    /// The grasp, the floor, the regions (patches), the LP and the sampling check: the same
    /// stages, and the same fields, as a planar [`super::Analysis`].
    pub outcome: Outcome,
}

impl SpatialAnalysis<'_> {
    /// `Ω` at the configuration as the stages read it.
    pub fn surface(&self) -> PosedSurface<'_> {
        self.prepared.surface(self.covered, self.finger_width)
    }

    /// Each patch's share of its body's surface area, in contact order.
    pub fn region_shares(&self) -> Vec<Real> {
        let s = self.surface();
        self.outcome
            .regions
            .iter()
            .map(|r| boundary_fraction(&s, r))
            .collect()
    }

    /// The weakest patch: the smallest share of its body's area (fewest samples on a tie).
    pub fn weakest_region(&self) -> Option<usize> {
        weakest_region(&self.surface(), &self.outcome.regions)
    }

    /// Each patch's certified share: the area its certified samples stand for over its body's
    /// surface area (docs/spatial.md §14), in contact order; empty without patches.
    pub fn certified_shares(&self) -> Vec<Real> {
        let (s, surface) = (&self.prepared.samples, self.surface());
        let certified = self.outcome.certified.as_deref().unwrap_or(&[]);
        certified
            .iter()
            .zip(&self.outcome.regions)
            .map(|(c, r)| {
                // An empty sum of floats is -0.0, which would print as "-0.00%".
                c.iter().map(|&i| s.area[i]).fold(0.0, |a, b| a + b) / surface.body_measure(r.body)
            })
            .collect()
    }

    /// `--verify-surface N` (docs/spatial.md §14): [`crate::spatial::verify_surface`] of
    /// `samples` grasps on the patches' certified samples' pieces (on a patch without one, its
    /// samples) at `q_min`, drawn by `rng`, with the closure tests the stages ran with; `None`
    /// without patches. `done(k)` is called after the `k`-th grasp.
    pub fn verify_surface(
        &self,
        samples: usize,
        rng: &mut dyn rand::RngCore,
        done: &mut dyn FnMut(usize),
    ) -> Option<SurfaceVerification> {
        let q = self.outcome.min_quality?;
        let certified = self.outcome.certified.as_ref()?;
        if certified.is_empty() {
            return None;
        }
        let patches: Vec<Vec<usize>> = self
            .outcome
            .regions
            .iter()
            .map(|r| r.indices.clone())
            .collect();
        Some(verify_surface_observed(
            &self.prepared,
            (&patches, certified),
            (q, samples),
            rng,
            &self.settings.search.closure,
            done,
        ))
    }

    /// [`SpatialAnalysis::verify_surface`] drawn by a ChaCha8 generator seeded from `seed`, so
    /// that one seed gives one check on every machine.
    pub fn verify_surface_seeded(
        &self,
        samples: usize,
        seed: u64,
        done: &mut dyn FnMut(usize),
    ) -> Option<SurfaceVerification> {
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_5afe_c0de_0001);
        self.verify_surface(samples, &mut rng, done)
    }

    /// For each patch, in contact order, the nearest sample outside it, within the graph
    /// distance `within` of its contact, that **no** sound patch of this grasp may hold, and why
    /// (docs/spatial.md §14, "What limits a patch"): so the patch's geodesic radius cannot exceed
    /// its distance, whatever the region rule. `None` where no such sample lies within `within`
    /// (the patch is then limited there by its rule, or by the other contacts moving together,
    /// not by this grasp's single moves). Samples are taken by Dijkstra's order from the contact;
    /// a sample outside the patch is decided by the first that applies: it is covered, it lies
    /// within a finger width of another contact, or the grasp with this contact moved there alone
    /// is shown not force-closure or with `Q < q_min` (by the hull; an LP bound below `q_min`
    /// proves nothing, and the search goes on). At most `max_tests` grasps are tested a patch.
    pub fn radius_limits(&self, within: Real, max_tests: usize) -> Vec<Option<RadiusLimit>> {
        let Some(moves) = SingleMoves::of(self) else {
            return vec![None; self.outcome.regions.len()];
        };
        self.outcome
            .regions
            .iter()
            .map(|r| {
                let mut tests = 0;
                nearest_outside(&self.prepared.samples, r, within, |i| {
                    moves.decide(r.contact, i, &mut tests, max_tests)
                })
            })
            .collect()
    }

    /// For each patch, in contact order, an upper bound on the share of its body's area that
    /// **any** sound patch of this grasp around its contact may cover, when that bound is below
    /// `below` (docs/spatial.md §14, "What limits a patch"). A sound patch is connected, holds its
    /// contact, and holds only samples that no sound patch is barred from (covered, within a
    /// finger width of another contact, or breaking `Q ≥ q_min` when its contact alone moves
    /// there: the tests of [`SpatialAnalysis::radius_limits`]); so it lies inside the component
    /// of its contact among the samples that pass those tests, and the component's share bounds
    /// it. The component is flooded breadth first from the contact. `None` where the flooded area
    /// reaches `below` of the body's area first (the grasp's single moves leave room for a patch
    /// that large; at once for a patch that large itself), or where `max_tests` grasps were
    /// tested before the component closed. The patch's own samples pass without a test: the
    /// guarantee says they do.
    pub fn share_limits(&self, below: Real, max_tests: usize) -> Vec<Option<ShareLimit>> {
        let Some(moves) = SingleMoves::of(self) else {
            return vec![None; self.outcome.regions.len()];
        };
        let samples = &self.prepared.samples;
        let surface = self.surface();
        self.outcome
            .regions
            .iter()
            .map(|r| {
                let &contact = r.indices.first()?;
                // The patch is sound, so its samples pass: it lies in the component, and a
                // patch as large as `below` leaves no bound below it.
                if boundary_fraction(&surface, r) >= below {
                    return None;
                }
                let body = surface.body_measure(r.body);
                let members: std::collections::HashSet<usize> = r.indices.iter().copied().collect();
                let mut seen = std::collections::HashSet::from([contact]);
                let mut queue = std::collections::VecDeque::from([contact]);
                let (mut area, mut count, mut tests) = (0.0, 0, 0);
                while let Some(i) = queue.pop_front() {
                    if !members.contains(&i) {
                        match moves.decide(r.contact, i, &mut tests, max_tests) {
                            Verdict::Stop => return None,
                            Verdict::Limit(_) => continue,
                            Verdict::Pass => {}
                        }
                    }
                    area += samples.area[i];
                    count += 1;
                    if area >= below * body {
                        return None;
                    }
                    queue.extend(samples.neighbors(i).iter().filter(|&&j| seen.insert(j)));
                }
                Some(ShareLimit {
                    area_fraction: area / body,
                    samples: count,
                    tests,
                })
            })
            .collect()
    }
}

/// The single-move tests of [`SpatialAnalysis::radius_limits`] and
/// [`SpatialAnalysis::share_limits`] on one analysis's grasp.
struct SingleMoves<'a, 'm> {
    analysis: &'a SpatialAnalysis<'m>,
    surface: PosedSurface<'a>,
    q_min: Real,
}

impl<'a, 'm> SingleMoves<'a, 'm> {
    /// The tests, when the analysis has patches and a floor.
    fn of(analysis: &'a SpatialAnalysis<'m>) -> Option<Self> {
        let o = &analysis.outcome;
        let q_min = o.min_quality.filter(|_| o.search.found)?;
        Some(SingleMoves {
            analysis,
            surface: analysis.surface(),
            q_min,
        })
    }

    /// Why no sound patch of contact `k` may hold sample `i` ([`Verdict::Limit`]), or that one
    /// may ([`Verdict::Pass`]); [`Verdict::Stop`] once `*tests` has reached `max_tests` and a
    /// grasp would have to be tested. A covered sample, or one within a finger width of another contact, needs no
    /// grasp; otherwise the grasp with contact `k` moved to `i` is built by the hull, and an LP
    /// bound below `q_min` proves nothing (the sample may belong).
    fn decide(&self, k: usize, i: usize, tests: &mut usize, max_tests: usize) -> Verdict {
        let (a, surface) = (self.analysis, &self.surface);
        let grasp = &a.outcome.search.grasp;
        if !surface.reachable(i) {
            return Verdict::Limit(RadiusLimitReason::Covered);
        }
        if let Some(other) = (0..grasp.len()).find(|&j| j != k && !surface.apart(i, grasp[j])) {
            return Verdict::Limit(RadiusLimitReason::Finger { other });
        }
        if *tests == max_tests {
            return Verdict::Stop;
        }
        *tests += 1;
        let table = &a.prepared.table;
        let mut moved = grasp.clone();
        moved[k] = i;
        let rows = table.grasp_primitives(&moved);
        let w = Wrenches::new(&rows, table.dim());
        // The stages' closure tests, which leave out the hull where the grasp's rows pass
        // `MAX_HULL_ROWS` too.
        let closure = &a.settings.search.closure;
        // Above the hull's dimension only the LP's "not force-closure" can bar the sample (a
        // bound below the floor proves nothing), so its verdict is all that is needed: the
        // certified bound's 2d further LPs would be thrown away.
        let (verdict, quality) = if table.dim() > closure.max_hull_dim() {
            (lp_verdict(w, closure).verdict, None)
        } else {
            // The small hull, which serves these grasps also with the origin on a facet's
            // hyperplane (`Q` is then 0 there and below `q_min` in Qhull's hull too): it bars a
            // sample exactly when Qhull's hull would, at a tenth of the cost, and most single
            // moves are such grasps.
            let h = small_hull_refusal(w, closure);
            let below = h
                .quality
                .filter(|&q| h.method == HullMethod::Qhull && q < self.q_min - 1e-9 * self.q_min);
            (h.verdict, below)
        };
        match (verdict, quality) {
            (ClosureVerdict::NotForceClosure(_), _) => {
                Verdict::Limit(RadiusLimitReason::Quality { quality: None })
            }
            (_, Some(q)) => Verdict::Limit(RadiusLimitReason::Quality { quality: Some(q) }),
            _ => Verdict::Pass,
        }
    }
}

/// An upper bound on the share of a patch ([`SpatialAnalysis::share_limits`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShareLimit {
    /// The share of the body's surface area that no sound patch of the grasp around the contact
    /// may exceed: its contact's component among the samples a sound patch may hold.
    pub area_fraction: Real,
    /// The samples of that component.
    pub samples: usize,
    /// The grasps tested to close it.
    pub tests: usize,
}

/// Why no sound patch of a grasp may hold a sample ([`SpatialAnalysis::radius_limits`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum RadiusLimitReason {
    /// No finger reaches the sample (docs/spatial.md §7).
    Covered,
    /// The sample lies within a finger width of contact `other`'s sample (conventions §9).
    Finger {
        /// The other contact (index into the grasp).
        other: usize,
    },
    /// The grasp with the patch's contact moved to the sample, the others kept, is not
    /// force-closure (`quality: None`) or has `Q` below `q_min`: a grasp that takes the sample
    /// from this patch and the contacts from the others breaks the guarantee.
    Quality {
        /// That grasp's `Q`, when it is force-closure.
        quality: Option<Real>,
    },
}

/// The nearest sample that bounds a patch's geodesic radius ([`SpatialAnalysis::radius_limits`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadiusLimit {
    /// The sample (index into `Ω`).
    pub sample: usize,
    /// Its graph distance from the contact's sample, the bound on the radius.
    pub distance: Real,
    /// Why no patch may hold it.
    pub reason: RadiusLimitReason,
}

/// What [`SingleMoves::decide`] makes of a sample outside a patch.
enum Verdict {
    /// It bounds the radius.
    Limit(RadiusLimitReason),
    /// It may belong to a sound patch; look farther.
    Pass,
    /// Stop looking (the test budget is spent).
    Stop,
}

/// The first sample outside `r`, in Dijkstra's order from its contact over the surface graph
/// ([`nearest_first`], the distances `spatial::geodesic_radius` measures), that `decide` makes a
/// limit, within the distance `within`.
fn nearest_outside(
    samples: &crate::spatial::SurfaceSamples,
    r: &crate::regions::ContactRegion,
    within: Real,
    mut decide: impl FnMut(usize) -> Verdict,
) -> Option<RadiusLimit> {
    let inside: std::collections::HashSet<usize> = r.indices.iter().copied().collect();
    let contact = *r.indices.first()?;
    nearest_first(samples, contact, |i, d| {
        if d > within {
            return ControlFlow::Break(None);
        }
        if inside.contains(&i) {
            return ControlFlow::Continue(());
        }
        match decide(i) {
            Verdict::Limit(reason) => ControlFlow::Break(Some(RadiusLimit {
                sample: i,
                distance: d,
                reason,
            })),
            Verdict::Stop => ControlFlow::Break(None),
            Verdict::Pass => ControlFlow::Continue(()),
        }
    })
    .flatten()
}

/// Runs the pipeline on a spatial model: prepares it at `spatial` (the configuration, spacing,
/// pyramid and torque scale; [`prepare_spatial`]), then runs the stages. From `settings` it reads
/// what is free of the geometry: the contact plan (`auto` is [`auto_contacts`], docs/spatial.md
/// §5), the search, the objective, the floor, the region rule and basis, the region search,
/// `--verify`, the finger width (default [`PreparedSpatial::default_finger_width`]) and
/// `--covered`; its planar configuration, spacing, contact model and torque scale are not read,
/// and the closure tests' settings are `spatial`'s ([`crate::spatial::DEFAULT_MAX_HULL_DIM`]),
/// with the hull left out where a grasp's rows pass [`MAX_HULL_ROWS`].
/// "No force-closure grasp" is an outcome (`outcome.search.found == false`), not an error.
pub fn analyze_spatial<'m>(
    model: &'m SpatialModel,
    spatial: &SpatialSettings,
    settings: &AnalysisSettings,
) -> Result<SpatialAnalysis<'m>, AnalysisError> {
    analyze_spatial_observed(model, spatial, settings, &mut |_| {})
}

/// [`analyze_spatial`], reporting the progress of its long stages to `observe`.
pub fn analyze_spatial_observed<'m>(
    model: &'m SpatialModel,
    spatial: &SpatialSettings,
    settings: &AnalysisSettings,
    observe: &mut dyn FnMut(Progress),
) -> Result<SpatialAnalysis<'m>, AnalysisError> {
    let t0 = Instant::now();
    let prepared = prepare_spatial(model, spatial)?;
    stages_from(prepared, settings, observe, t0)
}

/// [`analyze_spatial`] on a model already prepared (runs sharing a preparation pose, sample and
/// tabulate once); `timings.setup` then counts only the contact plan's checks.
pub fn analyze_spatial_prepared<'m>(
    prepared: PreparedSpatial<'m>,
    settings: &AnalysisSettings,
) -> Result<SpatialAnalysis<'m>, AnalysisError> {
    stages_from(prepared, settings, &mut |_| {}, Instant::now())
}

/// The closure settings of an analysis whose grasps have `rows` rows in `dim` dimensions:
/// `closure`, with the hull not tried in `dim` when the rows pass [`MAX_HULL_ROWS`], so that
/// every grasp is decided as above the hull's dimension (the LP's verdict and certified bound,
/// docs/spatial.md §15).
fn closure_for_rows(closure: &ClosureSettings, dim: usize, rows: usize) -> ClosureSettings {
    if rows <= MAX_HULL_ROWS || dim > closure.max_hull_dim() || dim < 2 {
        return closure.clone();
    }
    closure
        .to_builder()
        .max_hull_dim(dim - 1)
        .build()
        .expect("a dimension of at least 1 and the settings' own tolerance")
}

fn stages_from<'m>(
    prepared: PreparedSpatial<'m>,
    settings: &AnalysisSettings,
    observe: &mut dyn FnMut(Progress),
    t0: Instant,
) -> Result<SpatialAnalysis<'m>, AnalysisError> {
    // The geometry chooses the closure tests' settings (its hull dimension), and above that
    // dimension the whole hull is never tried: with 8 rows a contact, its partial builds up to a
    // facet budget cost minutes in 18-D (docs/spatial.md §15).
    // A candidate's hull has `m/2` times the planar one's rows at the same dimension, so the
    // region search's default count is the plane's divided by `m/2`; above 8-D, where every
    // candidate is decided by the LP bound, a tenth of the plane's 6,000 (the camera's 18-D
    // search already takes a minute).
    let model = prepared.posed.model;
    let graph = model.body_graph();
    let plan = settings
        .contacts
        .plan_on(&graph, || ContactPlan::from_counts(auto_contacts(model)))?;
    let edges = prepared.table.per_point.max(2);
    let dim = prepared.table.dim;
    let closure = closure_for_rows(&prepared.closure, dim, plan.total_contacts() * edges);
    let plane = if dim <= closure.max_hull_dim() {
        default_candidates(dim)
    } else {
        DEFAULT_CANDIDATES / 10
    };
    let candidates = plane * 2 / edges;
    let settings = settings.with_geometry(closure, BasisSettings::quick(), candidates);
    let settings = &settings;
    let finger_width = settings
        .finger_width
        .unwrap_or_else(|| prepared.default_finger_width());
    let outcome = {
        let surface = prepared.surface(settings.covered, finger_width);
        // The table with the surface its samples stand for, so that the patches are certified
        // between samples (docs/spatial.md §14).
        let wrenches = prepared.wrenches();
        stages_on(&graph, plan, (&surface, &wrenches), settings, observe, t0)?
    };
    Ok(SpatialAnalysis {
        prepared,
        finger_width,
        covered: settings.covered,
        settings: settings.clone(),
        outcome,
    })
}
