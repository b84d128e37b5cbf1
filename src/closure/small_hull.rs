//! A convex hull of its own for the searches' many small hulls (conventions §3): dimension 2–12,
//! at most 64 rows, in general position.
//!
//! The region search and Algorithm 1 score thousands of grasps whose hulls are a dozen points in
//! 4–8 dimensions, and the region search's bases are sub-polytopes of `d + 1` to `d + 3` rows up
//! to 12 dimensions; for those, most of a Qhull call is its fixed cost (option parsing, memory
//! pools, the temporary error file), not the hull (BENCHMARKS.md, "Where the time goes").
//! [`small_hull_analysis`] builds them by beneath-beyond: a simplex of `d + 1` well-spread rows,
//! then each further row replaces the facets it sees by cones from their horizon ridges, with
//! the facets' adjacency kept so that the horizon is read off directly. Facets are simplices
//! (each has exactly `d` vertices) while they are built.
//!
//! Rows on a facet's hyperplane (within `1e-13` of the largest coordinate: wrenches of two
//! contacts on one straight edge span a plane) are merged into that facet, as Qhull merges them.
//! It is kept honest by falling back to [`hull_analysis`] (Qhull) whenever the input is
//! ambiguous: a simplex that is nearly flat, a row between `1e-13` and `1e-9` of a facet's
//! hyperplane, a repeated row, an ill-conditioned facet, a vertex left inside a merged face, a
//! horizon that does not close, the origin on a facet's hyperplane (where Qhull may need its
//! perturbation), or more rows, dimensions or facets than it is meant for. When it answers, the
//! answer is the one [`hull_analysis`] gives, facet for facet (normals and offsets to rounding),
//! in another facet order; the unit tests and `examples/small_hull.rs` compare the two.
//!
//! The region search's grown bases keep their hull built and insert each new row into it
//! (`GrowingHull`), as the build inserts every row after its simplex, with every check of a
//! build from scratch; a row that raises the largest coordinate rebuilds from scratch (the
//! tolerances are relative to it), and a failed check falls back to a build from scratch, then
//! to Qhull, so a grown hull is the hull built from scratch of the same rows.

use super::flat::FlatHull;
use super::hull::{hull_analysis, HullAnalysis};
use super::witness::normalize;
use super::{dot, wrench_scale, ClosureSettings, ClosureVerdict, NotClosure, Wrenches};
use crate::math::Real;
use std::cell::RefCell;

/// The largest dimension served.
const MAX_DIM: usize = 12;
/// The most rows served (vertex sets are bit masks of one [`Mask`]): eight 8-edge pyramids.
const MAX_ROWS: usize = Mask::BITS as usize;
/// A set of rows as a bit mask.
type Mask = u64;
/// The most facets built, live or removed, before giving the input to Qhull. A grasp of five
/// 8-edge pyramids in 8-D (40 rows) builds more than 16,384 about four times in five, and its
/// Qhull call then costs twenty times this hull's; the scratch grows only as far as a build goes.
const MAX_FACETS: usize = 131_072;
/// A row closer than this (relative to the largest coordinate) to a facet's hyperplane that it
/// is not a vertex of makes the input degenerate here. Far above the round-off of the facets'
/// own normals and offsets (about `1e-15`), and far above the distances at which Qhull merges
/// facets, so that whenever this hull answers, Qhull's facets are simplices too.
const DEGENERATE: Real = 1e-9;
/// A row closer than this (relative) to a facet's hyperplane lies on it: exactly, up to
/// round-off, as the wrenches of two contacts on one straight edge do (the four span a plane), so
/// that facets sharing a hyperplane are merged into one, as Qhull merges them. Between this and
/// [`DEGENERATE`] the input is left to Qhull.
const COPLANAR: Real = 1e-13;
/// How far (relative) a facet computed from its neighbours' hyperplanes may pass from its own
/// vertices: a few hundred times the round-off of a dot product.
const FIT: Real = 1e-13;
/// A pivot of a facet's normal (or a height of the first simplex) below this, relative to the
/// largest coordinate, makes the input ill-conditioned here: the normal's error grows like its
/// inverse times the round-off.
const PIVOT: Real = 1e-6;

/// One call of the function `f::<D>(args)` per dimension `D` served, so that every loop over
/// coordinates has a known length; `None` in any other dimension.
macro_rules! by_dim {
    ($dim:expr, $f:ident ( $($arg:expr),* )) => {
        match $dim {
            2 => $f::<2>($($arg),*),
            3 => $f::<3>($($arg),*),
            4 => $f::<4>($($arg),*),
            5 => $f::<5>($($arg),*),
            6 => $f::<6>($($arg),*),
            7 => $f::<7>($($arg),*),
            8 => $f::<8>($($arg),*),
            9 => $f::<9>($($arg),*),
            10 => $f::<10>($($arg),*),
            11 => $f::<11>($($arg),*),
            12 => $f::<12>($($arg),*),
            _ => None,
        }
    };
}

/// One simplicial facet while the hull is built.
#[derive(Clone, Copy, Debug)]
struct Face {
    /// Outer unit normal (first `d` entries).
    normal: [Real; MAX_DIM],
    /// `normal · v` for the facet's vertices `v`.
    offset: Real,
    /// The facet's `d` vertices (row indices).
    verts: [u8; MAX_DIM],
    /// `neigh[i]`: the facet across the ridge opposite `verts[i]`.
    neigh: [u32; MAX_DIM],
    /// The vertices as a bit mask.
    mask: Mask,
    /// How many rows of the insertion order had been taken in when the facet was made.
    born: usize,
    alive: bool,
}

/// Buffers kept between calls, so that a search's inner loop allocates only its answer.
#[derive(Default)]
struct Scratch {
    faces: Vec<Face>,
    /// The live facets' indices, ascending (removed ones stay in `faces`, which keeps every
    /// facet's index, but are not scanned again).
    live: Vec<u32>,
    visible: Vec<u32>,
    is_visible: Vec<bool>,
    created: Vec<u32>,
    ridges: Vec<(Mask, u32, u8)>,
    /// Each facet's distance to the row being taken in.
    dist: Vec<Real>,
    /// Open-addressing table pairing the new facets' ridges: (key, facet, slot).
    table: Vec<(Mask, u32, u8)>,
    /// Union-find parents over facets (merging those on one hyperplane).
    parent: Vec<u32>,
    /// The merged facets: a representative facet and the union of the vertex masks.
    groups: Vec<(u32, Mask)>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// [`hull_analysis`], built by this module's beneath-beyond hull when the input suits it (2–12
/// dimensions, at most 64 rows, in general position) and by Qhull otherwise: the same verdict,
/// rank, facets, `Q`, closest facet and vertices, with the facets in another order. For the
/// searches' candidate scoring ([`crate::objective::search_regions`], [`crate::synthesis::find_grasp`],
/// `improve_grasp`); the hull a report shows stays Qhull's.
pub fn small_hull_analysis(w: Wrenches<'_>, settings: &ClosureSettings) -> HullAnalysis {
    let Wrenches {
        rows: wrenches,
        dim,
    } = w;
    build_small(wrenches, dim, settings, true)
        .map(|h| h.to_analysis())
        .unwrap_or_else(|| hull_analysis(w, settings))
}

/// [`small_hull_analysis`], flat: for the region search's bases, which read the facets many
/// times and keep few of them.
pub(crate) fn small_hull_flat(w: Wrenches<'_>, settings: &ClosureSettings) -> FlatHull {
    small_or_qhull(w, settings, true)
}

/// This module's hull of the rows, built `strict` or not ([`Builder::strict`]), Qhull's where it
/// leaves them.
fn small_or_qhull(w: Wrenches<'_>, settings: &ClosureSettings, strict: bool) -> FlatHull {
    build_small(w.rows, w.dim, settings, strict)
        .unwrap_or_else(|| FlatHull::from_analysis(&hull_analysis(w, settings)))
}

/// The hull of this module alone: `Some` exactly when [`small_hull_analysis`] answers without
/// Qhull, `None` when it leaves the input to Qhull (module docs). For counting how often that is.
pub fn try_small_hull(w: Wrenches<'_>, settings: &ClosureSettings) -> Option<HullAnalysis> {
    let Wrenches {
        rows: wrenches,
        dim,
    } = w;
    build_small(wrenches, dim, settings, true).map(|h| h.to_analysis())
}

/// The hull for refusing a candidate whose `Q` is below a bar by far more than round-off: this
/// module's hull also when the origin lies on a facet's hyperplane, where Qhull may answer from
/// a perturbation ([`HullAnalysis::joggle`]) whose quality is lowered to stay `≤ Q`, so a `Q`
/// below the bar here is below it there too; Qhull's hull otherwise.
pub(crate) fn small_hull_refusal(w: Wrenches<'_>, settings: &ClosureSettings) -> HullAnalysis {
    let Wrenches {
        rows: wrenches,
        dim,
    } = w;
    build_small(wrenches, dim, settings, false)
        .map(|h| h.to_analysis())
        .unwrap_or_else(|| hull_analysis(w, settings))
}

/// This module's hull of the rows, also when the origin lies on a facet's hyperplane (where
/// [`small_hull_analysis`] leaves the input to Qhull, whose perturbed hull may answer there);
/// `None` on any other input it leaves to Qhull. The hull of the rows as given, exact to
/// round-off: what Algorithm 1 steers by under the margin rule for `Ω_C`
/// (`synthesis::OmegaC::Margin`, conventions §4), whose decisions at a facet through the origin
/// are made with a margin that round-off and Qhull's perturbations stay below.
pub(crate) fn small_hull_steering(w: Wrenches<'_>, settings: &ClosureSettings) -> Option<FlatHull> {
    let Wrenches {
        rows: wrenches,
        dim,
    } = w;
    build_small(wrenches, dim, settings, false)
}

/// An upper bound on `Q` along one direction: `Q ≤ max_i u · w_i` for the unit `u` (the
/// witnesses' bound, `closure::witness`).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct QBound {
    /// `max_i u · w_i` over the rows.
    pub(crate) bound: Real,
    /// The unit direction `u`.
    pub(crate) direction: Vec<Real>,
}

