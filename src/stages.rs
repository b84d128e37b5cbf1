//! The pipeline's stages, one module each, for the front ends, examples, benchmarks and tests
//! that drive a stage on its own. The crate root re-exports what an analysis needs (load,
//! analyse, check, report, picture, experiment, plot, and their settings and outcome types);
//! what is here is the lower level beneath it.
//!
//! Each module depends only on the ones before it in this order:
//!
//! 1. [`model`]: load a URDF into a [`PlanarModel`](model::PlanarModel) (and outline files,
//!    meshes); a [`Configuration`](model::Configuration) names joint values.
//! 2. [`kinematics`]: planar forward kinematics of the tree, the model posed at a configuration
//!    ([`PosedModel::new`](kinematics::PosedModel::new)); [`loops`] closes the loops of a closed
//!    chain and gives the motions that keep them closed.
//! 3. [`surface`]: the geometry seam, the traits through which the dimension-free stages read
//!    a sample set and its wrenches ([`ContactSurface`](surface::ContactSurface),
//!    [`ContactWrenches`](surface::ContactWrenches)) and a contact plan its bodies;
//!    [`boundary`]: the boundary sample set `Ω` of a posed model
//!    ([`sample_boundary`](boundary::sample_boundary)).
//! 4. [`wrench`]: the generalized wrench space of dimension `n + 2`, `3 + DOF` for a closed chain
//!    (paper eqs. 1–4, conventions §8), and the primitive wrenches of a
//!    [`ContactModel`](wrench::ContactModel).
//! 5. [`closure`]: force closure decided two independent ways, by the convex hull (Qhull) and by
//!    linear programming (Clarabel), as values ([`ClosureVerdict`](closure::ClosureVerdict)).
//! 6. [`synthesis`]: Algorithm 1 (an initial force-closure grasp), a random-restart baseline and
//!    the hill climb on `Q`.
//! 7. [`regions`], [`basis`], [`objective`]: Algorithm 2 (the ICRs), regions from sub-polytopes
//!    of the grasp's wrenches (`docs/regions.md`), and the search for the grasp with the largest
//!    weakest region.
//! 8. [`analysis`]: the whole pipeline with validated settings
//!    ([`analyze`](analysis::analyze)); [`crosscheck`] compares the hull and LP verdicts on random
//!    grasps.
//! 9. [`report`], [`summary`] and [`render`]: the JSON report, its text summary and the SVG
//!    picture; [`experiment`]: YAML sweeps and their rows; [`plot`]: the plots of experiment
//!    results (`summary.svg`); [`generate`]: generated models.
//!
//! [`math`] holds the numeric types every stage shares.

#[path = "analysis/mod.rs"]
pub mod analysis;
#[path = "basis/mod.rs"]
pub mod basis;
#[path = "boundary.rs"]
pub mod boundary;
#[path = "closure/mod.rs"]
pub mod closure;
#[path = "crosscheck.rs"]
pub mod crosscheck;
#[path = "experiment/mod.rs"]
pub mod experiment;
#[path = "generate.rs"]
pub mod generate;
#[path = "kinematics.rs"]
pub mod kinematics;
#[path = "loops.rs"]
pub mod loops;
#[path = "math.rs"]
pub mod math;
#[path = "model/mod.rs"]
pub mod model;
#[path = "objective/mod.rs"]
pub mod objective;
#[path = "plot/mod.rs"]
pub mod plot;
#[path = "regions/mod.rs"]
pub mod regions;
#[path = "render/mod.rs"]
pub mod render;
#[path = "report.rs"]
pub mod report;
#[path = "spatial/mod.rs"]
pub mod spatial;
#[path = "summary.rs"]
pub mod summary;
#[path = "surface.rs"]
pub mod surface;
#[path = "synthesis/mod.rs"]
pub mod synthesis;
#[path = "wrench.rs"]
pub mod wrench;
