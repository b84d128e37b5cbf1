//! The state of one region search: scoring candidates, the starts, the random exploration (for
//! plans too large for a lattice) and the hill climbs (`docs/regions.md` §4).

use super::ahead::{Ahead, DEPTH};
use super::{RegionOutcome, RegionSearchSettings, SearchProgress};
use crate::basis::{choose_basis, BasisChoice, Perimeters, RegionScore};
use crate::closure::Wrenches;
use crate::closure::{
    hull_analysis, hull_analysis_bound_first, lesson, lesson_flat, small_hull_steering_or_bound,
    wrench_scale, ClosureVerdict, Farkas, FlatHull, HullAnalysis, HullMethod, Witnesses, LP_BAND,
};
use crate::math::Real;
use crate::surface::{ContactSurface, ContactWrenches};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;
use std::time::Instant;

/// How candidates are ranked: the regions' score, then `Q` (or its certified bound).
pub(super) type Key = (RegionScore, Real);

/// Whether `a` ranks above `b`.
pub(super) fn better(a: &Key, b: &Key) -> bool {
    a.0.better_than(&b.0) || (!b.0.better_than(&a.0) && a.1 > b.1 * (1.0 + 1e-12))
}

/// The share of climbing moves that move two contacts at once.
const PAIR_MOVES: f64 = 0.25;

/// Moves without an improvement after which a climb whose moves mostly repeat earlier grasps is
/// kicked (see `Search::climb`).
const PATIENCE: usize = 64;

/// Directions kept to refuse candidates below the floor without their hull ([`Witnesses`]).
const WITNESSES: usize = 48;

/// Work counted while scoring, reported as the search's evidence.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SearchCounts {
    /// Candidates a witness direction showed below the floor, without a hull.
    pub refused_without_hull: usize,
    /// Hulls built for the floor test.
    pub hulls: usize,
    /// Candidates whose regions were computed (the basis choice), those above the floor.
    pub scored: usize,
    /// Candidates refused because two of their contacts stand closer than the finger width.
    pub too_close: usize,
}

impl SearchCounts {
    fn add(&mut self, o: &SearchCounts) {
        self.refused_without_hull += o.refused_without_hull;
        self.hulls += o.hulls;
        self.scored += o.scored;
        self.too_close += o.too_close;
    }
}

/// The floor test of one grasp.
// Returned once a candidate and matched at once: the hull is moved, never copied, so boxing it
// would only add an allocation.
#[allow(clippy::large_enum_variant)]
pub(super) enum FloorTest {
    /// Shown below the floor (by a witness direction or the hull), or not FC.
    Below,
    /// The hull could not decide; refutes nothing.
    Undecided,
    /// FC with `Q` at the floor up to round-off (`Q ≥ floor·(1 − 1e-9)`): the hull (flat) and
    /// `Q`.
    Above(FlatHull, Real),
}

/// Scores candidate grasps against the floor: what a thread of the search needs.
pub(super) struct Scorer<'a, S: ?Sized, W> {
    pub(super) table: &'a W,
    pub(super) boundary: &'a S,
    pub(super) perimeters: &'a Perimeters,
    pub(super) settings: &'a RegionSearchSettings,
    witnesses: Witnesses,
    decider: Decider,
    pub(super) counts: SearchCounts,
}

/// The costly part of the floor test, past the witnesses: the candidate's rows, its hulls and
/// Farkas' simplex. What it finds depends on the rows alone, not on the witnesses, so a grasp
/// may be decided ahead of its turn, on another thread, and committed in the search's order
/// ([`Decided`]).
#[derive(Default)]
struct Decider {
    rows: Vec<Real>,
    farkas: Farkas,
}

