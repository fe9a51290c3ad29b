//! Issue 6 bench 4: the gain precompute of the built-in PUMA-560 scenario (2 s at 1 kHz, 2001
//! knots): the nominal's linearizations (dual-number `state_space`, eq. 12-13) and the sweep
//! (eq. 29-40), continuous and discrete.
//!
//! - `continuous`, `discrete`: `sim::gains::gain_schedule`, the function the program runs
//!   (2001 knot linearizations handed to the sweep as it reads them, on the sweep's thread and
//!   one helper, `sim::gains::DEFAULT_LINEARIZATION_THREADS`; cubic interpolation of the stage
//!   matrices between knots; the sweep with `sim::gains::sweep_options`: continuous 1 RK4 step
//!   per interval, graded to 64 in the last, discrete one ZOH step per period);
//! - `continuous_1thread`, `discrete_1thread`: the same on the sweep's thread alone
//!   (`sim::gains::gain_schedule_threads(.., 1)`);
//! - `knot_linearizations_gains_{1,2}threads`: the knot linearizations as `gain_schedule` does
//!   them (`sim::gains::knot_linearizations`: `linearize` at the nominal's `qdd0`, one blocked
//!   solve), on one and two threads;
//! - breakdown and alternative: `knot_linearizations_only` (the 2001 `state_space` calls),
//!   `sweep_only_{continuous,discrete}` (the sweep crate on the stage matrices tabulated at the
//!   knots, `sweep::Tabulated`, linear in between, the sweep crate's default 4 substeps), and `tabulated_{continuous,discrete}` (both:
//!   2001 linearizations, then the sweep on the table). The stage matrices are those of
//!   `gain_schedule` for this scenario: `F`, `G` at `(q0, qd0, tau0)`, `H_xx = Q`, `H_xtau = 0`,
//!   `H_tautau = R` (the costate is zero for a tracking cost), terminal `S_f = phi_xx` with the
//!   full-state constraint.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use dualtrack_sim as sim;
use dynamics::{Model, Workspace};
use nalgebra::DMatrix;
use sim::nominal::Nominal;
use sim::scenario::{Scenario, SweepMethod};
use std::hint::black_box;
use sweep::{GainSchedule, Stage, SweepOptions, Tabulated, Terminal};

fn dense(a: &[Vec<f64>]) -> DMatrix<f64> {
    DMatrix::from_fn(a.len(), a.len(), |i, j| a[i][j])
}

/// The scenario's stage matrices at the knots (F, G by the dual-number `state_space`).
fn knot_stages(model: &Model, s: &Scenario, nominal: &Nominal, ws: &mut Workspace) -> Vec<Stage> {
    let n = nominal.n;
    let q_w = dense(&s.cost_q(n).expect("Q"));
    let r_w = dense(&s.cost_r(n).expect("R"));
    (0..=nominal.intervals)
        .map(|k| {
            let (q, qd) = (nominal.row(&nominal.q, k), nominal.row(&nominal.qd, k));
            let tau = nominal.row(&nominal.tau0, k);
            let ss = ws.state_space(model, q, qd, tau).expect("state space");
            let mut st = Stage::zeros(2 * n, n);
            st.f.copy_from(&ss.f);
            st.g.copy_from(&ss.g);
            st.hxx.copy_from(&q_w);
            st.huu.copy_from(&r_w);
            st
        })
        .collect()
}

fn terminal(s: &Scenario, n: usize) -> Terminal {
    let phi = dense(&s.phi(n).expect("phi"));
    if s.cost.terminal_constraint {
        Terminal::full_state(phi)
    } else {
        Terminal::free(phi)
    }
}

/// Linearizations at the knots, then the sweep on the table.
fn tabulated(
    model: &Model,
    s: &Scenario,
    nominal: &Nominal,
    ws: &mut Workspace,
    discrete: bool,
) -> GainSchedule {
    let grid = nominal.times();
    let mut tab = Tabulated::new(grid.clone(), knot_stages(model, s, nominal, ws)).expect("table");
    let term = terminal(s, nominal.n);
    let opts = SweepOptions::default();
    if discrete {
        sweep::sweep_discrete(&mut tab, &term, &grid, &opts).expect("sweep")
    } else {
        sweep::sweep_continuous(&mut tab, &term, &grid, &opts).expect("sweep")
    }
}

