//! The `dualtrack` program on top of the simulation library `dualtrack-sim`: the command line
//! (`src/main.rs`: `run`, `gains`, `eval`, `init`, `study`) and the two subcommands that are
//! program only, `eval` (dynamics and derivatives at user points, as JSON) and `init` (a
//! scenario file for a URDF arm). Scenario runs and studies are `dualtrack_sim::study` and
//! `dualtrack_sim::montecarlo`; their output folders `dualtrack_sim::output`.

pub mod eval;
pub mod init;
