//! Sweep specs: a base scenario, the methods, how many random draws, how start postures and
//! paths are drawn, and an optional grid of scenario keys. Unknown keys and bad values are
//! refused with a message naming them, as in scenarios.
//!
//! ```json
//! {
//!   "scenario": "../scenarios/paper.json",           // relative to the spec file
//!   "methods": ["minimum-norm", "stability-switching"], // default: the scenario's list
//!   "samples": 1000, "seed": 7,
//!   "q0": {"around_deg": [180, -90, 0], "spread_deg": 20},   // or {"within_limits": true, "margin_deg": 5}
//!   "path": {"length": [0.2, 1.0]},                   // m; straight, random direction
//!   "grid": {"gains.kp": [64, 256], "step": [0.002, 0.001]},
//!   "chunk_runs": 100                                 // runs per Parquet chunk (default 100)
//! }
//! ```
//!
//! Each grid point is applied to the scenario's JSON as dotted keys, then each sample's start
//! posture and path, and the result goes through the scenario parser, so every check of a
//! scenario applies to every run.

use std::path::{Path, PathBuf};

use rbd_core::{Data, Model, forward_kinematics, frame_placement};
use serde::Deserialize;
use serde_json::{Map, Value};

use crate::scenario::{KeyError, Scenario, TrajectorySpec};
use crate::sweep::error::SweepError;
use crate::sweep::rng::{SplitMix64, fnv1a};

/// Default runs per chunk: the unit of atomic writes, of resumption and of a Ray task.
pub const DEFAULT_CHUNK_RUNS: u64 = 100;
/// Most runs a spec may ask for (samples × grid points × methods).
pub const MAX_RUNS: u64 = 100_000_000;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    name: Option<String>,
    description: Option<String>,
    scenario: String,
    methods: Option<Vec<Value>>,
    samples: u64,
    seed: u64,
    q0: Option<Value>,
    path: Option<Value>,
    grid: Option<Map<String, Value>>,
    chunk_runs: Option<u64>,
}

/// How each sample's start posture is drawn.
#[derive(Clone, Debug, PartialEq)]
pub enum Q0Draw {
    /// The scenario's own q₀ for every sample.
    Fixed,
    /// Uniform in the box `around ± spread`, rad, one entry per joint.
    Around {
        /// Centre of the box, rad (or m), joint order.
        around: Vec<f64>,
        /// Half-width per joint, rad (or m).
        spread: Vec<f64>,
    },
    /// Uniform within every joint's position limits shrunk by `margin`, rad; a joint
    /// without limits (continuous) draws in [−π, π].
    WithinLimits {
        /// Margin kept from each limit, rad (or m).
        margin: f64,
    },
}

/// How each sample's path is drawn.
#[derive(Clone, Debug, PartialEq)]
pub enum PathDraw {
    /// The scenario's own trajectory for every sample.
    Fixed,
    /// A straight line from the start tip position, of uniform random length in
    /// `[lo, hi]` m and uniform random direction in the space of the task's position rows.
    Line {
        /// Shortest length, m.
        lo: f64,
        /// Longest length, m.
        hi: f64,
    },
}

/// A validated sweep spec.
#[derive(Clone, Debug)]
pub struct Spec {
    /// Name (file stem when the spec has none).
    pub name: String,
    /// Free text.
    pub description: String,
    /// The spec's JSON as read (recorded in the manifest).
    pub json: Value,
    /// The base scenario file, resolved against the spec's folder.
    pub scenario_file: PathBuf,
    /// The base scenario's JSON, with the spec's methods put in.
    pub base: Value,
    /// Method labels, in order (as [`rbd_resolve::Strategy`]'s `Display` writes them).
    pub methods: Vec<String>,
    /// Random draws.
    pub samples: u64,
    /// Seed of every draw.
    pub seed: u64,
    /// Start postures.
    pub q0: Q0Draw,
    /// Paths.
    pub path: PathDraw,
    /// Grid keys (dotted scenario keys), in the order of the grid's columns.
    pub grid_keys: Vec<String>,
    /// Grid values per key.
    pub grid_values: Vec<Vec<Value>>,
    /// Runs per chunk (a chunk holds whole samples, so it may hold a few more).
    pub chunk_runs: u64,
    /// Hash of the spec and of the base scenario's text: the root of every run id.
    pub hash: u64,
    /// The arm (kinematics for the draws).
    pub model: Model,
    /// Joint names, joint order.
    pub joint_names: Vec<String>,
    /// Names of the task's position rows (`x`, `y`, `z`), the path's coordinates.
    pub path_rows: Vec<String>,
}

