//! Optimal gains along the nominal (paper sections 3-5):
//!
//! 1. at any t, the nominal x0(t) = (q0, qd0) from the analytic path and tau0(t) by the control
//!    model's inverse dynamics (eq. 2);
//! 2. F(t), G(t) of eq. (12-13) from the dynamics crate's dual-number `state_space` (eq. 5-13);
//! 3. the costate lambda(t) of eq. (19) ([`crate::costate`]), zero for a tracking cost;
//! 4. the second-variation Hamiltonian blocks (eq. 24) `H_xx = L_xx + sum_i lambda_i f_i,xx`,
//!    `H_xtau = L_xtau + sum_i lambda_i f_i,xtau`, `H_tautau = L_tautau + sum_i lambda_i f_i,tautau`
//!    with `L_xx = Q`, `L_xtau = 0`, `L_tautau = R` and the lambda-weighted Hessian of the
//!    forward dynamics by nested duals (`costate_hessian`; skipped only where lambda is exactly
//!    zero, when it contributes exactly zero);
//! 5. the sweep (eq. 29-40) of the `sweep` crate, continuous or discrete (zero-order hold at
//!    the controller period), giving K1, K2 at the controller ticks; x0 and tau0 are filled in.
//!
//! Between knots the sweep's RK4 nodes need the stage matrices too. By default
//! ([`StageSource::CubicKnots`]) they come from the exact stages at the knots (the same
//! linearizations the costate needs) by cubic Lagrange interpolation, error
//! `(3/128) h^4 max|F''''|` at mid-interval, the order of RK4 itself; [`StageSource::Exact`]
//! linearizes at every RK4 node instead (one linearization per node; kept as the reference,
//! tests compare the two). The sweep takes [`sweep_substeps`] RK4 steps per knot interval, with
//! the graded refinement [`sweep_terminal_refinement`] near tf.
//!
//! Terminal data (eq. 34-35): `S_f = phi_xx = H` (phi's weight; `(psi_x^T nu)_x = 0` for the
//! linear constraint psi = x(tf) - xf), `psi_x = I` with the constraint, none without.

use dynamics::{Model, Workspace};
use nalgebra::{DMatrix, DVector};
use sweep::{ConstantBlocks, FnModel, GainSchedule, Interpolation, Stage, SweepOptions, Tabulated};

use crate::controller::FeedbackGains;
use crate::costate::costate_backward;
use crate::error::{Evaluation, Result, SimError};
use crate::model_dynamics::dyn_err;
use crate::nominal::Nominal;
use crate::sampled;

mod from_scenario;
mod knots;
mod problem;

pub use from_scenario::{
    ChosenSchedule, gain_schedule, gain_schedule_from, gain_schedule_threads, gain_schedule_with,
    optimal_gains, scenario_schedule,
};
pub use problem::{GainOptions, GainProblem, SweepMethod, TerminalCost, TrackingCost};

/// A sweep [`GainSchedule`] as the optimal controller's [`FeedbackGains`]: zero-order-hold
/// lookup, `K1[k]` applies on `[t_k, t_k+1)` (the schedule's convention for a sampled
/// controller; the controller ticks are the knots).
///
/// K1 is copied once, at construction, into one row-major table (knot after knot), so a tick
/// borrows its m x n block instead of transposing nalgebra's column-major matrix per tick.
#[derive(Debug, Clone)]
pub struct ScheduleGains {
    schedule: GainSchedule,
    /// Row-major K1 of every knot, `m * n` entries per knot.
    k1_rows: Vec<f64>,
    /// `(m, n)`.
    dims: (usize, usize),
}

impl ScheduleGains {
    /// Wraps a schedule (its K1 all of one shape, as the sweeps produce).
    pub fn new(schedule: GainSchedule) -> Self {
        let (m, n, _) = schedule.dims();
        let mut k1_rows = Vec::with_capacity(schedule.k1.len() * m * n);
        for k in &schedule.k1 {
            for i in 0..m {
                k1_rows.extend((0..n).map(|j| k[(i, j)]));
            }
        }
        Self {
            schedule,
            k1_rows,
            dims: (m, n),
        }
    }

