//! URDF → [`Model`]: parse with `urdf-rs`, validate every number and name, merge fixed joints.
//!
//! Before `urdf-rs` sees the text, `check_document` reads it once, token by token, the way
//! RustyXML 0.3 (the XML parser under `urdf-rs`) does. It refuses nesting deeper than
//! [`MAX_XML_DEPTH`] (`urdf-rs`, its serialiser and the tree's drop all recurse), a root other
//! than `<robot>` and content after `</robot>` (RustyXML ignores both), numbers that do not
//! parse (`urdf-rs` silently drops the words it cannot parse from `xyz="1 junk 0 0"`), missing
//! required attributes and unknown joint types, naming the link or joint at fault.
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

fn build(text: &str) -> Result<Model, UrdfErrorKind> {
    check_document(text)?;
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
    // Scale by the largest component first: the norm of (1e200, 1e200, 0) overflows.
    let largest = axis.amax();
    if largest < 1e-12 {
        return Err(UrdfErrorKind::ZeroAxis(joint.name.clone()));
    }
    let direction = (axis / largest).normalize();
    let norm = largest * (axis / largest).norm();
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
            let what = |attr: &str| format!("joint '{}' <mimic {attr}>", joint.name);
            Some(Mimic {
                joint: m.joint.clone(),
                multiplier: finite(m.multiplier.unwrap_or(1.0), &what("multiplier"))?,
                offset: finite(m.offset.unwrap_or(0.0), &what("offset"))?,
            })
        }
    };
    Ok(Some(Joint {
        name: joint.name.clone(),
        kind,
        child_link: joint.child.link.clone(),
        axis: direction,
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
    if lower > upper || lower == f64::INFINITY || upper == f64::NEG_INFINITY {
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
    let origin = pose(
        &inertial.origin,
        &format!("link '{}' <inertial origin", link.name),
    )?;
    let mass = bounded(inertial.mass.value, &what("mass value"), MAX_MAGNITUDE)?;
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
        *value = bounded(*value, &what(&format!("inertia {name}")), MAX_MAGNITUDE)?;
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

/// The `<origin>` as a pose; `element` is the start of its name in errors (`joint 'elbow' <origin`).
fn pose(origin: &urdf_rs::Pose, element: &str) -> Result<Pose, UrdfErrorKind> {
    let xyz = finite3(origin.xyz.0, &format!("{element} xyz>"))?;
    for x in origin.xyz.0 {
        bounded(x, &format!("{element} xyz>"), MAX_LENGTH)?;
    }
    let rpy = finite3(origin.rpy.0, &format!("{element} rpy>"))?;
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

/// A finite value no larger in magnitude than `limit`.
fn bounded(value: f64, element: &str, limit: f64) -> Result<f64, UrdfErrorKind> {
    let value = finite(value, element)?;
    if value.abs() > limit {
        return Err(UrdfErrorKind::OutOfRange {
            element: element.to_owned(),
            value,
            limit,
        });
    }
    Ok(value)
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

/// Reads the whole document once before `urdf-rs` does, splitting it where RustyXML 0.3 splits
/// it, and refuses: XML nested deeper than [`MAX_XML_DEPTH`]; a root other than `<robot>`;
/// text or elements outside it; end tags that do not match; and, inside each `<link>` and
/// `<joint>`, numbers that do not parse, missing required attributes or children and unknown
/// joint types.
fn check_document(text: &str) -> Result<(), UrdfErrorKind> {
    let mut lexer = Lexer { text, pos: 0 };
    // The open elements, `<robot>` first.
    let mut open: Vec<OpenElement<'_>> = Vec::new();
    let mut root_closed = false;
    let mut version_1_2 = false;
    let mut top_level = 0usize;
    // The `<link>` or `<joint>` being read, as errors name it: `joint 'elbow'`.
    let mut owner = String::new();
    loop {
        let at = lexer.pos;
        let Some(token) = lexer.next_token() else {
            break;
        };
        let token = token.map_err(|at| match open.last() {
            Some(element) if at >= text.len() => {
                UrdfErrorKind::Parse(format!("the document ends inside <{}>", element.name))
            }
            _ => syntax_error(text, at, "malformed XML"),
        })?;
        match token {
            Token::Other => {}
            Token::Text(t) => {
                let blank = t
                    .trim_matches(|c: char| c.is_whitespace() || c == '\u{feff}')
                    .is_empty();
                if open.is_empty() && !blank {
                    let place = if root_closed {
                        "after </robot>"
                    } else {
                        "before <robot>"
                    };
                    return Err(syntax_error(text, at, &format!("text {place}")));
                }
            }
            Token::Start {
                name,
                attributes,
                empty,
            } => {
                if root_closed {
                    return Err(syntax_error(text, at, &format!("<{name}> after </robot>")));
                }
                if open.is_empty() && name != "robot" {
                    return Err(UrdfErrorKind::Parse(format!(
                        "the root element is <{name}>, expected <robot>"
                    )));
                }
                if open.len() >= MAX_XML_DEPTH {
                    return Err(UrdfErrorKind::TooDeep {
                        limit: MAX_XML_DEPTH,
                    });
                }
                let local = local_name(name);
                if open.is_empty() {
                    version_1_2 = urdf_version(&attributes) >= (1, 2);
                    open.push(OpenElement::new(name));
                    if empty {
                        root_closed = true;
                        open.clear();
                    }
                    continue;
                }
                if open.len() == 1 {
                    top_level += 1;
                    owner = match attributes.iter().find(|(a, _)| *a == "name") {
                        Some((_, n)) => format!("{local} '{}'", unescape(n).unwrap_or_default()),
                        None => format!("<{local}> #{top_level}"),
                    };
                } else if let Some(parent) = open.last_mut() {
                    parent.children.push(local);
                }
                let path = element_path(&open, local);
                check_attributes(&path, &attributes, &owner, version_1_2)?;
                if empty {
                    check_children(&path, &[], &owner)?;
                } else {
                    open.push(OpenElement::new(name));
                }
            }
            Token::End { name } => {
                let Some(element) = open.pop() else {
                    return Err(syntax_error(
                        text,
                        at,
                        &format!("</{name}> closes no element"),
                    ));
                };
                if element.name != name {
                    let message = format!("</{name}> closes <{}>", element.name);
                    return Err(syntax_error(text, at, &message));
                }
                if open.is_empty() {
                    root_closed = true;
                } else {
                    let path = element_path(&open, local_name(element.name));
                    check_children(&path, &element.children, &owner)?;
                }
            }
        }
    }
    match open.last() {
        _ if root_closed => Ok(()),
        Some(element) => Err(UrdfErrorKind::Parse(format!(
            "the document ends inside <{}>",
            element.name
        ))),
        None => Err(UrdfErrorKind::Parse("no <robot> element".to_owned())),
    }
}

/// An element whose end tag has not been read yet.
struct OpenElement<'a> {
    name: &'a str,
    /// Local names of the child elements read so far (not kept for `<robot>`).
    children: Vec<&'a str>,
}

impl<'a> OpenElement<'a> {
    fn new(name: &'a str) -> Self {
        OpenElement {
            name,
            children: Vec::new(),
        }
    }
}

/// Local names from the child of `<robot>` down to `local`: `["joint", "origin"]`.
fn element_path<'a>(open: &[OpenElement<'a>], local: &'a str) -> Vec<&'a str> {
    let mut path: Vec<&str> = open.iter().skip(1).map(|e| local_name(e.name)).collect();
    path.push(local);
    path
}

/// `prefix:name` → `name`, as RustyXML splits a qualified name.
fn local_name(name: &str) -> &str {
    name.split_once(':').map_or(name, |(_, local)| local)
}

/// `(major, minor)` of `<robot version>`; 1.0 when absent or malformed, as `urdf-rs` reads it.
fn urdf_version(attributes: &[(&str, &str)]) -> (u32, u32) {
    attributes
        .iter()
        .find(|(a, _)| *a == "version")
        .and_then(|(_, v)| {
            let (major, minor) = v.trim().split_once('.')?;
            Some((major.parse().ok()?, minor.parse().ok()?))
        })
        .unwrap_or((1, 0))
}

/// How many numbers the attribute `attr` of the element at `path` holds, for the attributes
/// `urdf-rs` reads as numbers.
fn numbers_expected(path: &[&str], attr: &str, version_1_2: bool) -> Option<usize> {
    match (path, attr) {
        (["joint", "origin"] | ["link", "inertial" | "visual" | "collision", "origin"], _) => {
            matches!(attr, "xyz" | "rpy").then_some(3)
        }
        (["joint", "axis"], "xyz") => Some(3),
        (["joint", "limit"], "lower" | "upper" | "effort" | "velocity") => Some(1),
        // urdf-rs drops these before URDF 1.2
        (["joint", "limit"], "acceleration" | "deceleration" | "jerk") => version_1_2.then_some(1),
        (["joint", "mimic"], "multiplier" | "offset")
        | (["joint", "dynamics"], "damping" | "friction")
        | (["joint", "calibration"], "rising" | "falling")
        | (
            ["joint", "safety_controller"],
            "soft_lower_limit" | "soft_upper_limit" | "k_position" | "k_velocity",
        )
        | (["link", "inertial", "mass"], "value")
        | (["link", "inertial", "inertia"], "ixx" | "ixy" | "ixz" | "iyy" | "iyz" | "izz")
        | (
            [
                "link",
                "visual" | "collision",
                "geometry",
                "cylinder" | "capsule",
            ],
            "radius" | "length",
        )
        | (["link", "visual" | "collision", "geometry", "sphere"], "radius") => Some(1),
        (["link", "visual" | "collision", "geometry", "box"], "size")
        | (["link", "visual" | "collision", "geometry", "mesh"], "scale") => Some(3),
        (["link", "visual", "material", "color"] | ["material", "color"], "rgba") => Some(4),
        _ => None,
    }
}

/// Attributes `urdf-rs` requires of the element at `path` (those that matter for dynamics).
fn required_attributes(path: &[&str], version_1_2: bool) -> &'static [&'static str] {
    match path {
        ["link"] => &["name"],
        ["joint"] => &["name", "type"],
        ["joint", "parent" | "child"] => &["link"],
        ["joint", "axis"] => &["xyz"],
        // URDF 1.2 reads an absent velocity limit as "none"
        ["joint", "limit"] if !version_1_2 => &["velocity"],
        ["joint", "mimic"] => &["joint"],
        ["link", "inertial", "mass"] => &["value"],
        ["link", "inertial", "inertia"] => &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"],
        _ => &[],
    }
}

/// Child elements `urdf-rs` requires of the element at `path`.
fn required_children(path: &[&str]) -> &'static [&'static str] {
    match path {
        ["joint"] => &["parent", "child"],
        ["link", "inertial"] => &["mass", "inertia"],
        _ => &[],
    }
}

/// The joint type words of URDF.
const JOINT_TYPES: [&str; 7] = [
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

/// `joint 'elbow' <origin xyz>` for attribute `attr` of the element at `path`.
fn describe(owner: &str, path: &[&str], attr: &str) -> String {
    match path.get(1..) {
        Some(inner) if !inner.is_empty() => format!("{owner} <{} {attr}>", inner.join(" ")),
        _ => format!("{owner} <{attr}>"),
    }
}

fn check_attributes(
    path: &[&str],
    attributes: &[(&str, &str)],
    owner: &str,
    version_1_2: bool,
) -> Result<(), UrdfErrorKind> {
    let element = || match path.get(1..) {
        Some(inner) if !inner.is_empty() => format!("{owner} <{}>", inner.join(" ")),
        _ => owner.to_owned(),
    };
    for required in required_attributes(path, version_1_2) {
        if !attributes.iter().any(|(a, _)| a == required) {
            return Err(UrdfErrorKind::Missing {
                element: element(),
                missing: format!("attribute '{required}'"),
            });
        }
    }
    for &(attr, raw) in attributes {
        // A value with an invalid entity is left to RustyXML, which refuses it.
        let Some(value) = unescape(raw) else { continue };
        if path == ["joint"] && attr == "type" {
            if !JOINT_TYPES.contains(&value.as_str()) {
                let joint = attributes.iter().find(|(a, _)| *a == "name");
                return Err(UrdfErrorKind::UnsupportedJoint {
                    joint: joint.and_then(|(_, n)| unescape(n)).unwrap_or_default(),
                    kind: shorten(&value),
                });
            }
            continue;
        }
        let Some(count) = numbers_expected(path, attr, version_1_2) else {
            continue;
        };
        let numbers = if count == 1 {
            usize::from(value.trim().parse::<f64>().is_ok())
        } else {
            let words: Vec<&str> = value.split_whitespace().collect();
            if words.iter().all(|w| w.parse::<f64>().is_ok()) {
                words.len()
            } else {
                0
            }
        };
        if numbers != count {
            return Err(UrdfErrorKind::InvalidValue {
                element: describe(owner, path, attr),
                expected: match count {
                    1 => "a number",
                    3 => "three numbers",
                    _ => "four numbers",
                },
                found: shorten(&value),
            });
        }
    }
    Ok(())
}

fn check_children(path: &[&str], children: &[&str], owner: &str) -> Result<(), UrdfErrorKind> {
    for required in required_children(path) {
        if !children.contains(required) {
            let element = match path.get(1..) {
                Some(inner) if !inner.is_empty() => format!("{owner} <{}>", inner.join(" ")),
                _ => owner.to_owned(),
            };
            return Err(UrdfErrorKind::Missing {
                element,
                missing: format!("<{required}>"),
            });
        }
    }
    Ok(())
}

/// At most 40 characters of `text`, for an error message.
fn shorten(text: &str) -> String {
    match text.char_indices().nth(40) {
        Some((i, _)) => format!("{}…", text.get(..i).unwrap_or_default()),
        None => text.to_owned(),
    }
}

/// XML entities replaced as RustyXML replaces them; `None` for an invalid entity.
fn unescape(raw: &str) -> Option<String> {
    let mut parts = raw.split('&');
    let mut out = parts.next().unwrap_or_default().to_owned();
    for part in parts {
        let (entity, rest) = part.split_once(';')?;
        let c = match entity {
            "quot" => '"',
            "apos" => '\'',
            "gt" => '>',
            "lt" => '<',
            "amp" => '&',
            _ => {
                let code = if let Some(hex) = entity.strip_prefix("#x") {
                    u32::from_str_radix(hex, 16).ok()
                } else if let Some(dec) = entity.strip_prefix('#') {
                    dec.parse().ok()
                } else {
                    None
                };
                char::from_u32(code?)?
            }
        };
        out.push(c);
        out.push_str(rest);
    }
    Some(out)
}

/// `what` at the line and column of byte `at`.
fn syntax_error(text: &str, at: usize, what: &str) -> UrdfErrorKind {
    let before = text.as_bytes().get(..at).unwrap_or(text.as_bytes());
    let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
    let column = 1 + before.iter().rev().take_while(|&&b| b != b'\n').count();
    UrdfErrorKind::Parse(format!("{what} at line {line}, column {column}"))
}

/// One piece of markup, delimited as RustyXML 0.3 delimits it.
enum Token<'a> {
    /// `<name attr="value" …>`, or `<name …/>` when `empty`.
    Start {
        name: &'a str,
        attributes: Vec<(&'a str, &'a str)>,
        empty: bool,
    },
    /// `</name>`.
    End { name: &'a str },
    /// Character data between tags (entities not replaced).
    Text(&'a str),
    /// A comment, processing instruction, CDATA section or doctype.
    Other,
}

/// Splits a document into [`Token`]s exactly where RustyXML 0.3's state machine does, including
/// its quirks, so that the nesting counted here is the nesting RustyXML builds: a processing
/// instruction ends at the first `>` after any `?`; a tag name runs to `/`, `>` or white space
/// and may hold quotes; an attribute name runs to `=` and may hold `>`. Where RustyXML reports
/// a syntax error (and stops), the lexer returns `Err(byte offset)`.
struct Lexer<'a> {
    text: &'a str,
    pos: usize,
}

/// White space as RustyXML knows it.
fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n')
}

impl<'a> Lexer<'a> {
    fn next_token(&mut self) -> Option<Result<Token<'a>, usize>> {
        let bytes = self.text.as_bytes();
        let start = self.pos;
        if start >= bytes.len() {
            return None;
        }
        if bytes[start] != b'<' {
            let end = self.find(start, b"<").unwrap_or(bytes.len());
            self.pos = end;
            return Some(Ok(Token::Text(self.slice(start, end))));
        }
        match self.markup(start) {
            Ok((token, end)) => {
                self.pos = end;
                Some(Ok(token))
            }
            Err(at) => {
                self.pos = bytes.len();
                Some(Err(at))
            }
        }
    }

    /// First index `>= from` where `pattern` starts.
    fn find(&self, from: usize, pattern: &[u8]) -> Option<usize> {
        let rest = self.text.as_bytes().get(from..)?;
        rest.windows(pattern.len())
            .position(|w| w == pattern)
            .map(|p| from + p)
    }

    /// First index `>= from` whose byte satisfies `pred`.
    fn find_byte(&self, from: usize, pred: impl Fn(u8) -> bool) -> Option<usize> {
        let rest = self.text.as_bytes().get(from..)?;
        rest.iter().position(|&b| pred(b)).map(|p| from + p)
    }

    fn slice(&self, from: usize, to: usize) -> &'a str {
        self.text.get(from..to).unwrap_or_default()
    }

    fn byte(&self, i: usize) -> Option<u8> {
        self.text.as_bytes().get(i).copied()
    }

    /// The markup starting with the `<` at `lt`, and the index just after it.
    fn markup(&self, lt: usize) -> Result<(Token<'a>, usize), usize> {
        let eof = self.text.len();
        match self.byte(lt + 1) {
            None => Err(eof),
            // processing instruction: ends at the first `>` after a `?`
            Some(b'?') => {
                let question = self.find(lt + 2, b"?").ok_or(eof)?;
                let end = self.find(question + 1, b">").ok_or(eof)?;
                Ok((Token::Other, end + 1))
            }
            Some(b'!') => match self.byte(lt + 2) {
                // comment: ends at the first `--`, which must be followed by `>`
                Some(b'-') if self.byte(lt + 3) == Some(b'-') => {
                    let dashes = self.find(lt + 4, b"--").ok_or(eof)?;
                    match self.byte(dashes + 2) {
                        Some(b'>') => Ok((Token::Other, dashes + 3)),
                        _ => Err(dashes + 2),
                    }
                }
                Some(b'[') if self.text.as_bytes().get(lt + 3..lt + 9) == Some(b"CDATA[") => {
                    let end = self.find(lt + 9, b"]]>").ok_or(eof)?;
                    Ok((Token::Other, end + 3))
                }
                Some(b'D')
                    if self.text.as_bytes().get(lt + 3..lt + 9) == Some(b"OCTYPE")
                        && self.byte(lt + 9).is_some_and(is_space) =>
                {
                    let end = self.find(lt + 10, b">").ok_or(eof)?;
                    Ok((Token::Other, end + 1))
                }
                _ => Err(lt + 2),
            },
            // end tag: the name runs to white space or `>`
            Some(b'/') => {
                let name_end = self
                    .find_byte(lt + 2, |b| is_space(b) || b == b'>')
                    .ok_or(eof)?;
                let name = self.slice(lt + 2, name_end);
                let close = self.find_byte(name_end, |b| !is_space(b)).ok_or(eof)?;
                match self.byte(close) {
                    Some(b'>') => Ok((Token::End { name }, close + 1)),
                    _ => Err(close),
                }
            }
            // start tag: the first character always belongs to the name
            Some(_) => {
                let name_end = self
                    .find_byte(lt + 2, |b| is_space(b) || b == b'/' || b == b'>')
                    .ok_or(eof)?;
                let name = self.slice(lt + 1, name_end);
                let mut attributes = Vec::new();
                let mut i = name_end;
                loop {
                    i = self.find_byte(i, |b| !is_space(b)).ok_or(eof)?;
                    match self.byte(i) {
                        Some(b'>') => {
                            let token = Token::Start {
                                name,
                                attributes,
                                empty: false,
                            };
                            return Ok((token, i + 1));
                        }
                        Some(b'/') if self.byte(i + 1) == Some(b'>') => {
                            let token = Token::Start {
                                name,
                                attributes,
                                empty: true,
                            };
                            return Ok((token, i + 2));
                        }
                        Some(b'/') => return Err(i + 1),
                        _ => {}
                    }
                    // attribute name: its first character (even `=`), then up to `=`; after white
                    // space only `=` may follow
                    let name_start = i;
                    let mut name_stop = None;
                    i += 1;
                    loop {
                        match self.byte(i) {
                            None => return Err(eof),
                            Some(b'=') => break,
                            Some(b) if is_space(b) => {
                                name_stop.get_or_insert(i);
                            }
                            Some(_) if name_stop.is_some() => return Err(i),
                            Some(_) => {}
                        }
                        i += 1;
                    }
                    let attr = self.slice(name_start, name_stop.unwrap_or(i));
                    let quote_at = self.find_byte(i + 1, |b| !is_space(b)).ok_or(eof)?;
                    let quote = match self.byte(quote_at) {
                        Some(q @ (b'"' | b'\'')) => q,
                        _ => return Err(quote_at),
                    };
                    let value_end = self.find(quote_at + 1, &[quote]).ok_or(eof)?;
                    let attr_local = local_name(attr);
                    attributes.push((attr_local, self.slice(quote_at + 1, value_end)));
                    i = value_end + 1;
                }
            }
        }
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
