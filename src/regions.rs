//! Algorithm 2 (paper Section V): independent contact regions around a force-closure grasp, and
//! the sampling check of their guarantee (conventions §5).

use crate::boundary::{Boundary, BoundaryPoint};
use crate::closure::Wrenches;
use crate::closure::{hull_analysis, ClosureSettings, ClosureVerdict, FlatHull, HullAnalysis};
use crate::math::Real;
use crate::math::Vector2;
use crate::wrench::{ContactModel, WrenchTable};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Which test admits a neighbouring point into a region (conventions §5).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RegionRule {
    /// Algorithm 2 as printed: one of the point's primitive wrenches lies beyond every `H'_v`
    /// over the facets of **both** old primitives.
    Paper,
    /// Per primitive (Roa & Suárez): for each old primitive that is a hull vertex, one new
    /// primitive lies beyond the `H'_v` of that primitive's facets. Never smaller regions.
    Primitive,
}

crate::labels::labelled_enum!(RegionRule, "rule", {
    Paper => "paper",
    Primitive => "primitive",
});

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

/// The search zone `S` of one contact in its body's chart (see [`crate::wrench::BodyChart`]): a
/// list of constraint sets, each a list of projected facet normals `g_v = M_bᵀ u_v`; a point is
/// admitted when, for every set, one of its primitives `x = (f_x, f_y, τ)` satisfies
/// `g_v · x ≥ q_min` for all facets of the set. (`u_v · W = g_v · x` exactly: three numbers per
/// facet instead of `n + 2`.)
#[derive(Default)]
struct Zone {
    /// The sets' projected normals, one set after another.
    normals: Vec<[Real; 3]>,
    /// Where each set ends in `normals`.
    ends: Vec<usize>,
}

impl Zone {
    /// The constraint sets, in order.
    fn sets(&self) -> impl Iterator<Item = &[[Real; 3]]> + '_ {
        let starts = std::iter::once(0).chain(self.ends.iter().copied());
        starts
            .zip(self.ends.iter().copied())
            .map(|(a, b)| &self.normals[a..b])
    }
    fn clear(&mut self) {
        self.normals.clear();
        self.ends.clear();
    }
    /// Closes the set of the normals pushed since the last one.
    fn end_set(&mut self) {
        self.ends.push(self.normals.len());
    }
}

/// Relative size of the margins that separate "surely in" and "surely out" from "decide by the
/// direct test": far above round-off, so the interval shortcut never changes a decision.
const MARGIN: Real = 1e-9;

/// For one normal direction (so fixed primitive forces `f_c`), the admission test of a constraint
/// set and primitive `c` is an interval of the torque `τ`: `g_v·x ≥ q ⇔ g_v[2]·τ ≥ q − g_v[0..2]·f`.
#[derive(Clone, Debug)]
struct TauInterval {
    /// Below `lo_out` some constraint surely fails; above `lo_in` every lower bound surely holds.
    lo_out: Real,
    lo_in: Real,
    /// Above `hi_out` some constraint surely fails; below `hi_in` every upper bound surely holds.
    hi_out: Real,
    hi_in: Real,
    /// A constraint independent of `τ` surely fails.
    dead: bool,
    /// A constraint independent of `τ` is too close to call: use the direct test.
    unsure: bool,
}

impl TauInterval {
    fn new(set: &[[Real; 3]], f: &Vector2, q: Real) -> TauInterval {
        let mut t = TauInterval {
            lo_out: Real::NEG_INFINITY,
            lo_in: Real::NEG_INFINITY,
            hi_out: Real::INFINITY,
            hi_in: Real::INFINITY,
            dead: false,
            unsure: false,
        };
        for g in set {
            let (gx, gy) = (g[0] * f.x, g[1] * f.y);
            let b = q - (gx + gy);
            let err = MARGIN * (q.abs() + gx.abs() + gy.abs());
            let a = g[2];
            if a == 0.0 {
                if b > err {
                    t.dead = true;
                } else if b >= -err {
                    t.unsure = true;
                }
                continue;
            }
            let bound = b / a;
            let m = err / a.abs() + MARGIN * bound.abs();
            if a > 0.0 {
                t.lo_out = t.lo_out.max(bound - m);
                t.lo_in = t.lo_in.max(bound + m);
            } else {
                t.hi_out = t.hi_out.min(bound + m);
                t.hi_in = t.hi_in.min(bound - m);
            }
        }
        t
    }

