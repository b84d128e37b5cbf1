//! The library's integration tests, one binary with a module per area (as ripgrep and parry
//! keep theirs), so that the shared fixtures (`common`) compile once and one link serves them all.
//! Run one area with a filter: `cargo test --test integration closure::`.
//!
//! The modules share one process: a test that needs a variable in its environment or a working
//! directory sets it on the child process it starts (`Command::env`), never on this one, and
//! writes only under a temporary directory of its own.

mod common;

mod architecture;
mod check_many;
mod closure;
mod covered;
mod datasets;
mod fingers;
mod fixtures;
mod floor;
mod gallery;
mod loops;
mod outlines;
mod region_optimum;
mod regions;
mod robustness;
mod scaling;
mod seam;
mod shared_steps;
mod small_hull;
mod spatial;
mod spatial_analysis;
mod spatial_certify;
mod spatial_report;
mod subpolytope;
mod synthesis_steering;
mod urdf_quirks;
mod wrench;
