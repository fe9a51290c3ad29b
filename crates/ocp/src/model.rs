//! The discrete-time dynamics the solver plans on: `x_{k+1} = f_k(x_k, u_k)` with its
//! Jacobians `f_x = df/dx`, `f_u = df/du` (row = output, column = input).

use crate::error::OcpError;
use nalgebra::DMatrix;

/// A discrete-time system over one period of the horizon. Implementations must not allocate
/// in [`step`](Self::step) or [`linearize`](Self::linearize): both run at every knot of every
/// iteration.
pub trait Dynamics {
    /// State dimension `nx`.
    fn nx(&self) -> usize;
    /// Control dimension `nu`.
    fn nu(&self) -> usize;
    /// `x_next = f_k(x, u)` for period `k` (time-varying systems read `k`).
    fn step(&mut self, k: usize, x: &[f64], u: &[f64], x_next: &mut [f64]) -> Result<(), OcpError>;
    /// `x_next = f_k(x, u)` and its Jacobians `fx` (`nx x nx`), `fu` (`nx x nu`).
    fn linearize(
        &mut self,
        k: usize,
        x: &[f64],
        u: &[f64],
        x_next: &mut [f64],
        fx: &mut DMatrix<f64>,
        fu: &mut DMatrix<f64>,
    ) -> Result<(), OcpError>;

    /// The second derivatives of the step contracted with a costate `p` (in the backward pass
    /// the value gradient `V_x'` of knot `k + 1`): `h_xx = Σ_i p_i ∂²f_i/∂x²` (`nx x nx`),
    /// `h_ux = Σ_i p_i ∂²f_i/∂u∂x` (`nu x nx`), `h_uu = Σ_i p_i ∂²f_i/∂u²` (`nu x nu`), what
    /// [`crate::Hessian::Exact`] adds to `Q_xx`, `Q_ux`, `Q_uu`. Systems without them return
    /// [`OcpError::Unsupported`] (the default), and only the Gauss-Newton pass can plan on them.
    fn second_order(
        &mut self,
        k: usize,
        x: &[f64],
        u: &[f64],
        p: &[f64],
        hxx: &mut DMatrix<f64>,
        hux: &mut DMatrix<f64>,
        huu: &mut DMatrix<f64>,
    ) -> Result<(), OcpError> {
        let _ = (k, x, u, p, hxx, hux, huu);
        Err(OcpError::Unsupported("second derivatives of the dynamics"))
    }
}

/// A linear time-invariant system `x_{k+1} = A x_k + B u_k` (tests, and the known-answer
/// cases: with a quadratic cost its optimum is the discrete Riccati / batch least-squares one).
#[derive(Debug, Clone)]
pub struct Linear {
    /// `A`, `nx x nx`.
    pub a: DMatrix<f64>,
    /// `B`, `nx x nu`.
    pub b: DMatrix<f64>,
}

impl Linear {
    /// Checks that `a` is square and `b` has as many rows.
    pub fn new(a: DMatrix<f64>, b: DMatrix<f64>) -> Result<Self, OcpError> {
        if a.nrows() != a.ncols() {
            return Err(OcpError::Dimension {
                what: "A columns",
                expected: a.nrows(),
                found: a.ncols(),
            });
        }
        if b.nrows() != a.nrows() {
            return Err(OcpError::Dimension {
                what: "B rows",
                expected: a.nrows(),
                found: b.nrows(),
            });
        }
        Ok(Self { a, b })
    }
}

impl Dynamics for Linear {
    fn nx(&self) -> usize {
        self.a.nrows()
    }
    fn nu(&self) -> usize {
        self.b.ncols()
    }
    fn step(
        &mut self,
        _k: usize,
        x: &[f64],
        u: &[f64],
        x_next: &mut [f64],
    ) -> Result<(), OcpError> {
        for (i, xn) in x_next.iter_mut().enumerate() {
            let ax: f64 = (0..x.len()).map(|j| self.a[(i, j)] * x[j]).sum();
            let bu: f64 = (0..u.len()).map(|j| self.b[(i, j)] * u[j]).sum();
            *xn = ax + bu;
        }
        Ok(())
    }
    fn linearize(
        &mut self,
        k: usize,
        x: &[f64],
        u: &[f64],
        x_next: &mut [f64],
        fx: &mut DMatrix<f64>,
        fu: &mut DMatrix<f64>,
    ) -> Result<(), OcpError> {
        fx.copy_from(&self.a);
        fu.copy_from(&self.b);
        self.step(k, x, u, x_next)
    }

    /// A linear system has no second derivatives.
    fn second_order(
        &mut self,
        _k: usize,
        _x: &[f64],
        _u: &[f64],
        _p: &[f64],
        hxx: &mut DMatrix<f64>,
        hux: &mut DMatrix<f64>,
        huu: &mut DMatrix<f64>,
    ) -> Result<(), OcpError> {
        hxx.fill(0.0);
        hux.fill(0.0);
        huu.fill(0.0);
        Ok(())
    }
}