impl Decider {
    /// The rows of `grasp`, kept for the test.
    fn fill<W: ContactWrenches>(&mut self, table: &W, grasp: &[usize]) -> Wrenches<'_> {
        table.grasp_primitives_into(grasp, &mut self.rows);
        Wrenches::new(&self.rows, table.dim())
    }

    /// The floor test of the rows last filled (in `dim` dimensions), once no witness refused
    /// them, handing `keep` the direction the witnesses are to keep when it refuses: the small
    /// hull refuses what is clearly below the floor (by more than round-off, so Qhull's hull
    /// would too), and Qhull's hull decides the rest.
    fn floor_test(
        &mut self,
        dim: usize,
        settings: &RegionSearchSettings,
        keep: &mut dyn FnMut(&[Real]),
    ) -> FloorTest {
        let floor = settings.floor;
        let w = Wrenches::new(&self.rows, dim);
        let small = match small_hull_steering_or_bound(w, &settings.closure) {
            Ok(small) => small,
            Err(bound) => {
                // Rows the small hull leaves to Qhull (in space, pyramid rows on a facet's
                // hyperplane: eight a contact on one plane) cost Qhull a hundred milliseconds
                // and more in 8-D; most of those below the floor have the origin outside their
                // hull, which the simplex shows for far less (BENCHMARKS.md, "The door handle's
                // floor tests"), and most of the others a facet the small hull made before it
                // stopped, by the witnesses' rule.
                if let Some(u) = self.farkas.refuting(w, floor) {
                    keep(u);
                    return FloorTest::Below;
                }
                if let Some(b) = bound.filter(|b| b.refutes(floor)) {
                    keep(&b.direction);
                    return FloorTest::Below;
                }
                // Not clearly outside (Farkas showed nothing): above the hull's dimension the
                // certified bound comes first and spares the verdict LP where it is positive.
                let hull = hull_analysis_bound_first(w, &settings.closure);
                return hull_floor_test(&hull, floor, wrench_scale(&self.rows), keep);
            }
        };
        let undecided = matches!(small.verdict, ClosureVerdict::Undecided { .. });
        let q_small = small.quality.filter(|_| small.verdict.is_force_closure());
        if !undecided && q_small.is_none_or(|q| q < floor * (1.0 - 1e-9)) {
            lesson_flat(&small, floor).map(keep);
            return FloorTest::Below;
        }
        // Clearly above the floor, the small hull's answer is Qhull's to round-off (the origin is
        // well inside, so the refusal's relaxed rule did not apply); within round-off of the
        // floor, as the start grasps whose `Q` is the floor are, Qhull's own bits decide.
        if let Some(q) = q_small.filter(|&q| !undecided && q > floor * (1.0 + 1e-9)) {
            return FloorTest::Above(small, q);
        }
        let hull = hull_analysis(w, &settings.closure);
        hull_floor_test(&hull, floor, wrench_scale(&self.rows), keep)
    }
}

/// The floor test decided by the hull analysis of a candidate's rows of largest coordinate
/// `scale` (the small hull's answer too close to the floor, or none): Qhull's hull, or the LP
/// path above the hull's dimension ([`floor_answer`]); a hull that refuses lends its closest
/// facet to `keep` as the next witness.
fn hull_floor_test(
    hull: &HullAnalysis,
    floor: Real,
    scale: Real,
    keep: &mut dyn FnMut(&[Real]),
) -> FloorTest {
    match floor_answer(hull, floor, scale) {
        Answer::Undecided => FloorTest::Undecided,
        Answer::Above(q) => FloorTest::Above(FlatHull::from_analysis(hull), q),
        Answer::Below => {
            lesson(hull, floor).map(keep);
            FloorTest::Below
        }
    }
}

/// A grasp decided ahead of its turn ([`Scorer::decide`]), past the witnesses: what its floor
/// test lends them, whether its regions were computed, and its key (`None` below the floor).
/// [`Scorer::key_with`] commits it in the search's order, so that the witnesses and the counts
/// are those of a search that decided it then.
pub(super) struct Decided {
    lesson: Option<Vec<Real>>,
    scored: bool,
    key: Option<Key>,
}

impl<'a, S: ContactSurface + ?Sized, W: ContactWrenches> Scorer<'a, S, W> {
    pub(super) fn new(
        table: &'a W,
        boundary: &'a S,
        perimeters: &'a Perimeters,
        settings: &'a RegionSearchSettings,
    ) -> Self {
        Scorer {
            table,
            boundary,
            perimeters,
            settings,
            witnesses: Witnesses::new(WITNESSES),
            decider: Decider::default(),
            counts: SearchCounts::default(),
        }
    }

