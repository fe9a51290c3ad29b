//! The nominal trajectory tabulated at the controller ticks, with the nominal control
//! tau0(t) from the inverse dynamics of the *control model* (paper eq. 2):
//! `tau0 = H(q0) qdd0 + b(q0, qd0) + g(q0)`.

use crate::error::{Result, SimError};
use crate::robot::RobotDynamics;
use crate::trajectory::Path;

/// Nominal trajectory and control on a uniform grid `t_k = k h`, `k = 0..=N`.
#[derive(Debug, Clone)]
pub struct Nominal {
    /// The analytic desired path.
    pub path: Path,
    /// Grid spacing (the controller period), s.
    pub h: f64,
    /// Number of intervals N (knots are N + 1).
    pub intervals: usize,
    /// Number of joints.
    pub n: usize,
    /// Desired positions, row-major (N + 1) x n.
    pub q: Vec<f64>,
    /// Desired velocities, row-major (N + 1) x n.
    pub qd: Vec<f64>,
    /// Desired accelerations, row-major (N + 1) x n.
    pub qdd: Vec<f64>,
    /// Nominal torques of the control model, row-major (N + 1) x n.
    pub tau0: Vec<f64>,
}

impl Nominal {
    /// Tabulates `path` on `intervals + 1` knots over `[0, tf]` with the control model.
    pub fn tabulate(path: Path, intervals: usize, control: &mut dyn RobotDynamics) -> Result<Self> {
        let n = path.dof();
        if control.dof() != n {
            return Err(SimError::Dimension {
                what: "control model joints",
                expected: n,
                got: control.dof(),
            });
        }
        let h = path.final_time() / intervals as f64;
        // Scenario validation bounds the knots; a direct caller asking for more than memory
        // holds gets an error, not an overflow or an abort.
        let len = intervals
            .checked_add(1)
            .and_then(|k| k.checked_mul(n))
            .ok_or_else(|| {
                SimError::invalid("timing.rate_hz", format!("{intervals} intervals overflow"))
            })?;
        let table = || -> Result<Vec<f64>> {
            let mut v = Vec::new();
            v.try_reserve_exact(len).map_err(|e| {
                SimError::invalid(
                    "timing.rate_hz",
                    format!("a table of {intervals} + 1 knots x {n} joints: {e}"),
                )
            })?;
            v.resize(len, 0.0);
            Ok(v)
        };
        let (mut q, mut qd, mut qdd, mut tau0) = (table()?, table()?, table()?, table()?);
        for k in 0..=intervals {
            let r = k * n..(k + 1) * n;
            path.eval(
                k as f64 * h,
                &mut q[r.clone()],
                &mut qd[r.clone()],
                &mut qdd[r.clone()],
            );
            control.inverse_dynamics(
                &q[r.clone()],
                &qd[r.clone()],
                &qdd[r.clone()],
                &mut tau0[r],
            )?;
        }
        if let Some(i) = tau0.iter().position(|v| !v.is_finite()) {
            return Err(SimError::NonFiniteNominal {
                t: (i / n) as f64 * h,
                joint: i % n + 1,
            });
        }
        Ok(Self {
            path,
            h,
            intervals,
            n,
            q,
            qd,
            qdd,
            tau0,
        })
    }

    /// Final time.
    pub fn tf(&self) -> f64 {
        self.h * self.intervals as f64
    }

    /// Knot times.
    pub fn times(&self) -> Vec<f64> {
        (0..=self.intervals).map(|k| k as f64 * self.h).collect()
    }

    /// Row `k` of a tabulated quantity.
    pub fn row<'a>(&self, table: &'a [f64], k: usize) -> &'a [f64] {
        &table[k * self.n..(k + 1) * self.n]
    }

    /// tau0 at any t, by linear interpolation between knots (clamped to [0, tf]); no allocation.
    pub fn tau0_at(&self, t: f64, out: &mut [f64]) {
        let s = (t / self.h).clamp(0.0, self.intervals as f64);
        let k = (s.floor() as usize).min(self.intervals.saturating_sub(1));
        let w = s - k as f64;
        // One slice of both knots (rows k and k + 1), then zipped: no per-joint bounds checks.
        let ab = &self.tau0[k * self.n..(k + 2) * self.n];
        let (a, b) = ab.split_at(self.n);
        for (o, (&ai, &bi)) in out.iter_mut().zip(a.iter().zip(b)) {
            *o = ai + w * (bi - ai);
        }
    }

    /// Desired state x0(t) = (q0, qd0) and acceleration qdd0 at any t, from the analytic path.
    pub fn desired(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        self.path.eval(t, q, qd, qdd);
    }
}
