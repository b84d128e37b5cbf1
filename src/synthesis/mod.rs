//! Algorithm 1 (paper Section IV): an initial force-closure grasp, a random-restart baseline to
//! compare it with, and the hill climb on `Q`, on any geometry: the sample set is a
//! [`ContactSurface`] and its wrenches are [`ContactWrenches`] (`crate::surface`).
//!
//! A grasp is a list of contacts, each a global index into `Ω`; contact `k` stays on the body its
//! slot was allotted to ([`ContactPlan`], in `plan.rs`).

mod plan;

pub use plan::{ContactPlan, PlanError};

use crate::closure::Wrenches;
use crate::closure::{
    clearly_force_closure, clearly_outside, dot, hull_analysis, separating_facet,
    small_hull_steering, small_hull_steering_or_bound, strictly_separated, ClosureSettings,
    FlatHull, HullAnalysis, HullMethod, Witnesses,
};
use crate::math::Real;
use crate::surface::{ContactSurface, ContactWrenches};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashSet;

/// Which search to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SearchMethod {
    /// Algorithm 1 of the paper.
    Paper,
    /// Independent random grasps until one is FC (the baseline).
    Random,
}

crate::labels::labelled_enum!(SearchMethod, "search", {
    Paper => "paper",
    Random => "random",
});

/// How far beyond the hyperplane through the origin parallel to a critical facet a point's
/// normal wrench `W` must lie to join Algorithm 1's candidate set `Ω_C` under [`OmegaC::Margin`]:
/// `u · W > δ ‖W‖` for the facet's unit normal `u`, `δ` this margin (conventions §4). A point
/// whose wrench lies on that hyperplane in exact arithmetic (a body whose torque component the
/// facet does not see, where the product is `±1e-16` of round-off) is not beyond it, whichever
/// hull computed `u`: Qhull's normals and the small hull's differ by about `1e-13`, a perturbed
/// Qhull build's by at most `1e-10`, both far below `δ`.
pub const OMEGA_C_MARGIN: Real = 1e-9;

/// The rule by which a point joins Algorithm 1's candidate set `Ω_C` (conventions §4), and with
/// it which hull the search steers by.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum OmegaC {
    /// `u · W > OMEGA_C_MARGIN · ‖W‖` for every critical facet's unit normal `u`: a point on a
    /// critical hyperplane in exact arithmetic is not beyond it, so the course does not depend
    /// on the last bits of a hull's normals, and the search steers by the crate's small hull
    /// where it serves ([`Steering::SmallHull`]), which also hands out the grasp where its answer
    /// is Qhull's facet for facet (Qhull's hull decides the others).
    /// The default, for every run of Algorithm 1 as a grasp search of its own.
    #[default]
    Margin,
    /// `u · W > 0`, the sign as Qhull's normals give it, steered by Qhull at every step
    /// ([`Steering::Qhull`]): Algorithm 1 exactly as it ran before the margin. The default
    /// region search's floor and its seed-free starts ask for it by name (`analysis::FloorStarts`,
    /// `docs/regions.md` §4.6): that floor is the median `Q` of these runs, and a changed course
    /// would move it, down on some models.
    Exact,
}

/// Which hull Algorithm 1 steers by ([`find_grasp_steered`]), and which it may hand out
/// ([`SearchOutcome::hull_built_by`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Steering {
    /// The crate's own beneath-beyond hull wherever it serves the grasp (2–12 dimensions, at most
    /// 64 rows, in general position, the origin on a facet's hyperplane included), Qhull
    /// elsewhere: what [`OmegaC::Margin`] steers by. The force-closure grasp is handed out with
    /// this hull where its answer is Qhull's facet for facet (no facet's hyperplane within `1e-9`
    /// of the origin, `Q` clear of the threshold by more than round-off), with Qhull's otherwise.
    SmallHull,
    /// Qhull at every step: what [`OmegaC::Exact`] steers by, and the reference the small hull's
    /// course is compared with.
    Qhull,
}

impl OmegaC {
    /// The hull [`find_grasp`] steers by under this rule: the small hull only where the margin
    /// makes its course Qhull's.
    pub fn steering(self) -> Steering {
        match self {
            OmegaC::Margin => Steering::SmallHull,
            OmegaC::Exact => Steering::Qhull,
        }
    }
}

/// Validated settings of the grasp search; [`SearchSettings::default`] or
/// [`SearchSettings::builder`].
#[derive(Clone, Debug, PartialEq)]
pub struct SearchSettings {
    pub(crate) method: SearchMethod,
    pub(crate) seed: u64,
    pub(crate) max_iterations: usize,
    pub(crate) closure: ClosureSettings,
    pub(crate) omega_c: OmegaC,
}

