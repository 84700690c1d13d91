//! SVG figures of runs, with plotters: one figure per run (the arm's motion with the desired
//! path, joint positions within their limits, torques against the effort limits, the tracking
//! error, the stability index θ̇_h·θ̈_h and the minors) and a torque comparison of several
//! methods. docs/scenarios.md ("Figures") describes each panel and the scale rules.
//!
//! Every legend sits in a column beside its plot area; torques, indices and
//! minors that span more than three decades get a symlog axis and errors a log axis
//! ([`scale`]); the limits drawn are the model's (URDF) limits, the same ones the run checked.
//!
//! One module per job: `run` lays out the figure of one run from its arm views
//! (`arm`) and time panels (`panels`, with the `events` on each); `comparison` draws the
//! torques of several methods; `draw` holds the drawing they share, [`scale`] the axes and
//! `legend` the legends.

mod arm;
mod comparison;
mod draw;
mod error;
mod events;
pub(crate) mod legend;
mod panels;
mod run;
pub mod scale;

pub(crate) use arm::desired_path;
pub use comparison::{comparison_figure, comparison_figure_svg};
pub use draw::{TimeAxis, time_axes_of};
pub use error::FigureError;
pub use events::MAX_ASPECT_LINES;
pub use legend::palette;
pub use panels::{BAND_OPACITY, MAX_MINORS_DRAWN};
pub use run::{run_figure, run_figure_svg};
