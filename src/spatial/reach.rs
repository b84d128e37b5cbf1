//! Where a finger reaches (docs/spatial.md §7): a sample inside another body, or whose approach
//! along its outward normal meets another body within a clearance, is covered.

use super::error::SpatialError;
use super::kinematics::PosedSpatial;
use super::model::SpatialModel;
use super::surface::SurfaceSamples;
use crate::math::{Point3, Real, Vector3};
use parry3d_f64::query::{Ray, RayCast};
use parry3d_f64::shape::TriMesh;

/// Each body's surface as a parry3d triangle mesh in the body's frame, for ray casts.
pub struct BodyMeshes {
    meshes: Vec<TriMesh>,
    bounds: Vec<(Point3, Point3)>,
}

impl BodyMeshes {
    /// The meshes of every body of `model`.
    pub fn new(model: &SpatialModel) -> Result<BodyMeshes, SpatialError> {
        let mut meshes = vec![];
        for body in &model.bodies {
            let vertices: Vec<Point3> = body.triangles.iter().flatten().copied().collect();
            let indices = (0..body.triangles.len() as u32)
                .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
                .collect();
            let mesh = TriMesh::new(vertices, indices).map_err(|e| SpatialError::NoSurface {
                file: model.source.clone(),
                body: body.name.clone(),
                links: body.links.join(", "),
                reason: format!("its triangles make no mesh: {e}"),
            })?;
            meshes.push(mesh);
        }
        let bounds = model.bodies.iter().map(|b| b.bounds()).collect();
        Ok(BodyMeshes { meshes, bounds })
    }
}

/// Whether each sample is reachable at `posed` (docs/spatial.md §7) with approach clearance
/// `clearance` (model units; docs/spatial.md takes one spacing).
pub fn reachability(
    posed: &PosedSpatial<'_>,
    samples: &SurfaceSamples,
    meshes: &BodyMeshes,
    clearance: Real,
) -> Vec<bool> {
    let start = 1e-6 * samples.spacing;
    let axes = [
        Vector3::x(),
        -Vector3::x(),
        Vector3::y(),
        -Vector3::y(),
        Vector3::z(),
        -Vector3::z(),
    ];
    (0..samples.len())
        .map(|i| {
            let b = samples.body[i];
            let p = posed.point(b, &samples.points[i]);
            let outward = -(posed.body_poses[b].rotation * samples.normals[i]);
            !(0..meshes.meshes.len()).filter(|&c| c != b).any(|c| {
                let to_c = posed.body_poses[c].inverse();
                let (lo, hi) = meshes.bounds[c];
                let local = to_c * p;
                let margin = clearance + start;
                let near = (0..3).all(|k| local[k] >= lo[k] - margin && local[k] <= hi[k] + margin);
                if !near {
                    return false;
                }
                let dir = to_c.rotation * outward;
                // From just behind the sample, so that a face of `c` lying on the sample's own
                // face (a closed lid on its box) is met at once; `b` itself is never cast.
                let blocked = meshes.meshes[c]
                    .cast_local_ray(
                        &Ray::new(local - dir * start, dir),
                        clearance + start,
                        false,
                    )
                    .is_some();
                let far = 2.0 * (hi - lo).norm() + margin;
                blocked
                    || axes.iter().all(|a| {
                        meshes.meshes[c]
                            .cast_local_ray(&Ray::new(local, *a), far, false)
                            .is_some()
                    })
            })
        })
        .collect()
}
