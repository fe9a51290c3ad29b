//! First-order optimality of a solution: the gradient of the objective in each control by the
//! adjoint recursion `p_N = φ_x(x_N)`, `g_k = l_u + f_uᵀ p_{k+1}`, `p_k = l_x + f_xᵀ p_{k+1}`
//! (the exact gradient of the rolled-out cost, independent of the backward pass that found the
//! solution). With the box, the KKT conditions read: `g_k,i = 0` where the control is free,
//! `g_k,i >= 0` at its lower bound and `<= 0` at its upper one (the bound's multiplier is
//! `|g_k,i|`, of the right sign).

use crate::cost::TrackingCost;
use crate::error::OcpError;
use crate::model::Dynamics;
use crate::options::{Bounds, TerminalMode};
use crate::solver::BoxDdp;

/// The KKT measures of a solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kkt {
    /// `max |g|` over the free controls and `max(0, -g)`, `max(0, g)` over those at their
    /// lower, upper bound: zero at a KKT point.
    pub stationarity: f64,
    /// `max |g|` over all controls (a scale for `stationarity`).
    pub gradient_scale: f64,
    /// Controls at a bound.
    pub active: usize,
    /// The smallest bound multiplier (`g` at a lower bound, `-g` at an upper one); negative
    /// means a wrong sign. `+inf` when no bound is active.
    pub min_multiplier: f64,
    /// `max(0, l - u, u - h)` over every control: zero when the box holds.
    pub bound_excess: f64,
    /// `max |x_N - x̄_N|`.
    pub terminal_error: f64,
}

impl BoxDdp {
    /// The KKT measures of the current solution for the objective of the last solve (with a
    /// terminal constraint, the Lagrangian with the multiplier `λ + ρ c` of the next update).
    pub fn kkt(
        &mut self,
        dynamics: &mut dyn Dynamics,
        cost: &TrackingCost,
        bounds: &Bounds,
    ) -> Result<Kkt, OcpError> {
        let (nx, nu, n) = (cost.nx(), cost.nu(), self.horizon());
        let xs = self.states().to_vec();
        let us = self.controls().to_vec();
        let mut fx = nalgebra::DMatrix::zeros(nx, nx);
        let mut fu = nalgebra::DMatrix::zeros(nx, nu);
        let mut next = vec![0.0; nx];
        let mut p = vec![0.0; nx];
        let mut q = vec![0.0; nx];
        let (mut lx, mut lu) = (vec![0.0; nx], vec![0.0; nu]);
        let xn = &xs[n * nx..];
        cost.terminal_gradient(xn, &mut p);
        if let TerminalMode::Constraint { .. } = self.options().terminal {
            let (lambda, rho) = (self.multiplier(), self.penalty());
            let xr = cost.x_ref(n);
            for i in 0..nx {
                p[i] += lambda[i] + rho * (xn[i] - xr[i]);
            }
        }
        let mut out = Kkt {
            stationarity: 0.0,
            gradient_scale: 0.0,
            active: 0,
            min_multiplier: f64::INFINITY,
            bound_excess: 0.0,
            terminal_error: (0..nx)
                .map(|i| (xn[i] - cost.x_ref(n)[i]).abs())
                .fold(0.0, f64::max),
        };
        for k in (0..n).rev() {
            let (x, u) = (&xs[k * nx..(k + 1) * nx], &us[k * nu..(k + 1) * nu]);
            dynamics.linearize(k, x, u, &mut next, &mut fx, &mut fu)?;
            cost.stage_gradient(k, x, u, &mut lx, &mut lu);
            for i in 0..nu {
                let g = lu[i] + (0..nx).map(|r| fu[(r, i)] * p[r]).sum::<f64>();
                let (lo, hi) = (bounds.lower()[i], bounds.upper()[i]);
                out.gradient_scale = out.gradient_scale.max(g.abs());
                out.bound_excess = out.bound_excess.max(lo - u[i]).max(u[i] - hi);
                let residual = if u[i] <= lo {
                    out.active += 1;
                    out.min_multiplier = out.min_multiplier.min(g);
                    (-g).max(0.0)
                } else if u[i] >= hi {
                    out.active += 1;
                    out.min_multiplier = out.min_multiplier.min(-g);
                    g.max(0.0)
                } else {
                    g.abs()
                };
                out.stationarity = out.stationarity.max(residual);
            }
            for c in 0..nx {
                q[c] = lx[c] + (0..nx).map(|r| fx[(r, c)] * p[r]).sum::<f64>();
            }
            p.copy_from_slice(&q);
        }
        Ok(out)
    }
}
