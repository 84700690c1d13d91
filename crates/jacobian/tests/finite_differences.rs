//! J against central finite differences of forward kinematics (position and orientation), J̇
//! against finite differences of J along q̇, and J̇q̇ against J̇·q̇ and against rbd-core's body
//! accelerations, for every frame of random chains and trees (revolute, continuous, prismatic
//! and fixed joints, random axes and origins).
//!
//! Tolerances. Central differences with step h = 1e-6 have truncation error ≈ h²/6 · |f'''|
//! (≈ 1e-11 for these ≤ 5 m robots) and rounding error ≈ ε |f| / h (≈ 1e-9): the FD
//! comparisons use 1e-7 · max(1, ‖ref‖∞), far below the O(0.1) a wrong column or sign gives.
//! Exact identities (no differencing) use 1e-12.

use faer::Mat;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use rbd_core::{
    Data, Model, forward_kinematics, forward_kinematics_acceleration, forward_kinematics_velocity,
    frame_placement,
};
use rbd_jacobian::{
    ReferenceFrame, frame_bias_acceleration, frame_jacobian, frame_jacobian_time_derivative,
};
use rbd_test_support::Rng;
use rbd_test_support::random_robot::{random_state, seeded_robot, urdf};

const H: f64 = 1e-6;
const FD_TOLERANCE: f64 = 1e-7;
const EXACT_TOLERANCE: f64 = 1e-12;
const FRAMES: [ReferenceFrame; 3] = [
    ReferenceFrame::World,
    ReferenceFrame::LocalWorldAligned,
    ReferenceFrame::Local,
];

fn load(seed: u64, n: usize, tree: bool) -> Model {
    let links = seeded_robot(seed, n, tree);
    let text = urdf(&links);
    let model = Model::from_urdf_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(model.nv(), n);
    assert_eq!(model.frames().len(), links.len() + 1);
    model
}

fn assert_close(what: &str, got: f64, expected: f64, scale: f64, tolerance: f64) {
    let err = (got - expected).abs();
    assert!(
        err <= tolerance * scale.max(1.0),
        "{what}: got {got}, expected {expected} (error {err:e}, scale {scale:e})"
    );
}

fn max_abs(m: &Mat<f64>) -> f64 {
    (0..m.ncols())
        .flat_map(|c| (0..m.nrows()).map(move |r| (r, c)))
        .fold(0.0, |a, (r, c)| a.max(m[(r, c)].abs()))
}

fn check_jacobian_against_fk(seed: u64, n: usize, tree: bool) {
    let model = load(seed, n, tree);
    let mut data = Data::new(&model);
    let (q, _) = random_state(&model, &mut Rng::new(seed ^ 1));
    // NaN to start with and reused for every frame: a column the call does not write (a zero
    // column of a joint that does not support the frame) would show
    let mut jacobian = Mat::<f64>::from_fn(6, n, |_, _| f64::NAN);
    for frame in 0..model.frames().len() {
        forward_kinematics(&model, &mut data, &q);
        let pose = frame_placement(&model, &data, frame);
        // column j by central differences: ṗ and ω with Ṙ Rᵀ = [ω]×
        let mut fd = Mat::<f64>::zeros(6, n); // [ṗ; ω] (LocalWorldAligned)
        for j in 0..n {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[j] += H;
            qm[j] -= H;
            forward_kinematics(&model, &mut data, &qp);
            let plus = frame_placement(&model, &data, frame);
            forward_kinematics(&model, &mut data, &qm);
            let minus = frame_placement(&model, &data, frame);
            let p_dot = (plus.translation - minus.translation) / (2.0 * H);
            let w: Matrix3<f64> =
                (plus.rotation - minus.rotation) / (2.0 * H) * pose.rotation.transpose();
            let omega = Vector3::new(
                w[(2, 1)] - w[(1, 2)],
                w[(0, 2)] - w[(2, 0)],
                w[(1, 0)] - w[(0, 1)],
            ) / 2.0;
            for r in 0..3 {
                fd[(r, j)] = p_dot[r];
                fd[(r + 3, j)] = omega[r];
            }
        }
        forward_kinematics(&model, &mut data, &q);
        let scale = max_abs(&fd);
        for reference in FRAMES {
            frame_jacobian(&model, &data, frame, reference, jacobian.as_mut()).unwrap();
            for j in 0..n {
                let p_dot = Vector3::new(fd[(0, j)], fd[(1, j)], fd[(2, j)]);
                let omega = Vector3::new(fd[(3, j)], fd[(4, j)], fd[(5, j)]);
                // the definitions of the three reference frames
                let (lin, ang) = match reference {
                    ReferenceFrame::LocalWorldAligned => (p_dot, omega),
                    ReferenceFrame::World => (p_dot + pose.translation.cross(&omega), omega),
                    ReferenceFrame::Local => (
                        pose.rotation.transpose() * p_dot,
                        pose.rotation.transpose() * omega,
                    ),
                };
                for r in 0..3 {
                    let what = format!("frame {frame} {reference:?} J[{r}, {j}]");
                    assert_close(&what, jacobian[(r, j)], lin[r], scale, FD_TOLERANCE);
                    let what = format!("frame {frame} {reference:?} J[{}, {j}]", r + 3);
                    assert_close(&what, jacobian[(r + 3, j)], ang[r], scale, FD_TOLERANCE);
                }
            }
        }
    }
}

