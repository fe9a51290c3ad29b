//! Typed errors of the simulation crate and the exit codes of the `dualtrack` program.
//!
//! Every variant carries what it concerns as fields (the key, the point, the joint, the time,
//! the typed error of the crate below) and prints as one line naming it.

use std::fmt;

use dynamics::DynamicsError;
use thiserror::Error;

/// Every failure the simulation crate reports. Nothing in this crate panics on bad input.
#[derive(Debug, Error)]
pub enum SimError {
    /// A scenario file (or any user input) is invalid; `key` names the offending key.
    #[error("invalid input at `{key}`: {message}")]
    Invalid {
        /// Dotted path of the key, e.g. `cost.r_diag` or `points[3].qd`.
        key: String,
        /// What is wrong with it.
        message: String,
    },
    /// The TOML text could not be parsed into a scenario (syntax, unknown key, wrong type).
    #[error("cannot parse scenario: {}", parse_message(.file.as_deref(), .place.as_ref(), .message))]
    Parse {
        /// The scenario file, when the text came from one.
        file: Option<String>,
        /// Where in the text, when the parser knows.
        place: Option<TextPlace>,
        /// The parser's message (one line).
        message: String,
    },
    /// A trajectory was asked for with inconsistent data.
    #[error("trajectory: {0}")]
    Trajectory(#[from] TrajectoryError),
    /// The closed-loop simulation diverged.
    #[error("{}", diverged_message(.t, .joint, .what, None))]
    Diverged {
        /// Simulation time at which the state became non-finite or huge.
        t: f64,
        /// Joint index (1-based, as in the paper).
        joint: usize,
        /// What was wrong.
        what: DivergenceKind,
    },
    /// The dynamics failed in a step of the closed loop (a singular mass matrix, a non-finite
    /// acceleration): the simulation cannot go on from time `t`.
    #[error("dynamics at t = {t:.6} s: {}", Named(.source, .joint.as_deref()))]
    StepFailed {
        /// Start of the failing step, s.
        t: f64,
        /// The model's name of the joint the error concerns, if it concerns one.
        joint: Option<String>,
        /// The dynamics error.
        source: DynamicsError,
    },
    /// The first solve of a model-predictive controller failed: without a plan there is
    /// nothing to apply (later failed re-solves keep the previous plan).
    #[error("dynamics at t = {t:.6} s: first MPC solve: {source}")]
    MpcFailed {
        /// Time of the solve, s.
        t: f64,
        /// The solver's error.
        source: ocp::OcpError,
    },
    /// A dynamics error of a model, its joint named as in the model.
    #[error("dynamics: {}", Named(.source, .joint.as_deref()))]
    Dynamics {
        /// The model's name of the joint the error concerns, if it concerns one.
        joint: Option<String>,
        /// The dynamics error.
        source: DynamicsError,
    },
    /// A dynamics evaluation along the nominal trajectory failed at time `t`.
    #[error("dynamics: {evaluation} at t = {t}: {source}")]
    DynamicsAt {
        /// What was being evaluated.
        evaluation: Evaluation,
        /// Time of the nominal, s.
        t: f64,
        /// The dynamics error.
        source: DynamicsError,
    },
    /// The nominal torque (inverse dynamics along the trajectory) is not finite.
    #[error("dynamics: non-finite nominal torque at t = {t}, joint {joint}")]
    NonFiniteNominal {
        /// Time of the knot, s.
        t: f64,
        /// Joint index (1-based).
        joint: usize,
    },
    /// The zero-order-hold discretization of the linearization at a knot is not finite.
    #[error("dynamics: the zero-order-hold discretization at t = {t} s is not finite")]
    NonFiniteDiscretization {
        /// Time of the knot, s.
        t: f64,
    },
    /// A worker thread panicked (a bug; reported rather than propagated).
    #[error("{what} panicked")]
    Panicked {
        /// Which thread, e.g. "a knot linearization thread".
        what: &'static str,
    },
    /// An optimal controller was asked for without its gains.
    #[error("controller `{controller}`: optimal gains were not computed")]
    GainsMissing {
        /// The controller's name.
        controller: String,
    },
    /// A failure of the optimal-gain computation, naming the scenario keys it comes from.
    #[error("optimal gains (cost.method = {method}, from the cost and trajectory keys): {source}")]
    InGains {
        /// The sweep method, as the scenario spells it.
        method: String,
        /// The failure.
        source: Box<SimError>,
    },
    /// A failure of one closed-loop run, naming its controller, plant and disturbance.
    #[error("{}", in_run_message(.source, .controller, .plant, .d))]
    InRun {
        /// The controller's name.
        controller: String,
        /// The plant's name.
        plant: String,
        /// The disturbance scale of the run.
        d: f64,
        /// The failure.
        source: Box<SimError>,
    },
    /// The dynamics library's error as it reported it.
    #[error("dynamics: {0}")]
    DynamicsError(#[from] DynamicsError),
    /// The sweep library's error as it reported it.
    #[error("sweep: {0}")]
    SweepError(#[from] sweep::SweepError),
    /// The box-DDP solver's error as it reported it (outside the first MPC solve).
    #[error("solver: {0}")]
    Solver(#[from] ocp::OcpError),
    /// A robot model that cannot be built (an invalid parameter, a URDF that cannot be read).
    #[error("{0}")]
    Model(#[from] dynamics::ModelError),
    /// A dimension mismatch between buffers.
    #[error("dimension mismatch for {what}: expected {expected}, got {got}")]
    Dimension {
        /// Which buffer.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
}

/// What diverged in a closed-loop run (the state is checked at every step end, the torque at
/// every controller tick).
#[derive(Debug, Clone, PartialEq)]
pub enum DivergenceKind {
    /// A position that is not finite.
    NonFinitePosition {
        /// The position, rad.
        value: f64,
    },
    /// A position beyond the loop's bound (`LoopOptions::max_position`).
    HugePosition {
        /// The position, rad.
        value: f64,
    },
    /// A velocity that is not finite.
    NonFiniteVelocity {
        /// The velocity, rad/s.
        value: f64,
    },
    /// A velocity beyond the loop's bound (`LoopOptions::max_velocity`).
    HugeVelocity {
        /// The velocity, rad/s.
        value: f64,
    },
    /// The controller's torque is not finite.
    NonFiniteTorque {
        /// The controller's name.
        controller: String,
    },
}

impl DivergenceKind {
    /// A state coordinate `value` out of bounds: a position or a velocity, non-finite or huge.
    pub fn of_state(position: bool, value: f64) -> Self {
        match (position, value.is_finite()) {
            (true, false) => DivergenceKind::NonFinitePosition { value },
            (true, true) => DivergenceKind::HugePosition { value },
            (false, false) => DivergenceKind::NonFiniteVelocity { value },
            (false, true) => DivergenceKind::HugeVelocity { value },
        }
    }
}

impl fmt::Display for DivergenceKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DivergenceKind::NonFinitePosition { value } => {
                write!(f, "non-finite position = {value}")
            }
            DivergenceKind::HugePosition { value } => write!(f, "huge position = {value}"),
            DivergenceKind::NonFiniteVelocity { value } => {
                write!(f, "non-finite velocity = {value}")
            }
            DivergenceKind::HugeVelocity { value } => write!(f, "huge velocity = {value}"),
            DivergenceKind::NonFiniteTorque { controller } => {
                write!(f, "controller {controller} gave a non-finite torque")
            }
        }
    }
}

/// [`SimError::Diverged`]'s message; the run it happened in, when known, inside the
/// parenthesis that says what diverged.
fn diverged_message(t: &f64, joint: &usize, what: &DivergenceKind, run: Option<&str>) -> String {
    match run {
        Some(run) => format!("simulation diverged at t = {t:.6} s, joint {joint} ({what}; {run})"),
        None => format!("simulation diverged at t = {t:.6} s, joint {joint} ({what})"),
    }
}

/// [`SimError::InRun`]'s message: the failure, then the run.
fn in_run_message(source: &SimError, controller: &str, plant: &str, d: &f64) -> String {
    let run = format!("controller `{controller}`, plant `{plant}`, d = {d}");
    match source {
        SimError::Diverged { t, joint, what } => diverged_message(t, joint, what, Some(&run)),
        e => format!("{e}; {run}"),
    }
}

/// An inconsistent trajectory description.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TrajectoryError {
    /// The two end points of a segment have different lengths (or none).
    #[error("end points have lengths {start} and {end}")]
    EndLengths {
        /// Length of the start point.
        start: usize,
        /// Length of the end point.
        end: usize,
    },
    /// A segment's duration is not a finite positive number.
    #[error("duration must be finite and > 0, got {duration}")]
    Duration {
        /// The duration, s.
        duration: f64,
    },
    /// An end point has a non-finite coordinate.
    #[error("{end} point, joint {joint}: non-finite position {value}")]
    NonFinitePoint {
        /// `start` or `end`.
        end: &'static str,
        /// Joint index (1-based).
        joint: usize,
        /// The value.
        value: f64,
    },
    /// Fewer than two points, or not one time per point.
    #[error("need at least two points with one time each, got {points} points and {times} times")]
    TooFewPoints {
        /// Number of points.
        points: usize,
        /// Number of times.
        times: usize,
    },
    /// The first point's time is not 0.
    #[error("the first time must be 0, got {t}")]
    FirstTime {
        /// `times[0]`, s.
        t: f64,
    },
    /// The times do not increase strictly at `point`.
    #[error("times must increase strictly: t[{point}] = {t} after t[{}] = {previous}", .point - 1)]
    NotIncreasing {
        /// Index of the point (0-based, >= 1).
        point: usize,
        /// Its time, s.
        t: f64,
        /// The time of the point before it, s.
        previous: f64,
    },
}

/// What a dynamics evaluation along the nominal was computing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Evaluation {
    /// The state-space matrices `F`, `G` (eq. 10-13).
    StateSpace,
    /// The costate-weighted Hessian of the state equation (eq. 24).
    CostateHessian,
    /// The linearization `A`, `B`, `C` (eq. 3-7) of the sampled-loop check.
    Linearization,
}

impl fmt::Display for Evaluation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Evaluation::StateSpace => "state space",
            Evaluation::CostateHessian => "costate Hessian",
            Evaluation::Linearization => "linearization",
        })
    }
}

