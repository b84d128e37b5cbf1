//! `--objective regions` (the default): choosing the grasp for its regions (beyond the paper;
//! `docs/regions.md` §4).
//!
//! A seeded search over FC grasps with `Q ≥` the floor, maximizing the weakest region as a share
//! of its body's boundary, ties broken by the total ([`RegionScore`]), in three phases
//! ([`search_regions`]):
//!
//! 1. **Starts**: Algorithm 1's grasp and its Q-improved one ([`search_starts`]).
//! 2. **The lattice** (global): every grasp of the contact plan on a coarse lattice of `Ω`, as
//!    fine as the budget allows, is tested against the floor on all threads; the refuted ones give
//!    an upper bound on the weakest region of *any* ICR set of the plan (the box bound), and a
//!    branch and bound scores lattice grasps at full resolution, best potential first, until no
//!    unscored one can beat the best: then the best is the optimum over the lattice. Plans too
//!    large for a lattice of two points a body, or lattices too coarse to fill the pool above the
//!    floor, get random grasps too.
//! 3. **Climbs** (local, full resolution): hill climbs from the best few grasps by successive
//!    halving, until the best one climbs on alone.
//! 4. **Refinement** (up to [`REFINE_MAX_DIM`] dimensions): a finer lattice and climbs from its
//!    best grasps, on top of the count, kept only when they find a better grasp ([`Refinement`]).
//!
//! Every candidate is scored with `q_min` = the floor: its hull (or the hull-free bound on long
//! chains), the `Q ≥ floor` check, then `choose_basis` with [`BasisSettings::quick`]. The bound
//! is a **count of candidates** (starts, lattice grasps and moves alike; the refinement adds a
//! count of its own, a function of the count and the plan), so one seed gives one result on every
//! machine, whatever the thread count; a wall-time budget may stop it earlier (then the result
//! depends on the machine, and the outcome says so).

mod ahead;
mod global;
mod lattice;
mod search;

pub use global::{LatticeBody, LatticeEvidence};
pub use search::SearchCounts;

use crate::basis::{choose_basis, final_hull, BasisSettings, Perimeters, RegionBasis, RegionScore};
use crate::closure::{ClosureSettings, FlatHull, HullAnalysis};
use crate::math::Real;
use crate::regions::{ContactRegion, RegionRule};
use crate::surface::{ContactSurface, ContactWrenches};
use crate::synthesis::improve_grasp;
use search::{Scorer, Search};
use std::time::{Duration, Instant};

/// Validated settings of [`search_regions`]; build with [`RegionSearchSettings::builder`].
#[derive(Clone, Debug, PartialEq)]
pub struct RegionSearchSettings {
    floor: Real,
    candidates: usize,
    time_budget: Option<Duration>,
    seed: u64,
    rule: RegionRule,
    closure: ClosureSettings,
    basis: BasisSettings,
    final_basis: BasisSettings,
    threads: usize,
    refine: bool,
}

/// A region-search setting out of range.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum RegionSearchError {
    /// The floor must be positive and finite.
    #[error("min quality = {value}: must be positive and finite")]
    Floor {
        /// The value given.
        value: Real,
    },
    /// At least one candidate.
    #[error("candidates = {value}: must be at least 1")]
    Candidates {
        /// The value given.
        value: usize,
    },
    /// A positive time budget.
    #[error("time budget = {value_ms} ms: must be positive")]
    TimeBudget {
        /// The value given, in milliseconds.
        value_ms: u128,
    },
}

/// Builder for [`RegionSearchSettings`].
#[derive(Clone, Debug)]
pub struct RegionSearchSettingsBuilder {
    s: RegionSearchSettings,
}

