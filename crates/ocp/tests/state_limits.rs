//! Joint position and velocity limits in the plan (`TrackingCost::set_state_limits`): on the
//! paper's PUMA-560 problem, a reference that leaves the limits is planned inside them, the
//! KKT conditions of the penalized objective hold, and the penalty's gradient is the rollout
//! cost's.

mod common;

use common::puma;
use ocp::{BoxDdp, Options, Status, TrackingCost};

/// The largest `x_i` (or `|x_i|` with `abs`) over the knots of a trajectory of `nx` states.
fn peak(xs: &[f64], nx: usize, i: usize, abs: bool) -> f64 {
    xs.chunks(nx)
        .map(|x| if abs { x[i].abs() } else { x[i] })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Joint 1 is to end at π/3 = 1.047 rad, joint 3 to move π/2 in 2 s (peak speed 1.47 rad/s);
/// the limits are q1 <= 0.8 rad and |qd3| <= 1 rad/s, shrunk by a margin of 0.01 for the plan.
#[test]
fn a_plan_that_would_leave_the_limits_stays_inside_them() {
    let n = 200;
    let (mut arm, mut cost, bounds, ur) = puma::problem(n, 100.0);
    let x0 = puma::disturbed_start(&cost, 0.0);
    let solve = |arm: &mut ocp::EulerArm, cost: &TrackingCost| {
        let mut ddp = BoxDdp::new(12, 6, n, Options::default()).unwrap();
        ddp.set_controls(&ur).unwrap();
        let rep = ddp.solve(arm, cost, &bounds, &x0).unwrap();
        assert_eq!(rep.status, Status::Converged, "{rep:?}");
        ddp
    };
    let free = solve(&mut arm, &cost);
    assert!(peak(free.states(), 12, 0, false) > 1.0);
    assert!(peak(free.states(), 12, 8, true) > 1.4);

    let (q1_max, qd3_max, margin) = (0.8, 1.0, 0.01);
    let mut lower = [f64::NEG_INFINITY; 12];
    let mut upper = [f64::INFINITY; 12];
    upper[0] = q1_max - margin;
    upper[8] = qd3_max - margin;
    lower[8] = -(qd3_max - margin);
    cost.set_state_limits(&lower, &upper, 1e6).unwrap();
    let mut limited = solve(&mut arm, &cost);
    let (q1, qd3) = (
        peak(limited.states(), 12, 0, false),
        peak(limited.states(), 12, 8, true),
    );
    eprintln!(
        "q1 <= {q1}, |qd3| <= {qd3}, free: {} {}",
        peak(free.states(), 12, 0, false),
        peak(free.states(), 12, 8, true)
    );
    assert!(q1 <= q1_max && q1 > q1_max - 2.0 * margin, "{q1}");
    assert!(qd3 <= qd3_max && qd3 > qd3_max - 2.0 * margin, "{qd3}");
    for (j, u) in limited.controls().iter().enumerate() {
        assert!(u.abs() <= puma560::TORQUE_LIMITS[j % 6]);
    }
    let k = limited.kkt(&mut arm, &cost, &bounds).unwrap();
    eprintln!("{k:?}");
    assert!(k.stationarity <= 1e-6 * cost.horizon() as f64, "{k:?}");
    assert!(cost.limit_violation(limited.state(n)) <= margin);
}

/// The penalty enters the cost and its gradient consistently: central differences of the
/// stage cost at a state outside the box.
#[test]
fn the_limit_penalty_gradient_matches_differences() {
    let (_, mut cost, _, _) = puma::problem(10, 1.0);
    let mut lower = [-0.5; 12];
    let mut upper = [0.5; 12];
    lower[3] = f64::NEG_INFINITY;
    upper[3] = f64::INFINITY;
    cost.set_state_limits(&lower, &upper, 1e4).unwrap();
    let x: Vec<f64> = (0..12).map(|i| -1.0 + 0.19 * i as f64).collect();
    let u = [1.0; 6];
    let (mut lx, mut lu) = ([0.0; 12], [0.0; 6]);
    cost.stage_gradient(3, &x, &u, &mut lx, &mut lu);
    let h = 1e-6;
    for i in 0..12 {
        let (mut a, mut b) = (x.clone(), x.clone());
        a[i] += h;
        b[i] -= h;
        let fd = (cost.stage(3, &a, &u) - cost.stage(3, &b, &u)) / (2.0 * h);
        assert!(
            (fd - lx[i]).abs() < 1e-5 * (1.0 + lx[i].abs()),
            "{i}: {fd} vs {}",
            lx[i]
        );
    }
    assert!((cost.limit_violation(&x) - 0.59).abs() < 1e-12);
    assert!(cost.set_state_limits(&upper, &lower, 1.0).is_err());
}
