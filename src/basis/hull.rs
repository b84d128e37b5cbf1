//! The hull of a sub-polytope basis `S` of a grasp's primitive wrenches, and the regions that
//! follow its facets (`docs/regions.md` §2).

use crate::closure::Wrenches;
use crate::closure::{
    hull_analysis, small_hull_growing, ClosureSettings, ClosureVerdict, FlatHull, GrowingHull,
    HullAnalysis,
};
use crate::math::Real;
use crate::regions::{facet_regions, ContactRegion, EarlyStop, RegionRule};
use crate::surface::{ContactSurface, ContactWrenches};

/// A sub-polytope `P = conv(S)` of a grasp's primitive wrenches (docs/conventions.md §5, `docs/regions.md`
/// §2): `rows` are grasp primitive rows (`r = k·primitives_per_point + c`, contact `k`,
/// primitive `c`), sorted and distinct, and `hull` is the hull analysis of exactly those rows, in
/// that order, so that a facet's `wrenches` index into `rows`.
#[derive(Clone, Debug, PartialEq)]
pub struct RegionBasis {
    /// The grasp primitive rows in `S`, sorted.
    pub rows: Vec<usize>,
    /// The hull analysis of the rows of `S` (facet vertex indices are positions in `rows`).
    pub hull: HullAnalysis,
}

impl RegionBasis {
    /// `Q(P)`: the distance from the origin to the closest facet of `conv(S)` (`None` without
    /// a hull). The regions of [`subpolytope_regions`] guarantee `q_min` only when this is `≥ q_min`.
    pub fn quality(&self) -> Option<Real> {
        let h = &self.hull;
        basis_quality(&h.verdict, h.facets.len(), h.quality)
    }
    /// The facet count of `conv(S)`.
    pub fn facet_count(&self) -> usize {
        self.hull.facets.len()
    }
    /// Per grasp row (of a grasp with `rows_total` primitive rows): whether it is a vertex of
    /// `conv(S)`, i.e. whether it constrains its contact's region.
    pub fn constrained_rows(&self, rows_total: usize) -> Vec<bool> {
        constrained_rows(&self.rows, &self.hull.is_vertex, rows_total)
    }
}

/// A [`RegionBasis`] with its hull flat: the region search's many bases, of which it keeps one.
#[derive(Clone, Debug)]
pub(crate) struct FlatBasis {
    /// [`RegionBasis::rows`].
    pub(crate) rows: Vec<usize>,
    /// [`RegionBasis::hull`], flat.
    pub(crate) hull: FlatHull,
}

impl FlatBasis {
    /// The same basis with its hull as a [`HullAnalysis`].
    pub(crate) fn into_basis(self) -> RegionBasis {
        RegionBasis {
            hull: self.hull.to_analysis(),
            rows: self.rows,
        }
    }
}

/// The hull of the grasp primitive rows `rows` (sorted, distinct): the [`RegionBasis`] of
/// `S = rows`, built with Qhull in any dimension (keep `S` small above a dozen dimensions). With
/// every row it is the grasp's own hull (conventions §5 is the case `S` = all).
pub fn basis_hull<W: ContactWrenches + ?Sized>(
    table: &W,
    grasp: &[usize],
    rows: &[usize],
    settings: &ClosureSettings,
) -> RegionBasis {
    basis_hull_by(table, grasp, rows, settings, qhull_flat).into_basis()
}