fn check_derivative_against_fd(seed: u64, n: usize, tree: bool) {
    let model = load(seed, n, tree);
    let mut data = Data::new(&model);
    let (q, v) = random_state(&model, &mut Rng::new(seed ^ 2));
    let qp: Vec<f64> = q.iter().zip(&v).map(|(q, v)| q + H * v).collect();
    let qm: Vec<f64> = q.iter().zip(&v).map(|(q, v)| q - H * v).collect();
    let (mut jp, mut jm, mut dj) = (
        Mat::<f64>::zeros(6, n),
        Mat::<f64>::zeros(6, n),
        Mat::<f64>::zeros(6, n),
    );
    for frame in 0..model.frames().len() {
        for reference in FRAMES {
            forward_kinematics(&model, &mut data, &qp);
            frame_jacobian(&model, &data, frame, reference, jp.as_mut()).unwrap();
            forward_kinematics(&model, &mut data, &qm);
            frame_jacobian(&model, &data, frame, reference, jm.as_mut()).unwrap();
            let fd = (&jp - &jm) * (1.0 / (2.0 * H));
            forward_kinematics_velocity(&model, &mut data, &q, &v);
            frame_jacobian_time_derivative(&model, &data, frame, reference, dj.as_mut()).unwrap();
            let scale = max_abs(&fd);
            for c in 0..n {
                for r in 0..6 {
                    let what = format!("frame {frame} {reference:?} dJ[{r}, {c}]");
                    assert_close(&what, dj[(r, c)], fd[(r, c)], scale, FD_TOLERANCE);
                }
            }
        }
    }
}

