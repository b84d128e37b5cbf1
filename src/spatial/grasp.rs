//! A given spatial grasp decided by the hull and by the LP, with its quality (docs/spatial.md §4),
//! and the automatic contact count (§5). The verdicts are the `closure` module's.

use super::error::SpatialError;
use super::model::SpatialModel;
use super::surface::SurfaceSamples;
use super::wrench::PrimitiveTable;
use crate::closure::Wrenches;
use crate::closure::{
    hull_analysis_within, hull_free_analysis, lp_verdict, ClosureSettings, HullAnalysis,
    HullMethod, HullOverBudget, LpVerdict,
};
use crate::math::Real;

/// The facet budget above which the hull is not enumerated (the planar region search's
/// `whole_hull_facets`).
pub const DEFAULT_MAX_FACETS: usize = 10_000;

/// The largest dimension in which a spatial model's hull is built (the spatial default of
/// [`ClosureSettings::max_hull_dim`], 10 in the plane): a contact brings `m = 8` rows where a
/// planar one brings 2, so the hulls of the searches' grasps reach thousands of facets at
/// `d = 7–8` and pass the budget from `d = 9` on (docs/spatial.md §4, §15); there every figure is
/// the LP's (`lp-bound`), and Algorithm 1 redraws where it has no facets to steer by.
pub const DEFAULT_MAX_HULL_DIM: usize = 8;

/// The most rows a grasp of a spatial analysis may have for its searches to build hulls (the
/// contacts times the pyramid's edges; the searches' own hull takes up to 64 rows,
/// `closure::small_hull`): past it every grasp of the analysis is decided without the hull, as
/// above [`DEFAULT_MAX_HULL_DIM`]. A pyramid's rows lie on one plane of the wrench space, so
/// Qhull merges facets through them, and the merging grows with the edges: Algorithm 1 on a
/// one-joint box took 1.5 s with 12 edges, 3.3 s with 16 (64 rows) and more than two minutes
/// with 24 (96 rows) before this limit (docs/spatial.md §15).
pub const MAX_HULL_ROWS: usize = 64;

/// A grasp's verdicts: the hull's (or, past the facet budget, the LP-bound analysis's) and the
/// verdict LP's, on the same rows.
#[derive(Clone, Debug)]
pub struct GraspDecision {
    /// The hull test; `method` is [`HullMethod::LpBound`] when the hull was over the budget.
    pub hull: HullAnalysis,
    /// Why the hull was not enumerated, when it was over the budget (`None` when it was built,
    /// or not tried because the dimension is above [`ClosureSettings::max_hull_dim`]).
    pub over_budget: Option<HullOverBudget>,
    /// The verdict LP.
    pub lp: LpVerdict,
    /// The wrench space's dimension.
    pub dim: usize,
}

impl GraspDecision {
    /// Whether the grasp is force-closure, by the method that decided ([`Self::method`]).
    pub fn is_force_closure(&self) -> bool {
        self.hull.verdict.is_force_closure()
    }

    /// `Q` when force-closure: exact with the hull, a certified lower bound with the LP.
    pub fn quality(&self) -> Option<Real> {
        self.is_force_closure()
            .then_some(self.hull.quality)
            .flatten()
    }

    /// Which method gave the verdict and `Q`.
    pub fn method(&self) -> HullMethod {
        self.hull.method
    }

    /// Whether the hull (or LP-bound) verdict and the verdict LP agree.
    pub fn methods_agree(&self) -> bool {
        self.hull.verdict.is_force_closure() == self.lp.verdict.is_force_closure()
    }
}

/// Decides the grasp of samples `contacts` (global sample indices) of `table` by the hull within
/// `max_facets` facets and by the LP (docs/spatial.md §4). Above
/// [`ClosureSettings::max_hull_dim`], or past the budget, the hull-free analysis
/// ([`hull_free_analysis`]) gives the verdict and a certified lower bound on `Q`.
pub fn decide_grasp(
    table: &PrimitiveTable,
    contacts: &[usize],
    settings: &ClosureSettings,
    max_facets: usize,
) -> Result<GraspDecision, SpatialError> {
    let n = table.points.len();
    if let Some(bad) = contacts.iter().find(|&&i| i >= n) {
        return Err(SpatialError::setting(
            "contact",
            bad,
            &format!("there are {n} samples"),
        ));
    }
    if contacts.is_empty() {
        return Err(SpatialError::setting(
            "contacts",
            0,
            "a grasp needs at least one contact",
        ));
    }
    let rows = table.grasp_rows(contacts);
    // Above `max_hull_dim` even finding out that a hull is over the budget costs seconds of
    // partial builds (17 s for 25 contacts in 18-D), so the LP decides there at once, as the
    // planar hull test does.
    let (hull, over_budget) = if table.dim > settings.max_hull_dim() {
        (
            hull_free_analysis(Wrenches::new(&rows, table.dim), settings),
            None,
        )
    } else {
        match hull_analysis_within(Wrenches::new(&rows, table.dim), settings, max_facets) {
            Ok(h) => (h, None),
            Err(over) => (
                hull_free_analysis(Wrenches::new(&rows, table.dim), settings),
                Some(over),
            ),
        }
    };
    Ok(GraspDecision {
        hull,
        over_budget,
        lp: lp_verdict(Wrenches::new(&rows, table.dim), settings),
        dim: table.dim,
    })
}

/// The global indices of `(body, index)` contacts; an unknown body or index is an error naming it.
pub fn contact_indices(
    samples: &SurfaceSamples,
    contacts: &[(usize, usize)],
) -> Result<Vec<usize>, SpatialError> {
    contacts
        .iter()
        .map(|&(b, i)| {
            samples.global(b, i).ok_or_else(|| {
                SpatialError::setting(
                    "contact",
                    format!("{b}:{i}"),
                    "no such body or sample index on that body",
                )
            })
        })
        .collect()
}

/// `--contacts auto` for a spatial model (docs/spatial.md §5): contacts per body. Two on every
/// end body (a leaf, or a root with one child), one on every other body, then one more on each
/// body in order, root first, until there are at least `⌈(d + 1)/3⌉ + 1`.
pub fn auto_contacts(model: &SpatialModel) -> Vec<usize> {
    let n = model.bodies.len();
    let mut degree = vec![0usize; n];
    for j in &model.joints {
        degree[j.parent] += 1;
        degree[j.child] += 1;
    }
    let mut counts: Vec<usize> = degree.iter().map(|&d| if d <= 1 { 2 } else { 1 }).collect();
    let need = (model.wrench_dim() + 1).div_ceil(3) + 1;
    let mut b = 0;
    while counts.iter().sum::<usize>() < need {
        counts[b] += 1;
        b = (b + 1) % n;
    }
    counts
}
