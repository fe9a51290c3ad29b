//! Nominal joint-space trajectories (the desired output `{q0, qd0, qdd0}` of paper eq. 2).
//!
//! A [`Quintic`] moves every joint from `qa` to `qb` in time `T` along
//! `q(t) = qa + (qb - qa) s(tau)`, `tau = t / T`, `s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`,
//! the unique quintic with zero velocity and acceleration at both ends.
//!
//! A [`Path`] chains quintic segments through via points. Each segment starts and ends at rest
//! (zero velocity and acceleration at every via): the arm stops briefly at each via. This keeps
//! every segment an exact quintic with a closed form, and the whole path is C2 (velocity and
//! acceleration continuous, both zero at the vias).

use crate::error::{Result, TrajectoryError};

/// Desired joint position, velocity and acceleration at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSample {
    /// Position (rad).
    pub q: Vec<f64>,
    /// Velocity (rad/s).
    pub qd: Vec<f64>,
    /// Acceleration (rad/s^2).
    pub qdd: Vec<f64>,
}

/// Rest-to-rest quintic polynomial between two configurations.
#[derive(Debug, Clone, PartialEq)]
pub struct Quintic {
    qa: Vec<f64>,
    qb: Vec<f64>,
    duration: f64,
}

impl Quintic {
    /// Quintic from `qa` to `qb` in `duration` seconds.
    ///
    /// ```
    /// use dualtrack_sim::trajectory::Quintic;
    /// let p = Quintic::new(vec![0.0], vec![1.0], 2.0).unwrap();
    /// let (mut q, mut qd, mut qdd) = ([0.0], [0.0], [0.0]);
    /// p.eval(1.0, &mut q, &mut qd, &mut qdd);
    /// assert!((q[0] - 0.5).abs() < 1e-15 && qdd[0].abs() < 1e-12);
    /// ```
    pub fn new(qa: Vec<f64>, qb: Vec<f64>, duration: f64) -> Result<Self> {
        if qa.len() != qb.len() || qa.is_empty() {
            return Err(TrajectoryError::EndLengths {
                start: qa.len(),
                end: qb.len(),
            }
            .into());
        }
        if !(duration.is_finite() && duration > 0.0) {
            return Err(TrajectoryError::Duration { duration }.into());
        }
        for (end, point) in [("start", &qa), ("end", &qb)] {
            if let Some(j) = point.iter().position(|v| !v.is_finite()) {
                return Err(TrajectoryError::NonFinitePoint {
                    end,
                    joint: j + 1,
                    value: point[j],
                }
                .into());
            }
        }
        Ok(Self { qa, qb, duration })
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.qa.len()
    }

    /// Duration in seconds.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Evaluates at local time `t` (clamped to `[0, T]`, so the arm rests outside) into the
    /// buffers, without allocating.
    pub fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let big_t = self.duration;
        let tau = (t / big_t).clamp(0.0, 1.0);
        let (t2, t3) = (tau * tau, tau * tau * tau);
        let s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
        let ds = 30.0 * t2 * (1.0 - 2.0 * tau + t2) / big_t;
        let dds = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2) / (big_t * big_t);
        // Zipped iterators: one length check instead of five bounds checks per joint (this
        // runs in every control tick).
        let ends = self.qa.iter().zip(&self.qb);
        let outs = q.iter_mut().zip(qd.iter_mut()).zip(qdd.iter_mut());
        for ((&qa, &qb), ((qi, qdi), qddi)) in ends.zip(outs) {
            let dq = qb - qa;
            *qi = qa + dq * s;
            *qdi = dq * ds;
            *qddi = dq * dds;
        }
    }
}

/// Multi-segment path through via points: one rest-to-rest [`Quintic`] per segment.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    /// Start time of each segment (the first is 0).
    starts: Vec<f64>,
    segments: Vec<Quintic>,
}

impl Path {
    /// Path through `points[0] -> points[1] -> ...` reaching `points[k]` at `times[k]`.
    /// `times[0]` must be 0 and the times strictly increasing.
    pub fn through(points: &[Vec<f64>], times: &[f64]) -> Result<Self> {
        if points.len() < 2 || points.len() != times.len() {
            return Err(TrajectoryError::TooFewPoints {
                points: points.len(),
                times: times.len(),
            }
            .into());
        }
        if times[0] != 0.0 {
            return Err(TrajectoryError::FirstTime { t: times[0] }.into());
        }
        let mut segments = Vec::with_capacity(points.len() - 1);
        for k in 0..points.len() - 1 {
            let dt = times[k + 1] - times[k];
            if dt.is_nan() || dt <= 0.0 {
                return Err(TrajectoryError::NotIncreasing {
                    point: k + 1,
                    t: times[k + 1],
                    previous: times[k],
                }
                .into());
            }
            segments.push(Quintic::new(points[k].clone(), points[k + 1].clone(), dt)?);
        }
        Ok(Self {
            starts: times[..times.len() - 1].to_vec(),
            segments,
        })
    }

