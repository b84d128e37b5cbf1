//! Hull versus LP on random grasps: the two force-closure tests must agree (conventions §3).

use crate::closure::Wrenches;
use crate::closure::{hull_analysis, lp_ray_quality, lp_verdict, ClosureSettings, ClosureVerdict};
use crate::math::Real;
use crate::surface::{ContactSurface, ContactWrenches};
use crate::synthesis::ContactPlan;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The band around the boundary of closure inside which the two methods may disagree: a grasp
/// whose hull quality `|Q|` (signed distance of the closest facet) is below `BAND` times the
/// largest wrench component is "on the boundary" to within round-off.
pub(crate) const BAND: Real = crate::closure::LP_BAND;

/// Counts of a crosscheck.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct CrosscheckCounts {
    /// Grasps drawn.
    pub samples: usize,
    /// The width of the band of round-off around `Q = 0`, relative to the largest wrench
    /// component, inside which a disagreement is expected.
    pub band: Real,
    /// FC by both.
    pub both_fc: usize,
    /// Not FC by both.
    pub both_not_fc: usize,
    /// Disagreements with `|Q|` inside the band.
    pub disagree_in_band: usize,
    /// Disagreements outside the band (must be zero).
    pub disagree_outside_band: usize,
    /// LP runs that did not solve.
    pub lp_undecided: usize,
    /// The solver statuses of those runs, with the hull's verdict: `(status, hull_fc) → count`.
    pub undecided_statuses: std::collections::BTreeMap<String, usize>,
    /// The largest `|ray quality − Q| / max(1, Q)` over FC grasps.
    pub worst_quality_mismatch: Real,
}

/// Draws `samples` grasps uniformly from `Ω` following a contact plan and decides each by hull and by
/// LP; for FC grasps also compares the LP ray quality along the closest facet's normal with `Q`.
pub fn crosscheck<S, W>(
    table: &W,
    boundary: &S,
    plan: &ContactPlan,
    samples: usize,
    seed: u64,
    settings: &ClosureSettings,
) -> CrosscheckCounts
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches + ?Sized,
{
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let slots = plan.slots();
    let d = table.dim();
    let mut c = CrosscheckCounts {
        samples,
        band: BAND,
        ..Default::default()
    };
    for _ in 0..samples {
        let g: Vec<usize> = slots
            .iter()
            .map(|&b| rng.random_range(boundary.body_range(b)))
            .collect();
        let w = table.grasp_primitives(&g);
        let h = hull_analysis(Wrenches::new(&w, d), settings);
        let lp = lp_verdict(Wrenches::new(&w, d), settings);
        if matches!(lp.verdict, ClosureVerdict::Undecided { .. }) {
            c.lp_undecided += 1;
            let key = format!(
                "{} (hull: {}, Q = {:.3e})",
                lp.status,
                h.verdict.label(),
                h.quality.unwrap_or(Real::NAN)
            );
            *c.undecided_statuses.entry(key).or_default() += 1;
            continue;
        }
        let (hf, lf) = (h.verdict.is_force_closure(), lp.verdict.is_force_closure());
        let scale = w.iter().fold(0.0_f64, |m, x| m.max(x.abs())).max(1e-300);
        let in_band = h.quality.is_none_or(|q| q.abs() <= BAND * scale);
        match (hf, lf) {
            (true, true) => c.both_fc += 1,
            (false, false) => c.both_not_fc += 1,
            _ if in_band => c.disagree_in_band += 1,
            _ => c.disagree_outside_band += 1,
        }
        if hf && lf {
            if let (Some(k), Some(q)) = (h.closest, h.quality) {
                if let Some(rq) = lp_ray_quality(Wrenches::new(&w, d), &h.facets[k].normal) {
                    c.worst_quality_mismatch =
                        c.worst_quality_mismatch.max((rq - q).abs() / q.max(1.0));
                }
            }
        }
    }
    c
}
