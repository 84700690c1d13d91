//! What the tests of this crate share: models and seeded batches of states.

#![allow(dead_code)]

use rbd_core::{LoadOptions, Model};
use rbd_test_support::Rng;
use rbd_test_support::fixtures::{robot, robot_path};
use rbd_test_support::random_robot::{random_state, seeded_robot, urdf};

/// The models every function is checked on: a 7-DOF arm, a random tree with prismatic and
/// fixed joints, and a floating-base quadruped (nq = nv + 1).
pub fn models() -> Vec<Model> {
    let tree =
        Model::from_urdf_str(&urdf(&seeded_robot(5, 9, true))).expect("generated URDF loads");
    let solo = Model::from_urdf_file_with(
        robot_path("solo12.urdf"),
        LoadOptions::default().with_floating_base(true),
    )
    .expect("solo12 loads");
    vec![robot("panda_arm.urdf"), tree, solo]
}

/// B states of `model`, row-major: q (B × nq), v and a (B × nv), all drawn from `seed`. On a
/// floating base q is the neutral configuration integrated along a random velocity (a unit
/// quaternion).
pub fn states(model: &Model, b: usize, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut rng = Rng::new(seed);
    let (mut q, mut v, mut a) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..b {
        if model.has_floating_base() {
            let step: Vec<f64> = (0..model.nv()).map(|_| rng.uniform(-2.0, 2.0)).collect();
            let mut qi = vec![0.0; model.nq()];
            rbd_core::integrate(model, &model.neutral(), &step, 1.0, &mut qi);
            q.extend(qi);
            v.extend((0..model.nv()).map(|_| rng.uniform(-2.0, 2.0)));
        } else {
            let (qi, vi) = random_state(model, &mut rng);
            q.extend(qi);
            v.extend(vi);
        }
        a.extend((0..model.nv()).map(|_| rng.uniform(-2.0, 2.0)));
    }
    (q, v, a)
}
