//! What real URDF files do, each in a small document: all of it loads, or is refused clearly.
use chaingrasp::model::{load_urdf_str, LoadOptions, PlanarModel};

fn load(text: &str) -> Result<PlanarModel, String> {
    load_urdf_str(text, Some("quirk.urdf".as_ref()), &LoadOptions::default())
        .map_err(|e| e.to_string())
}

const LINKS: &str = r#"
  <link name="a"><collision><geometry><box size="0.2 0.05 0.05"/></geometry></collision></link>
  <link name="b"><collision><origin xyz="0.1 0 0"/><geometry><box size="0.2 0.05 0.05"/></geometry></collision></link>"#;

fn robot(header: &str, body: &str) -> String {
    format!("{header}<robot name=\"r\"{}>{body}</robot>", "")
}

fn hinge(limit: &str) -> String {
    format!(
        r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.1 0 0"/><axis xyz="0 0 1"/>{limit}</joint>"#
    )
}

#[test]
fn default_namespace_and_odd_declaration_load() {
    let t = format!("<?xml version=\"0.0\" ?>\n<robot name=\"r\" xmlns=\"https://drake.mit.edu\" xmlns:drake=\"http://drake.mit.edu\">{LINKS}{}</robot>", hinge(r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#));
    let m = load(&t).unwrap();
    assert_eq!(m.body_count(), 2);
}

#[test]
fn unknown_elements_and_joints_before_links_load() {
    let body = format!(
        "{}<gazebo reference=\"a\"><material>Gazebo/Red</material></gazebo><transmission name=\"t\"><type>x</type></transmission><frame name=\"f\" link=\"a\" xyz=\"0 0 0\"/>{LINKS}",
        hinge(r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#)
    );
    assert_eq!(load(&robot("", &body)).unwrap().body_count(), 2);
}

#[test]
fn crlf_line_endings_load() {
    let t = robot(
        "",
        &format!(
            "{LINKS}{}",
            hinge(r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#)
        ),
    )
    .replace('\n', "\r\n");
    assert_eq!(load(&t).unwrap().body_count(), 2);
}

#[test]
fn infinite_limits_and_limits_without_effort_or_velocity_load() {
    let m = load(&robot(
        "",
        &format!("{LINKS}{}", hinge(r#"<limit lower="-Inf" upper="inf"/>"#)),
    ))
    .unwrap();
    assert_eq!(
        m.joints()[0].limits,
        Some((f64::NEG_INFINITY, f64::INFINITY))
    );
    let m = load(&robot(
        "",
        &format!("{LINKS}{}", hinge(r#"<limit lower="-0.5" upper="0.5"/>"#)),
    ))
    .unwrap();
    assert_eq!(m.joints()[0].limits, Some((-0.5, 0.5)));
}

#[test]
fn world_only_referenced_is_not_a_body() {
    let body = format!(
        r#"{LINKS}<joint name="pin" type="continuous"><parent link="world"/><child link="a"/><axis xyz="0 0 1"/></joint>{}"#,
        hinge(r#"<limit lower="-1" upper="1"/>"#)
    );
    let m = load(&robot("", &body)).unwrap();
    assert_eq!(m.body_count(), 2);
    assert_eq!(m.bodies()[0].joint, Some(0));
    assert_eq!(m.joints()[0].parent, None);
}

#[test]
fn refusals_name_the_element() {
    let cases = [
        (format!(r#"{LINKS}{}<loop_joint name="close" type="continuous"/>"#, hinge("")), "loop"),
        (format!(r#"{LINKS}<joint name="j" type="revolute"><parent link="a"/><child link="ghost"/></joint>"#), "ghost"),
        (format!(r#"{LINKS}<joint name="j" type="ball"><parent link="a"/><child link="b"/></joint>"#), "joint 'j'"),
        (format!(r#"{LINKS}<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/></joint>"#), "zero-length"),
        (format!(r#"{LINKS}<link name="a"/>{}"#, hinge("")), "declared twice"),
        (LINKS.to_string(), "two root links"),
        (r#"<link name="m"><collision><geometry><mesh filename="package://p/m.stl"/></geometry></collision></link>"#.to_string(), "mesh"),
        (r#"<link name="z"><collision><geometry><sphere radius="0"/></geometry></collision></link>"#.to_string(), "radius"),
        (r#"<link name="z"><collision><geometry><box size="1 -1 1"/></geometry></collision></link>"#.to_string(), "box"),
        (format!(r#"{LINKS}<joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="nan 0 0"/></joint>"#), "joint 'j'"),
    ];
    for (body, needle) in cases {
        let e = load(&robot("", &body)).unwrap_err();
        assert!(e.starts_with("quirk.urdf"), "{e}");
        assert!(e.contains(needle), "expected '{needle}' in: {e}");
    }
    for text in [
        "",
        "not xml",
        "<robot name='r'><link name='a'>",
        "<notrobot/>",
    ] {
        let e = load(text).unwrap_err();
        assert!(e.starts_with("quirk.urdf"), "{e}");
    }
}
