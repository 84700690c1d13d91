//! The kinematic tree of a robot, fixed or floating base: immutable after loading (but for
//! gravity and the rotor inertias).
//!
//! Bodies are numbered in topological order: body 0 is the world (on a fixed base the URDF
//! root link and every link welded to it; a floating base is body 1's free-flyer joint),
//! every other body carries one joint, and `parent(i) < i`. Joint
//! `j` (an index into [`Model::joints`]) moves body `j + 1`; its position coordinates are
//! `q[idx_q(j + 1)..][..nq]` and its velocity coordinates `v[idx_v(j + 1)..][..nv]` (see
//! [`crate::joint`]), so joint-space vectors follow the depth-first order of the URDF tree with
//! children in file order (or by joint name, as in Pinocchio:
//! [`JointOrder`](crate::urdf::JointOrder)).

use nalgebra::{Matrix3, Vector3};

use crate::error::{DynamicsError, Warning};
pub use crate::joint::JointKind;
use crate::spatial::{Inertia, Pose};

/// Joint limits from the URDF `<limit>` tag. Position in rad (revolute) or m (prismatic);
/// velocity in rad/s or m/s; effort in N·m or N. A continuous joint has ±∞ position limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower position limit.
    pub lower: f64,
    /// Upper position limit.
    pub upper: f64,
    /// Maximum speed (absolute value); ∞ when unspecified.
    pub velocity: f64,
    /// Maximum effort (absolute value); ∞ when unspecified.
    pub effort: f64,
}

impl JointLimits {
    /// No limits at all.
    pub const NONE: JointLimits = JointLimits {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        velocity: f64::INFINITY,
        effort: f64::INFINITY,
    };

    /// Whether position `q` lies within `[lower, upper]`.
    pub fn contains(&self, q: f64) -> bool {
        q >= self.lower && q <= self.upper
    }
}

/// A `<mimic>` tag read from the URDF. The engine keeps the joint an independent DOF (as
/// Pinocchio does); the tag is kept so that callers can enforce the coupling themselves.
#[derive(Clone, Debug, PartialEq)]
pub struct Mimic {
    /// Name of the joint this one copies.
    pub joint: String,
    /// `q = multiplier * q_mimicked + offset`.
    pub multiplier: f64,
    /// Offset, rad or m.
    pub offset: f64,
}

/// A joint that carries one degree of freedom.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// URDF joint name.
    pub name: String,
    /// Revolute, continuous or prismatic.
    pub kind: JointKind,
    /// URDF name of the link this joint moves (the child link).
    pub child_link: String,
    /// Unit joint axis in the child link frame, as the URDF gives it (normalised). The body
    /// frame the algorithms use has its z axis along it (see [`Model::joint_placement`]).
    pub axis: Vector3<f64>,
    /// Limits from `<limit>`.
    pub limits: JointLimits,
    /// The `<mimic>` tag, if any (informational: the joint stays independent).
    pub mimic: Option<Mimic>,
}

/// A named frame: every URDF link is one, attached to the body it was merged into.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// URDF link name.
    pub name: String,
    /// Body the frame is rigidly attached to (0 = fixed base).
    pub body: usize,
    /// Placement of the frame in the body frame.
    pub placement: Pose,
}

