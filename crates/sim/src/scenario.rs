//! TOML scenarios: every parameter of a tracking study, parsed with serde
//! (`deny_unknown_fields` everywhere, so a misspelt key is an error) and validated with errors that
//! name the offending key.
//!
//! The built-in scenario [`BUILTIN_PAPER`] is `scenarios/puma560_paper.toml`, compiled in.

use dynamics::Model;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::{Result, SimError, TextPlace};
use crate::gains::{GainProblem, TerminalCost, TrackingCost};
use crate::limits::Limits;
use crate::nominal::Nominal;

/// The paper's PUMA-560 study (`scenarios/puma560_paper.toml`), compiled into the program.
pub const BUILTIN_PAPER: &str = include_str!("../../../scenarios/puma560_paper.toml");

/// A complete study description.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name used in outputs.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Which robot, and how the control model is built from it.
    pub robot: RobotSpec,
    /// The nominal trajectory.
    pub trajectory: TrajectorySpec,
    /// Controller timing, saturation and integration.
    pub timing: TimingSpec,
    /// The performance index (paper eq. 42-44) and the sweep method.
    pub cost: CostSpec,
    /// Initial disturbances and which case to plot.
    pub disturbances: DisturbanceSpec,
    /// Plant models the controllers are run against.
    pub plants: Vec<PlantSpec>,
    /// Controllers compared in the study.
    pub controllers: Vec<ControllerSpec>,
}

/// Robot and control-model options.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// `puma560` or a path to a URDF file (ending in `.urdf`). A relative path in a scenario
    /// read by [`Scenario::from_file`] is relative to the scenario file's folder (it is joined
    /// to that folder when the file is read); in TOML text ([`Scenario::from_toml`]), to the
    /// working directory.
    pub name: String,
    /// Control model includes the motor armature (reflected inertia).
    #[serde(default = "yes")]
    pub armature: bool,
    /// Control model includes joint friction.
    #[serde(default)]
    pub friction: bool,
}

impl RobotSpec {
    /// `name` with a relative URDF path joined to `folder` (other names unchanged).
    fn resolved_name(&self, folder: &std::path::Path) -> String {
        let path = std::path::Path::new(&self.name);
        if self.name.ends_with(".urdf") && path.is_relative() {
            folder.join(path).display().to_string()
        } else {
            self.name.clone()
        }
    }
}

fn yes() -> bool {
    true
}

/// Nominal trajectory: quintic from `q0` to `qf` in `tf`, optionally through vias.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySpec {
    /// Start configuration (rad).
    pub q0: Vec<f64>,
    /// Final configuration (rad).
    pub qf: Vec<f64>,
    /// Final time (s).
    pub tf: f64,
    /// Via points, each reached at rest at its time.
    #[serde(default)]
    pub vias: Vec<ViaSpec>,
}

/// One via point.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ViaSpec {
    /// Time at which the via is reached (0 < t < tf, increasing).
    pub t: f64,
    /// Configuration (rad).
    pub q: Vec<f64>,
}

/// Controller rate, plant integration and torque saturation.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TimingSpec {
    /// Controller rate (Hz); the controller output is held between ticks (zero-order hold).
    pub rate_hz: f64,
    /// RK4 substeps of the plant per control period where the plant is not smooth over the
    /// period (a joint velocity with an exact Coulomb step changes sign); the fine step.
    #[serde(default = "ten")]
    pub substeps: usize,
    /// RK4 substeps of the plant per control period where the plant is smooth over the period
    /// (every period of a friction-free plant); the coarse step. A value `>= substeps` means
    /// the fixed fine step everywhere. See `closed_loop` for the selection rule.
    #[serde(default = "two")]
    pub smooth_substeps: usize,
    /// Clip the commanded torque at the torque limits (counted in the metrics).
    #[serde(default)]
    pub saturation: bool,
}

fn ten() -> usize {
    10
}

fn two() -> usize {
    2
}

/// The sweep method is the library's ([`crate::gains::SweepMethod`]); scenario files name it
/// in `cost.method`.
pub use crate::gains::SweepMethod;

