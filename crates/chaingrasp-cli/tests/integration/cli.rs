//! The binary as a user runs it: exit codes, one-line errors, reports, determinism, pictures.
use crate::bin::*;
use crate::common;
use crate::common::{fixture, model_path};
use std::process::Command;

#[test]
fn analyze_writes_a_report_and_a_picture() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("r.json");
    let svg = dir.path().join("r.svg");
    let m = model_path("scissors.urdf");
    let o = run(&[
        "analyze",
        m.to_str().unwrap(),
        "--verify",
        "200",
        "--json",
        json.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("0 violations"), "{out}");
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(r["schema"], "chaingrasp/report-v1");
    for key in [
        "mu",
        "torque_scale",
        "rule",
        "min_quality",
        "min_quality_ratio",
        "seed",
        "contacts",
    ] {
        assert!(!r["settings"][key].is_null(), "settings.{key} missing");
    }
    assert_eq!(r["wrench_space"]["dimension"], 4);
    assert_eq!(r["grasp"]["force_closure"], true);
    assert!(r["grasp"]["iterations"].as_u64().unwrap() >= 1);
    assert_eq!(r["grasp"]["lp"]["verdict"], "fc");
    let contacts = r["grasp"]["contacts"].as_array().unwrap();
    let icrs = r["icrs"].as_array().unwrap();
    assert_eq!(contacts.len(), icrs.len());
    for (k, reg) in icrs.iter().enumerate() {
        assert_eq!(reg["contact"], k);
        assert_eq!(
            reg["indices"][0], contacts[k]["index"],
            "region k contains contact k's point"
        );
        assert_eq!(
            reg["points"].as_array().unwrap().len(),
            reg["indices"].as_array().unwrap().len()
        );
    }
    for key in ["load", "synthesis", "icr", "total"] {
        assert!(r["timings_ms"][key].is_number());
    }
    assert_eq!(r["model"]["bodies"][0]["parent"], serde_json::Value::Null);
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert!(picture.starts_with("<svg") && picture.contains("scissors"));
}

