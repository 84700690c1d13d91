//! The coordinates a run works in: what each entry of q, v and τ is, its name in the CSV and
//! the summary, and the limits that apply to it.
//!
//! A run's state is the model's (nq position and nv velocity coordinates, a planar joint
//! owning four of q and three of v), or, on a scenario with `"mimic": true`, the reduced one
//! of [`rbd_core::MimicReduction`] (one coordinate per independent joint). Everything that
//! indexes the state (the limit checks, saturation, the recorder's columns, the stop
//! messages) goes through this table instead of assuming one joint per entry.
//!
//! Names: a one-coordinate joint's coordinate is the joint's name, so every CSV of a robot
//! without joint blocks keeps its columns. A planar joint `base` has the position
//! coordinates `base_x`, `base_y`, `base_cos`, `base_sin` and the velocity coordinates
//! `base_x`, `base_y`, `base_theta` (v = (vx, vy, ω) in the joint's moving frame); a free
//! flyer `j` has `j_x`, `j_y`, `j_z`, `j_qx`, `j_qy`, `j_qz`, `j_qw` and `j_vx`, …, `j_wz`.
//!
//! Limits: only one-coordinate joints have position limits. The loader gives a planar joint
//! (and a free flyer) no limits at all, as Pinocchio's parser does: a URDF `<limit>` on a
//! planar joint is not read, so its three velocity coordinates have no velocity or effort
//! limit and saturation leaves them alone.

use rbd_core::{JointKind, JointLimits, MimicReduction, Model};

/// The coordinates of a run's state (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Coordinates {
    q_names: Vec<String>,
    v_names: Vec<String>,
    /// Per velocity coordinate: the limits of its joint (position bounds infinite when the
    /// joint has several coordinates).
    limits: Vec<JointLimits>,
    /// Per velocity coordinate: its position coordinate, when its joint has one coordinate.
    position: Vec<Option<usize>>,
}

impl Coordinates {
    /// The coordinates of `model`'s state, or of the reduced state of `mimic` (whose
    /// independent joints must all have one coordinate: [`crate::Prepared`] checks it).
    pub fn new(model: &Model, mimic: Option<&MimicReduction>) -> Self {
        let joints = model.joints();
        let mut c = Coordinates {
            q_names: Vec::new(),
            v_names: Vec::new(),
            limits: Vec::new(),
            position: Vec::new(),
        };
        if let Some(mimic) = mimic {
            for (r, &dof) in mimic.independent_coordinates().iter().enumerate() {
                let joint = &joints[model.dof_body(dof) - 1];
                c.q_names.push(joint.name.clone());
                c.v_names.push(joint.name.clone());
                c.limits.push(joint.limits);
                c.position.push(Some(r));
            }
            return c;
        }
        for (j, joint) in joints.iter().enumerate() {
            let name = &joint.name;
            let (q, v): (&[&str], &[&str]) = match joint.kind {
                JointKind::Planar => (&["x", "y", "cos", "sin"], &["x", "y", "theta"]),
                JointKind::FreeFlyer => (
                    &["x", "y", "z", "qx", "qy", "qz", "qw"],
                    &["vx", "vy", "vz", "wx", "wy", "wz"],
                ),
                _ => (&[""], &[""]),
            };
            let named = |s: &&str| {
                if s.is_empty() {
                    name.clone()
                } else {
                    format!("{name}_{s}")
                }
            };
            c.q_names.extend(q.iter().map(named));
            c.v_names.extend(v.iter().map(named));
            let unit = joint.kind.is_unit();
            let limits = if unit {
                joint.limits
            } else {
                JointLimits {
                    lower: f64::NEG_INFINITY,
                    upper: f64::INFINITY,
                    ..joint.limits
                }
            };
            c.limits.extend(std::iter::repeat_n(limits, v.len()));
            let iq = model.idx_q(j + 1);
            c.position.extend((0..v.len()).map(|_| unit.then_some(iq)));
        }
        c
    }

    /// Position coordinates (the length of q).
    pub fn nq(&self) -> usize {
        self.q_names.len()
    }

    /// Velocity coordinates (the length of v and τ).
    pub fn nv(&self) -> usize {
        self.v_names.len()
    }

    /// The name of each position coordinate (the CSV's `q_<name>` columns).
    pub fn q_names(&self) -> &[String] {
        &self.q_names
    }

    /// The name of each velocity coordinate (the CSV's `v_<name>` and `tau_<name>` columns,
    /// the joint of a stop message).
    pub fn v_names(&self) -> &[String] {
        &self.v_names
    }

    /// The limits of each velocity coordinate's joint: position bounds (rad or m) where the
    /// joint has one coordinate, infinite otherwise; velocity (rad/s or m/s) and effort (N·m
    /// or N) limits.
    pub fn limits(&self) -> &[JointLimits] {
        &self.limits
    }

    /// The position coordinate of velocity coordinate `dof`, when its joint has one
    /// coordinate (a position limit applies to it).
    pub fn position_of(&self, dof: usize) -> Option<usize> {
        self.position[dof]
    }

    /// The velocity coordinate of the first position coordinate outside its limits in `q`.
    pub fn outside_position(&self, q: &[f64]) -> Option<usize> {
        (0..self.nv()).find(|&d| self.position[d].is_some_and(|i| !self.limits[d].contains(q[i])))
    }
}
