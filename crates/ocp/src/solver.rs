//! Box-constrained DDP (iLQR with a control box, Tassa et al. 2014; Crocoddyl's `SolverBoxDDP`):
//! Gauss-Newton backward pass (or, with [`Hessian::Exact`], full DDP: the dynamics' second
//! derivatives contracted with `V_x'` added to `Q_xx`, `Q_ux`, `Q_uu`) with the projected-Newton QP on `Q_uu` at every knot
//! (`crate::boxqp`), feedback rows of the clamped controls zeroed, a forward pass
//! `u = clamp(ū + α k + K (x - x̄))` with a backtracking Armijo search on the cost, and
//! Levenberg-Marquardt regularisation of `Q_uu`. A terminal equality is kept by an augmented
//! Lagrangian outer loop (`crate::TerminalMode::Constraint`). Everything is allocated in
//! [`BoxDdp::new`]; solving allocates nothing.

use crate::boxqp::{BoxQp, BoxQpStatus};
use crate::cost::TrackingCost;
use crate::error::{OcpError, check_vec};
use crate::model::Dynamics;
use crate::options::{Bounds, Hessian, Options, TerminalMode};
use dynamics::algorithm::cholesky_solve_in_place;
use nalgebra::{DMatrix, DVector};

/// Why a solve stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// The predicted decrease fell below the tolerance (and the terminal constraint, if any,
    /// is met to its tolerance).
    Converged,
    /// The iteration (or multiplier-update) limit was reached first.
    MaxIterations,
    /// No step along the search direction decreased the cost, even at the largest
    /// regularisation: a stationary point to the precision of the line search.
    Stalled,
}

/// Summary of a solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Report {
    /// How it stopped.
    pub status: Status,
    /// DDP iterations over all inner solves.
    pub iterations: usize,
    /// Augmented-Lagrangian multiplier updates (0 without a terminal constraint).
    pub outer: usize,
    /// The tracking cost `J` of the solution (without the augmented-Lagrangian terms).
    pub cost: f64,
    /// `max |x_N - x̄_N|` (the terminal constraint's violation).
    pub terminal_error: f64,
}

/// Box-constrained DDP solver with its buffers for `(nx, nu, n)`.
#[derive(Debug, Clone)]
pub struct BoxDdp {
    nx: usize,
    nu: usize,
    n: usize,
    opts: Options,
    xs: Vec<f64>,
    us: Vec<f64>,
    xs_try: Vec<f64>,
    us_try: Vec<f64>,
    kff: Vec<f64>,
    gains: Vec<DMatrix<f64>>,
    fx: Vec<DMatrix<f64>>,
    fu: Vec<DMatrix<f64>>,
    vx: DVector<f64>,
    vxx: DMatrix<f64>,
    qx: DVector<f64>,
    qu: DVector<f64>,
    qxx: DMatrix<f64>,
    quu: DMatrix<f64>,
    quu_reg: DMatrix<f64>,
    qux: DMatrix<f64>,
    vfx: DMatrix<f64>,
    vfu: DMatrix<f64>,
    tux: DMatrix<f64>,
    /// The dynamics' contracted second derivatives (exact Hessian only).
    hxx: DMatrix<f64>,
    hux: DMatrix<f64>,
    huu: DMatrix<f64>,
    tu: DVector<f64>,
    kk: DVector<f64>,
    lx: Vec<f64>,
    lu: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    rhs: Vec<f64>,
    xnext: Vec<f64>,
    qp: BoxQp,
    dv1: f64,
    dv2: f64,
    reg: f64,
    /// Augmented-Lagrangian multiplier `λ` and penalty `ρ` of the terminal constraint
    /// (kept between solves: a warm start of the multiplier too).
    lambda: Vec<f64>,
    rho: f64,
    cval: Vec<f64>,
    objective: f64,
    /// The next solve starts from a state guess (not a rollout): its first step is taken in
    /// full, whatever its cost, as multiple-shooting solvers (Crocoddyl's FDDP) take theirs.
    guessed: bool,
    /// The last iteration took the full step (`α = 1`): the quadratic model is trusted, and
    /// [`Hessian::Exact`] adds the dynamics' curvature to the next backward pass.
    full_step: bool,
}

