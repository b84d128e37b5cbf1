//! Forward kinematics of a spatial model (docs/spatial.md §1): every body's pose, and every
//! moving joint's world axis and anchor, at a configuration.

use super::error::SpatialError;
use super::model::{SpatialJointKind, SpatialModel};
use crate::math::{Isometry3, Point3, Real, Vector3};
use nalgebra::{Translation3, UnitQuaternion};

/// Where the object is and how its joints stand: the root body's pose `T_0` in the world and one
/// value per moving joint (radians or model units), in [`SpatialModel::joints`] order.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialConfiguration {
    /// The root body's frame in the world frame.
    pub root_pose: Isometry3,
    /// Joint values, one per moving joint.
    pub values: Vec<Real>,
}

impl SpatialConfiguration {
    /// The root at the world origin and every joint at 0.
    pub fn zero(model: &SpatialModel) -> SpatialConfiguration {
        SpatialConfiguration {
            root_pose: Isometry3::identity(),
            values: vec![0.0; model.joints.len()],
        }
    }
}

/// A model at a configuration.
#[derive(Clone, Debug)]
pub struct PosedSpatial<'m> {
    /// The model.
    pub model: &'m SpatialModel,
    /// The configuration it is posed at.
    pub configuration: SpatialConfiguration,
    /// Each body's frame in the world frame.
    pub body_poses: Vec<Isometry3>,
    /// Each moving joint's unit axis `a_j` in the world frame.
    pub axes: Vec<Vector3>,
    /// Each moving joint's anchor `Q_j` (its frame's origin) in the world frame.
    pub anchors: Vec<Point3>,
}

impl SpatialModel {
    /// The model posed at `configuration`; the number of values must match the joints and
    /// every value must be finite (limits are not enforced here: finite differences step past
    /// them).
    pub fn pose(
        &self,
        configuration: &SpatialConfiguration,
    ) -> Result<PosedSpatial<'_>, SpatialError> {
        if configuration.values.len() != self.joints.len() {
            return Err(SpatialError::setting(
                "joint values",
                configuration.values.len(),
                &format!("the model has {} moving joints", self.joints.len()),
            ));
        }
        if let Some((j, v)) = self
            .joints
            .iter()
            .zip(&configuration.values)
            .find(|(_, v)| !v.is_finite())
        {
            return Err(SpatialError::setting(
                &format!("joint '{}'", j.name),
                v,
                "a joint value must be finite",
            ));
        }
        let mut body_poses = vec![configuration.root_pose; self.bodies.len()];
        let (mut axes, mut anchors) = (vec![], vec![]);
        // Joint j's child is body j + 1 and its parent comes before it, so one pass suffices.
        for (j, joint) in self.joints.iter().enumerate() {
            let frame = body_poses[joint.parent] * joint.origin;
            let v = configuration.values[j];
            let motion = match joint.kind {
                SpatialJointKind::Revolute => Isometry3::from_parts(
                    Translation3::identity(),
                    UnitQuaternion::from_axis_angle(&joint.axis, v),
                ),
                SpatialJointKind::Prismatic => Isometry3::from_parts(
                    Translation3::from(joint.axis.into_inner() * v),
                    UnitQuaternion::identity(),
                ),
            };
            body_poses[joint.child] = frame * motion;
            axes.push(frame.rotation * joint.axis.into_inner());
            anchors.push(Point3::from(frame.translation.vector));
        }
        Ok(PosedSpatial {
            model: self,
            configuration: configuration.clone(),
            body_poses,
            axes,
            anchors,
        })
    }
}

impl PosedSpatial<'_> {
    /// The world position of the material point `local` of body `b`.
    pub fn point(&self, b: usize, local: &Point3) -> Point3 {
        self.body_poses[b] * local
    }

    /// The reference point `O` (docs/spatial.md §1): the root body's area centroid, posed.
    pub fn reference_point(&self) -> Point3 {
        self.body_poses[0] * self.model.bodies[0].centroid()
    }
}
