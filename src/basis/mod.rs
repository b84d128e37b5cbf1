//! Choosing the sub-polytope `P = conv(S)` whose facets define the regions
//! (`docs/regions.md` §2–3), beyond the paper.
//!
//! [`subpolytope_regions`] is sound for any subset `S` of the grasp's primitive
//! wrenches with `Q(conv(S)) ≥ q_min`; which `S` gives the largest weakest region is an
//! optimization of its own. `choose_basis` tries, and keeps the best by [`RegionScore`]:
//!
//! 1. the whole grasp (`S` = every row, the paper's Algorithm 2), when its hull has at most
//!    [`BasisSettings::whole_hull_facets`] facets ([`crate::closure::hull_analysis_within`]);
//! 2. a basis **grown** from a simplex of `d + 1` rows ([`grow_basis`]): while the closest facet
//!    of `conv(S)` is nearer than `q_min`, add the row farthest beyond it. It ends with
//!    `Q(conv(S)) ≥ q_min` after a few dozen points at most, with few facets in any dimension, so
//!    it is what long chains use. Then a few more rows are added beyond the closest facet at the
//!    weakest contact's vertices, which gives those vertices slack;
//! 3. **freeing** contacts: for the weakest contact, `S` without its rows (its region is then its
//!    whole body), from the best basis so far and grown afresh without them.
//!
//! Every hull is counted, and [`BasisSettings::max_facets`] bounds the facets of any hull built,
//! so the cost is bounded on long chains.

mod hull;

pub use hull::{basis_hull, subpolytope_regions, BasisError, RegionBasis};
pub(crate) use hull::{
    basis_hull_by, qhull_flat, subpolytope_regions_of, BasisHulls, FlatBasis, HullFn,
};

use crate::closure::Wrenches;
use crate::closure::{
    hull_analysis, hull_analysis_within, hull_free_analysis, small_hull_flat, ClosureSettings,
    FlatHull, HullAnalysis, HullMethod,
};
use crate::math::Real;
use crate::regions::{share, with_marks, ContactRegion, EarlyStop, RegionRule};
use crate::surface::{ContactSurface, ContactWrenches};

/// How large a grasp's regions are, as the objective of `--objective regions` ranks them: the
/// weakest region measured as the fraction of its body's boundary (of its surface, in space),
/// ties broken by the total.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RegionScore {
    /// The smallest share of a body's boundary covered by one region.
    pub weakest: Real,
    /// The sum of the shares over all regions.
    pub total: Real,
    /// The contact of the weakest region.
    pub weakest_contact: usize,
    /// The number of boundary points of the weakest region.
    pub weakest_points: usize,
}

impl RegionScore {
    /// The score of no regions at all: below every real one.
    pub fn none() -> RegionScore {
        RegionScore {
            weakest: Real::NEG_INFINITY,
            total: Real::NEG_INFINITY,
            weakest_contact: 0,
            weakest_points: 0,
        }
    }
    /// Lexicographic: the weakest share first, then the total (relative ties within `1e-12`).
    pub fn better_than(&self, other: &RegionScore) -> bool {
        if !tie(self.weakest, other.weakest) {
            return self.weakest > other.weakest;
        }
        if !tie(self.total, other.total) {
            return self.total > other.total;
        }
        false
    }
}

/// Whether two shares (or totals) tie for [`RegionScore::better_than`]: within `1e-12`,
/// relative.
fn tie(a: Real, b: Real) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

/// Each body's measure ([`ContactSurface::body_measure`]: its perimeter on the plane, its area
/// in space), computed once per surface so that scoring a grasp costs one pass over its regions.
#[derive(Clone, Debug)]
pub struct Perimeters {
    lengths: Vec<Real>,
}

impl Perimeters {
    /// The measure of every body of `surface`.
    pub fn new<S: ContactSurface + ?Sized>(surface: &S) -> Perimeters {
        Perimeters {
            lengths: (0..surface.body_count())
                .map(|b| surface.body_measure(b))
                .collect(),
        }
    }
    /// The measure of `body`.
    pub fn of(&self, body: usize) -> Real {
        self.lengths.get(body).copied().unwrap_or(0.0)
    }
}

