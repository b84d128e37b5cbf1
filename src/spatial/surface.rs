//! The surface sample set `Ω` (docs/spatial.md §6): samples spread evenly by area on each body's
//! triangles, each with its inward normal, the area it stands for and its neighbours.

use super::error::SpatialError;
use super::model::SpatialModel;
use super::shapes::{normal_of, Triangle};
use crate::math::{Point3, Real, Vector3};
use std::collections::{HashMap, HashSet};
use std::ops::ControlFlow;
use std::ops::Range;

/// Samples the median body gets at the default spacing.
pub const DEFAULT_SAMPLES_PER_BODY: Real = 1500.0;
/// About the most samples the whole object gets at the default spacing: an object of many small
/// parts (a camera's twelve buttons) would otherwise be sampled at its buttons' scale, with
/// hundreds of thousands of samples on its body.
pub const DEFAULT_SAMPLES_TOTAL: Real = 30_000.0;
/// The most samples [`sample_surface`] takes on one object, about its surface area divided by the
/// spacing squared: the samples, their surface graph and their pieces take about 1.5 KB each, so a
/// million is about 1.5 GB, and `--spacing 1e-6` on a laptop of 0.3 m² would ask for 3·10¹¹ (the
/// process was killed for its memory before this limit).
pub const MAX_SAMPLES: usize = 1_000_000;
/// The largest angle between a cell's group's first normal and a member's (30°, as its cosine).
const GROUP_COS: Real = 0.866_025_403_784_438_6;
/// Neighbours are at most this many spacings apart.
const NEIGHBOR_SPACINGS: Real = 2.0;
/// Neighbours' inward normals make an angle below 120° (cosine above −1/2).
const NEIGHBOR_COS: Real = -0.5;

/// `Ω` in the bodies' own frames, so that a sample's `(body, index)` names the same material
/// point at every configuration. Samples are stored body after body.
#[derive(Clone, Debug)]
pub struct SurfaceSamples {
    /// The spacing `h`.
    pub spacing: Real,
    /// Each sample's position in its body's frame.
    pub points: Vec<Point3>,
    /// Each sample's inward unit normal in its body's frame.
    pub normals: Vec<Vector3>,
    /// The surface area each sample stands for; a body's areas sum to its surface area.
    pub area: Vec<Real>,
    /// Each sample's body.
    pub body: Vec<usize>,
    /// Each body's samples, as a range of indices.
    pub ranges: Vec<Range<usize>>,
    /// `δ_i` (docs/spatial.md §14): the largest distance from each sample to a corner of the
    /// pieces it stands for.
    pub delta: Vec<Real>,
    /// `θ_i` (docs/spatial.md §14): the largest angle, in radians, between each sample's normal
    /// and the normal of a piece it stands for.
    pub theta: Vec<Real>,
    neighbor_start: Vec<usize>,
    neighbor_list: Vec<usize>,
    /// Sample `i`'s pieces are `pieces[piece_start[i]..piece_start[i + 1]]`: 12 bytes a piece
    /// that is a whole triangle (dataset meshes are finer than the spacing), and 8 more (`paths`,
    /// its path in the bisection of its triangle, [`Bisection`]) only for a piece cut from a larger
    /// triangle, whose corners are rebuilt from it.
    piece_start: Vec<u32>,
    pieces: Vec<SurfacePiece>,
    paths: Vec<Bisection>,
}

/// [`SurfacePiece::split`] of a piece that is its whole triangle.
const WHOLE: u32 = u32::MAX;

/// One piece of a triangle that a sample stands for (docs/spatial.md §6, step 1): the triangle,
/// by its index among its body's triangles, with the piece's area; the piece is the whole
/// triangle, or one cut from it whose place in the triangle's bisection the samples keep
/// ([`SurfaceSamples::piece_corners`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePiece {
    triangle: u32,
    split: u32,
    area: f32,
}

impl SurfacePiece {
    /// The triangle's index among its body's triangles.
    pub fn triangle(&self) -> usize {
        self.triangle as usize
    }
    /// The piece's area (single precision: it only weighs the draw of a piece).
    pub fn area(&self) -> Real {
        Real::from(self.area)
    }
}

