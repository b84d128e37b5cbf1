//! The text summary `chaingrasp analyze` prints (and `str()` of a Python `Analysis` returns): one
//! line per stage, then the contact table with each region's size and share, the weakest region,
//! the sampling check and the stage times. The JSON report ([`crate::report`]) carries the same
//! values; this is its reading for a person.

use crate::analysis::{Analysis, AnalysisSettings, QualityFloor};
use crate::closure::{ClosureSettings, HullAnalysis, HullMethod};
use crate::labels::count;
use crate::regions::region_arc_length;
use crate::report::{Report, SearchEvidenceReport};
use std::fmt::Write;

/// Appends one line (the writes go to a `String`, which cannot fail).
macro_rules! line {
    ($out:expr, $($arg:tt)*) => {{
        let _ = writeln!($out, $($arg)*);
    }};
}

/// The summary of an analysis, one line per item, each ending in a newline; `report` is
/// [`crate::report::analysis_report`] of the same analysis and settings.
pub fn analysis_summary(a: &Analysis<'_>, settings: &AnalysisSettings, report: &Report) -> String {
    let mut out = String::new();
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    header_lines(&mut out, a, settings);
    fingers_line(&mut out, a, settings, report);
    let q0 = a.posed.reference(0);
    line!(
        out,
        "torques about each body's proximal joint (root: ({:.4}, {:.4})), divided by the torque scale",
        q0.x,
        q0.y
    );
    if !a.search.found {
        line!(
            out,
            "synthesis: no force-closure grasp within {} ({:.1} ms)",
            count(a.search.iterations, "iteration", "iterations"),
            ms(a.timings.synthesis)
        );
        return out;
    }
    let q = a.search.hull.quality.unwrap_or(0.0);
    let lp = format!(
        "LP {} (margin {:.3e}, ray quality {})",
        report.grasp.lp.verdict,
        a.lp.verdict.margin.unwrap_or(f64::NAN),
        a.lp.ray_quality.map_or("-".into(), |v| format!("{v:.6}"))
    );
    let algorithm1 = format!(
        "synthesis (Algorithm 1): force-closure after {} in {:.2} ms",
        count(a.search.iterations, "iteration", "iterations"),
        ms(a.timings.synthesis)
    );
    // Under `first` the grasp is Algorithm 1's; otherwise the objective replaced it, and its
    // grasp gets a line of its own so that neither is read under the other's name.
    let replaced = objective_name(a);
    match replaced {
        None => line!(
            out,
            "{algorithm1}; {}; {lp}",
            quality_text(&a.search.hull, q, a.space.dim())
        ),
        Some(_) => line!(out, "{algorithm1}; {}", algorithm1_quality_text(a)),
    }
    search_lines(&mut out, a);
    floor_line(&mut out, a);
    if let Some(e) = report.objective.as_ref().and_then(|o| o.search.as_ref()) {
        evidence_lines(&mut out, e);
    }
    if let Some(what) = replaced {
        line!(
            out,
            "grasp (from the {what}): {}; {lp}",
            quality_text(&a.search.hull, q, a.space.dim())
        );
    }
    if let Some(q) = a.below_floor() {
        below_floor_line(&mut out, a, settings, q);
        times_line(&mut out, a);
        return out;
    }
    region_lines(&mut out, a, report);
    verification_lines(&mut out, a);
    times_line(&mut out, a);
    out
}

