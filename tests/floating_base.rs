//! Floating bases (a free-flyer root joint, nq = nv + 1) on random chains and trees and on the
//! shipped Solo-12 and TALOS: the physics identities with Ṁ and ∂V/∂q taken by finite
//! differences on the configuration manifold (q ⊕ h v), the Jacobian by finite differences on
//! it, `integrate`/`difference` inverse to each other, the loader's `floating` root joint and
//! its refusals. Pinocchio's values are checked in tests/reference.rs and
//! crates/jacobian/tests/fixtures.rs.

mod common;

use common::random_robot::floating_model_and_state;
use common::{assert_close, mat_rows};
use proptest::prelude::*;
use rbd_core::{
    ArticulatedSolver, Data, JointKind, LoadOptions, Model, ShiftedSolver, aba, cholesky,
    coriolis_matrix, crba, difference, forward_dynamics_cholesky, forward_kinematics,
    frame_placement, gravity_torque, integrate, kinetic_energy, nonlinear_effects,
    potential_energy, rnea,
};

fn floating(file: &str) -> Model {
    let options = LoadOptions::default().with_floating_base(true);
    Model::from_urdf_file_with(common::robot_path(file), options).expect("robot loads")
}

fn step(model: &Model, q: &[f64], v: &[f64], h: f64) -> Vec<f64> {
    let mut out = vec![0.0; model.nq()];
    integrate(model, q, v, h, &mut out);
    out
}

fn unit(n: usize, k: usize) -> Vec<f64> {
    let mut e = vec![0.0; n];
    e[k] = 1.0;
    e
}