    /// The wrapped schedule.
    pub fn schedule(&self) -> &GainSchedule {
        &self.schedule
    }
}

impl FeedbackGains for ScheduleGains {
    fn inputs(&self) -> usize {
        self.dims.0
    }
    fn states(&self) -> usize {
        self.dims.1
    }
    fn k1_rows(&self, t: f64) -> &[f64] {
        let len = self.dims.0 * self.dims.1;
        // Zero-order hold: the knot at or before `t`, O(1) on the controller's even ticks.
        let k = self.schedule.index_at(t);
        &self.k1_rows[k * len..(k + 1) * len]
    }
}

/// Evaluates the stage matrices of the control model along the nominal.
struct StageEval<'a> {
    model: &'a Model,
    ws: Workspace,
    nominal: &'a Nominal,
    q_w: DMatrix<f64>,
    r_w: DMatrix<f64>,
    lambda_t: Vec<f64>,
    lambda: Vec<DVector<f64>>,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    lam: Vec<f64>,
}

impl StageEval<'_> {
    fn nominal_at(&mut self, t: f64) -> Result<()> {
        self.nominal
            .desired(t, &mut self.q, &mut self.qd, &mut self.qdd);
        let tau = self
            .ws
            .inverse_dynamics(self.model, &self.q, &self.qd, &self.qdd)
            .map_err(dyn_err)?;
        self.tau.copy_from_slice(tau);
        Ok(())
    }

    /// F, G at time t (into `out.f`, `out.g`).
    fn linear(&mut self, t: f64, out: &mut Stage) -> Result<()> {
        self.nominal_at(t)?;
        let ss = self
            .ws
            .state_space(self.model, &self.q, &self.qd, &self.tau)
            .map_err(|source| SimError::DynamicsAt {
                evaluation: Evaluation::StateSpace,
                t,
                source,
            })?;
        out.f.copy_from(&ss.f);
        out.g.copy_from(&ss.g);
        Ok(())
    }

    /// The full stage at time t.
    fn stage(&mut self, t: f64, out: &mut Stage) -> Result<()> {
        self.linear(t, out)?;
        self.hamiltonian(t, out, false)
    }

    /// `H_xx`, `H_xtau`, `H_tautau` at time t (eq. 24) into `out`; `F`, `G` are left alone.
    /// `reload_nominal`: recompute the nominal (q, qd, tau) at t (not needed right after
    /// `linear(t)`, which leaves it in the buffers).
    fn hamiltonian(&mut self, t: f64, out: &mut Stage, reload_nominal: bool) -> Result<()> {
        out.hxx.copy_from(&self.q_w);
        out.hxu.fill(0.0);
        out.huu.copy_from(&self.r_w);
        // lambda(t): linear between the costate knots.
        let tt = &self.lambda_t;
        let s = ((t - tt[0]) / (tt[1] - tt[0])).clamp(0.0, (tt.len() - 1) as f64);
        let k = (s.floor() as usize).min(tt.len() - 2);
        let w = s - k as f64;
        for i in 0..self.lam.len() {
            self.lam[i] = self.lambda[k][i] + w * (self.lambda[k + 1][i] - self.lambda[k][i]);
        }
        if self.lam.iter().any(|v| *v != 0.0) {
            if reload_nominal {
                self.nominal_at(t)?;
            }
            let h = self
                .ws
                .costate_hessian(self.model, &self.q, &self.qd, &self.tau, &self.lam)
                .map_err(|source| SimError::DynamicsAt {
                    evaluation: Evaluation::CostateHessian,
                    t,
                    source,
                })?;
            out.hxx += &h.xx;
            out.hxu += &h.xtau;
            out.huu += &h.tautau;
        }
        Ok(())
    }
}

