//! The reader: one pass over the text, token by token, that checks every element as it comes
//! ([`check`](super::check)) and fills `urdf-rs`'s own [`Robot`] with what
//! [`Model`](crate::Model) is built from.
//!
//! What it fills is what `urdf-rs` 0.10's `read_from_string` would give for those fields, with
//! the same defaults: the robot's name (empty when absent) and `version`; every `<link>` with
//! its `<inertial>` (no `<inertial>`: mass 0, zero inertia; no `<origin>`: the identity pose);
//! every `<joint>` with name, type, `<origin>`, `<parent>`, `<child>`, `<axis>` (default
//! (1, 0, 0)), `<limit>` (absent: all zeros; before URDF 1.2 `acceleration`, `deceleration` and
//! `jerk` are ∞, from 1.2 on omitted limits are ±∞ and `deceleration` defaults to
//! `acceleration`), `<mimic>` (multiplier and offset `None` when absent), `<calibration>`,
//! `<dynamics>` and `<safety_controller>`. From URDF 1.1 on an `<origin quat_xyzw>` becomes
//! `rpy` as `urdf-rs` converts it. `visual`, `collision` and `materials` stay empty: the engine
//! never reads them. Their elements are still checked as `urdf-rs` checks them (a `<visual>`
//! needs a `<geometry>` holding one shape with its attributes, a `<material>` a name, …), so a
//! file loads here exactly when it did through `urdf-rs`, apart from the cases listed in
//! docs/urdf-support.md. The test `tests/urdf_oracle.rs` holds this reader to
//! `urdf_rs::read_from_string` field by field.

use std::borrow::Cow;

use urdf_rs::{
    Axis, Calibration, Dynamics, Inertial, Joint, JointLimit, JointType, Link, LinkName, Mimic,
    Pose, Robot, SafetyController, Vec3,
};

use super::MAX_XML_DEPTH;
use super::check::{
    check_attribute_names, check_attributes, check_children, check_geometry, check_placement,
    check_text, describe, describe_element, shorten, urdf_version,
};
use super::lexer::{
    Lexer, Token, first_non_xml_char, is_xml_name, local_name, prefix, syntax_error, unescape,
};
use crate::error::UrdfErrorKind;

/// Attributes of one start tag: local names, values with entities replaced.
type Attributes<'a> = [(&'a str, Cow<'a, str>)];

/// An element whose end tag has not been read yet.
struct OpenElement<'a> {
    /// Qualified name, as the end tag must repeat it.
    name: &'a str,
    /// Its local name.
    local: &'a str,
    /// Local names of the child elements read so far (not kept for `<robot>`).
    children: Vec<&'a str>,
    /// Namespace prefixes the start tag declares, and whether each is bound (`xmlns:p=""`
    /// unbinds `p`).
    namespaces: Vec<(&'a str, bool)>,
}

/// The child of `<robot>` being read.
enum Item {
    Link(Link),
    Joint(Joint),
    /// Anything else (`<material>`, `<gazebo>`, …): checked, not kept.
    Other,
}

