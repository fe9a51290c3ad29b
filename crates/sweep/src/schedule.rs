//! The gain schedule `K1(t_k)`, `K2(t_k)` (eq. 38-40) on the knots, with the nominal `x0(t_k)`,
//! `τ0(t_k)` filled in by the caller; allocation-free evaluation, JSON and CSV export.

use crate::error::SweepError;
use crate::model::bracket;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Time-varying gains of the perturbational law `δτ = -K1(t) δx - K2(t) δψ` (eq. 38).
///
/// `k1[k]` (m×n) and `k2[k]` (m×p) apply at `t[k]`. JSON schema:
/// `{"t": [...], "K1": [k][i][j], "K2": [k][i][j], "x0": [k][..], "tau0": [k][..]}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "ScheduleJson", try_from = "ScheduleJson")]
pub struct GainSchedule {
    /// Knot times, strictly increasing.
    pub t: Vec<f64>,
    /// `K1(t_k)`, m×n each.
    pub k1: Vec<DMatrix<f64>>,
    /// `K2(t_k)`, m×p each.
    pub k2: Vec<DMatrix<f64>>,
    /// Nominal state at the knots (empty until the caller fills it).
    pub x0: Vec<DVector<f64>>,
    /// Nominal torque at the knots (empty until the caller fills it).
    pub tau0: Vec<DVector<f64>>,
}

#[derive(Serialize, Deserialize)]
struct ScheduleJson {
    t: Vec<f64>,
    #[serde(rename = "K1")]
    k1: Vec<Vec<Vec<f64>>>,
    #[serde(rename = "K2")]
    k2: Vec<Vec<Vec<f64>>>,
    x0: Vec<Vec<f64>>,
    tau0: Vec<Vec<f64>>,
}

fn rows(a: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..a.nrows())
        .map(|i| a.row(i).iter().copied().collect())
        .collect()
}

fn from_rows(r: &[Vec<f64>], cols_if_empty: usize) -> Result<DMatrix<f64>, String> {
    let nr = r.len();
    let nc = r.first().map_or(cols_if_empty, Vec::len);
    if r.iter().any(|row| row.len() != nc) {
        return Err("ragged matrix rows".into());
    }
    Ok(DMatrix::from_fn(nr, nc, |i, j| r[i][j]))
}

impl From<GainSchedule> for ScheduleJson {
    fn from(g: GainSchedule) -> Self {
        Self {
            t: g.t,
            k1: g.k1.iter().map(rows).collect(),
            k2: g.k2.iter().map(rows).collect(),
            x0: g.x0.iter().map(|v| v.iter().copied().collect()).collect(),
            tau0: g.tau0.iter().map(|v| v.iter().copied().collect()).collect(),
        }
    }
}

impl TryFrom<ScheduleJson> for GainSchedule {
    type Error = String;
    fn try_from(j: ScheduleJson) -> Result<Self, String> {
        let n = j.k1.first().and_then(|m| m.first()).map_or(0, Vec::len);
        let g = GainSchedule {
            t: j.t,
            k1: j
                .k1
                .iter()
                .map(|m| from_rows(m, n))
                .collect::<Result<_, _>>()?,
            k2: j
                .k2
                .iter()
                .map(|m| from_rows(m, 0))
                .collect::<Result<_, _>>()?,
            x0: j.x0.into_iter().map(DVector::from_vec).collect(),
            tau0: j.tau0.into_iter().map(DVector::from_vec).collect(),
        };
        g.validate().map_err(|e| e.to_string())?;
        Ok(g)
    }
}

/// The last `k` with `ts[k] <= t` by binary search: [`GainSchedule::index_at`] on uneven knots,
/// kept out of line so the even-grid path inlines small.
#[cold]
#[inline(never)]
fn last_at_or_before(ts: &[f64], t: f64) -> usize {
    ts.partition_point(|&x| x <= t).saturating_sub(1)
}

impl GainSchedule {
    /// Zero gains on `grid` (`m` inputs, `n` states, `p` constraints), no nominal yet.
    pub(crate) fn zeros(grid: &[f64], m: usize, n: usize, p: usize) -> Self {
        let nk = grid.len();
        Self {
            t: grid.to_vec(),
            k1: vec![DMatrix::zeros(m, n); nk],
            k2: vec![DMatrix::zeros(m, p); nk],
            x0: Vec::new(),
            tau0: Vec::new(),
        }
    }

