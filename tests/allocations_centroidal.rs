//! A counting global allocator proves that the centre-of-mass, centroidal-momentum and
//! regressor algorithms allocate nothing once `Data::new` has sized the buffers, on fixed and
//! floating bases (with armature).

mod common;

use rbd_core::{
    Data, LoadOptions, Model, center_of_mass, center_of_mass_jacobian, center_of_mass_motion,
    center_of_mass_velocity, centroidal_momentum, centroidal_momentum_matrix,
    centroidal_momentum_matrix_dot, dynamic_parameters, joint_torque_regressor,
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
fn centroidal_algorithms_allocate_nothing() {
    for (file, floating) in [
        ("panda_arm.urdf", false),
        ("panda.urdf", false),
        ("solo12.urdf", true),
        ("talos_reduced.urdf", true),
    ] {
        let options = LoadOptions::default().with_floating_base(floating);
        let mut model = Model::from_urdf_file_with(common::robot_path(file), options).unwrap();
        model.set_armature(&vec![0.01; model.nv()]).unwrap();
        let mut data = Data::new(&model);
        let n = model.nv();
        let mut q = model.neutral();
        // past the floating base's position and quaternion, if any
        let base = if floating { 7 } else { 0 };
        for (i, x) in q.iter_mut().enumerate().skip(base) {
            *x = 0.1 * i as f64;
        }
        let v: Vec<f64> = (0..n).map(|i| 0.5 - 0.1 * i as f64).collect();
        let a: Vec<f64> = (0..n).map(|i| 0.2 * i as f64 - 0.3).collect();
        let mut parameters = vec![0.0; 10 * (model.nbodies() - 1)];
        let mut check = |name: &str, f: &mut dyn FnMut(&mut Data)| {
            let (count, ()) = allocations_in(|| f(&mut data));
            assert_eq!(count, 0, "{file}: {name} allocated {count} times");
        };
        check("center_of_mass", &mut |d| {
            std::hint::black_box(center_of_mass(&model, d, &q));
        });
        check("center_of_mass_velocity", &mut |d| {
            std::hint::black_box(center_of_mass_velocity(&model, d, &q, &v));
        });
        check("center_of_mass_motion", &mut |d| {
            std::hint::black_box(center_of_mass_motion(&model, d, &q, &v, &a));
        });
        check("center_of_mass_jacobian", &mut |d| {
            center_of_mass_jacobian(&model, d, &q);
        });
        check("centroidal_momentum", &mut |d| {
            std::hint::black_box(centroidal_momentum(&model, d, &q, &v));
        });
        check("centroidal_momentum_matrix", &mut |d| {
            centroidal_momentum_matrix(&model, d, &q);
        });
        check("centroidal_momentum_matrix_dot", &mut |d| {
            centroidal_momentum_matrix_dot(&model, d, &q, &v);
        });
        check("joint_torque_regressor", &mut |d| {
            joint_torque_regressor(&model, d, &q, &v, &a);
        });
        check("dynamic_parameters", &mut |_| {
            dynamic_parameters(&model, &mut parameters);
        });
    }
}