/// The model, the boundary points no finger reaches, and the settings.
fn header_lines(out: &mut String, a: &Analysis<'_>, settings: &AnalysisSettings) {
    let model = a.posed.model();
    line!(
        out,
        "model {}: {}, {}, wrench space dimension {}, {} boundary points (spacing {:.4})",
        model.name(),
        count(model.body_count(), "body", "bodies"),
        count(model.joints().len(), "moving joint", "moving joints"),
        a.space.dim(),
        a.boundary.len(),
        a.boundary.spacing()
    );
    let lost: Vec<String> = (0..model.body_count())
        .filter(|&b| a.boundary.covered_count(b) > 0)
        .map(|b| format!("{} {}", model.bodies()[b].name, a.boundary.covered_count(b)))
        .collect();
    if !lost.is_empty() {
        line!(
            out,
            "covered: boundary points inside another body's outline ({}): {}",
            lost.join(", "),
            match settings.covered() {
                crate::CoveredPoints::Allow => "kept (--covered allow)",
                _ => "no finger reaches them, so they are neither contacts nor region points",
            }
        );
    }
    line!(
        out,
        "settings: mu {}, torque scale {:.6}, rule {}, {}, search {}, objective {}, seed {}, contacts {}",
        settings.mu(),
        a.space.torque_scale(),
        settings.rule(),
        match (settings.floor(), settings.objective()) {
            (QualityFloor::Ratio(r), crate::analysis::Objective::Regions) => {
                format!("q_min = {r}·median Q")
            }
            (QualityFloor::Ratio(r), _) => format!("q_min = {r}·Q"),
            (QualityFloor::Absolute(q), _) => format!("q_min = {q}"),
        },
        settings.search().method(),
        settings.objective(),
        settings.search().seed(),
        a.plan.total_contacts()
    );
}

/// The finger width, where it came from, and how far apart the regions stand (the report's
/// `icr_separation`); nothing with no width.
fn fingers_line(out: &mut String, a: &Analysis<'_>, settings: &AnalysisSettings, report: &Report) {
    let width = a.boundary.finger_width();
    if width <= 0.0 {
        return;
    }
    let apart = report
        .icr_separation
        .map(|d| format!("; the regions stand at least {d:.4} apart"))
        .unwrap_or_default();
    let source = if settings.finger_width().is_none() {
        " (the default, the characteristic length / 8; set it with --finger-width, 0 for no limit)"
    } else {
        ""
    };
    line!(
        out,
        "fingers: {width:.4} wide{source}: contacts and the points of different regions at least that far apart{apart}"
    );
}

