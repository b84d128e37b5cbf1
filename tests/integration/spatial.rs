//! Spatial articulated objects (docs/spatial.md): the wrench map against forward kinematics, the
//! rigid and merged cases against independent computations, rigid-motion invariance, the
//! surface sample set, the shipped primitive models and the PartNet-Mobility fixtures.
use crate::common;

use chaingrasp::closure::Wrenches;
use chaingrasp::closure::{ClosureSettings, HullMethod};
use chaingrasp::planar::model::LoadOptions;
use chaingrasp::spatial::{
    auto_contacts, decide_grasp, load_spatial_urdf, load_spatial_urdf_str, reachability,
    sample_surface, tangent_rule, BodyMeshes, FrictionPyramid, GraspDecision, PrimitiveTable,
    SpatialConfiguration, SpatialError, SpatialJointKind, SpatialModel, SurfaceSamples, WrenchMap,
    DEFAULT_MAX_FACETS, DEFAULT_SAMPLES_TOTAL,
};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use std::path::{Path, PathBuf};

fn load_str(text: &str) -> SpatialModel {
    load_spatial_urdf_str(text, None, &LoadOptions::default()).unwrap()
}

/// A chain with a revolute, a prismatic and a second revolute joint on three different axes, and
/// a fixed joint merging a fourth link into the last body.
const CHAIN: &str = r#"<robot name="chain">
  <link name="a"><collision><geometry><box size="0.3 0.2 0.1"/></geometry></collision></link>
  <link name="b"><collision><origin xyz="0.1 0 0"/><geometry><box size="0.2 0.05 0.05"/></geometry></collision></link>
  <link name="c"><collision><geometry><cylinder radius="0.03" length="0.2"/></geometry></collision></link>
  <link name="d"><collision><origin xyz="0 0.05 0"/><geometry><sphere radius="0.04"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0.15 0.05 0.02" rpy="0.3 -0.2 0.5"/><axis xyz="0 0 2"/><limit lower="-1" upper="1"/></joint>
  <joint name="j2" type="prismatic"><parent link="b"/><child link="c"/>
    <origin xyz="0.2 0 0" rpy="0 0.4 0"/><axis xyz="1 1 0"/><limit lower="0" upper="0.1"/></joint>
  <joint name="j3" type="continuous"><parent link="c"/><child link="d"/>
    <origin xyz="0 0 0.1"/><axis xyz="0.2 -1 0.5"/></joint>
  <joint name="fix" type="fixed"><parent link="d"/><child link="e"/><origin xyz="0 0 0.05"/></joint>
  <link name="e"><collision><geometry><box size="0.02 0.02 0.02"/></geometry></collision></link>
</robot>"#;

/// The root pose moved by the twist `(v, ω)` about `o` for a time `eps`.
fn moved_root(
    root: &Isometry3<f64>,
    o: &Point3<f64>,
    v: &Vector3<f64>,
    w: &Vector3<f64>,
    eps: f64,
) -> Isometry3<f64> {
    let turn = UnitQuaternion::from_scaled_axis(w * eps);
    let about_o = Translation3::from(o.coords + v * eps) * turn * Translation3::from(-o.coords);
    about_o * root
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// docs/spatial.md §2: `w · q̃̇ = f · v_P`, with `v_P` from central differences of forward
    /// kinematics (virtual work).
    #[test]
    fn wrench_map_is_the_transposed_point_jacobian(
        seed in any::<u64>(),
        body in 0usize..4,
    ) {
        let model = load_str(CHAIN);
        prop_assert_eq!(model.bodies.len(), 4);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut r = || rng.random_range(-1.0..1.0);
        let root = Isometry3::from_parts(
            Translation3::new(r(), r(), r()),
            UnitQuaternion::from_scaled_axis(Vector3::new(r(), r(), r())),
        );
        let values = vec![r(), 0.05 + 0.05 * r(), 3.0 * r()];
        let cfg = SpatialConfiguration { root_pose: root, values: values.clone() };
        let posed = model.pose(&cfg).unwrap();
        let map = WrenchMap::new(&posed, None).unwrap();
        let lambda = map.torque_scale;
        let local = Point3::new(0.1 * r(), 0.1 * r(), 0.1 * r());
        let f = Vector3::new(r(), r(), r());
        let (v, w) = (Vector3::new(r(), r(), r()), Vector3::new(r(), r(), r()));
        let rates = vec![r(), r(), r()];
        let o = map.reference;
        let at = |eps: f64| {
            let c = SpatialConfiguration {
                root_pose: moved_root(&root, &o, &v, &w, eps),
                values: values.iter().zip(&rates).map(|(q, d)| q + eps * d).collect(),
            };
            model.pose(&c).unwrap().point(body, &local)
        };
        let eps = 1e-6;
        let vp = (at(eps) - at(-eps)) / (2.0 * eps);
        let mut qdot = vec![v.x, v.y, v.z, lambda * w.x, lambda * w.y, lambda * w.z];
        for (j, joint) in model.joints.iter().enumerate() {
            let slide = joint.kind == SpatialJointKind::Prismatic;
            qdot.push(if slide { rates[j] } else { lambda * rates[j] });
        }
        let wrench = map.wrench(body, &posed.point(body, &local), &f);
        let power: f64 = wrench.iter().zip(&qdot).map(|(a, b)| a * b).sum();
        prop_assert!((power - f.dot(&vp)).abs() < 1e-6 * (1.0 + power.abs()), "{} vs {}", power, f.dot(&vp));
    }
}