    /// `Some(verdict)` when `τ` (known to within `err`) is surely inside or outside, `None` when
    /// the direct test must decide.
    fn decide(&self, tau: Real, err: Real) -> Option<bool> {
        if self.dead || tau + err < self.lo_out || tau - err > self.hi_out {
            return Some(false);
        }
        if !self.unsure && tau - err > self.lo_in && tau + err < self.hi_in {
            return Some(true);
        }
        None
    }
}

/// The intervals of every (set, primitive) pair for one normal.
struct NormalEntry {
    key: (u64, u64),
    forces: Vec<Vector2>,
    intervals: Vec<TauInterval>,
}

/// The admission test of one contact's zone, with a small cache of intervals per normal
/// (consecutive points of a polygon edge share their normal, so the test costs two cross
/// products and a few comparisons there).
struct Admission<'a> {
    zone: &'a Zone,
    chart: &'a crate::wrench::BodyChart,
    contact: &'a ContactModel,
    per: usize,
    q: Real,
    cache: Vec<NormalEntry>,
    next_slot: usize,
    last_miss: Option<((u64, u64), usize)>,
}

impl<'a> Admission<'a> {
    const CACHE: usize = 4;
    const DIRECT_FIRST: usize = 8;

    /// The test of `zone` at `q_min = q` on the body of chart `chart`, under the contact model
    /// `contact` with `per` primitives per contact; the interval cache starts empty.
    fn new(
        zone: &'a Zone,
        chart: &'a crate::wrench::BodyChart,
        contact: &'a ContactModel,
        per: usize,
        q: Real,
    ) -> Admission<'a> {
        Admission {
            zone,
            chart,
            contact,
            per,
            q,
            cache: Vec::new(),
            next_slot: 0,
            last_miss: None,
        }
    }

    /// The cached intervals of this normal, built once it has come more than a few times in a row
    /// (a polygon edge), so that curved outlines and short edges pay no interval set-up.
    fn entry(&mut self, normal: &Vector2) -> Option<usize> {
        let key = (normal.x.to_bits(), normal.y.to_bits());
        if let Some(k) = self.cache.iter().position(|e| e.key == key) {
            return Some(k);
        }
        // Direct tests for the first few points of a normal: the intervals pay off on long edges.
        match &mut self.last_miss {
            Some((k, count)) if *k == key && *count >= Self::DIRECT_FIRST => {}
            Some((k, count)) if *k == key => {
                *count += 1;
                return None;
            }
            _ => {
                self.last_miss = Some((key, 1));
                return None;
            }
        }
        let forces = self.contact.primitive_forces(normal);
        let mut intervals = Vec::with_capacity(self.zone.ends.len() * self.per);
        for set in self.zone.sets() {
            for f in &forces {
                intervals.push(TauInterval::new(set, f, self.q));
            }
        }
        let e = NormalEntry {
            key,
            forces,
            intervals,
        };
        if self.cache.len() < Self::CACHE {
            self.cache.push(e);
            Some(self.cache.len() - 1)
        } else {
            let k = self.next_slot;
            self.next_slot = (k + 1) % Self::CACHE;
            self.cache[k] = e;
            Some(k)
        }
    }

    fn admits(&mut self, point: &BoundaryPoint) -> bool {
        let r = point.position - self.chart.reference;
        let q = self.q;
        let direct = |set: &[[Real; 3]], f: &Vector2, tau: Real| {
            set.iter()
                .all(|g| g[0] * f.x + g[1] * f.y + g[2] * tau >= q)
        };
        let Some(k) = self.entry(&point.normal) else {
            // A normal met once: the direct test.
            let forces = self.contact.primitive_array(&point.normal);
            let forces = &forces[..self.per];
            return self.zone.sets().all(|set| {
                forces.iter().any(|f| {
                    let tau = r.x * f.y - r.y * f.x;
                    direct(set, f, tau)
                })
            });
        };
        let e = &self.cache[k];
        self.zone.sets().enumerate().all(|(s, set)| {
            e.forces.iter().enumerate().any(|(c, f)| {
                let (a, b) = (r.x * f.y, r.y * f.x);
                let tau = a - b;
                let err = MARGIN * (a.abs() + b.abs());
                match e.intervals[s * self.per + c].decide(tau, err) {
                    Some(v) => v,
                    None => direct(set, f, tau),
                }
            })
        })
    }
}

