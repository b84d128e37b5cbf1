//! Which points of grown regions the guarantee also covers between samples (docs/spatial.md §14,
//! Claim 3): a point is certified when every convex piece of surface it stands for passes its
//! region's rule at the piece's corners ([`ContactWrenches::stand_ins`]), with the same zones
//! and the same row test that grew the region.

use super::admission::{Incident, RowTest, ZoneSets};
use super::region::{ContactRegion, RegionRule};
use crate::closure::FlatHull;
use crate::math::Real;
use crate::surface::{ContactWrenches, Zone};

/// The test the regions were grown by, for [`certified_points`].
#[derive(Clone, Copy, Debug)]
pub(crate) enum GrownBy<'a> {
    /// The zones of the facets of `hull`, whose vertex `j` is grasp primitive row `rows[j]`
    /// (`None`: row `j` itself, the whole hull), with `constrained[r]` saying whether grasp row `r`
    /// constrains its contact.
    Facets {
        /// The hull whose facets the zones are.
        hull: &'a FlatHull,
        /// The grasp rows of its vertices (a sub-polytope's basis), or `None` for every row.
        rows: Option<&'a [usize]>,
        /// Per grasp row: whether it is a vertex (constrains its contact).
        constrained: &'a [bool],
    },
    /// The ball rule with the certified quality bound `bound` ([`super::ball_regions`]).
    Balls {
        /// `Q_lb`.
        bound: Real,
    },
}

/// For each region of `regions` (grown from `grasp` by `grown` and `rule` at `q_min =
/// min_quality`), its points each of whose pieces passes the same test at its corners: for the
/// zones, one primitive meeting every facet of a set at every corner; for the balls, every
/// corner's rows within `Q_lb − q_min` of the contact's. In the region's order; the contact's own
/// point is tested like every other (the flood fill admits it untested). Empty lists when the
/// geometry has no stand-ins.
pub(crate) fn certified_points<W: ContactWrenches + ?Sized>(
    table: &W,
    grasp: &[usize],
    regions: &[ContactRegion],
    grown: GrownBy<'_>,
    rule: RegionRule,
    min_quality: Real,
) -> Vec<Vec<usize>> {
    let (per, d) = (table.primitives_per_point(), table.dim());
    let block = per * d;
    let mut rows = Vec::new();
    // Whether every piece of point `i` passes `piece(rows, corners)`.
    let mut pieces_pass = |i: usize, piece: &mut dyn FnMut(&[Real], usize) -> bool| -> bool {
        let Some(corners) = table.stand_ins(i, &mut rows) else {
            return false;
        };
        let size = corners * block;
        size > 0 && !rows.is_empty() && rows.chunks(size).all(|p| piece(p, corners))
    };
    match grown {
        GrownBy::Facets {
            hull,
            rows: basis_rows,
            constrained,
        } => {
            let mut incident = Incident::default();
            let row_of = |j: usize| match basis_rows {
                Some(rows) => rows.get(j).copied(),
                None => Some(j),
            };
            incident.build(hull, &row_of, grasp.len() * per);
            let normals = hull.normals();
            let mut sets = ZoneSets::default();
            regions
                .iter()
                .map(|r| {
                    sets.build(&incident, constrained, (r.contact, per), rule);
                    let zone = Zone::new(normals.rows, normals.dim, &sets.facets, &sets.ends);
                    let test = RowTest::new(table, zone, min_quality);
                    r.indices
                        .iter()
                        .copied()
                        .filter(|&i| {
                            pieces_pass(i, &mut |p, corners| test.admits_corners(p, corners))
                        })
                        .collect()
                })
                .collect()
        }
        GrownBy::Balls { bound } => {
            // The margin the ball rule keeps from round-off, as it grew the regions.
            let eps = (bound - min_quality) * (1.0 - 1e-9);
            let eps2 = if eps > 0.0 { eps * eps } else { -1.0 };
            regions
                .iter()
                .map(|r| {
                    let start = table.point_primitives(grasp[r.contact]);
                    r.indices
                        .iter()
                        .copied()
                        .filter(|&i| {
                            pieces_pass(i, &mut |p, _| {
                                p.chunks(block).all(|corner| {
                                    (0..per).all(|c| {
                                        let (a, b) = (
                                            &corner[c * d..(c + 1) * d],
                                            &start[c * d..(c + 1) * d],
                                        );
                                        let d2: Real =
                                            a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
                                        d2 < eps2
                                    })
                                })
                            })
                        })
                        .collect()
                })
                .collect()
        }
    }
}
