//! Algorithm 2's admission test: the zone of each contact (the facets at its constrained rows,
//! grouped by the region rule) and the test of a point against it, the geometry's own
//! ([`ContactWrenches::fast_test`], the planar charts) or on the point's primitive wrenches.

use super::region::RegionRule;
use crate::closure::{dot, FlatHull};
use crate::math::Real;
use crate::surface::{Admission, ContactWrenches, Zone};

/// The facets incident to each grasp primitive row (`row_of` as in [`super::facet_regions`]), as
/// one list: row `r`'s facets are `list[start[r]..start[r + 1]]`, in facet order.
#[derive(Default)]
pub(super) struct Incident {
    start: Vec<usize>,
    list: Vec<usize>,
}

impl Incident {
    /// The incidences of `facets`' vertices that are grasp rows below `rows`.
    pub(super) fn build(
        &mut self,
        facets: &FlatHull,
        row_of: &dyn Fn(usize) -> Option<usize>,
        rows: usize,
    ) {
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
    /// Row `r`'s facets.
    pub(super) fn of(&self, r: usize) -> &[usize] {
        &self.list[self.start[r]..self.start[r + 1]]
    }
}

/// The constraint sets of one contact's zone, as facet indices: a [`Zone`] with the hull's
/// normals.
#[derive(Default)]
pub(super) struct ZoneSets {
    /// The sets' facets, one set after another.
    pub(super) facets: Vec<usize>,
    /// Where each set ends in `facets`.
    pub(super) ends: Vec<usize>,
}

impl ZoneSets {
    /// The zone of contact `k` (`per` rows a contact): the facets at its constrained rows, one
    /// constraint set for the paper rule (every facet once, in facet order) and one per row for
    /// the primitive rule (its facets in facet order).
    pub(super) fn build(
        &mut self,
        incident: &Incident,
        is_vertex: &[bool],
        (k, per): (usize, usize),
        rule: RegionRule,
    ) {
        self.facets.clear();
        self.ends.clear();
        let rows = (0..per).map(|c| k * per + c).filter(|&r| is_vertex[r]);
        match rule {
            RegionRule::Paper => {
                self.facets
                    .extend(rows.flat_map(|r| incident.of(r).iter().copied()));
                self.facets.sort_unstable();
                self.facets.dedup();
                self.ends.push(self.facets.len());
            }
            RegionRule::Primitive => {
                for r in rows {
                    self.facets.extend_from_slice(incident.of(r));
                    self.ends.push(self.facets.len());
                }
            }
        }
    }
}

/// The test of a zone on the primitive wrenches themselves: for every set, one primitive `w` of
/// the point with `u_F · w ≥ q` for every facet `F` of the set. What a geometry without a test of
/// its own is tested with.
pub(super) struct RowTest<'a, W: ?Sized> {
    table: &'a W,
    zone: Zone<'a>,
    q: Real,
}

impl<'a, W: ContactWrenches + ?Sized> RowTest<'a, W> {
    /// The test of `zone` at `q_min = q` on `table`'s rows.
    pub(super) fn new(table: &'a W, zone: Zone<'a>, q: Real) -> Self {
        RowTest { table, zone, q }
    }
    /// Whether a convex piece of surface passes the zone: for every set, one primitive
    /// whose rows at every corner of the piece (`corners` blocks of `primitives_per_point` rows
    /// in `rows`) satisfy `u_F · w ≥ q` for every facet `F` of the set. The rows are affine on
    /// the piece, so the primitive then passes at each of its points (`super::certify`).
    pub(super) fn admits_corners(&self, rows: &[Real], corners: usize) -> bool {
        let (table, zone, q) = (self.table, &self.zone, self.q);
        let (per, d) = (table.primitives_per_point(), table.dim());
        zone.sets().all(|set| {
            (0..per).any(|c| {
                (0..corners).all(|k| {
                    let w = &rows[(k * per + c) * d..(k * per + c + 1) * d];
                    set.iter().all(|&f| dot(zone.normal(f), w) >= q)
                })
            })
        })
    }
}

impl<W: ContactWrenches + ?Sized> Admission for RowTest<'_, W> {
    fn admits(&mut self, i: usize) -> bool {
        let (table, zone, q) = (self.table, &self.zone, self.q);
        let per = table.primitives_per_point();
        zone.sets().all(|set| {
            (0..per).any(|c| {
                let w = table.primitive(i, c);
                set.iter().all(|&f| dot(zone.normal(f), w) >= q)
            })
        })
    }
}

/// One contact's test: the geometry's own when it has one, else the test on the rows.
pub(super) enum Test<'a, W: ContactWrenches + 'a> {
    /// [`ContactWrenches::fast_test`].
    Fast(W::FastTest<'a>),
    /// [`RowTest`].
    Rows(RowTest<'a, W>),
}

impl<'a, W: ContactWrenches> Test<'a, W> {
    /// The test of `zone` at `q_min = q` for the points of `body`.
    pub(super) fn new(table: &'a W, zone: Zone<'a>, body: usize, q: Real) -> Self {
        match table.fast_test(&zone, body, q) {
            Some(t) => Test::Fast(t),
            None => Test::Rows(RowTest { table, zone, q }),
        }
    }
    /// Whether point `i` is admitted.
    #[inline]
    pub(super) fn admits(&mut self, i: usize) -> bool {
        match self {
            Test::Fast(t) => t.admits(i),
            Test::Rows(t) => t.admits(i),
        }
    }
}
