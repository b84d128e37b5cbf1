//! Force closure, decided two independent ways (paper Section III-B, conventions §3).
//!
//! A grasp is force-closure (FC) iff the origin lies in the **interior** of the convex hull of
//! its primitive wrenches `W_p`; that needs `rank W_p = d` first, `d` the wrench space's dimension
//! (`n + 2` for a planar tree, `6 + DOF` in space). [`hull_analysis`] decides it
//! with Qhull and measures the quality `Q` (distance from the origin to the closest facet `F_Q`);
//! [`lp_analysis`] decides it by linear programming with Clarabel, with no hull at all. Each checks
//! the other. Outcomes are values ([`ClosureVerdict`]); only bad settings are errors.

mod flat;
mod hull;
mod lp;
mod separation;
mod simplex;
mod small_hull;
mod witness;
mod wrenches;

pub(crate) use flat::FlatHull;
pub(crate) use hull::hull_analysis_bound_first;
pub use hull::{
    hull_analysis, hull_analysis_within, hull_free_analysis, Facet, HullAnalysis, HullMethod,
    HullOverBudget,
};
pub(crate) use lp::LP_BAND;
pub use lp::{
    lp_analysis, lp_distance, lp_quality_lower_bound, lp_ray_quality, lp_verdict, LpAnalysis,
    LpStatus, LpVerdict,
};
pub(crate) use separation::{clearly_outside, dot, separating_facet};
pub(crate) use small_hull::{
    clearly_force_closure, small_hull_flat, small_hull_growing, small_hull_refusal,
    small_hull_steering, small_hull_steering_or_bound, GrowingHull,
};
pub use small_hull::{
    clearly_not_force_closure, quick_closure, small_hull_analysis, try_small_hull, QuickClosure,
};
// Public rather than crate-only: the benchmarks time the random search's separation filter.
pub use separation::strictly_separated;
pub(crate) use witness::{lesson, lesson_flat, Farkas, Separators, Witnesses, SEPARATION};
pub use wrenches::Wrenches;

use crate::math::Real;

/// The answer to "is this grasp force-closure?".
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum ClosureVerdict {
    /// The origin is strictly inside the hull of the primitive wrenches.
    ForceClosure,
    /// It is not, for the reason given.
    NotForceClosure(NotClosure),
    /// The method could not decide (a solver status other than solved); never counted as FC.
    Undecided {
        /// Why.
        reason: UndecidedReason,
    },
}

/// Why a closure test could not decide.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum UndecidedReason {
    /// The LP ended with a status other than solved (or primal infeasible, which decides).
    Lp {
        /// The solver's status.
        status: LpStatus,
    },
    /// The hull test found force closure, but no positive quality bound certifies it.
    NoQualityBound,
    /// A wrench has a component that is not finite.
    NonFiniteWrench,
    /// Qhull failed on the wrenches and on every perturbation of them.
    QhullFailed,
    /// Qhull returned no facets.
    NoFacets,
}

impl std::fmt::Display for UndecidedReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            UndecidedReason::Lp { status } => status.label(),
            UndecidedReason::NoQualityBound => "no certified quality bound",
            UndecidedReason::NonFiniteWrench => "non-finite wrench",
            UndecidedReason::QhullFailed => {
                "Qhull failed on the wrenches and on every perturbation of them"
            }
            UndecidedReason::NoFacets => "Qhull returned no facets",
        })
    }
}

impl ClosureVerdict {
    /// Whether the verdict is force closure.
    pub fn is_force_closure(&self) -> bool {
        matches!(self, ClosureVerdict::ForceClosure)
    }
    /// A short label: `fc`, `not_fc` or `undecided`.
    pub fn label(&self) -> &'static str {
        match self {
            ClosureVerdict::ForceClosure => "fc",
            ClosureVerdict::NotForceClosure(_) => "not_fc",
            ClosureVerdict::Undecided { .. } => "undecided",
        }
    }
}

/// Why a grasp is not force-closure.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum NotClosure {
    /// Fewer than `d + 1` primitive wrenches: they cannot positively span the space.
    TooFewWrenches {
        /// How many there are.
        count: usize,
        /// How many are needed at least.
        needed: usize,
    },
    /// The wrenches span a subspace (or their hull is flat, Qhull's QH6154).
    RankDeficient {
        /// The (affine) rank found.
        rank: usize,
        /// The dimension of the wrench space.
        dim: usize,
    },
    /// The origin lies outside the hull, or on its boundary (within the tolerance).
    OriginNotInterior,
}

