//! Upper bounds on the quality without a hull. For FC wrenches `w_i`, the ball `B(0, Q)` lies in
//! their hull, so for every unit direction `u` its point `Q·u` does too, and
//! `Q ≤ h(u) = max_i u · w_i`. One direction with `h(u)` below a limit therefore proves `Q` below
//! it, at the cost of one pass over the rows instead of a hull. Searches that only keep grasps
//! above a limit (a quality floor, or the best `Q` so far) use it to skip the hull of grasps that
//! cannot pass; the directions worth trying are the closest facets of grasps already refused,
//! since nearby grasps tend to fail the same way.

use super::flat::FlatHull;
use super::hull::HullAnalysis;
use super::Wrenches;
use crate::math::Real;

/// A bounded list of unit directions, most recently useful first.
#[derive(Clone, Debug, Default)]
pub(crate) struct Witnesses {
    dirs: Vec<Vec<Real>>,
    cap: usize,
    /// [`Witnesses::find`]'s simplex.
    farkas: Farkas,
}

impl Witnesses {
    /// At most `cap` directions.
    pub(crate) fn new(cap: usize) -> Witnesses {
        Witnesses {
            dirs: Vec::new(),
            cap,
            farkas: Farkas::default(),
        }
    }

    /// Whether some direction `u` has `max_i u · w_i` below `limit` by more than a relative
    /// `1e-9` (far above the round-off of the hull's own offsets, so a grasp the hull would keep is
    /// never refused): then the wrenches (rows of `w`, length `d`) are not FC with `Q ≥ limit`.
    /// The direction that refutes moves to the front.
    pub(crate) fn refute(&mut self, wrenches: Wrenches<'_>, limit: Real) -> bool {
        let below = limit - 1e-9 * limit.abs();
        let hit = self.dirs.iter().position(|u| all_below(wrenches, u, below));
        if let Some(i) = hit {
            let u = self.dirs.remove(i);
            self.dirs.insert(0, u);
        }
        hit.is_some()
    }

    /// Whether a new direction refutes the rows as [`Witnesses::refute`] does: when the origin is
    /// outside their hull, Farkas' direction from the simplex method ([`farkas_direction`]),
    /// checked on the rows themselves (so the pivots' round-off cannot refuse a grasp the hull
    /// would keep) and kept in front. `false` means "not shown": an origin inside the hull, or on
    /// its boundary, is never shown here. For rows whose hull is costly (the small hull leaves
    /// them to Qhull): a few hundred multiplications instead of a hull of thousands of facets.
    pub(crate) fn find(&mut self, wrenches: Wrenches<'_>, limit: Real) -> bool {
        let Witnesses { dirs, cap, farkas } = self;
        farkas
            .refuting(wrenches, limit)
            .map(|u| push_front(dirs, *cap, u))
            .is_some()
    }

    /// Whether [`Witnesses::refute`] would refute the rows, without moving a direction.
    pub(crate) fn would_refute(&self, wrenches: Wrenches<'_>, limit: Real) -> bool {
        let below = limit - 1e-9 * limit.abs();
        self.dirs.iter().any(|u| all_below(wrenches, u, below))
    }

    /// Keeps the closest facet's normal of `hull` when its offset is below `limit`
    /// ([`lesson`]).
    pub(crate) fn learn(&mut self, hull: &HullAnalysis, limit: Real) {
        if let Some(u) = lesson(hull, limit) {
            self.push(u);
        }
    }

    /// [`Witnesses::learn`] of a flat hull ([`lesson_flat`]).
    pub(crate) fn learn_flat(&mut self, hull: &FlatHull, limit: Real) {
        if let Some(u) = lesson_flat(hull, limit) {
            self.push(u);
        }
    }

    /// Keeps the closest facet's normal of `hull`, whatever its offset (the best grasp of a
    /// climb on `Q`: candidates must get beyond that facet to improve).
    pub(crate) fn push_closest(&mut self, hull: &HullAnalysis) {
        if let Some(f) = hull.closest.and_then(|k| hull.facets.get(k)) {
            self.push(&f.normal);
        }
    }

