//! Every batch function equals the loop of one-state calls bit for bit, for 1, 2 and 3
//! threads and odd batch sizes; wrong lengths and failing states give the typed errors.

mod common;

use faer::Mat;
use rbd_batch::{BatchData, BatchError, ReferenceFrame};
use rbd_core::{Data, Model};

const THREADS: [usize; 3] = [1, 2, 3];
const SIZES: [usize; 4] = [1, 5, 7, 37];
const REFERENCES: [ReferenceFrame; 3] = [
    ReferenceFrame::LocalWorldAligned,
    ReferenceFrame::World,
    ReferenceFrame::Local,
];

/// One batch function under test: (B, q, v, a) → the batch's output, and the same row by
/// row from the one-state functions.
type Batched =
    dyn Fn(&Model, &mut BatchData, &[f64], &[f64], &[f64], &mut [f64]) -> Result<(), BatchError>;
type OneState = dyn Fn(&Model, &mut Data, &[f64], &[f64], &[f64], &mut [f64]);

struct Function {
    name: String,
    /// Values per state of the output.
    width: usize,
    batch: Box<Batched>,
    one: Box<OneState>,
}

fn row_major(m: &Mat<f64>, out: &mut [f64]) {
    for (r, row) in out.chunks_exact_mut(m.ncols()).enumerate() {
        for (c, x) in row.iter_mut().enumerate() {
            *x = m[(r, c)];
        }
    }
}

/// The frame every kinematics function is checked on: the model's last frame (the tip of a
/// chain, a leaf of a tree).
fn tip(model: &Model) -> usize {
    model.frames().len() - 1
}

/// External forces drawn from a state's v and a (nj rows of 6, row-major), so that every state
/// of a batch has its own.
fn forces_of(model: &Model, v: &[f64], a: &[f64]) -> Vec<f64> {
    let nv = model.nv();
    (0..6 * model.joints().len())
        .map(|k| 3.0 * v[k % nv] - 2.0 * a[(7 * k + 1) % nv])
        .collect()
}

/// [`forces_of`] of every state of a batch: (B, nj, 6).
fn batch_forces(model: &Model, v: &[f64], a: &[f64]) -> Vec<f64> {
    let nv = model.nv();
    v.chunks_exact(nv)
        .zip(a.chunks_exact(nv))
        .flat_map(|(v, a)| forces_of(model, v, a))
        .collect()
}

/// The rows of [`forces_of`] as the engine's forces.
fn one_state_forces(model: &Model, v: &[f64], a: &[f64]) -> Vec<rbd_core::Force> {
    forces_of(model, v, a)
        .chunks_exact(6)
        .map(|r| rbd_core::Force::new([r[0], r[1], r[2]].into(), [r[3], r[4], r[5]].into()))
        .collect()
}