#[test]
fn the_same_seed_gives_byte_identical_json_apart_from_timings() {
    let dir = tempfile::tempdir().unwrap();
    let m = model_path("toy-truck.urdf");
    let mut texts = vec![];
    for k in 0..2 {
        let p = dir.path().join(format!("{k}.json"));
        let o = run(&[
            "analyze",
            m.to_str().unwrap(),
            "--seed",
            "42",
            "--quiet",
            "--json",
            p.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
        v.as_object_mut().unwrap().remove("timings_ms");
        texts.push(serde_json::to_string(&v).unwrap());
    }
    assert_eq!(texts[0], texts[1]);
}

#[test]
fn no_grasp_within_the_bound_exits_1_and_is_not_an_error() {
    let m = model_path("folding-ruler.urdf");
    let o = run(&[
        "analyze",
        m.to_str().unwrap(),
        "--max-iterations",
        "1",
        "--seed",
        "3",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("no force-closure grasp within 1 iteration (")
    );
    assert!(o.stderr.is_empty());
}

#[test]
fn inspect_and_check_agree_on_the_model() {
    let Some(m) = fixture("bulletphysics__bullet3__TwoJointRobot_wo_fixedJoints.urdf") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("m.json");
    let o = run(&[
        "inspect",
        m.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(r["bodies"].as_array().unwrap().len(), 3);
    let o = run(&[
        "check",
        m.to_str().unwrap(),
        "--contact",
        "base_link:0",
        "--contact",
        "base_link:5",
        "--contact",
        "link_1:3",
        "--contact",
        "link_2:1",
        "--contact",
        "link_2:40",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("hull") && out.contains("lp"), "{out}");
}

/// Bad input: exit 2, one line on stderr naming the file or value, no output file left behind.
#[test]
fn bad_inputs_exit_2_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.json");
    let out_s = out.to_str().unwrap();
    let m = model_path("scissors.urdf");
    let ms = m.to_str().unwrap();
    let furuta = fixture("RobotLocomotion__drake__FurutaPendulum.urdf");
    let furuta = furuta.as_ref().and_then(|p| p.to_str());
    let mut cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["analyze", "/nonexistent/x.urdf"], "x.urdf"),
        (
            vec!["analyze", dir.path().to_str().unwrap()],
            "is a directory",
        ),
        (vec!["analyze", ms, "--joint", "nope=0.1"], "nope"),
        (
            vec!["analyze", ms, "--joint", "pivot=7"],
            "outside the limits",
        ),
        (vec!["analyze", ms, "--joint", "pivot=abc"], "abc"),
        (vec!["analyze", ms, "--mu", "-1"], "mu"),
        (vec!["analyze", ms, "--mu", "NaN"], "mu"),
        (vec!["analyze", ms, "--min-quality-ratio", "1.5"], "ratio"),
        (vec!["analyze", ms, "--min-quality-ratio", "0"], "ratio"),
        (vec!["analyze", ms, "--contacts", "1"], "primitive wrenches"),
        (vec!["analyze", ms, "--contacts", "ghost=2"], "ghost"),
        (vec!["analyze", ms, "--torque-scale", "-3"], "torque scale"),
        (vec!["analyze", ms, "--spacing", "0"], "spacing"),
        (vec!["check", ms, "--contact", "blade_a:99999"], "99999"),
        (vec!["check", ms, "--contact", "nobody:1"], "nobody"),
    ];
    // A real file whose joint axes are not parallel, analysed in the plane, when the fixtures are
    // beside the checkout (`auto` takes it into space, where analyze answers).
    cases.extend(furuta.map(|f| (vec!["analyze", f, "--geometry", "planar"], "not parallel")));
    for (mut args, needle) in cases {
        args.extend(["--json", out_s]);
        let o = run(&args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{args:?}: {e}");
        assert!(e.contains(needle), "{args:?}: {e}");
        assert!(!e.contains("panicked"), "{args:?}: {e}");
        assert!(!out.exists(), "{args:?} left an output file");
    }
}

#[test]
fn a_closed_stdout_is_not_a_panic() {
    let m = model_path("stapler.urdf");
    let mut child = Command::new(env!("CARGO_BIN_EXE_chaingrasp"))
        .args(["analyze", m.to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"));
}

/// Two bodies, a zero-radius collision sphere and an inverted limit: two warnings.
const WARNED: &str = r#"<robot name="warned">
  <link name="a">
    <collision><geometry><box size="1 0.2 0.2"/></geometry></collision>
    <collision><geometry><sphere radius="0"/></geometry></collision>
  </link>
  <link name="b"><collision><origin xyz="0.5 0 0"/><geometry><box size="1 0.2 0.2"/></geometry></collision></link>
  <joint name="j" type="revolute">
    <parent link="a"/><child link="b"/><origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>
    <limit lower="1" upper="-1"/>
  </joint>
</robot>"#;

fn warned(dir: &tempfile::TempDir) -> String {
    let path = dir.path().join("warned.urdf");
    std::fs::write(&path, WARNED).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn model_warnings_go_to_stderr_one_line_each_and_quiet_silences_them() {
    let dir = tempfile::tempdir().unwrap();
    let m = warned(&dir);
    let commands: [&[&str]; 4] = [
        &["inspect"],
        &["analyze", "--max-iterations", "300"],
        &[
            "check",
            "--contact",
            "a:0",
            "--contact",
            "a:40",
            "--contact",
            "b:10",
            "--contact",
            "b:60",
        ],
        &["crosscheck", "--samples", "20"],
    ];
    for c in commands {
        let mut args = vec![c[0], m.as_str()];
        args.extend(&c[1..]);
        // A progress line would come after a second of a stage, which a loaded machine reaches;
        // an hour keeps the stderr lines those of the model whatever the machine's speed.
        let o = run_with_env(&args, &[("CHAINGRASP_PROGRESS_MS", "3600000")]);
        let e = stderr(&o);
        assert!(matches!(o.status.code(), Some(0 | 1)), "{args:?}: {e}");
        let lines: Vec<&str> = e.lines().collect();
        assert_eq!(lines.len(), 2, "{args:?}: {e}");
        assert!(
            lines
                .iter()
                .all(|l| l.starts_with("warning: ") && l.contains("warned.urdf")),
            "{args:?}: {e}"
        );
        assert!(
            lines[0].contains("link 'a' (line 4)") && lines[0].contains("zero size"),
            "{e}"
        );
        assert!(
            lines[1].contains("joint 'j'") && lines[1].contains("unlimited"),
            "{e}"
        );
        args.push("--quiet");
        let o = run(&args);
        assert!(o.stderr.is_empty(), "{args:?}: {}", stderr(&o));
        if c[0] == "analyze" {
            assert!(o.stdout.is_empty(), "analyze --quiet prints no summary");
        }
    }
}

#[test]
fn an_error_run_prints_only_its_error_line() {
    let dir = tempfile::tempdir().unwrap();
    let m = warned(&dir);
    let o = run(&["analyze", &m, "--contacts", "ghost=2"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(
        e.starts_with("chaingrasp: ") && !e.contains("warning"),
        "{e}"
    );
}

#[test]
fn the_report_carries_the_model_warnings() {
    let dir = tempfile::tempdir().unwrap();
    let m = warned(&dir);
    let json = dir.path().join("r.json");
    let o = run(&[
        "analyze",
        &m,
        "--quiet",
        "--max-iterations",
        "300",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let w = r["model"]["warnings"].as_array().unwrap();
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(w[0].as_str().unwrap().contains("zero size"), "{w:?}");
    assert_eq!(r["model"]["floating_base"], serde_json::json!([]));
    // A model without warnings has an empty list, not a missing key.
    let o = run(&[
        "inspect",
        model_path("stapler.urdf").to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stderr.is_empty(), "{}", stderr(&o));
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(r["warnings"], serde_json::json!([]));
}

#[test]
fn inspect_says_when_a_planar_floating_base_was_dropped() {
    let m = common::repo().join("tests/data/compass-gait.urdf");
    let o = run(&["inspect", m.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains(
            "floating base: joints floating_base_x, floating_base_z, floating_base_pitch dropped"
        ),
        "{out}"
    );
}

#[test]
fn a_deeply_nested_file_is_refused_within_a_second() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("deep.urdf");
    let n = 200_000;
    std::fs::write(
        &path,
        format!(
            "<robot name=\"deep\">{}{}</robot>",
            "<a>".repeat(n),
            "</a>".repeat(n)
        ),
    )
    .unwrap();
    let start = std::time::Instant::now();
    let o = run(&["inspect", path.to_str().unwrap()]);
    let took = start.elapsed();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(
        e.contains("deep.urdf:1:") && e.contains("more than 100 deep"),
        "{e}"
    );
    assert!(took.as_secs_f64() < 1.0, "took {took:?}");
}

#[test]
fn the_cli_takes_outlines_and_package_paths() {
    let exe = env!("CARGO_BIN_EXE_chaingrasp");
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("meshy.urdf");
    std::fs::write(
        &urdf,
        common::mesh_urdf(
            "package://testmeshes/cube.stl",
            "package://testmeshes/tetra.obj",
        ),
    )
    .unwrap();
    let run = |args: &[&str]| {
        let out = std::process::Command::new(exe).args(args).output().unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let u = urdf.to_str().unwrap();
    let pkg = format!(
        "testmeshes={}",
        common::repo().join("tests/data/meshes").display()
    );
    let (code, out, err) = run(&["inspect", u, "--package-path", &pkg]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("2 bodies"), "{out}");
    let (code, _, err) = run(&["inspect", u]);
    assert_eq!(code, Some(2));
    assert!(err.contains("unknown package 'testmeshes'"), "{err}");
    let o = dir.path().join("other.outlines.yaml");
    std::fs::write(&o, "links:\n  bar:\n    - circle: {center: [0, 0], radius: 0.03}\n  tri:\n    - polygon: [[0, 0], [0.1, 0], [0.1, 0.02]]\n").unwrap();
    let (code, _, err) = run(&["inspect", u, "--outlines", o.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    let (code, _, err) = run(&["inspect", u, "--outlines", "/nonexistent/x.outlines.yaml"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("x.outlines.yaml"), "{err}");
}

#[test]
fn json_on_stdout_is_json_alone_and_a_covered_contact_is_named_in_a_warning() {
    let m = model_path("stapler.urdf");
    for cmd in ["inspect", "analyze"] {
        let o = run(&[cmd, m.to_str().unwrap(), "--json", "-"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
        assert!(v.is_object(), "{cmd}");
        assert!(
            stderr(&o).contains("boundary"),
            "{cmd}: the text went to stderr"
        );
    }
    // A point of the stapler's base under the arm, found with the library's own mask.
    let model = chaingrasp::load_urdf(&m, &Default::default()).unwrap();
    let settings = chaingrasp::AnalysisSettings::builder().build().unwrap();
    let p = chaingrasp::analysis::prepare(&model, &settings).unwrap();
    let i = (0..p.boundary.len())
        .find(|&i| !p.boundary.reachable(i))
        .expect("a covered point");
    let pt = p.boundary.points()[i];
    let covered = format!("{}:{}", model.bodies()[pt.body].name, pt.local);
    let mut args = vec!["check", m.to_str().unwrap(), "--contact", &covered];
    let others = ["base:10", "arm:5", "arm:150"];
    for c in &others {
        args.extend(["--contact", c]);
    }
    let o = run(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains(&format!("contact {covered} lies inside")),
        "{err}"
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("hull"));
    args.extend(["--covered", "allow"]);
    let o = run(&args);
    assert!(!stderr(&o).contains("lies inside"), "{}", stderr(&o));
}

#[test]
fn a_document_on_stdout_owns_it_and_the_summary_goes_to_stderr() {
    let m = model_path("stapler.urdf");
    for (flag, start, end) in [
        ("--svg", "<svg", "</svg>"),
        ("--html", "<!doctype html>", "</html>"),
        ("--json", "{", "}"),
    ] {
        let o = run(&["analyze", m.to_str().unwrap(), flag, "-"]);
        ok(&o);
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(
            out.starts_with(start),
            "{flag}: stdout starts {:?}",
            &out[..80.min(out.len())]
        );
        assert!(
            out.trim_end().ends_with(end),
            "{flag}: stdout ends otherwise"
        );
        if flag != "--json" {
            assert_eq!(out.matches(start).count(), 1, "{flag}: one document");
        }
        assert!(
            !out.contains("wrench space dimension"),
            "{flag}: no summary on stdout"
        );
        assert!(
            stderr(&o).contains("synthesis"),
            "{flag}: the summary went to stderr"
        );
    }
}

#[test]
fn a_floor_nothing_reaches_says_so_with_the_best_q_and_advice_that_differs() {
    let dir = tempfile::tempdir().unwrap();
    let m = model_path("stapler.urdf");
    for objective in ["regions", "quality", "first"] {
        let json = dir.path().join(format!("{objective}.json"));
        let svg = dir.path().join(format!("{objective}.svg"));
        let o = run(&[
            "analyze",
            m.to_str().unwrap(),
            "--min-quality",
            "0.9",
            "--joint",
            "hinge=0.5",
            "--objective",
            objective,
            "--json",
            json.to_str().unwrap(),
            "--svg",
            svg.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        let out = String::from_utf8_lossy(&o.stdout);
        let line = out
            .lines()
            .find(|l| l.starts_with("regions: none"))
            .unwrap_or_else(|| panic!("{objective}: no regions line in {out}"));
        assert!(
            line.contains("no grasp found reached the floor q_min = 0.900000"),
            "{line}"
        );
        let r: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let q = r["grasp"]["quality"].as_f64().unwrap();
        assert!(
            line.contains(&format!("the best Q found is {q:.6}")),
            "{line}"
        );
        assert!(
            !line.contains(&format!("--objective {objective}")),
            "{objective}: advises the objective in use: {line}"
        );
        // Panel b draws the grasp alone and says so.
        let picture = std::fs::read_to_string(&svg).unwrap();
        assert!(picture.contains("no ICRs"), "{objective}");
        assert!(!picture.contains("its ICRs"), "{objective}");
    }
}

#[test]
fn each_phase_has_its_own_grasp_and_time_and_a_missing_lattice_is_explained() {
    let m = model_path("pantograph.urdf");
    let o = run(&[
        "analyze",
        m.to_str().unwrap(),
        "--candidates",
        "600",
        "--json",
        "-",
    ]);
    ok(&o);
    let text = stderr(&o);
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let q1 = r["objective"]["algorithm1_quality"].as_f64().unwrap();
    let q = r["grasp"]["quality"].as_f64().unwrap();
    assert!(
        text.contains("synthesis (Algorithm 1): force-closure after"),
        "{text}"
    );
    assert!(text.contains(&format!("Q = {q1:.6}\n")), "{text}");
    assert!(
        text.contains(&format!("grasp (from the region search): Q = {q:.6}")),
        "{text}"
    );
    let times = text.lines().find(|l| l.starts_with("times:")).unwrap();
    assert!(
        times.contains("Algorithm 1 ") && times.contains("region search "),
        "{times}"
    );
    assert!(r["timings_ms"]["objective"].as_f64().unwrap() > 0.0);
    assert!(text.contains("lattice: none: "), "{text}");
}

#[test]
fn inspect_names_both_lengths_and_the_sampled_one_is_what_shares_divide_by() {
    let m = model_path("stapler.urdf");
    let o = run(&["inspect", m.to_str().unwrap()]);
    ok(&o);
    let out = String::from_utf8_lossy(&o.stdout);
    let header: Vec<&str> = out
        .lines()
        .find(|l| l.starts_with("body "))
        .unwrap()
        .split_whitespace()
        .collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (outline, sampled) = (col("outline"), col("sampled"));
    let model = chaingrasp::load_urdf(&m, &Default::default()).unwrap();
    let settings = chaingrasp::AnalysisSettings::builder().build().unwrap();
    let p = chaingrasp::analysis::prepare(&model, &settings).unwrap();
    for (b, body) in model.bodies().iter().enumerate() {
        let row: Vec<&str> = out
            .lines()
            .find(|l| l.starts_with(&format!("{} ", body.name)))
            .unwrap()
            .split_whitespace()
            .collect();
        let shares_divide_by = chaingrasp::regions::body_perimeter(&p.boundary, b);
        assert_eq!(
            row[sampled],
            format!("{shares_divide_by:.4}"),
            "{}",
            body.name
        );
        assert_eq!(
            row[outline],
            format!("{:.4}", model.perimeter(b)),
            "{}",
            body.name
        );
    }
}

#[test]
fn a_long_run_reports_progress_on_stderr_at_most_once_a_second_unless_quiet() {
    let m = model_path("stapler.urdf");
    let args = [m.to_str().unwrap(), "--verify", "2000", "--json", "-"];
    let progress = |err: &str| -> usize {
        err.lines()
            .filter(|l| l.starts_with("chaingrasp: ") && l.contains("grasps verified"))
            .count()
    };
    // With no interval (CHAINGRASP_PROGRESS_MS=0) every report but the last is a line, whatever
    // the machine's speed, so that lines are seen without a timed test.
    let o = run_with_env(
        &[&["analyze"][..], &args].concat(),
        &[("CHAINGRASP_PROGRESS_MS", "0")],
    );
    ok(&o);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON alone");
    assert!(v.is_object());
    assert!(
        progress(&stderr(&o)) > 0,
        "no progress line: {}",
        stderr(&o)
    );
    // At the default interval, never more lines than seconds run, plus one.
    let started = std::time::Instant::now();
    let o = run(&[&["analyze"][..], &args].concat());
    let seconds = started.elapsed().as_secs_f64();
    ok(&o);
    let lines = progress(&stderr(&o));
    assert!(
        (lines as f64) <= seconds + 1.0,
        "{lines} lines in {seconds:.1} s"
    );
    let o = run(&[&["analyze"][..], &args, &["--quiet"]].concat());
    ok(&o);
    assert_eq!(stderr(&o), "", "--quiet prints nothing on stderr");
}

#[test]
fn a_tie_for_the_weakest_region_is_named() {
    // The stapler's c1 and c2 have regions of the same share at seed 2 (at seed 1 the
    // refinement's grasp has no tie).
    let m = model_path("stapler.urdf");
    let o = run(&["analyze", m.to_str().unwrap(), "--seed", "2", "--json", "-"]);
    ok(&o);
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let shares: Vec<String> = r["icrs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| format!("{:.2}", 100.0 * g["boundary_fraction"].as_f64().unwrap()))
        .collect();
    let text = stderr(&o);
    let line = text
        .lines()
        .find(|l| l.starts_with("weakest region: c"))
        .unwrap();
    let w: usize = line["weakest region: c".len()..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let tied: Vec<String> = (0..shares.len())
        .filter(|&k| k + 1 != w && shares[k] == shares[w - 1])
        .map(|k| format!("c{}", k + 1))
        .collect();
    assert!(!tied.is_empty(), "the stapler has a tie: {shares:?}");
    assert!(
        line.contains(&format!("tied with {} at the same share", tied.join(", "))),
        "{line}"
    );
}

#[test]
fn the_initial_grasp_has_its_own_contact_names_and_a_tie_is_flagged_in_the_legend() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("s.svg");
    let m = model_path("stapler.urdf");
    // At seed 2 the chosen grasp's c1 and c2 tie for the weakest region.
    ok(&run(&[
        "analyze",
        m.to_str().unwrap(),
        "--seed",
        "2",
        "--svg",
        svg.to_str().unwrap(),
        "--quiet",
    ]));
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| Some(n.text()?.trim().to_string()))
        .collect();
    assert!(
        texts.iter().any(|t| t.starts_with("a) ")),
        "panel a is drawn"
    );
    // Panel a's contacts are other points: a1.., never the final grasp's c1.. with its shares.
    assert!(texts.iter().any(|t| t.starts_with("a1 (")), "{texts:?}");
    assert!(
        !texts.iter().any(|t| t.starts_with('a') && t.contains('%')),
        "{texts:?}"
    );
    assert!(texts.iter().any(|t| t.starts_with("c1 (")), "{texts:?}");
    let tied = texts
        .iter()
        .filter(|t| t.ends_with("weakest (tied)"))
        .count();
    assert_eq!(tied, 2, "c1 and c2 tie: {texts:?}");
}

/// An output path that is a named pipe (as `/dev/null` is a device) is written in place, not
/// replaced by a regular file renamed onto it, and a symbolic link stays a link to the file it
/// names, which gets the report.
#[cfg(unix)]
#[test]
fn a_pipe_or_a_link_as_the_output_path_stays_what_it_is() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let m = model_path("stapler.urdf");
    let fifo = dir.path().join("report.pipe");
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo runs");
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let o = run(&[
        "inspect",
        m.to_str().unwrap(),
        "--json",
        fifo.to_str().unwrap(),
    ]);
    if !o.status.success() {
        // Release the reader, which waits for a writer, before failing.
        drop(std::fs::OpenOptions::new().write(true).open(&fifo));
    }
    ok(&o);
    // Checked before the reader is joined: a pipe renamed over would leave it waiting forever.
    let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
    assert!(kind.is_fifo(), "the pipe is still a pipe: {kind:?}");
    let text = reader.join().unwrap();
    let r: serde_json::Value = serde_json::from_str(&text).expect("the pipe carried the JSON");
    assert!(r.is_object());

    let target = dir.path().join("target.json");
    std::fs::write(&target, "old").unwrap();
    let link = dir.path().join("link.json");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    ok(&run(&[
        "inspect",
        m.to_str().unwrap(),
        "--json",
        link.to_str().unwrap(),
    ]));
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&target).unwrap()).unwrap();
    assert!(written.is_object());
}