impl RegionSearchSettings {
    /// Defaults around a floor: [`DEFAULT_CANDIDATES`] candidates, no time budget, seed 1, the
    /// primitive rule, default closure settings, [`BasisSettings::quick`] per candidate,
    /// [`BasisSettings::default`] for the final grasp, every core of the machine, and the
    /// refinement on.
    pub fn builder(floor: Real) -> RegionSearchSettingsBuilder {
        RegionSearchSettingsBuilder {
            s: RegionSearchSettings {
                floor,
                candidates: DEFAULT_CANDIDATES,
                time_budget: None,
                seed: 1,
                rule: RegionRule::Primitive,
                closure: ClosureSettings::default(),
                basis: BasisSettings::quick(),
                final_basis: BasisSettings::default(),
                threads: 0,
                refine: true,
            },
        }
    }
    /// The quality floor `q_min`.
    pub fn floor(&self) -> Real {
        self.floor
    }
    /// The candidate budget.
    pub fn candidates(&self) -> usize {
        self.candidates
    }
    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// The same settings at the floor `floor` with `candidates` candidates, both valid (a
    /// force-closure grasp's positive `Q` times a ratio in (0, 1], or a checked absolute floor;
    /// a count of at least 1): what a validated analysis runs.
    pub(crate) fn around(&self, floor: Real, candidates: usize) -> RegionSearchSettings {
        debug_assert!(floor.is_finite() && floor > 0.0 && candidates > 0);
        RegionSearchSettings {
            floor,
            candidates,
            ..self.clone()
        }
    }
    /// The same settings with the closure tests' settings `closure` (a geometry's own: a spatial
    /// model's hull dimension, docs/spatial.md §15).
    pub(crate) fn with_closure(&self, closure: ClosureSettings) -> RegionSearchSettings {
        RegionSearchSettings {
            closure,
            ..self.clone()
        }
    }
    /// The closure tests' settings.
    pub fn closure(&self) -> &ClosureSettings {
        &self.closure
    }
    /// Threads of the lattice phase and of the candidates decided ahead (at least 1): the
    /// setting, or every core when it is 0.
    pub fn threads(&self) -> usize {
        match self.threads {
            0 => std::thread::available_parallelism().map_or(1, usize::from),
            n => n,
        }
    }
}

/// Candidates the region search evaluates when no count is given, up to dimension 6 (measured
/// in BENCHMARKS.md, "Near-optimal regions by default").
pub const DEFAULT_CANDIDATES: usize = 6000;

/// The default candidate count for a planar wrench space of dimension `dim`:
/// [`DEFAULT_CANDIDATES`] up to 6, then a third of it, as each candidate's hull grows, so that
/// a default run stays within seconds. Not less above 8-D: in 12-D a tenth (600) left each of the
/// climbs about 22 moves, and the weakest region moved with the seed (folding-ruler-10: spread
/// 0.70 over seeds 1–10, 0.85 with 2,000; BENCHMARKS.md, "The seed spread on folding-ruler-10").
pub fn default_candidates(dim: usize) -> usize {
    match dim {
        0..=6 => DEFAULT_CANDIDATES,
        _ => DEFAULT_CANDIDATES / 3,
    }
}

impl RegionSearchSettingsBuilder {
    /// Candidate grasps to evaluate (the deterministic bound).
    pub fn candidates(mut self, n: usize) -> Self {
        self.s.candidates = n;
        self
    }
    /// An optional wall-time cap on top of the candidate count.
    pub fn time_budget(mut self, t: Option<Duration>) -> Self {
        self.s.time_budget = t;
        self
    }
    /// The seed of the search's ChaCha8 stream.
    pub fn seed(mut self, seed: u64) -> Self {
        self.s.seed = seed;
        self
    }
    /// The region rule.
    pub fn rule(mut self, r: RegionRule) -> Self {
        self.s.rule = r;
        self
    }
    /// Closure tolerances (and the dimension above which candidates are judged hull-free).
    pub fn closure(mut self, c: ClosureSettings) -> Self {
        self.s.closure = c;
        self
    }
    /// Basis choice per candidate.
    pub fn basis(mut self, b: BasisSettings) -> Self {
        self.s.basis = b;
        self
    }
    /// Basis choice for the final grasp.
    pub fn final_basis(mut self, b: BasisSettings) -> Self {
        self.s.final_basis = b;
        self
    }
    /// Threads for the lattice phase and the candidates decided ahead (§4.7 of
    /// docs/regions.md, from [`AHEAD_MIN_DIM`] dimensions with more than one); 0 (the default)
    /// uses every core. The result does not depend on it.
    pub fn threads(mut self, n: usize) -> Self {
        self.s.threads = n;
        self
    }
    /// Whether the refinement may run ([`Refinement`]; on by default): off, the search is the
    /// count alone, which is what the refinement is compared with.
    pub fn refine(mut self, on: bool) -> Self {
        self.s.refine = on;
        self
    }
    /// Validates.
    pub fn build(self) -> Result<RegionSearchSettings, RegionSearchError> {
        let s = self.s;
        if !(s.floor.is_finite() && s.floor > 0.0) {
            return Err(RegionSearchError::Floor { value: s.floor });
        }
        if s.candidates == 0 {
            return Err(RegionSearchError::Candidates { value: 0 });
        }
        if let Some(t) = s.time_budget {
            if t.is_zero() {
                return Err(RegionSearchError::TimeBudget { value_ms: 0 });
            }
        }
        Ok(s)
    }
}