fn functions(model: &Model) -> Vec<Function> {
    let nv = model.nv();
    let mut all = vec![
        Function {
            name: "rnea".into(),
            width: nv,
            batch: Box::new(rbd_batch::rnea),
            one: Box::new(|m, d, q, v, a, o| o.copy_from_slice(rbd_core::rnea(m, d, q, v, a))),
        },
        Function {
            name: "nonlinear_effects".into(),
            width: nv,
            batch: Box::new(|m, d, q, v, _, o| rbd_batch::nonlinear_effects(m, d, q, v, o)),
            one: Box::new(|m, d, q, v, _, o| {
                o.copy_from_slice(rbd_core::nonlinear_effects(m, d, q, v))
            }),
        },
        Function {
            name: "gravity_torque".into(),
            width: nv,
            batch: Box::new(|m, d, q, _, _, o| rbd_batch::gravity_torque(m, d, q, o)),
            one: Box::new(|m, d, q, _, _, o| o.copy_from_slice(rbd_core::gravity_torque(m, d, q))),
        },
        Function {
            name: "crba".into(),
            width: nv * nv,
            batch: Box::new(|m, d, q, _, _, o| rbd_batch::crba(m, d, q, o)),
            one: Box::new(|m, d, q, _, _, o| row_major(rbd_core::crba(m, d, q), o)),
        },
        Function {
            name: "aba".into(),
            width: nv,
            batch: Box::new(rbd_batch::aba),
            one: Box::new(|m, d, q, v, a, o| {
                o.copy_from_slice(rbd_core::aba(m, d, q, v, a).expect("inertia everywhere"))
            }),
        },
        Function {
            name: "minverse".into(),
            width: nv * nv,
            batch: Box::new(|m, d, q, _, _, o| rbd_batch::minverse(m, d, q, o)),
            one: Box::new(|m, d, q, _, _, o| {
                row_major(rbd_core::minverse(m, d, q).expect("inertia everywhere"), o)
            }),
        },
        Function {
            name: "rnea_with_forces".into(),
            width: nv,
            batch: Box::new(|m, d, q, v, a, o| {
                rbd_batch::rnea_with_forces(m, d, q, v, a, &batch_forces(m, v, a), o)
            }),
            one: Box::new(|m, d, q, v, a, o| {
                let f = one_state_forces(m, v, a);
                o.copy_from_slice(rbd_core::rnea_with_forces(m, d, q, v, a, &f))
            }),
        },
        Function {
            name: "nonlinear_effects_with_forces".into(),
            width: nv,
            batch: Box::new(|m, d, q, v, a, o| {
                rbd_batch::nonlinear_effects_with_forces(m, d, q, v, &batch_forces(m, v, a), o)
            }),
            one: Box::new(|m, d, q, v, a, o| {
                let f = one_state_forces(m, v, a);
                o.copy_from_slice(rbd_core::nonlinear_effects_with_forces(m, d, q, v, &f))
            }),
        },
        Function {
            name: "aba_with_forces".into(),
            width: nv,
            batch: Box::new(|m, d, q, v, a, o| {
                rbd_batch::aba_with_forces(m, d, q, v, a, &batch_forces(m, v, a), o)
            }),
            one: Box::new(|m, d, q, v, a, o| {
                let f = one_state_forces(m, v, a);
                let ddq = rbd_core::aba_with_forces(m, d, q, v, a, &f).expect("inertia everywhere");
                o.copy_from_slice(ddq)
            }),
        },
        Function {
            name: "coriolis_matrix".into(),
            width: nv * nv,
            batch: Box::new(|m, d, q, v, _, o| rbd_batch::coriolis_matrix(m, d, q, v, o)),
            one: Box::new(|m, d, q, v, _, o| row_major(rbd_core::coriolis_matrix(m, d, q, v), o)),
        },
        Function {
            name: "kinetic_energy".into(),
            width: 1,
            batch: Box::new(|m, d, q, v, _, o| rbd_batch::kinetic_energy(m, d, q, v, o)),
            one: Box::new(|m, d, q, v, _, o| o[0] = rbd_core::kinetic_energy(m, d, q, v)),
        },
        Function {
            name: "potential_energy".into(),
            width: 1,
            batch: Box::new(|m, d, q, _, _, o| rbd_batch::potential_energy(m, d, q, o)),
            one: Box::new(|m, d, q, _, _, o| o[0] = rbd_core::potential_energy(m, d, q)),
        },
        Function {
            // both outputs of one call side by side: translation (3) then rotation (9)
            name: "frame_placement".into(),
            width: 12,
            batch: Box::new(|m, d, q, _, _, o| {
                let b = o.len() / 12;
                let (mut t, mut r) = (vec![0.0; 3 * b], vec![0.0; 9 * b]);
                rbd_batch::frame_placement(m, d, q, tip(m), &mut t, &mut r)?;
                for (s, o) in o.chunks_exact_mut(12).enumerate() {
                    o[..3].copy_from_slice(&t[3 * s..3 * s + 3]);
                    o[3..].copy_from_slice(&r[9 * s..9 * s + 9]);
                }
                Ok(())
            }),
            one: Box::new(|m, d, q, _, _, o| {
                rbd_core::forward_kinematics(m, d, q);
                let pose = rbd_core::frame_placement(m, d, tip(m));
                o[..3].copy_from_slice(pose.translation.as_slice());
                for r in 0..3 {
                    for c in 0..3 {
                        o[3 + 3 * r + c] = pose.rotation[(r, c)];
                    }
                }
            }),
        },
    ];
    all.extend(centroidal_functions(model));
    for reference in REFERENCES {
        all.push(Function {
            name: format!("frame_jacobian {reference:?}"),
            width: 6 * nv,
            batch: Box::new(move |m, d, q, _, _, o| {
                rbd_batch::frame_jacobian(m, d, q, tip(m), reference, o)
            }),
            one: Box::new(move |m, d, q, _, _, o| {
                rbd_core::forward_kinematics(m, d, q);
                let mut j = Mat::zeros(6, m.nv());
                rbd_jacobian::frame_jacobian(m, d, tip(m), reference, j.as_mut()).unwrap();
                row_major(&j, o);
            }),
        });
        all.push(Function {
            name: format!("frame_jdot_qdot {reference:?}"),
            width: 6,
            batch: Box::new(move |m, d, q, v, _, o| {
                rbd_batch::frame_jdot_qdot(m, d, q, v, tip(m), reference, o)
            }),
            one: Box::new(move |m, d, q, v, _, o| {
                rbd_core::forward_kinematics_velocity(m, d, q, v);
                if reference == ReferenceFrame::LocalWorldAligned {
                    let a = rbd_jacobian::frame_bias_acceleration(m, d, tip(m)).unwrap();
                    o.copy_from_slice(&a.to_array());
                    return;
                }
                let mut dj = Mat::zeros(6, m.nv());
                rbd_jacobian::frame_jacobian_time_derivative(m, d, tip(m), reference, dj.as_mut())
                    .unwrap();
                for (r, o) in o.iter_mut().enumerate() {
                    *o = (0..m.nv()).map(|c| dj[(r, c)] * v[c]).sum();
                }
            }),
        });
    }
    all
}

