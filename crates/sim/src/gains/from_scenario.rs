//! The gains of a scenario: the program's entry points over [`GainProblem`]. A scenario
//! builds its problem ([`Scenario::gain_problem`]); these functions keep the signatures the
//! program, its tests and benches call, and choose the sweep of `cost.method`.

use std::sync::Arc;
use std::time::Instant;

use dynamics::Model;
use sweep::{GainSchedule, SweepOptions};

use super::{
    DEFAULT_LINEARIZATION_THREADS, GainOptions, ScheduleGains, StageSource, sampled_stability,
    sweep_options,
};
use crate::error::Result;
use crate::nominal::Nominal;
use crate::provider::OptimalGains;
use crate::sampled;
use crate::scenario::{MethodChoice, Scenario, SweepMethod};

/// The gain schedule of the scenario along `nominal` with the control model `model`, with
/// [`sweep_options`] and [`StageSource::CubicKnots`].
pub fn gain_schedule(
    model: &Model,
    scenario: &Scenario,
    nominal: &Nominal,
    method: SweepMethod,
) -> Result<GainSchedule> {
    gain_schedule_with(model, scenario, nominal, method, &sweep_options(method))
}

/// [`gain_schedule`] with explicit sweep options (integration substeps, backend, formulation),
/// e.g. to check the integration accuracy by halving the step.
pub fn gain_schedule_with(
    model: &Model,
    scenario: &Scenario,
    nominal: &Nominal,
    method: SweepMethod,
    opts: &SweepOptions,
) -> Result<GainSchedule> {
    gain_schedule_from(
        model,
        scenario,
        nominal,
        method,
        opts,
        StageSource::CubicKnots,
    )
}

/// [`gain_schedule_with`] with an explicit [`StageSource`], the knot linearizations on
/// [`DEFAULT_LINEARIZATION_THREADS`] threads.
pub fn gain_schedule_from(
    model: &Model,
    scenario: &Scenario,
    nominal: &Nominal,
    method: SweepMethod,
    opts: &SweepOptions,
    source: StageSource,
) -> Result<GainSchedule> {
    gain_schedule_threads(
        model,
        scenario,
        nominal,
        method,
        opts,
        source,
        DEFAULT_LINEARIZATION_THREADS,
    )
}

/// [`gain_schedule_from`] on `threads` threads (at least one): the scenario's
/// [`GainProblem`] with these options, solved ([`GainProblem::solve`] says how the threads
/// share the work; the schedule is the same for every thread count, bit for bit).
pub fn gain_schedule_threads(
    model: &Model,
    scenario: &Scenario,
    nominal: &Nominal,
    method: SweepMethod,
    opts: &SweepOptions,
    source: StageSource,
    threads: usize,
) -> Result<GainSchedule> {
    let mut problem = scenario.gain_problem(model, nominal, method)?;
    problem.options = GainOptions {
        sweep: opts.clone(),
        source,
        threads,
    };
    problem.solve()
}

/// The gains of a scenario's `cost.method` ([`scenario_schedule`]).
#[derive(Debug, Clone)]
pub struct ChosenSchedule {
    /// The schedule.
    pub schedule: GainSchedule,
    /// The sweep that made it.
    pub method: SweepMethod,
    /// What the user should know about the choice, one line naming `cost.method`: which sweep
    /// `auto` took and why, or a warning that explicitly continuous gains diverge at the
    /// controller rate.
    pub note: Option<String>,
}

/// The gain schedule of the scenario's `cost.method`: `discrete` and `continuous` as asked (a
/// warning in [`ChosenSchedule::note`] when continuous gains diverge under the zero-order hold
/// at the controller rate); `auto` takes the continuous sweep where its gains are stable at
/// that rate (and the sweep succeeds), else the discrete one, and says so.
pub fn scenario_schedule(
    model: &Model,
    scenario: &Scenario,
    nominal: &Nominal,
) -> Result<ChosenSchedule> {
    let rate = scenario.timing.rate_hz;
    let unstable = |w: &sampled::Worst| {
        format!(
            "the continuous gains diverge under the {rate} Hz zero-order hold (spectral radius \
             {:.3} of the sampled closed loop at t = {} s)",
            w.radius, w.t
        )
    };
    let chosen = |schedule, method, note| ChosenSchedule {
        schedule,
        method,
        note,
    };
    match scenario.cost.method {
        MethodChoice::Discrete => {
            let s = gain_schedule(model, scenario, nominal, SweepMethod::Discrete)?;
            Ok(chosen(s, SweepMethod::Discrete, None))
        }
        MethodChoice::Continuous => {
            let s = gain_schedule(model, scenario, nominal, SweepMethod::Continuous)?;
            let w = sampled_stability(model, nominal, &s)?;
            let note = w.unstable().then(|| {
                format!(
                    "warning: cost.method = \"continuous\": {}; the optimal controller will \
                     diverge: use cost.method = \"discrete\" (or \"auto\")",
                    unstable(&w)
                )
            });
            Ok(chosen(s, SweepMethod::Continuous, note))
        }
        MethodChoice::Auto => {
            let why = match gain_schedule(model, scenario, nominal, SweepMethod::Continuous) {
                Ok(s) => {
                    let w = sampled_stability(model, nominal, &s)?;
                    if !w.unstable() {
                        return Ok(chosen(s, SweepMethod::Continuous, None));
                    }
                    unstable(&w)
                }
                Err(e) => format!("the continuous sweep failed ({e})"),
            };
            let s = gain_schedule(model, scenario, nominal, SweepMethod::Discrete)?;
            let note = format!("note: cost.method = \"auto\" took the discrete sweep: {why}");
            Ok(chosen(s, SweepMethod::Discrete, Some(note)))
        }
    }
}

/// [`scenario_schedule`], timed, as the optimal controller's gains.
pub fn optimal_gains(
    model: &Model,
    scenario: &Scenario,
    nominal: &Nominal,
) -> Result<OptimalGains> {
    let start = Instant::now();
    let c = scenario_schedule(model, scenario, nominal)?;
    Ok(OptimalGains {
        gains: Arc::new(ScheduleGains::new(c.schedule)),
        wall_time: start.elapsed().as_secs_f64(),
        method: Some(c.method),
        note: c.note,
    })
}
