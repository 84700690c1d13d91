//! Sweeps: every method of a scenario over many random start postures and paths and over a
//! grid of scenario keys, on every core (rayon), resumable, shardable, with one Parquet row
//! per run, `summary.json`, `manifest.json` and figures. See `docs/sweeps.md`.
//!
//! Data flow: [`Spec`] → units (grid point × sample) → chunks of units → per chunk, each unit's
//! scenario parsed by the scenario parser, prepared, checked for reach ([`reach`]), run once
//! per method through [`crate::simulate::run_summary`] (no record: only the summary) → rows →
//! one Parquet file per chunk ([`table`]) → [`finish`](finish()) reads every chunk file back,
//! writes `summary.json` ([`summary`]) and draws the figures ([`plot`]).

pub mod error;
pub mod finish;
pub mod folder;
pub mod manifest;
pub mod plot;
pub mod reach;
pub mod rng;
pub mod run;
pub mod spec;
pub mod summary;
pub mod table;

pub use error::SweepError;
pub use finish::finish;
pub use run::{Progress, Row, Shard, run_chunk, sweep};
pub use spec::Spec;
pub use summary::SweepSummary;
