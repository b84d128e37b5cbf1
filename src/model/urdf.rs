//! URDF → [`PlanarModel`]: the plane, the tree of bodies, and the projected outlines.

use super::outline_file::{link_axes, sidecar_path, OutlineFile};
use super::{mesh, Body, Joint, JointKind, ModelError, PlanarModel, Plane, Shape};
use crate::math::{Isometry3, Point2, Point3, Real, Vector3};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// Options for [`load_urdf`] and [`load_urdf_str`].
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// Folders for `package://NAME/...` URIs, by package name (used to find mesh files; ROS is
    /// never asked).
    pub package_paths: BTreeMap<String, PathBuf>,
    /// An outline file ([`crate::model::OutlineFile`]) whose outlines replace the URDF geometry
    /// of the links it names. `None`: [`load_urdf`] uses `NAME.outlines.yaml` beside `NAME.urdf`
    /// when that file exists, and [`load_urdf_str`] uses none.
    pub outlines: Option<PathBuf>,
}

/// Why [`LoadOptions::add_package_path`] refused a folder.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PackagePathError {
    /// The package name is empty.
    #[error("the package name is empty")]
    EmptyName,
    /// The folder does not exist or is not a folder.
    #[error("'{}' is not a folder", .0.display())]
    NotAFolder(PathBuf),
}

impl LoadOptions {
    /// Points `package://NAME/...` URIs at the folder `dir`, which must exist: a mistyped folder
    /// is refused here rather than later as a missing mesh.
    pub fn add_package_path(
        &mut self,
        name: &str,
        dir: impl Into<PathBuf>,
    ) -> Result<(), PackagePathError> {
        let dir = dir.into();
        if name.is_empty() {
            return Err(PackagePathError::EmptyName);
        }
        if !dir.is_dir() {
            return Err(PackagePathError::NotAFolder(dir));
        }
        self.package_paths.insert(name.to_string(), dir);
        Ok(())
    }
}

/// How parallel two axes must be (|cos| of their angle) to count as parallel.
const PARALLEL_TOL: Real = 1e-6;

/// The largest URDF file accepted.
pub const MAX_URDF_BYTES: u64 = 16 << 20;

/// Loads a URDF file. See [`load_urdf_str`] for what is accepted.
///
/// Unless [`LoadOptions::outlines`] names an outline file, the sidecar `NAME.outlines.yaml` beside
/// `NAME.urdf` is used when it exists (see [`crate::model::sidecar_path`]).
pub fn load_urdf(path: &Path, options: &LoadOptions) -> Result<PlanarModel, ModelError> {
    let read_err = |reason: String| ModelError::Read {
        file: path.to_path_buf(),
        reason,
    };
    if path.is_dir() {
        return Err(read_err("is a directory".into()));
    }
    // A URDF describes links and joints, never bulk data (meshes live in their own files): a
    // file this large is a mistake, and refusing it bounds memory and time.
    let size = std::fs::metadata(path)
        .map_err(|e| read_err(e.to_string()))?
        .len();
    if size > MAX_URDF_BYTES {
        return Err(read_err(format!(
            "the file is {:.1} MiB; URDF files over {} MiB are refused",
            size as f64 / (1024.0 * 1024.0),
            MAX_URDF_BYTES >> 20
        )));
    }
    let bytes = std::fs::read(path).map_err(|e| read_err(e.to_string()))?;
    let text = String::from_utf8(bytes).map_err(|e| read_err(format!("not UTF-8 text ({e})")))?;
    let sidecar = sidecar_path(path);
    let discovered;
    let options = if options.outlines.is_none() && sidecar.is_file() {
        discovered = LoadOptions {
            outlines: Some(sidecar),
            ..options.clone()
        };
        &discovered
    } else {
        options
    };
    let mut model = load_urdf_str(&text, Some(path), options)?;
    model.source = Some(path.to_path_buf());
    Ok(model)
}