impl SurfaceSamples {
    /// The number of samples.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether there are none (never, for a loaded model).
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The neighbours of sample `i` on the surface graph, sorted.
    pub fn neighbors(&self, i: usize) -> &[usize] {
        &self.neighbor_list[self.neighbor_start[i]..self.neighbor_start[i + 1]]
    }

    /// The global index of body `body`'s sample `index`, if there is one.
    pub fn global(&self, body: usize, index: usize) -> Option<usize> {
        let r = self.ranges.get(body)?;
        (index < r.len()).then(|| r.start + index)
    }

    /// The pieces of triangles sample `i` stands for (its group's, docs/spatial.md §6 step 4):
    /// their areas sum to the sample's area.
    pub fn pieces(&self, i: usize) -> &[SurfacePiece] {
        &self.pieces[self.piece_start[i] as usize..self.piece_start[i + 1] as usize]
    }

    /// The corners of sample `i`'s piece `piece` (an element of [`SurfaceSamples::pieces`]) in
    /// its body's frame, and the piece's inward unit normal; `model` must be the model the
    /// samples were taken from.
    pub fn piece_corners(
        &self,
        model: &SpatialModel,
        i: usize,
        piece: &SurfacePiece,
    ) -> (Triangle, Vector3) {
        let t = &model.bodies[self.body[i]].triangles[piece.triangle()];
        let corners = match piece.split {
            WHOLE => *t,
            k => self.paths[k as usize].corners(t),
        };
        let n = normal_of(t);
        (corners, -n / n.norm())
    }

    /// A point drawn uniformly by area from the pieces sample `i` stands for, in its body's
    /// frame, with its piece's inward unit normal.
    pub fn draw_point(
        &self,
        model: &SpatialModel,
        i: usize,
        rng: &mut dyn rand::RngCore,
    ) -> (Point3, Vector3) {
        use rand::Rng;
        let pieces = self.pieces(i);
        let total: Real = pieces.iter().map(SurfacePiece::area).sum();
        let mut pick = rng.random::<Real>() * total;
        let piece = pieces
            .iter()
            .find(|p| {
                pick -= p.area();
                pick < 0.0
            })
            .unwrap_or(&pieces[pieces.len() - 1]);
        let ([a, b, c], n) = self.piece_corners(model, i, piece);
        // Uniform on a triangle: the square root folds the unit square onto it evenly.
        let (r1, r2): (Real, Real) = (rng.random::<Real>().sqrt(), rng.random());
        let p = a.coords * (1.0 - r1) + b.coords * (r1 * (1.0 - r2)) + c.coords * (r1 * r2);
        (Point3::from(p), n)
    }
}

/// The default spacing: `max(√(A_med / 1500), √(A / 30000))`, `A_med` the median body's surface
/// area and `A` the whole object's (docs/spatial.md §6).
pub fn default_spacing(model: &SpatialModel) -> Real {
    let mut areas: Vec<Real> = model.bodies.iter().map(|b| b.area()).collect();
    let total: Real = areas.iter().sum();
    areas.sort_by(Real::total_cmp);
    let median = (areas[areas.len() / 2] / DEFAULT_SAMPLES_PER_BODY).sqrt();
    median.max((total / DEFAULT_SAMPLES_TOTAL).sqrt())
}

/// A piece of a triangle small enough to be one candidate: its centroid and area, its triangle
/// (whose normal it has), and where its path is kept when it was cut from the triangle
/// ([`WHOLE`]: it is the whole triangle, whose corners the body has; nothing more is kept for
/// dataset meshes).
struct Candidate {
    point: Point3,
    area: Real,
    triangle: u32,
    /// [`WHOLE`], or the index of its [`Bisection`] among the body's cut pieces.
    cut: u32,
}

/// Where a piece lies in the longest-edge bisection of its triangle ([`split`]): the halves
/// chosen from the triangle down, one bit a step (0 the half `[a, m, c]`, 1 the half
/// `[m, b, c]`), behind a leading 1 that marks the depth. Eight bytes instead of the piece's
/// 72 of corners, which a dataset object's hundreds of thousands of cut pieces made the largest
/// part of the sampling's memory; [`Bisection::corners`] rebuilds the corners bit for bit.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Bisection(u64);

impl Bisection {
    /// The whole triangle.
    const ROOT: Bisection = Bisection(1);