/// Reads the whole document once, splitting it where RustyXML 0.3 splits it, into the
/// [`Robot`] that `urdf-rs` would build, and refuses: characters XML does not allow; XML
/// nested deeper than [`MAX_XML_DEPTH`]; a root other than `<robot>`; text or elements outside
/// it; end tags that do not match; unbound namespace prefixes, invalid entities and repeated
/// attributes (as RustyXML does); and, inside each `<link>`, `<joint>` and `<material>`,
/// numbers that do not parse, missing required attributes or children, unknown joint types,
/// fields given twice or out of place, and what `urdf-rs` refuses by URDF version (an
/// `<origin>` with both `rpy` and `quat_xyzw`, negative or inverted URDF 1.2 limits, URDF 1.2
/// shapes that are not positive).
pub(crate) fn read_document(text: &str) -> Result<Robot, UrdfErrorKind> {
    if let Some((at, c)) = first_non_xml_char(text) {
        let what = format!(
            "character U+{:04X}, which XML does not allow,",
            u32::from(c)
        );
        return Err(syntax_error(text, at, &what));
    }
    let mut lexer = Lexer { text, pos: 0 };
    // The open elements, `<robot>` first.
    let mut open: Vec<OpenElement<'_>> = Vec::new();
    let mut root_closed = false;
    let mut version = (1, 0);
    let mut top_level = 0usize;
    // The `<link>` or `<joint>` being read, as errors name it: `joint 'elbow'`.
    let mut owner = String::new();
    let mut item = Item::Other;
    let mut robot = Robot {
        name: String::new(),
        version: None,
        links: Vec::new(),
        joints: Vec::new(),
        materials: Vec::new(),
    };
    loop {
        let at = lexer.pos;
        let Some(token) = lexer.next_token() else {
            break;
        };
        let token = token.map_err(|bad| match open.last() {
            Some(element) if bad >= text.len() => {
                UrdfErrorKind::Parse(format!("the document ends inside <{}>", element.name))
            }
            _ if root_closed => syntax_error(text, bad, "malformed XML after </robot>"),
            // `</robot ?>`: RustyXML ends the element at the name, so urdf-rs reads a root
            // closed that way and ignores the rest
            Some(element) if text[at..].starts_with("</") => {
                let message = format!("malformed end tag in <{}>", element.name);
                syntax_error(text, bad, &message)
            }
            _ => syntax_error(text, bad, "malformed XML"),
        })?;
        match token {
            Token::Other => {
                // XML allows `<?xml …?>` only as the first thing in the document
                if at > text.len() - text.trim_start_matches('\u{feff}').len()
                    && is_xml_declaration(&text[at..])
                {
                    return Err(syntax_error(
                        text,
                        at,
                        "an XML declaration <?xml …?> after the start of the document",
                    ));
                }
                // a processing instruction names its target (`<??x>` has none)
                if let Some(rest) = text[at..].strip_prefix("<?") {
                    let target = &rest[..rest
                        .find(|c: char| c.is_ascii_whitespace() || c == '?')
                        .unwrap_or(rest.len())];
                    if !is_xml_name(target) {
                        let message = format!(
                            "processing instruction target '{}' is not an XML name",
                            shorten(target)
                        );
                        return Err(syntax_error(text, at, &message));
                    }
                }
            }
            // urdf-rs's second parser reads CDATA as text: in a <geometry>, as a shape's name.
            Token::CData(t) => {
                if open.last().is_some_and(|e| e.local == "geometry") {
                    check_text(&element_path(&open, None), t, &owner)?;
                }
            }
            Token::Text(t) => {
                if open.is_empty() {
                    let blank = t
                        .trim_matches(|c: char| c.is_whitespace() || c == '\u{feff}')
                        .is_empty();
                    if !blank {
                        let place = if root_closed {
                            "after </robot>"
                        } else {
                            "before <robot>"
                        };
                        return Err(syntax_error(text, at, &format!("text {place}")));
                    }
                    continue;
                }
                let Some(decoded) = unescape(t) else {
                    return Err(syntax_error(text, at, "invalid entity in text"));
                };
                if open
                    .last()
                    .is_some_and(|e| local_name(e.name) == "geometry")
                {
                    check_text(&element_path(&open, None), &decoded, &owner)?;
                }
            }
            Token::Start {
                name,
                attributes: qualified,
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
                // An element's own name is checked at its end, so that a 100,000-deep nesting
                // inside a badly named element is still reported as too deep.
                if empty && !is_xml_name(name) {
                    return Err(not_a_name(text, at, name));
                }
                let mut attributes = Vec::with_capacity(qualified.len());
                for &(attr, raw) in &qualified {
                    if !is_xml_name(attr) {
                        return Err(not_a_name(text, at, attr));
                    }
                    let Some(value) = unescape(raw) else {
                        let what = format!("invalid entity in attribute '{}'", shorten(attr));
                        return Err(syntax_error(text, at, &what));
                    };
                    attributes.push((local_name(attr), value));
                }
                let namespaces = declared_prefixes(&qualified, &attributes);
                let names = std::iter::once(name).chain(qualified.iter().map(|(a, _)| *a));
                for qualified_name in names {
                    if let Some(p) = prefix(qualified_name)
                        && !is_bound(p, &namespaces, &open)
                    {
                        let what = format!("unbound namespace prefix '{}'", shorten(p));
                        return Err(syntax_error(text, at, &what));
                    }
                }
                if open.is_empty() {
                    check_attribute_names(&[], &qualified, &attributes, "<robot>")?;
                    version = urdf_version(&attributes);
                    robot.name = value(&attributes, "name").unwrap_or_default().to_owned();
                    robot.version = value(&attributes, "version").map(str::to_owned);
                    open.push(OpenElement {
                        name,
                        local,
                        children: Vec::new(),
                        namespaces,
                    });
                    if empty {
                        root_closed = true;
                        open.clear();
                    }
                    continue;
                }
                let parent_local = open.last().map_or("", |e| e.local);
                if open.len() == 1 {
                    top_level += 1;
                    owner = match value(&attributes, "name") {
                        Some(n) => format!("{local} '{n}'"),
                        None => format!("<{local}> #{top_level}"),
                    };
                }
                let path = element_path(&open, Some(local));
                if let Some(parent) = open.last_mut()
                    && path.len() > 1
                {
                    check_placement(&path, &parent.children, &owner)?;
                    parent.children.push(local);
                }
                check_attribute_names(&path, &qualified, &attributes, &owner)?;
                check_attributes(&path, &attributes, &owner, version >= (1, 2))?;
                let context = Context {
                    path: &path,
                    attributes: &attributes,
                    owner: &owner,
                    version,
                };
                if open.len() == 1 {
                    item = context.start_item(local);
                }
                context.check_versioned(parent_local, local, &item)?;
                context.read_into(&mut item)?;
                if empty {
                    check_children(&path, &[], &owner)?;
                    check_geometry(&path, &[], &owner)?;
                    if open.len() == 1 {
                        finish(&mut robot, &mut item);
                    }
                } else {
                    open.push(OpenElement {
                        name,
                        local,
                        children: Vec::new(),
                        namespaces,
                    });
                }
            }
            Token::End { name } => {
                let Some(element) = open.pop() else {
                    // after a self-closed `<robot/>` the stray end tag is content after the root
                    let message = if root_closed {
                        format!("</{name}> after </robot>")
                    } else {
                        format!("</{name}> closes no element")
                    };
                    return Err(syntax_error(text, at, &message));
                };
                if element.name != name {
                    let message = format!("</{name}> closes <{}>", element.name);
                    return Err(syntax_error(text, at, &message));
                }
                if !is_xml_name(name) {
                    return Err(not_a_name(text, at, name));
                }
                if open.is_empty() {
                    root_closed = true;
                } else {
                    let path = element_path(&open, Some(element.local));
                    check_children(&path, &element.children, &owner)?;
                    check_geometry(&path, &element.children, &owner)?;
                    if open.len() == 1 {
                        finish(&mut robot, &mut item);
                    }
                }
            }
        }
    }
    match open.last() {
        _ if root_closed => Ok(robot),
        Some(element) => Err(UrdfErrorKind::Parse(format!(
            "the document ends inside <{}>",
            element.name
        ))),
        None => Err(UrdfErrorKind::Parse("no <robot> element".to_owned())),
    }
}

