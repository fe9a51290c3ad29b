//! Issue 4's accuracy criterion on the real PUMA-560 scenario: the built-in scenario's gains at
//! 1 ms knots change by less than 1e-9 (relative) when the sweep's RK4 step is halved, away from
//! tf (where the gains grow like 1/(tf - t)^k and only the last knots are sensitive); and the
//! two approximations of the fast gain precompute (stage matrices interpolated between the
//! knots, `sweep_substeps(method)` RK4 steps per interval) stay below that criterion against the
//! reference (a linearization at every RK4 node, 4 and 8 steps per interval), continuous and
//! discrete.

use dualtrack::sim::gains::{StageSource, gain_schedule_from, sweep_options, sweep_substeps};
use dualtrack::sim::nominal::Nominal;
use dualtrack::sim::robots::ModelRobot;
use dualtrack::sim::scenario::{Scenario, SweepMethod};
use dualtrack::sim::study::prepare;
use dualtrack::sweep::{GainSchedule, SweepOptions};

fn max_relative_change(a: &nalgebra::DMatrix<f64>, b: &nalgebra::DMatrix<f64>) -> f64 {
    let scale = b.amax().max(1e-300);
    (a - b).amax() / scale
}

/// Largest per-knot relative K1 difference, away from tf (t <= tf - 50 ms) and near it.
fn k1_change(a: &GainSchedule, b: &GainSchedule) -> (f64, f64) {
    assert_eq!(a.t, b.t);
    let tf = *b.t.last().unwrap();
    let (mut away, mut near) = (0.0f64, 0.0f64);
    for k in 0..b.t.len() {
        let change = max_relative_change(&a.k1[k], &b.k1[k]);
        assert!(change.is_finite(), "K1 not finite at t = {}", b.t[k]);
        if b.t[k] <= tf - 0.05 {
            away = away.max(change);
        } else {
            near = near.max(change);
        }
    }
    (away, near)
}

struct Setup {
    s: Scenario,
    robot: ModelRobot,
    nominal: std::sync::Arc<Nominal>,
}

fn setup() -> Setup {
    let s = Scenario::builtin().unwrap();
    let robot = ModelRobot::from_spec(&s.robot).unwrap();
    let nominal = prepare(&s, &robot).unwrap();
    Setup { s, robot, nominal }
}

impl Setup {
    fn run(&self, method: SweepMethod, substeps: usize, source: StageSource) -> GainSchedule {
        let opts = SweepOptions {
            substeps,
            ..sweep_options(method)
        };
        let (model, s, nom) = (&self.robot.control, &self.s, &self.nominal);
        gain_schedule_from(model, s, nom, method, &opts, source).unwrap()
    }
}

#[test]
fn halving_the_sweep_step_changes_puma_gains_below_1e_9() {
    let su = setup();
    for method in [SweepMethod::Continuous, SweepMethod::Discrete] {
        let sub = sweep_substeps(method);
        // The default step, and half of it.
        let coarse = su.run(method, sub, StageSource::CubicKnots);
        let fine = su.run(method, 2 * sub, StageSource::CubicKnots);
        let (away, near) = k1_change(&coarse, &fine);
        eprintln!(
            "PUMA K1 {method:?}, {sub} -> {} substeps: away from tf {away:e}, last 50 ms {near:e}",
            2 * sub
        );
        assert!(
            away < 1e-9,
            "{method:?}: K1 changed by {away:e} away from tf"
        );
    }
}

#[test]
fn interpolated_stages_match_a_linearization_at_every_rk4_node() {
    let su = setup();
    for method in [SweepMethod::Continuous, SweepMethod::Discrete] {
        let sub = sweep_substeps(method);
        // Interpolation alone (same step), then the whole fast precompute against the
        // previous default (exact stages, 4 steps per interval) and a finer reference (8).
        let exact = su.run(method, sub, StageSource::Exact);
        let fast = su.run(method, sub, StageSource::CubicKnots);
        let (away, near) = k1_change(&fast, &exact);
        eprintln!(
            "PUMA K1 {method:?}, cubic knots vs exact at every node ({sub} substeps): away from tf {away:e}, last 50 ms {near:e}"
        );
        assert!(
            away < 1e-9,
            "{method:?}: interpolation changed K1 by {away:e}"
        );
        for reference in [4, 8] {
            let r = su.run(method, reference, StageSource::Exact);
            let (away, near) = k1_change(&fast, &r);
            eprintln!(
                "PUMA K1 {method:?}, fast precompute vs exact with {reference} substeps: away from tf {away:e}, last 50 ms {near:e}"
            );
            assert!(
                away < 1e-9,
                "{method:?}: K1 off by {away:e} vs {reference} substeps"
            );
        }
    }
}
