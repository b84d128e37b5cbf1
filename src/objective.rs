//! `--objective regions`: choosing the grasp for its regions (beyond the paper; issue 12,
//! `docs/regions.md` §4).
//!
//! An anytime, seeded search over FC grasps with `Q ≥` the floor, maximizing the weakest region
//! as a share of its body's boundary, ties broken by the total ([`RegionScore`]): random grasps
//! of the contact plan first, then hill climbs from the best few of them and of the starts
//! ([`search_regions`]). Every candidate grasp is scored with `q_min` = the floor: its hull (or
//! the hull-free bound on long chains), the `Q ≥ floor` check, then [`choose_basis`] with
//! [`BasisSettings::quick`]. The bound is a **count of candidates** (starts, random grasps and
//! moves alike), so one seed gives one result on every machine; a wall-time budget may stop it
//! earlier (then the result depends on the machine, and the outcome says so).
//!
//! # How `analyze` calls it (integration, in this order)
//!
//! 1. `prepare`, plan, `find_grasp` as today (Algorithm 1), giving `search` with `Q0`.
//! 2. The floor: `--min-quality Q` when given, else `R·Q0` (`--min-quality-ratio`, default 1).
//!    For `--objective quality`, run `improve_grasp` first as today and pass its grasp too.
//! 3. Build [`RegionSearchSettings::builder`]`(floor)` `.candidates(N)` `.time_budget(ms)`
//!    `.seed(seed)` `.rule(rule)` `.closure(closure.clone())` `.build()?`, then
//!    `search_regions(&table, &boundary, &[search.grasp.clone(), improved_grasp], &settings,
//!    &mut |done, total| bar.set(done, total))`.
//! 4. On `Some(out)`: the final grasp is `out.grasp`, its hull `out.hull`, `q_min = floor`, the
//!    regions `out.regions` (already computed on `out.basis`; do **not** recompute them with
//!    `contact_regions`, whose hull-only rule would give other, smaller regions). `verify_regions`
//!    with `q_min = floor` checks them as usual. On `None` (no start grasp has `Q ≥ floor`), report
//!    "no grasp reaches the floor" and fall back to the first pipeline.
//! 5. For `--objective first` with a floor or on long chains, the regions of Algorithm 1's grasp
//!    are [`region_outcome`]`(&table, &boundary, &grasp, q_min, rule, &BasisSettings::default(),
//!    &closure)`: the best of the whole hull and the sub-polytopes of `docs/regions.md` §3.
//!
//! Sizes for the report: [`crate::regions::region_arc_length`],
//! [`crate::regions::boundary_fraction`] per region, and [`RegionScore::weakest_contact`] names
//! the weakest.

