//! One kinematics pass shared by M, N, the articulated factorisation and the Jacobians
//! (`rbd_core::StateKinematics`): against Pinocchio 4.1 on every reference file (M, N, the
//! frame Jacobian and J̇q̇ of the same pass), bit for bit against the one-call algorithms on
//! random trees of every joint kind, the identities τ = M a + N and T = ½ vᵀ M v, and never a
//! stale pose: a `Data` reused for a new state (a coordinate of q or v changed in place by one
//! ulp) or for another model of the same sizes gives what a fresh `Data` gives.

mod common;

use common::random_robot::{mixed_model_and_state, model_and_state};
use common::*;
use proptest::prelude::*;
use rbd_core::{
    ArticulatedSolver, Data, Force, Model, StateKinematics, crba, kinetic_energy,
    nonlinear_effects, nonlinear_effects_with_forces, rnea,
};
use rbd_jacobian::{ReferenceFrame, frame_bias_acceleration, frame_jacobian};

/// The agreement with Pinocchio the project promises (tests/reference.rs).
const REL: f64 = 1e-9;

/// Bit patterns, so that `assert_eq!` compares bits (and −0.0 ≠ 0.0, NaN = NaN).
fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|x| x.to_bits()).collect()
}

fn matrix_bits(m: &faer::Mat<f64>) -> Vec<u64> {
    bits(&mat_rows(m.as_ref()))
}

/// Everything a control step reads from one pass at (q, v), with `fext` on every joint.
#[derive(Debug, PartialEq)]
struct Terms {
    mass: Vec<u64>,
    nle: Vec<u64>,
    nle_forces: Vec<u64>,
    /// M⁻¹ applied to a fixed vector through the articulated factorisation.
    solve: Vec<u64>,
    placements: Vec<u64>,
    velocities: Vec<u64>,
}

/// A force on each joint, different per joint.
fn forces(model: &Model) -> Vec<Force> {
    (0..model.joints().len())
        .map(|j| {
            let s = 0.3 + 0.1 * j as f64;
            Force::new([s, -2.0 * s, 0.5].into(), [0.1, s, -s].into())
        })
        .collect()
}

fn pose_bits(data: &Data) -> (Vec<u64>, Vec<u64>) {
    let placements = data
        .placements
        .iter()
        .flat_map(|p| p.rotation.iter().chain(p.translation.iter()).copied())
        .collect::<Vec<f64>>();
    let velocities = data
        .velocities
        .iter()
        .flat_map(|m| m.linear.iter().chain(m.angular.iter()).copied())
        .collect::<Vec<f64>>();
    (bits(&placements), bits(&velocities))
}