/// A place in a text: line and column (1-based) and the text there (a key or value).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TextPlace {
    /// Line, 1-based.
    pub line: usize,
    /// Column, 1-based.
    pub column: usize,
    /// The start of the text at that place, when the message does not already quote it.
    pub at: Option<String>,
}

fn parse_message(file: Option<&str>, place: Option<&TextPlace>, message: &str) -> String {
    let mut s = String::new();
    if let Some(file) = file {
        s.push_str(file);
        s.push_str(": ");
    }
    if let Some(p) = place {
        s.push_str(&format!("line {}, column {}", p.line, p.column));
        if let Some(at) = &p.at {
            s.push_str(&format!(", at `{at}`"));
        }
        s.push_str(": ");
    }
    s.push_str(message);
    s
}

/// A dynamics error's message with the joint it concerns named as in the model (the error
/// itself carries a 0-based index).
struct Named<'a>(&'a DynamicsError, Option<&'a str>);

impl fmt::Display for Named<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let joint = |f: &mut fmt::Formatter<'_>, index: usize| match self.1 {
            Some(name) => write!(f, "`{name}`"),
            None => write!(f, "{}", index + 1),
        };
        match self.0 {
            DynamicsError::SingularMassMatrix { pivot, value } => {
                write!(
                    f,
                    "mass matrix is not positive definite: pivot {value:e} at joint "
                )?;
                joint(f, *pivot)
            }
            DynamicsError::NonFiniteInput { what, index } => {
                write!(f, "`{what}` of joint ")?;
                joint(f, *index)?;
                f.write_str(" is not finite")
            }
            e => write!(f, "{e}"),
        }
    }
}

