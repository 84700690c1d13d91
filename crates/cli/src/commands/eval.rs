//! `rbd-sim eval`: the dynamics (RNEA, CRBA, N, g, ABA) and a frame's placement, Jacobian and
//! J̇q̇ at one state or a batch of states; with `--with`, the centre of mass, centroidal
//! momentum and the regressor too ([`super::eval_with`]); with `--derivatives`, the analytical
//! derivatives of RNEA and ABA.

use std::collections::BTreeMap;
use std::fs;
use std::path::PathBuf;

use clap::Args;
use nalgebra::Vector3;
use rbd_core::{
    Data, Force, Model, aba_derivatives_with_forces, aba_with_forces, crba,
    forward_kinematics_velocity, frame_placement, gravity_torque, nonlinear_effects_with_forces,
    rnea_derivatives_with_forces, rnea_with_forces,
};
use rbd_jacobian::{ReferenceFrame, frame_bias_acceleration, frame_jacobian};
use serde::{Deserialize, Serialize};

use super::eval_with::{Extra, Extras, evaluate_extras, parse_with};
use super::model_args::{
    FloatingBaseArg, JointOrderArg, MimicArg, independent_joints, load_model_with, mimic_reduction,
    model_warnings, reduces,
};

/// Arguments of `rbd-sim eval`.
#[derive(Args, Debug, Default)]
pub struct EvalArgs {
    /// URDF file.
    #[arg(long, value_name = "FILE")]
    pub urdf: PathBuf,
    /// Joint positions, comma-separated, rad or m, in joint order.
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub q: Option<String>,
    /// Joint velocities (default zero).
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub v: Option<String>,
    /// Joint accelerations (default zero).
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    pub a: Option<String>,
    /// Joint torques: also report ABA forward dynamics.
    #[arg(long, value_name = "TAU", allow_hyphen_values = true)]
    pub tau: Option<String>,
    /// Frame for placement, Jacobian and J̇q̇ (default: the last link of the file's tree walk).
    #[arg(long, value_name = "NAME")]
    pub frame: Option<String>,
    /// Gravity gx,gy,gz in m/s² (default 0,0,-9.81).
    #[arg(long, value_name = "G", allow_hyphen_values = true)]
    pub gravity: Option<String>,
    /// A JSON array of {"q", "v", "a", "tau", "fext"} objects to evaluate in a batch ("fext":
    /// {"JOINT": [fx, fy, fz, nx, ny, nz], …}, external forces in each joint's frame).
    #[arg(long, value_name = "FILE", conflicts_with = "q")]
    pub states: Option<PathBuf>,
    /// Sibling joint order (`--joint-order`).
    #[command(flatten)]
    pub joint_order: JointOrderArg,
    /// A floating base (`--floating-base`).
    #[command(flatten)]
    pub floating_base: FloatingBaseArg,
    /// Mimic joints as constraints (`--mimic`): q, v, a, τ and every output in the independent
    /// joints' coordinates (`--with` and a states entry's `fext` are refused).
    #[command(flatten)]
    pub mimic: MimicArg,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Also report these, comma-separated: `com` (com, com_velocity, com_acceleration,
    /// com_jacobian), `centroidal` (centroidal_momentum, centroidal_momentum_matrix,
    /// centroidal_momentum_matrix_dot), `regressor`, `minv`.
    #[arg(long, value_name = "LIST")]
    pub with: Option<String>,
    /// Also report the analytical derivatives of the dynamics (nv × nv, row i = output i, q in
    /// the tangent space): `dtau_dq`, `dtau_dv` of RNEA at (q, v, a), and with `tau`,
    /// `dddq_dq`, `dddq_dv` of ABA at (q, v, τ); with the state's `fext`.
    #[arg(long)]
    pub derivatives: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct State {
    q: Vec<f64>,
    v: Option<Vec<f64>>,
    a: Option<Vec<f64>>,
    tau: Option<Vec<f64>>,
    /// External forces by joint name: `[fx, fy, fz, nx, ny, nz]` (N, N·m) on the body the joint
    /// moves, in the joint's URDF frame, the moment about its origin (Pinocchio's `fext`).
    fext: Option<BTreeMap<String, Vec<f64>>>,
}

/// The external forces of a states entry, one per joint of the model (zero where the entry
/// names none); `what` names the key in errors (`state 3: \`fext\``).
fn external_forces(
    model: &Model,
    what: &str,
    fext: &BTreeMap<String, Vec<f64>>,
) -> Result<Vec<Force>, String> {
    let mut forces = vec![Force::ZERO; model.joints().len()];
    for (name, values) in fext {
        let Some(j) = model.joint_index(name) else {
            let joints: Vec<&str> = model.joint_names().collect();
            return Err(format!(
                "{what}: no joint named '{name}' (joints: {})",
                joints.join(", ")
            ));
        };
        if values.len() != 6 {
            return Err(format!(
                "{what}: '{name}': expected 6 numbers [fx, fy, fz, nx, ny, nz], found {}",
                values.len()
            ));
        }
        if let Some(x) = values.iter().find(|x| !x.is_finite()) {
            return Err(format!("{what}: '{name}': {x} is not a finite number"));
        }
        forces[j] = Force::new(
            Vector3::new(values[0], values[1], values[2]),
            Vector3::new(values[3], values[4], values[5]),
        );
    }
    Ok(forces)
}

/// Parses a comma-separated vector; `what` names the flag in errors.
pub fn parse_vector(what: &str, text: &str) -> Result<Vec<f64>, String> {
    text.split(',')
        .map(|x| {
            let x = x.trim();
            x.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("{what}: `{x}` is not a finite number"))
        })
        .collect()
}

/// Everything `rbd-sim eval` reports for one state (SI units, joint order). Every number is
/// finite: a state whose results overflow is an error naming the quantity.
#[derive(Clone, Debug, Serialize)]
pub struct Evaluation {
    /// Joint names, in the order of every vector.
    pub joint_names: Vec<String>,
    /// The name of each velocity coordinate (the joint's, with `[k]` for the floating base's
    /// six), for messages.
    #[serde(skip)]
    pub dof_names: Vec<String>,
    /// Inverse dynamics τ = M a + C v + g − Σ Jᵀ f_ext (RNEA; the last term with a states
    /// entry's `fext` only), N·m or N.
    pub tau: Vec<f64>,
    /// Joint-space inertia M(q) (CRBA), rows.
    pub mass_matrix: Vec<Vec<f64>>,
    /// Nonlinear effects N = C v + g − Σ Jᵀ f_ext (with `fext`, so that τ = M a + N still).
    pub nonlinear_effects: Vec<f64>,
    /// Gravity torque g(q).
    pub gravity_torque: Vec<f64>,
    /// Forward dynamics (ABA) under the given τ (and `fext`), rad/s² or m/s²; absent without
    /// `--tau`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ddq: Option<Vec<f64>>,
    /// The frame of the quantities below.
    pub frame: String,
    /// World rotation of the frame, rows.
    pub rotation: [[f64; 3]; 3],
    /// World position of the frame origin, m.
    pub translation: [f64; 3],
    /// 6×n frame Jacobian, LocalWorldAligned, `[linear; angular]` rows.
    pub jacobian: Vec<Vec<f64>>,
    /// J̇q̇ of the frame, LocalWorldAligned, `[linear; angular]`.
    pub jdot_qdot: [f64; 6],
    /// What `--with` asked for (nothing without it).
    #[serde(flatten)]
    pub extras: Extras,
    /// With `--derivatives`: the analytical derivatives (see [`Derivatives`]).
    #[serde(flatten)]
    pub derivatives: Option<Derivatives>,
}

/// What `--derivatives` adds, each nv × nv as rows (row i = output i, column j = input j, q in
/// the tangent space: `q ⊕ δq` as `integrate`): ∂τ/∂q and ∂τ/∂v of RNEA at (q, v, a) and, with
/// τ, ∂q̈/∂q and ∂q̈/∂v of ABA at (q, v, τ); external forces held in their joint frames.
#[derive(Clone, Debug, Serialize)]
pub struct Derivatives {
    /// ∂τ/∂q, N·m per rad (or per m).
    pub dtau_dq: Vec<Vec<f64>>,
    /// ∂τ/∂v, N·m·s per rad.
    pub dtau_dv: Vec<Vec<f64>>,
    /// ∂q̈/∂q, 1/s²; absent without τ.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dddq_dq: Option<Vec<Vec<f64>>>,
    /// ∂q̈/∂v, 1/s; absent without τ.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dddq_dv: Option<Vec<Vec<f64>>>,
}

impl Derivatives {
    /// The matrices present, by key.
    pub fn matrices(&self) -> Vec<(&'static str, &Vec<Vec<f64>>)> {
        let mut out = vec![("dtau_dq", &self.dtau_dq), ("dtau_dv", &self.dtau_dv)];
        if let (Some(dq), Some(dv)) = (&self.dddq_dq, &self.dddq_dv) {
            out.push(("dddq_dq", dq));
            out.push(("dddq_dv", dv));
        }
        out
    }
}

impl Evaluation {
    /// The first non-finite number, named by quantity and joint (or by index for the frame's
    /// quantities), with its value.
    fn first_non_finite(&self) -> Option<(String, f64)> {
        let names = &self.dof_names;
        let per_joint = |what: &str, x: &[f64]| {
            let i = x.iter().position(|x| !x.is_finite())?;
            Some((format!("{what} at joint '{}'", names[i]), x[i]))
        };
        let indexed = |what: &str, x: &[f64]| {
            let i = x.iter().position(|x| !x.is_finite())?;
            Some((format!("{what}[{i}]"), x[i]))
        };
        let mass = self.mass_matrix.iter().enumerate().find_map(|(i, row)| {
            let j = row.iter().position(|x| !x.is_finite())?;
            Some((
                format!("mass_matrix at joints '{}', '{}'", names[i], names[j]),
                row[j],
            ))
        });
        let rows = |what: &str, rows: &[Vec<f64>]| {
            rows.iter()
                .enumerate()
                .find_map(|(i, r)| indexed(&format!("{what}[{i}]"), r))
        };
        let rotation: Vec<Vec<f64>> = self.rotation.iter().map(|r| r.to_vec()).collect();
        per_joint("tau", &self.tau)
            .or(mass)
            .or_else(|| per_joint("nonlinear_effects", &self.nonlinear_effects))
            .or_else(|| per_joint("gravity_torque", &self.gravity_torque))
            .or_else(|| self.ddq.as_ref().and_then(|d| per_joint("ddq", d)))
            .or_else(|| rows("rotation", &rotation))
            .or_else(|| indexed("translation", &self.translation))
            .or_else(|| rows("jacobian", &self.jacobian))
            .or_else(|| indexed("jdot_qdot", &self.jdot_qdot))
            .or_else(|| self.extras.first_non_finite())
            .or_else(|| {
                let d = self.derivatives.as_ref()?;
                d.matrices().into_iter().find_map(|(what, r)| rows(what, r))
            })
    }
}

/// Evaluates the states `rbd-sim eval` was given: the model (with `--gravity`), the frame and
/// one [`Evaluation`] per state. An input or a result that is not finite is an error.
pub fn evaluate_states(args: &EvalArgs) -> Result<(Model, Vec<Evaluation>), String> {
    let mut model = load_model_with(&args.urdf, args.joint_order, args.floating_base)?;
    if let Some(g) = &args.gravity {
        let g = parse_vector("--gravity", g)?;
        if g.len() != 3 {
            return Err(format!(
                "--gravity: expected 3 values gx,gy,gz, found {}",
                g.len()
            ));
        }
        model.set_gravity(Vector3::new(g[0], g[1], g[2]));
    }
    let with: Vec<Extra> = args
        .with
        .as_deref()
        .map(parse_with)
        .transpose()?
        .unwrap_or_default();
    for w in model_warnings(&model, args.mimic) {
        eprintln!("warning: {}: {w}", args.urdf.display());
    }
    let frame = match &args.frame {
        Some(name) => model
            .frame_index(name)
            .ok_or_else(|| format!("{}: --frame: no link named '{name}'", args.urdf.display()))?,
        None => model.frames().len() - 1,
    };
    let batch = args.states.is_some();
    let states: Vec<State> = match (&args.states, &args.q) {
        (Some(path), _) => {
            let text = fs::read_to_string(path)
                .map_err(|e| format!("{}: cannot read file: {e}", path.display()))?;
            serde_json::from_str(&text).map_err(|e| {
                format!(
                    "{}: expected a JSON array of {{\"q\", \"v\", \"a\", \"tau\", \"fext\"}} objects: {e}",
                    path.display()
                )
            })?
        }
        (None, Some(q)) => vec![State {
            q: parse_vector("--q", q)?,
            v: args
                .v
                .as_deref()
                .map(|v| parse_vector("--v", v))
                .transpose()?,
            a: args
                .a
                .as_deref()
                .map(|a| parse_vector("--a", a))
                .transpose()?,
            tau: args
                .tau
                .as_deref()
                .map(|t| parse_vector("--tau", t))
                .transpose()?,
            fext: None,
        }],
        (None, None) => return Err("eval needs --q (or --states FILE)".into()),
    };
    if let (Some(path), true) = (&args.states, states.is_empty()) {
        return Err(format!(
            "{}: no states to evaluate (the array is empty)",
            path.display()
        ));
    }
    if reduces(&model, args.mimic) {
        if args.derivatives {
            return Err(format!(
                "{}: --derivatives is not available with --mimic (the reduced derivatives are not implemented)",
                args.urdf.display()
            ));
        }
        let out = evaluate_mimic(args, &model, frame, &states, !with.is_empty())?;
        return Ok((model, out));
    }
    let mut data = Data::new(&model);
    let mut out = Vec::with_capacity(states.len());
    for (k, s) in states.iter().enumerate() {
        let at = |what: &str| {
            if batch {
                format!("state {k}: `{what}`")
            } else {
                format!("--{what}")
            }
        };
        let zeros = vec![0.0; model.nv()];
        let v = s.v.as_deref().unwrap_or(&zeros);
        let a = s.a.as_deref().unwrap_or(&zeros);
        model
            .check_configuration(&at("q"), &s.q)
            .map_err(|e| e.to_string())?;
        for (what, x) in [("v", Some(v)), ("a", Some(a)), ("tau", s.tau.as_deref())] {
            if let Some(x) = x {
                model
                    .check_vector(&at(what), x)
                    .map_err(|e| e.to_string())?;
            }
        }
        let fext = match &s.fext {
            Some(fext) => external_forces(&model, &at("fext"), fext)?,
            None => vec![Force::ZERO; model.joints().len()],
        };
        // an algorithm that refuses the state (ABA on a subtree without inertia) names it
        let mut evaluation = evaluate(
            &model,
            &mut data,
            frame,
            &s.q,
            v,
            a,
            s.tau.as_deref(),
            &fext,
        )
        .map_err(|e| format!("{}: {}: {e}", args.urdf.display(), at("tau")))?;
        evaluation.extras = evaluate_extras(&model, &mut data, &with, &s.q, v, a).map_err(|e| {
            let state = if batch {
                format!("state {k}: ")
            } else {
                String::new()
            };
            format!("{}: {state}--with minv: {e}", args.urdf.display())
        })?;
        if args.derivatives {
            evaluation.derivatives = Some(
                derivatives(&model, &mut data, &s.q, v, a, s.tau.as_deref(), &fext)
                    .map_err(|e| format!("{}: {}: {e}", args.urdf.display(), at("tau")))?,
            );
        }
        if let Some((what, value)) = evaluation.first_non_finite() {
            let state = if batch {
                format!("state {k}: ")
            } else {
                String::new()
            };
            return Err(format!(
                "{state}{what} is {value}, not a finite number: the inputs overflow f64 \
                 arithmetic, or the model cannot be evaluated there"
            ));
        }
        out.push(evaluation);
    }
    Ok((model, out))
}

/// `rbd-sim eval`.
pub fn eval(args: &EvalArgs) -> Result<(), String> {
    let (model, out) = evaluate_states(args)?;
    if args.json {
        let text = if args.states.is_some() {
            serde_json::to_string(&out)
        } else {
            serde_json::to_string(&out[0])
        };
        outln!("{}", text.map_err(|e| e.to_string())?);
        return Ok(());
    }
    let names = out.first().map_or(Vec::new(), |e| e.joint_names.clone());
    outln!(
        "{} ({} DOF), frame {}; joints: {}",
        model.name(),
        out.first().map_or(model.nv(), |e| e.tau.len()),
        out.first().map_or("", |e| e.frame.as_str()),
        names.join(", ")
    );
    // numbers as --json writes them (shortest round-trip form); all are finite by now
    let list = |x: &[f64]| serde_json::to_string(x).unwrap_or_default();
    for (k, e) in out.iter().enumerate() {
        if out.len() > 1 {
            outln!("state {k}:");
        }
        outln!("  {:<18} {}", "tau", list(&e.tau));
        outln!(
            "  {:<18} {}",
            "nonlinear_effects",
            list(&e.nonlinear_effects)
        );
        outln!("  {:<18} {}", "gravity_torque", list(&e.gravity_torque));
        if let Some(ddq) = &e.ddq {
            outln!("  {:<18} {}", "ddq", list(ddq));
        }
        outln!("  {:<18} {}", "translation", list(&e.translation));
        outln!("  {:<18} {}", "jdot_qdot", list(&e.jdot_qdot));
        for (what, x) in e.extras.vectors() {
            outln!("  {what:<18} {}", list(x));
        }
        for (what, rows) in [
            ("mass_matrix", &e.mass_matrix),
            ("rotation", &e.rotation.iter().map(|r| r.to_vec()).collect()),
            ("jacobian", &e.jacobian),
        ] {
            outln!("  {what}:");
            for r in rows {
                outln!("    {}", list(r));
            }
        }
        for (what, rows) in e.extras.matrices() {
            outln!("  {what}:");
            for r in rows {
                outln!("    {}", list(r));
            }
        }
        for (what, rows) in e.derivatives.iter().flat_map(Derivatives::matrices) {
            outln!("  {what}:");
            for r in rows {
                outln!("    {}", list(r));
            }
        }
    }
    Ok(())
}

/// `--derivatives` at one state: RNEA's at (q, v, a) and, with τ, ABA's at (q, v, τ), with the
/// forces `fext` (all zero without a `fext` key, which gives the values without forces).
fn derivatives(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    tau: Option<&[f64]>,
    fext: &[Force],
) -> Result<Derivatives, String> {
    rnea_derivatives_with_forces(model, data, q, v, a, fext);
    let (dtau_dq, dtau_dv) = (
        rows_of(data.dtau_dq.as_ref()),
        rows_of(data.dtau_dv.as_ref()),
    );
    let (dddq_dq, dddq_dv) = match tau {
        Some(tau) => {
            aba_derivatives_with_forces(model, data, q, v, tau, fext).map_err(|e| e.to_string())?;
            (
                Some(rows_of(data.ddq_dq.as_ref())),
                Some(rows_of(data.ddq_dv.as_ref())),
            )
        }
        None => (None, None),
    };
    Ok(Derivatives {
        dtau_dq,
        dtau_dv,
        dddq_dq,
        dddq_dv,
    })
}

fn rows_of(m: faer::MatRef<'_, f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

/// Everything `eval` reports at one state; `fext` has one force per joint (all zero without a
/// `fext` key, which gives exactly the values without forces).
#[allow(clippy::too_many_arguments)]
fn evaluate(
    model: &Model,
    data: &mut Data,
    frame: usize,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    tau: Option<&[f64]>,
    fext: &[Force],
) -> Result<Evaluation, String> {
    let n = model.nv();
    let inverse = rnea_with_forces(model, data, q, v, a, fext).to_vec();
    let mass_matrix = rows_of(crba(model, data, q).as_ref());
    let nle = nonlinear_effects_with_forces(model, data, q, v, fext).to_vec();
    let gravity = gravity_torque(model, data, q).to_vec();
    let ddq = match tau {
        Some(tau) => Some(
            aba_with_forces(model, data, q, v, tau, fext)
                .map_err(|e| e.to_string())?
                .to_vec(),
        ),
        None => None,
    };
    forward_kinematics_velocity(model, data, q, v);
    let pose = frame_placement(model, data, frame);
    let r = pose.rotation;
    let mut j = faer::Mat::zeros(6, n);
    frame_jacobian(
        model,
        data,
        frame,
        ReferenceFrame::LocalWorldAligned,
        j.as_mut(),
    )
    .map_err(|e| format!("jacobian: {e}"))?;
    let bias =
        frame_bias_acceleration(model, data, frame).map_err(|e| format!("jdot_qdot: {e}"))?;
    Ok(Evaluation {
        joint_names: model.joint_names().map(str::to_owned).collect(),
        dof_names: (0..n).map(|k| model.dof_name(k)).collect(),
        tau: inverse,
        mass_matrix,
        nonlinear_effects: nle,
        gravity_torque: gravity,
        ddq,
        frame: model.frames()[frame].name.clone(),
        rotation: [0, 1, 2].map(|i| [r[(i, 0)], r[(i, 1)], r[(i, 2)]]),
        translation: [pose.translation.x, pose.translation.y, pose.translation.z],
        jacobian: rows_of(j.as_ref()),
        jdot_qdot: bias.to_array(),
        extras: Extras::default(),
        derivatives: None,
    })
}

/// `eval --mimic`: every state in the reduced coordinates of the model's mimic tags
/// ([`rbd_core::MimicReduction`]): τ = Gᵀ τ_full, M = Gᵀ M_full G, N, g reduced, ddq by
/// Cholesky of the reduced M, the frame's J = J_full G and J̇q̇ at (q_full, G v).
fn evaluate_mimic(
    args: &EvalArgs,
    model: &Model,
    frame: usize,
    states: &[State],
    with: bool,
) -> Result<Vec<Evaluation>, String> {
    let urdf = args.urdf.display();
    if with {
        return Err(format!(
            "{urdf}: --with is not available with --mimic (the reduced com, centroidal, regressor and minv are not implemented)"
        ));
    }
    let mut reduction = mimic_reduction(&args.urdf, model)?;
    let (nq, nr) = (reduction.nq(), reduction.nv());
    let joints = independent_joints(model);
    let joint_names: Vec<String> = joints
        .iter()
        .map(|&j| model.joints()[j].name.clone())
        .collect();
    let dof_names: Vec<String> = reduction
        .independent_coordinates()
        .iter()
        .map(|&k| model.dof_name(k))
        .collect();
    let batch = args.states.is_some();
    let mut data = Data::new(model);
    let mut out = Vec::with_capacity(states.len());
    for (k, s) in states.iter().enumerate() {
        let at = |what: &str| {
            if batch {
                format!("state {k}: `{what}`")
            } else {
                format!("--{what}")
            }
        };
        if s.fext.is_some() {
            return Err(format!(
                "{}: external forces are not available with --mimic",
                at("fext")
            ));
        }
        let zeros = vec![0.0; nr];
        let v = s.v.as_deref().unwrap_or(&zeros);
        let a = s.a.as_deref().unwrap_or(&zeros);
        for (what, x, n) in [
            ("q", Some(s.q.as_slice()), nq),
            ("v", Some(v), nr),
            ("a", Some(a), nr),
            ("tau", s.tau.as_deref(), nr),
        ] {
            let Some(x) = x else { continue };
            if x.len() != n {
                return Err(format!(
                    "{}: expected {n} values (--mimic: the independent joints {}), found {}",
                    at(what),
                    joint_names.join(", "),
                    x.len()
                ));
            }
            if let Some(i) = x.iter().position(|x| !x.is_finite()) {
                return Err(format!(
                    "{}: entry {i} is {}, not a finite number",
                    at(what),
                    x[i]
                ));
            }
        }
        let (q_full, _) = reduction.load_state(&s.q, None);
        model
            .check_configuration(&at("q"), q_full)
            .map_err(|e| e.to_string())?;
        let tau = reduction.rnea(model, &mut data, &s.q, v, a).to_vec();
        let mass_matrix = rows_of(reduction.crba(model, &mut data, &s.q).as_ref());
        let nle = reduction
            .nonlinear_effects(model, &mut data, &s.q, v)
            .to_vec();
        let gravity = reduction.gravity_torque(model, &mut data, &s.q).to_vec();
        let ddq = match s.tau.as_deref() {
            Some(t) => Some(
                reduction
                    .forward_dynamics(model, &mut data, &s.q, v, t)
                    .map_err(|e| format!("{urdf}: {}: {e}", at("tau")))?
                    .to_vec(),
            ),
            None => None,
        };
        let (q_full, v_full) = reduction.load_state(&s.q, Some(v));
        let (q_full, v_full) = (q_full.to_vec(), v_full.to_vec());
        forward_kinematics_velocity(model, &mut data, &q_full, &v_full);
        let pose = frame_placement(model, &data, frame);
        let r = pose.rotation;
        let mut j_full = faer::Mat::zeros(6, model.nv());
        frame_jacobian(
            model,
            &data,
            frame,
            ReferenceFrame::LocalWorldAligned,
            j_full.as_mut(),
        )
        .map_err(|e| format!("jacobian: {e}"))?;
        let mut j = faer::Mat::zeros(6, nr);
        reduction.reduce_columns(j_full.as_ref(), j.as_mut());
        let bias =
            frame_bias_acceleration(model, &data, frame).map_err(|e| format!("jdot_qdot: {e}"))?;
        let evaluation = Evaluation {
            joint_names: joint_names.clone(),
            dof_names: dof_names.clone(),
            tau,
            mass_matrix,
            nonlinear_effects: nle,
            gravity_torque: gravity,
            ddq,
            frame: model.frames()[frame].name.clone(),
            rotation: [0, 1, 2].map(|i| [r[(i, 0)], r[(i, 1)], r[(i, 2)]]),
            translation: [pose.translation.x, pose.translation.y, pose.translation.z],
            jacobian: rows_of(j.as_ref()),
            jdot_qdot: bias.to_array(),
            extras: Extras::default(),
            derivatives: None,
        };
        if let Some((what, value)) = evaluation.first_non_finite() {
            let state = if batch {
                format!("state {k}: ")
            } else {
                String::new()
            };
            return Err(format!(
                "{state}{what} is {value}, not a finite number: the inputs overflow f64 \
                 arithmetic, or the model cannot be evaluated there"
            ));
        }
        out.push(evaluation);
    }
    Ok(out)
}