fn max_k1_diff(a: &GainSchedule, b: &GainSchedule) -> (f64, f64) {
    let mut worst = 0.0f64;
    let mut scale = 0.0f64;
    for (x, y) in a.k1.iter().zip(&b.k1) {
        worst = worst.max((x - y).amax());
        scale = scale.max(y.amax());
    }
    (worst, scale)
}

fn benches(c: &mut Criterion) {
    let s = common::setup();
    let model = &s.robot.control;
    let nominal = &*s.nominal;
    let n = nominal.n;
    let mut ws = Workspace::new(model);
    // Sanity (untimed): each method produces a schedule on every knot; a method the sim crate
    // reports as unavailable is skipped with its error printed (never timed as a failure).
    let mut methods = Vec::new();
    for (name, method, discrete) in [
        ("continuous", SweepMethod::Continuous, false),
        ("discrete", SweepMethod::Discrete, true),
    ] {
        match sim::gains::gain_schedule(model, &s.scenario, nominal, method) {
            Ok(gs) => {
                assert_eq!(gs.len(), nominal.intervals + 1, "{name}");
                let alt = tabulated(model, &s.scenario, nominal, &mut ws, discrete);
                let (d, scale) = max_k1_diff(&alt, &gs);
                println!(
                    "[check] {name}: tabulated vs gain_schedule K1: max |dK1| {d:.2e} (max |K1| {scale:.3e})"
                );
                methods.push((name, method));
            }
            Err(e) => println!("[skip] gain_precompute/{name}: {e}"),
        }
    }

    let mut g = c.benchmark_group("gain_precompute");
    g.sample_size(10);
    for &(name, method) in &methods {
        g.bench_function(name, |b| {
            b.iter(|| {
                let gs = sim::gains::gain_schedule(model, black_box(&s.scenario), nominal, method)
                    .expect("gains");
                black_box(gs);
            })
        });
    }
    // The scenario's own method (`auto`: the continuous sweep and its check on the sampled
    // loop, `sim::sampled`), what `dualtrack run` computes.
    g.bench_function("scenario_method", |b| {
        b.iter(|| {
            let c = sim::gains::scenario_schedule(model, black_box(&s.scenario), nominal)
                .expect("gains");
            black_box(c);
        })
    });
    for &(name, method) in &methods {
        g.bench_function(format!("{name}_1thread"), |b| {
            b.iter(|| {
                let gs = sim::gains::gain_schedule_threads(
                    model,
                    black_box(&s.scenario),
                    nominal,
                    method,
                    &sim::gains::sweep_options(method),
                    sim::gains::StageSource::CubicKnots,
                    1,
                )
                .expect("gains");
                black_box(gs);
            })
        });
    }
    for threads in [1, 2] {
        g.bench_function(format!("knot_linearizations_gains_{threads}threads"), |b| {
            b.iter(|| {
                let st = sim::gains::knot_linearizations(model, black_box(nominal), threads)
                    .expect("knots");
                black_box(st);
            })
        });
    }
    let mut acc = 0.0f64;
    g.bench_function("knot_linearizations_only", |b| {
        b.iter(|| {
            for k in 0..=nominal.intervals {
                let (q, qd) = (nominal.row(&nominal.q, k), nominal.row(&nominal.qd, k));
                let tau = nominal.row(&nominal.tau0, k);
                let ss = ws
                    .state_space(model, black_box(q), black_box(qd), black_box(tau))
                    .expect("state space");
                acc += ss.f[(n, 0)];
            }
            black_box(acc);
        })
    });
    let grid = nominal.times();
    let mut tab = Tabulated::new(
        grid.clone(),
        knot_stages(model, &s.scenario, nominal, &mut ws),
    )
    .expect("table");
    let term = terminal(&s.scenario, n);
    let opts = SweepOptions::default();
    g.bench_function("sweep_only_continuous", |b| {
        b.iter(|| {
            let gs = sweep::sweep_continuous(&mut tab, black_box(&term), black_box(&grid), &opts)
                .expect("sweep");
            black_box(gs);
        })
    });
    g.bench_function("sweep_only_discrete", |b| {
        b.iter(|| {
            let gs = sweep::sweep_discrete(&mut tab, black_box(&term), black_box(&grid), &opts)
                .expect("sweep");
            black_box(gs);
        })
    });
    for (name, discrete) in [
        ("tabulated_continuous", false),
        ("tabulated_discrete", true),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let gs = tabulated(model, black_box(&s.scenario), nominal, &mut ws, discrete);
                black_box(gs);
            })
        });
    }
    g.finish();
}

criterion_group!(precompute_benches, benches);
criterion_main!(precompute_benches);