    /// Checks lengths, shapes and finiteness.
    pub fn validate(&self) -> Result<(), SweepError> {
        let bad = |s: String| Err(SweepError::Schedule(s));
        let n = self.t.len();
        if n == 0 || self.k1.len() != n || self.k2.len() != n {
            return bad(format!(
                "need equally many (>= 1) times, K1, K2: {} {} {}",
                n,
                self.k1.len(),
                self.k2.len()
            ));
        }
        crate::model::check_grid(&self.t)?;
        let s1 = self.k1[0].shape();
        let s2 = self.k2[0].shape();
        if self.k1.iter().any(|k| k.shape() != s1) || self.k2.iter().any(|k| k.shape() != s2) {
            return bad("gain shapes differ between knots".into());
        }
        if s2.0 != s1.0 && s2.1 != 0 {
            return bad("K1 and K2 have different row counts".into());
        }
        for v in [&self.x0, &self.tau0] {
            if !v.is_empty() && (v.len() != n || v.iter().any(|x| x.len() != v[0].len())) {
                return bad("x0/tau0 must be empty or one equal-length vector per knot".into());
            }
        }
        Ok(())
    }

    /// Number of knots.
    pub fn len(&self) -> usize {
        self.t.len()
    }
    /// True if there are no knots.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
    /// `(m, n, p)`: inputs, states, constraints.
    /// `(0, 0, 0)` for an empty schedule.
    pub fn dims(&self) -> (usize, usize, usize) {
        match (self.k1.first(), self.k2.first()) {
            (Some(a), Some(b)) => (a.nrows(), a.ncols(), b.ncols()),
            _ => (0, 0, 0),
        }
    }

    fn check_usable(&self) -> Result<(), SweepError> {
        if self.t.is_empty() || self.k1.len() != self.t.len() || self.k2.len() != self.t.len() {
            return Err(SweepError::Schedule(
                "empty or inconsistent schedule (call validate)".into(),
            ));
        }
        Ok(())
    }

    /// Index of the knot at or before `t` (clamped to `[0, len-1]`): zero-order-hold lookup, the
    /// convention of a sampled controller (`K[k]` on `[t_k, t_{k+1})`). `NaN` gives 0.
    ///
    /// O(1) on evenly spaced knots (a controller's ticks): the search starts at the knot a uniform
    /// grid would put `t` in, and one step corrects the round-off of that guess; where that does
    /// not find it (uneven knots) a binary search does. The result is always the last `k` with
    /// `t_k <= t`.
    ///
    /// ```
    /// # use nalgebra::DMatrix;
    /// let t: Vec<f64> = (0..=2000).map(|k| k as f64 * 1e-3).collect();
    /// let gs = dualtrack_sweep::GainSchedule {
    ///     k1: vec![DMatrix::zeros(1, 1); t.len()],
    ///     k2: vec![DMatrix::zeros(1, 0); t.len()],
    ///     t,
    ///     x0: vec![],
    ///     tau0: vec![],
    /// };
    /// assert_eq!(gs.index_at(0.0015), 1);
    /// assert_eq!(gs.index_at(0.003), 3);
    /// assert_eq!(gs.index_at(-1.0), 0);
    /// assert_eq!(gs.index_at(9.0), 2000);
    /// ```
    #[inline]
    pub fn index_at(&self, t: f64) -> usize {
        let ts = &self.t;
        let Some(&t_last) = ts.last() else {
            return 0;
        };
        let last = ts.len() - 1;
        if t >= t_last {
            return last;
        }
        if t <= ts[0] || t.is_nan() {
            return 0;
        }
        // Here ts[0] < t < ts[last], so the answer is in 0..last and every step stays in range
        // (even on knots that are not sorted: `t` is a public field). `as usize` saturates.
        let guess = ((t - ts[0]) / (t_last - ts[0]) * last as f64) as usize;
        let mut k = guess.min(last - 1);
        // One step corrects the guess's round-off on an even grid.
        if ts[k] > t {
            k -= 1;
        } else if ts[k + 1] <= t {
            k += 1;
        }
        if ts[k] <= t && t < ts[k + 1] {
            return k;
        }
        last_at_or_before(ts, t)
    }

    /// Linear interpolation of K1 and K2 at `t` (clamped outside the knots) into caller buffers
    /// of shapes m×n and m×p. No allocation.
    ///
    /// Near `t_f` with a terminal constraint `K1 ~ 1/(t_f - t)^k` and the terms `K1 δx` and
    /// `K2 δψ` cancel to O(1), so interpolating the gains in `t` there gives O(1) command errors
    /// (double integrator: an O(1) terminal velocity miss). Controllers should sample the gains
    /// at the knots and hold the command ([`GainSchedule::index_at`]); with exact knot gains the
    /// sampled double integrator reaches its target to round-off (tested).
    pub fn gains_at(
        &self,
        t: f64,
        k1: &mut DMatrix<f64>,
        k2: &mut DMatrix<f64>,
    ) -> Result<(), SweepError> {
        self.check_usable()?;
        let (m, n, p) = self.dims();
        check_out("K1 buffer", k1.shape(), (m, n), t)?;
        check_out("K2 buffer", k2.shape(), (m, p), t)?;
        let (k, w) = bracket(&self.t, t);
        let k_hi = (k + 1).min(self.t.len() - 1);
        lerp(
            k1.as_mut_slice(),
            self.k1[k].as_slice(),
            self.k1[k_hi].as_slice(),
            w,
        );
        lerp(
            k2.as_mut_slice(),
            self.k2[k].as_slice(),
            self.k2[k_hi].as_slice(),
            w,
        );
        Ok(())
    }

