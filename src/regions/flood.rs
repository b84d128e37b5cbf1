//! Algorithm 2's flood fill along the surface graph, and the finger width's separation of the
//! regions it grows.

use super::region::ContactRegion;
use crate::math::Real;
use crate::surface::ContactSurface;

/// The flood fill of Algorithm 2 (steps 9–15): from `start`, every neighbour
/// ([`ContactSurface::neighbors`]) not yet seen is tested once and, when admitted, opened in
/// turn. `seen` is all false on entry and on return.
pub(crate) fn flood_fill<S: ContactSurface + ?Sized>(
    surface: &S,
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
        for &s in surface.neighbors(u) {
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
/// one that stays. The contacts themselves stand apart already ([`ContactSurface::fits`]), so
/// none gives way. Only removing points, it keeps the guarantee of every region rule: any choice
/// from the smaller regions is a choice from the larger ones. Nothing changes with no finger
/// width.
pub(crate) fn keep_apart<S: ContactSurface + ?Sized>(surface: &S, regions: &mut [ContactRegion]) {
    let w = surface.finger_width();
    if w <= 0.0 || regions.len() < 2 {
        return;
    }
    let w2 = w * w;
    // Every point of every region, as (flood step, region, position in the region).
    let mut order: Vec<(usize, usize, usize)> = regions
        .iter()
        .enumerate()
        .flat_map(|(r, region)| (0..region.indices.len()).map(move |k| (k, r, k)))
        .collect();
    // A ball around each region's contact holding the region: two regions can clash only when
    // their contacts stand closer than their radii and the width (by the triangle inequality;
    // the relative margin covers the round-off of the distances, so no clash is missed).
    let radius: Vec<Real> = regions
        .iter()
        .map(|region| {
            let c = region.indices[0];
            region
                .indices
                .iter()
                .map(|&i| surface.distance(c, i))
                .fold(0.0, Real::max)
        })
        .collect();
    let n = regions.len();
    let near: Vec<bool> = (0..n * n)
        .map(|ab| {
            let (a, b) = (ab / n, ab % n);
            let d = surface.distance(regions[a].indices[0], regions[b].indices[0]);
            a != b && d <= (radius[a] + radius[b] + w) * (1.0 + 1e-9)
        })
        .collect();
    if !near.contains(&true) {
        return;
    }
    order.sort_unstable_by_key(|x| std::cmp::Reverse((x.0, x.1)));
    let mut kept: Vec<Vec<bool>> = regions
        .iter()
        .map(|r| vec![true; r.indices.len()])
        .collect();
    for &(_, r, k) in &order {
        let i = regions[r].indices[k];
        let clash = (0..n).filter(|&o| near[r * n + o]).any(|o| {
            regions[o]
                .indices
                .iter()
                .zip(&kept[o])
                .any(|(&j, &keep)| keep && surface.distance_squared(j, i) < w2)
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
        let mut seen = vec![false; surface.len()];
        let mut touched = Vec::new();
        region.indices = flood_fill(surface, region.indices[0], (&mut seen, &mut touched), |s| {
            allowed.contains(&s)
        });
    }
}