/// The sweep a scenario asks for (`cost.method`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum MethodChoice {
    /// The continuous sweep where its gains are stable under the controller's zero-order hold
    /// at `timing.rate_hz` (checked on the linearized sampled loop, `crate::sampled`), else the
    /// discrete sweep. Rigid arms with light wrists take the discrete one: their continuous
    /// optimal loop has poles far above a 1 kHz rate.
    #[default]
    Auto,
    /// Always the continuous sweep (a warning when its gains diverge at the controller rate).
    Continuous,
    /// Always the discrete sweep.
    Discrete,
}

impl From<SweepMethod> for MethodChoice {
    fn from(m: SweepMethod) -> Self {
        match m {
            SweepMethod::Continuous => MethodChoice::Continuous,
            SweepMethod::Discrete => MethodChoice::Discrete,
        }
    }
}

impl MethodChoice {
    /// The name used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            MethodChoice::Auto => "auto",
            MethodChoice::Continuous => "continuous",
            MethodChoice::Discrete => "discrete",
        }
    }
}

/// Performance index: `L = 1/2 dx^T Q dx + 1/2 dtau^T R dtau`, `phi = 1/2 dx^T H dx`, and the
/// optional terminal constraint `psi = x(tf) - xf = 0` on the full state (eq. 42-44).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CostSpec {
    /// Diagonal of Q (2n); exclusive with `q_full`.
    #[serde(default)]
    pub q_diag: Option<Vec<f64>>,
    /// Full Q (2n x 2n, symmetric positive semidefinite).
    #[serde(default)]
    pub q_full: Option<Vec<Vec<f64>>>,
    /// Diagonal of R (n); exclusive with `r_full`.
    #[serde(default)]
    pub r_diag: Option<Vec<f64>>,
    /// Full R (n x n, symmetric positive definite).
    #[serde(default)]
    pub r_full: Option<Vec<Vec<f64>>>,
    /// Diagonal of the terminal weight H of phi (2n); zero if absent.
    #[serde(default)]
    pub phi_diag: Option<Vec<f64>>,
    /// Full-state terminal constraint psi = x(tf) - xf.
    #[serde(default = "yes")]
    pub terminal_constraint: bool,
    /// Sweep method: `auto` (the default), `continuous` or `discrete`.
    #[serde(default)]
    pub method: MethodChoice,
}

/// Initial disturbances: `dq0 = d * direction` for each `d` in `magnitudes`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceSpec {
    /// Magnitudes d (rad).
    pub magnitudes: Vec<f64>,
    /// Direction per joint.
    pub direction: Vec<f64>,
    /// Which magnitude the per-joint figures show (defaults to the largest).
    #[serde(default)]
    pub plot_magnitude: Option<f64>,
    /// Which plant the per-joint figures show (defaults to the first).
    #[serde(default)]
    pub plot_plant: Option<String>,
}

/// A plant: the control model with explicit, named mismatches.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlantSpec {
    /// Name used in outputs.
    pub name: String,
    /// Joint friction (viscous + Coulomb, exact sign) on in the plant: the robot's own (the
    /// PUMA-560's motor friction, a URDF's `<dynamics damping friction>`), with or without
    /// armature (as the control model). A robot without friction data needs `viscous` or
    /// `coulomb`.
    #[serde(default)]
    pub friction: bool,
    /// Viscous friction per joint (N m s / rad, N s / m), in the plant whatever `friction`
    /// says: replaces the robot's viscous coefficients.
    #[serde(default)]
    pub viscous: Option<Vec<f64>>,
    /// Coulomb friction per joint (N m, N; symmetric), in the plant whatever `friction` says:
    /// replaces the robot's Coulomb friction.
    #[serde(default)]
    pub coulomb: Option<Vec<f64>>,
    /// Factor on every link mass (and inertia).
    #[serde(default = "one")]
    pub mass_scale: f64,
    /// Payload mass at the tool (kg).
    #[serde(default)]
    pub payload_mass: f64,
    /// Payload centre of mass in the tool frame (m).
    #[serde(default = "zero3")]
    pub payload_com: Vec<f64>,
    /// Standard deviation of the position measurement noise (rad).
    #[serde(default)]
    pub noise_q: f64,
    /// Standard deviation of the velocity measurement noise (rad/s).
    #[serde(default)]
    pub noise_qd: f64,
    /// Seed of the measurement noise.
    #[serde(default)]
    pub seed: u64,
}

