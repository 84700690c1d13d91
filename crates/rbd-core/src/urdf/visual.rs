//! A URDF's `<visual>` elements: the shapes a viewer draws, kept apart from the dynamics.
//!
//! A [`Model`] never holds them (loading a model reads no `<visual>`, so the dynamics and their
//! Pinocchio tests cannot change); [`visuals_from_str`] and [`visuals_from_file`] read them
//! from the same URDF, given the model built from it, and place each one in the frame of the
//! body its link belongs to, links merged by fixed joints included (through the link's
//! [`Frame`](crate::Frame)). A viewer then needs only the bodies' world poses.
//!
//! What is read, per `<visual>`: `<origin>` (as a joint's: `xyz`, `rpy`, or `quat_xyzw` from
//! URDF 1.1 on), `<geometry>` with one of `<box size>`, `<cylinder radius length>` (along its
//! z axis, centred), `<sphere radius>`, `<mesh filename scale>` (the file name as written:
//! resolving it, `package://` included, is the viewer's job), and `<material>`: its
//! `<color rgba>`, or the colour of the robot-level `<material>` of that name. A texture is
//! ignored. A malformed element is an error naming the link and the element, as everywhere in
//! the reader: a viewer that silently dropped a shape would show a different robot.

use std::path::Path;

use roxmltree::{Document, ParsingOptions};

use super::errors::Errors;
use super::parse::{Element, is_urdf, parse_pose};
use super::validate;
use crate::error::{UrdfError, UrdfErrorKind};
use crate::model::Model;
use crate::spatial::Pose;

/// One shape of a link, placed in its body's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Visual {
    /// URDF name of the link the shape belongs to.
    pub link: String,
    /// The body the link is attached to (0 = the fixed base), as in [`crate::Frame::body`].
    pub body: usize,
    /// The shape's frame in the body frame (the link's frame composed with `<visual><origin>`).
    pub placement: Pose,
    /// The shape, sizes in metres, in the shape's frame.
    pub geometry: VisualGeometry,
    /// Colour red, green, blue, alpha in [0, 1], if the URDF gives one.
    pub rgba: Option<[f64; 4]>,
}

/// A `<geometry>`: sizes in metres, in the shape's frame.
#[derive(Clone, Debug, PartialEq)]
pub enum VisualGeometry {
    /// A box centred on the origin, edge lengths along x, y, z.
    Box {
        /// Edge lengths, m.
        size: [f64; 3],
    },
    /// A cylinder centred on the origin, its axis along z.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Length along z, m.
        length: f64,
    },
    /// A sphere centred on the origin.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// A mesh file, its vertices scaled per axis.
    Mesh {
        /// The `filename` attribute as written (relative, absolute, `file://` or
        /// `package://NAME/…`).
        filename: String,
        /// Scale per axis (1 1 1 when absent).
        scale: [f64; 3],
    },
}

/// Reads the visuals of the URDF file `path`, placed in the bodies of `model` (built from the
/// same file). Errors name the file, the link and the element.
pub fn visuals_from_file(path: impl AsRef<Path>, model: &Model) -> Result<Vec<Visual>, UrdfError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| {
        let mut errors = Errors::default();
        errors.push(UrdfErrorKind::Io(e));
        errors.into_error(file.clone())
    })?;
    read(&text, model).map_err(|errors| errors.into_error(file))
}

/// Reads the visuals of a URDF document held in memory, placed in the bodies of `model` (built
/// from the same document); errors name the file as `<string>`.
pub fn visuals_from_str(text: &str, model: &Model) -> Result<Vec<Visual>, UrdfError> {
    read(text, model).map_err(|errors| errors.into_error("<string>".to_owned()))
}

fn read(text: &str, model: &Model) -> Result<Vec<Visual>, Errors> {
    let mut errors = Errors::default();
    let options = ParsingOptions {
        allow_dtd: true,
        ..ParsingOptions::default()
    };
    // the model was built from this text, so it is well-formed XML with a <robot> root
    let document = Document::parse_with_options(text, options).map_err(|e| {
        errors.push(UrdfErrorKind::Parse {
            line: e.pos().row,
            column: e.pos().col,
            expected: "well-formed XML".to_owned(),
            found: e.to_string(),
        });
        std::mem::take(&mut errors)
    })?;
    let root = document.root_element();
    let materials = robot_materials(root, &mut errors);
    let mut visuals = Vec::new();
    for link in root.children().filter(|n| is_urdf(n, "link")) {
        let name = link.attribute("name").unwrap_or_default();
        let nodes: Vec<_> = link.children().filter(|n| is_urdf(n, "visual")).collect();
        for (k, node) in nodes.iter().enumerate() {
            // with several visuals, errors say which one
            let owner = match nodes.len() {
                1 => format!("link '{name}'"),
                n => format!("link '{name}' (visual {} of {n})", k + 1),
            };
            let visual = Element {
                path: "visual",
                ..Element::top(*node, &owner)
            };
            let Some(frame) = model.frame(name) else {
                errors.push(visual.missing(
                    "a frame of that name in the model (read the visuals with the model of the \
                     same URDF)",
                ));
                continue;
            };
            let Some((origin, geometry, rgba)) = errors.ok(parse_visual(&visual, &materials))
            else {
                continue;
            };
            visuals.push(Visual {
                link: name.to_owned(),
                body: frame.body,
                placement: frame.placement.compose(&origin),
                geometry,
                rgba,
            });
        }
    }
    if errors.is_empty() {
        Ok(visuals)
    } else {
        Err(errors)
    }
}

