//! The text summary `chaingrasp analyze` prints (and `str()` of a Python `Analysis` returns): one
//! line per stage, then the contact table with each region's size and share, the weakest region,
//! the sampling check and the stage times. The JSON report ([`crate::report`]) carries the same
//! values; this is its reading for a person.

use crate::analysis::{Analysis, AnalysisSettings, QualityFloor};
use crate::closure::{ClosureSettings, HullAnalysis, HullMethod};
use crate::regions::region_arc_length;
use crate::report::{Report, SearchEvidenceReport};
use std::fmt::Write;

/// `1 body`, `2 bodies`.
pub fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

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
    let model = a.posed.model();
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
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
        match settings.floor() {
            QualityFloor::Ratio(r) => format!("q_min = {r}·Q"),
            QualityFloor::Absolute(q) => format!("q_min = {q}"),
        },
        settings.search().method(),
        settings.objective(),
        settings.search().seed(),
        a.plan.total_contacts()
    );
    let width = a.boundary.finger_width();
    if width > 0.0 {
        let apart = crate::regions::closest_between_regions(&a.boundary, &a.regions)
            .map(|(d, _, _)| format!("; the regions stand at least {d:.4} apart"))
            .unwrap_or_default();
        line!(
            out,
            "fingers: {width:.4} wide{}: contacts and the points of different regions at least that far apart{apart}",
            if settings.finger_width().is_none() { " (the default, the characteristic length / 8; set it with --finger-width, 0 for no limit)" } else { "" }
        );
    }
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
    line!(
        out,
        "synthesis: force-closure after {} in {:.2} ms; {}; LP {} (margin {:.3e}, ray quality {})",
        count(a.search.iterations, "iteration", "iterations"),
        ms(a.timings.synthesis),
        quality_text(&a.search.hull, q),
        report.grasp.lp.verdict,
        a.lp.verdict.margin.unwrap_or(f64::NAN),
        a.lp.ray_quality.map_or("-".into(), |v| format!("{v:.6}"))
    );
    search_lines(&mut out, a);
    floor_line(&mut out, a);
    if let Some(e) = report.objective.as_ref().and_then(|o| o.search.as_ref()) {
        evidence_lines(&mut out, e);
    }
    if let Some(q) = a.below_floor() {
        line!(
            out,
            "regions: none: the grasp's Q = {q:.6} is below the floor q_min = {:.6}, so no region can carry the guarantee; try --objective regions or --objective quality",
            a.min_quality.unwrap_or(f64::NAN)
        );
        return out;
    }
    region_lines(&mut out, a, report);
    verification_lines(&mut out, a);
    let t = &a.timings;
    line!(
        out,
        "times: load {:.2} ms, synthesis {:.2} ms, icr {:.2} ms, lp {:.2} ms, verify {:.2} ms",
        ms(t.setup),
        ms(t.synthesis),
        ms(t.icr),
        ms(t.lp),
        ms(t.verify)
    );
    out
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
    match a.floor {
        QualityFloor::Ratio(r) => line!(
            out,
            "floor: q_min = {floor:.6} = {r}·Q of Algorithm 1's grasp (Q = {q1:.6}); set it with --min-quality-ratio or --min-quality"
        ),
        QualityFloor::Absolute(_) => line!(
            out,
            "floor: q_min = {floor:.6}, from --min-quality (Algorithm 1's grasp has Q = {q1:.6})"
        ),
    }
}

/// What the region search did, and how close to the optimum it got (`docs/regions.md` §4.5).
fn evidence_lines(out: &mut String, e: &SearchEvidenceReport) {
    let pct = |x: f64| format!("{:.2}%", 100.0 * x);
    line!(
        out,
        "objective regions: {} of {}{} ({} refused without a hull, {}, {} computed); weakest region {}, the best start grasp's {}",
        e.candidates,
        count(e.budget, "candidate grasp", "candidate grasps"),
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
            "lattice: {} on {} lattice points a body, {} below the floor, {} scored; {} {}",
            count(l.grasps, "grasp", "grasps"),
            sizes.join(", "),
            l.refuted,
            l.scored,
            if l.exhaustive {
                "lattice optimum"
            } else {
                "best lattice grasp (not proven optimal)"
            },
            l.optimum_weakest_fraction.map_or("none".into(), pct)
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
    line!(
        out,
        "weakest region: c{} on {}, {}, arc length {:.5} ({:.2}% of its body's boundary)",
        w + 1,
        r.grasp.contacts[w].body,
        count(reg.indices.len(), "point", "points"),
        region_arc_length(&a.boundary, reg),
        100.0 * shares[w]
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

/// `Q = …` with how it was measured.
fn quality_text(h: &HullAnalysis, q: f64) -> String {
    match h.method {
        HullMethod::Qhull => format!(
            "Q = {q:.6} (hull, {})",
            count(h.facets.len(), "facet", "facets")
        ),
        _ => format!(
            "Q >= {q:.6} (no hull above dimension {}: LP verdict and certified lower bound)",
            ClosureSettings::default().max_hull_dim()
        ),
    }
}