    /// Keeps the direction of `u`, normalized (a zero or non-finite `u` is ignored), in front:
    /// a direction learnt elsewhere ([`lesson`], [`Farkas::refuting`]) as
    /// [`Witnesses::learn`] and [`Witnesses::find`] keep theirs.
    pub(crate) fn push(&mut self, u: &[Real]) {
        push_front(&mut self.dirs, self.cap, u);
    }
}

/// The direction [`Witnesses::learn`] keeps of `hull`: its closest facet's normal when the
/// facet's offset is below `limit` (a hull that refuses the limit lends it to the next grasps).
pub(crate) fn lesson(hull: &HullAnalysis, limit: Real) -> Option<&[Real]> {
    let f = hull.closest.and_then(|k| hull.facets.get(k))?;
    (f.offset < limit).then_some(f.normal.as_slice())
}

/// [`lesson`] of a flat hull.
pub(crate) fn lesson_flat(hull: &FlatHull, limit: Real) -> Option<&[Real]> {
    let k = hull.closest.filter(|&k| k < hull.facet_count())?;
    (hull.offset(k) < limit).then(|| hull.normal(k))
}

/// [`Witnesses::push`] on its list `dirs` of at most `cap` directions.
fn push_front(dirs: &mut Vec<Vec<Real>>, cap: usize, u: &[Real]) {
    let n = u.iter().map(|x| x * x).sum::<Real>().sqrt();
    if !(n.is_finite() && n > 0.0) || cap == 0 {
        return;
    }
    dirs.insert(0, u.iter().map(|x| x / n).collect());
    dirs.truncate(cap);
}

/// How far below the hull test's threshold (relative to the largest coordinate) a direction must
/// keep every row for [`Separators`] to call a grasp not force-closure: the margin by which the
/// small hull's refusals clear it too (`closure::clearly_not_force_closure`), a thousand times the
/// round-off of a dot product or of Qhull's offsets.
pub(crate) const SEPARATION: Real = 1e-12;

/// Unit directions `u` that showed earlier grasps not force-closure, tried on the next before
/// any hull. By the module's bound, `Q ≤ max_i u · w_i` for force-closure rows `w_i` and any unit
/// `u`; so when `u · w_i < (tolerance − SEPARATION)·scale` for every row (`scale` the largest
/// coordinate), the hull test's `Q` is below its threshold `tolerance·scale` by more than
/// round-off, and every hull of the rows (Qhull's, whose perturbed answers are lowered to stay at
/// or below the true `Q`, and the small hull) says "not force-closure". That covers the origin
/// outside the hull (the simplex's directions, [`Separators::find`]) and on its boundary (the
/// normal of a facet through the origin, kept from a hull). The bound is checked on the rows
/// themselves, so where a direction came from does not matter to the verdict, only to how often
/// one is found.
#[derive(Clone, Debug)]
pub(crate) struct Separators {
    dim: usize,
    cap: usize,
    /// The directions, `dim` numbers each, most recently useful first.
    dirs: Vec<Real>,
    /// [`Separators::find`]'s simplex.
    farkas: Farkas,
}

impl Separators {
    /// At most `cap` directions of dimension `dim`.
    pub(crate) fn new(dim: usize, cap: usize) -> Separators {
        Separators {
            dim,
            cap,
            dirs: Vec::with_capacity(cap * dim),
            farkas: Farkas::default(),
        }
    }

    /// Whether some kept direction `u` has `u · w_i < limit` for every row of `w` (the grasp is
    /// then not force-closure when `limit ≤ (tolerance − SEPARATION)·scale`). The direction that
    /// refutes moves to the front.
    pub(crate) fn separate(&mut self, wrenches: Wrenches<'_>, limit: Real) -> bool {
        let d = self.dim;
        if wrenches.dim != d || d == 0 || wrenches.rows.is_empty() {
            return false;
        }
        let hit = self
            .dirs
            .chunks_exact(d)
            .position(|u| all_below(wrenches, u, limit));
        if let Some(k) = hit {
            self.dirs[..(k + 1) * d].rotate_right(d);
        }
        hit.is_some()
    }