fn check_bias_acceleration(seed: u64, n: usize, tree: bool) {
    let model = load(seed, n, tree);
    let mut data = Data::new(&model);
    let (q, v) = random_state(&model, &mut Rng::new(seed ^ 3));
    let mut dj = Mat::<f64>::zeros(6, n);
    let mut jacobian = Mat::<f64>::zeros(6, n);
    let zero = vec![0.0; n];
    // body accelerations at q̈ = 0 from rbd-core: an independent route to the same quantity
    forward_kinematics_acceleration(&model, &mut data, &q, &v, &zero);
    for (frame, f) in model.frames().iter().enumerate() {
        let bias = frame_bias_acceleration(&model, &data, frame)
            .unwrap()
            .to_array();
        // (1) J̇q̇ = J̇ · q̇ with J̇ in LocalWorldAligned
        frame_jacobian_time_derivative(
            &model,
            &data,
            frame,
            ReferenceFrame::LocalWorldAligned,
            dj.as_mut(),
        )
        .unwrap();
        let product: Vec<f64> = (0..6)
            .map(|r| (0..n).map(|c| dj[(r, c)] * v[c]).sum())
            .collect();
        // (2) classical acceleration of the frame origin from the body's spatial acceleration:
        // frame coordinates a_f = ᶠX_b a_b, v_f = ᶠX_b v_b; p̈ = R (a_f,lin + ω_f × v_f,lin)
        let a_f = f.placement.inv_act_motion(&data.accelerations[f.body]);
        let v_f = f.placement.inv_act_motion(&data.velocities[f.body]);
        let rotation = frame_placement(&model, &data, frame).rotation;
        let classical = rotation * (a_f.linear + v_f.angular.cross(&v_f.linear));
        let angular = rotation * a_f.angular;
        let independent = [
            classical.x,
            classical.y,
            classical.z,
            angular.x,
            angular.y,
            angular.z,
        ];
        // rounding in a sum scales with the sum of the absolute terms
        let dj_terms: f64 = (0..6)
            .map(|r| (0..n).map(|c| (dj[(r, c)] * v[c]).abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let scale = bias.iter().fold(dj_terms, |m, x| m.max(x.abs()));
        for r in 0..6 {
            assert_close(
                &format!("frame {frame} J̇q̇[{r}] vs J̇·q̇"),
                bias[r],
                product[r],
                scale,
                EXACT_TOLERANCE,
            );
            assert_close(
                &format!("frame {frame} J̇q̇[{r}] vs classical acceleration"),
                bias[r],
                independent[r],
                scale,
                EXACT_TOLERANCE,
            );
        }
        // and J q̇ is the frame velocity rbd-core propagated (LocalWorldAligned)
        frame_jacobian(
            &model,
            &data,
            frame,
            ReferenceFrame::LocalWorldAligned,
            jacobian.as_mut(),
        )
        .unwrap();
        let lin = rotation * v_f.linear;
        let ang = rotation * v_f.angular;
        let velocity = [lin.x, lin.y, lin.z, ang.x, ang.y, ang.z];
        for r in 0..6 {
            let jv: f64 = (0..n).map(|c| jacobian[(r, c)] * v[c]).sum();
            let terms: f64 = (0..n).map(|c| (jacobian[(r, c)] * v[c]).abs()).sum();
            assert_close(
                &format!("frame {frame} (J q̇)[{r}]"),
                jv,
                velocity[r],
                terms,
                EXACT_TOLERANCE,
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn jacobian_matches_finite_differences_of_fk(seed in any::<u64>(), n in 1usize..=8, tree in any::<bool>()) {
        check_jacobian_against_fk(seed, n, tree);
    }

    #[test]
    fn derivative_matches_finite_differences_of_jacobian(seed in any::<u64>(), n in 1usize..=8, tree in any::<bool>()) {
        check_derivative_against_fd(seed, n, tree);
    }

    #[test]
    fn bias_acceleration_is_dj_times_v_and_classical_acceleration(seed in any::<u64>(), n in 1usize..=8, tree in any::<bool>()) {
        check_bias_acceleration(seed, n, tree);
    }
}

/// The generator makes what it claims: trees branch, fixed joints appear, every kind occurs.
#[test]
fn generator_covers_trees_fixed_joints_and_every_kind() {
    let (mut branching, mut fixed, mut kinds) = (false, false, [false; 3]);
    for seed in 0..40 {
        let links = seeded_robot(seed, 6, true);
        let model = Model::from_urdf_str(&urdf(&links)).unwrap();
        branching |= model.bodies().any(|i| model.parent(i) + 1 != i);
        fixed |= links.iter().any(|l| !l.is_movable());
        for j in model.joints() {
            kinds[j.kind as usize] = true;
        }
    }
    assert!(branching && fixed && kinds.iter().all(|&k| k));
}

/// rbd-core folds each URDF axis into the joint placement; an axis near −z once lost
/// orthonormality there (‖RᵀR − I‖ ≈ 2e-12), which made `J q̇` and the body velocities disagree.
#[test]
fn axes_near_minus_z_keep_placements_orthonormal() {
    let urdf = r#"<robot name="r"><link name="a"/><link name="b"><inertial><mass value="1"/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
        <joint name="j" type="continuous"><parent link="a"/><child link="b"/>
        <origin xyz="0.3 0.1 0.2"/><axis xyz="0.01 0.002 -1"/></joint></robot>"#;
    let model = Model::from_urdf_str(urdf).unwrap();
    let r = model.joint_placement(1).rotation;
    let defect = (r.transpose() * r - Matrix3::identity()).norm();
    assert!(defect < 1e-14, "‖RᵀR − I‖ = {defect:e}");
}