#[test]
fn axes_are_normalised_and_fixed_joints_merge() {
    let model = load_str(CHAIN);
    assert_eq!(model.wrench_dim(), 9);
    assert_eq!(model.bodies[3].links, ["d", "e"]);
    for j in &model.joints {
        assert!((j.axis.norm() - 1.0).abs() < 1e-15);
    }
    assert!((model.joints[0].axis.z - 1.0).abs() < 1e-15);
    assert_eq!(model.joints[2].limits, None);
    assert_eq!(model.joints[1].limits, Some([0.0, 0.1]));
}

/// The model's samples, table and meshes at a configuration.
struct Setup {
    samples: SurfaceSamples,
    table: PrimitiveTable,
    reachable: Vec<bool>,
}

fn setup(model: &SpatialModel, cfg: &SpatialConfiguration, mu: f64) -> Setup {
    let samples = sample_surface(model, None).unwrap();
    let posed = model.pose(cfg).unwrap();
    let map = WrenchMap::new(&posed, None).unwrap();
    let table = PrimitiveTable::new(&map, &samples, &FrictionPyramid::new(mu, 8).unwrap());
    let meshes = BodyMeshes::new(model).unwrap();
    let reachable = reachability(&posed, &samples, &meshes, samples.spacing);
    Setup {
        samples,
        table,
        reachable,
    }
}

fn decide(s: &Setup, contacts: &[usize]) -> GraspDecision {
    decide_grasp(
        &s.table,
        contacts,
        &ClosureSettings::default(),
        DEFAULT_MAX_FACETS,
    )
    .unwrap()
}

/// A seeded random search for a force-closure grasp with `auto_contacts`' plan on reachable
/// samples, the LP screening candidates and `decide_grasp` confirming (a test aid: the real
/// search is the pipeline's, through the geometry seam).
fn random_fc_grasp(
    model: &SpatialModel,
    s: &Setup,
    seed: u64,
    tries: usize,
) -> Option<(Vec<usize>, GraspDecision)> {
    let plan = auto_contacts(model);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let pools: Vec<Vec<usize>> = s
        .samples
        .ranges
        .iter()
        .map(|r| r.clone().filter(|&i| s.reachable[i]).collect())
        .collect();
    let settings = ClosureSettings::default();
    for _ in 0..tries {
        let mut grasp = vec![];
        for (b, &k) in plan.iter().enumerate() {
            for _ in 0..k {
                grasp.push(pools[b][rng.random_range(0..pools[b].len())]);
            }
        }
        let rows = s.table.grasp_rows(&grasp);
        if chaingrasp::closure::lp_verdict(Wrenches::new(&rows, s.table.dim), &settings)
            .verdict
            .is_force_closure()
        {
            let d = decide(s, &grasp);
            if d.is_force_closure() {
                return Some((grasp, d));
            }
        }
    }
    None
}

