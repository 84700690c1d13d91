//! URDF → [`Model`]: parse with `urdf-rs`, validate every number and name, merge fixed joints.
//!
//! Fixed joints do not make bodies: the child link is welded to the parent's body, its inertia
//! transformed into the body frame and summed, and it survives as a named [`Frame`]. The tree is
//! walked depth-first with children in file order, without recursion, so a 10,000-link chain
//! loads as easily as a 7-link arm.

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use crate::error::{UrdfError, UrdfErrorKind, Warning};
use crate::model::{DEFAULT_GRAVITY, Frame, Joint, JointKind, JointLimits, Mimic, Model};
use crate::spatial::{Inertia, Pose};

/// XML nesting accepted before parsing (the parser recurses; a URDF needs about 5 levels).
pub const MAX_XML_DEPTH: usize = 64;
/// Links accepted in one URDF.
pub const MAX_LINKS: usize = 100_000;

impl Model {
    /// Loads a URDF file. Errors name the file and the element at fault.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Model, UrdfError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| UrdfError {
            file: file.clone(),
            kind: UrdfErrorKind::Io(e),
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

fn build(text: &str) -> Result<Model, UrdfErrorKind> {
    check_xml_depth(text)?;
    let robot = urdf_rs::read_from_string(text)
        .map_err(|e| UrdfErrorKind::Parse(one_line(&e.to_string())))?;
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
            &format!("joint '{}' <origin>", joint.name),
        )?);
        movable.push(movable_joint(joint, &joint_names, &mut warnings)?);
    }

    // Depth-first walk from the root, children in file order; fixed joints weld links together.
    let mut model = Model {
        name: robot.name.clone(),
        parents: vec![0],
        joint_placements: vec![Pose::IDENTITY],
        kinds: vec![JointKind::Revolute],
        axes: vec![Vector3::z()],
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
                let body = model.parents.len();
                model.parents.push(parent_body);
                model.joint_placements.push(joint_frame);
                model.kinds.push(joint.kind);
                model.axes.push(joint.axis);
                model.inertias.push(Inertia::ZERO);
                model.joints.push(joint);
                visit_link(&mut model, &mut stack, child, body, Pose::IDENTITY);
            }
        }
    }
    if let Some(l) = visited.iter().position(|v| !v) {
        return Err(UrdfErrorKind::Cycle(robot.links[l].name.clone()));
    }

    // A body whose whole subtree is massless gives M a zero row.
    let mut subtree_mass: Vec<f64> = model.inertias.iter().map(|i| i.mass).collect();
    for i in model.bodies().rev() {
        let p = model.parents[i];
        subtree_mass[p] += subtree_mass[i];
    }
    for i in model.bodies() {
        if subtree_mass[i] <= 0.0 {
            warnings.push(Warning::MasslessBody {
                joint: model.joints[i - 1].name.clone(),
            });
        }
    }
    model.warnings = warnings;
    Ok(model)
}

/// A joint that carries a DOF, or `None` for a fixed joint.
fn movable_joint(
    joint: &urdf_rs::Joint,
    joint_names: &HashMap<&str, ()>,
    warnings: &mut Vec<Warning>,
) -> Result<Option<Joint>, UrdfErrorKind> {
    use urdf_rs::JointType as T;
    let kind = match joint.joint_type {
        T::Fixed => return Ok(None),
        T::Revolute => JointKind::Revolute,
        T::Continuous => JointKind::Continuous,
        T::Prismatic => JointKind::Prismatic,
        T::Floating | T::Planar | T::Spherical => {
            return Err(UrdfErrorKind::UnsupportedJoint {
                joint: joint.name.clone(),
                kind: format!("{:?}", joint.joint_type).to_lowercase(),
            });
        }
    };
    let axis = finite3(
        joint.axis.xyz.0,
        &format!("joint '{}' <axis xyz>", joint.name),
    )?;
    let norm = axis.norm();
    if norm < 1e-12 {
        return Err(UrdfErrorKind::ZeroAxis(joint.name.clone()));
    }
    if (norm - 1.0).abs() > 1e-9 {
        warnings.push(Warning::AxisNormalized {
            joint: joint.name.clone(),
            norm,
        });
    }
    let limits = limits(joint, kind)?;
    let mimic = match &joint.mimic {
        None => None,
        Some(m) => {
            if !joint_names.contains_key(m.joint.as_str()) {
                return Err(UrdfErrorKind::MimicUnknownJoint {
                    joint: joint.name.clone(),
                    target: m.joint.clone(),
                });
            }
            warnings.push(Warning::MimicIgnored {
                joint: joint.name.clone(),
                mimicked: m.joint.clone(),
            });
            Some(Mimic {
                joint: m.joint.clone(),
                multiplier: m.multiplier.unwrap_or(1.0),
                offset: m.offset.unwrap_or(0.0),
            })
        }
    };
    Ok(Some(Joint {
        name: joint.name.clone(),
        kind,
        child_link: joint.child.link.clone(),
        axis: axis / norm,
        limits,
        mimic,
    }))
}

