//! The whole pipeline in one call: pose, sample `Ω`, tabulate wrenches, find an FC grasp
//! (Algorithm 1), compute its ICRs (Algorithm 2) and check them by sampling. Three files: the
//! settings and their validation (`settings.rs`), the pipeline and what it found
//! (`pipeline.rs`), and the check of a given grasp (`check.rs`).

mod check;
mod pipeline;
mod settings;

pub use check::{
    check_grasp, check_many, contacts_too_close, parse_contact, parse_grasp, ContactError,
    GraspCheck,
};
pub use pipeline::{
    analyze, analyze_observed, analyze_prepared, prepare, Analysis, FloorBase, FloorRun,
    FloorStarts, Prepared, Progress, RegionBasisInfo, RegionSearchReport, Timings,
};
pub(crate) use pipeline::{analyze_shared, Outcome};
pub use settings::{
    AnalysisError, AnalysisSettings, AnalysisSettingsBuilder, ContactSpec, Objective, QualityFloor,
    DEFAULT_QUALITY_CANDIDATES, DEFAULT_REGION_CANDIDATES, FLOOR_SEEDS,
};
