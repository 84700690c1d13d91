//! The URDF reader: `roxmltree` parses the text into an XML tree (refusing what is not
//! well-formed XML, with line and column), and a few small functions over that tree
//! (`parse_pose`, `parse_inertial`, `parse_link`, `parse_limit`, `parse_joint`, `parse_robot`)
//! fill `urdf-rs`'s own [`Robot`] with what [`Model`](crate::Model) is built from.
//!
//! What it fills is what `urdf_rs::read_from_string` gives for those fields, with the same
//! defaults: the robot's name (empty when absent) and `version`; every `<link>` with its
//! `<inertial>` (none: mass 0, zero inertia; no `<origin>`: the identity pose); every `<joint>`
//! with name, type, `<origin>`, `<parent>`, `<child>`, `<axis>` (default (1, 0, 0)), `<limit>`
//! (absent: all zeros; `acceleration`, `deceleration` and `jerk` ∞), `<mimic>` (multiplier
//! and offset `None` when absent), `<calibration>`, `<dynamics>` and `<safety_controller>`.
//! Only elements without a namespace prefix are URDF elements. Everything else is skipped
//! unread, as urdfdom skips it: `<visual>`, `<collision>` and `<material>` (the `Robot`'s
//! `visual`, `collision` and `materials` stay empty), `<gazebo>`, `<transmission>`, unknown
//! elements and attributes. Each link and joint is read on its own: an error in one does not
//! stop the others from being read, so every faulty element is reported at once.

use roxmltree::{Document, Node, ParsingOptions, TextPos};
use urdf_rs::{
    Axis, Calibration, Dynamics, Inertia, Inertial, Joint, JointLimit, JointType, Link, LinkName,
    Mass, Mimic, Pose, Robot, SafetyController, Vec3,
};

use super::errors::Errors;
use crate::error::UrdfErrorKind;

/// What the reader gives besides the [`Robot`]: what `urdf-rs`'s types cannot say.
pub(super) struct Parsed {
    /// The robot, as `urdf-rs` would read it.
    pub robot: Robot,
    /// Per link: read without error.
    pub link_read: Vec<bool>,
    /// Per joint: read without error.
    pub joint_read: Vec<bool>,
    /// Per joint: whether it has a `<limit>` element (`urdf-rs` reads an absent one as zeros).
    pub has_limit: Vec<bool>,
}

/// Reads `text`; `None` when it is not a URDF document at all (the error is in `errors`).
pub(super) fn parse_urdf(text: &str, errors: &mut Errors) -> Option<Parsed> {
    let options = ParsingOptions {
        allow_dtd: true,
        ..ParsingOptions::default()
    };
    let document = match Document::parse_with_options(text, options) {
        Ok(document) => document,
        Err(e) => {
            errors.push(xml_error(text, &e));
            return None;
        }
    };
    parse_robot(&document, errors)
}

fn parse_robot(document: &Document<'_>, errors: &mut Errors) -> Option<Parsed> {
    let root = document.root_element();
    if !is_urdf(&root, "robot") {
        let text = document.input_text();
        let at = document.text_pos_at(root.range().start);
        let name_end = text[root.range()]
            .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
            .unwrap_or(0);
        errors.push(UrdfErrorKind::Parse {
            line: at.row,
            column: at.col,
            expected: "<robot> as the root element".to_owned(),
            found: format!(
                "{}>",
                &text[root.range().start..root.range().start + name_end]
            ),
        });
        return None;
    }
    let version = root.attribute("version");
    if let Some(v) = version.filter(|v| urdf_minor_version(v).is_none()) {
        errors.push(UrdfErrorKind::UnsupportedVersion { found: shorten(v) });
        return None;
    }
    let mut parsed = Parsed {
        robot: Robot {
            name: root.attribute("name").unwrap_or_default().to_owned(),
            version: version.map(str::to_owned),
            links: Vec::new(),
            joints: Vec::new(),
            materials: Vec::new(),
        },
        link_read: Vec::new(),
        joint_read: Vec::new(),
        has_limit: Vec::new(),
    };
    for node in root.children() {
        let before = errors.count();
        if is_urdf(&node, "link") {
            parsed.robot.links.push(parse_link(node, errors));
            parsed.link_read.push(errors.count() == before);
        } else if is_urdf(&node, "joint") {
            let (joint, has_limit) = parse_joint(node, errors);
            parsed.robot.joints.push(joint);
            parsed.joint_read.push(errors.count() == before);
            parsed.has_limit.push(has_limit);
        }
    }
    Some(parsed)
}

