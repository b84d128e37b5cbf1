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
//! immobilize 2D articulated objects* (the paper), with the conventions of `docs/conventions.md`.
//! Start here:
//!
//! - load: [`load_urdf`] (or [`load_urdf_str`]) gives a [`PlanarModel`]; a [`Configuration`]
//!   names joint values;
//! - analyse: [`analyze`] with [`AnalysisSettings`] (built and validated by
//!   [`AnalysisSettings::builder`]) gives an [`Analysis`]: the grasp, its [`ContactRegion`]s and
//!   their [`Verification`];
//! - check a given grasp: [`parse_contact`] and [`check_grasp`];
//! - read it: [`analysis_report`] (the JSON report, [`to_json`]), [`analysis_summary`] (the
//!   text), [`analysis_picture`] and [`render_svg`] (the SVG picture);
//! - sweep: [`Experiment`] and [`run_one`] give [`RunRow`]s, [`summarize`] their [`Summary`], and
//!   [`summary_svg`] its plot.
//!
//! The lower level, one module per pipeline stage, is [`stages`].
//!
//! The library never prints and never touches the file system except to read the model and
//! experiment files it is asked to load; the `chaingrasp` command line (`crates/chaingrasp-cli`)
//! does the rest.
#![deny(unsafe_code)]
#![warn(missing_docs)]

mod labels;
pub mod stages;

// The stages by their short paths inside the crate (`crate::closure::...`).
pub(crate) use stages::{
    analysis, basis, boundary, closure, experiment, kinematics, loops, math, model, objective,
    regions, render, report, summary, surface, synthesis, wrench,
};

pub use analysis::{
    analyze, check_grasp, parse_contact, Analysis, AnalysisError, AnalysisSettings,
    AnalysisSettingsBuilder, ContactError, ContactSpec, GraspCheck, Objective, QualityFloor,
};
pub use boundary::{Boundary, CoveredPoints};
pub use closure::{ClosureVerdict, HullAnalysis, LpAnalysis};
pub use experiment::{
    run_one, summarize, Experiment, ExperimentError, RunOutcome, RunOutputs, RunRow, RunStatus,
    Summary,
};
pub use kinematics::PosedModel;
pub use labels::LabelError;
pub use model::{load_urdf, load_urdf_str, Configuration, LoadOptions, ModelError, PlanarModel};
pub use regions::{ContactRegion, RegionRule, Verification};
pub use render::{analysis_picture, model_picture, render_svg, Picture};
pub use report::{analysis_report, to_json, Report};
pub use stages::plot::{summary_svg, PlotError, ResultsTable};
pub use stages::summary::analysis_summary;
pub use synthesis::SearchMethod;
pub use wrench::{ContactModel, TorqueScale};
