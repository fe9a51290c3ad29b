//! Per-period step selection of the plant integration (closed_loop): a control period takes
//! `smooth_substeps` RK4 steps where the plant is smooth over it and `substeps` steps where a
//! joint velocity with an exact Coulomb step changes sign. Against a fixed-step reference with
//! many substeps, on both plants of the built-in scenario, every controller and two disturbance
//! sizes, the selected steps must be no less accurate than the old fixed 10 substeps, and on the
//! (smooth) nominal plant equal to fixed 10 up to round-off. The forward-dynamics calls of one
//! optimal-controller run are counted (a counting wrapper around the plant).
//!
//! The quick variant (always run, also in debug) simulates the first 150 ticks of the 2 s
//! scenario (a shorter tf would make the quintic faster and the test unrepresentative) at two
//! disturbances; the thorough one (ignored; `cargo test --release -p dualtrack-sim --test
//! plant_step_selection -- --ignored --nocapture`) all 2000 ticks at all four disturbances.

use dualtrack_sim as sim;
use sim::closed_loop::{LoopOptions, simulate};
use sim::controller::{ComputedTorque, Controller, Feedforward, Optimal, Pd};
use sim::error::Result;
use sim::model_dynamics::ModelDynamics;
use sim::provider::RobotProvider;
use sim::robot::RobotDynamics;
use sim::robots::ModelRobot;
use sim::scenario::{ControllerSpec, Scenario};
use sim::study::prepare;

/// A plant that counts its forward-dynamics calls.
struct Counting {
    inner: ModelDynamics,
    calls: usize,
}

