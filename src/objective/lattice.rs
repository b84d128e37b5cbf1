//! The global phase of the region search (`docs/regions.md` §4.2–§4.4): a coarse lattice of
//! `Ω`, every grasp of the contact plan on it tested against the floor, a box bound on the
//! weakest region any ICR set can have, and a branch and bound that scores lattice grasps at full
//! resolution only where the bound leaves room.
//!
//! **The lattice.** Each body's reachable boundary points split into *components*: maximal runs
//! joined by `neighbors` links (a closed loop, or an open chain where the outline could not be
//! followed or a covered point cuts it). Along each component, every `g_b`-th point is a lattice
//! point, so every window of `g_b` consecutive points of a component holds one. A region is a
//! connected set of points, so an arc of `n` consecutive points of one component, and it holds at
//! least `⌊n / g_b⌋` lattice points, consecutive in lattice order.
//!
//! **The box bound.** An ICR set is a box of arcs `R_1 × … × R_k` every grasp of which is FC with
//! `Q ≥ q_min`. If every region has share at least `s`, region `k` (on body `b`) has at least
//! `n_b(s)` points (the fewest points whose longest arc reaches `s` of the perimeter), so the box
//! holds a box of lattice grasps with sides `m_b(s) = ⌊n_b(s) / g_b⌋`, all valid. A lattice grasp
//! refuted by the floor therefore rules out every box of arcs around it, and the largest `s` for
//! which an all-valid lattice box with sides `m(s)` exists bounds the weakest region from above
//! (King et al., *Fast Estimation of Globally Optimal Independent Contact Regions*, 2025, for rigid
//! objects; here per body and per component). The same argument for one grasp `g` of the lattice
//! gives its *potential*: the largest `s` for which such a box contains `g`. No rule can give `g`
//! a weakest region beyond its potential, which makes pruning exact.

use crate::math::Real;
use crate::surface::Curves;

/// One run of a body's reachable points along its boundary, in lattice positions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Component {
    /// First lattice position of the run (positions are numbered per body).
    start: usize,
    /// Lattice points in the run.
    len: usize,
    /// Whether the run closes on itself.
    closed: bool,
}

/// The lattice of one body.
#[derive(Clone, Debug)]
pub(crate) struct BodyLattice {
    /// Global indices into `Ω` of the lattice points, component by component in boundary order.
    pub(crate) points: Vec<usize>,
    /// The lattice position of each point's component.
    comp_of: Vec<usize>,
    components: Vec<Component>,
    /// `g_b`: every window of this many consecutive points of a component holds a lattice point.
    pub(crate) gap: usize,
    /// `τ_{b,m}` for `m = 1, 2, …`: the largest share an arc of `m·g_b − 1` points can reach, so that
    /// a region of share `> τ_{b,m}` holds at least `m` lattice points.
    thresholds: Vec<Real>,
    /// The largest share any arc of the body reaches.
    max_share: Real,
}

/// Fine boundary runs of one body: global indices in boundary order and whether the run closes.
fn runs(boundary: &dyn Curves, body: usize) -> Vec<(Vec<usize>, bool)> {
    let range = boundary.body_range(body);
    let ok = |i: usize| range.contains(&i) && boundary.reachable(i);
    let mut seen = vec![false; range.len()];
    let mut out = vec![];
    // Open runs first, from the points whose previous neighbour is missing or unreachable, then
    // what is left, which lies on closed loops.
    let heads: Vec<usize> = range
        .clone()
        .filter(|&i| ok(i) && boundary.previous(i).is_none_or(|p| !ok(p)))
        .chain(range.clone())
        .collect();
    for head in heads {
        if !ok(head) || seen[head - range.start] {
            continue;
        }
        let mut run = vec![head];
        seen[head - range.start] = true;
        let mut at = head;
        let mut closed = false;
        while let Some(n) = boundary.next(at).filter(|&n| ok(n)) {
            if n == head {
                closed = true;
                break;
            }
            if seen[n - range.start] {
                break;
            }
            seen[n - range.start] = true;
            run.push(n);
            at = n;
        }
        out.push((run, closed));
    }
    out
}

/// The gaps between consecutive points of one run (a closed run's last gap closes it; an open
/// run has one gap fewer than points).
fn run_gaps(boundary: &dyn Curves, run: &[usize], closed: bool) -> Vec<Real> {
    let len = run.len();
    let n_gaps = if closed { len } else { len.saturating_sub(1) };
    (0..n_gaps)
        .map(|j| boundary.distance(run[(j + 1) % len], run[j]))
        .collect()
}

