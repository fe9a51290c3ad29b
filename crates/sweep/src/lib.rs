//! The second-variation sweep method: backward Riccati integration with terminal constraints.
//!
//! Given a linearized model `δẋ = F δx + G δτ` along a nominal trajectory and the second
//! derivatives of the Hamiltonian, computes time-varying gains `K1(t)`, `K2(t)` so that
//! `δτ = -K1 δx - K2 δψ` (paper eq. 27-40), off-line.
//!
//! # Overview
//! * Inputs: a [`StageModel`] (closure via [`FnModel`], or knots via [`Tabulated`], built
//!   beforehand or streamed from a [`KnotSource`] while the sweep runs) giving
//!   [`Stage`] `{f, g, hxx, hxu, huu}` at any `t`, and [`Terminal`] `{s_f, psi_x}`.
//! * [`sweep_continuous`]: eq. (29)-(40), RK4 backward, gains at every knot of the grid.
//!   Full-state constraints (`p = n`) use the inverse formulation by default
//!   ([`Formulation`]); gains are finite at every knot `t < t_f` and held at `t_f`.
//! * [`sweep_discrete`]: exact ZOH discretization per control period + discrete sweep;
//!   [`sweep_discrete_with_helpers`]: the same, the periods discretized on helper threads too.
//! * [`GainSchedule`]: `t, k1, k2, x0, tau0`, allocation-free evaluation, JSON and CSV.
//! * Linear algebra ([`Backend`]): nalgebra (stack buffers when n, m, p ≤ 12; compile-time-sized
//!   matrices and kernels when `n = 2m`, `m ≤ 6`, e.g. the PUMA-560's n = 12, m = 6) below
//!   [`FAER_CROSSOVER`], faer above; same results (tested), no allocation per step.
//!
//! Note on eq. (27): with `δτ` from eq. (26), `δẋ = M δx - D δλ` (the OCR'd text shows `+D`);
//! eq. (34)-(36) are consistent with the minus sign, which is what is implemented.
//!
//! ```
//! use nalgebra::DMatrix;
//! use dualtrack_sweep::{FnModel, Stage, SweepOptions, Terminal, sweep_continuous};
//! // Double integrator x'' = u, cost ½∫u², x(1) fixed: K1(t) = [6/T², 4/T], T = 1 - t.
//! let mut model = FnModel::new(2, 1, |_t: f64, s: &mut Stage| {
//!     s.f[(0, 1)] = 1.0;
//!     s.g[(1, 0)] = 1.0;
//!     s.huu[(0, 0)] = 1.0;
//!     Ok(())
//! });
//! let grid: Vec<f64> = (0..=10).map(|k| k as f64 * 0.1).collect();
//! let term = Terminal::full_state(DMatrix::zeros(2, 2));
//! let gs = sweep_continuous(&mut model, &term, &grid, &SweepOptions::default()).unwrap();
//! assert!((gs.k1[5][(0, 0)] - 6.0 / 0.25).abs() < 1e-9);
//! assert!((gs.k1[5][(0, 1)] - 4.0 / 0.5).abs() < 1e-9);
//! ```

mod coeffs;
pub mod continuous;
pub mod discrete;
mod error;
mod linalg;
mod model;
mod options;
mod schedule;
mod tabulated;
mod zoh;

pub use continuous::RiccatiTrace;
pub use error::{BoxError, SweepError};
pub use model::{FnModel, Stage, StageModel, Terminal};
pub use options::{Backend, FAER_CROSSOVER, Formulation, SweepOptions};
pub use schedule::GainSchedule;
pub use tabulated::{ConstantBlocks, Interpolation, KnotSource, MatrixRef, StageRef, Tabulated};

/// Runs `$run` with the type alias `$B` set to the compile-time-sized backend
/// [`linalg::Fixed`] when `(n, m)` is one of the compiled sizes (`n = 2m`, `m = 1..=6`: arms of
/// one to six joints with state `(q, q̇)`), else to [`linalg::NalgebraStack`]. Both are nalgebra
/// on the stack and give the same results up to round-off (tested).
macro_rules! with_fixed {
    ($n:expr, $m:expr, |$B:ident| $run:expr) => {
        match ($n, $m) {
            (12, 6) => {
                type $B = linalg::Fixed<12, 6>;
                $run
            }
            (10, 5) => {
                type $B = linalg::Fixed<10, 5>;
                $run
            }
            (8, 4) => {
                type $B = linalg::Fixed<8, 4>;
                $run
            }
            (6, 3) => {
                type $B = linalg::Fixed<6, 3>;
                $run
            }
            (4, 2) => {
                type $B = linalg::Fixed<4, 2>;
                $run
            }
            (2, 1) => {
                type $B = linalg::Fixed<2, 1>;
                $run
            }
            _ => {
                type $B = linalg::NalgebraStack;
                $run
            }
        }
    };
}

/// Which concrete backend a problem of dims (n, m, p) runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResolvedBackend {
    /// nalgebra on stack buffers (n, m, p ≤ 12); compile-time-sized matrices and product
    /// kernels when `(n, m) = (2k, k)`, `k = 1..=6`.
    NalgebraStack,
    /// nalgebra on heap buffers.
    NalgebraHeap,
    /// faer.
    Faer,
}

