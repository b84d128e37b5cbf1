use super::simplex::axis_ray_quality;
use super::{
    linear_rank, wrench_scale, ClosureSettings, ClosureVerdict, NotClosure, UndecidedReason,
    Wrenches,
};
use crate::math::Real;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

/// The verdict LP's answer.
#[derive(Clone, Debug, PartialEq)]
pub struct LpVerdict {
    /// FC, not FC, or undecided when the solver did not report "solved".
    pub verdict: ClosureVerdict,
    /// The optimal margin `t*` (FC iff the rank is full and `t* > 0`).
    pub margin: Option<Real>,
    /// The solver's status.
    pub status: LpStatus,
}

/// The LP solver's status, as Clarabel reports it; only [`LpStatus::Solved`] (and the
/// infeasibility certificate, see [`lp_verdict`]) decides a verdict. Its label, in reports and
/// `check`'s table, is the variant's name (`Solved`, `Skipped`, `SetupFailed`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum LpStatus {
    /// Solved to the requested accuracy.
    Solved,
    /// Solved to a reduced accuracy.
    AlmostSolved,
    /// A certificate that the problem is primal infeasible.
    PrimalInfeasible,
    /// Primal infeasible to a reduced accuracy.
    AlmostPrimalInfeasible,
    /// A certificate that the problem is dual infeasible.
    DualInfeasible,
    /// Dual infeasible to a reduced accuracy.
    AlmostDualInfeasible,
    /// The iteration limit was reached.
    MaxIterations,
    /// The time limit was reached.
    MaxTime,
    /// The solver met a numerical error.
    NumericalError,
    /// The solver made too little progress.
    InsufficientProgress,
    /// Not solved, for any other reason.
    Unsolved,
    /// Not run: too few wrenches to span the space, so the verdict needs no LP.
    Skipped,
    /// The solver could not be set up.
    SetupFailed,
}

crate::labels::labelled_enum!(LpStatus, "LP status", {
    Solved => "Solved",
    AlmostSolved => "AlmostSolved",
    PrimalInfeasible => "PrimalInfeasible",
    AlmostPrimalInfeasible => "AlmostPrimalInfeasible",
    DualInfeasible => "DualInfeasible",
    AlmostDualInfeasible => "AlmostDualInfeasible",
    MaxIterations => "MaxIterations",
    MaxTime => "MaxTime",
    NumericalError => "NumericalError",
    InsufficientProgress => "InsufficientProgress",
    Unsolved => "Unsolved",
    Skipped => "Skipped",
    SetupFailed => "SetupFailed",
});

impl From<SolverStatus> for LpStatus {
    fn from(s: SolverStatus) -> LpStatus {
        match s {
            SolverStatus::Solved => LpStatus::Solved,
            SolverStatus::AlmostSolved => LpStatus::AlmostSolved,
            SolverStatus::PrimalInfeasible => LpStatus::PrimalInfeasible,
            SolverStatus::AlmostPrimalInfeasible => LpStatus::AlmostPrimalInfeasible,
            SolverStatus::DualInfeasible => LpStatus::DualInfeasible,
            SolverStatus::AlmostDualInfeasible => LpStatus::AlmostDualInfeasible,
            SolverStatus::MaxIterations => LpStatus::MaxIterations,
            SolverStatus::MaxTime => LpStatus::MaxTime,
            SolverStatus::NumericalError => LpStatus::NumericalError,
            SolverStatus::InsufficientProgress => LpStatus::InsufficientProgress,
            _ => LpStatus::Unsolved,
        }
    }
}

/// Both LP measures of a grasp, side by side with the hull's.
#[derive(Clone, Debug, PartialEq)]
pub struct LpAnalysis {
    /// The verdict LP.
    pub verdict: LpVerdict,
    /// The ray quality along the closest facet's normal (equals `Q` for FC grasps), when asked.
    pub ray_quality: Option<Real>,
    /// The distance of a non-FC grasp from closure, `min ‖W λ‖` (QP), when not FC.
    pub distance: Option<Real>,
}

fn settings() -> DefaultSettings<Real> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .build()
        .expect("static solver settings are valid")
}

/// Column-major triplets for the `d × m` matrix whose columns are the rows of `w`.
fn push_wrench_columns(
    w: &[Real],
    d: usize,
    rows: &mut Vec<usize>,
    cols: &mut Vec<usize>,
    vals: &mut Vec<Real>,
) {
    let m = w.len() / d;
    for i in 0..m {
        for r in 0..d {
            let v = w[i * d + r];
            if v != 0.0 {
                rows.push(r);
                cols.push(i);
                vals.push(v);
            }
        }
    }
}