/// `A(n)`: the longest arc of `n ≥ 1` consecutive points of one run (`n − 1` gaps; a closed run's
/// `len` points have all `len` gaps), or `None` when the run has fewer than `n` points.
fn longest_arc(gaps: &[Real], len: usize, closed: bool, n: usize) -> Option<Real> {
    if n > len || n == 0 {
        return None;
    }
    if closed && n == len {
        return Some(gaps.iter().sum());
    }
    let w = n - 1;
    if w == 0 {
        return Some(0.0);
    }
    // Windows of w gaps: anywhere on a closed run (wrapping), inside an open one.
    let starts = if closed { len } else { gaps.len() + 1 - w };
    let mut sum: Real = (0..w).map(|j| gaps[j % gaps.len()]).sum();
    let mut best = sum;
    for s in 1..starts {
        sum += gaps[(s + w - 1) % gaps.len()] - gaps[s - 1];
        best = best.max(sum);
    }
    Some(best)
}

impl BodyLattice {
    /// The lattice of `body` with about `target` points (at least one a run), spread evenly
    /// over its runs by their lengths, and the thresholds of the box bound over `perimeter`.
    pub(crate) fn new(boundary: &dyn Curves, body: usize, target: usize, perimeter: Real) -> Self {
        let total = boundary.body_range(body).len().max(1);
        let mut points = vec![];
        let mut comp_of = vec![];
        let mut components = vec![];
        let mut fine: Vec<(Vec<Real>, usize, bool)> = vec![];
        let mut gap = 1;
        for (run, closed) in runs(boundary, body) {
            let n = run.len();
            let len = (n * target).div_ceil(total).clamp(1, n);
            let start = points.len();
            let at: Vec<usize> = (0..len).map(|j| j * n / len).collect();
            // The largest gap, the run's end included: every window of `gap` consecutive points
            // then holds a lattice point (the first one sits on the run's first point).
            let widest = at
                .windows(2)
                .map(|w| w[1] - w[0])
                .chain(std::iter::once(n - at[len - 1]))
                .max()
                .unwrap_or(1);
            gap = gap.max(widest);
            points.extend(at.iter().map(|&j| run[j]));
            comp_of.extend(std::iter::repeat_n(components.len(), len));
            components.push(Component { start, len, closed });
            fine.push((run_gaps(boundary, &run, closed), n, closed));
        }
        let share = |x: Real| {
            if perimeter > 0.0 {
                (x / perimeter).min(1.0)
            } else {
                0.0
            }
        };
        let arc = |n: usize| {
            fine.iter()
                .filter_map(|(g, len, closed)| longest_arc(g, *len, *closed, n))
                .reduce(Real::max)
        };
        // A region of m·g − 1 points or fewer may hold m − 1 lattice points only, so a share
        // above A(m·g − 1)/P is what buys the m-th.
        let mut thresholds = vec![];
        for m in 1.. {
            match arc(m * gap - 1) {
                Some(a) => thresholds.push(share(a)),
                None if m * gap == 1 => thresholds.push(0.0),
                None => break,
            }
        }
        let longest = fine.iter().map(|(_, len, _)| *len).max().unwrap_or(0);
        let max_share = arc(longest).map_or(0.0, share);
        BodyLattice {
            points,
            comp_of,
            components,
            gap,
            thresholds,
            max_share,
        }
    }

    /// Lattice points of the body.
    pub(crate) fn len(&self) -> usize {
        self.points.len()
    }

    /// `m_b(s)`: the lattice points every region of share `> s` holds (the thresholds at or
    /// below `s`).
    fn sides_above(&self, s: Real) -> usize {
        self.thresholds.iter().filter(|&&t| t <= s).count()
    }

    /// The lattice position `steps` from `p` along its component (wrapping on a closed one),
    /// or `None` past an open component's end.
    fn step(&self, p: usize, steps: isize) -> Option<usize> {
        let c = self.components[self.comp_of[p]];
        let local = (p - c.start) as isize + steps;
        if c.closed {
            Some(c.start + local.rem_euclid(c.len as isize) as usize)
        } else if (0..c.len as isize).contains(&local) {
            Some(c.start + local as usize)
        } else {
            None
        }
    }

