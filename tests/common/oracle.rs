//! `urdf-rs` as the oracle of the URDF reader: for one text, `rbd_core::urdf::read_robot` (the
//! loader's reader) against `urdf_rs::read_from_string`, field by field on every field `Model`
//! is built from. Only well-formed XML is compared: on malformed XML urdf-rs's own XML reader
//! (RustyXML) is the odd one out, and the loader refuses it with line and column. And urdf-rs
//! reads the text without the elements the loader skips unread (`<visual>`, `<collision>`,
//! `<material>`, `<gazebo>`, `<transmission>`, unknown and namespaced elements), which it
//! would check and the loader, like urdfdom, does not. Where the two must differ, the
//! difference is one of the named cases below, each explained in docs/urdf-support.md
//! ("Where the reader and urdf-rs differ").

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
        UrdfErrorKind::Parse { .. } => {
            "not a URDF document: malformed XML, or a root element other than <robot>"
        }
        UrdfErrorKind::UnsupportedVersion { .. } => "a <robot version> other than 1.0",
        UrdfErrorKind::InvalidValue { .. } => {
            "a word that is not a number (urdf-rs drops it from a list)"
        }
        _ => return None,
    };
    Some(reason)
}

/// Whether `node` is the URDF element `name`, as the reader decides it: no namespace prefix.
fn is_urdf(node: &roxmltree::Node<'_, '_>, name: &str) -> bool {
    node.is_element() && node.tag_name().name() == name && {
        let namespace = node.tag_name().namespace();
        namespace.is_none() || namespace == node.default_namespace()
    }
}

/// The child elements of `node`.
fn elements<'a, 'i>(
    node: roxmltree::Node<'a, 'i>,
) -> impl Iterator<Item = roxmltree::Node<'a, 'i>> {
    node.children().filter(|n| n.is_element())
}

/// `text` without the elements the reader skips unread; `None` if it is not well-formed XML.
pub fn without_unread_elements(text: &str) -> Option<String> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    let document = roxmltree::Document::parse_with_options(text, options).ok()?;
    let mut unread = Vec::new();
    // what the reader reads below <robot>: (element, its children, read as leaves)
    let read: [(&str, &[&str]); 2] = [
        ("link", &["inertial"]),
        (
            "joint",
            &[
                "origin",
                "parent",
                "child",
                "axis",
                "limit",
                "calibration",
                "dynamics",
                "mimic",
                "safety_controller",
            ],
        ),
    ];
    for item in elements(document.root_element()) {
        let Some((_, children)) = read.iter().find(|(name, _)| is_urdf(&item, name)) else {
            unread.push(item.range());
            continue;
        };
        for child in elements(item) {
            if !children.iter().any(|name| is_urdf(&child, name)) {
                unread.push(child.range());
                continue;
            }
            let leaves: &[&str] = if is_urdf(&child, "inertial") {
                &["origin", "mass", "inertia"]
            } else {
                &[]
            };
            for grandchild in elements(child) {
                if leaves.iter().any(|name| is_urdf(&grandchild, name)) {
                    unread.extend(elements(grandchild).map(|n| n.range()));
                } else {
                    unread.push(grandchild.range());
                }
            }
        }
    }
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    for range in unread {
        out.push_str(&text[at..range.start]);
        at = range.end;
    }
    out.push_str(&text[at..]);
    Some(out)
}

/// Refusals of `urdf-rs` that the loader does not make, by `urdf-rs`'s message: each comes from
/// the way `urdf-rs` reads (re-serialising the tree for serde-xml-rs), not from the file.
pub fn urdf_rs_refuses(message: &str) -> Option<&'static str> {
    if message.contains("expected a sequence") {
        return Some(
            "an attribute URDF does not define, named like a list of child elements \
             (<robot link='…'>: serde-xml-rs takes it for the list)",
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
    let Some(read_part) = without_unread_elements(text) else {
        // not XML: urdf-rs's own XML reader is the odd one out
        return match ours {
            Err(kind @ UrdfErrorKind::Parse { .. }) => {
                Ok(Verdict::WeRefuse(we_refuse(&kind).unwrap_or_default()))
            }
            Err(kind) => Err(format!("malformed XML refused as {kind:?}")),
            Ok(_) => Err("malformed XML read".to_owned()),
        };
    };
    match (ours, oracle(&read_part)) {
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

/// Same text once tab, newline and carriage return are read as spaces: XML normalises them so
/// in an attribute value, and RustyXML keeps them.
fn same_text(a: &str, b: &str) -> bool {
    let normal = |s: &str| s.replace(['\t', '\n', '\r'], " ");
    a == b || normal(a) == normal(b)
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
        same_text(&ours.name, &theirs.name),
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
        check(same_text(&a.name, &b.name), what("name"));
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
        check(same_text(&a.name, &b.name), what("name"));
        check(a.joint_type == b.joint_type, what("type"));
        check(
            same_all(&a.origin.xyz.0, &b.origin.xyz.0),
            what("origin xyz"),
        );
        check(
            same_all(&a.origin.rpy.0, &b.origin.rpy.0),
            what("origin rpy"),
        );
        check(same_text(&a.parent.link, &b.parent.link), what("parent"));
        check(same_text(&a.child.link, &b.child.link), what("child"));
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
                same_text(&j1, &j2) && same_option(m1, m2) && same_option(o1, o2)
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
