//! The text summary of a spatial check, from its report: what `chaingrasp check` prints on a
//! spatial model (the planar check's table, with 3-D points and the pyramid said).

use super::report::SpatialReport;
use crate::math::Real;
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