/// Immutable kinematic and inertial description of a fixed-base robot.
///
/// Per-body arrays are indexed by body (`0..nbodies()`); index 0 is the fixed base, whose
/// entries are placeholders. Per-joint data is indexed by joint (`0..joints().len()`), joint
/// `j` moving body `j + 1`.
#[derive(Clone, Debug)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) parents: Vec<usize>,
    pub(crate) joint_placements: Vec<Pose>,
    pub(crate) kinds: Vec<JointKind>,
    pub(crate) inertias: Vec<Inertia>,
    /// Per body, the rotation `body_R_joint` of its URDF joint frame (the frame external forces
    /// are expressed in, [`crate::external_force`]) in its body frame; `None` where the two
    /// coincide (a joint axis along the URDF z, a free flyer), which spares RNEA and ABA a
    /// rotation per body. Entry 0 unused.
    pub(crate) joint_frame_rotations: Vec<Option<nalgebra::Matrix3<f64>>>,
    pub(crate) joints: Vec<Joint>,
    pub(crate) frames: Vec<Frame>,
    pub(crate) gravity: Vector3<f64>,
    /// Rotor inertia of each velocity coordinate (length nv), kg·m² or kg: see
    /// [`Model::armature`].
    pub(crate) armature: Vec<f64>,
    /// Whether any entry of `armature` is non-zero, kept by every write of it: RNEA asks on
    /// every call, and scanning the nv entries there cost the fixed-base iiwa ≈ 40
    /// instructions per call (about 1 %).
    pub(crate) any_armature: bool,
    /// Per body, the index in q of its joint's first position coordinate (entry 0 unused).
    pub(crate) idx_qs: Vec<usize>,
    /// Per body, the index in v of its joint's first velocity coordinate (entry 0 unused).
    pub(crate) idx_vs: Vec<usize>,
    /// Per velocity coordinate, the body whose joint owns it.
    pub(crate) dof_bodies: Vec<usize>,
    /// Per body, the number of velocity coordinates of the joints from the base to it (its
    /// own included); entry 0: 0.
    pub(crate) support_nvs: Vec<usize>,
    pub(crate) nq: usize,
    pub(crate) nv: usize,
    /// Whether some joint has several coordinates (a joint block: planar, free flyer), kept by
    /// [`Model::index_coordinates`]: the hot loops take the one-coordinate path otherwise.
    pub(crate) multi_dof: bool,
    /// Whether the model is a free flyer (body 1, on the world) carrying only one-coordinate
    /// joints, kept by [`Model::index_coordinates`]: a legged robot or humanoid loaded on a
    /// floating base, which the hottest loops then run as the one-coordinate path below the
    /// free flyer.
    pub(crate) free_flyer_over_unit: bool,
    pub(crate) warnings: Vec<Warning>,
}

/// Standard gravity along −z, m/s².
pub const DEFAULT_GRAVITY: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

impl Model {
    /// Robot name from the URDF `<robot name>`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of degrees of freedom: the length of v, a and τ (the sum of the joints'
    /// [`JointKind::nv`]).
    #[inline]
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// Number of position coordinates: the length of q (the sum of the joints'
    /// [`JointKind::nq`]): [`nv`](Self::nv) for a fixed base, nv + 1 with a floating base
    /// (7 coordinates with a quaternion for its 6 velocities).
    #[inline]
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Whether the model has a floating base: its root joint (body 1) is a free flyer
    /// ([`JointKind::FreeFlyer`]) and the only joint on the world, so every body hangs from it.
    /// A free flyer elsewhere (a `floating` joint below a link, or beside other joints on the
    /// world) is a joint block like any other and does not make a floating base.
    pub fn has_floating_base(&self) -> bool {
        self.kinds.get(1) == Some(&JointKind::FreeFlyer)
            && self.parents.iter().skip(2).all(|&p| p != 0)
    }

    /// Whether some joint is a free flyer (a floating base or a `floating` joint anywhere).
    pub fn has_free_flyer(&self) -> bool {
        self.kinds
            .iter()
            .skip(1)
            .any(|&k| k == JointKind::FreeFlyer)
    }

    /// Whether some joint has several coordinates (a joint block: a planar joint, a free flyer
    /// at the root or anywhere in the tree). When it is false every joint is revolute,
    /// continuous or prismatic, `nq = nv` and the algorithms take their one-coordinate path
    /// (see [`idx_v_as`](Self::idx_v_as)).
    #[inline]
    pub fn has_multi_dof_joints(&self) -> bool {
        self.multi_dof
    }

    /// Whether body 1 is a free flyer on the world and every other joint has one coordinate
    /// (a floating-base robot with revolute and prismatic joints). Then body `i ≥ 2` has
    /// `idx_q(i) = i + 5` and `idx_v(i) = i + 4`, and `nv = nbodies() + 4`.
    #[inline]
    pub fn is_free_flyer_over_unit_joints(&self) -> bool {
        self.free_flyer_over_unit
    }

    /// Index in q of the first position coordinate of body `body`'s joint (`body ≥ 1`). The
    /// joint owns `q[idx_q..idx_q + nq]`.
    #[inline(always)]
    pub fn idx_q(&self, body: usize) -> usize {
        self.idx_qs[body]
    }

    /// Index in v (and a, τ, the rows and columns of M) of the first velocity coordinate of
    /// body `body`'s joint (`body ≥ 1`). The joint owns `v[idx_v..idx_v + nv]`.
    #[inline(always)]
    pub fn idx_v(&self, body: usize) -> usize {
        self.idx_vs[body]
    }

