//! Algorithm 2 (paper Section V): independent contact regions around a force-closure grasp, and
//! the sampling check of their guarantee (NOTES.md §5).

use crate::closure::{hull_analysis, ClosureSettings, HullAnalysis};
use crate::math::Real;
use crate::model::Boundary;
use crate::wrench::WrenchTable;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Which test admits a neighbouring point into a region (NOTES.md §5).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RegionRule {
    /// Algorithm 2 as printed: one of the point's primitive wrenches lies beyond every `H'_v`
    /// over the facets of **both** old primitives.
    Paper,
    /// Per primitive (Roa & Suárez): for each old primitive that is a hull vertex, one new
    /// primitive lies beyond the `H'_v` of that primitive's facets. Never smaller regions.
    Primitive,
}

impl RegionRule {
    /// `paper` or `primitive`.
    pub fn label(&self) -> &'static str {
        match self {
            RegionRule::Paper => "paper",
            RegionRule::Primitive => "primitive",
        }
    }
}

/// One region per contact: global indices into `Ω`, the contact's own point first.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactRegion {
    /// The contact (index into the grasp).
    pub contact: usize,
    /// The body the region lies on.
    pub body: usize,
    /// Global indices into `Ω`, in flood-fill order, starting with the contact's own point.
    pub indices: Vec<usize>,
}

/// The search zone `S` of one contact: a list of constraint sets, each a list of facets `(u_v)`;
/// a point is admitted when, for every set, one of its primitives satisfies `u_v · w ≥ q_min` for
/// all facets of the set.
struct Zone {
    sets: Vec<Vec<usize>>,
}

/// Computes the ICRs of an FC grasp (Algorithm 2).
///
/// `hull` must be the hull analysis of the grasp's primitive wrenches and be FC;
/// `min_quality` is `q_min` (the paper's choice is `Q`; `0 < q_min ≤ Q`). Any choice of one point
/// per region is then FC with quality `≥ q_min` (NOTES.md §5).
pub fn contact_regions(
    table: &WrenchTable,
    boundary: &Boundary,
    grasp: &[usize],
    hull: &HullAnalysis,
    rule: RegionRule,
    min_quality: Real,
) -> Vec<ContactRegion> {
    let per = table.primitives_per_point();
    let d = table.dim();
    // Facets incident to each primitive row.
    let mut incident: Vec<Vec<usize>> = vec![Vec::new(); grasp.len() * per];
    for (v, f) in hull.facets.iter().enumerate() {
        for &r in &f.wrenches {
            if r < incident.len() {
                incident[r].push(v);
            }
        }
    }
    let mut out = Vec::with_capacity(grasp.len());
    for (k, &start) in grasp.iter().enumerate() {
        let rows: Vec<usize> = (0..per)
            .map(|c| k * per + c)
            .filter(|&r| hull.is_vertex[r])
            .collect();
        let zone = match rule {
            RegionRule::Paper => {
                let mut all: Vec<usize> = rows
                    .iter()
                    .flat_map(|&r| incident[r].iter().copied())
                    .collect();
                all.sort_unstable();
                all.dedup();
                Zone { sets: vec![all] }
            }
            RegionRule::Primitive => Zone {
                sets: rows.iter().map(|&r| incident[r].clone()).collect(),
            },
        };
        let admits = |i: usize| -> bool {
            zone.sets.iter().all(|set| {
                (0..per).any(|c| {
                    let w = table.primitive(i, c);
                    set.iter().all(|&v| {
                        let u = &hull.facets[v].normal;
                        (0..d).map(|j| u[j] * w[j]).sum::<Real>() >= min_quality
                    })
                })
            })
        };
        let body = boundary.points()[start].body;
        let mut seen = vec![false; boundary.len()];
        seen[start] = true;
        let mut indices = vec![start];
        let mut open = 0;
        while open < indices.len() {
            let u = indices[open];
            open += 1;
            for s in boundary.points()[u].neighbors.into_iter().flatten() {
                if !seen[s] {
                    seen[s] = true;
                    if admits(s) {
                        indices.push(s);
                    }
                }
            }
        }
        out.push(ContactRegion {
            contact: k,
            body,
            indices,
        });
    }
    out
}

/// The outcome of [`verify_regions`].
#[derive(Clone, Debug, PartialEq)]
pub struct Verification {
    /// Grasps sampled.
    pub samples: usize,
    /// Sampled grasps that were not FC with quality `≥ q_min`.
    pub violations: usize,
    /// The smallest quality met (over all samples).
    pub min_quality: Real,
}

/// Samples `samples` grasps with one point drawn uniformly from every region and checks each with
/// the hull test: every one must be FC with quality `≥ q_min` (up to a relative round-off of
/// `1e-9`).
pub fn verify_regions(
    table: &WrenchTable,
    regions: &[ContactRegion],
    min_quality: Real,
    samples: usize,
    seed: u64,
    settings: &ClosureSettings,
) -> Verification {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x9e37_79b9_7f4a_7c15);
    let mut violations = 0;
    let mut worst = Real::INFINITY;
    let slack = 1e-9 * min_quality.abs().max(1e-12);
    for _ in 0..samples {
        let g: Vec<usize> = regions
            .iter()
            .map(|r| r.indices[rng.random_range(0..r.indices.len())])
            .collect();
        let h = hull_analysis(&table.grasp_primitives(&g), table.dim(), settings);
        let q = h.quality.unwrap_or(Real::NEG_INFINITY);
        worst = worst.min(q);
        if !h.verdict.is_force_closure() || q < min_quality - slack {
            violations += 1;
        }
    }
    Verification {
        samples,
        violations,
        min_quality: worst,
    }
}

/// The arc length of a region: the sum of distances between neighbouring points both in it.
pub fn region_arc_length(boundary: &Boundary, region: &ContactRegion) -> Real {
    let mut inside = std::collections::HashSet::new();
    inside.extend(region.indices.iter().copied());
    let pts = boundary.points();
    region
        .indices
        .iter()
        .filter_map(|&i| {
            let next = pts[i].neighbors[1]?;
            inside
                .contains(&next)
                .then(|| (pts[next].position - pts[i].position).norm())
        })
        .sum::<Real>()
        // An empty f64 sum is -0.0; a one-point region has length +0.
        + 0.0
}