/// Limits of a movable joint. urdf-rs reads a missing `<limit>` as all zeros; a revolute or
/// prismatic joint must have one. A velocity or effort of 0 means "unspecified" (∞).
fn limits(joint: &urdf_rs::Joint, kind: JointKind) -> Result<JointLimits, UrdfErrorKind> {
    let l = &joint.limit;
    for (name, value) in [
        ("lower", l.lower),
        ("upper", l.upper),
        ("velocity", l.velocity),
        ("effort", l.effort),
    ] {
        if value.is_nan() {
            return Err(UrdfErrorKind::NonFinite {
                element: format!("joint '{}' <limit {name}>", joint.name),
                value,
            });
        }
    }
    let missing = l.lower == 0.0 && l.upper == 0.0 && l.velocity == 0.0 && l.effort == 0.0;
    let unspecified_as_inf = |x: f64| if x == 0.0 { f64::INFINITY } else { x };
    let (lower, upper) = match kind {
        JointKind::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
        _ if missing => {
            return Err(UrdfErrorKind::MissingLimit(
                joint.name.clone(),
                kind.urdf_name(),
            ));
        }
        _ => (l.lower, l.upper),
    };
    if lower > upper {
        return Err(UrdfErrorKind::InvalidLimit {
            joint: joint.name.clone(),
            message: format!("lower limit {lower} above upper limit {upper}"),
        });
    }
    for (name, value) in [("velocity", l.velocity), ("effort", l.effort)] {
        if value < 0.0 {
            return Err(UrdfErrorKind::InvalidLimit {
                joint: joint.name.clone(),
                message: format!("negative {name} limit {value}"),
            });
        }
    }
    Ok(JointLimits {
        lower,
        upper,
        velocity: unspecified_as_inf(l.velocity),
        effort: unspecified_as_inf(l.effort),
    })
}

/// The link's `<inertial>` as a spatial inertia in the link frame, checked.
fn link_inertia(
    link: &urdf_rs::Link,
    warnings: &mut Vec<Warning>,
) -> Result<Inertia, UrdfErrorKind> {
    let inertial = &link.inertial;
    let what = |attr: &str| format!("link '{}' <{attr}>", link.name);
    let origin = pose(&inertial.origin, &what("inertial origin"))?;
    let mass = finite(inertial.mass.value, &what("mass value"))?;
    if mass < 0.0 {
        return Err(UrdfErrorKind::NegativeMass {
            link: link.name.clone(),
            mass,
        });
    }
    let i = &inertial.inertia;
    let mut components = [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    for (value, name) in components
        .iter_mut()
        .zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"])
    {
        *value = finite(*value, &what(&format!("inertia {name}")))?;
    }
    let [ixx, ixy, ixz, iyy, iyz, izz] = components;
    let tensor = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    let mut moments = SymmetricEigen::new(tensor).eigenvalues;
    moments
        .as_mut_slice()
        .sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    let scale = moments[2].abs().max(f64::MIN_POSITIVE);
    if moments[0] < -1e-9 * scale {
        return Err(UrdfErrorKind::InertiaNotPsd {
            link: link.name.clone(),
            min_eigenvalue: moments[0],
        });
    }
    if moments[0] + moments[1] < moments[2] * (1.0 - 1e-9) {
        warnings.push(Warning::TriangleInequality {
            link: link.name.clone(),
            moments: [moments[0], moments[1], moments[2]],
        });
    }
    let r = origin.rotation;
    Ok(Inertia::from_com(
        mass,
        origin.translation,
        r * tensor * r.transpose(),
    ))
}

fn pose(origin: &urdf_rs::Pose, element: &str) -> Result<Pose, UrdfErrorKind> {
    let xyz = finite3(origin.xyz.0, &format!("{element} xyz"))?;
    let rpy = finite3(origin.rpy.0, &format!("{element} rpy"))?;
    Ok(Pose::from_xyz_rpy(xyz.into(), rpy.into()))
}

fn finite(value: f64, element: &str) -> Result<f64, UrdfErrorKind> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(UrdfErrorKind::NonFinite {
            element: element.to_owned(),
            value,
        })
    }
}

fn finite3(v: [f64; 3], element: &str) -> Result<Vector3<f64>, UrdfErrorKind> {
    for x in v {
        finite(x, element)?;
    }
    Ok(Vector3::from(v))
}

fn one_line(message: &str) -> String {
    message.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Refuses XML nested deeper than [`MAX_XML_DEPTH`] before the recursive parser sees it.
/// Comments, processing instructions, CDATA and quoted attribute values are skipped.
fn check_xml_depth(text: &str) -> Result<(), UrdfErrorKind> {
    let bytes = text.as_bytes();
    let mut depth = 0usize;
    let mut i = 0;
    let skip_to = |from: usize, end: &[u8]| -> usize {
        bytes[from..]
            .windows(end.len())
            .position(|w| w == end)
            .map_or(bytes.len(), |p| from + p + end.len())
    };
    while i < bytes.len() {
        if bytes[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &bytes[i..];
        if rest.starts_with(b"<!--") {
            i = skip_to(i + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_to(i + 9, b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_to(i + 2, b"?>");
        } else if rest.starts_with(b"<!") {
            i = skip_to(i + 2, b">");
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = skip_to(i + 2, b">");
        } else {
            // An opening tag: find its end outside quotes; `/>` closes it at once.
            let mut j = i + 1;
            let mut quote = None;
            while j < bytes.len() {
                match (quote, bytes[j]) {
                    (None, b'"' | b'\'') => quote = Some(bytes[j]),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                j += 1;
            }
            if j >= bytes.len() || bytes[j - 1] != b'/' {
                depth += 1;
                if depth > MAX_XML_DEPTH {
                    return Err(UrdfErrorKind::TooDeep {
                        limit: MAX_XML_DEPTH,
                    });
                }
            }
            i = j + 1;
        }
    }
    Ok(())
}