/// Scores regions: each region's measure ÷ its body's (the `boundary_fraction`).
pub fn score_regions<S: ContactSurface + ?Sized>(
    surface: &S,
    perimeters: &Perimeters,
    regions: &[ContactRegion],
) -> RegionScore {
    if regions.is_empty() {
        return RegionScore::none();
    }
    with_marks(surface.len(), |mark| {
        let mut s = RegionScore {
            weakest: Real::INFINITY,
            total: 0.0,
            weakest_contact: 0,
            weakest_points: 0,
        };
        for r in regions {
            let f = region_share(surface, perimeters, r, mark);
            s.total += f;
            if f < s.weakest {
                s.weakest = f;
                s.weakest_contact = r.contact;
                s.weakest_points = r.indices.len();
            }
        }
        s
    })
}

/// One region's share of its body, as [`score_regions`] counts it (the measure of
/// [`crate::regions::boundary_fraction`]); `mark` is all false on entry and on return.
fn region_share<S: ContactSurface + ?Sized>(
    surface: &S,
    perimeters: &Perimeters,
    r: &ContactRegion,
    mark: &mut [bool],
) -> Real {
    share(
        surface.region_measure(&r.indices, mark),
        perimeters.of(r.body),
    )
}

/// Validated settings of `choose_basis`; [`BasisSettings::default`] or the builder.
///
/// Two facet budgets, because the two kinds of hull differ: `max_facets` is checked on each
/// sub-polytope's hull once built (a grown basis of `d + k` rows has few facets in any
/// dimension), while the whole grasp's hull passes 10^5 facets from 14 dimensions up, so
/// `whole_hull_facets` stops its build as soon as it is passed ([`hull_analysis_within`],
/// `docs/regions.md` §3).
#[derive(Clone, Debug, PartialEq)]
pub struct BasisSettings {
    max_facets: usize,
    whole_hull_facets: usize,
    extra_rows: usize,
    free_rounds: usize,
    small_hulls: bool,
}

impl Default for BasisSettings {
    /// 50 000 facets per sub-polytope hull; 10 000 for the whole grasp's hull: it builds the
    /// cheap whole hulls of 11- and 12-D grasps (9- and 10-link chains: 3 686 and 7 426 facets,
    /// tens of milliseconds) and stops the costly ones early. The price of a facet varies over
    /// 100-fold with how much Qhull merges nearly degenerate wrenches (BENCHMARKS.md), so
    /// finding a hull over this budget costs 0.2–2.3 s on chains with one contact per link but
    /// 6–17 s on 12 links with two contacts each (48 wrenches in 14-D); 50 000 would add the
    /// 12-link chain's hull (14-D, 33 735 facets, the same regions) and cost minutes there.
    fn default() -> Self {
        BasisSettings {
            max_facets: 50_000,
            whole_hull_facets: 10_000,
            extra_rows: 8,
            free_rounds: 8,
            small_hulls: false,
        }
    }
}

/// A basis setting out of range.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum BasisSettingsError {
    /// At least `d + 1` facets are needed for any hull.
    #[error("max facets = {value}: must be at least 3")]
    MaxFacets {
        /// The value given.
        value: usize,
    },
}

/// Builder for [`BasisSettings`].
#[derive(Clone, Debug)]
pub struct BasisSettingsBuilder {
    s: BasisSettings,
}

impl BasisSettings {
    /// A builder from the defaults: at most 50 000 facets per sub-polytope hull, 10 000 for the
    /// whole grasp's hull, 8 extra rows grown, 8 freeing rounds.
    pub fn builder() -> BasisSettingsBuilder {
        BasisSettingsBuilder {
            s: BasisSettings::default(),
        }
    }
    /// A cheaper setting for scoring many candidate grasps (the region search): the whole hull
    /// only when the caller built it (the candidate's own hull test, up to
    /// [`ClosureSettings::max_hull_dim`]), never tried here: finding a whole hull over its budget
    /// costs the partial builds up to it, and the search scores hundreds of candidates. 20 000
    /// facets per sub-polytope hull, 2 extra rows, no freeing rounds: freeing took a third of a
    /// candidate's time in 8 dimensions and barely changed where the search ends (the final grasp
    /// is still freed, with the thorough settings). The sub-polytope hulls are built by
    /// [`crate::closure::small_hull_analysis`] (Qhull for what it leaves), as the candidates' own.
    pub fn quick() -> BasisSettings {
        BasisSettings {
            max_facets: 20_000,
            whole_hull_facets: 0,
            extra_rows: 2,
            free_rounds: 0,
            small_hulls: true,
        }
    }
    /// Whether sub-polytope hulls are built by [`crate::closure::small_hull_analysis`] rather
    /// than always by Qhull (the same hulls, facets in another order).
    pub fn small_hulls(&self) -> bool {
        self.small_hulls
    }
    /// The facet budget of any one hull.
    pub fn max_facets(&self) -> usize {
        self.max_facets
    }
    /// The facet budget of the whole grasp's hull ([`hull_analysis_within`]; 0: never built).
    pub fn whole_hull_facets(&self) -> usize {
        self.whole_hull_facets
    }
}

