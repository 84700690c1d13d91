//! Runs one dynamics algorithm many times on prepared states, for instruction counts under
//! `valgrind --tool=callgrind` (repeatable whatever else the machine is doing) or `perf`.
//!
//! `cargo build --release --example profile`
//! `RBD_INSTRUCTION_SET=baseline valgrind --tool=callgrind target/release/examples/profile crba robots/panda_arm.urdf 10000`
//! (valgrind 3.19 does not decode every AVX instruction of the recursions' AVX2 copies:
//! `rbd_core::instruction_set`; the instruction counts in docs/performance.md are the baseline's)

use std::hint::black_box;

use rbd::core::{
    Data, Force, Model, aba, aba_derivatives, aba_with_forces, crba, forward_kinematics,
    forward_kinematics_velocity, nonlinear_effects, rnea, rnea_derivatives, rnea_with_forces,
};
use rbd::jacobian::{ReferenceFrame, frame_bias_acceleration, frame_jacobian};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(algorithm), Some(urdf)) = (args.get(1), args.get(2)) else {
        eprintln!(
            "usage: profile fk|rnea|crba|aba|nle|jacobian|jdot_qdot|rnea_fext|aba_fext|rnea_derivatives|aba_derivatives URDF [CALLS]"
        );
        std::process::exit(2);
    };
    let calls: usize = args.get(3).and_then(|c| c.parse().ok()).unwrap_or(10_000);
    // a fifth argument `floating` puts the model on a free flyer (LoadOptions::floating_base)
    let floating = args.get(4).is_some_and(|a| a == "floating");
    let options = rbd::core::LoadOptions::default().with_floating_base(floating);
    let model = match Model::from_urdf_file_with(urdf, options) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    let n = model.nv();
    let states: Vec<Vec<f64>> = (0..64)
        .map(|k| {
            (0..model.nq())
                .map(|i| ((k * 7 + i * 13) % 17) as f64 / 17.0 - 0.5)
                .collect()
        })
        .collect();
    // one external force per joint, none of them zero (the `_fext` variants)
    let fext: Vec<Force> = (0..model.joints().len())
        .map(|j| {
            let s = 1.0 + j as f64;
            Force::new([s, -0.5 * s, 0.25].into(), [0.1, 0.2 * s, -0.3].into())
        })
        .collect();
    let mut data = Data::new(&model);
    // the Jacobian of the last frame (the tool of a chain), after forward kinematics
    let frame = model.frames().len() - 1;
    let mut jacobian = faer::Mat::<f64>::zeros(6, n);
    for c in 0..calls {
        // q is the whole row (nq), v and a its first nv entries
        let x = black_box(&states[c % states.len()]);
        let y = &x[..n];
        match algorithm.as_str() {
            "fk" => forward_kinematics(&model, &mut data, x),
            "rnea" => {
                black_box(rnea(&model, &mut data, x, y, y));
            }
            "crba" => {
                black_box(crba(&model, &mut data, x));
            }
            "aba" => {
                let _ = black_box(aba(&model, &mut data, x, y, y));
            }
            "rnea_fext" => {
                black_box(rnea_with_forces(
                    &model,
                    &mut data,
                    x,
                    y,
                    y,
                    black_box(&fext),
                ));
            }
            "aba_fext" => {
                let _ = black_box(aba_with_forces(
                    &model,
                    &mut data,
                    x,
                    y,
                    y,
                    black_box(&fext),
                ));
            }
            "nle" => {
                black_box(nonlinear_effects(&model, &mut data, x, y));
            }
            "rnea_derivatives" => {
                rnea_derivatives(&model, &mut data, x, y, y);
                black_box(&data.dtau_dq);
            }
            "aba_derivatives" => {
                let _ = black_box(aba_derivatives(&model, &mut data, x, y, y));
            }
            "jacobian" => {
                forward_kinematics(&model, &mut data, x);
                let _ = black_box(frame_jacobian(
                    &model,
                    &data,
                    frame,
                    ReferenceFrame::LocalWorldAligned,
                    jacobian.as_mut(),
                ));
            }
            "jdot_qdot" => {
                forward_kinematics_velocity(&model, &mut data, x, y);
                let _ = black_box(frame_bias_acceleration(&model, &data, frame));
            }
            other => {
                eprintln!("unknown algorithm {other}");
                std::process::exit(2);
            }
        }
    }
}