impl RobotDynamics for Counting {
    fn dof(&self) -> usize {
        self.inner.dof()
    }
    fn inverse_dynamics(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut [f64],
    ) -> Result<()> {
        self.inner.inverse_dynamics(q, qd, qdd, tau)
    }
    fn forward_dynamics(
        &mut self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<()> {
        self.calls += 1;
        self.inner.forward_dynamics(q, qd, tau, qdd)
    }
    fn torque_limits(&self) -> &[f64] {
        self.inner.torque_limits()
    }
    fn velocity_switch_band(&self, joint: usize) -> Option<f64> {
        self.inner.velocity_switch_band(joint)
    }
}

/// One closed-loop run: its plant and controller names and the true states at the ticks.
struct Run {
    plant: String,
    controller: String,
    disturbance: f64,
    x: Vec<f64>,
    /// Forward-dynamics calls of this run.
    calls: usize,
}

/// Every plant x disturbance x controller of the built-in scenario over its first `ticks`
/// ticks with the given step counts; also the forward-dynamics calls per plant (all runs).
fn runs(ticks: usize, magnitudes: &[f64], opts: &LoopOptions) -> (Vec<Run>, Vec<(String, usize)>) {
    let s = Scenario::builtin().unwrap();
    let robot = ModelRobot::from_spec(&s.robot).unwrap();
    let nominal = prepare(&s, &robot).unwrap();
    let mut short = (*nominal).clone();
    short.intervals = ticks.min(nominal.intervals);
    let n = nominal.n;
    let gains = robot.optimal_gains(&s, &nominal).unwrap().gains;
    let opts = LoopOptions {
        saturation: s.timing.saturation,
        ..opts.clone()
    };
    let mut out = Vec::new();
    let mut calls = Vec::new();
    for (k, spec) in s.plants.iter().enumerate() {
        let mut plant = Counting {
            inner: ModelDynamics::new(robot.plant_model(spec, Some(k)).unwrap()),
            calls: 0,
        };
        for &d in magnitudes {
            let x0: Vec<f64> = (0..2 * n)
                .map(|i| {
                    if i < n {
                        d.mul_add(s.disturbances.direction[i], s.trajectory.q0[i])
                    } else {
                        0.0
                    }
                })
                .collect();
            for c in &s.controllers {
                let mut ctrl: Box<dyn Controller> = match c {
                    ControllerSpec::Feedforward { name } => {
                        Box::new(Feedforward::new(name, nominal.clone()))
                    }
                    ControllerSpec::Pd { name, kp, kd } => {
                        Box::new(Pd::new(name, nominal.clone(), kp.clone(), kd.clone()).unwrap())
                    }
                    ControllerSpec::ComputedTorque { name, omega, zeta } => Box::new(
                        ComputedTorque::new(
                            name,
                            nominal.clone(),
                            robot.control_model().unwrap(),
                            omega,
                            zeta,
                        )
                        .unwrap(),
                    ),
                    ControllerSpec::Optimal { name } => {
                        Box::new(Optimal::new(name, nominal.clone(), gains.clone()).unwrap())
                    }
                    // The plant's step selection does not depend on the controller; the
                    // MPC runs (the built-in has one) are left out.
                    ControllerSpec::Mpc { .. } => continue,
                };
                let before = plant.calls;
                let tr = simulate(&mut plant, ctrl.as_mut(), &short, &x0, &opts).unwrap();
                out.push(Run {
                    plant: spec.name.clone(),
                    controller: c.name().to_string(),
                    disturbance: d,
                    x: tr.x,
                    calls: plant.calls - before,
                });
            }
        }
        calls.push((spec.name.clone(), plant.calls));
    }
    (out, calls)
}

/// Largest |q_a - q_b| (rad) and |qd_a - qd_b| (rad/s) over all ticks and runs of `plant`.
fn max_state_diff(a: &[Run], b: &[Run], plant: &str) -> (f64, f64) {
    let (mut dq, mut dqd) = (0.0f64, 0.0f64);
    for (ra, rb) in a.iter().zip(b) {
        assert_eq!((&ra.plant, &ra.controller), (&rb.plant, &rb.controller));
        if ra.plant != plant {
            continue;
        }
        for (i, (xa, xb)) in ra.x.iter().zip(&rb.x).enumerate() {
            let d = (xa - xb).abs();
            // Rows are (q, qd) with 6 joints each.
            if i % 12 < 6 {
                dq = dq.max(d);
            } else {
                dqd = dqd.max(d);
            }
        }
    }
    (dq, dqd)
}

fn steps(substeps: usize, smooth_substeps: usize) -> LoopOptions {
    LoopOptions {
        substeps,
        smooth_substeps,
        ..LoopOptions::default()
    }
}

/// Runs the comparison against fixed `reference_substeps` and asserts the accuracy claims.
fn check(ticks: usize, magnitudes: &[f64], reference_substeps: usize) {
    let (reference, _) = runs(
        ticks,
        magnitudes,
        &steps(reference_substeps, reference_substeps),
    );
    let (fixed, calls_fixed) = runs(ticks, magnitudes, &steps(10, 10));
    let (selected, calls_selected) = runs(ticks, magnitudes, &steps(10, 2));
    for plant in ["nominal", "friction"] {
        let (fq, fqd) = max_state_diff(&fixed, &reference, plant);
        let (sq, sqd) = max_state_diff(&selected, &reference, plant);
        let (dq, dqd) = max_state_diff(&selected, &fixed, plant);
        eprintln!(
            "{ticks} ticks, plant {plant}: max error vs fixed {reference_substeps}: fixed 10 {fq:.3e} rad / {fqd:.3e} rad/s, selected 2|10 {sq:.3e} rad / {sqd:.3e} rad/s; selected vs fixed 10 {dq:.3e} rad / {dqd:.3e} rad/s"
        );
        for (what, e_sel, e_fixed) in [("q", sq, fq), ("qd", sqd, fqd)] {
            assert!(
                e_sel <= e_fixed * (1.0 + 1e-6) + 1e-12,
                "{plant} {what}: selected {e_sel:e} vs fixed 10 {e_fixed:e}"
            );
        }
        if plant == "nominal" {
            // Smooth plant: 2 RK4 steps per 1 ms period are converged to round-off.
            assert!(dq <= 1e-12 && dqd <= 1e-10, "nominal: {dq:e}, {dqd:e}");
        }
    }
    for ((plant, before), (_, after)) in calls_fixed.into_iter().zip(calls_selected) {
        let runs = magnitudes.len() * 4;
        eprintln!(
            "{ticks} ticks, plant {plant}: forward-dynamics calls per run (mean of {runs}) {} -> {}",
            before / runs,
            after / runs
        );
        assert!(after < before, "{plant}: {after} >= {before}");
    }
    // The bench's case: the optimal controller at the largest disturbance <= 0.1.
    let d = magnitudes
        .iter()
        .copied()
        .filter(|&d| d <= 0.1)
        .fold(0.0, f64::max);
    for (a, b) in fixed.iter().zip(&selected) {
        if a.controller == "optimal" && a.disturbance == d {
            eprintln!(
                "{ticks} ticks, plant {}, optimal, d = {d}: forward-dynamics calls {} -> {}",
                a.plant, a.calls, b.calls
            );
        }
    }
}

#[test]
fn selected_steps_are_as_accurate_as_fixed_ten_on_a_short_horizon() {
    check(150, &[0.05, 0.4], 40);
}

#[test]
#[ignore = "full 2 s runs; run in release"]
fn selected_steps_are_as_accurate_as_fixed_ten_on_the_full_scenario() {
    check(2000, &[0.05, 0.1, 0.2, 0.4], 40);
}

/// Whether a finer step across the switches pays: against fixed 160 substeps, the friction
/// plant's error of 10, 20 and 40 fine steps (2 coarse ones elsewhere), with the calls per run.
/// Measured (release): fixed 10 2.85e-4 rad (80000 calls per run); 2|10 2.85e-4 rad (44430);
/// 2|20 1.29e-4 rad (79980); 2|40 5.44e-5 rad (151201): first order in the fine step, and a
/// sticking joint keeps many periods on it, so the scenario keeps `substeps = 10` (its results
/// unchanged) and `substeps = 20` buys 2.2x accuracy at the old cost.
#[test]
#[ignore = "full 2 s runs at 160 substeps; run in release"]
fn finer_switch_steps_against_a_fine_reference() {
    let magnitudes = [0.05, 0.1, 0.2, 0.4];
    let (reference, _) = runs(2000, &magnitudes, &steps(160, 160));
    let (fixed, calls_fixed) = runs(2000, &magnitudes, &steps(10, 10));
    for fine in [10, 20, 40] {
        let (selected, calls) = runs(2000, &magnitudes, &steps(fine, 2));
        let (fq, fqd) = max_state_diff(&fixed, &reference, "friction");
        let (sq, sqd) = max_state_diff(&selected, &reference, "friction");
        let per_run = |c: &[(String, usize)]| c[1].1 / (4 * magnitudes.len());
        eprintln!(
            "friction plant vs fixed 160: fixed 10 {fq:.3e} rad / {fqd:.3e} rad/s ({} calls per run), selected 2|{fine} {sq:.3e} rad / {sqd:.3e} rad/s ({} calls per run)",
            per_run(&calls_fixed),
            per_run(&calls)
        );
        assert!(
            sq <= fq * (1.0 + 1e-6) + 1e-12,
            "2|{fine}: {sq:e} vs {fq:e}"
        );
    }
}
