//! One self-contained HTML page per run, comparison or sweep: the summary table, the SVG
//! figures inline and, for runs, a 3-D replay of every method drawn by three.js (vendored and
//! inlined, [`assets`]), the robot from its URDF `<visual>` shapes. The page opens offline in
//! any browser from one file; docs/report.md says what is in it and how it is built.
//!
//! `replay` turns runs into the replay's data (body poses per frame), `meshes` finds the mesh
//! files, `page` lays out the HTML, `sweep` the page of a sweep.

pub mod assets;
pub mod meshes;
mod page;
mod replay;
#[cfg(feature = "sweep")]
mod sweep;

pub use meshes::PackagePaths;
pub use page::{comparison_report, run_report};
pub use replay::ReplayOptions;
#[cfg(feature = "sweep")]
pub use sweep::{WorstRun, rerun_command, sweep_report, worst_runs};

/// What a report is made with.
#[derive(Clone, Debug, Default)]
pub struct ReportOptions {
    /// Where `package://` meshes live.
    pub packages: PackagePaths,
    /// How many frames the replay keeps.
    pub replay: ReplayOptions,
}

/// A report page, and what it could not draw.
#[derive(Clone, Debug)]
pub struct Page {
    /// The HTML document.
    pub html: String,
    /// Meshes left out (the file missing, or a format the page does not draw), each naming the
    /// link and the file.
    pub warnings: Vec<String>,
}

/// Why a report could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A figure failed to draw.
    #[error("figure: {0}")]
    Figure(#[from] crate::plot::FigureError),
    /// The robot's `<visual>` elements are malformed.
    #[error("{0}")]
    Visuals(#[from] rbd_core::UrdfError),
    /// A sweep's rows cannot be read.
    #[cfg(feature = "sweep")]
    #[error("{0}")]
    Sweep(#[from] crate::sweep::SweepError),
    /// A sweep's figure file cannot be read.
    #[error("{path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// What went wrong.
        #[source]
        source: std::io::Error,
    },
}