    /// Whether the floor test refuses `grasp` before any hull (counted): its fingers do not fit
    /// side by side, or a witness direction shows `Q < floor`. Otherwise its rows are filled.
    fn refused(&mut self, grasp: &[usize]) -> bool {
        // Fingers that do not fit side by side are no grasp (conventions §9); no ICR set holds
        // both points either, so the lattice's bound may count such a grasp as refuted.
        if !self.boundary.fits(grasp) {
            self.counts.too_close += 1;
            return true;
        }
        let w = self.decider.fill(self.table, grasp);
        if self.witnesses.refute(w, self.settings.floor) {
            self.counts.refused_without_hull += 1;
            return true;
        }
        false
    }

    /// Whether `grasp` would get past [`Scorer::refused`] now, counting nothing and moving no
    /// witness: a grasp worth deciding ahead of its turn.
    pub(super) fn would_pass(&mut self, grasp: &[usize]) -> bool {
        self.boundary.fits(grasp)
            && !self
                .witnesses
                .would_refute(self.decider.fill(self.table, grasp), self.settings.floor)
    }

    /// The floor test: a witness direction that shows `Q < floor` refuses the grasp before its
    /// hull is built (the hull would refuse it too); a hull that refuses one lends its closest
    /// facet as the next witness.
    pub(super) fn floor_test(&mut self, grasp: &[usize]) -> FloorTest {
        if self.refused(grasp) {
            return FloorTest::Below;
        }
        self.counts.hulls += 1;
        let (decider, witnesses) = (&mut self.decider, &mut self.witnesses);
        decider.floor_test(self.table.dim(), self.settings, &mut |u| witnesses.push(u))
    }

    /// The regions of a grasp that passed the floor test, with `q_min` = the floor and the
    /// per-candidate basis settings; `None` when `Q` is below the floor or no basis reaches it.
    pub(super) fn regions(
        &mut self,
        grasp: &[usize],
        hull: &FlatHull,
        q: Real,
    ) -> Option<BasisChoice> {
        if q < self.settings.floor {
            return None;
        }
        self.counts.scored += 1;
        self.basis(grasp, hull)
    }

    /// [`Scorer::regions`] of a grasp at the floor, counting nothing.
    fn basis(&self, grasp: &[usize], hull: &FlatHull) -> Option<BasisChoice> {
        let settings = self.settings;
        choose_basis(
            self.table,
            self.boundary,
            self.perimeters,
            grasp,
            Some(hull),
            settings.rule,
            settings.floor,
            &settings.basis,
            &settings.closure,
        )
    }

    /// The score of a candidate with `q_min` = the floor, or `None` when it is not FC with
    /// `Q ≥ floor` (or no basis reaches the floor). The second entry is `Q` (or its certified
    /// bound), the last tie-break: a grasp farther inside closure has more room for the next
    /// moves.
    pub(super) fn evaluate(&mut self, grasp: &[usize]) -> Option<(BasisChoice, Real)> {
        match self.floor_test(grasp) {
            FloorTest::Above(hull, q) => self.regions(grasp, &hull, q).map(|c| (c, q)),
            _ => None,
        }
    }

    /// Decides `grasp` past the witnesses, touching neither them nor the counts: what
    /// [`Scorer::evaluate`] would find of a grasp that no witness refuses, for a grasp decided
    /// ahead of its turn. The caller has checked that its fingers fit.
    pub(super) fn decide(&mut self, grasp: &[usize]) -> Decided {
        self.decider.fill(self.table, grasp);
        let mut lesson = None;
        let test = self
            .decider
            .floor_test(self.table.dim(), self.settings, &mut |u| {
                lesson = Some(u.to_vec());
            });
        let (scored, key) = match test {
            FloorTest::Above(hull, q) if q >= self.settings.floor => {
                (true, self.basis(grasp, &hull).map(|c| (c.score, q)))
            }
            _ => (false, None),
        };
        Decided {
            lesson,
            scored,
            key,
        }
    }