/// The terms through one `StateKinematics` on `data`.
fn shared(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Terms {
    let fext = forces(model);
    let mut solver = ArticulatedSolver::new(model);
    let mut kinematics = StateKinematics::new(model, data, q, v);
    let nle_forces = bits(kinematics.nonlinear_effects_with_forces(&fext));
    let nle = bits(kinematics.nonlinear_effects());
    let mass = matrix_bits(kinematics.crba());
    kinematics
        .factor(&mut solver)
        .expect("M is positive definite");
    let mut x: Vec<f64> = (0..model.nv()).map(|k| 1.0 - 0.3 * k as f64).collect();
    solver.solve_in_place(model, &mut x);
    let (placements, velocities) = pose_bits(kinematics.data());
    Terms {
        mass,
        nle,
        nle_forces,
        solve: bits(&x),
        placements,
        velocities,
    }
}

/// The same terms from the one-call algorithms, each computing its own joint poses.
fn separate(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Terms {
    let fext = forces(model);
    let mut solver = ArticulatedSolver::new(model);
    let nle_forces = bits(nonlinear_effects_with_forces(model, data, q, v, &fext));
    let nle = bits(nonlinear_effects(model, data, q, v));
    let mass = matrix_bits(crba(model, data, q));
    solver
        .factor(model, data, q)
        .expect("M is positive definite");
    let mut x: Vec<f64> = (0..model.nv()).map(|k| 1.0 - 0.3 * k as f64).collect();
    solver.solve_in_place(model, &mut x);
    rbd_core::forward_kinematics_velocity(model, data, q, v);
    let (placements, velocities) = pose_bits(data);
    Terms {
        mass,
        nle,
        nle_forces,
        solve: bits(&x),
        placements,
        velocities,
    }
}

#[test]
fn one_pass_matches_pinocchio_on_every_reference() {
    for name in REFERENCES {
        let reference = load_reference(name);
        let model = reference_model(&reference);
        let mut data = Data::new(&model);
        let ee = model
            .frame_index(&reference.ee_frame)
            .expect("ee frame exists");
        let mut jacobian = faer::Mat::zeros(6, model.nv());
        for (k, s) in reference.samples.iter().enumerate() {
            let at = |what: &str| format!("{name} sample {k}: {what}");
            let mut kinematics = StateKinematics::new(&model, &mut data, &s.q, &s.v);
            // the Jacobian and J̇q̇ first, then N and M: each reads the pass, none redoes it
            frame_jacobian(
                &model,
                kinematics.data(),
                ee,
                ReferenceFrame::LocalWorldAligned,
                jacobian.as_mut(),
            )
            .expect("frame exists");
            assert_close(
                &at("J (LocalWorldAligned)"),
                &mat_rows(jacobian.as_ref()),
                &nested(&s.j_lwa),
                REL,
            );
            let djv = frame_bias_acceleration(&model, kinematics.data(), ee).expect("frame");
            let djv: Vec<f64> = djv
                .linear
                .iter()
                .chain(djv.angular.iter())
                .copied()
                .collect();
            assert_close(&at("J̇q̇"), &djv, &s.djv_lwa, REL);
            assert_close(&at("nle"), kinematics.nonlinear_effects(), &s.nle, REL);
            let m = mat_rows(kinematics.crba().as_ref());
            assert_close(&at("crba"), &m, &nested(&s.m), REL);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// On trees of every joint kind (planar and floating joints anywhere), the pass gives the
    /// one-call algorithms' M, N (with and without forces), factorisation, placements and
    /// velocities bit for bit.
    #[test]
    fn one_pass_equals_the_one_call_algorithms_bit_for_bit(
        (model, q, v, _a) in mixed_model_and_state(1..9, true)
    ) {
        let shared = shared(&model, &mut Data::new(&model), &q, &v);
        let separate = separate(&model, &mut Data::new(&model), &q, &v);
        prop_assert_eq!(shared, separate);
    }

    /// τ = M a + N and T = ½ vᵀ M v from one pass, on random chains and trees of one-coordinate
    /// joints.
    #[test]
    fn one_pass_satisfies_the_dynamics_identities(
        (model, q, v, a) in model_and_state(1..12, true)
    ) {
        let mut data = Data::new(&model);
        let tau = rnea(&model, &mut data, &q, &v, &a).to_vec();
        let energy = kinetic_energy(&model, &mut data, &q, &v);
        let mut kinematics = StateKinematics::new(&model, &mut data, &q, &v);
        let nle = kinematics.nonlinear_effects().to_vec();
        let m = kinematics.crba();
        let n = model.nv();
        let scale = tau.iter().chain(&nle).fold(1.0f64, |s, x| s.max(x.abs()));
        for r in 0..n {
            let ma: f64 = (0..n).map(|c| m[(r, c)] * a[c]).sum();
            prop_assert!(
                (ma + nle[r] - tau[r]).abs() <= 1e-11 * scale,
                "row {}: M a + N = {} vs τ = {}", r, ma + nle[r], tau[r]
            );
            for c in 0..n {
                prop_assert_eq!(m[(r, c)].to_bits(), m[(c, r)].to_bits(), "M symmetric");
            }
        }
        let half_vmv: f64 = 0.5
            * (0..n)
                .map(|r| v[r] * (0..n).map(|c| m[(r, c)] * v[c]).sum::<f64>())
                .sum::<f64>();
        prop_assert!(
            (half_vmv - energy).abs() <= 1e-11 * energy.abs().max(1.0),
            "½ vᵀ M v = {} vs T = {}", half_vmv, energy
        );
    }
}

/// `x` moved to the next representable double above it.
fn next_up(x: f64) -> f64 {
    f64::from_bits(if x >= 0.0 {
        x.to_bits() + 1
    } else {
        x.to_bits() - 1
    })
}

/// A `Data` reused for a sequence of states, each a one-ulp change in place of one coordinate
/// of q or of v, gives what a fresh `Data` gives at every state. The test can fail: some of
/// the one-ulp changes move the results (checked), so a pass that kept the poses of the
/// previous state would be caught.
#[test]
fn a_reused_data_never_reads_the_previous_state() {
    for file in ["panda_arm.urdf", "iiwa.urdf", "solo12.urdf"] {
        let options = rbd_core::LoadOptions::default().with_floating_base(file == "solo12.urdf");
        let model = Model::from_urdf_file_with(robot_path(file), options).unwrap();
        let mut q = model.neutral();
        for (k, x) in q.iter_mut().enumerate() {
            // joint angles away from zero (the free flyer's quaternion stays the identity)
            if model.nq() == model.nv() || k >= 7 {
                *x = 0.4 + 0.37 * k as f64;
            }
        }
        let mut v: Vec<f64> = (0..model.nv()).map(|k| 1.3 - 0.41 * k as f64).collect();
        let mut data = Data::new(&model);
        let mut previous = shared(&model, &mut data, &q, &v);
        let mut moved = 0;
        for k in 0..model.nq() + model.nv() {
            // one coordinate one ulp up, in place, in the very vectors the last pass read
            if k < model.nq() {
                q[k] = next_up(q[k]);
            } else {
                v[k - model.nq()] = next_up(v[k - model.nq()]);
            }
            let reused = shared(&model, &mut data, &q, &v);
            let fresh = separate(&model, &mut Data::new(&model), &q, &v);
            assert_eq!(reused, fresh, "{file}: coordinate {k} one ulp up");
            moved += usize::from(fresh != previous);
            previous = reused;
        }
        assert!(
            moved > 0,
            "{file}: no one-ulp change moved a result; the test would not see stale poses"
        );
    }
}

/// One `Data` shared by two models of the same sizes (the Panda arm and the iiwa: 8 bodies,
/// 7 DOF): each pass is of its own model.
#[test]
fn a_data_shared_by_two_models_reads_each_ones_poses() {
    let panda = Model::from_urdf_file(robot_path("panda_arm.urdf")).unwrap();
    let iiwa = Model::from_urdf_file(robot_path("iiwa.urdf")).unwrap();
    assert!(
        Data::new(&panda).fits(&iiwa),
        "the two arms have the same sizes"
    );
    let q = [0.3, -0.5, 0.2, -1.9, 0.4, 1.2, -0.7];
    let v = [0.5, -1.0, 0.7, 1.2, -0.3, 0.9, 1.5];
    let mut data = Data::new(&panda);
    let panda_terms = shared(&panda, &mut data, &q, &v);
    let iiwa_terms = shared(&iiwa, &mut data, &q, &v);
    assert_eq!(iiwa_terms, separate(&iiwa, &mut Data::new(&iiwa), &q, &v));
    assert_ne!(iiwa_terms, panda_terms, "the arms differ");
    assert_eq!(
        shared(&panda, &mut data, &q, &v),
        separate(&panda, &mut Data::new(&panda), &q, &v)
    );
}

/// The control step's one pass: a controller stepping through states that differ by one ulp,
/// on one `Data` reused for all, gives bit for bit the torques of the same controller given a
/// fresh `Data` at every state, on the dense and the recursive path, with the secondary
/// objectives (whose manipulability gradient reads the step's placements).
#[test]
fn a_control_step_on_a_reused_data_reads_only_its_own_state() {
    use rbd_jacobian::{Task, TaskRow};
    use rbd_resolve::Strategy;
    use rbd_sim::secondary::{
        JointLimitObjective, PostureObjective, RestPosture, SecondaryObjectives, SecondarySpec,
    };
    use rbd_sim::{QuinticLine, ResolvePath, ResolvedAcceleration};

    let model = Model::from_urdf_file(robot_path("iiwa.urdf")).unwrap();
    let frame = "lbr_iiwa_link_7";
    let mut q = vec![0.3, 1.9, -0.4, -2.0, 0.5, 1.2, -0.7];
    let mut v = vec![0.5, -1.0, 0.7, 1.2, -0.3, 0.9, 1.5];
    let spec = SecondarySpec {
        joint_limits: Some(JointLimitObjective {
            gain: 100.0,
            margin: 0.1,
        }),
        posture: Some(PostureObjective {
            gain: 4.0,
            rest: RestPosture::MidRange,
        }),
        manipulability: Some(10.0),
        damping: 20.0,
    };
    let mut data = Data::new(&model);
    rbd_core::forward_kinematics(&model, &mut data, &q);
    let start = rbd_core::frame_placement(&model, &data, model.frame_index(frame).unwrap());
    let lin: Vec<f64> = (0..3).map(|i| start.translation[i]).collect();
    let end: Vec<f64> = lin.iter().map(|x| x + 0.1).collect();
    let trajectory = QuinticLine::new(lin, end, 1.0);
    for path in [ResolvePath::Dense, ResolvePath::Recursive] {
        let controller = || {
            let task = Task::new(&model, frame, &TaskRow::ALL).unwrap();
            let objectives = SecondaryObjectives::new(&model, &task, &spec, &q).unwrap();
            let mut c = ResolvedAcceleration::new(
                &model,
                task,
                Strategy::StabilitySwitching,
                vec![256.0; 6],
                vec![32.0; 6],
                start,
            );
            c.path = path;
            c.set_secondary(Some(objectives));
            c
        };
        let (mut reused, mut fresh) = (controller(), controller());
        let mut moved = 0;
        let mut previous: Vec<u64> = Vec::new();
        for step in 0..2 * model.nv() {
            // one coordinate of q or v one ulp up, in place
            let k = step / 2;
            if step % 2 == 0 {
                q[k] = next_up(q[k]);
            } else {
                v[k] = next_up(v[k]);
            }
            let t = 0.01 * step as f64;
            let a = bits(
                reused
                    .torque(&model, &mut data, &trajectory, t, &q, &v)
                    .unwrap(),
            );
            let b = bits(
                fresh
                    .torque(&model, &mut Data::new(&model), &trajectory, t, &q, &v)
                    .unwrap(),
            );
            assert_eq!(a, b, "{path:?}, step {step}");
            assert_eq!(reused.used_recursive_path(), path == ResolvePath::Recursive);
            moved += usize::from(a != previous);
            previous = a;
        }
        assert!(
            moved > 1,
            "{path:?}: the torques must change between states"
        );
    }
}

/// The secondary objectives at the step's pass equal their own pass bit for bit.
#[test]
fn secondary_objectives_at_the_pass_equal_their_own_pass() {
    use rbd_jacobian::{ManipulabilityGradient, TaskRow};
    let model = Model::from_urdf_file(robot_path("panda_arm.urdf")).unwrap();
    let q = [0.3, -0.5, 0.2, -1.9, 0.4, 1.2, -0.7];
    let v = [0.5, -1.0, 0.7, 1.2, -0.3, 0.9, 1.5];
    for rows in [&TaskRow::ALL[..3], &TaskRow::ALL[..]] {
        let mut own = ManipulabilityGradient::new(&model, "panda_link8", rows).unwrap();
        let mut at = ManipulabilityGradient::new(&model, "panda_link8", rows).unwrap();
        let w = own.compute(&model, &q).unwrap();
        let mut data = Data::new(&model);
        let kinematics = StateKinematics::new(&model, &mut data, &q, &v);
        let w_at = at.compute_at(&kinematics).unwrap();
        assert!(w > 0.0);
        assert_eq!(w.to_bits(), w_at.to_bits());
        assert_eq!(bits(own.gradient()), bits(at.gradient()));
    }
    // q with a non-finite entry is refused by name, as `compute` does
    let mut bad = q;
    bad[2] = f64::NAN;
    let mut data = Data::new(&model);
    let kinematics = StateKinematics::new(&model, &mut data, &bad, &v);
    let mut at = ManipulabilityGradient::new(&model, "panda_link8", &TaskRow::ALL).unwrap();
    let error = at.compute_at(&kinematics).unwrap_err().to_string();
    assert!(error.contains("manipulability gradient: q"), "{error}");
}
