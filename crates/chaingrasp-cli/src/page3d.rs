//! The self-contained page of a spatial picture (`--html` of `check` and `inspect` on a spatial
//! model, and of `analyze` once its spatial search lands): the posed object drawn with three.js
//! and turned with the mouse, its joint axes, the contacts with their push arrows, each contact's
//! patch as dots in its colour, and a legend with the verdict and the weakest patch. three.js is
//! vendored (`assets/three/`, rebuilt by `scripts/vendor-three.sh`) and carried inline, so the page
//! needs no network and no file beside it; its Content-Security-Policy forbids every request.

use chaingrasp::math::{Point3, Real, Vector3};
use chaingrasp::spatial::{body_colour, contact_colour, PicturePatch, SpatialPicture};
use serde_json::{json, Value};
use std::fmt::Write;

const TEMPLATE: &str = include_str!("../assets/page3d/page3d.html");
const PAGE_JS: &str = include_str!("../assets/page3d/page3d.js");
/// three.js 0.187.0: the names the page uses and `OrbitControls`, as one script setting `THREE`.
const THREE_JS: &str = include_str!("../assets/three/three.min.js");

/// The page of `picture`, titled `title` (the browser tab's and the heading's); the picture's own
/// title (the model, the verdict and `Q`) stands under the heading. Deterministic: the same
/// picture gives the same bytes.
pub(crate) fn spatial_page(picture: &SpatialPicture, title: &str) -> String {
    let data = picture_data(picture);
    fill(
        TEMPLATE,
        &[
            ("version", env!("CARGO_PKG_VERSION").to_string()),
            ("title", escape(title)),
            ("verdict", escape(&picture.title)),
            ("legend", legend(picture)),
            ("data", script_json(&data)),
            ("three_js", THREE_JS.to_string()),
            ("page_js", PAGE_JS.to_string()),
        ],
    )
}

/// `--html` of `check` and `inspect` on a model that loaded planar: refused in one line before
/// anything is computed or written (a planar model's page is `analyze --html`'s); `reason` says
/// why the model is planar.
pub(crate) fn refuse_planar(
    model: &std::path::Path,
    html: Option<&std::path::Path>,
    reason: &str,
) -> anyhow::Result<()> {
    match html {
        Some(_) => Err(anyhow::anyhow!(
            "{}: --html draws spatial models only, and this one is planar ({reason}); give --geometry spatial, or use analyze --html for the planar page",
            model.display()
        )),
        None => Ok(()),
    }
}

/// The model size the page scales its arrows and dots by: the diagonal of the box round every
/// finite corner and contact, as the SVG's.
fn model_size(p: &SpatialPicture) -> Real {
    let mut lo = Vector3::repeat(Real::INFINITY);
    let mut hi = -lo;
    let corners = p.bodies.iter().flat_map(|b| b.triangles.iter().flatten());
    for q in corners.chain(p.contacts.iter().map(|c| &c.point)) {
        if finite(q) {
            lo = lo.inf(&q.coords);
            hi = hi.sup(&q.coords);
        }
    }
    let s = (hi - lo).norm();
    if s > 0.0 && s.is_finite() {
        s
    } else {
        1.0
    }
}

fn finite(p: &Point3) -> bool {
    p.iter().all(|c| c.is_finite())
}

/// The picture as the page's script reads it. Coordinates are rounded to a hundred-thousandth
/// of the model's size (a tenth of a pixel on the largest screen), which keeps a dataset
/// object's page to a few hundred kilobytes of numbers and its bytes stable; items with a
/// non-finite coordinate are left out, never a panic.
fn picture_data(p: &SpatialPicture) -> Value {
    let size = model_size(p);
    let unit = 10f64.powi(5 - size.log10().floor() as i32);
    let r = |v: Real| {
        let x = (v * unit).round() / unit;
        if x == 0.0 {
            0.0
        } else {
            x
        }
    };
    let v3 = |v: &Vector3| json!([r(v.x), r(v.y), r(v.z)]);
    let p3 = |q: &Point3| v3(&q.coords);
    let bodies: Vec<Value> = p
        .bodies
        .iter()
        .enumerate()
        .map(|(b, body)| {
            let positions: Vec<Real> = body
                .triangles
                .iter()
                .filter(|t| t.iter().all(finite))
                .flat_map(|t| t.iter().flat_map(|q| [r(q.x), r(q.y), r(q.z)]))
                .collect();
            json!({"name": body.name, "tint": body_colour(b), "positions": positions})
        })
        .collect();
    let axes: Vec<Value> = p
        .axes
        .iter()
        .filter(|a| finite(&a.anchor) && a.axis.iter().all(|c| c.is_finite()))
        .map(|a| json!({"anchor": p3(&a.anchor), "axis": v3(&a.axis), "prismatic": a.prismatic}))
        .collect();
    let contacts: Vec<Value> = p
        .contacts
        .iter()
        .enumerate()
        .filter(|(_, c)| finite(&c.point) && c.normal.iter().all(|v| v.is_finite()))
        .map(|(k, c)| {
            let name = c
                .label
                .split_whitespace()
                .next()
                .map_or_else(|| format!("c{}", k + 1), std::string::ToString::to_string);
            json!({
                "point": p3(&c.point),
                "normal": v3(&c.normal),
                "name": name,
                "colour": contact_colour(k),
            })
        })
        .collect();
    let patches: Vec<Value> = p
        .patches
        .iter()
        .enumerate()
        .map(|(i, patch)| patch_data(patch, p.weakest == Some(i), &r))
        .collect();
    json!({
        "title": p.title,
        "size": r(size),
        "decimation_cell": p.decimation_cell,
        "bodies": bodies,
        "axes": axes,
        "contacts": contacts,
        "patches": patches,
    })
}

