//! The joint-torque regressor Y(q, v, a): the nv × 10·(nbodies − 1) matrix with
//! `τ = Y(q, v, a) π + armature · a` for the inertial parameters π of the moving bodies
//! (Pinocchio's `computeJointTorqueRegressor`, which has no armature column either). RNEA is
//! linear in the inertias: each body's Newton–Euler force `I a + v ×* I v` is linear in its
//! ten parameters, and so is every joint torque the force reaches. Writes `data.regressor`;
//! allocates nothing.
//!
//! **Parameters.** Per moving body `i` (columns `10 (i − 1)..10 i`), in the order of
//! Pinocchio's `Inertia::toDynamicParameters` ([`Inertia::to_dynamic_parameters`](crate::Inertia::to_dynamic_parameters)):
//! `[m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]` (kg, kg·m, kg·m²), with the rotational
//! inertia about the body origin, **in rbd's body frame**: the URDF joint frame turned so that
//! the joint axis is local z ([`Model::joint_placement`]). Where a URDF joint axis is z
//! already (the Panda, the iiwa), that frame is the URDF joint frame, Pinocchio's body frame,
//! and Y equals Pinocchio's column for column; elsewhere body i's ten columns are Pinocchio's
//! through the fixed linear map of turning an inertia by the body's rotation (the placement
//! of the child link's frame, [`Model::frame`]). Links attached by fixed joints are merged
//! into their parent body, as everywhere in rbd (and in Pinocchio). A floating base's body is
//! body 1.
//!
//! RBDA §9 (Atkeson, An & Hollerbach's formulation). Forward pass: body velocities and
//! accelerations (gravity as the base accelerating at −g, as RNEA), placements and each
//! joint's motion subspace in world coordinates; then per body its ten unit-parameter forces,
//! moved once to world coordinates, projected on the subspace of every joint that carries the
//! body (its ancestors).

use faer::Mat;
use nalgebra::Vector3;

use crate::data::{Data, check_inputs};
use crate::joint_poses::update_joint_poses;
use crate::model::Model;
use crate::spatial::{Force, Motion};

/// Number of inertial parameters per body (columns of the regressor per moving body).
pub const PARAMETERS_PER_BODY: usize = 10;

/// The inertial parameters π of the model's own moving bodies, `10 · (nbodies − 1)` entries
/// (body `i` at `10 (i − 1)..10 i`) in the order and frames of the [module
/// documentation](self), so that `Y π = rnea − armature · a`. Panics if `out` has another
/// length.
pub fn dynamic_parameters(model: &Model, out: &mut [f64]) {
    let n = PARAMETERS_PER_BODY * (model.nbodies() - 1);
    assert!(
        out.len() == n,
        "dynamic_parameters: `out` has {} entries, expected {n} (10 per moving body of model '{}')",
        out.len(),
        model.name()
    );
    for (i, chunk) in model
        .bodies()
        .zip(out.chunks_exact_mut(PARAMETERS_PER_BODY))
    {
        chunk.copy_from_slice(&model.inertias[i].to_dynamic_parameters());
    }
}