/// The minor version of a supported `<robot version>`, read as urdfdom reads it: `major.minor`,
/// both unsigned integers; URDF 1.0 and 1.1 (which adds `<origin quat_xyzw>`) are supported.
fn urdf_minor_version(version: &str) -> Option<u32> {
    let number = |s: &str| {
        (!s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()))
            .then(|| s.parse::<u32>().ok())
            .flatten()
    };
    let (major, minor) = version.split_once('.')?;
    match (number(major)?, number(minor)?) {
        (1, minor @ (0 | 1)) => Some(minor),
        _ => None,
    }
}

/// Whether the document of `node` is URDF 1.1 or later (absent or malformed versions are 1.0).
fn is_urdf_1_1(node: Node<'_, '_>) -> bool {
    let version = node.document().root_element().attribute("version");
    version.and_then(urdf_minor_version).unwrap_or(0) >= 1
}

fn parse_link(node: Node<'_, '_>, errors: &mut Errors) -> Link {
    let name = node.attribute("name");
    let owner = match name {
        Some(name) => format!("link '{name}'"),
        None => "<link>".to_owned(),
    };
    let link = Element::top(node, &owner);
    if name.is_none() {
        errors.push(link.missing("attribute 'name'"));
    }
    Link {
        name: name.unwrap_or_default().to_owned(),
        inertial: errors.ok(parse_inertial(&link)).unwrap_or_default(),
        visual: Vec::new(),
        collision: Vec::new(),
    }
}

fn parse_inertial(link: &Element<'_, '_, '_>) -> Result<Inertial, UrdfErrorKind> {
    let Some(inertial) = link.child("inertial", "inertial")? else {
        return Ok(Inertial::default());
    };
    let origin = inertial.child("origin", "inertial origin")?;
    let origin = origin.as_ref().map(parse_pose).transpose()?;
    let mass = inertial.required_child("mass", "inertial mass")?;
    let i = inertial.required_child("inertia", "inertial inertia")?;
    Ok(Inertial {
        origin: origin.unwrap_or_default(),
        mass: Mass {
            value: mass.required_number("value")?,
        },
        inertia: Inertia {
            ixx: i.required_number("ixx")?,
            ixy: i.required_number("ixy")?,
            ixz: i.required_number("ixz")?,
            iyy: i.required_number("iyy")?,
            iyz: i.required_number("iyz")?,
            izz: i.required_number("izz")?,
        },
    })
}

/// `<origin xyz rpy>`; from URDF 1.1 on the orientation may be `quat_xyzw` instead of `rpy`
/// (not both), read into the roll-pitch-yaw angles that give the same rotation.
pub(super) fn parse_pose(origin: &Element<'_, '_, '_>) -> Result<Pose, UrdfErrorKind> {
    let rpy = origin.vec3("rpy")?;
    let quat = match is_urdf_1_1(origin.node) {
        true => origin.quaternion("quat_xyzw")?,
        false => None,
    };
    let rpy = match (rpy, quat) {
        (Some(_), Some(_)) => {
            let found = origin.node.attribute("quat_xyzw").unwrap_or_default();
            return Err(origin.invalid("quat_xyzw", "either rpy or quat_xyzw, not both", found));
        }
        (Some(rpy), None) => rpy,
        (None, Some(q)) => {
            let (roll, pitch, yaw) = q.euler_angles();
            Vec3([roll, pitch, yaw])
        }
        (None, None) => Vec3::default(),
    };
    Ok(Pose {
        xyz: origin.vec3("xyz")?.unwrap_or_default(),
        rpy,
    })
}

