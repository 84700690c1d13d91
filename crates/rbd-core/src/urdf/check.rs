//! The pre-pass: the whole document read once, token by token, before `urdf-rs` sees it.

use super::MAX_XML_DEPTH;
use super::lexer::{Lexer, Token, local_name, syntax_error, unescape};
use crate::error::UrdfErrorKind;

/// Reads the whole document once before `urdf-rs` does, splitting it where RustyXML 0.3 splits
/// it, and refuses: XML nested deeper than [`MAX_XML_DEPTH`]; a root other than `<robot>`;
/// text or elements outside it; end tags that do not match; and, inside each `<link>` and
/// `<joint>`, numbers that do not parse, missing required attributes or children and unknown
/// joint types.
pub(super) fn check_document(text: &str) -> Result<(), UrdfErrorKind> {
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
