//! Building a [`Picture`] from an analysis: the step between the pipeline and the drawing, kept
//! on the render side so that the analysis knows nothing of pictures.

use super::{Panel, Picture, PictureBody, PictureContact};
use crate::analysis::Analysis;
use crate::math::{Point2, Real};
use crate::planar::boundary::Boundary;
use crate::planar::kinematics::PosedModel;
use std::collections::HashSet;

/// The picture of the paper's Figs. 6–9: the initial grasp beside the final grasp and its
/// regions (just the final panel when the search started from an FC grasp).
pub fn analysis_picture(analysis: &Analysis<'_>) -> Picture {
    // The cones are drawn as the contact model shapes them.
    let mu = analysis.table.contact_model().friction();
    let bodies = posed_bodies(&analysis.posed);
    let joints = joint_points(&analysis.posed);
    let covered: Vec<usize> = (0..analysis.boundary.len())
        .filter(|&i| analysis.boundary.covered(i))
        .collect();
    let covered = region_runs(&analysis.boundary, &covered);
    let mut panels = Vec::new();
    let search = &analysis.search;
    if search.initial != search.grasp {
        panels.push(Panel {
            caption: format!(
                "a) initial grasp ({})",
                if analysis.initial_hull.verdict.is_force_closure() {
                    "FC"
                } else {
                    "not FC"
                }
            ),
            bodies: bodies.clone(),
            joints: joints.clone(),
            contacts: grasp_contacts(analysis, &search.initial, mu, Tags::Initial),
            regions: vec![],
            covered: covered.clone(),
        });
    }
    let caption = final_caption(analysis, !panels.is_empty());
    panels.push(Panel {
        caption,
        bodies,
        joints,
        contacts: grasp_contacts(analysis, &search.grasp, mu, Tags::Final),
        regions: analysis
            .regions
            .iter()
            .map(|r| region_runs(&analysis.boundary, &r.indices))
            .collect(),
        covered,
    });
    Picture {
        title: title(analysis, mu),
        panels,
    }
}

/// The picture of a posed model alone: its bodies and joints (loop joints too), no grasp, titled
/// with the model's name.
pub fn model_picture(posed: &PosedModel<'_>) -> Picture {
    Picture {
        title: posed.model().name().to_string(),
        panels: vec![Panel {
            caption: String::new(),
            bodies: posed_bodies(posed),
            joints: joint_points(posed),
            contacts: vec![],
            regions: vec![],
            covered: vec![],
        }],
    }
}

/// The bodies, each shape moved to its body's pose.
fn posed_bodies(posed: &PosedModel<'_>) -> Vec<PictureBody> {
    posed
        .model()
        .bodies()
        .iter()
        .enumerate()
        .map(|(b, body)| PictureBody {
            name: body.name.clone(),
            shapes: body
                .shapes
                .iter()
                .map(|s| s.transformed(posed.pose(b)))
                .collect(),
        })
        .collect()
}

/// The joint positions in the plane.
fn joint_points(posed: &PosedModel<'_>) -> Vec<Point2> {
    let tree = posed
        .model()
        .joints()
        .iter()
        .map(|j| posed.pose(j.child) * j.anchor);
    tree.chain(
        crate::report::loop_reports(posed)
            .into_iter()
            .map(|l| Point2::new(l.position[0], l.position[1])),
    )
    .collect()
}

/// Which grasp a panel draws: Algorithm 1's initial grasp, whose contacts are other points than
/// the final grasp's and so get other names, or the final grasp with its regions.
#[derive(Clone, Copy, PartialEq)]
enum Tags {
    Initial,
    Final,
}

/// The contacts of a grasp (boundary point indices), labelled `aK (BODY)` on the initial grasp
/// and `cK (BODY)` on the final one; the final grasp's labels also give the share of the body's
/// boundary that contact `k`'s region covers and name the weakest region, the one that sets how
/// far a finger may land off target (every one of a tie, as the text summary does).
fn grasp_contacts(
    analysis: &Analysis<'_>,
    grasp: &[usize],
    mu: Real,
    tags: Tags,
) -> Vec<PictureContact> {
    let model = analysis.posed.model();
    let shares = analysis.region_fractions();
    let shown = |k: usize| shares.get(k).map(|f| format!("{:.2}", 100.0 * f));
    let weakest = analysis.weakest_region();
    let tie = (0..shares.len()).any(|k| Some(k) != weakest && shown(k) == weakest.and_then(shown));
    let size = |k: usize| match shares.get(k).filter(|_| tags == Tags::Final) {
        Some(f) if weakest.and_then(shown) == shown(k) && tie => {
            format!(": {:.1}% of its body, weakest (tied)", 100.0 * f)
        }
        Some(f) if weakest == Some(k) => format!(": {:.1}% of its body, weakest", 100.0 * f),
        Some(f) => format!(": {:.1}%", 100.0 * f),
        None => String::new(),
    };
    let letter = if tags == Tags::Initial { 'a' } else { 'c' };
    grasp
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let p = &analysis.boundary.points()[i];
            PictureContact {
                point: p.position,
                normal: p.normal,
                mu,
                label: format!(
                    "{letter}{} ({}){}",
                    k + 1,
                    model.bodies()[p.body].name,
                    size(k)
                ),
            }
        })
        .collect()
}