#[test]
fn a_body_without_joints_gives_the_standard_grasp_wrench_space() {
    let (a, b, c) = (0.3, 0.2, 0.1);
    let model = load_str(&format!(
        r#"<robot name="brick"><link name="brick"><collision><origin xyz="1 2 3" rpy="0.1 0.2 0.3"/>
        <geometry><box size="{a} {b} {c}"/></geometry></collision></link></robot>"#
    ));
    let cfg = SpatialConfiguration::zero(&model);
    let s = setup(&model, &cfg, 0.5);
    assert_eq!(s.table.dim, 6);
    // Independently: λ = √(A/4π), torques about the box's centre, the pyramid's 8 edges.
    let area = 2.0 * (a * b + b * c + c * a);
    let lambda = (area / (4.0 * std::f64::consts::PI)).sqrt();
    let centre = Vector3::new(1.0, 2.0, 3.0);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut fc = 0;
    for _ in 0..40 {
        let grasp: Vec<usize> = (0..3)
            .map(|_| rng.random_range(0..s.samples.len()))
            .collect();
        let mut rows = vec![];
        for &i in &grasp {
            let (p, n, t1) = (s.table.points[i], s.table.normals[i], s.table.tangents[i]);
            assert!(
                (n.norm() - 1.0).abs() < 1e-12
                    && n.dot(&t1).abs() < 1e-12
                    && (t1.norm() - 1.0).abs() < 1e-12
            );
            let t2 = n.cross(&t1);
            for l in 0..8 {
                let th = std::f64::consts::PI * l as f64 / 4.0;
                let f = n + 0.5 * (th.cos() * t1 + th.sin() * t2);
                let tau = (p.coords - centre).cross(&f) / lambda;
                rows.extend([f.x, f.y, f.z, tau.x, tau.y, tau.z]);
            }
        }
        let ours = s.table.grasp_rows(&grasp);
        for (x, y) in ours.iter().zip(&rows) {
            assert!((x - y).abs() < 1e-12, "{x} {y}");
        }
        let d = decide(&s, &grasp);
        let h = chaingrasp::closure::hull_analysis(
            Wrenches::new(&rows, 6),
            &ClosureSettings::default(),
        );
        assert_eq!(d.is_force_closure(), h.verdict.is_force_closure());
        if d.is_force_closure() {
            fc += 1;
            assert!((d.quality().unwrap() - h.quality.unwrap()).abs() < 1e-12);
        }
        assert!(d.methods_agree());
    }
    assert!(fc > 0, "no force-closure grasp among the random ones");
}

#[test]
fn the_tangent_rule_reads_the_normal_in_the_body_frame() {
    let n = Vector3::new(0.0, 0.0, -1.0);
    let t = tangent_rule(&UnitQuaternion::identity(), &n);
    assert!((t - Vector3::x()).norm() < 1e-15, "{t}");
    let r = UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -1.2, 0.7));
    let t_turned = tangent_rule(&r, &(r * n));
    assert!((t_turned - r * t).norm() < 1e-12);
}

#[test]
fn a_fixed_joint_gives_the_merged_rigid_body() {
    let two = |joint: &str| {
        format!(
            r#"<robot name="two">
        <link name="a"><collision><geometry><box size="0.2 0.1 0.1"/></geometry></collision></link>
        <link name="b"><collision><origin xyz="0.05 0 0"/><geometry><box size="0.1 0.1 0.04"/></geometry></collision></link>
        <joint name="j" type="{joint}"><parent link="a"/><child link="b"/><origin xyz="0.1 0 0.05" rpy="0 0.5 0"/>
          <axis xyz="0 1 0"/><limit lower="-1" upper="1"/></joint></robot>"#
        )
    };
    let fixed = load_str(&two("fixed"));
    // One link with both boxes where the fixed joint puts them: the second box's own origin
    // (0.05 along its x) composed with the joint's.
    let merged_exact = load_str(&format!(
        r#"<robot name="one"><link name="a">
        <collision><geometry><box size="0.2 0.1 0.1"/></geometry></collision>
        <collision><origin xyz="{} 0 {}" rpy="0 0.5 0"/><geometry><box size="0.1 0.1 0.04"/></geometry></collision>
        </link></robot>"#,
        0.1 + 0.05 * 0.5f64.cos(),
        0.05 - 0.05 * 0.5f64.sin()
    ));
    assert_eq!(fixed.bodies.len(), 1);
    assert_eq!(fixed.wrench_dim(), 6);
    let cfg = SpatialConfiguration::zero(&fixed);
    let (sf, sm) = (setup(&fixed, &cfg, 0.4), setup(&merged_exact, &cfg, 0.4));
    assert_eq!(sf.samples.len(), sm.samples.len());
    let hinged = load_str(&two("revolute"));
    assert_eq!(hinged.wrench_dim(), 7);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let mut fc = 0;
    for _ in 0..30 {
        let grasp: Vec<usize> = (0..4)
            .map(|_| rng.random_range(0..sf.samples.len()))
            .collect();
        let (a, b) = (decide(&sf, &grasp), decide(&sm, &grasp));
        assert_eq!(a.is_force_closure(), b.is_force_closure());
        if let (Some(qa), Some(qb)) = (a.quality(), b.quality()) {
            fc += 1;
            assert!((qa - qb).abs() < 1e-9 * qa.max(1e-3), "{qa} {qb}");
        }
    }
    assert!(fc > 0);
}