/// The joint, and whether it has a `<limit>` element.
fn parse_joint(node: Node<'_, '_>, errors: &mut Errors) -> (Joint, bool) {
    let name = node.attribute("name");
    let owner = match name {
        Some(name) => format!("joint '{name}'"),
        None => "<joint>".to_owned(),
    };
    let joint = Element::top(node, &owner);
    if name.is_none() {
        errors.push(joint.missing("attribute 'name'"));
    }
    let joint_type = errors.ok(parse_joint_type(&joint, name.unwrap_or_default()));
    let link_of = |element: &'static str| -> Result<String, UrdfErrorKind> {
        let child = joint.required_child(element, element)?;
        Ok(child.required_text("link")?.to_owned())
    };
    let parent = errors.ok(link_of("parent"));
    let child = errors.ok(link_of("child"));
    let origin = errors.ok(joint.optional("origin", parse_pose)).flatten();
    let axis = errors.ok(joint.optional("axis", |axis| axis.required_vec3("xyz")));
    let limit = errors.ok(joint.optional("limit", parse_limit));
    let has_limit = matches!(limit, Some(Some(_)));
    let calibration = errors.ok(joint.optional("calibration", parse_calibration));
    let dynamics = errors.ok(joint.optional("dynamics", parse_dynamics));
    let mimic = errors.ok(joint.optional("mimic", parse_mimic));
    let safety_controller = errors.ok(joint.optional("safety_controller", parse_safety));
    let joint = Joint {
        name: name.unwrap_or_default().to_owned(),
        joint_type: joint_type.unwrap_or(JointType::Fixed),
        origin: origin.unwrap_or_default(),
        parent: LinkName {
            link: parent.unwrap_or_default(),
        },
        child: LinkName {
            link: child.unwrap_or_default(),
        },
        axis: axis
            .flatten()
            .map_or_else(Axis::default, |xyz| Axis { xyz }),
        limit: limit.flatten().unwrap_or_default(),
        calibration: calibration.flatten(),
        dynamics: dynamics.flatten(),
        mimic: mimic.flatten(),
        safety_controller: safety_controller.flatten(),
    };
    (joint, has_limit)
}

fn parse_joint_type(joint: &Element<'_, '_, '_>, name: &str) -> Result<JointType, UrdfErrorKind> {
    Ok(match joint.required_text("type")? {
        "revolute" => JointType::Revolute,
        "continuous" => JointType::Continuous,
        "prismatic" => JointType::Prismatic,
        "fixed" => JointType::Fixed,
        "floating" => JointType::Floating,
        "planar" => JointType::Planar,
        "spherical" => JointType::Spherical,
        word => {
            return Err(UrdfErrorKind::UnsupportedJoint {
                joint: name.to_owned(),
                kind: shorten(word),
            });
        }
    })
}

/// A `<limit>` as `urdf-rs` reads it for URDF 1.0: `velocity` required, the others 0 when
/// absent.
fn parse_limit(limit: &Element<'_, '_, '_>) -> Result<JointLimit, UrdfErrorKind> {
    Ok(JointLimit {
        lower: limit.number_or_zero("lower")?,
        upper: limit.number_or_zero("upper")?,
        effort: limit.number_or_zero("effort")?,
        velocity: limit.required_number("velocity")?,
        ..JointLimit::default()
    })
}

fn parse_calibration(calibration: &Element<'_, '_, '_>) -> Result<Calibration, UrdfErrorKind> {
    Ok(Calibration {
        rising: calibration.number("rising")?,
        falling: calibration.number("falling")?,
    })
}

fn parse_dynamics(dynamics: &Element<'_, '_, '_>) -> Result<Dynamics, UrdfErrorKind> {
    Ok(Dynamics {
        damping: dynamics.number_or_zero("damping")?,
        friction: dynamics.number_or_zero("friction")?,
    })
}

fn parse_mimic(mimic: &Element<'_, '_, '_>) -> Result<Mimic, UrdfErrorKind> {
    Ok(Mimic {
        joint: mimic.required_text("joint")?.to_owned(),
        multiplier: mimic.number("multiplier")?,
        offset: mimic.number("offset")?,
    })
}

fn parse_safety(safety: &Element<'_, '_, '_>) -> Result<SafetyController, UrdfErrorKind> {
    Ok(SafetyController {
        soft_lower_limit: safety.number_or_zero("soft_lower_limit")?,
        soft_upper_limit: safety.number_or_zero("soft_upper_limit")?,
        k_position: safety.number_or_zero("k_position")?,
        k_velocity: safety.required_number("k_velocity")?,
    })
}

/// Whether `node` is the URDF element `name`: an element of that name without a namespace
/// prefix (its namespace is the default one, which no URDF declares).
pub(super) fn is_urdf(node: &Node<'_, '_>, name: &str) -> bool {
    node.is_element() && node.tag_name().name() == name && {
        let namespace = node.tag_name().namespace();
        namespace.is_none() || namespace == node.default_namespace()
    }
}

/// An element being read, and how errors name it: `joint 'elbow' <limit>`.
pub(super) struct Element<'a, 'input, 'o> {
    pub(super) node: Node<'a, 'input>,
    /// The link or joint it belongs to: `joint 'elbow'`.
    pub(super) owner: &'o str,
    /// Its place inside that link or joint (`inertial origin`), empty for the link or joint.
    pub(super) path: &'static str,
}