impl BoxDdp {
    /// Buffers for `nx` states, `nu` controls and `n` periods; the controls start at zero.
    pub fn new(nx: usize, nu: usize, n: usize, opts: Options) -> Result<Self, OcpError> {
        if n == 0 {
            return Err(OcpError::EmptyHorizon(n));
        }
        opts.validate()?;
        let rho = match opts.terminal {
            TerminalMode::Constraint { penalty, .. } => penalty,
            TerminalMode::Penalty => 0.0,
        };
        Ok(Self {
            nx,
            nu,
            n,
            opts,
            xs: vec![0.0; (n + 1) * nx],
            us: vec![0.0; n * nu],
            xs_try: vec![0.0; (n + 1) * nx],
            us_try: vec![0.0; n * nu],
            kff: vec![0.0; n * nu],
            gains: vec![DMatrix::zeros(nu, nx); n],
            fx: vec![DMatrix::zeros(nx, nx); n],
            fu: vec![DMatrix::zeros(nx, nu); n],
            vx: DVector::zeros(nx),
            vxx: DMatrix::zeros(nx, nx),
            qx: DVector::zeros(nx),
            qu: DVector::zeros(nu),
            qxx: DMatrix::zeros(nx, nx),
            quu: DMatrix::zeros(nu, nu),
            quu_reg: DMatrix::zeros(nu, nu),
            qux: DMatrix::zeros(nu, nx),
            vfx: DMatrix::zeros(nx, nx),
            vfu: DMatrix::zeros(nx, nu),
            tux: DMatrix::zeros(nu, nx),
            hxx: DMatrix::zeros(nx, nx),
            hux: DMatrix::zeros(nu, nx),
            huu: DMatrix::zeros(nu, nu),
            tu: DVector::zeros(nu),
            kk: DVector::zeros(nu),
            lx: vec![0.0; nx],
            lu: vec![0.0; nu],
            lo: vec![0.0; nu],
            hi: vec![0.0; nu],
            rhs: vec![0.0; nu],
            xnext: vec![0.0; nx],
            qp: BoxQp::new(nu),
            dv1: 0.0,
            dv2: 0.0,
            reg: opts.reg_init,
            lambda: vec![0.0; nx],
            rho,
            cval: vec![0.0; nx],
            objective: 0.0,
            guessed: false,
            full_step: false,
        })
    }

    /// Number of periods.
    pub fn horizon(&self) -> usize {
        self.n
    }

    /// The options.
    pub fn options(&self) -> &Options {
        &self.opts
    }

    /// States of the current solution, `n + 1` of them knot after knot.
    pub fn states(&self) -> &[f64] {
        &self.xs
    }

    /// State at knot `k`.
    pub fn state(&self, k: usize) -> &[f64] {
        &self.xs[k * self.nx..(k + 1) * self.nx]
    }

    /// Controls of the current solution, `n` of them.
    pub fn controls(&self) -> &[f64] {
        &self.us
    }

    /// Control at knot `k`.
    pub fn control(&self, k: usize) -> &[f64] {
        &self.us[k * self.nu..(k + 1) * self.nu]
    }

    /// Feedback gain `K_k` (`nu x nx`) of the last backward pass: `u = ū_k + K_k (x - x̄_k)`,
    /// then clamped; rows of the controls clamped in the QP are zero.
    pub fn gain(&self, k: usize) -> &DMatrix<f64> {
        &self.gains[k]
    }

    /// The terminal multiplier estimate `λ` (augmented Lagrangian).
    pub fn multiplier(&self) -> &[f64] {
        &self.lambda
    }

    /// Forgets the multiplier and penalty (a new problem, not a warm start).
    pub fn reset_multiplier(&mut self) {
        self.lambda.iter_mut().for_each(|l| *l = 0.0);
        if let TerminalMode::Constraint { penalty, .. } = self.opts.terminal {
            self.rho = penalty;
        }
    }

