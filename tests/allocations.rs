//! A counting global allocator proves that the dynamics algorithms allocate nothing once
//! `Data::new` has sized the buffers, on fixed and floating bases and on trees with joint blocks
//! (planar joints, floating joints below links; with armature), and so do `integrate`,
//! `difference`, their Jacobians, the Euler step's linearisation, the O(n) articulated and
//! shifted solvers, one kinematics pass shared by M, N and the factorisation
//! (`StateKinematics`) and the RK4 step on the manifold.

mod common;

use rbd_core::{
    ApplicationPoint, ArticulatedSolver, Data, Force, JointKind, LoadOptions, Model, ShiftedSolver,
    StateKinematics, aba, aba_with_forces, add_world_wrench, coriolis_matrix, crba, difference,
    difference_jacobians, forward_dynamics_cholesky, forward_kinematics,
    forward_kinematics_acceleration, forward_kinematics_velocity, frame_placement, gravity_torque,
    integrate, integrate_jacobians, kinetic_energy, minverse, nonlinear_effects,
    nonlinear_effects_with_forces, potential_energy, rnea, rnea_with_forces,
};
use rbd_sim::Rk4;
use rbd_sim::alloc_count::{CountingAllocator, allocations_in};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn the_counter_sees_allocations() {
    // The proof below means something only if the counter counts.
    assert!(allocations_in(|| drop(std::hint::black_box(vec![1.0f64; 8]))).0 >= 1);
}

#[test]
fn dynamics_allocate_nothing() {
    for (path, floating) in [
        (common::robot_path("panda_arm.urdf"), false),
        (common::robot_path("panda.urdf"), false),
        (common::robot_path("planar3.urdf"), false),
        (common::robot_path("solo12.urdf"), true),
        (common::robot_path("talos_reduced.urdf"), true),
        // joint blocks below links: a planar base under an arm, a free body and a planar puck
        (common::fixture_path("urdf/planar_base_arm.urdf"), false),
        (common::fixture_path("urdf/arm_floating_body.urdf"), false),
    ] {
        let file = path.file_name().unwrap().to_string_lossy().into_owned();
        let options = LoadOptions::default().with_floating_base(floating);
        let mut model = Model::from_urdf_file_with(&path, options).unwrap();
        model.set_armature(&vec![0.01; model.nv()]).unwrap();
        let mut data = Data::new(&model);
        let n = model.nv();
        // every one-coordinate joint off zero, the joint blocks at their neutral placement
        // turned a little (a planar joint's θ, a free flyer's quaternion)
        let mut q = model.neutral();
        for i in model.bodies() {
            let start = model.idx_q(i);
            match model.joint_kind(i) {
                JointKind::FreeFlyer => {
                    q[start..start + 7].copy_from_slice(&[0.1, -0.2, 0.3, 0.0, 0.6, 0.0, 0.8])
                }
                JointKind::Planar => q[start..start + 4].copy_from_slice(&[0.2, 0.1, 0.8, 0.6]),
                _ => q[start] = 0.1 * i as f64,
            }
        }
        let mut q_next = vec![0.0; model.nq()];
        let mut dq = vec![0.0; n];
        let v: Vec<f64> = (0..n).map(|i| 0.5 - 0.1 * i as f64).collect();
        let a: Vec<f64> = (0..n).map(|i| 0.2 * i as f64 - 0.3).collect();
        let ee = model.frames().len() - 1;
        let mut fext: Vec<Force> = (0..model.joints().len())
            .map(|j| Force::new([1.0, -2.0, 0.5 * j as f64].into(), [0.3, 0.1, -0.2].into()))
            .collect();
        let mut check = |name: &str, f: &mut dyn FnMut(&mut Data)| {
            let (count, ()) = allocations_in(|| f(&mut data));
            assert_eq!(count, 0, "{file}: {name} allocated {count} times");
        };
        check("forward_kinematics", &mut |d| {
            forward_kinematics(&model, d, &q)
        });
        check("forward_kinematics_velocity", &mut |d| {
            forward_kinematics_velocity(&model, d, &q, &v)
        });
        check("forward_kinematics_acceleration", &mut |d| {
            forward_kinematics_acceleration(&model, d, &q, &v, &a)
        });
        check("frame_placement", &mut |d| {
            std::hint::black_box(frame_placement(&model, d, ee));
        });
        check("rnea", &mut |d| {
            rnea(&model, d, &q, &v, &a);
        });
        check("nonlinear_effects", &mut |d| {
            nonlinear_effects(&model, d, &q, &v);
        });
        check("gravity_torque", &mut |d| {
            gravity_torque(&model, d, &q);
        });
        check("crba", &mut |d| {
            crba(&model, d, &q);
        });
        check("aba", &mut |d| {
            aba(&model, d, &q, &v, &a).unwrap();
        });
        check("minverse", &mut |d| {
            minverse(&model, d, &q).unwrap();
        });
        check("rnea_with_forces", &mut |d| {
            rnea_with_forces(&model, d, &q, &v, &a, &fext);
        });
        check("nonlinear_effects_with_forces", &mut |d| {
            nonlinear_effects_with_forces(&model, d, &q, &v, &fext);
        });
        check("aba_with_forces", &mut |d| {
            aba_with_forces(&model, d, &q, &v, &a, &fext).unwrap();
        });
        check("add_world_wrench", &mut |d| {
            forward_kinematics(&model, d, &q);
            let (force, torque) = ([1.0, 2.0, 3.0].into(), [0.0, 0.5, 0.0].into());
            let at = ApplicationPoint::InFrame([0.1, 0.0, 0.2].into());
            add_world_wrench(&model, d, &mut fext, ee, &force, &torque, at);
        });
        check("forward_dynamics_cholesky", &mut |d| {
            forward_dynamics_cholesky(&model, d, &q, &v, &a).unwrap();
        });
        check("coriolis_matrix", &mut |d| {
            coriolis_matrix(&model, d, &q, &v);
        });
        check("energies", &mut |d| {
            std::hint::black_box(
                kinetic_energy(&model, d, &q, &v) + potential_energy(&model, d, &q),
            );
        });
        check("integrate, difference", &mut |_| {
            integrate(&model, &q, &v, 0.01, &mut q_next);
            difference(&model, &q, &q_next, &mut dq);
        });
        let (mut jac_a, mut jac_b) = (faer::Mat::zeros(n, n), faer::Mat::zeros(n, n));
        let mut euler = rbd_core::EulerStep::new(&model, 0.01);
        check("EulerStep::linearize", &mut |d| {
            euler.linearize(&model, d, &q, &v, &a, None).unwrap();
            euler.linearize(&model, d, &q, &v, &a, Some(&fext)).unwrap();
        });
        check("integrate_jacobians, difference_jacobians", &mut |_| {
            integrate_jacobians(&model, &q, &v, 0.01, jac_a.as_mut(), jac_b.as_mut());
            difference_jacobians(&model, &q, &q_next, jac_a.as_mut(), jac_b.as_mut());
        });
        let mut solver = ArticulatedSolver::new(&model);
        let mut shifted = ShiftedSolver::new(&model);
        let mut x = a.clone();
        let mut mx = vec![0.0; n];
        check("ArticulatedSolver, ShiftedSolver", &mut |d| {
            solver.factor(&model, d, &q).unwrap();
            solver.solve_in_place(&model, &mut x);
            solver.apply(&model, &x, &mut mx);
            shifted.factor(&model, &solver, 0.5);
            shifted.solve_squared_in_place(&model, &mut x);
        });
        check(
            "StateKinematics: M, N, N with forces, the factorisation",
            &mut |d| {
                let mut kinematics = StateKinematics::new(&model, d, &q, &v);
                kinematics.nonlinear_effects();
                kinematics.nonlinear_effects_with_forces(&fext);
                kinematics.crba();
                kinematics.factor(&mut solver).unwrap();
            },
        );
        let mut rk4 = Rk4::for_model(&model);
        let (mut q1, mut v1) = (q.clone(), v.clone());
        let tau = vec![0.0; n];
        check("Rk4::step_on with ABA", &mut |d| {
            rk4.step_on(&model, 0.0, 1e-3, &mut q1, &mut v1, |_, q, v, out| {
                out.copy_from_slice(aba(&model, d, q, v, &tau).unwrap());
            });
        });
    }
}

