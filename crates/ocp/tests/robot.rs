//! Box-DDP on robot arms: the Euler step's exact Jacobians against differences, torque limits
//! never exceeded, KKT at the solution and the terminal constraint met on a pendulum whose
//! torque limit is below its gravity torque, and the PUMA-560 tracking problem.

mod common;

use common::puma;
use dynamics::{DhLink, DhModelBuilder};
use nalgebra::DMatrix;
use ocp::{Bounds, BoxDdp, Dynamics, EulerArm, Options, Status, TerminalMode, TrackingCost};

#[test]
fn euler_jacobians_match_central_differences() {
    let mut arm = EulerArm::new(puma560::model(), 1e-3).unwrap();
    let x = [
        0.3, -0.5, 0.8, 0.1, -0.2, 0.4, 0.5, -0.3, 0.2, 0.7, -0.6, 0.1,
    ];
    let u = [10.0, -20.0, 5.0, 1.0, -2.0, 0.5];
    let (mut fx, mut fu) = (DMatrix::zeros(12, 12), DMatrix::zeros(12, 6));
    let mut next = [0.0; 12];
    arm.linearize(0, &x, &u, &mut next, &mut fx, &mut fu)
        .unwrap();
    let mut stepped = [0.0; 12];
    arm.step(0, &x, &u, &mut stepped).unwrap();
    assert!(
        next.iter()
            .zip(&stepped)
            .all(|(a, b)| (a - b).abs() < 1e-15)
    );
    let (mut xp, mut xm) = ([0.0; 12], [0.0; 12]);
    let h = 1e-6;
    for j in 0..18 {
        let (mut xa, mut xb, mut ua, mut ub) = (x, x, u, u);
        if j < 12 {
            xa[j] += h;
            xb[j] -= h;
        } else {
            ua[j - 12] += h;
            ub[j - 12] -= h;
        }
        arm.step(0, &xa, &ua, &mut xp).unwrap();
        arm.step(0, &xb, &ub, &mut xm).unwrap();
        for i in 0..12 {
            let fd = (xp[i] - xm[i]) / (2.0 * h);
            let exact = if j < 12 { fx[(i, j)] } else { fu[(i, j - 12)] };
            assert!(
                (fd - exact).abs() < 1e-7 * (1.0 + exact.abs()),
                "({i}, {j}): {fd} vs {exact}"
            );
        }
    }
}

/// A point mass 1 kg on a 1 m link about a horizontal axis: gravity torque up to 9.81 N m.
fn pendulum() -> EulerArm {
    let m = DhModelBuilder::standard()
        .gravity([0.0, -9.81, 0.0])
        .link(DhLink::revolute(1.0, 0.0, 0.0).inertial(1.0, [0.0; 3], [[0.0; 3]; 3]))
        .build()
        .unwrap();
    EulerArm::new(m, 0.01).unwrap()
}

#[test]
fn pendulum_swing_up_within_a_limit_below_gravity() {
    // From hanging (q = -π/2) to upright (q = +π/2) at rest in 4 s with |τ| <= 3 N m: the arm
    // must pump energy, the limit binds, and the terminal equality holds.
    let n = 400;
    let mut arm = pendulum();
    let mut cost = TrackingCost::diagonal(n, 0.01, &[0.0, 0.0], &[1.0], &[0.0, 0.0]).unwrap();
    let mut xr = vec![0.0; (n + 1) * 2];
    xr[2 * n] = std::f64::consts::FRAC_PI_2;
    cost.set_reference(&xr, &vec![0.0; n]).unwrap();
    let bounds = Bounds::symmetric(&[3.0]).unwrap();
    let opts = Options {
        max_iter: 300,
        tol: 1e-12,
        terminal: TerminalMode::constraint(1e-7),
        ..Options::default()
    };
    let mut ddp = BoxDdp::new(2, 1, n, opts).unwrap();
    let x0 = [-std::f64::consts::FRAC_PI_2, 0.0];
    let rep = ddp.solve(&mut arm, &cost, &bounds, &x0).unwrap();
    assert_eq!(rep.status, Status::Converged, "{rep:?}");
    assert!(rep.terminal_error <= 1e-7, "{rep:?}");
    let k = ddp.kkt(&mut arm, &cost, &bounds).unwrap();
    assert_eq!(k.bound_excess, 0.0);
    assert!(k.active > 100, "{k:?}");
    assert!(k.stationarity <= 1e-5 * k.gradient_scale, "{k:?}");
    assert!(k.min_multiplier >= -1e-5 * k.gradient_scale, "{k:?}");
}

