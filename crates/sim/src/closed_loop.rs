//! Closed loop: the plant model integrated with classical RK4 while the controller runs at its
//! own rate with zero-order hold, the commanded torque optionally clipped at the torque limits
//! (and the clipped ticks counted).
//!
//! Step selection per control period: RK4 is fourth order only where the right-hand side is
//! smooth. The plant's forward dynamics are smooth except at a joint velocity switch (an exact
//! Coulomb step at `qd_i = 0`, [`RobotDynamics::velocity_switch_band`]). Each period is first
//! integrated with the coarse `smooth_substeps` steps while watching every switching joint's
//! velocity at the period's start, at every RK4 stage state and at every step end; if one enters
//! its band `|qd_i| <= band_i` or changes sign, the coarse result is discarded and the period is
//! redone from its start state with the fine `substeps` steps (RK4 is first order across a step
//! discontinuity, so the small fine step is what bounds that error). A period that follows one
//! whose fine steps crossed a switch goes to the fine steps directly (a sticking joint's velocity
//! chatters about zero for many periods; the coarse attempt would be wasted there). Either way a
//! period's result is the fixed fine step's or a coarse one over a smooth stretch. On a smooth plant every
//! period takes the coarse step; at 1 ms the PUMA-560 nominal plant is converged to round-off
//! with 2 steps (tests/plant_step_selection.rs).
//!
//! The plant is a separate [`RobotDynamics`] object: model/plant mismatch is always explicit.

use serde::{Deserialize, Serialize};

use crate::controller::Controller;
use crate::error::{DivergenceKind, Result, SimError, describe_named};
use crate::nominal::Nominal;
use crate::rng::Gaussian;
use crate::robot::RobotDynamics;

/// Loop options.
#[derive(Debug, Clone)]
pub struct LoopOptions {
    /// RK4 substeps per control period where the plant is not smooth over the period (a
    /// watched joint velocity reaches its switch band); the fine step.
    pub substeps: usize,
    /// RK4 substeps per control period where the plant is smooth over the period; the coarse
    /// step. Values `>= substeps` mean the fixed fine step in every period.
    pub smooth_substeps: usize,
    /// Clip the commanded torque at the plant's torque limits.
    pub saturation: bool,
    /// Position measurement noise standard deviation (rad).
    pub noise_q: f64,
    /// Velocity measurement noise standard deviation (rad/s).
    pub noise_qd: f64,
    /// Noise seed.
    pub seed: u64,
    /// A position beyond this magnitude (rad) counts as divergence.
    pub max_position: f64,
    /// A velocity beyond this magnitude (rad/s) counts as divergence.
    pub max_velocity: f64,
}

impl Default for LoopOptions {
    fn default() -> Self {
        Self {
            substeps: 10,
            smooth_substeps: 2,
            saturation: false,
            noise_q: 0.0,
            noise_qd: 0.0,
            seed: 0,
            max_position: 1e3,
            max_velocity: 1e4,
        }
    }
}

/// Where and how a closed-loop run diverged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Divergence {
    /// Simulation time at which the state became non-finite or huge (s).
    pub t: f64,
    /// The joint (1-based, as in the paper).
    pub joint: usize,
    /// What was wrong (huge velocity, non-finite torque, a failed dynamics evaluation).
    pub what: String,
}

impl std::fmt::Display for Divergence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "diverged at t = {} s, joint {}", self.t, self.joint)
    }
}

/// Sampled closed-loop history on the controller ticks `t_k = k h`, `k = 0..=N` (up to the
/// last tick before a divergence, [`Trace::diverged`]).
#[derive(Debug, Clone)]
pub struct Trace {
    /// Number of joints.
    pub n: usize,
    /// Tick times (N + 1; K + 1 when the run diverged after tick K).
    pub t: Vec<f64>,
    /// True plant state (q, qd) at the ticks, row-major (N + 1) x 2n.
    pub x: Vec<f64>,
    /// Applied (after saturation) torque held over [t_k, t_k+1), row-major N x n.
    pub tau: Vec<f64>,
    /// Ticks at which at least one joint was clipped.
    pub saturated_samples: usize,
    /// Set when the run diverged: the trace then ends at the last tick before it.
    pub diverged: Option<Divergence>,
}

