//! Batch rollouts equal the state-by-state loop of the simulator's RK4 step
//! (`rbd_sim::Rk4::step_on`) with `rbd_core::aba` as the dynamics, bit for bit, at every SIMD
//! level this machine runs, 1 and 2 threads, batch sizes that are not multiples of the lane
//! count, open loop and under the feedback law; a failing state is named by its row.

mod common;

use rbd_batch::{BatchData, BatchError, Feedback, SimdLevel};
use rbd_core::{Data, Model};
use rbd_sim::Rk4;
use rbd_test_support::Rng;
use rbd_test_support::random_robot::{seeded_robot, urdf};

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|x| x.to_bits()).collect()
}

/// A feedback law: q_ref (T, nq), v_ref (T, nv), K_p and K_d (nv, nv).
type Law<'a> = (&'a [f64], &'a [f64], &'a [f64], &'a [f64]);

/// The reference: each state integrated by `Rk4::step_on`, τ (given, or from the law at the
/// start of the step) held over the step. Returns q (T + 1, nq), v (T + 1, nv), τ (T, nv).
#[allow(clippy::too_many_arguments)]
fn reference(
    model: &Model,
    q0: &[f64],
    v0: &[f64],
    tau: &[f64],
    law: Option<Law<'_>>,
    dt: f64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (nq, nv) = (model.nq(), model.nv());
    let steps = tau.len() / nv;
    let mut data = Data::new(model);
    let mut rk4 = Rk4::for_model(model);
    let (mut q, mut v) = (q0.to_vec(), v0.to_vec());
    let (mut qs, mut vs, mut applied) = (q.clone(), v.clone(), Vec::new());
    for t in 0..steps {
        let mut tau_t = tau[t * nv..(t + 1) * nv].to_vec();
        if let Some((q_ref, v_ref, kp, kd)) = law {
            let mut e = vec![0.0; nv];
            rbd_core::difference(model, &q, &q_ref[t * nq..(t + 1) * nq], &mut e);
            for i in 0..nv {
                let mut x = tau_t[i];
                for j in 0..nv {
                    x += kp[i * nv + j] * e[j];
                }
                for j in 0..nv {
                    x += kd[i * nv + j] * (v_ref[t * nv + j] - v[j]);
                }
                tau_t[i] = x;
            }
            applied.extend_from_slice(&tau_t);
        }
        rk4.step_on(model, 0.0, dt, &mut q, &mut v, |_, q, v, out| {
            let ddq = rbd_core::aba(model, &mut data, q, v, &tau_t);
            let ddq = ddq.unwrap_or_else(|e| {
                panic!(
                    "{e}: t {t}, law {}, q {q:?}, v {v:?}, tau {tau_t:?}",
                    law.is_some()
                )
            });
            out.copy_from_slice(ddq);
        });
        qs.extend_from_slice(&q);
        vs.extend_from_slice(&v);
    }
    (qs, vs, applied)
}

fn models() -> Vec<Model> {
    let mut models = common::models();
    for seed in 0..4u64 {
        let links = seeded_robot(300 + seed, 2 + 2 * seed as usize, seed % 2 == 1);
        models.push(Model::from_urdf_str(&urdf(&links)).expect("generated URDF loads"));
    }
    models
}

