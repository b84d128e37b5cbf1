//! The text summary `chaingrasp analyze` prints (and `str()` of a Python `Analysis` returns): one
//! line per stage, then the contact table with each region's size and share, the weakest region,
//! the sampling check and the stage times. The JSON report ([`crate::report`]) carries the same
//! values; this is its reading for a person.

use crate::analysis::{Analysis, AnalysisSettings, QualityFloor};
use crate::closure::{ClosureSettings, HullAnalysis, HullMethod};
use crate::regions::region_arc_length;
use crate::report::Report;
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
    if let Some(rs) = &a.region_search {
        line!(
            out,
            "objective regions: {} ({} kept{}); weakest region {:.2}% of its body's boundary, the best start grasp's {:.2}%",
            count(rs.candidates, "candidate grasp", "candidate grasps"),
            count(rs.accepted, "move", "moves"),
            if rs.stopped_by_time { ", stopped by --budget-ms" } else { "" },
            100.0 * a.region_fractions().iter().copied().fold(f64::INFINITY, f64::min),
            100.0 * rs.start_weakest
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
    if reg.indices.len() == 1 {
        line!(
            out,
            "the region of c{} is the contact point alone: a finger must land exactly there. Larger regions: --objective regions, a lower floor (--min-quality-ratio below 1 or --min-quality), or a finer --spacing",
            w + 1
        );
    }
}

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
