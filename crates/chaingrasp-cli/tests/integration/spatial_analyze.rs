//! `chaingrasp analyze` on spatial models (docs/spatial.md §15): the pipeline through the geometry
//! seam gives the library's grasp and patches, byte-identical reports on identical runs (timings
//! apart), the text's rows, and a grasp `check` confirms from the report's contacts.
use crate::bin::*;
use crate::common;
use chaingrasp::analysis::{analyze_spatial, AnalysisSettings, Objective};
use chaingrasp::spatial::{load_spatial_urdf, SpatialSettings};
use serde_json::Value;

fn read_json(path: &std::path::Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn analyze_gives_the_librarys_grasp_and_patches_and_check_confirms_it() {
    let dir = tempfile::tempdir().unwrap();
    let m = common::repo().join("models/spatial/laptop.urdf");
    let mut reports = vec![];
    for k in 0..2 {
        let (json, svg, html) = (
            dir.path().join(format!("{k}.json")),
            dir.path().join(format!("{k}.svg")),
            dir.path().join(format!("{k}.html")),
        );
        let o = run(&[
            "analyze",
            m.to_str().unwrap(),
            "--geometry",
            "spatial",
            "--candidates",
            "40",
            "--verify",
            "50",
            "--json",
            json.to_str().unwrap(),
            "--svg",
            svg.to_str().unwrap(),
            "--html",
            html.to_str().unwrap(),
        ]);
        ok(&o);
        // The page and the picture draw the patches and name the weakest.
        let page = std::fs::read_to_string(&html).unwrap();
        assert!(page.contains("\"patches\""), "the page's data has patches");
        assert!(
            page.contains("weakest: contact"),
            "the page names the weakest patch"
        );
        let text = String::from_utf8_lossy(&o.stdout).to_string();
        assert!(text.contains("model laptop: spatial (asked for)"), "{text}");
        assert!(text.contains("weakest patch: c"), "{text}");
        assert!(
            text.contains("verification: 50 grasps sampled from the patches, 0 violations"),
            "{text}"
        );
        let svg = std::fs::read_to_string(&svg).unwrap();
        assert!(
            svg.starts_with("<svg") || svg.starts_with("<?xml"),
            "an SVG"
        );
        let mut r = read_json(&json);
        r.as_object_mut().unwrap().remove("timings_ms");
        reports.push(r);
    }
    assert_eq!(
        reports[0], reports[1],
        "two identical runs, two identical reports"
    );
    let r = &reports[0];
    assert_eq!(r["schema"], "chaingrasp/report-v2");
    assert_eq!(r["settings"]["candidates"], 40);

    // The library, at the same settings.
    let model = load_spatial_urdf(&m, &Default::default()).unwrap();
    let settings = AnalysisSettings::builder()
        .objective(Objective::Regions)
        .candidates(Some(40))
        .verify(50)
        .build()
        .unwrap();
    let a = analyze_spatial(&model, &SpatialSettings::default(), &settings).unwrap();
    let contacts: Vec<String> = r["grasp"]["contacts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| format!("{}:{}", c["body"].as_str().unwrap(), c["index"]))
        .collect();
    let ours: Vec<String> = a
        .outcome
        .search
        .grasp
        .iter()
        .map(|&i| {
            let (b, k) = a.prepared.local(i);
            format!("{}:{k}", model.bodies[b].name)
        })
        .collect();
    assert_eq!(contacts, ours);
    let shares: Vec<f64> = r["icrs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["area_fraction"].as_f64().unwrap())
        .collect();
    assert_eq!(shares, a.region_shares());

    check_confirms(&m, &contacts, r["grasp"]["quality"].as_f64().unwrap());
}

/// `check` on the reported contacts gives the reported verdict and `Q`.
fn check_confirms(m: &std::path::Path, contacts: &[String], q2: f64) {
    let dir = tempfile::tempdir().unwrap();
    let cj = dir.path().join("check.json");
    let mut args: Vec<String> = ["check", m.to_str().unwrap(), "--geometry", "spatial"]
        .map(String::from)
        .to_vec();
    for c in contacts {
        args.extend(["--contact".to_string(), c.clone()]);
    }
    args.extend(["--json".to_string(), cj.to_str().unwrap().to_string()]);
    let o = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
    ok(&o);
    let c = read_json(&cj);
    assert_eq!(c["grasp"]["force_closure"], true);
    let q1 = c["grasp"]["quality"].as_f64().unwrap();
    assert!((q1 - q2).abs() <= 1e-9 * q2, "{q1} vs {q2}");
}

/// `--verify-surface N`: grasps of surface points on the certified samples' pieces, reported in
/// the JSON beside each patch's certified samples and in the text, 0 violations; on a planar
/// model it is refused in one line naming the file, exit 2, with no output file written.
#[test]
fn verify_surface_checks_the_certified_pieces_and_is_refused_on_planar_models() {
    let dir = tempfile::tempdir().unwrap();
    let m = common::repo().join("models/spatial/laptop.urdf");
    let json = dir.path().join("r.json");
    let o = run(&[
        "analyze",
        m.to_str().unwrap(),
        "--geometry",
        "spatial",
        "--objective",
        "first",
        "--min-quality-ratio",
        "0.5",
        "--verify-surface",
        "60",
        "--json",
        json.to_str().unwrap(),
    ]);
    ok(&o);
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        text.contains("surface verification: 60 grasps of surface points on the certified samples' pieces, 0 violations"),
        "{text}"
    );
    let r = read_json(&json);
    let v = &r["surface_verification"];
    assert_eq!(v["samples"], 60);
    assert_eq!(v["violations"], 0);
    assert_eq!(v["method"], "hull");
    let mut certified = 0;
    for p in r["icrs"].as_array().unwrap() {
        let (c, m) = (
            p["certified"].as_array().unwrap(),
            p["margins"].as_array().unwrap(),
        );
        assert_eq!(c.len(), m.len());
        let indices: Vec<&Value> = p["indices"].as_array().unwrap().iter().collect();
        assert!(
            c.iter().all(|i| indices.contains(&i)),
            "certified samples are patch samples"
        );
        assert!(m.iter().all(|x| x.as_f64().unwrap() > 0.0));
        let share = p["certified_area_fraction"].as_f64().unwrap();
        assert!(share >= 0.0 && share <= p["area_fraction"].as_f64().unwrap());
        certified += c.len();
    }
    assert!(certified > 0, "some sample is certified: {r}");
    // The line names the patch with the smallest certified share, whichever is weakest.
    let (k, smallest) = r["icrs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let c = p["contact"].as_u64().unwrap();
            (c, p["certified_area_fraction"].as_f64().unwrap())
        })
        .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
    let expected = format!(
        "certified between samples: the smallest certified share is c{}'s, {:.2}%",
        k + 1,
        100.0 * smallest
    );
    assert!(text.contains(&expected), "{expected}\n{text}");

    let planar = common::repo().join("models/nutcracker.urdf");
    let out = dir.path().join("planar.json");
    let o = run(&[
        "analyze",
        planar.to_str().unwrap(),
        "--verify-surface",
        "10",
        "--json",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    assert!(
        e.contains("nutcracker.urdf") && e.contains("--verify-surface"),
        "{e}"
    );
    assert!(!out.exists(), "no report written");
}

/// A pyramid of 24 edges gives the box lid's grasps 96 rows, above the 64 the analysis builds
/// hulls of (`spatial::MAX_HULL_ROWS`): the command answers by the LP, and its method table says
/// why there is no hull. Before the limit it ran for minutes in Qhull's merging.
#[test]
fn analyze_with_many_cone_edges_answers_without_the_hull_and_says_why() {
    let m = common::repo().join("models/spatial/box-lid.urdf");
    let o = run(&[
        "analyze",
        m.to_str().unwrap(),
        "--geometry",
        "spatial",
        "--cone-edges",
        "24",
        "--objective",
        "first",
        "--verify",
        "50",
    ]);
    ok(&o);
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        text.contains(
            "no hull (the grasp's 96 rows, 24 a contact, are above the analysis's limit of 64)"
        ),
        "{text}"
    );
    assert!(text.contains("(lp-bound); hull and LP agree"), "{text}");
    assert!(
        text.contains("verification: 50 grasps sampled from the patches, 0 violations"),
        "{text}"
    );
}