#[test]
fn the_mimic_reduction_allocates_nothing() {
    let model = Model::from_urdf_file(common::robot_path("panda.urdf")).unwrap();
    let mut reduction = rbd_core::MimicReduction::new(&model).unwrap();
    let mut data = Data::new(&model);
    let n = reduction.nv();
    assert_eq!(n, 8);
    let q: Vec<f64> = (0..n).map(|i| 0.1 * i as f64).collect();
    let v: Vec<f64> = (0..n).map(|i| 0.5 - 0.1 * i as f64).collect();
    let mut derivatives = rbd_core::MimicDerivatives::new(&model, &reduction);
    let mut check = |name: &str, f: &mut dyn FnMut(&mut rbd_core::MimicReduction, &mut Data)| {
        let (count, ()) = allocations_in(|| f(&mut reduction, &mut data));
        assert_eq!(count, 0, "mimic {name} allocated {count} times");
    };
    check("rnea", &mut |r, d| {
        r.rnea(&model, d, &q, &v, &v);
    });
    check("crba", &mut |r, d| {
        r.crba(&model, d, &q);
    });
    check("nonlinear_effects, gravity_torque", &mut |r, d| {
        r.nonlinear_effects(&model, d, &q, &v);
        r.gravity_torque(&model, d, &q);
    });
    check("forward_dynamics", &mut |r, d| {
        r.forward_dynamics(&model, d, &q, &v, &v).unwrap();
    });
    check("MimicDerivatives", &mut |r, d| {
        derivatives.rnea_derivatives(&model, r, d, &q, &v, &v);
        derivatives
            .aba_derivatives(&model, r, d, &q, &v, &v)
            .unwrap();
    });
}
