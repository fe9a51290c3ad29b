//! Closed-loop simulation of optimal trajectory tracking, as a library: scenario, nominal
//! trajectory, linearization, sweep, gain schedule, controllers, closed loop, metrics, studies.
//!
//! Pipeline (paper eq. 1-2, 41): a nominal [`trajectory`] is tabulated with the control model's
//! inverse dynamics ([`nominal`], eq. 2); [`controller`]s compute the torque at the controller
//! ticks; the [`closed_loop`] integrates a separate plant model with RK4 under zero-order hold;
//! [`metrics`] summarise each run.
//!
//! The modules above take plain values (the gains: one [`gains::GainProblem`] and
//! [`gains::GainProblem::solve`]); a [`scenario`] describes a whole [`study`] and builds its
//! gain problem ([`scenario::Scenario::gain_problem`]). Results are values (a
//! [`study::StudyResult`], a [`montecarlo::StudyReport`] and its markdown table); the crate
//! writes no file: the `dualtrack` program, the crate `dualtrack-cli` on top of this one, writes
//! the output folders and draws the figures. Errors are typed ([`SimError`]).

pub mod closed_loop;
pub mod controller;
pub mod costate;
pub mod error;
pub mod gains;
pub mod limits;
pub mod metrics;
pub mod model_dynamics;
pub mod montecarlo;
pub mod nominal;
pub mod provider;
pub mod rng;
pub mod robot;
pub mod robots;
pub mod sampled;
pub mod scenario;
pub mod study;
#[doc(hidden)]
pub mod testing;
pub mod trajectory;

pub use error::{Result, SimError};
