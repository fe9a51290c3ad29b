//! The `dualtrack` program on top of the simulation library `dualtrack-sim`: the command line
//! (`src/main.rs`: `run`, `gains`, `eval`, `init`, `study`) and what only the program does:
//! the output folders of `run` ([`output`]) and `study` ([`study_output`]), written all or
//! nothing through [`atomic`], their figures ([`plots`], [`heatmap`]), `eval` (dynamics and
//! derivatives at user points, as JSON) and `init` (a scenario file for a URDF arm). The runs
//! and studies themselves are `dualtrack_sim::study` and `dualtrack_sim::montecarlo`. Errors
//! are typed ([`CliError`]: the library's, and the program's writes).

pub mod atomic;
pub mod error;
pub mod eval;
pub mod heatmap;
pub mod init;
pub mod output;
pub mod plots;
pub mod study_output;

pub use error::{CliError, Result};