/// The search's iteration bound when none is given.
pub const DEFAULT_MAX_ITERATIONS: usize = 20_000;

impl Default for SearchSettings {
    fn default() -> Self {
        SearchSettings {
            method: SearchMethod::Paper,
            seed: 1,
            max_iterations: DEFAULT_MAX_ITERATIONS,
            closure: ClosureSettings::default(),
            omega_c: OmegaC::default(),
        }
    }
}

/// A search setting out of range.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum SearchSettingsError {
    /// The search must be allowed at least one grasp.
    #[error("max iterations = {value}: must be at least 1")]
    MaxIterations {
        /// The value given.
        value: usize,
    },
}

/// Builder for [`SearchSettings`].
#[derive(Clone, Debug)]
pub struct SearchSettingsBuilder {
    s: SearchSettings,
}

impl SearchSettings {
    /// A builder from the defaults: Algorithm 1, seed 1, at most 20 000 iterations, default
    /// closure settings, `Ω_C` by the margin ([`OmegaC::Margin`]).
    pub fn builder() -> SearchSettingsBuilder {
        SearchSettingsBuilder {
            s: SearchSettings::default(),
        }
    }
    /// Which search.
    pub fn method(&self) -> SearchMethod {
        self.method
    }
    /// The seed of the ChaCha8 stream: the same seed gives the same grasp on every platform.
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// The bound on iterations (grasps tried).
    pub fn max_iterations(&self) -> usize {
        self.max_iterations
    }
    /// Closure tolerances.
    pub fn closure(&self) -> &ClosureSettings {
        &self.closure
    }
    /// The rule of Algorithm 1's candidate set `Ω_C` (and the hull it steers by).
    pub fn omega_c(&self) -> OmegaC {
        self.omega_c
    }
    /// The same settings with another seed (every seed is valid), for runs over seeds.
    pub fn with_seed(&self, seed: u64) -> SearchSettings {
        SearchSettings {
            seed,
            ..self.clone()
        }
    }
    /// The same settings with another search method (every method is valid).
    pub fn with_method(&self, method: SearchMethod) -> SearchSettings {
        SearchSettings {
            method,
            ..self.clone()
        }
    }
    /// The same settings with another rule for `Ω_C` (every rule is valid).
    pub fn with_omega_c(&self, omega_c: OmegaC) -> SearchSettings {
        SearchSettings {
            omega_c,
            ..self.clone()
        }
    }
}

impl SearchSettingsBuilder {
    /// Algorithm 1 or the random baseline.
    pub fn method(mut self, m: SearchMethod) -> Self {
        self.s.method = m;
        self
    }
    /// The seed.
    pub fn seed(mut self, seed: u64) -> Self {
        self.s.seed = seed;
        self
    }
    /// The iteration bound (at least 1).
    pub fn max_iterations(mut self, n: usize) -> Self {
        self.s.max_iterations = n;
        self
    }
    /// Closure tolerances.
    pub fn closure(mut self, c: ClosureSettings) -> Self {
        self.s.closure = c;
        self
    }
    /// The rule of Algorithm 1's candidate set `Ω_C` ([`OmegaC::Margin`] unless told).
    pub fn omega_c(mut self, rule: OmegaC) -> Self {
        self.s.omega_c = rule;
        self
    }
    /// Validates.
    pub fn build(self) -> Result<SearchSettings, SearchSettingsError> {
        if self.s.max_iterations == 0 {
            return Err(SearchSettingsError::MaxIterations { value: 0 });
        }
        Ok(self.s)
    }
}

/// What the search found.
#[derive(Clone, Debug)]
pub struct SearchOutcome {
    /// The final grasp (FC when `found`), global indices into `Ω`.
    pub grasp: Vec<usize>,
    /// The first (random) grasp.
    pub initial: Vec<usize>,
    /// Whether the final grasp is FC.
    pub found: bool,
    /// Grasps tried (the paper's `m`).
    pub iterations: usize,
    /// The hull analysis of the final grasp: Qhull's, or under [`Steering::SmallHull`] the
    /// crate's small hull's where it answered for a force-closure grasp, which is Qhull's to
    /// round-off (the same verdict, rank, vertices and facets, the facets in another order, their
    /// normals and `Q` within a relative `1e-9`, conventions §4; [`SearchOutcome::hull_built_by`]
    /// says which). The
    /// analysis pipeline shows Qhull's: it builds it where this is the small hull's.
    pub hull: HullAnalysis,
    /// Which hull built [`SearchOutcome::hull`].
    pub hull_built_by: Steering,
    /// The hull analysis of the first grasp, when the search built it (the random search skips
    /// the hull of a grasp a hyperplane through the origin separates). Handed on so that the next
    /// stage need not build it again, which for a long chain costs seconds.
    pub initial_hull: Option<HullAnalysis>,
}

