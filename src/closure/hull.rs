use super::lp::{lp_quality_lower_bound, lp_verdict};
use super::{affine_rank, linear_rank, wrench_scale, ClosureSettings, ClosureVerdict, NotClosure};
use crate::math::Real;

/// One facet of the hull of the primitive wrenches: `{ w : normal · w = offset }`, with the hull
/// on the side `normal · w ≤ offset`.
#[derive(Clone, Debug, PartialEq)]
pub struct Facet {
    /// Unit outer normal `u_v`.
    pub normal: Vec<Real>,
    /// Signed distance of the facet's hyperplane from the origin (positive when the origin is
    /// on the hull's side).
    pub offset: Real,
    /// The primitive wrenches (row indices of the input) that are vertices of this facet.
    pub wrenches: Vec<usize>,
}

/// The result of the hull test.
#[derive(Clone, Debug, PartialEq)]
pub struct HullAnalysis {
    /// The verdict.
    pub verdict: ClosureVerdict,
    /// The linear rank of `W_p`.
    pub rank: usize,
    /// `min_v offset_v`: the quality `Q` when FC (distance to the closest facet `F_Q`); zero or
    /// negative otherwise; `None` when no hull could be built. With [`HullMethod::LpBound`]: a
    /// certified lower bound on `Q` for FC grasps, `None` otherwise.
    pub quality: Option<Real>,
    /// The hull's facets (empty when no hull could be built).
    pub facets: Vec<Facet>,
    /// The index of the closest facet `F_Q` in `facets`.
    pub closest: Option<usize>,
    /// Per input wrench: whether it is a vertex of the hull.
    pub is_vertex: Vec<bool>,
    /// How the answer was found.
    pub method: HullMethod,
    /// The largest change made to any coordinate of the wrenches before Qhull built the hull: 0
    /// for the wrenches as given; positive when Qhull failed on them (a precision or topology
    /// error on degenerate input, common above a dozen dimensions) and succeeded on a
    /// deterministic perturbation of them ([`hull_analysis`]). Then `quality` has been lowered
    /// by the most the perturbation can move a support value, so it stays a lower bound on `Q`.
    pub joggle: Real,
}

/// How [`hull_analysis`] answered.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HullMethod {
    /// The hull, built with Qhull: facets, exact `Q`.
    Qhull,
    /// No hull (the dimension is above [`ClosureSettings::max_hull_dim`], or asked for): the
    /// verdict LP decides, `quality` is a certified **lower bound** on `Q`
    /// ([`crate::closure::lp_quality_lower_bound`]), and there are no facets.
    LpBound,
}

crate::labels::labelled_enum!(HullMethod, "closure method", {
    Qhull => "qhull",
    LpBound => "lp-bound",
});

impl HullAnalysis {
    fn without_hull(verdict: ClosureVerdict, rank: usize, m: usize) -> HullAnalysis {
        HullAnalysis {
            verdict,
            rank,
            quality: None,
            facets: vec![],
            closest: None,
            is_vertex: vec![false; m],
            method: HullMethod::Qhull,
            joggle: 0.0,
        }
    }
}

/// The closure test without a hull ([`HullMethod::LpBound`]): the rank check and the verdict LP
/// decide; for FC grasps `quality` is [`lp_quality_lower_bound`] (`≤ Q`, certified), never more;
/// no facets. [`hull_analysis`] answers this way above [`ClosureSettings::max_hull_dim`].
pub fn hull_free_analysis(
    wrenches: &[Real],
    dim: usize,
    settings: &ClosureSettings,
) -> HullAnalysis {
    let m = wrenches.len() / dim;
    let tol = settings.tolerance();
    let rank = linear_rank(wrenches, dim, tol);
    let lp = lp_verdict(wrenches, dim, settings);
    let quality = if lp.verdict.is_force_closure() {
        lp_quality_lower_bound(wrenches, dim)
    } else {
        None
    };
    let verdict = match (lp.verdict, quality) {
        // FC needs its certified quality too: without it the grasp is undecided, never FC.
        (ClosureVerdict::ForceClosure, Some(q)) if q > 0.0 => ClosureVerdict::ForceClosure,
        (ClosureVerdict::ForceClosure, _) => ClosureVerdict::Undecided {
            status: "no certified quality bound".into(),
        },
        (v, _) => v,
    };
    HullAnalysis {
        verdict,
        rank,
        quality,
        facets: vec![],
        closest: None,
        is_vertex: vec![false; m],
        method: HullMethod::LpBound,
        joggle: 0.0,
    }
}