/// One (grid point, sample): a scenario ready to parse and what was drawn for it.
#[derive(Debug)]
pub struct Unit {
    /// Grid point index.
    pub grid_point: u64,
    /// Sample index.
    pub sample: u64,
    /// Start posture, rad (or m).
    pub q0: Vec<f64>,
    /// Path end, m, over the task's position rows (`None` when the path is the scenario's).
    pub path_end: Option<Vec<f64>>,
    /// Path length, m (`None` when the path is the scenario's).
    pub path_length: Option<f64>,
    /// The scenario, or why it could not be made.
    pub scenario: Result<Scenario, SweepError>,
}

/// Whether a scenario error is about its `methods` (which a spec's `methods` replaces).
fn is_about_methods(e: &KeyError) -> bool {
    match e {
        KeyError::Method { .. } | KeyError::Duplicate(_) => true,
        KeyError::JointSpaceKey { key } => *key == "methods",
        KeyError::Rule { key, .. } => key == "methods",
        _ => false,
    }
}

/// A spec key that breaks a fixed rule.
fn rule(key: &str, rule: &'static str) -> SweepError {
    SweepError::Rule {
        key: key.to_owned(),
        rule,
    }
}

fn number(v: &Value, key: &str) -> Result<f64, SweepError> {
    v.as_f64()
        .filter(|x| x.is_finite())
        .ok_or_else(|| SweepError::NotANumber {
            key: key.to_owned(),
            found: v.clone(),
        })
}

fn numbers(v: &Value, key: &str) -> Result<Vec<f64>, SweepError> {
    v.as_array()
        .ok_or_else(|| SweepError::Expected {
            key: key.to_owned(),
            expected: "a list of numbers",
        })?
        .iter()
        .enumerate()
        .map(|(k, x)| number(x, &format!("{key}[{k}]")))
        .collect()
}

/// The keys of an object, refusing any not in `allowed`.
fn object<'a>(
    v: &'a Value,
    key: &str,
    allowed: &[&str],
) -> Result<&'a Map<String, Value>, SweepError> {
    let map = v.as_object().ok_or_else(|| SweepError::Expected {
        key: key.to_owned(),
        expected: "an object",
    })?;
    if let Some(k) = map.keys().find(|k| !allowed.contains(&k.as_str())) {
        return Err(SweepError::UnknownKey {
            key: format!("{key}.{k}"),
            allowed: allowed.join(", "),
        });
    }
    Ok(map)
}

fn parse_q0(v: &Value, nq: usize) -> Result<Q0Draw, SweepError> {
    let map = object(
        v,
        "q0",
        &["around_deg", "spread_deg", "within_limits", "margin_deg"],
    )?;
    match (map.get("around_deg"), map.get("within_limits")) {
        (Some(around), None) => {
            if map.contains_key("margin_deg") {
                return Err(rule(
                    "q0.margin_deg",
                    "goes with `within_limits`, not `around_deg`",
                ));
            }
            let around = numbers(around, "q0.around_deg")?;
            if around.len() != nq {
                return Err(SweepError::Count {
                    key: "q0.around_deg".into(),
                    expected: format!("{nq} values (one per joint)"),
                    found: around.len(),
                });
            }
            let spread = match map.get("spread_deg") {
                None => return Err(rule("q0.spread_deg", "missing (the half-width of the box)")),
                Some(Value::Array(_)) => numbers(&map["spread_deg"], "q0.spread_deg")?,
                Some(s) => vec![number(s, "q0.spread_deg")?; nq],
            };
            if spread.len() != nq {
                return Err(SweepError::Count {
                    key: "q0.spread_deg".into(),
                    expected: format!("a number or {nq} values"),
                    found: spread.len(),
                });
            }
            if spread.iter().any(|s| *s < 0.0) {
                return Err(rule("q0.spread_deg", "must be ≥ 0"));
            }
            Ok(Q0Draw::Around {
                around: around.iter().map(|d| d.to_radians()).collect(),
                spread: spread.iter().map(|d| d.to_radians()).collect(),
            })
        }
        (None, Some(w)) => {
            if w != &Value::Bool(true) {
                return Err(SweepError::Expected {
                    key: "q0.within_limits".into(),
                    expected: "true",
                });
            }
            if map.contains_key("spread_deg") {
                return Err(rule(
                    "q0.spread_deg",
                    "goes with `around_deg`, not `within_limits`",
                ));
            }
            let margin = match map.get("margin_deg") {
                None => 0.0,
                Some(m) => number(m, "q0.margin_deg")?,
            };
            if margin < 0.0 {
                return Err(rule("q0.margin_deg", "must be ≥ 0"));
            }
            Ok(Q0Draw::WithinLimits {
                margin: margin.to_radians(),
            })
        }
        _ => Err(SweepError::Q0Kind),
    }
}