/// Computes the ICRs of an FC grasp (Algorithm 2).
///
/// `hull` must be the hull analysis of the grasp's primitive wrenches and be FC;
/// `min_quality` is `q_min` (the paper's choice is `Q`; `0 < q_min ≤ Q`). Any choice of one point
/// per region is then FC with quality `≥ q_min` (conventions §5).
///
/// Each facet normal is first projected into the contact body's chart (three numbers,
/// [`crate::wrench::BodyChart`]); a candidate point then costs, per primitive, a torque and a
/// comparison against an interval of torques cached per normal, with the direct test
/// `g_v·x ≥ q_min` over the facets of its own contact only when the interval cannot decide.
pub fn contact_regions(
    table: &WrenchTable,
    boundary: &Boundary,
    grasp: &[usize],
    hull: &HullAnalysis,
    rule: RegionRule,
    min_quality: Real,
) -> Vec<ContactRegion> {
    if hull.facets.is_empty() && hull.method == crate::closure::HullMethod::LpBound {
        return ball_regions(
            table,
            boundary,
            grasp,
            hull.quality.unwrap_or(0.0),
            min_quality,
        );
    }
    facet_regions(
        table,
        boundary,
        grasp,
        &FlatHull::from_analysis(hull),
        &|r| Some(r),
        &hull.is_vertex,
        rule,
        min_quality,
        None,
    )
    .expect("no stop was asked for")
}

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
pub fn basis_hull(
    table: &WrenchTable,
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
pub(crate) fn basis_hull_by(
    table: &WrenchTable,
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
    // Always Qhull, whatever `max_hull_dim` says: the caller keeps `S` small enough (a basis of
    // `d + k` points has few facets in any dimension), and the rule needs facets.
    let always = ClosureSettings::builder()
        .tolerance(settings.tolerance())
        .max_hull_dim(usize::MAX)
        .build()
        .expect("the tolerance comes from valid settings");
    FlatBasis {
        rows: rows.to_vec(),
        hull: hull(Wrenches::new(&w, d), &always),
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
/// here: the error says why not. With `S` = every row it gives exactly [`contact_regions`].
pub fn subpolytope_regions(
    table: &WrenchTable,
    boundary: &Boundary,
    grasp: &[usize],
    basis: &RegionBasis,
    rule: RegionRule,
    min_quality: Real,
) -> Result<Vec<ContactRegion>, BasisError> {
    subpolytope_regions_of(
        table,
        boundary,
        grasp,
        (&basis.rows, &FlatHull::from_analysis(&basis.hull)),
        rule,
        min_quality,
        None,
    )
    .map(|r| r.expect("no stop was asked for"))
}

/// Where [`subpolytope_regions_of`] may stop early: `first` is flooded before the other contacts,
/// and once `stop` says yes of a finished region (given the flood's marks, all false, to use),
/// the rest are not flooded and the answer is `None`.
pub(crate) struct EarlyStop<'a> {
    /// The contact flooded first.
    pub(crate) first: usize,
    /// Whether a finished region already settles that the caller does not want the regions.
    pub(crate) stop: &'a mut dyn FnMut(&ContactRegion, &mut [bool]) -> bool,
}

/// [`subpolytope_regions`] of the basis `(rows, hull)` given by parts, so that a caller that
/// keeps only the best of many bases copies none of the others.
pub(crate) fn subpolytope_regions_of(
    table: &WrenchTable,
    boundary: &Boundary,
    grasp: &[usize],
    (rows, hull): (&[usize], &FlatHull),
    rule: RegionRule,
    min_quality: Real,
    early: Option<EarlyStop<'_>>,
) -> Result<Option<Vec<ContactRegion>>, BasisError> {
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
        boundary,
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

/// Algorithm 2's flood fill with the zones of a set of facets: `row_of` maps a facet's vertex
/// index to a grasp primitive row (`None`: not a grasp row), `is_vertex[r]` says whether grasp row
/// `r` is constrained at all. A contact without a constrained row admits every point of its body
/// that the flood fill reaches (an empty zone): that is docs/conventions.md §5's "unconstrained contact",
/// sound only when the facets are those of a sub-polytope containing the ball of radius
/// `q_min` ([`subpolytope_regions`] checks it).
#[allow(clippy::too_many_arguments)]
fn facet_regions(
    table: &WrenchTable,
    boundary: &Boundary,
    grasp: &[usize],
    facets: &FlatHull,
    row_of: &dyn Fn(usize) -> Option<usize>,
    is_vertex: &[bool],
    rule: RegionRule,
    min_quality: Real,
    mut early: Option<EarlyStop<'_>>,
) -> Option<Vec<ContactRegion>> {
    let per = table.primitives_per_point();
    let pts = boundary.points();
    let first = early
        .as_ref()
        .map_or(0, |e| e.first.min(grasp.len().saturating_sub(1)));
    with_buffers(boundary.len(), |b| {
        b.incident.build(facets, row_of, grasp.len() * per);
        let mut out: Vec<Option<ContactRegion>> = vec![None; grasp.len()];
        // Each region is flooded on its own, so the order changes nothing but where a stop
        // comes.
        let order = std::iter::once(first).chain((0..grasp.len()).filter(|&k| k != first));
        for k in order.take(grasp.len()) {
            let start = grasp[k];
            let body = pts[start].body;
            let chart = table.chart(body);
            contact_zone(
                &mut b.zone,
                facets,
                &b.incident,
                is_vertex,
                chart,
                (k, per),
                rule,
            );
            let mut test = Admission::new(&b.zone, chart, table.contact_model(), per, min_quality);
            let indices = flood_fill(pts, start, (&mut b.seen, &mut b.touched), |s| {
                boundary.reachable(s) && test.admits(&pts[s])
            });
            let region = ContactRegion {
                contact: k,
                body,
                indices,
            };
            if early
                .as_mut()
                .is_some_and(|e| (e.stop)(&region, &mut b.seen))
            {
                return None;
            }
            out[k] = Some(region);
        }
        let mut regions: Vec<ContactRegion> = out.into_iter().collect::<Option<_>>()?;
        keep_apart(boundary, &mut regions);
        Some(regions)
    })
}

/// The buffers of one [`facet_regions`] call, kept per thread: the region search floods
/// thousands of bases, and allocating them afresh each time was a tenth of its time.
#[derive(Default)]
struct Buffers {
    /// The flood fill's marks, all false between calls ([`flood_fill`] clears what it set).
    seen: Vec<bool>,
    /// The points the flood fill marked.
    touched: Vec<usize>,
    zone: Zone,
    incident: Incident,
}

thread_local! {
    static BUFFERS: std::cell::RefCell<Buffers> = std::cell::RefCell::new(Buffers::default());
}

/// Runs `f` with the thread's buffers (marks for `n` points), or fresh ones in a nested call.
fn with_buffers<T>(n: usize, f: impl FnOnce(&mut Buffers) -> T) -> T {
    /// Clears the marks if `f` unwinds half way, so that the thread's next call starts clean.
    struct Guard<'a>(&'a mut Buffers);
    impl Drop for Guard<'_> {
        fn drop(&mut self) {
            if std::thread::panicking() {
                self.0.seen.fill(false);
            }
        }
    }
    let run = |b: &mut Buffers| {
        if b.seen.len() < n {
            b.seen.resize(n, false);
        }
        let guard = Guard(b);
        f(guard.0)
    };
    BUFFERS.with(|cell| match cell.try_borrow_mut() {
        Ok(mut b) => run(&mut b),
        Err(_) => run(&mut Buffers::default()),
    })
}

/// Runs `f` with `n` cleared marks (one per boundary point), the thread's own when they are free
/// (a nested call gets fresh ones); `f` must leave them cleared. For callers outside the flood
/// fill (scoring regions): the region search scores thousands of bases.
pub(crate) fn with_marks<T>(n: usize, f: impl FnOnce(&mut [bool]) -> T) -> T {
    with_buffers(n, |b| f(&mut b.seen[..n]))
}

/// The facets incident to each grasp primitive row (`row_of` as in [`facet_regions`]), as one
/// list: row `r`'s facets are `list[start[r]..start[r + 1]]`, in facet order.
#[derive(Default)]
struct Incident {
    start: Vec<usize>,
    list: Vec<usize>,
}

impl Incident {
    fn build(&mut self, facets: &FlatHull, row_of: &dyn Fn(usize) -> Option<usize>, rows: usize) {
        let row = |w: usize| row_of(w).filter(|&r| r < rows);
        self.start.clear();
        self.start.resize(rows + 1, 0);
        for f in 0..facets.facet_count() {
            for r in facets.vertices(f).iter().filter_map(|&w| row(w)) {
                self.start[r + 1] += 1;
            }
        }
        for r in 0..rows {
            self.start[r + 1] += self.start[r];
        }
        self.list.clear();
        self.list.resize(self.start[rows], 0);
        let mut next = self.start.clone();
        for v in 0..facets.facet_count() {
            for r in facets.vertices(v).iter().filter_map(|&w| row(w)) {
                self.list[next[r]] = v;
                next[r] += 1;
            }
        }
    }
    fn of(&self, r: usize) -> &[usize] {
        &self.list[self.start[r]..self.start[r + 1]]
    }
}

/// The search zone of contact `k` (`per` rows a contact) into `zone`: the facets at its
/// constrained rows, projected into its body's chart, one constraint set for the paper rule and
/// one per row for the primitive rule.
fn contact_zone(
    zone: &mut Zone,
    facets: &FlatHull,
    incident: &Incident,
    is_vertex: &[bool],
    chart: &crate::wrench::BodyChart,
    (k, per): (usize, usize),
    rule: RegionRule,
) {
    zone.clear();
    let chart = chart.sparse();
    let rows = (0..per).map(|c| k * per + c).filter(|&r| is_vertex[r]);
    match rule {
        RegionRule::Paper => {
            let mut all: Vec<usize> = rows.flat_map(|r| incident.of(r).iter().copied()).collect();
            all.sort_unstable();
            all.dedup();
            zone.normals
                .extend(all.iter().map(|&v| chart.project(facets.normal(v))));
            zone.end_set();
        }
        RegionRule::Primitive => {
            for r in rows {
                zone.normals.extend(
                    incident
                        .of(r)
                        .iter()
                        .map(|&v| chart.project(facets.normal(v))),
                );
                zone.end_set();
            }
        }
    }
}

/// The flood fill of Algorithm 2 (steps 9–15): from `start`, every neighbour not yet seen is
/// tested once and, when admitted, opened in turn. `seen` is all false on entry and on return.
fn flood_fill(
    pts: &[BoundaryPoint],
    start: usize,
    (seen, touched): (&mut [bool], &mut Vec<usize>),
    mut admits: impl FnMut(usize) -> bool,
) -> Vec<usize> {
    seen[start] = true;
    touched.clear();
    touched.push(start);
    // The admitted points are the first `admitted` of the points marked, in the order they were
    // admitted: `touched` keeps both, the admitted ones moved to its front, so no list grows
    // twice.
    let mut admitted = 1;
    let mut open = 0;
    while open < admitted {
        let u = touched[open];
        open += 1;
        for s in pts[u].neighbors.into_iter().flatten() {
            if !seen[s] {
                seen[s] = true;
                touched.push(s);
                if admits(s) {
                    let last = touched.len() - 1;
                    touched.swap(admitted, last);
                    admitted += 1;
                }
            }
        }
    }
    for &t in touched.iter() {
        seen[t] = false;
    }
    touched[..admitted].to_vec()
}

/// Makes the regions of different fingers stand at least the finger width apart
/// (`docs/conventions.md` §9): wherever a point of one region lies closer than the width to a
/// point of another, the one of the two that its flood fill reached later gives way (for equal
/// steps, the later contact's), and each region then keeps only the part still joined to its
/// contact. Points are considered from the last flooded to the first, so a point gives way only to
/// one that stays. The contacts themselves stand apart already ([`Boundary::fits`]), so none gives
/// way. Only removing points, it keeps the guarantee of every region rule: any choice from the
/// smaller regions is a choice from the larger ones. Nothing changes with no finger width.
pub(crate) fn keep_apart(boundary: &Boundary, regions: &mut [ContactRegion]) {
    let w = boundary.finger_width();
    if w <= 0.0 || regions.len() < 2 {
        return;
    }
    let pts = boundary.points();
    let w2 = w * w;
    // Every point of every region, as (flood step, region, position in the region).
    let mut order: Vec<(usize, usize, usize)> = regions
        .iter()
        .enumerate()
        .flat_map(|(r, region)| (0..region.indices.len()).map(move |k| (k, r, k)))
        .collect();
    // Boxes around each region, widened by the width: only regions whose boxes meet can clash.
    let boxes: Vec<_> = regions
        .iter()
        .map(|region| {
            region.indices.iter().fold(
                (
                    crate::math::Point2::new(Real::MAX, Real::MAX),
                    crate::math::Point2::new(Real::MIN, Real::MIN),
                ),
                |(lo, hi), &i| (lo.inf(&pts[i].position), hi.sup(&pts[i].position)),
            )
        })
        .collect();
    let near = |a: usize, b: usize| {
        let ((la, ha), (lb, hb)) = (boxes[a], boxes[b]);
        la.x <= hb.x + w && lb.x <= ha.x + w && la.y <= hb.y + w && lb.y <= ha.y + w
    };
    if !(0..regions.len()).any(|a| (a + 1..regions.len()).any(|b| near(a, b))) {
        return;
    }
    order.sort_unstable_by_key(|x| std::cmp::Reverse((x.0, x.1)));
    let mut kept: Vec<Vec<bool>> = regions
        .iter()
        .map(|r| vec![true; r.indices.len()])
        .collect();
    for &(_, r, k) in &order {
        let p = pts[regions[r].indices[k]].position;
        let clash = (0..regions.len())
            .filter(|&o| o != r && near(r, o))
            .any(|o| {
                regions[o]
                    .indices
                    .iter()
                    .zip(&kept[o])
                    .any(|(&j, &keep)| keep && (pts[j].position - p).norm_squared() < w2)
            });
        if clash {
            kept[r][k] = false;
        }
    }
    for (region, keep) in regions.iter_mut().zip(&kept) {
        if keep.iter().all(|&k| k) {
            continue;
        }
        let allowed: std::collections::HashSet<usize> = region
            .indices
            .iter()
            .zip(keep)
            .filter_map(|(&i, &k)| k.then_some(i))
            .collect();
        // The part still joined to the contact, in the flood fill's order from it.
        let mut seen = vec![false; boundary.len()];
        let mut touched = Vec::new();
        region.indices = flood_fill(pts, region.indices[0], (&mut seen, &mut touched), |s| {
            allowed.contains(&s)
        });
    }
}

/// The closest two points of different regions: their distance and the two regions' contacts,
/// `None` with fewer than two regions. With a finger width, the regions of an analysis
/// are at least that far apart; the report states it so that a reader need not trust it.
pub fn closest_between_regions(
    boundary: &Boundary,
    regions: &[ContactRegion],
) -> Option<(Real, usize, usize)> {
    let pts = boundary.points();
    let mut best: Option<(Real, usize, usize)> = None;
    for (a, ra) in regions.iter().enumerate() {
        for rb in &regions[a + 1..] {
            for &i in &ra.indices {
                for &j in &rb.indices {
                    let d = (pts[i].position - pts[j].position).norm();
                    if best.is_none_or(|(b, _, _)| d < b) {
                        best = Some((d, ra.contact, rb.contact));
                    }
                }
            }
        }
    }
    best
}

/// The regions of a grasp whose hull was not built ([`crate::closure::HullMethod::LpBound`]):
/// a point joins contact `k`'s region when each of its primitive wrenches lies within
/// `ε = q_lb − q_min` of the same primitive of the contact (`q_lb ≤ Q` the certified quality
/// bound). Sound for any choice of one point per region: the support function of the hull moves
/// by at most `ε` when every point moves by less than `ε`, so the new quality is
/// `> Q − ε ≥ q_min`. It needs no facets at all, and gives only the contact points themselves
/// when `q_min = q_lb` (the paper's `R = 1`); ask for `R < 1` to get regions.
///
/// [`contact_regions`] uses it automatically for a hull without facets.
pub(crate) fn ball_regions(
    table: &WrenchTable,
    boundary: &Boundary,
    grasp: &[usize],
    quality_bound: Real,
    min_quality: Real,
) -> Vec<ContactRegion> {
    let per = table.primitives_per_point();
    // Strictly inside the ball, with a relative margin far above round-off.
    let eps = (quality_bound - min_quality) * (1.0 - 1e-9);
    let eps2 = if eps > 0.0 { eps * eps } else { -1.0 };
    let pts = boundary.points();
    let (mut seen, mut touched) = (vec![false; boundary.len()], Vec::new());
    let mut regions = grasp
        .iter()
        .enumerate()
        .map(|(k, &start)| {
            let admits = |i: usize| {
                boundary.reachable(i)
                    && (0..per).all(|c| {
                        let (a, b) = (table.primitive(i, c), table.primitive(start, c));
                        a.iter()
                            .zip(b)
                            .map(|(x, y)| (x - y) * (x - y))
                            .sum::<Real>()
                            < eps2
                    })
            };
            let indices = flood_fill(pts, start, (&mut seen, &mut touched), admits);
            ContactRegion {
                contact: k,
                body: pts[start].body,
                indices,
            }
        })
        .collect::<Vec<_>>();
    keep_apart(boundary, &mut regions);
    regions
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
pub fn verify_regions(
    table: &WrenchTable,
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
pub(crate) fn verify_regions_observed(
    table: &WrenchTable,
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

/// The total boundary length of `body`: the sum of the distances between neighbouring points of
/// the body (every loop of its outline, holes included), in model units.
pub fn body_perimeter(boundary: &Boundary, body: usize) -> Real {
    let pts = boundary.points();
    boundary
        .body_range(body)
        .filter_map(|i| {
            let next = pts[i].neighbors[1]?;
            (pts[next].body == body).then(|| (pts[next].position - pts[i].position).norm())
        })
        .sum::<Real>()
        + 0.0
}

/// A region's share of its body's boundary: [`region_arc_length`] ÷ [`body_perimeter`], in
/// `[0, 1]` (0 for a region that is its contact alone; 0 for a body without length).
pub fn boundary_fraction(boundary: &Boundary, region: &ContactRegion) -> Real {
    let p = body_perimeter(boundary, region.body);
    if p > 0.0 {
        (region_arc_length(boundary, region) / p).min(1.0)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::sample_boundary;
    use crate::closure::hull_free_analysis;
    use crate::kinematics::PosedModel;
    use crate::math::Point2;
    use crate::model::{bar_chain, Configuration};
    use crate::synthesis::{find_grasp, ContactPlan, SearchSettings};
    use crate::wrench::{TorqueScale, WrenchSpace};

    /// A bent chain of three bars, its `Ω`, its wrench table and an FC grasp with its hull.
    fn fixture() -> (Boundary, WrenchTable, Vec<usize>, HullAnalysis) {
        let model = bar_chain(&[0.6, -0.9]).build().unwrap();
        let posed = PosedModel::new(&model, &Configuration::new()).unwrap();
        let boundary = sample_boundary(&posed, 0.02).unwrap();
        let space = WrenchSpace::new(&posed, TorqueScale::Auto).unwrap();
        let table = WrenchTable::new(
            &space,
            &boundary,
            &ContactModel::PointWithFriction { mu: 0.5 },
        )
        .unwrap();
        let plan = ContactPlan::auto(&model);
        let found = find_grasp(&table, &boundary, &plan, &SearchSettings::default());
        assert!(found.found);
        (boundary, table, found.grasp, found.hull)
    }

    #[test]
    fn a_region_starts_with_its_own_contact_point() {
        let (boundary, table, grasp, hull) = fixture();
        let q = hull.quality.unwrap();
        let pts = boundary.points();
        let check = |regions: &[ContactRegion]| {
            assert_eq!(regions.len(), grasp.len());
            for (k, r) in regions.iter().enumerate() {
                assert_eq!((r.contact, r.body), (k, pts[grasp[k]].body));
                assert_eq!(r.indices[0], grasp[k]);
                // Distinct points, all on the contact's body.
                let mut sorted = r.indices.clone();
                sorted.sort_unstable();
                sorted.dedup();
                assert_eq!(sorted.len(), r.indices.len());
                assert!(r.indices.iter().all(|&i| pts[i].body == r.body));
            }
        };
        for rule in [RegionRule::Paper, RegionRule::Primitive] {
            for ratio in [1.0, 0.5] {
                check(&contact_regions(
                    &table,
                    &boundary,
                    &grasp,
                    &hull,
                    rule,
                    ratio * q,
                ));
            }
        }
        // The hull-free regions too, with the certified bound in place of Q.
        let w = table.grasp_primitives(&grasp);
        let free = hull_free_analysis(Wrenches::new(&w, table.dim()), &ClosureSettings::default());
        let bound = free.quality.unwrap();
        for ratio in [1.0, 0.5] {
            check(&ball_regions(
                &table,
                &boundary,
                &grasp,
                bound,
                ratio * bound,
            ));
        }
    }

    #[test]
    fn with_q_min_equal_to_q_each_contact_passes_its_own_primitive_rule_test() {
        // docs/regions.md §2: the old rows must be admitted, which needs Q ≥ q_min. At q_min = Q
        // the closest facet's vertices meet their test with equality, and the projected normals
        // agree with Qhull's offsets only to round-off (on this grasp one contact fails at Q
        // exactly), so q_min is Q less 1e-9 of it.
        let (boundary, table, grasp, hull) = fixture();
        let q = hull.quality.unwrap() * (1.0 - 1e-9);
        let per = table.primitives_per_point();
        let mut incident = Incident::default();
        let flat = FlatHull::from_analysis(&hull);
        incident.build(&flat, &|r| Some(r), grasp.len() * per);
        // Only the primitive rule promises it: the paper rule asks one primitive to clear the
        // facets of both, which the contact's own primitives need not do (on this grasp none
        // does). The flood fill puts the contact in its region either way, which is sound: a
        // contact that keeps its point keeps its vertices (conventions §5, the proof's first case).
        let rule = RegionRule::Primitive;
        for (k, &start) in grasp.iter().enumerate() {
            let point = &boundary.points()[start];
            let chart = table.chart(point.body);
            let mut zone = Zone::default();
            contact_zone(
                &mut zone,
                &flat,
                &incident,
                &hull.is_vertex,
                chart,
                (k, per),
                rule,
            );
            let mut test = Admission::new(&zone, chart, table.contact_model(), per, q);
            assert!(test.admits(point), "contact {k}");
        }
    }

    /// A loop of `n` points on one body; `cut` drops the link from point `cut` to the next.
    fn ring(n: usize, cut: Option<usize>) -> Vec<BoundaryPoint> {
        (0..n)
            .map(|i| {
                let a = i as Real / n as Real * std::f64::consts::TAU;
                let next = (cut != Some(i)).then_some((i + 1) % n);
                let prev = (cut != Some((i + n - 1) % n)).then_some((i + n - 1) % n);
                BoundaryPoint {
                    body: 0,
                    local: i,
                    position: Point2::new(a.cos(), a.sin()),
                    normal: Vector2::new(-a.cos(), -a.sin()),
                    neighbors: [prev, next],
                }
            })
            .collect()
    }

    #[test]
    fn the_flood_fill_leaves_seen_all_false_and_tests_each_point_once() {
        for cut in [None, Some(3)] {
            let pts = ring(12, cut);
            let mut seen = vec![false; pts.len()];
            // Admit everything but points 2 and 9: the fill stops at them from both sides.
            let mut tested = vec![0; pts.len()];
            let mut touched = Vec::new();
            let indices = flood_fill(&pts, 5, (&mut seen, &mut touched), |s| {
                tested[s] += 1;
                s != 2 && s != 9
            });
            assert!(seen.iter().all(|s| !s), "cut {cut:?}");
            assert_eq!(indices[0], 5);
            assert!(tested.iter().all(|&t| t <= 1));
            assert_eq!(tested[5], 0, "the start is never tested");
            let mut got = indices.clone();
            got.sort_unstable();
            let want: Vec<usize> = match cut {
                // From 5 up to 8 and down to 3 (the link 3 → 4 is kept).
                None => (3..=8).collect(),
                // The cut between 3 and 4 stops the fill going down at 4.
                Some(_) => (4..=8).collect(),
            };
            assert_eq!(got, want, "cut {cut:?}");
            // Run again with the same `seen`: the same answer, so nothing was left marked.
            let again = flood_fill(&pts, 5, (&mut seen, &mut touched), |s| s != 2 && s != 9);
            assert_eq!(again, indices);
            assert!(seen.iter().all(|s| !s));
        }
    }
}