/// Solves `max x[m]` over `x = (λ_1..λ_m, s)` subject to the `dim + 1` equalities and `m`
/// inequalities given as triplets (rows `0..dim` the wrench equalities, row `dim` the convexity
/// row `1ᵀλ = 1`, rows `dim + 1 + i` the inequalities `· ≤ 0`). Returns the status and `x[m]`.
fn maximize_last(
    dim: usize,
    m: usize,
    rows: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<Real>,
) -> Option<(SolverStatus, Real)> {
    let n = m + 1;
    let a = CscMatrix::new_from_triplets(dim + 1 + m, n, rows, cols, vals);
    let mut b = vec![0.0; dim + 1 + m];
    b[dim] = 1.0;
    let mut q = vec![0.0; n];
    q[m] = -1.0;
    let p = CscMatrix::<Real>::zeros((n, n));
    let cones = [
        SupportedConeT::ZeroConeT(dim + 1),
        SupportedConeT::NonnegativeConeT(m),
    ];
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings()).ok()?;
    solver.solve();
    Some((solver.solution.status, solver.solution.x[m]))
}

/// The verdict LP of conventions §3: maximize `t` s.t. `W λ = 0`, `1ᵀλ = 1`, `λ_i ≥ t`.
///
/// FC iff `rank W = d` (the wrench space's dimension) and `t* > tolerance · scale`. Statuses other than solved give
/// [`ClosureVerdict::Undecided`].
pub fn lp_verdict(w: Wrenches<'_>, settings_: &ClosureSettings) -> LpVerdict {
    let Wrenches {
        rows: wrenches,
        dim,
    } = w;
    let m = wrenches.len() / dim;
    let tol = settings_.tolerance();
    if m < dim + 1 {
        return LpVerdict {
            verdict: ClosureVerdict::NotForceClosure(NotClosure::TooFewWrenches {
                count: m,
                needed: dim + 1,
            }),
            margin: None,
            status: LpStatus::Skipped,
        };
    }
    let rank = linear_rank(wrenches, dim, tol);
    // Variables x = (λ_1..λ_m, t). Rows: d + 1 equalities, then m inequalities t − λ_i ≤ 0.
    let (mut rows, mut cols, mut vals) = (vec![], vec![], vec![]);
    push_wrench_columns(wrenches, dim, &mut rows, &mut cols, &mut vals);
    for i in 0..m {
        rows.push(dim);
        cols.push(i);
        vals.push(1.0);
        rows.push(dim + 1 + i);
        cols.push(i);
        vals.push(-1.0);
        rows.push(dim + 1 + i);
        cols.push(m);
        vals.push(1.0);
    }
    let Some((status, t)) = maximize_last(dim, m, rows, cols, vals) else {
        return LpVerdict {
            verdict: ClosureVerdict::Undecided {
                reason: UndecidedReason::Lp {
                    status: LpStatus::SetupFailed,
                },
            },
            margin: None,
            status: LpStatus::SetupFailed,
        };
    };
    if status == SolverStatus::PrimalInfeasible {
        // `t` is free, so the LP is infeasible exactly when no affine combination of the wrenches
        // is the origin: Clarabel's certificate proves the origin lies outside their affine hull
        // (which happens only when that hull is flat), so the grasp is not FC.
        return LpVerdict {
            verdict: ClosureVerdict::NotForceClosure(NotClosure::OriginNotInterior),
            margin: None,
            status: status.into(),
        };
    }
    if status != SolverStatus::Solved {
        return LpVerdict {
            verdict: ClosureVerdict::Undecided {
                reason: UndecidedReason::Lp {
                    status: status.into(),
                },
            },
            margin: None,
            status: status.into(),
        };
    }
    // λ sums to 1, so the margin compares with the tolerance as it is; the wrench scale enters
    // through the equality W λ = 0 being met only to the solver's accuracy.
    let scale = wrench_scale(wrenches);
    let verdict = if rank < dim {
        ClosureVerdict::NotForceClosure(NotClosure::RankDeficient { rank, dim })
    } else if t > tol * scale.max(1.0) {
        ClosureVerdict::ForceClosure
    } else {
        ClosureVerdict::NotForceClosure(NotClosure::OriginNotInterior)
    };
    LpVerdict {
        verdict,
        margin: Some(t),
        status: status.into(),
    }
}

