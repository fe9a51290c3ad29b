//! Box-DDP on the paper's PUMA-560 problem (torque limits, paper Q and R):
//! - `cold_2000`: one cold solve of 2000 knots of 1 ms from the start disturbed by 0.4 rad
//!   (terminal penalty `Q_f = 1e4 I`, the problem of the Crocoddyl comparison in
//!   `tools/crocoddyl/`), initial guess the reference torques;
//! - `cold_2000_reference_guess`: the same from the reference states (`BoxDdp::set_guess`);
//! - `warm_resolve_50x10ms`: one warm re-solve of the MPC's receding horizon (50 knots of
//!   10 ms, 2 iterations), shifted by one knot after a solve, from a state 1 mrad off the plan.
//!
//! `cargo bench -p dualtrack-ocp --bench solve` (one thread: the solver is sequential).

#[path = "../tests/common/puma.rs"]
mod puma;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use ocp::{BoxDdp, Options, TerminalMode};
use std::hint::black_box;

fn cold(c: &mut Criterion) {
    let n = 2000;
    let (mut arm, cost, bounds, ur) = puma::problem(n, 1e4);
    let x0 = puma::disturbed_start(&cost, 0.4);
    let opts = Options {
        terminal: TerminalMode::Penalty,
        ..Options::default()
    };
    let mut ddp = BoxDdp::new(12, 6, n, opts).unwrap();
    let mut g = c.benchmark_group("box_ddp");
    g.sample_size(10);
    g.bench_function("cold_2000", |b| {
        b.iter(|| {
            ddp.set_controls(&ur).unwrap();
            black_box(ddp.solve(&mut arm, &cost, &bounds, &x0).unwrap())
        })
    });
    // The same solve started from the reference states (`set_guess`): the first step is the
    // reference's LQR feedback from x0, as Crocoddyl's FDDP starts from its infeasible guess.
    let xr: Vec<f64> = (0..=n).flat_map(|k| cost.x_ref(k).to_vec()).collect();
    g.bench_function("cold_2000_reference_guess", |b| {
        b.iter(|| {
            ddp.set_guess(&xr, &ur).unwrap();
            black_box(ddp.solve(&mut arm, &cost, &bounds, &x0).unwrap())
        })
    });
    g.finish();
}

/// The 50-knot horizon of the 10 ms reference starting at knot `k0`.
fn horizon(full: &ocp::TrackingCost, k0: usize, n: usize) -> ocp::TrackingCost {
    let xr: Vec<f64> = (k0..=k0 + n).flat_map(|k| full.x_ref(k).to_vec()).collect();
    let ur: Vec<f64> = (k0..k0 + n).flat_map(|k| full.u_ref(k).to_vec()).collect();
    let mut cost =
        ocp::TrackingCost::diagonal(n, 0.01, &puma::Q_DIAG, &puma::R_DIAG, &puma::Q_DIAG).unwrap();
    cost.set_reference(&xr, &ur).unwrap();
    cost
}

fn warm(c: &mut Criterion) {
    let n = 50;
    let (mut arm, full, bounds, _) = puma::problem(200, 1.0);
    let (first, next) = (horizon(&full, 0, n), horizon(&full, 1, n));
    let x0 = puma::disturbed_start(&first, 0.05);
    let mut solved = BoxDdp::new(12, 6, n, Options::default()).unwrap();
    let ur: Vec<f64> = (0..n).flat_map(|k| first.u_ref(k).to_vec()).collect();
    solved.set_controls(&ur).unwrap();
    solved.solve(&mut arm, &first, &bounds, &x0).unwrap();
    // The measured state one period later, 1 mrad off the plan.
    let mut x1 = solved.state(1).to_vec();
    x1[0] += 1e-3;
    let mut g = c.benchmark_group("box_ddp");
    g.bench_function("warm_resolve_50x10ms", |b| {
        b.iter_batched_ref(
            || {
                let mut d = solved.clone();
                d.shift(1);
                d.set_max_iter(2);
                d
            },
            |d| black_box(d.solve(&mut arm, &next, &bounds, &x1).unwrap()),
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

criterion_group!(benches, cold, warm);
criterion_main!(benches);
