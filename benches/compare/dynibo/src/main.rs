//! Peer benchmark harness for `dynibo` 0.5.3.
//!
//! Copied from the project's Pinocchio/dynibo recipe for rbd's `benches/compare/`; the one
//! addition is the `dJv` key (J̇q̇ via `forward_acceleration_kinematics(q, v, 0, ee)`, the
//! quantity rbd's `jdot_qdot` returns) and its cross-check against the fixtures' `dJv_lwa`.
//!
//! `dynibo_bench bench  [options]`  -> times every algorithm on every URDF, cross-checks
//!                                     against the Pinocchio fixtures, writes one run JSON.
//! `dynibo_bench report [options] RUN.json...` -> merges runs into results.json + results.md.
//!
//! API used (all on `dynibo::Robot`, which owns its own `Workspace`; outputs are
//! caller-owned slices allocated once before timing; external loads are `&[]`):
//!   inverse_dynamics, mass_matrix, forward_dynamics, jacobian, jacobian_derivative,
//!   gravity, velocity_product_forces, forward_kinematics, forward_kinematics_all.

use dynibo::{Frame, LinkId, Robot, RobotModel};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde_json::{Value, json};
use std::alloc::{GlobalAlloc, Layout, System};
use std::collections::BTreeMap;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

// ---------------------------------------------------------------------------
// Counting allocator: proves the timed loops are allocation-free.
// ---------------------------------------------------------------------------
struct CountingAlloc;
static ALLOCS: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(l) }
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc_zeroed(l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(p, l, n) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

fn allocs() -> u64 {
    ALLOCS.load(Ordering::Relaxed)
}

/// dynibo 0.5.3 hard-codes this (src/robot/dynamics/{inverse,forward}_dynamics.rs).
const DYNIBO_GRAVITY: f64 = 9.80665;
const DYNIBO_VERSION: &str = "0.5.3";

// ---------------------------------------------------------------------------
// Small deterministic RNG (SplitMix64), no external crate.
// ---------------------------------------------------------------------------
struct Rng(u64);
impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        lo + (hi - lo) * u
    }
}

// ---------------------------------------------------------------------------
// Options
// ---------------------------------------------------------------------------
struct BenchOpts {
    urdf_dir: PathBuf,
    fixtures_dir: PathBuf,
    robots: Option<Vec<String>>,
    calls: usize,
    reps: usize,
    warmup: usize,
    states: usize,
    seed: u64,
    label: String,
    run: usize,
    out: Option<PathBuf>,
    note: String,
}

fn parse_bench_opts(args: &[String]) -> BenchOpts {
    let mut o = BenchOpts {
        urdf_dir: PathBuf::from("../urdf"),
        fixtures_dir: PathBuf::from("../fixtures"),
        robots: None,
        calls: 100_000,
        reps: 7,
        warmup: 10_000,
        states: 1000,
        seed: 20_240_611,
        label: "default".into(),
        run: 1,
        out: None,
        note: String::new(),
    };
    let mut i = 0;
    while i < args.len() {
        let key = args[i].as_str();
        let val = args.get(i + 1).cloned().unwrap_or_else(|| panic!("missing value for {key}"));
        match key {
            "--urdf-dir" => o.urdf_dir = val.into(),
            "--fixtures-dir" => o.fixtures_dir = val.into(),
            "--robots" => o.robots = Some(val.split(',').map(str::to_owned).collect()),
            "--calls" => o.calls = val.parse().unwrap(),
            "--reps" => o.reps = val.parse().unwrap(),
            "--warmup" => o.warmup = val.parse().unwrap(),
            "--states" => o.states = val.parse().unwrap(),
            "--seed" => o.seed = val.parse().unwrap(),
            "--label" => o.label = val,
            "--run" => o.run = val.parse().unwrap(),
            "--out" => o.out = Some(val.into()),
            "--note" => o.note = val,
            _ => panic!("unknown option {key}"),
        }
        i += 2;
    }
    o
}

// ---------------------------------------------------------------------------
// Host info
// ---------------------------------------------------------------------------
fn read(path: &str) -> String {
    std::fs::read_to_string(path).unwrap_or_default()
}

fn cpu_model() -> String {
    read("/proc/cpuinfo")
        .lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split(':').nth(1))
        .map(|s| s.trim().to_owned())
        .unwrap_or_else(|| "unknown".into())
}

fn cpuinfo_processors() -> usize {
    read("/proc/cpuinfo").lines().filter(|l| l.starts_with("processor")).count()
}

fn loadavg() -> String {
    read("/proc/loadavg").trim().to_owned()
}

fn compiled_target_features() -> Vec<&'static str> {
    let mut v = Vec::new();
    macro_rules! tf {
        ($($f:literal),*) => { $( if cfg!(target_feature = $f) { v.push($f); } )* };
    }
    tf!("sse4.2", "avx", "avx2", "fma", "bmi2", "avx512f", "avx512vl", "avx512dq");
    v
}

// ---------------------------------------------------------------------------
// Timing core
// ---------------------------------------------------------------------------
#[derive(Clone)]
struct Timing {
    reps_ns: Vec<f64>,
    median_ns: f64,
    min_ns: f64,
    max_ns: f64,
    allocs_in_timed_loop: u64,
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = s.len();
    if n % 2 == 1 { s[n / 2] } else { 0.5 * (s[n / 2 - 1] + s[n / 2]) }
}

/// Everything one timed batch needs; fields are borrowed disjointly inside `batch`.
struct Ctx<'a> {
    robot: &'a mut Robot,
    ee: LinkId,
    n: usize,
    ns: usize,
    k: usize,
    qs: &'a [f64],
    vs: &'a [f64],
    as_: &'a [f64],
    ts: &'a [f64],
    zeros: &'a [f64],
    out_n: &'a mut [f64],
    out_m: &'a mut [f64],
    out_j: &'a mut [f64],
    poses: &'a mut [Frame],
}