/// Loads a URDF document from text; `file` names it in messages and anchors relative paths.
///
/// The plane is the one normal to the hinge axes, which must all be parallel or antiparallel
/// (a missing `<axis>` is the URDF default `1 0 0`). Fixed joints merge links into one body; a
/// geometry-less root (such as `world`, declared or only referenced as a parent) is not a body.
/// Prismatic joints are accepted when they slide inside the plane. Outlines come from the outline
/// file of [`LoadOptions::outlines`] for the links it names, else from each link's `<collision>`
/// geometry, or `<visual>` when it has none. A `<mesh>` (STL or OBJ) contributes the convex hull
/// of its scaled vertices projected onto the plane; its file name is resolved relative to the
/// folder of `file` (the current folder without one), as a `file://` absolute path, or as
/// `package://NAME/rest` through [`LoadOptions::package_paths`].
pub fn load_urdf_str(
    text: &str,
    file: Option<&Path>,
    options: &LoadOptions,
) -> Result<PlanarModel, ModelError> {
    let base_dir = file
        .and_then(Path::parent)
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let file: PathBuf = file
        .map(Path::to_path_buf)
        .unwrap_or_else(|| "<memory>".into());
    let text = strip_declaration(text);
    if text.trim().is_empty() {
        return Err(ModelError::Xml {
            file,
            reason: "empty file".into(),
        });
    }
    let text = prescan(&text, &file)?;
    let robot = urdf_rs::read_from_string(&text).map_err(|e| ModelError::Urdf {
        file: file.clone(),
        reason: one_line(&e.to_string()),
    })?;
    let outlines = match &options.outlines {
        Some(path) => Some(OutlineFile::load(path)?),
        None => None,
    };
    let mut model = Builder {
        file,
        robot,
        base_dir,
        package_paths: options.package_paths.clone(),
        outlines,
    }
    .build()?;
    model.outline_file = options.outlines.clone();
    Ok(model)
}

/// Real files carry declarations such as `<?xml version="0.0"?>` that strict parsers refuse; the
/// declaration says nothing a URDF needs, so it is dropped (the text must be UTF-8 anyway).
fn strip_declaration(text: &str) -> String {
    let t = text.trim_start_matches('\u{feff}').trim_start();
    let t = match (t.starts_with("<?xml"), t.find("?>")) {
        (true, Some(end)) => &t[end + 2..],
        _ => t,
    };
    t.replace("\r\n", "\n")
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Checks what the URDF parser would silently accept or report without a position: XML syntax
/// (with line and column), the `<robot>` root, joint types, and closed loops, which chaingrasp
/// refuses rather than analysing the open chain that remains. Returns the text with the
/// `effort`/`velocity` attributes that real files omit from `<limit>` filled in (they play no part
/// in grasping, and the parser insists on them).
fn prescan(text: &str, file: &Path) -> Result<String, ModelError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| ModelError::Xml {
        file: file.to_path_buf(),
        reason: format!("not well-formed XML: {e}"),
    })?;
    // urdf-rs re-serializes the document through RustyXML, which panics on names with an empty
    // namespace prefix (`:name`) once a default namespace is declared; refuse them here.
    for node in doc.descendants().filter(|n| n.is_element()) {
        let start = node.range().start;
        if let Some(at) = empty_prefix_name(&text[start..]) {
            let pos = doc.text_pos_at(start + at);
            return Err(ModelError::Xml {
                file: file.to_path_buf(),
                reason: format!(
                    "a name with an empty namespace prefix (':…') at {}:{}",
                    pos.row, pos.col
                ),
            });
        }
    }
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(ModelError::Xml {
            file: file.to_path_buf(),
            reason: format!(
                "the root element is <{}>, not <robot>",
                root.tag_name().name()
            ),
        });
    }
    let mut inserts: Vec<(usize, &str)> = Vec::new();
    for node in root.children().filter(|n| n.is_element()) {
        let tag = node.tag_name().name();
        if tag == "joint" || tag == "link" {
            check_numbers(&doc, node, file)?;
        }
        if tag == "joint" {
            let name = node.attribute("name").unwrap_or("?");
            let line = doc.text_pos_at(node.range().start).row;
            let kind = node.attribute("type").unwrap_or("");
            match kind {
                "revolute" | "continuous" | "prismatic" | "fixed" => {}
                "ball" | "spherical" | "floating" | "planar" => {
                    return Err(ModelError::Unsupported {
                        file: file.to_path_buf(),
                        element: format!("joint '{name}' (line {line})"),
                        what: format!("joint type '{kind}'"),
                        hint: "; use revolute, continuous, prismatic or fixed joints".into(),
                    })
                }
                other => {
                    return Err(ModelError::Invalid {
                        file: file.to_path_buf(),
                        element: format!("joint '{name}' (line {line})"),
                        reason: format!("unknown joint type '{other}'"),
                    })
                }
            }
            for limit in node.children().filter(|c| c.has_tag_name("limit")) {
                let at = limit.range().start + "<limit".len();
                if limit.attribute("velocity").is_none() {
                    inserts.push((at, " velocity=\"inf\""));
                }
                if limit.attribute("effort").is_none() {
                    inserts.push((at, " effort=\"inf\""));
                }
            }
        }
        if tag == "loop_joint" || tag == "loop" {
            let pos = doc.text_pos_at(node.range().start);
            return Err(ModelError::Unsupported {
                file: file.to_path_buf(),
                element: format!(
                    "<{tag} name='{}'> (line {})",
                    node.attribute("name").unwrap_or("?"),
                    pos.row
                ),
                what: "a closed kinematic loop".into(),
                hint: "; chaingrasp analyses open trees only and will not drop the loop silently"
                    .into(),
            });
        }
    }
    let mut out = text.to_string();
    inserts.sort_by_key(|&(at, _)| std::cmp::Reverse(at));
    for (at, attr) in inserts {
        out.insert_str(at, attr);
    }
    Ok(out)
}