/// The ray quality along a unit direction `u` (conventions §3): maximize `s` s.t. `s·u = W λ`,
/// `1ᵀλ = 1`, `λ ≥ 0`. Along the normal of `F_Q` it equals `Q`; along any direction it is `≥ Q`.
/// `None` when the solver does not report "solved".
pub fn lp_ray_quality(w: Wrenches<'_>, u: &[Real]) -> Option<Real> {
    let Wrenches {
        rows: wrenches,
        dim,
    } = w;
    let m = wrenches.len() / dim;
    let (mut rows, mut cols, mut vals) = (vec![], vec![], vec![]);
    push_wrench_columns(wrenches, dim, &mut rows, &mut cols, &mut vals);
    for (r, &ur) in u.iter().enumerate() {
        if ur != 0.0 {
            rows.push(r);
            cols.push(m);
            vals.push(-ur);
        }
    }
    for i in 0..m {
        rows.push(dim);
        cols.push(i);
        vals.push(1.0);
        rows.push(dim + 1 + i);
        cols.push(i);
        vals.push(-1.0);
    }
    let (status, s) = maximize_last(dim, m, rows, cols, vals)?;
    (status == SolverStatus::Solved).then_some(s)
}

/// The band around the boundary of closure, relative to the largest wrench coordinate, inside
/// which the verdict LP and the hull may disagree (conventions §3, `chaingrasp crosscheck`): a
/// grasp the verdict LP calls not force-closure has `Q` at most this times the largest
/// coordinate.
pub(crate) const LP_BAND: Real = 1e-6;

/// A certified lower bound on the quality `Q`, with no hull: the ray qualities `a_k^±` along the
/// `2d` coordinate directions `±e_k` put the cross-polytope `conv{±a_k e_k}`,
/// `a_k = min(a_k^+, a_k^-)`, inside the hull, and that contains the ball of radius
/// `(Σ_k a_k^-2)^(-1/2)`; so `Q` is at least that. Each ray quality is first shrunk by a relative
/// `1e-6` and an absolute `1e-7 ·` (largest wrench component) against the solver's accuracy.
/// `None` when a solve fails or a ray quality is not positive (then the grasp is not shown FC).
///
/// Each ray quality is solved by a dense simplex method whose answer is checked as a point of the
/// hull (`closure::simplex`), the interior-point solver only where it cannot vouch for one; the
/// checked point's distance from the axis (round-off, below `1e-9` of the largest component) is
/// subtracted from the bound, which therefore stays certified either way.
pub fn lp_quality_lower_bound(w: Wrenches<'_>) -> Option<Real> {
    let scale = wrench_scale(w.rows);
    let dim = w.dim;
    let mut inv2 = 0.0;
    let mut residual: Real = 0.0;
    let mut u = vec![0.0; dim];
    for k in 0..dim {
        let mut a = Real::INFINITY;
        for sign in [1.0, -1.0] {
            let s = match axis_ray_quality(w, k, sign) {
                Some(p) => {
                    residual = residual.max(p.residual);
                    p.s
                }
                None => {
                    u.fill(0.0);
                    u[k] = sign;
                    lp_ray_quality(w, &u)?
                }
            };
            a = a.min(s);
        }
        let a = a * (1.0 - 1e-6) - 1e-7 * scale;
        if !(a > 0.0 && a.is_finite()) {
            return None;
        }
        inv2 += 1.0 / (a * a);
    }
    // Points within `residual` of the axes' points: the ball shrinks by at most that much.
    Some(1.0 / inv2.sqrt() - residual).filter(|q| *q > 0.0)
}

/// The distance of a grasp from closure (conventions §3): `min ‖W λ‖` s.t. `1ᵀλ = 1`, `λ ≥ 0`, a QP;
/// zero for FC grasps. `None` when the solver does not report "solved".
pub fn lp_distance(w: Wrenches<'_>) -> Option<Real> {
    let Wrenches {
        rows: wrenches,
        dim,
    } = w;
    let m = wrenches.len() / dim;
    // ½ λᵀ (WᵀW) λ, upper triangle.
    let (mut pr, mut pc, mut pv) = (vec![], vec![], vec![]);
    for i in 0..m {
        for j in i..m {
            let v: Real = (0..dim)
                .map(|r| wrenches[i * dim + r] * wrenches[j * dim + r])
                .sum();
            if v != 0.0 {
                pr.push(i);
                pc.push(j);
                pv.push(v);
            }
        }
    }
    let p = CscMatrix::new_from_triplets(m, m, pr, pc, pv);
    let (mut rows, mut cols, mut vals) = (vec![], vec![], vec![]);
    for i in 0..m {
        rows.push(0);
        cols.push(i);
        vals.push(1.0);
        rows.push(1 + i);
        cols.push(i);
        vals.push(-1.0);
    }
    let a = CscMatrix::new_from_triplets(1 + m, m, rows, cols, vals);
    let mut b = vec![0.0; 1 + m];
    b[0] = 1.0;
    let q = vec![0.0; m];
    let cones = [
        SupportedConeT::ZeroConeT(1),
        SupportedConeT::NonnegativeConeT(m),
    ];
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings()).ok()?;
    solver.solve();
    if solver.solution.status != SolverStatus::Solved {
        return None;
    }
    let lam = &solver.solution.x;
    let mut v = vec![0.0; dim];
    for i in 0..m {
        for r in 0..dim {
            v[r] += lam[i] * wrenches[i * dim + r];
        }
    }
    Some(v.iter().map(|x| x * x).sum::<Real>().sqrt())
}