/// Where the sweep's RK4 nodes between the knots get their stage matrices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StageSource {
    /// A dual-number linearization at every RK4 node (the reference).
    Exact,
    /// Exact linearizations at the knots only, cubic Lagrange interpolation in between
    /// ([`sweep::Interpolation::Cubic`]).
    CubicKnots,
}

/// RK4 steps per knot interval of the gain sweeps, before the continuous sweep's graded
/// refinement near tf ([`sweep_terminal_refinement`]). Continuous: 1. The integration error of
/// the gains is concentrated in the last knot intervals before tf, where they grow like
/// `1/(tf - t)`; away from them one step per 1 ms interval is accurate to about 1e-12. Measured
/// on the built-in scenario (max relative K1 difference per knot, t <= tf - 50 ms, against 8
/// steps per interval): 1 step with the sweep crate's default grading (8) 2.4e-9, above issue
/// 4's 1e-9 criterion, all of it within 0.2 s of tf; 1 step with grading 64: 2.7e-10, and 2
/// steps with grading 8 (the previous default): 1.5e-10, with 2273 instead of 4032 RK4 steps.
/// Discrete: the ZOH discretization integrates only the linear Phi, Gamma and the cost over one
/// period; 1 -> 2 steps changes K1 by 1.6e-11 away from tf (tests/sweep_accuracy.rs), so 1.
pub fn sweep_substeps(method: SweepMethod) -> usize {
    match method {
        SweepMethod::Continuous => 1,
        SweepMethod::Discrete => 1,
    }
}

/// Terminal grading of the continuous gain sweep ([`SweepOptions::terminal_refinement`]): the
/// j-th knot interval before tf takes `ceil(64 / j)` times [`sweep_substeps`] RK4 steps (64
/// steps in the last interval, 2 in the 32nd, 1 from the 64th on), so the step shrinks with
/// `tf - t` where the gains vary on that scale (see [`sweep_substeps`] for the measurement).
/// The discrete sweep has no terminal grading.
pub const fn sweep_terminal_refinement() -> usize {
    64
}

/// The sweep options of [`gain_schedule`]: the sweep crate's defaults with
/// [`sweep_substeps`]`(method)` and [`sweep_terminal_refinement`].
pub fn sweep_options(method: SweepMethod) -> SweepOptions {
    SweepOptions {
        substeps: sweep_substeps(method),
        terminal_refinement: sweep_terminal_refinement(),
        ..SweepOptions::default()
    }
}

/// `F`, `G` at every knot of `nominal` (the other stage blocks zero), the knots split over
/// `threads` threads, all before any sweep: what [`gain_schedule`] does where the costate is
/// not zero (its equation needs F at every knot first); for a tracking cost it hands the knots
/// to the sweep as it reads them instead (module `knots`). Public for benchmarks.
pub fn knot_linearizations(model: &Model, nominal: &Nominal, threads: usize) -> Result<Vec<Stage>> {
    knots::knot_stages(model, nominal, threads)
}

/// Threads of [`gain_schedule`]: the sweep's own plus one helper (the gains do not depend on
/// the thread count, bit for bit). Measured on the built-in scenario (BENCHMARKS.md, idle 2-core
/// machine): continuous, the helper linearizes knots ahead of the sweep, 33.0 -> 18.4 ms;
/// discrete, it discretizes whole periods ahead of the recursion (knots included), 39.0 ->
/// 22.7 ms. On one CPU the sweep's thread computes whatever the helper has not claimed, so
/// nothing is lost but the helper's start.
pub const DEFAULT_LINEARIZATION_THREADS: usize = 2;

