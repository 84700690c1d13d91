//! The lane path (`rbd_batch`'s SIMD lanes: RNEA, N, g, ABA, CRBA, frame placements and frame
//! Jacobians in every reference frame) equals the one-state scalar calls bit for bit
//! (`to_bits()` equality), at every SIMD level this machine runs (forced one by one), on random
//! chains and trees of every joint kind, for batch sizes that are not multiples of the lane
//! count and for 1 and 2 threads; angles beyond the Cephes reduction's range and signed zeros
//! included.

mod common;

use faer::Mat;
use proptest::prelude::*;
use rbd_batch::{BatchData, ReferenceFrame, SimdLevel};
use rbd_core::{Data, Model};
use rbd_test_support::Rng;
use rbd_test_support::compare::assert_close;
use rbd_test_support::fixtures::{REFERENCES, Sample, load_reference, reference_model};
use rbd_test_support::random_robot::{mixed_model_and_state, seeded_robot, urdf};

const SIZES: [usize; 7] = [1, 3, 4, 5, 8, 9, 17];

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|x| x.to_bits()).collect()
}

/// The levels this machine runs; printed once so that the test log says which ran.
fn levels() -> Vec<SimdLevel> {
    let levels: Vec<SimdLevel> = SimdLevel::ALL
        .into_iter()
        .filter(|l| l.is_available())
        .collect();
    eprintln!(
        "SIMD levels run: {:?}",
        levels.iter().map(|l| l.name()).collect::<Vec<_>>()
    );
    levels
}

/// B states of a one-coordinate model with awkward rows mixed in: all zeros, all negative
/// zeros, and angles past ±1e5 rad (the scalar sin/cos falls back to libm there, per angle).
fn awkward_states(model: &Model, b: usize, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (mut q, mut v, mut a) = common::states(model, b, seed);
    let (nq, nv) = (model.nq(), model.nv());
    let mut rng = Rng::new(seed ^ 0x5eed);
    for s in 0..b {
        match (s + seed as usize) % 7 {
            0 => {
                q[s * nq..(s + 1) * nq].fill(0.0);
                v[s * nv..(s + 1) * nv].fill(0.0);
                a[s * nv..(s + 1) * nv].fill(0.0);
            }
            1 => {
                q[s * nq..(s + 1) * nq].fill(-0.0);
                v[s * nv..(s + 1) * nv].fill(-0.0);
                a[s * nv..(s + 1) * nv].fill(-0.0);
            }
            2 => {
                let k = rng.below(nq);
                q[s * nq + k] = rng.uniform(1e5, 3e7) * if rng.unit() < 0.5 { -1.0 } else { 1.0 };
            }
            _ => {}
        }
    }
    (q, v, a)
}

/// RNEA, N, g, ABA (with τ = RNEA's output scaled, so that q̈ is of order one), CRBA, and
/// every frame's placement and Jacobian of the batch at `level` and `threads` against the loop
/// of one-state calls, bit for bit.
fn check(model: &Model, level: SimdLevel, threads: usize, q: &[f64], v: &[f64], a: &[f64]) {
    let mut data = BatchData::new(model)
        .with_threads(threads)
        .unwrap()
        .with_simd(level)
        .unwrap();
    check_with(model, &mut data, q, v, a);
}

