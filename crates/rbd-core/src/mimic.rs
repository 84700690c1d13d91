//! Mimic joints as constraints: the reduced system of a model whose URDF couples joints with
//! `<mimic joint multiplier offset>` tags.
//!
//! A mimicking joint is not a degree of freedom: `q_m = multiplier · q_j + offset`, so with the
//! constant nv × nr matrix G (one column per independent coordinate; a mimicking joint's row
//! holds its multiplier in its source's column) every full-model quantity follows from the
//! reduced coordinates (length nr):
//!
//! - `q_full = expand(q)`, `v_full = G v`, `a_full = G a` (G is constant: no Ġ term);
//! - `τ = Gᵀ τ_full(q_full, G v, G a)`, `M = Gᵀ M_full G`, `N = Gᵀ N_full`, `g = Gᵀ g_full`;
//! - a frame's Jacobian `J = J_full G`, and J̇q̇ is the full model's at `(q_full, G v)`, exactly;
//! - forward dynamics solves `M q̈ = τ − N` by Cholesky (ABA's recursion does not hold once two
//!   bodies share a coordinate).
//!
//! Chains (a joint mimicking a mimicking joint) are resolved to the independent joint at the
//! end (`q_a = m_ab (m_bc q_c + o_bc) + o_ab`); a cycle, a mimic of a joint of another kind or
//! of the floating base is refused with [`MimicError`]. The full model (every joint a DOF, as
//! loaded) stays the one every algorithm of this crate runs on; [`MimicReduction`] reduces its results.
//! Allocation-free after [`MimicReduction::new`].

use faer::{Mat, MatMut, MatRef};

use crate::crba::crba;
use crate::data::Data;
use crate::error::DynamicsError;
use crate::model::Model;
use crate::rnea::{gravity_torque, nonlinear_effects, rnea};

/// Why a model's mimic tags cannot be made constraints.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum MimicError {
    /// Joints that mimic each other in a loop.
    #[error("mimic joints form a cycle: {}", .0.join(" → "))]
    Cycle(Vec<String>),
    /// A joint that mimics a joint of another kind (a prismatic joint copying a revolute one
    /// would mix metres and radians).
    #[error(
        "joint '{joint}' ({kind}) mimics joint '{source_joint}' of another type ({source_kind}); a mimic joint must have its source's type"
    )]
    TypeMismatch {
        /// The mimicking joint.
        joint: String,
        /// Its kind.
        kind: &'static str,
        /// The joint it mimics.
        source_joint: String,
        /// That joint's kind.
        source_kind: &'static str,
    },
    /// A mimic of a joint that is not in the model (dropped by the loader with a warning), or
    /// of the floating base.
    #[error("joint '{joint}' mimics '{source_joint}', which is not a one-DOF joint of the model")]
    UnknownSource {
        /// The mimicking joint.
        joint: String,
        /// The name it gives.
        source_joint: String,
    },
}

/// The reduction of a model with mimic joints, and the buffers of the reduced algorithms.
#[derive(Clone, Debug)]
pub struct MimicReduction {
    /// Per full velocity coordinate: the reduced coordinate it follows and the factor.
    columns: Vec<(usize, f64)>,
    /// Per full position coordinate: the reduced position coordinate, factor and offset
    /// (`q_full = factor · q[index] + offset`).
    positions: Vec<(usize, f64, f64)>,
    /// Per reduced velocity coordinate: the full coordinate of its independent joint.
    independent: Vec<usize>,
    nq: usize,
    q_full: Vec<f64>,
    v_full: Vec<f64>,
    a_full: Vec<f64>,
    tau: Vec<f64>,
    nle: Vec<f64>,
    gravity: Vec<f64>,
    ddq: Vec<f64>,
    mass: Mat<f64>,
    cholesky: Mat<f64>,
}

