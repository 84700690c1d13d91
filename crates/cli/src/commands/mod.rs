//! The work behind each `rbd-sim` subcommand, returning `Err(message)` for the binary to print
//! as one line. Kept in the library so that tests can call it. The clap argument structs are
//! derived here, where they are used; the binary only assembles them into its command tree.
//!
//! One module per subcommand ([`paper`](mod@paper), [`run`](mod@run) with `compare`,
//! [`eval`](mod@eval), [`info`](mod@info), [`bench`](mod@bench), [`sweep`](mod@sweep)), the
//! flags that load a URDF ([`model_args`]), and the output they share ([`output`]: stdout,
//! files, the output folder; [`table`]: the comparison table; [`report`](mod@report): the HTML
//! report). Every public item is
//! re-exported here, at the path the binary and the tests use.

#[macro_use]
pub mod output;
pub mod bench;
pub mod eval;
pub mod eval_with;
pub mod info;
pub mod model_args;
pub mod paper;
pub mod report;
pub mod run;
pub mod sweep;
pub mod table;

pub use bench::{BenchArgs, bench};
pub use eval::{EvalArgs, Evaluation, eval, evaluate_states, parse_vector};
pub use eval_with::{Extra, Extras, parse_with};
pub use info::{InfoArgs, info};
pub use model_args::{
    FloatingBaseArg, JointOrderArg, JointOrderChoice, load_model, load_model_with,
};
pub use output::{OutputArgs, scenario_folder, write_stdout};
pub use paper::{PAPER_SCENARIO, PaperArgs, paper};
pub use report::{ReportArgs, write_report};
pub use run::{CompareArgs, MethodParams, RunArgs, compare, run, write_comparison};
pub use sweep::{SweepArgs, sweep};
pub use table::{JOINT_TABLE_LEGEND, TABLE_LEGEND, display_width};