/// [`check`] with the given buffers (their level and threads).
fn check_with(model: &Model, data: &mut BatchData, q: &[f64], v: &[f64], a: &[f64]) {
    let (nq, nv) = (model.nq(), model.nv());
    let b = q.len() / nq;
    let (level, threads) = (data.simd(), data.threads());
    let mut one = Data::new(model);
    let what = |f: &str| {
        format!(
            "{f} on '{}', {} at {threads} threads, B = {b}",
            model.name(),
            level.name()
        )
    };
    let row = |s: usize| (s * nq..(s + 1) * nq, s * nv..(s + 1) * nv);

    let mut out = vec![0.0; b * nv];
    rbd_batch::rnea(model, data, q, v, a, &mut out).unwrap();
    for s in 0..b {
        let (rq, rv) = row(s);
        let want = rbd_core::rnea(model, &mut one, &q[rq], &v[rv.clone()], &a[rv.clone()]);
        assert_eq!(bits(&out[rv]), bits(want), "{}, row {s}", what("rnea"));
    }
    let tau: Vec<f64> = out.iter().map(|t| 0.5 * t + 0.25).collect();

    rbd_batch::nonlinear_effects(model, data, q, v, &mut out).unwrap();
    for s in 0..b {
        let (rq, rv) = row(s);
        let want = rbd_core::nonlinear_effects(model, &mut one, &q[rq], &v[rv.clone()]);
        assert_eq!(bits(&out[rv]), bits(want), "{}, row {s}", what("nle"));
    }

    rbd_batch::gravity_torque(model, data, q, &mut out).unwrap();
    for s in 0..b {
        let (rq, rv) = row(s);
        let want = rbd_core::gravity_torque(model, &mut one, &q[rq]);
        assert_eq!(bits(&out[rv]), bits(want), "{}, row {s}", what("gravity"));
    }

    rbd_batch::aba(model, data, q, v, &tau, &mut out).unwrap();
    for s in 0..b {
        let (rq, rv) = row(s);
        let want = rbd_core::aba(model, &mut one, &q[rq], &v[rv.clone()], &tau[rv.clone()]);
        assert_eq!(
            bits(&out[rv]),
            bits(want.unwrap()),
            "{}, row {s}",
            what("aba")
        );
    }

    let mut mass = vec![0.0; b * nv * nv];
    rbd_batch::crba(model, data, q, &mut mass).unwrap();
    for s in 0..b {
        let (rq, _) = row(s);
        let want = rbd_core::crba(model, &mut one, &q[rq]);
        let want: Vec<f64> = (0..nv * nv).map(|k| want[(k / nv, k % nv)]).collect();
        let got = &mass[s * nv * nv..(s + 1) * nv * nv];
        assert_eq!(bits(got), bits(&want), "{}, row {s}", what("crba"));
    }

    // every frame: the base's, the bodies' and those fixed to them
    let (mut t, mut r) = (vec![0.0; b * 3], vec![0.0; b * 9]);
    let mut jac = vec![0.0; b * 6 * nv];
    let mut want_j = Mat::<f64>::zeros(6, nv);
    for frame in 0..model.frames().len() {
        rbd_batch::frame_placement(model, data, q, frame, &mut t, &mut r).unwrap();
        for s in 0..b {
            let (rq, _) = row(s);
            rbd_core::forward_kinematics(model, &mut one, &q[rq]);
            let pose = rbd_core::frame_placement(model, &one, frame);
            let want_r: Vec<f64> = (0..9).map(|k| pose.rotation[(k / 3, k % 3)]).collect();
            let place = what(&format!("frame_placement of frame {frame}"));
            let got = &t[s * 3..(s + 1) * 3];
            assert_eq!(
                bits(got),
                bits(pose.translation.as_slice()),
                "{place}, row {s}"
            );
            assert_eq!(
                bits(&r[s * 9..(s + 1) * 9]),
                bits(&want_r),
                "{place}, row {s}"
            );
        }
        for reference in [
            ReferenceFrame::World,
            ReferenceFrame::LocalWorldAligned,
            ReferenceFrame::Local,
        ] {
            rbd_batch::frame_jacobian(model, data, q, frame, reference, &mut jac).unwrap();
            for s in 0..b {
                let (rq, _) = row(s);
                rbd_core::forward_kinematics(model, &mut one, &q[rq]);
                rbd_jacobian::frame_jacobian(model, &one, frame, reference, want_j.as_mut())
                    .unwrap();
                let want: Vec<f64> = (0..6 * nv).map(|k| want_j[(k / nv, k % nv)]).collect();
                assert_eq!(
                    bits(&jac[s * 6 * nv..(s + 1) * 6 * nv]),
                    bits(&want),
                    "{}, row {s}",
                    what(&format!("frame_jacobian of frame {frame} {reference:?}"))
                );
            }
        }
    }
}