impl MimicReduction {
    /// The reduction of `model`'s `<mimic>` tags ([`crate::Joint::mimic`]); with none, the
    /// identity (nr = nv).
    pub fn new(model: &Model) -> Result<MimicReduction, MimicError> {
        let joints = model.joints();
        // each joint's independent source, its factor and offset: follow the chain of tags
        let mut source: Vec<(usize, f64, f64)> = Vec::with_capacity(joints.len());
        for j in 0..joints.len() {
            let (mut at, mut factor, mut offset) = (j, 1.0, 0.0);
            let mut path = vec![j];
            while let Some(m) = &joints[at].mimic {
                let Some(next) = model
                    .joint_index(&m.joint)
                    .filter(|&n| joints[n].kind.nv() == 1)
                else {
                    return Err(MimicError::UnknownSource {
                        joint: joints[at].name.clone(),
                        source_joint: m.joint.clone(),
                    });
                };
                if joints[next].kind.is_rotational() != joints[at].kind.is_rotational()
                    || !joints[at].kind.is_unit()
                {
                    return Err(MimicError::TypeMismatch {
                        joint: joints[at].name.clone(),
                        kind: joints[at].kind.urdf_name(),
                        source_joint: joints[next].name.clone(),
                        source_kind: joints[next].kind.urdf_name(),
                    });
                }
                // q_at = m q_next + o, and q_j = factor q_at + offset
                offset += factor * m.offset;
                factor *= m.multiplier;
                if let Some(start) = path.iter().position(|&p| p == next) {
                    let mut cycle: Vec<String> = path[start..]
                        .iter()
                        .map(|&p| joints[p].name.clone())
                        .collect();
                    cycle.push(joints[next].name.clone());
                    return Err(MimicError::Cycle(cycle));
                }
                path.push(next);
                at = next;
            }
            source.push((at, factor, offset));
        }
        // reduced coordinates: the independent joints' coordinates, in joint order
        let mut reduced_v = vec![usize::MAX; joints.len()];
        let mut reduced_q = vec![usize::MAX; joints.len()];
        let (mut nr, mut nq) = (0, 0);
        let mut independent = Vec::new();
        for (j, joint) in joints.iter().enumerate() {
            if source[j].0 == j {
                reduced_v[j] = nr;
                reduced_q[j] = nq;
                independent.extend((0..joint.kind.nv()).map(|k| model.idx_v(j + 1) + k));
                nr += joint.kind.nv();
                nq += joint.kind.nq();
            }
        }
        let mut columns = vec![(0, 0.0); model.nv()];
        let mut positions = vec![(0, 0.0, 0.0); model.nq()];
        for (j, joint) in joints.iter().enumerate() {
            let (s, factor, offset) = source[j];
            let body = j + 1;
            for k in 0..joint.kind.nv() {
                columns[model.idx_v(body) + k] = (reduced_v[s] + k, factor);
            }
            for k in 0..joint.kind.nq() {
                positions[model.idx_q(body) + k] = (reduced_q[s] + k, factor, offset);
            }
        }
        let z = |n: usize| vec![0.0; n];
        Ok(MimicReduction {
            columns,
            positions,
            independent,
            nq,
            q_full: z(model.nq()),
            v_full: z(model.nv()),
            a_full: z(model.nv()),
            tau: z(nr),
            nle: z(nr),
            gravity: z(nr),
            ddq: z(nr),
            mass: Mat::zeros(nr, nr),
            cholesky: Mat::zeros(nr, nr),
        })
    }

    /// Number of reduced velocity coordinates nr (the DOF: nv less the mimicking joints').
    pub fn nv(&self) -> usize {
        self.independent.len()
    }

    /// Number of reduced position coordinates.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// The full model's velocity coordinate of each reduced one (its independent joint's).
    pub fn independent_coordinates(&self) -> &[usize] {
        &self.independent
    }

    /// `out = q_full`: every joint's position (length the full nq) from the reduced `q`.
    pub fn expand_configuration(&self, q: &[f64], out: &mut [f64]) {
        assert_eq!(
            q.len(),
            self.nq,
            "mimic: q has {} entries, expected {}",
            q.len(),
            self.nq
        );
        for (o, &(r, factor, offset)) in out.iter_mut().zip(&self.positions) {
            *o = factor * q[r] + offset;
        }
    }

    /// `out = G x`: a full velocity (or acceleration) from a reduced one.
    pub fn expand_velocity(&self, x: &[f64], out: &mut [f64]) {
        assert_eq!(
            x.len(),
            self.nv(),
            "mimic: a velocity has {} entries, expected {}",
            x.len(),
            self.nv()
        );
        for (o, &(r, factor)) in out.iter_mut().zip(&self.columns) {
            *o = factor * x[r];
        }
    }

    /// `out = Gᵀ f`: reduced torques from full ones (the work of `f` on the reduced motion).
    pub fn reduce_torque(&self, f: &[f64], out: &mut [f64]) {
        reduce(&self.columns, f, out);
    }

    /// `out = Gᵀ m G` for a full nv × nv matrix `m` (nr × nr).
    pub fn reduce_matrix(&self, m: MatRef<'_, f64>, mut out: MatMut<'_, f64>) {
        out.fill(0.0);
        for (i, &(ri, fi)) in self.columns.iter().enumerate() {
            for (j, &(rj, fj)) in self.columns.iter().enumerate() {
                out[(ri, rj)] += fi * fj * m[(i, j)];
            }
        }
    }