fn one() -> f64 {
    1.0
}
fn zero3() -> Vec<f64> {
    vec![0.0; 3]
}

/// A controller and its gains.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ControllerSpec {
    /// tau = tau0(t) only.
    Feedforward {
        /// Name used in outputs.
        name: String,
    },
    /// tau = tau0(t) - Kp dq - Kd dqd.
    Pd {
        /// Name used in outputs.
        name: String,
        /// Proportional gains per joint (N m / rad).
        kp: Vec<f64>,
        /// Derivative gains per joint (N m s / rad).
        kd: Vec<f64>,
    },
    /// tau = ID(q, qd, qdd0 - Kd dqd - Kp dq) with Kp = wn^2, Kd = 2 zeta wn.
    ComputedTorque {
        /// Name used in outputs.
        name: String,
        /// Natural frequency per joint (rad/s).
        omega: Vec<f64>,
        /// Damping ratio per joint.
        zeta: Vec<f64>,
    },
    /// tau = tau0(t) - K1(t) dx - K2(t) dpsi (eq. 38, 41).
    Optimal {
        /// Name used in outputs.
        name: String,
    },
    /// Receding-horizon box-DDP within the torque limits, with a disturbance estimate
    /// (`crates/sim/src/controller/mpc.rs`; issue 26).
    Mpc {
        /// Name used in outputs.
        name: String,
        /// Knots of the receding horizon.
        #[serde(default = "mpc_horizon")]
        horizon: usize,
        /// Period of the plan's knots and of the re-solves, s.
        #[serde(default = "mpc_knot_dt")]
        knot_dt: f64,
        /// DDP iterations per warm re-solve.
        #[serde(default = "mpc_max_iter")]
        max_iter: usize,
        /// Time constant of the disturbance estimate, s (0: none).
        #[serde(default = "mpc_observer_tc")]
        observer_tc: f64,
        /// Terminal weight of the horizon, a multiple of Q.
        #[serde(default = "one")]
        terminal_scale: f64,
        /// Multiplier of Q on the knots at and after tf.
        #[serde(default = "mpc_final_weight")]
        final_weight: f64,
        /// State weights (2n).
        q_diag: Vec<f64>,
        /// Torque weights (n).
        r_diag: Vec<f64>,
        /// Plan with the robot's friction (viscous and Coulomb, the coefficients of a
        /// `friction = true` plant), the Coulomb step smoothed to `tanh(qd / friction_eps)` so
        /// that the plan's derivatives see it. Default false: plan on the control model.
        #[serde(default)]
        plan_friction: bool,
        /// Velocity scale of the smoothed Coulomb friction of the plan, rad/s. Its slope
        /// `Fc / eps` acts as a damping the plan's explicit Euler step must resolve:
        /// `knot_dt Fc / (eps M)` well below 1 (the PUMA-560 at 10 ms: eps = 0.05 made the
        /// plan's rollouts unstable, the default 0.5 does not).
        #[serde(default = "mpc_friction_eps")]
        friction_eps: f64,
        /// Keep the plan inside the model's joint position and velocity limits (where
        /// finite), shrunk by `limit_margin`, by an exterior penalty of weight `limit_weight`
        /// (`ocp::TrackingCost::set_state_limits`). Default false.
        #[serde(default)]
        state_limits: bool,
        /// Weight of the state-limit penalty (per unit of time, like Q).
        #[serde(default = "mpc_limit_weight")]
        limit_weight: f64,
        /// Margin inside the limits the plan aims at (rad, rad/s).
        #[serde(default = "mpc_limit_margin")]
        limit_margin: f64,
    },
}

fn mpc_friction_eps() -> f64 {
    0.5
}
fn mpc_limit_weight() -> f64 {
    1e6
}
fn mpc_limit_margin() -> f64 {
    0.01
}

