//! The perturbational optimal controller (paper eq. 38, 41):
//! `tau(t) = tau0(t) + dtau(t)`, `dtau = -K1(t) dx - K2(t) dpsi`, `dx = x - x0(t)`.
//!
//! With the full-state terminal constraint `psi = x(tf) - xf` and the desired terminal state
//! fixed, the commanded change of the constraint is `dpsi = 0` ("the terminal conditions are
//! fixed so that dpsi(tf) = 0", section 6), so only K1 acts; K2 is computed and stored in the
//! gain schedule but multiplies zero here.

use std::sync::Arc;

use super::{Controller, Desired};
use crate::error::{Result, SimError};
use crate::nominal::Nominal;

/// Time-varying state-feedback gains K1(t) (m x n, row-major), evaluated without allocating.
pub trait FeedbackGains: Send + Sync {
    /// Number of inputs m.
    fn inputs(&self) -> usize;
    /// Number of states n.
    fn states(&self) -> usize;
    /// K1(t), row-major, length m * n, borrowed from the schedule: the control tick reads the
    /// gains in place instead of copying m * n entries per tick.
    fn k1_rows(&self, t: f64) -> &[f64];
    /// Writes K1(t) row-major into `out` (length m * n).
    fn k1(&self, t: f64, out: &mut [f64]) -> Result<()> {
        let k = self.k1_rows(t);
        if out.len() != k.len() {
            return Err(SimError::Dimension {
                what: "K1 buffer",
                expected: k.len(),
                got: out.len(),
            });
        }
        out.copy_from_slice(k);
        Ok(())
    }
}

/// Constant gains (tests, and a steady-state LQR).
#[derive(Debug, Clone)]
pub struct ConstantGains {
    /// Row-major m x n.
    pub k: Vec<f64>,
    /// m.
    pub m: usize,
}

impl FeedbackGains for ConstantGains {
    fn inputs(&self) -> usize {
        self.m
    }
    fn states(&self) -> usize {
        self.k.len() / self.m
    }
    fn k1_rows(&self, _t: f64) -> &[f64] {
        &self.k
    }
}

/// `tau = tau0(t) - K1(t) (x - x0(t))`.
pub struct Optimal {
    name: String,
    nominal: Arc<Nominal>,
    gains: Arc<dyn FeedbackGains>,
    des: Desired,
    dx: Vec<f64>,
}

impl std::fmt::Debug for Optimal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Optimal")
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

impl Optimal {
    /// Optimal controller with the gain schedule `gains` (m = n joints, 2n states).
    pub fn new(
        name: impl Into<String>,
        nominal: Arc<Nominal>,
        gains: Arc<dyn FeedbackGains>,
    ) -> Result<Self> {
        let n = nominal.n;
        if gains.inputs() != n || gains.states() != 2 * n {
            return Err(SimError::Dimension {
                what: "gain schedule K1 (m x 2m)",
                expected: n * 2 * n,
                got: gains.inputs() * gains.states(),
            });
        }
        Ok(Self {
            name: name.into(),
            nominal,
            gains,
            des: Desired::new(n),
            dx: vec![0.0; 2 * n],
        })
    }
}

impl Controller for Optimal {
    fn name(&self) -> &str {
        &self.name
    }
    fn torque(&mut self, t: f64, x: &[f64], tau: &mut [f64]) -> Result<()> {
        let n = self.des.q.len();
        if x.len() != 2 * n || tau.len() != n {
            return Err(SimError::Dimension {
                what: "optimal controller state and torque",
                expected: 3 * n,
                got: x.len() + tau.len(),
            });
        }
        self.des.update(&self.nominal, t);
        // Borrowed in place (its length n * 2n was checked once, in `new`).
        let k1 = self.gains.k1_rows(t);
        let des = &self.des;
        // Compile-time sizes for arms of up to six joints (fully unrolled, no bounds checks);
        // any other size takes the slice loop.
        let done = match n {
            6 => feedback_fixed::<6, 12>(k1, x, des, tau),
            5 => feedback_fixed::<5, 10>(k1, x, des, tau),
            4 => feedback_fixed::<4, 8>(k1, x, des, tau),
            3 => feedback_fixed::<3, 6>(k1, x, des, tau),
            2 => feedback_fixed::<2, 4>(k1, x, des, tau),
            1 => feedback_fixed::<1, 2>(k1, x, des, tau),
            _ => false,
        };
        if !done {
            feedback_slices(k1, x, des, &mut self.dx, tau);
        }
        Ok(())
    }
}

/// Eq. (38) with `dpsi = 0`, eq. (41): `tau = tau0 - K1 (x - x0)` for `N` joints and `NX = 2N`
/// states, on fixed-size arrays. Returns `false` (writing nothing) when a slice does not have
/// the size of this instance.
fn feedback_fixed<const N: usize, const NX: usize>(
    k1: &[f64],
    x: &[f64],
    des: &Desired,
    tau: &mut [f64],
) -> bool {
    let (rows, rest) = k1.as_chunks::<NX>();
    let (Ok(x), Ok(q), Ok(qd), Ok(tau0), Ok(tau)) = (
        <&[f64; NX]>::try_from(x),
        <&[f64; N]>::try_from(des.q.as_slice()),
        <&[f64; N]>::try_from(des.qd.as_slice()),
        <&[f64; N]>::try_from(des.tau0.as_slice()),
        <&mut [f64; N]>::try_from(tau),
    ) else {
        return false;
    };
    if rows.len() != N || !rest.is_empty() || 2 * N != NX {
        return false;
    }
    let mut dx = [0.0; NX];
    for i in 0..N {
        dx[i] = x[i] - q[i];
        dx[N + i] = x[N + i] - qd[i];
    }
    for ((ti, t0), row) in tau.iter_mut().zip(tau0).zip(rows) {
        // Left to right from zero, as in the slice path.
        let mut fb = 0.0;
        for (k, d) in row.iter().zip(&dx) {
            fb += k * d;
        }
        *ti = t0 - fb;
    }
    true
}

/// [`feedback_fixed`] for any size, on slices (`dx`: scratch of length 2n).
fn feedback_slices(k1: &[f64], x: &[f64], des: &Desired, dx: &mut [f64], tau: &mut [f64]) {
    let n = des.q.len();
    let (xq, xqd) = x.split_at(n);
    let (dq, dqd) = dx.split_at_mut(n);
    for (d, (xi, qi)) in dq.iter_mut().zip(xq.iter().zip(&des.q)) {
        *d = xi - qi;
    }
    for (d, (xi, qi)) in dqd.iter_mut().zip(xqd.iter().zip(&des.qd)) {
        *d = xi - qi;
    }
    for ((ti, t0), row) in tau.iter_mut().zip(&des.tau0).zip(k1.chunks_exact(2 * n)) {
        let mut fb = 0.0;
        for (k, d) in row.iter().zip(dx.iter()) {
            fb += k * d;
        }
        *ti = t0 - fb;
    }
}
