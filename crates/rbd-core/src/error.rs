//! Errors and warnings of model loading and state checking.

use std::fmt;

/// A URDF that could not be turned into a [`crate::Model`]: the file (or `<string>`) and every
/// independent error found in it, up to [`MAX_ERRORS`](crate::urdf::MAX_ERRORS). Its `Display`
/// gives one line per error (`file: what`), joined by `'\n'`, with a last line counting the
/// errors past the cap; control characters (a newline in a link name, say) are written escaped,
/// so no error spills over two lines.
#[derive(Debug, thiserror::Error)]
#[error("{}", lines(file, kind, more, *omitted))]
pub struct UrdfError {
    /// Path of the URDF file, or `<string>` for [`crate::Model::from_urdf_str`].
    pub file: String,
    /// The first error found, naming the link, joint or attribute at fault (boxed: the
    /// `Result` of a load stays small).
    pub kind: Box<UrdfErrorKind>,
    /// The other independent errors found, in the order found (empty for most files).
    pub more: Vec<UrdfErrorKind>,
    /// Errors found past the cap and not listed.
    pub omitted: usize,
}

impl UrdfError {
    /// Every listed error, the first one first.
    pub fn kinds(&self) -> impl Iterator<Item = &UrdfErrorKind> {
        std::iter::once(&*self.kind).chain(&self.more)
    }
}