fn mpc_horizon() -> usize {
    50
}
fn mpc_knot_dt() -> f64 {
    0.01
}
fn mpc_max_iter() -> usize {
    2
}
fn mpc_observer_tc() -> f64 {
    0.02
}
fn mpc_final_weight() -> f64 {
    1e4
}

impl ControllerSpec {
    /// The controller's name.
    pub fn name(&self) -> &str {
        match self {
            ControllerSpec::Feedforward { name }
            | ControllerSpec::Pd { name, .. }
            | ControllerSpec::ComputedTorque { name, .. }
            | ControllerSpec::Optimal { name }
            | ControllerSpec::Mpc { name, .. } => name,
        }
    }
}

impl Scenario {
    /// Parses TOML text; unknown keys and wrong types are errors naming the key.
    pub fn from_toml(text: &str) -> Result<Self> {
        toml::from_str(text).map_err(|e| toml_error(text, &e))
    }

    /// The built-in paper scenario.
    pub fn builtin() -> Result<Self> {
        Self::from_toml(BUILTIN_PAPER)
    }

    /// Reads and parses a scenario file; a relative URDF path in `robot.name` is taken relative
    /// to the file's folder, so the scenario runs from any working directory.
    /// A file that cannot be read, or is larger than the [`Limits`] allow, is an input error
    /// naming the key `scenario`.
    pub fn from_file(path: &std::path::Path) -> Result<Self> {
        let text = Limits::from_env()?.read_input("scenario", path)?;
        let mut s = Self::from_toml(&text).map_err(|e| match e {
            SimError::Parse { place, message, .. } => SimError::Parse {
                file: Some(path.display().to_string()),
                place,
                message,
            },
            e => e,
        })?;
        let folder = path.parent().unwrap_or(std::path::Path::new(""));
        s.robot.name = s.robot.resolved_name(folder);
        Ok(s)
    }