/// A force-closure grasp with its hull and quality, as [`SearchOutcome::force_closure`] hands it
/// out: there is no quality to unwrap when no grasp was found.
#[derive(Clone, Copy, Debug)]
pub struct FoundGrasp<'a> {
    /// The grasp, global indices into `Ω`.
    pub grasp: &'a [usize],
    /// Its hull analysis.
    pub hull: &'a HullAnalysis,
    /// `Q` (or, without a hull on long chains, its certified lower bound).
    pub quality: Real,
}

impl SearchOutcome {
    /// The force-closure grasp, or `None` when the search found none within its bound.
    pub fn force_closure(&self) -> Option<FoundGrasp<'_>> {
        let quality = self.hull.quality.filter(|_| self.found)?;
        Some(FoundGrasp {
            grasp: &self.grasp,
            hull: &self.hull,
            quality,
        })
    }
}

/// A random grasp of the plan: each contact on a reachable point of its slot's body, drawn
/// again (a bounded number of times) while it stands closer than a finger's width to one already
/// placed. With no finger width nothing is drawn again, so the draws are the paper's.
fn random_grasp<S: ContactSurface + ?Sized>(
    rng: &mut ChaCha8Rng,
    slots: &[usize],
    boundary: &S,
) -> Vec<usize> {
    let mut g: Vec<usize> = Vec::with_capacity(slots.len());
    for &b in slots {
        let mut i = boundary.draw_reachable(rng, b);
        for _ in 0..64 {
            if boundary.fits_beside(i, &g) {
                break;
            }
            i = boundary.draw_reachable(rng, b);
        }
        g.push(i);
    }
    g
}

fn centroid_distance<W: ContactWrenches + ?Sized>(table: &W, grasp: &[usize]) -> Real {
    let d = table.dim();
    let w = table.grasp_primitives(grasp);
    let m = (w.len() / d) as Real;
    (0..d)
        .map(|c| {
            let s: Real = w.iter().skip(c).step_by(d).sum::<Real>() / m;
            s * s
        })
        .sum::<Real>()
        .sqrt()
}

/// Runs the grasp search of Section IV (or the random baseline).
///
/// Algorithm 1 as printed, with two choices the paper leaves open, documented here: the
/// replaceable subset `G_R` is the contacts with a primitive wrench on **every** critical facet
/// (when none has, those on **any** critical facet), and a replacement stays on its slot's body so
/// the per-body contact counts hold. A grasp whose wrenches have no full-dimensional hull has no
/// facets to steer by; one random contact is then redrawn. Visited grasps are never accepted again.
/// `Ω_C` keeps the points beyond every critical hyperplane by the settings' rule
/// ([`SearchSettings::omega_c`]), which also says which hull the steps are steered by
/// ([`OmegaC::steering`]). The hull of the first grasp, when handed on, is Qhull's; the hull of
/// the grasp handed out is Qhull's, or the small hull's where that steered and its answer is
/// Qhull's facet for facet ([`SearchOutcome::hull_built_by`]).
pub fn find_grasp<S, W>(
    table: &W,
    boundary: &S,
    plan: &ContactPlan,
    settings: &SearchSettings,
) -> SearchOutcome
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches + ?Sized,
{
    find_grasp_steered(table, boundary, plan, settings, settings.omega_c.steering())
}