/// What is wrong with a URDF. Every variant names the element at fault.
#[derive(Debug, thiserror::Error)]
pub enum UrdfErrorKind {
    /// The file could not be read.
    #[error("cannot read file: {0}")]
    Io(#[source] std::io::Error),
    /// The text is not a URDF document: not UTF-8, not well-formed XML (a syntax error, an
    /// unclosed or mismatched tag, an undeclared namespace prefix or entity, …), empty, or with
    /// a root element other than `<robot>`. Line and column are counted from 1, the column in
    /// characters.
    #[error("line {line}, column {column}: expected {expected}, found {found}")]
    Parse {
        /// Line of the fault.
        line: u32,
        /// Column of the fault, in characters.
        column: u32,
        /// What the reader expected there, e.g. `'>'` or `</joint>`.
        expected: String,
        /// What it found: the text there (shortened), or `the end of the text`.
        found: String,
    },
    /// A `<robot version>` other than URDF 1.0 (`"1.0"`, or no attribute): what a later
    /// version means cannot be known, so it is not guessed (urdfdom refuses it too).
    #[error("<robot version='{found}'>: only URDF versions 1.0 and 1.1 are supported")]
    UnsupportedVersion {
        /// The attribute's text (shortened if long).
        found: String,
    },
    /// An attribute whose text is not what the URDF specification asks for (a number, three
    /// numbers).
    #[error("{element}: expected {expected}, found '{found}'")]
    InvalidValue {
        /// The element and attribute, e.g. `joint 'elbow' <origin xyz>`.
        element: String,
        /// What the attribute must hold, e.g. `three numbers`.
        expected: &'static str,
        /// The text found (shortened if long).
        found: String,
    },
    /// An element or attribute that URDF allows once appears twice (two `<origin>` in one
    /// joint, two `<inertial>` in one link): which one is meant cannot be known.
    #[error("{element}: more than one {what}")]
    Repeated {
        /// The element holding them, e.g. `joint 'elbow'`.
        element: String,
        /// What is repeated, e.g. `<origin>` or `attribute 'name'`.
        what: String,
    },
    /// A required attribute or child element is absent.
    #[error("{element}: missing {missing}")]
    Missing {
        /// The element lacking it, e.g. `joint 'elbow'`.
        element: String,
        /// What is missing, e.g. `<parent>` or `attribute 'velocity'`.
        missing: String,
    },
    /// A finite number so large that the dynamics would overflow.
    #[error("{element}: value {value:e} is larger in magnitude than the limit of {limit:e}")]
    OutOfRange {
        /// The element and attribute, e.g. `link 'arm' <mass value>`.
        element: String,
        /// The offending value.
        value: f64,
        /// Largest magnitude accepted.
        limit: f64,
    },
    /// More links than the loader accepts.
    #[error("{found} links, more than the limit of {limit}")]
    TooManyLinks {
        /// Links in the file.
        found: usize,
        /// Maximum accepted.
        limit: usize,
    },
    /// The robot has no `<link>`.
    #[error("the robot has no <link>")]
    NoLinks,
    /// Two links share a name.
    #[error("duplicate link name '{0}'")]
    DuplicateLink(String),
    /// Two joints share a name.
    #[error("duplicate joint name '{0}'")]
    DuplicateJoint(String),
    /// A joint names a parent or child link that does not exist.
    #[error("joint '{joint}': {role} link '{link}' does not exist")]
    UnknownLink {
        /// Joint name.
        joint: String,
        /// `parent` or `child`.
        role: &'static str,
        /// The missing link name.
        link: String,
    },
    /// A link is the child of two joints.
    #[error("link '{link}' has two parent joints, '{first}' and '{second}'")]
    TwoParents {
        /// Link name.
        link: String,
        /// First joint naming it as child.
        first: String,
        /// Second joint naming it as child.
        second: String,
    },
    /// More than one link has no parent joint.
    #[error("more than one root link: {}", .0.join(", "))]
    MultipleRoots(Vec<String>),
    /// The joints form a cycle (no root, or links not reachable from the root).
    #[error("kinematic cycle through link '{0}'")]
    Cycle(String),
    /// A joint type the engine does not support (spherical), or a type word that URDF does
    /// not define.
    #[error(
        "joint '{joint}': type '{kind}' is not supported (fixed, revolute, continuous, prismatic, planar and floating are)"
    )]
    UnsupportedJoint {
        /// Joint name.
        joint: String,
        /// URDF type word.
        kind: String,
    },
    /// A joint axis of zero length.
    #[error("joint '{0}': <axis xyz> has zero length")]
    ZeroAxis(String),
    /// A number that is NaN or infinite where a finite value is required.
    #[error("{element}: value {value} is not finite")]
    NonFinite {
        /// The element and attribute, e.g. `joint 'elbow' <origin xyz>`.
        element: String,
        /// The offending value.
        value: f64,
    },
    /// A negative mass.
    #[error("link '{link}': negative mass {mass} kg")]
    NegativeMass {
        /// Link name.
        link: String,
        /// The mass found.
        mass: f64,
    },
    /// A rotational inertia with a principal moment below the tolerance of
    /// [`inertia_tolerance`](crate::urdf::inertia_tolerance), on a link that moves (an
    /// indefinite inertia welded to the fixed base is only a warning:
    /// [`Warning::WeldedInertiaNotPsd`]).
    #[error(
        "link '{link}': <inertia> is not positive semi-definite (smallest principal moment {min_eigenvalue:e} kg·m², tolerance {tolerance:e} kg·m²)"
    )]
    InertiaNotPsd {
        /// Link name.
        link: String,
        /// Smallest eigenvalue found, kg·m².
        min_eigenvalue: f64,
        /// The tolerance it is below (by magnitude), kg·m².
        tolerance: f64,
    },
    /// A revolute or prismatic joint without `<limit>` (required by the URDF specification).
    #[error("joint '{0}': a {1} joint needs a <limit> tag")]
    MissingLimit(String, &'static str),
    /// Limits that contradict themselves.
    #[error("joint '{joint}': {message}")]
    InvalidLimit {
        /// Joint name.
        joint: String,
        /// What is wrong.
        message: String,
    },
}

