//! The sampling check of the regions' guarantee (conventions §5): grasps drawn from the regions,
//! each decided by the hull test.

use super::region::ContactRegion;
use crate::closure::{hull_analysis, ClosureSettings, Wrenches};
use crate::math::Real;
use crate::surface::ContactWrenches;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The outcome of [`verify_regions`].
#[derive(Clone, Debug, PartialEq)]
pub struct Verification {
    /// Grasps sampled.
    pub samples: usize,
    /// Sampled grasps that were not FC with quality `≥ q_min`.
    pub violations: usize,
    /// The smallest quality met (over all samples).
    pub min_quality: Real,
    /// Sampled grasps the hull-free test ([`crate::closure::HullMethod::LpBound`], long chains)
    /// could neither confirm nor refute: the verdict LP says FC but the certified quality bound
    /// is below `q_min` (the true quality may still be above it). Always 0 with the hull.
    pub undecided: usize,
}

/// Samples `samples` grasps with one point drawn uniformly from every region and checks each with
/// the hull test: every one must be FC with quality `≥ q_min` (up to a relative round-off of
/// `1e-9`). Without a hull (long chains, or a sample whose hull Qhull cannot build) a sample counts
/// as a violation only when the verdict LP says it is not FC; one whose quality bound falls short
/// of `q_min` is `undecided`.
pub fn verify_regions<W: ContactWrenches + ?Sized>(
    table: &W,
    regions: &[ContactRegion],
    min_quality: Real,
    samples: usize,
    seed: u64,
    settings: &ClosureSettings,
) -> Verification {
    verify_regions_observed(
        table,
        regions,
        min_quality,
        samples,
        seed,
        settings,
        &mut |_| {},
    )
}

/// [`verify_regions`], calling `done(k)` after the `k`-th sample so that a front end can show
/// progress (the library itself never prints).
pub(crate) fn verify_regions_observed<W: ContactWrenches + ?Sized>(
    table: &W,
    regions: &[ContactRegion],
    min_quality: Real,
    samples: usize,
    seed: u64,
    settings: &ClosureSettings,
    done: &mut dyn FnMut(usize),
) -> Verification {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x9e37_79b9_7f4a_7c15);
    let mut violations = 0;
    let mut undecided = 0;
    let mut worst = Real::INFINITY;
    let slack = 1e-9 * min_quality.abs().max(1e-12);
    for k in 0..samples {
        let g: Vec<usize> = regions
            .iter()
            .map(|r| r.indices[rng.random_range(0..r.indices.len())])
            .collect();
        let w = table.grasp_primitives(&g);
        let mut h = hull_analysis(Wrenches::new(&w, table.dim()), settings);
        if h.quality.is_none() && h.method == crate::closure::HullMethod::Qhull {
            // Qhull could not build the hull (a precision error on thin bodies, or a flat hull):
            // the LP decides that sample instead, as above the hull dimension.
            h = crate::closure::hull_free_analysis(Wrenches::new(&w, table.dim()), settings);
        }
        let q = h.quality.unwrap_or(Real::NEG_INFINITY);
        worst = worst.min(q);
        let short = !h.verdict.is_force_closure() || q < min_quality - slack;
        if h.method == crate::closure::HullMethod::LpBound {
            // Only a "not FC" verdict proves a violation; a low bound proves nothing.
            if matches!(
                h.verdict,
                crate::closure::ClosureVerdict::NotForceClosure(_)
            ) {
                violations += 1;
            } else if short {
                undecided += 1;
            }
        } else if short {
            violations += 1;
        }
        done(k + 1);
    }
    Verification {
        samples,
        violations,
        min_quality: worst,
        undecided,
    }
}
