//! The lattice phase of the region search (`docs/regions.md` §4.2–§4.4): every lattice grasp
//! tested against the floor on all threads, the box bound from the refuted ones, and a branch and
//! bound that scores the lattice grasps at full resolution, best potential first, until no
//! unscored grasp can beat the best (then the best is the lattice optimum).

use super::lattice::{BodyLattice, BoxTable, Enumeration};
use super::search::{insert, Entry, FloorTest, Scorer, Search, SearchCounts};
use crate::basis::RegionScore;
use crate::math::Real;
use crate::surface::{ContactSurface, ContactWrenches};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Grasps per unit of parallel work. Each chunk gets a scorer of its own (fresh witness
/// directions), so what is counted does not depend on how many threads share the chunks.
const CHUNK: usize = 1024;

/// What the lattice phase found: the evidence the search reports.
#[derive(Clone, Debug, PartialEq)]
pub struct LatticeEvidence {
    /// Per body of the plan: the body, its lattice points and the gap `g_b` between them (in
    /// boundary points).
    pub bodies: Vec<LatticeBody>,
    /// Grasps of the contact plan on the lattice.
    pub grasps: usize,
    /// Of them, tested against the floor (all, unless the time budget stopped the phase).
    pub tested: usize,
    /// Of them, shown below the floor.
    pub refuted: usize,
    /// Lattice grasps whose regions were computed at full resolution.
    pub scored: usize,
    /// Whether the branch and bound proved `optimum` the best weakest region of every lattice
    /// grasp (under this region rule and basis choice).
    pub exhaustive: bool,
    /// The best lattice grasp's score, at full resolution.
    pub optimum: Option<RegionScore>,
    /// The box bound: no ICR set of this contact plan at this floor, under any sound rule, has a
    /// weakest region of a larger share (`docs/regions.md` §4.3).
    pub bound: Real,
    /// Wall time of the phase.
    pub elapsed: std::time::Duration,
}

/// One body's lattice, for the report.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LatticeBody {
    /// The body.
    pub body: usize,
    /// Its lattice points.
    pub points: usize,
    /// Boundary points from one lattice point to the next (at most).
    pub gap: usize,
}

/// Runs `f` over fixed chunks of `items` on `threads` threads; the results in item order and the
/// work counted.
fn parallel<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: &(dyn Fn(&[T], &mut SearchCounts) -> Vec<R> + Sync),
) -> (Vec<R>, SearchCounts) {
    let chunks: Vec<&[T]> = items.chunks(CHUNK).collect();
    let next = AtomicUsize::new(0);
    let done: Mutex<Vec<(usize, Vec<R>, SearchCounts)>> = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..threads.clamp(1, chunks.len().max(1)) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(chunk) = chunks.get(i) else { break };
                let mut counts = SearchCounts::default();
                let r = f(chunk, &mut counts);
                done.lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner)
                    .push((i, r, counts));
            });
        }
    });
    let mut done = done
        .into_inner()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    done.sort_by_key(|d| d.0);
    let mut total = SearchCounts::default();
    let mut out = Vec::with_capacity(items.len());
    for (_, r, c) in done {
        total.refused_without_hull += c.refused_without_hull;
        total.hulls += c.hulls;
        total.scored += c.scored;
        out.extend(r);
    }
    (out, total)
}

/// The floor test's answer, kept per lattice grasp.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Tested {
    Untested,
    Below,
    Undecided,
    Above,
}

/// Lattice grasps per wave: between waves the search reports progress and checks its time.
fn wave(threads: usize) -> usize {
    CHUNK * threads.max(1) * 8
}

/// The lattice phase: tests every lattice grasp of `bodies` (counted as candidates), bounds the
/// weakest region, scores lattice grasps best potential first within `score_budget`, and puts
/// the best `keep` into `pool`.
pub(super) fn lattice_phase<S: ContactSurface + ?Sized, W: ContactWrenches>(
    search: &mut Search<'_, '_, S, W>,
    lattices: &[BodyLattice],
    bodies: &[usize],
    pool: &mut Vec<Entry>,
    keep: usize,
    score_budget: usize,
) -> LatticeEvidence {
    let t0 = std::time::Instant::now();
    let settings = search.scorer.settings;
    let threads = settings.threads();
    let positions = Enumeration::new(lattices, bodies).all();
    let grasps: Vec<Vec<usize>> = positions
        .iter()
        .map(|pos| {
            pos.iter()
                .zip(bodies)
                .map(|(&p, &b)| lattices[b].points[p])
                .collect()
        })
        .collect();
    let tested = test_all(search, &grasps, threads);
    let mut table = BoxTable::new(lattices, bodies);
    for (pos, t) in positions.iter().zip(&tested) {
        if *t == Tested::Below {
            table.refute(pos);
        }
    }
    for (g, t) in grasps.iter().zip(&tested) {
        if *t == Tested::Below {
            search.seen.insert(g.clone(), None);
        }
    }
    let bound = table.bound();
    let (scored, exhaustive, optimum) = branch_and_bound(
        search,
        &table,
        &positions,
        &grasps,
        &tested,
        bound,
        (pool, keep),
        score_budget,
    );
    let mut plan_bodies: Vec<usize> = bodies.to_vec();
    plan_bodies.dedup();
    LatticeEvidence {
        bodies: plan_bodies
            .iter()
            .map(|&b| LatticeBody {
                body: b,
                points: lattices[b].len(),
                gap: lattices[b].gap,
            })
            .collect(),
        grasps: grasps.len(),
        tested: tested.iter().filter(|t| **t != Tested::Untested).count(),
        refuted: tested.iter().filter(|t| **t == Tested::Below).count(),
        scored,
        exhaustive,
        optimum,
        bound,
        elapsed: t0.elapsed(),
    }
}

