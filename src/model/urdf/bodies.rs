//! The bodies: links merged across fixed joints, the root first, then one body for each moving
//! joint in parent-first order.

use super::axes::Axes;
use super::tree::{is_fixed, Tree};
use super::Builder;
use crate::math::{Point2, Point3};
use crate::model::{Body, Joint, ModelError, Plane};

/// The bodies and moving joints found so far.
pub(super) struct Assembly {
    /// The bodies, parents before children.
    pub(super) bodies: Vec<Body>,
    pub(super) joints: Vec<Joint>,
    /// The body of each link, once it has one.
    body_of: Vec<Option<usize>>,
    /// The geometry-less links the object hangs from: the root group and a dropped floating
    /// base. A moving joint out of them has no parent body.
    world_links: Vec<usize>,
    /// The joints of the dropped floating base, root side first.
    pub(super) floating: Vec<usize>,
    /// The link whose frame is the root body's: its torque reference without a joint.
    root_link: usize,
    /// What was dropped on the way (an environment above a floating base), one line each.
    pub(super) warnings: Vec<String>,
}

impl Assembly {
    /// The body link `l` belongs to, if any.
    pub(super) fn body_of_link(&self, l: usize) -> Option<usize> {
        self.body_of[l]
    }

    /// The root's torque reference: its proximal joint when attached to a world, else its frame
    /// origin.
    pub(super) fn root_reference(&self, tree: &Tree, plane: &Plane) -> Point2 {
        match self.bodies[0].joint {
            Some(j) => self.joints[j].anchor,
            None => plane.project_point(&Point3::from(
                tree.links[self.root_link].world.translation.vector,
            )),
        }
    }
}

impl Builder {
    /// The root body, when the root's fixed group has geometry or a planar floating base leads
    /// to a body; otherwise the root is a world and the first moving joint makes the root body.
    pub(super) fn root_body(&self, tree: &Tree, axes: &Axes) -> Result<Assembly, ModelError> {
        let mut found = Assembly {
            bodies: Vec::new(),
            joints: Vec::new(),
            body_of: vec![None; tree.links.len()],
            world_links: vec![],
            floating: vec![],
            root_link: tree.root,
            warnings: vec![],
        };
        let environment = self.group_has_geometry(tree, tree.root)
            && self
                .floating_base(&tree.fixed_group(tree.root), tree, axes)
                .is_some();
        if environment {
            // A fixed environment (a ground box) that a floating base rises from: the base is the
            // object's own planar freedom, so the environment goes with it.
            found.warnings.push(format!(
                "{}: link '{}' carries the object through a planar floating base; it is taken as the environment and dropped",
                self.file.display(),
                tree.link_name(tree.root)
            ));
        } else if self.group_has_geometry(tree, tree.root) {
            let body =
                self.new_body(tree, &axes.plane, &mut found.body_of, tree.root, None, None)?;
            found.bodies.push(body);
            return Ok(found);
        }
        found.world_links = tree.fixed_group(tree.root);
        let Some((chain, first)) = self.floating_base(&found.world_links, tree, axes) else {
            return Ok(found);
        };
        for &j in &chain[..chain.len() - 1] {
            found.world_links.extend(tree.fixed_group(tree.child_of(j)));
        }
        found.floating = chain;
        found.root_link = first;
        let body = self.new_body(tree, &axes.plane, &mut found.body_of, first, None, None)?;
        found.bodies.push(body);
        Ok(found)
    }

    /// A body for each moving joint, in parent-first link order, so that every body comes after
    /// its parent.
    pub(super) fn moving_bodies(
        &self,
        tree: &Tree,
        axes: &Axes,
        found: &mut Assembly,
    ) -> Result<(), ModelError> {
        for &l in &tree.order {
            for &j in &tree.links[l].child_joints {
                if is_fixed(&self.robot.joints[j]) || found.floating.contains(&j) {
                    continue;
                }
                self.attach_child(tree, axes, found, l, j)?;
            }
        }
        Ok(())
    }