use crate::basis::{choose_basis, final_hull, BasisChoice, BasisSettings, Perimeters, RegionScore};
use crate::boundary::Boundary;
use crate::closure::{hull_analysis, small_hull_refusal, ClosureSettings, HullAnalysis, Witnesses};
use crate::math::Real;
use crate::regions::{ContactRegion, RegionBasis, RegionRule};
use crate::synthesis::improve_grasp;
use crate::wrench::WrenchTable;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;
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
    /// Defaults around a floor: 600 candidates, no time budget, seed 1, the primitive rule,
    /// default closure settings, [`BasisSettings::quick`] per candidate and
    /// [`BasisSettings::default`] for the final grasp.
    pub fn builder(floor: Real) -> RegionSearchSettingsBuilder {
        RegionSearchSettingsBuilder {
            s: RegionSearchSettings {
                floor,
                candidates: 600,
                time_budget: None,
                seed: 1,
                rule: RegionRule::Primitive,
                closure: ClosureSettings::default(),
                basis: BasisSettings::quick(),
                final_basis: BasisSettings::default(),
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
/// budget allows it and the sub-polytopes of [`choose_basis`]. `None` when no basis reaches `q_min`.
pub fn region_outcome(
    table: &WrenchTable,
    boundary: &Boundary,
    grasp: &[usize],
    min_quality: Real,
    rule: RegionRule,
    basis: &BasisSettings,
    closure: &ClosureSettings,
) -> Option<RegionOutcome> {
    let hull = final_hull(table, grasp, basis.whole_hull_facets(), closure);
    let per = Perimeters::new(boundary);
    let c = choose_basis(
        table,
        boundary,
        &per,
        grasp,
        Some(&hull),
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
    /// Candidate grasps evaluated (the deterministic count, starts included).
    pub candidates: usize,
    /// Moves kept.
    pub accepted: usize,
    /// Whether the time budget stopped the search before the candidate count.
    pub stopped_by_time: bool,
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
}

/// Tries of the hill climb on `Q` that gives [`search_starts`] its second grasp (the default of
/// `--objective quality`).
pub const START_CLIMB_TRIES: usize = 300;

/// The grasps [`search_regions`] starts from when `analyze --objective regions` calls it
/// (measured in BENCHMARKS.md): `grasp` (Algorithm 1's, with its hull analysis `hull`), and the
/// same grasp after [`START_CLIMB_TRIES`] tries of the seeded hill climb on `Q`
/// ([`improve_grasp`]), whose slack above the floor leaves room for regions.
pub fn search_starts(
    table: &WrenchTable,
    boundary: &Boundary,
    grasp: &[usize],
    hull: &HullAnalysis,
    seed: u64,
    closure: &ClosureSettings,
) -> [Vec<usize>; 2] {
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

/// How candidates are ranked: the regions' score, then `Q` (or its certified bound).
type Key = (RegionScore, Real);

fn better(a: &Key, b: &Key) -> bool {
    a.0.better_than(&b.0) || (!b.0.better_than(&a.0) && a.1 > b.1 * (1.0 + 1e-12))
}

/// Tenths of the candidate budget spent on random grasps before any climbing (`docs/regions.md`
/// §4). Over ten seeds of the shipped models, two to three tenths did about equally well: a
/// weakest region of 9.6–9.7 % averaged over models and seeds, against 7.1 % for the climb from
/// the starts alone.
const PROBE_TENTHS: usize = 3;
/// Tenths of the budget the exploration may take while no grasp has a weakest region of more
/// than one point. On the stapler's coarse boundary (about 20 points a body, `region_gap`) only
/// 8 % of the grasps above the floor have one: with three tenths, 2 of 10 seeds met none and
/// ended at share 0, with four 1 of 10; more took climbing from the pliers.
const PROBE_TENTHS_FLAT: usize = 4;
/// Grasps kept for climbing: the best of the starts and the random grasps. Two to five did about
/// equally well, the best one alone worse; with three, each trial climb still gets about a tenth
/// of the budget.
const POOL: usize = 3;
/// Directions kept to refuse candidates below the floor without their hull ([`Witnesses`]).
const WITNESSES: usize = 48;

/// Searches FC grasps with `Q ≥ floor` for the largest weakest region (module docs,
/// `docs/regions.md` §4).
///
/// `starts` are grasps to begin from (Algorithm 1's, the Q-improved one), each counted as a
/// candidate. Then, in this order, all within the one candidate count:
///
/// 1. **Exploration**: three tenths of the count go to random grasps of the best start's contact
///    plan (each contact on a random point of the same body as in that start), up to four
///    tenths while every weakest region found is a single point. The best three grasps that reach the
///    floor, starts included, are kept.
/// 2. **Trial climbs**: each kept grasp is hill-climbed for an equal share of half of what is
///    left. A move takes one contact (the weakest region's half of the time, else a random one) to
///    a point of its own body: a random one, or one within a tenth of the body's points of where
///    it is. It is kept when the score improves (weakest share, then total, then `Q`).
/// 3. **The climb**: the best climbed grasp goes on climbing with the rest.
///
/// A grasp drawn twice is scored once (remembered), and a candidate that one of the directions
/// of earlier refusals shows below the floor is refused without its hull; both only save time.
/// `progress(done, total)` is called after every candidate. The final grasp's regions are
/// recomputed with the thorough basis settings and kept if better. `None` when no start grasp is
/// FC with `Q ≥ floor`.
pub fn search_regions(
    table: &WrenchTable,
    boundary: &Boundary,
    starts: &[Vec<usize>],
    settings: &RegionSearchSettings,
    progress: &mut dyn FnMut(usize, usize),
) -> Option<RegionSearchOutcome> {
    let t0 = Instant::now();
    let mut search = Search {
        table,
        boundary,
        perimeters: Perimeters::new(boundary),
        settings,
        done: 0,
        t0,
        stopped_by_time: false,
        accepted: 0,
        seen: HashMap::new(),
        witnesses: Witnesses::new(WITNESSES),
        rows: Vec::new(),
        progress,
    };
    let mut pool = search.starts(starts);
    let start_score = pool.first()?.key.0;
    let n = settings.candidates;
    search.explore(
        &mut pool,
        (n * PROBE_TENTHS / 10, n * PROBE_TENTHS_FLAT / 10),
    );
    let best = search.climb_pool(pool);
    let outcome = search.final_outcome(&best.grasp)?;
    Some(RegionSearchOutcome {
        grasp: best.grasp,
        outcome,
        start_score,
        candidates: search.done,
        accepted: search.accepted,
        stopped_by_time: search.stopped_by_time,
        elapsed: t0.elapsed(),
    })
}

/// A grasp that reaches the floor, with its rank.
#[derive(Clone, Debug)]
struct Entry {
    grasp: Vec<usize>,
    key: Key,
}

/// One [`search_regions`] call: what scoring a candidate needs, and the candidates counted so
/// far (starts, random grasps and moves share the one budget).
struct Search<'a, 'p> {
    table: &'a WrenchTable,
    boundary: &'a Boundary,
    perimeters: Perimeters,
    settings: &'a RegionSearchSettings,
    done: usize,
    t0: Instant,
    stopped_by_time: bool,
    /// Moves kept, over all climbs.
    accepted: usize,
    /// Every grasp scored so far, with its key (`None`: below the floor). Scoring is a function
    /// of the grasp alone, so a grasp drawn again gets the same answer without the work.
    seen: HashMap<Vec<usize>, Option<Key>>,
    /// Directions that showed earlier candidates below the floor.
    witnesses: Witnesses,
    /// The current candidate's primitive wrenches (a reused buffer).
    rows: Vec<Real>,
    progress: &'p mut dyn FnMut(usize, usize),
}

impl Search<'_, '_> {
    /// Counts a candidate if the count and the time budget allow one more.
    fn next(&mut self) -> bool {
        if self.done >= self.settings.candidates {
            return false;
        }
        if self
            .settings
            .time_budget
            .is_some_and(|b| self.t0.elapsed() >= b)
        {
            self.stopped_by_time = true;
            return false;
        }
        self.done += 1;
        true
    }

    /// Reports the candidate just counted.
    fn report(&mut self) {
        (self.progress)(self.done, self.settings.candidates);
    }

    /// The key of `grasp`, or `None` below the floor (remembered).
    fn key(&mut self, grasp: &[usize]) -> Option<Key> {
        if let Some(k) = self.seen.get(grasp) {
            return *k;
        }
        let k = self.evaluate(grasp).map(|(c, q)| (c.score, q));
        self.seen.insert(grasp.to_vec(), k);
        k
    }

    /// The score of a candidate grasp with `q_min` = the floor, or `None` when it is not FC with
    /// `Q ≥ floor` (or no basis reaches the floor). The second entry is `Q` (or its certified
    /// bound), the last tie-break: a grasp farther inside closure has more room for the next
    /// moves. A witness direction that shows `Q < floor` refuses the grasp before its hull is
    /// built (the hull would refuse it too); a hull that refuses one lends its closest facet as
    /// the next witness.
    fn evaluate(&mut self, grasp: &[usize]) -> Option<(BasisChoice, Real)> {
        let (table, settings) = (self.table, self.settings);
        table.grasp_primitives_into(grasp, &mut self.rows);
        if self
            .witnesses
            .refute(&self.rows, table.dim(), settings.floor)
        {
            return None;
        }
        // The small hull refuses what is clearly below the floor (far more than round-off, so
        // Qhull's hull would too); Qhull's hull scores the rest.
        let small = small_hull_refusal(&self.rows, table.dim(), &settings.closure);
        if small
            .quality
            .is_none_or(|q| q < settings.floor * (1.0 - 1e-9))
        {
            self.witnesses.learn(&small, settings.floor);
            return None;
        }
        let hull = hull_analysis(&self.rows, table.dim(), &settings.closure);
        let q = hull.quality.filter(|_| hull.verdict.is_force_closure());
        let Some(q) = q.filter(|&q| q >= settings.floor) else {
            self.witnesses.learn(&hull, settings.floor);
            return None;
        };
        let c = choose_basis(
            table,
            self.boundary,
            &self.perimeters,
            grasp,
            Some(&hull),
            settings.rule,
            settings.floor,
            &settings.basis,
            &settings.closure,
        )?;
        Some((c, q))
    }

    /// The start grasps that reach the floor, best first, each start counted as a candidate.
    fn starts(&mut self, starts: &[Vec<usize>]) -> Vec<Entry> {
        let mut pool = vec![];
        for g in starts {
            // Starts are not cut short by the time budget: the search needs an incumbent.
            if self.done >= self.settings.candidates {
                break;
            }
            self.done += 1;
            self.report();
            if let Some(key) = self.key(g) {
                insert(
                    &mut pool,
                    Entry {
                        grasp: g.clone(),
                        key,
                    },
                    POOL,
                );
            }
        }
        pool
    }

    /// `probes.0` random grasps of the best start's contact plan (each contact on a random point
    /// of its body, all points distinct), each a candidate, and more up to `probes.1` while the
    /// best weakest region has share 0; those that reach the floor join `pool`, which keeps the
    /// best [`POOL`].
    fn explore(&mut self, pool: &mut Vec<Entry>, probes: (usize, usize)) {
        let Some(first) = pool.first() else { return };
        let pts = self.boundary.points();
        let bodies: Vec<usize> = first.grasp.iter().map(|&i| pts[i].body).collect();
        // A stream of its own, so that the climbs' draws do not depend on how many were made here.
        let mut rng = ChaCha8Rng::seed_from_u64(self.settings.seed ^ 0x9c6e_3f1b_a2d4_8e57);
        let (end, longest) = (self.done + probes.0, self.done + probes.1);
        // While the best grasp's weakest region is a single point (share 0), the first criterion
        // gives a climb nothing to follow (coarse boundaries), so exploring goes on.
        let flat = |pool: &Vec<Entry>| pool.first().is_none_or(|e| e.key.0.weakest <= 0.0);
        while (self.done < end || (self.done < longest && flat(pool))) && self.next() {
            let mut g: Vec<usize> = Vec::with_capacity(bodies.len());
            for &b in &bodies {
                let range = self.boundary.body_range(b);
                let mut p = rng.random_range(range.clone());
                // A point taken already is drawn again, a few times at most: a body with fewer
                // points than contacts gives a repeated point, and that grasp is skipped.
                for _ in 0..8 {
                    if !g.contains(&p) {
                        break;
                    }
                    p = rng.random_range(range.clone());
                }
                g.push(p);
            }
            let distinct = g.iter().enumerate().all(|(i, p)| !g[..i].contains(p));
            if distinct {
                if let Some(key) = self.key(&g) {
                    insert(pool, Entry { grasp: g, key }, POOL);
                }
            }
            self.report();
        }
    }

    /// Climbs from every entry of `pool` for an equal share of half of the candidates left (the
    /// trial climbs), then goes on from the best climbed grasp with the rest. Returns the best.
    fn climb_pool(&mut self, pool: Vec<Entry>) -> Entry {
        let total = self.settings.candidates;
        let mut rng = ChaCha8Rng::seed_from_u64(self.settings.seed ^ 0x2545_f491_4f6c_dd1d);
        let each = if pool.len() > 1 {
            total.saturating_sub(self.done) / 2 / pool.len()
        } else {
            0
        };
        let mut climbed: Vec<Entry> = vec![];
        for e in pool {
            let end = self.done + each;
            let e = self.climb(e, end, &mut rng);
            insert(&mut climbed, e, usize::MAX);
        }
        let best = climbed.swap_remove(0);
        self.climb(best, total, &mut rng)
    }

    /// The seeded hill climb from `e` until `end` candidates are counted (or the time budget
    /// runs out).
    fn climb(&mut self, mut e: Entry, end: usize, rng: &mut ChaCha8Rng) -> Entry {
        while self.done < end && self.next() {
            let (k, candidate) = random_move(rng, self.boundary, &e.grasp, e.key.0.weakest_contact);
            if !e.grasp.contains(&candidate) {
                let mut g = e.grasp.clone();
                g[k] = candidate;
                if let Some(next) = self.key(&g) {
                    if better(&next, &e.key) {
                        e = Entry {
                            grasp: g,
                            key: next,
                        };
                        self.accepted += 1;
                    }
                }
            }
            self.report();
        }
        e
    }

    /// The final grasp's regions, thoroughly: the better of the thorough and the quick basis
    /// choice (the quick one is what the search scored). `None` when neither reaches the floor.
    fn final_outcome(&mut self, grasp: &[usize]) -> Option<RegionOutcome> {
        let (table, settings) = (self.table, self.settings);
        let thorough = region_outcome(
            table,
            self.boundary,
            grasp,
            settings.floor,
            settings.rule,
            &settings.final_basis,
            &settings.closure,
        );
        let quick = self.evaluate(grasp).map(|(c, _)| RegionOutcome {
            hull: hull_analysis(
                &table.grasp_primitives(grasp),
                table.dim(),
                &settings.closure,
            ),
            basis: c.basis,
            full: c.full,
            regions: c.regions,
            score: c.score,
        });
        match (thorough, quick) {
            (Some(t), Some(q)) => Some(if q.score.better_than(&t.score) {
                RegionOutcome { hull: t.hull, ..q }
            } else {
                t
            }),
            (Some(t), None) => Some(t),
            (None, Some(q)) => Some(q),
            (None, None) => None,
        }
    }
}

/// Puts `e` into `pool` (best first; an equal key goes after those already there) unless the
/// same grasp is there, keeping at most `keep`.
fn insert(pool: &mut Vec<Entry>, e: Entry, keep: usize) {
    if pool.iter().any(|p| p.grasp == e.grasp) {
        return;
    }
    let at = pool
        .iter()
        .position(|p| better(&e.key, &p.key))
        .unwrap_or(pool.len());
    pool.insert(at, e);
    pool.truncate(keep);
}

/// One move of the search: a contact (the weakest region's, `weakest`, half of the time, else a
/// random one) and the point of its body it moves to (a random one, or one within a tenth of the
/// body's points of where it is, wrapping around). The draws are in a fixed order, so a seed
/// gives one sequence of moves.
fn random_move(
    rng: &mut ChaCha8Rng,
    boundary: &Boundary,
    grasp: &[usize],
    weakest: usize,
) -> (usize, usize) {
    let k = if rng.random_bool(0.5) {
        weakest.min(grasp.len() - 1)
    } else {
        rng.random_range(0..grasp.len())
    };
    let body = boundary.points()[grasp[k]].body;
    let range = boundary.body_range(body);
    let candidate = if rng.random_bool(0.5) {
        rng.random_range(range.clone())
    } else {
        let n = range.len() as i64;
        let reach = (n / 10).max(1);
        let step = rng.random_range(-reach..=reach);
        let local = (grasp[k] - range.start) as i64;
        range.start + (local + step).rem_euclid(n) as usize
    };
    (k, candidate)
}