/// The floor test of every grasp, wave by wave on all threads; each tested grasp is a candidate.
fn test_all<S: ContactSurface + ?Sized, W: ContactWrenches>(
    search: &mut Search<'_, '_, S, W>,
    grasps: &[Vec<usize>],
    threads: usize,
) -> Vec<Tested> {
    let s = &search.scorer;
    let (table, boundary, perimeters, settings) = (s.table, s.boundary, s.perimeters, s.settings);
    let mut tested = vec![Tested::Untested; grasps.len()];
    let mut at = 0;
    while at < grasps.len() {
        if search.out_of_time() {
            break;
        }
        let end = (at + wave(threads)).min(grasps.len());
        let (r, counts) = parallel(&grasps[at..end], threads, &|chunk, counts| {
            let mut scorer = Scorer::new(table, boundary, perimeters, settings);
            let r = chunk
                .iter()
                .map(|g| match scorer.floor_test(g) {
                    FloorTest::Below => Tested::Below,
                    FloorTest::Undecided => Tested::Undecided,
                    FloorTest::Above(..) => Tested::Above,
                })
                .collect();
            *counts = scorer.counts;
            r
        });
        tested[at..end].copy_from_slice(&r);
        search.add_counts(&counts);
        search.done += end - at;
        at = end;
        search.report();
    }
    tested
}

/// Scores the lattice grasps above the floor whose potential exceeds the level, level by level
/// from the top, until the best scored reaches the level (then no unscored grasp can beat it) or
/// the budget is spent. Returns the grasps scored, whether the best is proven the lattice
/// optimum, and the best score.
#[allow(clippy::too_many_arguments)]
fn branch_and_bound<S: ContactSurface + ?Sized, W: ContactWrenches>(
    search: &mut Search<'_, '_, S, W>,
    table: &BoxTable<'_>,
    positions: &[Vec<usize>],
    grasps: &[Vec<usize>],
    tested: &[Tested],
    bound: Real,
    (pool, keep): (&mut Vec<Entry>, usize),
    budget: usize,
) -> (usize, bool, Option<RegionScore>) {
    let s = &search.scorer;
    let (wt, boundary, perimeters, settings) = (s.table, s.boundary, s.perimeters, s.settings);
    let threads = settings.threads();
    let levels: Vec<Real> = table.levels().into_iter().filter(|&t| t < bound).collect();
    let mut done = vec![false; grasps.len()];
    let mut scored = 0;
    let mut best: Option<Entry> = None;
    // A phase stopped by the time budget left grasps untested: nothing is proven then.
    let complete = tested.iter().all(|t| *t != Tested::Untested);
    for &level in levels.iter().rev() {
        let above = table.above(level);
        let mut members: Vec<usize> = (0..grasps.len())
            .filter(|&i| !done[i] && tested[i] == Tested::Above)
            .filter(|&i| above[table.index(&positions[i])])
            .collect();
        let cut = members.len() > budget - scored;
        members.truncate(budget - scored);
        for &i in &members {
            done[i] = true;
        }
        let chosen: Vec<&Vec<usize>> = members.iter().map(|&i| &grasps[i]).collect();
        let (keys, counts) = parallel(&chosen, threads, &|chunk, counts| {
            let mut scorer = Scorer::new(wt, boundary, perimeters, settings);
            let r = chunk
                .iter()
                .map(|g| scorer.evaluate(g).map(|(c, q)| (c.score, q)))
                .collect();
            *counts = scorer.counts;
            r
        });
        search.add_counts(&counts);
        scored += members.len();
        for (g, key) in chosen.into_iter().zip(keys) {
            search.seen.insert(g.clone(), key);
            let Some(key) = key else { continue };
            search.offer(&key);
            let e = Entry {
                grasp: g.clone(),
                key,
            };
            if best
                .as_ref()
                .is_none_or(|b| super::search::better(&e.key, &b.key))
            {
                best = Some(e.clone());
            }
            insert(pool, e, keep);
        }
        search.report();
        let reached = best
            .as_ref()
            .is_some_and(|b| b.key.0.weakest >= level * (1.0 - 1e-12));
        if cut || search.out_of_time() {
            return (scored, false, best.map(|b| b.key.0));
        }
        if reached {
            return (scored, complete, best.map(|b| b.key.0));
        }
    }
    // Every grasp with a potential above 0 was scored: the rest have single-point regions.
    (scored, complete, best.map(|b| b.key.0))
}
