//! The gain computation as a library call on plain types: a [`GainProblem`] (control model,
//! nominal, running cost, terminal data, sweep method, options) and [`GainProblem::solve`],
//! which returns the [`GainSchedule`]. Nothing here knows about scenario files; the program
//! builds its problem from a scenario (`Scenario::gain_problem`).

use dynamics::Model;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use sweep::{GainSchedule, SweepOptions, Terminal};

use super::{StageSource, sweep_options};
use crate::error::{Result, SimError};
use crate::nominal::Nominal;

/// Sweep method for the optimal gains.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum SweepMethod {
    /// Continuous-time sweep (eq. 34-36) sampled at the controller ticks.
    #[default]
    Continuous,
    /// Discrete sweep of the zero-order-hold discretized system at the controller period.
    Discrete,
}

/// The running cost `L = 1/2 dx^T Q dx + 1/2 dtau^T R dtau` (eq. 42).
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingCost {
    /// `Q`, `2n x 2n`, symmetric positive semidefinite.
    pub q: DMatrix<f64>,
    /// `R`, `n x n`, symmetric positive definite.
    pub r: DMatrix<f64>,
}

/// The terminal data (eq. 43-44): the weight `H` of `phi = 1/2 dx^T H dx` and whether the
/// full-state constraint `psi = x(tf) - xf = 0` applies.
#[derive(Debug, Clone, PartialEq)]
pub struct TerminalCost {
    /// `H`, `2n x 2n`.
    pub h: DMatrix<f64>,
    /// The full-state terminal constraint.
    pub constraint: bool,
}

impl TerminalCost {
    /// The sweep's terminal data: `S_f = H`, and `psi_x = I` with the constraint.
    pub fn to_sweep(&self) -> Terminal {
        if self.constraint {
            Terminal::full_state(self.h.clone())
        } else {
            Terminal::free(self.h.clone())
        }
    }
}

/// How the sweep is carried out; the gains depend on `sweep` and `source` only, not on
/// `threads` (bit for bit).
#[derive(Debug, Clone)]
pub struct GainOptions {
    /// Integration substeps, terminal grading, backend, formulation.
    pub sweep: SweepOptions,
    /// Where the RK4 nodes between knots get their stage matrices.
    pub source: StageSource,
    /// Threads of the knot linearizations (at least one).
    pub threads: usize,
}

impl GainOptions {
    /// The program's defaults for `method`: [`sweep_options`], [`StageSource::CubicKnots`],
    /// [`super::DEFAULT_LINEARIZATION_THREADS`].
    pub fn for_method(method: SweepMethod) -> Self {
        Self {
            sweep: sweep_options(method),
            source: StageSource::CubicKnots,
            threads: super::DEFAULT_LINEARIZATION_THREADS,
        }
    }
}

/// One optimal-tracking gain problem along a tabulated nominal (paper sections 3-5).
#[derive(Debug, Clone)]
pub struct GainProblem<'a> {
    /// The control model the gains are computed with.
    pub model: &'a Model,
    /// The nominal trajectory and torques; its knots are the controller ticks.
    pub nominal: &'a Nominal,
    /// The running cost.
    pub cost: TrackingCost,
    /// The terminal weight and constraint.
    pub terminal: TerminalCost,
    /// Continuous or discrete sweep.
    pub method: SweepMethod,
    /// Integration and threading options.
    pub options: GainOptions,
}

impl<'a> GainProblem<'a> {
    /// A problem with [`GainOptions::for_method`]; the weights' shapes are checked against the
    /// model's degrees of freedom.
    pub fn new(
        model: &'a Model,
        nominal: &'a Nominal,
        cost: TrackingCost,
        terminal: TerminalCost,
        method: SweepMethod,
    ) -> Result<Self> {
        let problem = Self {
            model,
            nominal,
            cost,
            terminal,
            method,
            options: GainOptions::for_method(method),
        };
        problem.check()?;
        Ok(problem)
    }

    /// The shapes of the weights, the nominal's and the model's dimension, and finite weights.
    pub fn check(&self) -> Result<()> {
        let n = self.model.dof();
        if self.nominal.n != n {
            return Err(SimError::Dimension {
                what: "nominal joints",
                expected: n,
                got: self.nominal.n,
            });
        }
        let square = |what: &'static str, m: &DMatrix<f64>, size: usize| {
            if m.nrows() != size || m.ncols() != size {
                return Err(SimError::Dimension {
                    what,
                    expected: size,
                    got: if m.nrows() != size {
                        m.nrows()
                    } else {
                        m.ncols()
                    },
                });
            }
            if m.iter().any(|v| !v.is_finite()) {
                return Err(SimError::invalid(what, "non-finite weight"));
            }
            Ok(())
        };
        square("cost Q", &self.cost.q, 2 * n)?;
        square("cost R", &self.cost.r, n)?;
        square("terminal H", &self.terminal.h, 2 * n)
    }

    /// The gain schedule: K1, K2 at the knots, with the nominal `x0`, `tau0` filled in.
    pub fn solve(&self) -> Result<GainSchedule> {
        self.check()?;
        super::schedule(self, true)
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::DVector;

    use super::*;
    use crate::gains::tests::builtin_at_100_hz;

    fn diag(v: &Option<Vec<f64>>) -> DMatrix<f64> {
        DMatrix::from_diagonal(&DVector::from_vec(v.clone().unwrap()))
    }

    /// A problem written by hand from plain matrices gives the scenario's schedule, bit for
    /// bit, for both sweeps.
    #[test]
    fn a_hand_built_problem_gives_the_scenarios_gains() {
        let (s, robot, nominal) = builtin_at_100_hz();
        let n = nominal.n;
        for method in [SweepMethod::Continuous, SweepMethod::Discrete] {
            let problem = GainProblem::new(
                &robot.control,
                &nominal,
                TrackingCost {
                    q: diag(&s.cost.q_diag),
                    r: diag(&s.cost.r_diag),
                },
                TerminalCost {
                    h: DMatrix::zeros(2 * n, 2 * n),
                    constraint: true,
                },
                method,
            )
            .unwrap();
            let ours = problem.solve().unwrap();
            let theirs = crate::gains::gain_schedule(&robot.control, &s, &nominal, method).unwrap();
            assert_eq!(ours.k1, theirs.k1, "{method:?}");
            assert_eq!(ours.k2, theirs.k2, "{method:?}");
            assert_eq!(ours.x0, theirs.x0, "{method:?}");
        }
    }

    /// Weights of the wrong size or with a NaN are refused before any sweep.
    #[test]
    fn bad_weights_are_refused() {
        let (s, robot, nominal) = builtin_at_100_hz();
        let n = nominal.n;
        let cost = || TrackingCost {
            q: diag(&s.cost.q_diag),
            r: diag(&s.cost.r_diag),
        };
        let terminal = TerminalCost {
            h: DMatrix::zeros(2 * n, 2 * n),
            constraint: false,
        };
        let method = SweepMethod::Discrete;
        let mut short = cost();
        short.r = DMatrix::identity(n - 1, n - 1);
        let err = GainProblem::new(&robot.control, &nominal, short, terminal.clone(), method)
            .unwrap_err();
        assert_eq!(
            err.to_string(),
            format!("dimension mismatch for cost R: expected {n}, got {}", n - 1)
        );
        let mut nan = cost();
        nan.q[(0, 0)] = f64::NAN;
        let err = GainProblem::new(&robot.control, &nominal, nan, terminal, method).unwrap_err();
        assert_eq!(
            err.to_string(),
            "invalid input at `cost Q`: non-finite weight"
        );
    }
}
