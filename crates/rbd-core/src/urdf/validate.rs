//! Every number, name and joint of the parsed [`urdf_rs::Robot`] checked before it becomes part
//! of a [`Model`](crate::Model): finite, within range, physical.

use std::collections::HashMap;

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::{MAX_LENGTH, MAX_MAGNITUDE};
use crate::error::{UrdfErrorKind, Warning};
use crate::model::{Joint, JointKind, JointLimits, Mimic};
use crate::spatial::{Inertia, Pose};

/// A joint that carries a DOF, or `None` for a fixed joint.
pub(super) fn movable_joint(
    joint: &urdf_rs::Joint,
    joint_names: &HashMap<&str, ()>,
    warnings: &mut Vec<Warning>,
) -> Result<Option<Joint>, UrdfErrorKind> {
    use urdf_rs::JointType as T;
    let kind = match joint.joint_type {
        T::Fixed => return Ok(None),
        T::Revolute => JointKind::Revolute,
        T::Continuous => JointKind::Continuous,
        T::Prismatic => JointKind::Prismatic,
        T::Floating | T::Planar | T::Spherical => {
            return Err(UrdfErrorKind::UnsupportedJoint {
                joint: joint.name.clone(),
                kind: format!("{:?}", joint.joint_type).to_lowercase(),
            });
        }
    };
    let axis = finite3(
        joint.axis.xyz.0,
        &format!("joint '{}' <axis xyz>", joint.name),
    )?;
    // Scale by the largest component first: the norm of (1e200, 1e200, 0) overflows.
    let largest = axis.amax();
    if largest < 1e-12 {
        return Err(UrdfErrorKind::ZeroAxis(joint.name.clone()));
    }
    let direction = (axis / largest).normalize();
    let norm = largest * (axis / largest).norm();
    if (norm - 1.0).abs() > 1e-9 {
        warnings.push(Warning::AxisNormalized {
            joint: joint.name.clone(),
            norm,
        });
    }
    let limits = limits(joint, kind)?;
    let mimic = match &joint.mimic {
        None => None,
        Some(m) => {
            if !joint_names.contains_key(m.joint.as_str()) {
                return Err(UrdfErrorKind::MimicUnknownJoint {
                    joint: joint.name.clone(),
                    target: m.joint.clone(),
                });
            }
            warnings.push(Warning::MimicIgnored {
                joint: joint.name.clone(),
                mimicked: m.joint.clone(),
            });
            let what = |attr: &str| format!("joint '{}' <mimic {attr}>", joint.name);
            Some(Mimic {
                joint: m.joint.clone(),
                multiplier: finite(m.multiplier.unwrap_or(1.0), &what("multiplier"))?,
                offset: finite(m.offset.unwrap_or(0.0), &what("offset"))?,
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

/// Limits of a movable joint. urdf-rs reads a missing `<limit>` as all zeros; a revolute or
/// prismatic joint must have one. A velocity or effort of 0 means "unspecified" (∞).
fn limits(joint: &urdf_rs::Joint, kind: JointKind) -> Result<JointLimits, UrdfErrorKind> {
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
    let missing = l.lower == 0.0 && l.upper == 0.0 && l.velocity == 0.0 && l.effort == 0.0;
    let unspecified_as_inf = |x: f64| if x == 0.0 { f64::INFINITY } else { x };
    let (lower, upper) = match kind {
        JointKind::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
        _ if missing => {
            return Err(UrdfErrorKind::MissingLimit(
                joint.name.clone(),
                kind.urdf_name(),
            ));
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

/// The link's `<inertial>` as a spatial inertia in the link frame, checked.
pub(super) fn link_inertia(
    link: &urdf_rs::Link,
    warnings: &mut Vec<Warning>,
) -> Result<Inertia, UrdfErrorKind> {
    let inertial = &link.inertial;
    let what = |attr: &str| format!("link '{}' <{attr}>", link.name);
    let origin = pose(
        &inertial.origin,
        &format!("link '{}' <inertial origin", link.name),
    )?;
    let mass = bounded(inertial.mass.value, &what("mass value"), MAX_MAGNITUDE)?;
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
        *value = bounded(*value, &what(&format!("inertia {name}")), MAX_MAGNITUDE)?;
    }
    let [ixx, ixy, ixz, iyy, iyz, izz] = components;
    let tensor = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    let mut moments = SymmetricEigen::new(tensor).eigenvalues;
    moments
        .as_mut_slice()
        .sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    let scale = moments[2].abs().max(f64::MIN_POSITIVE);
    if moments[0] < -1e-9 * scale {
        return Err(UrdfErrorKind::InertiaNotPsd {
            link: link.name.clone(),
            min_eigenvalue: moments[0],
        });
    }
    if moments[0] + moments[1] < moments[2] * (1.0 - 1e-9) {
        warnings.push(Warning::TriangleInequality {
            link: link.name.clone(),
            moments: [moments[0], moments[1], moments[2]],
        });
    }
    let r = origin.rotation;
    Ok(Inertia::from_com(
        mass,
        origin.translation,
        r * tensor * r.transpose(),
    ))
}

/// The `<origin>` as a pose; `element` is the start of its name in errors (`joint 'elbow' <origin`).
pub(super) fn pose(origin: &urdf_rs::Pose, element: &str) -> Result<Pose, UrdfErrorKind> {
    let xyz = finite3(origin.xyz.0, &format!("{element} xyz>"))?;
    for x in origin.xyz.0 {
        bounded(x, &format!("{element} xyz>"), MAX_LENGTH)?;
    }
    let rpy = finite3(origin.rpy.0, &format!("{element} rpy>"))?;
    Ok(Pose::from_xyz_rpy(xyz.into(), rpy.into()))
}

fn finite(value: f64, element: &str) -> Result<f64, UrdfErrorKind> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(UrdfErrorKind::NonFinite {
            element: element.to_owned(),
            value,
        })
    }
}

/// A finite value no larger in magnitude than `limit`.
fn bounded(value: f64, element: &str, limit: f64) -> Result<f64, UrdfErrorKind> {
    let value = finite(value, element)?;
    if value.abs() > limit {
        return Err(UrdfErrorKind::OutOfRange {
            element: element.to_owned(),
            value,
            limit,
        });
    }
    Ok(value)
}

fn finite3(v: [f64; 3], element: &str) -> Result<Vector3<f64>, UrdfErrorKind> {
    for x in v {
        finite(x, element)?;
    }
    Ok(Vector3::from(v))
}