impl<'a, 'input, 'o> Element<'a, 'input, 'o> {
    pub(super) fn top(node: Node<'a, 'input>, owner: &'o str) -> Self {
        Element {
            node,
            owner,
            path: "",
        }
    }

    /// `joint 'elbow' <limit>`.
    pub(super) fn name(&self) -> String {
        if self.path.is_empty() {
            self.owner.to_owned()
        } else {
            format!("{} <{}>", self.owner, self.path)
        }
    }

    /// `joint 'elbow' <limit velocity>`.
    fn attribute_name(&self, attr: &str) -> String {
        if self.path.is_empty() {
            format!("{} <{attr}>", self.owner)
        } else {
            format!("{} <{} {attr}>", self.owner, self.path)
        }
    }

    pub(super) fn missing(&self, what: &str) -> UrdfErrorKind {
        UrdfErrorKind::Missing {
            element: self.name(),
            missing: what.to_owned(),
        }
    }

    pub(super) fn invalid(&self, attr: &str, expected: &'static str, found: &str) -> UrdfErrorKind {
        UrdfErrorKind::InvalidValue {
            element: self.attribute_name(attr),
            expected,
            found: shorten(found),
        }
    }

    /// The child element `name`, if any; `path` names it in errors. URDF gives each field once:
    /// a second one is refused, as no reader can know which one is meant.
    pub(super) fn child(
        &self,
        name: &str,
        path: &'static str,
    ) -> Result<Option<Self>, UrdfErrorKind> {
        let mut found = None;
        for node in self.node.children().filter(|n| is_urdf(n, name)) {
            if found.is_some() {
                return Err(UrdfErrorKind::Repeated {
                    element: self.name(),
                    what: format!("<{name}>"),
                });
            }
            found = Some(Element {
                node,
                owner: self.owner,
                path,
            });
        }
        Ok(found)
    }

    /// The child element `name` of a `<joint>` read by `read`, if there is one.
    fn optional<T>(
        &self,
        name: &'static str,
        read: impl FnOnce(&Self) -> Result<T, UrdfErrorKind>,
    ) -> Result<Option<T>, UrdfErrorKind> {
        self.child(name, name)?.as_ref().map(read).transpose()
    }

    pub(super) fn required_child(
        &self,
        name: &str,
        path: &'static str,
    ) -> Result<Self, UrdfErrorKind> {
        self.child(name, path)?
            .ok_or_else(|| self.missing(&format!("<{name}>")))
    }

    pub(super) fn required_text(&self, attr: &str) -> Result<&'a str, UrdfErrorKind> {
        self.node
            .attribute(attr)
            .ok_or_else(|| self.missing(&format!("attribute '{attr}'")))
    }

    /// Attribute `attr` as a number (surrounding white space allowed, as `urdf-rs` reads it).
    pub(super) fn number(&self, attr: &str) -> Result<Option<f64>, UrdfErrorKind> {
        self.node
            .attribute(attr)
            .map(|v| {
                v.trim()
                    .parse()
                    .map_err(|_| self.invalid(attr, "a number", v))
            })
            .transpose()
    }

    fn number_or_zero(&self, attr: &str) -> Result<f64, UrdfErrorKind> {
        Ok(self.number(attr)?.unwrap_or(0.0))
    }

    fn required_number(&self, attr: &str) -> Result<f64, UrdfErrorKind> {
        self.required_text(attr)?;
        self.number_or_zero(attr)
    }

    /// Attribute `attr` as three numbers separated by white space.
    pub(super) fn vec3(&self, attr: &str) -> Result<Option<Vec3>, UrdfErrorKind> {
        let Some(v) = self.node.attribute(attr) else {
            return Ok(None);
        };
        let mut xyz = [0.0; 3];
        let mut words = v.split_whitespace();
        for x in &mut xyz {
            *x = words
                .next()
                .and_then(|w| w.parse().ok())
                .ok_or_else(|| self.invalid(attr, "three numbers", v))?;
        }
        if words.next().is_some() {
            return Err(self.invalid(attr, "three numbers", v));
        }
        Ok(Some(Vec3(xyz)))
    }

    /// Four finite numbers `x y z w`, not all zero, as a unit quaternion.
    fn quaternion(
        &self,
        attr: &str,
    ) -> Result<Option<nalgebra::UnitQuaternion<f64>>, UrdfErrorKind> {
        let Some(v) = self.node.attribute(attr) else {
            return Ok(None);
        };
        let expected = "four finite numbers x y z w, not all zero";
        let numbers: Vec<f64> = v
            .split_whitespace()
            .map(|w| w.parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| self.invalid(attr, expected, v))?;
        match numbers[..] {
            [x, y, z, w]
                if numbers.iter().all(|n| n.is_finite()) && numbers.iter().any(|n| *n != 0.0) =>
            {
                let q = nalgebra::Quaternion::new(w, x, y, z);
                Ok(Some(nalgebra::UnitQuaternion::from_quaternion(q)))
            }
            _ => Err(self.invalid(attr, expected, v)),
        }
    }

    fn required_vec3(&self, attr: &str) -> Result<Vec3, UrdfErrorKind> {
        self.required_text(attr)?;
        Ok(self.vec3(attr)?.unwrap_or_default())
    }
}

