use std::sync::Arc;

use super::*;
use crate::closed_loop::{LoopOptions, simulate};
use crate::nominal::Nominal;
use crate::robot::{Pendulums, RobotDynamics};
use crate::trajectory::Path;

fn robot() -> Pendulums {
    Pendulums {
        m: vec![1.0, 0.5],
        b: vec![0.1, 0.0],
        k: vec![2.0, 1.0],
        limits: vec![50.0, 50.0],
    }
}

fn nominal_with(intervals: usize) -> Arc<Nominal> {
    let path = Path::quintic(vec![0.0, 0.5], vec![1.0, -0.5], 1.0).unwrap();
    Arc::new(Nominal::tabulate(path, intervals, &mut robot()).unwrap())
}

fn nominal() -> Arc<Nominal> {
    nominal_with(200)
}

/// Max joint position error at tick `k` (`None`: the final tick).
fn error_at(ctrl: &mut dyn Controller, nom: &Nominal, dq0: f64, k: Option<usize>) -> f64 {
    let x0 = [dq0, 0.5 - dq0, 0.0, 0.0];
    let tr = simulate(&mut robot(), ctrl, nom, &x0, &LoopOptions::default()).unwrap();
    let k = k.unwrap_or(nom.intervals);
    let (x, q0) = (tr.state(k), nom.row(&nom.q, k));
    (x[0] - q0[0]).abs().max((x[1] - q0[1]).abs())
}

fn final_error(ctrl: &mut dyn Controller, dq0: f64) -> f64 {
    error_at(ctrl, &nominal(), dq0, None)
}

#[test]
fn feedforward_tracks_exact_model_and_not_a_disturbance() {
    // On the exact model the only error is the zero-order hold of tau0, first order in h.
    let coarse = final_error(&mut Feedforward::new("ff", nominal()), 0.0);
    let fine_nom = nominal_with(800);
    let fine = error_at(
        &mut Feedforward::new("ff", fine_nom.clone()),
        &fine_nom,
        0.0,
        None,
    );
    assert!(coarse < 1e-3, "{coarse}");
    assert!(fine < 0.35 * coarse, "{fine} vs {coarse}");
    assert!(final_error(&mut Feedforward::new("ff", nominal()), 0.2) > 1e-2);
}

#[test]
fn pd_reduces_error_compared_with_feedforward() {
    let nom = nominal();
    let mut ff = Feedforward::new("ff", nom.clone());
    let mut pd = Pd::new("pd", nom, vec![100.0; 2], vec![20.0; 2]).unwrap();
    assert!(final_error(&mut pd, 0.2) < 0.2 * final_error(&mut ff, 0.2));
}

#[test]
fn computed_torque_error_follows_second_order_decay() {
    let nom = nominal();
    let mut ct = ComputedTorque::new("ct", nom, Box::new(robot()), &[10.0; 2], &[1.0; 2]).unwrap();
    // Critically damped with wn = 10: e(t) = e0 (1 + wn t) exp(-wn t), at t = 0.3: 4 e^-3 e0.
    let e = error_at(&mut ct, &nominal(), 0.2, Some(60));
    let expected = 0.2 * 4.0 * (-3.0f64).exp();
    assert!((e - expected).abs() < 0.05 * expected, "{e} vs {expected}");
}

#[test]
fn optimal_with_constant_gains_is_state_feedback() {
    let nom = nominal();
    // K1 = [Kp 0 Kd 0; 0 Kp 0 Kd] is the PD law: the two must agree to rounding.
    let (kp, kd) = (100.0, 20.0);
    let k = vec![kp, 0.0, kd, 0.0, 0.0, kp, 0.0, kd];
    let gains = Arc::new(ConstantGains { k, m: 2 });
    let mut opt = Optimal::new("opt", nom.clone(), gains).unwrap();
    let mut pd = Pd::new("pd", nom, vec![kp; 2], vec![kd; 2]).unwrap();
    let x = [0.3, 0.1, -0.2, 0.4];
    let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
    opt.torque(0.37, &x, &mut a).unwrap();
    pd.torque(0.37, &x, &mut b).unwrap();
    assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
    let bad = Arc::new(ConstantGains {
        k: vec![0.0; 4],
        m: 2,
    });
    assert!(Optimal::new("bad", nominal(), bad).is_err());
}

#[test]
fn saturation_is_counted_and_divergence_reported() {
    let nom = nominal();
    let mut pd = Pd::new("pd", nom.clone(), vec![100.0; 2], vec![20.0; 2]).unwrap();
    let mut plant = robot();
    plant.limits = vec![1.0, 1.0];
    let opts = LoopOptions {
        saturation: true,
        ..LoopOptions::default()
    };
    let tr = simulate(&mut plant, &mut pd, &nom, &[0.2, 0.3, 0.0, 0.0], &opts).unwrap();
    assert!(tr.saturated_samples > 0);
    assert!(tr.tau.iter().all(|t| t.abs() <= 1.0));
    // Huge negative gains blow the loop up: the error names a time and a joint.
    let mut bad = Pd::new("bad", nom.clone(), vec![-1e6; 2], vec![0.0; 2]).unwrap();
    let e = simulate(
        &mut robot(),
        &mut bad,
        &nom,
        &[0.2, 0.5, 0.0, 0.0],
        &LoopOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, crate::SimError::Diverged { .. }), "{e}");
    assert!(e.to_string().contains("joint"));
}

#[test]
fn pendulum_model_is_consistent() {
    let mut r = robot();
    let (q, qd, qdd) = ([0.3, -0.2], [1.0, 2.0], [0.5, -0.5]);
    let mut tau = [0.0; 2];
    r.inverse_dynamics(&q, &qd, &qdd, &mut tau).unwrap();
    let mut back = [0.0; 2];
    r.forward_dynamics(&q, &qd, &tau, &mut back).unwrap();
    assert!((back[0] - qdd[0]).abs() < 1e-14 && (back[1] - qdd[1]).abs() < 1e-14);
}

#[test]
fn measurement_noise_is_seeded() {
    let nom = nominal();
    let run = |seed: u64| {
        let mut pd = Pd::new("pd", nom.clone(), vec![100.0; 2], vec![20.0; 2]).unwrap();
        let opts = LoopOptions {
            noise_q: 1e-3,
            noise_qd: 1e-2,
            seed,
            ..LoopOptions::default()
        };
        simulate(&mut robot(), &mut pd, &nom, &[0.1, 0.4, 0.0, 0.0], &opts).unwrap()
    };
    let (a, b, c) = (run(3), run(3), run(4));
    assert_eq!(a.x, b.x);
    assert_ne!(a.x, c.x);
    let mut clean = Pd::new("pd", nom.clone(), vec![100.0; 2], vec![20.0; 2]).unwrap();
    let d = simulate(
        &mut robot(),
        &mut clean,
        &nom,
        &[0.1, 0.4, 0.0, 0.0],
        &LoopOptions::default(),
    )
    .unwrap();
    let diff =
        a.x.iter()
            .zip(&d.x)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
    assert!(diff > 1e-6 && diff < 0.05, "{diff}");
}