impl QBound {
    /// Whether the bound shows `Q` below `limit` by the witnesses' rule (a relative `1e-9`,
    /// `Witnesses::refute`), so that Qhull's hull would refuse the rows too.
    pub(crate) fn refutes(&self, limit: Real) -> bool {
        self.bound < limit - 1e-9 * limit.abs()
    }
}

/// [`small_hull_steering`], and where it leaves the rows to Qhull, the lowest bound on `Q` that
/// the facets made before it stopped give ([`QBound`]; `None` when it stopped before any).
///
/// Such rows cost Qhull a hundred milliseconds and more in 8-D (a row between `1e-13` and
/// `1e-9` of a facet's hyperplane, as the pyramids of contacts on nearly flat mesh faces give,
/// where Qhull merges facets). Whatever the build made of them, every facet's normal `u` is a
/// direction, and the ball `B(0, Q)` inside the hull puts `Q ≤ max_i u · w_i` over all the rows:
/// a search refusing grasps below a limit refuses with it what Qhull's hull would refuse, without
/// the hull, wherever the facets already pass below the limit (BENCHMARKS.md, "Spatial objects:
/// the floor's runs are the time").
pub(crate) fn small_hull_steering_or_bound(
    w: Wrenches<'_>,
    settings: &ClosureSettings,
) -> Result<FlatHull, Option<QBound>> {
    build_small_or(w.rows, w.dim, settings, false, true)
}

/// The facet normal of `faces` (live or removed) whose bound `max_i u · w_i` over the rows of `w`
/// is lowest, normalized, with its bound recomputed for the unit direction; the first such facet
/// on ties. `None` when there is no facet.
fn lowest_bound(faces: &[Face], w: Wrenches<'_>) -> Option<QBound> {
    let d = w.dim;
    let rows = || w.rows.chunks_exact(d);
    let mut best: Option<(Real, usize)> = None;
    for (k, f) in faces.iter().enumerate() {
        let u = &f.normal[..d];
        if !u.iter().all(|x| x.is_finite()) {
            continue;
        }
        let mut top = Real::NEG_INFINITY;
        for r in rows() {
            top = top.max(dot(u, r));
            // No lower than the best already: this facet cannot win.
            if best.is_some_and(|(b, _)| top >= b) {
                break;
            }
        }
        if best.is_none_or(|(b, _)| top < b) {
            best = Some((top, k));
        }
    }
    let (_, k) = best?;
    let mut direction = faces[k].normal[..d].to_vec();
    if !normalize(&mut direction) {
        return None;
    }
    let bound = rows()
        .map(|r| dot(&direction, r))
        .fold(Real::NEG_INFINITY, Real::max);
    Some(QBound { bound, direction })
}

/// The hull of a basis as the region search grows it (`basis::grow_basis`): this module's hull
/// also where the origin lies on a facet's hyperplane ([`small_hull_steering`]), Qhull's where
/// this module leaves the rows. Such a basis has `Q` within round-off of 0, below every floor,
/// so it is never handed out as a sub-polytope; the growth only steers by its closest facet, as
/// it did by Qhull's, and where Qhull would have perturbed the rows it now steers by the rows' own
/// hull (GrowingHull's docs).
pub(crate) fn small_hull_growing(w: Wrenches<'_>, settings: &ClosureSettings) -> FlatHull {
    small_or_qhull(w, settings, false)
}

/// Whether the wrenches (rows of `w`, dimension `dim`) are shown not force-closure without
/// Qhull, so that [`hull_analysis`] would say "not FC" too: a hyperplane through the origin
/// separates them ([`super::strictly_separated`]), or this module's hull puts the closest facet
/// below the hull test's threshold `tolerance·scale` by more than round-off (`1e-12·scale`,
/// `scale` the largest coordinate). Also when the origin lies on a facet's hyperplane, where
/// Qhull may answer from a perturbation: its quality is then lowered to stay at or below the
/// true one ([`HullAnalysis::joggle`]), so it is below the threshold too. `false` means "not
/// shown", never "FC": the hull decides those. For scoring many grasps (Python's `check_many`).
pub fn clearly_not_force_closure(wrenches: Wrenches<'_>, settings: &ClosureSettings) -> bool {
    let Wrenches { rows: w, dim } = wrenches;
    if super::strictly_separated(wrenches) {
        return true;
    }
    let Some(h) = build_small(w, dim, settings, false) else {
        return false;
    };
    let scale = wrench_scale(w);
    h.quality
        .is_some_and(|q| q < (settings.tolerance() - 1e-12) * scale)
}

/// What one build of this module's hull tells of a grasp's force closure ([`quick_closure`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum QuickClosure {
    /// Not force-closure, shown as [`clearly_not_force_closure`] shows it: [`hull_analysis`]
    /// says so too.
    NotForceClosure,
    /// Force-closure with this `Q`, the answer of [`small_hull_analysis`] without Qhull: the
    /// verdict and `Q` of [`hull_analysis`] to round-off (relative `1e-9` in the tests).
    ForceClosure(Real),
    /// Neither shown here: [`hull_analysis`] decides.
    Undecided,
}

/// [`clearly_not_force_closure`] and [`small_hull_analysis`]'s verdict and `Q` from one build of
/// this module's hull, for deciding many grasps (`analysis::check_many`). Force closure is
/// answered only where [`small_hull_analysis`] would answer without Qhull (no facet's
/// hyperplane within `1e-9` of the origin) and `Q` clears the hull test's threshold by more than
/// round-off (`1e-12·scale`, as for refusals), so that Qhull's verdict is the same.
pub fn quick_closure(rows: Wrenches<'_>, settings: &ClosureSettings) -> QuickClosure {
    let Wrenches { rows: w, dim } = rows;
    if super::strictly_separated(rows) {
        return QuickClosure::NotForceClosure;
    }
    let Some(h) = build_small(w, dim, settings, false) else {
        return QuickClosure::Undecided;
    };
    let scale = wrench_scale(w);
    let Some(q) = h.quality else {
        return QuickClosure::Undecided;
    };
    if q < (settings.tolerance() - 1e-12) * scale {
        return QuickClosure::NotForceClosure;
    }
    if !clearly_force_closure(&h, w, settings) {
        return QuickClosure::Undecided;
    }
    QuickClosure::ForceClosure(q)
}