    /// Checks everything that does not need the robot model, given its number of joints `n`,
    /// and its joint position limits `(min, max)` per joint.
    pub fn validate(&self, n: usize, position_limits: &[(f64, f64)]) -> Result<()> {
        let tr = &self.trajectory;
        positive("trajectory.tf", tr.tf)?;
        check_config("trajectory.q0", &tr.q0, n, position_limits)?;
        check_config("trajectory.qf", &tr.qf, n, position_limits)?;
        let mut last = 0.0;
        for (k, v) in tr.vias.iter().enumerate() {
            let key = format!("trajectory.vias[{k}]");
            check_config(&format!("{key}.q"), &v.q, n, position_limits)?;
            if !v.t.is_finite() {
                return Err(SimError::invalid(
                    format!("{key}.t"),
                    format!("must be finite, got {}", v.t),
                ));
            }
            if !(v.t > last && v.t < tr.tf) {
                return Err(SimError::invalid(
                    format!("{key}.t"),
                    format!("must lie in ({last}, {}) and increase, got {}", tr.tf, v.t),
                ));
            }
            last = v.t;
        }
        let tm = &self.timing;
        positive("timing.rate_hz", tm.rate_hz)?;
        let ticks = tr.tf * tm.rate_hz;
        // Before the whole-number test and any cast: 1e300 ticks would overflow a count.
        Limits::from_env()?.check_knots("timing.rate_hz", ticks)?;
        if (ticks - ticks.round()).abs() > 1e-6 * ticks.max(1.0) || ticks.round() < 2.0 {
            return Err(SimError::invalid(
                "timing.rate_hz",
                format!("tf * rate_hz must be a whole number >= 2, got {ticks}"),
            ));
        }
        if tm.substeps == 0 || tm.substeps > 1000 {
            return Err(SimError::invalid("timing.substeps", "must be in 1..=1000"));
        }
        if tm.smooth_substeps == 0 || tm.smooth_substeps > 1000 {
            return Err(SimError::invalid(
                "timing.smooth_substeps",
                "must be in 1..=1000",
            ));
        }
        self.cost_q(n)?;
        self.cost_r(n)?;
        self.phi(n)?;
        let d = &self.disturbances;
        check_len("disturbances.direction", &d.direction, n)?;
        if d.magnitudes.is_empty() {
            return Err(SimError::invalid("disturbances.magnitudes", "is empty"));
        }
        for (k, &m) in d.magnitudes.iter().enumerate() {
            let key = format!("disturbances.magnitudes[{k}]");
            non_negative(&key, m)?;
            // Each magnitude names its runs' output files: a repeat would overwrite them.
            if let Some(first) = d.magnitudes[..k].iter().position(|&o| o == m) {
                return Err(SimError::invalid(
                    key,
                    format!("{m} repeats disturbances.magnitudes[{first}]"),
                ));
            }
        }
        if let Some(m) = d.plot_magnitude
            && !d.magnitudes.contains(&m)
        {
            return Err(SimError::invalid(
                "disturbances.plot_magnitude",
                format!("{m} is not one of the magnitudes"),
            ));
        }
        if self.plants.is_empty() {
            return Err(SimError::invalid("plants", "no plant given"));
        }
        for (k, p) in self.plants.iter().enumerate() {
            let key = format!("plants[{k}]");
            positive(&format!("{key}.mass_scale"), p.mass_scale)?;
            non_negative(&format!("{key}.payload_mass"), p.payload_mass)?;
            check_len(&format!("{key}.payload_com"), &p.payload_com, 3)?;
            for (f, v) in [("viscous", &p.viscous), ("coulomb", &p.coulomb)] {
                if let Some(v) = v {
                    check_nonneg(&format!("{key}.{f}"), v, n)?;
                }
            }
            for (f, v) in [("noise_q", p.noise_q), ("noise_qd", p.noise_qd)] {
                non_negative(&format!("{key}.{f}"), v)?;
            }
        }
        if let Some(pp) = &d.plot_plant
            && !self.plants.iter().any(|p| &p.name == pp)
        {
            return Err(SimError::invalid(
                "disturbances.plot_plant",
                format!("no plant named {pp:?}"),
            ));
        }
        unique("plants", self.plants.iter().map(|p| p.name.as_str()))?;
        if self.controllers.is_empty() {
            return Err(SimError::invalid("controllers", "no controller given"));
        }
        unique("controllers", self.controllers.iter().map(|c| c.name()))?;
        for (k, c) in self.controllers.iter().enumerate() {
            let key = format!("controllers[{k}]");
            match c {
                ControllerSpec::Pd { kp, kd, .. } => {
                    check_nonneg(&format!("{key}.kp"), kp, n)?;
                    check_nonneg(&format!("{key}.kd"), kd, n)?;
                }
                ControllerSpec::ComputedTorque { omega, zeta, .. } => {
                    check_nonneg(&format!("{key}.omega"), omega, n)?;
                    check_nonneg(&format!("{key}.zeta"), zeta, n)?;
                }
                ControllerSpec::Mpc {
                    q_diag,
                    r_diag,
                    knot_dt,
                    horizon,
                    friction_eps,
                    limit_weight,
                    limit_margin,
                    ..
                } => {
                    for (what, v) in [
                        ("limit_weight", limit_weight),
                        ("limit_margin", limit_margin),
                    ] {
                        if !(v.is_finite() && *v >= 0.0) {
                            return Err(SimError::invalid(
                                format!("{key}.{what}"),
                                format!("must be finite and >= 0, got {v}"),
                            ));
                        }
                    }
                    check_nonneg(&format!("{key}.q_diag"), q_diag, 2 * n)?;
                    check_nonneg(&format!("{key}.r_diag"), r_diag, n)?;
                    if !(friction_eps.is_finite() && *friction_eps > 0.0) {
                        return Err(SimError::invalid(
                            format!("{key}.friction_eps"),
                            format!("must be finite and > 0, got {friction_eps}"),
                        ));
                    }
                    if !(knot_dt.is_finite() && *knot_dt > 0.0) {
                        return Err(SimError::invalid(
                            format!("{key}.knot_dt"),
                            format!("must be finite and > 0, got {knot_dt}"),
                        ));
                    }
                    if *horizon == 0 || *horizon > 100_000 {
                        return Err(SimError::invalid(
                            format!("{key}.horizon"),
                            format!("must be in 1..=100000, got {horizon}"),
                        ));
                    }
                }
                ControllerSpec::Feedforward { .. } | ControllerSpec::Optimal { .. } => {}
            }
        }
        Ok(())
    }

