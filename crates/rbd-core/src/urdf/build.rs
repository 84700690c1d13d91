//! The parsed [`urdf_rs::Robot`] → [`Model`]: names and tree checked, every link and joint
//! validated, then a depth-first walk that makes a body of every moving joint and welds the
//! links of fixed joints into their parent's body.

use std::collections::HashMap;

use nalgebra::{Matrix3, Vector3};

use super::errors::Errors;
use super::options::{JointOrder, LoadOptions, MAX_LINKS};
use super::parse::{Parsed, parse_urdf};
use super::validate::{link_inertia, movable_joint, pose};
use crate::error::{UrdfErrorKind, Warning};
use crate::model::{DEFAULT_GRAVITY, Frame, Joint, JointKind, JointLimits, Model};
use crate::spatial::{Inertia, Pose};

/// Index of each name; the names given more than once.
fn index<'r>(names: impl Iterator<Item = &'r str>) -> (HashMap<&'r str, usize>, Vec<&'r str>) {
    let mut index = HashMap::new();
    let mut repeated = Vec::new();
    for (i, name) in names.enumerate() {
        if index.insert(name, i).is_some() {
            repeated.push(name);
        }
    }
    (index, repeated)
}

/// The kinematic tree of a robot whose names are consistent.
struct Tree<'r> {
    /// Index of each link by name.
    link_index: HashMap<&'r str, usize>,
    /// The root link.
    root: usize,
    /// Per link, the joints whose parent it is, in walking order.
    child_joints: Vec<Vec<usize>>,
    /// Per link, whether it is welded to the root by fixed joints alone.
    welded_to_base: Vec<bool>,
}

pub(super) fn build(text: &str, options: LoadOptions) -> Result<Model, Errors> {
    let mut errors = Errors::default();
    let Some(parsed) = parse_urdf(text, &mut errors) else {
        return Err(errors);
    };
    let robot = &parsed.robot;
    if robot.links.is_empty() && errors.is_empty() {
        errors.push(UrdfErrorKind::NoLinks);
    }
    if robot.links.len() > MAX_LINKS {
        errors.push(UrdfErrorKind::TooManyLinks {
            found: robot.links.len(),
            limit: MAX_LINKS,
        });
        return Err(errors);
    }
    let (link_index, repeated_links) = index(robot.links.iter().map(|l| l.name.as_str()));
    let (joint_index, repeated_joints) = index(robot.joints.iter().map(|j| j.name.as_str()));
    // The tree only when every name was read: a joint that lost its <child> to an error
    // would make its link a second root, an error that is not the file's.
    let tree = if errors.is_empty() {
        let repeated = (repeated_links, repeated_joints);
        tree(robot, link_index, repeated, options, &mut errors)
    } else {
        None
    };
    let mut warnings = Vec::new();
    let (link_inertias, joints) = validate(
        &parsed,
        tree.as_ref(),
        &joint_index,
        &mut errors,
        &mut warnings,
    );
    let Some(tree) = tree.filter(|_| errors.is_empty()) else {
        return Err(errors);
    };
    let mut model = walk(robot, &tree, &link_inertias, joints, options.floating_base);

    // A joint whose whole subtree has no inertia gives M a zero row.
    for j in model.joints_without_inertia() {
        let joint = &model.joints[j];
        warnings.push(Warning::MasslessBody {
            joints: vec![(joint.name.clone(), joint.child_link.clone())],
        });
    }
    model.warnings = Warning::grouped(warnings);
    Ok(model)
}