/// `e`'s message with its joint named by `name` (see [`SimError::Dynamics`]).
pub fn describe_named(e: &DynamicsError, name: Option<&str>) -> String {
    Named(e, name).to_string()
}

/// The 0-based joint index a dynamics error concerns, if any.
pub fn joint_index(e: &DynamicsError) -> Option<usize> {
    match e {
        DynamicsError::SingularMassMatrix { pivot, .. } => Some(*pivot),
        DynamicsError::NonFiniteInput { index, .. } => Some(*index),
        _ => None,
    }
}

impl SimError {
    /// Shorthand for an [`SimError::Invalid`] error.
    pub fn invalid(key: impl Into<String>, message: impl Into<String>) -> Self {
        SimError::Invalid {
            key: key.into(),
            message: message.into(),
        }
    }

    /// Whether this is a failure of the computation (dynamics, sweep, a worker thread), as
    /// opposed to bad input: the failures the study wraps with the context they happened in
    /// ([`SimError::InGains`], [`SimError::InRun`]).
    pub fn is_computation(&self) -> bool {
        matches!(
            self,
            SimError::StepFailed { .. }
                | SimError::MpcFailed { .. }
                | SimError::Dynamics { .. }
                | SimError::DynamicsAt { .. }
                | SimError::NonFiniteNominal { .. }
                | SimError::NonFiniteDiscretization { .. }
                | SimError::Panicked { .. }
                | SimError::GainsMissing { .. }
                | SimError::DynamicsError(_)
                | SimError::SweepError(_)
                | SimError::Solver(_)
        )
    }