    /// The half `half` (0 or 1) of this piece.
    fn child(self, half: u64) -> Bisection {
        assert!(
            self.0.leading_zeros() > 0,
            "a bisection deeper than 63 steps"
        );
        Bisection(self.0 << 1 | half)
    }

    /// The piece's corners, cut from `t` as [`split`] cut them.
    fn corners(self, t: &Triangle) -> Triangle {
        let depth = 63 - self.0.leading_zeros();
        (0..depth)
            .rev()
            .fold(*t, |t, step| halves(&t).0[((self.0 >> step) & 1) as usize])
    }
}

/// The two halves of `t` cut at the midpoint of its longest edge (`[a, m, c]` and `[m, b, c]`),
/// and that edge's length.
fn halves(t: &Triangle) -> ([Triangle; 2], Real) {
    let e = [
        (t[1] - t[0]).norm(),
        (t[2] - t[1]).norm(),
        (t[0] - t[2]).norm(),
    ];
    let k = (0..3)
        .max_by(|&a, &b| e[a].total_cmp(&e[b]))
        .expect("three edges");
    // Edge k joins corners k and k + 1; the opposite corner is k + 2.
    let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
    let m = nalgebra::center(&a, &b);
    ([[a, m, c], [m, b, c]], e[k])
}

/// Splits `t` by longest-edge bisection until no edge exceeds `max_edge`, giving each piece's
/// corners and its [`Bisection`] to `out`.
fn split(t: &Triangle, max_edge: Real, out: &mut impl FnMut(Triangle, Bisection)) {
    let mut stack = vec![(*t, Bisection::ROOT)];
    while let Some((t, path)) = stack.pop() {
        let ([low, high], longest) = halves(&t);
        if longest <= max_edge {
            out(t, path);
            continue;
        }
        stack.push((high, path.child(1)));
        stack.push((low, path.child(0)));
    }
}

/// The candidates of triangle `triangle` (`t`): its pieces' centroids and areas, the paths of
/// pieces cut from it kept in `cuts`.
fn candidates(
    t: &Triangle,
    triangle: usize,
    max_edge: Real,
    (out, cuts): (&mut Vec<Candidate>, &mut Vec<Bisection>),
) {
    let (start, first_cut) = (out.len(), cuts.len());
    split(t, max_edge, &mut |t, path| {
        out.push(Candidate {
            point: Point3::from((t[0].coords + t[1].coords + t[2].coords) / 3.0),
            area: normal_of(&t).norm() / 2.0,
            triangle: u32::try_from(triangle).expect("fewer than 2^32 triangles a body"),
            cut: u32::try_from(cuts.len()).expect("fewer than 2^32 pieces a body"),
        });
        cuts.push(path);
    });
    if out.len() == start + 1 {
        out[start].cut = WHOLE;
        cuts.truncate(first_cut);
    }
}

/// One cell's group of candidates with near-parallel normals.
struct Group {
    normal: Vector3,
    members: Vec<usize>,
}

/// The spacing `spacing` (or the model's default), refused when it is not positive and finite or
/// would give the model more than [`MAX_SAMPLES`] samples.
fn checked_spacing(model: &SpatialModel, spacing: Option<Real>) -> Result<Real, SpatialError> {
    let h = spacing.unwrap_or_else(|| default_spacing(model));
    if !(h.is_finite() && h > 0.0) {
        return Err(SpatialError::setting(
            "spacing",
            h,
            "the spacing must be positive and finite",
        ));
    }
    let area: Real = model.bodies.iter().map(|b| b.area()).sum();
    let expected = area / (h * h);
    if expected > MAX_SAMPLES as Real {
        return Err(SpatialError::setting(
            "spacing",
            h,
            &format!(
                "it would give about {expected:.1e} surface samples (the surface's area {area:.4} \
                 over the spacing squared), over the limit of {MAX_SAMPLES} an object; choose a \
                 spacing of at least {:.3e}",
                (area / MAX_SAMPLES as Real).sqrt()
            ),
        ));
    }
    Ok(h)
}