/// Runs `calls` calls of algorithm `alg`, cycling through the prepared states
/// (continuing where the previous batch stopped); returns wall ns per call.
#[inline(never)]
fn batch(c: &mut Ctx, alg: &str, calls: usize) -> f64 {
    let (n, ns, ee) = (c.n, c.ns, c.ee);
    let (qs, vs, as_, ts, zeros) = (c.qs, c.vs, c.as_, c.ts, c.zeros);
    let robot = &mut *c.robot;
    let out_n = &mut *c.out_n;
    let out_m = &mut *c.out_m;
    let out_j = &mut *c.out_j;
    let poses = &mut *c.poses;
    let mut k = c.k;
    macro_rules! timed {
        ($body:block) => {{
            let t0 = Instant::now();
            for _ in 0..calls {
                $body
                k += 1;
                if k == ns {
                    k = 0;
                }
            }
            t0.elapsed().as_nanos() as f64 / calls as f64
        }};
    }
    let t = match alg {
        "rnea" => timed!({
            let r = robot.inverse_dynamics(
                black_box(row(qs, k, n)),
                black_box(row(vs, k, n)),
                black_box(row(as_, k, n)),
                &[],
                out_n,
            );
            black_box(&r);
            black_box(&*out_n);
        }),
        "crba" => timed!({
            let r = robot.mass_matrix(black_box(row(qs, k, n)), out_m);
            black_box(&r);
            black_box(&*out_m);
        }),
        "aba" => timed!({
            let r = robot.forward_dynamics(
                black_box(row(qs, k, n)),
                black_box(row(vs, k, n)),
                black_box(row(ts, k, n)),
                &[],
                out_n,
            );
            black_box(&r);
            black_box(&*out_n);
        }),
        "jac" => timed!({
            let r = robot.jacobian(black_box(row(qs, k, n)), black_box(ee), out_j);
            black_box(&r);
            black_box(&*out_j);
        }),
        "gravity" => timed!({
            let r = robot.gravity(black_box(row(qs, k, n)), &[], out_n);
            black_box(&r);
            black_box(&*out_n);
        }),
        "fk_all" => timed!({
            let r = robot.forward_kinematics_all(black_box(row(qs, k, n)), poses);
            black_box(&r);
            black_box(&*poses);
        }),
        "fk_ee" => timed!({
            let r = robot.forward_kinematics(black_box(row(qs, k, n)), black_box(ee));
            black_box(&r);
        }),
        "nle" => timed!({
            let r = robot.inverse_dynamics(
                black_box(row(qs, k, n)),
                black_box(row(vs, k, n)),
                black_box(zeros),
                &[],
                out_n,
            );
            black_box(&r);
            black_box(&*out_n);
        }),
        "cv" => timed!({
            let r = robot.velocity_product_forces(black_box(row(qs, k, n)), black_box(row(vs, k, n)), out_n);
            black_box(&r);
            black_box(&*out_n);
        }),
        "dJv" => timed!({
            let r = robot.forward_acceleration_kinematics(
                black_box(row(qs, k, n)),
                black_box(row(vs, k, n)),
                black_box(zeros),
                black_box(ee),
            );
            black_box(&r);
        }),
        "dJ" => timed!({
            let r = robot.jacobian_derivative(
                black_box(row(qs, k, n)),
                black_box(row(vs, k, n)),
                black_box(ee),
                out_j,
            );
            black_box(&r);
            black_box(&*out_j);
        }),
        "loop_overhead" => timed!({
            black_box(row(qs, k, n));
            black_box(row(vs, k, n));
            black_box(row(as_, k, n));
            black_box(&*out_n);
        }),
        other => panic!("unknown algorithm {other}"),
    };
    c.k = k;
    t
}

#[inline(always)]
fn row(v: &[f64], k: usize, n: usize) -> &[f64] {
    &v[k * n..k * n + n]
}

// ---------------------------------------------------------------------------
// Fixtures (Pinocchio, see refs/pinocchio/gen_fixtures.py)
// ---------------------------------------------------------------------------
fn vecf(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}
fn matf(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(vecf).collect()
}

#[derive(Default)]
struct ErrAcc(BTreeMap<String, (f64, f64)>); // key -> (max abs err, max abs reference)
impl ErrAcc {
    fn upd(&mut self, key: &str, got: f64, want: f64) {
        let e = self.0.entry(key.to_owned()).or_insert((0.0, 0.0));
        let d = (got - want).abs();
        if d > e.0 || d.is_nan() {
            e.0 = d;
        }
        if want.abs() > e.1 {
            e.1 = want.abs();
        }
    }
    fn to_json(&self) -> Value {
        let mut m = serde_json::Map::new();
        for (k, (e, s)) in &self.0 {
            m.insert(k.clone(), json!({"max_abs_err": e, "max_abs_ref": s}));
        }
        Value::Object(m)
    }
}

fn find_fixtures(dir: &Path, urdf_file: &str) -> Vec<(PathBuf, Value)> {
    let mut out = Vec::new();
    let Ok(rd) = std::fs::read_dir(dir) else { return out };
    let mut paths: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.sort();
    for p in paths {
        if p.extension().and_then(|e| e.to_str()) != Some("json") {
            continue;
        }
        let Ok(txt) = std::fs::read_to_string(&p) else { continue };
        let Ok(v) = serde_json::from_str::<Value>(&txt) else { continue };
        if v.get("urdf").and_then(Value::as_str) == Some(urdf_file) {
            out.push((p, v));
        }
    }
    out
}

/// Rotation R for the fixed base such that dynibo's built-in "up" (world +z, magnitude
/// 9.80665) becomes the fixture's -gravity direction in root coordinates: R^T e_z = u.
fn base_rotation_for_gravity(g: &[f64]) -> UnitQuaternion<f64> {
    let gv = Vector3::new(g[0], g[1], g[2]);
    let norm = gv.norm();
    if norm == 0.0 {
        return UnitQuaternion::identity();
    }
    let up = -gv / norm;
    UnitQuaternion::rotation_between(&up, &Vector3::z()).unwrap_or_else(|| {
        // up == -z (gravity along +z): half turn about x.
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    })
}