/// A tag or attribute name that XML does not allow, at byte `at`.
fn not_a_name(text: &str, at: usize, name: &str) -> UrdfErrorKind {
    syntax_error(text, at, &format!("'{}' is not an XML name", shorten(name)))
}

/// Local names from the child of `<robot>` down to `local` (or to the innermost open element):
/// `["joint", "origin"]`.
fn element_path<'a>(open: &[OpenElement<'a>], local: Option<&'a str>) -> Vec<&'a str> {
    let mut path = Vec::with_capacity(open.len() + 1);
    path.extend(open.iter().skip(1).map(|e| e.local));
    path.extend(local);
    path
}

/// The value of attribute `name`, entities replaced.
fn value<'a>(attributes: &'a Attributes<'_>, name: &str) -> Option<&'a str> {
    attributes
        .iter()
        .find(|(a, _)| *a == name)
        .map(|(_, v)| v.as_ref())
}

/// The prefixes an element's `xmlns:p="…"` attributes declare.
fn declared_prefixes<'a>(
    qualified: &[(&'a str, &'a str)],
    attributes: &Attributes<'_>,
) -> Vec<(&'a str, bool)> {
    qualified
        .iter()
        .zip(attributes)
        .filter(|((name, _), _)| prefix(name) == Some("xmlns"))
        .map(|((name, _), (_, value))| (local_name(name), !value.is_empty()))
        .collect()
}