/// The regions of one grasp at one `q_min`, with the basis they came from.
#[derive(Clone, Debug, PartialEq)]
pub struct RegionOutcome {
    /// The hull of the grasp (Qhull, or hull-free above the budget).
    pub hull: HullAnalysis,
    /// The sub-polytope the regions follow (every row: the paper's Algorithm 2).
    pub basis: RegionBasis,
    /// Whether the basis is every row.
    pub full: bool,
    /// The regions; any choice of one point per region is FC with quality `≥ q_min`.
    pub regions: Vec<ContactRegion>,
    /// Their score.
    pub score: RegionScore,
}

/// The best regions of a fixed grasp (`--objective first`, or any grasp): the whole hull when the
/// budget allows it and the sub-polytopes of `choose_basis`. `None` when no basis reaches `q_min`.
pub fn region_outcome<S, W>(
    table: &W,
    boundary: &S,
    grasp: &[usize],
    min_quality: Real,
    rule: RegionRule,
    basis: &BasisSettings,
    closure: &ClosureSettings,
) -> Option<RegionOutcome>
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches,
{
    let hull = final_hull(table, grasp, basis.whole_hull_facets(), closure);
    let per = Perimeters::new(boundary);
    let c = choose_basis(
        table,
        boundary,
        &per,
        grasp,
        Some(&FlatHull::from_analysis(&hull)),
        rule,
        min_quality,
        basis,
        closure,
    )?;
    Some(RegionOutcome {
        hull,
        basis: c.basis,
        full: c.full,
        regions: c.regions,
        score: c.score,
    })
}

/// What [`search_regions`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct RegionSearchOutcome {
    /// The chosen grasp (global indices into `Ω`); FC with `Q ≥` the floor.
    pub grasp: Vec<usize>,
    /// Its regions, basis and hull, at `q_min` = the floor.
    pub outcome: RegionOutcome,
    /// The score of the best start grasp, for comparison.
    pub start_score: RegionScore,
    /// Candidate grasps evaluated (the deterministic count: starts, lattice grasps and moves,
    /// the refinement's included).
    pub candidates: usize,
    /// Moves kept.
    pub accepted: usize,
    /// Work done: candidates refused without a hull, hulls built, regions computed.
    pub counts: SearchCounts,
    /// The lattice phase's evidence (`None` when the plan was too large for a lattice).
    pub lattice: Option<LatticeEvidence>,
    /// The refinement, when it ran ([`Refinement`]).
    pub refinement: Option<Refinement>,
    /// The candidate count at which the best grasp was first scored.
    pub best_found_at: usize,
    /// Whether the time budget stopped the search before the candidate count.
    pub stopped_by_time: bool,
    /// Candidates whose scoring was done ahead of their turn, by a second thread or by this one
    /// while it waited for the second (§4.7 of `docs/regions.md`; 0 on one thread and below
    /// [`AHEAD_MIN_DIM`]): time saved, not a different course.
    pub decided_ahead: usize,
    /// Wall time of the search.
    pub elapsed: Duration,
}

impl RegionSearchOutcome {
    /// The regions.
    pub fn regions(&self) -> &[ContactRegion] {
        &self.outcome.regions
    }
    /// Candidates evaluated per second.
    pub fn rate(&self) -> Real {
        self.candidates as Real / self.elapsed.as_secs_f64().max(1e-9)
    }
    /// Whether more candidates would likely help: the best grasp was found in the last tenth of
    /// the count, by a climb still improving when the count ran out (`docs/regions.md` §4.5).
    pub fn still_improving(&self) -> bool {
        let lattice_optimal = self.lattice.as_ref().is_some_and(|l| {
            l.exhaustive
                && l.optimum
                    .is_some_and(|o| o.weakest >= l.bound * (1.0 - 1e-9))
        });
        !lattice_optimal && self.best_found_at * 10 > self.candidates * 9
    }
}

