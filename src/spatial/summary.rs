//! The text summary of a spatial check, from its report: what `chaingrasp check` prints on a
//! spatial model (the planar check's table, with 3-D points and the pyramid said).

use super::report::SpatialReport;
use crate::math::Real;
use crate::report::SearchEvidenceReport;
use std::fmt::Write;

/// `(x, y, z)` with `digits` decimals.
fn triple(v: &[Real; 3], digits: usize) -> String {
    format!("({:.d$}, {:.d$}, {:.d$})", v[0], v[1], v[2], d = digits)
}

/// The summary of a check report, one line a row: the model and why it is spatial, the wrench
/// space and contact model, each contact, then the hull and LP rows as the planar check prints
/// them. Empty lines never appear; the text ends with a newline.
pub fn check_summary(r: &SpatialReport) -> String {
    let mut out = String::new();
    let mut line = |s: String| {
        out.push_str(&s);
        out.push('\n');
    };
    let m = &r.model;
    let s = &r.settings;
    let w = &r.wrench_space;
    line(format!("model {}: spatial ({})", m.name, m.geometry_reason));
    let joints = w.components[6..].join(", ");
    line(format!(
        "wrench space dimension {} (force, torque{}{}), torque scale {:.6}, mu {}",
        w.dimension,
        if joints.is_empty() { "" } else { ", " },
        joints,
        w.torque_scale,
        s.mu
    ));
    line(format!(
        "contacts: point contacts, the friction cone linearized by an inscribed pyramid of {} edges (force closure with it implies force closure with the cone; Q is a lower bound on the cone's)",
        s.cone_edges
    ));
    line(format!(
        "torques about O = {}, the root body's area centroid, divided by the torque scale",
        triple(&m.reference_point, 4)
    ));
    if let Some(g) = &r.grasp {
        grasp_lines(g, &mut line);
    }
    out
}

/// The summary of an analysis report (what `chaingrasp analyze` prints on a spatial model), one
/// line a row: the model, the settings and fingers, Algorithm 1, the floor, the objective's
/// evidence, the grasp's method table, the patches with their shares and geodesic radii, the
/// weakest, the sampling check and the stage times. The text ends with a newline.
pub fn analysis_summary(r: &SpatialReport) -> String {
    let mut out = String::new();
    let mut line = |s: String| {
        out.push_str(&s);
        out.push('\n');
    };
    let m = &r.model;
    let s = &r.settings;
    let w = &r.wrench_space;
    let samples: usize = m.bodies.iter().map(|b| b.samples).sum();
    line(format!(
        "model {}: spatial ({}), {}, {}, wrench space dimension {}, {samples} surface samples (spacing {:.4})",
        m.name,
        m.geometry_reason,
        crate::labels::count(m.bodies.len(), "body", "bodies"),
        crate::labels::count(w.dof, "moving joint", "moving joints"),
        w.dimension,
        s.spacing
    ));
    settings_lines(r, &mut line);
    line(format!(
        "torques about O = {}, the root body's area centroid, divided by the torque scale",
        triple(&m.reference_point, 4)
    ));
    let (Some(g), Some(o)) = (&r.grasp, &r.objective) else {
        return out;
    };
    let t = r.timings_ms.as_ref();
    let ms = |k: &str| {
        t.and_then(|t| t.get(k))
            .map_or(String::new(), |v| format!(" in {v:.0} ms"))
    };
    line(match o.algorithm1_quality {
        Some(q) => format!(
            "synthesis (Algorithm 1): force-closure after {} iterations{}; Q = {q:.6}",
            g.iterations.unwrap_or(0),
            ms("synthesis")
        ),
        None => format!(
            "synthesis (Algorithm 1): no force-closure grasp in {} iterations{}",
            g.iterations.unwrap_or(0),
            ms("synthesis")
        ),
    });
    if let Some(f) = o.floor {
        let base = match o.floor_base {
            Some("starts_median") => "the median Q of Algorithm 1's grasps from seeds 1–10",
            Some(_) => "Q of Algorithm 1's grasp",
            None => "given with --min-quality",
        };
        line(format!(
            "floor: q_min = {f:.6} ({}{base}); every grasp of one sample a patch keeps Q >= q_min",
            o.floor_ratio.map_or(String::new(), |r| format!("{r}·"))
        ));
    }
    if let Some(e) = &o.search {
        search_lines(e, &ms("objective"), &mut line);
    }
    if !g.force_closure && o.algorithm1_quality.is_none() {
        line("no force-closure grasp found: try more --max-iterations, another --seed, more --contacts or a larger --mu".into());
        return out;
    }
    grasp_lines(g, &mut line);
    between_samples_lines(r, &mut line);
    if let Some(v) = &r.verification {
        line(format!(
            "verification: {} grasps sampled from the patches, {} violations, lowest Q {:.6}{}",
            v.samples,
            v.violations,
            v.min_sampled_quality,
            if v.undecided > 0 {
                format!(", {} undecided", v.undecided)
            } else {
                String::new()
            }
        ));
    }
    if let Some(t) = t {
        let get = |k: &str| t.get(k).copied().unwrap_or(0.0);
        line(format!(
            "times: setup {:.1} ms, Algorithm 1 {:.1} ms, objective {:.1} ms, patches {:.1} ms, lp {:.1} ms, verify {:.1} ms",
            get("load"), get("synthesis"), get("objective"), get("icr"), get("lp"), get("verify")
        ));
    }
    out
}