    /// Moving joint `j` out of link `l`, and the body of its child.
    fn attach_child(
        &self,
        tree: &Tree,
        axes: &Axes,
        found: &mut Assembly,
        l: usize,
        j: usize,
    ) -> Result<(), ModelError> {
        let joint = &self.robot.joints[j];
        let jn = format!("joint '{}'", joint.name);
        let child = tree.child_of(j);
        let parent_body = self.parent_body(tree, found, l, &jn)?;
        let w = axes.world[j].expect("moving joints have an axis");
        let kind = self.joint_kind(&jn, joint, &w, &axes.plane)?;
        let limits = self.limits(&jn, joint)?;
        let anchor = axes
            .plane
            .project_point(&Point3::from(tree.links[child].world.translation.vector));
        let jidx = found.joints.len();
        found.joints.push(Joint {
            name: joint.name.clone(),
            kind,
            parent: parent_body,
            child: found.bodies.len(),
            anchor,
            limits,
        });
        let b = self.new_body(
            tree,
            &axes.plane,
            &mut found.body_of,
            child,
            parent_body,
            Some(jidx),
        )?;
        if let Some(p) = parent_body {
            let c = found.bodies.len();
            found.bodies[p].children.push(c);
        }
        found.bodies.push(b);
        Ok(())
    }

    /// The body of link `l`, the parent side of joint `jn`; `None` for a world link, which
    /// carries one object only.
    fn parent_body(
        &self,
        tree: &Tree,
        found: &Assembly,
        l: usize,
        jn: &str,
    ) -> Result<Option<usize>, ModelError> {
        if !found.world_links.contains(&l) {
            return match found.body_of[l] {
                Some(b) => Ok(Some(b)),
                None => Err(self.invalid(jn.to_string(), "parent body unknown")),
            };
        }
        if !found.bodies.is_empty() {
            return Err(self.invalid(
                jn.to_string(),
                format!(
                    "the geometry-less root '{}' holds two separate objects (also '{}'); analyse one object per file",
                    tree.link_name(tree.root),
                    found.bodies[0].name
                ),
            ));
        }
        Ok(None)
    }

    /// The body that link `first` starts: it and the links fixed to it, with their outlines.
    /// Marks those links as the new body's in `body_of`.
    fn new_body(
        &self,
        tree: &Tree,
        plane: &Plane,
        body_of: &mut [Option<usize>],
        first: usize,
        parent: Option<usize>,
        joint: Option<usize>,
    ) -> Result<Body, ModelError> {
        let id = body_of.iter().flatten().max().map_or(0, |m| m + 1);
        let mut shapes = Vec::new();
        let mut names = Vec::new();
        for l in tree.fixed_group(first) {
            body_of[l] = Some(id);
            let Some(link) = tree.links[l].link else {
                continue;
            };
            names.push(link.name.clone());
            shapes.extend(self.link_shapes(link, &tree.links[l].world, plane)?);
        }
        if shapes.is_empty() {
            return Err(self.no_outline(tree, first, &names));
        }
        Ok(Body {
            name: names.first().cloned().unwrap_or_default(),
            links: names,
            parent,
            joint,
            shapes,
            children: vec![],
        })
    }

    /// The error for a body without shapes, started by link `first`, of links `names`.
    fn no_outline(&self, tree: &Tree, first: usize, names: &[String]) -> ModelError {
        let reason = if names.iter().any(|n| self.zero_size_only.contains(n)) {
            "has no collision or visual geometry left (all of it has zero size), so its body has no outline"
        } else {
            "has no collision or visual geometry, so its body has no outline"
        };
        self.invalid(
            format!(
                "link '{}'",
                tree.links[first].link.map_or("?", |l| l.name.as_str())
            ),
            reason,
        )
    }

    /// The error for a file in which no link has geometry.
    pub(super) fn no_body(&self, tree: &Tree) -> ModelError {
        let mut zero: Vec<&String> = self.zero_size_only.iter().collect();
        zero.sort();
        let reason = match zero.first() {
            Some(z) => format!(
                "no link has geometry (the zero-size geometry of link '{z}' is not a shape): there is no body to grasp"
            ),
            None => "no link has geometry: there is no body to grasp".into(),
        };
        self.invalid(format!("link '{}'", tree.link_name(tree.root)), reason)
    }
}