/// Whether `h`, this module's hull of the rows `w`, is force-closure as [`hull_analysis`]'s
/// would be, facet for facet: no facet's hyperplane within `1e-9·scale` of the origin (the strict
/// build refuses exactly those, where Qhull may answer from its perturbation) and `Q` above the
/// hull test's threshold by more than round-off (`1e-12·scale`). Where it holds, `h` may stand
/// for Qhull's hull ([`quick_closure`], and the grasp Algorithm 1 hands out under the margin
/// rule, `synthesis::OmegaC::Margin`).
pub(crate) fn clearly_force_closure(h: &FlatHull, w: &[Real], settings: &ClosureSettings) -> bool {
    let scale = wrench_scale(w);
    let on_origin = h.offsets().iter().any(|o| o.abs() <= DEGENERATE * scale);
    h.verdict.is_force_closure()
        && !on_origin
        && h.quality
            .is_some_and(|q| q > (settings.tolerance() + 1e-12) * scale)
}

fn build_small(
    wrenches: &[Real],
    dim: usize,
    settings: &ClosureSettings,
    strict: bool,
) -> Option<FlatHull> {
    build_small_or(wrenches, dim, settings, strict, false).ok()
}

/// [`build_small`], and where the build was tried and left the rows to Qhull, the lowest bound
/// on `Q` of the facets it made when `bound` asks for it ([`lowest_bound`]; `Err(None)` otherwise).
fn build_small_or(
    wrenches: &[Real],
    dim: usize,
    settings: &ClosureSettings,
    strict: bool,
    bound: bool,
) -> Result<FlatHull, Option<QBound>> {
    if dim > settings.max_hull_dim() {
        return Err(None);
    }
    let scale = wrench_scale(wrenches);
    if !suits(wrenches, dim, scale) {
        return Err(None);
    }
    SCRATCH.with(|s| {
        let mut s = s.borrow_mut();
        // The facets a failed build leaves are then its own, not a previous build's: the
        // bound depends on the rows alone, whichever thread computes it.
        s.faces.clear();
        let tolerances = tolerances(scale);
        if by_dim!(dim, build_in(wrenches, tolerances, strict, &mut s)).is_none() {
            return Err(bound
                .then(|| lowest_bound(&s.faces, Wrenches::new(wrenches, dim)))
                .flatten());
        }
        Ok(analysis(
            (&s.faces, &s.groups),
            wrenches,
            (dim, scale),
            settings,
            None,
        ))
    })
}

/// The tolerances `(eps, cop, pivot)` of a build whose largest coordinate is `scale`.
fn tolerances(scale: Real) -> (Real, Real, Real) {
    (DEGENERATE * scale, COPLANAR * scale, PIVOT * scale)
}

/// [`Builder::build`] in dimension `D`, with the tolerances `(eps, cop, pivot)`.
fn build_in<const D: usize>(
    w: &[Real],
    (eps, cop, pivot): (Real, Real, Real),
    strict: bool,
    s: &mut Scratch,
) -> Option<()> {
    // The caller checked that `w` is whole rows.
    let (rows, _) = w.as_chunks::<D>();
    Builder::<D> {
        w: rows,
        eps,
        cop,
        pivot,
        strict,
        s,
    }
    .build()
}

/// Whether `m` rows of dimension `dim` (flat in `w`, largest coordinate `scale`) suit this
/// module's hull: the checks [`build_small`] makes before building, but for the settings'
/// dimension limit.
fn suits(w: &[Real], dim: usize, scale: Real) -> bool {
    if !(2..=MAX_DIM).contains(&dim) || !w.len().is_multiple_of(dim) {
        return false;
    }
    let m = w.len() / dim;
    if m < dim + 1 || m > MAX_ROWS || w.iter().any(|x| !x.is_finite()) {
        return false;
    }
    let rows: Vec<&[Real]> = w.chunks_exact(dim).collect();
    !(1..m).any(|i| (0..i).any(|j| near(rows[i], rows[j], scale)))
}

/// Two rows at one point, within `1e-9` of the largest coordinate (a contact taken twice): which
/// is Qhull's vertex is its own choice, so such input is Qhull's.
fn near(a: &[Real], b: &[Real], scale: Real) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-9 * scale)
}

/// This module's hull grown one row at a time, for the region search's grown bases
/// (`basis::grow_basis`), which gain a row at each step and were rebuilt from scratch for each
/// (BENCHMARKS.md, "Grown basis hulls by insertion"): the rows taken in so far stay built, and a
/// new row is inserted as [`small_hull_analysis`]'s own build inserts every row after its first
/// simplex, so that a basis of `d + k` rows costs one build rather than `k`.
///
/// Its hull is the one the build from scratch would give of the same rows (conventions §4:
/// Qhull's, facet for facet, to rounding), with the rows taken in another order: every check of
/// that build is made on this one too, with the tolerances of the largest coordinate of all rows
/// (a row that raises it rebuilds from scratch, so that no decision was taken at a smaller
/// tolerance). Where a check fails, [`GrowingHull::hull`] says `None` and the caller builds from
/// scratch ([`small_hull_growing`]); the next row then rebuilds from scratch here too.
///
/// Unlike [`small_hull_flat`], it answers also where the origin lies on a facet's hyperplane. A
/// growth's hull is there on the boundary of closure, `Q` within round-off of 0 and below every
/// floor, so it is never a basis handed out; the growth only reads its closest facet to steer by.
/// The strict build left those rows to Qhull, which on the 12-D folding-ruler-10 was 4,463 Qhull
/// builds and 4.3 s of a default `analyze` (BENCHMARKS.md, "Basis growths keep their own hull
/// through the origin"). Where several facets pass through the origin, which one is closest is
/// a matter of round-off either way; any of them steers the growth soundly (`basis::grow_basis`
/// stops only on a hull with `Q ≥ q_min`).
pub(crate) struct GrowingHull {
    dim: usize,
    /// The rows taken in, flat, in the order given (row `i` is bit `i` of a facet's mask).
    rows: Vec<Real>,
    scale: Real,
    /// The order the rows were inserted in (the first simplex first).
    order: Vec<usize>,
    /// The first simplex's centre, inside every hull grown from it.
    centre: [Real; MAX_DIM],
    /// Whether the build so far passed every check; when not, the next row rebuilds.
    ok: bool,
    /// Facets below this index passed the final check against the rows before them
    /// ([`Builder::check_final`]); later rows were tested against them as they came in.
    checked: usize,
    s: Scratch,
}

thread_local! {
    /// The buffers of dropped [`GrowingHull`]s, so that a search's many growths reuse them.
    static GROWING: RefCell<Vec<Scratch>> = const { RefCell::new(Vec::new()) };
}

impl GrowingHull {
    /// The hull of the rows of `w`, built from scratch (the first simplex from among them).
    pub(crate) fn new(w: Wrenches<'_>) -> GrowingHull {
        let s = GROWING.with(|g| g.borrow_mut().pop()).unwrap_or_default();
        let mut h = GrowingHull {
            dim: w.dim,
            rows: w.rows.to_vec(),
            scale: wrench_scale(w.rows),
            order: Vec::new(),
            centre: [0.0; MAX_DIM],
            ok: false,
            checked: 0,
            s,
        };
        h.rebuild();
        h
    }

    /// How many rows were taken in.
    pub(crate) fn len(&self) -> usize {
        self.rows.len() / self.dim.max(1)
    }

    /// Takes in one more row (of the hull's dimension): its index is the count before.
    pub(crate) fn push(&mut self, row: &[Real]) {
        let (d, scale) = (self.dim, self.scale);
        let fresh = wrench_scale(row) > scale
            || row.len() != d
            || row.iter().any(|x| !x.is_finite())
            || self.rows.chunks_exact(d).any(|r| near(r, row, scale));
        self.rows.extend_from_slice(row);
        if !self.ok || fresh || self.len() > MAX_ROWS {
            self.scale = wrench_scale(&self.rows);
            self.rebuild();
            return;
        }
        let p = self.len() - 1;
        self.order.push(p);
        let born = self.order.len();
        let centre = self.centre;
        self.ok = by_dim!(
            d,
            insert_in(
                &self.rows,
                tolerances(scale),
                (p, born, &centre),
                &mut self.s
            )
        )
        .is_some();
    }