/// Samples every body of `model` at spacing `spacing` (the default of [`default_spacing`] when
/// `None`), as docs/spatial.md §6 describes.
pub fn sample_surface(
    model: &SpatialModel,
    spacing: Option<Real>,
) -> Result<SurfaceSamples, SpatialError> {
    let h = checked_spacing(model, spacing)?;
    let mut out = SurfaceSamples {
        spacing: h,
        points: vec![],
        normals: vec![],
        area: vec![],
        body: vec![],
        ranges: vec![],
        delta: vec![],
        theta: vec![],
        neighbor_start: vec![0],
        neighbor_list: vec![],
        piece_start: vec![0],
        pieces: vec![],
        paths: vec![],
    };
    for (b, body) in model.bodies.iter().enumerate() {
        let start = out.points.len();
        let (mut cands, mut cuts) = (Vec::new(), Vec::new());
        // Inward: the files wind outward.
        let normals: Vec<Vector3> = body
            .triangles
            .iter()
            .map(|t| {
                let n = normal_of(t);
                -n / n.norm()
            })
            .collect();
        for (k, t) in body.triangles.iter().enumerate() {
            candidates(t, k, h / 2.0, (&mut cands, &mut cuts));
        }
        let normal = |c: &Candidate| normals[c.triangle as usize];
        let (lo, _) = body.bounds();
        let corner = lo.coords - Vector3::repeat(h / 2.0);
        let cell = |p: &Point3| {
            let c = (p.coords - corner) / h;
            (c.x.floor() as i64, c.y.floor() as i64, c.z.floor() as i64)
        };
        let mut cells: HashMap<(i64, i64, i64), Vec<Group>> = HashMap::new();
        for (i, c) in cands.iter().enumerate() {
            let groups = cells.entry(cell(&c.point)).or_default();
            match groups
                .iter_mut()
                .find(|g| g.normal.dot(&normal(c)) >= GROUP_COS)
            {
                Some(g) => g.members.push(i),
                None => groups.push(Group {
                    normal: normal(c),
                    members: vec![i],
                }),
            }
        }
        let mut keys: Vec<_> = cells.keys().copied().collect();
        keys.sort_unstable();
        for key in keys {
            for g in &cells[&key] {
                let area: Real = g.members.iter().map(|&i| cands[i].area).sum();
                let mean = g
                    .members
                    .iter()
                    .map(|&i| cands[i].point.coords * cands[i].area)
                    .sum::<Vector3>()
                    / area;
                let pick = *g
                    .members
                    .iter()
                    .min_by(|&&i, &&j| {
                        (cands[i].point.coords - mean)
                            .norm_squared()
                            .total_cmp(&(cands[j].point.coords - mean).norm_squared())
                    })
                    .expect("a group has members");
                push_sample(
                    &mut out,
                    (b, &body.triangles, &normals),
                    (&cands, &cuts),
                    (pick, &g.members, area),
                );
            }
        }
        out.ranges.push(start..out.points.len());
        add_neighbors(&mut out, start, h);
    }
    Ok(out)
}

/// Pushes the sample of a group (`members` of `cands`, `pick` the sample's candidate, `area` the
/// group's) on body `b` (`triangles` its triangles, `normals` their inward unit normals): its
/// point, normal and area, and what it stands for (its pieces, `δ_i` and `θ_i`, docs/spatial.md
/// §14).
fn push_sample(
    out: &mut SurfaceSamples,
    (b, triangles, normals): (usize, &[Triangle], &[Vector3]),
    (cands, cuts): (&[Candidate], &[Bisection]),
    (pick, members, area): (usize, &[usize], Real),
) {
    let (p, n) = (cands[pick].point, normals[cands[pick].triangle as usize]);
    let (mut delta, mut theta): (Real, Real) = (0.0, 0.0);
    for &i in members {
        let c = &cands[i];
        let t = &triangles[c.triangle as usize];
        let (corners, split) = match c.cut {
            WHOLE => (*t, WHOLE),
            k => {
                let path = cuts[k as usize];
                out.paths.push(path);
                let split = u32::try_from(out.paths.len() - 1).expect("fewer than 2^32 pieces");
                (path.corners(t), split)
            }
        };
        for v in &corners {
            delta = delta.max((v - p).norm());
        }
        theta = theta.max(n.dot(&normals[c.triangle as usize]).clamp(-1.0, 1.0).acos());
        out.pieces.push(SurfacePiece {
            triangle: c.triangle,
            split,
            area: c.area as f32,
        });
    }
    out.piece_start
        .push(u32::try_from(out.pieces.len()).expect("fewer than 2^32 pieces"));
    out.points.push(p);
    out.normals.push(n);
    out.area.push(area);
    out.body.push(b);
    out.delta.push(delta);
    out.theta.push(theta);
}

