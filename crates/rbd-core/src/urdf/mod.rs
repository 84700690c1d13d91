//! URDF → [`Model`]: read the text into `urdf-rs`'s types, validate every number and name,
//! merge fixed joints.
//!
//! The text is read once, token by token, by a reader of our own ([`read_robot`]): `lexer`
//! splits it exactly where RustyXML 0.3 (the XML parser under `urdf-rs`) does, `check` holds
//! what `urdf-rs` asks of each element, and `read` walks the tokens, refusing what is wrong
//! with the link or joint at fault named, and fills an [`urdf_rs::Robot`], the
//! ecosystem's type for a parsed URDF, with the values `urdf_rs::read_from_string` would give.
//! It refuses nesting deeper than [`MAX_XML_DEPTH`], a root other than `<robot>`, content
//! after `</robot>`, numbers that do not parse (`urdf-rs` silently drops the words it cannot
//! parse from `xyz="1 junk 0 0"`), missing required attributes and children, unknown joint
//! types, and a field given twice (two `<origin>` in one joint: `urdf-rs` refuses that too,
//! and no reader can know which one is meant). Only what the engine uses is kept: robot name
//! and version, links with their `<inertial>`, joints with everything `urdf-rs` reads of them;
//! `visual`, `collision` and `materials` stay empty, as the engine ignores them (their elements
//! are still checked the way `urdf-rs` checks them). `urdf-rs`'s own parser is no longer on
//! the load path: it parses with RustyXML, re-serialises the tree and parses it again with
//! serde-xml-rs, which took three quarters of the time to load a 10,000-link chain. It stays
//! the oracle of the tests (`tests/urdf_oracle.rs`, `tests/urdf_fuzz.rs`), which compare the
//! two field by field; docs/urdf-support.md lists where they differ on purpose.
//!
//! Fixed joints do not make bodies: the child link is welded to the parent's body, its inertia
//! transformed into the body frame and summed, and it survives as a named [`Frame`]. The tree is
//! walked depth-first with children in file order, without recursion, so a 10,000-link chain
//! loads as easily as a 7-link arm.

mod check;
mod lexer;
mod read;
mod validate;

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};

use crate::error::{UrdfError, UrdfErrorKind, Warning};
use crate::model::{DEFAULT_GRAVITY, Frame, Joint, JointKind, Model};
use crate::spatial::{Inertia, Pose};

use validate::{link_inertia, movable_joint, pose};

/// XML nesting accepted (`urdf-rs`, the test oracle, recurses; a URDF needs about 5 levels).
pub const MAX_XML_DEPTH: usize = 64;
/// Links accepted in one URDF.
pub const MAX_LINKS: usize = 100_000;
/// Largest magnitude accepted for an `<origin xyz>` coordinate, m. The spatial algebra carries
/// terms of size m·d² for an offset d, so at d = 1e9 m the rounding of those terms swamps the
/// inertia of a metre-sized arm and M comes out wrong without any error; at 1e4 m (no machine
/// comes near it) the loss is about 1e-8 of such an arm's inertia.
pub const MAX_LENGTH: f64 = 1e4;
/// Largest magnitude accepted for a mass (kg) or an inertia component (kg·m²). Beyond it, M,
/// RNEA and ABA of a long chain can overflow to ∞ or NaN.
pub const MAX_MAGNITUDE: f64 = 1e9;

impl Model {
    /// Loads a URDF file. Errors name the file and the element at fault.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Model, UrdfError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| UrdfError {
            file: file.clone(),
            kind: UrdfErrorKind::Io(e),
        })?;
        let text = String::from_utf8(bytes).map_err(|e| UrdfError {
            file: file.clone(),
            kind: UrdfErrorKind::Parse(format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            )),
        })?;
        build(&text).map_err(|kind| UrdfError { file, kind })
    }

    /// Loads a URDF document held in memory; errors name the file as `<string>`.
    pub fn from_urdf_str(text: &str) -> Result<Model, UrdfError> {
        build(text).map_err(|kind| UrdfError {
            file: "<string>".to_owned(),
            kind,
        })
    }
}