impl std::fmt::Display for ClosureVerdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ClosureVerdict::ForceClosure => write!(f, "force-closure"),
            ClosureVerdict::NotForceClosure(NotClosure::TooFewWrenches { count, needed }) => {
                write!(
                    f,
                    "not force-closure ({count} primitive wrenches, at least {needed} needed)"
                )
            }
            ClosureVerdict::NotForceClosure(NotClosure::RankDeficient { rank, dim }) => {
                write!(
                    f,
                    "not force-closure (the wrenches span rank {rank} < {dim})"
                )
            }
            ClosureVerdict::NotForceClosure(NotClosure::OriginNotInterior) => {
                write!(
                    f,
                    "not force-closure (the origin is not inside the wrench hull)"
                )
            }
            ClosureVerdict::Undecided { reason } => write!(f, "undecided ({reason})"),
        }
    }
}

/// Tolerances of the closure tests, through a validated builder.
///
/// `tolerance` is relative to the largest wrench component: a facet closer to the origin than
/// `tolerance · scale`, or an LP margin below it, counts as "origin on the boundary", i.e. not FC.
/// Verdicts of the two methods may differ only inside that band.
///
/// `max_hull_dim` is the largest wrench-space dimension for which [`hull_analysis`] builds the
/// hull with Qhull (default 10, a chain of 8 bodies): the facet count grows about threefold per
/// added body (BENCHMARKS.md), so above it the hull test answers without the hull
/// ([`HullMethod::LpBound`]).
///
/// It stays a dimension rather than a facet budget ([`hull_analysis_within`]) because the hull
/// test runs on every candidate grasp of the searches and every grasp `--verify` samples, and a
/// budget is known to be passed only after partial builds up to it: each such call would pay
/// them (0.25–17 s at 10 000 facets above 12 dimensions, BENCHMARKS.md) before the LP answered in
/// milliseconds. The one hull per grasp that the regions use is decided by a facet budget
/// (`final_hull`).
#[derive(Clone, Debug, PartialEq)]
pub struct ClosureSettings {
    tolerance: Real,
    max_hull_dim: usize,
}

impl Default for ClosureSettings {
    fn default() -> Self {
        ClosureSettings {
            tolerance: 1e-9,
            max_hull_dim: 10,
        }
    }
}

impl ClosureSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> ClosureSettingsBuilder {
        ClosureSettingsBuilder {
            settings: ClosureSettings::default(),
        }
    }
    /// The relative tolerance.
    pub fn tolerance(&self) -> Real {
        self.tolerance
    }
    /// The largest dimension for which the hull is built.
    pub fn max_hull_dim(&self) -> usize {
        self.max_hull_dim
    }
    /// A builder starting from these settings.
    pub fn to_builder(&self) -> ClosureSettingsBuilder {
        ClosureSettingsBuilder {
            settings: self.clone(),
        }
    }
}

/// Builder for [`ClosureSettings`].
#[derive(Clone, Debug)]
pub struct ClosureSettingsBuilder {
    settings: ClosureSettings,
}

/// A closure setting out of range.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum SettingsError {
    /// The tolerance must lie in (0, 1e-2].
    #[error("closure tolerance {value} must lie in (0, 0.01]")]
    Tolerance {
        /// The value given.
        value: Real,
    },
    /// The largest dimension for which the hull is built must be at least 1.
    #[error("max hull dim {value} must be at least 1")]
    MaxHullDim {
        /// The value given.
        value: usize,
    },
}

impl ClosureSettingsBuilder {
    /// Sets the relative tolerance.
    pub fn tolerance(mut self, value: Real) -> Self {
        self.settings.tolerance = value;
        self
    }
    /// Sets the largest dimension for which the hull is built (at least 1, checked by
    /// [`ClosureSettingsBuilder::build`]).
    pub fn max_hull_dim(mut self, value: usize) -> Self {
        self.settings.max_hull_dim = value;
        self
    }
    /// Validates and returns the settings.
    pub fn build(self) -> Result<ClosureSettings, SettingsError> {
        let t = self.settings.tolerance;
        if !(t > 0.0 && t <= 1e-2) {
            return Err(SettingsError::Tolerance { value: t });
        }
        if self.settings.max_hull_dim == 0 {
            return Err(SettingsError::MaxHullDim { value: 0 });
        }
        Ok(self.settings)
    }
}