    /// The hull of the rows taken in, flat, with row `i` numbered `positions[i]` (a permutation
    /// of `0..len`); `None` where the build would leave the rows to Qhull (but for the origin on
    /// a facet's hyperplane, answered here), or where this order of insertion met a check that
    /// another might pass (build from scratch then).
    pub(crate) fn hull(
        &mut self,
        positions: &[usize],
        settings: &ClosureSettings,
    ) -> Option<FlatHull> {
        if !self.ok || self.dim > settings.max_hull_dim() || positions.len() != self.len() {
            return None;
        }
        let tol = tolerances(self.scale);
        let done = by_dim!(
            self.dim,
            finish_in(&self.rows, tol, (&self.order, self.checked), &mut self.s)
        );
        if done.is_none() {
            self.ok = false;
            return None;
        }
        self.checked = self.s.faces.len();
        Some(analysis(
            (&self.s.faces, &self.s.groups),
            &self.rows,
            (self.dim, self.scale),
            settings,
            Some(positions),
        ))
    }

    /// Builds the hull of every row from scratch, as [`build_small`] would.
    fn rebuild(&mut self) {
        self.checked = 0;
        self.order.clear();
        self.ok = suits(&self.rows, self.dim, self.scale)
            && by_dim!(
                self.dim,
                start_in(&self.rows, tolerances(self.scale), &mut self.s)
            )
            .map(|(order, centre)| {
                self.order = order;
                self.centre = centre;
            })
            .is_some();
    }
}

impl Drop for GrowingHull {
    fn drop(&mut self) {
        let s = std::mem::take(&mut self.s);
        // A few buffers are enough: growths are nested at most a level deep.
        GROWING.with(|g| {
            let mut g = g.borrow_mut();
            if g.len() < 4 {
                g.push(s);
            }
        });
    }
}

/// A builder in dimension `D` over the flat rows `w` (whole rows) and the buffers `s`.
fn builder<'a, const D: usize>(
    w: &'a [Real],
    (eps, cop, pivot): (Real, Real, Real),
    s: &'a mut Scratch,
) -> Builder<'a, D> {
    Builder::<D> {
        w: w.as_chunks::<D>().0,
        eps,
        cop,
        pivot,
        strict: true,
        s,
    }
}

/// [`Builder::start`] in dimension `D`.
fn start_in<const D: usize>(
    w: &[Real],
    tol: (Real, Real, Real),
    s: &mut Scratch,
) -> Option<(Vec<usize>, [Real; MAX_DIM])> {
    builder::<D>(w, tol, s).start()
}

/// [`Builder::insert`] in dimension `D` of row `p`, the `born`-th taken in, with the first
/// simplex's `centre`.
fn insert_in<const D: usize>(
    w: &[Real],
    tol: (Real, Real, Real),
    (p, born, centre): (usize, usize, &[Real; MAX_DIM]),
    s: &mut Scratch,
) -> Option<()> {
    builder::<D>(w, tol, s).insert(p, born, centre)
}

/// [`Builder::finish`] in dimension `D`, for the rows inserted in `order`, the facets from
/// `from` on not yet checked against the rows before them.
fn finish_in<const D: usize>(
    w: &[Real],
    tol: (Real, Real, Real),
    (order, from): (&[usize], usize),
    s: &mut Scratch,
) -> Option<()> {
    // Not strict: the growths' hulls steer by their closest facet also where it passes through
    // the origin (GrowingHull's docs).
    Builder {
        strict: false,
        ..builder::<D>(w, tol, s)
    }
    .finish(order, from)
}

/// One build: the rows, the tolerances and the buffers.
struct Builder<'a, const D: usize> {
    /// The rows.
    w: &'a [[Real; D]],
    eps: Real,
    cop: Real,
    pivot: Real,
    /// Whether the origin on a facet's hyperplane goes to Qhull (off only for
    /// [`small_hull_refusal`], where Qhull's perturbed answer can only be lower).
    strict: bool,
    s: &'a mut Scratch,
}