    /// Sets the initial guess of the controls (`n * nu` values).
    pub fn set_controls(&mut self, us: &[f64]) -> Result<(), OcpError> {
        check_vec("initial controls", us, self.n * self.nu)?;
        self.us.copy_from_slice(us);
        self.kff.iter_mut().for_each(|k| *k = 0.0);
        self.guessed = false;
        Ok(())
    }

    /// Sets the initial guess of the controls and of the states (`(n + 1) * nx` values, e.g. the
    /// reference, which need not be a rollout of the controls). The next solve linearizes
    /// about this guess and takes its first step, `u = ū + k + K (x - x̄)` from the true `x0`,
    /// in full: the feedback of the first backward pass pulls the rollout to the guess.
    pub fn set_guess(&mut self, xs: &[f64], us: &[f64]) -> Result<(), OcpError> {
        check_vec("state guess", xs, (self.n + 1) * self.nx)?;
        self.set_controls(us)?;
        self.xs.copy_from_slice(xs);
        self.guessed = true;
        Ok(())
    }

    /// Receding-horizon warm start: moves the states, controls and gains `by` knots earlier,
    /// the last knot's control and gain repeated into the freed tail (feedforward steps
    /// there zero), and makes the shifted plan the guess of the next solve (as
    /// [`set_guess`](Self::set_guess)): its first step is the plan's feedback from the
    /// measured state. A shift by the whole horizon or more keeps everything as it is.
    pub fn shift(&mut self, by: usize) {
        let (n, nu, nx) = (self.n, self.nu, self.nx);
        if by == 0 || by >= n {
            return;
        }
        self.us.copy_within(by * nu.., 0);
        self.kff.copy_within(by * nu.., 0);
        self.xs.copy_within(by * nx.., 0);
        self.gains.rotate_left(by);
        for k in n - by..n {
            self.us.copy_within((k - 1) * nu..k * nu, k * nu);
            self.kff[k * nu..(k + 1) * nu].fill(0.0);
            let (head, tail) = self.gains.split_at_mut(k);
            tail[0].copy_from(&head[k - 1]);
        }
        for k in n - by + 1..=n {
            self.xs.copy_within((k - 1) * nx..k * nx, k * nx);
        }
        self.guessed = true;
    }

    fn check(
        &self,
        dynamics: &dyn Dynamics,
        cost: &TrackingCost,
        bounds: &Bounds,
        x0: &[f64],
    ) -> Result<(), OcpError> {
        let dims = [
            ("dynamics nx", dynamics.nx(), self.nx),
            ("dynamics nu", dynamics.nu(), self.nu),
            ("cost nx", cost.nx(), self.nx),
            ("cost nu", cost.nu(), self.nu),
            ("cost horizon", cost.horizon(), self.n),
            ("bounds", bounds.lower.len(), self.nu),
        ];
        for (what, found, expected) in dims {
            if found != expected {
                return Err(OcpError::Dimension {
                    what,
                    expected,
                    found,
                });
            }
        }
        check_vec("x0", x0, self.nx)
    }