/// At most 40 characters of `text`, for an error message.
pub(super) fn shorten(text: &str) -> String {
    match text.char_indices().nth(40) {
        Some((i, _)) => format!("{}…", &text[..i]),
        None => text.to_owned(),
    }
}

/// A `roxmltree` error as a [`UrdfErrorKind::Parse`]: where, what was expected, what is there.
fn xml_error(text: &str, error: &roxmltree::Error) -> UrdfErrorKind {
    use roxmltree::Error as E;
    let end = position_of(text, text.len());
    let (at, expected, found) = match error {
        E::UnexpectedCloseTag(expected, actual, at) => {
            (*at, format!("</{expected}>"), Some(format!("</{actual}>")))
        }
        E::UnexpectedEndOfStream | E::UnclosedRootNode => {
            (end, "the end tags of the open elements".to_owned(), None)
        }
        E::NoRootNode => (end, "a <robot> element".to_owned(), None),
        E::InvalidChar(expected, _, at) => (*at, format!("'{}'", char::from(*expected)), None),
        E::InvalidChar2(expected, _, at) => (*at, (*expected).to_owned(), None),
        E::InvalidString(expected, at) => (*at, format!("'{expected}'"), None),
        E::UnknownNamespace(prefix, at) => (
            *at,
            "a namespace prefix declared by an xmlns attribute".to_owned(),
            Some(format!("the undeclared prefix '{}'", shorten(prefix))),
        ),
        E::UnknownEntityReference(name, at) => (
            *at,
            "a declared entity (&amp;, &lt;, &gt;, &quot;, &apos; or one of the DTD)".to_owned(),
            Some(format!("'&{};'", shorten(name))),
        ),
        E::DuplicatedAttribute(name, at) => (
            *at,
            format!("attribute '{}' once", shorten(name)),
            Some("it twice".to_owned()),
        ),
        E::NonXmlChar(c, at) => (
            *at,
            "a character that XML allows".to_owned(),
            Some(format!("U+{:04X}", u32::from(*c))),
        ),
        E::UnexpectedDeclaration(at) => (
            *at,
            "the XML declaration <?xml …?> only at the start of the document".to_owned(),
            None,
        ),
        other => {
            // roxmltree's own words, without its trailing " at line:column"
            let message = other.to_string();
            let message = message.rsplit_once(" at ").map_or(&*message, |(m, _)| m);
            (other.pos(), format!("well-formed XML ({message})"), None)
        }
    };
    UrdfErrorKind::Parse {
        line: at.row,
        column: at.col,
        expected,
        found: found.unwrap_or_else(|| text_at(text, at)),
    }
}

/// Line and column (from 1, the column in characters) of byte `offset`.
pub(super) fn position_of(text: &str, offset: usize) -> TextPos {
    let before = &text[..offset];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let row = before.bytes().filter(|&b| b == b'\n').count() + 1;
    let col = before[line_start..].chars().count() + 1;
    TextPos::new(
        u32::try_from(row).unwrap_or(u32::MAX),
        u32::try_from(col).unwrap_or(u32::MAX),
    )
}

/// The text at `at`, to the end of its line and shortened, or `the end of the line` (`of the
/// text`).
fn text_at(text: &str, at: TextPos) -> String {
    let row = (at.row as usize).saturating_sub(1);
    let line = text.split('\n').nth(row).unwrap_or_default();
    let rest: String = line
        .chars()
        .skip((at.col as usize).saturating_sub(1))
        .take(20)
        .collect::<String>()
        .trim_end()
        .to_owned();
    if rest.is_empty() && at == position_of(text, text.len()) {
        "the end of the text".to_owned()
    } else if rest.is_empty() {
        "the end of the line".to_owned()
    } else {
        format!("'{rest}'")
    }
}