/// How far a search's progress has come: `done` of `total` candidates, and the best weakest
/// region's share so far (`None` before any grasp reached the floor).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SearchProgress {
    /// Candidates counted so far.
    pub done: usize,
    /// The candidate budget.
    pub total: usize,
    /// The best weakest region's share of its body's boundary so far.
    pub best_weakest: Option<Real>,
}

/// Tries of the hill climb on `Q` that gives [`search_starts`] its second grasp (the default of
/// `--objective quality`).
pub const START_CLIMB_TRIES: usize = 300;

/// The grasps [`search_regions`] starts from when `analyze --objective regions` calls it
/// (measured in BENCHMARKS.md): `grasp` (Algorithm 1's, with its hull analysis `hull`), and the
/// same grasp after [`START_CLIMB_TRIES`] tries of the seeded hill climb on `Q`
/// (`improve_grasp`), whose slack above the floor leaves room for regions.
pub fn search_starts<S, W>(
    table: &W,
    boundary: &S,
    grasp: &[usize],
    hull: &HullAnalysis,
    seed: u64,
    closure: &ClosureSettings,
) -> [Vec<usize>; 2]
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches,
{
    let (improved, _, _) = improve_grasp(
        table,
        boundary,
        grasp,
        hull,
        START_CLIMB_TRIES,
        seed,
        closure,
    );
    [grasp.to_vec(), improved]
}

/// Tenths of the candidate count that may go to the lattice's grasps (the lattice is the finest
/// whose grasp count fits), unless the whole boundary fits in [`WHOLE_TENTHS`]. The rest climbs.
/// Over the shipped models at seed 1, three tenths with six climbers did best: four tenths lost
/// a point of share on the folding ruler, six tenths with three climbers on three models
/// (BENCHMARKS.md, "Near-optimal regions by default").
const LATTICE_TENTHS: usize = 3;
/// Tenths of the count the lattice may take when it is the whole boundary (gap 1): every grasp
/// of the plan is then tested, and the lattice optimum is the optimum.
const WHOLE_TENTHS: usize = 6;
/// Hundredths of the candidate count the branch and bound may score at full resolution (each
/// scoring is one region computation of a grasp already counted, the costliest step).
const SCORE_PERCENT: usize = 10;
/// Tenths of the candidate count that go to random grasps of the plan when it is too large for a
/// lattice, or what of them a lattice with fewer than [`POOL`] grasps above the floor left; up
/// to the second figure while every weakest region found is a single point.
const PROBE_TENTHS: (usize, usize) = (3, 4);
/// Grasps kept for climbing: the best of the starts and the lattice (or random) grasps.
const POOL: usize = 6;
/// With more than one thread, the region search decides the candidates it expects to score next
/// on a second thread (`docs/regions.md` §4.7) in wrench spaces of at least this dimension, where
/// one costs far more than handing it over (BENCHMARKS.md, "Candidates decided ahead"). The
/// search's course, answer and counts are those of one thread.
pub const AHEAD_MIN_DIM: usize = 7;
/// The refinement runs in wrench spaces of at most this dimension, where a candidate costs least
/// (the default run of every shipped 4-D model stays under 1 s of CPU with it, 0.19–0.73 s on
/// average over seeds 1–10; BENCHMARKS.md, "The seed spread on folding-ruler-10 and the
/// scissors' mean").
pub const REFINE_MAX_DIM: usize = 4;
/// Tenths of the candidate count the refinement's lattice may take: the finest lattice whose
/// grasp count fits them.
const REFINE_LATTICE_TENTHS: usize = 9;
/// The refinement's climbs take the candidate count divided by this.
const REFINE_CLIMB_SHARE: usize = 3;

/// The refinement of a region search (`docs/regions.md` §4.1, step 5): a second, finer lattice
/// phase after the climbs, and climbs from its best grasps, on top of the candidate count; its
/// answer replaces the first only when better.
#[derive(Clone, Debug, PartialEq)]
pub struct Refinement {
    /// The finer lattice's phase.
    pub lattice: LatticeEvidence,
    /// Candidates it added to the count: the finer lattice's grasps and its climbs' moves.
    pub candidates: usize,
    /// Whether its grasp replaced the first answer.
    pub improved: bool,
}

