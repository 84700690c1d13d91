//! RK4 on the configuration manifold ([`Rk4::step_on`]): a floating-base robot tumbling with no
//! gravity and no joint torques keeps its spatial momentum and its energy, the quaternion stays
//! unit, the error falls with the fourth power of the step, and on a fixed base the step is the
//! classical one bit for bit.

use rbd_core::{
    Data, Force, LoadOptions, Model, aba, difference, forward_kinematics_velocity, kinetic_energy,
};
use rbd_sim::Rk4;

fn solo12() -> Model {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/solo12.urdf");
    let options = LoadOptions::default().with_floating_base(true);
    let mut model = Model::from_urdf_file_with(path, options).unwrap();
    model.set_gravity(nalgebra::Vector3::zeros());
    model
}

fn start(model: &Model) -> (Vec<f64>, Vec<f64>) {
    let mut q = model.neutral();
    let quat = [0.3, -0.5, 0.2, 0.8];
    let norm = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
    for k in 0..4 {
        q[3 + k] = quat[k] / norm;
    }
    for (k, x) in q[7..].iter_mut().enumerate() {
        *x = 0.5 * (k as f64 * 0.9).sin();
    }
    let v: Vec<f64> = (0..model.nv())
        .map(|i| 1.5 * ((i as f64) * 1.7).cos())
        .collect();
    (q, v)
}

/// Total spatial momentum in world coordinates (about the world origin).
fn momentum(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Force {
    forward_kinematics_velocity(model, data, q, v);
    let mut total = Force::ZERO;
    for i in model.bodies() {
        let body = model.inertia(i).mul_motion(&data.velocities[i]);
        total += data.placements[i].act_force(&body);
    }
    total
}

fn simulate(model: &Model, dt: f64, duration: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut q, mut v) = start(model);
    let mut data = Data::new(model);
    let mut rk4 = Rk4::for_model(model);
    let tau = vec![0.0; model.nv()];
    let steps = (duration / dt).round() as usize;
    for k in 0..steps {
        rk4.step_on(model, k as f64 * dt, dt, &mut q, &mut v, |_, q, v, out| {
            out.copy_from_slice(aba(model, &mut data, q, v, &tau).unwrap());
        });
    }
    (q, v)
}

#[test]
fn a_free_quadruped_keeps_its_momentum_and_energy() {
    let model = solo12();
    let mut data = Data::new(&model);
    let (q0, v0) = start(&model);
    let h0 = momentum(&model, &mut data, &q0, &v0);
    let e0 = kinetic_energy(&model, &mut data, &q0, &v0);
    let (q, v) = simulate(&model, 1e-3, 1.0);
    let h = momentum(&model, &mut data, &q, &v);
    let e = kinetic_energy(&model, &mut data, &q, &v);
    let drift = (h.to_vector6() - h0.to_vector6()).norm() / h0.to_vector6().norm();
    assert!(drift < 1e-8, "momentum drift {drift:e}");
    assert!(((e - e0) / e0).abs() < 1e-8, "energy {e0} → {e}");
    let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!((norm - 1.0).abs() < 1e-14, "|quat| = {norm}");
    // the base really turned and moved: not a test that cannot fail
    let mut moved = vec![0.0; model.nv()];
    difference(&model, &q0, &q, &mut moved);
    assert!(moved[3..6].iter().map(|x| x * x).sum::<f64>().sqrt() > 0.1);
}

#[test]
fn the_manifold_step_has_order_four() {
    let model = solo12();
    let (reference, _) = simulate(&model, 1.0 / 1600.0, 0.5);
    let error = |dt: f64| {
        let (q, _) = simulate(&model, dt, 0.5);
        let mut d = vec![0.0; model.nv()];
        difference(&model, &reference, &q, &mut d);
        d.iter().fold(0.0f64, |m, x| m.max(x.abs()))
    };
    let (e1, e2) = (error(1.0 / 50.0), error(1.0 / 100.0));
    let order = (e1 / e2).log2();
    assert!(
        (order - 4.0).abs() < 0.3,
        "observed order {order} ({e1:e}, {e2:e})"
    );
}

#[test]
fn on_a_fixed_base_the_manifold_step_is_the_classical_one() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/iiwa.urdf");
    let model = Model::from_urdf_file(path).unwrap();
    let n = model.nv();
    let mut data = Data::new(&model);
    let tau = vec![1.0; n];
    let (mut q1, mut v1) = (vec![0.3; n], vec![-0.2; n]);
    let (mut q2, mut v2) = (q1.clone(), v1.clone());
    let (mut a, mut b) = (Rk4::new(n), Rk4::for_model(&model));
    for k in 0..50 {
        let t = k as f64 * 1e-3;
        a.step(t, 1e-3, &mut q1, &mut v1, |_, q, v, out| {
            out.copy_from_slice(aba(&model, &mut data, q, v, &tau).unwrap());
        });
        b.step_on(&model, t, 1e-3, &mut q2, &mut v2, |_, q, v, out| {
            out.copy_from_slice(aba(&model, &mut data, q, v, &tau).unwrap());
        });
    }
    assert_eq!((q1, v1), (q2, v2));
}
