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
}

impl Witnesses {
    /// At most `cap` directions.
    pub(crate) fn new(cap: usize) -> Witnesses {
        Witnesses {
            dirs: Vec::new(),
            cap,
        }
    }

    /// Whether some direction `u` has `max_i u · w_i` below `limit` by more than a relative
    /// `1e-9` (far above the round-off of the hull's own offsets, so a grasp the hull would keep is
    /// never refused): then the wrenches (rows of `w`, length `d`) are not FC with `Q ≥ limit`.
    /// The direction that refutes moves to the front.
    pub(crate) fn refute(&mut self, wrenches: Wrenches<'_>, limit: Real) -> bool {
        let Wrenches { rows: w, dim: d } = wrenches;
        let below = limit - 1e-9 * limit.abs();
        let hit = self.dirs.iter().position(|u| {
            w.chunks_exact(d)
                .all(|row| u.iter().zip(row).map(|(a, b)| a * b).sum::<Real>() < below)
        });
        if let Some(i) = hit {
            let u = self.dirs.remove(i);
            self.dirs.insert(0, u);
        }
        hit.is_some()
    }

    /// Keeps the closest facet's normal of `hull` when its offset is below `limit`.
    pub(crate) fn learn(&mut self, hull: &HullAnalysis, limit: Real) {
        if let Some(f) = hull.closest.and_then(|k| hull.facets.get(k)) {
            if f.offset < limit {
                self.push(&f.normal);
            }
        }
    }

    /// [`Witnesses::learn`] of a flat hull.
    pub(crate) fn learn_flat(&mut self, hull: &FlatHull, limit: Real) {
        if let Some(k) = hull.closest.filter(|&k| k < hull.facet_count()) {
            if hull.offset(k) < limit {
                self.push(hull.normal(k));
            }
        }
    }

    /// Keeps the closest facet's normal of `hull`, whatever its offset (the best grasp of a
    /// climb on `Q`: candidates must get beyond that facet to improve).
    pub(crate) fn push_closest(&mut self, hull: &HullAnalysis) {
        if let Some(f) = hull.closest.and_then(|k| hull.facets.get(k)) {
            self.push(&f.normal);
        }
    }

    /// Keeps the direction of `u`, normalized (a zero or non-finite `u` is ignored), in front.
    fn push(&mut self, u: &[Real]) {
        let n = u.iter().map(|x| x * x).sum::<Real>().sqrt();
        if !(n.is_finite() && n > 0.0) || self.cap == 0 {
            return;
        }
        self.dirs.insert(0, u.iter().map(|x| x / n).collect());
        self.dirs.truncate(self.cap);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closure::{hull_analysis, ClosureSettings};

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