/// In a start tag (`text` begins with `<`), the offset of an element or attribute name that begins
/// with `:`, if any.
fn empty_prefix_name(text: &str) -> Option<usize> {
    let bytes = text.as_bytes();
    if bytes.get(1) == Some(&b':') {
        return Some(1);
    }
    let mut quote: Option<u8> = None;
    for (k, &b) in bytes.iter().enumerate().skip(1) {
        match quote {
            Some(q) if b == q => quote = None,
            Some(_) => {}
            None if b == b'"' || b == b'\'' => quote = Some(b),
            None if b == b'>' => return None,
            None if b == b':' && bytes[k - 1].is_ascii_whitespace() => return Some(k),
            None => {}
        }
    }
    None
}

/// The numeric attributes of a URDF, by element: a value that is not a list of numbers is named
/// with its element, attribute, owner and line (the URDF parser says only "invalid float").
const NUMERIC: &[(&str, &[&str])] = &[
    ("origin", &["xyz", "rpy"]),
    ("axis", &["xyz"]),
    ("limit", &["lower", "upper", "effort", "velocity"]),
    ("box", &["size"]),
    ("cylinder", &["radius", "length"]),
    ("capsule", &["radius", "length"]),
    ("sphere", &["radius"]),
    ("mesh", &["scale"]),
];

fn check_numbers(
    doc: &roxmltree::Document,
    owner: roxmltree::Node,
    file: &Path,
) -> Result<(), ModelError> {
    for node in owner.descendants().filter(|n| n.is_element()) {
        let tag = node.tag_name().name();
        let Some((_, attrs)) = NUMERIC.iter().find(|(t, _)| *t == tag) else {
            continue;
        };
        for attr in *attrs {
            let Some(value) = node.attribute(*attr) else {
                continue;
            };
            if let Some(bad) = value
                .split_whitespace()
                .find(|t| t.parse::<Real>().is_err())
            {
                let line = doc.text_pos_at(node.range().start).row;
                return Err(ModelError::Invalid {
                    file: file.to_path_buf(),
                    element: format!(
                        "{} '{}' (line {line})",
                        owner.tag_name().name(),
                        owner.attribute("name").unwrap_or("?")
                    ),
                    reason: format!("<{tag} {attr}=\"{value}\">: '{bad}' is not a number"),
                });
            }
        }
    }
    Ok(())
}

struct Builder {
    file: PathBuf,
    robot: urdf_rs::Robot,
    /// The folder relative mesh file names start from.
    base_dir: PathBuf,
    package_paths: BTreeMap<String, PathBuf>,
    outlines: Option<OutlineFile>,
}