/// One patch as the page's script reads it: its dots, their normals, its share, whether it is
/// the weakest, and its aim (coordinates rounded by `r`, as [`picture_data`] rounds them).
fn patch_data(patch: &PicturePatch, weakest: bool, r: &dyn Fn(Real) -> Real) -> Value {
    let v3 = |v: &Vector3| json!([r(v.x), r(v.y), r(v.z)]);
    let (mut points, mut normals) = (vec![], vec![]);
    for (k, q) in patch.points.iter().enumerate() {
        if !finite(q) {
            continue;
        }
        let n = patch
            .normals
            .get(k)
            .filter(|n| n.iter().all(|c| c.is_finite()))
            .copied()
            .unwrap_or_else(Vector3::zeros);
        points.extend([r(q.x), r(q.y), r(q.z)]);
        normals.extend([n.x, n.y, n.z].map(|c| (c * 1e4).round() / 1e4));
    }
    // Where to aim, with the normal the page lifts it by, as the dots.
    let aim = patch
        .aim
        .and_then(|a| Some((patch.points.get(a)?, patch.normals.get(a)?)))
        .filter(|(q, n)| finite(q) && n.iter().all(|c| c.is_finite()))
        .map(|(q, n)| {
            json!({
                "point": v3(&q.coords),
                "normal": v3(n),
                "radius": r(patch.aim_radius),
            })
        });
    json!({
        "contact": patch.contact,
        "colour": contact_colour(patch.contact),
        "points": points,
        "normals": normals,
        "share": patch.share,
        "weakest": weakest,
        "aim": aim,
    })
}

/// The legend: the contacts (with their patches' shares), the weakest patch, the bodies and the
/// key, as HTML.
fn legend(p: &SpatialPicture) -> String {
    let mut out = String::new();
    if !p.contacts.is_empty() {
        out.push_str("<h2>Contacts</h2>\n<ul id=\"contacts\">\n");
        for (k, c) in p.contacts.iter().enumerate() {
            let shares: Vec<String> = p
                .patches
                .iter()
                .filter(|patch| patch.contact == k)
                .map(|patch| {
                    format!(
                        ", patch {} samples, {:.2} % of its body's area",
                        patch.points.len(),
                        100.0 * patch.share
                    )
                })
                .collect();
            let _ = writeln!(
                out,
                "<li data-contact=\"{k}\"><span class=\"swatch dot\" style=\"background:{}\"></span>{}{}</li>",
                contact_colour(k),
                escape(&c.label),
                escape(&shares.concat())
            );
        }
        out.push_str("</ul>\n");
    }
    if let Some(line) = p.weakest_line() {
        let _ = writeln!(
            out,
            "<p class=\"weakest\" id=\"weakest\">{}</p>",
            escape(&line)
        );
    }
    out.push_str("<h2>Bodies</h2>\n<ul id=\"bodies\">\n");
    for (b, body) in p.bodies.iter().enumerate() {
        let _ = writeln!(
            out,
            "<li><span class=\"swatch\" style=\"background:{}\"></span>{} ({} triangles drawn)</li>",
            body_colour(b),
            escape(&body.name),
            body.triangles.len()
        );
    }
    out.push_str("</ul>\n");
    let mut key = String::from(
        "Drag to turn, wheel to zoom, right-drag to pan; the buttons give the SVG's views. The URDF frame, z up. Dashed lines: the joint axes (a slider's with an arrow head).",
    );
    if !p.contacts.is_empty() {
        key.push_str(" Arrows: each finger's push along the inward normal, ending at the contact.");
    }
    if !p.patches.is_empty() {
        key.push_str(" Dots: each contact's patch, the surface samples where its finger may land while every choice of one per patch stays force closure.");
        if p.patches.iter().any(|q| q.aim.is_some()) {
            key.push_str(
                " Circles: where to aim each finger, the patch's sample farthest inside it, as wide as the slip it allows.",
            );
        }
    }
    if p.decimation_cell > 0.0 {
        let _ = write!(
            key,
            " Meshes simplified for drawing (corners merged within {:.4} model units).",
            p.decimation_cell
        );
    }
    let _ = writeln!(out, "<p class=\"key\">{}</p>", escape(&key));
    out
}