/// A hull test with [`hull_analysis`]'s arguments and a flat answer: Qhull's ([`qhull_flat`]), or
/// the small hull's ([`crate::closure::small_hull_flat`]).
pub(crate) type HullFn = fn(Wrenches<'_>, &ClosureSettings) -> FlatHull;

/// [`hull_analysis`] (Qhull), flat.
pub(crate) fn qhull_flat(w: Wrenches<'_>, settings: &ClosureSettings) -> FlatHull {
    FlatHull::from_analysis(&hull_analysis(w, settings))
}

/// [`basis_hull`] with the hull built by `hull`.
pub(crate) fn basis_hull_by<W: ContactWrenches + ?Sized>(
    table: &W,
    grasp: &[usize],
    rows: &[usize],
    settings: &ClosureSettings,
    hull: HullFn,
) -> FlatBasis {
    let d = table.dim();
    let per = table.primitives_per_point();
    let mut w = Vec::with_capacity(rows.len() * d);
    for &r in rows {
        w.extend_from_slice(table.primitive(grasp[r / per], r % per));
    }
    FlatBasis {
        rows: rows.to_vec(),
        hull: hull(Wrenches::new(&w, d), &always(settings)),
    }
}

/// `settings` with a hull in any dimension, whatever `max_hull_dim` says: the caller keeps `S`
/// small enough (a basis of `d + k` points has few facets in any dimension), and the rule needs
/// facets.
fn always(settings: &ClosureSettings) -> ClosureSettings {
    ClosureSettings::builder()
        .tolerance(settings.tolerance())
        .max_hull_dim(usize::MAX)
        .build()
        .expect("the tolerance comes from valid settings")
}

/// The hulls of a basis that gains rows one or a few at a time (a grown basis, then its extra
/// rows): with the small hull, each new row is inserted into the hull of the rows before
/// ([`GrowingHull`]) instead of the hull being rebuilt from scratch; with Qhull, each is built
/// from scratch. Either way a hull handed out is the one [`basis_hull_by`] gives, to rounding and
/// in another facet order (the tests compare them); the small hull's also where the origin lies
/// on a facet's hyperplane, as a growth passes through on its way to `q_min`
/// ([`GrowingHull`]'s docs).
pub(crate) struct BasisHulls {
    /// Whether hulls are the small hull's ([`small_hull_growing`], Qhull for what it leaves).
    small: bool,
    /// The hull grown so far, and the grasp rows it took in, in its order.
    growing: Option<(GrowingHull, Vec<usize>)>,
}

impl BasisHulls {
    /// Hulls by the small hull, grown (`small`), or by Qhull from scratch.
    pub(crate) fn new(small: bool) -> BasisHulls {
        BasisHulls {
            small,
            growing: None,
        }
    }

    /// The hull of the grasp rows `rows` (sorted, distinct): grown from the hull of the last call
    /// when `rows` holds all its rows, from scratch otherwise.
    pub(crate) fn of<W: ContactWrenches + ?Sized>(
        &mut self,
        table: &W,
        grasp: &[usize],
        rows: &[usize],
        settings: &ClosureSettings,
    ) -> FlatBasis {
        if !self.small {
            return basis_hull_by(table, grasp, rows, settings, qhull_flat);
        }
        let (d, per) = (table.dim(), table.primitives_per_point());
        let row = |r: usize| table.primitive(grasp[r / per], r % per);
        let grows = self.growing.as_ref().is_some_and(|(_, taken)| {
            taken.len() <= rows.len() && taken.iter().all(|r| rows.binary_search(r).is_ok())
        });
        let (hull, taken) = match self.growing.as_mut().filter(|_| grows) {
            Some((hull, taken)) => {
                for &r in rows {
                    if !taken.contains(&r) {
                        hull.push(row(r));
                        taken.push(r);
                    }
                }
                (hull, taken)
            }
            None => {
                let mut w = Vec::with_capacity(rows.len() * d);
                for &r in rows {
                    w.extend_from_slice(row(r));
                }
                let hull = GrowingHull::new(Wrenches::new(&w, d));
                let (hull, taken) = self.growing.insert((hull, rows.to_vec()));
                (hull, taken)
            }
        };
        let positions: Vec<usize> = taken
            .iter()
            .map(|r| {
                rows.binary_search(r)
                    .expect("every row taken in is in `rows`")
            })
            .collect();
        match hull.hull(&positions, &always(settings)) {
            Some(h) => FlatBasis {
                rows: rows.to_vec(),
                hull: h,
            },
            None => basis_hull_by(table, grasp, rows, settings, small_hull_growing),
        }
    }
}

/// Why [`subpolytope_regions`] refused a basis.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BasisError {
    /// `conv(S)` has no hull, or the origin is not inside it.
    #[error("the sub-polytope has no full-dimensional hull around the origin")]
    NotClosure,
    /// `Q(conv(S)) < q_min`: the ball of radius `q_min` is not inside `conv(S)`.
    #[error("the sub-polytope's quality {quality} is below q_min = {min_quality}")]
    TooSmall {
        /// `Q(conv(S))`.
        quality: Real,
        /// The `q_min` asked for.
        min_quality: Real,
    },
    /// A row of `S` is not a primitive row of the grasp, or the rows are not sorted and distinct.
    #[error("row {row} of the basis is not a primitive row of the grasp (or rows are not sorted)")]
    BadRow {
        /// The offending row.
        row: usize,
    },
}