/// [`find_grasp`] steered by the hull `steering` names, whatever the rule of `Ω_C`. Under
/// [`OmegaC::Margin`] the two steer alike up to round-off (`tests/integration/synthesis_steering.rs`
/// compares their courses on the shipped models); under [`OmegaC::Exact`] the small hull's last
/// bits may send a step another way than Qhull's. Steered by the small hull, the outcome's hull
/// is the small hull's where it answered clearly ([`SearchOutcome::hull`]).
pub fn find_grasp_steered<S, W>(
    table: &W,
    boundary: &S,
    plan: &ContactPlan,
    settings: &SearchSettings,
    steering: Steering,
) -> SearchOutcome
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches + ?Sized,
{
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let slots = plan.slots();
    let d = table.dim();
    let qhull = |rows: &[Real]| hull_analysis(Wrenches::new(rows, d), &settings.closure);
    let initial = random_grasp(&mut rng, &slots, boundary);
    let mut grasp = initial.clone();
    let mut visited: HashSet<Vec<usize>> = HashSet::new();
    visited.insert(grasp.clone());
    let mut iterations = 1;
    let per = table.primitives_per_point();
    let mut first = true;
    let mut initial_hull = None;
    let mut scratch = Vec::new();
    loop {
        let is_last = iterations >= settings.max_iterations;
        table.grasp_primitives_into(&grasp, &mut scratch);
        if settings.method == SearchMethod::Random && !is_last {
            // The random search needs only the verdict until it meets an FC grasp: a grasp whose
            // wrenches a hyperplane through the origin separates is not FC, which the hull test
            // would say too, so it is skipped without building the hull.
            if strictly_separated(Wrenches::new(&scratch, d))
                || clearly_outside(Wrenches::new(&scratch, d), &settings.closure)
            {
                iterations += 1;
                first = false;
                grasp = random_grasp(&mut rng, &slots, boundary);
                continue;
            }
        }
        // The hull a step steers by: the small hull's (flat, as it is built) where it serves,
        // else Qhull's, which is also the one to hand out.
        let small = match (settings.method, steering) {
            (SearchMethod::Paper, Steering::SmallHull) => {
                small_hull_steering(Wrenches::new(&scratch, d), &settings.closure)
            }
            _ => None,
        };
        let mut by_qhull = small.is_none().then(|| qhull(&scratch));
        if first {
            first = false;
            // The next stage builds Qhull's hull of the first grasp itself when this is not it.
            initial_hull = by_qhull.clone();
        }
        let verdict = match (&small, &by_qhull) {
            (_, Some(h)) => &h.verdict,
            (Some(h), None) => &h.verdict,
            (None, None) => unreachable!("one of the two hulls is built"),
        };
        // A force-closure grasp whose fingers do not fit is no answer (conventions §9).
        let mut fc = verdict.is_force_closure() && boundary.fits(&grasp);
        if let (true, Some(h)) = (fc, &small) {
            // Where the small hull's answer is Qhull's facet for facet, it is handed out: the one
            // Qhull hull left was most of a short search's time (BENCHMARKS.md, "Against the
            // peer: Algorithm 1 on the 4- and 6-link chains").
            if by_qhull.is_none() && clearly_force_closure(h, &scratch, &settings.closure) {
                return SearchOutcome {
                    grasp,
                    initial,
                    found: true,
                    iterations,
                    hull: h.to_analysis(),
                    hull_built_by: Steering::SmallHull,
                    initial_hull,
                };
            }
        }
        if (fc || is_last) && by_qhull.is_none() {
            // The grasp handed out gets Qhull's hull, and Qhull's verdict decides: the two
            // differ only within round-off of the threshold, and then the search goes on by
            // Qhull's facets.
            let h = qhull(&scratch);
            fc = h.verdict.is_force_closure() && boundary.fits(&grasp);
            by_qhull = Some(h);
        }
        if fc || is_last {
            return SearchOutcome {
                grasp,
                initial,
                found: fc,
                iterations,
                hull: by_qhull.expect("Qhull's hull is built for the grasp handed out"),
                hull_built_by: Steering::Qhull,
                initial_hull,
            };
        }
        iterations += 1;
        if settings.method == SearchMethod::Random {
            grasp = random_grasp(&mut rng, &slots, boundary);
            continue;
        }
        let next = steer_step(
            (table, boundary),
            (&slots, &grasp, per),
            (small.as_ref(), by_qhull.as_ref()),
            &scratch,
            settings,
            &mut rng,
            &visited,
        );
        grasp = next.unwrap_or_else(|| redraw_one(&grasp, boundary, &slots, &mut rng, &visited));
        visited.insert(grasp.clone());
    }
}

/// One step of Algorithm 1 from a grasp that is not the answer: its critical facets, read from
/// Qhull's hull when it was built (as before the small hull steered) and from the small hull's
/// otherwise, and the replacement [`paper_step`] chooses by them; `None` when there is nothing
/// to steer by.
fn steer_step<S, W>(
    (table, boundary): (&W, &S),
    (slots, grasp, per): (&[usize], &[usize], usize),
    (small, by_qhull): (Option<&FlatHull>, Option<&HullAnalysis>),
    rows: &[Real],
    settings: &SearchSettings,
    rng: &mut ChaCha8Rng,
    visited: &HashSet<Vec<usize>>,
) -> Option<Vec<usize>>
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches + ?Sized,
{
    let tol = settings.closure.tolerance();
    let synthetic;
    let method = match (by_qhull, small) {
        (Some(h), _) => h.method,
        (None, Some(h)) => h.method,
        (None, None) => unreachable!("one of the two hulls is built"),
    };
    let critical: Vec<Critical<'_>> = if method == HullMethod::LpBound {
        // No hull: steer by the supporting hyperplane nearest the origin.
        synthetic = separating_facet(Wrenches::new(rows, table.dim()));
        synthetic
            .iter()
            .filter(|f| f.offset <= tol)
            .map(|f| (&f.normal[..], &f.wrenches[..]))
            .collect()
    } else if let Some(h) = by_qhull {
        h.facets
            .iter()
            .filter(|f| f.offset <= tol)
            .map(|f| (&f.normal[..], &f.wrenches[..]))
            .collect()
    } else {
        let h = small.expect("one of the two hulls is built");
        (0..h.facet_count())
            .filter(|&f| h.offset(f) <= tol)
            .map(|f| (h.normal(f), h.vertices(f)))
            .collect()
    };
    if critical.is_empty() {
        return None;
    }
    paper_step(
        table,
        boundary,
        slots,
        grasp,
        &critical,
        per,
        settings.omega_c,
        rng,
        visited,
    )
}