/// Searches FC grasps with `Q ≥ floor` for the largest weakest region (module docs,
/// `docs/regions.md` §4).
///
/// `starts` are grasps to begin from (Algorithm 1's, the Q-improved one), each counted as a
/// candidate; the best one's bodies are the contact plan. Then, within the one candidate count:
///
/// 1. **The lattice**: the whole boundary when its grasps fit six tenths of the count, else the
///    finest lattice whose grasp count fits three tenths; every
///    lattice grasp is tested against the floor (in parallel), the refuted ones bound the weakest
///    region of every ICR set ([`LatticeEvidence::bound`]), and the lattice grasps are scored at
///    full resolution, highest potential first, until the best reaches the potential of every
///    unscored one (at most a tenth of the count scorings).
/// 2. **Random grasps**: a plan too large for a lattice, or a lattice with fewer than six
///    grasps above the floor, gets what the lattice left of three (up to four) tenths of the
///    count as random grasps of the plan.
/// 3. **Climbs by successive halving**: the best six grasps
///    are hill-climbed in rounds, each sharing an equal part of what is left among the grasps
///    still in and keeping the better half, until one climbs on with the rest. A move takes one
///    contact (the weakest region's half of the time, else a random one) to a reachable point
///    of its own body: a random one, or one within a tenth of the body's points of where it is.
///    It is kept when the score improves (weakest share, then total, then `Q`).
/// 4. **Refinement**, in wrench spaces of at most [`REFINE_MAX_DIM`] dimensions after a lattice
///    that was not the whole boundary: the finest lattice whose grasp count fits nine tenths of
///    the count, when it is finer, is tested and branch-and-bounded as in 1 into a pool of its
///    own, whose grasps climb as in 3 for a third of the count; its grasp replaces the first
///    when it ranks above. Its lattice grasps and moves are counted on top of the count
///    ([`RegionSearchOutcome::refinement`] says how many).
///
/// A grasp seen twice is scored once, and a candidate that one of the directions of earlier
/// refusals shows below the floor is refused without its hull; both only save time. The final
/// grasp's regions are recomputed with the thorough basis settings and kept if better. `None`
/// when no start grasp is FC with `Q ≥ floor`.
pub fn search_regions<S, W>(
    table: &W,
    boundary: &S,
    starts: &[Vec<usize>],
    settings: &RegionSearchSettings,
    progress: &mut dyn FnMut(SearchProgress),
) -> Option<RegionSearchOutcome>
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches,
{
    let t0 = Instant::now();
    let perimeters = Perimeters::new(boundary);
    let scorer = Scorer::new(table, boundary, &perimeters, settings);
    if settings.threads() > 1 && table.dim() >= AHEAD_MIN_DIM {
        std::thread::scope(|s| {
            let perimeters = &perimeters;
            let ahead = ahead::Ahead::spawn(s, move || {
                let mut scorer = Scorer::new(table, boundary, perimeters, settings);
                move |g: &[usize]| scorer.decide(g)
            });
            search_with(Search::new(scorer, Some(ahead), progress), starts, t0)
        })
    } else {
        search_with(Search::new(scorer, None, progress), starts, t0)
    }
}