    /// Solves from `x0`, warm started from the current controls (and multiplier). The
    /// controls are projected into the box first, so every control the solver ever returns or
    /// applies in a rollout lies inside `bounds`.
    pub fn solve(
        &mut self,
        dynamics: &mut dyn Dynamics,
        cost: &TrackingCost,
        bounds: &Bounds,
        x0: &[f64],
    ) -> Result<Report, OcpError> {
        self.check(dynamics, cost, bounds, x0)?;
        let nu = self.nu;
        for (k, u) in self.us.iter_mut().enumerate() {
            let i = k % nu;
            *u = u.clamp(bounds.lower[i], bounds.upper[i]);
        }
        if self.guessed {
            // The first forward pass starts from x0; the guess's own start is the
            // linearization point of knot 0.
            self.objective = f64::INFINITY;
        } else {
            self.xs[..self.nx].copy_from_slice(x0);
            self.rollout_nominal(dynamics)?;
            self.objective = self.objective_of(cost, false);
        }
        self.reg = self.opts.reg_init;
        self.full_step = false;
        let mut iterations = 0;
        let (status, outer) = match self.opts.terminal {
            TerminalMode::Penalty => (self.inner(dynamics, cost, bounds, x0, &mut iterations)?, 0),
            TerminalMode::Constraint {
                tol,
                penalty_growth,
                penalty_max,
                max_outer,
                ..
            } => {
                let mut previous = f64::INFINITY;
                let mut outer = 0;
                let mut status = Status::MaxIterations;
                loop {
                    let inner = self.inner(dynamics, cost, bounds, x0, &mut iterations)?;
                    let violation = self.constraint(cost);
                    if violation <= tol && inner != Status::MaxIterations {
                        status = inner;
                        break;
                    }
                    if outer == max_outer {
                        break;
                    }
                    // λ ← λ + ρ c (first-order multiplier update); ρ grows on slow progress.
                    for (l, c) in self.lambda.iter_mut().zip(&self.cval) {
                        *l += self.rho * c;
                    }
                    if violation > 0.25 * previous {
                        self.rho = (self.rho * penalty_growth).min(penalty_max);
                    }
                    previous = violation;
                    outer += 1;
                    self.objective = self.objective_of(cost, false);
                    self.reg = self.opts.reg_init;
                }
                (status, outer)
            }
        };
        Ok(Report {
            status,
            iterations,
            outer,
            cost: self.tracking_cost(cost),
            terminal_error: self.constraint(cost),
        })
    }

    /// One DDP solve of the current objective; returns how it stopped.
    fn inner(
        &mut self,
        dynamics: &mut dyn Dynamics,
        cost: &TrackingCost,
        bounds: &Bounds,
        x0: &[f64],
        iterations: &mut usize,
    ) -> Result<Status, OcpError> {
        let o = self.opts;
        for _ in 0..o.max_iter {
            let guessed = std::mem::take(&mut self.guessed);
            self.linearize_all(dynamics)?;
            loop {
                match self.backward(dynamics, cost, bounds)? {
                    Ok(()) => break,
                    Err(knot) => {
                        self.reg = (self.reg * o.reg_factor).max(o.reg_min);
                        if self.reg > o.reg_max {
                            return Err(OcpError::Regularisation { knot, mu: self.reg });
                        }
                    }
                }
            }
            *iterations += 1;
            if guessed {
                if let Some(trial) = self.rollout_trial(dynamics, cost, bounds, 1.0, x0) {
                    std::mem::swap(&mut self.xs, &mut self.xs_try);
                    std::mem::swap(&mut self.us, &mut self.us_try);
                    self.objective = trial;
                    continue;
                }
                // The guess's feedback did not give a finite rollout: start from the controls.
                self.xs[..self.nx].copy_from_slice(x0);
                self.rollout_nominal(dynamics)?;
                self.objective = self.objective_of(cost, false);
                continue;
            }
            let predicted = -(self.dv1 + self.dv2);
            if predicted <= o.tol * self.objective.abs().max(1.0) {
                return Ok(Status::Converged);
            }
            let mut alpha = 1.0;
            let mut accepted = false;
            while alpha >= o.alpha_min {
                if let Some(trial) = self.rollout_trial(dynamics, cost, bounds, alpha, x0) {
                    let actual = self.objective - trial;
                    let expected = -(alpha * self.dv1 + alpha * alpha * self.dv2);
                    if actual > 0.0 && actual >= o.armijo * expected {
                        std::mem::swap(&mut self.xs, &mut self.xs_try);
                        std::mem::swap(&mut self.us, &mut self.us_try);
                        self.objective = trial;
                        accepted = true;
                        self.full_step = alpha == 1.0;
                        break;
                    }
                }
                alpha *= 0.5;
            }
            if accepted {
                // Tassa et al.: below its minimum the regularisation is switched off, so the
                // step near the optimum is Newton's (exact on a linear-quadratic problem).
                self.reg /= o.reg_factor;
                if self.reg < o.reg_min {
                    self.reg = 0.0;
                }
            } else {
                self.full_step = false;
                self.reg = (self.reg * o.reg_factor).max(o.reg_min);
                if self.reg > o.reg_max {
                    return Ok(Status::Stalled);
                }
            }
        }
        Ok(Status::MaxIterations)
    }

