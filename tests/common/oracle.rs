//! `urdf-rs` as the oracle of the URDF reader: for one text, `rbd_core::urdf::read_robot` (the
//! loader's own one-pass reader) against `urdf_rs::read_from_string`, field by field on every
//! field `Model` is built from. Where the two must differ, the difference is one of the named
//! cases below, each explained in docs/urdf-support.md ("Where the reader and urdf-rs differ").

use std::panic::{AssertUnwindSafe, catch_unwind};

use rbd_core::urdf_rs::{self, Robot};
use rbd_core::{Model, UrdfErrorKind};

/// How the reader and `urdf-rs` agree on one text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Both read it, to the same values.
    Same,
    /// Both refuse it: `urdf-rs` with an error, the loader in the reader or in building the model.
    BothRefuse,
    /// The reader refuses what `urdf-rs` reads, for this named reason.
    WeRefuse(&'static str),
    /// `urdf-rs` refuses what the loader reads and builds a model from, for this named reason.
    UrdfRsRefuses(&'static str),
}

/// Refusals of the reader that `urdf-rs` does not make, by the reader's error: each is on
/// purpose (docs/urdf-support.md says why).
pub fn we_refuse(kind: &UrdfErrorKind) -> Option<&'static str> {
    let reason = match kind {
        UrdfErrorKind::TooDeep { .. } => "nesting deeper than MAX_XML_DEPTH",
        UrdfErrorKind::Missing { missing, .. } if missing.starts_with("attribute") => {
            "a required attribute given as a child element"
        }
        UrdfErrorKind::InvalidValue { .. } => {
            "a word that is not a number (urdf-rs drops it from a list)"
        }
        UrdfErrorKind::NonFinite { element, .. } if element.contains("quat_xyzw") => {
            "a NaN or infinite quat_xyzw (urdf-rs reads NaN as the identity)"
        }
        UrdfErrorKind::Parse(m) if m.contains("after </robot>") => "content after </robot>",
        UrdfErrorKind::Parse(m) if m.contains("before <robot>") => "text before <robot>",
        UrdfErrorKind::Parse(m) if m.contains("after the start of the document") => {
            "an XML declaration after the start (urdf-rs refuses it only inside the kept elements)"
        }
        UrdfErrorKind::Parse(m) if m.contains("> closes <") => {
            "an end tag whose name differs from its start tag's by the prefix alone (RustyXML compares namespaces, XML the names)"
        }
        UrdfErrorKind::Parse(m) if m.contains("malformed end tag in <robot>") => {
            "a malformed </robot> (RustyXML closes the root at the name and stops reading)"
        }
        UrdfErrorKind::Parse(m) if m.contains("is not an XML name") => {
            "a tag or attribute name XML does not allow, in a part urdf-rs drops before its second parse"
        }
        UrdfErrorKind::Parse(m) if m.contains("the root element is") => {
            "a root element other than <robot>"
        }
        UrdfErrorKind::Parse(m) if m.contains("which XML does not allow") => {
            "a character XML does not allow, in a part urdf-rs drops before its second parse"
        }
        UrdfErrorKind::Parse(m) if m.contains("is an attribute in URDF") => {
            "an attribute field given as a child element"
        }
        _ => return None,
    };
    Some(reason)
}

/// Refusals of `urdf-rs` that the loader does not make, by `urdf-rs`'s message: each comes from
/// the way `urdf-rs` reads (re-serialising the tree for serde-xml-rs), not from the file.
pub fn urdf_rs_refuses(message: &str) -> Option<&'static str> {
    if message.contains("duplicate field `visual`") {
        return Some(
            "<visual>s on both sides of an <inertial> (serde-xml-rs reads a list only if contiguous)",
        );
    }
    None
}

/// `urdf_rs::read_from_string`, a panic counted as a refusal.
fn oracle(text: &str) -> Result<Robot, String> {
    match catch_unwind(AssertUnwindSafe(|| urdf_rs::read_from_string(text))) {
        Ok(Ok(robot)) => Ok(robot),
        Ok(Err(e)) => Err(e.to_string()),
        Err(_) => Err("urdf-rs panicked".to_owned()),
    }
}

/// The reader against `urdf-rs` on `text`: `Err` describes a disagreement no named case explains.
pub fn compare(text: &str) -> Result<Verdict, String> {
    let ours = rbd_core::urdf::read_robot(text);
    // urdf-rs recurses over the tree: a file the reader finds too deep would overflow its stack.
    if let Err(kind @ UrdfErrorKind::TooDeep { .. }) = &ours {
        return Ok(we_refuse(kind).map_or(Verdict::BothRefuse, Verdict::WeRefuse));
    }
    match (ours, oracle(text)) {
        (Ok(ours), Ok(theirs)) => {
            let differences = differences(&ours, &theirs);
            if differences.is_empty() {
                Ok(Verdict::Same)
            } else {
                Err(format!("read differently: {}", differences.join("; ")))
            }
        }
        (Err(_), Err(_)) => Ok(Verdict::BothRefuse),
        (Err(kind), Ok(_)) => we_refuse(&kind)
            .map(Verdict::WeRefuse)
            .ok_or_else(|| format!("the reader refuses ({kind}) what urdf-rs reads")),
        (Ok(_), Err(message)) => {
            if Model::from_urdf_str(text).is_err() {
                return Ok(Verdict::BothRefuse);
            }
            urdf_rs_refuses(&message)
                .map(Verdict::UrdfRsRefuses)
                .ok_or_else(|| format!("urdf-rs refuses ({message}) what the loader loads"))
        }
    }
}

