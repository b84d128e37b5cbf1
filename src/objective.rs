//! `--objective regions`: choosing the grasp for its regions (beyond the paper; issue 12,
//! `docs/regions.md` §4).
//!
//! An anytime, seeded local search over FC grasps with `Q ≥` the floor, maximizing the weakest
//! region as a share of its body's boundary, ties broken by the total ([`RegionScore`]). Every
//! candidate grasp is scored with `q_min` = the floor: its hull (or the hull-free bound on long
//! chains), the `Q ≥ floor` check, then [`choose_basis`] with [`BasisSettings::quick`]. The bound
//! is a **count of candidates**, so one seed gives one result on every machine; a wall-time
//! budget may stop it earlier (then the result depends on the machine, and the outcome says so).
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
use crate::closure::{hull_analysis, ClosureSettings, HullAnalysis};
use crate::math::Real;
use crate::regions::{ContactRegion, RegionBasis, RegionRule};
use crate::wrench::WrenchTable;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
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

/// The score of a candidate grasp with `q_min` = the floor, or `None` when it is not FC with
/// `Q ≥ floor` (or no basis reaches the floor). The third entry is `Q` (or its certified bound),
/// the last tie-break: a grasp farther inside closure has more room for the next moves.
fn evaluate(
    table: &WrenchTable,
    boundary: &Boundary,
    perimeters: &Perimeters,
    grasp: &[usize],
    settings: &RegionSearchSettings,
    basis: &BasisSettings,
) -> Option<(BasisChoice, Real)> {
    let hull = hull_analysis(
        &table.grasp_primitives(grasp),
        table.dim(),
        &settings.closure,
    );
    let q = hull.quality.filter(|_| hull.verdict.is_force_closure())?;
    if q < settings.floor {
        return None;
    }
    let c = choose_basis(
        table,
        boundary,
        perimeters,
        grasp,
        Some(&hull),
        settings.rule,
        settings.floor,
        basis,
        &settings.closure,
    )?;
    Some((c, q))
}

/// How candidates are ranked: the regions' score, then `Q` (or its certified bound).
type Key = (RegionScore, Real);

fn better(a: &Key, b: &Key) -> bool {
    a.0.better_than(&b.0) || (!b.0.better_than(&a.0) && a.1 > b.1 * (1.0 + 1e-12))
}

/// Searches FC grasps with `Q ≥ floor` for the largest weakest region (module docs).
///
/// `starts` are grasps to begin from (Algorithm 1's, the Q-improved one): the best of them that
/// reaches the floor is the first incumbent. Each step moves one contact (the weakest region's
/// contact half of the time, else a random one) to a point of its own body: a random one, or one
/// within a tenth of the body's points of where it is; the move is kept when the score improves
/// (weakest share, then total, then `Q`). `progress(done, total)` is called after every candidate.
/// The final grasp's regions are recomputed with the thorough basis settings and kept if better.
/// `None` when no start grasp is FC with `Q ≥ floor`.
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
    };
    let (grasp, key) = search.best_start(starts, progress)?;
    let start_score = key.0;
    let climb = search.climb(grasp, key, t0, progress);
    let outcome = search.final_outcome(&climb.grasp)?;
    Some(RegionSearchOutcome {
        grasp: climb.grasp,
        outcome,
        start_score,
        candidates: search.done,
        accepted: climb.accepted,
        stopped_by_time: climb.stopped_by_time,
        elapsed: t0.elapsed(),
    })
}

/// One [`search_regions`] call: what scoring a candidate needs, and the candidates counted so
/// far (starts and moves share the one budget).
struct Search<'a> {
    table: &'a WrenchTable,
    boundary: &'a Boundary,
    perimeters: Perimeters,
    settings: &'a RegionSearchSettings,
    done: usize,
}

/// Where the hill climb ended.
struct Climb {
    grasp: Vec<usize>,
    accepted: usize,
    stopped_by_time: bool,
}

impl Search<'_> {
    /// [`evaluate`] with the per-candidate basis settings.
    fn evaluate(&self, grasp: &[usize]) -> Option<(BasisChoice, Real)> {
        evaluate(
            self.table,
            self.boundary,
            &self.perimeters,
            grasp,
            self.settings,
            &self.settings.basis,
        )
    }

    /// The best start grasp that reaches the floor, each start counted as a candidate.
    fn best_start(
        &mut self,
        starts: &[Vec<usize>],
        progress: &mut dyn FnMut(usize, usize),
    ) -> Option<(Vec<usize>, Key)> {
        let total = self.settings.candidates;
        let mut best: Option<(Vec<usize>, Key)> = None;
        for g in starts {
            if self.done >= total {
                break;
            }
            self.done += 1;
            progress(self.done, total);
            if let Some((c, q)) = self.evaluate(g) {
                let key = (c.score, q);
                if best.as_ref().is_none_or(|(_, b)| better(&key, b)) {
                    best = Some((g.clone(), key));
                }
            }
        }
        best
    }

    /// The seeded hill climb from `grasp` (scored `key`) until the candidate count, or the time
    /// budget counted from `t0`, runs out.
    fn climb(
        &mut self,
        mut grasp: Vec<usize>,
        mut key: Key,
        t0: Instant,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Climb {
        let total = self.settings.candidates;
        let mut rng = ChaCha8Rng::seed_from_u64(self.settings.seed ^ 0x2545_f491_4f6c_dd1d);
        let mut accepted = 0;
        let mut stopped_by_time = false;
        while self.done < total {
            if self.settings.time_budget.is_some_and(|b| t0.elapsed() >= b) {
                stopped_by_time = true;
                break;
            }
            self.done += 1;
            let (k, candidate) =
                random_move(&mut rng, self.boundary, &grasp, key.0.weakest_contact);
            if grasp.contains(&candidate) {
                progress(self.done, total);
                continue;
            }
            let mut g = grasp.clone();
            g[k] = candidate;
            if let Some((c, q)) = self.evaluate(&g) {
                let next = (c.score, q);
                if better(&next, &key) {
                    grasp = g;
                    key = next;
                    accepted += 1;
                }
            }
            progress(self.done, total);
        }
        Climb {
            grasp,
            accepted,
            stopped_by_time,
        }
    }

    /// The final grasp's regions, thoroughly: the better of the thorough and the quick basis
    /// choice (the quick one is what the search scored). `None` when neither reaches the floor.
    fn final_outcome(&self, grasp: &[usize]) -> Option<RegionOutcome> {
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