impl<const D: usize> Builder<'_, D> {
    fn row(&self, i: usize) -> &[Real; D] {
        &self.w[i]
    }

    /// The whole hull, or `None` on input this module leaves to Qhull.
    fn build(mut self) -> Option<()> {
        let (order, _) = self.start()?;
        self.finish(&order, 0)
    }

    /// Every row taken in, from the first simplex on: the order they were taken in and the
    /// simplex's centre (inside every hull grown from it), or `None` on input left to Qhull.
    fn start(&mut self) -> Option<(Vec<usize>, [Real; MAX_DIM])> {
        let m = self.w.len();
        let simplex = self.initial_simplex()?;
        let mut centre = [0.0; MAX_DIM];
        for &i in &simplex {
            for (c, x) in centre.iter_mut().zip(self.row(i)) {
                *c += x / (D + 1) as Real;
            }
        }
        let mut order: Vec<usize> = simplex.clone();
        order.extend((0..m).filter(|i| !simplex.contains(i)));
        self.s.faces.clear();
        self.simplex_faces(&simplex, &centre)?;
        self.s.live.clear();
        self.s.live.extend(0..=D as u32);
        for (step, &p) in order.iter().enumerate().skip(D + 1) {
            self.insert(p, step + 1, &centre)?;
        }
        Some((order, centre))
    }

    /// The checks after the rows of `order` were taken in (the live facets from index `from` on
    /// against the rows before them; those below were checked before), then the merged facets
    /// into the scratch buffer's groups; `None` on input left to Qhull.
    fn finish(&mut self, order: &[usize], from: usize) -> Option<()> {
        self.check_final(order, from)?;
        self.merge()?;
        self.check_vertices()?;
        // The origin on a facet's hyperplane: the grasp is on the boundary of closure, where
        // wrenches in a common subspace through the origin also make Qhull fail and build on its
        // perturbation (`HullAnalysis::joggle`); that hull is Qhull's to give.
        let on_origin = self
            .s
            .groups
            .iter()
            .any(|&(rep, _)| self.s.faces[rep as usize].offset.abs() <= self.eps);
        (!(self.strict && on_origin)).then_some(())
    }

    /// `d + 1` rows spanning the space: the row farthest from the mean, then each time the row
    /// farthest from the affine span of those chosen; `None` when a height is below the pivot
    /// tolerance (flat or nearly flat input: Qhull and the rank check decide it).
    fn initial_simplex(&self) -> Option<Vec<usize>> {
        let (d, m) = (D, self.w.len());
        let mut mean = [0.0; MAX_DIM];
        for i in 0..m {
            for (c, x) in mean.iter_mut().zip(self.row(i)) {
                *c += x / m as Real;
            }
        }
        let far = |v: &[Real]| (0..d).map(|c| (v[c] - mean[c]).powi(2)).sum::<Real>();
        let first = (0..m).max_by(|&a, &b| far(self.row(a)).total_cmp(&far(self.row(b))))?;
        let mut chosen = vec![first];
        let mut basis: Vec<[Real; MAX_DIM]> = Vec::with_capacity(d);
        while chosen.len() < d + 1 {
            let mut best: Option<(Real, usize, [Real; MAX_DIM])> = None;
            for r in (0..m).filter(|r| !chosen.contains(r)) {
                let mut v = [0.0; MAX_DIM];
                for ((x, a), b) in v.iter_mut().zip(self.row(r)).zip(self.row(first)) {
                    *x = a - b;
                }
                for e in &basis {
                    let p: Real = (0..d).map(|c| v[c] * e[c]).sum();
                    for c in 0..d {
                        v[c] -= p * e[c];
                    }
                }
                let n = (0..d).map(|c| v[c] * v[c]).sum::<Real>().sqrt();
                if best.is_none_or(|(bn, _, _)| n > bn) {
                    best = Some((n, r, v));
                }
            }
            let (n, r, mut v) = best?;
            if n <= self.pivot {
                return None;
            }
            for x in v.iter_mut().take(d) {
                *x /= n;
            }
            basis.push(v);
            chosen.push(r);
        }
        Some(chosen)
    }

    /// The `d + 1` facets of the first simplex, each opposite one of its vertices.
    fn simplex_faces(&mut self, simplex: &[usize], centre: &[Real; MAX_DIM]) -> Option<()> {
        let d = D;
        for skip in 0..=d {
            let mut verts = [0u8; MAX_DIM];
            let mut neigh = [0u32; MAX_DIM];
            let mut k = 0;
            for (j, &v) in simplex.iter().enumerate() {
                if j != skip {
                    verts[k] = v as u8;
                    // Across the ridge without vertex `v` lies the facet opposite `v`.
                    neigh[k] = j as u32;
                    k += 1;
                }
            }
            let f = self.face(verts, neigh, centre, d + 1)?;
            self.s.faces.push(f);
        }
        Some(())
    }

    /// A facet on `verts`, oriented away from `centre`; `None` when ill-conditioned.
    fn face(
        &self,
        verts: [u8; MAX_DIM],
        neigh: [u32; MAX_DIM],
        centre: &[Real; MAX_DIM],
        born: usize,
    ) -> Option<Face> {
        let d = D;
        let mut normal = hyperplane_normal::<D>(self.w, &verts[..d], self.pivot)?;
        let v0 = self.row(verts[0] as usize);
        let mut offset: Real = (0..d).map(|c| normal[c] * v0[c]).sum();
        let inside: Real = (0..d).map(|c| normal[c] * centre[c]).sum::<Real>() - offset;
        if inside.abs() <= self.eps {
            return None;
        }
        if inside > 0.0 {
            for x in normal.iter_mut().take(d) {
                *x = -*x;
            }
            offset = -offset;
        }
        let mask = verts[..d].iter().fold(0 as Mask, |a, &v| a | (1 << v));
        Some(Face {
            normal,
            offset,
            verts,
            neigh,
            mask,
            born,
            alive: true,
        })
    }

    fn distance(&self, f: &Face, p: usize) -> Real {
        let r = self.row(p);
        (0..D).map(|c| f.normal[c] * r[c]).sum::<Real>() - f.offset
    }

    /// Takes row `p` in (the `born`-th row of the insertion order): the facets it sees are
    /// replaced by the cones from their horizon ridges to `p`.
    fn insert(&mut self, p: usize, born: usize, centre: &[Real; MAX_DIM]) -> Option<()> {
        let d = D;
        let n = self.s.faces.len();
        self.s.visible.clear();
        self.s.is_visible.clear();
        self.s.is_visible.resize(n, false);
        self.s.dist.clear();
        self.s.dist.resize(n, 0.0);
        for li in 0..self.s.live.len() {
            let k = self.s.live[li] as usize;
            let h = self.distance(&self.s.faces[k], p);
            self.s.dist[k] = h;
            if h.abs() > self.cop && h.abs() <= self.eps {
                return None;
            }
            // On the facet's hyperplane counts as beneath it: cones from the horizon then lie
            // on that hyperplane too, and are merged with the facet at the end.
            if h > self.eps {
                self.s.visible.push(k as u32);
                self.s.is_visible[k] = true;
            }
        }
        if self.s.visible.is_empty() {
            return Some(());
        }
        self.s.created.clear();
        self.s.ridges.clear();
        for vi in 0..self.s.visible.len() {
            let k = self.s.visible[vi] as usize;
            for i in 0..d {
                let g = self.s.faces[k].neigh[i] as usize;
                if self.s.is_visible[g] {
                    continue;
                }
                self.cone(k, i, g, p, born, centre)?;
            }
        }
        for vi in 0..self.s.visible.len() {
            let k = self.s.visible[vi] as usize;
            self.s.faces[k].alive = false;
        }
        // Still ascending: the new facets' indices are above every old one.
        let faces = &self.s.faces;
        self.s.live.retain(|&k| faces[k as usize].alive);
        self.s.live.extend_from_slice(&self.s.created);
        self.link_cones()
    }

    /// The new facet on the ridge of visible facet `k` opposite its `i`-th vertex (shared with
    /// the hidden facet `g`) and `p`.
    fn cone(
        &mut self,
        k: usize,
        i: usize,
        g: usize,
        p: usize,
        born: usize,
        centre: &[Real; MAX_DIM],
    ) -> Option<()> {
        let d = D;
        let old = self.s.faces[k];
        let mut verts = old.verts;
        verts[i] = p as u8;
        let mut neigh = [u32::MAX; MAX_DIM];
        neigh[i] = g as u32;
        let f = match self.pencil(k, g, verts, neigh, born, centre) {
            Some(f) => f,
            None => self.face(verts, neigh, centre, born)?,
        };
        let id = self.s.faces.len();
        if id >= MAX_FACETS {
            return None;
        }
        self.s.faces.push(f);
        let slot = self.s.faces[g].neigh[..d]
            .iter()
            .position(|&x| x as usize == k)?;
        self.s.faces[g].neigh[slot] = id as u32;
        self.s.created.push(id as u32);
        // The new facet's other ridges each contain `p` and all but one vertex `v` of the old
        // ridge: the key is that old ridge's mask without `v`.
        let ridge = old.mask & !(1 << old.verts[i]);
        for j in (0..d).filter(|&j| j != i) {
            self.s
                .ridges
                .push((ridge & !(1 << verts[j]), id as u32, j as u8));
        }
        Some(())
    }

    /// The new facet on the ridge shared by the visible facet `k` and the hidden facet `g` and
    /// on the row being taken in, from their hyperplanes: the one of their pencil (the
    /// hyperplanes through the ridge) through that row, `d_k(p)·h_g − d_g(p)·h_k` normalized, in
    /// `O(d)` rather than an elimination. Kept only when it passes within round-off of every
    /// vertex and the row is far from `k`'s hyperplane (so the facet is not thin); otherwise
    /// `None`, and the elimination decides.
    fn pencil(
        &self,
        k: usize,
        g: usize,
        verts: [u8; MAX_DIM],
        neigh: [u32; MAX_DIM],
        born: usize,
        centre: &[Real; MAX_DIM],
    ) -> Option<Face> {
        let d = D;
        let (a, b) = (&self.s.faces[k], &self.s.faces[g]);
        let (da, db) = (self.s.dist[k], self.s.dist[g]);
        if da < self.pivot {
            return None;
        }
        let mut normal = [0.0; MAX_DIM];
        for ((x, nb), na) in normal.iter_mut().zip(&b.normal).zip(&a.normal).take(d) {
            *x = da * nb - db * na;
        }
        let len = normal[..d].iter().map(|x| x * x).sum::<Real>().sqrt();
        if len.is_nan() || len <= 0.0 {
            return None;
        }
        for x in normal.iter_mut().take(d) {
            *x /= len;
        }
        let offset = (da * b.offset - db * a.offset) / len;
        let fit = FIT * self.eps / DEGENERATE;
        let off = |x: &[Real]| (0..d).map(|c| normal[c] * x[c]).sum::<Real>() - offset;
        if verts[..d]
            .iter()
            .any(|&v| off(self.row(v as usize)).abs() > fit)
            || off(centre) >= -self.eps
        {
            return None;
        }
        Some(Face {
            normal,
            offset,
            verts,
            neigh,
            mask: verts[..d].iter().fold(0 as Mask, |m, &v| m | (1 << v)),
            born,
            alive: true,
        })
    }

    /// Pairs the new facets across the ridges through the new vertex (a hash table on the
    /// ridges' vertex masks); each such ridge must be shared by exactly two of them.
    fn link_cones(&mut self) -> Option<()> {
        const FREE: Mask = Mask::MAX;
        const USED: Mask = Mask::MAX - 1;
        let ridges = std::mem::take(&mut self.s.ridges);
        let bits = (2 * ridges.len())
            .next_power_of_two()
            .max(8)
            .trailing_zeros();
        let size = 1usize << bits;
        let mut table = std::mem::take(&mut self.s.table);
        table.clear();
        table.resize(size, (FREE, 0, 0));
        let mut paired = 0;
        for &(key, f, slot) in &ridges {
            let mut h = (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> (64 - bits)) as usize;
            loop {
                let (k2, f2, s2) = table[h];
                if k2 == FREE {
                    table[h] = (key, f, slot);
                    break;
                }
                if k2 == key {
                    self.s.faces[f as usize].neigh[slot as usize] = f2;
                    self.s.faces[f2 as usize].neigh[s2 as usize] = f;
                    table[h].0 = USED;
                    paired += 1;
                    break;
                }
                h = (h + 1) & (size - 1);
            }
        }
        let ok = 2 * paired == ridges.len();
        self.s.ridges = ridges;
        self.s.table = table;
        ok.then_some(())
    }

    /// Every row not a vertex of a live facet is on its hyperplane or inside it by more than
    /// the degeneracy margin. Rows taken in after a facet was made were tested against it then;
    /// the rest are here.
    fn check_final(&self, order: &[usize], from: usize) -> Option<()> {
        for f in self.s.faces[from..].iter().filter(|f| f.alive) {
            for &p in &order[..f.born] {
                let h = self.distance(f, p);
                if f.mask & (1 << p) == 0 && h >= -self.eps && h.abs() > self.cop {
                    return None;
                }
            }
        }
        Some(())
    }

    /// Merges neighbouring facets whose hyperplanes agree (the vertex of one that the other
    /// lacks lies on the other's hyperplane) into the groups of the scratch buffer, in the order
    /// of their first facet; `None` when two neighbours are neither merged nor clearly convex.
    fn merge(&mut self) -> Option<()> {
        let n = self.s.faces.len();
        let mut parent = std::mem::take(&mut self.s.parent);
        parent.clear();
        parent.extend(0..n as u32);
        fn root(parent: &mut [u32], mut k: usize) -> usize {
            while parent[k] as usize != k {
                parent[k] = parent[parent[k] as usize];
                k = parent[k] as usize;
            }
            k
        }
        for k in (0..n).filter(|&k| self.s.faces[k].alive) {
            let f = self.s.faces[k];
            for &g in &f.neigh[..D] {
                let other = self.s.faces[g as usize].mask & !f.mask;
                let h = self.distance(&f, other.trailing_zeros() as usize);
                if h.abs() <= self.cop {
                    let (a, b) = (root(&mut parent, k), root(&mut parent, g as usize));
                    // The smaller index stays the representative: the first facet made.
                    parent[a.max(b)] = a.min(b) as u32;
                } else if h >= -self.eps {
                    return None;
                }
            }
        }
        self.s.groups.clear();
        let mut slot = vec![u32::MAX; n];
        for k in (0..n).filter(|&k| self.s.faces[k].alive) {
            let r = root(&mut parent, k);
            if slot[r] == u32::MAX {
                slot[r] = self.s.groups.len() as u32;
                self.s.groups.push((r as u32, 0));
            }
            self.s.groups[slot[r] as usize].1 |= self.s.faces[k].mask;
        }
        self.s.parent = parent;
        Some(())
    }

    /// Every vertex of a merged facet is a vertex of the hull: the normals of the merged facets
    /// through it span the space. A vertex left in the middle of a merged face (a row taken in
    /// before rows beyond it on the same face) is not, and Qhull would not list it; such input is
    /// left to Qhull.
    fn check_vertices(&self) -> Option<()> {
        let d = D;
        let all = self.s.groups.iter().fold(0 as Mask, |a, g| a | g.1);
        // A vertex of a facet merged with no other is a vertex of the hull (that facet is a
        // simplex on the hull's boundary, and a simplex's vertices are its extreme points): only
        // the vertices of merged facets alone are tested. In 12-D a vertex has hundreds of
        // facets, and this test was most of a grown basis's hull (BENCHMARKS.md, "Grown basis
        // hulls by insertion").
        let simple = self
            .s
            .groups
            .iter()
            .filter(|g| g.1.count_ones() as usize == d)
            .fold(0 as Mask, |a, g| a | g.1);
        for v in bits(all & !simple) {
            let mut basis = [[0.0; MAX_DIM]; D];
            let mut rank = 0;
            for &(rep, mask) in &self.s.groups {
                if rank == d {
                    break;
                }
                if mask & (1 << v) == 0 {
                    continue;
                }
                let mut u = self.s.faces[rep as usize].normal;
                for e in &basis[..rank] {
                    let p: Real = (0..d).map(|c| u[c] * e[c]).sum();
                    for c in 0..d {
                        u[c] -= p * e[c];
                    }
                }
                let len = (0..d).map(|c| u[c] * u[c]).sum::<Real>().sqrt();
                if len > 1e-6 {
                    for x in u.iter_mut().take(d) {
                        *x /= len;
                    }
                    basis[rank] = u;
                    rank += 1;
                } else if len > 1e-9 {
                    return None;
                }
            }
            if rank < d {
                return None;
            }
        }
        Some(())
    }
}

