//! Closed-loop simulation of optimal trajectory tracking: scenario, nominal trajectory,
//! linearization, sweep, gain schedule, closed loop and outputs; the `dualtrack` program.
//!
//! Pipeline (paper eq. 1-2, 41): a nominal [`trajectory`] is tabulated with the control model's
//! inverse dynamics ([`nominal`], eq. 2); [`controller`]s compute the torque at the controller
//! ticks; the [`closed_loop`] integrates a separate plant model with RK4 under zero-order hold;
//! [`metrics`] summarise each run.
//!
//! Library and program: the modules above take plain values (the gains: one
//! [`gains::GainProblem`] and [`gains::GainProblem::solve`]); [`scenario`] files, [`study`],
//! [`output`], [`plots`] and the CLI are the program on top of them, which builds its gain
//! problem from a scenario ([`scenario::Scenario::gain_problem`]).

pub mod atomic;
pub mod closed_loop;
pub mod controller;
pub mod costate;
pub mod error;
pub mod eval;
pub mod gains;
pub mod heatmap;
pub mod init;
pub mod limits;
pub mod metrics;
pub mod model_dynamics;
pub mod montecarlo;
pub mod nominal;
pub mod output;
pub mod plots;
pub mod provider;
pub mod rng;
pub mod robot;
pub mod robots;
pub mod sampled;
pub mod scenario;
pub mod study;
pub mod trajectory;

pub use error::{Result, SimError};