/// [`GainProblem::solve`]; `stream_knots`: hand the knots to the sweep as it reads them
/// (where the costate is zero), else compute them all first (same gains, bit for bit).
///
/// On `p.options.threads` threads (at least one; `std::thread::scope`, one dynamics workspace
/// per thread). For a tracking cost (zero costate, constant `H` blocks) the sweep starts at
/// once and reads the knots from tf down as they are computed: `threads - 1` helpers work ahead
/// of it in that order (continuous: linearizing knots; discrete: discretizing periods,
/// [`sweep::sweep_discrete_with_helpers`], each helper with its own reader of the knots), and
/// the sweep's thread computes any knot or period no helper has claimed yet (while it waits,
/// knots from the bottom). Otherwise every knot is linearized first (the costate equation
/// needs them all), split over the threads. The schedule is the same for every thread count,
/// bit for bit.
fn schedule(p: &GainProblem<'_>, stream_knots: bool) -> Result<GainSchedule> {
    let (model, nominal, method) = (p.model, p.nominal, p.method);
    let (opts, source, threads) = (&p.options.sweep, p.options.source, p.options.threads);
    let n = nominal.n;
    let nx = 2 * n;
    let q_w = p.cost.q.clone();
    let r_w = p.cost.r.clone();
    let grid = nominal.times();
    // Eq. (19): L_x = Q (x0 - x_d) = 0 at every knot (the desired trajectory is the nominal),
    // lambda(tf) = phi_x + psi_x^T nu = H (x0(tf) - xf) + nu = 0 with nu = 0 on the nominal.
    let lambda_f = DVector::zeros(nx);
    // With L_x = 0 the costate equation is linear homogeneous: a zero terminal value gives
    // lambda = 0 exactly (what the integration would return), without the 2000 RK4 steps. Then
    // the Hamiltonian blocks are the constant weights, H_xx = Q, H_xtau = 0, H_tautau = R.
    let costate_zero = lambda_f.iter().all(|v| *v == 0.0);

    let terminal = p.terminal.to_sweep();
    let sweep_on = |sm: &mut dyn sweep::StageModel| match method {
        SweepMethod::Continuous => sweep::sweep_continuous(sm, &terminal, &grid, opts),
        SweepMethod::Discrete => sweep::sweep_discrete(sm, &terminal, &grid, opts),
    };
    let swept = if stream_knots && costate_zero && source == StageSource::CubicKnots {
        // F, G at the knots from the nominal's (q0, qd0, qdd0) (module `knots`), computed
        // while the sweep runs: it reads them from tf down, `threads - 1` helpers work ahead.
        let mut slab = knots::KnotSlab::new(nominal);
        let queue = knots::KnotQueue::new(model, nominal, &mut slab);
        let constant = ConstantBlocks {
            hxx: Some(q_w),
            hxu: Some(DMatrix::zeros(nx, n)),
            huu: Some(r_w),
            ..ConstantBlocks::default()
        };
        // Continuous: the extra threads linearize knots ahead of the sweep. Discrete: they
        // discretize whole periods ahead of the recursion (each with its own reader of the
        // knots, which it computes as it needs them), a larger share of the work.
        let extra = threads.max(1) - 1;
        let (knot_helpers, period_helpers) = match method {
            SweepMethod::Continuous => (extra, 0),
            SweepMethod::Discrete => (0, extra),
        };
        std::thread::scope(|s| {
            for _ in 0..knot_helpers {
                s.spawn(|| queue.help());
            }
            // The schedule's x0, tau0 (4,002 vectors, about 0.17 ms for the PUMA-560) on a
            // thread of their own: the CPUs have idle moments during the sweep (a helper that
            // has no period left while the recursion finishes), not after it.
            let nominal_vectors = s.spawn(|| nominal_vectors(nominal));
            let table = |reader| {
                Tabulated::streamed(
                    grid.clone(),
                    reader,
                    nx,
                    n,
                    Interpolation::Cubic,
                    constant.clone(),
                )
                .map_err(SimError::from)
            };
            let result = table(queue.reader()).and_then(|mut tab| {
                let mut helpers = (0..period_helpers)
                    .map(|_| table(queue.reader()))
                    .collect::<Result<Vec<_>>>()?;
                let swept = match method {
                    SweepMethod::Discrete => sweep::sweep_discrete_with_helpers(
                        &mut tab,
                        &mut helpers,
                        &terminal,
                        &grid,
                        opts,
                    ),
                    SweepMethod::Continuous => sweep_on(&mut tab),
                };
                swept.map_err(|e| {
                    // A failed knot linearization is reported as the batch path reports it.
                    std::iter::once(&tab)
                        .chain(&helpers)
                        .find_map(|t| t.source().failed_knot())
                        .and_then(|k| queue.error(k))
                        .unwrap_or_else(|| SimError::from(e))
                })
            });
            queue.finish();
            let vectors = nominal_vectors.join().map_err(|_| SimError::Panicked {
                what: "the thread forming the nominal vectors",
            })?;
            result.map(|sched| (sched, vectors))
        })
    } else {
        // F, G at every knot first (the costate equation needs them all).
        let mut knots = knots::knot_stages(model, nominal, threads)?;
        let lambda = if costate_zero {
            vec![DVector::zeros(nx); grid.len()]
        } else {
            let f_knots: Vec<DMatrix<f64>> = knots.iter().map(|st| st.f.clone()).collect();
            let lx = vec![DVector::zeros(nx); grid.len()];
            costate_backward(&grid, &f_knots, &lx, &lambda_f)
        };
        // The stage evaluator of this path (its own workspace): the streamed path needs none.
        let mut ev = StageEval {
            model,
            ws: Workspace::new(model),
            nominal,
            q_w,
            r_w,
            lambda_t: grid.clone(),
            lambda,
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            tau: vec![0.0; n],
            lam: vec![0.0; nx],
        };
        match source {
            StageSource::Exact => {
                let mut sm = FnModel::new(nx, n, |t: f64, out: &mut Stage| {
                    ev.stage(t, out).map_err(|e| Box::new(e) as sweep::BoxError)
                });
                sweep_on(&mut sm)
            }
            StageSource::CubicKnots => {
                for (st, &t) in knots.iter_mut().zip(&grid) {
                    ev.hamiltonian(t, st, true)?;
                }
                let mut tab =
                    Tabulated::with_interpolation(grid.clone(), knots, Interpolation::Cubic)
                        .map_err(SimError::from)?;
                sweep_on(&mut tab)
            }
        }
        .map_err(SimError::from)
        .map(|sched| (sched, nominal_vectors(nominal)))
    }?;
    let (mut sched, (x0, tau0)) = swept;
    sched.set_nominal(x0, tau0).map_err(SimError::from)?;
    Ok(sched)
}