impl BasisSettingsBuilder {
    /// The facet budget of any one hull built while choosing.
    pub fn max_facets(mut self, n: usize) -> Self {
        self.s.max_facets = n;
        self
    }
    /// The facet budget of the whole grasp's hull: its build stops once it passes this many
    /// facets, and the whole hull is then not a candidate (0: never built).
    pub fn whole_hull_facets(mut self, n: usize) -> Self {
        self.s.whole_hull_facets = n;
        self
    }
    /// Rows added beyond the first basis that reaches `q_min`.
    pub fn extra_rows(mut self, n: usize) -> Self {
        self.s.extra_rows = n;
        self
    }
    /// Attempts to free the weakest contact.
    pub fn free_rounds(mut self, n: usize) -> Self {
        self.s.free_rounds = n;
        self
    }
    /// Builds sub-polytope hulls with [`crate::closure::small_hull_analysis`] (Qhull for what it
    /// leaves) instead of always with Qhull.
    pub fn small_hulls(mut self, on: bool) -> Self {
        self.s.small_hulls = on;
        self
    }
    /// Validates.
    pub fn build(self) -> Result<BasisSettings, BasisSettingsError> {
        if self.s.max_facets < 3 {
            return Err(BasisSettingsError::MaxFacets {
                value: self.s.max_facets,
            });
        }
        Ok(self.s)
    }
}

/// What `choose_basis` chose.
#[derive(Clone, Debug, PartialEq)]
pub struct BasisChoice {
    /// The sub-polytope; `Q(conv(S)) ≥ q_min`.
    pub basis: RegionBasis,
    /// Its regions ([`subpolytope_regions`]).
    pub regions: Vec<ContactRegion>,
    /// Their score.
    pub score: RegionScore,
    /// Whether `S` is every row of the grasp (the paper's Algorithm 2).
    pub full: bool,
    /// Hulls built while choosing.
    pub hulls: usize,
}

/// A sub-polytope with `Q(conv(S)) ≥ q_target`, grown from a simplex (`docs/regions.md` §3):
/// the first `d + 1` rows are chosen affinely independent (each the farthest from the affine span
/// of those before), then, while the closest facet `F` of `conv(S)` has `offset < q_target`, the
/// allowed row farthest beyond `F` (largest `u_F · w`) joins. Every step strictly enlarges the
/// hull, so it ends: with a basis, or `None` when the allowed rows cannot reach `q_target`, are
/// rank deficient, or a hull has more than `max_facets` facets. `forbidden[r]` keeps row `r` out.
/// `hulls` counts the hulls built.
#[allow(clippy::too_many_arguments)]
pub fn grow_basis<W: ContactWrenches + ?Sized>(
    table: &W,
    grasp: &[usize],
    q_target: Real,
    forbidden: &[bool],
    max_facets: usize,
    closure: &ClosureSettings,
    hulls: &mut usize,
) -> Option<RegionBasis> {
    let limits = (max_facets, closure);
    let mut by = BasisHulls::new(false);
    grow_basis_by(table, grasp, q_target, forbidden, limits, &mut by, hulls)
        .map(FlatBasis::into_basis)
}

/// [`grow_basis`] with the hulls built by `by` (Qhull's [`hull_analysis`] from scratch, or the
/// small hull grown a row at a time), which keeps the last hull for rows added after.
fn grow_basis_by<W: ContactWrenches + ?Sized>(
    table: &W,
    grasp: &[usize],
    q_target: Real,
    forbidden: &[bool],
    (max_facets, closure): (usize, &ClosureSettings),
    by: &mut BasisHulls,
    hulls: &mut usize,
) -> Option<FlatBasis> {
    let d = table.dim();
    let per = table.primitives_per_point();
    let total = grasp.len() * per;
    let row = |r: usize| table.primitive(grasp[r / per], r % per);
    let allowed: Vec<usize> = (0..total)
        .filter(|&r| !forbidden.get(r).copied().unwrap_or(false))
        .collect();
    if allowed.len() < d + 1 {
        return None;
    }
    let mut s = initial_simplex(&allowed, d, &row)?;
    loop {
        s.sort_unstable();
        let b = by.of(table, grasp, &s, closure);
        *hulls += 1;
        let facets = b.hull.facet_count();
        if facets == 0 || facets > max_facets {
            return None;
        }
        let (fi, off) = closest_facet(&b.hull)?;
        if off >= q_target && b.hull.verdict.is_force_closure() {
            return Some(b);
        }
        let next = farthest_beyond(b.hull.normal(fi), off, &allowed, &s, &row)?;
        s.push(next);
    }
}

