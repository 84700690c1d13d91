//! Runs one batch function many times on prepared states at a chosen SIMD level, for
//! instruction counts per state under `valgrind --tool=callgrind` (repeatable whatever else the
//! machine is doing) or for `perf`.
//!
//! `cargo build --release --workspace --example lanes_profile`
//! `valgrind --tool=callgrind target/release/examples/lanes_profile rnea avx2 robots/panda_arm.urdf 4096 10`
//! (algorithm `rnea`, `aba`, `crba`, `placement` (the last frame's world placement), `jacobian`
//! (its Jacobian, `LocalWorldAligned`) or `loop_rnea` / `loop_aba` / `loop_crba` /
//! `loop_placement` / `loop_jacobian` for the one-state calls; level `scalar`, `portable`,
//! `avx2`, `avx512`; B states; repetitions).

use std::hint::black_box;

use rbd_batch::{BatchData, SimdLevel};
use rbd_core::{Data, Model};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(algorithm), Some(level), Some(urdf)) = (args.get(1), args.get(2), args.get(3)) else {
        eprintln!(
            "usage: lanes_profile [loop_]rnea|aba|crba|placement|jacobian LEVEL URDF [B] [REPEATS]"
        );
        std::process::exit(2);
    };
    let b: usize = args.get(4).and_then(|c| c.parse().ok()).unwrap_or(4096);
    let repeats: usize = args.get(5).and_then(|c| c.parse().ok()).unwrap_or(10);
    let Some(level) = SimdLevel::from_name(level) else {
        eprintln!("unknown level '{level}'");
        std::process::exit(2);
    };
    let model = Model::from_urdf_file(urdf).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(1);
    });
    let (nq, nv) = (model.nq(), model.nv());
    let q: Vec<f64> = (0..b * nq)
        .map(|k| ((k * 7) % 17) as f64 / 17.0 - 0.5)
        .collect();
    let v: Vec<f64> = (0..b * nv)
        .map(|k| ((k * 5) % 13) as f64 / 13.0 - 0.5)
        .collect();
    let mut out = vec![0.0; b * 6 * nv.max(nv * nv / 6 + 1)];
    let (mut translation, mut rotation) = (vec![0.0; b * 3], vec![0.0; b * 9]);
    let frame = model.frames().len() - 1;
    let lwa = rbd_batch::ReferenceFrame::LocalWorldAligned;
    let mut data = BatchData::new(&model).with_simd(level).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(1);
    });
    let mut one = Data::new(&model);
    for _ in 0..repeats {
        match algorithm.as_str() {
            "rnea" => rbd_batch::rnea(&model, &mut data, black_box(&q), &v, &v, &mut out[..b * nv])
                .unwrap(),
            "aba" => rbd_batch::aba(&model, &mut data, black_box(&q), &v, &v, &mut out[..b * nv])
                .unwrap(),
            "crba" => {
                rbd_batch::crba(&model, &mut data, black_box(&q), &mut out[..b * nv * nv]).unwrap()
            }
            "placement" => rbd_batch::frame_placement(
                &model,
                &mut data,
                black_box(&q),
                frame,
                &mut translation,
                &mut rotation,
            )
            .unwrap(),
            "jacobian" => rbd_batch::frame_jacobian(
                &model,
                &mut data,
                black_box(&q),
                frame,
                lwa,
                &mut out[..b * 6 * nv],
            )
            .unwrap(),
            "loop_crba" => {
                for s in 0..b {
                    let mass = rbd_core::crba(&model, &mut one, &q[s * nq..(s + 1) * nq]);
                    let row = &mut out[s * nv * nv..(s + 1) * nv * nv];
                    for (c, col) in row.chunks_exact_mut(nv).enumerate() {
                        col.copy_from_slice(mass.col_as_slice(c));
                    }
                }
            }
            "loop_placement" => {
                for s in 0..b {
                    rbd_core::forward_kinematics(&model, &mut one, &q[s * nq..(s + 1) * nq]);
                    let pose = rbd_core::frame_placement(&model, &one, frame);
                    translation[s * 3..(s + 1) * 3].copy_from_slice(pose.translation.as_slice());
                    for k in 0..9 {
                        rotation[s * 9 + k] = pose.rotation[(k / 3, k % 3)];
                    }
                }
            }
            "loop_jacobian" => {
                for s in 0..b {
                    rbd_core::forward_kinematics(&model, &mut one, &q[s * nq..(s + 1) * nq]);
                    let j = &mut out[s * 6 * nv..(s + 1) * 6 * nv];
                    let j = faer::MatMut::from_row_major_slice_mut(j, 6, nv);
                    rbd_jacobian::frame_jacobian(&model, &one, frame, lwa, j).unwrap();
                }
            }
            "loop_rnea" | "loop_aba" => {
                for s in 0..b {
                    let (qs, vs) = (&q[s * nq..(s + 1) * nq], &v[s * nv..(s + 1) * nv]);
                    let y = if algorithm == "loop_rnea" {
                        rbd_core::rnea(&model, &mut one, qs, vs, vs)
                    } else {
                        rbd_core::aba(&model, &mut one, qs, vs, vs).unwrap()
                    };
                    out[s * nv..(s + 1) * nv].copy_from_slice(y);
                }
            }
            other => {
                eprintln!("unknown algorithm '{other}'");
                std::process::exit(2);
            }
        }
        black_box(&out);
    }
}