/// The set bits of `mask` (row indices of a vertex set), lowest first.
fn bits(mut mask: Mask) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (mask != 0).then(|| {
            let v = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            v
        })
    })
}

/// The unit normal of the hyperplane through rows `verts` of `w` (`d` of them), by Gaussian
/// elimination with full pivoting on their differences; `None` when a pivot is below `pivot`.
fn hyperplane_normal<const D: usize>(
    w: &[[Real; D]],
    verts: &[u8],
    pivot: Real,
) -> Option<[Real; MAX_DIM]> {
    let d = D;
    let row = |i: u8| &w[i as usize];
    let v0 = row(verts[0]);
    let mut a = [[0.0; D]; D];
    for (r, &v) in verts[1..d].iter().enumerate() {
        for c in 0..d {
            a[r][c] = row(v)[c] - v0[c];
        }
    }
    let rows = d - 1;
    let mut cols: [usize; D] = std::array::from_fn(|c| c);
    for k in 0..rows {
        let (mut br, mut bc, mut bv) = (k, k, -1.0);
        for (r, ar) in a.iter().enumerate().take(rows).skip(k) {
            for (c, &col) in cols.iter().enumerate().take(d).skip(k) {
                if ar[col].abs() > bv {
                    (br, bc, bv) = (r, c, ar[col].abs());
                }
            }
        }
        if bv <= pivot {
            return None;
        }
        a.swap(k, br);
        cols.swap(k, bc);
        let pc = cols[k];
        for r in k + 1..rows {
            let f = a[r][pc] / a[k][pc];
            if f != 0.0 {
                for &c in &cols[k..d] {
                    a[r][c] -= f * a[k][c];
                }
            }
        }
    }
    // The column left without a pivot is free: its coordinate 1, the others by back substitution.
    let mut n = [0.0; MAX_DIM];
    let free = cols[rows];
    n[free] = 1.0;
    for k in (0..rows).rev() {
        let pc = cols[k];
        let s: Real = cols[k + 1..d].iter().map(|&c| a[k][c] * n[c]).sum();
        n[pc] = -s / a[k][pc];
    }
    let len = n[..d].iter().map(|x| x * x).sum::<Real>().sqrt();
    for x in n.iter_mut().take(d) {
        *x /= len;
    }
    Some(n)
}

/// The [`HullAnalysis`] of the merged facets, as [`hull_analysis`] would state it (flat), with
/// row `i` numbered `positions[i]` when given (its own index otherwise).
fn analysis(
    (faces, groups): (&[Face], &[(u32, Mask)]),
    w: &[Real],
    (d, scale): (usize, Real),
    settings: &ClosureSettings,
    positions: Option<&[usize]>,
) -> FlatHull {
    let m = w.len() / d;
    let mut hull = FlatHull::new(d, groups.len(), vec![false; m]);
    let mut verts: Vec<usize> = Vec::with_capacity(MAX_ROWS);
    for &(rep, mask) in groups {
        let f = &faces[rep as usize];
        match positions {
            None => hull.push(&f.normal, f.offset, bits(mask)),
            Some(p) => {
                // Ascending, as a build of the rows in that order lists them.
                verts.clear();
                verts.extend(bits(mask).map(|v| p[v]));
                verts.sort_unstable();
                hull.push(&f.normal, f.offset, verts.iter().copied());
            }
        }
    }
    for v in bits(groups.iter().fold(0, |a, g| a | g.1)) {
        hull.is_vertex[positions.map_or(v, |p| p[v])] = true;
    }
    let (closest, q) = hull
        .offsets()
        .iter()
        .copied()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("a simplex has facets");
    hull.verdict = if q > settings.tolerance() * scale {
        ClosureVerdict::ForceClosure
    } else {
        ClosureVerdict::NotForceClosure(NotClosure::OriginNotInterior)
    };
    hull.quality = Some(q);
    hull.closest = Some(closest);
    hull
}

#[cfg(test)]
mod tests {
    use super::super::hull::Facet;
    use super::super::test_sets::{flat, octahedron, shifted, square};
    use super::*;
    use approx::assert_abs_diff_eq;
    use rand::{Rng, SeedableRng};

