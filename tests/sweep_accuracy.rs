//! Issue 4's accuracy criterion on the real PUMA-560 scenario: the built-in scenario's gains at
//! 1 ms knots change by less than 1e-9 (relative) when the sweep's RK4 step is halved, away from
//! tf (where the gains grow like 1/(tf - t)^k and only the last knots are sensitive).

use dualtrack::sim::gains::gain_schedule_with;
use dualtrack::sim::robots::ModelRobot;
use dualtrack::sim::scenario::{Scenario, SweepMethod};
use dualtrack::sim::study::prepare;
use dualtrack::sweep::SweepOptions;

fn max_relative_change(a: &nalgebra::DMatrix<f64>, b: &nalgebra::DMatrix<f64>) -> f64 {
    let scale = b.amax().max(1e-300);
    (a - b).amax() / scale
}

#[test]
fn halving_the_sweep_step_changes_puma_gains_below_1e_9() {
    let s = Scenario::builtin().unwrap();
    let robot = ModelRobot::from_spec(&s.robot).unwrap();
    let nominal = prepare(&s, &robot).unwrap();
    let run = |substeps: usize| {
        let opts = SweepOptions {
            substeps,
            ..SweepOptions::default()
        };
        gain_schedule_with(&robot.control, &s, &nominal, SweepMethod::Continuous, &opts).unwrap()
    };
    // The default step, and half of it.
    let default_substeps = SweepOptions::default().substeps;
    let coarse = run(default_substeps);
    let fine = run(2 * default_substeps);
    assert_eq!(coarse.t, fine.t);
    let tf = *fine.t.last().unwrap();
    let (mut away, mut near) = (0.0f64, 0.0f64);
    for k in 0..fine.t.len() {
        let change = max_relative_change(&coarse.k1[k], &fine.k1[k]);
        assert!(change.is_finite(), "K1 not finite at t = {}", fine.t[k]);
        if fine.t[k] <= tf - 0.05 {
            away = away.max(change);
        } else {
            near = near.max(change);
        }
    }
    eprintln!(
        "PUMA K1, {default_substeps} -> {} substeps:",
        2 * default_substeps
    );
    eprintln!(" away from tf {away:e}, last 50 ms {near:e}");
    assert!(away < 1e-9, "K1 changed by {away:e} away from tf");
}