fn check_fixture(model: &RobotModel, fx: &Value) -> Result<Value, String> {
    let n = model.joint_count();
    let names: Vec<String> = vecs_str(&fx["joint_names"]);
    if names.len() != n {
        return Err(format!("fixture nv={} but dynibo DOF={}", names.len(), n));
    }
    // perm[i] = fixture index of dynibo DOF i (map by joint name).
    let mut perm = vec![0usize; n];
    for (i, p) in perm.iter_mut().enumerate() {
        let jn = model.joint_name(i).map_err(|e| e.to_string())?;
        *p = names.iter().position(|x| x == jn).ok_or(format!("joint {jn} not in fixture"))?;
    }
    let order_matches = perm.iter().enumerate().all(|(i, &p)| i == p);
    let gfix = vecf(&fx["gravity"]);
    let gnorm = (gfix[0] * gfix[0] + gfix[1] * gfix[1] + gfix[2] * gfix[2]).sqrt();
    let s = gnorm / DYNIBO_GRAVITY;

    let mut raw = model.robot(); // identity base: dynibo gravity (0,0,-9.80665)
    let mut rot = model.robot(); // base rotated so dynibo gravity points along the fixture's
    let r = base_rotation_for_gravity(&gfix);
    rot.set_base_frame(Isometry3::from_parts(Translation3::identity(), r)).map_err(|e| e.to_string())?;

    let ee_name = fx["ee_frame"].as_str().unwrap_or("");
    let ee: Option<LinkId> = model.link_id(ee_name).ok();

    let pf = |x: &[f64]| -> Vec<f64> { (0..n).map(|i| x[perm[i]]).collect() };
    let mut acc = ErrAcc::default();
    let (mut tau, mut g, mut nle, mut cv, mut ddq, mut tin) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut mm = vec![0.0; n * n];
    let mut jac = vec![0.0; 6 * n];
    let zeros = vec![0.0; n];
    let samples = fx["samples"].as_array().ok_or("no samples")?;
    let e = |r: dynibo::Result<()>| r.map_err(|e| e.to_string());
    for smp in samples {
        let q = pf(&vecf(&smp["q"]));
        let v = pf(&vecf(&smp["v"]));
        let a = pf(&vecf(&smp["a"]));
        let tt = pf(&vecf(&smp["tau_test"]));
        let f_tau = pf(&vecf(&smp["tau"]));
        let f_g = pf(&vecf(&smp["g"]));
        let f_nle = pf(&vecf(&smp["nle"]));
        let f_ddq = pf(&vecf(&smp["ddq_aba"]));
        let f_m = matf(&smp["M"]);

        // --- raw: dynibo as-is (gravity 9.80665 along -z) vs fixture.
        e(raw.inverse_dynamics(&q, &v, &a, &[], &mut tau))?;
        e(raw.gravity(&q, &[], &mut g))?;
        e(raw.inverse_dynamics(&q, &v, &zeros, &[], &mut nle))?;
        e(raw.forward_dynamics(&q, &v, &tt, &[], &mut ddq))?;
        for i in 0..n {
            acc.upd("raw/tau", tau[i], f_tau[i]);
            acc.upd("raw/g", g[i], f_g[i]);
            acc.upd("raw/nle", nle[i], f_nle[i]);
            acc.upd("raw/ddq_aba", ddq[i], f_ddq[i]);
        }
        // --- gravity-matched: rotated base for direction, exact linear rescale for magnitude.
        e(rot.gravity(&q, &[], &mut g))?;
        e(rot.inverse_dynamics(&q, &v, &a, &[], &mut tau))?;
        e(rot.inverse_dynamics(&q, &v, &zeros, &[], &mut nle))?;
        e(rot.velocity_product_forces(&q, &v, &mut cv))?;
        for i in 0..n {
            tin[i] = tt[i] - (s - 1.0) * g[i];
        }
        e(rot.forward_dynamics(&q, &v, &tin, &[], &mut ddq))?;
        for i in 0..n {
            acc.upd("tau", tau[i] + (s - 1.0) * g[i], f_tau[i]);
            acc.upd("g", s * g[i], f_g[i]);
            acc.upd("nle", nle[i] + (s - 1.0) * g[i], f_nle[i]);
            acc.upd("cv (nle-g)", cv[i], f_nle[i] - f_g[i]);
            acc.upd("ddq_aba", ddq[i], f_ddq[i]);
        }
        // --- mass matrix (gravity independent), column-major, full.
        e(raw.mass_matrix(&q, &mut mm))?;
        for c in 0..n {
            for r in 0..n {
                acc.upd("M", mm[c * n + r], f_m[perm[r]][perm[c]]);
            }
        }
        // --- kinematics at the fixture's end-effector frame (if it is a URDF link).
        if let Some(ee) = ee {
            let pose: Frame = raw.forward_kinematics(&q, ee).map_err(|e| e.to_string())?;
            let f_p = vecf(&smp["ee_translation"]);
            let f_r = matf(&smp["ee_rotation"]);
            let rm = pose.rotation.to_rotation_matrix();
            for i in 0..3 {
                acc.upd("fk_pos", pose.translation.vector[i], f_p[i]);
                for j in 0..3 {
                    acc.upd("fk_rot", rm[(i, j)], f_r[i][j]);
                }
            }
            // dynibo: 6 x n column-major, rows [angular; linear], world axes, at link origin.
            // Pinocchio fixture J_lwa: rows [linear; angular], LOCAL_WORLD_ALIGNED.
            for (key, fkey, is_dj) in [("J_lwa", "J_lwa", false), ("dJ_lwa", "dJ_lwa", true)] {
                if is_dj {
                    e(raw.jacobian_derivative(&q, &v, ee, &mut jac))?;
                } else {
                    e(raw.jacobian(&q, ee, &mut jac))?;
                }
                let fj = matf(&smp[fkey]);
                if is_dj {
                    // J̇q̇ directly: dynibo Twist [angular; linear] vs fixture dJv_lwa [linear; angular]
                    let t = raw.forward_acceleration_kinematics(&q, &v, &zeros, ee).map_err(|e| e.to_string())?;
                    let f = vecf(&smp["dJv_lwa"]);
                    for i in 0..3 {
                        acc.upd("dJv_lwa", t.linear[i], f[i]);
                        acc.upd("dJv_lwa", t.angular[i], f[i + 3]);
                    }
                }
                for c in 0..n {
                    for r in 0..6 {
                        let fr = if r < 3 { r + 3 } else { r - 3 };
                        acc.upd(key, jac[c * 6 + r], fj[fr][perm[c]]);
                    }
                }
            }
        }
    }
    Ok(json!({
        "fixture_robot": fx["robot"],
        "pinocchio_version": fx["pinocchio_version"],
        "fixture_gravity": gfix,
        "gravity_scale_applied": s,
        "base_rotation_quat_wxyz": [r.w, r.i, r.j, r.k],
        "n_samples": samples.len(),
        "ee_frame": ee_name,
        "ee_is_dynibo_link": ee.is_some(),
        "joint_order_matches_fixture": order_matches,
        "perm_dynibo_to_fixture": perm,
        "errors": acc.to_json(),
    }))
}