/// The scale that tolerances are relative to: the largest absolute wrench component (at least 1e-300).
pub(crate) fn wrench_scale(w: &[Real]) -> Real {
    w.iter().fold(0.0_f64, |m, x| m.max(x.abs())).max(1e-300)
}

/// The affine rank of `m` points of dimension `d` (rows of `w`), by SVD.
pub(crate) fn affine_rank(w: &[Real], d: usize, rel_tol: Real) -> usize {
    let m = w.len() / d;
    if m < 2 {
        return 0;
    }
    let centered = nalgebra::DMatrix::from_fn(m - 1, d, |r, c| w[(r + 1) * d + c] - w[c]);
    let sv = centered.singular_values();
    let smax = sv.iter().fold(0.0_f64, |a, b| a.max(*b));
    sv.iter()
        .filter(|s| **s > rel_tol * smax.max(1e-300) * 10.0)
        .count()
}

/// The linear rank of the rows of `w`.
pub(crate) fn linear_rank(w: &[Real], d: usize, rel_tol: Real) -> usize {
    let m = w.len() / d;
    if m == 0 {
        return 0;
    }
    let a = nalgebra::DMatrix::from_row_slice(m, d, w);
    let sv = a.singular_values();
    let smax = sv.iter().fold(0.0_f64, |a, b| a.max(*b));
    sv.iter()
        .filter(|s| **s > rel_tol * smax.max(1e-300) * 10.0)
        .count()
}

/// Small wrench sets whose answers are known by hand, shared by the closure tests.
#[cfg(test)]
pub(crate) mod test_sets {
    use crate::math::Real;

    /// The corners `(±1, ±1)` of a square around the origin in 2-D (plus its centre-free edge
    /// midpoint `(1, 0)`, so that one row is not a vertex): FC with `Q = 1`.
    pub fn square() -> (Vec<Real>, usize, Real) {
        let w = vec![1.0, 1.0, -1.0, 1.0, -1.0, -1.0, 1.0, -1.0, 1.0, 0.0];
        (w, 2, 1.0)
    }

    /// The octahedron `±2 e_k` in 3-D: FC with `Q = 2/√3` (the distance of the facet through
    /// `2e_x, 2e_y, 2e_z`).
    pub fn octahedron() -> (Vec<Real>, usize, Real) {
        let mut w = Vec::new();
        for k in 0..3 {
            for s in [2.0, -2.0] {
                let mut r = [0.0; 3];
                r[k] = s;
                w.extend_from_slice(&r);
            }
        }
        (w, 3, 2.0 / Real::sqrt(3.0))
    }

    /// `set` moved by `+shift` along the first axis: for a shift beyond its extent, every row is
    /// on one side of the origin, so not FC.
    pub fn shifted(set: (Vec<Real>, usize, Real), shift: Real) -> (Vec<Real>, usize) {
        let (mut w, d, _) = set;
        for r in w.chunks_mut(d) {
            r[0] += shift;
        }
        (w, d)
    }

    /// The square's corners in the plane `z = 0` of 3-D: around the origin, but flat (rank 2).
    pub fn flat() -> (Vec<Real>, usize) {
        let w = vec![
            1.0, 1.0, 0.0, -1.0, 1.0, 0.0, -1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 0.5, 0.0, 0.0,
        ];
        (w, 3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_max_hull_dim_of_zero_is_refused_not_clamped() {
        let err = ClosureSettings::builder()
            .max_hull_dim(0)
            .build()
            .unwrap_err();
        assert_eq!(err, SettingsError::MaxHullDim { value: 0 });
        assert_eq!(err.to_string(), "max hull dim 0 must be at least 1");
        let one = ClosureSettings::builder().max_hull_dim(1).build().unwrap();
        assert_eq!(one.max_hull_dim(), 1);
    }
}