/// What a URDF link is while the tree is built.
struct LinkInfo<'a> {
    link: Option<&'a urdf_rs::Link>,
    parent_joint: Option<usize>,
    child_joints: Vec<usize>,
    /// World transform at the zero configuration.
    world: Isometry3,
}

impl Builder {
    fn invalid(&self, element: String, reason: impl Into<String>) -> ModelError {
        ModelError::Invalid {
            file: self.file.clone(),
            element,
            reason: reason.into(),
        }
    }

    /// Whether a link has an outline: outlines from the outline file, or URDF geometry.
    fn has_geometry(&self, l: &urdf_rs::Link) -> bool {
        self.outlines
            .as_ref()
            .is_some_and(|o| o.get(&l.name).is_some())
            || !l.collision.is_empty()
            || !l.visual.is_empty()
    }

    fn build(self) -> Result<PlanarModel, ModelError> {
        let robot = &self.robot;
        if let Some(o) = &self.outlines {
            if let Some(l) = o
                .links()
                .iter()
                .find(|l| !robot.links.iter().any(|r| r.name == l.link))
            {
                return Err(o.unknown_link(l, &self.file));
            }
        }
        // Links by name; duplicates are errors.
        let mut index: HashMap<&str, usize> = HashMap::new();
        let mut links: Vec<LinkInfo> = Vec::new();
        for l in &robot.links {
            if index.insert(&l.name, links.len()).is_some() {
                return Err(self.invalid(format!("link '{}'", l.name), "declared twice"));
            }
            links.push(LinkInfo {
                link: Some(l),
                parent_joint: None,
                child_joints: vec![],
                world: Isometry3::identity(),
            });
        }
        let mut joint_names: HashMap<&str, usize> = HashMap::new();
        for (k, j) in robot.joints.iter().enumerate() {
            let jn = format!("joint '{}'", j.name);
            if joint_names.insert(&j.name, k).is_some() {
                return Err(self.invalid(jn, "declared twice"));
            }
            check_finite(&self, &jn, "origin", &j.origin.xyz.0)?;
            check_finite(&self, &jn, "origin rpy", &j.origin.rpy.0)?;
            let child = *index.get(j.child.link.as_str()).ok_or_else(|| {
                self.invalid(
                    jn.clone(),
                    format!("child link '{}' is not declared", j.child.link),
                )
            })?;
            let parent = match index.get(j.parent.link.as_str()) {
                Some(&p) => p,
                // A parent that is only referenced is a geometry-less world, as real files use
                // `world` without declaring it; any other name is a typo.
                None if j.parent.link == "world" => {
                    index.insert(&j.parent.link, links.len());
                    links.push(LinkInfo {
                        link: None,
                        parent_joint: None,
                        child_joints: vec![],
                        world: Isometry3::identity(),
                    });
                    links.len() - 1
                }
                None => {
                    return Err(self.invalid(
                        jn,
                        format!("parent link '{}' is not declared", j.parent.link),
                    ))
                }
            };
            if let Some(other) = links[child].parent_joint {
                return Err(self.invalid(
                    jn,
                    format!(
                        "link '{}' already has parent joint '{}' (a closed loop or two parents)",
                        j.child.link, robot.joints[other].name
                    ),
                ));
            }
            links[child].parent_joint = Some(k);
            links[parent].child_joints.push(k);
        }
        let roots: Vec<usize> = (0..links.len())
            .filter(|&l| links[l].parent_joint.is_none())
            .collect();
        let link_name = |l: usize| -> String {
            index
                .iter()
                .find(|(_, &v)| v == l)
                .map(|(k, _)| k.to_string())
                .unwrap_or_default()
        };
        let root = match roots.as_slice() {
            [r] => *r,
            [] if links.is_empty() => return Err(self.invalid("robot".into(), "has no links")),
            [] => {
                return Err(self.invalid(
                    "robot".into(),
                    "every link has a parent: the joints form a cycle",
                ))
            }
            [a, b, ..] => {
                return Err(self.invalid(
                    "robot".into(),
                    format!(
                        "two root links '{}' and '{}': the links do not form one tree",
                        link_name(*a),
                        link_name(*b)
                    ),
                ))
            }
        };
        // Zero-configuration world transforms, parents first; a cycle not through the root would
        // leave links unvisited.
        let mut order = vec![root];
        let mut k = 0;
        while k < order.len() {
            let l = order[k];
            for &j in &links[l].child_joints.clone() {
                let joint = &robot.joints[j];
                let c = index[joint.child.link.as_str()];
                links[c].world = links[l].world * pose(&joint.origin);
                order.push(c);
            }
            k += 1;
        }
        if order.len() != links.len() {
            let lost = (0..links.len()).find(|l| !order.contains(l)).unwrap_or(0);
            return Err(self.invalid(
                format!("link '{}'", link_name(lost)),
                "is on a cycle of joints",
            ));
        }

        // Joint kinds and the plane.
        let mut axis_world: Vec<Option<Vector3>> = vec![None; robot.joints.len()];
        let mut plane_axis: Option<(usize, Vector3)> = None;
        for (k, j) in robot.joints.iter().enumerate() {
            let jn = format!("joint '{}'", j.name);
            use urdf_rs::JointType as T;
            match j.joint_type {
                T::Fixed => continue,
                T::Floating | T::Planar | T::Spherical => {
                    let kind = match j.joint_type {
                        T::Floating => "floating",
                        T::Planar => "planar",
                        _ => "ball",
                    };
                    return Err(ModelError::Unsupported {
                        file: self.file.clone(),
                        element: jn,
                        what: format!("joint type '{kind}'"),
                        hint: "; use revolute, continuous, prismatic or fixed joints".into(),
                    });
                }
                T::Revolute | T::Continuous | T::Prismatic => {}
            }
            check_finite(&self, &jn, "axis", &j.axis.xyz.0)?;
            let a = Vector3::from(j.axis.xyz.0);
            if a.norm() < 1e-12 {
                return Err(self.invalid(jn, "has a zero-length <axis>"));
            }
            let child = index[j.child.link.as_str()];
            let w = links[child].world.rotation * a.normalize();
            axis_world[k] = Some(w);
            if !matches!(j.joint_type, T::Prismatic) {
                match plane_axis {
                    None => plane_axis = Some((k, w)),
                    Some((first, p)) => {
                        if (1.0 - p.dot(&w).abs()) > PARALLEL_TOL {
                            return Err(self.invalid(
                                jn,
                                format!(
                                    "axis {:?} (in the world frame) is not parallel to the axis {:?} of joint '{}': the mechanism is not planar",
                                    round3(&w), round3(&p), robot.joints[first].name
                                ),
                            ));
                        }
                    }
                }
            }
        }
        let plane = Plane::from_axis(&plane_axis.map(|(_, a)| a).unwrap_or_else(Vector3::z));

        // Bodies: the root's fixed-joint group, then each moving joint starts a new body.
        let mut body_of: Vec<Option<usize>> = vec![None; links.len()];
        let mut bodies: Vec<Body> = Vec::new();
        let mut joints: Vec<Joint> = Vec::new();
        let root_geometry = {
            // The root group: every link reachable from the root through fixed joints.
            let group = fixed_group(root, &links, robot, &index);
            group
                .iter()
                .any(|&l| links[l].link.is_some_and(|l| self.has_geometry(l)))
        };
        let mut world_links: Vec<usize> = vec![];
        if root_geometry {
            bodies.push(self.new_body(
                root,
                &links,
                robot,
                &index,
                &mut body_of,
                None,
                None,
                &plane,
            )?);
        } else {
            world_links = fixed_group(root, &links, robot, &index);
        }
        // Moving joints, in parent-first link order.
        for &l in &order {
            for &j in &links[l].child_joints {
                let joint = &robot.joints[j];
                if matches!(joint.joint_type, urdf_rs::JointType::Fixed) {
                    continue;
                }
                let jn = format!("joint '{}'", joint.name);
                let child = index[joint.child.link.as_str()];
                let parent_body = if world_links.contains(&l) {
                    None
                } else {
                    Some(
                        body_of[l]
                            .ok_or_else(|| self.invalid(jn.clone(), "parent body unknown"))?,
                    )
                };
                if parent_body.is_none() && !bodies.is_empty() {
                    return Err(self.invalid(
                        jn,
                        format!(
                            "the geometry-less root '{}' holds two separate objects (also '{}'); analyse one object per file",
                            link_name(root),
                            bodies[0].name
                        ),
                    ));
                }
                let w = axis_world[j].expect("moving joints have an axis");
                let kind = if matches!(joint.joint_type, urdf_rs::JointType::Prismatic) {
                    if w.dot(&plane.normal).abs() > PARALLEL_TOL {
                        return Err(ModelError::Unsupported {
                            file: self.file.clone(),
                            element: jn,
                            what: "a prismatic joint that slides out of the motion plane".into(),
                            hint: String::new(),
                        });
                    }
                    JointKind::Prismatic {
                        direction: plane.project_vector(&w).normalize(),
                    }
                } else {
                    JointKind::Revolute {
                        sense: w.dot(&plane.normal).signum(),
                    }
                };
                let limits = match joint.joint_type {
                    urdf_rs::JointType::Continuous => None,
                    _ => {
                        let (lo, hi) = (joint.limit.lower, joint.limit.upper);
                        if lo.is_nan() || hi.is_nan() {
                            return Err(self.invalid(jn, "limit is NaN"));
                        }
                        if lo > hi {
                            return Err(self.invalid(jn, format!("limit lower {lo} > upper {hi}")));
                        }
                        (lo < hi).then_some((lo, hi))
                    }
                };
                let anchor =
                    plane.project_point(&Point3::from(links[child].world.translation.vector));
                let jidx = joints.len();
                joints.push(Joint {
                    name: joint.name.clone(),
                    kind,
                    parent: parent_body,
                    child: bodies.len(),
                    anchor,
                    limits,
                });
                let b = self.new_body(
                    child,
                    &links,
                    robot,
                    &index,
                    &mut body_of,
                    parent_body,
                    Some(jidx),
                    &plane,
                )?;
                if let Some(p) = parent_body {
                    let c = bodies.len();
                    bodies[p].children.push(c);
                }
                bodies.push(b);
            }
        }
        if bodies.is_empty() {
            return Err(self.invalid(
                format!("link '{}'", link_name(root)),
                "no link has geometry: there is no body to grasp",
            ));
        }
        // The root's torque reference: its proximal joint when attached to a world, else its
        // frame origin.
        let root_reference = match bodies[0].joint {
            Some(j) => joints[j].anchor,
            None => plane.project_point(&Point3::from(links[root].world.translation.vector)),
        };
        Ok(PlanarModel {
            name: robot.name.clone(),
            source: None,
            plane,
            bodies,
            joints,
            root_reference,
            outline_file: None,
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn new_body(
        &self,
        first: usize,
        links: &[LinkInfo],
        robot: &urdf_rs::Robot,
        index: &HashMap<&str, usize>,
        body_of: &mut [Option<usize>],
        parent: Option<usize>,
        joint: Option<usize>,
        plane: &Plane,
    ) -> Result<Body, ModelError> {
        let group = fixed_group(first, links, robot, index);
        let id = body_of.iter().flatten().max().map_or(0, |m| m + 1);
        let mut shapes = Vec::new();
        let mut names = Vec::new();
        for &l in &group {
            body_of[l] = Some(id);
            let Some(link) = links[l].link else { continue };
            names.push(link.name.clone());
            let ln = format!("link '{}'", link.name);
            if let Some(o) = self.outlines.as_ref().and_then(|o| o.get(&link.name)) {
                let world = &links[l].world;
                let (a, b) = link_axes(&(world.rotation.inverse() * plane.normal));
                let map =
                    |p: &Point2| plane.project_point(&(world * Point3::from(a * p.x + b * p.y)));
                shapes.extend(o.shapes.iter().map(|s| place(s, &map)));
                continue;
            }
            let geoms: Vec<(&urdf_rs::Pose, &urdf_rs::Geometry)> = if link.collision.is_empty() {
                link.visual
                    .iter()
                    .map(|v| (&v.origin, &v.geometry))
                    .collect()
            } else {
                link.collision
                    .iter()
                    .map(|c| (&c.origin, &c.geometry))
                    .collect()
            };
            for (origin, geom) in geoms {
                check_finite(self, &ln, "geometry origin", &origin.xyz.0)?;
                check_finite(self, &ln, "geometry origin rpy", &origin.rpy.0)?;
                let t = links[l].world * pose(origin);
                shapes.push(self.project(&link.name, &t, geom, plane)?);
            }
        }
        let name = names.first().cloned().unwrap_or_default();
        if shapes.is_empty() {
            return Err(self.invalid(
                format!(
                    "link '{}'",
                    links[first].link.map_or("?", |l| l.name.as_str())
                ),
                "has no collision or visual geometry, so its body has no outline",
            ));
        }
        Ok(Body {
            name,
            links: names,
            parent,
            joint,
            shapes,
            children: vec![],
        })
    }

    /// The outline of one URDF geometry of link `link` projected onto the plane.
    fn project(
        &self,
        link: &str,
        t: &Isometry3,
        geom: &urdf_rs::Geometry,
        plane: &Plane,
    ) -> Result<Shape, ModelError> {
        use urdf_rs::Geometry as G;
        let ln = &format!("link '{link}'");
        let positive = |what: &str, v: Real| -> Result<Real, ModelError> {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(self.invalid(
                    ln.to_string(),
                    format!("{what} must be positive and finite, got {v}"),
                ))
            }
        };
        let center = plane.project_point(&Point3::from(t.translation.vector));
        let axis = t.rotation * Vector3::z();
        let normal_aligned = (1.0 - axis.dot(&plane.normal).abs()) < PARALLEL_TOL;
        match geom {
            G::Box { size } => {
                let s: Vec<Real> = size
                    .0
                    .iter()
                    .map(|&v| positive("box size", v))
                    .collect::<Result<_, _>>()?;
                let mut corners = Vec::with_capacity(8);
                for k in 0..8 {
                    let c = Vector3::new(
                        if k & 1 == 0 { -0.5 } else { 0.5 } * s[0],
                        if k & 2 == 0 { -0.5 } else { 0.5 } * s[1],
                        if k & 4 == 0 { -0.5 } else { 0.5 } * s[2],
                    );
                    corners.push(plane.project_point(&(t * Point3::from(c))));
                }
                self.hull_polygon(ln, corners)
            }
            G::Cylinder { radius, length } => {
                let r = positive("cylinder radius", *radius)?;
                let l = positive("cylinder length", *length)?;
                if normal_aligned {
                    return Ok(Shape::Circle { center, radius: r });
                }
                // The projection of a cylinder is the hull of its two projected rims.
                let mut pts = Vec::new();
                for end in [-0.5 * l, 0.5 * l] {
                    for k in 0..64 {
                        let phi = 2.0 * std::f64::consts::PI * k as Real / 64.0;
                        let c = Point3::new(r * phi.cos(), r * phi.sin(), end);
                        pts.push(plane.project_point(&(t * c)));
                    }
                }
                self.hull_polygon(ln, pts)
            }
            G::Capsule { radius, length } => {
                let r = positive("capsule radius", *radius)?;
                let l = positive("capsule length", *length)?;
                if normal_aligned {
                    return Ok(Shape::Circle { center, radius: r });
                }
                let a = plane.project_point(&(t * Point3::new(0.0, 0.0, -0.5 * l)));
                let b = plane.project_point(&(t * Point3::new(0.0, 0.0, 0.5 * l)));
                Ok(Shape::Stadium { a, b, radius: r })
            }
            G::Sphere { radius } => Ok(Shape::Circle {
                center,
                radius: positive("sphere radius", *radius)?,
            }),
            G::Mesh { filename, scale } => {
                let mesh_err = |reason: String| ModelError::Mesh {
                    file: self.file.clone(),
                    link: link.to_string(),
                    uri: filename.clone(),
                    reason,
                };
                let s = scale.as_ref().map_or([1.0; 3], |s| s.0);
                if !s.iter().all(|v| v.is_finite()) {
                    return Err(mesh_err(format!("scale {s:?} has a non-finite value")));
                }
                let path = mesh::resolve(filename, &self.base_dir, &self.package_paths)
                    .map_err(mesh_err)?;
                let vertices = mesh::load_vertices(&path).map_err(mesh_err)?;
                let pts: Vec<Point2> = vertices
                    .iter()
                    .map(|v| {
                        let p = Point3::new(v.x * s[0], v.y * s[1], v.z * s[2]);
                        plane.project_point(&(t * p))
                    })
                    .collect();
                self.hull_polygon(ln, pts).map_err(|_| {
                    mesh_err(format!(
                        "{}: the mesh projects to a shape of zero area in the motion plane",
                        path.display()
                    ))
                })
            }
        }
    }

    fn hull_polygon(&self, ln: &str, pts: Vec<Point2>) -> Result<Shape, ModelError> {
        // parry's hull panics on coincident or collinear points, so those are refused first.
        if !spans_area(&pts) {
            return Err(self.invalid(
                ln.to_string(),
                "geometry projects to a shape of zero area in the motion plane",
            ));
        }
        let hull = parry2d_f64::transformation::convex_hull(&pts);
        let poly = Shape::polygon(hull);
        match &poly {
            Shape::Polygon { vertices }
                if vertices.len() >= 3 && super::shape::signed_area(vertices) > 0.0 =>
            {
                Ok(poly)
            }
            _ => Err(self.invalid(
                ln.to_string(),
                "geometry projects to a shape of zero area in the motion plane",
            )),
        }
    }
}

/// `first` and every link reachable from it through fixed joints.
fn fixed_group(
    first: usize,
    links: &[LinkInfo],
    robot: &urdf_rs::Robot,
    index: &HashMap<&str, usize>,
) -> Vec<usize> {
    let mut group = vec![first];
    let mut k = 0;
    while k < group.len() {
        for &j in &links[group[k]].child_joints {
            if matches!(robot.joints[j].joint_type, urdf_rs::JointType::Fixed) {
                group.push(index[robot.joints[j].child.link.as_str()]);
            }
        }
        k += 1;
    }
    group
}

/// An outline moved from outline coordinates to plane coordinates by `map`, a rigid motion of
/// the plane (possibly a reflection, which [`Shape::polygon`] turns back counter-clockwise).
fn place(shape: &Shape, map: &impl Fn(&Point2) -> Point2) -> Shape {
    match shape {
        Shape::Polygon { vertices } => Shape::polygon(vertices.iter().map(map).collect()),
        Shape::Circle { center, radius } => Shape::Circle {
            center: map(center),
            radius: *radius,
        },
        Shape::Stadium { a, b, radius } => Shape::Stadium {
            a: map(a),
            b: map(b),
            radius: *radius,
        },
    }
}

/// Whether finite points enclose a positive area, relative to their extent (not all coincident or
/// on one line).
fn spans_area(pts: &[Point2]) -> bool {
    let Some(p0) = pts.first() else { return false };
    if pts.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return false;
    }
    let Some(p1) = pts
        .iter()
        .max_by(|a, b| (*a - p0).norm().total_cmp(&(*b - p0).norm()))
    else {
        return false;
    };
    let e = p1 - p0;
    let len = e.norm();
    let scale = 1.0 + p0.coords.norm();
    if len.is_nan() || len <= 1e-12 * scale {
        return false;
    }
    let width = pts
        .iter()
        .map(|p| crate::math::cross(&e, &(p - p0)).abs() / len)
        .fold(0.0, Real::max);
    width > 1e-12 * scale
}

fn pose(p: &urdf_rs::Pose) -> Isometry3 {
    let [x, y, z] = p.xyz.0;
    let [r, pi, yaw] = p.rpy.0;
    Isometry3::from_parts(
        nalgebra::Translation3::new(x, y, z),
        nalgebra::UnitQuaternion::from_euler_angles(r, pi, yaw),
    )
}

fn check_finite(b: &Builder, element: &str, what: &str, v: &[Real]) -> Result<(), ModelError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(b.invalid(
            element.to_string(),
            format!("{what} has a non-finite value {v:?}"),
        ))
    }
}

fn round3(v: &Vector3) -> [Real; 3] {
    [v.x, v.y, v.z].map(|c| (c * 1000.0).round() / 1000.0 + 0.0)
}