    /// The key of [`Scorer::evaluate`] (`None` below the floor), with `ahead` the grasp's
    /// decision made earlier, if there is one: the witnesses are asked first, as they are now,
    /// and the counts and the witnesses end as if the grasp had been decided now.
    pub(super) fn key_with(&mut self, grasp: &[usize], ahead: Option<Decided>) -> Option<Key> {
        let Some(d) = ahead else {
            return self.evaluate(grasp).map(|(c, q)| (c.score, q));
        };
        if self.refused(grasp) {
            return None;
        }
        self.counts.hulls += 1;
        if let Some(u) = &d.lesson {
            self.witnesses.push(u);
        }
        self.counts.scored += usize::from(d.scored);
        d.key
    }
}

/// A grasp that reaches the floor, with its rank.
#[derive(Clone, Debug)]
pub(super) struct Entry {
    pub(super) grasp: Vec<usize>,
    pub(super) key: Key,
}

/// Whether the contacts of `g` are at distinct points.
fn distinct(g: &[usize]) -> bool {
    g.iter().enumerate().all(|(i, p)| !g[..i].contains(p))
}

/// Puts `e` into `pool` (best first; an equal key goes after those already there) unless the
/// same grasp is there, keeping at most `keep`.
pub(super) fn insert(pool: &mut Vec<Entry>, e: Entry, keep: usize) {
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

/// One [`super::search_regions`] call: the sequential scorer, the candidates counted so far
/// (starts, lattice grasps, random grasps and moves share the one budget) and the best so far.
pub(super) struct Search<'a, 'p, S: ?Sized, W> {
    pub(super) scorer: Scorer<'a, S, W>,
    pub(super) done: usize,
    pub(super) t0: Instant,
    pub(super) stopped_by_time: bool,
    /// Moves kept, over all climbs.
    pub(super) accepted: usize,
    /// Every grasp scored so far, with its key (`None`: below the floor). Scoring is a function
    /// of the grasp alone, so a grasp drawn again gets the same answer without the work.
    pub(super) seen: HashMap<Vec<usize>, Option<Key>>,
    /// The best key so far, and the candidate count when it was found.
    pub(super) best: Option<(Key, usize)>,
    /// Work done on other threads (the lattice phase).
    pub(super) side_counts: SearchCounts,
    /// Candidates added to the settings' count (the refinement, [`super::search_regions`]).
    pub(super) extra: usize,
    /// The other thread that decides candidates ahead of their turn, when there is one.
    ahead: Option<Ahead<Decided>>,
    /// Candidates scored by a decision made ahead of their turn.
    pub(super) decided_ahead: usize,
    progress: &'p mut dyn FnMut(SearchProgress),
}

impl<'a, 'p, S: ContactSurface + ?Sized, W: ContactWrenches> Search<'a, 'p, S, W> {
    pub(super) fn new(
        scorer: Scorer<'a, S, W>,
        ahead: Option<Ahead<Decided>>,
        progress: &'p mut dyn FnMut(SearchProgress),
    ) -> Self {
        Search {
            scorer,
            done: 0,
            t0: Instant::now(),
            stopped_by_time: false,
            accepted: 0,
            seen: HashMap::new(),
            best: None,
            side_counts: SearchCounts::default(),
            extra: 0,
            ahead,
            decided_ahead: 0,
            progress,
        }
    }

    fn settings(&self) -> &'a RegionSearchSettings {
        self.scorer.settings
    }

    /// All work counted, on every thread.
    pub(super) fn counts(&self) -> SearchCounts {
        let mut c = self.scorer.counts;
        c.add(&self.side_counts);
        c
    }

    pub(super) fn add_counts(&mut self, c: &SearchCounts) {
        self.side_counts.add(c);
    }

    /// Whether the time budget has run out (and records it).
    pub(super) fn out_of_time(&mut self) -> bool {
        let over = self
            .settings()
            .time_budget
            .is_some_and(|b| self.t0.elapsed() >= b);
        self.stopped_by_time |= over;
        over
    }

    /// The candidates this search may count: the settings' count, and what the refinement added.
    pub(super) fn total(&self) -> usize {
        self.settings().candidates + self.extra
    }

    /// Counts a candidate if the count and the time budget allow one more.
    fn next(&mut self) -> bool {
        if self.done >= self.total() || self.out_of_time() {
            return false;
        }
        self.done += 1;
        true
    }

    /// Reports the candidates counted so far.
    pub(super) fn report(&mut self) {
        let p = SearchProgress {
            done: self.done,
            total: self.total(),
            best_weakest: self.best.map(|(k, _)| k.0.weakest),
        };
        (self.progress)(p);
    }

    /// Remembers `key` as the best so far if it is.
    pub(super) fn offer(&mut self, key: &Key) {
        if self.best.is_none_or(|(b, _)| better(key, &b)) {
            self.best = Some((*key, self.done));
        }
    }

    /// The key of `grasp`, or `None` below the floor (remembered).
    pub(super) fn key(&mut self, grasp: &[usize]) -> Option<Key> {
        if let Some(k) = self.seen.get(grasp) {
            return *k;
        }
        let Search { ahead, scorer, .. } = self;
        let decided = ahead
            .as_ref()
            .and_then(|a| a.take(grasp, &mut |g| scorer.decide(g)));
        self.decided_ahead += usize::from(decided.is_some());
        let k = self.scorer.key_with(grasp, decided);
        self.seen.insert(grasp.to_vec(), k);
        if let Some(k) = &k {
            self.offer(k);
        }
        k
    }

    /// Has `next`, the grasps the search expects to score after `current` (earliest first), decided
    /// ahead of their turn: by the other thread, and by this one while it waits for the other.
    /// Only grasps not scored before and that no witness refuses now are worth it. The search's
    /// course, its counts and its witnesses are those of a search without it
    /// ([`Scorer::key_with`]); it only saves time, where a candidate costs far more than
    /// handing it over ([`super::AHEAD_MIN_DIM`]).
    fn look_ahead(&mut self, current: &[usize], next: Vec<Vec<usize>>) {
        let Some(ahead) = self.ahead.as_ref() else {
            return;
        };
        let mut worth = Vec::with_capacity(next.len());
        for g in next {
            if g != current
                && !worth.contains(&g)
                && !self.seen.contains_key(&g)
                && self.scorer.would_pass(&g)
            {
                worth.push(g);
            }
        }
        ahead.plan(current, worth);
    }

    /// The start grasps that reach the floor, best first, each start counted as a candidate.
    pub(super) fn starts(&mut self, starts: &[Vec<usize>], keep: usize) -> Vec<Entry> {
        let mut pool = vec![];
        for g in starts {
            // Starts are not cut short by the time budget: the search needs an incumbent.
            if self.done >= self.total() {
                break;
            }
            self.done += 1;
            if let Some(key) = self.key(g) {
                insert(
                    &mut pool,
                    Entry {
                        grasp: g.clone(),
                        key,
                    },
                    keep,
                );
            }
            self.report();
        }
        pool
    }

    /// Random grasps of the contact plan `bodies` (each contact on a random reachable point of
    /// its body, all points distinct), each a candidate, `probes.0` of them and more up to
    /// `probes.1` while the best weakest region has share 0; those that reach the floor join
    /// `pool`, which keeps the best `keep`. The fallback of plans too large for a lattice.
    pub(super) fn explore(
        &mut self,
        pool: &mut Vec<Entry>,
        bodies: &[usize],
        probes: (usize, usize),
        keep: usize,
    ) {
        let boundary = self.scorer.boundary;
        // A stream of its own, so that the climbs' draws do not depend on how many were made here.
        let mut rng = ChaCha8Rng::seed_from_u64(self.settings().seed ^ 0x9c6e_3f1b_a2d4_8e57);
        let (end, longest) = (self.done + probes.0, self.done + probes.1);
        // While the best grasp's weakest region is a single point (share 0), the first criterion
        // gives a climb nothing to follow (coarse boundaries), so exploring goes on.
        let flat = |pool: &Vec<Entry>| pool.first().is_none_or(|e| e.key.0.weakest <= 0.0);
        while (self.done < end || (self.done < longest && flat(pool))) && self.next() {
            let g = random_grasp(&mut rng, boundary, bodies);
            if drawable(boundary, &g) {
                if self.ahead.is_some() && !self.seen.contains_key(&g) {
                    // The next draws, from a copy of the stream.
                    let mut r = rng.clone();
                    let next = (0..DEPTH.min(longest.saturating_sub(self.done)))
                        .map(|_| random_grasp(&mut r, boundary, bodies))
                        .filter(|n| drawable(boundary, n))
                        .collect();
                    self.look_ahead(&g, next);
                }
                if let Some(key) = self.key(&g) {
                    insert(pool, Entry { grasp: g, key }, keep);
                }
            }
            self.report();
        }
    }

    /// Climbs from the entries of `pool` by successive halving: with `k` the number of binary
    /// digits of the pool's size, every entry climbs for an equal share of `1/k` of the
    /// candidates left, the better half of the climbed grasps (rounded up) for an equal share of
    /// the next `1/k`, and so on until one climbs on with the rest. Committing to
    /// one climb only after several rounds keeps a seed's early luck from deciding the basin.
    /// Returns the best.
    pub(super) fn climb_pool(&mut self, mut pool: Vec<Entry>) -> Entry {
        let total = self.total();
        let mut rng = ChaCha8Rng::seed_from_u64(self.settings().seed ^ 0x2545_f491_4f6c_dd1d);
        let left = total.saturating_sub(self.done);
        let rounds = (usize::BITS - pool.len().max(1).leading_zeros()) as usize;
        while pool.len() > 1 {
            let each = left / rounds / pool.len();
            let mut climbed: Vec<Entry> = vec![];
            for e in pool {
                let end = self.done + each;
                let e = self.climb(e, end, &mut rng);
                insert(&mut climbed, e, usize::MAX);
            }
            climbed.truncate(climbed.len().div_ceil(2));
            pool = climbed;
        }
        let best = pool.swap_remove(0);
        self.climb(best, total, &mut rng)
    }

    /// The seeded hill climb from `e` until `end` candidates are counted (or the time budget
    /// runs out); returns the best grasp it met. A climb whose neighbourhood is spent (of the
    /// last [`PATIENCE`] moves none improved, and most drew grasps scored before, as on coarse
    /// boundaries) is kicked: it goes on from the best grasp with two contacts moved at random,
    /// so that the count is not spent on grasps it has already seen.
    fn climb(&mut self, mut e: Entry, end: usize, rng: &mut ChaCha8Rng) -> Entry {
        let boundary = self.scorer.boundary;
        let mut best = e.clone();
        let (mut stale, mut repeats) = (0usize, 0usize);
        while self.done < end && self.next() {
            let (g, kick) = propose(rng, boundary, (&e, &best), (stale, repeats));
            let mut kept = false;
            if movable(boundary, &g, if kick { &best } else { &e }) {
                let repeat = self.seen.contains_key(&g);
                if !repeat && self.ahead.is_some() {
                    let steps = end.min(self.total()).saturating_sub(self.done);
                    let next = self.next_moves(rng, (&e, &best), (stale, repeats), steps);
                    self.look_ahead(&g, next);
                }
                repeats += usize::from(repeat);
                if let Some(next) = self.key(&g).filter(|n| kick || better(n, &e.key)) {
                    e = Entry {
                        grasp: g,
                        key: next,
                    };
                    kept = true;
                }
            }
            if kept {
                self.accepted += 1;
                (stale, repeats) = (0, 0);
                if better(&e.key, &best.key) {
                    best = e.clone();
                }
            } else {
                stale += 1;
            }
            self.report();
        }
        best
    }

    /// The moves a climb in state `(e, best)`, `(stale, repeats)` draws after its current move
    /// (one not scored before) if none of them is kept, at most `steps` and [`DEPTH`] of them:
    /// the same draws from the same state, on a copy of the stream. A move to a grasp scored
    /// before counts as a repeat, and one that would be kept ends the list.
    fn next_moves(
        &self,
        rng: &ChaCha8Rng,
        (e, best): (&Entry, &Entry),
        (stale, mut repeats): (usize, usize),
        steps: usize,
    ) -> Vec<Vec<usize>> {
        let boundary = self.scorer.boundary;
        let mut r = rng.clone();
        let mut next: Vec<Vec<usize>> = Vec::with_capacity(DEPTH);
        for j in 1..=DEPTH.min(steps) {
            let (g, kick) = propose(&mut r, boundary, (e, best), (stale + j, repeats));
            if !movable(boundary, &g, if kick { best } else { e }) {
                continue;
            }
            match self.seen.get(&g) {
                Some(k) if k.is_some_and(|k| kick || better(&k, &e.key)) => break,
                Some(_) => repeats += 1,
                None if next.contains(&g) => repeats += 1,
                None => next.push(g),
            }
        }
        next
    }

    /// The final grasp's regions, thoroughly: the better of the thorough and the quick basis
    /// choice (the quick one is what the search scored). `None` when neither reaches the floor.
    pub(super) fn final_outcome(&mut self, grasp: &[usize]) -> Option<RegionOutcome> {
        let (table, settings) = (self.scorer.table, self.settings());
        let thorough = super::region_outcome(
            table,
            self.scorer.boundary,
            grasp,
            settings.floor,
            settings.rule,
            &settings.final_basis,
            &settings.closure,
        );
        let quick = self.scorer.evaluate(grasp).map(|(c, _)| RegionOutcome {
            hull: hull_analysis(
                Wrenches::new(&table.grasp_primitives(grasp), table.dim()),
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

/// What a hull analysis of a candidate says against the floor.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Answer {
    Below,
    Undecided,
    Above(Real),
}

/// The floor test's reading of `hull` (rows of largest coordinate `scale`): above when `Q` is at
/// the floor up to round-off, below when the analysis proves `Q` under it. Qhull's hull proves it
/// by its closest facet. Above the hull's dimension ([`HullMethod::LpBound`]) only the verdict
/// LP's "not FC" does, and only where the floor is above the LP's band around 0 (`LP_BAND`); a
/// certified lower bound below the floor proves nothing of `Q`, so that grasp is undecided: not
/// scored, and not refuted in the lattice's box table (docs/regions.md §4.3).
fn floor_answer(hull: &HullAnalysis, floor: Real, scale: Real) -> Answer {
    if matches!(hull.verdict, ClosureVerdict::Undecided { .. }) {
        return Answer::Undecided;
    }
    let lp = hull.method == HullMethod::LpBound;
    match hull.quality.filter(|_| hull.verdict.is_force_closure()) {
        Some(q) if q >= floor * (1.0 - 1e-9) => Answer::Above(q),
        Some(_) if lp => Answer::Undecided,
        None if lp && floor <= LP_BAND * scale => Answer::Undecided,
        _ => Answer::Below,
    }
}

/// A random grasp of the plan `bodies`: each contact on a random reachable point of its body,
/// all points distinct where a few draws allow (the caller checks).
fn random_grasp<S: ContactSurface + ?Sized>(
    rng: &mut ChaCha8Rng,
    boundary: &S,
    bodies: &[usize],
) -> Vec<usize> {
    let mut g: Vec<usize> = Vec::with_capacity(bodies.len());
    for &b in bodies {
        let range = boundary.body_range(b);
        let mut p = rng.random_range(range.clone());
        // A point taken already (or out of reach) is drawn again, a few times at most: a body
        // with fewer points than contacts gives a repeated point, and that grasp is skipped.
        for _ in 0..8 {
            if !g.contains(&p) && boundary.reachable(p) {
                break;
            }
            p = rng.random_range(range.clone());
        }
        g.push(p);
    }
    g
}

/// A climb's next grasp, moved from `e`, or from `best` when the climb is kicked (of the last
/// `stale` moves, none improved and `repeats` drew grasps scored before: see `Search::climb`),
/// and whether it is a kick. The draws depend on the climb's state alone, so the next move can
/// be drawn ahead from a copy of the stream.
fn propose<S: ContactSurface + ?Sized>(
    rng: &mut ChaCha8Rng,
    boundary: &S,
    (e, best): (&Entry, &Entry),
    (stale, repeats): (usize, usize),
) -> (Vec<usize>, bool) {
    let kick = stale >= PATIENCE && repeats * 2 >= stale;
    let from = if kick { best } else { e };
    let mut g = from.grasp.clone();
    let (k, candidate) = random_move(rng, boundary, &g, from.key.0.weakest_contact);
    g[k] = candidate;
    // A quarter of the moves (and every kick) take a second contact along: a basin that needs
    // two contacts moved at once is out of reach of single moves.
    if kick || rng.random_bool(PAIR_MOVES) {
        let (k2, c2) = random_move(rng, boundary, &from.grasp, k);
        if k2 != k {
            g[k2] = c2;
        }
    }
    (g, kick)
}

/// Whether a drawn grasp is one to score: distinct reachable points.
fn drawable<S: ContactSurface + ?Sized>(boundary: &S, g: &[usize]) -> bool {
    distinct(g) && g.iter().all(|&p| boundary.reachable(p))
}

/// Whether a move from `from` to `g` is one to score: a [`drawable`] grasp other than `from`.
fn movable<S: ContactSurface + ?Sized>(boundary: &S, g: &[usize], from: &Entry) -> bool {
    g != from.grasp && drawable(boundary, g)
}

/// One move of the search: a contact (the weakest region's, `weakest`, half of the time, else a
/// random one) and the point of its body it moves to (a random one, or one within a tenth of the
/// body's points of where it is, wrapping around). The draws are in a fixed order, so a seed
/// gives one sequence of moves.
fn random_move<S: ContactSurface + ?Sized>(
    rng: &mut ChaCha8Rng,
    boundary: &S,
    grasp: &[usize],
    weakest: usize,
) -> (usize, usize) {
    let k = if rng.random_bool(0.5) {
        weakest.min(grasp.len() - 1)
    } else {
        rng.random_range(0..grasp.len())
    };
    let body = boundary.body(grasp[k]);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closure::NotClosure;

    fn analysis(
        method: HullMethod,
        verdict: ClosureVerdict,
        quality: Option<Real>,
    ) -> HullAnalysis {
        HullAnalysis {
            verdict,
            rank: 3,
            quality,
            facets: vec![],
            closest: None,
            is_vertex: vec![],
            method,
            joggle: 0.0,
        }
    }

    /// Qhull's hull refutes by its `Q`; the LP path refutes only by its verdict, and only where
    /// the floor clears the LP's band: a certified bound below the floor leaves the grasp
    /// undecided, never refuted (the box bound counts only proofs).
    #[test]
    fn only_proofs_refute_above_the_hulls_dimension() {
        let fc = || ClosureVerdict::ForceClosure;
        let not = || ClosureVerdict::NotForceClosure(NotClosure::OriginNotInterior);
        let (floor, scale) = (0.01, 1.0);
        for method in [HullMethod::Qhull, HullMethod::LpBound] {
            let above = analysis(method, fc(), Some(0.02));
            assert_eq!(floor_answer(&above, floor, scale), Answer::Above(0.02));
        }
        let low = Some(0.005);
        let qhull_low = analysis(HullMethod::Qhull, fc(), low);
        assert_eq!(floor_answer(&qhull_low, floor, scale), Answer::Below);
        let bound_low = analysis(HullMethod::LpBound, fc(), low);
        assert_eq!(floor_answer(&bound_low, floor, scale), Answer::Undecided);
        let lp_not = analysis(HullMethod::LpBound, not(), None);
        assert_eq!(floor_answer(&lp_not, floor, scale), Answer::Below);
        assert_eq!(floor_answer(&lp_not, 1e-7, scale), Answer::Undecided);
        let qhull_not = analysis(HullMethod::Qhull, not(), Some(-0.1));
        assert_eq!(floor_answer(&qhull_not, 1e-7, scale), Answer::Below);
    }
}