    /// Looks for a new direction `u` with `u · w_i < limit` for every row of `w`, by the simplex
    /// method on "is the origin a convex combination of the rows?" ([`farkas_direction`]), and
    /// keeps it in front when there is one. The unit direction is checked on the rows themselves,
    /// so `true` is [`Separators::separate`]'s certificate whatever the pivots rounded; `false`
    /// means "not shown" (an origin on the hull's boundary is never shown here).
    pub(crate) fn find(&mut self, wrenches: Wrenches<'_>, limit: Real) -> bool {
        if wrenches.dim != self.dim || wrenches.rows.is_empty() {
            return false;
        }
        let Separators {
            dim,
            cap,
            dirs,
            farkas,
        } = self;
        farkas
            .direction_below(wrenches, limit)
            .map(|u| keep_front(dirs, (*dim, *cap), u))
            .is_some()
    }

    /// Keeps the direction of `u` in front (a zero or non-finite `u`, or one of another length,
    /// is ignored), dropping the least recently useful past the cap.
    pub(crate) fn keep(&mut self, u: &[Real]) {
        keep_front(&mut self.dirs, (self.dim, self.cap), u);
    }
}

/// [`Separators::keep`] on its flat list `dirs` of at most `cap` directions of length `dim`.
fn keep_front(dirs: &mut Vec<Real>, (dim, cap): (usize, usize), u: &[Real]) {
    let n = u.iter().map(|x| x * x).sum::<Real>().sqrt();
    if !(n.is_finite() && n > 0.0) || cap == 0 || u.len() != dim {
        return;
    }
    if dirs.len() == cap * dim {
        dirs.truncate((cap - 1) * dim);
    }
    dirs.splice(0..0, u.iter().map(|x| x / n));
}

/// Whether every row of `w` lies below `limit` along `u`: `u · w_i < limit` for all `i`.
fn all_below(w: Wrenches<'_>, u: &[Real], limit: Real) -> bool {
    w.rows
        .chunks_exact(w.dim)
        .all(|row| u.iter().zip(row).map(|(a, b)| a * b).sum::<Real>() < limit)
}

/// The simplex of [`farkas_direction`] with its buffers, kept between calls. Its answers depend
/// on the rows alone (the buffers are scratch), so any thread's simplex gives the same direction.
#[derive(Clone, Debug, Default)]
pub(crate) struct Farkas {
    tableau: Vec<Real>,
    direction: Vec<Real>,
}

impl Farkas {
    /// [`Farkas::direction_below`] with the limit that [`Witnesses::refute`] applies (below
    /// `limit` by a relative `1e-9`): the direction [`Witnesses::find`] keeps.
    pub(crate) fn refuting(&mut self, w: Wrenches<'_>, limit: Real) -> Option<&[Real]> {
        if w.dim == 0 || w.rows.is_empty() {
            return None;
        }
        self.direction_below(w, limit - 1e-9 * limit.abs())
    }

    /// Farkas' unit direction `u` of the rows when the origin is outside their hull and every
    /// row lies below `limit` along it, checked on the rows themselves (so the pivots' round-off
    /// cannot refute rows that no hull refutes); `None` means "not shown", and an origin on the
    /// hull's boundary is never shown.
    fn direction_below(&mut self, w: Wrenches<'_>, limit: Real) -> Option<&[Real]> {
        let shown = farkas_direction(w, &mut self.tableau, &mut self.direction)
            && normalize(&mut self.direction)
            && all_below(w, &self.direction, limit);
        shown.then_some(self.direction.as_slice())
    }
}

/// Scales `u` to unit length; `false` (and `u` as it was) when its length is zero or not finite.
pub(super) fn normalize(u: &mut [Real]) -> bool {
    let n = u.iter().map(|x| x * x).sum::<Real>().sqrt();
    if !(n.is_finite() && n > 0.0) {
        return false;
    }
    u.iter_mut().for_each(|x| *x /= n);
    true
}

