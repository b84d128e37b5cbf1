//! # chaingrasp
//!
//! Independent contact regions (ICRs) for immobilizing planar articulated objects: trees of rigid
//! bodies joined by hinges (and in-plane sliders), described in URDF.
//!
//! The pipeline follows Alvarado, Suárez and Roa, *Determining independent contact regions to
//! immobilize 2D articulated objects* (the paper), with the conventions of the project's notes:
//!
//! 1. [`model`]: load a URDF into a [`PlanarModel`]; a [`Configuration`] names joint values.
//! 2. [`kinematics`]: planar forward kinematics of the tree, the model posed at a configuration
//!    ([`PosedModel::new`]).
//! 3. [`boundary`]: the boundary sample set `Ω` of a posed model ([`sample_boundary`]).
//! 4. [`wrench`]: the generalized wrench space of dimension `n + 2` (paper eqs. 1–4) and the
//!    primitive wrenches of frictional contacts.
//! 5. [`closure`]: force closure decided two independent ways, by the convex hull (Qhull) and by
//!    linear programming (Clarabel).
//! 6. [`synthesis`]: Algorithm 1 (an initial force-closure grasp) and a random-restart baseline.
//! 7. [`regions`]: Algorithm 2 (the ICRs), with the paper's rule and the per-primitive rule.
//! 8. [`report`] and [`render`]: the JSON report and the SVG picture.
//!
//! The library never prints and never touches the file system except to read the model files it
//! is asked to load; the `chaingrasp` binary does the rest.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod analysis;
pub mod basis;
pub mod boundary;
pub mod closure;
pub mod crosscheck;
pub mod experiment;
pub mod generate;
pub mod kinematics;
mod labels;
pub use labels::LabelError;
pub mod math;
pub mod model;
pub mod objective;
pub mod regions;
pub mod render;
pub mod report;
pub mod synthesis;
pub mod wrench;

pub use boundary::{sample_boundary, Boundary};
pub use closure::{ClosureVerdict, HullAnalysis, LpAnalysis};
pub use kinematics::PosedModel;
pub use model::{Configuration, PlanarModel};
pub use wrench::WrenchSpace;
