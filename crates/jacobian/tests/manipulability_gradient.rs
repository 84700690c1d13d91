//! `ManipulabilityGradient` against central differences of `manipulability` (w = √det(J Jᵀ)
//! of the same rows, formed independently by the LU determinant of `rbd_jacobian::minors`),
//! on the 7-DOF iiwa (position and full-pose rows) and on random chains and trees.
//!
//! Tolerance: central differences with h = 1e-6 err by ≈ h² |w'''| + ε|w|/h ≈ 1e-10 on
//! these sub-metre arms; the comparison uses 1e-6 · max(1e-3, ‖∇w‖∞) relative, far below the
//! O(1) relative error of a wrong term (a missing factor w, a transposed A, a wrong row).

use rbd_core::{Data, Model, forward_kinematics};
use rbd_jacobian::{ManipulabilityGradient, Task, TaskRow, manipulability};
use rbd_test_support::Rng;
use rbd_test_support::fixtures::robot;
use rbd_test_support::random_robot::{random_state, seeded_robot, urdf};

const H: f64 = 1e-6;

fn w_of(model: &Model, frame: &str, rows: &[TaskRow], q: &[f64]) -> f64 {
    let mut data = Data::new(model);
    let mut task = Task::new(model, frame, rows).unwrap();
    forward_kinematics(model, &mut data, q);
    manipulability(task.jacobian(model, &data).unwrap()).unwrap()
}

fn check(model: &Model, frame: &str, rows: &[TaskRow], q: &[f64]) -> f64 {
    let mut grad = ManipulabilityGradient::new(model, frame, rows).unwrap();
    let w = grad.compute(model, q).unwrap();
    let w_ref = w_of(model, frame, rows, q);
    assert!(
        (w - w_ref).abs() <= 1e-9 * w_ref.max(1e-3),
        "{frame} {rows:?}: w = {w}, √det = {w_ref}"
    );
    let g = grad.gradient().to_vec();
    let scale = g.iter().fold(0.0f64, |a, x| a.max(x.abs())).max(1e-3);
    for i in 0..q.len() {
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[i] += H;
        qm[i] -= H;
        let fd = (w_of(model, frame, rows, &qp) - w_of(model, frame, rows, &qm)) / (2.0 * H);
        assert!(
            (g[i] - fd).abs() <= 1e-6 * scale,
            "{frame} {rows:?} joint {i}: ∂w/∂q = {}, central difference {fd}",
            g[i]
        );
    }
    scale
}

#[test]
fn iiwa_position_and_pose_rows_match_central_differences() {
    let model = robot("iiwa.urdf");
    let mut rng = Rng::new(12);
    for _ in 0..5 {
        let (q, _) = random_state(&model, &mut rng);
        let q: Vec<f64> = q.iter().map(|x| 0.6 * x).collect();
        let s = check(&model, "lbr_iiwa_link_7", &TaskRow::ALL[..3], &q);
        assert!(s > 1e-3, "a gradient this small tests nothing: {s}");
        check(&model, "lbr_iiwa_link_7", &TaskRow::ALL, &q);
        check(
            &model,
            "lbr_iiwa_link_7",
            &[TaskRow::LinearX, TaskRow::AngularZ],
            &q,
        );
    }
}

#[test]
fn random_chains_and_trees_match_central_differences() {
    let mut checked = 0;
    for seed in 0..12u64 {
        let tree = seed % 2 == 1;
        let n = 4 + (seed as usize % 5);
        let links = seeded_robot(seed, n, tree);
        let model = Model::from_urdf_str(&urdf(&links)).unwrap();
        let (q, _) = random_state(&model, &mut Rng::new(seed ^ 7));
        let last = format!("l{}", links.len());
        for rows in [&TaskRow::ALL[..2], &TaskRow::ALL[..3], &TaskRow::ALL[1..5]] {
            // a frame moved by fewer joints than rows (a short branch of a tree) has w ≡ 0,
            // where √det only measures round-off: nothing to differentiate
            if w_of(&model, &last, rows, &q) > 1e-4 {
                check(&model, &last, rows, &q);
                checked += 1;
            }
        }
    }
    assert!(checked >= 20, "only {checked} regular cases");
}

#[test]
fn singular_jacobian_gives_zero_and_bad_input_is_an_error() {
    let model = robot("iiwa.urdf");
    let mut grad = ManipulabilityGradient::new(&model, "lbr_iiwa_link_7", &TaskRow::ALL).unwrap();
    // stretched out along z: the pose Jacobian loses rank
    let w = grad.compute(&model, &[0.0; 7]).unwrap();
    assert!(w < 1e-6, "w = {w} at the stretched pose");
    assert!(grad.gradient().iter().all(|g| g.is_finite()));
    assert!(grad.compute(&model, &[0.0; 6]).is_err());
    assert!(grad.compute(&model, &[f64::NAN; 7]).is_err());
    assert!(ManipulabilityGradient::new(&model, "no_such_link", &TaskRow::ALL).is_err());
    assert!(ManipulabilityGradient::new(&model, "lbr_iiwa_link_7", &[]).is_err());
}