    /// The number of velocity coordinates of the joints that support `body` (those between it
    /// and the base, its own included): `nv` when every joint moves it, as at the end of a
    /// serial arm, and then a Jacobian of one of its frames has no zero column.
    #[inline]
    pub fn support_nv(&self, body: usize) -> usize {
        self.support_nvs[body]
    }

    /// [`idx_v`](Self::idx_v) with the model's shape fixed at compile time: with `MULTI`
    /// false the caller has checked [`has_multi_dof_joints`](Self::has_multi_dof_joints) is
    /// false, so every joint has one coordinate and `idx_v(body) = body − 1` needs no table
    /// read. The hot loops are compiled once per shape: `MULTI = false` is the scalar fast
    /// path of one-coordinate joints, `MULTI = true` the general one with joint blocks.
    #[inline(always)]
    pub fn idx_v_as<const MULTI: bool>(&self, body: usize) -> usize {
        if MULTI {
            self.idx_vs[body]
        } else {
            debug_assert_eq!(self.idx_vs[body], body - 1);
            body - 1
        }
    }

    /// [`nv`](Self::nv) with the model's shape fixed at compile time (see
    /// [`idx_v_as`](Self::idx_v_as)): with one-coordinate joints, the number of moving bodies, written
    /// from the body count so that the per-body loops (`1..nbodies()`) prove their
    /// joint-space indices in bounds without a check.
    #[inline(always)]
    pub fn nv_as<const MULTI: bool>(&self) -> usize {
        if MULTI {
            self.nv
        } else {
            debug_assert_eq!(self.nv, self.parents.len() - 1);
            self.parents.len() - 1
        }
    }

    /// [`idx_q`](Self::idx_q) with the model's shape fixed at compile time (see
    /// [`idx_v_as`](Self::idx_v_as)).
    #[inline(always)]
    pub fn idx_q_as<const MULTI: bool>(&self, body: usize) -> usize {
        if MULTI {
            self.idx_qs[body]
        } else {
            debug_assert_eq!(self.idx_qs[body], body - 1);
            body - 1
        }
    }

    /// The body whose joint owns velocity coordinate `dof` (< nv): the inverse of
    /// [`idx_v`](Self::idx_v).
    #[inline]
    pub fn dof_body(&self, dof: usize) -> usize {
        self.dof_bodies[dof]
    }

    /// The name of the joint that owns velocity coordinate `dof` (< nv), with the coordinate's
    /// index within the joint when it has several (`root_joint[3]`).
    pub fn dof_name(&self, dof: usize) -> String {
        let body = self.dof_body(dof);
        let joint = &self.joints[body - 1];
        if joint.kind.nv() == 1 {
            joint.name.clone()
        } else {
            format!("{}[{}]", joint.name, dof - self.idx_v(body))
        }
    }

    /// The joint's zero configuration `q₀` (length nq): every joint at 0, a free flyer at the
    /// origin with the identity quaternion, a planar joint at `(0, 0, cos 0, sin 0)`
    /// (Pinocchio's `neutral`).
    pub fn neutral(&self) -> Vec<f64> {
        let mut q = vec![0.0; self.nq];
        for i in self.bodies() {
            let kind = self.kinds[i];
            kind.neutral(&mut q[self.idx_q(i)..][..kind.nq()]);
        }
        q
    }

    /// Fills the index tables (`idx_q`, `idx_v`, `dof_body`, `nq`, `nv`) from the joint kinds,
    /// in body order; the model build calls it once the bodies are known.
    pub(crate) fn index_coordinates(&mut self) {
        let nb = self.parents.len();
        self.idx_qs = vec![0; nb];
        self.idx_vs = vec![0; nb];
        self.dof_bodies.clear();
        let (mut nq, mut nv) = (0, 0);
        for i in 1..nb {
            let kind = self.kinds[i];
            self.idx_qs[i] = nq;
            self.idx_vs[i] = nv;
            nq += kind.nq();
            nv += kind.nv();
            self.dof_bodies.extend(std::iter::repeat_n(i, kind.nv()));
        }
        self.nq = nq;
        self.nv = nv;
        self.support_nvs = vec![0; nb];
        for i in 1..nb {
            self.support_nvs[i] = self.support_nvs[self.parents[i]] + self.kinds[i].nv();
        }
        self.multi_dof = self.kinds[1..].iter().any(|k| !k.is_unit());
        self.free_flyer_over_unit = nb > 1
            && self.kinds[1] == JointKind::FreeFlyer
            && self.kinds[2..].iter().all(|k| k.is_unit())
            && self.parents[2..].iter().all(|&p| p != 0);
        self.armature = vec![0.0; nv];
        self.any_armature = false;
    }

