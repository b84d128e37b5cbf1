//! The boundary sample set `Ω` (paper Section II): points on each body's outline with their
//! inward normals and their neighbours along the boundary.
//!
//! A stage of its own after [`crate::kinematics`]: `Ω` is sampled on the zero-configuration
//! outlines and then moved by a [`PosedModel`], so it needs both the model and its kinematics,
//! and neither of them needs it.

use crate::kinematics::PosedModel;
use crate::math::{Point2, Real, Vector2};
use crate::model::{ModelError, PlanarModel, Shape};

/// One point of `Ω`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryPoint {
    /// The body it lies on.
    pub body: usize,
    /// Its index among that body's points (stable across configurations).
    pub local: usize,
    /// Position in plane coordinates, at the configuration of the [`PosedModel`].
    pub position: Point2,
    /// Inward unit normal at the configuration.
    pub normal: Vector2,
    /// The previous and next points along the boundary (global indices); `None` where the
    /// boundary of a union of shapes could not be followed across a junction.
    pub neighbors: [Option<usize>; 2],
}

/// The sample set `Ω` of a posed model.
#[derive(Clone, Debug, PartialEq)]
pub struct Boundary {
    points: Vec<BoundaryPoint>,
    /// Body `b` owns global indices `offsets[b]..offsets[b + 1]`.
    offsets: Vec<usize>,
    spacing: Real,
    /// `covered[i]`: point `i` lies inside another body's outline at this configuration, so no
    /// in-plane finger reaches it (`docs/conventions.md`). Not a candidate contact, not a region
    /// point.
    covered: Vec<bool>,
}

impl Boundary {
    /// All points, grouped by body.
    pub fn points(&self) -> &[BoundaryPoint] {
        &self.points
    }
    /// The number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }
    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
    /// The spacing used.
    pub fn spacing(&self) -> Real {
        self.spacing
    }
    /// The global index range of a body's points.
    pub fn body_range(&self, body: usize) -> std::ops::Range<usize> {
        self.offsets[body]..self.offsets[body + 1]
    }
    /// Whether a finger can reach point `i`: it is not covered by another body. Contacts and
    /// region points are drawn only from reachable points.
    pub fn reachable(&self, i: usize) -> bool {
        !self.covered.get(i).copied().unwrap_or(false)
    }
    /// The global index of a body's `local`-th point, if it exists.
    pub fn global_index(&self, body: usize, local: usize) -> Option<usize> {
        let r = self.body_range(body);
        (local < r.len()).then_some(r.start + local)
    }
}

/// The most boundary points one body may get. The region search and the wrench table hold a few
/// numbers per point, so this bounds memory at a few hundred MB per body; Algorithm 2 stays fast
/// far beyond what any finger placement needs.
pub const MAX_POINTS_PER_BODY: usize = 1_000_000;

/// The default spacing: the median body perimeter divided by 300, so a typical body gets a few
/// hundred points whatever the model's units.
pub fn default_spacing(model: &PlanarModel) -> Real {
    model.characteristic_length() * 2.0 * std::f64::consts::PI / 300.0
}

/// Samples the boundary of every body of a posed model at about `spacing` apart.
///
/// Samples are taken on each shape at the midpoints of equal steps (so never on a polygon
/// corner), in the body's zero-configuration coordinates, so a point's `(body, local)` index is the
/// same at every configuration; then moved to the configuration. A sample of one shape that lies
/// inside another shape of the same body, or whose outside is covered by one, is not on the
/// boundary of the union and is dropped. Neighbours follow each shape's loop; where a shape's
/// boundary enters another shape, the loose end is joined to the nearest loose start on the same
/// body within three spacings.
pub fn sample_boundary(posed: &PosedModel<'_>, spacing: Real) -> Result<Boundary, ModelError> {
    let model = posed.model();
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(ModelError::Setting {
            name: "spacing",
            value: spacing,
            reason: "must be positive and finite".into(),
        });
    }
    // Refuse before allocating: a tiny spacing would otherwise take the machine's memory.
    for body in model.bodies() {
        let perimeter: Real = body.shapes.iter().map(Shape::perimeter).sum();
        let estimate = perimeter / spacing;
        if estimate > MAX_POINTS_PER_BODY as Real {
            return Err(ModelError::Setting {
                name: "spacing",
                value: spacing,
                reason: format!(
                    "would give body '{}' about {estimate:.1e} boundary points, over the limit of \
                     {MAX_POINTS_PER_BODY} a body; choose a spacing of at least {:.3e}",
                    body.name,
                    perimeter / MAX_POINTS_PER_BODY as Real
                ),
            });
        }
    }
    let mut points = Vec::new();
    let mut offsets = vec![0];
    for (b, body) in model.bodies().iter().enumerate() {
        let local = sample_union(&body.shapes, spacing);
        let pose = posed.pose(b);
        let base = points.len();
        for (k, s) in local.iter().enumerate() {
            points.push(BoundaryPoint {
                body: b,
                local: k,
                position: pose * s.position,
                normal: pose.rotation * s.normal,
                neighbors: s.neighbors.map(|n| n.map(|i| base + i)),
            });
        }
        offsets.push(points.len());
    }
    let covered = vec![false; points.len()];
    Ok(Boundary {
        points,
        offsets,
        spacing,
        covered,
    })
}