/// [`search_regions`] by `search`, from the `starts`, timed from `t0`.
fn search_with<S, W>(
    mut search: Search<'_, '_, S, W>,
    starts: &[Vec<usize>],
    t0: Instant,
) -> Option<RegionSearchOutcome>
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches,
{
    let (table, boundary, settings) = (
        search.scorer.table,
        search.scorer.boundary,
        search.scorer.settings,
    );
    let perimeters = search.scorer.perimeters;
    let mut pool = search.starts(starts, POOL);
    let first = pool.first()?;
    let start_score = first.key.0;
    let bodies: Vec<usize> = first.grasp.iter().map(|&i| boundary.body(i)).collect();
    let n = settings.candidates;
    let room = n.saturating_sub(search.done);
    let most = bodies.iter().map(|&b| boundary.body_range(b).len()).max();
    // The lattice needs the surface's curves: a surface without them (spatial samples) takes the
    // random grasps of a plan too large for a lattice.
    let curves = boundary.curves();
    let whole = curves
        .zip(most)
        .map(|(c, p)| lattice::lattices_with(c, perimeters, &bodies, p));
    let lattices = match whole {
        Some((l, count)) if count <= room * WHOLE_TENTHS / 10 => Some(l),
        _ => curves
            .and_then(|c| {
                lattice::choose_lattice(c, perimeters, &bodies, room * LATTICE_TENTHS / 10)
            })
            .map(|(l, _)| l),
    };
    let lattice = lattices.map(|lattices| {
        global::lattice_phase(
            &mut search,
            &lattices,
            &bodies,
            &mut pool,
            POOL,
            n * SCORE_PERCENT / 100,
        )
    });
    // A lattice too coarse to fill the pool above the floor leaves what it did not use of the
    // global phase's share to random grasps: on long chains the lattice that fits has two
    // points a body, and its few grasps may all fall below the floor, which would leave the
    // climbs nothing but the starts.
    let used = match &lattice {
        Some(l) if l.tested - l.refuted >= POOL => usize::MAX,
        Some(l) => l.grasps,
        None => 0,
    };
    let probes = (
        (n * PROBE_TENTHS.0 / 10).saturating_sub(used),
        (n * PROBE_TENTHS.1 / 10).saturating_sub(used),
    );
    if probes.1 > 0 {
        search.explore(&mut pool, &bodies, probes, POOL);
    }
    let mut best = search.climb_pool(pool);
    let mut refinement = None;
    if let (Some(curves), Some(first)) = (curves, lattice.as_ref()) {
        if settings.refine && table.dim() <= REFINE_MAX_DIM {
            refinement = refine(&mut search, curves, &bodies, first, &mut best);
        }
    }
    let outcome = search.final_outcome(&best.grasp)?;
    Some(RegionSearchOutcome {
        grasp: best.grasp,
        outcome,
        start_score,
        candidates: search.done,
        accepted: search.accepted,
        counts: search.counts(),
        lattice,
        refinement,
        best_found_at: search.best.map_or(0, |(_, at)| at),
        decided_ahead: search.decided_ahead,
        stopped_by_time: search.stopped_by_time,
        elapsed: t0.elapsed(),
    })
}

/// The refinement (`docs/regions.md` §4.1, step 5): when a lattice finer than `first` fits
/// [`REFINE_LATTICE_TENTHS`] of the count, its phase runs (every grasp tested, the branch and bound
/// at most a tenth of the count of scorings) into a pool of its own, whose grasps are climbed by
/// successive halving for the count over [`REFINE_CLIMB_SHARE`] moves; `best` becomes its grasp
/// when that ranks above. Both add to the count. A lattice a few points a body coarser can miss
/// a basin that the climbs do not reach from its grasps (the scissors: 7.37 % from a lattice of
/// 10 × 9 points, 7.71 % from one of 12 × 13), and a finer lattice alone changes which grasps the
/// first climbs start from, which loses elsewhere (paper-2link); kept only when better, it can
/// only raise the answer.
fn refine<S, W>(
    search: &mut Search<'_, '_, S, W>,
    curves: &dyn crate::surface::Curves,
    bodies: &[usize],
    first: &LatticeEvidence,
    best: &mut search::Entry,
) -> Option<Refinement>
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches,
{
    let n = search.scorer.settings.candidates;
    let perimeters = search.scorer.perimeters;
    let (fine, count) =
        lattice::choose_lattice(curves, perimeters, bodies, n * REFINE_LATTICE_TENTHS / 10)?;
    if count <= first.grasps || search.out_of_time() {
        return None;
    }
    let before = search.done;
    search.extra += count + n / REFINE_CLIMB_SHARE;
    let mut pool = vec![];
    let evidence = global::lattice_phase(
        search,
        &fine,
        bodies,
        &mut pool,
        POOL,
        n * SCORE_PERCENT / 100,
    );
    let mut improved = false;
    if !pool.is_empty() {
        let found = search.climb_pool(pool);
        if search::better(&found.key, &best.key) {
            *best = found;
            improved = true;
        }
    }
    // What the time budget or the branch and bound left unused is not counted.
    search.extra = search
        .done
        .saturating_sub(search.scorer.settings.candidates);
    Some(Refinement {
        lattice: evidence,
        candidates: search.done - before,
        improved,
    })
}
