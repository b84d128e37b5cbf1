//! The one measure of a region and of its body, which every share of a region is: arc length and
//! boundary length on the plane, area in space ([`ContactSurface::region_measure`],
//! [`ContactSurface::body_measure`]).

use super::region::ContactRegion;
use crate::math::Real;
use crate::surface::ContactSurface;

/// A region's share of its body: its measure `region` ÷ the body's measure `body`, in `[0, 1]`
/// (0 for a body without measure).
pub(crate) fn share(region: Real, body: Real) -> Real {
    if body > 0.0 {
        (region / body).min(1.0)
    } else {
        0.0
    }
}

/// The measure of a region ([`ContactSurface::region_measure`]): on the plane its arc length, the
/// sum of the distances between neighbouring points both in it; in space the area its samples
/// stand for.
pub fn region_arc_length<S: ContactSurface + ?Sized>(surface: &S, region: &ContactRegion) -> Real {
    surface.region_measure(&region.indices, &mut vec![false; surface.len()])
}

/// The measure of `body` ([`ContactSurface::body_measure`]): on the plane its boundary length,
/// the sum of the distances between neighbouring points of the body (every loop of its outline,
/// holes included), in model units; in space its surface area.
pub fn body_perimeter<S: ContactSurface + ?Sized>(surface: &S, body: usize) -> Real {
    surface.body_measure(body)
}

/// A region's share of its body: [`region_arc_length`] ÷ [`body_perimeter`], in `[0, 1]` (0 for
/// a region that is its contact alone on the plane; 0 for a body without measure).
pub fn boundary_fraction<S: ContactSurface + ?Sized>(surface: &S, region: &ContactRegion) -> Real {
    share(
        region_arc_length(surface, region),
        body_perimeter(surface, region.body),
    )
}

/// The closest two points of different regions: their distance and the two regions' contacts,
/// `None` with fewer than two regions. With a finger width, the regions of an analysis
/// are at least that far apart; the report states it so that a reader need not trust it.
pub fn closest_between_regions<S: ContactSurface + ?Sized>(
    surface: &S,
    regions: &[ContactRegion],
) -> Option<(Real, usize, usize)> {
    let mut best: Option<(Real, usize, usize)> = None;
    for (a, ra) in regions.iter().enumerate() {
        for rb in &regions[a + 1..] {
            for &i in &ra.indices {
                for &j in &rb.indices {
                    let d = surface.distance(i, j);
                    if best.is_none_or(|(b, _, _)| d < b) {
                        best = Some((d, ra.contact, rb.contact));
                    }
                }
            }
        }
    }
    best
}