    /// `x_{k+1} = f(x_k, u_k)` along the current controls.
    fn rollout_nominal(&mut self, dynamics: &mut dyn Dynamics) -> Result<(), OcpError> {
        let (nx, nu) = (self.nx, self.nu);
        for k in 0..self.n {
            let (done, rest) = self.xs.split_at_mut((k + 1) * nx);
            dynamics.step(
                k,
                &done[k * nx..],
                &self.us[k * nu..(k + 1) * nu],
                &mut rest[..nx],
            )?;
            if let Some(index) = rest[..nx].iter().position(|v| !v.is_finite()) {
                return Err(OcpError::NonFinite {
                    what: "initial rollout state",
                    index: (k + 1) * nx + index,
                });
            }
        }
        Ok(())
    }

    /// The forward pass at step `alpha` into the trial buffers; its objective, or `None` if
    /// the rollout failed or left the finite numbers.
    fn rollout_trial(
        &mut self,
        dynamics: &mut dyn Dynamics,
        cost: &TrackingCost,
        bounds: &Bounds,
        alpha: f64,
        x0: &[f64],
    ) -> Option<f64> {
        let (nx, nu) = (self.nx, self.nu);
        self.xs_try[..nx].copy_from_slice(x0);
        for k in 0..self.n {
            let (done, rest) = self.xs_try.split_at_mut((k + 1) * nx);
            let x = &done[k * nx..];
            let xbar = &self.xs[k * nx..(k + 1) * nx];
            let gain = &self.gains[k];
            for i in 0..nu {
                // u = ū + α k + K (x - x̄), projected into the box.
                let mut u = self.us[k * nu + i] + alpha * self.kff[k * nu + i];
                for j in 0..nx {
                    u += gain[(i, j)] * (x[j] - xbar[j]);
                }
                self.us_try[k * nu + i] = u.clamp(bounds.lower[i], bounds.upper[i]);
            }
            let next = &mut rest[..nx];
            if dynamics
                .step(k, x, &self.us_try[k * nu..(k + 1) * nu], next)
                .is_err()
                || next.iter().any(|v| !v.is_finite())
            {
                return None;
            }
        }
        let j = self.objective_of(cost, true);
        j.is_finite().then_some(j)
    }

    /// The objective (tracking cost plus the augmented-Lagrangian terms) of the current
    /// (`trial = false`) or trial trajectory.
    fn objective_of(&mut self, cost: &TrackingCost, trial: bool) -> f64 {
        let (xs, us) = if trial {
            (&self.xs_try, &self.us_try)
        } else {
            (&self.xs, &self.us)
        };
        let (nx, nu, n) = (self.nx, self.nu, self.n);
        let mut j = 0.0;
        for k in 0..n {
            j += cost.stage(k, &xs[k * nx..(k + 1) * nx], &us[k * nu..(k + 1) * nu]);
        }
        let xn = &xs[n * nx..];
        j += cost.terminal(xn);
        if let TerminalMode::Constraint { .. } = self.opts.terminal {
            // λᵀc + ½ρ|c|², c = x_N - x̄_N.
            let xr = cost.x_ref(n);
            for i in 0..nx {
                let c = xn[i] - xr[i];
                j += self.lambda[i] * c + 0.5 * self.rho * c * c;
            }
        }
        j
    }

    /// The tracking cost alone of the current trajectory.
    fn tracking_cost(&self, cost: &TrackingCost) -> f64 {
        let (nx, nu, n) = (self.nx, self.nu, self.n);
        let mut j = cost.terminal(&self.xs[n * nx..]);
        for k in 0..n {
            j += cost.stage(
                k,
                &self.xs[k * nx..(k + 1) * nx],
                &self.us[k * nu..(k + 1) * nu],
            );
        }
        j
    }

