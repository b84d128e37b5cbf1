//! A given grasp on a prepared spatial model decided and reported: the decision, the report-v2
//! value, its text and its picture at once (what `chaingrasp check` does on a spatial model).

use super::error::SpatialError;
use super::grasp::{decide_grasp, GraspDecision};
use super::prepare::{PreparedSpatial, SpatialSettings};
use super::render::{grasp_picture, SpatialPicture};
use super::report::{check_report, SpatialReport};
use super::summary::check_summary;

/// A given spatial grasp decided and described: the decision, the report-v2 value, the text
/// summary and the picture.
#[derive(Clone, Debug)]
pub struct SpatialCheck {
    /// The verdicts.
    pub decision: GraspDecision,
    /// The report (`chaingrasp/report-v2`).
    pub report: SpatialReport,
    /// The text summary, one line a row.
    pub text: String,
    /// The picture of the posed object and its contacts.
    pub picture: SpatialPicture,
}

/// Decides the grasp `contacts` (global sample indices) of `prepared` and gives its report,
/// text and picture; `geometry_reason` says why the model is spatial (for the report).
pub fn check_spatial(
    prepared: &PreparedSpatial<'_>,
    settings: &SpatialSettings,
    contacts: &[usize],
    geometry_reason: &str,
) -> Result<SpatialCheck, SpatialError> {
    let decision = decide_grasp(
        &prepared.table,
        contacts,
        &settings.closure,
        settings.max_facets,
    )?;
    let report = check_report(prepared, settings, contacts, &decision, geometry_reason);
    let text = check_summary(&report);
    let picture = grasp_picture(prepared, contacts, &report);
    Ok(SpatialCheck {
        decision,
        report,
        text,
        picture,
    })
}