/// `file: kind`, one line per error, and a last line for those past the cap.
fn lines(file: &str, kind: &UrdfErrorKind, more: &[UrdfErrorKind], omitted: usize) -> String {
    let mut out = one_line(&format!("{file}: {kind}"));
    for kind in more {
        out.push('\n');
        out.push_str(&one_line(&format!("{file}: {kind}")));
    }
    if omitted > 0 {
        let s = if omitted == 1 { "" } else { "s" };
        out.push('\n');
        out.push_str(&one_line(&format!(
            "{file}: {omitted} more error{s} not listed"
        )));
    }
    out
}

/// `text` with control characters escaped, so that it stays on one line.
fn one_line(text: &str) -> String {
    if !text.chars().any(char::is_control) {
        return text.to_owned();
    }
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// Something odd in a URDF that still loads, with every link or joint it was found in: one
/// warning per kind of oddity, so a file with the same oddity in 30 links gives one line (its
/// `Display`), not 30. Read them with [`crate::Model::warnings`].
#[derive(Clone, Debug, PartialEq)]
pub enum Warning {
    /// Principal moments that break `a + b ≥ c` beyond rounding: physically impossible, common
    /// in vendor files (M stays positive definite).
    TriangleInequality {
        /// Each link and its principal moments, ascending, kg·m².
        links: Vec<(String, [f64; 3])>,
    },
    /// A joint whose subtree (the link it moves, everything welded to it and every link below)
    /// has no inertia along the joint's motion: M is singular, so forward dynamics and M⁻¹ are
    /// undefined (see [`crate::Model::joints_without_inertia`]).
    MasslessBody {
        /// Each such joint and the link it moves (its child link).
        joints: Vec<(String, String)>,
    },
    /// `<mimic>` tags: each joint is kept as an independent DOF.
    MimicIgnored {
        /// Each joint carrying a tag, and the joint it mimics.
        joints: Vec<(String, String)>,
    },
    /// `<mimic joint>` naming a joint that does not exist: the tag is dropped.
    MimicUnknownJoint {
        /// Each joint carrying such a tag, and the name it gives.
        joints: Vec<(String, String)>,
    },
    /// Joint axes whose length is off 1 by more than
    /// [`AXIS_TOLERANCE`](crate::urdf::AXIS_TOLERANCE), normalised (closer ones are normalised
    /// without a word).
    AxisNormalized {
        /// Each joint and the length of its `<axis xyz>`.
        joints: Vec<(String, f64)>,
    },
    /// A revolute or prismatic joint whose `<limit>` is all zeros (`lower`, `upper`, `effort`
    /// and `velocity`), the placeholder of many tutorial files: read as no limits at all (the
    /// position range ±∞, velocity and effort unbounded), not as a joint locked at 0.
    ZeroLimits {
        /// Those joints.
        joints: Vec<String>,
    },
    /// A link welded to the fixed base with an inertia that is not positive semi-definite: it
    /// cannot change any quantity of a fixed-base robot, so it loads.
    WeldedInertiaNotPsd {
        /// Each link and its smallest principal moment, kg·m².
        links: Vec<(String, f64)>,
    },
    /// `planar` joints whose `<axis>` is not z: the axis is ignored (as Pinocchio's URDF
    /// parser does), the joint moves in its joint frame's x-y plane.
    PlanarAxisIgnored {
        /// Each joint and its `<axis xyz>` (normalised).
        joints: Vec<(String, [f64; 3])>,
    },
}

/// Names shown in one warning line before "and N more".
const SHOWN: usize = 5;

/// `'a', 'b' (detail), … and N more` over the first [`SHOWN`] items.
fn list<T>(items: &[T], show: impl Fn(&T) -> String) -> String {
    let mut out: Vec<String> = items.iter().take(SHOWN).map(show).collect();
    if items.len() > SHOWN {
        out.push(format!("and {} more", items.len() - SHOWN));
    }
    out.join(", ")
}

/// `link` or `links`, by count.
fn noun(word: &str, count: usize) -> String {
    if count == 1 {
        word.to_owned()
    } else {
        format!("{word}s")
    }
}

impl Warning {
    /// Merges `other` into `self` when both are of one kind; gives `other` back otherwise.
    pub(crate) fn merge(&mut self, other: Warning) -> Option<Warning> {
        use Warning as W;
        match (self, other) {
            (W::TriangleInequality { links }, W::TriangleInequality { links: more }) => {
                links.extend(more);
            }
            (W::ZeroLimits { joints }, W::ZeroLimits { joints: more }) => joints.extend(more),
            (W::MasslessBody { joints }, W::MasslessBody { joints: more })
            | (W::MimicIgnored { joints }, W::MimicIgnored { joints: more })
            | (W::MimicUnknownJoint { joints }, W::MimicUnknownJoint { joints: more }) => {
                joints.extend(more);
            }
            (W::AxisNormalized { joints }, W::AxisNormalized { joints: more }) => {
                joints.extend(more);
            }
            (W::WeldedInertiaNotPsd { links }, W::WeldedInertiaNotPsd { links: more }) => {
                links.extend(more);
            }
            (W::PlanarAxisIgnored { joints }, W::PlanarAxisIgnored { joints: more }) => {
                joints.extend(more);
            }
            (_, other) => return Some(other),
        }
        None
    }

    /// `warnings` with those of one kind merged into the first of that kind.
    pub(crate) fn grouped(warnings: Vec<Warning>) -> Vec<Warning> {
        let mut groups: Vec<Warning> = Vec::new();
        for warning in warnings {
            let mut rest = Some(warning);
            for group in &mut groups {
                rest = rest.and_then(|w| group.merge(w));
            }
            groups.extend(rest);
        }
        groups
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::TriangleInequality { links } => write!(
                f,
                "{} {}: principal moments break the triangle inequality a + b ≥ c",
                noun("link", links.len()),
                list(links, |(l, [a, b, c])| format!(
                    "'{l}' ({a:e}, {b:e}, {c:e} kg·m²)"
                ))
            ),
            Warning::MasslessBody { joints } => write!(
                f,
                "{} {} and the links below {} no mass or inertia: the mass matrix is singular, so \
                 forward dynamics (ABA) and simulation are undefined; give {} an <inertial>",
                noun("link", joints.len()),
                list(joints, |(j, l)| format!("'{l}' (moved by joint '{j}')")),
                if joints.len() == 1 {
                    "it have"
                } else {
                    "them have"
                },
                if joints.len() == 1 { "it" } else { "them" }
            ),
            Warning::MimicIgnored { joints } => write!(
                f,
                "<mimic> read on {} {}; each stays an independent DOF",
                noun("joint", joints.len()),
                list(joints, |(j, m)| format!("'{j}' (mimics '{m}')"))
            ),
            Warning::MimicUnknownJoint { joints } => write!(
                f,
                "<mimic joint> names no joint on {} {}; the tag is ignored",
                noun("joint", joints.len()),
                list(joints, |(j, m)| format!("'{j}' (names '{m}')"))
            ),
            Warning::AxisNormalized { joints } => write!(
                f,
                "{} {}: axis not of unit length, normalised",
                noun("joint", joints.len()),
                list(joints, |(j, n)| format!("'{j}' (length {n:e})"))
            ),
            Warning::ZeroLimits { joints } => write!(
                f,
                "{} {}: <limit lower='0' upper='0' effort='0' velocity='0'> read as no limits \
                 (position range ±∞, velocity and effort unbounded), not as a joint locked at 0",
                noun("joint", joints.len()),
                list(joints, |j| format!("'{j}'"))
            ),
            Warning::WeldedInertiaNotPsd { links } => write!(
                f,
                "{} {}: <inertia> is not positive semi-definite (smallest principal moment given); \
                 welded to the fixed base, it changes no quantity of the model",
                noun("link", links.len()),
                list(links, |(l, m)| format!("'{l}' ({m:e} kg·m²)"))
            ),
            Warning::PlanarAxisIgnored { joints } => write!(
                f,
                "planar {} {}: <axis> is not z and is ignored (as Pinocchio's parser does); the \
                 joint moves in the x-y plane of its joint frame",
                noun("joint", joints.len()),
                list(joints, |(j, [x, y, z])| format!("'{j}' (axis {x} {y} {z})"))
            ),
        }
    }
}