/// The surface graph's edges among the samples from `start` on (one body's).
fn add_neighbors(out: &mut SurfaceSamples, start: usize, h: Real) {
    let r = NEIGHBOR_SPACINGS * h;
    let key = |p: &Point3| {
        let c = p.coords / r;
        (c.x.floor() as i64, c.y.floor() as i64, c.z.floor() as i64)
    };
    let mut grid: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
    for i in start..out.points.len() {
        grid.entry(key(&out.points[i])).or_default().push(i);
    }
    for i in start..out.points.len() {
        let (x, y, z) = key(&out.points[i]);
        let mut near = vec![];
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    for &j in grid.get(&(x + dx, y + dy, z + dz)).into_iter().flatten() {
                        if j != i
                            && (out.points[j] - out.points[i]).norm() <= r
                            && out.normals[i].dot(&out.normals[j]) > NEIGHBOR_COS
                        {
                            near.push(j);
                        }
                    }
                }
            }
        }
        near.sort_unstable();
        out.neighbor_list.extend(near);
        out.neighbor_start.push(out.neighbor_list.len());
    }
}

/// The spatial samples through the geometry seam ([`crate::surface`]), so that the dimension-free
/// stages (Algorithm 1, the climbs, the regions) run on them: the surface graph of §6, regions
/// measured by the area their samples stand for. The samples know no configuration, so every
/// sample is reachable here (wrap them in [`crate::surface::Covered`] with
/// [`super::reachability`] at a pose), there is no finger width, and distances are taken in the
/// bodies' own frames: the true distance between two samples of one body, none (infinite)
/// between bodies.
impl crate::surface::ContactSurface for SurfaceSamples {
    fn len(&self) -> usize {
        self.points.len()
    }
    fn body_count(&self) -> usize {
        self.ranges.len()
    }
    fn body(&self, i: usize) -> usize {
        self.body[i]
    }
    fn body_range(&self, body: usize) -> Range<usize> {
        self.ranges[body].clone()
    }
    fn reachable(&self, _: usize) -> bool {
        true
    }
    fn neighbors(&self, i: usize) -> &[usize] {
        SurfaceSamples::neighbors(self, i)
    }
    fn coordinates(&self, i: usize) -> &[Real] {
        self.points[i].coords.as_slice()
    }
    fn distance_squared(&self, i: usize, j: usize) -> Real {
        if self.body[i] == self.body[j] {
            (self.points[i] - self.points[j]).norm_squared()
        } else {
            Real::INFINITY
        }
    }
    fn finger_width(&self) -> Real {
        0.0
    }
    fn body_measure(&self, body: usize) -> Real {
        self.area[self.ranges[body].clone()].iter().sum()
    }
    fn region_measure(&self, indices: &[usize], _: &mut [bool]) -> Real {
        indices.iter().map(|&i| self.area[i]).sum()
    }
}

/// `Ω` at a configuration, as the dimension-free stages read it (the search, the regions and the
/// sampling check through [`crate::surface`]): distances between the samples' **world** positions
/// at that pose, so that the finger width (conventions §9) holds between bodies as on one body;
/// which samples a finger reaches (docs/spatial.md §7, or every sample with `--covered allow`);
/// and the surface graph and areas of [`SurfaceSamples`].
#[derive(Clone, Copy, Debug)]
pub struct PosedSurface<'a> {
    samples: &'a SurfaceSamples,
    world: &'a [Point3],
    reachable: Option<&'a [bool]>,
    finger_width: Real,
}

impl<'a> PosedSurface<'a> {
    /// The view of `samples` whose world positions are `world` (one a sample), reachable where
    /// `reachable` says (`None`: every sample, `--covered allow`), with fingers `finger_width`
    /// wide (`0`: points, the paper's fingers).
    pub fn new(
        samples: &'a SurfaceSamples,
        world: &'a [Point3],
        reachable: Option<&'a [bool]>,
        finger_width: Real,
    ) -> Self {
        assert_eq!(world.len(), samples.len(), "one world position a sample");
        if let Some(r) = reachable {
            assert_eq!(r.len(), samples.len(), "one reachability a sample");
        }
        PosedSurface {
            samples,
            world,
            reachable,
            finger_width,
        }
    }