/// Every shipped spatial model, by file name.
fn spatial_model(name: &str) -> SpatialModel {
    let path = common::repo().join("models/spatial").join(name);
    load_spatial_urdf(&path, &LoadOptions::default()).unwrap()
}

#[test]
fn verdicts_and_quality_do_not_change_when_the_whole_object_moves() {
    let model = spatial_model("door-handle.urdf");
    let values = vec![0.4, -0.3];
    let here = SpatialConfiguration {
        root_pose: Isometry3::identity(),
        values: values.clone(),
    };
    let there = SpatialConfiguration {
        root_pose: Isometry3::from_parts(
            Translation3::new(3.0, -1.0, 0.5),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.4, 1.1, -0.6)),
        ),
        values,
    };
    let (a, b) = (setup(&model, &here, 0.5), setup(&model, &there, 0.5));
    assert_eq!(a.reachable, b.reachable);
    let (grasp, da) =
        random_fc_grasp(&model, &a, 11, 3000).expect("a force-closure grasp of the door");
    let db = decide(&b, &grasp);
    assert!(db.is_force_closure());
    let (qa, qb) = (da.quality().unwrap(), db.quality().unwrap());
    assert!((qa - qb).abs() < 1e-9 * qa, "{qa} {qb}");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    for _ in 0..20 {
        let g: Vec<usize> = grasp
            .iter()
            .map(|_| rng.random_range(0..a.samples.len()))
            .collect();
        let (x, y) = (decide(&a, &g), decide(&b, &g));
        assert_eq!(x.is_force_closure(), y.is_force_closure());
    }
}

/// A spacing that would give more than `MAX_SAMPLES` samples is refused before any is taken,
/// naming the estimate and the smallest spacing allowed (which gives about `MAX_SAMPLES`).
#[test]
fn a_spacing_too_small_for_the_sample_limit_is_refused() {
    let model = load_str(
        r#"<robot name="brick"><link name="brick"><collision><geometry><box size="0.3 0.2 0.1"/></geometry></collision></link></robot>"#,
    );
    let e = sample_surface(&model, Some(1e-5)).unwrap_err().to_string();
    assert!(e.starts_with("spacing: 0.00001 is not allowed"), "{e}");
    assert!(e.contains("2.2e9 surface samples"), "{e}");
    let least = (0.22 / chaingrasp::spatial::MAX_SAMPLES as f64).sqrt();
    assert!(e.contains(&format!("at least {least:.3e}")), "{e}");
}