/// `d + 1` affinely independent rows of `allowed`, greedily spread: the row of largest norm, then
/// each time the row farthest from the affine span of those chosen (Gram–Schmidt on differences).
fn initial_simplex<'a>(
    allowed: &[usize],
    d: usize,
    row: &dyn Fn(usize) -> &'a [Real],
) -> Option<Vec<usize>> {
    let norm2 = |v: &[Real]| v.iter().map(|x| x * x).sum::<Real>();
    let first = *allowed
        .iter()
        .max_by(|&&a, &&b| norm2(row(a)).total_cmp(&norm2(row(b))))?;
    let scale = norm2(row(first)).sqrt().max(1e-300);
    let origin = row(first).to_vec();
    let mut chosen = vec![first];
    let mut basis: Vec<Vec<Real>> = Vec::new();
    while chosen.len() < d + 1 {
        let mut best: Option<(Real, usize, Vec<Real>)> = None;
        for &r in allowed {
            if chosen.contains(&r) {
                continue;
            }
            let mut v: Vec<Real> = row(r).iter().zip(&origin).map(|(a, b)| a - b).collect();
            for e in &basis {
                let p: Real = v.iter().zip(e).map(|(a, b)| a * b).sum();
                for (x, y) in v.iter_mut().zip(e) {
                    *x -= p * y;
                }
            }
            let n = norm2(&v).sqrt();
            if best.as_ref().is_none_or(|(bn, _, _)| n > *bn) {
                best = Some((n, r, v));
            }
        }
        let (n, r, v) = best?;
        if n <= 1e-9 * scale {
            return None;
        }
        basis.push(v.iter().map(|x| x / n).collect());
        chosen.push(r);
    }
    Some(chosen)
}

/// The closest facet of `h` and its offset (`None` without facets).
fn closest_facet(h: &FlatHull) -> Option<(usize, Real)> {
    h.closest.map(|k| (k, h.offset(k)))
}

/// The allowed row not in `s` farthest beyond the hyperplane `u · w = offset`, if any lies beyond
/// it by more than round-off.
fn farthest_beyond<'a>(
    u: &[Real],
    offset: Real,
    allowed: &[usize],
    s: &[usize],
    row: &dyn Fn(usize) -> &'a [Real],
) -> Option<usize> {
    let mut best: Option<(Real, usize)> = None;
    for &r in allowed {
        if s.contains(&r) {
            continue;
        }
        let h: Real = u.iter().zip(row(r)).map(|(a, b)| a * b).sum();
        if best.is_none_or(|(bh, _)| h > bh) {
            best = Some((h, r));
        }
    }
    let (h, r) = best?;
    (h > offset + 1e-10 * (1.0 + offset.abs())).then_some(r)
}

/// The facets of `basis` at the vertices of contact `k`, closest first.
fn facets_at_contact(basis: &FlatBasis, k: usize, per: usize) -> Vec<usize> {
    let h = &basis.hull;
    let mut v: Vec<usize> = (0..h.facet_count())
        .filter(|&i| h.vertices(i).iter().any(|&j| basis.rows[j] / per == k))
        .collect();
    v.sort_by(|&a, &b| h.offset(a).total_cmp(&h.offset(b)));
    v
}

/// Chooses the sub-polytope whose regions score best (module docs): the whole hull, a grown
/// basis with extra rows at the weakest contact, and bases that free the weakest contact.
/// `None` when no basis reaches `q_min` (then the grasp itself is not FC with quality `≥ q_min`,
/// or, above the facet budget, the grown bases did not get there).
///
/// `full` may pass the grasp's own hull when already built (it must be the hull of every row,
/// in order: `hull_analysis(&table.grasp_primitives(grasp), ..)`, flat); it is then not rebuilt.
#[allow(clippy::too_many_arguments)]
pub(crate) fn choose_basis<S, W>(
    table: &W,
    surface: &S,
    perimeters: &Perimeters,
    grasp: &[usize],
    full: Option<&FlatHull>,
    rule: RegionRule,
    min_quality: Real,
    settings: &BasisSettings,
    closure: &ClosureSettings,
) -> Option<BasisChoice>
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches,
{
    let task = (table, surface, perimeters, grasp);
    choose_basis_with(task, full, rule, min_quality, (settings, closure), true).0
}