/// The joint-torque regressor Y(q, v, a), nv × 10·(nbodies − 1) (N·m or N per unit of each
/// parameter; parameters and frames in the [module documentation](self)): `Y π` is the RNEA
/// torque without the rotors' `armature · a`. Runs forward kinematics; writes
/// `data.regressor`, the placements, the body velocities and accelerations (`data.velocities`,
/// `data.accelerations_gravity`, body frames) and `data.world_subspaces`. Panics if `data` or an input does not fit
/// `model`.
pub fn joint_torque_regressor<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> &'d Mat<f64> {
    check_inputs(
        "joint_torque_regressor",
        model,
        data,
        Some(q),
        &[("v", v), ("a", a)],
    );
    let nb = model.nbodies();
    // the unchecked writes below rely on it (the field is public)
    let shape = (model.nv(), PARAMETERS_PER_BODY * (nb - 1));
    assert!(
        (data.regressor.nrows(), data.regressor.ncols()) == shape,
        "joint_torque_regressor: data.regressor is {} × {}, expected {} × {} for model '{}' (create Data with Data::new(&model))",
        data.regressor.nrows(),
        data.regressor.ncols(),
        shape.0,
        shape.1,
        model.name()
    );
    update_joint_poses(model, data, q);
    // The base accelerates upwards at −g: gravity then acts on every body for free.
    data.velocities[0] = Motion::ZERO;
    data.accelerations_gravity[0] = Motion::new(-model.gravity, Vector3::zeros());
    // Pairs of bodies on different branches couple through nothing.
    data.regressor.fill(0.0);

    // forward pass: placements, body velocities and accelerations (as RNEA), and each joint's
    // motion subspace in world coordinates
    for i in 1..nb {
        let parent = model.parents[i];
        let kind = model.kinds[i];
        let dofs = model.idx_v(i)..model.idx_v(i) + kind.nv();
        let pose = &data.joint_poses[i];
        let vi = pose.inv_act_motion(&data.velocities[parent]) + kind.motion(&v[dofs.clone()]);
        let ai = pose.inv_act_motion(&data.accelerations_gravity[parent])
            + kind.motion(&a[dofs.clone()])
            + kind.velocity_product(&vi, &v[dofs.clone()]);
        data.velocities[i] = vi;
        data.accelerations_gravity[i] = ai;
        data.placements[i] = data.placements[parent].compose(pose);
        for (k, dof) in dofs.enumerate() {
            data.world_subspaces[dof] = kind.world_subspace_column(&data.placements[i], k);
        }
    }

    // backward walk: body i's ten unit-parameter forces in world coordinates, paired with the
    // world motion subspace of each joint that carries it (Sⱼᵀ ʲX*ᵢ f = ⁰Sⱼ · ⁰X*ᵢ f): one
    // transform per force instead of one per force and ancestor
    for i in 1..nb {
        let pose = &data.placements[i];
        let forces = body_regressor(&data.velocities[i], &data.accelerations_gravity[i])
            .map(|f| pose.act_force(&f));
        let first_column = PARAMETERS_PER_BODY * (i - 1);
        let mut j = i;
        while j != 0 {
            let start = model.idx_v(j);
            for dof in start..start + model.kinds[j].nv() {
                let s = &data.world_subspaces[dof];
                debug_assert!(dof < data.regressor.nrows());
                debug_assert!(first_column + PARAMETERS_PER_BODY <= data.regressor.ncols());
                for (k, f) in forces.iter().enumerate() {
                    // SAFETY: dof < nv (Model::idx_v) and the body's ten columns lie below
                    // 10 (nbodies − 1) (i < nbodies): the regressor's shape, asserted above
                    unsafe {
                        *data.regressor.get_mut_unchecked(dof, first_column + k) = s.dot(f);
                    }
                }
            }
            j = model.parents[j];
        }
    }
    &data.regressor
}

/// The Newton–Euler force `I a + v ×* (I v)` (body frame) of a body moving with velocity `v`
/// and acceleration `a` (body frame, gravity included) for each unit parameter of
/// [`Inertia::from_dynamic_parameters`](crate::Inertia::from_dynamic_parameters): the body's 6 × 10 regressor, column by column.
/// Written out per parameter (the general product would multiply by the nine zeros of each
/// unit inertia): with v = (u, ω) and a = (α_l, α),
/// - mass: `(α_l + ω × u, 0)`;
/// - first moment along e: `(α × e + ω × (ω × e), e × α_l + ω × (e × u) + u × (ω × e))`;
/// - rotational entry E (symmetric unit matrix): `(0, E α + ω × (E ω))`.
#[inline]
fn body_regressor(v: &Motion, a: &Motion) -> [Force; PARAMETERS_PER_BODY] {
    let (u, w) = (&v.linear, &v.angular);
    let (al, aw) = (&a.linear, &a.angular);
    let zero = Vector3::zeros();
    let first_moment = |e: Vector3<f64>| {
        let we = w.cross(&e);
        Force::new(
            aw.cross(&e) + w.cross(&we),
            e.cross(al) + w.cross(&e.cross(u)) + u.cross(&we),
        )
    };
    // E x for E = e_r e_cᵀ + e_c e_rᵀ (r ≠ c) or e_r e_rᵀ
    let rotational = |r: usize, c: usize| {
        let apply = |x: &Vector3<f64>| {
            let mut y = Vector3::zeros();
            y[r] = x[c];
            y[c] = x[r];
            y
        };
        let ew = apply(w);
        Force::new(zero, apply(aw) + w.cross(&ew))
    };
    [
        Force::new(al + w.cross(u), zero),
        first_moment(Vector3::x()),
        first_moment(Vector3::y()),
        first_moment(Vector3::z()),
        rotational(0, 0),
        rotational(0, 1),
        rotational(1, 1),
        rotational(0, 2),
        rotational(1, 2),
        rotational(2, 2),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::Inertia;

    /// The written-out unit-parameter forces equal `I a + v ×* (I v)` of the unit inertias.
    #[test]
    fn body_regressor_is_newton_euler_of_unit_inertias() {
        let v = Motion::new(Vector3::new(0.3, -1.2, 0.7), Vector3::new(-0.4, 0.9, 1.6));
        let a = Motion::new(Vector3::new(2.0, 0.5, -9.8), Vector3::new(0.1, -0.7, 0.3));
        for (k, got) in body_regressor(&v, &a).iter().enumerate() {
            let mut p = [0.0; PARAMETERS_PER_BODY];
            p[k] = 1.0;
            let inertia = Inertia::from_dynamic_parameters(&p);
            let want = inertia.mul_motion(&a) + v.cross_force(&inertia.mul_motion(&v));
            let err = (got.to_vector6() - want.to_vector6()).norm();
            assert!(err < 1e-14, "parameter {k}: {err:e}");
        }
    }
}