/// Whether `prefix` is bound where an element declaring `own` opens inside `open`: the nearest
/// declaration decides; `xml` and `xmlns` are bound from the start, as in RustyXML.
fn is_bound(prefix: &str, own: &[(&str, bool)], open: &[OpenElement<'_>]) -> bool {
    let scopes = std::iter::once(own).chain(open.iter().rev().map(|e| e.namespaces.as_slice()));
    for scope in scopes {
        if let Some(&(_, bound)) = scope.iter().rev().find(|(p, _)| *p == prefix) {
            return bound;
        }
    }
    matches!(prefix, "xml" | "xmlns")
}

/// The finished child of `<robot>` joins the robot.
fn finish(robot: &mut Robot, item: &mut Item) {
    match std::mem::replace(item, Item::Other) {
        Item::Link(link) => robot.links.push(link),
        Item::Joint(joint) => robot.joints.push(joint),
        Item::Other => {}
    }
}

/// One start tag being read: where it is, its attributes, who errors name.
struct Context<'c, 'a> {
    path: &'c [&'a str],
    attributes: &'c Attributes<'a>,
    owner: &'c str,
    version: (u32, u32),
}

impl Context<'_, '_> {
    fn value(&self, name: &str) -> Option<&str> {
        value(self.attributes, name)
    }

    fn invalid(&self, attr: &str, expected: &'static str, found: &str) -> UrdfErrorKind {
        UrdfErrorKind::InvalidValue {
            element: describe(self.owner, self.path, attr),
            expected,
            found: shorten(found),
        }
    }

    /// Attribute `attr` as a number, as `urdf-rs` parses one (surrounding white space allowed).
    fn number(&self, attr: &str) -> Result<Option<f64>, UrdfErrorKind> {
        self.value(attr)
            .map(|v| {
                v.trim()
                    .parse::<f64>()
                    .map_err(|_| self.invalid(attr, "a number", v))
            })
            .transpose()
    }

    /// Attribute `attr` as a number, 0 when absent (`urdf-rs`'s default).
    fn number_or_zero(&self, attr: &str) -> Result<f64, UrdfErrorKind> {
        Ok(self.number(attr)?.unwrap_or(0.0))
    }