/// [`choose_basis`], with the early stop of a losing basis's floods (`early_stop`) on or off, and
/// how many bases it stopped: the choice is the same either way, which the tests check.
fn choose_basis_with<S, W>(
    (table, surface, perimeters, grasp): (&W, &S, &Perimeters, &[usize]),
    full: Option<&FlatHull>,
    rule: RegionRule,
    min_quality: Real,
    (settings, closure): (&BasisSettings, &ClosureSettings),
    early_stop: bool,
) -> (Option<BasisChoice>, usize)
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches,
{
    let per = table.primitives_per_point();
    let mut chooser = Chooser {
        table,
        surface,
        perimeters,
        grasp,
        rule,
        min_quality,
        settings,
        closure,
        per,
        total: grasp.len() * per,
        hulls: 0,
        best: None,
        early_stop,
        stops: 0,
    };
    // The steps of the module docs, in order: later steps start from the best of earlier ones.
    chooser.whole_grasp(full);
    chooser.grown();
    chooser.free_weakest();
    let (hulls, stops) = (chooser.hulls, chooser.stops);
    let choice = chooser.best.map(|mut c| {
        c.hulls = hulls;
        c
    });
    (choice, stops)
}

/// One `choose_basis` call: its arguments, the hulls built so far and the best choice so far.
/// Each step may replace `best`; the order of the steps and of the candidates within a step
/// decides ties, so it is the order of the module docs.
struct Chooser<'a, S: ?Sized, W> {
    table: &'a W,
    surface: &'a S,
    perimeters: &'a Perimeters,
    grasp: &'a [usize],
    rule: RegionRule,
    min_quality: Real,
    settings: &'a BasisSettings,
    closure: &'a ClosureSettings,
    /// Rows per contact.
    per: usize,
    /// Rows of the grasp.
    total: usize,
    hulls: usize,
    best: Option<BasisChoice>,
    /// Whether a basis's floods stop once it cannot beat `best` ([`Chooser::consider`]).
    early_stop: bool,
    /// Bases whose floods stopped early.
    stops: usize,
}