/// Algorithm 2 with the facets of a sub-polytope `P = conv(S)` instead of the grasp's hull
/// (docs/conventions.md §5, proved in `docs/regions.md` §2): for every vertex `w` of `P` (a row of `S` on
/// some facet), the replacing primitive must satisfy `u_F · w' ≥ q_min` for the facets `F` of `P`
/// at `w` (primitive rule; the paper rule takes the facets of both primitives of the contact).
/// Rows of the grasp outside `S`, and rows of `S` that are not vertices of `P`, are
/// unconstrained; a contact with no constrained row gets every point of its body that the flood
/// fill reaches from it.
///
/// Sound for any choice of one point per region **only** when `Q(P) ≥ q_min`, which is checked
/// here: the error says why not. With `S` = every row it gives exactly
/// [`crate::regions::contact_regions`].
pub fn subpolytope_regions<S, W>(
    table: &W,
    surface: &S,
    grasp: &[usize],
    basis: &RegionBasis,
    rule: RegionRule,
    min_quality: Real,
) -> Result<Vec<ContactRegion>, BasisError>
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches,
{
    subpolytope_regions_of(
        table,
        surface,
        grasp,
        (&basis.rows, &FlatHull::from_analysis(&basis.hull)),
        rule,
        min_quality,
        None,
    )
    .map(|r| r.expect("no stop was asked for"))
}

/// [`subpolytope_regions`] of the basis `(rows, hull)` given by parts, so that a caller that
/// keeps only the best of many bases copies none of the others.
pub(crate) fn subpolytope_regions_of<S, W>(
    table: &W,
    surface: &S,
    grasp: &[usize],
    (rows, hull): (&[usize], &FlatHull),
    rule: RegionRule,
    min_quality: Real,
    early: Option<EarlyStop<'_>>,
) -> Result<Option<Vec<ContactRegion>>, BasisError>
where
    S: ContactSurface + ?Sized,
    W: ContactWrenches,
{
    let total = grasp.len() * table.primitives_per_point();
    for (j, &r) in rows.iter().enumerate() {
        if r >= total || (j > 0 && rows[j - 1] >= r) {
            return Err(BasisError::BadRow { row: r });
        }
    }
    let quality = basis_quality(&hull.verdict, hull.facet_count(), hull.quality)
        .ok_or(BasisError::NotClosure)?;
    // A NaN `q_min` is refused too.
    if quality.partial_cmp(&min_quality).is_none_or(|o| o.is_lt()) {
        return Err(BasisError::TooSmall {
            quality,
            min_quality,
        });
    }
    Ok(facet_regions(
        table,
        surface,
        grasp,
        hull,
        &|j| rows.get(j).copied(),
        &constrained_rows(rows, &hull.is_vertex, total),
        rule,
        min_quality,
        early,
    ))
}

/// [`RegionBasis::quality`] of a basis whose hull has the verdict `verdict`, `facets` facets and
/// the quality `quality`.
fn basis_quality(verdict: &ClosureVerdict, facets: usize, quality: Option<Real>) -> Option<Real> {
    (verdict.is_force_closure() && facets > 0)
        .then_some(quality)
        .flatten()
}

/// [`RegionBasis::constrained_rows`] of the basis `rows` whose hull has the vertices
/// `is_vertex`.
fn constrained_rows(rows: &[usize], is_vertex: &[bool], rows_total: usize) -> Vec<bool> {
    let mut v = vec![false; rows_total];
    for (j, &r) in rows.iter().enumerate() {
        if r < rows_total && is_vertex.get(j).copied().unwrap_or(false) {
            v[r] = true;
        }
    }
    v
}
