//! Per-run tracking metrics (the `metrics.json` schema of the study):
//! RMS and max joint position error, final position and velocity errors, peak |tau| over the
//! torque limit per joint, saturated ticks and the control effort.

use serde::{Deserialize, Serialize};

use crate::closed_loop::{Divergence, Trace};
use crate::nominal::Nominal;

/// One row of `metrics.json`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RunMetrics {
    /// Controller name.
    pub controller: String,
    /// Plant name.
    pub plant: String,
    /// Disturbance magnitude d (rad): dq0 = d * direction.
    pub disturbance: f64,
    /// sqrt(mean over ticks k = 0..=N and joints i of (q_i - q0_i)^2), rad.
    pub rms_position_error: f64,
    /// max over ticks and joints of |q_i - q0_i|, rad.
    pub max_position_error: f64,
    /// max over joints of |q_i(tf) - qf_i|, rad.
    pub final_position_error: f64,
    /// max over joints of |qd_i(tf) - qdf_i|, rad/s.
    pub final_velocity_error: f64,
    /// max over ticks of |tau_i| / torque_limit_i, per joint.
    pub peak_torque_ratio: Vec<f64>,
    /// Number of controller ticks at which at least one joint was clipped.
    pub saturated_samples: usize,
    /// Integral over [0, tf] of |tau - tau0|^2 (zero-order hold, exact for the held torque),
    /// N^2 m^2 s.
    pub effort: f64,
    /// Present when the run diverged: where and on which joint. The numbers above then cover
    /// the ticks before the divergence, "final" meaning the last tick reached.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diverged: Option<Divergence>,
}

/// `metrics.json`: `{"runs": [...]}`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MetricsFile {
    /// One row per (controller, plant, disturbance).
    pub runs: Vec<RunMetrics>,
}

/// Computes the metrics of one trace against the nominal.
pub fn compute(
    controller: &str,
    plant: &str,
    disturbance: f64,
    trace: &Trace,
    nominal: &Nominal,
    torque_limits: &[f64],
) -> RunMetrics {
    let n = nominal.n;
    let ticks = trace.ticks();
    let (mut sum2, mut max_e) = (0.0f64, 0.0f64);
    for k in 0..=ticks {
        let x = trace.state(k);
        let q0 = nominal.row(&nominal.q, k);
        for i in 0..n {
            let e = x[i] - q0[i];
            sum2 += e * e;
            max_e = max_e.max(e.abs());
        }
    }
    let last = trace.state(ticks);
    let (qf, qdf) = (
        nominal.row(&nominal.q, ticks),
        nominal.row(&nominal.qd, ticks),
    );
    let final_position_error = (0..n).map(|i| (last[i] - qf[i]).abs()).fold(0.0, f64::max);
    let final_velocity_error = (0..n)
        .map(|i| (last[n + i] - qdf[i]).abs())
        .fold(0.0, f64::max);
    let mut peak = vec![0.0f64; n];
    let mut effort = 0.0;
    let mut tau0 = vec![0.0; n];
    for k in 0..ticks {
        let tau = trace.torque(k);
        // tau0 averaged over the hold interval is not what was commanded: the controller used
        // tau0(t_k); the effort measures the feedback part actually held.
        nominal.tau0_at(k as f64 * nominal.h, &mut tau0);
        for i in 0..n {
            peak[i] = peak[i].max(tau[i].abs() / torque_limits[i]);
            effort += (tau[i] - tau0[i]).powi(2) * nominal.h;
        }
    }
    RunMetrics {
        controller: controller.to_string(),
        plant: plant.to_string(),
        disturbance,
        rms_position_error: (sum2 / ((ticks + 1) * n) as f64).sqrt(),
        max_position_error: max_e,
        final_position_error,
        final_velocity_error,
        peak_torque_ratio: peak,
        saturated_samples: trace.saturated_samples,
        effort,
        diverged: trace.diverged.clone(),
    }
}

/// Error norm |q - q0| (Euclidean over joints) at every tick, for the error plot.
pub fn error_norm(trace: &Trace, nominal: &Nominal) -> Vec<f64> {
    (0..=trace.ticks())
        .map(|k| {
            let x = trace.state(k);
            let q0 = nominal.row(&nominal.q, k);
            (0..nominal.n)
                .map(|i| (x[i] - q0[i]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect()
}

/// Markdown table of the runs.
pub fn markdown(runs: &[RunMetrics]) -> String {
    let mut s = String::from(
        "| controller | plant | d (rad) | RMS pos err (rad) | max pos err (rad) | final pos err (rad) | final vel err (rad/s) | max peak tau/limit | saturated | effort |\n\
         | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
    );
    for r in runs {
        if let Some(d) = &r.diverged {
            s.push_str(&format!(
                "| {} | {} | {} | {d} ({}) | | | | | | |\n",
                r.controller, r.plant, r.disturbance, d.what
            ));
            continue;
        }
        let peak = r.peak_torque_ratio.iter().cloned().fold(0.0, f64::max);
        s.push_str(&format!(
            "| {} | {} | {} | {:.3e} | {:.3e} | {:.3e} | {:.3e} | {:.3} | {} | {:.3e} |\n",
            r.controller,
            r.plant,
            r.disturbance,
            r.rms_position_error,
            r.max_position_error,
            r.final_position_error,
            r.final_velocity_error,
            peak,
            r.saturated_samples,
            r.effort
        ));
    }
    s
}