    /// Linear interpolation of the nominal `x0`, `τ0` at `t` into caller buffers.
    pub fn nominal_at(
        &self,
        t: f64,
        x0: &mut DVector<f64>,
        tau0: &mut DVector<f64>,
    ) -> Result<(), SweepError> {
        self.check_usable()?;
        if self.x0.len() != self.t.len() || self.tau0.len() != self.t.len() {
            return Err(SweepError::Schedule("nominal x0/tau0 not filled in".into()));
        }
        check_out("x0 buffer", x0.shape(), self.x0[0].shape(), t)?;
        check_out("tau0 buffer", tau0.shape(), self.tau0[0].shape(), t)?;
        let (k, w) = bracket(&self.t, t);
        let k_hi = (k + 1).min(self.t.len() - 1);
        lerp(
            x0.as_mut_slice(),
            self.x0[k].as_slice(),
            self.x0[k_hi].as_slice(),
            w,
        );
        lerp(
            tau0.as_mut_slice(),
            self.tau0[k].as_slice(),
            self.tau0[k_hi].as_slice(),
            w,
        );
        Ok(())
    }

    /// Fills in the nominal trajectory, one vector per knot.
    pub fn set_nominal(
        &mut self,
        x0: Vec<DVector<f64>>,
        tau0: Vec<DVector<f64>>,
    ) -> Result<(), SweepError> {
        let (m, n, _) = self.dims();
        if x0.len() != self.len()
            || tau0.len() != self.len()
            || x0.iter().any(|v| v.len() != n)
            || tau0.iter().any(|v| v.len() != m)
        {
            return Err(SweepError::Schedule(format!(
                "nominal needs {} vectors of length {n} (x0) and {m} (tau0)",
                self.len()
            )));
        }
        self.x0 = x0;
        self.tau0 = tau0;
        Ok(())
    }

    /// JSON in the schema of the type docs.
    pub fn to_json(&self) -> Result<String, SweepError> {
        serde_json::to_string(self).map_err(|e| SweepError::Schedule(e.to_string()))
    }

    /// Parses and validates JSON written by [`GainSchedule::to_json`].
    pub fn from_json(s: &str) -> Result<Self, SweepError> {
        serde_json::from_str(s).map_err(|e| SweepError::Schedule(e.to_string()))
    }

    /// CSV, one row per knot: `t, K1_i_j (row-major), K2_i_j, x0_i, tau0_i`.
    pub fn write_csv<W: std::io::Write>(&self, w: W) -> Result<(), SweepError> {
        self.validate()?;
        let err = |e: csv::Error| SweepError::Schedule(e.to_string());
        let (m, n, p) = self.dims();
        let mut wr = csv::Writer::from_writer(w);
        let mut header = vec!["t".to_string()];
        for (name, cols) in [("K1", n), ("K2", p)] {
            for i in 0..m {
                for j in 0..cols {
                    header.push(format!("{name}_{i}_{j}"));
                }
            }
        }
        let nx = self.x0.first().map_or(0, |v| v.len());
        let nu = self.tau0.first().map_or(0, |v| v.len());
        header.extend((0..nx).map(|i| format!("x0_{i}")));
        header.extend((0..nu).map(|i| format!("tau0_{i}")));
        wr.write_record(&header).map_err(err)?;
        let mut rec: Vec<String> = Vec::with_capacity(header.len());
        for k in 0..self.len() {
            rec.clear();
            rec.push(format!("{:e}", self.t[k]));
            for mat in [&self.k1[k], &self.k2[k]] {
                for i in 0..mat.nrows() {
                    for j in 0..mat.ncols() {
                        rec.push(format!("{:e}", mat[(i, j)]));
                    }
                }
            }
            if let Some(x) = self.x0.get(k) {
                rec.extend(x.iter().map(|v| format!("{v:e}")));
            }
            if let Some(u) = self.tau0.get(k) {
                rec.extend(u.iter().map(|v| format!("{v:e}")));
            }
            wr.write_record(&rec).map_err(err)?;
        }
        wr.flush()
            .map_err(|e| SweepError::Schedule(e.to_string()))?;
        Ok(())
    }
}

fn check_out(
    what: &'static str,
    got: (usize, usize),
    expected: (usize, usize),
    t: f64,
) -> Result<(), SweepError> {
    if got != expected {
        return Err(SweepError::DimensionMismatch {
            t,
            what,
            expected,
            got,
        });
    }
    Ok(())
}

fn lerp(dst: &mut [f64], a: &[f64], b: &[f64], w: f64) {
    for ((d, &x), &y) in dst.iter_mut().zip(a).zip(b) {
        *d = x + w * (y - x);
    }
}
