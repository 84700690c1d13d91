//! The plant: RK4 on ABA forward dynamics keeps energy in free motion and converges with
//! order four on the paper's arm.

use rbd_core::{Data, Model, aba, kinetic_energy, potential_energy};
use rbd_sim::Rk4;

fn planar3() -> Model {
    Model::from_urdf_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../robots/planar3.urdf"
    ))
    .unwrap()
}

/// Free motion (τ = 0) of `model` from (q0, v0) for `duration` s at step `dt`.
fn free_motion(
    model: &Model,
    q0: &[f64],
    v0: &[f64],
    duration: f64,
    dt: f64,
) -> (Vec<f64>, Vec<f64>) {
    let mut data = Data::new(model);
    let mut rk4 = Rk4::new(model.nv());
    let (mut q, mut v) = (q0.to_vec(), v0.to_vec());
    let zero = vec![0.0; model.nv()];
    let steps = (duration / dt).round() as usize;
    for k in 0..steps {
        rk4.step(k as f64 * dt, dt, &mut q, &mut v, |_, q, v, out| {
            out.copy_from_slice(
                aba(model, &mut data, q, v, &zero).expect("every body has inertia"),
            );
        });
    }
    (q, v)
}

#[test]
fn free_motion_keeps_energy() {
    // in the plane without gravity, and tumbling under gravity (in the plane)
    for gravity in [[0.0, 0.0, -9.81], [0.0, -9.81, 0.0]] {
        let mut model = planar3();
        model.set_gravity(gravity.into());
        let mut data = Data::new(&model);
        let (q0, v0) = ([0.3, -0.8, 1.1], [1.0, -0.5, 2.0]);
        let energy = |data: &mut Data, q: &[f64], v: &[f64]| {
            kinetic_energy(&model, data, q, v) + potential_energy(&model, data, q)
        };
        let e0 = energy(&mut data, &q0, &v0);
        let (q, v) = free_motion(&model, &q0, &v0, 2.0, 1e-3);
        let e1 = energy(&mut data, &q, &v);
        let scale = kinetic_energy(&model, &mut data, &q0, &v0).max(1.0);
        assert!(
            (e1 - e0).abs() < 1e-7 * scale,
            "gravity {gravity:?}: energy {e0} → {e1}"
        );
        assert!((q[0] - q0[0]).abs() > 0.1, "the arm moved");
    }
}

#[test]
fn rk4_converges_with_order_four_on_the_arm() {
    let model = planar3();
    let (q0, v0) = ([0.3, -0.8, 1.1], [1.0, -0.5, 2.0]);
    let (reference, _) = free_motion(&model, &q0, &v0, 1.0, 1e-4);
    let error = |dt: f64| {
        let (q, _) = free_motion(&model, &q0, &v0, 1.0, dt);
        q.iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let (e1, e2) = (error(0.02), error(0.01));
    let order = (e1 / e2).log2();
    assert!(
        (order - 4.0).abs() < 0.3,
        "observed order {order} ({e1:e}, {e2:e})"
    );
}