/// The nominal state `x0 = (q0, qd0)` and torque `tau0` at every knot, as the schedule keeps
/// them.
fn nominal_vectors(nominal: &Nominal) -> (Vec<DVector<f64>>, Vec<DVector<f64>>) {
    let nx = 2 * nominal.n;
    let x0 = (0..=nominal.intervals)
        .map(|k| {
            DVector::from_iterator(
                nx,
                nominal
                    .row(&nominal.q, k)
                    .iter()
                    .chain(nominal.row(&nominal.qd, k))
                    .copied(),
            )
        })
        .collect();
    let tau0 = (0..=nominal.intervals)
        .map(|k| DVector::from_column_slice(nominal.row(&nominal.tau0, k)))
        .collect();
    (x0, tau0)
}

/// The worst spectral radius of the sampled loop with the schedule's K1 at the probe knots
/// ([`crate::sampled`]), the control model as the plant.
pub fn sampled_stability(
    model: &Model,
    nominal: &Nominal,
    sched: &GainSchedule,
) -> Result<sampled::Worst> {
    sampled::worst_radius(model, nominal, |k, _| {
        Ok(sched.k1[k.min(sched.k1.len() - 1)].clone())
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use std::sync::Arc;

    use crate::robots::ModelRobot;
    use crate::scenario::Scenario;
    use crate::study::prepare;

    /// The built-in scenario with a 100 Hz controller (201 knots, quick in a debug build), its
    /// robot and its nominal.
    pub(crate) fn builtin_at_100_hz() -> (Scenario, ModelRobot, Arc<Nominal>) {
        let mut s = Scenario::builtin().unwrap();
        s.timing.rate_hz = 100.0;
        let robot = ModelRobot::from_spec(&s.robot).unwrap();
        let nominal = prepare(&s, &robot).unwrap();
        (s, robot, nominal)
    }

    /// The knots handed to the sweep while it runs, on 1, 2 or 3 threads, give the gains of the
    /// knots computed first, bit for bit (each knot is the same pure computation whichever
    /// thread does it), and so does the baseline build of the kernels.
    #[test]
    fn streamed_knots_give_the_batch_gains_for_every_thread_count() {
        let (s, robot, nominal) = builtin_at_100_hz();
        for method in [SweepMethod::Continuous, SweepMethod::Discrete] {
            let opts = sweep_options(method);
            let run = |threads, stream| {
                let mut p = s.gain_problem(&robot.control, &nominal, method).unwrap();
                p.options = GainOptions {
                    sweep: opts.clone(),
                    source: StageSource::CubicKnots,
                    threads,
                };
                schedule(&p, stream).unwrap()
            };
            let batch = run(1, false);
            // The kernels built for the CPU's best instruction set (`simd`: AVX2 where present)
            // give the baseline build's gains bit for bit, end to end (knot linearizations and
            // sweep; the choice is made on the calling thread).
            let base = simd::with_arch(simd::baseline(), || run(1, false));
            let bits = |ks: &[DMatrix<f64>]| -> Vec<u64> {
                ks.iter()
                    .flat_map(|k| k.iter().map(|v| v.to_bits()))
                    .collect()
            };
            // (Debug builds run the baseline build only: `simd::dispatched!`.)
            if cfg!(not(debug_assertions)) {
                assert_eq!(bits(&base.k1), bits(&batch.k1), "{method:?}: baseline K1");
                assert_eq!(bits(&base.k2), bits(&batch.k2), "{method:?}: baseline K2");
            }
            for threads in [1, 2, 3] {
                let streamed = run(threads, true);
                assert_eq!(streamed.k1, batch.k1, "{method:?}, {threads} threads");
                assert_eq!(streamed.k2, batch.k2, "{method:?}, {threads} threads");
            }
        }
    }

    /// A knot whose linearization fails ends the sweep with that knot's error, streamed or not,
    /// on any thread count (and the sweep's thread does not wait for it forever).
    #[test]
    fn a_failed_knot_linearization_is_reported_as_such() {
        let (s, robot, nominal) = builtin_at_100_hz();
        let mut nominal = (*nominal).clone();
        // Knot 150 (t = 1.5 s) gets a non-finite acceleration.
        nominal.qdd[150 * nominal.n + 2] = f64::NAN;
        for (threads, stream) in [(1, false), (2, false), (1, true), (2, true), (3, true)] {
            let mut p = s
                .gain_problem(&robot.control, &nominal, SweepMethod::Continuous)
                .unwrap();
            p.options.threads = threads;
            let err = schedule(&p, stream).unwrap_err();
            match &err {
                SimError::DynamicsAt {
                    evaluation: Evaluation::StateSpace,
                    t,
                    source: dynamics::DynamicsError::NonFiniteInput { index: 2, .. },
                } => {
                    assert!(
                        (t - 1.5).abs() < 1e-12,
                        "{threads} threads, {stream}: {err}"
                    );
                    assert!(err.to_string().contains("t = 1.5"), "{err}");
                }
                other => panic!("{threads} threads, streamed {stream}: {other}"),
            }
        }
    }
}