    /// Number of controller periods over [0, tf].
    pub fn ticks(&self) -> usize {
        (self.trajectory.tf * self.timing.rate_hz).round() as usize
    }

    /// Q as a dense row-major 2n x 2n matrix (validated: symmetric, PSD diagonal entries).
    pub fn cost_q(&self, n: usize) -> Result<Vec<Vec<f64>>> {
        let c = &self.cost;
        let q = dense_weight(
            "cost.q_diag",
            "cost.q_full",
            &c.q_diag,
            &c.q_full,
            2 * n,
            true,
        )?
        .ok_or_else(|| SimError::invalid("cost.q_diag", "Q is required (q_diag or q_full)"))?;
        Ok(q)
    }

    /// R as a dense row-major n x n matrix (validated: symmetric positive definite).
    pub fn cost_r(&self, n: usize) -> Result<Vec<Vec<f64>>> {
        let c = &self.cost;
        let r = dense_weight("cost.r_diag", "cost.r_full", &c.r_diag, &c.r_full, n, false)?
            .ok_or_else(|| SimError::invalid("cost.r_diag", "R is required (r_diag or r_full)"))?;
        let key = if c.r_full.is_some() {
            "cost.r_full"
        } else {
            "cost.r_diag"
        };
        if !cholesky_ok(&r) {
            return Err(SimError::invalid(key, "R is not positive definite"));
        }
        Ok(r)
    }

    /// The library's gain problem of this scenario's cost along `nominal` with the control
    /// model `model` and the program's default options ([`crate::gains::GainOptions::for_method`]).
    pub fn gain_problem<'a>(
        &self,
        model: &'a Model,
        nominal: &'a Nominal,
        method: SweepMethod,
    ) -> Result<GainProblem<'a>> {
        let n = nominal.n;
        let dense = |a: Vec<Vec<f64>>| DMatrix::from_fn(a.len(), a.len(), |i, j| a[i][j]);
        GainProblem::new(
            model,
            nominal,
            TrackingCost {
                q: dense(self.cost_q(n)?),
                r: dense(self.cost_r(n)?),
            },
            TerminalCost {
                h: dense(self.phi(n)?),
                constraint: self.cost.terminal_constraint,
            },
            method,
        )
    }

    /// Terminal weight H of phi (2n x 2n), zero if not given.
    pub fn phi(&self, n: usize) -> Result<Vec<Vec<f64>>> {
        Ok(
            dense_weight("cost.phi_diag", "", &self.cost.phi_diag, &None, 2 * n, true)?
                .unwrap_or_else(|| vec![vec![0.0; 2 * n]; 2 * n]),
        )
    }
}

/// The parser's error with its place (line, column, the text there), one line (its own rendering
/// quotes the source over several lines).
fn toml_error(text: &str, e: &toml::de::Error) -> SimError {
    let message = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
    let place = e.span().map(|span| {
        let before = &text.as_bytes()[..span.start.min(text.len())];
        let line = before.iter().filter(|&&c| c == b'\n').count() + 1;
        let column = before.iter().rev().take_while(|&&c| c != b'\n').count() + 1;
        // The text at the span names the key or value when the message does not.
        let at: String = text
            .get(span.clone())
            .unwrap_or("")
            .lines()
            .next()
            .unwrap_or("")
            .trim()
            .chars()
            .take(40)
            .collect();
        TextPlace {
            line,
            column,
            at: (!at.is_empty() && !message.contains(&at)).then_some(at),
        }
    });
    SimError::Parse {
        file: None,
        place,
        message,
    }
}

/// A finite number > 0; NaN and infinity are told apart from a bad sign.
fn positive(key: &str, v: f64) -> Result<()> {
    if !v.is_finite() {
        return Err(SimError::invalid(key, format!("must be finite, got {v}")));
    }
    if v <= 0.0 {
        return Err(SimError::invalid(key, format!("must be > 0, got {v}")));
    }
    Ok(())
}