/// Unique names, every joint between two existing links, one parent per link, one root, no
/// cycle; each fault found is kept, and `None` returned if there was one.
fn tree<'r>(
    robot: &'r urdf_rs::Robot,
    link_index: HashMap<&'r str, usize>,
    (repeated_links, repeated_joints): (Vec<&str>, Vec<&str>),
    options: LoadOptions,
    errors: &mut Errors,
) -> Option<Tree<'r>> {
    let before = errors.count();
    for link in repeated_links {
        errors.push(UrdfErrorKind::DuplicateLink(link.to_owned()));
    }
    for joint in repeated_joints {
        errors.push(UrdfErrorKind::DuplicateJoint(joint.to_owned()));
    }
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    for (j, joint) in robot.joints.iter().enumerate() {
        let mut find = |link: &str, role| {
            let found = link_index.get(link).copied();
            if found.is_none() {
                errors.push(UrdfErrorKind::UnknownLink {
                    joint: joint.name.clone(),
                    role,
                    link: link.to_owned(),
                });
            }
            found
        };
        let (Some(parent), Some(child)) = (
            find(&joint.parent.link, "parent"),
            find(&joint.child.link, "child"),
        ) else {
            continue;
        };
        if let Some(first) = parent_joint[child] {
            errors.push(UrdfErrorKind::TwoParents {
                link: joint.child.link.clone(),
                first: robot.joints[first].name.clone(),
                second: joint.name.clone(),
            });
            continue;
        }
        parent_joint[child] = Some(j);
        child_joints[parent].push(j);
    }
    if errors.count() > before {
        return None;
    }
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    let root = match roots.as_slice() {
        [] => {
            errors.push(UrdfErrorKind::Cycle(robot.links[0].name.clone()));
            return None;
        }
        [root] => *root,
        _ => {
            errors.push(UrdfErrorKind::MultipleRoots(
                roots.iter().map(|&l| robot.links[l].name.clone()).collect(),
            ));
            return None;
        }
    };
    if options.joint_order == JointOrder::Pinocchio {
        for children in &mut child_joints {
            children.sort_by(|&a, &b| robot.joints[a].name.cmp(&robot.joints[b].name));
        }
    }
    // Which links the root reaches, and which through fixed joints alone.
    let mut reached = vec![false; robot.links.len()];
    let mut welded_to_base = vec![false; robot.links.len()];
    let mut stack = vec![root];
    reached[root] = true;
    welded_to_base[root] = true;
    while let Some(link) = stack.pop() {
        for &j in &child_joints[link] {
            let joint = &robot.joints[j];
            let child = link_index[joint.child.link.as_str()];
            reached[child] = true;
            welded_to_base[child] =
                welded_to_base[link] && joint.joint_type == urdf_rs::JointType::Fixed;
            stack.push(child);
        }
    }
    if let Some(l) = reached.iter().position(|r| !r) {
        errors.push(UrdfErrorKind::Cycle(robot.links[l].name.clone()));
        return None;
    }
    Some(Tree {
        link_index,
        root,
        child_joints,
        welded_to_base,
    })
}

/// Every link and joint that was read without error, checked: the inertia of each link, and
/// each joint as a DOF (`None` for a fixed joint). An indefinite inertia is an error unless
/// the tree shows the link welded to the fixed base.
fn validate(
    parsed: &Parsed,
    tree: Option<&Tree<'_>>,
    joint_index: &HashMap<&str, usize>,
    errors: &mut Errors,
    warnings: &mut Vec<Warning>,
) -> (Vec<Inertia>, Vec<(Pose, Option<Joint>)>) {
    let robot = &parsed.robot;
    let sizes = link_sizes(robot, tree.map(|t| &t.link_index));
    let mut inertias = Vec::with_capacity(robot.links.len());
    for (l, link) in robot.links.iter().enumerate() {
        if !parsed.link_read[l] {
            inertias.push(Inertia::ZERO);
            continue;
        }
        let Some(checked) = errors.ok(link_inertia(link, sizes[l], warnings)) else {
            inertias.push(Inertia::ZERO);
            continue;
        };
        if let Some((min_eigenvalue, tolerance)) = checked.indefinite {
            if tree.is_some_and(|t| t.welded_to_base[l]) {
                warnings.push(Warning::WeldedInertiaNotPsd {
                    links: vec![(link.name.clone(), min_eigenvalue)],
                });
            } else {
                errors.push(UrdfErrorKind::InertiaNotPsd {
                    link: link.name.clone(),
                    min_eigenvalue,
                    tolerance,
                });
            }
        }
        inertias.push(checked.inertia);
    }
    let mut joints = Vec::with_capacity(robot.joints.len());
    for (j, joint) in robot.joints.iter().enumerate() {
        if !parsed.joint_read[j] {
            joints.push((Pose::IDENTITY, None));
            continue;
        }
        let origin = errors.ok(pose(&joint.origin, &|| {
            format!("joint '{}' <origin", joint.name)
        }));
        let movable = errors.ok(movable_joint(
            joint,
            parsed.has_limit[j],
            joint_index,
            warnings,
        ));
        joints.push((origin.unwrap_or(Pose::IDENTITY), movable.flatten()));
    }
    (inertias, joints)
}

