//! Errors and warnings of model loading and state checking.

use std::fmt;

/// A URDF that could not be turned into a [`crate::Model`]: the file (or `<string>`) and what
/// is wrong with which element. Its `Display` is one line: control characters (a newline in a
/// link name, say) are written escaped.
#[derive(Debug, thiserror::Error)]
#[error("{}", one_line(file, kind))]
pub struct UrdfError {
    /// Path of the URDF file, or `<string>` for [`crate::Model::from_urdf_str`].
    pub file: String,
    /// What is wrong, naming the link, joint or attribute at fault.
    pub kind: UrdfErrorKind,
}

/// What is wrong with a URDF. Every variant names the element at fault.
#[derive(Debug, thiserror::Error)]
pub enum UrdfErrorKind {
    /// The file could not be read.
    #[error("cannot read file: {0}")]
    Io(#[source] std::io::Error),
    /// The text is not a well-formed URDF document: not UTF-8, XML syntax, a root element other
    /// than `<robot>`, content after `</robot>`, an invalid entity or name, or a field in the
    /// wrong place.
    #[error("invalid URDF: {0}")]
    Parse(String),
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
    /// XML nested deeper than the loader accepts.
    #[error("XML nested deeper than {limit} elements")]
    TooDeep {
        /// Maximum accepted depth.
        limit: usize,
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
    /// A joint type the engine does not support (floating, planar, spherical), or a type word
    /// that URDF does not define.
    #[error(
        "joint '{joint}': type '{kind}' is not supported (fixed, revolute, continuous and prismatic are)"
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
    /// A rotational inertia with a negative principal moment.
    #[error(
        "link '{link}': <inertia> is not positive semi-definite (smallest principal moment {min_eigenvalue} kg·m²)"
    )]
    InertiaNotPsd {
        /// Link name.
        link: String,
        /// Smallest eigenvalue found.
        min_eigenvalue: f64,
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
    /// A `<mimic>` tag naming a joint that does not exist.
    #[error("joint '{joint}': <mimic joint='{target}'> names no joint")]
    MimicUnknownJoint {
        /// Joint carrying the tag.
        joint: String,
        /// The missing joint name.
        target: String,
    },
}

/// `file: kind` on one line, control characters escaped.
fn one_line(file: &str, kind: &UrdfErrorKind) -> String {
    let text = format!("{file}: {kind}");
    if !text.chars().any(char::is_control) {
        return text;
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

/// Something odd in a URDF that still loads. Read them with [`crate::Model::warnings`].
#[derive(Clone, Debug, PartialEq)]
pub enum Warning {
    /// Principal moments that break `a + b ≥ c`: physically impossible, common in vendor files.
    TriangleInequality {
        /// Link name.
        link: String,
        /// Principal moments found, kg·m².
        moments: [f64; 3],
    },
    /// A joint whose subtree (the link it moves, everything welded to it and every link below)
    /// has no inertia along the joint's motion: M is singular, so forward dynamics and M⁻¹ are
    /// undefined (see [`crate::Model::joints_without_inertia`]).
    MasslessBody {
        /// Name of the joint that moves the body.
        joint: String,
        /// The link it moves (its child link).
        link: String,
    },
    /// A `<mimic>` tag: the joint is kept as an independent DOF.
    MimicIgnored {
        /// Joint carrying the tag.
        joint: String,
        /// Joint it mimics.
        mimicked: String,
    },
    /// A joint axis that was not of unit length and was normalised.
    AxisNormalized {
        /// Joint name.
        joint: String,
        /// Length found.
        norm: f64,
    },
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::TriangleInequality { link, moments } => write!(
                f,
                "link '{link}': principal moments {moments:?} break the triangle inequality"
            ),
            Warning::MasslessBody { joint, link } => write!(
                f,
                "link '{link}' (moved by joint '{joint}') and the links below it have no mass or inertia: the mass matrix is singular, so forward dynamics (ABA) and simulation are undefined; give it an <inertial>"
            ),
            Warning::MimicIgnored { joint, mimicked } => write!(
                f,
                "joint '{joint}': <mimic joint='{mimicked}'> read; the joint stays an independent DOF"
            ),
            Warning::AxisNormalized { joint, norm } => {
                write!(f, "joint '{joint}': axis of length {norm} normalised")
            }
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
    /// Wrong number of entries.
    #[error("{what}: expected {expected} values (one per joint), found {found}")]
    Length {
        /// Which vector (`q`, `v`, `a`, `tau`, …).
        what: String,
        /// `model.nv()`.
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
}