/// Resolves [`Backend`] for dims `(n, m, p)`.
pub fn resolve_backend(b: Backend, n: usize, m: usize, p: usize) -> ResolvedBackend {
    let fits = n.max(m).max(p) <= linalg::STACK_CAPACITY;
    match b {
        Backend::Faer => ResolvedBackend::Faer,
        Backend::Auto if n >= FAER_CROSSOVER => ResolvedBackend::Faer,
        _ if fits => ResolvedBackend::NalgebraStack,
        _ => ResolvedBackend::NalgebraHeap,
    }
}

/// Continuous-time sweep (eq. 29-40): integrates S, R, Q backward from `grid.last()` with RK4
/// (`opts.substeps` per knot interval) and returns `K1`, `K2` at every knot of `grid`.
/// See [`continuous`] for the behaviour at and near `t_f`.
pub fn sweep_continuous<Mdl: StageModel + ?Sized>(
    model: &mut Mdl,
    terminal: &Terminal,
    grid: &[f64],
    opts: &SweepOptions,
) -> Result<GainSchedule, SweepError> {
    Ok(sweep_continuous_traced(model, terminal, grid, opts, false)?.0)
}

/// Like [`sweep_continuous`], also returning S, R, Q at the knots when `keep_trace`.
pub fn sweep_continuous_traced<Mdl: StageModel + ?Sized>(
    model: &mut Mdl,
    terminal: &Terminal,
    grid: &[f64],
    opts: &SweepOptions,
    keep_trace: bool,
) -> Result<(GainSchedule, Option<RiccatiTrace>), SweepError> {
    let (n, m) = model.dims();
    match resolve_backend(opts.backend, n, m, terminal.p()) {
        ResolvedBackend::NalgebraStack => {
            with_fixed!(n, m, |B| continuous::run::<B, _>(
                model, terminal, grid, opts, keep_trace
            ))
        }
        ResolvedBackend::NalgebraHeap => {
            continuous::run::<linalg::NalgebraHeap, _>(model, terminal, grid, opts, keep_trace)
        }
        ResolvedBackend::Faer => {
            continuous::run::<linalg::Faer, _>(model, terminal, grid, opts, keep_trace)
        }
    }
}

/// Discrete-time sweep for a controller with period `h` (the uniform spacing of `grid`) and
/// zero-order hold: exact ZOH discretization of each period (`opts.substeps` substeps per
/// period: RK4 for `Φ`, `Γ`, Simpson's rule for the sampled cost) and the discrete Riccati
/// recursion with the same terminal constraint. `K1[k]`, `K2[k]` apply on `[t_k, t_{k+1})`. See
/// [`discrete`] for the last periods.
pub fn sweep_discrete<Mdl: StageModel + ?Sized>(
    model: &mut Mdl,
    terminal: &Terminal,
    grid: &[f64],
    opts: &SweepOptions,
) -> Result<GainSchedule, SweepError> {
    Ok(sweep_discrete_traced(model, terminal, grid, opts, false)?.0)
}

/// Like [`sweep_discrete`], also returning the discrete `S_k`, `R_k`, `Q_k` when `keep_trace`.
pub fn sweep_discrete_traced<Mdl: StageModel + ?Sized>(
    model: &mut Mdl,
    terminal: &Terminal,
    grid: &[f64],
    opts: &SweepOptions,
    keep_trace: bool,
) -> Result<(GainSchedule, Option<RiccatiTrace>), SweepError> {
    let (n, m) = model.dims();
    match resolve_backend(opts.backend, n, m, terminal.p()) {
        ResolvedBackend::NalgebraStack => {
            with_fixed!(n, m, |B| discrete::run::<B, _>(
                model, terminal, grid, opts, keep_trace
            ))
        }
        ResolvedBackend::NalgebraHeap => {
            discrete::run::<linalg::NalgebraHeap, _>(model, terminal, grid, opts, keep_trace)
        }
        ResolvedBackend::Faer => {
            discrete::run::<linalg::Faer, _>(model, terminal, grid, opts, keep_trace)
        }
    }
}

/// [`sweep_discrete`] with the periods' ZOH discretizations shared with one helper thread per
/// model in `helpers` (`std::thread::scope`): the helpers discretize periods ahead of the
/// recursion, from `t_f` down, and the calling thread runs the recursion and discretizes any
/// period no helper has claimed yet (module [`discrete`], "Helper threads"). Each helper model
/// must evaluate exactly the stages of `model` (e.g. a second reader of the same knots); then
/// the schedule is that of [`sweep_discrete`], bit for bit, for any number of helpers. With no
/// helpers this is [`sweep_discrete`].
pub fn sweep_discrete_with_helpers<Mdl: StageModel + ?Sized, H: StageModel + Send>(
    model: &mut Mdl,
    helpers: &mut [H],
    terminal: &Terminal,
    grid: &[f64],
    opts: &SweepOptions,
) -> Result<GainSchedule, SweepError> {
    if helpers.is_empty() {
        return sweep_discrete(model, terminal, grid, opts);
    }
    let (n, m) = model.dims();
    match resolve_backend(opts.backend, n, m, terminal.p()) {
        ResolvedBackend::NalgebraStack => {
            with_fixed!(n, m, |B| discrete::run_with_helpers::<B, _, _>(
                model, helpers, terminal, grid, opts
            ))
        }
        ResolvedBackend::NalgebraHeap => discrete::run_with_helpers::<linalg::NalgebraHeap, _, _>(
            model, helpers, terminal, grid, opts,
        ),
        ResolvedBackend::Faer => {
            discrete::run_with_helpers::<linalg::Faer, _, _>(model, helpers, terminal, grid, opts)
        }
    }
}

#[cfg(test)]
mod fixed_tests;