    /// The samples.
    pub fn samples(&self) -> &'a SurfaceSamples {
        self.samples
    }

    /// Sample `i`'s world position.
    pub fn world(&self, i: usize) -> Point3 {
        self.world[i]
    }
}

impl crate::surface::ContactSurface for PosedSurface<'_> {
    fn len(&self) -> usize {
        self.samples.len()
    }
    fn body_count(&self) -> usize {
        self.samples.ranges.len()
    }
    fn body(&self, i: usize) -> usize {
        self.samples.body[i]
    }
    fn body_range(&self, body: usize) -> Range<usize> {
        self.samples.ranges[body].clone()
    }
    fn reachable(&self, i: usize) -> bool {
        self.reachable.is_none_or(|r| r[i])
    }
    fn neighbors(&self, i: usize) -> &[usize] {
        self.samples.neighbors(i)
    }
    fn coordinates(&self, i: usize) -> &[Real] {
        self.world[i].coords.as_slice()
    }
    fn distance_squared(&self, i: usize, j: usize) -> Real {
        (self.world[i] - self.world[j]).norm_squared()
    }
    fn finger_width(&self) -> Real {
        self.finger_width
    }
    fn body_measure(&self, body: usize) -> Real {
        self.samples.area[self.samples.ranges[body].clone()]
            .iter()
            .sum()
    }
    fn region_measure(&self, indices: &[usize], _: &mut [bool]) -> Real {
        indices.iter().map(|&i| self.samples.area[i]).sum()
    }
}

/// The geodesic radius of a patch (docs/spatial.md §14): how far a finger may slip from the
/// contact's sample `contact` over the surface and still land on a sample of `patch` (sample
/// indices, the contact's among them) wherever it stops on a sample. With `d_G` the graph
/// distance (shortest paths over the surface graph, edges weighted by their length), it is the
/// largest `d_G` from the contact among the patch's samples nearer to it than every sample of
/// the component outside the patch: every sample within that distance is in the patch. `0` for
/// a patch that is the contact alone.
pub fn geodesic_radius(samples: &SurfaceSamples, contact: usize, patch: &[usize]) -> Real {
    radius_in(samples, contact, &patch.iter().copied().collect())
}

/// [`geodesic_radius`] from `from` in the patch whose samples are `inside`.
fn radius_in(samples: &SurfaceSamples, from: usize, inside: &HashSet<usize>) -> Real {
    let mut farthest: Real = 0.0;
    nearest_first(samples, from, |i, d| {
        if !inside.contains(&i) {
            // Samples at this distance or beyond may lie outside: only nearer ones count.
            return ControlFlow::Break(());
        }
        farthest = farthest.max(d);
        ControlFlow::Continue(())
    });
    farthest
}

/// Where to aim a finger in a patch (docs/spatial.md §14, "Where to aim"): the sample of `patch`
/// whose [`geodesic_radius`] in the patch is largest, with that radius. Every sample of a patch
/// carries the guarantee, so a finger may aim at any of them; the contact is only where the patch
/// was grown from, and often lies at its rim. Ties go to the earlier sample of `patch` (the
/// contact first, when it is given first). `None` for an empty patch.
pub fn aim_point(samples: &SurfaceSamples, patch: &[usize]) -> Option<(usize, Real)> {
    let inside = patch.iter().copied().collect();
    let mut best: Option<(usize, Real)> = None;
    for &i in patch {
        let r = radius_in(samples, i, &inside);
        if best.is_none_or(|(_, b)| r > b) {
            best = Some((i, r));
        }
    }
    best
}

