//! The tracking study of `dualtrack run`: every controller on every plant and every initial
//! disturbance, from one scenario.

use std::sync::Arc;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use crate::closed_loop::{LoopOptions, Trace, simulate_recording};
use crate::controller::{ComputedTorque, Controller, Feedforward, Mpc, MpcSettings, Optimal, Pd};
use crate::error::{Result, SimError};
use crate::metrics::{self, RunMetrics};
use crate::nominal::Nominal;
use crate::provider::{OptimalGains, RobotProvider};
use crate::scenario::{ControllerSpec, Scenario};
use crate::trajectory::Path;

/// One simulated case with its trace.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Metrics row.
    pub metrics: RunMetrics,
    /// The sampled history.
    pub trace: Trace,
}

/// Everything the outputs need.
#[derive(Debug)]
pub struct StudyResult {
    /// The scenario.
    pub scenario: Scenario,
    /// Nominal trajectory and control.
    pub nominal: Arc<Nominal>,
    /// Optimal gains, if an optimal controller was asked for.
    pub gains: Option<OptimalGains>,
    /// Torque limits of the robot.
    pub torque_limits: Vec<f64>,
    /// Runs in the order plant, disturbance, controller.
    pub runs: Vec<RunResult>,
    /// Wall time of the closed-loop runs, s.
    pub sim_wall_time: f64,
}

/// The nominal path of a scenario (quintic, or quintic segments through the vias).
pub fn path_of(s: &Scenario) -> Result<Path> {
    let tr = &s.trajectory;
    let mut points = vec![tr.q0.clone()];
    let mut times = vec![0.0];
    for v in &tr.vias {
        points.push(v.q.clone());
        times.push(v.t);
    }
    points.push(tr.qf.clone());
    times.push(tr.tf);
    Path::through(&points, &times)
}

/// Validates the scenario against the robot and tabulates the nominal.
pub fn prepare(s: &Scenario, robot: &dyn RobotProvider) -> Result<Arc<Nominal>> {
    s.validate(robot.dof(), &robot.position_limits())?;
    let mut control = robot.control_model()?;
    Ok(Arc::new(Nominal::tabulate(
        path_of(s)?,
        s.ticks(),
        control.as_mut(),
    )?))
}

/// The optimal gains if any controller of the scenario needs them (the sweep is the costly
/// part of a study's set-up).
pub(crate) fn gains_if_needed(
    s: &Scenario,
    robot: &dyn RobotProvider,
    nominal: &Nominal,
) -> Result<Option<OptimalGains>> {
    let needed = s
        .controllers
        .iter()
        .any(|c| matches!(c, ControllerSpec::Optimal { .. }));
    Ok(if needed {
        Some(
            robot
                .optimal_gains(s, nominal)
                .map_err(|e| in_sweep(e, s.cost.method))?,
        )
    } else {
        None
    })
}

/// A failure of the optimal-gain computation, naming the scenario keys it comes from.
pub fn in_sweep(e: SimError, method: impl std::fmt::Debug) -> SimError {
    if !e.is_computation() {
        return e;
    }
    SimError::InGains {
        method: format!("{method:?}").to_lowercase(),
        source: Box::new(e),
    }
}

/// A failure of one closed-loop run, naming its controller, plant and disturbance: a failed
/// computation, or a divergence that is an error (from the initial state, before any step).
pub(crate) fn in_run(e: SimError, controller: &str, plant: &str, d: f64) -> SimError {
    if !e.is_computation() && !matches!(e, SimError::Diverged { .. }) {
        return e;
    }
    SimError::InRun {
        controller: controller.to_owned(),
        plant: plant.to_owned(),
        d,
        source: Box::new(e),
    }
}

/// A progress bar on stderr over `len` runs labelled `message`, showing the indicatif key
/// `clock` (`elapsed` or `eta`); hidden unless `show`.
pub(crate) fn progress_bar(
    show: bool,
    len: usize,
    message: &'static str,
    clock: &str,
) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::new(len as u64);
    let template = format!("{{msg:>12}} [{{bar:40}}] {{pos}}/{{len}} runs ({{{clock}}})");
    if let Ok(style) = ProgressStyle::with_template(&template) {
        b.set_style(style.progress_chars("=> "));
    }
    b.set_message(message);
    b
}

