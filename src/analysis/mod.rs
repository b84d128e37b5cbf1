//! The whole pipeline in one call: pose, sample `Ω`, tabulate wrenches, find an FC grasp
//! (Algorithm 1), compute its ICRs (Algorithm 2) and check them by sampling. Three files: the
//! settings and their validation (`settings.rs`), the pipeline and what it found
//! (`pipeline.rs`), and the check of a given grasp (`check.rs`).

mod check;
mod pipeline;
mod settings;
mod spatial;

pub use check::{
    check_grasp, check_many, check_many_labelled, contacts_too_close, parse_contact, parse_grasp,
    ContactError, GraspCheck, ManyCheck, ManyChecker, ManyMethod,
};
pub(crate) use pipeline::analyze_shared;
pub use pipeline::{
    analyze, analyze_observed, analyze_prepared, prepare, weakest_region, Analysis, FloorBase,
    FloorRun, FloorStarts, Outcome, Prepared, Progress, RegionBasisInfo, RegionSearchReport,
    Timings,
};
pub use settings::{
    AnalysisError, AnalysisSettings, AnalysisSettingsBuilder, ContactSpec, Objective, QualityFloor,
    DEFAULT_QUALITY_CANDIDATES, DEFAULT_REGION_CANDIDATES, FLOOR_SEEDS,
};
pub use spatial::{
    analyze_spatial, analyze_spatial_observed, analyze_spatial_prepared, RadiusLimit,
    RadiusLimitReason, ShareLimit, SpatialAnalysis,
};