/// The hull test of conventions §3: rank check, then the convex hull of the primitive wrenches
/// (rows of `wrenches`, each of length `dim`) with Qhull.
///
/// FC iff the rank is full and every facet lies farther than the tolerance from the origin on the
/// far side; `Q = min_v offset_v`. Degenerate input is "not FC", never a panic.
pub fn hull_analysis(wrenches: &[Real], dim: usize, settings: &ClosureSettings) -> HullAnalysis {
    assert!(
        dim > 0 && wrenches.len().is_multiple_of(dim),
        "wrenches must be rows of length dim"
    );
    if dim > settings.max_hull_dim() {
        return hull_free_analysis(wrenches, dim, settings);
    }
    let m = wrenches.len() / dim;
    let tol = settings.tolerance();
    let rank = linear_rank(wrenches, dim, tol);
    if m < dim + 1 {
        let v = ClosureVerdict::NotForceClosure(NotClosure::TooFewWrenches {
            count: m,
            needed: dim + 1,
        });
        return HullAnalysis::without_hull(v, rank, m);
    }
    let arank = affine_rank(wrenches, dim, tol);
    if rank < dim || arank < dim {
        let v = ClosureVerdict::NotForceClosure(NotClosure::RankDeficient {
            rank: rank.min(arank),
            dim,
        });
        return HullAnalysis::without_hull(v, rank, m);
    }
    if wrenches.iter().any(|x| !x.is_finite()) {
        let v = ClosureVerdict::Undecided {
            status: "non-finite wrench".into(),
        };
        return HullAnalysis::without_hull(v, rank, m);
    }
    let Some((qh, joggle)) = build_or_joggle(wrenches, dim) else {
        let v = ClosureVerdict::Undecided {
            status: "Qhull failed on the wrenches and on every perturbation of them".into(),
        };
        return HullAnalysis::without_hull(v, rank, m);
    };
    let mut facets = Vec::new();
    let mut is_vertex = vec![false; m];
    for f in qh.facets() {
        let Some(normal) = f.normal() else { continue };
        let mut ws: Vec<usize> = f
            .vertices()
            .map(|vs| vs.iter().filter_map(|v| v.index(&qh)).collect())
            .unwrap_or_default();
        ws.sort_unstable();
        for &w in &ws {
            if w < m {
                is_vertex[w] = true;
            }
        }
        facets.push(Facet {
            normal: normal.to_vec(),
            offset: -f.offset(),
            wrenches: ws,
        });
    }
    release_short_memory(&qh);
    if facets.is_empty() {
        let v = ClosureVerdict::Undecided {
            status: "Qhull returned no facets".into(),
        };
        return HullAnalysis::without_hull(v, rank, m);
    }
    let (closest, q) = facets
        .iter()
        .enumerate()
        .map(|(k, f)| (k, f.offset))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("facets is not empty");
    // Each row moved by at most `joggle·√dim`, and so did every support value.
    let q = q - joggle * (dim as Real).sqrt();
    let scale = wrench_scale(wrenches);
    let verdict = if q > tol * scale {
        ClosureVerdict::ForceClosure
    } else {
        ClosureVerdict::NotForceClosure(NotClosure::OriginNotInterior)
    };
    HullAnalysis {
        verdict,
        rank,
        quality: Some(q),
        facets,
        closest: Some(closest),
        is_vertex,
        method: HullMethod::Qhull,
        joggle,
    }
}

/// Relative sizes of the perturbations tried when Qhull fails on the wrenches as given, as
/// Qhull's own option `QJ` does, but seeded so that a grasp always gets the same hull.
const JOGGLES: [Real; 3] = [1e-11, 1e-9, 1e-7];