    /// Whether a window of `m` positions starting at `p` fits in its component.
    fn fits(&self, p: usize, m: usize) -> bool {
        let c = self.components[self.comp_of[p]];
        if c.closed {
            m <= c.len
        } else {
            p - c.start + m <= c.len
        }
    }
}

/// Validity of every ordered lattice grasp (one lattice position per contact, contact `k` on
/// body `bodies[k]`), in row-major order over the contacts; `true` where the grasp reaches the
/// floor or nothing refutes it (two contacts on one point, an undecided hull), so that only
/// refutations constrain.
#[derive(Clone, Debug)]
pub(crate) struct BoxTable<'l> {
    lattices: &'l [BodyLattice],
    bodies: Vec<usize>,
    sizes: Vec<usize>,
    pub(crate) valid: Vec<bool>,
}

impl<'l> BoxTable<'l> {
    /// Every ordered grasp valid; refute them with [`BoxTable::refute`].
    pub(crate) fn new(lattices: &'l [BodyLattice], bodies: &[usize]) -> Self {
        let sizes: Vec<usize> = bodies.iter().map(|&b| lattices[b].len()).collect();
        let total = sizes.iter().product();
        BoxTable {
            lattices,
            bodies: bodies.to_vec(),
            sizes,
            valid: vec![true; total],
        }
    }

    /// The number of ordered grasps.
    pub(crate) fn len(&self) -> usize {
        self.valid.len()
    }

    /// The row-major index of lattice positions `pos` (one per contact).
    pub(crate) fn index(&self, pos: &[usize]) -> usize {
        pos.iter()
            .zip(&self.sizes)
            .fold(0, |acc, (&p, &n)| acc * n + p)
    }

    /// Marks the grasp at positions `pos` and every reordering of contacts on the same body as
    /// refuted (validity does not depend on which contact takes which point of a body).
    pub(crate) fn refute(&mut self, pos: &[usize]) {
        let mut perm = pos.to_vec();
        let groups = groups(&self.bodies);
        permute_groups(&mut perm, &groups, 0, &mut |p| {
            let i = self.index(p);
            self.valid[i] = false;
        });
    }

    /// `m(s)` per contact for the level that starts at `s`.
    fn sides(&self, s: Real) -> Vec<usize> {
        self.bodies
            .iter()
            .map(|&b| self.lattices[b].sides_above(s))
            .collect()
    }

    /// The level starts, ascending: every threshold of every body in the plan, and 0.
    pub(crate) fn levels(&self) -> Vec<Real> {
        let mut t: Vec<Real> = std::iter::once(0.0)
            .chain(
                self.bodies
                    .iter()
                    .flat_map(|&b| self.lattices[b].thresholds.iter().copied()),
            )
            .collect();
        t.sort_by(Real::total_cmp);
        t.dedup();
        t
    }

    /// The largest share a region can reach on the plan's bodies.
    fn top(&self) -> Real {
        self.bodies
            .iter()
            .map(|&b| self.lattices[b].max_share)
            .fold(Real::INFINITY, Real::min)
    }

    /// The cells that lie in an all-valid box with sides `m` (per contact); every cell when some
    /// side is 0 (such a box constrains nothing).
    pub(crate) fn covered(&self, m: &[usize]) -> Vec<bool> {
        if m.contains(&0) {
            return vec![true; self.len()];
        }
        let mut corner = self.valid.clone();
        for (axis, &side) in m.iter().enumerate() {
            corner = self.filter(&corner, axis, side, true);
        }
        for (axis, &side) in m.iter().enumerate() {
            corner = self.filter(&corner, axis, side, false);
        }
        corner
    }

    /// Whether some all-valid box with sides `m` exists.
    fn feasible(&self, m: &[usize]) -> bool {
        if m.contains(&0) {
            return true;
        }
        let mut corner = self.valid.clone();
        for (axis, &side) in m.iter().enumerate() {
            corner = self.filter(&corner, axis, side, true);
            if !corner.contains(&true) {
                return false;
            }
        }
        true
    }

