//! Centroidal momentum: the spatial momentum of the moving bodies about their centre of mass,
//! h_g, the centroidal momentum matrix A_g with h_g = A_g v (Orin & Goswami; Pinocchio's
//! `computeCentroidalMomentum`, `ccrba`) and its time derivative Ȧ_g with ḣ_g = A_g a + Ȧ_g v
//! (Pinocchio's `dccrba`). Everything is `[linear; angular]`, the angular part about the
//! centre of mass, world axes (kg·m/s, kg·m²/s). Writes `data.centroidal_momentum`,
//! `data.centroidal_matrix`, `data.centroidal_matrix_dot` and `data.com`; allocates nothing.
//!
//! The recursion is CRBA's in world coordinates (RBDA §6.2): with `⁰Iᶜⱼ` the composite inertia
//! of the subtree body j roots, about the world origin, and `⁰sⱼₖ` a column of joint j's
//! motion subspace in world coordinates, column `k` of the momentum matrix about the world
//! origin is `⁰Iᶜⱼ ⁰sⱼₖ` (the momentum of the subtree when that coordinate moves at unit
//! speed); moving the moment from the origin to the centre of mass c gives A_g
//! (`n_c = n_o − c × f`). Its derivative takes `d⁰Iᶜⱼ/dt = Σ (vᵢ ×* Iᵢ − Iᵢ vᵢ ×)` over the
//! subtree (a massless inertia: the mass does not change) and `d⁰sⱼₖ/dt = vⱼ × ⁰sⱼₖ` (S is
//! constant in the body frame, [`crate::joint`]); moving to the moving centre of mass adds
//! `−ċ × f`.

use faer::Mat;
use nalgebra::{Matrix3, Vector3, Vector6};

use crate::data::{Data, check_inputs};
use crate::kinematics::{forward_kinematics, forward_kinematics_velocity};
use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion, skew};

/// `1 / M`, with 0 for a model without mass (its centre of mass is then the origin).
#[inline]
fn inverse_mass(model: &Model) -> f64 {
    let mass = model.total_mass();
    if mass > 0.0 { 1.0 / mass } else { 0.0 }
}

/// The centroidal momentum h_g (6, `[linear; angular about the CoM]`, world axes, kg·m/s and
/// kg·m²/s) at (`q`, `v`), Pinocchio's `computeCentroidalMomentum`. Also writes `data.com`.
/// Runs forward kinematics to velocities. Panics if `data` or an input does not fit `model`.
pub fn centroidal_momentum(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Vector6<f64> {
    check_inputs("centroidal_momentum", model, data, Some(q), &[("v", v)]);
    forward_kinematics_velocity(model, data, q, v);
    // every body's momentum moved to the world origin, and the first moments for c
    let (mut momentum, mut first_moment) = (Force::ZERO, Vector3::zeros());
    for i in model.bodies() {
        let (inertia, pose) = (&model.inertias[i], &data.placements[i]);
        momentum += pose.act_force(&inertia.mul_motion(&data.velocities[i]));
        first_moment += pose.rotation * inertia.first_moment + pose.translation * inertia.mass;
    }
    data.com = first_moment * inverse_mass(model);
    let about_com = about(&momentum, &data.com);
    data.centroidal_momentum = about_com.to_vector6();
    data.centroidal_momentum
}

/// The centroidal momentum matrix A_g (6 × nv, linear rows first, moment about the CoM,
/// world axes; Pinocchio's `ccrba`) at `q`: h_g = A_g v for every v. Also writes `data.com`
/// and `data.world_composite_inertias` (the subtrees' inertias, world frame). Runs forward
/// kinematics. Panics if `data` or `q` does not fit `model`.
pub fn centroidal_momentum_matrix<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
) -> &'d Mat<f64> {
    check_inputs("centroidal_momentum_matrix", model, data, Some(q), &[]);
    forward_kinematics(model, data, q);
    // forward pass: every body's world inertia, and the centre of mass from their first moments
    let first_moment = world_inertias(model, data);
    let c = first_moment * inverse_mass(model);
    // backward pass: the subtree's momentum per unit speed of each coordinate, its moment
    // about the centre of mass; then the subtree joins its parent's
    for i in model.bodies().rev() {
        let kind = model.kinds[i];
        for k in 0..kind.nv() {
            let s = kind.world_subspace_column(&data.placements[i], k);
            let f = data.world_composite_inertias[i].mul_motion(&s);
            write_column(
                &mut data.centroidal_matrix,
                model.idx_v(i) + k,
                &about(&f, &c),
            );
        }
        let (parent, child) = (model.parents[i], data.world_composite_inertias[i]);
        data.world_composite_inertias[parent] += child;
    }
    data.com = c;
    &data.centroidal_matrix
}

