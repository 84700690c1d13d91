//! What a parsed scenario refuses when its run is counted or its motion built: each variant
//! names the scenario key at fault in backquotes, as every scenario error does.

/// Longest scenario name, characters.
pub const MAX_NAME_LENGTH: usize = 64;

/// A scenario name that cannot be an output folder ([`super::check_name`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "{name:?} is not a safe folder name: use 1 to {max} letters, digits, `-`, `_` or `.`, \
     starting with a letter or a digit",
    max = MAX_NAME_LENGTH
)]
pub struct NameError {
    /// The name refused.
    pub name: String,
}

/// A scenario refused: by the parser (the JSON, a key's value, keys that do not go together)
/// or once parsed (its step count, a per-DOF list, its motion or its orientation path). Every
/// variant names the key at fault; most carry what was expected and what was found.
#[derive(Debug, thiserror::Error)]
pub enum KeyError {
    /// The scenario file could not be read.
    #[error("cannot read file: {0}")]
    Read(#[source] std::io::Error),
    /// The text is not JSON, or not a scenario's shape (serde's message names the field).
    #[error("invalid scenario: {0}")]
    Json(serde_json::Error),
    /// The JSON is not an object.
    #[error("invalid scenario: expected a JSON object {{\"urdf\": …, \"task\": …}}, found {found}")]
    NotAnObject {
        /// The kind of JSON value found (`a list`, `a number`, …).
        found: &'static str,
    },
    /// `name` is not a safe folder name.
    #[error("`name`: {0}")]
    Name(#[source] NameError),
    /// No `name`, and the file name is not a safe folder name.
    #[error("no `name`, and the file name {0}; give the scenario a `name`")]
    FileName(#[source] NameError),
    /// `task` is refused.
    #[error(transparent)]
    Task(#[from] TaskError),
    /// An entry of `methods` is refused.
    #[error("`methods[{index}]`: {source}")]
    Method {
        /// The entry, 0-based.
        index: usize,
        /// Why.
        source: MethodError,
    },
    /// A method listed twice in `methods`.
    #[error(transparent)]
    Duplicate(#[from] DuplicateMethod),
    /// The `trajectory.file` of a `csv` trajectory could not be read.
    #[error("`trajectory.file`: cannot read {}: {source}", file.display())]
    ReadSamples {
        /// The file.
        file: std::path::PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The `trajectory.file` of a `csv` trajectory is not a table of samples.
    #[error("`trajectory.file` {}: {source}", file.display())]
    Samples {
        /// The file.
        file: std::path::PathBuf,
        /// What is wrong, with the line.
        source: rbd_control::trajectory::SampledError,
    },
    /// A key breaks a rule of its own (`required`, `must be at least 1`, …; fixed text).
    #[error("`{key}`: {rule}")]
    Rule {
        /// The key.
        key: String,
        /// The rule.
        rule: &'static str,
    },
    /// A key's value is not what it must be.
    #[error("`{key}`: expected {expected}, found {found}")]
    Expected {
        /// The key.
        key: String,
        /// What it must be.
        expected: String,
        /// What was found (the value, a count or the kind of JSON value).
        found: String,
    },
    /// A key's value breaks a rule (`must be positive`, …; fixed text).
    #[error("`{key}`: {rule}, found {found}")]
    Invalid {
        /// The key.
        key: String,
        /// The rule.
        rule: &'static str,
        /// The value found.
        found: String,
    },
    /// An object with a key it does not take.
    #[error("`{key}`: unknown key `{found}`, expected {expected}")]
    UnknownKey {
        /// The object's key.
        key: String,
        /// The key found.
        found: String,
        /// The keys it takes, in backquotes.
        expected: String,
    },
    /// A list of segments without one duration per item.
    #[error("`{key}`: {rule} ({items} {noun}, {durations} durations)")]
    Durations {
        /// The key.
        key: &'static str,
        /// The rule (fixed text).
        rule: &'static str,
        /// Items given.
        items: usize,
        /// What the items are (`points`, `goals`, `waypoints`).
        noun: &'static str,
        /// Durations given.
        durations: usize,
    },
    /// Keys that do not go together, or a refusal explained in one sentence (fixed text).
    #[error("{0}")]
    Refused(&'static str),
    /// A key a joint-space trajectory contradicts.
    #[error(
        "`{key}`: a joint-space trajectory (`trajectory.type` \"joint\") drives every joint by \
         computed torque: there is no task, null space or redundancy-resolution method; remove \
         `{key}`"
    )]
    JointSpaceKey {
        /// The key.
        key: &'static str,
    },
    /// `pointing` with an orientation row in the task.
    #[error(
        "`pointing`: the task has the orientation row `{row}`; a pointing task takes position \
         rows only (orientation rows would control the same rotation)"
    )]
    PointingOrientation {
        /// The orientation row.
        row: &'static str,
    },
    /// An arc on a task with neither 2 nor 3 position rows.
    #[error("`trajectory`: an arc needs 2 or 3 position rows, the task has {rows}")]
    ArcRows {
        /// Position rows of the task.
        rows: usize,
    },
    /// A rotation given neither or both ways.
    #[error(
        "`{key}`: give exactly one of `{rpy}` (roll, pitch, yaw in degrees, world axes) or \
         `{quaternion}` ([x, y, z, w])"
    )]
    RotationKeys {
        /// The object.
        key: String,
        /// The roll-pitch-yaw key.
        rpy: &'static str,
        /// The quaternion key.
        quaternion: &'static str,
    },
    /// `duration` outside (0, [`super::MAX_DURATION`]].
    #[error("`duration`: must be in (0, {max}] s, found {found}")]
    Duration {
        /// Longest duration, s.
        max: f64,
        /// The duration given, s.
        found: f64,
    },
    /// `step` longer than `duration`.
    #[error("`step` ({step} s) is longer than `duration` ({duration} s)")]
    StepLonger {
        /// RK4 step, s.
        step: f64,
        /// Simulated time, s.
        duration: f64,
    },
    /// `control_period` not a whole multiple of `step`.
    #[error("`control_period` ({period} s) must be a whole multiple of `step` ({step} s)")]
    PeriodNotMultiple {
        /// Control period, s.
        period: f64,
        /// RK4 step, s.
        step: f64,
    },
    /// `duration / step` is more than `max_steps`.
    #[error(
        "`duration` {duration} s at `step` {step} s is {ratio:.4e} steps, more than the limit \
         of {limit} steps; raise it with `max_steps` in the scenario or --max-steps N (the run \
         needs memory and time in proportion), or take a longer `step`"
    )]
    TooManySteps {
        /// Simulated time, s.
        duration: f64,
        /// RK4 step, s.
        step: f64,
        /// `duration / step`.
        ratio: f64,
        /// `max_steps`.
        limit: u64,
    },
    /// `step` does not divide `duration`.
    #[error(
        "`step` ({step} s) does not divide `duration` ({duration} s) into whole steps \
         ({ratio:.4} steps): the run would end early at {ends_at} s; choose a step that \
         divides it"
    )]
    StepNotWhole {
        /// RK4 step, s.
        step: f64,
        /// Simulated time, s.
        duration: f64,
        /// `duration / step`.
        ratio: f64,
        /// When the run would end, s.
        ends_at: f64,
    },
    /// `control_period` does not divide `duration`.
    #[error(
        "`control_period` ({period} s) does not divide `duration` ({duration} s) into whole \
         periods"
    )]
    PeriodNotWhole {
        /// Control period, s.
        period: f64,
        /// Simulated time, s.
        duration: f64,
    },
    /// A per-DOF list (`armature`) has not one value per DOF.
    #[error("`{key}`: expected one value per DOF ({expected}), found {found}")]
    PerDofLength {
        /// The key.
        key: String,
        /// DOF of the model.
        expected: usize,
        /// Values given.
        found: usize,
    },
    /// A `trajectory` that cannot be built as a task-space trajectory; `rule` says why.
    #[error("`trajectory`: {rule}")]
    Trajectory {
        /// Why (fixed text).
        rule: &'static str,
    },
    /// A `csv` trajectory whose samples were not read (a spec not made by the parser).
    #[error("`trajectory.file` {file}: not read")]
    SamplesNotRead {
        /// The `trajectory.file` value.
        file: String,
    },
    /// An orientation segment of half a turn or more.
    #[error(
        "`orientation`: `{goal}` turns by {degrees:.1}° from the {}, which is half a turn or \
         more and has no unique shortest rotation; add a waypoint between them",
        from_goal(previous.as_deref())
    )]
    HalfTurn {
        /// The key of the goal.
        goal: String,
        /// The turn, degrees.
        degrees: f64,
        /// The key of the previous goal (`None`: the tip's orientation at q0).
        previous: Option<String>,
    },
    /// A goal off the world axis of the task's one orientation row.
    #[error(
        "`orientation`: `{goal}` is not a turn about the world {axis} axis from the {}, the \
         one orientation row of the task (`r{axis}`); the turn {turn:?} rad has \
         {off_axis:.3e} rad about other axes",
        from_goal(previous.as_deref())
    )]
    OffAxis {
        /// The key of the goal.
        goal: String,
        /// The row's axis, `x`, `y` or `z`.
        axis: &'static str,
        /// The key of the previous goal (`None`: the tip's orientation at q0).
        previous: Option<String>,
        /// The turn, rad (rotation vector).
        turn: [f64; 3],
        /// Its largest component about other axes, rad.
        off_axis: f64,
    },
}

