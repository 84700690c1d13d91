//! What `urdf-rs` asks of each element it reads, checked element by element as
//! [`read_document`](super::read::read_document) meets them: numbers that parse, required
//! attributes and children, joint type words, each field at most once and in its place
//! (attribute or child element), and one shape per `<geometry>`. Errors name the link or joint.

use std::borrow::Cow;

use crate::error::UrdfErrorKind;

/// `(major, minor)` of `<robot version>`; 1.0 when absent or malformed, as `urdf-rs` reads it.
pub(super) fn urdf_version(attributes: &[(&str, Cow<'_, str>)]) -> (u32, u32) {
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
        ["joint", "safety_controller"] => &["k_velocity"],
        ["material"] | ["link", "visual", "material"] => &["name"],
        ["material", "color"] | ["link", "visual", "material", "color"] => &["rgba"],
        ["material", "texture"] | ["link", "visual", "material", "texture"] => &["filename"],
        ["link", "visual" | "collision", "geometry", shape] => match *shape {
            "box" => &["size"],
            "cylinder" | "capsule" => &["radius", "length"],
            "sphere" => &["radius"],
            "mesh" => &["filename"],
            _ => &[],
        },
        _ => &[],
    }
}

/// Child elements `urdf-rs` requires of the element at `path`.
fn required_children(path: &[&str]) -> &'static [&'static str] {
    match path {
        ["joint"] => &["parent", "child"],
        ["link", "inertial"] => &["mass", "inertia"],
        ["link", "visual" | "collision"] => &["geometry"],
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
pub(super) fn describe(owner: &str, path: &[&str], attr: &str) -> String {
    match path.get(1..) {
        Some(inner) if !inner.is_empty() => format!("{owner} <{} {attr}>", inner.join(" ")),
        _ => format!("{owner} <{attr}>"),
    }
}

pub(super) fn check_attributes(
    path: &[&str],
    attributes: &[(&str, Cow<'_, str>)],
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
    for (attr, value) in attributes {
        let attr = *attr;
        if path == ["joint"] && attr == "type" {
            if !JOINT_TYPES.contains(&value.as_ref()) {
                let joint = attributes.iter().find(|(a, _)| *a == "name");
                return Err(UrdfErrorKind::UnsupportedJoint {
                    joint: joint.map(|(_, n)| n.to_string()).unwrap_or_default(),
                    kind: shorten(value),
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
                found: shorten(value),
            });
        }
    }
    Ok(())
}

pub(super) fn check_children(
    path: &[&str],
    children: &[&str],
    owner: &str,
) -> Result<(), UrdfErrorKind> {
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
pub(super) fn shorten(text: &str) -> String {
    match text.char_indices().nth(40) {
        Some((i, _)) => format!("{}…", text.get(..i).unwrap_or_default()),
        None => text.to_owned(),
    }
}

/// The fields `urdf-rs` reads from attributes of the element at `path`.
fn attribute_fields(path: &[&str]) -> &'static [&'static str] {
    match path {
        ["link" | "material"]
        | ["link", "visual" | "collision"]
        | ["link", "visual", "material"] => &["name"],
        ["joint"] => &["name", "type"],
        ["joint", "origin"] | ["link", "inertial" | "visual" | "collision", "origin"] => {
            &["xyz", "rpy"]
        }
        ["joint", "parent" | "child"] => &["link"],
        ["joint", "axis"] => &["xyz"],
        ["joint", "limit"] => &[
            "lower",
            "upper",
            "effort",
            "velocity",
            "acceleration",
            "deceleration",
            "jerk",
        ],
        ["joint", "mimic"] => &["joint", "multiplier", "offset"],
        ["joint", "dynamics"] => &["damping", "friction"],
        ["joint", "calibration"] => &["rising", "falling"],
        ["joint", "safety_controller"] => &[
            "soft_lower_limit",
            "soft_upper_limit",
            "k_position",
            "k_velocity",
        ],
        ["link", "inertial", "mass"] => &["value"],
        ["link", "inertial", "inertia"] => &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"],
        ["material", "color"] | ["link", "visual", "material", "color"] => &["rgba"],
        ["material", "texture"] | ["link", "visual", "material", "texture"] => &["filename"],
        ["link", "visual" | "collision", "geometry", shape] => match *shape {
            "box" => &["size"],
            "cylinder" | "capsule" => &["radius", "length"],
            "sphere" => &["radius"],
            "mesh" => &["filename", "scale"],
            _ => &[],
        },
        _ => &[],
    }
}

/// The fields `urdf-rs` reads from child elements of the element at `path`, each at most once
/// (`<visual>` and `<collision>` are lists and may repeat).
fn element_fields(path: &[&str]) -> &'static [&'static str] {
    match path {
        ["link"] => &["inertial"],
        ["joint"] => &[
            "origin",
            "parent",
            "child",
            "axis",
            "limit",
            "calibration",
            "dynamics",
            "mimic",
            "safety_controller",
        ],
        ["link", "inertial"] => &["origin", "mass", "inertia"],
        ["link", "visual"] => &["origin", "geometry", "material"],
        ["link", "collision"] => &["origin", "geometry"],
        ["material"] | ["link", "visual", "material"] => &["color", "texture"],
        _ => &[],
    }
}

/// The shapes a `<geometry>` may hold, one of them.
const SHAPES: [&str; 5] = ["box", "cylinder", "capsule", "sphere", "mesh"];

/// `<geometry>` of a `<visual>` or `<collision>`.
fn is_geometry(path: &[&str]) -> bool {
    matches!(path, ["link", "visual" | "collision", "geometry"])
}

/// The element at `path` (the child just met) against the children its parent already has:
/// a field given twice (two `<origin>` in one joint) is refused, and so is an element that
/// stands for an attribute field (`<origin><xyz>…</xyz></origin>`): `urdf-rs` would take one
/// of two values, or read a value from element text where URDF has an attribute.
pub(super) fn check_placement(
    path: &[&str],
    siblings: &[&str],
    owner: &str,
) -> Result<(), UrdfErrorKind> {
    let Some((&child, parent)) = path.split_last() else {
        return Ok(());
    };
    let element = || match parent.get(1..) {
        Some(inner) if !inner.is_empty() => format!("{owner} <{}>", inner.join(" ")),
        _ => owner.to_owned(),
    };
    if element_fields(parent).contains(&child) && siblings.contains(&child) {
        return Err(UrdfErrorKind::Repeated {
            element: element(),
            what: format!("<{child}>"),
        });
    }
    // `<link>` children other than <inertial>, <visual> and <collision> are dropped unread.
    if parent != ["link"] && attribute_fields(parent).contains(&child) {
        return Err(UrdfErrorKind::Parse(format!(
            "{}: <{child}> is an attribute in URDF, not an element",
            element()
        )));
    }
    if is_geometry(parent) {
        if !SHAPES.contains(&child) {
            return Err(UrdfErrorKind::InvalidValue {
                element: element(),
                expected: "one of <box>, <cylinder>, <capsule>, <sphere>, <mesh>",
                found: format!("<{}>", shorten(child)),
            });
        }
        if !siblings.is_empty() {
            return Err(UrdfErrorKind::Repeated {
                element: element(),
                what: "shape".to_owned(),
            });
        }
    }
    Ok(())
}

/// The attributes of the element at `path` (`qualified` names, and the same attributes by
/// local name): none may name a field that is a child element in URDF (`<joint origin="…">`),
/// and none may appear twice (RustyXML refuses a repeated attribute; two with one local name
/// and different prefixes are two values of one field to `urdf-rs`).
pub(super) fn check_attribute_names(
    path: &[&str],
    qualified: &[(&str, &str)],
    attributes: &[(&str, Cow<'_, str>)],
    owner: &str,
) -> Result<(), UrdfErrorKind> {
    let element = || describe_element(owner, path);
    let fields = attribute_fields(path);
    let elements = element_fields(path);
    let lists: &[&str] = match path {
        [] => &["link", "joint", "material"],
        ["link"] => &["visual", "collision"],
        _ => &[],
    };
    for (i, (&(name, _), (local, _))) in qualified.iter().zip(attributes).enumerate() {
        let earlier = qualified.get(..i).unwrap_or_default();
        let same_name = earlier.iter().any(|(n, _)| *n == name);
        let same_field = fields.contains(local)
            && attributes
                .get(..i)
                .unwrap_or_default()
                .iter()
                .any(|(l, _)| l == local);
        if same_name || same_field {
            return Err(UrdfErrorKind::Repeated {
                element: element(),
                what: format!("attribute '{}'", shorten(name)),
            });
        }
        if elements.contains(local) || lists.contains(local) {
            return Err(UrdfErrorKind::Parse(format!(
                "{}: '{local}' is an element in URDF, not an attribute",
                element()
            )));
        }
    }
    Ok(())
}

/// A `<geometry>` of a `<visual>` or `<collision>` ends: it must have held a shape.
pub(super) fn check_geometry(
    path: &[&str],
    children: &[&str],
    owner: &str,
) -> Result<(), UrdfErrorKind> {
    if is_geometry(path) && children.is_empty() {
        return Err(UrdfErrorKind::Missing {
            element: describe_element(owner, path),
            missing: "a shape (<box>, <cylinder>, <capsule>, <sphere> or <mesh>)".to_owned(),
        });
    }
    Ok(())
}

/// Text inside the element at `path`: only a `<geometry>` refuses it (`urdf-rs` would read it
/// as the name of a shape).
pub(super) fn check_text(path: &[&str], text: &str, owner: &str) -> Result<(), UrdfErrorKind> {
    let text = text.trim_matches(|c| matches!(c, ' ' | '\t' | '\n' | '\r'));
    if is_geometry(path) && !text.is_empty() {
        return Err(UrdfErrorKind::InvalidValue {
            element: describe_element(owner, path),
            expected: "a shape element",
            found: shorten(text),
        });
    }
    Ok(())
}

/// `joint 'elbow' <origin>` for the element at `path`.
pub(super) fn describe_element(owner: &str, path: &[&str]) -> String {
    match path.get(1..) {
        Some(inner) if !inner.is_empty() => format!("{owner} <{}>", inner.join(" ")),
        _ => owner.to_owned(),
    }
}
