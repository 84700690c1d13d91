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
//! The `<visual>` shapes are not part of a [`Model`]: [`visuals_from_file`] reads them, apart
//! from the dynamics, into [`Visual`]s placed in the bodies of the model (the `visual` pass).
//!
//! [`Frame`]: crate::Frame

mod build;
mod errors;
mod options;
mod parse;
mod validate;
mod visual;

use std::path::Path;

use crate::error::{UrdfError, UrdfErrorKind};
use crate::model::Model;

pub use build::ROOT_JOINT;
use errors::Errors;
pub use options::{
    AXIS_TOLERANCE, JointOrder, LoadOptions, MAX_ERRORS, MAX_LENGTH, MAX_LINKS, MAX_MAGNITUDE,
    MIN_LINK_SIZE,
};
pub use validate::inertia_tolerance;
pub use visual::{Visual, VisualGeometry, visuals_from_file, visuals_from_str};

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