impl Trace {
    fn empty(n: usize) -> Self {
        Trace {
            n,
            t: Vec::new(),
            x: Vec::new(),
            tau: Vec::new(),
            saturated_samples: 0,
            diverged: None,
        }
    }

    /// The number of periods recorded (N, or fewer when the run diverged).
    pub fn ticks(&self) -> usize {
        self.t.len() - 1
    }

    /// State row at tick k.
    pub fn state(&self, k: usize) -> &[f64] {
        &self.x[k * 2 * self.n..(k + 1) * 2 * self.n]
    }
    /// Torque row over interval k.
    pub fn torque(&self, k: usize) -> &[f64] {
        &self.tau[k * self.n..(k + 1) * self.n]
    }
}

/// Reusable RK4 buffers.
#[derive(Debug, Clone)]
struct Rk4 {
    k: [Vec<f64>; 4],
    tmp: Vec<f64>,
    qdd: Vec<f64>,
}

impl Rk4 {
    fn new(n: usize) -> Self {
        Self {
            k: std::array::from_fn(|_| vec![0.0; 2 * n]),
            tmp: vec![0.0; 2 * n],
            qdd: vec![0.0; n],
        }
    }

    /// xdot = (qd, FD(q, qd, tau)).
    fn deriv(
        plant: &mut dyn RobotDynamics,
        x: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
        out: &mut [f64],
    ) -> Result<()> {
        let n = tau.len();
        plant.forward_dynamics(&x[..n], &x[n..], tau, qdd)?;
        out[..n].copy_from_slice(&x[n..]);
        out[n..].copy_from_slice(qdd);
        Ok(())
    }

    /// One classical RK4 step of length `dt` with constant torque; `watch` sees every state the
    /// right-hand side is evaluated at (the step start and the three stage states).
    fn step(
        &mut self,
        plant: &mut dyn RobotDynamics,
        x: &mut [f64],
        tau: &[f64],
        dt: f64,
        mut watch: impl FnMut(&[f64]),
    ) -> Result<()> {
        let len = x.len();
        let [k1, k2, k3, k4] = &mut self.k;
        watch(x);
        Self::deriv(plant, x, tau, &mut self.qdd, k1)?;
        for i in 0..len {
            self.tmp[i] = x[i] + 0.5 * dt * k1[i];
        }
        watch(&self.tmp);
        Self::deriv(plant, &self.tmp, tau, &mut self.qdd, k2)?;
        for i in 0..len {
            self.tmp[i] = x[i] + 0.5 * dt * k2[i];
        }
        watch(&self.tmp);
        Self::deriv(plant, &self.tmp, tau, &mut self.qdd, k3)?;
        for i in 0..len {
            self.tmp[i] = x[i] + dt * k3[i];
        }
        watch(&self.tmp);
        Self::deriv(plant, &self.tmp, tau, &mut self.qdd, k4)?;
        for i in 0..len {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        Ok(())
    }
}

/// The joints whose velocity switches the plant's dynamics, with their bands
/// ([`RobotDynamics::velocity_switch_band`]), and the velocity signs at the period start.
#[derive(Debug, Clone)]
struct SwitchWatch {
    /// `(joint, band)` for every switching joint.
    joints: Vec<(usize, f64)>,
    /// `qd_i > 0` at the start of the period, per entry of `joints`.
    positive: Vec<bool>,
}

impl SwitchWatch {
    fn new(plant: &dyn RobotDynamics) -> Self {
        let joints: Vec<(usize, f64)> = (0..plant.dof())
            .filter_map(|j| plant.velocity_switch_band(j).map(|b| (j, b.max(0.0))))
            .collect();
        let positive = vec![false; joints.len()];
        Self { joints, positive }
    }

    /// Records the velocity signs of the period's start state `x = (q, qd)`.
    fn start(&mut self, x: &[f64]) {
        let n = x.len() / 2;
        for (p, &(j, _)) in self.positive.iter_mut().zip(&self.joints) {
            *p = x[n + j] > 0.0;
        }
    }

