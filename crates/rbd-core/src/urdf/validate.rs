//! Every number, name and joint of the parsed [`urdf_rs::Robot`] checked before it becomes part
//! of a [`Model`](crate::Model): finite, within range, physical.

use std::collections::HashMap;

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::options::{AXIS_TOLERANCE, MAX_LENGTH, MAX_MAGNITUDE, MIN_LINK_SIZE};
use crate::error::{UrdfErrorKind, Warning};
use crate::model::{Joint, JointKind, JointLimits, Mimic};
use crate::spatial::{Inertia, Pose};

/// A joint that carries a DOF, or `None` for a fixed joint; `has_limit` says whether the
/// joint has a `<limit>` element.
pub(super) fn movable_joint(
    joint: &urdf_rs::Joint,
    has_limit: bool,
    joint_names: &HashMap<&str, usize>,
    warnings: &mut Vec<Warning>,
) -> Result<Option<Joint>, UrdfErrorKind> {
    use urdf_rs::JointType as T;
    let kind = match joint.joint_type {
        T::Fixed => return Ok(None),
        T::Revolute => JointKind::Revolute,
        T::Continuous => JointKind::Continuous,
        T::Prismatic => JointKind::Prismatic,
        // six DOF, no axis and no limits, anywhere in the tree (as Pinocchio)
        T::Floating => {
            return Ok(Some(Joint {
                name: joint.name.clone(),
                kind: JointKind::FreeFlyer,
                child_link: joint.child.link.clone(),
                axis: Vector3::z(),
                limits: JointLimits::NONE,
                mimic: None,
            }));
        }
        // three DOF in the joint frame's x-y plane, no scalar limits (as a free flyer); the
        // axis is ignored, as Pinocchio's parser ignores it
        T::Planar => {
            let axis = finite3(joint.axis.xyz.0, &|| {
                format!("joint '{}' <axis xyz>", joint.name)
            })?;
            let norm = axis.amax();
            let direction = if norm > 0.0 {
                axis / axis.norm()
            } else {
                Vector3::z()
            };
            if (direction - Vector3::z()).amax() > AXIS_TOLERANCE {
                warnings.push(Warning::PlanarAxisIgnored {
                    joints: vec![(joint.name.clone(), direction.into())],
                });
            }
            return Ok(Some(Joint {
                name: joint.name.clone(),
                kind: JointKind::Planar,
                child_link: joint.child.link.clone(),
                axis: Vector3::z(),
                limits: JointLimits::NONE,
                mimic: None,
            }));
        }
        T::Spherical => {
            return Err(UrdfErrorKind::UnsupportedJoint {
                joint: joint.name.clone(),
                kind: format!("{:?}", joint.joint_type).to_lowercase(),
            });
        }
    };
    let axis = finite3(joint.axis.xyz.0, &|| {
        format!("joint '{}' <axis xyz>", joint.name)
    })?;
    // Scale by the largest component first: the norm of (1e200, 1e200, 0) overflows.
    let largest = axis.amax();
    if largest < 1e-12 {
        return Err(UrdfErrorKind::ZeroAxis(joint.name.clone()));
    }
    let direction = (axis / largest).normalize();
    let norm = largest * (axis / largest).norm();
    // exporters round axes to 6 or 7 digits: normalise those without a word
    if (norm - 1.0).abs() > AXIS_TOLERANCE {
        warnings.push(Warning::AxisNormalized {
            joints: vec![(joint.name.clone(), norm)],
        });
    }
    let limits = limits(joint, kind, has_limit, warnings)?;
    let mimic = match &joint.mimic {
        None => None,
        Some(m) if !joint_names.contains_key(m.joint.as_str()) => {
            warnings.push(Warning::MimicUnknownJoint {
                joints: vec![(joint.name.clone(), m.joint.clone())],
            });
            None
        }
        Some(m) => {
            warnings.push(Warning::MimicIgnored {
                joints: vec![(joint.name.clone(), m.joint.clone())],
            });
            let what = |attr: &str| format!("joint '{}' <mimic {attr}>", joint.name);
            Some(Mimic {
                joint: m.joint.clone(),
                multiplier: finite(m.multiplier.unwrap_or(1.0), &|| what("multiplier"))?,
                offset: finite(m.offset.unwrap_or(0.0), &|| what("offset"))?,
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

/// Limits of a movable joint. A revolute or prismatic joint must have a `<limit>`; one that is
/// all zeros is the placeholder of tutorial files and means no limits (with a warning). A
/// velocity or effort of 0 means "unspecified" (∞).
fn limits(
    joint: &urdf_rs::Joint,
    kind: JointKind,
    has_limit: bool,
    warnings: &mut Vec<Warning>,
) -> Result<JointLimits, UrdfErrorKind> {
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
    let all_zero = l.lower == 0.0 && l.upper == 0.0 && l.velocity == 0.0 && l.effort == 0.0;
    let unspecified_as_inf = |x: f64| if x == 0.0 { f64::INFINITY } else { x };
    let (lower, upper) = match kind {
        JointKind::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
        _ if !has_limit => {
            return Err(UrdfErrorKind::MissingLimit(
                joint.name.clone(),
                kind.urdf_name(),
            ));
        }
        _ if all_zero => {
            warnings.push(Warning::ZeroLimits {
                joints: vec![joint.name.clone()],
            });
            return Ok(JointLimits::NONE);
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

/// A link's inertia, checked, and whether it is indefinite.
pub(super) struct LinkInertia {
    /// The `<inertial>` as a spatial inertia in the link frame.
    pub inertia: Inertia,
    /// `(smallest principal moment, tolerance)` when that moment is below −tolerance: an
    /// error on a moving body, a warning on one welded to the fixed base.
    pub indefinite: Option<(f64, f64)>,
}

/// The largest amount, kg·m², by which a principal moment may fall below zero (or a sum of two
/// below the third) and still count as rounding: 1e-9 of the larger of the largest principal
/// moment and `mass · size²`, with `size` (m) the link's extent (the farthest of its centre of
/// mass and of the joints attached to it from its origin, at least 1 mm). The absolute part
/// keeps an exporter's `ixz = 2.4e-35` on a point mass from being an error: beside the m·d²
/// terms the link brings to every joint above it, it is nothing.
pub fn inertia_tolerance(mass: f64, size: f64, largest_moment: f64) -> f64 {
    let size = size.max(MIN_LINK_SIZE);
    1e-9 * largest_moment.abs().max(mass * size * size)
}

/// The link's `<inertial>` checked; `size` as in [`inertia_tolerance`].
pub(super) fn link_inertia(
    link: &urdf_rs::Link,
    size: f64,
    warnings: &mut Vec<Warning>,
) -> Result<LinkInertia, UrdfErrorKind> {
    let inertial = &link.inertial;
    let what = |attr: &str| format!("link '{}' <{attr}>", link.name);
    let origin = pose(&inertial.origin, &|| {
        format!("link '{}' <inertial origin", link.name)
    })?;
    let mass = bounded(inertial.mass.value, &|| what("mass value"), MAX_MAGNITUDE)?;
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
        *value = bounded(*value, &|| what(&format!("inertia {name}")), MAX_MAGNITUDE)?;
    }
    let [ixx, ixy, ixz, iyy, iyz, izz] = components;
    let tensor = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    let mut moments = SymmetricEigen::new(tensor).eigenvalues;
    moments
        .as_mut_slice()
        .sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    let tolerance = inertia_tolerance(mass, size, moments[2]);
    let indefinite = (moments[0] < -tolerance).then_some((moments[0], tolerance));
    if indefinite.is_none() && moments[0] + moments[1] < moments[2] - tolerance {
        warnings.push(Warning::TriangleInequality {
            links: vec![(link.name.clone(), [moments[0], moments[1], moments[2]])],
        });
    }
    let r = origin.rotation;
    Ok(LinkInertia {
        inertia: Inertia::from_com(mass, origin.translation, r * tensor * r.transpose()),
        indefinite,
    })
}

/// The `<origin>` as a pose; `element` gives the start of its name in errors
/// (`joint 'elbow' <origin`), called only on an error.
pub(super) fn pose(
    origin: &urdf_rs::Pose,
    element: &dyn Fn() -> String,
) -> Result<Pose, UrdfErrorKind> {
    let xyz = finite3(origin.xyz.0, &|| format!("{} xyz>", element()))?;
    for x in origin.xyz.0 {
        bounded(x, &|| format!("{} xyz>", element()), MAX_LENGTH)?;
    }
    let rpy = finite3(origin.rpy.0, &|| format!("{} rpy>", element()))?;
    Ok(Pose::from_xyz_rpy(xyz.into(), rpy.into()))
}

/// `value` if finite; `element` names it in the error.
fn finite(value: f64, element: &dyn Fn() -> String) -> Result<f64, UrdfErrorKind> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(UrdfErrorKind::NonFinite {
            element: element(),
            value,
        })
    }
}

/// A finite value no larger in magnitude than `limit`.
fn bounded(value: f64, element: &dyn Fn() -> String, limit: f64) -> Result<f64, UrdfErrorKind> {
    let value = finite(value, element)?;
    if value.abs() > limit {
        return Err(UrdfErrorKind::OutOfRange {
            element: element(),
            value,
            limit,
        });
    }
    Ok(value)
}

fn finite3(v: [f64; 3], element: &dyn Fn() -> String) -> Result<Vector3<f64>, UrdfErrorKind> {
    for x in v {
        finite(x, element)?;
    }
    Ok(Vector3::from(v))
}