/// The contacts and the method table of a check's grasp.
fn grasp_lines(g: &super::report::SpatialGraspReport, line: &mut impl FnMut(String)) {
    for c in &g.contacts {
        let path = if c.path.is_empty() {
            "the root".to_string()
        } else {
            format!("joints {}", c.path.join(", "))
        };
        line(format!(
            "contact {}:{} at {} normal {}, area {:.3e}, moved by {path}",
            c.body,
            c.index,
            triple(&c.point, 5),
            triple(&c.normal, 4),
            c.area
        ));
    }
    let fmt = |v: Option<Real>| v.map_or("-".to_string(), |x| format!("{x:.6}"));
    line(format!(
        "{:<6} {:<10} {:>12}  detail",
        "method", "verdict", "value"
    ));
    let hull_detail = if g.hull.method == "lp-bound" {
        format!(
            "no hull ({}): the verdict LP decides, the value is a certified lower bound on Q; rank {}",
            g.hull_over_budget
                .as_deref()
                .or(g.hull_not_tried.as_deref())
                .unwrap_or("the dimension is above the hull's limit"),
            g.hull.rank
        )
    } else {
        format!(
            "distance to closest facet (Q when FC); {}; rank {}, {} facets",
            g.hull.detail, g.hull.rank, g.hull.facets
        )
    };
    line(format!(
        "{:<6} {:<10} {:>12}  {hull_detail}",
        if g.hull.method == "lp-bound" {
            "bound"
        } else {
            "hull"
        },
        g.hull.verdict,
        fmt(g.hull.quality)
    ));
    line(format!(
        "{:<6} {:<10} {:>12}  LP margin t* ({})",
        "lp",
        g.lp.verdict,
        fmt(g.lp.margin),
        g.lp.status
    ));
    if let Some(q) = g.lp.ray_quality {
        line(format!(
            "{:<6} {:<10} {:>12}  LP ray quality along the closest facet's normal",
            "lp",
            "",
            format!("{q:.6}")
        ));
    }
    if let Some(d) = g.lp.distance {
        line(format!(
            "{:<6} {:<10} {:>12}  QP distance of the wrench hull from the origin",
            "qp",
            "",
            format!("{d:.6}")
        ));
    }
    let mut verdict = String::new();
    let _ = write!(
        verdict,
        "{}: {}",
        if g.force_closure {
            "force closure"
        } else {
            "not force closure"
        },
        match g.quality {
            Some(q) if g.hull.method == "lp-bound" => format!("Q >= {q:.6} (lp-bound)"),
            Some(q) => format!("Q = {q:.6} (qhull)"),
            None => format!("by {}", g.hull.method),
        }
    );
    line(format!(
        "{verdict}; hull and LP {}",
        if g.lp.agrees_with_hull {
            "agree"
        } else {
            "DISAGREE"
        }
    ));
}