    /// One axis of the box filters. `erode`: a cell is kept when the window of `side` positions
    /// starting at it along `axis` fits its component and is all set (the cell is then the corner
    /// of an all-set run). Otherwise (dilate): a cell is set when some corner set within `side − 1`
    /// steps back along `axis` has a window that reaches it.
    fn filter(&self, cells: &[bool], axis: usize, side: usize, erode: bool) -> Vec<bool> {
        let lat = &self.lattices[self.bodies[axis]];
        let n = self.sizes[axis];
        let inner: usize = self.sizes[axis + 1..].iter().product();
        let mut out = vec![false; cells.len()];
        for (i, o) in out.iter_mut().enumerate() {
            let p = (i / inner) % n;
            let base = i - p * inner;
            let at = |q: usize| cells[base + q * inner];
            *o = if erode {
                lat.fits(p, side) && (0..side as isize).all(|j| lat.step(p, j).is_some_and(at))
            } else {
                (0..side as isize)
                    .any(|j| lat.step(p, -j).is_some_and(|c| at(c) && lat.fits(c, side)))
            };
        }
        out
    }

    /// The box bound (module docs): an upper bound on the weakest region's share of every ICR
    /// set of this contact plan at the floor the refutations came from.
    pub(crate) fn bound(&self) -> Real {
        let levels = self.levels();
        // feasible(level j) is monotone: a box for larger sides holds one for smaller sides.
        let (mut lo, mut hi) = (0usize, levels.len());
        // Invariant: level lo - 1 feasible (or lo == 0), level hi infeasible (or hi == len).
        while lo < hi {
            let mid = (lo + hi) / 2;
            if self.feasible(&self.sides(levels[mid])) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        // Levels below lo are feasible; level lo (if any) is not, so no share above its start.
        match levels.get(lo) {
            Some(&t) => t.min(self.top()),
            None => self.top(),
        }
    }

    /// The cells whose potential exceeds `s` (the start of a level): a grasp outside it has a
    /// weakest region of share at most `s` under every sound rule.
    pub(crate) fn above(&self, s: Real) -> Vec<bool> {
        self.covered(&self.sides(s))
    }
}

/// Contacts grouped by body: runs of equal consecutive entries of `bodies` (body-major plans).
fn groups(bodies: &[usize]) -> Vec<std::ops::Range<usize>> {
    let mut out: Vec<std::ops::Range<usize>> = vec![];
    for (k, &b) in bodies.iter().enumerate() {
        match out.last_mut() {
            Some(r) if bodies[r.start] == b => r.end = k + 1,
            _ => out.push(k..k + 1),
        }
    }
    out
}

/// Calls `f` with every arrangement of `perm` that reorders entries within each group.
fn permute_groups(
    perm: &mut [usize],
    groups: &[std::ops::Range<usize>],
    g: usize,
    f: &mut dyn FnMut(&[usize]),
) {
    let Some(r) = groups.get(g) else {
        f(perm);
        return;
    };
    heap_permute(perm, r.start, r.end, &mut |p| {
        let mut p = p.to_vec();
        permute_groups(&mut p, groups, g + 1, f);
    });
}

/// Every ordering of `perm[lo..hi]` (the rest fixed), by swapping (Heap's algorithm, recursive).
fn heap_permute(perm: &mut [usize], lo: usize, hi: usize, f: &mut dyn FnMut(&[usize])) {
    if hi - lo <= 1 {
        f(perm);
        return;
    }
    for i in lo..hi {
        perm.swap(lo, i);
        heap_permute(perm, lo + 1, hi, f);
        perm.swap(lo, i);
    }
}

/// The lattice grasps of a plan: for each group of contacts on one body, every set of distinct
/// lattice positions (combinations, ascending), in lexicographic order over the groups.
pub(crate) struct Enumeration {
    /// Per group: the body and the contacts' count.
    groups: Vec<(usize, usize)>,
    /// Lattice points per group's body.
    sizes: Vec<usize>,
}

/// `C(n, k)`, saturating.
fn choose(n: usize, k: usize) -> usize {
    if k > n {
        return 0;
    }
    let mut c: usize = 1;
    for i in 0..k {
        c = c.saturating_mul(n - i) / (i + 1);
    }
    c
}

impl Enumeration {
    /// The enumeration of `bodies` (per contact, body-major) on `lattices`.
    pub(crate) fn new(lattices: &[BodyLattice], bodies: &[usize]) -> Self {
        let groups: Vec<(usize, usize)> = groups(bodies)
            .into_iter()
            .map(|r| (bodies[r.start], r.len()))
            .collect();
        let sizes = groups.iter().map(|&(b, _)| lattices[b].len()).collect();
        Enumeration { groups, sizes }
    }

