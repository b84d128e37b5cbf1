//! Spatial articulated objects (docs/spatial.md): a URDF as is in 3D, its surface sample set,
//! the generalized wrench map of dimension `6 + DOF` with inscribed friction pyramids, and a
//! given grasp decided by the hull and the LP of [`crate::closure`].
//!
//! The stages, each a submodule:
//!
//! 1. load: [`load_spatial_urdf`] gives a [`SpatialModel`] (bodies with triangles in their own
//!    frames, moving joints with any axes);
//! 2. pose: [`SpatialModel::pose`] at a [`SpatialConfiguration`] gives a [`PosedSpatial`];
//! 3. sample: [`sample_surface`] gives the [`SurfaceSamples`] `Ω`, and [`reachability`] which of
//!    them a finger reaches at a pose;
//! 4. wrenches: a [`WrenchMap`] and a [`FrictionPyramid`] give the [`PrimitiveTable`], flat rows
//!    `dim` wide;
//! 5. decide: [`decide_grasp`] gives a [`GraspDecision`].
//!
//! Above them: [`load_in_geometry`] chooses between the planar and the spatial loader
//! ([`Geometry`]); [`prepare_spatial`] runs stages 2–4 at validated [`SpatialSettings`], and
//! [`check_spatial`] decides a given grasp on it and gives its report (`chaingrasp/report-v2`,
//! [`SpatialReport`]), its text ([`check_summary`]) and its picture ([`render_spatial_svg`]).

mod certify;
mod check;
mod error;
mod geometry;
mod grasp;
mod kinematics;
mod model;
mod prepare;
mod reach;
mod render;
mod report;
mod shapes;
mod summary;
mod surface;
mod wrench;

pub use certify::{
    transported_forces, verify_surface, verify_surface_observed, SurfaceVerification,
    SurfaceWrenches,
};
pub use check::{check_spatial, SpatialCheck};
pub use geometry::{load_in_geometry, load_in_geometry_str, Geometry, GeometryChoice, LoadedModel};
pub use prepare::{
    configuration_of, prepare_spatial, PreparedSpatial, SpatialSettings, SpatialSettingsBuilder,
};
pub use render::{
    analysis_picture, body_colour, contact_colour, grasp_picture, model_picture,
    render_spatial_svg, PictureAxis, PictureContact3, PictureMesh, PicturePatch, SpatialPicture,
    MAX_DRAWN_TRIANGLES,
};
pub use report::{
    analysis_report, check_report, contacts_report, inspect_report, model_report, patches_report,
    AimReport, PoseReport, RadiusLimitReport, ShareLimitReport, SpatialBodyReport,
    SpatialContactReport, SpatialGraspReport, SpatialJointReport, SpatialModelReport,
    SpatialPatchReport, SpatialReport, SpatialSearchSettingsReport, SpatialSettingsReport,
    SpatialWrenchSpaceReport, SurfaceVerificationReport, RADIUS_LIMIT_SPACINGS, SCHEMA_V2,
    SHARE_LIMIT_BELOW, TANGENT_RULE,
};
pub use summary::{analysis_summary, check_summary};

pub use error::SpatialError;
pub use grasp::{
    auto_contacts, contact_indices, decide_grasp, GraspDecision, DEFAULT_MAX_FACETS,
    DEFAULT_MAX_HULL_DIM, MAX_HULL_ROWS,
};
pub use kinematics::{PosedSpatial, SpatialConfiguration};
pub use model::{
    load_spatial_urdf, load_spatial_urdf_str, SpatialBody, SpatialJoint, SpatialJointKind,
    SpatialModel,
};
pub use reach::{reachability, BodyMeshes};
pub use shapes::Triangle;
pub(crate) use surface::nearest_first;
pub use surface::{
    aim_point, default_spacing, geodesic_radius, sample_surface, PosedSurface, SurfacePiece,
    SurfaceSamples, DEFAULT_SAMPLES_PER_BODY, DEFAULT_SAMPLES_TOTAL, MAX_SAMPLES,
};
pub use wrench::{
    default_torque_scale, tangent_rule, FrictionPyramid, PrimitiveTable, WrenchMap,
    DEFAULT_CONE_EDGES,
};