/// A direction `u` with `u · w_i < 0` for every row (roughly: the caller checks it), from phase 1
/// of the simplex method on `Σ λ_i w_i = 0`, `Σ λ_i = 1`, `λ ≥ 0` with one artificial variable a
/// row: when the artificials cannot all leave the basis, the origin is no convex combination of
/// the rows, and the simplex multipliers `y = (u, s)` of the final basis are Farkas' certificate,
/// `u · w_i + s ≤ 0` with `s` the positive optimum. Bland's rule (lowest entering column, lowest
/// leaving basic variable on ties), which cannot cycle on this degenerate system (its right-hand
/// side is zero but in one row). `false` when the origin is a convex combination (the hull
/// decides), or after too many pivots; `u` is written into `out`. `t` is scratch.
fn farkas_direction(w: Wrenches<'_>, t: &mut Vec<Real>, out: &mut Vec<Real>) -> bool {
    let Wrenches { rows, dim: d } = w;
    let m = rows.len() / d;
    let r = d + 1;
    // Columns: the m weights, r artificials, the right-hand side; then one more row, the
    // reduced costs of minimizing the artificials' sum (its right-hand side: minus the sum).
    let width = m + r + 1;
    let rhs = width - 1;
    t.clear();
    t.resize((r + 1) * width, 0.0);
    for (i, row) in rows.chunks_exact(d).enumerate() {
        for (k, &x) in row.iter().enumerate() {
            t[k * width + i] = x;
        }
        t[d * width + i] = 1.0;
    }
    for k in 0..r {
        t[k * width + m + k] = 1.0;
    }
    t[d * width + rhs] = 1.0;
    for c in (0..m).chain([rhs]) {
        t[r * width + c] = -(0..r).map(|k| t[k * width + c]).sum::<Real>();
    }
    let mut basis: Vec<usize> = (m..m + r).collect();
    let eps = 1e-11 * super::wrench_scale(rows).max(1.0);
    let mut pivots = 0;
    while let Some(enter) = (0..m).find(|&c| t[r * width + c] < -eps) {
        let mut leave: Option<usize> = None;
        for k in 0..r {
            let a = t[k * width + enter];
            if a <= eps {
                continue;
            }
            let ratio = t[k * width + rhs] / a;
            let better = leave.is_none_or(|l| {
                let best = t[l * width + rhs] / t[l * width + enter];
                ratio < best || (ratio == best && basis[k] < basis[l])
            });
            if better {
                leave = Some(k);
            }
        }
        // The artificials' sum is bounded below by zero, so an entering column always has a
        // positive entry; none means the pivots have lost their way.
        let Some(l) = leave else {
            return false;
        };
        pivots += 1;
        if pivots > 50 * (m + r) {
            return false;
        }
        let p = t[l * width + enter];
        for c in 0..width {
            t[l * width + c] /= p;
        }
        for k in (0..=r).filter(|&k| k != l) {
            let f = t[k * width + enter];
            if f != 0.0 {
                for c in 0..width {
                    t[k * width + c] -= f * t[l * width + c];
                }
            }
        }
        basis[l] = enter;
    }
    // The sum left: zero (to round-off) when the origin is a convex combination.
    if -t[r * width + rhs] <= 1e-9 {
        return false;
    }
    // Reduced cost of artificial k: 1 − y_k.
    out.clear();
    out.extend((0..d).map(|k| 1.0 - t[r * width + m + k]));
    true
}

#[cfg(test)]
mod tests {
    use super::super::test_sets::{shifted, square};
    use super::*;
    use crate::closure::{hull_analysis, ClosureSettings};
    use proptest::prelude::*;
    use rand::{Rng, SeedableRng};