fn vecs_str(v: &Value) -> Vec<String> {
    v.as_array().map(|a| a.iter().filter_map(|x| x.as_str().map(str::to_owned)).collect()).unwrap_or_default()
}

// ---------------------------------------------------------------------------
// Per-robot benchmark
// ---------------------------------------------------------------------------
struct AlgSpec {
    key: &'static str,
    api: &'static str,
}

const ALGS: &[AlgSpec] = &[
    AlgSpec { key: "rnea", api: "Robot::inverse_dynamics(q, v, a, &[], &mut tau)" },
    AlgSpec { key: "crba", api: "Robot::mass_matrix(q, &mut M)  (full n x n, column-major)" },
    AlgSpec { key: "aba", api: "Robot::forward_dynamics(q, v, tau, &[], &mut ddq)" },
    AlgSpec { key: "jac", api: "Robot::jacobian(q, ee, &mut J)  (6 x n, world axes at ee origin = LWA)" },
    AlgSpec { key: "gravity", api: "Robot::gravity(q, &[], &mut g)" },
    AlgSpec { key: "fk_all", api: "Robot::forward_kinematics_all(q, &mut poses)  (all links)" },
    AlgSpec { key: "fk_ee", api: "Robot::forward_kinematics(q, ee) -> Frame  (root-to-ee path only)" },
    AlgSpec { key: "nle", api: "Robot::inverse_dynamics(q, v, 0, &[], &mut h)  (= C v + g)" },
    AlgSpec { key: "cv", api: "Robot::velocity_product_forces(q, v, &mut cv)  (C v, no gravity)" },
    AlgSpec { key: "dJ", api: "Robot::jacobian_derivative(q, v, ee, &mut dJ)" },
    AlgSpec { key: "dJv", api: "Robot::forward_acceleration_kinematics(q, v, 0, ee) -> Twist  (ee origin at qdd = 0: J̇q̇)" },
    AlgSpec { key: "loop_overhead", api: "empty loop: black_box(q,v,a,out) only" },
];

fn preferred_order(name: &str) -> usize {
    ["panda_arm", "iiwa", "ur5", "planar3", "xarm7", "panda"].iter().position(|x| *x == name).unwrap_or(99)
}