fn parse_path(v: &Value) -> Result<PathDraw, SweepError> {
    let map = object(v, "path", &["length"])?;
    let length = map
        .get("length")
        .ok_or_else(|| rule("path.length", "missing ([shortest, longest] in m)"))?;
    let l = numbers(length, "path.length")?;
    match l[..] {
        [lo, hi] if 0.0 <= lo && lo <= hi => Ok(PathDraw::Line { lo, hi }),
        _ => Err(SweepError::PathLength {
            found: length.clone(),
        }),
    }
}

/// Sets the dotted key `key` (`gains.kp`) of a JSON object to `value`; the objects on the way
/// must exist, the last key may be new (the parser refuses it if the scenario has no such key).
pub fn set_dotted(root: &mut Value, key: &str, value: Value) -> Result<(), SweepError> {
    let mut node = root;
    let parts: Vec<&str> = key.split('.').collect();
    for (k, part) in parts.iter().enumerate() {
        let map = node
            .as_object_mut()
            .ok_or_else(|| SweepError::NotAnObject {
                path: parts[..k].join("."),
            })?;
        if k + 1 == parts.len() {
            map.insert((*part).to_owned(), value);
            return Ok(());
        }
        node = map
            .entry((*part).to_owned())
            .or_insert_with(|| Value::Object(Map::new()));
    }
    unreachable!("split yields at least one part")
}

/// Grid keys a sweep sets itself or that would change the arm under the draws.
const RESERVED: [&str; 4] = ["urdf", "tip_frame", "methods", "name"];