    /// `out = j G` for a full rows × nv matrix (a Jacobian; rows × nr).
    pub fn reduce_columns(&self, j: MatRef<'_, f64>, mut out: MatMut<'_, f64>) {
        out.fill(0.0);
        for (c, &(r, factor)) in self.columns.iter().enumerate() {
            for row in 0..j.nrows() {
                out[(row, r)] += factor * j[(row, c)];
            }
        }
    }

    /// Reduced inverse dynamics `Gᵀ τ_full(q_full, G v, G a)` (length nr).
    pub fn rnea(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> &[f64] {
        self.load(q, Some(v), Some(a));
        let full = rnea(model, data, &self.q_full, &self.v_full, &self.a_full);
        reduce(&self.columns, full, &mut self.tau);
        &self.tau
    }

    /// Reduced nonlinear effects `Gᵀ N_full(q_full, G v)`.
    pub fn nonlinear_effects(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        v: &[f64],
    ) -> &[f64] {
        self.load(q, Some(v), None);
        let full = nonlinear_effects(model, data, &self.q_full, &self.v_full);
        reduce(&self.columns, full, &mut self.nle);
        &self.nle
    }

    /// Reduced gravity torques `Gᵀ g_full(q_full)`.
    pub fn gravity_torque(&mut self, model: &Model, data: &mut Data, q: &[f64]) -> &[f64] {
        self.load(q, None, None);
        let full = gravity_torque(model, data, &self.q_full);
        reduce(&self.columns, full, &mut self.gravity);
        &self.gravity
    }

    /// Reduced joint-space inertia `Gᵀ M_full G` (nr × nr).
    pub fn crba(&mut self, model: &Model, data: &mut Data, q: &[f64]) -> &Mat<f64> {
        self.load(q, None, None);
        let full = crba(model, data, &self.q_full);
        let mut mass = std::mem::replace(&mut self.mass, Mat::zeros(0, 0));
        self.reduce_matrix(full.as_ref(), mass.as_mut());
        self.mass = mass;
        &self.mass
    }

    /// Reduced forward dynamics: `q̈ = M⁻¹ (τ − N)` with the reduced M and N, by Cholesky.
    /// Fails with [`DynamicsError::NoInertia`] naming the independent joint whose pivot fails.
    pub fn forward_dynamics(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
    ) -> Result<&[f64], DynamicsError> {
        assert_eq!(
            tau.len(),
            self.nv(),
            "mimic: tau has {} entries, expected {}",
            tau.len(),
            self.nv()
        );
        self.crba(model, data, q);
        self.nonlinear_effects(model, data, q, v);
        crate::cholesky::factor(self.mass.as_ref(), &mut self.cholesky).map_err(|e| {
            crate::model::no_inertia(model, model.dof_body(self.independent[e.column]), e.pivot)
        })?;
        for (d, (t, n)) in self.ddq.iter_mut().zip(tau.iter().zip(&self.nle)) {
            *d = t - n;
        }
        crate::cholesky::solve_in_place(&self.cholesky, &mut self.ddq);
        Ok(&self.ddq)
    }

    /// The full configuration and velocity of the last call (or of [`MimicReduction::load_state`]): what a
    /// caller hands the full model's kinematics, Jacobians and J̇q̇.
    pub fn full_state(&self) -> (&[f64], &[f64]) {
        (&self.q_full, &self.v_full)
    }

    /// Expands the reduced `q` and `v` (zero when `None`) into the full state kept here.
    pub fn load_state(&mut self, q: &[f64], v: Option<&[f64]>) -> (&[f64], &[f64]) {
        self.load(q, v, None);
        (&self.q_full, &self.v_full)
    }

    fn load(&mut self, q: &[f64], v: Option<&[f64]>, a: Option<&[f64]>) {
        let mut full = std::mem::take(&mut self.q_full);
        self.expand_configuration(q, &mut full);
        self.q_full = full;
        for (x, out) in [(v, &mut self.v_full), (a, &mut self.a_full)] {
            match x {
                Some(x) => {
                    assert_eq!(
                        x.len(),
                        self.independent.len(),
                        "mimic: a velocity has {} entries, expected {}",
                        x.len(),
                        self.independent.len()
                    );
                    for (o, &(r, factor)) in out.iter_mut().zip(&self.columns) {
                        *o = factor * x[r];
                    }
                }
                None => out.fill(0.0),
            }
        }
    }
}

/// `out = Gᵀ f` with G given by `columns`.
fn reduce(columns: &[(usize, f64)], f: &[f64], out: &mut [f64]) {
    out.fill(0.0);
    for (x, &(r, factor)) in f.iter().zip(columns) {
        out[r] += factor * x;
    }
}