    /// The error itself, under the context variants ([`SimError::InGains`],
    /// [`SimError::InRun`]).
    pub fn root(&self) -> &SimError {
        match self {
            SimError::InGains { source, .. } | SimError::InRun { source, .. } => source.root(),
            e => e,
        }
    }

    /// Process exit code: 2 for bad user input (files that cannot be read, limits exceeded,
    /// output names that collide included), 1 for failures of the computation (the program's
    /// failed writes are its own errors, also 1).
    pub fn exit_code(&self) -> i32 {
        match self.root() {
            SimError::Invalid { .. }
            | SimError::Parse { .. }
            | SimError::Trajectory(_)
            | SimError::Model(_) => 2,
            _ => 1,
        }
    }
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, SimError>;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model_dynamics::ModelDynamics;
    use crate::robot::RobotDynamics;
    use crate::scenario::Scenario;
    use crate::trajectory::{Path, Quintic};

    /// Every message is one line.
    fn one_line(e: &SimError) -> String {
        let m = e.to_string();
        assert!(!m.contains('\n'), "{m:?}");
        m
    }

    #[test]
    fn trajectory_errors_name_the_point_and_joint() {
        let e = Path::through(&[vec![0.0], vec![1.0], vec![2.0]], &[0.0, 1.0, 1.0]).unwrap_err();
        assert!(
            matches!(
                e,
                SimError::Trajectory(TrajectoryError::NotIncreasing { point: 2, t, previous })
                    if t == 1.0 && previous == 1.0
            ),
            "{e:?}"
        );
        assert_eq!(
            one_line(&e),
            "trajectory: times must increase strictly: t[2] = 1 after t[1] = 1"
        );
        assert_eq!(e.exit_code(), 2);

        let e = Quintic::new(vec![0.0, 0.0], vec![1.0, f64::NAN], 1.0).unwrap_err();
        assert!(
            matches!(
                e,
                SimError::Trajectory(TrajectoryError::NonFinitePoint {
                    end: "end",
                    joint: 2,
                    ..
                })
            ),
            "{e:?}"
        );
        assert_eq!(
            one_line(&e),
            "trajectory: end point, joint 2: non-finite position NaN"
        );

        let e = Path::through(&[vec![0.0], vec![1.0]], &[0.5, 1.0]).unwrap_err();
        assert!(matches!(
            e,
            SimError::Trajectory(TrajectoryError::FirstTime { t: 0.5 })
        ));
    }