#[test]
fn rollouts_equal_the_loop_of_rk4_steps_bit_for_bit() {
    let levels: Vec<SimdLevel> = SimdLevel::ALL
        .into_iter()
        .filter(|l| l.is_available())
        .collect();
    eprintln!(
        "SIMD levels run: {:?}",
        levels.iter().map(|l| l.name()).collect::<Vec<_>>()
    );
    let (dt, steps) = (0.005, 6);
    for (m, model) in models().iter().enumerate() {
        let (nq, nv) = (model.nq(), model.nv());
        for b in [1, 3, 4, 5, 17] {
            let (q0, v0, _) = common::states(model, b, (m * 17 + b) as u64);
            let mut rng = Rng::new(b as u64);
            let tau: Vec<f64> = (0..b * steps * nv)
                .map(|_| rng.uniform(-0.3, 0.3))
                .collect();
            // the references: other states; full gains, diagonal-dominant and small enough for the
            // light links of the quadruped at this step
            let (q_ref, _, _) = common::states(model, b * steps, (m + 99) as u64);
            let v_ref: Vec<f64> = (0..b * steps * nv)
                .map(|_| rng.uniform(-1.0, 1.0))
                .collect();
            let kp: Vec<f64> = (0..nv * nv)
                .map(|k| {
                    if k % (nv + 1) == 0 {
                        0.2
                    } else {
                        rng.uniform(-0.002, 0.002)
                    }
                })
                .collect();
            let kd: Vec<f64> = (0..nv * nv)
                .map(|k| {
                    if k % (nv + 1) == 0 {
                        5e-4
                    } else {
                        rng.uniform(-5e-5, 5e-5)
                    }
                })
                .collect();
            let mut want = (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
            for s in 0..b {
                let (rq, rv) = (s * nq..(s + 1) * nq, s * nv..(s + 1) * nv);
                let tau_s = &tau[s * steps * nv..(s + 1) * steps * nv];
                let (q, v, _) = reference(model, &q0[rq.clone()], &v0[rv.clone()], tau_s, None, dt);
                want.0.extend(q);
                want.1.extend(v);
                let law = (
                    &q_ref[s * steps * nq..(s + 1) * steps * nq],
                    &v_ref[s * steps * nv..(s + 1) * steps * nv],
                    &kp[..],
                    &kd[..],
                );
                let (q, v, applied) = reference(model, &q0[rq], &v0[rv], tau_s, Some(law), dt);
                want.2.extend(q);
                want.3.extend(v);
                want.4.extend(applied);
            }
            for &level in &levels {
                for threads in [1, 2] {
                    let what = format!(
                        "'{}', B = {b}, {} at {threads} threads",
                        model.name(),
                        level.name()
                    );
                    let mut data = BatchData::new(model)
                        .with_threads(threads)
                        .and_then(|d| d.with_simd(level))
                        .unwrap();
                    let mut q = vec![0.0; b * (steps + 1) * nq];
                    let mut v = vec![0.0; b * (steps + 1) * nv];
                    rbd_batch::rollout(model, &mut data, &q0, &v0, &tau, dt, &mut q, &mut v)
                        .unwrap();
                    assert_eq!(bits(&q), bits(&want.0), "open-loop q, {what}");
                    assert_eq!(bits(&v), bits(&want.1), "open-loop v, {what}");
                    let law = Feedback {
                        q_ref: &q_ref,
                        v_ref: &v_ref,
                        kp: &kp,
                        kd: &kd,
                    };
                    let mut applied = vec![0.0; b * steps * nv];
                    rbd_batch::rollout_feedback(
                        model,
                        &mut data,
                        &q0,
                        &v0,
                        &tau,
                        &law,
                        dt,
                        &mut q,
                        &mut v,
                        &mut applied,
                    )
                    .unwrap();
                    assert_eq!(bits(&q), bits(&want.2), "feedback q, {what}");
                    assert_eq!(bits(&v), bits(&want.3), "feedback v, {what}");
                    assert_eq!(bits(&applied), bits(&want.4), "feedback τ, {what}");
                    assert!(q.iter().chain(&v).all(|x| x.is_finite()), "{what}");
                }
            }
        }
    }
}

/// Pinocchio 4.1's `aba` in the same RK4 (`tests/fixtures/gen_rollout_fixtures.py`): the
/// trajectories agree to round-off (found 3e-17 rad and 4e-16 rad/s after 10 steps of 1 ms;
/// checked to 1e-14 and 1e-13).
#[test]
fn rollouts_match_pinocchio() {
    use rbd_test_support::fixtures::{fixture_path, json_rows, robot};
    let text = std::fs::read_to_string(fixture_path("rollout_panda.json")).unwrap();
    let fixture: serde_json::Value = serde_json::from_str(&text).unwrap();
    let model = robot("panda_arm.urdf");
    let (q0, v0, tau) = (
        json_rows(&fixture["q0"]),
        json_rows(&fixture["v0"]),
        json_rows(&fixture["tau"]),
    );
    let (want_q, want_v) = (json_rows(&fixture["q"]), json_rows(&fixture["v"]));
    let dt = fixture["dt"].as_f64().unwrap();
    let mut data = BatchData::new(&model);
    let (mut q, mut v) = (vec![0.0; want_q.len()], vec![0.0; want_v.len()]);
    rbd_batch::rollout(&model, &mut data, &q0, &v0, &tau, dt, &mut q, &mut v).unwrap();
    let gap = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    assert!(gap(&q, &want_q) < 1e-14, "q: {:e}", gap(&q, &want_q));
    assert!(gap(&v, &want_v) < 1e-13, "v: {:e}", gap(&v, &want_v));
    // and the trajectories move: the comparison is not of two constants
    assert!(gap(&q[..7], &q[q.len() - 7..]) > 1e-3);
}

/// Lengths are checked by name, and a state whose dynamics fail is named by its row.
#[test]
fn wrong_lengths_and_failing_states_are_named() {
    let model = rbd_test_support::fixtures::robot("panda_arm.urdf");
    let (nq, nv) = (model.nq(), model.nv());
    let mut data = BatchData::new(&model);
    let (q0, v0) = (vec![0.1; 5 * nq], vec![0.0; 5 * nv]);
    let tau = vec![0.0; 5 * 3 * nv];
    let mut q = vec![0.0; 5 * 4 * nq];
    let mut v = vec![0.0; 5 * 3 * nv];
    let e =
        rbd_batch::rollout(&model, &mut data, &q0, &v0, &tau, 0.01, &mut q, &mut v).unwrap_err();
    assert!(matches!(e, BatchError::Length { argument: "v", .. }), "{e}");
    let law = Feedback {
        q_ref: &[],
        v_ref: &[],
        kp: &[1.0; 3],
        kd: &[],
    };
    let mut v = vec![0.0; 5 * 4 * nv];
    let e = rbd_batch::rollout_feedback(
        &model,
        &mut data,
        &q0,
        &v0,
        &tau,
        &law,
        0.01,
        &mut q,
        &mut v,
        &mut [],
    )
    .unwrap_err();
    assert!(
        matches!(e, BatchError::Length { argument: "kp", .. }),
        "{e}"
    );

    // the two-link arm whose M is singular with the elbow straight: state 6 starts there
    let arm = Model::from_urdf_str(
        r#"<robot name="point_mass_arm"><link name="base"/><link name="upper"/>
        <link name="fore"><inertial><origin xyz="1 0 0"/><mass value="1"/>
        <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
        <joint name="shoulder" type="continuous"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/></joint>
        <joint name="elbow" type="continuous"><parent link="upper"/><child link="fore"/>
        <origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint></robot>"#,
    )
    .unwrap();
    let b = 9;
    let mut q0: Vec<f64> = (0..b).flat_map(|_| [0.3, 0.5]).collect();
    q0[2 * 6 + 1] = 0.0;
    let (v0, tau) = (vec![0.0; 2 * b], vec![0.0; 2 * b * 2]);
    let (mut q, mut v) = (vec![0.0; 2 * b * 3], vec![0.0; 2 * b * 3]);
    for level in SimdLevel::ALL.into_iter().filter(|l| l.is_available()) {
        let mut data = BatchData::new(&arm).with_simd(level).unwrap();
        let e =
            rbd_batch::rollout(&arm, &mut data, &q0, &v0, &tau, 0.01, &mut q, &mut v).unwrap_err();
        assert!(
            matches!(e, BatchError::Dynamics { state: 6, .. }),
            "{}: {e}",
            level.name()
        );
    }
}