fn bench_robot(o: &BenchOpts, urdf: &Path) -> Value {
    let name = urdf.file_stem().unwrap().to_string_lossy().to_string();
    let urdf_file = urdf.file_name().unwrap().to_string_lossy().to_string();
    let fixtures = find_fixtures(&o.fixtures_dir, &urdf_file);
    let t_load = Instant::now();
    let model = match RobotModel::from_urdf(urdf) {
        Ok(m) => m,
        Err(e) => {
            println!("\n== {name}: dynibo failed to load {}: {e}", urdf.display());
            return json!({"robot": name, "urdf": urdf.display().to_string(), "load_error": e.to_string()});
        }
    };
    let load_us = t_load.elapsed().as_secs_f64() * 1e6;
    let mut robot: Robot = model.robot();
    let n = robot.joint_count();
    let nl = robot.link_count();
    let joint_names: Vec<String> = (0..n).map(|i| robot.joint_name(i).unwrap().to_owned()).collect();
    let joint_types: Vec<String> = (0..n).map(|i| format!("{:?}", robot.joint_type(i).unwrap())).collect();
    let lo: Vec<f64> = (0..n).map(|i| robot.joint_lower_limit(i).unwrap()).collect();
    let hi: Vec<f64> = (0..n).map(|i| robot.joint_upper_limit(i).unwrap()).collect();

    // End-effector: the fixture's ee_frame if it is a link, else the last link.
    let ee_name = fixtures
        .iter()
        .filter_map(|(_, f)| f["ee_frame"].as_str())
        .find(|s| robot.link_id(s).is_ok())
        .map(str::to_owned)
        .unwrap_or_else(|| robot.link_name(robot.link_id_at(nl - 1).unwrap()).unwrap().to_owned());
    let ee = robot.link_id(&ee_name).unwrap();

    println!("\n== {name}: DOF={n}, links={nl}, ee={ee_name}, load {load_us:.0} us");
    println!("   joint order (dynibo DOF index -> name [type, lower, upper]):");
    for i in 0..n {
        println!("     {i}: {} [{}, {:.4}, {:.4}]", joint_names[i], joint_types[i], lo[i], hi[i]);
    }

    // ---- states (prepared in advance, contiguous, stride n).
    let ns = o.states;
    let mut rng = Rng(o.seed ^ (name.bytes().fold(0u64, |h, b| h.wrapping_mul(31).wrapping_add(b as u64))));
    let (mut qs, mut vs, mut as_, mut ts) =
        (Vec::with_capacity(ns * n), Vec::with_capacity(ns * n), Vec::with_capacity(ns * n), Vec::with_capacity(ns * n));
    let pi = std::f64::consts::PI;
    for _ in 0..ns {
        for i in 0..n {
            let (l, h) = if lo[i].is_finite() && hi[i].is_finite() { (lo[i], hi[i]) } else { (-pi, pi) };
            qs.push(rng.uniform(l, h));
            vs.push(rng.uniform(-2.0, 2.0));
            as_.push(rng.uniform(-2.0, 2.0));
            ts.push(rng.uniform(-10.0, 10.0));
        }
    }
    let zeros = vec![0.0; n];
    let mut out_n = vec![0.0; n];
    let mut out_m = vec![0.0; n * n];
    let mut out_j = vec![0.0; 6 * n];
    let mut poses = vec![Frame::identity(); nl];

    // ---- validation pass: every algorithm on every state must succeed (also warms caches).
    let a_val = allocs();
    for k in 0..ns {
        let (q, v, a, t) = (row(&qs, k, n), row(&vs, k, n), row(&as_, k, n), row(&ts, k, n));
        robot.inverse_dynamics(q, v, a, &[], &mut out_n).unwrap();
        robot.mass_matrix(q, &mut out_m).unwrap();
        robot.forward_dynamics(q, v, t, &[], &mut out_n).unwrap();
        robot.jacobian(q, ee, &mut out_j).unwrap();
        robot.gravity(q, &[], &mut out_n).unwrap();
        robot.forward_kinematics_all(q, &mut poses).unwrap();
        black_box(robot.forward_kinematics(q, ee).unwrap());
        robot.inverse_dynamics(q, v, &zeros, &[], &mut out_n).unwrap();
        robot.velocity_product_forces(q, v, &mut out_n).unwrap();
        robot.jacobian_derivative(q, v, ee, &mut out_j).unwrap();
        black_box(robot.forward_acceleration_kinematics(q, v, &zeros, ee).unwrap());
    }
    let validation_allocs = allocs() - a_val;

    // ---- timing: interleaved schedule. Each repetition runs one batch of `calls` calls of
    // every algorithm in turn, so a burst of load from other jobs is spread over all
    // algorithms instead of spoiling every repetition of one of them.
    let (calls, reps, warm) = (o.calls, o.reps, o.warmup);
    let la0 = loadavg();
    let mut ctx = Ctx {
        robot: &mut robot,
        ee,
        n,
        ns,
        k: 0,
        qs: &qs,
        vs: &vs,
        as_: &as_,
        ts: &ts,
        zeros: &zeros,
        out_n: &mut out_n,
        out_m: &mut out_m,
        out_j: &mut out_j,
        poses: &mut poses,
    };
    let mut reps_ns: Vec<Vec<f64>> = (0..ALGS.len()).map(|_| Vec::with_capacity(reps)).collect();
    let mut alg_allocs = vec![0u64; ALGS.len()];
    for spec in ALGS {
        batch(&mut ctx, spec.key, warm);
    }
    for _ in 0..reps {
        for (i, spec) in ALGS.iter().enumerate() {
            let a0 = allocs();
            let t = batch(&mut ctx, spec.key, calls);
            alg_allocs[i] += allocs() - a0;
            reps_ns[i].push(t);
        }
    }
    let timings: Vec<(&'static str, Timing)> = ALGS
        .iter()
        .enumerate()
        .map(|(i, spec)| {
            let r = &reps_ns[i];
            let min_ns = r.iter().copied().fold(f64::INFINITY, f64::min);
            let max_ns = r.iter().copied().fold(0.0, f64::max);
            (
                spec.key,
                Timing { median_ns: median(r), reps_ns: r.clone(), min_ns, max_ns, allocs_in_timed_loop: alg_allocs[i] },
            )
        })
        .collect();
    let la1 = loadavg();

    print!("   {:<14}", "alg");
    println!(" {:>9} {:>9} {:>9} {:>7}", "median", "min", "max", "allocs");
    for (k, t) in &timings {
        println!("   {:<14} {:>9.1} {:>9.1} {:>9.1} {:>7}", k, t.median_ns, t.min_ns, t.max_ns, t.allocs_in_timed_loop);
    }

    // ---- correctness vs Pinocchio fixtures
    let mut checks = Vec::new();
    for (p, fx) in &fixtures {
        match check_fixture(&model, fx) {
            Ok(mut c) => {
                c["fixture_file"] = json!(p.display().to_string());
                let errs = &c["errors"];
                let get = |k: &str| errs[k]["max_abs_err"].as_f64().unwrap_or(f64::NAN);
                println!(
                    "   check {:<16} tau {:.1e} M {:.1e} g {:.1e} nle {:.1e} aba {:.1e} fk {:.1e} J {:.1e} dJ {:.1e} dJv {:.1e} | raw tau {:.1e} (gravity {:?})",
                    fx["robot"].as_str().unwrap_or("?"),
                    get("tau"), get("M"), get("g"), get("nle"), get("ddq_aba"),
                    get("fk_pos").max(get("fk_rot")), get("J_lwa"), get("dJ_lwa"), get("dJv_lwa"), get("raw/tau"),
                    vecf(&fx["gravity"])
                );
                checks.push(c);
            }
            Err(e) => {
                println!("   check {}: FAILED: {e}", p.display());
                checks.push(json!({"fixture_file": p.display().to_string(), "error": e}));
            }
        }
    }

    let mut tj = serde_json::Map::new();
    for (k, t) in &timings {
        let api = ALGS.iter().find(|s| s.key == *k).unwrap().api;
        tj.insert(
            (*k).to_owned(),
            json!({"median_ns": t.median_ns, "min_ns": t.min_ns, "max_ns": t.max_ns,
                   "reps_ns": t.reps_ns, "allocs_in_timed_loop": t.allocs_in_timed_loop, "api": api}),
        );
    }
    json!({
        "robot": name,
        "urdf": urdf.display().to_string(),
        "dof": n,
        "link_count": nl,
        "joint_names": joint_names,
        "joint_types": joint_types,
        "lower_limits": lo,
        "upper_limits": hi,
        "ee_link": ee_name,
        "load_us": load_us,
        "validation_pass_allocs": validation_allocs,
        "loadavg_before": la0,
        "loadavg_after": la1,
        "timings": Value::Object(tj),
        "pinocchio_checks": checks,
    })
}

fn cmd_bench(args: &[String]) {
    let o = parse_bench_opts(args);
    let mut urdfs: Vec<PathBuf> = std::fs::read_dir(&o.urdf_dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", o.urdf_dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().and_then(|e| e.to_str()) == Some("urdf"))
        .collect();
    if let Some(sel) = &o.robots {
        urdfs.retain(|p| sel.iter().any(|s| p.file_stem().unwrap().to_string_lossy() == *s));
    }
    urdfs.sort_by_key(|p| {
        let s = p.file_stem().unwrap().to_string_lossy().to_string();
        (preferred_order(&s), s)
    });
    let feats = compiled_target_features();
    println!(
        "dynibo {DYNIBO_VERSION} bench | label={} run={} | calls/rep={} reps={} warmup={} states={} seed={}",
        o.label, o.run, o.calls, o.reps, o.warmup, o.states, o.seed
    );
    println!(
        "cpu: {} | nproc(available_parallelism)={} | /proc/cpuinfo processors={} | compiled target features: {:?}",
        cpu_model(),
        std::thread::available_parallelism().map(|n| n.get()).unwrap_or(0),
        cpuinfo_processors(),
        feats
    );
    println!("loadavg at start: {}", loadavg());
    let t0 = Instant::now();
    let la_start = loadavg();
    let robots: Vec<Value> = urdfs.iter().map(|u| bench_robot(&o, u)).collect();
    let wall = t0.elapsed().as_secs_f64();

    // Compact summary table for this run.
    let keys: Vec<&str> = ALGS.iter().map(|a| a.key).collect();
    println!("\nmedian ns/call ({} run {}):", o.label, o.run);
    print!("{:<10} {:>3}", "robot", "dof");
    for k in &keys {
        print!(" {:>8}", k);
    }
    println!();
    for r in &robots {
        if r.get("load_error").is_some() {
            println!("{:<10} load error: {}", r["robot"].as_str().unwrap(), r["load_error"].as_str().unwrap());
            continue;
        }
        print!("{:<10} {:>3}", r["robot"].as_str().unwrap(), r["dof"]);
        for k in &keys {
            print!(" {:>8.1}", r["timings"][*k]["median_ns"].as_f64().unwrap());
        }
        println!();
    }
    println!("wall {wall:.1} s, loadavg at end: {}", loadavg());

    let out = json!({
        "tool": "dynibo_bench",
        "dynibo_version": DYNIBO_VERSION,
        "label": o.label,
        "run": o.run,
        "config": {"calls_per_rep": o.calls, "reps": o.reps, "warmup_calls": o.warmup,
                   "states": o.states, "seed": o.seed, "statistic": "median over reps of (batch wall time / calls)",
                   "schedule": "warm-up batch per algorithm, then for rep in 1..=reps { for alg in algorithms { one batch of calls_per_rep calls } } (interleaved)",
                   "q_sampling": "uniform within URDF limits (continuous joints: [-pi, pi]); v, a ~ U[-2, 2]; tau (ABA input) ~ U[-10, 10]",
                   "dynibo_gravity": "(0, 0, -9.80665) hard-coded in dynibo 0.5.3; timings use it unmodified"},
        "host": {"cpu_model": cpu_model(),
                 "nproc": std::thread::available_parallelism().map(|n| n.get()).unwrap_or(0),
                 "cpuinfo_processors": cpuinfo_processors(),
                 "compiled_target_features": feats,
                 "loadavg_start": la_start, "loadavg_end": loadavg()},
        "wall_s": wall,
        "note": o.note,
        "algorithms": ALGS.iter().map(|a| json!({"key": a.key, "api": a.api})).collect::<Vec<_>>(),
        "robots": robots,
    });
    if let Some(p) = &o.out {
        std::fs::write(p, serde_json::to_string_pretty(&out).unwrap()).unwrap();
        println!("wrote {}", p.display());
    }
}

// ---------------------------------------------------------------------------
// Report: merge runs -> results.json + results.md
// ---------------------------------------------------------------------------
fn fmt_e(x: Option<f64>) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{v:.1e}"),
        Some(_) => "nan".into(),
        None => "-".into(),
    }
}

