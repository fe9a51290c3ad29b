//! The paper's PUMA-560 problem (section 6) for the solver's tests and benches: `qn` to `qf`
//! by the rest-to-rest quintic in 2 s, the paper's `Q` and `R`, the torque limits.

use ocp::{Bounds, EulerArm, TrackingCost, arm_reference};

pub const QF: [f64; 6] = [
    std::f64::consts::FRAC_PI_3,
    std::f64::consts::FRAC_PI_3,
    -std::f64::consts::FRAC_PI_2,
    std::f64::consts::FRAC_PI_4,
    -std::f64::consts::FRAC_PI_4,
    std::f64::consts::FRAC_PI_2,
];
pub const Q_DIAG: [f64; 12] = [
    580.0, 100.0, 35.0, 250.0, 220.0, 40.0, 30.0, 3.5, 1.5, 1.0, 0.8, 1.0,
];
pub const R_DIAG: [f64; 6] = [0.1, 0.04, 0.1, 0.37, 0.2, 0.35];
pub const TF: f64 = 2.0;

/// `s(τ) = 10τ³ - 15τ⁴ + 6τ⁵` from `qn` to `qf` in `TF`.
pub fn quintic(t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
    let tau = (t / TF).clamp(0.0, 1.0);
    let s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
    let ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / TF;
    let dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (TF * TF);
    for i in 0..6 {
        let d = QF[i] - puma560::QN[i];
        q[i] = puma560::QN[i] + d * s;
        qd[i] = d * ds;
        qdd[i] = d * dds;
    }
}

/// The arm, the cost (terminal weight `qf` on every state) with the quintic's reference, the
/// torque box, and the reference torques (the initial guess).
pub fn problem(n: usize, qf: f64) -> (EulerArm, TrackingCost, Bounds, Vec<f64>) {
    // The paper's control model: rigid bodies and armature, no friction (the exact Coulomb
    // step is a discontinuity no Newton method can plan through).
    let model = puma560::model().without_friction();
    let dt = TF / n as f64;
    let (xr, ur) = arm_reference(&model, n, dt, quintic).unwrap();
    let mut cost = TrackingCost::diagonal(n, dt, &Q_DIAG, &R_DIAG, &[qf; 12]).unwrap();
    cost.set_reference(&xr, &ur).unwrap();
    let bounds = Bounds::symmetric(&puma560::TORQUE_LIMITS).unwrap();
    (EulerArm::new(model, dt).unwrap(), cost, bounds, ur)
}

/// The reference start disturbed by `d` rad along `[1, -1, 1, -1, 1, -1]` (the paper's study).
pub fn disturbed_start(cost: &TrackingCost, d: f64) -> Vec<f64> {
    let mut x0 = cost.x_ref(0).to_vec();
    for i in 0..6 {
        x0[i] += if i % 2 == 0 { d } else { -d };
    }
    x0
}