/// Text for HTML content and attribute values.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(ch),
        }
    }
    out
}

/// JSON that cannot end the `<script>` element it sits in (`<` is written `\u003c`).
fn script_json(value: &Value) -> String {
    serde_json::to_string(value)
        .expect("JSON values serialize")
        .replace('<', "\\u003c")
}

/// The template with each `{{name}}` replaced by its value, in one pass, so that a value holding
/// `{{` (the minified three.js may) is left as it is.
fn fill(template: &str, values: &[(&str, String)]) -> String {
    let mut out =
        String::with_capacity(template.len() + values.iter().map(|v| v.1.len()).sum::<usize>());
    let mut rest = template;
    while let Some(start) = rest.find("{{") {
        out.push_str(&rest[..start]);
        let after = &rest[start + 2..];
        match after.find("}}").and_then(|end| {
            let name = &after[..end];
            values
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, v)| (v, end))
        }) {
            Some((value, end)) => {
                out.push_str(value);
                rest = &after[end + 2..];
            }
            None => {
                out.push_str("{{");
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use chaingrasp::spatial::{PictureContact3, PictureMesh};

    fn picture() -> SpatialPicture {
        let (a, b, c) = (
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(0.1, 0.0, 0.0),
            Point3::new(0.0, 0.0, 0.1),
        );
        SpatialPicture {
            title: "plate: force closure, Q = 0.0100".into(),
            bodies: vec![PictureMesh {
                name: "plate <1>".into(),
                triangles: vec![[a, b, c], [a, Point3::new(Real::NAN, 0.0, 0.0), c]],
            }],
            contacts: vec![PictureContact3 {
                point: Point3::new(0.02, 0.0, 0.02),
                normal: Vector3::y(),
                label: "c1 plate:3".into(),
            }],
            ..Default::default()
        }
        .with_patches(
            vec![PicturePatch {
                contact: 0,
                points: vec![
                    Point3::new(0.02, 0.0, 0.02),
                    Point3::new(0.03, 0.0, 0.0123456789),
                ],
                normals: vec![Vector3::y(); 2],
                share: 0.0125,
                aim: Some(1),
                aim_radius: 0.01,
            }],
            Some(0),
        )
    }

    /// The page's JSON blob, read back.
    fn blob(page: &str) -> Value {
        let start = page
            .find("<script id=\"picture-data\" type=\"application/json\">")
            .unwrap();
        let rest = &page[start..];
        let body = &rest[rest.find('>').unwrap() + 1..rest.find("</script>").unwrap()];
        serde_json::from_str(body).expect("the blob is JSON")
    }

    #[test]
    fn the_page_carries_the_picture_as_one_json_blob_and_three_inline() {
        let p = picture();
        let page = spatial_page(&p, "chaingrasp: plate");
        assert_eq!(page, spatial_page(&p, "chaingrasp: plate"), "deterministic");
        let data = blob(&page);
        // The triangle with a NaN corner is left out; the other's nine numbers stay.
        assert_eq!(data["bodies"][0]["positions"].as_array().unwrap().len(), 9);
        assert_eq!(data["contacts"][0]["colour"], contact_colour(0));
        assert_eq!(data["contacts"][0]["name"], "c1");
        let patch = &data["patches"][0];
        assert_eq!(patch["weakest"], true);
        // Rounded to a hundred-thousandth of the model size (0.1414…: 1e-6).
        assert_eq!(patch["points"][5], 0.012346);
        assert_eq!(patch["aim"]["point"][0], 0.03);
        assert_eq!(patch["aim"]["normal"][1], 1.0);
        assert_eq!(patch["aim"]["radius"], 0.01);
        assert!(page.contains("weakest: contact 1, 1.25 % of its body&#39;s area"));
        assert!(page.contains("c1 plate:3, patch 2 samples, 1.25 % of its body&#39;s area"));
        assert!(page.contains("plate &lt;1&gt;") && !page.contains("plate <1>"));
        assert!(page.contains("var THREE=") && page.contains("OrbitControls"));
        assert!(!page.contains("{{"), "every slot is filled");
        // Nothing loaded from elsewhere: no element names a source.
        assert!(!page.contains(" src=") && !page.contains(" href="));
    }

    #[test]
    fn a_picture_of_nothing_still_gives_a_page() {
        let page = spatial_page(&SpatialPicture::default(), "empty");
        let data = blob(&page);
        assert_eq!(data["size"], 1.0);
        assert!(data["bodies"].as_array().unwrap().is_empty());
        assert!(!page.contains("weakest:"));
    }
}