    /// Attribute `attr` as three numbers.
    fn vec3(&self, attr: &str) -> Result<Option<Vec3>, UrdfErrorKind> {
        let Some(v) = self.value(attr) else {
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

    /// The child of `<robot>` that starts here.
    fn start_item(&self, local: &str) -> Item {
        let name = self.value("name").unwrap_or_default().to_owned();
        match local {
            "link" => Item::Link(Link {
                name,
                inertial: Inertial::default(),
                visual: Vec::new(),
                collision: Vec::new(),
            }),
            "joint" => Item::Joint(Joint {
                name,
                joint_type: joint_type(self.value("type").unwrap_or_default()),
                origin: Pose::default(),
                parent: LinkName::default(),
                child: LinkName::default(),
                axis: Axis::default(),
                limit: JointLimit::default(),
                calibration: None,
                dynamics: None,
                mimic: None,
                safety_controller: None,
            }),
            _ => Item::Other,
        }
    }

    /// What `urdf-rs` checks by URDF version, wherever the element is (it converts the whole
    /// tree before reading it): `<origin quat_xyzw>` from 1.1, `<limit>` of a `<joint>` and
    /// the shapes of a `<geometry>` from 1.2.
    fn check_versioned(&self, parent: &str, local: &str, item: &Item) -> Result<(), UrdfErrorKind> {
        if local == "origin" {
            self.quat_rpy()?;
        }
        if self.version < (1, 2) {
            return Ok(());
        }
        if local == "limit" && parent == "joint" {
            let joint = match item {
                Item::Joint(j) if self.path == ["joint", "limit"] => j.name.as_str(),
                _ => self.owner,
            };
            self.check_limit_1_2(joint)?;
        }
        if parent == "geometry" {
            let attrs: &[&str] = match local {
                "sphere" => &["radius"],
                "box" => &["size"],
                "cylinder" | "capsule" => &["radius", "length"],
                _ => &[],
            };
            for &attr in attrs {
                let Some(v) = self.value(attr) else { continue };
                let positive = v
                    .split_whitespace()
                    .filter_map(|w| w.parse::<f64>().ok())
                    .all(|x| x.is_finite() && x > 0.0);
                if !positive {
                    return Err(self.invalid(attr, "positive finite numbers (URDF 1.2)", v));
                }
            }
        }
        Ok(())
    }

    /// `quat_xyzw` as roll, pitch, yaw from URDF 1.1 on (ignored before, as `urdf-rs` and
    /// urdfdom ignore it); `None` without one.
    fn quat_rpy(&self) -> Result<Option<[f64; 3]>, UrdfErrorKind> {
        let Some(quat) = self.value("quat_xyzw") else {
            return Ok(None);
        };
        if self.version < (1, 1) {
            return Ok(None);
        }
        if self.value("rpy").is_some() {
            return Err(UrdfErrorKind::Repeated {
                element: describe_element(self.owner, self.path),
                what: "orientation (both rpy and quat_xyzw)".to_owned(),
            });
        }
        let mut q = [0.0f64; 4];
        let mut words = quat.split_whitespace();
        for x in &mut q {
            *x = words
                .next()
                .and_then(|w| w.parse().ok())
                .ok_or_else(|| self.invalid("quat_xyzw", "four numbers", quat))?;
        }
        if words.next().is_some() {
            return Err(self.invalid("quat_xyzw", "four numbers", quat));
        }
        // urdf-rs turns a NaN quaternion into the identity without a word; refuse it instead.
        if let Some(&x) = q.iter().find(|x| !x.is_finite()) {
            return Err(UrdfErrorKind::NonFinite {
                element: describe(self.owner, self.path, "quat_xyzw"),
                value: x,
            });
        }
        Ok(Some(quaternion_to_rpy(q)))
    }

    /// An `<origin>` as `urdf-rs` reads it.
    fn pose(&self) -> Result<Pose, UrdfErrorKind> {
        let xyz = self.vec3("xyz")?.unwrap_or_default();
        let rpy = match self.quat_rpy()? {
            Some(rpy) => Vec3(rpy),
            None => self.vec3("rpy")?.unwrap_or_default(),
        };
        Ok(Pose { xyz, rpy })
    }

    /// What `urdf-rs` refuses in the `<limit>` of a joint from URDF 1.2 on: a value that does
    /// not parse or is NaN, upper below lower, a negative rate.
    fn check_limit_1_2(&self, joint: &str) -> Result<(), UrdfErrorKind> {
        let read = |attr: &str| -> Result<Option<f64>, UrdfErrorKind> {
            let value = self.number(attr)?;
            if let Some(x) = value.filter(|x| x.is_nan()) {
                return Err(UrdfErrorKind::NonFinite {
                    element: describe(self.owner, self.path, attr),
                    value: x,
                });
            }
            Ok(value)
        };
        let (lower, upper) = (read("lower")?, read("upper")?);
        if let (Some(lower), Some(upper)) = (lower, upper)
            && upper < lower
        {
            return Err(UrdfErrorKind::InvalidLimit {
                joint: joint.to_owned(),
                message: format!("lower limit {lower} above upper limit {upper}"),
            });
        }
        for attr in ["effort", "velocity", "acceleration", "deceleration", "jerk"] {
            if let Some(x) = read(attr)?.filter(|x| *x < 0.0) {
                return Err(UrdfErrorKind::InvalidLimit {
                    joint: joint.to_owned(),
                    message: format!("negative {attr} limit {x}"),
                });
            }
        }
        Ok(())
    }

    /// A `<limit>` as `urdf-rs` reads it for the document's URDF version.
    fn limit(&self) -> Result<JointLimit, UrdfErrorKind> {
        if self.version < (1, 2) {
            return Ok(JointLimit {
                lower: self.number_or_zero("lower")?,
                upper: self.number_or_zero("upper")?,
                effort: self.number_or_zero("effort")?,
                velocity: self.number_or_zero("velocity")?,
                ..JointLimit::default()
            });
        }
        let or = |attr: &str, default: f64| {
            Ok::<_, UrdfErrorKind>(self.number(attr)?.unwrap_or(default))
        };
        let acceleration = or("acceleration", f64::INFINITY)?;
        Ok(JointLimit {
            lower: or("lower", f64::NEG_INFINITY)?,
            upper: or("upper", f64::INFINITY)?,
            effort: or("effort", f64::INFINITY)?,
            velocity: or("velocity", f64::INFINITY)?,
            acceleration,
            deceleration: or("deceleration", acceleration)?,
            jerk: or("jerk", f64::INFINITY)?,
        })
    }

    /// Fills the part of `item` that this element holds.
    fn read_into(&self, item: &mut Item) -> Result<(), UrdfErrorKind> {
        match (item, self.path) {
            (Item::Link(link), ["link", "inertial", child]) => {
                let inertial = &mut link.inertial;
                match *child {
                    "origin" => inertial.origin = self.pose()?,
                    "mass" => inertial.mass.value = self.number_or_zero("value")?,
                    "inertia" => {
                        let i = &mut inertial.inertia;
                        i.ixx = self.number_or_zero("ixx")?;
                        i.ixy = self.number_or_zero("ixy")?;
                        i.ixz = self.number_or_zero("ixz")?;
                        i.iyy = self.number_or_zero("iyy")?;
                        i.iyz = self.number_or_zero("iyz")?;
                        i.izz = self.number_or_zero("izz")?;
                    }
                    _ => {}
                }
            }
            (Item::Joint(joint), ["joint", child]) => match *child {
                "origin" => joint.origin = self.pose()?,
                "parent" => joint.parent.link = self.value("link").unwrap_or_default().to_owned(),
                "child" => joint.child.link = self.value("link").unwrap_or_default().to_owned(),
                "axis" => joint.axis.xyz = self.vec3("xyz")?.unwrap_or_default(),
                "limit" => joint.limit = self.limit()?,
                "calibration" => {
                    joint.calibration = Some(Calibration {
                        rising: self.number("rising")?,
                        falling: self.number("falling")?,
                    });
                }
                "dynamics" => {
                    joint.dynamics = Some(Dynamics {
                        damping: self.number_or_zero("damping")?,
                        friction: self.number_or_zero("friction")?,
                    });
                }
                "mimic" => {
                    joint.mimic = Some(Mimic {
                        joint: self.value("joint").unwrap_or_default().to_owned(),
                        multiplier: self.number("multiplier")?,
                        offset: self.number("offset")?,
                    });
                }
                "safety_controller" => {
                    joint.safety_controller = Some(SafetyController {
                        soft_lower_limit: self.number_or_zero("soft_lower_limit")?,
                        soft_upper_limit: self.number_or_zero("soft_upper_limit")?,
                        k_position: self.number_or_zero("k_position")?,
                        k_velocity: self.number_or_zero("k_velocity")?,
                    });
                }
                _ => {}
            },
            _ => {}
        }
        Ok(())
    }
}

/// A URDF joint type word; `check_attributes` has refused any other.
fn joint_type(word: &str) -> JointType {
    match word {
        "revolute" => JointType::Revolute,
        "continuous" => JointType::Continuous,
        "prismatic" => JointType::Prismatic,
        "floating" => JointType::Floating,
        "planar" => JointType::Planar,
        "spherical" => JointType::Spherical,
        _ => JointType::Fixed,
    }
}

/// A quaternion (x, y, z, w) as roll, pitch, yaw, computed as `urdf-rs` 0.10 computes it
/// (after urdfdom's `Rotation::getRPY`), so that both give the same numbers.
fn quaternion_to_rpy([x, y, z, w]: [f64; 4]) -> [f64; 3] {
    let norm = (x * x + y * y + z * z + w * w).sqrt();
    let [x, y, z, w] = if norm > 0.0 {
        [x / norm, y / norm, z / norm, w / norm]
    } else {
        [0.0, 0.0, 0.0, 1.0]
    };
    let sin_pitch = -2.0 * (x * z - w * y);
    if sin_pitch <= -0.99999 {
        [0.0, -std::f64::consts::FRAC_PI_2, 2.0 * x.atan2(-y)]
    } else if sin_pitch >= 0.99999 {
        [0.0, std::f64::consts::FRAC_PI_2, 2.0 * (-x).atan2(y)]
    } else {
        let (sqx, sqy, sqz, sqw) = (x * x, y * y, z * z, w * w);
        [
            (2.0 * (y * z + w * x)).atan2(sqw - sqx - sqy + sqz),
            sin_pitch.asin(),
            (2.0 * (x * y + w * z)).atan2(sqw + sqx - sqy - sqz),
        ]
    }
}

/// Whether `rest` begins with an XML declaration `<?xml …?>` (the target `xml` in any case,
/// which XML reserves; `<?xml-stylesheet …?>` is an ordinary processing instruction).
fn is_xml_declaration(rest: &str) -> bool {
    let bytes = rest.as_bytes();
    bytes.len() > 5
        && bytes[..2] == *b"<?"
        && bytes[2..5].eq_ignore_ascii_case(b"xml")
        && (bytes[5].is_ascii_whitespace() || bytes[5] == b'?')
}