#[test]
fn box_samples_weigh_its_area_point_inward_and_connect_each_face() {
    let (a, b, c) = (0.3, 0.2, 0.1);
    let model = load_str(&format!(
        r#"<robot name="brick"><link name="brick"><collision><geometry><box size="{a} {b} {c}"/></geometry></collision></link></robot>"#
    ));
    let s = sample_surface(&model, Some(0.01)).unwrap();
    let total: f64 = s.area.iter().sum();
    assert!(
        (total - 2.0 * (a * b + b * c + c * a)).abs() < 1e-12,
        "{total}"
    );
    let half = Vector3::new(a, b, c) / 2.0;
    for i in 0..s.len() {
        let (p, n) = (s.points[i], s.normals[i]);
        assert!((n.norm() - 1.0).abs() < 1e-12);
        assert!(
            n.dot(&p.coords) < 0.0,
            "sample {i} normal {n} is not inward"
        );
        // On the surface: on one face plane, inside the others' bounds.
        let k = (0..3)
            .find(|&k| (p[k].abs() - half[k]).abs() < 1e-12)
            .expect("on a face");
        assert!(
            (n[k].abs() - 1.0).abs() < 1e-12 && (0..3).all(|j| p[j].abs() <= half[j] + 1e-12),
            "{k}"
        );
    }
    // Even: the top face (0.3 × 0.2 at spacing 0.01) gets about one sample per cell.
    let top: Vec<usize> = (0..s.len()).filter(|&i| s.normals[i].z < -0.5).collect();
    assert!((500..=800).contains(&top.len()), "{}", top.len());
    let mut seen = vec![false; s.len()];
    let mut stack = vec![top[0]];
    seen[top[0]] = true;
    while let Some(i) = stack.pop() {
        for &j in s.neighbors(i) {
            if s.normals[j].z < -0.5 && !std::mem::replace(&mut seen[j], true) {
                stack.push(j);
            }
        }
    }
    assert!(
        top.iter().all(|&i| seen[i]),
        "the top face's graph is not connected"
    );
    // Neighbours never join opposite faces.
    for i in 0..s.len() {
        assert!(s
            .neighbors(i)
            .iter()
            .all(|&j| s.normals[i].dot(&s.normals[j]) > -0.5));
    }
}

#[test]
fn a_drawer_inside_its_cabinet_is_covered_where_it_is_inside() {
    let model = spatial_model("drawer.urdf");
    let shut = setup(&model, &SpatialConfiguration::zero(&model), 0.5);
    let drawer = shut.samples.ranges[1].clone();
    let front = |s: &Setup, i: usize| s.table.normals[i].x < -0.9 && s.table.points[i].x > 0.19;
    let covered = drawer.clone().filter(|&i| !shut.reachable[i]).count();
    // Shut, the drawer's walls inside the cabinet are covered and its front is not.
    assert!(covered > drawer.len() / 2, "{covered} of {}", drawer.len());
    assert!(drawer
        .clone()
        .filter(|&i| front(&shut, i))
        .all(|i| shut.reachable[i]));
    let open = setup(
        &model,
        &SpatialConfiguration {
            root_pose: Isometry3::identity(),
            values: vec![0.3],
        },
        0.5,
    );
    let covered_open = drawer.filter(|&i| !open.reachable[i]).count();
    assert!(covered_open < covered / 2, "{covered_open} vs {covered}");
}

#[test]
fn every_primitive_model_loads_samples_and_has_a_force_closure_grasp() {
    for (name, dim) in [
        ("box-lid.urdf", 7),
        ("pliers-3d.urdf", 7),
        ("door-handle.urdf", 8),
        ("drawer.urdf", 7),
        ("laptop.urdf", 7),
    ] {
        let model = spatial_model(name);
        assert_eq!(model.wrench_dim(), dim, "{name}");
        let s = setup(&model, &SpatialConfiguration::zero(&model), 0.5);
        for r in &s.samples.ranges {
            assert!(r.len() > 100, "{name}: {r:?}");
        }
        let (grasp, d) =
            random_fc_grasp(&model, &s, 1, 4000).unwrap_or_else(|| panic!("{name}: no FC grasp"));
        assert!(d.methods_agree(), "{name}");
        assert_eq!(d.method(), HullMethod::Qhull, "{name}");
        assert!(grasp.iter().all(|&i| s.reachable[i]));
        assert!(d.quality().unwrap() > 0.0);
    }
}