/// The robot-level `<material name>` colours, by name (a material without `<color>` is kept
/// as `None`: a texture only).
fn robot_materials(
    root: roxmltree::Node<'_, '_>,
    errors: &mut Errors,
) -> Vec<(String, Option<[f64; 4]>)> {
    let mut materials = Vec::new();
    for node in root.children().filter(|n| is_urdf(n, "material")) {
        let name = node.attribute("name").unwrap_or_default();
        let owner = format!("material '{name}'");
        let material = Element::top(node, &owner);
        if let Some(rgba) = errors.ok(color_of(&material, "color")) {
            materials.push((name.to_owned(), rgba));
        }
    }
    materials
}

type Parsed = (Pose, VisualGeometry, Option<[f64; 4]>);

fn parse_visual(
    visual: &Element<'_, '_, '_>,
    materials: &[(String, Option<[f64; 4]>)],
) -> Result<Parsed, UrdfErrorKind> {
    let origin = match visual.child("origin", "visual origin")? {
        Some(origin) => {
            let pose = parse_pose(&origin)?;
            validate::pose(&pose, &|| format!("{} <visual origin", visual.owner))?
        }
        None => Pose::IDENTITY,
    };
    let geometry = visual.required_child("geometry", "visual geometry")?;
    let geometry = parse_geometry(&geometry)?;
    let rgba = match visual.child("material", "visual material")? {
        None => None,
        Some(material) => match color_of(&material, "visual material color")? {
            Some(rgba) => Some(rgba),
            // a reference to a robot-level material (an unknown name: the viewer's colour)
            None => {
                let name = material.node.attribute("name").unwrap_or_default();
                materials
                    .iter()
                    .find(|(n, _)| n == name)
                    .and_then(|(_, rgba)| *rgba)
            }
        },
    };
    Ok((origin, geometry, rgba))
}

/// The one shape inside `<geometry>`.
fn parse_geometry(geometry: &Element<'_, '_, '_>) -> Result<VisualGeometry, UrdfErrorKind> {
    let shapes = ["box", "cylinder", "sphere", "mesh"];
    let mut found = None;
    for name in shapes {
        if let Some(shape) = geometry.child(name, shape_path(name))? {
            if found.is_some() {
                return Err(UrdfErrorKind::Repeated {
                    element: geometry.name(),
                    what: "a shape (one of <box>, <cylinder>, <sphere>, <mesh>)".to_owned(),
                });
            }
            found = Some((name, shape));
        }
    }
    let Some((name, shape)) = found else {
        return Err(geometry.missing("one of <box>, <cylinder>, <sphere>, <mesh>"));
    };
    let length = |attr: &str| -> Result<f64, UrdfErrorKind> {
        let x = shape
            .number(attr)?
            .ok_or_else(|| shape.missing(&format!("attribute '{attr}'")))?;
        positive(&shape, attr, x, "a positive finite length, m")
    };
    Ok(match name {
        "box" => {
            let size = shape
                .vec3("size")?
                .ok_or_else(|| shape.missing("attribute 'size'"))?;
            for x in size.0 {
                positive(&shape, "size", x, "three positive finite lengths, m")?;
            }
            VisualGeometry::Box { size: size.0 }
        }
        "cylinder" => VisualGeometry::Cylinder {
            radius: length("radius")?,
            length: length("length")?,
        },
        "sphere" => VisualGeometry::Sphere {
            radius: length("radius")?,
        },
        _ => {
            let filename = shape.required_text("filename")?;
            if filename.trim().is_empty() {
                return Err(shape.invalid("filename", "a file name", filename));
            }
            let scale = shape.vec3("scale")?.map_or([1.0; 3], |s| s.0);
            for x in scale {
                if !x.is_finite() {
                    return Err(shape.invalid("scale", "three finite numbers", &x.to_string()));
                }
            }
            VisualGeometry::Mesh {
                filename: filename.trim().to_owned(),
                scale,
            }
        }
    })
}

/// How errors name a shape element.
fn shape_path(name: &str) -> &'static str {
    match name {
        "box" => "visual geometry box",
        "cylinder" => "visual geometry cylinder",
        "sphere" => "visual geometry sphere",
        _ => "visual geometry mesh",
    }
}

/// `x` if it is positive and finite, else an error naming `attr` of `shape`.
fn positive(
    shape: &Element<'_, '_, '_>,
    attr: &str,
    x: f64,
    expected: &'static str,
) -> Result<f64, UrdfErrorKind> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        let found = shape.node.attribute(attr).unwrap_or_default();
        Err(shape.invalid(attr, expected, found))
    }
}

/// The `<color rgba>` inside a `<material>`, if it has one: four numbers in [0, 1]; `path`
/// names the `<color>` in errors.
fn color_of(
    material: &Element<'_, '_, '_>,
    path: &'static str,
) -> Result<Option<[f64; 4]>, UrdfErrorKind> {
    let Some(color) = material.child("color", path)? else {
        return Ok(None);
    };
    let text = color.required_text("rgba")?;
    let expected = "four numbers r g b a in [0, 1]";
    let numbers: Vec<f64> = text
        .split_whitespace()
        .map(str::parse)
        .collect::<Result<_, _>>()
        .map_err(|_| color.invalid("rgba", expected, text))?;
    match numbers[..] {
        [r, g, b, a] if numbers.iter().all(|x| (0.0..=1.0).contains(x)) => Ok(Some([r, g, b, a])),
        _ => Err(color.invalid("rgba", expected, text)),
    }
}