    /// How many grasps there are (saturating).
    pub(crate) fn count(&self) -> usize {
        self.groups
            .iter()
            .zip(&self.sizes)
            .fold(1usize, |acc, (&(_, k), &n)| {
                acc.saturating_mul(choose(n, k))
            })
    }

    /// Every grasp, as lattice positions per contact.
    pub(crate) fn all(&self) -> Vec<Vec<usize>> {
        let mut out: Vec<Vec<usize>> = vec![vec![]];
        for (&(_, k), &n) in self.groups.iter().zip(&self.sizes) {
            let combos = combinations(n, k);
            let mut next = Vec::with_capacity(out.len() * combos.len());
            for g in &out {
                for c in &combos {
                    let mut h = g.clone();
                    h.extend_from_slice(c);
                    next.push(h);
                }
            }
            out = next;
        }
        out
    }
}

/// Every ascending `k`-subset of `0..n`.
fn combinations(n: usize, k: usize) -> Vec<Vec<usize>> {
    let mut out = vec![];
    let mut c: Vec<usize> = (0..k).collect();
    if k > n {
        return out;
    }
    loop {
        out.push(c.clone());
        // The rightmost entry that can still move right.
        let Some(i) = (0..k).rev().find(|&i| c[i] < n - k + i) else {
            return out;
        };
        c[i] += 1;
        for j in i + 1..k {
            c[j] = c[j - 1] + 1;
        }
    }
}

/// The lattice of every body with about `points` lattice points each (fewer on a body with fewer
/// boundary points), and the count of grasps of `bodies` on it.
pub(crate) fn lattices_with(
    boundary: &dyn Curves,
    perimeters: &crate::basis::Perimeters,
    bodies: &[usize],
    points: usize,
) -> (Vec<BodyLattice>, usize) {
    let n_bodies = bodies.iter().max().map_or(0, |&b| b + 1);
    let lattices: Vec<BodyLattice> = (0..n_bodies)
        .map(|b| BodyLattice::new(boundary, b, points.max(1), perimeters.of(b)))
        .collect();
    let count = Enumeration::new(&lattices, bodies).count();
    (lattices, count)
}

/// The largest lattice (points per body) whose grasp count stays within `budget`, or `None` when
/// even two points per body exceed it.
pub(crate) fn choose_lattice(
    boundary: &dyn Curves,
    perimeters: &crate::basis::Perimeters,
    bodies: &[usize],
    budget: usize,
) -> Option<(Vec<BodyLattice>, usize)> {
    let most = bodies.iter().map(|&b| boundary.body_range(b).len()).max()?;
    // The count grows with the points per body; bisect on it.
    let fits = |p: usize| lattices_with(boundary, perimeters, bodies, p).1 <= budget;
    let (mut lo, mut hi) = (2usize, most.max(2));
    if !fits(lo) {
        return None;
    }
    while lo < hi {
        let mid = (lo + hi).div_ceil(2);
        if fits(mid) {
            lo = mid;
        } else {
            hi = mid - 1;
        }
    }
    let (l, c) = lattices_with(boundary, perimeters, bodies, lo);
    (c > 0).then_some((l, c))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combinations_are_every_ascending_subset_once() {
        let c = combinations(5, 2);
        assert_eq!(c.len(), 10);
        assert!(c.iter().all(|s| s[0] < s[1] && s[1] < 5));
        assert_eq!(combinations(3, 3), vec![vec![0, 1, 2]]);
        assert!(combinations(2, 3).is_empty());
        assert_eq!(choose(23, 2), 253);
    }

    #[test]
    fn groups_split_a_body_major_plan() {
        assert_eq!(groups(&[0, 0, 1, 2, 2]), vec![0..2, 2..3, 3..5]);
    }

    #[test]
    fn every_reordering_within_groups_is_visited() {
        let mut seen = vec![];
        permute_groups(&mut [1, 2, 7, 3, 4], &[0..2, 2..3, 3..5], 0, &mut |p| {
            seen.push(p.to_vec());
        });
        seen.sort();
        assert_eq!(
            seen,
            vec![
                vec![1, 2, 7, 3, 4],
                vec![1, 2, 7, 4, 3],
                vec![2, 1, 7, 3, 4],
                vec![2, 1, 7, 4, 3]
            ]
        );
    }
}