/// The verdict LP, and the ray quality along `direction` (for FC grasps, when given) or the QP
/// distance from closure (for grasps that are not FC).
pub fn lp_analysis(
    w: Wrenches<'_>,
    direction: Option<&[Real]>,
    settings: &ClosureSettings,
) -> LpAnalysis {
    let verdict = lp_verdict(w, settings);
    let fc = verdict.verdict.is_force_closure();
    let ray_quality = match (fc, direction) {
        (true, Some(u)) => lp_ray_quality(w, u),
        _ => None,
    };
    let distance = if fc || w.rows.is_empty() {
        None
    } else {
        lp_distance(w)
    };
    LpAnalysis {
        verdict,
        ray_quality,
        distance,
    }
}

#[cfg(test)]
mod tests {
    use super::super::hull::hull_analysis;
    use super::super::test_sets::{flat, octahedron, shifted, square};
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn every_status_is_labelled_by_its_name_in_one_case_style() {
        for s in LpStatus::ALL {
            assert_eq!(s.label(), format!("{s:?}"));
            assert_eq!(s.label().parse::<LpStatus>(), Ok(*s));
        }
    }

    #[test]
    fn an_undecided_lp_verdict_carries_the_typed_status() {
        let setup = ClosureVerdict::Undecided {
            reason: UndecidedReason::Lp {
                status: LpStatus::SetupFailed,
            },
        };
        assert_eq!(setup.to_string(), "undecided (SetupFailed)");
        let almost = ClosureVerdict::Undecided {
            reason: UndecidedReason::Lp {
                status: LpStatus::AlmostSolved,
            },
        };
        assert_eq!(almost.to_string(), "undecided (AlmostSolved)");
        // The hull's reasons read as they did when they were strings.
        let qhull = ClosureVerdict::Undecided {
            reason: UndecidedReason::QhullFailed,
        };
        assert_eq!(
            qhull.to_string(),
            "undecided (Qhull failed on the wrenches and on every perturbation of them)"
        );
    }

    #[test]
    fn the_lp_agrees_with_the_hull_on_sets_around_the_origin_and_finds_q_along_its_normal() {
        let settings = ClosureSettings::default();
        for (w, d, q) in [square(), octahedron()] {
            let v = lp_verdict(Wrenches::new(&w, d), &settings);
            assert_eq!(v.status, LpStatus::Solved);
            assert_eq!(v.verdict, ClosureVerdict::ForceClosure);
            assert!(v.margin.unwrap() > 0.0);
            let h = hull_analysis(Wrenches::new(&w, d), &settings);
            assert_eq!(v.verdict, h.verdict);
            // Along the closest facet's normal the ray quality is Q (conventions §3), to the
            // solver's accuracy.
            let u = &h.facets[h.closest.unwrap()].normal;
            assert_relative_eq!(
                lp_ray_quality(Wrenches::new(&w, d), u).unwrap(),
                q,
                epsilon = 1e-6
            );
            // The certified bound never exceeds Q.
            assert!(lp_quality_lower_bound(Wrenches::new(&w, d)).unwrap() <= q);
        }
    }

    #[test]
    fn the_lp_agrees_with_the_hull_on_sets_on_one_side() {
        let settings = ClosureSettings::default();
        for (w, d) in [shifted(square(), 3.0), shifted(octahedron(), 3.0)] {
            let v = lp_verdict(Wrenches::new(&w, d), &settings);
            assert!(matches!(v.verdict, ClosureVerdict::NotForceClosure(_)));
            assert_eq!(
                v.verdict.is_force_closure(),
                hull_analysis(Wrenches::new(&w, d), &settings)
                    .verdict
                    .is_force_closure()
            );
            // Their distance from closure: the square's nearest point (2, 0) is 2 away, the
            // octahedron's (1, 0, 0) is 1 away.
            let dist = lp_distance(Wrenches::new(&w, d)).unwrap();
            assert_relative_eq!(dist, if d == 2 { 2.0 } else { 1.0 }, epsilon = 1e-6);
        }
    }

    #[test]
    fn a_flat_set_is_not_fc_by_rank_never_a_panic() {
        let (w, d) = flat();
        let v = lp_verdict(Wrenches::new(&w, d), &ClosureSettings::default());
        assert!(matches!(
            v.verdict,
            ClosureVerdict::NotForceClosure(NotClosure::RankDeficient { rank: 2, dim: 3 })
        ));
    }
}