    /// `c = x_N - x̄_N` into `cval`; returns `max |c_i|`.
    fn constraint(&mut self, cost: &TrackingCost) -> f64 {
        let (nx, n) = (self.nx, self.n);
        let xr = cost.x_ref(n);
        let mut m: f64 = 0.0;
        for i in 0..nx {
            self.cval[i] = self.xs[n * nx + i] - xr[i];
            m = m.max(self.cval[i].abs());
        }
        m
    }

    /// The Jacobians `f_x`, `f_u` at every knot of the current trajectory.
    fn linearize_all(&mut self, dynamics: &mut dyn Dynamics) -> Result<(), OcpError> {
        let (nx, nu) = (self.nx, self.nu);
        for k in 0..self.n {
            dynamics.linearize(
                k,
                &self.xs[k * nx..(k + 1) * nx],
                &self.us[k * nu..(k + 1) * nu],
                &mut self.xnext,
                &mut self.fx[k],
                &mut self.fu[k],
            )?;
            if let Some(index) = self.fx[k]
                .iter()
                .chain(self.fu[k].iter())
                .position(|v| !v.is_finite())
            {
                return Err(OcpError::NonFinite {
                    what: "dynamics Jacobian",
                    index,
                });
            }
        }
        Ok(())
    }

    /// Value-function gradient and Hessian at the terminal knot: `V_x = Q_f e + λ + ρ c`,
    /// `V_xx = Q_f + ρ I` (`e = c = x_N - x̄_N`).
    fn terminal_value(&mut self, cost: &TrackingCost) {
        let (nx, n) = (self.nx, self.n);
        let xn = &self.xs[n * nx..];
        cost.terminal_gradient(xn, self.vx.as_mut_slice());
        self.vxx.copy_from(&cost.wf);
        self.vxx *= cost.knot_weight(n);
        cost.add_limit_hessian(xn, &mut self.vxx);
        if let TerminalMode::Constraint { .. } = self.opts.terminal {
            let xr = cost.x_ref(n);
            for i in 0..nx {
                self.vx[i] += self.lambda[i] + self.rho * (xn[i] - xr[i]);
                self.vxx[(i, i)] += self.rho;
            }
        }
    }

