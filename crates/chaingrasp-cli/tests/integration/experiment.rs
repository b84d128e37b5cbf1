//! Experiments: the run grid, YAML errors with line and column, sharding and merging, resuming,
//! failing runs, and crosscheck on every shipped model.
use crate::bin::*;
use crate::common;
use chaingrasp::Experiment;
use std::path::{Path, PathBuf};
use std::process::Command;

fn repo(p: &str) -> PathBuf {
    common::repo().join(p)
}

/// The rows without the timing columns, sorted by run.
fn rows(dir: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(dir.join("results.jsonl")).unwrap();
    let mut v: Vec<serde_json::Value> = text
        .lines()
        .map(|l| {
            let mut r: serde_json::Value = serde_json::from_str(l).unwrap();
            let o = r.as_object_mut().unwrap();
            o.remove("synthesis_ms");
            o.remove("icr_ms");
            r
        })
        .collect();
    v.sort_by_key(|r| r["run"].as_u64().unwrap());
    v
}

/// Runs the experiment file `exp` into `out`, expects it to succeed and returns its rows.
fn experiment_rows(exp: &Path, out: &Path) -> Vec<serde_json::Value> {
    let o = run(&[
        "experiment",
        exp.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    rows(out)
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

const SMALL: &str = r#"
name: small
models:
  - path: MODELS/paper-2link.urdf
    joints:
      j1: [0.0, 10deg]
  - path: MODELS/stapler.urdf
mu: [0.4, 0.6]
seeds: [1, 2]
rule: [primitive, paper]
verify: 50
"#;

fn small(dir: &Path) -> PathBuf {
    let models = repo("models");
    write(
        dir,
        "small.yaml",
        &SMALL.replace("MODELS", models.to_str().unwrap()),
    )
}

#[test]
fn the_grid_is_the_cartesian_product() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo("models/paper-2link.urdf")).unwrap();
    let joint = text
        .split("type=\"revolute\"")
        .next()
        .unwrap()
        .rsplit("name=\"")
        .next()
        .unwrap()
        .split('"')
        .next()
        .unwrap()
        .to_string();
    let exp = Experiment::load(&write(
        dir.path(),
        "e.yaml",
        &SMALL
            .replace("MODELS", repo("models").to_str().unwrap())
            .replace("j1", &joint),
    ))
    .unwrap();
    // (2 joint values for the first model + 1 for the second) x 2 mu x 2 seeds x 2 rules.
    assert_eq!(exp.runs.len(), 3 * 2 * 2 * 2);
    assert!(exp.runs.iter().enumerate().all(|(k, r)| r.run == k));
    assert!(
        (exp.runs[4].joints[&joint] - 10f64.to_radians()).abs() < 1e-12
            || exp
                .runs
                .iter()
                .any(
                    |r| (r.joints.get(&joint).copied().unwrap_or(0.0) - 10f64.to_radians()).abs()
                        < 1e-12
                )
    );
}

#[test]
fn yaml_errors_name_the_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let model = repo("models/stapler.urdf");
    let m = model.to_str().unwrap();
    let cases = [
        (format!("name: x\nmodels:\n  - path: {m}\nmuu: 0.5\n"), "muu"),
        (format!("name: x\nmodels:\n  - path: {m}\nmu: fast\n"), "mu"),
        (format!("name: x\nmodels:\n  - path: {m}\nmu: []\n"), "empty"),
        ("name: x\nmodels:\n  - path: nowhere.urdf\n".to_string(), "nowhere.urdf"),
        ("name: x\nmodels: []\n".to_string(), "empty"),
        (format!("name: x\nmodels:\n  - path: {m}\nrule: widest\n"), "widest"),
        (format!("name: x\nmodels:\n  - path: {m}\n    joints:\n      hinge: {{from: 0, to: 1, steps: 0}}\n"), "steps"),
        (format!("name: x\nmodels:\n  - path: {m}\nmin_quality_ratio: 2\n"), "min_quality_ratio"),
        (format!("name: x\nmodels:\n  - path: {m}\nseeds: {{count: 0}}\n"), "count"),
        ("name: [\n".to_string(), "e.yaml"),
    ];
    for (text, needle) in cases {
        let p = write(dir.path(), "e.yaml", &text);
        let e = Experiment::load(&p).unwrap_err().to_string();
        assert!(e.contains("e.yaml"), "{e}");
        assert!(e.contains(needle), "expected '{needle}' in {e}");
        assert!(
            e.contains("line")
                || e.split(':')
                    .nth(1)
                    .is_some_and(|l| l.trim().parse::<u32>().is_ok()),
            "no position in {e}"
        );
        // And the binary: exit 2, one line.
        let o = run(&[
            "experiment",
            p.to_str().unwrap(),
            "--out",
            dir.path().join("out").to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{e}");
        assert_eq!(
            String::from_utf8_lossy(&o.stderr)
                .trim_end()
                .lines()
                .count(),
            1
        );
    }
}

#[test]
fn three_shards_merged_equal_the_unsharded_run() {
    let dir = tempfile::tempdir().unwrap();
    let exp = small(dir.path());
    let e = exp.to_str().unwrap();
    let full = dir.path().join("full");
    let o = run(&[
        "experiment",
        e,
        "--out",
        full.to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let mut shards = vec![];
    for k in 1..=3 {
        let d = dir.path().join(format!("shard{k}"));
        let o = run(&[
            "experiment",
            e,
            "--out",
            d.to_str().unwrap(),
            "--shard",
            &format!("{k}/3"),
            "--jobs",
            "1",
        ]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        shards.push(d);
    }
    let merged = dir.path().join("merged");
    let mut args = vec!["merge".to_string()];
    args.extend(shards.iter().map(|d| d.to_str().unwrap().to_string()));
    args.extend(["--out".into(), merged.to_str().unwrap().into()]);
    let o = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(rows(&merged), rows(&full));
    assert_eq!(rows(&full).len(), 24);
    // Folders of another experiment are refused.
    let other = dir.path().join("other");
    let o2 = write(
        dir.path(),
        "other.yaml",
        &std::fs::read_to_string(&exp)
            .unwrap()
            .replace("name: small", "name: other"),
    );
    assert_eq!(
        run(&[
            "experiment",
            o2.to_str().unwrap(),
            "--out",
            other.to_str().unwrap(),
            "--shard",
            "1/3"
        ])
        .status
        .code(),
        Some(0)
    );
    let o = run(&[
        "merge",
        shards[0].to_str().unwrap(),
        other.to_str().unwrap(),
        "--out",
        dir.path().join("bad").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is not the experiment"));
}

#[test]
fn an_interrupted_run_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let exp = small(dir.path());
    let e = exp.to_str().unwrap();
    let full = dir.path().join("full");
    assert_eq!(
        run(&["experiment", e, "--out", full.to_str().unwrap()])
            .status
            .code(),
        Some(0)
    );
    // Keep the first 7 rows and a torn eighth, as a killed process would leave them.
    let part = dir.path().join("part");
    std::fs::create_dir_all(&part).unwrap();
    std::fs::copy(full.join("experiment.json"), part.join("experiment.json")).unwrap();
    let text = std::fs::read_to_string(full.join("results.jsonl")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let torn = format!("{}\n{}", lines[..7].join("\n"), &lines[7][..20]);
    std::fs::write(part.join("results.jsonl"), torn).unwrap();
    // Without --resume the folder is not overwritten.
    assert_eq!(
        run(&["experiment", e, "--out", part.to_str().unwrap()])
            .status
            .code(),
        Some(2)
    );
    let o = run(&["experiment", e, "--out", part.to_str().unwrap(), "--resume"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(rows(&part), rows(&full));
    let csv = std::fs::read_to_string(part.join("results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 25, "header and 24 rows");
}

#[test]
fn a_failing_model_becomes_error_rows_and_the_rest_go_on() {
    let dir = tempfile::tempdir().unwrap();
    let bad = write(
        dir.path(),
        "bad.urdf",
        "<robot name='bad'><link name='a'/></robot>",
    );
    let text = format!(
        "name: mixed\nmodels:\n  - path: {}\n  - path: {}\nseeds: [1, 2]\n",
        bad.display(),
        repo("models/nutcracker.urdf").display()
    );
    let exp = write(dir.path(), "mixed.yaml", &text);
    let out = dir.path().join("out");
    let r = experiment_rows(&exp, &out);
    assert_eq!(r.len(), 4);
    assert_eq!(r[0]["status"], "error");
    assert!(r[0]["error"].as_str().unwrap().contains("bad.urdf"));
    assert_eq!(r[2]["status"], "fc");
}

#[test]
fn the_shipped_experiments_parse() {
    for name in [
        "scissors-sweep.yaml",
        "rules-and-ratios.yaml",
        "spatial-sweep.yaml",
    ] {
        let e = Experiment::load(&repo("models/experiments").join(name)).unwrap();
        assert!(!e.runs.is_empty());
    }
}

/// A spatial model in an experiment runs the pipeline `analyze` runs on it: each row holds what
/// the spatial report of the same settings says (grasp, `Q`, floor, the weakest patch's share of
/// its body's area, `--verify`), and the saved report is that report (report-v2).
#[test]
fn a_spatial_experiment_gives_the_rows_of_analyze() {
    let dir = tempfile::tempdir().unwrap();
    let laptop = repo("models/spatial/laptop.urdf");
    let exp = write(
        dir.path(),
        "spatial.yaml",
        &format!(
            "name: spatial\nmodels:\n  - path: {}\n    joints:\n      hinge: [0, 0.5]\n\
             mu: 0.6\nseeds: [2]\ngeometry: spatial\nobjective: first\nverify: 60\n\
             save: {{json: true}}\n",
            laptop.display()
        ),
    );
    let out = dir.path().join("out");
    let rows = experiment_rows(&exp, &out);
    assert_eq!(rows.len(), 2);
    for (row, hinge) in rows.iter().zip(["0", "0.5"]) {
        assert_eq!(row["status"], "fc", "{row}");
        assert_eq!(row["verify_samples"], 60);
        assert_eq!(row["verify_violations"], 0);
        assert_eq!(row["agree"], true);
        let json = dir.path().join(format!("analyze-{hinge}.json"));
        let a = run(&[
            "analyze",
            laptop.to_str().unwrap(),
            "--geometry",
            "spatial",
            "--joint",
            &format!("hinge={hinge}"),
            "--mu",
            "0.6",
            "--seed",
            "2",
            "--objective",
            "first",
            "--verify",
            "60",
            "--json",
            json.to_str().unwrap(),
            "--quiet",
        ]);
        assert_eq!(
            a.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&a.stderr)
        );
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        assert_eq!(report["schema"], "chaingrasp/report-v2");
        assert_eq!(row["quality"], report["grasp"]["quality"], "hinge {hinge}");
        let weakest = report["icrs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["area_fraction"].as_f64().unwrap())
            .fold(f64::INFINITY, f64::min);
        assert_eq!(row["icr_min_fraction"].as_f64().unwrap(), weakest);
        let saved = out
            .join("runs")
            .join(format!("run-{:06}.json", row["run"].as_u64().unwrap()));
        let saved: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(saved).unwrap()).unwrap();
        assert_eq!(saved["schema"], "chaingrasp/report-v2");
        assert_eq!(saved["grasp"]["contacts"], report["grasp"]["contacts"]);
        assert_eq!(saved["icrs"], report["icrs"]);
    }
}

/// `cone_edges: M` gives a spatial experiment's runs the pyramid `analyze --cone-edges M` takes:
/// the same grasp and `Q`, another for each count.
#[test]
fn a_spatial_experiment_takes_the_pyramid_it_names() {
    let dir = tempfile::tempdir().unwrap();
    let lid = repo("models/spatial/box-lid.urdf");
    let mut qualities = vec![];
    for edges in [4, 24] {
        let exp = write(
            dir.path(),
            &format!("edges-{edges}.yaml"),
            &format!(
                "name: edges\nmodels:\n  - path: {}\nseeds: [1]\ngeometry: spatial\n\
                 objective: first\ncone_edges: {edges}\nverify: 30\n",
                lid.display()
            ),
        );
        let out = dir.path().join(format!("out-{edges}"));
        let rows = experiment_rows(&exp, &out);
        assert_eq!(rows.len(), 1);
        let row = &rows[0];
        assert_eq!(row["status"], "fc", "{row}");
        assert_eq!(row["verify_violations"], 0, "{row}");
        let json = dir.path().join(format!("analyze-{edges}.json"));
        let a = run(&[
            "analyze",
            lid.to_str().unwrap(),
            "--geometry",
            "spatial",
            "--cone-edges",
            &edges.to_string(),
            "--seed",
            "1",
            "--objective",
            "first",
            "--json",
            json.to_str().unwrap(),
            "--quiet",
        ]);
        assert_eq!(a.status.code(), Some(0));
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        assert_eq!(report["settings"]["cone_edges"], edges);
        assert_eq!(row["quality"], report["grasp"]["quality"], "{edges} edges");
        qualities.push(row["quality"].as_f64().unwrap());
    }
    assert_ne!(qualities[0], qualities[1]);
}

#[test]
fn crosscheck_agrees_on_every_model() {
    for m in common::shipped_models() {
        let o = run(&["crosscheck", m.to_str().unwrap(), "--samples", "300"]);
        let out = String::from_utf8_lossy(&o.stdout);
        assert_eq!(o.status.code(), Some(0), "{}: {out}", m.display());
        assert!(out.contains("disagreements outside it    0"), "{out}");
    }
}

#[test]
fn a_killed_experiment_keeps_its_rows_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        "name: long\nmodels:\n  - path: {}\nseeds: {{count: 24}}\nverify: 1500\n",
        repo("models/stapler.urdf").display()
    );
    let exp = write(dir.path(), "long.yaml", &text);
    let e = exp.to_str().unwrap();
    let part = dir.path().join("part");
    let mut child = Command::new(env!("CARGO_BIN_EXE_chaingrasp"))
        .args([
            "experiment",
            e,
            "--out",
            part.to_str().unwrap(),
            "--jobs",
            "1",
        ])
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Wait (bounded) until a few rows are on disk, then kill the process outright.
    let rows_on_disk =
        || std::fs::read_to_string(part.join("results.jsonl")).map_or(0, |t| t.lines().count());
    let start = std::time::Instant::now();
    while rows_on_disk() < 3 && start.elapsed() < std::time::Duration::from_secs(120) {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    let status = child.wait().unwrap();
    let kept = rows_on_disk();
    assert!(kept >= 3, "rows were not flushed as runs finished");
    if status.success() {
        // The machine was fast enough to finish before the kill; resuming is then a no-op.
        assert_eq!(kept, 24);
    }
    let o = run(&["experiment", e, "--out", part.to_str().unwrap(), "--resume"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let full = dir.path().join("full");
    assert_eq!(
        run(&["experiment", e, "--out", full.to_str().unwrap()])
            .status
            .code(),
        Some(0)
    );
    assert_eq!(rows(&part), rows(&full));
}