#[test]
fn bad_input_is_an_error_naming_the_element() {
    let zero = load_spatial_urdf_str(
        r#"<robot name="z"><link name="a"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
        <link name="b"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
        <joint name="bad" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/><limit lower="0" upper="1"/></joint></robot>"#,
        None,
        &LoadOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(zero, SpatialError::ZeroAxis { .. }), "{zero}");
    assert!(zero.to_string().contains("joint 'bad' (line 3)"), "{zero}");
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("m.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="m"><link name="a"><visual><geometry><mesh filename="gone.stl"/></geometry></visual></link></robot>"#,
    )
    .unwrap();
    let missing = load_spatial_urdf(&urdf, &LoadOptions::default()).unwrap_err();
    assert!(matches!(missing, SpatialError::Mesh { .. }), "{missing}");
    assert!(
        missing.to_string().contains("link 'a'") && missing.to_string().contains("gone.stl"),
        "{missing}"
    );
    // A mesh whose triangles are all degenerate: no surface.
    std::fs::write(
        dir.path().join("flat.obj"),
        "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n",
    )
    .unwrap();
    std::fs::write(
        &urdf,
        r#"<robot name="m"><link name="a"><visual><geometry><mesh filename="flat.obj"/></geometry></visual></link></robot>"#,
    )
    .unwrap();
    let flat = load_spatial_urdf(&urdf, &LoadOptions::default()).unwrap_err();
    assert!(matches!(flat, SpatialError::NoSurface { .. }), "{flat}");
    assert!(flat.to_string().contains("body 'a'"), "{flat}");
    assert!(matches!(
        FrictionPyramid::new(0.5, 2),
        Err(SpatialError::ConeEdges { edges: 2 })
    ));
    let looped = load_spatial_urdf_str(
        r#"<robot name="l"><link name="a"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
        <loop_joint name="close" type="revolute"><link1 link="a" xyz="0 0 0"/><link2 link="a" xyz="0 0 0"/><axis xyz="0 0 1"/></loop_joint></robot>"#,
        None,
        &LoadOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(looped, SpatialError::Unsupported { .. }),
        "{looped}"
    );
    assert!(
        looped.to_string().contains("loop_joint 'close'"),
        "{looped}"
    );
}

/// The PartNet-Mobility fixtures beside the checkout, or `None` (the test is then skipped in one
/// line; under CI a missing folder fails, as `common::fixture` does for the URDF fixtures).
fn partnet() -> Option<Vec<PathBuf>> {
    let dir = common::repo().join("../shared/fixtures/partnet");
    if !dir.is_dir() {
        assert!(
            std::env::var("CI").map_or(true, |v| v != "true"),
            "CI=true but the fixtures folder {} is missing",
            dir.display()
        );
        eprintln!("skipped: the PartNet-Mobility fixtures (../shared/fixtures/partnet beside the checkout) are not here");
        return None;
    }
    let mut found: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path().join("mobility.urdf"))
        .filter(|p| p.is_file())
        .collect();
    found.sort();
    Some(found)
}