impl Spec {
    /// Reads and validates a spec file; errors are one line, naming the file and the key.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Spec, SweepError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| SweepError::Read {
            file: path.to_owned(),
            source,
        })?;
        let folder = path.parent().unwrap_or(Path::new("."));
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Self::from_json(&text, folder, &stem).map_err(|e| SweepError::InFile {
            file: path.to_owned(),
            source: Box::new(e),
        })
    }

    /// Parses spec JSON; `folder` resolves the scenario path.
    pub fn from_json(text: &str, folder: &Path, default_name: &str) -> Result<Spec, SweepError> {
        let json: Value = serde_json::from_str(text).map_err(SweepError::Json)?;
        let f: File = serde_json::from_value(json.clone()).map_err(SweepError::Json)?;
        let name = f.name.unwrap_or_else(|| default_name.to_owned());
        crate::scenario::check_name(&name).map_err(SweepError::Name)?;
        let scenario_file = {
            let p = PathBuf::from(&f.scenario);
            if p.is_absolute() { p } else { folder.join(p) }
        };
        let scenario_text =
            std::fs::read_to_string(&scenario_file).map_err(|source| SweepError::ScenarioRead {
                file: scenario_file.clone(),
                source,
            })?;
        let in_scenario = |e: SweepError| SweepError::InScenario {
            file: scenario_file.clone(),
            source: Box::new(e),
        };
        let mut base: Value = serde_json::from_str(&scenario_text)
            .map_err(|e| in_scenario(SweepError::ScenarioJson(e)))?;
        let scenario_folder = scenario_file.parent().unwrap_or(Path::new(".")).to_owned();
        if let Some(methods) = &f.methods {
            set_dotted(&mut base, "methods", Value::Array(methods.clone()))?;
        }
        set_dotted(&mut base, "name", Value::String(name.clone()))?;
        let scenario =
            Scenario::from_json(&base.to_string(), &scenario_folder, &name).map_err(|e| match f
                .methods
            {
                // the spec's own `methods` is at fault, not the scenario file
                Some(_) if is_about_methods(&e) => SweepError::Scenario(e),
                _ => in_scenario(SweepError::Scenario(e)),
            })?;
        // a sweep compares redundancy-resolution methods: a joint-space scenario has none
        if scenario.is_joint_space() {
            return Err(in_scenario(SweepError::JointSpace));
        }
        let methods: Vec<String> = scenario.methods.iter().map(|m| m.to_string()).collect();
        if f.samples == 0 {
            return Err(rule("samples", "must be at least 1"));
        }
        let mut model =
            Model::from_urdf_file(&scenario.urdf).map_err(|e| in_scenario(SweepError::Urdf(e)))?;
        if let Some(g) = scenario.gravity {
            model.set_gravity(nalgebra::Vector3::from(g));
        }
        // the draws and the sweep's tables are per joint position
        if scenario.mimic {
            return Err(rule(
                "scenario",
                "a sweep draws and tabulates every joint of the model; a scenario with \
                 `\"mimic\": true` runs through `rbd-sim run` or `compare`",
            ));
        }
        if model.has_multi_dof_joints() {
            return Err(rule(
                "scenario",
                "a sweep draws one position per joint; a robot with a planar joint runs through \
                 `rbd-sim run` or `compare`",
            ));
        }
        let nq = model.nq();
        let q0 = match &f.q0 {
            None => Q0Draw::Fixed,
            Some(v) => parse_q0(v, nq)?,
        };
        if let Q0Draw::WithinLimits { margin } = q0 {
            for joint in model.joints() {
                let l = joint.limits;
                if l.lower.is_finite() && l.lower + margin > l.upper - margin {
                    return Err(SweepError::NarrowLimits {
                        joint: joint.name.clone(),
                        lower: l.lower,
                        upper: l.upper,
                    });
                }
            }
        }
        let path = match &f.path {
            None => PathDraw::Fixed,
            Some(v) => parse_path(v)?,
        };
        let (mut grid_keys, mut grid_values) = (Vec::new(), Vec::new());
        for (key, values) in f.grid.iter().flatten() {
            let first = key.split('.').next().unwrap_or_default();
            if RESERVED.contains(&first) {
                return Err(rule(
                    &format!("grid.{key}"),
                    "a sweep runs one arm, task frame and method list; write one spec per arm, \
                     and list methods in `methods`",
                ));
            }
            if (first == "q0" || first == "q0_deg") && q0 != Q0Draw::Fixed {
                return Err(rule(
                    &format!("grid.{key}"),
                    "the spec's `q0` draws the start posture",
                ));
            }
            if first == "trajectory" && path != PathDraw::Fixed && key != "trajectory.duration" {
                return Err(rule(
                    &format!("grid.{key}"),
                    "the spec's `path` draws the path (only `trajectory.duration` can be a grid \
                     key)",
                ));
            }
            let list = values.as_array().filter(|l| !l.is_empty()).ok_or_else(|| {
                SweepError::Expected {
                    key: format!("grid.{key}"),
                    expected: "a non-empty list of values",
                }
            })?;
            grid_keys.push(key.clone());
            grid_values.push(list.clone());
        }
        let grid_points: u64 = grid_values.iter().map(|v| v.len() as u64).product();
        f.samples
            .checked_mul(grid_points)
            .and_then(|r| r.checked_mul(methods.len() as u64))
            .filter(|r| *r <= MAX_RUNS)
            .ok_or(SweepError::TooManyRuns { max: MAX_RUNS })?;
        let chunk_runs = f.chunk_runs.unwrap_or(DEFAULT_CHUNK_RUNS);
        if chunk_runs == 0 {
            return Err(rule("chunk_runs", "must be at least 1"));
        }
        let canonical = serde_json::to_string(&json).expect("a Value serialises");
        let hash = fnv1a(&[canonical.as_bytes(), b"\0", scenario_text.as_bytes()]);
        if model.frame_index(&scenario.tip_frame).is_none() {
            return Err(in_scenario(SweepError::NoTipLink {
                frame: scenario.tip_frame.clone(),
            }));
        }
        let spec = Spec {
            name,
            description: f.description.unwrap_or_default(),
            json,
            scenario_file,
            base,
            methods,
            samples: f.samples,
            seed: f.seed,
            q0,
            path,
            grid_keys,
            grid_values,
            chunk_runs,
            hash,
            joint_names: model.joint_names().map(str::to_owned).collect(),
            path_rows: scenario
                .task
                .iter()
                .filter(|r| !r.is_angular())
                .map(|r| crate::scenario::row_name(*r).to_owned())
                .collect(),
            model,
        };
        // every grid point must give a valid scenario: checked now, not in the middle of a sweep
        for g in 0..spec.grid_points() {
            let mut value = spec.base.clone();
            spec.apply_grid(&mut value, g)?;
            Scenario::from_json(&value.to_string(), &scenario_folder, &spec.name).map_err(|e| {
                SweepError::GridPoint {
                    point: Value::Object(spec.grid_point(g)),
                    source: Box::new(SweepError::Scenario(e)),
                }
            })?;
        }
        Ok(spec)
    }

    /// Number of grid points (1 without a grid).
    pub fn grid_points(&self) -> u64 {
        self.grid_values.iter().map(|v| v.len() as u64).product()
    }

    /// Methods per unit.
    pub fn method_count(&self) -> u64 {
        self.methods.len() as u64
    }

    /// Units (grid point, sample): `grid_points × samples`, grid point major.
    pub fn units(&self) -> u64 {
        self.grid_points() * self.samples
    }

    /// Total runs: units × methods.
    pub fn runs(&self) -> u64 {
        self.units() * self.method_count()
    }

    /// Units per chunk: enough whole samples to hold `chunk_runs` runs.
    pub fn units_per_chunk(&self) -> u64 {
        self.chunk_runs.div_ceil(self.method_count()).max(1)
    }

    /// Number of chunks.
    pub fn chunks(&self) -> u64 {
        self.units().div_ceil(self.units_per_chunk())
    }

    /// The units of chunk `k`.
    pub fn chunk_units(&self, k: u64) -> std::ops::Range<u64> {
        let per = self.units_per_chunk();
        (k * per).min(self.units())..((k + 1) * per).min(self.units())
    }

    /// The grid values of point `g` as an object `{key: value}`.
    pub fn grid_point(&self, g: u64) -> Map<String, Value> {
        let mut map = Map::new();
        let mut rest = g;
        // the last key varies fastest
        let mut index = vec![0; self.grid_keys.len()];
        for k in (0..self.grid_keys.len()).rev() {
            let len = self.grid_values[k].len() as u64;
            index[k] = (rest % len) as usize;
            rest /= len;
        }
        for (k, key) in self.grid_keys.iter().enumerate() {
            map.insert(key.clone(), self.grid_values[k][index[k]].clone());
        }
        map
    }

    fn apply_grid(&self, value: &mut Value, g: u64) -> Result<(), SweepError> {
        for (key, v) in self.grid_point(g) {
            set_dotted(value, &key, v).map_err(|e| SweepError::Grid {
                key: key.clone(),
                source: Box::new(e),
            })?;
        }
        Ok(())
    }

    /// The run id of (sample, method, grid point): 16 hex digits of a hash of the spec, the
    /// sample, the method label and the grid point's values.
    pub fn run_id(&self, sample: u64, method: &str, grid_point: u64) -> String {
        let grid = Value::Object(self.grid_point(grid_point)).to_string();
        let h = fnv1a(&[
            &self.hash.to_le_bytes(),
            &sample.to_le_bytes(),
            method.as_bytes(),
            b"\0",
            grid.as_bytes(),
        ]);
        format!("{h:016x}")
    }

    /// The unit and the method label of the run whose id is `run_id` (as in the rows'
    /// `run_id` column), if this spec has it: what reruns that one run alone.
    pub fn find_run(&self, run_id: &str) -> Option<(u64, String)> {
        (0..self.units()).find_map(|u| {
            let (grid_point, sample) = (u / self.samples, u % self.samples);
            self.methods
                .iter()
                .find(|m| self.run_id(sample, m, grid_point) == run_id)
                .map(|m| (u, m.clone()))
        })
    }

    /// Unit `u`: grid point `u / samples`, sample `u % samples`, with its draws applied.
    pub fn unit(&self, u: u64) -> Unit {
        let (grid_point, sample) = (u / self.samples, u % self.samples);
        let mut value = self.base.clone();
        let scenario_folder = self.scenario_file.parent().unwrap_or(Path::new("."));
        let failed = |e: SweepError| Unit {
            grid_point,
            sample,
            q0: Vec::new(),
            path_end: None,
            path_length: None,
            scenario: Err(e),
        };
        if let Err(e) = self.apply_grid(&mut value, grid_point) {
            return failed(e);
        }
        // the grid-applied scenario, for its q₀ and trajectory
        let plain = match Scenario::from_json(&value.to_string(), scenario_folder, &self.name) {
            Ok(s) => s,
            Err(e) => return failed(SweepError::Scenario(e)),
        };
        let (mut path_end, mut path_length) = (None, None);
        // the draws depend on the seed and the sample only: every grid point and method sees
        // the same start posture and path of a sample
        let mut rng = SplitMix64::new(fnv1a(&[&self.seed.to_le_bytes(), &sample.to_le_bytes()]));
        let nq = self.model.nq();
        let q0 = match &self.q0 {
            Q0Draw::Fixed => plain.q0.clone().unwrap_or_else(|| vec![0.0; nq]),
            Q0Draw::Around { around, spread } => around
                .iter()
                .zip(spread)
                .map(|(c, s)| c + s * rng.uniform(-1.0, 1.0))
                .collect(),
            Q0Draw::WithinLimits { margin } => self
                .model
                .joints()
                .iter()
                .map(|j| {
                    let l = j.limits;
                    if l.lower.is_finite() && l.upper.is_finite() {
                        rng.uniform(l.lower + margin, l.upper - margin)
                    } else {
                        rng.uniform(-std::f64::consts::PI, std::f64::consts::PI)
                    }
                })
                .collect(),
        };
        if self.q0 != Q0Draw::Fixed {
            value
                .as_object_mut()
                .map(|m| m.remove("q0_deg"))
                .unwrap_or_default();
            let _ = set_dotted(&mut value, "q0", serde_json::json!(q0));
        }
        if let PathDraw::Line { lo, hi } = self.path {
            let length = rng.uniform(lo, hi);
            let direction = rng.unit_vector(self.path_rows.len());
            let mut data = Data::new(&self.model);
            forward_kinematics(&self.model, &mut data, &q0);
            let frame = self
                .model
                .frame_index(&plain.tip_frame)
                .expect("checked when the spec was read");
            let start = frame_placement(&self.model, &data, frame).translation;
            let end: Vec<f64> = plain
                .task
                .iter()
                .filter(|r| !r.is_angular())
                .zip(&direction)
                .map(|(r, d)| start[r.index()] + length * d)
                .collect();
            // a drawn path is a straight line: the base's line type, or a minimum-jerk line
            // when the base scenario's path is not a line (waypoints, arc, CSV samples)
            let kind = match plain.trajectory {
                TrajectorySpec::BangBangLine { .. } => "bang-bang-line",
                _ => "quintic-line",
            };
            let trajectory = serde_json::json!({
                "type": kind, "end": end, "duration": plain.trajectory.duration()
            });
            let _ = set_dotted(&mut value, "trajectory", trajectory);
            path_end = Some(end);
            path_length = Some(length);
        }
        Unit {
            grid_point,
            sample,
            q0,
            path_end,
            path_length,
            scenario: Scenario::from_json(&value.to_string(), scenario_folder, &self.name)
                .map_err(SweepError::Scenario),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dotted_keys_set_nested_values() {
        let mut v = serde_json::json!({"gains": {"kp": 1, "kv": 2}});
        set_dotted(&mut v, "gains.kp", Value::from(64)).unwrap();
        set_dotted(&mut v, "step", Value::from(0.001)).unwrap();
        assert_eq!(
            v,
            serde_json::json!({"gains": {"kp": 64, "kv": 2}, "step": 0.001})
        );
        let mut s = serde_json::json!({"step": 1});
        assert!(
            set_dotted(&mut s, "step.x", Value::from(1))
                .unwrap_err()
                .to_string()
                .contains("step")
        );
    }
}