/// The caption of the final panel; lettered `b)` when the initial grasp is drawn beside it.
fn final_caption(analysis: &Analysis<'_>, second: bool) -> String {
    let search = &analysis.search;
    let letter = if second { "b) " } else { "" };
    if let (Some(q), Some(floor)) = (analysis.below_floor(), analysis.min_quality) {
        // No region exists: the caption says what is drawn, the grasp alone.
        return format!("{letter}FC grasp, Q = {q:.4} below q_min = {floor:.4}: no ICRs");
    }
    if analysis.region_search.is_some() {
        let floor = match (analysis.floor, analysis.floor_base) {
            (
                crate::analysis::QualityFloor::Ratio(r),
                Some(crate::analysis::FloorBase::StartsMedian),
            ) => format!("q_min = {r}·median Q"),
            (crate::analysis::QualityFloor::Ratio(r), _) => format!("q_min = {r}·Q of Algorithm 1"),
            (crate::analysis::QualityFloor::Absolute(_), _) => "q_min given".to_string(),
        };
        // Short enough for a panel's width at the caption's size (the legend and the title say
        // the rest): the median floor's longer wording ran past the panel's edge.
        return format!("{letter}grasp chosen for its ICRs ({floor})");
    }
    if analysis.improvement.is_some() {
        return format!("{letter}FC grasp after the climb on Q and its ICRs");
    }
    if search.found {
        format!(
            "{}FC grasp after {} iteration{} and its ICRs",
            if second { "b) " } else { "" },
            search.iterations,
            if search.iterations == 1 { "" } else { "s" }
        )
    } else {
        format!(
            "no FC grasp within {}",
            crate::labels::count(search.iterations, "iteration", "iterations")
        )
    }
}

/// The title: the model's name (with "closed chain, DOF k" for a closed chain), with `Q` and
/// `q_min` when a grasp was found.
fn title(analysis: &Analysis<'_>, mu: Real) -> String {
    let model = analysis.posed.model();
    let name = if model.loops().is_empty() {
        model.name().to_string()
    } else {
        format!(
            "{} (closed chain, DOF {})",
            model.name(),
            analysis.space.dim().saturating_sub(3)
        )
    };
    match (
        analysis.search.found,
        analysis.search.hull.quality,
        analysis.min_quality,
    ) {
        (true, Some(q), Some(qm)) => {
            format!("{name}: Q = {q:.4}, q_min = {qm:.4}, mu = {mu}")
        }
        _ => format!("{name}: mu = {mu}"),
    }
}

/// A region as runs of consecutive boundary points, each run followed along the `next` links.
fn region_runs(boundary: &Boundary, indices: &[usize]) -> Vec<Vec<Point2>> {
    let inside: HashSet<usize> = indices.iter().copied().collect();
    let pts = boundary.points();
    let mut done = HashSet::new();
    let mut runs = Vec::new();
    // Starts: points whose predecessor is outside; then any left (a region that is a whole loop).
    let mut starts: Vec<usize> = indices
        .iter()
        .copied()
        .filter(|&i| pts[i].neighbors[0].is_none_or(|p| !inside.contains(&p)))
        .collect();
    starts.extend(indices.iter().copied());
    for s in starts {
        if done.contains(&s) {
            continue;
        }
        let mut run = Vec::new();
        let mut k = s;
        loop {
            done.insert(k);
            run.push(pts[k].position);
            match pts[k].neighbors[1] {
                Some(n) if inside.contains(&n) && !done.contains(&n) => k = n,
                Some(n) if n == s && run.len() > 2 => {
                    run.push(pts[n].position);
                    break;
                }
                _ => break,
            }
        }
        runs.push(run);
    }
    runs
}