    /// Whether `x` leaves the smooth region of the period: a watched `|qd_j| <= band_j` (for an
    /// exact step, `qd_j == 0`, where the step takes its middle value) or a sign other than at
    /// the start. A NaN velocity also counts (the fine pass then reports the divergence).
    fn leaves(&self, x: &[f64]) -> bool {
        let n = x.len() / 2;
        self.positive
            .iter()
            .zip(&self.joints)
            .any(|(&p, &(j, band))| {
                let v = x[n + j];
                v.is_nan() || v.abs() <= band || (v > 0.0) != p
            })
    }
}

fn check_state(x: &[f64], t: f64, opts: &LoopOptions) -> Result<()> {
    let n = x.len() / 2;
    for i in 0..2 * n {
        let (joint, is_pos) = (i % n + 1, i < n);
        let lim = if is_pos {
            opts.max_position
        } else {
            opts.max_velocity
        };
        let v = x[i];
        if !v.is_finite() || v.abs() > lim {
            let what = DivergenceKind::of_state(is_pos, v);
            return Err(SimError::Diverged { t, joint, what });
        }
    }
    Ok(())
}

/// A dynamics error with the time of the failing step.
fn at_time(e: SimError, t: f64) -> SimError {
    match e {
        SimError::Dynamics { joint, source } => SimError::StepFailed { t, joint, source },
        SimError::DynamicsError(source) => SimError::StepFailed {
            t,
            joint: None,
            source,
        },
        e => e,
    }
}

/// Simulates from `x0` (length 2n, the true initial state) over the nominal's grid; a
/// divergence is an error ([`SimError::Diverged`]).
pub fn simulate(
    plant: &mut dyn RobotDynamics,
    controller: &mut dyn Controller,
    nominal: &Nominal,
    x0: &[f64],
    opts: &LoopOptions,
) -> Result<Trace> {
    let mut tr = Trace::empty(nominal.n);
    run_loop(plant, controller, nominal, x0, opts, &mut tr, &mut 0)?;
    Ok(tr)
}

/// [`simulate`], but a run that diverges after its start is a result: the trace up to the last
/// tick before the divergence, with [`Trace::diverged`] set. A failed dynamics evaluation
/// within the loop counts as a divergence too (an RK4 stage state can overflow between the
/// checked step ends); it is blamed on the fastest joint at the start of the period.
pub fn simulate_recording(
    plant: &mut dyn RobotDynamics,
    controller: &mut dyn Controller,
    nominal: &Nominal,
    x0: &[f64],
    opts: &LoopOptions,
) -> Result<Trace> {
    check_state(x0, 0.0, opts)?;
    let n = nominal.n;
    let mut tr = Trace::empty(n);
    let mut reached = 0;
    let out = run_loop(plant, controller, nominal, x0, opts, &mut tr, &mut reached);
    // A failed dynamics evaluation: blamed on the fastest joint at the start of the period.
    let failed = |tr: &Trace, message: String| {
        let x = &tr.x[reached * 2 * n..(reached + 1) * 2 * n];
        let joint = (0..n)
            .max_by(|&a, &b| x[n + a].abs().total_cmp(&x[n + b].abs()))
            .map_or(1, |j| j + 1);
        Divergence {
            t: reached as f64 * nominal.h,
            joint,
            what: format!("dynamics failed: {message}"),
        }
    };
    let what =
        match out {
            Ok(()) => return Ok(tr),
            Err(SimError::Diverged { t, joint, what }) => Divergence {
                t,
                joint,
                what: what.to_string(),
            },
            Err(
                SimError::Dynamics { joint, source } | SimError::StepFailed { joint, source, .. },
            ) if plant.dof() == n => failed(&tr, describe_named(&source, joint.as_deref())),
            Err(SimError::MpcFailed { source, .. }) if plant.dof() == n => {
                failed(&tr, format!("first MPC solve: {source}"))
            }
            Err(e) => return Err(e),
        };
    tr.t.truncate(reached + 1);
    tr.x.truncate((reached + 1) * 2 * n);
    tr.tau.truncate(reached * n);
    tr.diverged = Some(what);
    Ok(tr)
}

/// The loop of [`simulate_recording`]: fills `tr` (allocated here), `reached` the last tick
/// whose state is recorded.
fn run_loop(
    plant: &mut dyn RobotDynamics,
    controller: &mut dyn Controller,
    nominal: &Nominal,
    x0: &[f64],
    opts: &LoopOptions,
    tr: &mut Trace,
    reached: &mut usize,
) -> Result<()> {
    let n = nominal.n;
    if plant.dof() != n || x0.len() != 2 * n {
        return Err(SimError::Dimension {
            what: "plant joints / initial state",
            expected: 2 * n,
            got: 2 * plant.dof().min(x0.len() / 2),
        });
    }
    let ticks = nominal.intervals;
    let h = nominal.h;
    let fine = opts.substeps.max(1);
    let coarse = opts.smooth_substeps.clamp(1, fine);
    let mut watch = SwitchWatch::new(plant);
    let mut x_start = vec![0.0; 2 * n];
    // Whether the last period took the fine steps and a watched velocity crossed in them.
    let mut fine_crossed = false;
    tr.t = nominal.times();
    tr.x = vec![0.0; (ticks + 1) * 2 * n];
    tr.tau = vec![0.0; ticks * n];
    let mut rk = Rk4::new(n);
    let mut x = x0.to_vec();
    let mut meas = vec![0.0; 2 * n];
    let mut tau = vec![0.0; n];
    let mut noise = Gaussian::new(opts.seed);
    let limits = plant.torque_limits().to_vec();
    check_state(&x, 0.0, opts)?;
    tr.x[..2 * n].copy_from_slice(&x);
    for k in 0..ticks {
        *reached = k;
        let t = k as f64 * h;
        for i in 0..2 * n {
            let s = if i < n { opts.noise_q } else { opts.noise_qd };
            meas[i] = if s > 0.0 {
                x[i] + s * noise.normal()
            } else {
                x[i]
            };
        }
        controller.torque(t, &meas, &mut tau)?;
        if let Some(i) = tau.iter().position(|v| !v.is_finite()) {
            return Err(SimError::Diverged {
                t,
                joint: i + 1,
                what: DivergenceKind::NonFiniteTorque {
                    controller: controller.name().to_owned(),
                },
            });
        }
        if opts.saturation {
            let mut clipped = false;
            for i in 0..n {
                let c = tau[i].clamp(-limits[i], limits[i]);
                clipped |= c != tau[i];
                tau[i] = c;
            }
            tr.saturated_samples += usize::from(clipped);
        }
        tr.tau[k * n..(k + 1) * n].copy_from_slice(&tau);
        watch.start(&x);
        let steps = if coarse == fine {
            fine
        } else if watch.joints.is_empty() {
            // Smooth plant: the coarse step in every period.
            coarse
        } else if fine_crossed {
            // The previous period crossed a switch within its fine steps: a velocity is at
            // (or chattering about) zero, so the coarse attempt would most likely be discarded.
            fine
        } else {
            // Try the coarse step; keep it only if no watched velocity left the smooth region.
            x_start.copy_from_slice(&x);
            let mut smooth = true;
            let dt = h / coarse as f64;
            for _ in 0..coarse {
                rk.step(plant, &mut x, &tau, dt, |xs| smooth &= !watch.leaves(xs))
                    .map_err(|e| at_time(e, t))?;
            }
            smooth &= !watch.leaves(&x);
            if smooth {
                check_state(&x, t + h, opts)?;
                tr.x[(k + 1) * 2 * n..(k + 2) * 2 * n].copy_from_slice(&x);
                continue;
            }
            x.copy_from_slice(&x_start);
            fine
        };
        let dt = h / steps as f64;
        let mut crossed = false;
        for s in 0..steps {
            rk.step(plant, &mut x, &tau, dt, |xs| crossed |= watch.leaves(xs))
                .map_err(|e| at_time(e, t + s as f64 * dt))?;
            check_state(&x, t + (s + 1) as f64 * dt, opts)?;
        }
        fine_crossed = steps == fine && (crossed || watch.leaves(&x));
        tr.x[(k + 1) * 2 * n..(k + 2) * 2 * n].copy_from_slice(&x);
    }
    *reached = ticks;
    Ok(())
}