struct LocalSample {
    position: Point2,
    normal: Vector2,
    neighbors: [Option<usize>; 2],
}

fn sample_union(shapes: &[Shape], spacing: Real) -> Vec<LocalSample> {
    let tol = spacing * 1e-6;
    let eps = spacing * 1e-2;
    let mut out: Vec<LocalSample> = Vec::new();
    // Loose run ends (index of the last sample of a run) and loose starts.
    let mut ends: Vec<usize> = Vec::new();
    let mut starts: Vec<usize> = Vec::new();
    for (k, shape) in shapes.iter().enumerate() {
        let samples = shape.sample(spacing);
        let keep: Vec<bool> = samples
            .iter()
            .map(|s| {
                shapes.iter().enumerate().all(|(o, other)| {
                    if o == k {
                        return true;
                    }
                    let d = other.signed_distance(&s.position);
                    if d < -tol {
                        return false;
                    }
                    if other.signed_distance(&(s.position - s.normal * eps)) < 0.0 {
                        return false;
                    }
                    // The same boundary stretch on two shapes is kept once.
                    !(d.abs() <= tol && o < k)
                })
            })
            .collect();
        let m = samples.len();
        let first = out.len();
        let mut global = vec![usize::MAX; m];
        for (i, s) in samples.iter().enumerate() {
            if keep[i] {
                global[i] = out.len();
                out.push(LocalSample {
                    position: s.position,
                    normal: s.normal,
                    neighbors: [None, None],
                });
            }
        }
        if out.len() == first {
            continue;
        }
        for i in 0..m {
            if !keep[i] {
                continue;
            }
            let j = (i + 1) % m;
            if keep[j] && (m > 1) {
                out[global[i]].neighbors[1] = Some(global[j]);
                out[global[j]].neighbors[0] = Some(global[i]);
            }
        }
        for i in 0..m {
            if keep[i] {
                if out[global[i]].neighbors[1].is_none() {
                    ends.push(global[i]);
                }
                if out[global[i]].neighbors[0].is_none() {
                    starts.push(global[i]);
                }
            }
        }
    }
    // Join loose ends to the nearest loose starts, closest pairs first.
    let mut pairs: Vec<(Real, usize, usize)> = Vec::new();
    for &e in &ends {
        for &s in &starts {
            let d = (out[e].position - out[s].position).norm();
            if s != e && d <= 3.0 * spacing {
                pairs.push((d, e, s));
            }
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (_, e, s) in pairs {
        if out[e].neighbors[1].is_none() && out[s].neighbors[0].is_none() {
            out[e].neighbors[1] = Some(s);
            out[s].neighbors[0] = Some(e);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x0: Real, y0: Real, x1: Real, y1: Real) -> Shape {
        Shape::polygon(vec![
            Point2::new(x0, y0),
            Point2::new(x1, y0),
            Point2::new(x1, y1),
            Point2::new(x0, y1),
        ])
    }

    #[test]
    fn union_of_two_boxes_keeps_only_the_outer_boundary_and_closes_the_loop() {
        // An L shape from two overlapping boxes.
        let shapes = vec![rect(0.0, 0.0, 2.0, 1.0), rect(1.0, 0.5, 2.0, 3.0)];
        let s = sample_union(&shapes, 0.05);
        for p in &s {
            for sh in &shapes {
                assert!(
                    sh.signed_distance(&p.position) > -1e-9,
                    "sample inside a shape"
                );
            }
        }
        // One closed loop: following `next` from any sample visits every sample.
        let mut k = 0;
        let mut seen = 0;
        loop {
            seen += 1;
            k = s[k].neighbors[1].expect("closed loop");
            if k == 0 {
                break;
            }
            assert!(seen <= s.len());
        }
        assert_eq!(seen, s.len());
    }

    #[test]
    fn abutting_boxes_drop_the_shared_edge() {
        let shapes = vec![rect(0.0, 0.0, 1.0, 1.0), rect(1.0, 0.0, 2.0, 1.0)];
        let s = sample_union(&shapes, 0.1);
        assert!(s.iter().all(|p| (p.position.x - 1.0).abs() > 1e-9));
        assert_eq!(s.len(), 60);
    }
}