/// The controller of a scenario entry (the optimal one takes the precomputed gains).
pub(crate) fn make_controller(
    spec: &ControllerSpec,
    nominal: &Arc<Nominal>,
    robot: &dyn RobotProvider,
    gains: Option<&OptimalGains>,
) -> Result<Box<dyn Controller>> {
    Ok(match spec {
        ControllerSpec::Feedforward { name } => Box::new(Feedforward::new(name, nominal.clone())),
        ControllerSpec::Pd { name, kp, kd } => {
            Box::new(Pd::new(name, nominal.clone(), kp.clone(), kd.clone())?)
        }
        ControllerSpec::ComputedTorque { name, omega, zeta } => Box::new(ComputedTorque::new(
            name,
            nominal.clone(),
            robot.control_model()?,
            omega,
            zeta,
        )?),
        ControllerSpec::Optimal { name } => {
            let g = gains.ok_or_else(|| SimError::GainsMissing {
                controller: name.clone(),
            })?;
            Box::new(Optimal::new(name, nominal.clone(), g.gains.clone())?)
        }
        ControllerSpec::Mpc {
            name,
            horizon,
            knot_dt,
            max_iter,
            observer_tc,
            terminal_scale,
            final_weight,
            q_diag,
            r_diag,
            plan_friction,
            friction_eps,
            state_limits,
            limit_weight,
            limit_margin,
        } => {
            let model = if *plan_friction {
                robot.planning_model_with_friction(*friction_eps)?
            } else {
                robot.planning_model()
            };
            let model = model.ok_or_else(|| {
                SimError::invalid("controllers", "an mpc controller needs a model-based robot")
            })?;
            let settings = MpcSettings {
                horizon: *horizon,
                knot_dt: *knot_dt,
                max_iter: *max_iter,
                observer_tc: *observer_tc,
                terminal_scale: *terminal_scale,
                final_weight: *final_weight,
                q_diag: q_diag.clone(),
                r_diag: r_diag.clone(),
                state_limits: state_limits.then_some((*limit_weight, *limit_margin)),
            };
            Box::new(Mpc::new(name, nominal.clone(), model, settings)?)
        }
    })
}

/// Runs the whole study (in parallel; a progress bar on stderr when `progress`).
pub fn run_study(s: &Scenario, robot: &dyn RobotProvider, progress: bool) -> Result<StudyResult> {
    let mut cases = Vec::new();
    for p in &s.plants {
        for &d in &s.disturbances.magnitudes {
            for c in &s.controllers {
                cases.push((p, d, c));
            }
        }
    }
    // Every run's trace is kept until the outputs are written: bound their sum first.
    let ticks = s.trajectory.tf * s.timing.rate_hz;
    crate::limits::Limits::from_env()?.check_traces(
        "controllers",
        cases.len(),
        ticks,
        robot.dof(),
    )?;
    let nominal = prepare(s, robot)?;
    let gains = gains_if_needed(s, robot, &nominal)?;
    let n = robot.dof();
    let limits = robot.torque_limits();
    let bar = progress_bar(
        progress && cases.len() > 1,
        cases.len(),
        "simulating",
        "elapsed",
    );
    let start = Instant::now();
    let runs: Vec<Result<RunResult>> = cases
        .par_iter()
        .map(|(p, d, c)| {
            let mut plant = robot.plant(p)?;
            let mut ctrl = make_controller(c, &nominal, robot, gains.as_ref())?;
            let mut x0 = vec![0.0; 2 * n];
            for i in 0..n {
                x0[i] = s.trajectory.q0[i] + d * s.disturbances.direction[i];
            }
            let opts = LoopOptions {
                substeps: s.timing.substeps,
                smooth_substeps: s.timing.smooth_substeps,
                saturation: s.timing.saturation,
                noise_q: p.noise_q,
                noise_qd: p.noise_qd,
                seed: p.seed,
                ..LoopOptions::default()
            };
            // A diverging controller is a result of the study (recorded in the metrics and
            // the legends), not a reason to lose the other runs.
            let trace = simulate_recording(plant.as_mut(), ctrl.as_mut(), &nominal, &x0, &opts)
                .map_err(|e| in_run(e, c.name(), &p.name, *d))?;
            let m = metrics::compute(c.name(), &p.name, *d, &trace, &nominal, &limits);
            bar.inc(1);
            Ok(RunResult { metrics: m, trace })
        })
        .collect();
    bar.finish_and_clear();
    let runs = runs.into_iter().collect::<Result<Vec<_>>>()?;
    Ok(StudyResult {
        scenario: s.clone(),
        nominal,
        gains,
        torque_limits: limits,
        runs,
        sim_wall_time: start.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{TWO_JOINTS, TwoPendulums};

    #[test]
    fn study_runs_every_case_and_feedback_beats_feedforward() {
        let s = Scenario::from_toml(TWO_JOINTS).unwrap();
        let res = run_study(&s, &TwoPendulums, false).unwrap();
        assert_eq!(res.runs.len(), 2 * 2 * 4);
        let get = |c: &str, p: &str, d: f64| {
            res.runs
                .iter()
                .find(|r| {
                    r.metrics.controller == c && r.metrics.plant == p && r.metrics.disturbance == d
                })
                .unwrap()
                .metrics
                .clone()
        };
        // Feedback beats feedforward on a disturbed start.
        assert!(
            get("pd", "nominal", 0.3).final_position_error
                < get("ff", "nominal", 0.3).final_position_error
        );
        assert!(
            get("opt", "friction", 0.3).rms_position_error
                < get("ff", "friction", 0.3).rms_position_error
        );
    }
}