/// Nothing to steer by (a flat hull) or every candidate visited: one contact of `grasp` drawn
/// again on its slot's body, until the grasp is new and fits (a bounded number of times).
fn redraw_one<S: ContactSurface + ?Sized>(
    grasp: &[usize],
    boundary: &S,
    slots: &[usize],
    rng: &mut ChaCha8Rng,
    visited: &HashSet<Vec<usize>>,
) -> Vec<usize> {
    let mut g = grasp.to_vec();
    for _ in 0..64 {
        let k = rng.random_range(0..slots.len());
        g[k] = boundary.draw_reachable(rng, slots[k]);
        if !visited.contains(&g) && boundary.fits(&g) {
            break;
        }
    }
    g
}

/// A critical facet as Algorithm 1 reads it: its unit outer normal and its vertices (row
/// indices, ascending).
type Critical<'a> = (&'a [Real], &'a [usize]);

/// Whether a point's normal wrench `w` lies beyond every critical hyperplane through the origin
/// by `rule`: the smallest product first (most points fail at a facet with a product below 0),
/// the norm only for a point past them all.
fn beyond_every(critical: &[Critical<'_>], w: &[Real], rule: OmegaC) -> bool {
    let mut least = Real::INFINITY;
    for &(normal, _) in critical {
        let p = dot(normal, w);
        // Not `p <= 0`: a product that is not a number fails, as it always did.
        if p.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return false;
        }
        least = least.min(p);
    }
    match rule {
        OmegaC::Exact => true,
        OmegaC::Margin => least > OMEGA_C_MARGIN * dot(w, w).sqrt(),
    }
}

#[allow(clippy::too_many_arguments)]
fn paper_step<S, W>(
    table: &W,
    boundary: &S,
    slots: &[usize],
    grasp: &[usize],
    critical: &[Critical<'_>],
    per: usize,
    rule: OmegaC,
    rng: &mut ChaCha8Rng,
    visited: &HashSet<Vec<usize>>,
) -> Option<Vec<usize>>
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches + ?Sized,
{
    // G_R: contacts with a primitive on every critical facet, else on any.
    let on = |k: usize, &(_, vertices): &Critical<'_>| {
        (0..per).any(|c| vertices.binary_search(&(k * per + c)).is_ok())
    };
    let mut g_r: Vec<usize> = (0..grasp.len())
        .filter(|&k| critical.iter().all(|f| on(k, f)))
        .collect();
    if g_r.is_empty() {
        g_r = (0..grasp.len())
            .filter(|&k| critical.iter().any(|f| on(k, f)))
            .collect();
    }
    if g_r.is_empty() {
        return None;
    }
    // Ω_C: points whose generalized wrench lies beyond every hyperplane through the origin parallel
    // to a critical facet, on the side away from the centroid (u_v · W > 0, by the margin under
    // `OmegaC::Margin`), on a body of G_R.
    let bodies: std::collections::BTreeSet<usize> = g_r.iter().map(|&k| slots[k]).collect();
    let mut candidates: Vec<usize> = Vec::new();
    for &b in &bodies {
        for i in boundary.body_range(b).filter(|&i| boundary.reachable(i)) {
            let w = table.normal_wrench(i);
            if beyond_every(critical, &w, rule) {
                candidates.push(i);
            }
        }
    }
    if candidates.is_empty() {
        return None;
    }
    let current = centroid_distance(table, grasp);
    // A few draws of W*, so that a visited neighbourhood does not stall the search.
    for _ in 0..8 {
        let star = candidates[rng.random_range(0..candidates.len())];
        let ws = table.normal_wrench(star);
        let body = boundary.body(star);
        // Contacts of G_R on the candidate's body, closest in the wrench space first.
        let mut order: Vec<(Real, usize)> = g_r
            .iter()
            .filter(|&&k| slots[k] == body)
            .map(|&k| (dist(&table.normal_wrench(grasp[k]), &ws), k))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut best: Option<(Real, Vec<usize>)> = None;
        for (_, k) in order {
            let mut aux = grasp.to_vec();
            aux[k] = star;
            if visited.contains(&aux) || !boundary.fits(&aux) {
                continue;
            }
            let dd = centroid_distance(table, &aux);
            if dd < current {
                return Some(aux);
            }
            if best.as_ref().is_none_or(|(bd, _)| dd < *bd) {
                best = Some((dd, aux));
            }
        }
        if let Some((_, g)) = best {
            return Some(g);
        }
    }
    None
}