/// Qhull's hull of the rows of `wrenches`, and the largest coordinate change made first (0: none).
/// Full-rank input Qhull cannot triangulate as given (precision and topology errors such as
/// QH6271 on rows that lie on many common hyperplanes, as a long chain's do) is perturbed by a
/// seeded uniform noise of [`JOGGLES`] times the largest coordinate, and built again. `None` when
/// every try fails.
fn build_or_joggle(wrenches: &[Real], dim: usize) -> Option<(qhull::Qh<'static>, Real)> {
    use rand::{Rng, SeedableRng};
    let build = |w: Vec<Real>| qhull::Qh::builder().compute(true).build_managed(dim, w);
    if let Ok(qh) = build(wrenches.to_vec()) {
        return Some((qh, 0.0));
    }
    let scale = wrench_scale(wrenches);
    JOGGLES.iter().find_map(|&rel| {
        let size = rel * scale;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x5eed_1e57);
        let w = wrenches
            .iter()
            .map(|x| x + size * rng.random_range(-1.0..=1.0))
            .collect();
        build(w).ok().map(|qh| (qh, size))
    })
}

/// Frees the memory Qhull keeps in its own short-memory pools, which the `qhull` crate's drop
/// leaves allocated (it calls `qh_freeqhull(qh, !qh_ALL)` without the `qh_memfreeshort` that
/// Qhull's documentation pairs with it): about 13 kB a hull, so a region search of thousands of
/// hulls, or a long experiment in one process, would otherwise grow by gigabytes.
///
/// This is the one `unsafe` block of the library. It is sound because it runs Qhull's own
/// documented shutdown sequence on a live `qhT` whose facets the caller has finished reading;
/// the crate's drop then calls `qh_freeqhull` again on the cleared structure, where every list
/// is empty and every buffer pointer is null, which Qhull's free routines accept.
#[allow(unsafe_code)]
fn release_short_memory(qh: &qhull::Qh<'_>) {
    use qhull::sys;
    let (mut curlong, mut totlong) = (0, 0);
    // SAFETY: see the doc comment; `qh` is alive and no facet or vertex of it is used after this.
    unsafe {
        let raw = qhull::Qh::raw_ptr(qh);
        sys::qh_freeqhull(raw, !sys::qh_ALL);
        sys::qh_memfreeshort(raw, &mut curlong, &mut totlong);
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_sets::{flat, octahedron, shifted, square};
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn sets_around_the_origin_are_fc_with_the_known_quality() {
        for (w, d, q) in [square(), octahedron()] {
            let h = hull_analysis(&w, d, &ClosureSettings::default());
            assert_eq!(h.verdict, ClosureVerdict::ForceClosure);
            assert_eq!(h.method, HullMethod::Qhull);
            assert_eq!(h.rank, d);
            assert_relative_eq!(h.quality.unwrap(), q, epsilon = 1e-12);
            let closest = &h.facets[h.closest.unwrap()];
            assert_relative_eq!(closest.offset, q, epsilon = 1e-12);
            // Every facet normal is a unit vector and every facet is at least Q away.
            for f in &h.facets {
                let n2: Real = f.normal.iter().map(|x| x * x).sum();
                assert_relative_eq!(n2, 1.0, epsilon = 1e-12);
                assert!(f.offset >= q - 1e-12);
            }
        }
        // The square's edge midpoint (1, 0) lies on a facet but is no vertex.
        let (w, d, _) = square();
        let h = hull_analysis(&w, d, &ClosureSettings::default());
        assert_eq!(h.is_vertex, vec![true, true, true, true, false]);
    }

    #[test]
    fn sets_on_one_side_of_the_origin_are_not_fc() {
        for (w, d) in [shifted(square(), 3.0), shifted(octahedron(), 3.0)] {
            let h = hull_analysis(&w, d, &ClosureSettings::default());
            assert_eq!(
                h.verdict,
                ClosureVerdict::NotForceClosure(NotClosure::OriginNotInterior)
            );
            // The closest facet is on the far side of the origin: a negative offset.
            assert!(h.quality.unwrap() < 0.0);
        }
    }

    #[test]
    fn a_flat_set_is_not_fc_by_rank_never_a_panic() {
        let (w, d) = flat();
        let h = hull_analysis(&w, d, &ClosureSettings::default());
        assert!(matches!(
            h.verdict,
            ClosureVerdict::NotForceClosure(NotClosure::RankDeficient { rank: 2, dim: 3 })
        ));
        assert_eq!(h.quality, None);
        assert!(h.facets.is_empty());
        // Too few rows for the dimension: not FC either, before any hull.
        let h = hull_analysis(&w[..9], d, &ClosureSettings::default());
        assert!(matches!(
            h.verdict,
            ClosureVerdict::NotForceClosure(NotClosure::TooFewWrenches {
                count: 3,
                needed: 4
            })
        ));
    }
}
