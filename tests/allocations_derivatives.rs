//! A counting global allocator proves that the analytical derivatives of the dynamics
//! (`rnea_derivatives`, `aba_derivatives`, with external forces, the gravity and static-torque
//! derivatives) allocate nothing once `Data::new` has sized the buffers, on fixed and floating
//! bases and on trees with joint blocks, with armature.

mod common;

use rbd_core::{
    Data, Force, JointKind, LoadOptions, Model, aba_derivatives, aba_derivatives_with_forces,
    gravity_derivatives, rnea_derivatives, rnea_derivatives_with_forces, static_torque_derivatives,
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
fn derivatives_allocate_nothing() {
    for (path, floating) in [
        (common::robot_path("panda_arm.urdf"), false),
        (common::robot_path("iiwa.urdf"), false),
        (common::robot_path("solo12.urdf"), true),
        (common::robot_path("talos_reduced.urdf"), true),
        (common::fixture_path("urdf/planar_base_arm.urdf"), false),
        (common::fixture_path("urdf/arm_floating_body.urdf"), false),
    ] {
        let file = path.file_name().unwrap().to_string_lossy().into_owned();
        let options = LoadOptions::default().with_floating_base(floating);
        let mut model = Model::from_urdf_file_with(&path, options).unwrap();
        model.set_armature(&vec![0.01; model.nv()]).unwrap();
        let mut data = Data::new(&model);
        let n = model.nv();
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
        let v: Vec<f64> = (0..n).map(|i| 0.5 - 0.1 * i as f64).collect();
        let a: Vec<f64> = (0..n).map(|i| 0.2 * i as f64 - 0.3).collect();
        let fext: Vec<Force> = (0..model.joints().len())
            .map(|j| Force::new([1.0, -2.0, 0.5 * j as f64].into(), [0.3, 0.1, -0.2].into()))
            .collect();
        let mut check = |name: &str, f: &mut dyn FnMut(&mut Data)| {
            let (count, ()) = allocations_in(|| f(&mut data));
            assert_eq!(count, 0, "{file}: {name} allocated {count} times");
        };
        check("rnea_derivatives", &mut |d| {
            rnea_derivatives(&model, d, &q, &v, &a)
        });
        check("rnea_derivatives_with_forces", &mut |d| {
            rnea_derivatives_with_forces(&model, d, &q, &v, &a, &fext)
        });
        check("gravity_derivatives", &mut |d| {
            gravity_derivatives(&model, d, &q)
        });
        check("static_torque_derivatives", &mut |d| {
            static_torque_derivatives(&model, d, &q, &fext)
        });
        check("aba_derivatives", &mut |d| {
            aba_derivatives(&model, d, &q, &v, &a).unwrap()
        });
        check("aba_derivatives_with_forces", &mut |d| {
            aba_derivatives_with_forces(&model, d, &q, &v, &a, &fext).unwrap()
        });
    }
}