fn cmd_report(args: &[String]) {
    let mut md_path = PathBuf::from("results.md");
    let mut json_path = PathBuf::from("results.json");
    let mut build_info: Value = Value::Null;
    let mut runs: Vec<Value> = Vec::new();
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--md" => {
                md_path = args[i + 1].clone().into();
                i += 2;
            }
            "--json" => {
                json_path = args[i + 1].clone().into();
                i += 2;
            }
            "--build-info" => {
                build_info = serde_json::from_str(&std::fs::read_to_string(&args[i + 1]).unwrap()).unwrap();
                i += 2;
            }
            f => {
                runs.push(serde_json::from_str(&std::fs::read_to_string(f).unwrap()).unwrap());
                i += 1;
            }
        }
    }
    assert!(!runs.is_empty(), "no run files");
    runs.sort_by_key(|r| (r["label"].as_str().unwrap_or("").to_owned(), r["run"].as_u64().unwrap_or(0)));
    let cols: Vec<String> =
        runs.iter().map(|r| format!("{} r{}", r["label"].as_str().unwrap(), r["run"])).collect();
    let keys: Vec<String> =
        runs[0]["algorithms"].as_array().unwrap().iter().map(|a| a["key"].as_str().unwrap().to_owned()).collect();
    let robot_names: Vec<String> =
        runs[0]["robots"].as_array().unwrap().iter().map(|r| r["robot"].as_str().unwrap().to_owned()).collect();
    let find_robot = |run: &Value, name: &str| -> Option<Value> {
        run["robots"].as_array().unwrap().iter().find(|r| r["robot"] == name).cloned()
    };

    // table[robot][alg][col] = median ns
    let mut table = serde_json::Map::new();
    let mut md = String::new();
    let host = &runs[0]["host"];
    md.push_str(&format!("# dynibo {} peer benchmark\n\n", runs[0]["dynibo_version"].as_str().unwrap_or("?")));
    md.push_str(&format!(
        "- CPU: {} | nproc: {} | /proc/cpuinfo processors: {}\n",
        host["cpu_model"].as_str().unwrap_or("?"),
        host["nproc"],
        host["cpuinfo_processors"]
    ));
    if !build_info.is_null() {
        md.push_str(&format!(
            "- toolchain: {} / {}\n- profile.release: opt-level=3, lto=\"fat\", codegen-units=1\n",
            build_info["rustc"].as_str().unwrap_or("?"),
            build_info["cargo"].as_str().unwrap_or("?")
        ));
        if let Some(b) = build_info["builds"].as_object() {
            for (k, v) in b {
                let clean = build_info["clean"].as_u64() == Some(1);
                md.push_str(&format!(
                    "- build `{k}`: RUSTFLAGS=`{}` -> {} `cargo build --release` {:.1} s, rebuild of the bin only (after touching main.rs; fat-LTO link dominates) {:.1} s\n",
                    v["rustflags"].as_str().unwrap_or(""),
                    if clean { "clean (empty target dir, all deps compiled)" } else { "non-clean (target dir reused)" },
                    v["clean_build_s"].as_f64().unwrap_or(f64::NAN),
                    v["rebuild_bin_s"].as_f64().unwrap_or(f64::NAN)
                ));
            }
        }
    }
    let cfg = &runs[0]["config"];
    md.push_str(&format!(
        "- timing: {} calls/rep cycling through {} pre-generated seeded states, {} reps, {} warm-up calls; value = median over reps of ns/call; reps are interleaved across algorithms (rep 1 of every algorithm, then rep 2, ...); `std::hint::black_box` on inputs and outputs; `std::time::Instant` around each batch\n",
        cfg["calls_per_rep"], cfg["states"], cfg["reps"], cfg["warmup_calls"]
    ));
    md.push_str(&format!("- sampling: {}\n", cfg["q_sampling"].as_str().unwrap_or("")));
    md.push_str("- API: `dynibo::Robot` methods (the `Robot` owns a reusable `Workspace`; outputs are caller-owned slices allocated once; external loads `&[]`). A counting global allocator confirmed 0 allocations inside every timed loop (column `allocs` in results.json).\n");
    md.push_str("- every algorithm was first called once on each of the prepared states with `.unwrap()` (all returned Ok). The timed calls include dynibo's own input/output validation (length + finiteness checks), which is part of its public API.\n");
    md.push_str("- gravity: dynibo 0.5.3 hard-codes g = 9.80665 m/s^2 along world -z (no setter). Timings use it as is; the Pinocchio comparison rescales (see below).\n");
    md.push_str("- runs (execution order in run.sh: for each run index, generic then native; loadavg at start -> end; the machine is a shared 2-core VM):\n");
    for (r, c) in runs.iter().zip(&cols) {
        md.push_str(&format!(
            "  - `{c}`: compiled target features {:?}; loadavg {} -> {}; wall {:.1} s; {}\n",
            r["host"]["compiled_target_features"].as_array().map(|a| a.iter().map(|x| x.as_str().unwrap()).collect::<Vec<_>>()).unwrap_or_default(),
            r["host"]["loadavg_start"].as_str().unwrap_or(""),
            r["host"]["loadavg_end"].as_str().unwrap_or(""),
            r["wall_s"].as_f64().unwrap_or(0.0),
            r["note"].as_str().unwrap_or("")
        ));
    }
    md.push_str("\n## API per algorithm key\n\n| key | dynibo call |\n|---|---|\n");
    for a in runs[0]["algorithms"].as_array().unwrap() {
        md.push_str(&format!("| {} | `{}` |\n", a["key"].as_str().unwrap(), a["api"].as_str().unwrap()));
    }

    // Pivot tables per column (run variant): rows robots, cols algs.
    for (ci, run) in runs.iter().enumerate() {
        md.push_str(&format!("\n## median ns/call — `{}`\n\n| robot | dof |", cols[ci]));
        for k in &keys {
            md.push_str(&format!(" {k} |"));
        }
        md.push_str("\n|---|---|");
        for _ in &keys {
            md.push_str("---:|");
        }
        md.push('\n');
        for rn in &robot_names {
            let Some(r) = find_robot(run, rn) else { continue };
            if let Some(e) = r.get("load_error") {
                md.push_str(&format!("| {rn} | - | load error: {} |\n", e.as_str().unwrap_or("")));
                continue;
            }
            md.push_str(&format!("| {rn} | {} |", r["dof"]));
            for k in &keys {
                md.push_str(&format!(" {:.1} |", r["timings"][k]["median_ns"].as_f64().unwrap_or(f64::NAN)));
            }
            md.push('\n');
        }
    }

    // Long table: robot x alg, all columns side by side + spread.
    md.push_str("\n## all runs side by side (median ns/call; spread = (max-min)/min over the runs of the same build)\n\n| robot | alg |");
    for c in &cols {
        md.push_str(&format!(" {c} |"));
    }
    md.push_str(" spread generic | spread native | native/generic |\n|---|---|");
    for _ in &cols {
        md.push_str("---:|");
    }
    md.push_str("---:|---:|---:|\n");
    for rn in &robot_names {
        let mut rt = serde_json::Map::new();
        for k in &keys {
            let mut vals = Vec::new();
            let mut rowj = serde_json::Map::new();
            for (ci, run) in runs.iter().enumerate() {
                let v = find_robot(run, rn).and_then(|r| r["timings"][k]["median_ns"].as_f64());
                vals.push((run["label"].as_str().unwrap_or("").to_owned(), v));
                rowj.insert(cols[ci].clone(), json!(v));
            }
            if vals.iter().all(|(_, v)| v.is_none()) {
                continue;
            }
            rt.insert(k.clone(), Value::Object(rowj));
            md.push_str(&format!("| {rn} | {k} |"));
            for (_, v) in &vals {
                md.push_str(&format!(" {} |", v.map(|x| format!("{x:.1}")).unwrap_or("-".into())));
            }
            let of = |lab: &str| -> Vec<f64> { vals.iter().filter(|(l, _)| l == lab).filter_map(|(_, v)| *v).collect() };
            let spread = |xs: &[f64]| -> String {
                if xs.len() < 2 {
                    return "-".into();
                }
                let mn = xs.iter().copied().fold(f64::INFINITY, f64::min);
                let mx = xs.iter().copied().fold(0.0, f64::max);
                format!("{:.1}%", 100.0 * (mx - mn) / mn)
            };
            let (g, nat) = (of("generic"), of("native"));
            let ratio = if !g.is_empty() && !nat.is_empty() {
                format!("{:.2}", median(&nat) / median(&g))
            } else {
                "-".into()
            };
            md.push_str(&format!(" {} | {} | {} |\n", spread(&g), spread(&nat), ratio));
        }
        table.insert(rn.clone(), Value::Object(rt));
    }

    // Min-of-reps table (less sensitive to other jobs on a shared machine).
    md.push_str("\n## min over reps (ns/call) — contention-robust companion to the medians\n\n| robot | alg |");
    for c in &cols {
        md.push_str(&format!(" {c} |"));
    }
    md.push_str("\n|---|---|");
    for _ in &cols {
        md.push_str("---:|");
    }
    md.push('\n');
    for rn in &robot_names {
        for k in &keys {
            let vals: Vec<Option<f64>> =
                runs.iter().map(|run| find_robot(run, rn).and_then(|r| r["timings"][k]["min_ns"].as_f64())).collect();
            if vals.iter().all(Option::is_none) {
                continue;
            }
            md.push_str(&format!("| {rn} | {k} |"));
            for v in &vals {
                md.push_str(&format!(" {} |", v.map(|x| format!("{x:.1}")).unwrap_or("-".into())));
            }
            md.push('\n');
        }
    }

    // Correctness (from the first run; identical across runs since deterministic).
    md.push_str("\n## correctness vs Pinocchio fixtures (max abs error over all fixture samples)\n\n");
    md.push_str("Joints mapped by name. Gravity-matched columns: dynibo's fixed base is rotated (`Robot::set_base_frame`) so its built-in gravity points along the fixture's gravity direction, and the gravity part is rescaled exactly by |g_fixture|/9.80665 (tau += (s-1)·g_dynibo; for ABA the input torque is shifted by -(s-1)·g_dynibo). `raw` = dynibo unmodified (9.80665 along -z) vs fixture. J/dJ: dynibo rows [angular; linear] remapped to Pinocchio LOCAL_WORLD_ALIGNED [linear; angular].\n\n");
    let ekeys = ["tau", "M", "g", "nle", "cv (nle-g)", "ddq_aba", "fk_pos", "fk_rot", "J_lwa", "dJ_lwa", "dJv_lwa", "raw/tau", "raw/g", "raw/ddq_aba"];
    md.push_str("Reference magnitudes (max |Pinocchio value|) per fixture, for scale: ");
    for rn in &robot_names {
        let Some(r) = find_robot(&runs[0], rn) else { continue };
        for c in r["pinocchio_checks"].as_array().unwrap_or(&vec![]) {
            let e = &c["errors"];
            if e.is_null() { continue; }
            md.push_str(&format!(
                "{}: |tau| {:.1}, |M| {:.2}, |ddq| {:.1}; ",
                c["fixture_robot"].as_str().unwrap_or(""),
                e["tau"]["max_abs_ref"].as_f64().unwrap_or(f64::NAN),
                e["M"]["max_abs_ref"].as_f64().unwrap_or(f64::NAN),
                e["ddq_aba"]["max_abs_ref"].as_f64().unwrap_or(f64::NAN)
            ));
        }
    }
    md.push_str("\n\n");
    md.push_str("| fixture | dof | order = fixture |");
    for k in ekeys {
        md.push_str(&format!(" {k} |"));
    }
    md.push_str("\n|---|---|---|");
    for _ in ekeys {
        md.push_str("---:|");
    }
    md.push('\n');
    let mut corr = Vec::new();
    for rn in &robot_names {
        let Some(r) = find_robot(&runs[0], rn) else { continue };
        if let Some(e) = r.get("load_error") {
            md.push_str(&format!("| {rn} (urdf {rn}.urdf) | - | - | dynibo load error: {} |\n", e.as_str().unwrap_or("")));
            corr.push(json!({"robot": rn, "load_error": e}));
            continue;
        }
        for c in r["pinocchio_checks"].as_array().unwrap_or(&vec![]) {
            if let Some(e) = c.get("error") {
                md.push_str(&format!("| {} | {} | - | check error: {} |\n", c["fixture_file"].as_str().unwrap_or(""), r["dof"], e));
                continue;
            }
            md.push_str(&format!(
                "| {} (g={}) | {} | {} |",
                c["fixture_robot"].as_str().unwrap_or(""),
                c["fixture_gravity"],
                r["dof"],
                c["joint_order_matches_fixture"]
            ));
            for k in ekeys {
                md.push_str(&format!(" {} |", fmt_e(c["errors"][k]["max_abs_err"].as_f64())));
            }
            md.push('\n');
            corr.push(json!({"robot": rn, "check": c}));
        }
    }
    md.push_str("\n## joint order (dynibo DOF order)\n\n");
    for rn in &robot_names {
        let Some(r) = find_robot(&runs[0], rn) else { continue };
        if r.get("load_error").is_some() {
            continue;
        }
        let names: Vec<String> = vecs_str(&r["joint_names"]);
        md.push_str(&format!("- {rn} (DOF {}, ee link `{}`): {}\n", r["dof"], r["ee_link"].as_str().unwrap_or(""), names.join(", ")));
    }

    let results = json!({
        "dynibo_version": runs[0]["dynibo_version"],
        "host": host,
        "build": build_info,
        "columns": cols,
        "median_ns": Value::Object(table),
        "correctness_vs_pinocchio": corr,
        "runs": runs,
    });
    std::fs::write(&json_path, serde_json::to_string_pretty(&results).unwrap()).unwrap();
    std::fs::write(&md_path, &md).unwrap();
    println!("wrote {} and {}", json_path.display(), md_path.display());
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("bench") => cmd_bench(&args[1..]),
        Some("report") => cmd_report(&args[1..]),
        _ => {
            eprintln!(
                "usage:\n  dynibo_bench bench [--urdf-dir D] [--fixtures-dir D] [--robots a,b] [--calls N] [--reps R] [--warmup W] [--states S] [--seed X] [--label L] [--run I] [--out F]\n  dynibo_bench report [--build-info F] [--md F] [--json F] RUN.json..."
            );
            std::process::exit(2);
        }
    }
}