fn dist(a: &[Real], b: &[Real]) -> Real {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<Real>()
        .sqrt()
}

/// How far above the best `Q` (relatively) the small hull's `Q` must be for `improve_grasp` to
/// keep a move on the small hull's word: above both hulls' stated agreement (`1e-9` each), so
/// that Qhull's `Q` is above the best's too and the same moves are kept.
const CLEARLY_BETTER: Real = 1e-8;

/// What `improve_grasp` did.
#[derive(Clone, Debug, PartialEq)]
pub struct Improvement {
    /// Replacements tried.
    pub tries: usize,
    /// Replacements kept (each raised `Q`).
    pub accepted: usize,
    /// `Q` of the grasp Algorithm 1 found.
    pub quality_before: Real,
    /// `Q` after the improvement.
    pub quality_after: Real,
}

/// Raises the quality of an FC grasp before its regions are computed, beyond the paper: `tries`
/// times, one contact (chosen at random) is moved to a random boundary point of its own body, and
/// the move is kept when the grasp stays FC with a larger `Q` (hill climbing, seeded like the
/// search). Algorithm 1 stops at the first FC grasp, often barely inside closure; a higher `Q`
/// leaves more slack `(1 − R)·Q` for Algorithm 2, so the regions tend to grow, and the guarantee
/// (conventions §5) holds for whatever grasp is handed to Algorithm 2.
///
/// Returns the grasp and its hull analysis unchanged when the grasp is not FC or `tries` is 0.
pub(crate) fn improve_grasp<S, W>(
    table: &W,
    boundary: &S,
    grasp: &[usize],
    hull: &HullAnalysis,
    tries: usize,
    seed: u64,
    settings: &ClosureSettings,
) -> (Vec<usize>, HullAnalysis, Improvement)
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches + ?Sized,
{
    let before = hull.quality.unwrap_or(Real::NEG_INFINITY);
    let mut best = (grasp.to_vec(), hull.clone());
    let mut accepted = 0;
    if hull.verdict.is_force_closure() && !grasp.is_empty() {
        // A stream of its own, so improving does not change the search's draws.
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5851_f42d_4c95_7f2d);
        // Directions that show a candidate's `Q` below the best so far without its hull: the
        // best grasp's closest facet, and those of candidates refused. The best only rises, so
        // a direction once below it stays below; the hull decides everything they leave open,
        // so the same moves are kept as with a hull per candidate.
        let mut witnesses = Witnesses::new(16);
        witnesses.push_closest(&best.1);
        let mut rows = Vec::new();
        // Whether `best.1` is Qhull's hull; else the small hull's, kept only where that is
        // Qhull's facet for facet with `Q` within a relative `1e-9` (`clearly_force_closure`).
        let mut by_qhull = true;
        let d = table.dim();
        for _ in 0..tries {
            let k = rng.random_range(0..grasp.len());
            let body = boundary.body(best.0[k]);
            let candidate = boundary.draw_reachable(&mut rng, body);
            if best.0.contains(&candidate) {
                continue;
            }
            let mut g = best.0.clone();
            g[k] = candidate;
            if !boundary.fits(&g) {
                continue;
            }
            table.grasp_primitives_into(&g, &mut rows);
            let Some(b) = best.1.quality else { break };
            // Below the best's `Q` by the small hull's `Q` of the best may be within `1e-9` of
            // Qhull's: refusals then take the bar that much lower, so that no move Qhull would
            // keep is refused.
            let bar = if by_qhull { b } else { b - 1e-9 * b.abs() };
            if witnesses.refute(Wrenches::new(&rows, d), bar) {
                continue;
            }
            // The small hull refuses what is clearly not better (its `Q` below the best by far
            // more than round-off, so Qhull's is too) and keeps what is clearly better where its
            // hull is Qhull's (its `Q` above the best's by more than both hulls' tolerance);
            // Qhull decides the rest, ties included, so that the same moves are kept.
            let small = small_hull_steering_or_bound(Wrenches::new(&rows, d), settings);
            let small_q = |f: &FlatHull| f.quality.filter(|_| f.verdict.is_force_closure());
            let qhull = match small {
                Ok(f) if small_q(&f).is_none_or(|q| q < bar - 1e-9 * bar.abs()) => {
                    witnesses.learn_flat(&f, bar);
                    continue;
                }
                Ok(f)
                    if small_q(&f).is_some_and(|q| q > b + CLEARLY_BETTER * b.abs())
                        && clearly_force_closure(&f, &rows, settings) =>
                {
                    let h = f.to_analysis();
                    witnesses.push_closest(&h);
                    best = (g, h);
                    by_qhull = false;
                    accepted += 1;
                    continue;
                }
                Ok(_) => None,
                Err(bound) => {
                    // Rows the small hull leaves (in space, a pyramid's coplanar rows) cost
                    // Qhull's merging; a candidate with the origin outside their hull is refused
                    // by Farkas' direction first, as Qhull would refuse it (`Q < 0 < bar`), then
                    // one whose `Q` a facet the small hull made shows below the bar, by the
                    // witnesses' rule (`small_hull_steering_or_bound`).
                    if witnesses.find(Wrenches::new(&rows, d), bar) {
                        continue;
                    }
                    if let Some(b) = bound.filter(|b| b.refutes(bar)) {
                        witnesses.push(&b.direction);
                        continue;
                    }
                    let h = hull_analysis(Wrenches::new(&rows, d), settings);
                    if h.quality.is_none_or(|q| q < bar - 1e-9 * bar.abs()) {
                        witnesses.learn(&h, bar);
                        continue;
                    }
                    Some(h)
                }
            };
            // Qhull decides, against Qhull's `Q` of the best.
            if !by_qhull {
                best.1 =
                    hull_analysis(Wrenches::new(&table.grasp_primitives(&best.0), d), settings);
                by_qhull = true;
            }
            let Some(b) = best.1.quality else { break };
            let h = qhull.unwrap_or_else(|| hull_analysis(Wrenches::new(&rows, d), settings));
            let better = h.verdict.is_force_closure() && h.quality.is_some_and(|q| q > b);
            if better {
                witnesses.push_closest(&h);
                best = (g, h);
                accepted += 1;
            } else {
                witnesses.learn(&h, b);
            }
        }
        // What a caller reads is Qhull's hull of the grasp.
        if !by_qhull {
            best.1 = hull_analysis(Wrenches::new(&table.grasp_primitives(&best.0), d), settings);
        }
    }
    let after = best.1.quality.unwrap_or(Real::NEG_INFINITY);
    let report = Improvement {
        tries: if hull.verdict.is_force_closure() {
            tries
        } else {
            0
        },
        accepted,
        quality_before: before,
        quality_after: after,
    };
    (best.0, best.1, report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planar::boundary::{sample_boundary, Boundary};
    use crate::planar::kinematics::PosedModel;
    use crate::planar::model::{bar_chain, Configuration};
    use crate::planar::wrench::{TorqueScale, WrenchSpace, WrenchTable};
    use crate::surface::BodyGraph;

    /// The boundary, wrench table (μ = 0.5) and automatic plan of a bar chain with these joint
    /// angles, sampled at `spacing`.
    fn bar_chain_table(angles: &[Real], spacing: Real) -> (Boundary, WrenchTable, ContactPlan) {
        let model = bar_chain(angles).build().unwrap();
        let posed = PosedModel::new(&model, &Configuration::new()).unwrap();
        let boundary = sample_boundary(&posed, spacing).unwrap();
        let space = WrenchSpace::new(&posed, TorqueScale::Auto).unwrap();
        let table = WrenchTable::new(
            &space,
            &boundary,
            &crate::planar::wrench::ContactModel::PointWithFriction { mu: 0.5 },
        )
        .unwrap();
        (
            boundary,
            table,
            ContactPlan::auto(&BodyGraph::planar(&model)),
        )
    }

    /// `improve_grasp` without the witness directions, the reference it must agree with: one
    /// hull per candidate.
    fn improve_with_every_hull<S: ContactSurface + ?Sized, W: ContactWrenches + ?Sized>(
        table: &W,
        boundary: &S,
        grasp: &[usize],
        hull: &HullAnalysis,
        tries: usize,
        seed: u64,
    ) -> (Vec<usize>, usize) {
        let settings = ClosureSettings::default();
        let mut best = (grasp.to_vec(), hull.clone());
        let mut accepted = 0;
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5851_f42d_4c95_7f2d);
        for _ in 0..tries {
            let k = rng.random_range(0..grasp.len());
            let candidate = boundary.draw_reachable(&mut rng, boundary.body(best.0[k]));
            if best.0.contains(&candidate) {
                continue;
            }
            let mut g = best.0.clone();
            g[k] = candidate;
            if !boundary.fits(&g) {
                continue;
            }
            let h = hull_analysis(
                Wrenches::new(&table.grasp_primitives(&g), table.dim()),
                &settings,
            );
            if h.verdict.is_force_closure()
                && h.quality.zip(best.1.quality).is_some_and(|(q, b)| q > b)
            {
                best = (g, h);
                accepted += 1;
            }
        }
        (best.0, accepted)
    }

    /// In space, where the small hull leaves a pyramid's coplanar rows to Qhull and the climb
    /// refuses some of those by Farkas' direction before Qhull's hull: the same moves as one
    /// hull per candidate, on the door handle (five 8-edge pyramids in 8-D; of its 30 tries one
    /// is left to Qhull by the small hull, and refused by Farkas' direction).
    #[test]
    fn the_spatial_climb_keeps_every_move_of_one_hull_per_candidate() {
        use crate::spatial::{auto_contacts, load_spatial_urdf, prepare_spatial, SpatialSettings};
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("models/spatial/door-handle.urdf");
        let model =
            load_spatial_urdf(&path, &crate::planar::model::LoadOptions::default()).unwrap();
        let prepared = prepare_spatial(&model, &SpatialSettings::default()).unwrap();
        let surface = prepared.surface(
            crate::planar::boundary::CoveredPoints::Exclude,
            prepared.default_finger_width(),
        );
        let plan = ContactPlan::from_counts(auto_contacts(&model));
        let table = &prepared.table;
        let found = find_grasp(
            table,
            &surface,
            &plan,
            &SearchSettings::default().with_seed(1),
        );
        assert!(found.found);
        let closure = prepared.closure.clone();
        let (grasp, hull, report) =
            improve_grasp(table, &surface, &found.grasp, &found.hull, 30, 1, &closure);
        let (want, accepted) =
            improve_with_every_hull(table, &surface, &found.grasp, &found.hull, 30, 1);
        assert_eq!(grasp, want);
        assert_eq!(report.accepted, accepted);
        assert!(accepted > 0, "the climb moved");
        assert_eq!(hull.quality, Some(report.quality_after));
    }

    #[test]
    fn refusing_by_witness_keeps_every_move_of_one_hull_per_candidate() {
        for (angles, seed) in [(vec![0.6, -0.9], 3), (vec![0.4, -0.5, 0.7], 5)] {
            let (boundary, table, plan) = bar_chain_table(&angles, 0.03);
            let settings = SearchSettings::default().with_seed(seed);
            let found = find_grasp(&table, &boundary, &plan, &settings);
            assert!(found.found);
            let (grasp, hull, report) = improve_grasp(
                &table,
                &boundary,
                &found.grasp,
                &found.hull,
                400,
                seed,
                &ClosureSettings::default(),
            );
            let (want, accepted) =
                improve_with_every_hull(&table, &boundary, &found.grasp, &found.hull, 400, seed);
            assert_eq!(grasp, want, "{angles:?}");
            assert_eq!(report.accepted, accepted);
            assert!(accepted > 0, "the climb moved");
            assert_eq!(hull.quality, Some(report.quality_after));
            // Moves kept on the small hull's word still hand out Qhull's hull of the grasp.
            let qhull = hull_analysis(
                Wrenches::new(&table.grasp_primitives(&grasp), table.dim()),
                &ClosureSettings::default(),
            );
            assert_eq!(hull.quality, qhull.quality);
            let vertex_sets = |h: &HullAnalysis| -> Vec<Vec<usize>> {
                h.facets.iter().map(|f| f.wrenches.clone()).collect()
            };
            assert_eq!(
                vertex_sets(&hull),
                vertex_sets(&qhull),
                "Qhull's facets, in its order"
            );
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_grasp_twice() {
        let (boundary, table, plan) = bar_chain_table(&[0.6, -0.9], 0.05);
        for method in [SearchMethod::Paper, SearchMethod::Random] {
            let settings = |seed| {
                SearchSettings::builder()
                    .method(method)
                    .seed(seed)
                    .build()
                    .unwrap()
            };
            let a = find_grasp(&table, &boundary, &plan, &settings(11));
            let b = find_grasp(&table, &boundary, &plan, &settings(11));
            assert!(a.found, "{method:?}");
            assert_eq!(a.initial, b.initial);
            assert_eq!(a.grasp, b.grasp);
            assert_eq!(a.iterations, b.iterations);
            assert_eq!(a.hull, b.hull);
            // Every contact stays on the body of its slot.
            for (k, &body) in plan.slots().iter().enumerate() {
                assert_eq!(boundary.points()[a.grasp[k]].body, body);
            }
            // Another seed starts from another grasp: the seed is what decides.
            let c = find_grasp(&table, &boundary, &plan, &settings(12));
            assert_ne!(a.initial, c.initial);
        }
    }
}