fn check_identities(model: &Model, q: &[f64], v: &[f64], a: &[f64]) {
    let n = model.nv();
    assert_eq!(model.nq(), n + 1);
    let mut data = Data::new(model);
    let m = crba(model, &mut data, q).clone();
    for i in 0..n {
        for j in 0..n {
            assert_eq!(m[(i, j)], m[(j, i)], "M symmetric at ({i}, {j})");
        }
    }
    let mut l = faer::Mat::zeros(n, n);
    cholesky::factor(m.as_ref(), &mut l).expect("M positive definite");

    let nle = nonlinear_effects(model, &mut data, q, v).to_vec();
    let tau = rnea(model, &mut data, q, v, a).to_vec();
    let ma_n: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| m[(i, j)] * a[j]).sum::<f64>() + nle[i])
        .collect();
    assert_close("rnea = M a + N", &tau, &ma_n, 1e-10);
    let ddq = aba(model, &mut data, q, v, &tau).expect("M SPD").to_vec();
    assert_close("aba(rnea(a)) = a", &ddq, a, 1e-8);
    let chol = forward_dynamics_cholesky(model, &mut data, q, v, &tau).expect("M SPD");
    assert_close("aba = crba + cholesky", &ddq, chol, 1e-8);
    // the O(n) products with M and M⁻¹ (the resolution's operator): the free flyer's 6×6
    // pivot block and the rotors
    let mut solver = ArticulatedSolver::new(model);
    solver.factor(model, &mut data, q).expect("M SPD");
    let mut ma = vec![0.0; n];
    solver.apply(model, a, &mut ma);
    let want: Vec<f64> = ma_n.iter().zip(&nle).map(|(x, y)| x - y).collect();
    assert_close("articulated solver: M a", &ma, &want, 1e-10);
    solver.solve_in_place(model, &mut ma);
    assert_close("articulated solver: M⁻¹(M a) = a", &ma, a, 1e-8);
    // (M² + μ²I)⁻¹x by the complex-shifted recursion (damped torque's weight)
    let mu = 0.7;
    let mut shifted = ShiftedSolver::new(model);
    shifted.factor(model, &solver, mu);
    let mut squared = faer::Mat::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            squared[(i, j)] = (0..n).map(|k| m[(i, k)] * m[(k, j)]).sum::<f64>();
        }
        squared[(i, i)] += mu * mu;
    }
    let mut ls = faer::Mat::zeros(n, n);
    cholesky::factor(squared.as_ref(), &mut ls).expect("M² + μ²I positive definite");
    let mut want = a.to_vec();
    cholesky::solve_in_place(&ls, &mut want);
    let mut got = a.to_vec();
    shifted.solve_squared_in_place(model, &mut got);
    assert_close("shifted solver: (M² + μ²I)⁻¹ a", &got, &want, 1e-8);

    let g = gravity_torque(model, &mut data, q).to_vec();
    let c = coriolis_matrix(model, &mut data, q, v).clone();
    let cv_g: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| c[(i, j)] * v[j]).sum::<f64>() + g[i])
        .collect();
    assert_close("C v + g = N", &cv_g, &nle, 1e-10);

    // Ṁ − 2C skew, Ṁ by a central difference along the manifold curve q ⊕ t v
    let h = 1e-6;
    let m_plus = crba(model, &mut data, &step(model, q, v, h)).clone();
    let m_minus = crba(model, &mut data, &step(model, q, v, -h)).clone();
    let mut skew_sum = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let mdot = |i: usize, j: usize| (m_plus[(i, j)] - m_minus[(i, j)]) / (2.0 * h);
            skew_sum.push(mdot(i, j) - 2.0 * c[(i, j)] + mdot(j, i) - 2.0 * c[(j, i)]);
        }
    }
    let c_norm = mat_rows(c.as_ref())
        .iter()
        .fold(1.0f64, |a, x| a.max(x.abs()));
    assert_close("Ṁ − 2C skew", &skew_sum, &vec![0.0; n * n], 1e-6 * c_norm);

    let vmv: f64 = (0..n)
        .map(|i| (0..n).map(|j| v[i] * m[(i, j)] * v[j]).sum::<f64>())
        .sum();
    let ke = kinetic_energy(model, &mut data, q, v);
    assert_close("kinetic energy", &[ke], &[0.5 * vmv], 1e-10);

    // g = ∂V/∂q on the manifold: the derivative of V along q ⊕ h e_k
    let grad: Vec<f64> = (0..n)
        .map(|k| {
            let e = unit(n, k);
            (potential_energy(model, &mut data, &step(model, q, &e, h))
                - potential_energy(model, &mut data, &step(model, q, &e, -h)))
                / (2.0 * h)
        })
        .collect();
    assert_close("g = dV/dq", &g, &grad, 1e-6);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn identities_hold_on_random_floating_trees((model, q, v, a) in floating_model_and_state(1..10, true)) {
        check_identities(&model, &q, &v, &a);
    }

    #[test]
    fn identities_hold_on_random_floating_chains((model, q, v, a) in floating_model_and_state(1..6, false)) {
        check_identities(&model, &q, &v, &a);
    }

    /// `difference` inverts `integrate`, and `integrate` keeps the quaternion on the sphere.
    #[test]
    fn integrate_and_difference_are_inverse((model, q, v, _a) in floating_model_and_state(1..5, true), dt in -3.0..3.0f64) {
        let q1 = step(&model, &q, &v, dt);
        let norm = q1[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
        prop_assert!((norm - 1.0).abs() < 1e-14);
        let mut dv = vec![0.0; model.nv()];
        difference(&model, &q, &q1, &mut dv);
        // the logarithm returns the rotation of angle ≤ π: compare where the turn is below π
        let turn = dt.abs() * (v[3] * v[3] + v[4] * v[4] + v[5] * v[5]).sqrt();
        if turn < 3.1 {
            let expected: Vec<f64> = v.iter().map(|x| x * dt).collect();
            assert_close("difference(q, q ⊕ v dt) = v dt", &dv, &expected, 1e-9);
        }
        let back = step(&model, &q, &dv, 1.0);
        let mut zero = vec![0.0; model.nv()];
        difference(&model, &q1, &back, &mut zero);
        assert_close("q ⊕ (q1 ⊖ q) = q1", &zero, &vec![0.0; model.nv()], 1e-9);
    }
}

#[test]
fn identities_hold_on_the_quadruped_and_the_humanoid() {
    for file in ["solo12.urdf", "talos_reduced.urdf"] {
        let mut model = floating(file);
        let n = model.nv();
        let mut q = model.neutral();
        q[..3].copy_from_slice(&[0.3, -0.2, 0.9]);
        let quat = [0.2, -0.4, 0.1, 0.9];
        let norm = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
        for k in 0..4 {
            q[3 + k] = quat[k] / norm;
        }
        for (k, x) in q[7..].iter_mut().enumerate() {
            *x = 0.3 * ((k as f64) * 0.7).sin();
        }
        let v: Vec<f64> = (0..n).map(|i| 0.9 - 0.11 * i as f64).collect();
        let a: Vec<f64> = (0..n).map(|i| -0.4 + 0.07 * i as f64).collect();
        check_identities(&model, &q, &v, &a);
        let armature: Vec<f64> = (0..n).map(|k| if k < 6 { 0.0 } else { 0.02 }).collect();
        model.set_armature(&armature).unwrap();
        check_identities(&model, &q, &v, &a);
    }
}