impl<S: ContactSurface + ?Sized, W: ContactWrenches> Chooser<'_, S, W> {
    /// Keeps `b` when its regions score better than the best so far; a basis the region rule
    /// refuses is skipped.
    fn consider(&mut self, (rows, hull): (&[usize], &FlatHull), is_full: bool) {
        // A region clearly smaller than the best choice's weakest settles that this basis is
        // not better (`RegionScore::better_than` ranks the weakest first), so the best's weakest
        // contact, likely the weakest again, is flooded first and the rest only when needed.
        let (surface, perimeters) = (self.surface, self.perimeters);
        let bar = self
            .best
            .as_ref()
            .filter(|_| self.early_stop)
            .map(|c| c.score);
        let mut stop = |r: &ContactRegion, mark: &mut [bool]| {
            bar.is_some_and(|b| {
                let f = region_share(surface, perimeters, r, mark);
                f < b.weakest && !tie(f, b.weakest)
            })
        };
        let early = bar.map(|b| EarlyStop {
            first: b.weakest_contact,
            stop: &mut stop,
        });
        let regions = subpolytope_regions_of(
            self.table,
            self.surface,
            self.grasp,
            (rows, hull),
            self.rule,
            self.min_quality,
            early,
        );
        if matches!(regions, Ok(None)) {
            self.stops += 1;
        }
        if let Ok(Some(regions)) = regions {
            let score = score_regions(self.surface, self.perimeters, &regions);
            if self
                .best
                .as_ref()
                .is_none_or(|c| score.better_than(&c.score))
            {
                self.best = Some(BasisChoice {
                    basis: RegionBasis {
                        rows: rows.to_vec(),
                        hull: hull.to_analysis(),
                    },
                    regions,
                    score,
                    full: is_full,
                    hulls: 0,
                });
            }
        }
    }

    /// The hull of the rows `rows` (sorted), counted.
    fn hull_of(&mut self, rows: &[usize]) -> FlatBasis {
        self.hulls += 1;
        basis_hull_by(self.table, self.grasp, rows, self.closure, self.hull_fn())
    }

    /// How sub-polytope hulls are built ([`BasisSettings::small_hulls`]).
    fn hull_fn(&self) -> HullFn {
        if self.settings.small_hulls {
            small_hull_flat
        } else {
            qhull_flat
        }
    }

    /// [`grow_basis`] to `q_min` without the `forbidden` rows, counted, its hulls built by `by`.
    fn grow(&mut self, forbidden: &[bool], by: &mut BasisHulls) -> Option<FlatBasis> {
        grow_basis_by(
            self.table,
            self.grasp,
            self.min_quality,
            forbidden,
            (self.settings.max_facets, self.closure),
            by,
            &mut self.hulls,
        )
    }

    /// Step 1: the whole grasp, from its own hull when given, else built within
    /// `whole_hull_facets`. A given hull without facets is not rebuilt: the caller's decision
    /// (`final_hull`'s budget, the hull test's dimension) stands, so a hull over the budget is
    /// never paid for twice.
    fn whole_grasp(&mut self, full: Option<&FlatHull>) {
        let all: Vec<usize> = (0..self.total).collect();
        let hull = match full {
            Some(h) if h.method == HullMethod::Qhull && h.facet_count() > 0 => {
                self.consider((&all, h), true);
                return;
            }
            Some(_) => return,
            None => {
                self.hulls += 1;
                let w = self.table.grasp_primitives(self.grasp);
                let within = hull_analysis_within(
                    Wrenches::new(&w, self.table.dim()),
                    self.closure,
                    self.settings.whole_hull_facets,
                );
                match within {
                    Ok(h) => FlatHull::from_analysis(&h),
                    Err(_) => return,
                }
            }
        };
        self.consider((&all, &hull), true);
    }

    /// Step 2: a basis grown from a simplex, then up to `extra_rows` rows beyond the weakest
    /// contact's closest facets, each new basis considered.
    fn grown(&mut self) {
        let none = vec![false; self.total];
        // The extra rows are inserted into the grown basis's hull, as its rows were.
        let mut by = BasisHulls::new(self.settings.small_hulls);
        let Some(mut current) = self.grow(&none, &mut by) else {
            return;
        };
        self.consider((&current.rows, &current.hull), false);
        for _ in 0..self.settings.extra_rows {
            let Some(next) = self.extra_row(&current) else {
                break;
            };
            let mut rows = current.rows.clone();
            rows.push(next);
            rows.sort_unstable();
            self.hulls += 1;
            let b = by.of(self.table, self.grasp, &rows, self.closure);
            let facets = b.hull.facet_count();
            if facets == 0 || facets > self.settings.max_facets {
                break;
            }
            self.consider((&b.rows, &b.hull), rows.len() == self.total);
            current = b;
        }
    }

    /// The row to add to `current` next: the farthest beyond the closest facet at the best
    /// choice's weakest contact that has a row beyond it (any closest facet when that contact has
    /// no vertex in `current`).
    fn extra_row(&self, current: &FlatBasis) -> Option<usize> {
        let (table, grasp, per) = (self.table, self.grasp, self.per);
        let row = |r: usize| table.primitive(grasp[r / per], r % per);
        let all: Vec<usize> = (0..self.total).collect();
        let weak = self.best.as_ref().map_or(0, |c| c.score.weakest_contact);
        let mut candidates = facets_at_contact(current, weak, per);
        if candidates.is_empty() {
            candidates = closest_facet(&current.hull)
                .map(|(i, _)| i)
                .into_iter()
                .collect();
        }
        let h = &current.hull;
        candidates
            .iter()
            .find_map(|&fi| farthest_beyond(h.normal(fi), h.offset(fi), &all, &current.rows, &row))
    }

    /// Step 3: up to `free_rounds` times, free the best choice's weakest contact (once each):
    /// the best basis without its rows, and a basis grown afresh without them.
    fn free_weakest(&mut self) {
        let mut tried = vec![false; self.grasp.len()];
        for _ in 0..self.settings.free_rounds {
            let Some(c) = self.best.as_ref() else { break };
            let k = c.score.weakest_contact;
            if tried[k] {
                break;
            }
            tried[k] = true;
            let (forbidden, without) = freeing(c, k, self.grasp.len(), self.per);
            if without.len() > self.table.dim() {
                let b = self.hull_of(&without);
                if b.hull.facet_count() <= self.settings.max_facets {
                    self.consider((&b.rows, &b.hull), false);
                }
            }
            if let Some(g) = self.grow(&forbidden, &mut BasisHulls::new(self.settings.small_hulls))
            {
                self.consider((&g.rows, &g.hull), false);
            }
        }
    }
}