/// Seeded chains and trees of revolute, continuous, prismatic and fixed joints (the lane path),
/// with and without rotor inertia, and the fixtures' arm and floating quadruped.
#[test]
fn lanes_equal_the_one_state_calls_bit_for_bit() {
    let levels = levels();
    let mut models = common::models();
    for seed in 0..12u64 {
        let movable = 1 + (seed as usize * 5) % 11;
        let links = seeded_robot(100 + seed, movable, seed % 2 == 0);
        let mut model = Model::from_urdf_str(&urdf(&links)).expect("generated URDF loads");
        if seed % 3 == 0 {
            let armature: Vec<f64> = (0..model.nv()).map(|k| 0.01 * (k + 1) as f64).collect();
            model.set_armature(&armature).unwrap();
        }
        models.push(model);
    }
    for (m, model) in models.iter().enumerate() {
        for (k, &b) in SIZES.iter().enumerate() {
            let (q, v, a) = awkward_states(model, b, (m * 31 + k) as u64);
            for &level in &levels {
                for threads in [1, 2] {
                    check(model, level, threads, &q, &v, &a);
                }
            }
        }
    }
}

/// One `BatchData` used with two models of the same sizes but other inertias, joint
/// placements, frames, rotor inertias and gravity, one call after the other: the lanes hold
/// the constants of the call's model, never the previous one's.
#[test]
fn the_lanes_read_the_constants_of_the_calls_model() {
    let first = Model::from_urdf_str(&urdf(&seeded_robot(7, 6, true))).unwrap();
    let mut second = Model::from_urdf_str(&urdf(&seeded_robot(8, 6, true))).unwrap();
    assert_eq!(
        (first.nq(), first.nv(), first.nbodies()),
        (second.nq(), second.nv(), second.nbodies())
    );
    second.set_armature(&vec![0.05; second.nv()]).unwrap();
    second.set_gravity(rbd_core::nalgebra::Vector3::new(0.5, -1.0, -3.7));
    let (q, v, a) = awkward_states(&first, 9, 3);
    for level in levels() {
        let mut data = BatchData::new(&first).with_simd(level).unwrap();
        for model in [&first, &second, &first] {
            assert!(data.fits(model));
            check_with(model, &mut data, &q, &v, &a);
        }
    }
}

/// One quantity of a reference state, as a row-major vector.
type Field = dyn Fn(&Sample) -> Vec<f64>;

/// The lane path against Pinocchio 4.1 itself: every reference file's 20 states as one batch
/// (five groups of four in AVX2) at every level, RNEA, N, g, ABA, CRBA, the end-effector
/// frame's placement and its Jacobian in the three reference frames, at the tolerance of
/// `tests/reference.rs` (Pinocchio's own consistency checks on these files reach ~1e-12).
#[test]
fn lanes_match_pinocchio() {
    const REL: f64 = 1e-9;
    for name in REFERENCES {
        let reference = load_reference(name);
        let model = reference_model(&reference);
        let nv = model.nv();
        let samples = &reference.samples;
        let b = samples.len();
        let cat = |f: &Field| samples.iter().flat_map(f).collect::<Vec<_>>();
        let (q, v, a) = (
            cat(&|s| s.q.clone()),
            cat(&|s| s.v.clone()),
            cat(&|s| s.a.clone()),
        );
        let tau_test = cat(&|s| s.tau_test.clone());
        let frame = rbd_jacobian::frame_id(&model, &reference.ee_frame).unwrap();
        for level in levels() {
            let mut data = BatchData::new(&model).with_simd(level).unwrap();
            let at = |what: &str, s: usize| format!("{name} {} row {s}: {what}", level.name());
            let mut out = vec![0.0; b * 6 * nv.max(nv * nv)];
            let rows = |out: &[f64], s: usize, w: usize| out[s * w..(s + 1) * w].to_vec();
            let checks: [(&str, &Field); 4] = [
                ("rnea", &|s| s.tau.clone()),
                ("nle", &|s| s.nle.clone()),
                ("gravity", &|s| s.g.clone()),
                ("aba", &|s| s.ddq_aba.clone()),
            ];
            for (what, want) in checks {
                let out = &mut out[..b * nv];
                match what {
                    "rnea" => rbd_batch::rnea(&model, &mut data, &q, &v, &a, out),
                    "nle" => rbd_batch::nonlinear_effects(&model, &mut data, &q, &v, out),
                    "gravity" => rbd_batch::gravity_torque(&model, &mut data, &q, out),
                    _ => rbd_batch::aba(&model, &mut data, &q, &v, &tau_test, out),
                }
                .unwrap();
                for (k, sample) in samples.iter().enumerate() {
                    assert_close(&at(what, k), &rows(out, k, nv), &want(sample), REL);
                }
            }
            rbd_batch::crba(&model, &mut data, &q, &mut out[..b * nv * nv]).unwrap();
            for (k, sample) in samples.iter().enumerate() {
                let want: Vec<f64> = sample.m.concat();
                assert_close(&at("crba", k), &rows(&out, k, nv * nv), &want, REL);
            }
            let (mut t, mut r) = (vec![0.0; b * 3], vec![0.0; b * 9]);
            rbd_batch::frame_placement(&model, &mut data, &q, frame, &mut t, &mut r).unwrap();
            for (k, sample) in samples.iter().enumerate() {
                let (got_t, got_r) = (rows(&t, k, 3), rows(&r, k, 9));
                assert_close(&at("translation", k), &got_t, &sample.ee_translation, REL);
                assert_close(
                    &at("rotation", k),
                    &got_r,
                    &sample.ee_rotation.concat(),
                    REL,
                );
            }
            let jacobians: [(ReferenceFrame, &Field); 3] = [
                (ReferenceFrame::World, &|s| s.j_world.concat()),
                (ReferenceFrame::LocalWorldAligned, &|s| s.j_lwa.concat()),
                (ReferenceFrame::Local, &|s| s.j_local.concat()),
            ];
            for (reference_frame, want) in jacobians {
                let out = &mut out[..b * 6 * nv];
                rbd_batch::frame_jacobian(&model, &mut data, &q, frame, reference_frame, out)
                    .unwrap();
                for (k, sample) in samples.iter().enumerate() {
                    let what = at(&format!("jacobian {reference_frame:?}"), k);
                    assert_close(&what, &rows(out, k, 6 * nv), &want(sample), REL);
                }
            }
        }
    }
}