    /// Fills [`Model::joint_frame_rotations`] from the frames: the URDF joint frame of a
    /// joint is its child link's frame, which the loader placed in the body at the inverse of
    /// the axis turn. The model build calls it once the frames are known.
    pub(crate) fn index_joint_frames(&mut self) {
        let rotations = self.bodies().map(|body| {
            let link = &self.joints[body - 1].child_link;
            self.frames
                .iter()
                .find(|f| f.body == body && &f.name == link)
                .map(|f| f.placement.rotation)
                .filter(|r| *r != Matrix3::identity())
        });
        self.joint_frame_rotations = std::iter::once(None).chain(rotations).collect();
    }

    /// Placement `body_M_joint` of body `body`'s URDF joint frame (the frame its joint's
    /// external force is expressed in, Pinocchio's joint frame; `body ≥ 1`) in the body frame:
    /// a pure rotation, the identity when the URDF axis is z (see
    /// [`Model::joint_placement`]).
    pub fn joint_frame(&self, body: usize) -> Pose {
        match self.joint_frame_rotations[body] {
            Some(rotation) => Pose::new(rotation, Vector3::zeros()),
            None => Pose::IDENTITY,
        }
    }

    /// Kind of body `body`'s joint (`body ≥ 1`; the entry of the fixed base is a placeholder).
    #[inline(always)]
    pub fn joint_kind(&self, body: usize) -> JointKind {
        self.kinds[body]
    }

    /// Number of bodies including the fixed base (one per joint, plus the base).
    #[inline]
    pub fn nbodies(&self) -> usize {
        self.parents.len()
    }

    /// The moving bodies `1..nbodies()`, in topological order (parents first).
    #[inline]
    pub fn bodies(&self) -> std::ops::Range<usize> {
        1..self.parents.len()
    }

    /// Parent body of body `i` (body 0 is its own parent).
    #[inline]
    pub fn parent(&self, body: usize) -> usize {
        self.parents[body]
    }

    /// The parent body of every body, indexed by body ([`parent`](Self::parent) for all of them
    /// at once: a loop over a slice of `nbodies()` entries indexes it without bounds checks).
    #[inline]
    pub fn parents(&self) -> &[usize] {
        &self.parents
    }

    /// Placement of body `i`'s frame in its parent body's frame at zero joint position. The body
    /// frame is the URDF joint frame turned so that its z axis is the joint axis (the identity
    /// turn when the URDF axis is z); the child link's frame sits in it at a constant rotation.
    #[inline]
    pub fn joint_placement(&self, body: usize) -> &Pose {
        &self.joint_placements[body]
    }

    /// Spatial inertia of body `i` (links merged through fixed joints included), in its frame.
    #[inline]
    pub fn inertia(&self, body: usize) -> &Inertia {
        &self.inertias[body]
    }

    /// The joints in body order (joint `j` moves body `j + 1`).
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Joint names in body order (the order of every joint-space vector).
    pub fn joint_names(&self) -> impl ExactSizeIterator<Item = &str> {
        self.joints.iter().map(|j| j.name.as_str())
    }

    /// Index into [`Model::joints`] of the joint called `name` (its first velocity
    /// coordinate is `idx_v(index + 1)`).
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Every named frame (one per URDF link).
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Index into [`Model::frames`] of the frame called `name`.
    pub fn frame_index(&self, name: &str) -> Option<usize> {
        self.frames.iter().position(|f| f.name == name)
    }

    /// The frame called `name`.
    pub fn frame(&self, name: &str) -> Option<&Frame> {
        self.frames.iter().find(|f| f.name == name)
    }

    /// Gravity acceleration in world coordinates, m/s². Defaults to (0, 0, −9.81).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// Sets gravity (world coordinates, m/s²).
    pub fn set_gravity(&mut self, gravity: Vector3<f64>) {
        self.gravity = gravity;
    }

