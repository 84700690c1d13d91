//! URDF → [`Model`]: read the text into `urdf-rs`'s types, validate every number and name,
//! merge fixed joints.
//!
//! Three passes, one file each: `parse` reads the XML (with `roxmltree`) into an
//! [`urdf_rs::Robot`], the ecosystem's type for a parsed URDF, skipping every element the
//! engine never uses; `validate` checks each link and joint (finite, in range, physical); and
//! `build` checks the names and the tree, then walks it into a [`Model`]. Every independent
//! error is collected, up to [`MAX_ERRORS`], so a faulty file is fixed in one round.
//! docs/urdf-support.md says what is read, what is refused and why, and where the reader
//! differs from `urdf-rs`, which stays the oracle of the tests.
//!
//! Fixed joints do not make bodies: the child link is welded to the parent's body, its inertia
//! transformed into the body frame and summed, and it survives as a named [`Frame`]. The tree
//! is walked depth-first without recursion, so a 10,000-link chain loads as easily as a 7-link
//! arm; siblings come in file order, or in Pinocchio's order ([`JointOrder`]).
//!
//! [`Frame`]: crate::Frame

mod build;
mod parse;
mod validate;

use std::path::Path;

use crate::error::{UrdfError, UrdfErrorKind};
use crate::model::Model;

pub use build::ROOT_JOINT;
pub use validate::inertia_tolerance;

/// Links accepted in one URDF.
pub const MAX_LINKS: usize = 100_000;
/// Errors listed for one file; those past it are counted ([`UrdfError::omitted`]).
pub const MAX_ERRORS: usize = 20;
/// Largest magnitude accepted for an `<origin xyz>` coordinate, m. The spatial algebra carries
/// terms of size m·d² for an offset d, so at d = 1e9 m the rounding of those terms swamps the
/// inertia of a metre-sized arm and M comes out wrong without any error; at 1e4 m (no machine
/// comes near it) the loss is about 1e-8 of such an arm's inertia.
pub const MAX_LENGTH: f64 = 1e4;
/// Largest magnitude accepted for a mass (kg) or an inertia component (kg·m²). Beyond it, M,
/// RNEA and ABA of a long chain can overflow to ∞ or NaN.
pub const MAX_MAGNITUDE: f64 = 1e9;
/// How far the length of an `<axis xyz>` may be off 1 and be normalised without a warning:
/// exporters write axes to 6 or 7 digits.
pub const AXIS_TOLERANCE: f64 = 1e-6;
/// The smallest link extent, m, that [`inertia_tolerance`] scales with: a link whose joints
/// and centre of mass all sit at its origin still gets an absolute floor.
pub const MIN_LINK_SIZE: f64 = 1e-3;

/// The order of sibling joints (joints with the same parent link) in every joint-space vector.
/// Either way the order is depth-first, a joint before the joints below it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum JointOrder {
    /// Siblings in the order of the file.
    #[default]
    File,
    /// Siblings by joint name (byte-wise), as Pinocchio orders them (urdfdom keeps a link's
    /// child joints sorted by name): q, v and τ are then interchangeable with Pinocchio's.
    Pinocchio,
}

/// How [`Model::from_urdf_file_with`] and [`Model::from_urdf_str_with`] build a model.
/// Options may be added; start from `LoadOptions::default()` and set what you need:
///
/// ```
/// use rbd_core::urdf::{JointOrder, LoadOptions};
/// let options = LoadOptions::default().with_joint_order(JointOrder::Pinocchio);
/// assert_eq!(options.joint_order, JointOrder::Pinocchio);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct LoadOptions {
    /// The order of sibling joints; [`JointOrder::File`] by default.
    pub joint_order: JointOrder,
    /// Add a 6-DOF free-flyer joint named `root_joint` between the world and the root link
    /// (Pinocchio's `buildModelFromUrdf(path, JointModelFreeFlyer())`): q gains 7 leading
    /// coordinates (position, m, then a unit quaternion x, y, z, w) and v 6 (linear and
    /// angular velocity of the base in the base frame). `false` by default: the root link is
    /// fixed to the world (unless the URDF's root joint is `floating`).
    pub floating_base: bool,
}