/// The default level is the highest one available, and an unavailable one is refused by name.
#[test]
fn the_default_level_is_detected_and_unavailable_ones_refused() {
    let model = common::models().remove(0);
    let mut data = BatchData::new(&model);
    assert_eq!(data.simd(), SimdLevel::detect());
    assert!(data.simd().is_available());
    for level in SimdLevel::ALL {
        assert_eq!(SimdLevel::from_name(level.name()), Some(level));
        let result = data.set_simd(level);
        if level.is_available() {
            assert_eq!(result, Ok(()));
            assert_eq!(data.simd(), level);
        } else {
            let e = result.unwrap_err();
            assert!(e.to_string().contains(level.name()), "{e}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Random trees mixing every joint kind (planar and floating joints run state by state,
    /// one-coordinate models in lanes), random batches of 1..=13 states.
    #[test]
    fn random_trees_of_every_kind_match(
        (model, q0, v0, a0) in mixed_model_and_state(1..7, true),
        b in 1usize..14,
        seed in 0u64..1000,
    ) {
        // B states around the drawn one: a shifted copy per row (q stays valid: each
        // one-coordinate q shifts, the unit pairs are kept)
        let (nq, nv) = (model.nq(), model.nv());
        let mut rng = Rng::new(seed);
        let mut q = Vec::with_capacity(b * nq);
        let (mut v, mut a) = (Vec::with_capacity(b * nv), Vec::with_capacity(b * nv));
        for _ in 0..b {
            let mut step = vec![0.0; nv];
            step.iter_mut().for_each(|x| *x = rng.uniform(-0.5, 0.5));
            let mut qi = vec![0.0; nq];
            rbd_core::integrate(&model, &q0, &step, 1.0, &mut qi);
            q.extend(qi);
            v.extend(v0.iter().map(|x| x + rng.uniform(-0.5, 0.5)));
            a.extend(a0.iter().map(|x| x + rng.uniform(-0.5, 0.5)));
        }
        for level in SimdLevel::ALL.into_iter().filter(|l| l.is_available()) {
            check(&model, level, 1 + (seed as usize % 2), &q, &v, &a);
        }
    }

    /// Random chains and trees of one-coordinate joints only: every state in lanes.
    #[test]
    fn random_one_coordinate_trees_match(
        links in rbd_test_support::random_robot::random_links(1..12, true),
        b in 1usize..14,
        seed in 0u64..1000,
    ) {
        let model = Model::from_urdf_str(&urdf(&links)).expect("generated URDF loads");
        let (q, v, a) = awkward_states(&model, b, seed);
        for level in SimdLevel::ALL.into_iter().filter(|l| l.is_available()) {
            check(&model, level, 1 + (seed as usize % 2), &q, &v, &a);
        }
    }
}
