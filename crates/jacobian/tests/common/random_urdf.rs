//! Random URDF text: chains or trees of revolute, continuous, prismatic and fixed joints with
//! random axes, origins and inertias, for property tests through `Model::from_urdf_str`.

use super::Rng;

/// A generated robot: its URDF text and how many movable and fixed joints it has.
#[derive(Clone, Debug)]
pub struct RandomRobot {
    pub urdf: String,
    pub movable: usize,
    pub fixed: usize,
}

fn vec3(rng: &mut Rng, lo: f64, hi: f64) -> [f64; 3] {
    [
        rng.uniform(lo, hi),
        rng.uniform(lo, hi),
        rng.uniform(lo, hi),
    ]
}

fn fmt3(v: [f64; 3]) -> String {
    format!("{} {} {}", v[0], v[1], v[2])
}

fn link(name: &str, rng: &mut Rng) -> String {
    let mass = rng.uniform(0.2, 3.0);
    let com = vec3(rng, -0.3, 0.3);
    let rpy = vec3(rng, -3.0, 3.0);
    // principal moments that satisfy the triangle inequality
    let (a, b) = (rng.uniform(0.01, 0.2), rng.uniform(0.01, 0.2));
    let c = rng.uniform((a - b).abs() + 0.001, a + b);
    format!(
        r#"  <link name="{name}">
    <inertial>
      <origin xyz="{}" rpy="{}"/>
      <mass value="{mass}"/>
      <inertia ixx="{a}" ixy="0" ixz="0" iyy="{b}" iyz="0" izz="{c}"/>
    </inertial>
  </link>
"#,
        fmt3(com),
        fmt3(rpy)
    )
}

/// A robot with `movable` DOFs and up to 3 fixed joints scattered among them. `tree`: each
/// new link hangs from a random earlier link; otherwise from the previous one (a chain).
pub fn random_robot(seed: u64, movable: usize, tree: bool) -> RandomRobot {
    let mut rng = Rng::new(seed);
    let fixed = rng.below(4);
    let total = movable + fixed;
    // which of the `total` joints are fixed
    let mut is_fixed = vec![false; total];
    let mut placed = 0;
    while placed < fixed {
        let k = rng.below(total);
        if !is_fixed[k] {
            is_fixed[k] = true;
            placed += 1;
        }
    }
    let mut text = String::from("<?xml version=\"1.0\"?>\n<robot name=\"random\">\n");
    text += &link("link0", &mut rng);
    for (k, &fixed_joint) in is_fixed.iter().enumerate() {
        let child = k + 1;
        let parent = if tree { rng.below(child) } else { child - 1 };
        let xyz = vec3(&mut rng, -0.6, 0.6);
        let rpy = vec3(&mut rng, -3.0, 3.0);
        let kind = if fixed_joint {
            "fixed"
        } else {
            match rng.below(3) {
                0 => "revolute",
                1 => "continuous",
                _ => "prismatic",
            }
        };
        let mut axis = vec3(&mut rng, -1.0, 1.0);
        let norm = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2])
            .sqrt()
            .max(1e-3);
        axis.iter_mut().for_each(|a| *a /= norm);
        let extra = match kind {
            "fixed" => String::new(),
            "prismatic" => format!(
                "    <axis xyz=\"{}\"/>\n    <limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"5\"/>\n",
                fmt3(axis)
            ),
            "revolute" => format!(
                "    <axis xyz=\"{}\"/>\n    <limit lower=\"-3.1\" upper=\"3.1\" effort=\"10\" velocity=\"5\"/>\n",
                fmt3(axis)
            ),
            _ => format!("    <axis xyz=\"{}\"/>\n", fmt3(axis)),
        };
        text += &format!(
            "  <joint name=\"joint{child}\" type=\"{kind}\">\n    <parent link=\"link{parent}\"/>\n    <child link=\"link{child}\"/>\n    <origin xyz=\"{}\" rpy=\"{}\"/>\n{extra}  </joint>\n",
            fmt3(xyz),
            fmt3(rpy)
        );
        text += &link(&format!("link{child}"), &mut rng);
    }
    text += "</robot>\n";
    RandomRobot {
        urdf: text,
        movable,
        fixed,
    }
}

/// Random joint positions (rad or m) and velocities in [−2, 2] for `model`.
pub fn random_state(model: &rbd_core::Model, rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
    let q = model
        .joints()
        .iter()
        .map(|j| match j.kind {
            rbd_core::JointKind::Prismatic => rng.uniform(-1.0, 1.0),
            _ => rng.uniform(-3.1, 3.1),
        })
        .collect();
    let v = (0..model.nv()).map(|_| rng.uniform(-2.0, 2.0)).collect();
    (q, v)
}