/// The LocalWorldAligned Jacobian's linear rows are the velocity of the frame origin along
/// q ⊕ t v (a finite difference on the manifold), for every foot of the quadruped.
#[test]
fn jacobian_is_the_derivative_along_the_manifold() {
    use faer::Mat;
    use rbd_jacobian::{ReferenceFrame, frame_id, frame_jacobian};
    let model = floating("solo12.urdf");
    let n = model.nv();
    let mut data = Data::new(&model);
    let mut q = model.neutral();
    q[3..7].copy_from_slice(&[0.5, 0.5, -0.5, 0.5]);
    for (k, x) in q[7..].iter_mut().enumerate() {
        *x = 0.4 * ((k as f64) * 1.3).cos();
    }
    let v: Vec<f64> = (0..n).map(|i| 1.1 - 0.13 * i as f64).collect();
    for foot in ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"] {
        let frame = frame_id(&model, foot).unwrap();
        forward_kinematics(&model, &mut data, &q);
        let mut j = Mat::<f64>::zeros(6, n);
        frame_jacobian(
            &model,
            &data,
            frame,
            ReferenceFrame::LocalWorldAligned,
            j.as_mut(),
        )
        .unwrap();
        let jv: Vec<f64> = (0..3)
            .map(|r| (0..n).map(|c| j[(r, c)] * v[c]).sum())
            .collect();
        let h = 1e-6;
        let mut position = |s: f64| {
            forward_kinematics(&model, &mut data, &step(&model, &q, &v, s));
            frame_placement(&model, &data, frame).translation
        };
        let fd = (position(h) - position(-h)) / (2.0 * h);
        assert_close(foot, &jv, fd.as_slice(), 1e-7);
    }
}

#[test]
fn a_floating_root_joint_in_the_urdf_is_a_floating_base() {
    let text = std::fs::read_to_string(common::robot_path("solo12.urdf")).unwrap();
    let with_world = text.replacen(
        "<link name=\"base_link\">",
        "<link name=\"world\"/><joint name=\"base_free\" type=\"floating\"><parent link=\"world\"/>\
         <child link=\"base_link\"/></joint><link name=\"base_link\">",
        1,
    );
    let from_urdf = Model::from_urdf_str(&with_world).unwrap();
    let from_option = floating("solo12.urdf");
    assert!(from_urdf.has_floating_base());
    assert_eq!(from_urdf.joint_kind(1), JointKind::FreeFlyer);
    assert_eq!(from_urdf.joints()[0].name, "base_free");
    assert_eq!((from_urdf.nq(), from_urdf.nv()), (19, 18));
    let mut q = from_option.neutral();
    q[..7].copy_from_slice(&[0.1, 0.2, 0.3, 0.0, 0.6, 0.0, 0.8]);
    let v: Vec<f64> = (0..18).map(|i| 0.1 * i as f64 - 0.5).collect();
    let a: Vec<f64> = (0..18).map(|i| 0.3 - 0.05 * i as f64).collect();
    let tau_option = rnea(&from_option, &mut Data::new(&from_option), &q, &v, &a).to_vec();
    let tau_urdf = rnea(&from_urdf, &mut Data::new(&from_urdf), &q, &v, &a).to_vec();
    assert_close("same dynamics", &tau_urdf, &tau_option, 1e-12);

    // a floating joint plus the option, or a second moving joint on the root, is refused
    let options = LoadOptions::default().with_floating_base(true);
    let err = Model::from_urdf_str_with(&with_world, options)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("base_free") && err.contains("floating base already"),
        "{err}"
    );
    let two = with_world.replacen(
        "<link name=\"world\"/>",
        "<link name=\"world\"/><link name=\"pole\"><inertial><mass value=\"1\"/>\
         <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\
         <joint name=\"pole_joint\" type=\"continuous\"><parent link=\"world\"/><child link=\"pole\"/></joint>",
        1,
    );
    let err = Model::from_urdf_str(&two).unwrap_err().to_string();
    assert!(
        err.contains("base_free") && err.contains("another moving joint"),
        "{err}"
    );
}

#[test]
fn configurations_are_checked_with_their_own_length_and_quaternion() {
    let model = floating("solo12.urdf");
    let mut q = model.neutral();
    assert_eq!(q[..7], [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    model.check_configuration("q", &q).unwrap();
    let err = model
        .check_configuration("q", &q[..18])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("expected 19") && err.contains("quaternion"),
        "{err}"
    );
    q[3..7].fill(0.0);
    let err = model.check_configuration("q", &q).unwrap_err().to_string();
    assert!(err.contains("root_joint") && err.contains("zero"), "{err}");
    let mut v = vec![0.0; 18];
    v[4] = f64::NAN;
    let err = model.check_vector("v", &v).unwrap_err().to_string();
    assert!(err.contains("root_joint[4]"), "{err}");
}