/// Same number, NaN equal to NaN, −0 distinct from 0.
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

fn same_all(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| same(*x, *y))
}

fn same_option(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => same(a, b),
        (None, None) => true,
        _ => false,
    }
}

/// Every field `Model` is built from (and the other joint fields the reader fills) that
/// differs between `ours` and `theirs`.
pub fn differences(ours: &Robot, theirs: &Robot) -> Vec<String> {
    let mut out = Vec::new();
    let mut check = |ok: bool, what: String| {
        if !ok {
            out.push(what);
        }
    };
    check(
        ours.name == theirs.name,
        format!("robot name {:?} vs {:?}", ours.name, theirs.name),
    );
    check(
        ours.version == theirs.version,
        format!("version {:?} vs {:?}", ours.version, theirs.version),
    );
    check(
        ours.links.len() == theirs.links.len(),
        format!("{} links vs {}", ours.links.len(), theirs.links.len()),
    );
    check(
        ours.joints.len() == theirs.joints.len(),
        format!("{} joints vs {}", ours.joints.len(), theirs.joints.len()),
    );
    for (a, b) in ours.links.iter().zip(&theirs.links) {
        let (i, j) = (&a.inertial, &b.inertial);
        let what = |field: &str| format!("link {:?} {field}: {a:?} vs {b:?}", a.name);
        check(a.name == b.name, what("name"));
        check(
            same_all(&i.origin.xyz.0, &j.origin.xyz.0),
            what("inertial origin xyz"),
        );
        check(
            same_all(&i.origin.rpy.0, &j.origin.rpy.0),
            what("inertial origin rpy"),
        );
        check(same(i.mass.value, j.mass.value), what("mass"));
        let inertia = |x: &urdf_rs::Inertia| [x.ixx, x.ixy, x.ixz, x.iyy, x.iyz, x.izz];
        check(
            same_all(&inertia(&i.inertia), &inertia(&j.inertia)),
            what("inertia"),
        );
    }
    for (a, b) in ours.joints.iter().zip(&theirs.joints) {
        let what = |field: &str| format!("joint {:?} {field}: {a:?} vs {b:?}", a.name);
        check(a.name == b.name, what("name"));
        check(a.joint_type == b.joint_type, what("type"));
        check(
            same_all(&a.origin.xyz.0, &b.origin.xyz.0),
            what("origin xyz"),
        );
        check(
            same_all(&a.origin.rpy.0, &b.origin.rpy.0),
            what("origin rpy"),
        );
        check(a.parent.link == b.parent.link, what("parent"));
        check(a.child.link == b.child.link, what("child"));
        check(same_all(&a.axis.xyz.0, &b.axis.xyz.0), what("axis"));
        let limit = |l: &urdf_rs::JointLimit| {
            [
                l.lower,
                l.upper,
                l.effort,
                l.velocity,
                l.acceleration,
                l.deceleration,
                l.jerk,
            ]
        };
        check(same_all(&limit(&a.limit), &limit(&b.limit)), what("limit"));
        let mimic = |m: &Option<urdf_rs::Mimic>| {
            m.as_ref()
                .map(|m| (m.joint.clone(), m.multiplier, m.offset))
        };
        let mimic_same = match (mimic(&a.mimic), mimic(&b.mimic)) {
            (Some((j1, m1, o1)), Some((j2, m2, o2))) => {
                j1 == j2 && same_option(m1, m2) && same_option(o1, o2)
            }
            (None, None) => true,
            _ => false,
        };
        check(mimic_same, what("mimic"));
        let calibration =
            |c: &Option<urdf_rs::Calibration>| c.as_ref().map(|c| (c.rising, c.falling));
        let calibration_same = match (calibration(&a.calibration), calibration(&b.calibration)) {
            (Some((r1, f1)), Some((r2, f2))) => same_option(r1, r2) && same_option(f1, f2),
            (None, None) => true,
            _ => false,
        };
        check(calibration_same, what("calibration"));
        let dynamics =
            |d: &Option<urdf_rs::Dynamics>| d.as_ref().map(|d| vec![d.damping, d.friction]);
        check(
            match (dynamics(&a.dynamics), dynamics(&b.dynamics)) {
                (Some(x), Some(y)) => same_all(&x, &y),
                (None, None) => true,
                _ => false,
            },
            what("dynamics"),
        );
        let safety = |s: &Option<urdf_rs::SafetyController>| {
            s.as_ref().map(|s| {
                vec![
                    s.soft_lower_limit,
                    s.soft_upper_limit,
                    s.k_position,
                    s.k_velocity,
                ]
            })
        };
        check(
            match (safety(&a.safety_controller), safety(&b.safety_controller)) {
                (Some(x), Some(y)) => same_all(&x, &y),
                (None, None) => true,
                _ => false,
            },
            what("safety_controller"),
        );
    }
    out
}
