//! Stability of a linear feedback `dtau = -K dx` applied by the sampled controller: the torque
//! computed at tick `t_k` is held over the period `h` (zero-order hold), so on the control
//! model linearized at knot `k` the error obeys `dx_{k+1} = (Phi_k - Gamma_k K_k) dx_k`, with
//! `Phi_k = exp(F h)`, `Gamma_k = int_0^h exp(F s) ds G` (the exact discretization of the frozen
//! `F(t_k)`, `G(t_k)`). The spectral radius of that matrix above 1 means that the feedback
//! diverges at this rate, whatever it does in continuous time: gains designed for a continuous
//! loop whose poles are far above the rate (a light wrist with no armature: the continuous
//! optimal loop of the rigid PUMA-560 has poles near 4e4 /s against a 1 kHz controller), or a
//! PD gain `kd` with `kd h / m > 2` on a light joint.
//!
//! The test freezes the linearization at a few knots spread over `[0, 0.9 tf]` ([`probe_knots`]);
//! it is a cheap necessary condition, the knots' radii rather than the transition matrix's
//! growth over the horizon. The last tenth is left out: there the optimal gains grow like
//! `1/(tf - t)` on purpose (the terminal constraint), and a frozen radius says nothing about
//! the few periods that remain.

use dynamics::{Model, Workspace};
use nalgebra::DMatrix;

use crate::error::{Evaluation, Result, SimError};
use crate::nominal::Nominal;

/// The radius above which a sampled feedback is called unstable (a margin for round-off in
/// the eigenvalues of a loop that is marginal by construction, e.g. a zero gain on a free
/// joint: radius exactly 1).
pub const UNSTABLE_RADIUS: f64 = 1.0 + 1e-6;

/// How many knots [`probe_knots`] picks.
pub const PROBES: usize = 19;

/// The control model linearized at one knot of the nominal, and its zero-order-hold
/// discretization over the controller period.
#[derive(Debug, Clone)]
pub struct KnotLinear {
    /// The knot's time.
    pub t: f64,
    /// `A = dtau/dqdd` (the mass matrix), `B = dtau/dqd`, `C = dtau/dq`, n x n.
    pub a: DMatrix<f64>,
    /// See `a`.
    pub b: DMatrix<f64>,
    /// See `a`.
    pub c: DMatrix<f64>,
    /// `Phi = exp(F h)`, 2n x 2n.
    pub phi: DMatrix<f64>,
    /// `Gamma = int_0^h exp(F s) ds G`, 2n x n.
    pub gamma: DMatrix<f64>,
}

/// [`KnotLinear`] at knot `k` of `nominal`.
pub fn knot_linear(
    model: &Model,
    nominal: &Nominal,
    ws: &mut Workspace,
    k: usize,
) -> Result<KnotLinear> {
    let n = nominal.n;
    let (q, qd, qdd) = (
        nominal.row(&nominal.q, k),
        nominal.row(&nominal.qd, k),
        nominal.row(&nominal.qdd, k),
    );
    let t = k as f64 * nominal.h;
    let at = |source| SimError::DynamicsAt {
        evaluation: Evaluation::Linearization,
        t,
        source,
    };
    let lin = ws.linearize(model, q, qd, qdd).map_err(at)?;
    let (a, b, c) = (lin.a.clone(), lin.b.clone(), lin.c.clone());
    let ss = ws
        .state_space_at_acceleration(model, q, qd, qdd)
        .map_err(at)?;
    // exp([[F, G], [0, 0]] h) = [[Phi, Gamma], [0, I]].
    let h = nominal.h;
    let mut aug = DMatrix::zeros(3 * n, 3 * n);
    aug.view_mut((0, 0), (2 * n, 2 * n)).copy_from(&(&ss.f * h));
    aug.view_mut((0, 2 * n), (2 * n, n)).copy_from(&(&ss.g * h));
    let e = aug.exp();
    if e.iter().any(|v| !v.is_finite()) {
        return Err(SimError::NonFiniteDiscretization { t });
    }
    Ok(KnotLinear {
        t,
        a,
        b,
        c,
        phi: e.view((0, 0), (2 * n, 2 * n)).into_owned(),
        gamma: e.view((0, 2 * n), (2 * n, n)).into_owned(),
    })
}