/// A `task` value the parser refuses ([`super::parse_task`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TaskError {
    /// A row name that is not `x`, `y`, `z`, `rx`, `ry` or `rz`.
    #[error("`task`: unknown row `{name}` (expected x, y, z, rx, ry, rz)")]
    UnknownRow {
        /// The name given.
        name: String,
    },
    /// A task name that is not `planar`, `position` or `pose`.
    #[error("`task`: unknown task `{name}` (expected planar, position, pose or a list of rows)")]
    UnknownTask {
        /// The name given.
        name: String,
    },
    /// A row given twice.
    #[error("`task`: row `{row}` given twice")]
    RowTwice {
        /// The row's name.
        row: &'static str,
    },
    /// A task breaking one of the rules (`rows must be strings`, `no rows`, …; fixed text).
    #[error("`task`: {rule}")]
    Rule {
        /// The rule it breaks.
        rule: &'static str,
    },
}

/// A `methods` entry the parser refuses ([`super::parse_method`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MethodError {
    /// The name or a parameter is not one of the method's (the resolver's message).
    #[error(transparent)]
    Strategy(#[from] rbd_resolve::ParameterError),
    /// An object without a `name` string.
    #[error("expected a `name` string")]
    NoName,
    /// A parameter that is neither a number nor a string.
    #[error("parameter `{key}`: expected a number or a string")]
    Parameter {
        /// The parameter's key.
        key: String,
    },
    /// Neither a string nor an object.
    #[error("expected a method name or an object with a `name`")]
    Kind,
}

