//! # chaingrasp
//!
//! Independent contact regions (ICRs) for immobilizing planar articulated objects: trees of rigid
//! bodies joined by hinges (and in-plane sliders), described in URDF. An ICR is one stretch of
//! boundary per finger such that **any** choice of one point in each region still immobilizes the
//! object, its joints included, with grasp quality at least a floor `q_min`.
//!
//! ```
//! use chaingrasp::{analyze, load_urdf, AnalysisSettings, LoadOptions, Objective};
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/stapler.urdf");
//! let model = load_urdf(path.as_ref(), &LoadOptions::default())?;
//! let settings = AnalysisSettings::builder()
//!     .objective(Objective::Regions) // choose the grasp for its weakest region
//!     .candidates(Some(100))
//!     .verify(200) // sample 200 grasps from the regions and check each
//!     .build()?;
//! let a = analyze(&model, &settings)?;
//! let found = a.search.force_closure().expect("the stapler has a force-closure grasp");
//! assert!(found.quality >= a.min_quality.unwrap());
//! assert_eq!(a.verification.as_ref().unwrap().violations, 0);
//! let weakest = a.weakest_region().unwrap();
//! println!("weakest region: {:.1}% of its body's boundary", 100.0 * a.region_fractions()[weakest]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The pipeline follows Alvarado, Suárez and Roa, *Determining independent contact regions to
//! immobilize 2D articulated objects* (the paper), with the conventions of `docs/conventions.md`,
//! one module per stage, each depending only on the ones before it:
//!
//! 1. [`model`]: load a URDF into a [`PlanarModel`] (and outline files, meshes); a
//!    [`Configuration`] names joint values.
//! 2. [`kinematics`]: planar forward kinematics of the tree, the model posed at a configuration
//!    ([`PosedModel::new`]); [`loops`] closes the loops of a closed chain and gives the motions
//!    that keep them closed.
//! 3. [`boundary`]: the boundary sample set `Ω` of a posed model ([`sample_boundary`]).
//! 4. [`wrench`]: the generalized wrench space of dimension `n + 2`, `3 + DOF` for a closed
//!    chain (paper eqs. 1–4, conventions §8), and the
//!    primitive wrenches of a [`ContactModel`].
//! 5. [`closure`]: force closure decided two independent ways, by the convex hull (Qhull) and by
//!    linear programming (Clarabel), as values ([`ClosureVerdict`]).
//! 6. [`synthesis`]: Algorithm 1 (an initial force-closure grasp), a random-restart baseline and
//!    the hill climb on `Q`.
//! 7. [`regions`], [`basis`], [`objective`]: Algorithm 2 (the ICRs), regions from sub-polytopes
//!    of the grasp's wrenches (`docs/regions.md`), and the search for the grasp with the largest
//!    weakest region.
//! 8. [`analysis`]: the whole pipeline with validated settings ([`analyze`]).
//! 9. [`report`], [`summary`] and [`render`]: the JSON report, its text summary and the SVG
//!    picture; [`plot`]: the plots of experiment results (`summary.svg`).
//!
//! The library never prints and never touches the file system except to read the model files it
//! is asked to load; the `chaingrasp` command line (`crates/chaingrasp-cli`) does the rest.
#![deny(unsafe_code)]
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
pub mod loops;
pub mod math;
pub mod model;
pub mod objective;
pub mod plot;
pub mod regions;
pub mod render;
pub mod report;
pub mod summary;
pub mod synthesis;
pub mod wrench;

pub use analysis::{analyze, Analysis, AnalysisError, AnalysisSettings, Objective, QualityFloor};
pub use boundary::{sample_boundary, Boundary, CoveredPoints};
pub use closure::{ClosureVerdict, HullAnalysis, LpAnalysis};
pub use kinematics::PosedModel;
pub use labels::LabelError;
pub use model::{load_urdf, load_urdf_str, Configuration, LoadOptions, ModelError, PlanarModel};
pub use wrench::{ContactModel, WrenchSpace};