    /// Rotor inertia (armature) of each velocity coordinate, in DOF order (length nv): kg·m²
    /// for a rotation, kg for a translation. It is the inertia of a geared motor's rotor seen
    /// through its gearbox (rotor inertia times the gear ratio squared), the usual model of
    /// Pinocchio's `model.armature` and MuJoCo's `armature`: it adds to M's diagonal
    /// (`M = M_bodies + diag(armature)`), so RNEA adds `armature · q̈`, ABA adds it to each
    /// joint's pivot, and the kinetic energy has the rotors' `½ armature · q̇²`. Zero unless set
    /// with [`Model::set_armature`].
    pub fn armature(&self) -> &[f64] {
        &self.armature
    }

    /// Sets the rotor inertia of every velocity coordinate (length nv, finite, ≥ 0; kg·m² or
    /// kg), see [`Model::armature`]. The error names the first joint at fault; the model is
    /// unchanged then.
    pub fn set_armature(&mut self, armature: &[f64]) -> Result<(), crate::StateError> {
        self.check_vector("armature", armature)?;
        if let Some(dof) = armature.iter().position(|a| *a < 0.0) {
            return Err(crate::StateError::Negative {
                what: "armature".to_owned(),
                joint: self.joints[self.dof_body(dof) - 1].name.clone(),
                value: armature[dof],
            });
        }
        self.armature.copy_from_slice(armature);
        self.any_armature = self.armature.iter().any(|a| *a != 0.0);
        Ok(())
    }

    /// Whether any velocity coordinate has a rotor inertia ([`Model::armature`] not all zero).
    #[inline]
    pub fn has_armature(&self) -> bool {
        self.any_armature
    }

    /// Sets the rotor inertia of joint `joint` (every velocity coordinate it owns) to
    /// `armature` (finite, ≥ 0; kg·m² or kg), see [`Model::armature`].
    pub fn set_joint_armature(
        &mut self,
        joint: &str,
        armature: f64,
    ) -> Result<(), crate::StateError> {
        let Some(j) = self.joint_index(joint) else {
            return Err(crate::StateError::UnknownJoint(joint.to_owned()));
        };
        if !armature.is_finite() {
            return Err(crate::StateError::NonFinite {
                what: "armature".to_owned(),
                joint: joint.to_owned(),
            });
        }
        if armature < 0.0 {
            return Err(crate::StateError::Negative {
                what: "armature".to_owned(),
                joint: joint.to_owned(),
                value: armature,
            });
        }
        let body = j + 1;
        let start = self.idx_v(body);
        let nv = self.kinds[body].nv();
        self.armature[start..start + nv].fill(armature);
        self.any_armature = self.armature.iter().any(|a| *a != 0.0);
        Ok(())
    }

    /// Total mass of the moving bodies, kg (the fixed base is not counted); 0 (not −0) with no
    /// moving body.
    pub fn total_mass(&self) -> f64 {
        // from +0: f64's `sum` starts at −0, the sum of nothing
        self.bodies().fold(0.0, |m, i| m + self.inertias[i].mass)
    }

    /// Problems found while loading that did not stop the load (see [`Warning`]).
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// Whether body `ancestor` lies on the path from body `body` to the base (a body is its own
    /// ancestor).
    pub fn is_ancestor(&self, ancestor: usize, mut body: usize) -> bool {
        while body > ancestor {
            body = self.parents[body];
        }
        body == ancestor
    }

    /// The joints (indices into [`Model::joints`], in joint order) whose subtree — the body they move and every body
    /// below it — has no inertia along the joint's motion at any configuration: no mass and no
    /// rotational inertia for a revolute joint, no mass for a prismatic one. Each gives M a zero
    /// row and column, so M⁻¹ and forward dynamics are undefined; the loader warns about each
    /// ([`Warning::MasslessBody`]).
    pub fn joints_without_inertia(&self) -> Vec<usize> {
        // backward pass: accumulate each subtree's mass and the size of its rotational inertias
        let mut mass: Vec<f64> = self.inertias.iter().map(|i| i.mass).collect();
        let mut rotational: Vec<f64> = self
            .inertias
            .iter()
            .map(|i| i.rotational.abs().sum())
            .collect();
        for i in self.bodies().rev() {
            let p = self.parents[i];
            mass[p] += mass[i];
            rotational[p] += rotational[i];
        }
        // a rotor (armature) gives its own joint inertia whatever the bodies carry
        let no_armature = |i: usize| {
            let start = self.idx_v(i);
            self.armature[start..start + self.kinds[i].nv()]
                .iter()
                .all(|a| *a <= 0.0)
        };
        self.bodies()
            .filter(|&i| {
                let no_rotation = !self.kinds[i].is_rotational() || rotational[i] <= 0.0;
                mass[i] <= 0.0 && no_rotation && no_armature(i)
            })
            .map(|i| i - 1)
            .collect()
    }