/// The centroidal momentum matrix A_g and its time derivative Ȧ_g (both 6 × nv, as
/// [`centroidal_momentum_matrix`]; Pinocchio's `dccrba`) at (`q`, `v`), so that
/// ḣ_g = A_g a + Ȧ_g v. Writes `data.centroidal_matrix`, `data.centroidal_matrix_dot`,
/// `data.centroidal_momentum` (h_g = A_g v), `data.com` and `data.com_velocity`; returns Ȧ_g.
/// Runs forward kinematics to velocities. Panics if `data` or an input does not fit `model`.
pub fn centroidal_momentum_matrix_dot<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
) -> &'d Mat<f64> {
    check_inputs(
        "centroidal_momentum_matrix_dot",
        model,
        data,
        Some(q),
        &[("v", v)],
    );
    forward_kinematics_velocity(model, data, q, v);
    world_inertias(model, data);
    // forward pass: each body's world velocity and the rate of its world inertia
    data.world_composite_inertia_rates[0] = Inertia::ZERO;
    for i in model.bodies() {
        let velocity = data.placements[i].act_motion(&data.velocities[i]);
        data.world_velocities[i] = velocity;
        data.world_composite_inertia_rates[i] =
            inertia_rate(&data.world_composite_inertias[i], &velocity);
    }
    // backward pass: A's and Ȧ's columns about the world origin from the complete subtree,
    // then the subtree (inertia and its rate) joins its parent's
    for i in model.bodies().rev() {
        let kind = model.kinds[i];
        let (inertia, rate) = (
            data.world_composite_inertias[i],
            data.world_composite_inertia_rates[i],
        );
        let velocity = data.world_velocities[i];
        for k in 0..kind.nv() {
            let s = kind.world_subspace_column(&data.placements[i], k);
            let dof = model.idx_v(i) + k;
            write_column(&mut data.centroidal_matrix, dof, &inertia.mul_motion(&s));
            // d(Iᶜ s)/dt = İᶜ s + Iᶜ (v × s)
            let ds = velocity.cross_motion(&s);
            let df = rate.mul_motion(&s) + inertia.mul_motion(&ds);
            write_column(&mut data.centroidal_matrix_dot, dof, &df);
        }
        let parent = model.parents[i];
        data.world_composite_inertias[parent] += inertia;
        data.world_composite_inertia_rates[parent] += rate;
    }
    let inverse = inverse_mass(model);
    let c = data.world_composite_inertias[0].first_moment * inverse;
    // the subtree of everything: ḣ = Σ m ċᵢ = M ċ
    let c_dot = data.world_composite_inertia_rates[0].first_moment * inverse;
    // about the (moving) centre of mass: n_c = n_o − c × f, ṅ_c = ṅ_o − c × ḟ − ċ × f
    for dof in 0..model.nv() {
        let f = read_column(&data.centroidal_matrix, dof);
        let df = read_column(&data.centroidal_matrix_dot, dof);
        let mut moved = about(&df, &c);
        moved.angular -= c_dot.cross(&f.linear);
        write_column(&mut data.centroidal_matrix_dot, dof, &moved);
        write_column(&mut data.centroidal_matrix, dof, &about(&f, &c));
    }
    data.com = c;
    data.com_velocity = c_dot;
    data.centroidal_momentum = times(&data.centroidal_matrix, v);
    &data.centroidal_matrix_dot
}

/// Every body's inertia in world coordinates (about the world origin), into
/// `data.world_composite_inertias` (entry 0, the base, zero), from the placements; returns the
/// sum of their first moments (kg·m, world frame).
fn world_inertias(model: &Model, data: &mut Data) -> Vector3<f64> {
    data.world_composite_inertias[0] = Inertia::ZERO;
    let mut first_moment = Vector3::zeros();
    for i in model.bodies() {
        let inertia = model.inertias[i].transformed_by(&data.placements[i]);
        first_moment += inertia.first_moment;
        data.world_composite_inertias[i] = inertia;
    }
    first_moment
}

/// `dI/dt = v ×* I − I v×` of an inertia `inertia` moving with spatial velocity `v = (u, w)`
/// (both in the same coordinates): the massless inertia with first moment `m u + w × h` and
/// rotational part `[w]× J − J [w]× − (h uᵀ + u hᵀ) + 2 (u·h) 1` (the blocks of the 6×6
/// product, written with `[a]×[b]× = b aᵀ − (a·b) 1`).
fn inertia_rate(inertia: &Inertia, v: &Motion) -> Inertia {
    let (u, w) = (&v.linear, &v.angular);
    let (h, j) = (&inertia.first_moment, &inertia.rotational);
    let wx = skew(w);
    let rotational = wx * j - j * wx - (h * u.transpose() + u * h.transpose())
        + Matrix3::identity() * (2.0 * u.dot(h));
    Inertia {
        mass: 0.0,
        first_moment: u * inertia.mass + w.cross(h),
        rotational,
    }
}

/// Force `f` (moment about the world origin) with its moment taken about point `c` instead.
#[inline]
fn about(f: &Force, c: &Vector3<f64>) -> Force {
    Force::new(f.linear, f.angular - c.cross(&f.linear))
}

/// Column `dof` of a 6 × nv matrix as a force.
#[inline]
fn read_column(m: &Mat<f64>, dof: usize) -> Force {
    Force::new(
        Vector3::new(m[(0, dof)], m[(1, dof)], m[(2, dof)]),
        Vector3::new(m[(3, dof)], m[(4, dof)], m[(5, dof)]),
    )
}

/// Writes force `f` as column `dof` of a 6 × nv matrix (`[linear; angular]` rows): one
/// contiguous column (faer is column-major).
#[inline]
fn write_column(m: &mut Mat<f64>, dof: usize, f: &Force) {
    let (l, a) = (&f.linear, &f.angular);
    m.col_as_slice_mut(dof)[..6].copy_from_slice(&[l.x, l.y, l.z, a.x, a.y, a.z]);
}

/// `m v` for a 6 × nv matrix.
fn times(m: &Mat<f64>, v: &[f64]) -> Vector6<f64> {
    let mut out = Vector6::zeros();
    for (dof, x) in v[..m.ncols()].iter().enumerate() {
        for r in 0..6 {
            out[r] += m[(r, dof)] * x;
        }
    }
    out
}
