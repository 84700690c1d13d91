//! What can go wrong in a sweep: its spec (naming the key in backquotes), its files (naming the
//! file), its chunks and shards, and its figures.

use std::path::PathBuf;

use crate::plot::FigureError;

/// A sweep that cannot be set up, run or finished. Every variant names the spec key or the
/// file at fault; the text is the one the CLI prints.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// An error inside a file, prefixed by the file's name (the spec file, a chunk file).
    #[error("{}: {source}", file.display())]
    InFile {
        /// The file.
        file: PathBuf,
        /// What is wrong in it.
        source: Box<SweepError>,
    },
    /// A file could not be read.
    #[error("{}: cannot read file: {source}", file.display())]
    Read {
        /// The file.
        file: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A file could not be opened, created or written.
    #[error("{}: {source}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The output folder could not be created.
    #[error("{}: cannot create folder: {source}", folder.display())]
    CreateFolder {
        /// The folder.
        folder: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A chunk file could not be renamed into place.
    #[error("{}: cannot rename into place: {source}", file.display())]
    Rename {
        /// The chunk file.
        file: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A JSON file of the sweep (the manifest) does not parse.
    #[error("{}: {source}", file.display())]
    FileJson {
        /// The file.
        file: PathBuf,
        /// The parse error.
        source: serde_json::Error,
    },
    /// A summary or manifest could not be serialised.
    #[error(transparent)]
    Serialize(serde_json::Error),
    /// The output folder holds the sweep of another spec.
    #[error(
        "{}: this folder holds the sweep of another spec (hash {found}, this spec's is \
         {hash}); give another --out, or delete the folder to start over",
        folder.display()
    )]
    OtherSpec {
        /// The output folder.
        folder: PathBuf,
        /// The hash in its manifest (`unknown` when it has none).
        found: String,
        /// This spec's hash.
        hash: String,
    },
    /// A Parquet chunk file could not be written or read.
    #[error("{}: {source}", file.display())]
    Parquet {
        /// The chunk file.
        file: PathBuf,
        /// The Parquet error.
        source: parquet::errors::ParquetError,
    },
    /// A chunk file has a column of a type the sweep does not write.
    #[error("{}: unexpected column type {found}", file.display())]
    ColumnType {
        /// The chunk file.
        file: PathBuf,
        /// The Parquet physical type found.
        found: String,
    },
    /// A chunk file holds a value of a type its column does not have.
    #[error("{}: unexpected value {found}", file.display())]
    Value {
        /// The chunk file.
        file: PathBuf,
        /// The value found.
        found: String,
    },
    /// Two chunks have different columns.
    #[error("chunks with different columns (other specs, or older rbd-sim versions?)")]
    Columns,
    /// Two chunks have the same columns with different types.
    #[error("chunks with different column types")]
    ColumnTypes,
    /// A chunk index past the spec's chunks.
    #[error("chunk {chunk}: the spec has {chunks} chunks")]
    Chunk {
        /// The chunk asked for.
        chunk: u64,
        /// Chunks of the spec.
        chunks: u64,
    },
    /// A `--shard` argument that is not `I/K` with 0 ≤ I < K.
    #[error("--shard: expected I/K with 0 ≤ I < K (e.g. 0/4), found {found:?}")]
    Shard {
        /// The argument given.
        found: String,
    },
    /// The thread pool did not start.
    #[error("cannot start the thread pool: {0}")]
    ThreadPool(#[from] rayon::ThreadPoolBuildError),
    /// A figure could not be drawn.
    #[error("{}: {source}", file.display())]
    Figure {
        /// The SVG file.
        file: PathBuf,
        /// The drawing error.
        source: FigureError,
    },
    /// The spec is not JSON, or not a spec's shape (serde's message names the field).
    #[error("invalid sweep spec: {0}")]
    Json(serde_json::Error),
    /// `name` is not a safe folder name.
    #[error("`name`: {0}")]
    Name(#[source] crate::scenario::NameError),
    /// The scenario file could not be read.
    #[error("`scenario`: cannot read {}: {source}", file.display())]
    ScenarioRead {
        /// The scenario file.
        file: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// An error in the spec's scenario, prefixed by `scenario` and its file.
    #[error("`scenario` {}: {source}", file.display())]
    InScenario {
        /// The scenario file.
        file: PathBuf,
        /// What is wrong with it.
        source: Box<SweepError>,
    },
    /// The scenario file is not JSON.
    #[error(transparent)]
    ScenarioJson(serde_json::Error),
    /// The scenario (with the spec's methods or a grid point applied) is refused; the error
    /// names the key.
    #[error(transparent)]
    Scenario(#[from] crate::scenario::KeyError),
    /// The scenario is joint-space: it has no methods to compare.
    #[error(
        "`trajectory.type` \"joint\": a sweep compares methods on a task; a joint-space \
         scenario has none (run it with `rbd-sim run` or `compare`)"
    )]
    JointSpace,
    /// The scenario's robot did not load.
    #[error(transparent)]
    Urdf(#[from] rbd_core::UrdfError),
    /// The scenario's `tip_frame` is not a link of the robot.
    #[error("`tip_frame`: no link named '{frame}'")]
    NoTipLink {
        /// The frame asked for.
        frame: String,
    },
    /// A spec value is not a finite number.
    #[error("`{key}`: expected a finite number, found {found}")]
    NotANumber {
        /// The key.
        key: String,
        /// The JSON found.
        found: serde_json::Value,
    },
    /// A spec value has the wrong kind (`a list of numbers`, `an object`, `true`, …).
    #[error("`{key}`: expected {expected}")]
    Expected {
        /// The key.
        key: String,
        /// What it must be.
        expected: &'static str,
    },
    /// A spec object has a key it does not take.
    #[error("`{key}`: unknown key (expected {allowed})")]
    UnknownKey {
        /// The dotted key.
        key: String,
        /// The keys it takes, comma-separated.
        allowed: String,
    },
    /// A spec list has the wrong number of values.
    #[error("`{key}`: expected {expected}, found {found}")]
    Count {
        /// The key.
        key: String,
        /// What was expected (`3 values (one per joint)`).
        expected: String,
        /// Values found.
        found: usize,
    },
    /// A spec key breaks one of the spec's rules (`must be ≥ 0`, `missing (…)`, a key that
    /// goes with another, a grid key the sweep reserves); `rule` is fixed text.
    #[error("`{key}`: {rule}")]
    Rule {
        /// The key.
        key: String,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// `q0` has neither `around_deg` nor `within_limits`.
    #[error("`q0`: give either `around_deg` (with `spread_deg`) or `within_limits`")]
    Q0Kind,
    /// `path.length` is not [shortest, longest] with 0 ≤ shortest ≤ longest.
    #[error(
        "`path.length`: expected [shortest, longest] with 0 ≤ shortest ≤ longest, m, found \
         {found}"
    )]
    PathLength {
        /// The JSON found.
        found: serde_json::Value,
    },
    /// A joint's limits are narrower than twice `q0.margin_deg`.
    #[error(
        "`q0.margin_deg`: joint '{joint}' has limits [{lower}, {upper}] rad, narrower than \
         twice the margin"
    )]
    NarrowLimits {
        /// The joint.
        joint: String,
        /// Its lower limit, rad.
        lower: f64,
        /// Its upper limit, rad.
        upper: f64,
    },
    /// `samples × grid points × methods` is beyond the runs a sweep takes.
    #[error("`samples`: samples × grid points × methods is more than {max} runs")]
    TooManyRuns {
        /// Most runs.
        max: u64,
    },
    /// A grid key's path crosses a scenario value that is not an object.
    #[error("`{path}` is not an object in the scenario")]
    NotAnObject {
        /// The dotted path to the value.
        path: String,
    },
    /// An error setting a grid key.
    #[error("`grid.{key}`: {source}")]
    Grid {
        /// The grid key.
        key: String,
        /// What went wrong.
        source: Box<SweepError>,
    },
    /// A grid point's scenario does not parse.
    #[error("grid point {point}: {source}")]
    GridPoint {
        /// The grid point's values as a JSON object.
        point: serde_json::Value,
        /// What went wrong.
        source: Box<SweepError>,
    },
}
