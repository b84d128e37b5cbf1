//! The default objective and the paper's pipeline: `analyze MODEL` searches for regions, and
//! `--objective first --covered allow --finger-width 0` (the paper's pipeline as printed) gives the reports of
//! `tests/data/paper-pipeline/` (timings removed) on every shipped model.
use crate::bin::*;
use crate::common::{model_path, repo};
use serde_json::Value;

/// Whether every key of `want` is in `got` with the same value (arrays element by element); keys
/// `got` adds are compatible additions of the schema. The first difference, by path.
fn contains(got: &Value, want: &Value, path: &str) -> Result<(), String> {
    match (got, want) {
        (Value::Object(g), Value::Object(w)) => {
            for (k, wv) in w {
                let gv = g.get(k).ok_or_else(|| format!("{path}.{k} is missing"))?;
                contains(gv, wv, &format!("{path}.{k}"))?;
            }
            Ok(())
        }
        (Value::Array(g), Value::Array(w)) => {
            if g.len() != w.len() {
                return Err(format!("{path}: {} entries, golden {}", g.len(), w.len()));
            }
            for (i, (gv, wv)) in g.iter().zip(w).enumerate() {
                contains(gv, wv, &format!("{path}[{i}]"))?;
            }
            Ok(())
        }
        _ if got == want => Ok(()),
        _ => Err(format!("{path}: {got} against golden {want}")),
    }
}

fn report(args: &[&str]) -> Value {
    let o = run(args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    let mut v: Value = serde_json::from_slice(&o.stdout).expect("only JSON on stdout");
    v.as_object_mut().unwrap().remove("timings_ms");
    v
}

#[test]
fn objective_first_gives_the_paper_pipeline_s_reports_on_every_shipped_model() {
    let golden = repo().join("tests/data/paper-pipeline");
    let mut checked = 0;
    for entry in std::fs::read_dir(repo().join("models")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "urdf") {
            continue;
        }
        let name = path.file_stem().unwrap().to_str().unwrap().to_string();
        let Ok(text) = std::fs::read_to_string(golden.join(format!("{name}.json"))) else {
            continue;
        };
        // The golden files leave out the paths the model was read from (`model.source`,
        // `model.outline_file`): they depend on where the checkout is.
        let want: Value = serde_json::from_str(&text).unwrap();
        let got = report(&[
            "analyze",
            path.to_str().unwrap(),
            "--objective",
            "first",
            "--covered",
            "allow",
            "--finger-width",
            "0",
            "--quiet",
            "--json",
            "-",
        ]);
        if let Err(e) = contains(&got, &want, &name) {
            panic!("{e}");
        }
        assert_eq!(got["objective"]["name"], "first");
        assert!(got["objective"].get("search").is_none());
        checked += 1;
    }
    assert!(checked >= 10, "golden reports checked: {checked}");
}

#[test]
fn analyze_with_no_options_searches_for_regions_and_reports_its_evidence() {
    let m = model_path("pliers.urdf");
    let r = report(&["analyze", m.to_str().unwrap(), "--quiet", "--json", "-"]);
    assert_eq!(r["settings"]["objective"], "regions");
    let o = &r["objective"];
    assert_eq!(o["name"], "regions");
    assert_eq!(o["floor_source"], "ratio");
    assert_eq!(o["floor_ratio"], 1.0);
    // The default floor is the median Q of Algorithm 1's grasps from the fixed seeds (R = 1),
    // whatever --seed.
    assert_eq!(o["floor_base"], "starts_median");
    assert_eq!(o["floor"], o["floor_starts"]["median_quality"]);
    let seeds: Vec<u64> = (1..=10).collect();
    assert_eq!(o["floor_starts"]["seeds"], serde_json::json!(seeds));
    assert_eq!(o["floor"], r["settings"]["min_quality"]);
    let s = &o["search"];
    let n = s["candidates"].as_u64().unwrap();
    // The count, and what the refinement (up to 4-D, docs/regions.md §4.1) added to it.
    let refined = s["refinement"]["candidates"].as_u64().unwrap_or(0);
    assert_eq!(n, s["budget"].as_u64().unwrap() + refined);
    let refused = s["refused_without_hull"].as_u64().unwrap();
    let hulls = s["hulls"].as_u64().unwrap();
    assert!(refused + hulls <= n && hulls > 0, "{s}");
    let l = &s["lattice"];
    assert!(l["grasps"].as_u64().unwrap() > 100, "{l}");
    assert_eq!(l["tested"], l["grasps"]);
    // The pliers are 4-D: the refinement's lattice is finer than the first.
    let fine = &s["refinement"]["lattice"];
    assert!(
        fine["grasps"].as_u64().unwrap() > l["grasps"].as_u64().unwrap(),
        "{s}"
    );
    let weakest = s["weakest_fraction"].as_f64().unwrap();
    let bound = s["bound_fraction"].as_f64().unwrap();
    assert!(weakest > 0.05 && weakest <= bound, "{s}");
    let marked: Vec<f64> = r["icrs"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|g| g["weakest"] == true)
        .map(|g| g["boundary_fraction"].as_f64().unwrap())
        .collect();
    assert_eq!(marked, vec![weakest]);
    // The text says where the floor came from and how close to the bound the search got.
    let o = run(&["analyze", m.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("floor: q_min ="), "{text}");
    assert!(
        text.contains("median Q of Algorithm 1's grasps from seeds 1–10"),
        "{text}"
    );
    assert!(text.contains("bound: no ICR set"), "{text}");
}

#[test]
fn a_small_budget_says_more_candidates_may_help_or_stays_silent_when_it_cannot() {
    let m = model_path("paper-2link.urdf");
    let r = report(&[
        "analyze",
        m.to_str().unwrap(),
        "--candidates",
        "40",
        "--quiet",
        "--json",
        "-",
    ]);
    let s = &r["objective"]["search"];
    let o = run(&["analyze", m.to_str().unwrap(), "--candidates", "40"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        s["still_improving"] == true,
        text.contains("--candidates 120 may find larger regions"),
        "{text}"
    );
}