/// The rows that freeing contact `k` of `choice` forbids (its own, and those of contacts already
/// free in the choice, which stay free), and the choice's basis rows without contact `k`'s.
fn freeing(choice: &BasisChoice, k: usize, contacts: usize, per: usize) -> (Vec<bool>, Vec<usize>) {
    let total = contacts * per;
    let constrained = choice.basis.constrained_rows(total);
    let free: Vec<bool> = (0..contacts)
        .map(|j| (0..per).all(|p| !constrained[j * per + p]))
        .collect();
    let forbidden: Vec<bool> = (0..total).map(|r| r / per == k || free[r / per]).collect();
    let without: Vec<usize> = choice
        .basis
        .rows
        .iter()
        .copied()
        .filter(|&r| r / per != k)
        .collect();
    (forbidden, without)
}

/// The hull of a grasp for Algorithm 2, when the facet budget allows it: the closure settings'
/// own hull test up to [`ClosureSettings::max_hull_dim`]; above it, Qhull while the hull has at
/// most `whole_hull_facets` facets ([`hull_analysis_within`]); otherwise, and when Qhull fails
/// on the grasp even after the perturbation fallback of [`hull_analysis`], the hull-free
/// analysis ([`HullMethod::LpBound`]: certified quality bound, no facets). The region
/// rule then falls back on `choose_basis`'s grown bases (`docs/regions.md` §3).
pub(crate) fn final_hull<W: ContactWrenches + ?Sized>(
    table: &W,
    grasp: &[usize],
    whole_hull_facets: usize,
    closure: &ClosureSettings,
) -> HullAnalysis {
    let w = table.grasp_primitives(grasp);
    if table.dim() <= closure.max_hull_dim() {
        return hull_analysis(Wrenches::new(&w, table.dim()), closure);
    }
    match hull_analysis_within(Wrenches::new(&w, table.dim()), closure, whole_hull_facets) {
        Ok(h) if !h.facets.is_empty() => h,
        _ => hull_free_analysis(Wrenches::new(&w, table.dim()), closure),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planar::boundary::sample_boundary;
    use crate::planar::kinematics::PosedModel;
    use crate::planar::model::{bar_chain, Configuration};
    use crate::planar::wrench::{ContactModel, TorqueScale, WrenchSpace, WrenchTable};
    use crate::surface::BodyGraph;
    use crate::synthesis::ContactPlan;
    use rand::{Rng, SeedableRng};

    /// The region search's grown bases, each row inserted into the hull of the rows before, have
    /// the hulls a build from scratch gives of their rows: on random force-closure grasps of a
    /// bent three-bar chain, at three floors, every grown basis and each of two extra rows has
    /// the same facets by vertex set, with normals and offsets within `1e-9`, and the same `Q`.
    #[test]
    fn grown_basis_hulls_are_the_hulls_built_from_scratch() {
        let model = bar_chain(&[0.6, -0.9]).build().unwrap();
        let posed = PosedModel::new(&model, &Configuration::new()).unwrap();
        let boundary = sample_boundary(&posed, 0.02).unwrap();
        let space = WrenchSpace::new(&posed, TorqueScale::Auto).unwrap();
        let contact = ContactModel::PointWithFriction { mu: 0.5 };
        let table = WrenchTable::new(&space, &boundary, &contact).unwrap();
        let slots = ContactPlan::auto(&BodyGraph::planar(&model)).slots();
        let closure = ClosureSettings::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(34);
        let facets = |h: &FlatHull| {
            let mut v: Vec<(Vec<usize>, Vec<Real>, Real)> = (0..h.facet_count())
                .map(|f| (h.vertices(f).to_vec(), h.normal(f).to_vec(), h.offset(f)))
                .collect();
            v.sort_by(|a, b| a.0.cmp(&b.0));
            v
        };
        let mut compared = 0;
        for _ in 0..200 {
            let g: Vec<usize> = slots
                .iter()
                .map(|&b| rng.random_range(boundary.body_range(b)))
                .collect();
            let hull = hull_analysis(
                Wrenches::new(&table.grasp_primitives(&g), table.dim()),
                &closure,
            );
            let Some(q) = hull.quality.filter(|_| hull.verdict.is_force_closure()) else {
                continue;
            };
            for ratio in [1.0, 0.5, 0.25] {
                let none = vec![false; g.len() * table.primitives_per_point()];
                let mut by = BasisHulls::new(true);
                let limits = (50_000, &closure);
                let mut n = 0;
                let Some(mut b) =
                    grow_basis_by(&table, &g, ratio * q, &none, limits, &mut by, &mut n)
                else {
                    continue;
                };
                for extra in 0..3 {
                    if extra > 0 {
                        let all: Vec<usize> = (0..none.len()).collect();
                        let per = table.primitives_per_point();
                        let row = |r: usize| table.primitive(g[r / per], r % per);
                        let Some((fi, off)) = closest_facet(&b.hull) else {
                            break;
                        };
                        let Some(next) =
                            farthest_beyond(b.hull.normal(fi), off, &all, &b.rows, &row)
                        else {
                            break;
                        };
                        let mut rows = b.rows.clone();
                        rows.push(next);
                        rows.sort_unstable();
                        b = by.of(&table, &g, &rows, &closure);
                    }
                    let fresh = basis_hull_by(&table, &g, &b.rows, &closure, small_hull_flat);
                    let (x, y) = (facets(&b.hull), facets(&fresh.hull));
                    assert_eq!(x.len(), y.len(), "grasp {g:?}, rows {:?}", b.rows);
                    for (f, e) in x.iter().zip(&y) {
                        assert_eq!(f.0, e.0, "grasp {g:?}, rows {:?}", b.rows);
                        let dn = f.1.iter().zip(&e.1).map(|(a, c)| (a - c).abs());
                        assert!(dn.fold(0.0, Real::max) <= 1e-9 && (f.2 - e.2).abs() <= 1e-9);
                    }
                    assert_eq!(b.hull.is_vertex, fresh.hull.is_vertex);
                    let (qa, qb) = (b.hull.quality.unwrap(), fresh.hull.quality.unwrap());
                    assert!((qa - qb).abs() <= 1e-9, "Q {qa} vs {qb}");
                    compared += 1;
                }
            }
        }
        assert!(compared >= 150, "{compared} hulls compared");
    }

    /// Stopping a basis's floods once it cannot win changes nothing: on random force-closure
    /// grasps of a bent three-bar chain, at three floors, with the quick and the thorough
    /// settings and both rules, the choice (basis, regions, score, hull count) is the one made
    /// with every basis flooded in full.
    #[test]
    fn the_early_stop_makes_the_same_choice() {
        let model = bar_chain(&[0.6, -0.9]).build().unwrap();
        let posed = PosedModel::new(&model, &Configuration::new()).unwrap();
        let boundary = sample_boundary(&posed, 0.02).unwrap();
        let space = WrenchSpace::new(&posed, TorqueScale::Auto).unwrap();
        let contact = ContactModel::PointWithFriction { mu: 0.5 };
        let table = WrenchTable::new(&space, &boundary, &contact).unwrap();
        let perimeters = Perimeters::new(&boundary);
        let slots = ContactPlan::auto(&BodyGraph::planar(&model)).slots();
        let closure = ClosureSettings::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let (mut compared, mut stops) = (0, 0);
        for _ in 0..400 {
            let g: Vec<usize> = slots
                .iter()
                .map(|&b| rng.random_range(boundary.body_range(b)))
                .collect();
            let hull = hull_analysis(
                Wrenches::new(&table.grasp_primitives(&g), table.dim()),
                &closure,
            );
            let Some(q) = hull.quality.filter(|_| hull.verdict.is_force_closure()) else {
                continue;
            };
            let hull = FlatHull::from_analysis(&hull);
            for ratio in [1.0, 0.6, 0.3] {
                for settings in [BasisSettings::quick(), BasisSettings::default()] {
                    for rule in [RegionRule::Primitive, RegionRule::Paper] {
                        let task = (&table, &boundary, &perimeters, g.as_slice());
                        let limits = (&settings, &closure);
                        let (a, n) =
                            choose_basis_with(task, Some(&hull), rule, ratio * q, limits, true);
                        let (b, none) =
                            choose_basis_with(task, Some(&hull), rule, ratio * q, limits, false);
                        assert_eq!(a, b, "grasp {g:?} at {ratio}·Q, {rule:?}");
                        assert_eq!(none, 0);
                        compared += 1;
                        stops += n;
                    }
                }
            }
        }
        // The stop did happen, often: the comparison is not vacuous.
        assert!(
            compared >= 120 && stops >= compared / 4,
            "{compared} compared, {stops} stops"
        );
    }
}
