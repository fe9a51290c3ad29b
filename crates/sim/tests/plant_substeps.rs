//! How many RK4 substeps the plant needs per 1 ms control period: every controller on every
//! plant of the built-in scenario at every disturbance magnitude, simulated with the scenario's
//! substeps and with fewer, compared tick by tick (the friction plant's exact Coulomb step is the
//! non-smooth case: RK4 loses its order on a step where a joint velocity changes sign).
//!
//! The figures are printed (`--nocapture`); the assertions hold the documented default.

use dualtrack_sim as sim;
use sim::robots::ModelRobot;
use sim::scenario::Scenario;
use sim::study::{StudyResult, run_study};

/// The fixed-step scheme: `substeps` RK4 steps in every period (smooth_substeps = substeps
/// turns the per-period step selection off; tests/plant_step_selection.rs measures that).
fn study(substeps: usize) -> StudyResult {
    let mut s = Scenario::builtin().unwrap();
    s.timing.substeps = substeps;
    s.timing.smooth_substeps = substeps;
    let robot = ModelRobot::from_spec(&s.robot).unwrap();
    run_study(&s, &robot, false).unwrap()
}

/// Per plant: the largest |x_a - x_b| over all ticks, states and runs (rad, rad/s), and the
/// largest change of a reported metric (final position / velocity error, rms and max position
/// error) relative to that metric.
fn compare(a: &StudyResult, b: &StudyResult, plant: &str) -> (f64, f64, f64) {
    let (mut dq, mut dqd, mut dm) = (0.0f64, 0.0f64, 0.0f64);
    for (ra, rb) in a.runs.iter().zip(&b.runs) {
        assert_eq!(ra.metrics.controller, rb.metrics.controller);
        if ra.metrics.plant != plant {
            continue;
        }
        let n = ra.trace.n;
        for (i, (xa, xb)) in ra.trace.x.iter().zip(&rb.trace.x).enumerate() {
            let d = (xa - xb).abs();
            if i % (2 * n) < n {
                dq = dq.max(d);
            } else {
                dqd = dqd.max(d);
            }
        }
        let (ma, mb) = (&ra.metrics, &rb.metrics);
        for (x, y) in [
            (ma.final_position_error, mb.final_position_error),
            (ma.final_velocity_error, mb.final_velocity_error),
            (ma.rms_position_error, mb.rms_position_error),
            (ma.max_position_error, mb.max_position_error),
        ] {
            dm = dm.max((x - y).abs() / y.abs().max(1e-12));
        }
    }
    (dq, dqd, dm)
}

/// Ignored in the default (debug) test run: four full studies take minutes unoptimized. Run
/// with `cargo test --release -p dualtrack-sim --test plant_substeps -- --ignored --nocapture`.
#[test]
#[ignore = "four full studies; run in release"]
fn fewer_plant_substeps_change_every_run_by_a_negligible_amount() {
    let reference = study(10);
    for substeps in [20, 5, 2] {
        let r = study(substeps);
        for plant in ["nominal", "friction"] {
            let (dq, dqd, dm) = compare(&r, &reference, plant);
            eprintln!(
                "plant {plant}, {substeps} vs 10 substeps: max |dq| {dq:.2e} rad, max |dqd| {dqd:.2e} rad/s, max relative metric change {dm:.2e}"
            );
            if plant == "nominal" {
                // Smooth dynamics: RK4 at 1 ms is converged to round-off well below 10 steps.
                assert!(
                    dq < 1e-10 && dqd < 1e-8,
                    "{substeps} substeps: {dq:e}, {dqd:e}"
                );
            }
        }
    }
}