/// The centre of mass, centroidal momentum and regressor functions.
fn centroidal_functions(model: &Model) -> Vec<Function> {
    let nv = model.nv();
    let columns = 10 * (model.nbodies() - 1);
    vec![
        Function {
            name: "center_of_mass".into(),
            width: 3,
            batch: Box::new(|m, d, q, _, _, o| rbd_batch::center_of_mass(m, d, q, o)),
            one: Box::new(|m, d, q, _, _, o| {
                o.copy_from_slice(rbd_core::center_of_mass(m, d, q).as_slice())
            }),
        },
        Function {
            // the three outputs of one call side by side: c, ċ, c̈
            name: "center_of_mass_motion".into(),
            width: 9,
            batch: Box::new(|m, d, q, v, a, o| {
                let b = o.len() / 9;
                let (mut c, mut vc, mut ac) =
                    (vec![0.0; 3 * b], vec![0.0; 3 * b], vec![0.0; 3 * b]);
                rbd_batch::center_of_mass_motion(m, d, q, v, a, &mut c, &mut vc, &mut ac)?;
                for (s, o) in o.chunks_exact_mut(9).enumerate() {
                    o[..3].copy_from_slice(&c[3 * s..3 * s + 3]);
                    o[3..6].copy_from_slice(&vc[3 * s..3 * s + 3]);
                    o[6..].copy_from_slice(&ac[3 * s..3 * s + 3]);
                }
                Ok(())
            }),
            one: Box::new(|m, d, q, v, a, o| {
                let (c, vc, ac) = rbd_core::center_of_mass_motion(m, d, q, v, a);
                o[..3].copy_from_slice(c.as_slice());
                o[3..6].copy_from_slice(vc.as_slice());
                o[6..].copy_from_slice(ac.as_slice());
            }),
        },
        Function {
            name: "center_of_mass_jacobian".into(),
            width: 3 * nv,
            batch: Box::new(|m, d, q, _, _, o| rbd_batch::center_of_mass_jacobian(m, d, q, o)),
            one: Box::new(|m, d, q, _, _, o| {
                row_major(rbd_core::center_of_mass_jacobian(m, d, q), o)
            }),
        },
        Function {
            name: "centroidal_momentum".into(),
            width: 6,
            batch: Box::new(|m, d, q, v, _, o| rbd_batch::centroidal_momentum(m, d, q, v, o)),
            one: Box::new(|m, d, q, v, _, o| {
                o.copy_from_slice(rbd_core::centroidal_momentum(m, d, q, v).as_slice())
            }),
        },
        Function {
            name: "centroidal_momentum_matrix".into(),
            width: 6 * nv,
            batch: Box::new(|m, d, q, _, _, o| rbd_batch::centroidal_momentum_matrix(m, d, q, o)),
            one: Box::new(|m, d, q, _, _, o| {
                row_major(rbd_core::centroidal_momentum_matrix(m, d, q), o)
            }),
        },
        Function {
            name: "centroidal_momentum_matrix_dot".into(),
            width: 6 * nv,
            batch: Box::new(|m, d, q, v, _, o| {
                rbd_batch::centroidal_momentum_matrix_dot(m, d, q, v, o)
            }),
            one: Box::new(|m, d, q, v, _, o| {
                row_major(rbd_core::centroidal_momentum_matrix_dot(m, d, q, v), o)
            }),
        },
        Function {
            name: "joint_torque_regressor".into(),
            width: nv * columns,
            batch: Box::new(rbd_batch::joint_torque_regressor),
            one: Box::new(|m, d, q, v, a, o| {
                row_major(rbd_core::joint_torque_regressor(m, d, q, v, a), o)
            }),
        },
    ]
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn every_batch_equals_the_loop_of_one_state_calls_at_every_thread_count() {
    for model in common::models() {
        let (nq, nv) = (model.nq(), model.nv());
        for f in functions(&model) {
            for b in SIZES {
                let (q, v, a) = common::states(&model, b, 17 + b as u64);
                // the loop, with one fresh Data
                let mut one = Data::new(&model);
                let mut expected = vec![0.0; b * f.width];
                for (s, out) in expected.chunks_exact_mut(f.width).enumerate() {
                    let (qs, vs) = (&q[s * nq..(s + 1) * nq], &v[s * nv..(s + 1) * nv]);
                    (f.one)(&model, &mut one, qs, vs, &a[s * nv..(s + 1) * nv], out);
                }
                for threads in THREADS {
                    let mut data = BatchData::new(&model).with_threads(threads).unwrap();
                    let mut out = vec![f64::NAN; b * f.width];
                    (f.batch)(&model, &mut data, &q, &v, &a, &mut out).unwrap();
                    assert_eq!(
                        bits(&out),
                        bits(&expected),
                        "{} on '{}', B = {b}, {threads} threads",
                        f.name,
                        model.name()
                    );
                }
            }
        }
    }
}

#[test]
fn buffers_are_reused_across_calls_and_thread_counts() {
    let model = rbd_test_support::fixtures::robot("panda_arm.urdf");
    let (q, v, a) = common::states(&model, 37, 3);
    let mut data = BatchData::new(&model);
    let mut first = vec![0.0; 37 * 7];
    rbd_batch::rnea(&model, &mut data, &q, &v, &a, &mut first).unwrap();
    for threads in [3, 1, 2, 8, 100] {
        data.set_threads(threads).unwrap();
        assert_eq!(data.threads(), threads);
        let mut out = vec![0.0; 37 * 7];
        rbd_batch::rnea(&model, &mut data, &q, &v, &a, &mut out).unwrap();
        assert_eq!(bits(&out), bits(&first), "{threads} threads");
    }
}

#[test]
fn an_empty_batch_writes_nothing() {
    let model = rbd_test_support::fixtures::robot("panda_arm.urdf");
    let mut data = BatchData::new(&model).with_threads(2).unwrap();
    rbd_batch::rnea(&model, &mut data, &[], &[], &[], &mut []).unwrap();
    rbd_batch::kinetic_energy(&model, &mut data, &[], &[], &mut []).unwrap();
}

#[test]
fn wrong_lengths_name_the_argument_and_the_size_expected() {
    let model = rbd_test_support::fixtures::robot("panda_arm.urdf");
    let mut data = BatchData::new(&model);
    let (q, v, a) = common::states(&model, 3, 1);
    let mut out = vec![0.0; 3 * 7];

    // q of 20 values is no whole number of 7-value rows
    let e = rbd_batch::rnea(&model, &mut data, &q[..20], &v, &a, &mut out).unwrap_err();
    assert_eq!(
        e,
        BatchError::Rows {
            argument: "q",
            width: 7,
            found: 20
        }
    );
    assert!(
        e.to_string().starts_with("q: expected B rows of 7 values"),
        "{e}"
    );

    // v of 2 states against q's 3
    let e = rbd_batch::rnea(&model, &mut data, &q, &v[..14], &a, &mut out).unwrap_err();
    assert_eq!(
        e,
        BatchError::Length {
            argument: "v",
            states: 3,
            width: 7,
            expected: 21,
            found: 14
        }
    );
    assert_eq!(
        e.to_string(),
        "v: expected 21 values (3 states of 7, row-major), found 14"
    );

    let e = rbd_batch::aba(&model, &mut data, &q, &v, &a[..7], &mut out).unwrap_err();
    assert!(
        matches!(
            e,
            BatchError::Length {
                argument: "tau",
                ..
            }
        ),
        "{e}"
    );
    let e = rbd_batch::crba(&model, &mut data, &q, &mut out).unwrap_err();
    assert_eq!(
        e,
        BatchError::Length {
            argument: "out",
            states: 3,
            width: 49,
            expected: 147,
            found: 21
        }
    );
    let (mut t, mut r) = (vec![0.0; 9], vec![0.0; 18]);
    let e = rbd_batch::frame_placement(&model, &mut data, &q, 0, &mut t, &mut r).unwrap_err();
    assert!(
        matches!(
            e,
            BatchError::Length {
                argument: "rotation",
                expected: 27,
                ..
            }
        ),
        "{e}"
    );

    // a frame the model does not have, before any state runs
    let count = model.frames().len();
    let e = rbd_batch::frame_jacobian(
        &model,
        &mut data,
        &q,
        count,
        ReferenceFrame::World,
        &mut out,
    )
    .unwrap_err();
    assert!(matches!(e, BatchError::Frame(_)), "{e}");
    assert!(
        e.to_string()
            .contains(&format!("frame index {count} out of range")),
        "{e}"
    );

    // buffers of another model, and no thread
    let planar = rbd_test_support::fixtures::robot("planar3.urdf");
    let mut other = BatchData::new(&planar);
    let e = rbd_batch::gravity_torque(&model, &mut other, &q, &mut out).unwrap_err();
    assert!(
        matches!(
            e,
            BatchError::DataMismatch {
                expected: 7,
                found: 3,
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(data.set_threads(0), Err(BatchError::Threads));
    assert_eq!(data.threads(), 1);
}

/// A two-link planar arm, the first link massless and the second a point mass at its tip: M
/// is singular where the arm is straight (q₂ = 0), so ABA fails there and only there.
const POINT_MASS_ARM: &str = r#"<robot name="point_mass_arm">
  <link name="base"/>
  <link name="upper"/>
  <link name="fore">
    <inertial><origin xyz="1 0 0"/><mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="shoulder" type="continuous"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/></joint>
  <joint name="elbow" type="continuous"><parent link="upper"/><child link="fore"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint>
</robot>"#;

#[test]
fn a_failing_state_is_named_by_its_row_at_every_thread_count() {
    let model = Model::from_urdf_str(POINT_MASS_ARM).expect("the arm loads");
    let b = 11;
    // elbow bent everywhere but rows 4 and 9
    let mut q: Vec<f64> = (0..b).flat_map(|s| [0.1 * s as f64, 0.5]).collect();
    for s in [4, 9] {
        q[2 * s + 1] = 0.0;
    }
    let (v, tau) = (vec![0.1; 2 * b], vec![1.0; 2 * b]);
    let mut one = Data::new(&model);
    assert!(rbd_core::aba(&model, &mut one, &q[..2], &v[..2], &tau[..2]).is_ok());
    let singular = rbd_core::aba(&model, &mut one, &q[8..10], &v[..2], &tau[..2]).unwrap_err();
    for threads in [1, 2, 3, 4, 11] {
        let mut data = BatchData::new(&model).with_threads(threads).unwrap();
        let mut ddq = vec![0.0; 2 * b];
        let e = rbd_batch::aba(&model, &mut data, &q, &v, &tau, &mut ddq).unwrap_err();
        assert_eq!(
            e,
            BatchError::Dynamics {
                state: 4,
                source: singular.clone()
            },
            "{threads} threads"
        );
        assert!(e.to_string().starts_with("state 4: joint '"), "{e}");
        // the rows before it are written, as the one-state calls give them
        for s in 0..4 {
            let r = 2 * s..2 * s + 2;
            let expected = rbd_core::aba(
                &model,
                &mut one,
                &q[r.clone()],
                &v[r.clone()],
                &tau[r.clone()],
            )
            .unwrap();
            assert_eq!(bits(&ddq[r]), bits(expected), "row {s}, {threads} threads");
        }
    }
}

#[test]
fn the_first_workers_buffers_give_the_bits_of_a_batch_of_one() {
    // the Python binding's one-state calls run the rbd-core function on these buffers
    // (`BatchData::first_data_mut`), after any batch calls left them in any state
    for model in common::models() {
        let (nq, nv) = (model.nq(), model.nv());
        let (q, v, a) = common::states(&model, 5, 29);
        for f in functions(&model) {
            let mut data = BatchData::new(&model).with_threads(2).unwrap();
            let mut batch = vec![f64::NAN; 5 * f.width];
            (f.batch)(&model, &mut data, &q, &v, &a, &mut batch).unwrap();
            for s in [4, 0, 2] {
                let (qs, vs, as_) = (
                    &q[s * nq..(s + 1) * nq],
                    &v[s * nv..(s + 1) * nv],
                    &a[s * nv..(s + 1) * nv],
                );
                let mut one_row = vec![f64::NAN; f.width];
                (f.batch)(&model, &mut data, qs, vs, as_, &mut one_row).unwrap();
                let mut direct = vec![f64::NAN; f.width];
                (f.one)(&model, data.first_data_mut(), qs, vs, as_, &mut direct);
                let row = &batch[s * f.width..(s + 1) * f.width];
                assert_eq!(
                    bits(&direct),
                    bits(&one_row),
                    "{} on '{}', state {s}",
                    f.name,
                    model.name()
                );
                assert_eq!(
                    bits(&direct),
                    bits(row),
                    "{} on '{}', state {s}",
                    f.name,
                    model.name()
                );
            }
        }
    }
}