/// What replaced Algorithm 1's grasp, when something did: the climb on `Q` or the region search.
fn objective_name(a: &Analysis<'_>) -> Option<&'static str> {
    if a.region_search.is_some() {
        Some("region search")
    } else if a.improvement.is_some() {
        Some("climb on Q")
    } else if a.algorithm1_quality != a.search.hull.quality {
        // The region search found no start at the floor and kept its climbed start.
        Some("climb on Q of the region search's start")
    } else {
        None
    }
}

/// `Q` of Algorithm 1's grasp, with how it was measured (its hull is not kept once the objective
/// replaced the grasp: above the largest hull dimension Algorithm 1 measures without a hull).
fn algorithm1_quality_text(a: &Analysis<'_>) -> String {
    let q1 = a.algorithm1_quality.unwrap_or(f64::NAN);
    let max = ClosureSettings::default().max_hull_dim();
    if a.space.dim() > max {
        format!("Q >= {q1:.6} (LP bound: Algorithm 1 builds no hull above dimension {max})")
    } else {
        format!("Q = {q1:.6}")
    }
}

/// No region: the best grasp found is below an absolute floor. Says so, with the best `Q`, and
/// advises only what differs from the run that failed.
fn below_floor_line(out: &mut String, a: &Analysis<'_>, settings: &AnalysisSettings, q: f64) {
    let floor = a.min_quality.unwrap_or(f64::NAN);
    let further = match settings.objective() {
        crate::analysis::Objective::First => {
            "--objective quality or --objective regions (each climbs on Q from Algorithm 1's grasp)"
                .to_string()
        }
        crate::analysis::Objective::Quality => format!(
            "more --candidates than {} for the climb on Q",
            settings.candidates()
        ),
        _ => format!(
            "--objective quality with --candidates above {} (the region search climbs on Q only {} moves before it needs a start at the floor)",
            crate::objective::START_CLIMB_TRIES,
            crate::objective::START_CLIMB_TRIES
        ),
    };
    line!(
        out,
        "regions: none: no grasp found reached the floor q_min = {floor:.6}; the best Q found is {q:.6} (the grasp above), so no region can carry the guarantee. Try a floor --min-quality at most {q:.6}, or search further: {further}"
    );
}

/// The time of each stage, each under its own name.
fn times_line(out: &mut String, a: &Analysis<'_>) {
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    let t = &a.timings;
    let objective = match objective_name(a) {
        Some("region search") => format!(
            ", region search {:.2} ms (the regions of its grasps{} included)",
            ms(t.objective),
            if a.floor_starts.is_some() {
                " and Algorithm 1 from the floor's seeds"
            } else {
                ""
            }
        ),
        Some(_) => format!(", climb on Q {:.2} ms", ms(t.objective)),
        None => String::new(),
    };
    line!(
        out,
        "times: load {:.2} ms, Algorithm 1 {:.2} ms{objective}, regions (Algorithm 2) {:.2} ms, lp {:.2} ms, verify {:.2} ms",
        ms(t.setup),
        ms(t.synthesis),
        ms(t.icr),
        ms(t.lp),
        ms(t.verify)
    );
}

/// What the objective did: the hill climb on `Q` or the region search.
fn search_lines(out: &mut String, a: &Analysis<'_>) {
    if let Some(im) = &a.improvement {
        line!(
            out,
            "improvement: Q {:.6} -> {:.6} ({} of {} moves kept)",
            im.quality_before,
            im.quality_after,
            im.accepted,
            im.tries
        );
    }
}

/// The floor every region keeps, and where it came from.
fn floor_line(out: &mut String, a: &Analysis<'_>) {
    let (Some(floor), Some(q1)) = (a.min_quality, a.algorithm1_quality) else {
        return;
    };
    let median = a.floor_starts.as_ref().and_then(|f| f.median());
    match (a.floor, a.floor_base, median) {
        (QualityFloor::Ratio(r), Some(crate::analysis::FloorBase::StartsMedian), Some(m)) => {
            let seeds = crate::analysis::FLOOR_SEEDS;
            line!(
                out,
                "floor: q_min = {floor:.6} = {r}·{m:.6}, the median Q of Algorithm 1's grasps from seeds {}–{}, the same at every seed (this seed's grasp has Q = {q1:.6}); set it with --min-quality-ratio or --min-quality",
                seeds.start(),
                seeds.end()
            )
        }
        (QualityFloor::Ratio(r), _, _) => line!(
            out,
            "floor: q_min = {floor:.6} = {r}·Q of Algorithm 1's grasp (Q = {q1:.6}); set it with --min-quality-ratio or --min-quality"
        ),
        (QualityFloor::Absolute(_), _, _) => line!(
            out,
            "floor: q_min = {floor:.6}, from --min-quality (Algorithm 1's grasp has Q = {q1:.6})"
        ),
    }
}

/// What the region search did, and how close to the optimum it got (`docs/regions.md` §4.5).
fn evidence_lines(out: &mut String, e: &SearchEvidenceReport) {
    let pct = |x: f64| format!("{:.2}%", 100.0 * x);
    // The refinement's candidates come on top of the count, so "N of budget" would read as
    // more than the budget allows.
    let done = match &e.refinement {
        Some(f) => format!(
            "{}, {} and the refinement's {}",
            count(e.candidates, "candidate grasp", "candidate grasps"),
            e.candidates - f.candidates,
            f.candidates
        ),
        None => format!(
            "{} of {}",
            e.candidates,
            count(e.budget, "candidate grasp", "candidate grasps")
        ),
    };
    line!(
        out,
        "objective regions: {}{} ({} refused without a hull, {}, {} computed); weakest region {}, the best start grasp's {}",
        done,
        if e.stopped_by_time { ", stopped by --budget-ms" } else { "" },
        e.refused_without_hull,
        count(e.hulls, "hull", "hulls"),
        count(e.scored, "region set", "region sets"),
        pct(e.weakest_fraction),
        pct(e.start_weakest_fraction)
    );
    if let Some(l) = &e.lattice {
        let sizes: Vec<String> = l
            .bodies
            .iter()
            .map(|(name, b)| {
                format!(
                    "{name} {} (every {})",
                    b.points,
                    count(b.gap, "point", "points")
                )
            })
            .collect();
        line!(
            out,
            "lattice: {} on {} lattice points a body, {} below the floor, {} scored; {}",
            count(l.grasps, "grasp", "grasps"),
            sizes.join(", "),
            l.refuted,
            l.scored,
            match (l.optimum_weakest_fraction, l.exhaustive) {
                (Some(w), true) => format!("lattice optimum {}", pct(w)),
                (Some(w), false) => format!("best lattice grasp {} (not proven optimal)", pct(w)),
                // Every lattice grasp tested fell below the floor: a lattice this coarse holds
                // no grasp at the floor, so it proves nothing about the optimum.
                (None, _) => "no lattice grasp reaches the floor, so the lattice gives no optimum; the regions come from random grasps of the plan and the climbs".into(),
            }
        );
    } else {
        line!(
            out,
            "lattice: none: no lattice of the plan's bodies (2 or more points a body) has between 1 and the lattice phase's share of the {}, so the phase did not run: no lattice optimum and no bound; the regions come from random grasps of the plan and the climbs",
            count(e.budget, "candidate grasp", "candidate grasps")
        );
    }
    if let Some(f) = &e.refinement {
        let sizes: Vec<String> = f
            .lattice
            .bodies
            .iter()
            .map(|(name, b)| format!("{name} {}", b.points))
            .collect();
        line!(
            out,
            "refinement: {} more candidates on top of the {}: a finer lattice of {} ({} lattice points a body) and climbs from its best grasps; {}",
            f.candidates,
            e.budget,
            count(f.lattice.grasps, "grasp", "grasps"),
            sizes.join(", "),
            if f.improved {
                "its grasp is the answer"
            } else {
                "the first climbs' grasp stands"
            }
        );
    }
    if let (Some(b), Some(of)) = (e.bound_fraction, e.of_bound) {
        line!(
            out,
            "bound: no ICR set of this contact plan at this floor has a weakest region above {}; this one reaches {:.0}% of that bound",
            pct(b),
            100.0 * of
        );
    }
    if e.still_improving {
        line!(
            out,
            "the search was still improving when its {} candidates ran out: --candidates {} may find larger regions",
            e.budget,
            3 * e.budget
        );
    }
}

/// The sampling check of the guarantee, when it ran.
fn verification_lines(out: &mut String, a: &Analysis<'_>) {
    if let Some(v) = &a.verification {
        line!(
            out,
            "verify: {}, {} force-closure with quality >= q_min = {:.6}, {} (lowest sampled quality {:.6})",
            count(v.samples, "sampled grasp", "sampled grasps"),
            v.samples - v.violations - v.undecided,
            a.min_quality.unwrap_or(0.0),
            count(v.violations, "violation", "violations"),
            v.min_quality
        );
        if v.undecided > 0 {
            line!(
                out,
                "verify: {} undecided: FC by LP, but the certified quality bound is below q_min (no hull to measure Q)",
                count(v.undecided, "sample", "samples")
            );
        }
    }
}

/// The contact table with each region's size, then the weakest region and what would help.
fn region_lines(out: &mut String, a: &Analysis<'_>, r: &Report) {
    line!(
        out,
        "{:<8} {:<16} {:>6} {:>22} {:>8} {:>11} {:>8}",
        "contact",
        "body",
        "index",
        "point",
        "region",
        "arc length",
        "share"
    );
    let shares = a.region_fractions();
    for (k, (c, reg)) in r.grasp.contacts.iter().zip(&a.regions).enumerate() {
        line!(
            out,
            "c{:<7} {:<16} {:>6} {:>22} {:>8} {:>11.5} {:>7.2}%",
            k + 1,
            c.body,
            c.index,
            format!("({:.4}, {:.4})", c.point[0], c.point[1]),
            reg.indices.len(),
            region_arc_length(&a.boundary, reg),
            100.0 * shares[k]
        );
    }
    let Some(w) = a.weakest_region() else {
        return;
    };
    let reg = &a.regions[w];
    // Regions whose share prints the same are a tie: naming one alone would hide the others.
    let shown = |k: usize| format!("{:.2}", 100.0 * shares[k]);
    let tied: Vec<String> = (0..shares.len())
        .filter(|&k| k != w && shown(k) == shown(w))
        .map(|k| format!("c{}", k + 1))
        .collect();
    line!(
        out,
        "weakest region: c{} on {}, {}, arc length {:.5} ({:.2}% of its body's boundary){}",
        w + 1,
        r.grasp.contacts[w].body,
        count(reg.indices.len(), "point", "points"),
        region_arc_length(&a.boundary, reg),
        100.0 * shares[w],
        if tied.is_empty() {
            String::new()
        } else {
            format!("; tied with {} at the same share", tied.join(", "))
        }
    );
    let more = if a.region_search.is_none() {
        "--objective regions, "
    } else {
        "more --candidates, "
    };
    if reg.indices.len() == 1 {
        line!(
            out,
            "the region of c{} is the contact point alone: a finger must land exactly there. Larger regions: {more}a lower floor (--min-quality-ratio below 1 or --min-quality), or a finer --spacing",
            w + 1
        );
    } else if shares[w] < SMALL_SHARE {
        line!(
            out,
            "regions are small: the weakest, c{}, lets a finger land only {:.5} along the boundary (under {:.0}% of its body's boundary). Larger regions: {more}a lower floor (--min-quality-ratio below 1 or --min-quality)",
            w + 1,
            region_arc_length(&a.boundary, reg),
            100.0 * SMALL_SHARE
        );
    }
}

/// A weakest region below this share of its body's boundary is called small.
pub const SMALL_SHARE: f64 = 0.02;

/// `Q = …` with how it was measured; `dim` is the wrench space's dimension.
fn quality_text(h: &HullAnalysis, q: f64, dim: usize) -> String {
    let max = ClosureSettings::default().max_hull_dim();
    match h.method {
        // Above `max_hull_dim` only Algorithm 1 goes without a hull: the final grasp's whole
        // hull is built when Qhull finishes it within the facet budget (`docs/regions.md` §3).
        HullMethod::Qhull if dim > max => format!(
            "Q = {q:.6} (whole hull, {}: above dimension {max} it is built within a budget of {} facets)",
            count(h.facets.len(), "facet", "facets"),
            crate::basis::BasisSettings::default().whole_hull_facets()
        ),
        HullMethod::Qhull => format!(
            "Q = {q:.6} (hull, {})",
            count(h.facets.len(), "facet", "facets")
        ),
        _ => format!(
            "Q >= {q:.6} (no hull above dimension {max}: LP verdict and certified lower bound)"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closure::hull_analysis;
    use crate::closure::Wrenches;

    #[test]
    fn a_whole_hull_above_the_hull_dimension_says_how_it_was_built() {
        // A square around the origin: its hull has four facets.
        let w = [1.0, 0.0, -1.0, 0.0, 0.0, 1.0, 0.0, -1.0];
        let h = hull_analysis(Wrenches::new(&w, 2), &ClosureSettings::default());
        assert_eq!(h.method, HullMethod::Qhull);
        let max = ClosureSettings::default().max_hull_dim();
        let below = quality_text(&h, 0.5, max);
        assert_eq!(below, "Q = 0.500000 (hull, 4 facets)");
        let above = quality_text(&h, 0.5, max + 2);
        assert!(
            above.contains(&format!(
                "above dimension {max} it is built within a budget of"
            )),
            "{above}"
        );
    }
}
