//! A counting global allocator proves that the dynamics algorithms allocate nothing once
//! `Data::new` has sized the buffers.

mod common;

use rbd_core::{
    Data, Model, aba, coriolis_matrix, crba, forward_dynamics_cholesky, forward_kinematics,
    forward_kinematics_acceleration, forward_kinematics_velocity, frame_placement, gravity_torque,
    kinetic_energy, nonlinear_effects, potential_energy, rnea,
};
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
    for file in ["panda_arm.urdf", "panda.urdf", "planar3.urdf"] {
        let model = Model::from_urdf_file(common::robot_path(file)).unwrap();
        let mut data = Data::new(&model);
        let n = model.nv();
        let q: Vec<f64> = (0..n).map(|i| 0.1 * i as f64).collect();
        let v: Vec<f64> = (0..n).map(|i| 0.5 - 0.1 * i as f64).collect();
        let a: Vec<f64> = (0..n).map(|i| 0.2 * i as f64 - 0.3).collect();
        let ee = model.frames().len() - 1;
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
    }
}
