//! Centre of mass of the moving bodies: its position, velocity and acceleration, and its
//! Jacobian (Pinocchio's `centerOfMass(q, v, a)` and `jacobianCenterOfMass`), world frame.
//! Writes `data.com`, `data.com_velocity`, `data.com_acceleration`, `data.com_jacobian`;
//! allocates nothing.
//!
//! With mᵢ, hᵢ = mᵢ cᵢ and Iᵢ body i's mass, first moment and spatial inertia (body frame) and
//! M the total mass of the moving bodies (the fixed base does not count, as in Pinocchio):
//!
//! - `c = Σ (Rᵢ hᵢ + mᵢ pᵢ) / M`;
//! - `ċ = Σ Rᵢ (Iᵢ vᵢ)_lin / M`: the linear momentum of each body is `m (v + ω × c)`;
//! - `c̈ = Σ Rᵢ ((Iᵢ aᵢ)_lin + ωᵢ × (Iᵢ vᵢ)_lin) / M`: its derivative, carried by the turning
//!   body axes (gravity not included: `aᵢ` as [`crate::forward_kinematics_acceleration`]);
//! - column k of `J_c`, for a velocity coordinate of joint j with world motion subspace column
//!   `s = (s_lin, s_ang)` (at the world origin): `(m_sub s_lin + s_ang × h_sub) / M`, the
//!   velocity of the subtree's centre of mass (mass m_sub, world first moment h_sub) when the
//!   coordinate moves at unit speed.
//!
//! A model whose moving bodies have no mass has no centre of mass: every result is then zero
//! (Pinocchio divides by zero there).

use faer::Mat;
use nalgebra::Vector3;

use crate::data::{Data, check_inputs};
use crate::kinematics::{
    forward_kinematics, forward_kinematics_acceleration, forward_kinematics_velocity,
};
use crate::model::Model;

/// `1 / M`, with 0 for a model without mass (see the module documentation).
#[inline]
fn inverse_mass(model: &Model) -> f64 {
    let mass = model.total_mass();
    if mass > 0.0 { 1.0 / mass } else { 0.0 }
}

/// The world first moment `R h + m p` of body `i`'s own inertia (kg·m), from the placements.
#[inline]
fn world_first_moment(model: &Model, data: &Data, i: usize) -> Vector3<f64> {
    let (inertia, pose) = (&model.inertias[i], &data.placements[i]);
    pose.rotation * inertia.first_moment + pose.translation * inertia.mass
}

/// Centre of mass of the moving bodies at `q` (length nq), world frame, m. Runs forward
/// kinematics; writes `data.com`. Panics if `data` or `q` does not fit `model`.
pub fn center_of_mass(model: &Model, data: &mut Data, q: &[f64]) -> Vector3<f64> {
    check_inputs("center_of_mass", model, data, Some(q), &[]);
    forward_kinematics(model, data, q);
    let first_moment = model.bodies().fold(Vector3::zeros(), |h, i| {
        h + world_first_moment(model, data, i)
    });
    data.com = first_moment * inverse_mass(model);
    data.com
}

/// Centre of mass, its velocity and its acceleration (gravity not included) at (`q`, `v`,
/// `a`), world frame: `(c (m), ċ (m/s), c̈ (m/s²))`, also in `data.com`, `data.com_velocity`,
/// `data.com_acceleration` (Pinocchio's `centerOfMass(model, data, q, v, a)`). Runs forward
/// kinematics to accelerations. Panics if `data` or an input does not fit `model`.
pub fn center_of_mass_motion(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    check_inputs(
        "center_of_mass_motion",
        model,
        data,
        Some(q),
        &[("v", v), ("a", a)],
    );
    forward_kinematics_acceleration(model, data, q, v, a);
    let (mut h, mut momentum, mut force) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    // one pass over the bodies: first moment, linear momentum and its rate, in world axes
    for i in model.bodies() {
        let inertia = &model.inertias[i];
        let rotation = &data.placements[i].rotation;
        let (vi, ai) = (&data.velocities[i], &data.accelerations[i]);
        let p = inertia.mul_motion(vi).linear;
        h += world_first_moment(model, data, i);
        momentum += rotation * p;
        force += rotation * (inertia.mul_motion(ai).linear + vi.angular.cross(&p));
    }
    let inverse = inverse_mass(model);
    data.com = h * inverse;
    data.com_velocity = momentum * inverse;
    data.com_acceleration = force * inverse;
    (data.com, data.com_velocity, data.com_acceleration)
}

/// Centre of mass and its velocity at (`q`, `v`), world frame (m, m/s), also in `data.com`
/// and `data.com_velocity`. Runs forward kinematics to velocities.
pub fn center_of_mass_velocity(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
) -> (Vector3<f64>, Vector3<f64>) {
    check_inputs("center_of_mass_velocity", model, data, Some(q), &[("v", v)]);
    forward_kinematics_velocity(model, data, q, v);
    let (mut h, mut momentum) = (Vector3::zeros(), Vector3::zeros());
    for i in model.bodies() {
        let p = model.inertias[i].mul_motion(&data.velocities[i]).linear;
        h += world_first_moment(model, data, i);
        momentum += data.placements[i].rotation * p;
    }
    let inverse = inverse_mass(model);
    data.com = h * inverse;
    data.com_velocity = momentum * inverse;
    (data.com, data.com_velocity)
}

/// CoM Jacobian `J_c = ∂c/∂v` at `q` (length nq): 3 × nv, world axes, m per unit of each
/// velocity coordinate, so that `ċ = J_c v` (Pinocchio's `jacobianCenterOfMass`). Also writes
/// `data.com` (the centre of mass, m), `data.subtree_masses` and `data.subtree_first_moments`
/// (world frame). Runs forward kinematics. Panics if `data` or `q` does not fit `model`.
pub fn center_of_mass_jacobian<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d Mat<f64> {
    check_inputs("center_of_mass_jacobian", model, data, Some(q), &[]);
    forward_kinematics(model, data, q);
    let nb = model.nbodies();
    // forward pass: each body's own mass and world first moment
    data.subtree_masses[0] = 0.0;
    data.subtree_first_moments[0] = Vector3::zeros();
    for i in 1..nb {
        data.subtree_masses[i] = model.inertias[i].mass;
        data.subtree_first_moments[i] = world_first_moment(model, data, i);
    }
    let inverse = inverse_mass(model);
    // backward pass: once body i's subtree is complete, its joint's columns are the velocity
    // of the subtree's centre of mass per unit speed; then the subtree joins its parent's
    for i in (1..nb).rev() {
        let kind = model.kinds[i];
        let (m, h) = (data.subtree_masses[i], data.subtree_first_moments[i]);
        for k in 0..kind.nv() {
            let s = kind.world_subspace_column(&data.placements[i], k);
            let column = (s.linear * m + s.angular.cross(&h)) * inverse;
            let dof = model.idx_v(i) + k;
            for r in 0..3 {
                data.com_jacobian[(r, dof)] = column[r];
            }
        }
        let parent = model.parents[i];
        data.subtree_masses[parent] += m;
        data.subtree_first_moments[parent] += h;
    }
    data.com = data.subtree_first_moments[0] * inverse;
    &data.com_jacobian
}