/// A finite number >= 0.
fn non_negative(key: &str, v: f64) -> Result<()> {
    if !v.is_finite() {
        return Err(SimError::invalid(key, format!("must be finite, got {v}")));
    }
    if v < 0.0 {
        return Err(SimError::invalid(key, format!("must be >= 0, got {v}")));
    }
    Ok(())
}

fn check_len(key: &str, v: &[f64], n: usize) -> Result<()> {
    if v.len() != n {
        return Err(SimError::invalid(
            key,
            format!("expected {n} values, got {}", v.len()),
        ));
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(SimError::invalid(
            format!("{key}[{i}]"),
            format!("must be finite, got {}", v[i]),
        ));
    }
    Ok(())
}

fn check_nonneg(key: &str, v: &[f64], n: usize) -> Result<()> {
    check_len(key, v, n)?;
    if let Some(i) = v.iter().position(|x| *x < 0.0) {
        return Err(SimError::invalid(format!("{key}[{i}]"), "must be >= 0"));
    }
    Ok(())
}

fn check_config(key: &str, q: &[f64], n: usize, limits: &[(f64, f64)]) -> Result<()> {
    check_len(key, q, n)?;
    for (i, (&v, &(lo, hi))) in q.iter().zip(limits).enumerate() {
        if v < lo || v > hi {
            return Err(SimError::invalid(
                format!("{key}[{i}]"),
                format!("{v} rad is outside the joint {} limits [{lo}, {hi}]", i + 1),
            ));
        }
    }
    Ok(())
}

fn unique<'a>(key: &str, names: impl Iterator<Item = &'a str>) -> Result<()> {
    let mut seen = std::collections::BTreeSet::new();
    for (k, name) in names.enumerate() {
        if !seen.insert(name) {
            return Err(SimError::invalid(
                format!("{key}[{k}].name"),
                format!("duplicate name {name:?}"),
            ));
        }
    }
    Ok(())
}

/// A weight matrix from its diagonal or full form; `psd` allows zero eigenvalues.
fn dense_weight(
    diag_key: &str,
    full_key: &str,
    diag: &Option<Vec<f64>>,
    full: &Option<Vec<Vec<f64>>>,
    n: usize,
    psd: bool,
) -> Result<Option<Vec<Vec<f64>>>> {
    match (diag, full) {
        (Some(_), Some(_)) => Err(SimError::invalid(
            full_key,
            format!("give either {diag_key} or {full_key}, not both"),
        )),
        (Some(d), None) => {
            check_len(diag_key, d, n)?;
            if let Some(i) = d
                .iter()
                .position(|x| if psd { *x < 0.0 } else { *x <= 0.0 })
            {
                return Err(SimError::invalid(
                    format!("{diag_key}[{i}]"),
                    if psd { "must be >= 0" } else { "must be > 0" },
                ));
            }
            let mut m = vec![vec![0.0; n]; n];
            for i in 0..n {
                m[i][i] = d[i];
            }
            Ok(Some(m))
        }
        (None, Some(m)) => {
            if m.len() != n {
                return Err(SimError::invalid(
                    full_key,
                    format!("expected {n} rows, got {}", m.len()),
                ));
            }
            for (i, row) in m.iter().enumerate() {
                check_len(&format!("{full_key}[{i}]"), row, n)?;
            }
            for i in 0..n {
                for j in 0..i {
                    let (a, b) = (m[i][j], m[j][i]);
                    if (a - b).abs() > 1e-12 * a.abs().max(b.abs()).max(1.0) {
                        return Err(SimError::invalid(
                            format!("{full_key}[{i}][{j}]"),
                            "matrix is not symmetric",
                        ));
                    }
                }
            }
            if psd {
                // Positive semidefinite: Cholesky of Q + eps I.
                let mut shifted = m.clone();
                let scale = (0..n).map(|i| m[i][i].abs()).fold(1e-300, f64::max);
                for (i, row) in shifted.iter_mut().enumerate() {
                    row[i] += 1e-12 * scale;
                }
                if !cholesky_ok(&shifted) {
                    return Err(SimError::invalid(
                        full_key,
                        "matrix is not positive semidefinite",
                    ));
                }
            }
            Ok(Some(m.clone()))
        }
        (None, None) => Ok(None),
    }
}