#[test]
fn puma_tracking_from_a_disturbed_state_respects_the_limits() {
    // The paper's problem on a coarse grid (200 knots of 10 ms), the start disturbed by 1 rad:
    // the unconstrained optimum needs more than the limits at the start.
    let (mut arm, cost, bounds, ur) = puma::problem(200, 0.0);
    let x0 = puma::disturbed_start(&cost, 1.0);
    let opts = Options {
        terminal: TerminalMode::constraint(1e-6),
        ..Options::default()
    };
    let mut ddp = BoxDdp::new(12, 6, 200, opts).unwrap();
    ddp.set_controls(&ur).unwrap();
    let rep = ddp.solve(&mut arm, &cost, &bounds, &x0).unwrap();
    assert_eq!(rep.status, Status::Converged, "{rep:?}");
    assert!(rep.terminal_error <= 1e-6, "{rep:?}");
    let k = ddp.kkt(&mut arm, &cost, &bounds).unwrap();
    assert_eq!(k.bound_excess, 0.0);
    assert!(k.active > 0, "{k:?}");
    assert!(k.stationarity <= 1e-4 * k.gradient_scale, "{k:?}");
    for (j, u) in ddp.controls().iter().enumerate() {
        assert!(
            u.abs() <= puma560::TORQUE_LIMITS[j % 6],
            "knot {} joint {}",
            j / 6,
            j % 6
        );
    }
}

/// The rollout cost `J(u)` of the current controls by a fresh rollout (a check independent of
/// the solver's own bookkeeping).
fn rollout_cost(arm: &mut EulerArm, cost: &TrackingCost, x0: &[f64], us: &[f64]) -> f64 {
    let n = cost.horizon();
    let mut x = x0.to_vec();
    let mut next = vec![0.0; x.len()];
    let mut j = 0.0;
    for k in 0..n {
        let u = &us[k * 6..(k + 1) * 6];
        j += cost.stage(k, &x, u);
        arm.step(k, &x, u, &mut next).unwrap();
        std::mem::swap(&mut x, &mut next);
    }
    j + cost.terminal(&x)
}

#[test]
fn adjoint_gradient_matches_differences_of_the_rollout_cost() {
    // After one iteration (max_iter = 1) the solution is not optimal: its KKT gradient must be
    // the derivative of the rolled-out cost, which central differences check control by control.
    let n = 20;
    let (mut arm, cost, bounds, ur) = puma::problem(n, 1e3);
    let x0 = puma::disturbed_start(&cost, 0.3);
    let opts = Options {
        max_iter: 1,
        ..Options::default()
    };
    let mut ddp = BoxDdp::new(12, 6, n, opts).unwrap();
    ddp.set_controls(&ur).unwrap();
    ddp.solve(&mut arm, &cost, &bounds, &x0).unwrap();
    let us = ddp.controls().to_vec();
    let k = ddp.kkt(&mut arm, &cost, &bounds).unwrap();
    assert!(k.active == 0 && k.gradient_scale > 1e-3, "{k:?}");
    let mut worst: f64 = 0.0;
    let h = 1e-5;
    for idx in 0..n * 6 {
        let (mut up, mut dn) = (us.clone(), us.clone());
        up[idx] += h;
        dn[idx] -= h;
        let fd = (rollout_cost(&mut arm, &cost, &x0, &up)
            - rollout_cost(&mut arm, &cost, &x0, &dn))
            / (2.0 * h);
        worst = worst.max(fd.abs());
    }
    // With no bound active the stationarity is the largest |∂J/∂u|.
    assert!(
        (worst - k.stationarity).abs() < 1e-5 * worst.max(1.0),
        "{worst} vs {k:?}"
    );
}