/// The same method with the same parameters listed twice ([`super::check_distinct`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "`{list}`: {method} is given twice (entries {first} and {second}); each method and \
     parameter set runs once"
)]
pub struct DuplicateMethod {
    /// The list (`methods`, `--methods`).
    pub list: String,
    /// The method.
    pub method: rbd_resolve::Strategy,
    /// Its first entry, 0-based.
    pub first: usize,
    /// The entry that repeats it.
    pub second: usize,
}

impl KeyError {
    /// `key` breaks `rule`.
    pub(crate) fn rule(key: impl Into<String>, rule: &'static str) -> Self {
        KeyError::Rule {
            key: key.into(),
            rule,
        }
    }

    /// `key` must be `expected`; `found` was given.
    pub(crate) fn expected(
        key: impl Into<String>,
        expected: impl Into<String>,
        found: impl ToString,
    ) -> Self {
        KeyError::Expected {
            key: key.into(),
            expected: expected.into(),
            found: found.to_string(),
        }
    }

    /// `key`'s value `found` breaks `rule`.
    pub(crate) fn invalid(
        key: impl Into<String>,
        rule: &'static str,
        found: impl ToString,
    ) -> Self {
        KeyError::Invalid {
            key: key.into(),
            rule,
            found: found.to_string(),
        }
    }
}

/// Where an orientation segment starts, as the messages say it.
fn from_goal(previous: Option<&str>) -> String {
    match previous {
        None => "orientation of the tip at q0".to_owned(),
        Some(key) => format!("previous goal `{key}`"),
    }
}