/// Forward dynamics (q̈ from τ) is undefined at the state asked for.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// The bodies a joint moves have no inertia along its motion (no mass for a prismatic
    /// joint, no moment of inertia about the axis for a revolute one): M is singular, so M⁻¹
    /// and ABA are undefined. A link without `<inertial>` at the end of a chain is the usual
    /// cause.
    #[error(
        "joint '{joint}': the bodies it moves (link '{link}' and the links below it) have no inertia along the joint's motion (pivot {pivot:e}), so the mass matrix is singular and forward dynamics is undefined; give them an <inertial>"
    )]
    NoInertia {
        /// The joint whose subtree has no inertia.
        joint: String,
        /// Its child link.
        link: String,
        /// The pivot found: ABA's `D = Sᵀ Iᴬ S` or the Cholesky pivot of M (≤ 0 or round-off).
        pivot: f64,
    },
}

/// A joint-space vector handed to the engine that does not fit the model.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum StateError {
    /// Wrong number of entries of a velocity-like vector (v, a, τ, …).
    #[error("{what}: expected {expected} values (nv: one per degree of freedom), found {found}")]
    Length {
        /// Which vector (`v`, `a`, `tau`, …).
        what: String,
        /// `model.nv()`.
        expected: usize,
        /// Length given.
        found: usize,
    },
    /// A configuration of the wrong length on a model without a floating base.
    #[error("{what}: expected {expected} values (nq: one per position coordinate), found {found}")]
    PositionLength {
        /// Which vector (`q`, `q0`, …).
        what: String,
        /// `model.nq()`.
        expected: usize,
        /// Length given.
        found: usize,
    },
    /// A NaN or infinite entry.
    #[error("{what}: value for joint '{joint}' is not finite")]
    NonFinite {
        /// Which vector.
        what: String,
        /// Joint at fault.
        joint: String,
    },
    /// A negative entry where only values ≥ 0 have a meaning (an armature).
    #[error("{what}: value {value} for joint '{joint}' is negative")]
    Negative {
        /// Which vector.
        what: String,
        /// Joint at fault.
        joint: String,
        /// The value given.
        value: f64,
    },
    /// A configuration of the wrong length on a model with joints of several coordinates
    /// (nq ≠ nv: a floating base, free flyers, planar joints).
    #[error("{what}: expected {expected} values (nq: {layout}), found {found}")]
    ConfigurationLength {
        /// Which vector.
        what: String,
        /// `model.nq()`.
        expected: usize,
        /// Length given.
        found: usize,
        /// What the coordinates are: those of each joint with several, then one per other
        /// joint.
        layout: String,
    },
    /// A floating base whose quaternion `(x, y, z, w)` is (nearly) zero: no rotation.
    #[error("{what}: the quaternion of joint '{joint}' is zero (q = [x, y, z, qx, qy, qz, qw, …])")]
    ZeroQuaternion {
        /// Which vector.
        what: String,
        /// The floating joint.
        joint: String,
    },
    /// A joint whose unit coordinates (a planar joint's `(cos θ, sin θ)`, see
    /// [`crate::JointKind::unit_coordinates`]) are (nearly) zero: no rotation.
    #[error("{what}: the {coordinates} of joint '{joint}' is zero")]
    ZeroRotation {
        /// Which vector.
        what: String,
        /// The joint.
        joint: String,
        /// Which coordinates.
        coordinates: &'static str,
    },
    /// A joint name the model does not have.
    #[error("no joint named '{0}' in the model")]
    UnknownJoint(String),
}