/// Reads a URDF document into `urdf-rs`'s [`Robot`](urdf_rs::Robot), the form a [`Model`] is
/// built from, with the checks of the loader: what `urdf_rs::read_from_string` would give for
/// every field the engine uses, in one pass and without `urdf-rs`'s parser. `visual`,
/// `collision` and `materials` are left empty (their elements are checked, not kept); see
/// docs/urdf-support.md for where the two differ.
pub fn read_robot(text: &str) -> Result<urdf_rs::Robot, UrdfErrorKind> {
    read::read_document(text)
}

fn build(text: &str) -> Result<Model, UrdfErrorKind> {
    let robot = read_robot(text)?;
    if robot.links.is_empty() {
        return Err(UrdfErrorKind::NoLinks);
    }
    if robot.links.len() > MAX_LINKS {
        return Err(UrdfErrorKind::TooManyLinks {
            found: robot.links.len(),
            limit: MAX_LINKS,
        });
    }
    let mut warnings = Vec::new();

    // Names: unique links and joints, every joint between two existing links, one parent each.
    let mut link_index = HashMap::with_capacity(robot.links.len());
    for (i, link) in robot.links.iter().enumerate() {
        if link_index.insert(link.name.as_str(), i).is_some() {
            return Err(UrdfErrorKind::DuplicateLink(link.name.clone()));
        }
    }
    let mut joint_names = HashMap::with_capacity(robot.joints.len());
    for joint in &robot.joints {
        if joint_names.insert(joint.name.as_str(), ()).is_some() {
            return Err(UrdfErrorKind::DuplicateJoint(joint.name.clone()));
        }
    }
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    for (j, joint) in robot.joints.iter().enumerate() {
        let find = |link: &str, role| {
            link_index
                .get(link)
                .copied()
                .ok_or_else(|| UrdfErrorKind::UnknownLink {
                    joint: joint.name.clone(),
                    role,
                    link: link.to_owned(),
                })
        };
        let parent = find(&joint.parent.link, "parent")?;
        let child = find(&joint.child.link, "child")?;
        if let Some(first) = parent_joint[child] {
            return Err(UrdfErrorKind::TwoParents {
                link: joint.child.link.clone(),
                first: robot.joints[first].name.clone(),
                second: joint.name.clone(),
            });
        }
        parent_joint[child] = Some(j);
        child_joints[parent].push(j);
    }
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    let root = match roots.as_slice() {
        [] => return Err(UrdfErrorKind::Cycle(robot.links[0].name.clone())),
        [root] => *root,
        _ => {
            return Err(UrdfErrorKind::MultipleRoots(
                roots.iter().map(|&l| robot.links[l].name.clone()).collect(),
            ));
        }
    };

    // Every joint and link: numbers finite, types supported, inertias physical.
    let mut link_inertias = Vec::with_capacity(robot.links.len());
    for link in &robot.links {
        link_inertias.push(link_inertia(link, &mut warnings)?);
    }
    let mut joint_origins = Vec::with_capacity(robot.joints.len());
    let mut movable: Vec<Option<Joint>> = Vec::with_capacity(robot.joints.len());
    for joint in &robot.joints {
        joint_origins.push(pose(
            &joint.origin,
            &format!("joint '{}' <origin", joint.name),
        )?);
        movable.push(movable_joint(joint, &joint_names, &mut warnings)?);
    }

    // Depth-first walk from the root, children in file order; fixed joints weld links together.
    let mut model = Model {
        name: robot.name.clone(),
        parents: vec![0],
        joint_placements: vec![Pose::IDENTITY],
        kinds: vec![JointKind::Revolute],
        inertias: vec![Inertia::ZERO],
        joints: Vec::new(),
        frames: Vec::with_capacity(robot.links.len()),
        gravity: DEFAULT_GRAVITY,
        warnings: Vec::new(),
    };
    let mut visited = vec![false; robot.links.len()];
    // Stack of joints still to walk: (joint, body of its parent link, parent link in that body).
    let mut stack: Vec<(usize, usize, Pose)> = Vec::new();
    let mut visit_link = |model: &mut Model,
                          stack: &mut Vec<(usize, usize, Pose)>,
                          link: usize,
                          body: usize,
                          placement: Pose| {
        visited[link] = true;
        model.frames.push(Frame {
            name: robot.links[link].name.clone(),
            body,
            placement,
        });
        if body != 0 {
            model.inertias[body] += link_inertias[link].transformed_by(&placement);
        }
        for &j in child_joints[link].iter().rev() {
            stack.push((j, body, placement));
        }
    };
    visit_link(&mut model, &mut stack, root, 0, Pose::IDENTITY);
    while let Some((j, parent_body, parent_placement)) = stack.pop() {
        let child = link_index[robot.joints[j].child.link.as_str()];
        let joint_frame = parent_placement.compose(&joint_origins[j]);
        match movable[j].take() {
            None => visit_link(&mut model, &mut stack, child, parent_body, joint_frame),
            Some(joint) => {
                // The body frame is the joint frame turned so that its z axis is the joint
                // axis: every joint then moves about (or along) local z, and the child link
                // sits in its body at the constant inverse turn (identity when the URDF axis
                // is already z).
                let align = Pose::new(rotation_z_to(&joint.axis), Vector3::zeros());
                let body = model.parents.len();
                model.parents.push(parent_body);
                model.joint_placements.push(joint_frame.compose(&align));
                model.kinds.push(joint.kind);
                model.inertias.push(Inertia::ZERO);
                model.joints.push(joint);
                visit_link(&mut model, &mut stack, child, body, align.inverse());
            }
        }
    }
    if let Some(l) = visited.iter().position(|v| !v) {
        return Err(UrdfErrorKind::Cycle(robot.links[l].name.clone()));
    }

    // A joint whose whole subtree has no inertia gives M a zero row.
    for j in model.joints_without_inertia() {
        warnings.push(Warning::MasslessBody {
            joint: model.joints[j].name.clone(),
            link: model.joints[j].child_link.clone(),
        });
    }
    model.warnings = warnings;
    Ok(model)
}