    /// Single quintic from `q0` to `qf` in `tf`.
    pub fn quintic(q0: Vec<f64>, qf: Vec<f64>, tf: f64) -> Result<Self> {
        Self::through(&[q0, qf], &[0.0, tf])
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.segments[0].dof()
    }

    /// Final time.
    pub fn final_time(&self) -> f64 {
        let last = self.segments.len() - 1;
        self.starts[last] + self.segments[last].duration()
    }

    /// Evaluates at time `t` into the buffers (no allocation). Before 0 and after the final
    /// time the arm rests at the first and last point.
    pub fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        // Last segment whose start is <= t (segments are few: a linear scan is cheapest).
        let mut k = 0;
        while k + 1 < self.starts.len() && t >= self.starts[k + 1] {
            k += 1;
        }
        self.segments[k].eval(t - self.starts[k], q, qd, qdd);
    }

    /// Allocating convenience form of [`Path::eval`].
    pub fn sample(&self, t: f64) -> JointSample {
        let n = self.dof();
        let mut s = JointSample {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        };
        self.eval(t, &mut s.q, &mut s.qd, &mut s.qdd);
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quintic_boundary_conditions() {
        let p = Path::quintic(vec![0.1, -2.0], vec![1.1, 3.0], 2.0).unwrap();
        let a = p.sample(0.0);
        let b = p.sample(2.0);
        assert_eq!(a.q, vec![0.1, -2.0]);
        assert!((b.q[0] - 1.1).abs() < 1e-15 && (b.q[1] - 3.0).abs() < 1e-15);
        for s in [&a, &b] {
            assert!(s.qd.iter().chain(&s.qdd).all(|v| v.abs() < 1e-12));
        }
        // Midpoint: half way, peak velocity 15/8 * dq / T, zero acceleration.
        let m = p.sample(1.0);
        assert!((m.q[1] - 0.5).abs() < 1e-14);
        assert!((m.qd[1] - 15.0 / 8.0 * 5.0 / 2.0).abs() < 1e-12);
        assert!(m.qdd[1].abs() < 1e-12);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let p = Path::through(
            &[vec![0.0, 1.0], vec![0.5, -1.0], vec![2.0, 0.0]],
            &[0.0, 0.7, 2.0],
        )
        .unwrap();
        let h = 1e-6;
        for &t in &[0.1, 0.35, 0.69, 0.71, 1.3, 1.99] {
            let (a, b, c) = (p.sample(t - h), p.sample(t), p.sample(t + h));
            for i in 0..2 {
                let qd_fd = (c.q[i] - a.q[i]) / (2.0 * h);
                let qdd_fd = (c.qd[i] - a.qd[i]) / (2.0 * h);
                assert!((qd_fd - b.qd[i]).abs() < 1e-6, "qd at t={t}");
                assert!((qdd_fd - b.qdd[i]).abs() < 1e-5, "qdd at t={t}");
            }
        }
    }

    #[test]
    fn vias_are_reached_at_rest() {
        let p = Path::through(&[vec![0.0], vec![1.0], vec![-1.0]], &[0.0, 1.0, 3.0]).unwrap();
        let v = p.sample(1.0);
        assert!((v.q[0] - 1.0).abs() < 1e-15 && v.qd[0].abs() < 1e-12 && v.qdd[0].abs() < 1e-12);
        assert!((p.final_time() - 3.0).abs() < 1e-15);
        assert!((p.sample(5.0).q[0] + 1.0).abs() < 1e-15);
    }

    #[test]
    fn bad_paths_are_rejected() {
        assert!(Path::quintic(vec![0.0], vec![1.0], 0.0).is_err());
        assert!(Path::quintic(vec![0.0], vec![1.0, 2.0], 1.0).is_err());
        assert!(Path::through(&[vec![0.0], vec![1.0], vec![2.0]], &[0.0, 1.0, 1.0]).is_err());
        assert!(Path::quintic(vec![f64::NAN], vec![1.0], 1.0).is_err());
    }
}