    /// Whether `a` (this module's) and `b` (Qhull's) are the same analysis: verdict, rank,
    /// vertices, the same facets by vertex set with normals and offsets within `tol`, and `Q`.
    pub(crate) fn same_hull(a: &HullAnalysis, b: &HullAnalysis, tol: Real) -> Result<(), String> {
        if a.verdict != b.verdict || a.rank != b.rank || a.is_vertex != b.is_vertex {
            return Err(format!("verdict/rank/vertices: {a:?} vs {b:?}"));
        }
        if a.facets.len() != b.facets.len() {
            return Err(format!("{} vs {} facets", a.facets.len(), b.facets.len()));
        }
        let mut fb: Vec<&Facet> = b.facets.iter().collect();
        fb.sort_by(|x, y| x.wrenches.cmp(&y.wrenches));
        for f in &a.facets {
            let k = fb
                .binary_search_by(|g| g.wrenches.cmp(&f.wrenches))
                .map_err(|_| format!("facet {:?} not in Qhull's", f.wrenches))?;
            let g = fb[k];
            let dn = f.normal.iter().zip(&g.normal).map(|(x, y)| (x - y).abs());
            if dn.fold(0.0, Real::max) > tol || (f.offset - g.offset).abs() > tol {
                return Err(format!("facet {:?}: {f:?} vs {g:?}", f.wrenches));
            }
        }
        match (a.quality, b.quality) {
            (Some(x), Some(y)) if (x - y).abs() <= tol => Ok(()),
            (x, y) => Err(format!("Q {x:?} vs {y:?}")),
        }
    }

    #[test]
    fn known_sets_agree_with_qhull() {
        let s = ClosureSettings::default();
        // The regular tetrahedron around the origin: facets `±x ± y ± z = −1`, Q = 1/√3.
        let tetra = vec![
            1.0, 1.0, 1.0, 1.0, -1.0, -1.0, -1.0, 1.0, -1.0, -1.0, -1.0, 1.0,
        ];
        let h = try_small_hull(Wrenches::new(&tetra, 3), &s).expect("in general position");
        assert!((h.quality.unwrap() - 1.0 / Real::sqrt(3.0)).abs() < 1e-12);
        assert_eq!(h.facets.len(), 4);
        same_hull(&h, &hull_analysis(Wrenches::new(&tetra, 3), &s), 1e-12).unwrap();
        // The square's edge midpoint lies on a facet, and the octahedron's equator is a square
        // on the way (four vertices in one plane): rows on facets, which are merged or skipped
        // as Qhull does.
        for (w, d, q) in [square(), octahedron()] {
            let h = small_hull_analysis(Wrenches::new(&w, d), &s);
            assert!((h.quality.unwrap() - q).abs() < 1e-12);
            same_hull(&h, &hull_analysis(Wrenches::new(&w, d), &s), 1e-12).unwrap();
        }
        let (w, d) = shifted((tetra, 3, 0.0), 3.0);
        let h = try_small_hull(Wrenches::new(&w, d), &s).unwrap();
        assert!(!h.verdict.is_force_closure());
        same_hull(&h, &hull_analysis(Wrenches::new(&w, d), &s), 1e-12).unwrap();
    }

    #[test]
    fn random_sets_agree_with_qhull_in_every_served_dimension() {
        let s = ClosureSettings::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(20);
        let mut served = 0;
        for trial in 0..600 {
            let d = 2 + trial % 7;
            let m = rng.random_range(d + 1..=(3 * d).min(MAX_ROWS));
            let shift: Real = rng.random_range(-0.5..0.5);
            let w: Vec<Real> = (0..m * d)
                .map(|_| rng.random_range(-1.0..1.0) + shift)
                .collect();
            let q = hull_analysis(Wrenches::new(&w, d), &s);
            if let Some(h) = try_small_hull(Wrenches::new(&w, d), &s) {
                served += 1;
                same_hull(&h, &q, 1e-9).unwrap_or_else(|e| panic!("{d}-D, {m} rows: {e}"));
            }
            assert_eq!(
                small_hull_analysis(Wrenches::new(&w, d), &s).verdict,
                q.verdict
            );
        }
        assert!(served > 590, "{served} of 600 in general position");
    }

    /// The rows of five contacts' 8-edge pyramids in `d` dimensions, each contact's force mapped
    /// by a random linear map; a share `noisy` of the rows is moved by up to `1e-11` in each
    /// coordinate, as a nearly flat mesh face moves them.
    fn pyramid_rows(rng: &mut rand_chacha::ChaCha8Rng, d: usize, noisy: f64) -> Vec<Real> {
        let mut w = Vec::new();
        for _ in 0..5 {
            let map: Vec<Real> = (0..3 * d).map(|_| rng.random_range(-1.0..1.0)).collect();
            for e in 0..8 {
                let t = e as Real * std::f64::consts::TAU / 8.0;
                let f = [0.5 * t.cos(), 0.5 * t.sin(), 1.0];
                let noise = if noisy > 0.0 && rng.random_bool(noisy) {
                    1e-11
                } else {
                    0.0
                };
                w.extend((0..d).map(|r| {
                    let exact = (0..3).map(|c| map[r * 3 + c] * f[c]).sum::<Real>();
                    if noise > 0.0 {
                        exact + noise * rng.random_range(-1.0..1.0)
                    } else {
                        exact
                    }
                }));
            }
        }
        w
    }

    /// Spatial grasps are the hardest input served: each contact's `m` pyramid edges lie on one
    /// plane (an `m`-gon), so most facets are merged, and five 8-edge contacts are 40 rows.
    #[test]
    fn pyramid_rows_of_five_contacts_agree_with_qhull() {
        let s = ClosureSettings::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(33);
        let mut served = 0;
        let trials = 12;
        for trial in 0..trials {
            let d = 6 + trial % 3;
            let w = pyramid_rows(&mut rng, d, 0.0);
            let q = hull_analysis(Wrenches::new(&w, d), &s);
            if let Some(h) = try_small_hull(Wrenches::new(&w, d), &s) {
                served += 1;
                same_hull(&h, &q, 1e-9).unwrap_or_else(|e| panic!("{d}-D, 40 rows: {e}"));
            }
        }
        assert!(served >= trials / 2, "{served} of {trials} served");
    }

    /// Pyramid rows as a mesh gives them: each contact's plane off by `1e-11` here and there
    /// (nearly flat faces), which leaves many builds to Qhull. Where it does, the facets made on
    /// the way still bound `Q` from above, along a unit direction, and where the build answers,
    /// it is [`small_hull_steering`]'s answer.
    #[test]
    fn facets_of_a_build_left_to_qhull_bound_its_quality() {
        let s = ClosureSettings::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(34);
        let (mut left, mut bounded) = (0, 0);
        for trial in 0..24 {
            let d = 6 + trial % 3;
            let w = pyramid_rows(&mut rng, d, 0.3);
            let rows = Wrenches::new(&w, d);
            match small_hull_steering_or_bound(rows, &s) {
                Ok(h) => assert_eq!(Some(h), small_hull_steering(rows, &s)),
                Err(bound) => {
                    left += 1;
                    assert_eq!(small_hull_steering(rows, &s), None);
                    let Some(b) = bound else { continue };
                    bounded += 1;
                    let norm = b.direction.iter().map(|x| x * x).sum::<Real>().sqrt();
                    assert_abs_diff_eq!(norm, 1.0, epsilon = 1e-12);
                    let top = w
                        .chunks_exact(d)
                        .map(|r| b.direction.iter().zip(r).map(|(a, x)| a * x).sum::<Real>())
                        .fold(Real::NEG_INFINITY, Real::max);
                    assert_abs_diff_eq!(b.bound, top, epsilon = 1e-15);
                    let q = hull_analysis(rows, &s);
                    if let Some(qq) = q.quality.filter(|_| q.verdict.is_force_closure()) {
                        assert!(
                            qq <= b.bound + 1e-12,
                            "{d}-D: Q {qq} above the bound {}",
                            b.bound
                        );
                    }
                }
            }
        }
        assert!(
            left >= 4 && bounded == left,
            "{left} left to Qhull, {bounded} bounded"
        );
    }

