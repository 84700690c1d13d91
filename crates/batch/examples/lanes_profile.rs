//! Runs one batch function many times on prepared states at a chosen SIMD level, for
//! instruction counts per state under `valgrind --tool=callgrind` (repeatable whatever else the
//! machine is doing) or for `perf`.
//!
//! `cargo build --release --workspace --example lanes_profile`
//! `valgrind --tool=callgrind target/release/examples/lanes_profile rnea avx2 robots/panda_arm.urdf 4096 10`
//! (algorithm `rnea`, `aba` or `loop_rnea` / `loop_aba` for the one-state calls; level
//! `scalar`, `portable`, `avx2`, `avx512`; B states; repetitions).

use std::hint::black_box;

use rbd_batch::{BatchData, SimdLevel};
use rbd_core::{Data, Model};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(algorithm), Some(level), Some(urdf)) = (args.get(1), args.get(2), args.get(3)) else {
        eprintln!("usage: lanes_profile rnea|aba|loop_rnea|loop_aba LEVEL URDF [B] [REPEATS]");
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
    let mut out = vec![0.0; b * nv];
    let mut data = BatchData::new(&model).with_simd(level).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(1);
    });
    let mut one = Data::new(&model);
    for _ in 0..repeats {
        match algorithm.as_str() {
            "rnea" => rbd_batch::rnea(&model, &mut data, black_box(&q), &v, &v, &mut out).unwrap(),
            "aba" => rbd_batch::aba(&model, &mut data, black_box(&q), &v, &v, &mut out).unwrap(),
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