/// Per link, its extent for [`inertia_tolerance`](super::inertia_tolerance): the largest
/// distance from its origin to its centre of mass or to a joint attached to it (m).
fn link_sizes(robot: &urdf_rs::Robot, link_index: Option<&HashMap<&str, usize>>) -> Vec<f64> {
    let length = |xyz: [f64; 3]| {
        let l = Vector3::from(xyz).norm();
        if l.is_finite() { l } else { 0.0 }
    };
    let mut sizes: Vec<f64> = robot
        .links
        .iter()
        .map(|link| length(link.inertial.origin.xyz.0))
        .collect();
    // without a tree the names may not be unique: the sizes are then only the links' own
    let Some(index) = link_index else {
        return sizes;
    };
    for joint in &robot.joints {
        let offset = length(joint.origin.xyz.0);
        // the joint sits at `offset` from its parent link's origin (and at its child's)
        if let Some(&parent) = index.get(joint.parent.link.as_str()) {
            sizes[parent] = sizes[parent].max(offset);
        }
    }
    sizes
}

/// Depth-first walk from the root, children in the tree's order; fixed joints weld links
/// together.
fn walk(
    robot: &urdf_rs::Robot,
    tree: &Tree<'_>,
    link_inertias: &[Inertia],
    mut joints: Vec<(Pose, Option<Joint>)>,
    floating_base: bool,
) -> Model {
    let mut model = Model {
        name: robot.name.clone(),
        parents: vec![0],
        joint_placements: vec![Pose::IDENTITY],
        kinds: vec![JointKind::Revolute],
        inertias: vec![Inertia::ZERO],
        joint_frame_rotations: Vec::new(),
        joints: Vec::new(),
        frames: Vec::with_capacity(robot.links.len()),
        gravity: DEFAULT_GRAVITY,
        armature: Vec::new(),
        any_armature: false,
        idx_qs: Vec::new(),
        idx_vs: Vec::new(),
        dof_bodies: Vec::new(),
        support_nvs: Vec::new(),
        nq: 0,
        nv: 0,
        multi_dof: false,
        free_flyer_over_unit: false,
        warnings: Vec::new(),
    };
    // Stack of joints still to walk: (joint, body of its parent link, parent link in that body).
    let mut stack: Vec<(usize, usize, Pose)> = Vec::new();
    let visit_link = |model: &mut Model,
                      stack: &mut Vec<(usize, usize, Pose)>,
                      link: usize,
                      body: usize,
                      placement: Pose| {
        model.frames.push(Frame {
            name: robot.links[link].name.clone(),
            body,
            placement,
        });
        if body != 0 {
            model.inertias[body] += link_inertias[link].transformed_by(&placement);
        }
        for &j in tree.child_joints[link].iter().rev() {
            stack.push((j, body, placement));
        }
    };
    // A floating base is body 1, a free flyer between the world and the root link (named
    // `root_joint`, as Pinocchio names it); the root link and its welded links then move.
    let root_body = if floating_base {
        model.parents.push(0);
        model.joint_placements.push(Pose::IDENTITY);
        model.kinds.push(JointKind::FreeFlyer);
        model.inertias.push(Inertia::ZERO);
        model.joints.push(Joint {
            name: ROOT_JOINT.to_owned(),
            kind: JointKind::FreeFlyer,
            child_link: robot.links[tree.root].name.clone(),
            axis: Vector3::z(),
            limits: JointLimits::NONE,
            mimic: None,
        });
        1
    } else {
        0
    };
    visit_link(&mut model, &mut stack, tree.root, root_body, Pose::IDENTITY);
    while let Some((j, parent_body, parent_placement)) = stack.pop() {
        let child = tree.link_index[robot.joints[j].child.link.as_str()];
        let (origin, movable) = &mut joints[j];
        let joint_frame = parent_placement.compose(origin);
        match movable.take() {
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
    model.index_coordinates();
    model.index_joint_frames();
    model
}

/// Name of the free-flyer joint [`LoadOptions::floating_base`] adds (Pinocchio's).
pub const ROOT_JOINT: &str = "root_joint";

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
