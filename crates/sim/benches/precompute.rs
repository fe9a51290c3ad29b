//! Issue 6 bench 4: the gain precompute of the built-in PUMA-560 scenario (2 s at 1 kHz, 2001
//! knots): the nominal's linearizations (dual-number `state_space`, eq. 12-13) and the sweep
//! (eq. 29-40), continuous and discrete, through `sim::gains::gain_schedule`, the function the
//! program runs. A breakdown times the 2001 knot linearizations alone.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use dualtrack_sim as sim;
use dynamics::Workspace;
use sim::scenario::SweepMethod;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let s = common::setup();
    let model = &s.robot.control;
    let nominal = &*s.nominal;
    let n = nominal.n;
    // Sanity (untimed): each method produces a schedule on every knot; a method the sim crate
    // reports as unavailable is skipped with its error printed (never timed as a failure).
    let mut methods = Vec::new();
    for (name, method) in [
        ("continuous", SweepMethod::Continuous),
        ("discrete", SweepMethod::Discrete),
    ] {
        match sim::gains::gain_schedule(model, &s.scenario, nominal, method) {
            Ok(gs) => {
                assert_eq!(gs.len(), nominal.intervals + 1, "{name}");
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
    // Breakdown: F, G at the 2001 knots only (no sweep).
    let mut ws = Workspace::new(model);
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
    g.finish();
}

criterion_group!(precompute_benches, benches);
criterion_main!(precompute_benches);