#[test]
fn every_partnet_fixture_loads_and_samples() {
    let Some(files) = partnet() else { return };
    assert!(!files.is_empty());
    for path in files {
        let shown = path
            .parent()
            .and_then(Path::file_name)
            .unwrap()
            .to_string_lossy()
            .to_string();
        let model = load_spatial_urdf(&path, &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{shown}: {e}"));
        let s = setup(&model, &SpatialConfiguration::zero(&model), 0.5);
        let total: f64 = s.samples.area.iter().sum();
        let exact: f64 = model.bodies.iter().map(|b| b.area()).sum();
        assert!((total - exact).abs() < 1e-9 * exact, "{shown}");
        assert!(s.samples.ranges.iter().all(|r| !r.is_empty()), "{shown}");
        assert!(s.reachable.iter().any(|&r| r), "{shown}");
        assert_eq!(s.table.dim, 6 + model.joints.len(), "{shown}");
        // The default spacing keeps objects of many small parts (the camera's buttons) from
        // being sampled at their parts' scale (docs/spatial.md §6).
        assert!(
            s.samples.len() as f64 <= 2.0 * DEFAULT_SAMPLES_TOTAL,
            "{shown}: {}",
            s.samples.len()
        );
    }
}

/// docs/spatial.md §3, Claim 2: the inscribed pyramid's `Q` is below the finer pyramid's (whose
/// edges include its own), which is below the circumscribed pyramid's (`μ sec(π/m)`), and the
/// true cone's `Q` lies between the last two.
#[test]
fn the_inscribed_pyramid_bounds_the_cone_quality_from_below() {
    let model = load_str(
        r#"<robot name="brick"><link name="brick"><collision><geometry><box size="0.3 0.2 0.1"/></geometry></collision></link></robot>"#,
    );
    let samples = sample_surface(&model, None).unwrap();
    let posed = model.pose(&SpatialConfiguration::zero(&model)).unwrap();
    let map = WrenchMap::new(&posed, None).unwrap();
    let mu = 0.5;
    let circumscribed = mu / (std::f64::consts::PI / 6.0).cos();
    let table = |mu: f64, edges: usize| {
        PrimitiveTable::new(&map, &samples, &FrictionPyramid::new(mu, edges).unwrap())
    };
    let (inscribed, fine, outer) = (table(mu, 6), table(mu, 12), table(circumscribed, 6));
    let settings = ClosureSettings::default();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let mut compared = 0;
    for _ in 0..300 {
        let grasp: Vec<usize> = (0..3).map(|_| rng.random_range(0..samples.len())).collect();
        let q =
            |t: &PrimitiveTable| decide_grasp(t, &grasp, &settings, DEFAULT_MAX_FACETS).unwrap();
        let a = q(&inscribed);
        let Some(qa) = a.quality() else { continue };
        let (b, c) = (q(&fine), q(&outer));
        assert_eq!(b.method(), HullMethod::Qhull);
        let (qb, qc) = (b.quality().unwrap(), c.quality().unwrap());
        assert!(qa <= qb + 1e-12 && qb <= qc + 1e-12, "{qa} {qb} {qc}");
        assert!(qa < qc, "the circumscribed pyramid is strictly larger");
        compared += 1;
        if compared == 5 {
            break;
        }
    }
    assert!(compared > 0, "no force-closure grasp to compare");
}

/// docs/spatial.md §1: a geometry-less root carried by one moving joint is a floating base (the
/// object's own freedom), so the joint is dropped; with two moving children it is a body without
/// a surface, refused.
#[test]
fn a_geometry_less_root_on_one_moving_joint_is_a_floating_base() {
    let slide = |extra: &str| {
        format!(
            r#"<robot name="f"><link name="world"/>
        <link name="a"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
        <joint name="x" type="prismatic"><parent link="world"/><child link="a"/><axis xyz="1 0 0"/><limit lower="-1" upper="1"/></joint>
        {extra}</robot>"#
        )
    };
    let m = load_str(&slide(""));
    assert_eq!((m.bodies.len(), m.joints.len()), (1, 0));
    assert_eq!(m.floating_base, ["x"]);
    assert_eq!(m.bodies[0].name, "a");
    let two = load_spatial_urdf_str(
        &slide(
            r#"<link name="b"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
        <joint name="y" type="prismatic"><parent link="world"/><child link="b"/><axis xyz="0 1 0"/><limit lower="-1" upper="1"/></joint>"#,
        ),
        None,
        &LoadOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(two, SpatialError::NoSurface { .. }), "{two}");
    assert!(two.to_string().contains("body 'world'"), "{two}");
}

/// docs/spatial.md §7: a face that touches another body's face (a closed lid lying on its box)
/// is covered from both sides: no finger gets between them. The approach ray starts just behind
/// the sample, so the face it lies on is met at once.
#[test]
fn touching_faces_cover_each_other() {
    let model = spatial_model("box-lid.urdf");
    let shut = setup(&model, &SpatialConfiguration::zero(&model), 0.5);
    // The lid's underside (inward normal +z) lies on the box's top (inward normal −z).
    let underside: Vec<usize> = shut.samples.ranges[1]
        .clone()
        .filter(|&i| shut.table.normals[i].z > 0.9)
        .collect();
    let top: Vec<usize> = shut.samples.ranges[0]
        .clone()
        .filter(|&i| shut.table.normals[i].z < -0.9)
        .collect();
    assert!(!underside.is_empty() && !top.is_empty());
    let covered = |s: &[usize]| s.iter().filter(|&&i| !shut.reachable[i]).count();
    assert_eq!(covered(&underside), underside.len(), "the lid's underside");
    assert_eq!(covered(&top), top.len(), "the box's top");
    // Opened, both are reachable again.
    let open = setup(
        &model,
        &SpatialConfiguration {
            root_pose: Isometry3::identity(),
            values: vec![1.5],
        },
        0.5,
    );
    assert!(underside.iter().chain(&top).all(|&i| open.reachable[i]));
}