    /// The backward pass (Gauss-Newton: the dynamics' second derivatives left out; exact: added,
    /// contracted with `V_x'`). Fills the feedforward steps, the gains and the predicted
    /// decrease `ΔV₁ = Σ kᵀQ_u`, `ΔV₂ = ½ Σ kᵀQ_uu k`. `Ok(Err(knot))` where `Q_uu + μI` is not
    /// positive definite; `Err` when the dynamics' second derivatives fail.
    fn backward(
        &mut self,
        dynamics: &mut dyn Dynamics,
        cost: &TrackingCost,
        bounds: &Bounds,
    ) -> Result<Result<(), usize>, OcpError> {
        let (nx, nu) = (self.nx, self.nu);
        self.terminal_value(cost);
        self.dv1 = 0.0;
        self.dv2 = 0.0;
        for k in (0..self.n).rev() {
            let x = &self.xs[k * nx..(k + 1) * nx];
            let u = &self.us[k * nu..(k + 1) * nu];
            cost.stage_gradient(k, x, u, &mut self.lx, &mut self.lu);
            let (fx, fu) = (&self.fx[k], &self.fu[k]);
            // Q_x = l_x + f_xᵀ V_x',  Q_u = l_u + f_uᵀ V_x'
            self.qx.copy_from_slice(&self.lx);
            self.qx.gemv_tr(1.0, fx, &self.vx, 1.0);
            self.qu.copy_from_slice(&self.lu);
            self.qu.gemv_tr(1.0, fu, &self.vx, 1.0);
            // Q_xx = l_xx + f_xᵀ V_xx' f_x,  Q_uu = l_uu + f_uᵀ V_xx' f_u,  Q_ux = f_uᵀ V_xx' f_x
            self.vfx.gemm(1.0, &self.vxx, fx, 0.0);
            self.vfu.gemm(1.0, &self.vxx, fu, 0.0);
            self.qxx.copy_from(&cost.wq);
            self.qxx.gemm_tr(1.0, fx, &self.vfx, cost.knot_weight(k));
            cost.add_limit_hessian(x, &mut self.qxx);
            self.quu.copy_from(&cost.wr);
            self.quu.gemm_tr(1.0, fu, &self.vfu, 1.0);
            self.qux.gemm_tr(1.0, fu, &self.vfx, 0.0);
            if self.opts.hessian == Hessian::Exact && self.full_step {
                // Σ_i V_x',i ∇²f_i (self.vx still holds knot k + 1's gradient).
                dynamics.second_order(
                    k,
                    x,
                    u,
                    self.vx.as_slice(),
                    &mut self.hxx,
                    &mut self.hux,
                    &mut self.huu,
                )?;
                self.qxx += &self.hxx;
                self.qux += &self.hux;
                self.quu += &self.huu;
            }
            self.quu_reg.copy_from(&self.quu);
            for i in 0..nu {
                self.quu_reg[(i, i)] += self.reg;
                // The step keeps ū + δu inside the box.
                self.lo[i] = bounds.lower[i] - u[i];
                self.hi[i] = bounds.upper[i] - u[i];
            }
            let kff = &mut self.kff[k * nu..(k + 1) * nu];
            let status = self.qp.solve(
                self.quu_reg.as_slice(),
                self.qu.as_slice(),
                &self.lo,
                &self.hi,
                kff,
                &self.opts.qp,
            );
            if status == BoxQpStatus::NotPositiveDefinite {
                return Ok(Err(k));
            }
            // K_f = -H_ff⁻¹ Q_ux,f on the free rows, zero on the clamped ones.
            let gain = &mut self.gains[k];
            gain.fill(0.0);
            let nf = self.qp.nf;
            for j in 0..nx {
                for (a, &i) in self.qp.free_idx[..nf].iter().enumerate() {
                    self.rhs[a] = -self.qux[(i, j)];
                }
                cholesky_solve_in_place(&self.qp.factor, nf, &mut self.rhs[..nf]);
                for (a, &i) in self.qp.free_idx[..nf].iter().enumerate() {
                    gain[(i, j)] = self.rhs[a];
                }
            }
            self.kk.copy_from_slice(kff);
            // ΔV₁ += kᵀQ_u, ΔV₂ += ½ kᵀQ_uu k
            self.tu.gemv(1.0, &self.quu, &self.kk, 0.0);
            self.dv1 += self.kk.dot(&self.qu);
            self.dv2 += 0.5 * self.kk.dot(&self.tu);
            // V_x = Q_x + Kᵀ(Q_uu k + Q_u) + Q_uxᵀ k
            self.tu += &self.qu;
            self.vx.copy_from(&self.qx);
            self.vx.gemv_tr(1.0, gain, &self.tu, 1.0);
            self.vx.gemv_tr(1.0, &self.qux, &self.kk, 1.0);
            // V_xx = Q_xx + KᵀQ_uu K + KᵀQ_ux + Q_uxᵀK, symmetrised
            self.tux.gemm(1.0, &self.quu, gain, 0.0);
            self.vxx.copy_from(&self.qxx);
            self.vxx.gemm_tr(1.0, gain, &self.tux, 1.0);
            self.vxx.gemm_tr(1.0, gain, &self.qux, 1.0);
            self.vxx.gemm_tr(1.0, &self.qux, gain, 1.0);
            for i in 0..nx {
                for j in 0..i {
                    let s = 0.5 * (self.vxx[(i, j)] + self.vxx[(j, i)]);
                    self.vxx[(i, j)] = s;
                    self.vxx[(j, i)] = s;
                }
            }
        }
        Ok(Ok(()))
    }
}

impl BoxDdp {
    /// The augmented-Lagrangian penalty `ρ` (0 without a terminal constraint).
    pub fn penalty(&self) -> f64 {
        self.rho
    }
}

impl BoxDdp {
    /// Sets the iteration limit of the next solves (e.g. a few for a warm on-line re-solve,
    /// more for the first, cold one).
    pub fn set_max_iter(&mut self, max_iter: usize) {
        self.opts.max_iter = max_iter.max(1);
    }
}