/// A rotation taking the z axis onto the unit vector `axis`, orthonormal to rounding.
fn rotation_z_to(axis: &Vector3<f64>) -> Matrix3<f64> {
    // R = I + [w]× + [w]×² / (1 + c), w = z × axis, c = z · axis: the smallest turn, accurate
    // while c ≥ 0. For an axis in the lower half, turn half a turn about x first (F z = −z)
    // and take the smallest turn onto Fᵀ axis, whose z component is then −c > 0.
    let smallest = |a: &Vector3<f64>| {
        let k = crate::spatial::skew(&Vector3::z().cross(a));
        Matrix3::identity() + k + k * k / (1.0 + a.z)
    };
    if axis.z >= 0.0 {
        smallest(axis)
    } else {
        let flip = Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);
        flip * smallest(&Vector3::new(axis.x, -axis.y, -axis.z))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_alignment_is_orthonormal_and_exact() {
        for axis in [
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [0.01, 0.002, -1.0],
            [1e-9, 0.0, -1.0],
            [1.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.3, -0.4, 0.5],
            [-0.3, 0.4, -0.5],
        ] {
            let a = Vector3::from(axis).normalize();
            let r = rotation_z_to(&a);
            assert!(
                (r.transpose() * r - Matrix3::identity()).norm() < 4e-16,
                "{axis:?}"
            );
            assert!((r * Vector3::z() - a).norm() < 4e-16, "{axis:?}");
            assert!((r.determinant() - 1.0).abs() < 4e-16, "{axis:?}");
        }
    }
}
