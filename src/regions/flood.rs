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
    // Boxes around each region, widened by the width: only regions whose boxes meet can clash
    // (a pair closer than the width is closer than it in every coordinate). Region `r`'s box is
    // `boxes[r·2k..(r + 1)·2k]`: its `k` lowest coordinates, then its `k` highest.
    let k = surface.coordinates(regions[0].indices[0]).len();
    let mut boxes: Vec<Real> = Vec::with_capacity(regions.len() * 2 * k);
    for region in regions.iter() {
        let at = boxes.len();
        boxes.extend(std::iter::repeat_n(Real::MAX, k));
        boxes.extend(std::iter::repeat_n(Real::MIN, k));
        let (lo, hi) = boxes[at..].split_at_mut(k);
        for &i in &region.indices {
            let x = surface.coordinates(i);
            // Comparisons rather than `min`/`max`, which also look for NaNs: the box is a prefilter
            // of finite points, run on every region set the search floods.
            for ((l, h), &v) in lo.iter_mut().zip(hi.iter_mut()).zip(x) {
                if v < *l {
                    *l = v;
                }
                if v > *h {
                    *h = v;
                }
            }
        }
    }
    let n = regions.len();
    let near: Vec<bool> = (0..n * n)
        .map(|ab| {
            let (a, b) = (ab / n, ab % n);
            let (la, ha) = boxes[a * 2 * k..(a + 1) * 2 * k].split_at(k);
            let (lb, hb) = boxes[b * 2 * k..(b + 1) * 2 * k].split_at(k);
            a != b && (0..k).all(|c| la[c] <= hb[c] + w && lb[c] <= ha[c] + w)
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