    #[test]
    fn parse_errors_carry_the_place_and_the_file() {
        let text = "[robot]\nname = \"puma560\"\nno_such_key = 1\n";
        let e = Scenario::from_toml(text).unwrap_err();
        match &e {
            SimError::Parse {
                file: None,
                place: Some(p),
                message,
            } => {
                assert_eq!(p.line, 3, "{e}");
                assert!(message.contains("no_such_key"), "{e}");
            }
            e => panic!("{e:?}"),
        }
        assert!(one_line(&e).starts_with("cannot parse scenario: line 3, column "));
        assert_eq!(e.exit_code(), 2);

        let path =
            std::env::temp_dir().join(format!("dualtrack-parse-{}.toml", std::process::id()));
        std::fs::write(&path, text).unwrap();
        let e = Scenario::from_file(&path).unwrap_err();
        let _ = std::fs::remove_file(&path);
        match &e {
            SimError::Parse {
                file: Some(f),
                place: Some(p),
                ..
            } => {
                assert_eq!(f, &path.display().to_string());
                assert_eq!(p.line, 3);
            }
            e => panic!("{e:?}"),
        }
        let m = one_line(&e);
        assert!(
            m.starts_with(&format!(
                "cannot parse scenario: {}: line 3",
                path.display()
            )),
            "{m}"
        );
    }

    #[test]
    fn dynamics_errors_name_the_joint_as_the_model_does() {
        let model = puma560::model();
        let name = model.joint_names().nth(1).unwrap().to_owned();
        let mut plant = ModelDynamics::new(model);
        let q = [0.0; 6];
        let mut qd = [0.0; 6];
        qd[1] = f64::INFINITY;
        let mut tau = [0.0; 6];
        let e = plant
            .inverse_dynamics(&q, &qd, &[0.0; 6], &mut tau)
            .unwrap_err();
        match &e {
            SimError::Dynamics {
                joint: Some(j),
                source: DynamicsError::NonFiniteInput { index: 1, .. },
            } => assert_eq!(j, &name),
            e => panic!("{e:?}"),
        }
        assert!(
            one_line(&e).contains(&format!("of joint `{name}` is not finite")),
            "{e}"
        );
        assert_eq!(e.exit_code(), 1);
        assert!(e.is_computation());
    }

    #[test]
    fn context_variants_keep_the_error_and_its_exit_code() {
        let inner = SimError::NonFiniteNominal { t: 0.25, joint: 3 };
        let e = crate::study::in_sweep(inner, crate::gains::SweepMethod::Discrete);
        assert_eq!(
            one_line(&e),
            "optimal gains (cost.method = discrete, from the cost and trajectory keys): \
             dynamics: non-finite nominal torque at t = 0.25, joint 3"
        );
        assert!(matches!(
            e.root(),
            SimError::NonFiniteNominal { joint: 3, .. }
        ));
        assert_eq!(e.exit_code(), 1);

        let step = SimError::StepFailed {
            t: 0.5,
            joint: Some("shoulder".into()),
            source: DynamicsError::SingularMassMatrix {
                pivot: 1,
                value: -1.0,
            },
        };
        let e = crate::study::in_run(step, "optimal", "nominal", 0.1);
        assert_eq!(
            one_line(&e),
            "dynamics at t = 0.500000 s: mass matrix is not positive definite: pivot -1e0 at \
             joint `shoulder`; controller `optimal`, plant `nominal`, d = 0.1"
        );
        assert!(matches!(e, SimError::InRun { d: 0.1, .. }));
        // A divergence names the run where it says what diverged.
        let diverged = SimError::Diverged {
            t: 0.0,
            joint: 2,
            what: DivergenceKind::of_state(true, 1e9),
        };
        let e = crate::study::in_run(diverged, "pd", "nominal", 1e9);
        assert_eq!(
            one_line(&e),
            "simulation diverged at t = 0.000000 s, joint 2 (huge position = 1000000000; \
             controller `pd`, plant `nominal`, d = 1000000000)"
        );
        assert!(matches!(
            e.root(),
            SimError::Diverged {
                what: DivergenceKind::HugePosition { .. },
                ..
            }
        ));
        assert_eq!(e.exit_code(), 1);
        // Input errors are not wrapped: they already name their key.
        let e = crate::study::in_sweep(
            SimError::invalid("cost.r_diag", "bad"),
            crate::gains::SweepMethod::Continuous,
        );
        assert!(matches!(e, SimError::Invalid { .. }));
        assert_eq!(e.exit_code(), 2);
    }
}