/// Whether a symmetric matrix is positive definite (Cholesky succeeds).
pub fn cholesky_ok(a: &[Vec<f64>]) -> bool {
    let n = a.len();
    let mut l = vec![vec![0.0; n]; n];
    for j in 0..n {
        let mut d = a[j][j];
        for k in 0..j {
            d -= l[j][k] * l[j][k];
        }
        if d.is_nan() || d <= 0.0 || !d.is_finite() {
            return false;
        }
        l[j][j] = d.sqrt();
        for i in j + 1..n {
            let mut s = a[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            l[i][j] = s / l[j][j];
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> Vec<(f64, f64)> {
        vec![(-4.0, 4.0); 6]
    }

    fn err_key(text: &str) -> String {
        let s = Scenario::from_toml(text).unwrap();
        match s.validate(6, &limits()).unwrap_err() {
            SimError::Invalid { key, .. } => key,
            e => panic!("unexpected error {e}"),
        }
    }

    #[test]
    fn builtin_parses_and_validates() {
        let s = Scenario::builtin().unwrap();
        s.validate(6, &limits()).unwrap();
        assert_eq!(s.ticks(), 2000);
        assert_eq!((s.timing.substeps, s.timing.smooth_substeps), (10, 2));
        assert_eq!(s.disturbances.magnitudes, vec![0.05, 0.1, 0.2, 0.4]);
        assert_eq!(s.controllers.len(), 5);
        assert_eq!(s.cost_r(6).unwrap()[3][3], 0.37);
    }

    #[test]
    fn unknown_key_is_named() {
        let text = BUILTIN_PAPER.replace("rate_hz =", "rate_hzz =");
        let e = Scenario::from_toml(&text).unwrap_err().to_string();
        assert!(e.contains("rate_hzz"), "{e}");
        let text = BUILTIN_PAPER.replace("[timing]", "[timing]\nbogus = 1");
        let e = Scenario::from_toml(&text).unwrap_err().to_string();
        assert!(e.contains("bogus"), "{e}");
    }

    #[test]
    fn validation_errors_name_the_key() {
        let r = BUILTIN_PAPER.replace("r_diag = [0.1,", "r_diag = [-0.1,");
        assert_eq!(err_key(&r), "cost.r_diag[0]");
        let tf = BUILTIN_PAPER.replace("tf = 2.0", "tf = -1.0");
        assert_eq!(err_key(&tf), "trajectory.tf");
        let len = BUILTIN_PAPER.replace("r_diag = [0.1,", "r_diag = [");
        assert_eq!(err_key(&len), "cost.r_diag");
        let coarse = BUILTIN_PAPER.replace("smooth_substeps = 2", "smooth_substeps = 0");
        assert_eq!(err_key(&coarse), "timing.smooth_substeps");
        let s = Scenario::builtin().unwrap();
        let tight = vec![(-0.1, 0.1); 6];
        match s.validate(6, &tight).unwrap_err() {
            SimError::Invalid { key, .. } => assert_eq!(key, "trajectory.q0[1]"),
            e => panic!("{e}"),
        }
    }

    #[test]
    fn non_pd_full_r_is_rejected() {
        let mut s = Scenario::builtin().unwrap();
        s.cost.r_diag = None;
        let mut r = vec![vec![0.0; 6]; 6];
        for i in 0..6 {
            r[i][i] = 1.0;
        }
        r[0][1] = 2.0;
        r[1][0] = 2.0;
        s.cost.r_full = Some(r);
        match s.validate(6, &limits()).unwrap_err() {
            SimError::Invalid { key, message } => {
                assert_eq!(key, "cost.r_full");
                assert!(message.contains("positive definite"));
            }
            e => panic!("{e}"),
        }
    }

    #[test]
    fn controller_kinds_parse() {
        let s = Scenario::builtin().unwrap();
        assert!(matches!(
            s.controllers[0],
            ControllerSpec::Feedforward { .. }
        ));
        let bad = BUILTIN_PAPER.replace("kind = \"optimal\"", "kind = \"optimal\"\nkp = [1.0]");
        assert!(Scenario::from_toml(&bad).is_err());
    }
}