impl LoadOptions {
    /// These options with the sibling joint order `order`.
    pub fn with_joint_order(mut self, order: JointOrder) -> Self {
        self.joint_order = order;
        self
    }

    /// These options with a floating base (`true`) or the root link fixed (`false`).
    pub fn with_floating_base(mut self, floating_base: bool) -> Self {
        self.floating_base = floating_base;
        self
    }
}

impl Model {
    /// Loads a URDF file. Errors name the file and the element at fault.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Model, UrdfError> {
        Model::from_urdf_file_with(path, LoadOptions::default())
    }

    /// Loads a URDF document held in memory; errors name the file as `<string>`.
    pub fn from_urdf_str(text: &str) -> Result<Model, UrdfError> {
        Model::from_urdf_str_with(text, LoadOptions::default())
    }

    /// Loads a URDF file with `options` (e.g. Pinocchio's joint order).
    pub fn from_urdf_file_with(
        path: impl AsRef<Path>,
        options: LoadOptions,
    ) -> Result<Model, UrdfError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let one = |kind| UrdfError {
            file: file.clone(),
            kind: Box::new(kind),
            more: Vec::new(),
            omitted: 0,
        };
        let bytes = std::fs::read(path).map_err(|e| one(UrdfErrorKind::Io(e)))?;
        let text = String::from_utf8(bytes).map_err(|e| {
            let bytes = e.as_bytes();
            let bad = e.utf8_error().valid_up_to();
            // the text up to `bad` is valid UTF-8
            let valid = std::str::from_utf8(&bytes[..bad]).unwrap_or_default();
            let at = parse::position_of(valid, valid.len());
            one(UrdfErrorKind::Parse {
                line: at.row,
                column: at.col,
                expected: "UTF-8 text".to_owned(),
                found: format!("byte 0x{:02X}", bytes[bad]),
            })
        })?;
        build::build(&text, options).map_err(|errors| errors.into_error(file))
    }

    /// Loads a URDF document held in memory with `options`; errors name the file as
    /// `<string>`.
    pub fn from_urdf_str_with(text: &str, options: LoadOptions) -> Result<Model, UrdfError> {
        build::build(text, options).map_err(|errors| errors.into_error("<string>".to_owned()))
    }
}

/// Reads a URDF document into `urdf-rs`'s [`Robot`](urdf_rs::Robot), the form a [`Model`] is
/// built from: what `urdf_rs::read_from_string` gives for every field the engine uses, and
/// nothing of `<visual>`, `<collision>` and `<material>` (left empty, and not read). The first
/// error found, if any; docs/urdf-support.md says where this and `urdf-rs` differ.
pub fn read_robot(text: &str) -> Result<urdf_rs::Robot, UrdfErrorKind> {
    let mut errors = Errors::default();
    match parse::parse_urdf(text, &mut errors) {
        Some(parsed) if errors.list.is_empty() => Ok(parsed.robot),
        _ => Err(errors
            .list
            .into_iter()
            .next()
            .unwrap_or(UrdfErrorKind::NoLinks)),
    }
}

/// The errors found in one file: the first [`MAX_ERRORS`], and a count of the rest.
#[derive(Default)]
struct Errors {
    list: Vec<UrdfErrorKind>,
    omitted: usize,
}

impl Errors {
    fn push(&mut self, error: UrdfErrorKind) {
        if self.list.len() < MAX_ERRORS {
            self.list.push(error);
        } else {
            self.omitted += 1;
        }
    }

    /// The value of `result`, or `None` with its error kept.
    fn ok<T>(&mut self, result: Result<T, UrdfErrorKind>) -> Option<T> {
        result.map_err(|e| self.push(e)).ok()
    }

    /// Errors found so far, listed or not.
    fn count(&self) -> usize {
        self.list.len() + self.omitted
    }

    fn is_empty(&self) -> bool {
        self.count() == 0
    }

    fn into_error(self, file: String) -> UrdfError {
        let mut list = self.list.into_iter();
        UrdfError {
            file,
            // a failed build always holds an error
            kind: Box::new(list.next().unwrap_or(UrdfErrorKind::NoLinks)),
            more: list.collect(),
            omitted: self.omitted,
        }
    }
}