/// The region search's evidence: its counts, the weakest patch found and the best start's, and
/// what stands for the planar search's bound; `took` is the stage's time (" in N ms" or "").
fn search_lines(e: &SearchEvidenceReport, took: &str, line: &mut impl FnMut(String)) {
    line(format!(
        "objective regions: {} of {} candidate grasps ({} refused without a hull, {} hulls, {} patch sets computed{}){}; weakest patch {:.2}%, the best start grasp's {:.2}%",
        e.candidates,
        e.budget,
        e.refused_without_hull,
        e.hulls,
        e.scored,
        if e.too_close > 0 { format!(", {} too close", e.too_close) } else { String::new() },
        took,
        100.0 * e.weakest_fraction,
        100.0 * e.start_weakest_fraction
    ));
    if e.stopped_by_time {
        line("objective: the time budget stopped the search before its candidate count".into());
    }
    if e.bound_fraction.is_none() {
        // Said, not left out: the planar text gives a bound over every grasp here.
        line("bound: none over every grasp of the plan (the planar lattice's box bound needs an outline's order, docs/spatial.md §14); \"radius at most\" and \"share at most\" bound this grasp's patches".into());
    }
}

/// The patch table, the certified share of the weakest patch and `--verify-surface`'s line
/// (docs/spatial.md §14).
fn between_samples_lines(r: &SpatialReport, line: &mut impl FnMut(String)) {
    if let Some(patches) = &r.icrs {
        patch_lines(patches, line);
    }
    if let Some(patches) = r.icrs.as_ref().filter(|p| !p.is_empty()) {
        // The smallest certified share, which need not be the weakest patch's: a patch's
        // certified core depends on its margins, not on its share.
        let (k, smallest) = patches
            .iter()
            .map(|p| (p.contact, p.certified_area_fraction))
            .fold((0, Real::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        line(format!(
            "certified between samples: the smallest certified share is c{}'s, {:.2}% (samples that keep Q >= q_min with their margin, so that any point of the surface they stand for does)",
            k + 1,
            100.0 * smallest
        ));
    }
    if let Some(v) = &r.surface_verification {
        let names: Vec<String> = v
            .empty_patches
            .iter()
            .map(|k| format!("c{}", k + 1))
            .collect();
        line(format!(
            "surface verification: {} grasps of surface points on the certified samples' pieces, {} violations, lowest Q {:.6}, by {}{}{}",
            v.samples,
            v.violations,
            v.min_sampled_quality.unwrap_or(Real::NAN),
            v.method,
            if v.undecided > 0 {
                format!(", {} undecided", v.undecided)
            } else {
                String::new()
            },
            if names.is_empty() {
                String::new()
            } else {
                format!(
                    "; no certified sample on {}, whose fingers land on the samples themselves",
                    names.join(", ")
                )
            }
        ));
    }
}

/// A patch's radius bound as the table prints it: the distance in spacings and why, or `-`
/// when nothing within the distance looked at bounds it.
fn limit_text(l: Option<&super::report::RadiusLimitReport>) -> String {
    let Some(l) = l else {
        return format!(
            "- (nothing within {} h)",
            super::report::RADIUS_LIMIT_SPACINGS
        );
    };
    let why = match (l.reason, l.other_contact, l.quality) {
        ("finger", Some(o), _) => format!("within a finger of c{}", o + 1),
        ("quality", _, Some(q)) => format!("moved there alone: Q = {q:.6}"),
        ("quality", _, None) => "moved there alone: not force-closure".to_string(),
        (reason, _, _) => reason.to_string(),
    };
    format!("{:.1} h: sample {} {}", l.distance_spacings, l.index, why)
}

/// The patch table and the weakest patch's line.
fn patch_lines(patches: &[super::report::SpatialPatchReport], line: &mut impl FnMut(String)) {
    if patches.is_empty() {
        line("patches: none (the grasp's Q is below the floor)".into());
    } else {
        line(format!(
            "{:<8} {:<16} {:>7} {:>8} {:>11} {:>8} {:>10} {:>13} {:>14} {:>16}  {}",
            "contact",
            "body",
            "index",
            "samples",
            "area",
            "share",
            "certified",
            "share at most",
            "radius (h)",
            "aim: index (h)",
            "radius at most"
        ));
        for (k, p) in patches.iter().enumerate() {
            line(format!(
                "{:<8} {:<16} {:>7} {:>8} {:>11.3e} {:>7.2}% {:>9.2}% {:>13} {:>8.4} ({:.1}) {:>16}  {}",
                format!("c{}", k + 1),
                p.body,
                p.indices[0],
                p.indices.len(),
                p.area,
                100.0 * p.area_fraction,
                100.0 * p.certified_area_fraction,
                p.share_limit
                    .as_ref()
                    .map_or("-".into(), |l| format!("{:.2}%", 100.0 * l.area_fraction)),
                p.geodesic_radius,
                p.geodesic_radius_spacings,
                format!("{} ({:.1})", p.aim.index, p.aim.radius_spacings),
                limit_text(p.radius_limit.as_ref())
            ));
        }
        if let Some((k, p)) = patches.iter().enumerate().find(|(_, p)| p.weakest) {
            line(format!(
                "weakest patch: c{} on {}, {}, area {:.3e} ({:.2}% of its body's surface), a finger may slip {:.4} over the surface from its contact, {:.4} ({:.1} h) aimed at sample {} ({:.4}, {:.4}, {:.4})",
                k + 1,
                p.body,
                crate::labels::count(p.indices.len(), "sample", "samples"),
                p.area,
                100.0 * p.area_fraction,
                p.geodesic_radius,
                p.aim.radius,
                p.aim.radius_spacings,
                p.aim.index,
                p.aim.point[0],
                p.aim.point[1],
                p.aim.point[2],
            ));
            if let Some(l) = &p.share_limit {
                line(format!(
                    "share at most: no sound patch of this grasp around c{} may cover more than {:.2}% of {}: beyond its {} every sample is covered, within a finger of another contact, or breaks Q >= q_min with c{} moved there alone ({} tested)",
                    k + 1,
                    100.0 * l.area_fraction,
                    p.body,
                    crate::labels::count(l.samples, "sample", "samples"),
                    k + 1,
                    crate::labels::count(l.tests, "grasp", "grasps"),
                ));
            }
        }
    }
}

/// The covered samples, the settings and the fingers of an analysis report.
fn settings_lines(r: &SpatialReport, line: &mut impl FnMut(String)) {
    let (m, s) = (&r.model, &r.settings);
    let covered: Vec<String> = m
        .bodies
        .iter()
        .filter(|b| b.covered_samples > 0)
        .map(|b| format!("{} {}", b.name, b.covered_samples))
        .collect();
    if let Some(search) = &s.search {
        if !covered.is_empty() {
            line(format!(
                "covered: samples inside another body or whose approach meets one within {:.4} ({}): {}",
                s.clearance,
                covered.join(", "),
                if search.covered == "allow" {
                    "kept as any other sample (--covered allow)"
                } else {
                    "no finger reaches them, so they are neither contacts nor patch samples"
                }
            ));
        }
        let total: usize = s.contacts.as_ref().map_or(0, |c| c.values().sum());
        line(format!(
            "settings: mu {}, pyramid of {} edges (inscribed: closure with it implies closure with the cone), torque scale {:.6}, rule {}, objective {}, search {}, seed {}, contacts {total}",
            s.mu, s.cone_edges, s.torque_scale, search.rule, search.objective, search.search, search.seed
        ));
        line(format!(
            "fingers: {:.4} wide (0: points): contacts and the samples of different patches at least that far apart{}",
            search.finger_width,
            r.icr_separation
                .map_or(String::new(), |d| format!("; the patches stand at least {d:.4} apart"))
        ));
    }
}