/// The spectral radius of `Phi - Gamma K` (`K` n x 2n).
pub fn radius(lin: &KnotLinear, k: &DMatrix<f64>) -> f64 {
    let cl = &lin.phi - &lin.gamma * k;
    if cl.iter().any(|v| !v.is_finite()) {
        return f64::INFINITY;
    }
    cl.complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max)
}

/// [`PROBES`] knots spread evenly over `[0, 0.9 tf]` (see the module docs for why not the last
/// tenth), without repeats.
pub fn probe_knots(intervals: usize) -> Vec<usize> {
    let last = (0.9 * intervals as f64).floor() as usize;
    let mut ks: Vec<usize> = (0..PROBES)
        .map(|j| (j as f64 * last as f64 / (PROBES - 1) as f64).round() as usize)
        .collect();
    ks.dedup();
    ks
}

/// The worst sampled radius of a feedback over the probe knots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Worst {
    /// The largest spectral radius of `Phi - Gamma K` found.
    pub radius: f64,
    /// The knot time where it was found.
    pub t: f64,
}

impl Worst {
    /// Whether the feedback diverges at this rate ([`UNSTABLE_RADIUS`]).
    pub fn unstable(&self) -> bool {
        // A NaN radius (a non-finite loop) is unstable too.
        self.radius.is_nan() || self.radius > UNSTABLE_RADIUS
    }
}

/// The worst radius over [`probe_knots`] of the feedback `gain(lin)` (n x 2n) built from each
/// knot's linearization.
pub fn worst_radius(
    model: &Model,
    nominal: &Nominal,
    mut gain: impl FnMut(usize, &KnotLinear) -> Result<DMatrix<f64>>,
) -> Result<Worst> {
    let mut ws = Workspace::new(model);
    let mut worst = Worst {
        radius: 0.0,
        t: 0.0,
    };
    for k in probe_knots(nominal.intervals) {
        let lin = knot_linear(model, nominal, &mut ws, k)?;
        let r = radius(&lin, &gain(k, &lin)?);
        if r.is_nan() || r > worst.radius {
            worst = Worst {
                radius: r,
                t: lin.t,
            };
        }
    }
    Ok(worst)
}

/// The linear feedback of a PD law `dtau = -Kp dq - Kd dqd`: `[diag(kp), diag(kd)]`.
pub fn pd_gain(kp: &[f64], kd: &[f64]) -> DMatrix<f64> {
    let n = kp.len();
    DMatrix::from_fn(n, 2 * n, |i, j| {
        if j == i {
            kp[i]
        } else if j == n + i {
            kd[i]
        } else {
            0.0
        }
    })
}

/// The linear feedback of computed torque `tau = ID(q, qd, qdd0 - Kd dqd - Kp dq)` at a knot:
/// `dtau = A (-Kp dq - Kd dqd) + C dq + B dqd`, so `K = [A Kp - C, A Kd - B]`, `Kp = omega^2`,
/// `Kd = 2 zeta omega`.
pub fn computed_torque_gain(lin: &KnotLinear, omega: &[f64], zeta: &[f64]) -> DMatrix<f64> {
    let n = omega.len();
    let mut k = DMatrix::zeros(n, 2 * n);
    for i in 0..n {
        for j in 0..n {
            k[(i, j)] = lin.a[(i, j)] * omega[j] * omega[j] - lin.c[(i, j)];
            k[(i, n + j)] = lin.a[(i, j)] * 2.0 * zeta[j] * omega[j] - lin.b[(i, j)];
        }
    }
    k
}
