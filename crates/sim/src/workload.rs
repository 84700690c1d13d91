//! Deterministic workloads for benchmarks and tests: random states of any model, and the
//! generated spatial chains of the scaling runs. The same seed gives the same numbers on every
//! machine.

use rbd_core::Model;

/// Deterministic uniform numbers in [0, 1) (splitmix64).
struct Uniform(u64);

impl Uniform {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// `count` deterministic states `[q, v, a]`: q uniform within the joint limits (clamped to
/// ±π, so unlimited joints sample a full turn; a free flyer anywhere in [−1, 1]³ m with a
/// unit quaternion drawn in the 4-cube and normalised, a planar joint anywhere in [−1, 1]² m
/// at an angle uniform in [−π, π]), v and a uniform in [−2, 2]. The same
/// `seed` gives the same states on every machine.
pub fn random_states(model: &Model, count: usize, seed: u64) -> Vec<[Vec<f64>; 3]> {
    let mut rng = Uniform(seed);
    (0..count)
        .map(|_| {
            let mut q = Vec::with_capacity(model.nq());
            for j in model.joints() {
                if j.kind == rbd_core::JointKind::FreeFlyer {
                    q.extend((0..3).map(|_| rng.range(-1.0, 1.0)));
                    let quat: Vec<f64> = (0..4).map(|_| rng.range(-1.0, 1.0)).collect();
                    let norm = quat.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-3);
                    q.extend(quat.iter().map(|x| x / norm));
                    continue;
                }
                if j.kind == rbd_core::JointKind::Planar {
                    q.extend((0..2).map(|_| rng.range(-1.0, 1.0)));
                    let (s, c) = rng
                        .range(-std::f64::consts::PI, std::f64::consts::PI)
                        .sin_cos();
                    q.extend([c, s]);
                    continue;
                }
                let lo = j.limits.lower.max(-std::f64::consts::PI);
                let hi = j.limits.upper.min(std::f64::consts::PI);
                q.push(rng.range(lo, hi));
            }
            let v = (0..model.nv()).map(|_| rng.range(-2.0, 2.0)).collect();
            let a = (0..model.nv()).map(|_| rng.range(-2.0, 2.0)).collect();
            [q, v, a]
        })
        .collect()
}

/// A spatial chain of `n` revolute joints for the scaling runs: link k is a 1 kg, 0.1 m
/// cylinder-like body (inertia of a slender rod plus a small symmetric part) whose joint turns
/// about z, y, x in turn, so that the arm is fully spatial; each joint sits 0.1 m along the
/// previous link. Limits ±π. The tip frame is link `l{n}`.
pub fn scaling_chain(n: usize) -> Result<Model, rbd_core::UrdfError> {
    use std::fmt::Write;
    let mut s = format!("<robot name=\"chain{n}\">\n<link name=\"l0\"/>\n");
    let axes = ["0 0 1", "0 1 0", "1 0 0"];
    for k in 1..=n {
        let _ = write!(
            s,
            "<link name=\"l{k}\"><inertial><origin xyz=\"0 0 0.05\"/><mass value=\"1\"/>\
             <inertia ixx=\"0.0012\" ixy=\"0\" ixz=\"0\" iyy=\"0.0012\" iyz=\"0\" izz=\"0.0004\"/>\
             </inertial></link>\n\
             <joint name=\"j{k}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{k}\"/>\
             <origin xyz=\"0 0 {}\"/><axis xyz=\"{}\"/>\
             <limit lower=\"-3.14159\" upper=\"3.14159\" effort=\"100\" velocity=\"10\"/></joint>\n",
            k - 1,
            if k == 1 { 0.0 } else { 0.1 },
            axes[(k - 1) % 3],
        );
    }
    s.push_str("</robot>\n");
    Model::from_urdf_str(&s)
}