    /// Rows around a random point, some of their coordinates zeroed as a body's rows are zero
    /// in the torques of joints it is not beyond (which puts the origin on facets).
    fn rows(d: usize, m: usize, seed: u64, shift: Real, zeros: bool) -> Vec<Real> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let centre: Vec<Real> = (0..d)
            .map(|_| shift * rng.random_range(-1.0..1.0))
            .collect();
        let mut w = Vec::with_capacity(m * d);
        for i in 0..m {
            for (k, c) in centre.iter().enumerate() {
                let zero = zeros && k >= 2 && i % 3 == 0 && k % 2 == i % 2;
                w.push(if zero {
                    0.0
                } else {
                    c + rng.random_range(-1.0..1.0)
                });
            }
        }
        w
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        /// What `Separators` refutes, the hull finds not force-closure, whatever the directions
        /// kept; and a grasp whose hull leaves the origin clearly outside is refuted by `find`.
        #[test]
        fn a_refuted_grasp_is_not_force_closure_by_its_hull(
            d in 2usize..8,
            extra in 0usize..12,
            seed in any::<u64>(),
            shift in 0.0f64..2.0,
            zeros in any::<bool>(),
        ) {
            let settings = ClosureSettings::default();
            let w = rows(d, d + 1 + extra, seed, shift, zeros);
            let rows = Wrenches::new(&w, d);
            let limit = (settings.tolerance() - SEPARATION) * super::super::wrench_scale(&w);
            let h = hull_analysis(rows, &settings);
            let fc = h.verdict.is_force_closure();
            let mut s = Separators::new(d, 8);
            let found = s.find(rows, limit);
            prop_assert!(!(found && fc), "find refuted a force-closure grasp: {h:?}");
            if h.quality.is_some_and(|q| q < -1e-6) {
                prop_assert!(found, "not refuted with Q = {:?}", h.quality);
            }
            // The floor test's find: never below a floor the hull clears, always where the origin
            // is clearly outside, and the direction kept refutes the rows again.
            let floor = 0.05;
            let mut wit = Witnesses::new(4);
            let shown = wit.find(rows, floor);
            prop_assert!(
                !(shown && fc && h.quality.is_some_and(|q| q >= floor)),
                "find refuted a grasp above the floor: {h:?}"
            );
            if h.quality.is_some_and(|q| q < -1e-6) {
                prop_assert!(shown, "Witnesses::find missed Q = {:?}", h.quality);
            }
            prop_assert_eq!(shown, shown && wit.refute(rows, floor));
            // Random directions, and the closest facet's normal (which refutes a grasp on the
            // boundary too): only non-force-closure grasps are refuted.
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 1);
            for _ in 0..6 {
                let u: Vec<Real> = (0..d).map(|_| rng.random_range(-1.0..1.0)).collect();
                s.keep(&u);
            }
            if let Some(f) = h.closest.and_then(|k| h.facets.get(k)) {
                s.keep(&f.normal);
            }
            let refuted = s.separate(rows, limit);
            prop_assert!(!(refuted && fc), "a kept direction refuted a force-closure grasp");
            if !fc && h.quality.is_some() {
                prop_assert!(refuted, "the closest facet's normal did not refute: {h:?}");
            }
        }
    }

    #[test]
    fn separators_refute_what_lies_beyond_a_hyperplane_and_nothing_around_the_origin() {
        let settings = ClosureSettings::default();
        let limit =
            |w: &[Real]| (settings.tolerance() - SEPARATION) * super::super::wrench_scale(w);
        let (square, d, _) = square();
        let (beyond, _) = shifted((square.clone(), d, 1.0), 3.0);
        let mut s = Separators::new(d, 2);
        assert!(!s.find(Wrenches::new(&square, d), limit(&square)));
        assert!(!s.separate(Wrenches::new(&beyond, d), limit(&beyond)));
        assert!(s.find(Wrenches::new(&beyond, d), limit(&beyond)));
        // The direction found is kept, and refutes the set again without a simplex.
        assert!(s.separate(Wrenches::new(&beyond, d), limit(&beyond)));
        assert!(!s.separate(Wrenches::new(&square, d), limit(&square)));
        // No rows, nothing shown (not "every row beyond").
        assert!(!s.separate(Wrenches::new(&[], d), 1.0));
        assert!(!s.find(Wrenches::new(&[], d), 1.0));
        // The cap: the oldest direction goes.
        s.keep(&[0.0, 1.0]);
        s.keep(&[0.0, -1.0]);
        assert!(!s.separate(Wrenches::new(&beyond, d), limit(&beyond)));
    }

    #[test]
    fn a_refuted_grasp_is_below_the_limit_by_its_hull_too() {
        // A square around the origin, shifted: Q = 0.5 (distance to the nearest side).
        let w = [-0.5, -1.0, -0.5, 1.0, 1.5, -1.0, 1.5, 1.0];
        let h = hull_analysis(Wrenches::new(&w, 2), &ClosureSettings::default());
        let q = h.quality.unwrap();
        assert!((q - 0.5).abs() < 1e-12);
        let mut ws = Witnesses::new(4);
        ws.learn(&h, 0.6);
        assert!(ws.refute(Wrenches::new(&w, 2), 0.6));
        // At the limit Q itself, nothing is refuted: the margin keeps ties for the hull.
        assert!(!ws.refute(Wrenches::new(&w, 2), q));
        // A direction below its limit is not learnt.
        let mut none = Witnesses::new(4);
        none.learn(&h, 0.4);
        assert!(!none.refute(Wrenches::new(&w, 2), 0.6));
    }
}