/// Visits the samples of `from`'s component of the surface graph nearest first by the graph
/// distance `d_G` (shortest paths, edges weighted by their length; docs/spatial.md §14):
/// `visit(i, d_G(from, i))` once a sample, until it breaks, whose value is then returned.
pub(crate) fn nearest_first<B>(
    samples: &SurfaceSamples,
    from: usize,
    mut visit: impl FnMut(usize, Real) -> ControlFlow<B>,
) -> Option<B> {
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;
    /// A distance ordered totally, so that the heap pops the nearest first.
    struct D(Real);
    impl PartialEq for D {
        fn eq(&self, other: &Self) -> bool {
            self.cmp(other).is_eq()
        }
    }
    impl Eq for D {}
    impl PartialOrd for D {
        fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
            Some(self.cmp(other))
        }
    }
    impl Ord for D {
        fn cmp(&self, other: &Self) -> std::cmp::Ordering {
            self.0.total_cmp(&other.0)
        }
    }
    let mut dist: HashMap<usize, Real> = HashMap::from([(from, 0.0)]);
    let mut heap = BinaryHeap::from([Reverse((D(0.0), from))]);
    while let Some(Reverse((D(d), i))) = heap.pop() {
        if dist.get(&i).is_some_and(|&best| d > best) {
            continue;
        }
        if let ControlFlow::Break(b) = visit(i, d) {
            return Some(b);
        }
        for &j in samples.neighbors(i) {
            let nd = d + (samples.points[i] - samples.points[j]).norm();
            if dist.get(&j).is_none_or(|&best| nd < best) {
                dist.insert(j, nd);
                heap.push(Reverse((D(nd), j)));
            }
        }
    }
    None
}

#[cfg(test)]
mod radius_tests {
    use super::*;

    /// Samples on a line, 1 apart, each the neighbour of the next: a path graph.
    fn line(n: usize) -> SurfaceSamples {
        let mut neighbor_start = vec![0];
        let mut neighbor_list = vec![];
        for i in 0..n {
            if i > 0 {
                neighbor_list.push(i - 1);
            }
            if i + 1 < n {
                neighbor_list.push(i + 1);
            }
            neighbor_start.push(neighbor_list.len());
        }
        SurfaceSamples {
            spacing: 1.0,
            points: (0..n).map(|i| Point3::new(i as Real, 0.0, 0.0)).collect(),
            normals: vec![Vector3::z(); n],
            area: vec![1.0; n],
            body: vec![0; n],
            ranges: std::iter::once(0..n).collect(),
            delta: vec![0.0; n],
            theta: vec![0.0; n],
            neighbor_start,
            neighbor_list,
            piece_start: vec![0; n + 1],
            pieces: vec![],
            paths: vec![],
        }
    }

    #[test]
    fn a_piece_s_bisection_path_rebuilds_its_corners_bit_for_bit() {
        let t = [
            Point3::new(0.1, -0.3, 0.7),
            Point3::new(1.9, 0.2, -0.4),
            Point3::new(-0.6, 1.3, 0.25),
        ];
        let mut pieces = vec![];
        split(&t, 0.05, &mut |c, path| pieces.push((c, path)));
        assert!(pieces.len() > 1000, "{} pieces", pieces.len());
        let deepest = pieces.iter().map(|(_, p)| 63 - p.0.leading_zeros()).max();
        assert!(deepest > Some(10));
        for (corners, path) in &pieces {
            assert_eq!(&path.corners(&t), corners);
        }
        // The root is the triangle itself, and distinct pieces have distinct paths.
        assert_eq!(Bisection::ROOT.corners(&t), t);
        let mut paths: Vec<u64> = pieces.iter().map(|(_, p)| p.0).collect();
        paths.sort_unstable();
        paths.dedup();
        assert_eq!(paths.len(), pieces.len());
    }

    #[test]
    fn the_radius_is_the_farthest_patch_sample_nearer_than_every_outside_one() {
        let s = line(10);
        // The contact alone: a finger must land on it.
        assert_eq!(geodesic_radius(&s, 4, &[4]), 0.0);
        // Two samples each side of 4, then 7 outside at distance 3 and 1 at 3: radius 2.
        assert_eq!(geodesic_radius(&s, 4, &[4, 3, 5, 2, 6]), 2.0);
        // Lopsided: the nearest outside sample (3, at 1) bounds it though 5..8 are inside.
        assert_eq!(geodesic_radius(&s, 4, &[4, 5, 6, 7, 8]), 0.0);
        // A patch covering its component: the farthest sample.
        assert_eq!(geodesic_radius(&s, 0, &(0..10).collect::<Vec<_>>()), 9.0);
    }
}