    /// Grows a hull from the first `start` rows of `w` (dimension `d`), a row at a time, and
    /// compares each hull with a build from scratch of the same rows laid out in the order
    /// `layout` (`layout[i]`: where row `i` goes; rows beyond the count so far are skipped) and
    /// with Qhull's. Returns how many grown hulls answered and how many scratch builds did.
    fn grow_and_compare(w: &[Real], d: usize, start: usize, layout: &[usize]) -> (usize, usize) {
        let s = ClosureSettings::default();
        let m = w.len() / d;
        let mut g = GrowingHull::new(Wrenches::new(&w[..start * d], d));
        let (mut grown, mut scratch) = (0, 0);
        for n in start..=m {
            if n > start {
                g.push(&w[(n - 1) * d..n * d]);
            }
            assert_eq!(g.len(), n);
            // The rows taken in, in the layout's order restricted to them.
            let mut ids: Vec<usize> = (0..n).collect();
            ids.sort_by_key(|&i| layout[i]);
            let mut positions = vec![0; n];
            let mut laid = Vec::with_capacity(n * d);
            for (k, &i) in ids.iter().enumerate() {
                positions[i] = k;
                laid.extend_from_slice(&w[i * d..(i + 1) * d]);
            }
            let fresh = try_small_hull(Wrenches::new(&laid, d), &s);
            scratch += usize::from(fresh.is_some());
            let Some(h) = g.hull(&positions, &s) else {
                continue;
            };
            grown += 1;
            let h = h.to_analysis();
            let q = hull_analysis(Wrenches::new(&laid, d), &s);
            same_hull(&h, &q, 1e-9).unwrap_or_else(|e| panic!("{d}-D, {n} rows, Qhull: {e}"));
            if let Some(f) = fresh {
                same_hull(&h, &f, 1e-9)
                    .unwrap_or_else(|e| panic!("{d}-D, {n} rows, from scratch: {e}"));
            }
        }
        (grown, scratch)
    }

    /// A hull grown a row at a time is the hull built from scratch (and Qhull's): facets by
    /// vertex set, normals and offsets within `1e-9`, in every served dimension, with the rows
    /// numbered in another order than they were taken in, and up to the 12-D bases of 13–20 rows
    /// the region search grows on a 10-link chain.
    #[test]
    fn grown_hulls_are_the_hulls_built_from_scratch() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(34);
        let (mut grown, mut scratch) = (0, 0);
        for trial in 0..120 {
            let d = 2 + trial % 11;
            let m = (d + 1 + rng.random_range(1..=d.min(8))).min(MAX_ROWS);
            let shift: Real = rng.random_range(-0.3..0.3);
            let w: Vec<Real> = (0..m * d)
                .map(|_| rng.random_range(-1.0..1.0) + shift)
                .collect();
            let mut layout: Vec<usize> = (0..m).collect();
            for i in (1..m).rev() {
                layout.swap(i, rng.random_range(0..=i));
            }
            let (g, f) = grow_and_compare(&w, d, d + 1, &layout);
            grown += g;
            scratch += f;
        }
        // Random rows are in general position: nearly every hull answers, grown as from scratch.
        assert!(
            grown * 100 >= scratch * 98,
            "{grown} grown, {scratch} from scratch"
        );
        assert!(scratch > 400, "{scratch} answered from scratch");
    }

    /// A row that raises the largest coordinate rebuilds (the tolerances follow it), a repeated
    /// row leaves the hull to Qhull as a build from scratch does, and the hull grows on after.
    #[test]
    fn grown_hulls_follow_the_scale_and_refuse_repeated_rows() {
        let s = ClosureSettings::default();
        let tetra = [
            1.0, 1.0, 1.0, 1.0, -1.0, -1.0, -1.0, 1.0, -1.0, -1.0, -1.0, 1.0,
        ];
        let mut g = GrowingHull::new(Wrenches::new(&tetra, 3));
        let id = |n: usize| (0..n).collect::<Vec<_>>();
        assert_eq!(g.hull(&id(4), &s).unwrap().facet_count(), 4);
        g.push(&[1.0, 1.0, 1.0]);
        assert!(g.hull(&id(5), &s).is_none(), "a repeated row is Qhull's");
        let mut w = tetra.to_vec();
        w.extend([1.0, 1.0, 1.0]);
        assert!(try_small_hull(Wrenches::new(&w, 3), &s).is_none());
        // The octahedron's far vertices, one of them beyond the scale so far.
        let mut g = GrowingHull::new(Wrenches::new(&tetra, 3));
        let mut w = tetra.to_vec();
        for row in [[3.0, 0.0, 0.0], [0.0, -2.0, 0.5], [0.2, 0.1, -4.0]] {
            g.push(&row);
            w.extend(row);
            let n = w.len() / 3;
            let h = g
                .hull(&id(n), &s)
                .expect("in general position")
                .to_analysis();
            same_hull(&h, &hull_analysis(Wrenches::new(&w, 3), &s), 1e-12).unwrap();
        }
    }

    /// A growth's hull with the origin on a facet's hyperplane (a face of the tetrahedron in the
    /// plane `z = 0`, around the origin) is answered here, grown or built from scratch, where the
    /// strict build leaves it to Qhull; it is Qhull's hull facet for facet, with `Q` at 0.
    #[test]
    fn grown_hulls_answer_with_the_origin_on_a_facet() {
        let s = ClosureSettings::default();
        let w = [
            1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, -1.0, 0.0, 0.2, 0.3, 1.0, 0.1, 0.1, 0.5,
        ];
        assert!(
            try_small_hull(Wrenches::new(&w, 3), &s).is_none(),
            "strict: Qhull's"
        );
        let qhull = hull_analysis(Wrenches::new(&w, 3), &s);
        assert_eq!(qhull.joggle, 0.0);
        let mut g = GrowingHull::new(Wrenches::new(&w[..12], 3));
        g.push(&w[12..]);
        let grown = g.hull(&[0, 1, 2, 3, 4], &s).expect("answered here");
        let scratch = small_hull_growing(Wrenches::new(&w, 3), &s);
        for h in [grown, scratch] {
            let h = h.to_analysis();
            same_hull(&h, &qhull, 1e-12).unwrap();
            assert!(h.quality.unwrap().abs() <= 1e-15);
            assert!(!h.verdict.is_force_closure());
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        /// Over random rows (2–8 dimensions, a simplex and up to 2·d more rows, shifted off the
        /// origin or not), the grown hull is the hull built from scratch of the same rows laid
        /// out in a random order, and Qhull's.
        #[test]
        fn grown_hull_is_the_scratch_hull(
            d in 2usize..=8,
            extra in 1usize..=16,
            shift in -0.4f64..0.4,
            seed in proptest::prelude::any::<u64>(),
        ) {
            let m = d + 1 + extra.min(2 * d);
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let w: Vec<Real> = (0..m * d).map(|_| rng.random_range(-1.0..1.0) + shift).collect();
            let mut layout: Vec<usize> = (0..m).collect();
            for i in (1..m).rev() {
                layout.swap(i, rng.random_range(0..=i));
            }
            let start = rng.random_range(d + 1..=m);
            let (grown, scratch) = grow_and_compare(&w, d, start, &layout);
            proptest::prop_assert!(grown + 1 >= scratch, "{} grown, {} from scratch", grown, scratch);
        }
    }

    #[test]
    fn degenerate_input_goes_to_qhull() {
        let s = ClosureSettings::default();
        // Flat, too few rows, a repeated row, non-finite, too many rows.
        let (fw, fd) = flat();
        let (mut sq, _, _) = square();
        sq.extend([1.0, 1.0]);
        let nan = vec![1.0, Real::NAN, -1.0, 1.0, -1.0, -1.0, 1.0, -1.0];
        let many: Vec<Real> = (0..(MAX_ROWS + 1) * 3)
            .map(|k| (k as Real * 0.37).sin())
            .collect();
        let cases: Vec<(&[Real], usize)> =
            vec![(&fw, fd), (&fw[..9], fd), (&sq, 2), (&nan, 2), (&many, 3)];
        for (w, d) in cases {
            assert!(
                try_small_hull(Wrenches::new(w, d), &s).is_none(),
                "{d}-D {w:?}"
            );
            assert_eq!(
                small_hull_analysis(Wrenches::new(w, d), &s),
                hull_analysis(Wrenches::new(w, d), &s)
            );
        }
        // A row in the middle of an octahedron's edge lies on two facets: served, no vertex.
        let (mut oct, _, _) = octahedron();
        oct.extend([1.0, 1.0, 0.0]);
        let h = small_hull_analysis(Wrenches::new(&oct, 3), &s);
        assert!(!h.is_vertex[6]);
        same_hull(&h, &hull_analysis(Wrenches::new(&oct, 3), &s), 1e-12).unwrap();
        // Above the hull test's dimension limit, the hull-free answer, as hull_analysis gives.
        let low = ClosureSettings::builder().max_hull_dim(2).build().unwrap();
        let (w, d, _) = octahedron();
        assert_eq!(
            small_hull_analysis(Wrenches::new(&w, d), &low),
            hull_analysis(Wrenches::new(&w, d), &low)
        );
    }
}