    /// `Ok` when forward dynamics is defined for every state as far as the model's structure
    /// tells; otherwise [`DynamicsError::NoInertia`] naming the
    /// first joint of [`Model::joints_without_inertia`]. Simulations check this before they
    /// start; [`crate::aba()`] also detects configuration-dependent singularities.
    pub fn check_forward_dynamics(&self) -> Result<(), crate::DynamicsError> {
        match self.joints_without_inertia().first() {
            None => Ok(()),
            Some(&j) => Err(no_inertia(self, j + 1, 0.0)),
        }
    }

    /// Checks that a joint-space vector has `nv()` finite entries; `what` names it in the error.
    pub fn check_vector(&self, what: &str, x: &[f64]) -> Result<(), crate::StateError> {
        if x.len() != self.nv() {
            return Err(crate::StateError::Length {
                what: what.to_owned(),
                expected: self.nv(),
                found: x.len(),
            });
        }
        if let Some(j) = x.iter().position(|x| !x.is_finite()) {
            return Err(crate::StateError::NonFinite {
                what: what.to_owned(),
                joint: self.dof_name(j),
            });
        }
        Ok(())
    }

    /// What q holds, for messages: the coordinates of each joint with several (a floating
    /// base's position and quaternion, a planar joint's x, y, cos θ, sin θ), then one per joint.
    fn configuration_layout(&self) -> String {
        let mut parts: Vec<String> = self
            .joints
            .iter()
            .filter(|j| !j.kind.is_unit())
            .map(|j| {
                format!(
                    "{} of {} '{}'",
                    j.kind.q_layout(),
                    j.kind.urdf_name(),
                    j.name
                )
            })
            .collect();
        parts.push("one per other joint".to_owned());
        parts.join(", ")
    }

    /// Checks that a configuration has `nq()` finite entries and that no free flyer's
    /// quaternion and no planar joint's `(cos θ, sin θ)` is zero (it is normalised where it is read); `what` names it in the
    /// error.
    pub fn check_configuration(&self, what: &str, q: &[f64]) -> Result<(), crate::StateError> {
        if q.len() != self.nq() && self.nq() == self.nv() {
            return Err(crate::StateError::PositionLength {
                what: what.to_owned(),
                expected: self.nq(),
                found: q.len(),
            });
        }
        if q.len() != self.nq() {
            return Err(crate::StateError::ConfigurationLength {
                what: what.to_owned(),
                expected: self.nq(),
                found: q.len(),
                layout: self.configuration_layout(),
            });
        }
        for i in self.bodies() {
            let kind = self.kinds[i];
            let coordinates = &q[self.idx_q(i)..][..kind.nq()];
            let name = || self.joints[i - 1].name.clone();
            if coordinates.iter().any(|x| !x.is_finite()) {
                return Err(crate::StateError::NonFinite {
                    what: what.to_owned(),
                    joint: name(),
                });
            }
            if let Some((unit, coordinates_name)) = kind.unit_coordinates() {
                let norm = coordinates[unit].iter().map(|x| x * x).sum::<f64>().sqrt();
                if norm.is_nan() || norm <= 1e-6 {
                    return Err(if kind == JointKind::FreeFlyer {
                        crate::StateError::ZeroQuaternion {
                            what: what.to_owned(),
                            joint: name(),
                        }
                    } else {
                        crate::StateError::ZeroRotation {
                            what: what.to_owned(),
                            joint: name(),
                            coordinates: coordinates_name,
                        }
                    });
                }
            }
        }
        Ok(())
    }
}

/// The error for body `body`'s joint (built only on failure: it allocates the names).
#[cold]
pub(crate) fn no_inertia(model: &Model, body: usize, pivot: f64) -> DynamicsError {
    let joint = &model.joints[body - 1];
    DynamicsError::NoInertia {
        joint: joint.name.clone(),
        link: joint.child_link.clone(),
        pivot,
    }
}
