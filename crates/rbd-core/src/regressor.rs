//! The joint-torque regressor Y(q, v, a): the nv × 10·(nbodies − 1) matrix with
//! `τ = Y(q, v, a) π + armature · a` for the inertial parameters π of the moving bodies
//! (Pinocchio's `computeJointTorqueRegressor`, which has no armature column either). RNEA is
//! linear in the inertias: each body's Newton–Euler force `I a + v ×* I v` is linear in its
//! ten parameters, and so is every joint torque the force reaches. Writes `data.regressor`;
//! allocates nothing.
//!
//! **Parameters.** Per moving body `i` (columns `10 (i − 1)..10 i`), in the order of
//! Pinocchio's `Inertia::toDynamicParameters` ([`Inertia::to_dynamic_parameters`]):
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
//! accelerations (gravity as the base accelerating at −g, as RNEA); each body's ten unit-
//! parameter forces; backward walk: each force moved to every ancestor and projected on its
//! joint's velocity coordinates.

use faer::Mat;
use nalgebra::{Matrix3, Vector3};

use crate::data::{Data, check_inputs};
use crate::joint_poses::update_joint_poses;
use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion};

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
/// torque without the rotors' `armature · a`. Runs the joint poses; writes `data.regressor`
/// and the body velocities and accelerations (`data.velocities`,
/// `data.accelerations_gravity`, body frames). Panics if `data` or an input does not fit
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
    update_joint_poses(model, data, q);
    let nb = model.nbodies();
    // The base accelerates upwards at −g: gravity then acts on every body for free.
    data.velocities[0] = Motion::ZERO;
    data.accelerations_gravity[0] = Motion::new(-model.gravity, Vector3::zeros());
    // Pairs of bodies on different branches couple through nothing.
    data.regressor.fill(0.0);

    // forward pass: body velocities and accelerations, as RNEA
    for i in 1..nb {
        let parent = model.parents[i];
        let kind = model.kinds[i];
        let dofs = model.idx_v(i)..model.idx_v(i) + kind.nv();
        let pose = &data.joint_poses[i];
        let vi = pose.inv_act_motion(&data.velocities[parent]) + kind.motion(&v[dofs.clone()]);
        let ai = pose.inv_act_motion(&data.accelerations_gravity[parent])
            + kind.motion(&a[dofs.clone()])
            + kind.velocity_product(&vi, &v[dofs]);
        data.velocities[i] = vi;
        data.accelerations_gravity[i] = ai;
    }

    // backward walk: body i's ten unit-parameter forces, projected on each ancestor's joint
    for i in 1..nb {
        let mut forces = body_regressor(&data.velocities[i], &data.accelerations_gravity[i]);
        let first_column = PARAMETERS_PER_BODY * (i - 1);
        let mut j = i;
        loop {
            let kind = model.kinds[j];
            for r in 0..kind.nv() {
                let row = model.idx_v(j) + r;
                for (k, f) in forces.iter().enumerate() {
                    data.regressor[(row, first_column + k)] = kind.project_row(f, r);
                }
            }
            let parent = model.parents[j];
            if parent == 0 {
                break;
            }
            // the forces as the parent's joint sees them
            let pose = &data.joint_poses[j];
            for f in forces.iter_mut() {
                *f = pose.act_force(f);
            }
            j = parent;
        }
    }
    &data.regressor
}

/// The Newton–Euler force `I a + v ×* (I v)` (body frame) of a body moving with velocity `v`
/// and acceleration `a` (body frame, gravity included) for each unit parameter of
/// [`Inertia::from_dynamic_parameters`]: the body's 6 × 10 regressor, column by column.
#[inline]
fn body_regressor(v: &Motion, a: &Motion) -> [Force; PARAMETERS_PER_BODY] {
    std::array::from_fn(|k| {
        let inertia = unit_inertia(k);
        inertia.mul_motion(a) + v.cross_force(&inertia.mul_motion(v))
    })
}

/// The inertia whose parameter `k` is 1 and the others 0.
#[inline]
fn unit_inertia(k: usize) -> Inertia {
    const UNIT: [(usize, usize); 6] = [(0, 0), (0, 1), (1, 1), (0, 2), (1, 2), (2, 2)];
    let mut inertia = Inertia::ZERO;
    match k {
        0 => inertia.mass = 1.0,
        1..=3 => inertia.first_moment[k - 1] = 1.0,
        _ => {
            let (r, c) = UNIT[k - 4];
            let mut rotational = Matrix3::zeros();
            rotational[(r, c)] = 1.0;
            rotational[(c, r)] = 1.0;
            inertia.rotational = rotational;
        }
    }
    inertia
}
