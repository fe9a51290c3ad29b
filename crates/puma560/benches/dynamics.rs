//! PUMA-560 timings: RNEA, CRBA, forward dynamics, and the linearisation by dual numbers
//! against forward and central finite differences; second-order tensors and the costate
//! Hessian. Run briefly: `cargo bench -p dualtrack-puma560 --bench dynamics -- --warm-up-time 1 --measurement-time 2`.

use criterion::{Criterion, criterion_group, criterion_main};
use dynamics::Workspace;
use std::hint::black_box;

const Q: [f64; 6] = [0.3, 0.9, -2.1, 0.4, 0.7, -0.2];
const QD: [f64; 6] = [0.5, -0.4, 0.8, -1.0, 0.6, 0.9];
const QDD: [f64; 6] = [1.0, -2.0, 0.5, 1.5, -0.7, 0.3];

/// `C = dtau/dq`, `B = dtau/dqd` by finite differences of RNEA (`central`: 24 RNEA calls,
/// forward: 13), `A = M` by CRBA, into preallocated buffers.
fn fd_linearize(model: &dynamics::Model, ws: &mut Workspace, central: bool, out: &mut [f64; 72]) {
    let h = if central { 1e-6 } else { 1e-7 };
    let mut base = [0.0; 6];
    if !central {
        base.copy_from_slice(ws.inverse_dynamics(model, &Q, &QD, &QDD).unwrap());
    }
    let mut x = [Q, QD];
    for which in 0..2 {
        for k in 0..6 {
            let x0 = x[which][k];
            x[which][k] = x0 + h;
            let mut tp = [0.0; 6];
            tp.copy_from_slice(ws.inverse_dynamics(model, &x[0], &x[1], &QDD).unwrap());
            let tm = if central {
                x[which][k] = x0 - h;
                let mut t = [0.0; 6];
                t.copy_from_slice(ws.inverse_dynamics(model, &x[0], &x[1], &QDD).unwrap());
                t
            } else {
                base
            };
            x[which][k] = x0;
            let scale = if central { (h + h).recip() } else { h.recip() };
            for i in 0..6 {
                out[which * 36 + i * 6 + k] = (tp[i] - tm[i]) * scale;
            }
        }
    }
    black_box(ws.mass_matrix(model, &Q).unwrap());
}

fn bench(c: &mut Criterion) {
    let model = puma560::model();
    let mut ws = Workspace::new(&model);
    let tau: Vec<f64> = ws.inverse_dynamics(&model, &Q, &QD, &QDD).unwrap().to_vec();
    let lambda = [
        0.3, -0.2, 0.5, 0.1, -0.4, 0.6, 1.0, -0.5, 0.25, 0.8, -0.9, 0.7,
    ];
    let mut g = c.benchmark_group("puma560");
    g.bench_function("rnea", |b| {
        b.iter(|| black_box(ws.inverse_dynamics(&model, &Q, &QD, &QDD).unwrap()[0]))
    });
    g.bench_function("mass_matrix", |b| {
        b.iter(|| black_box(ws.mass_matrix(&model, &Q).unwrap()[(0, 0)]))
    });
    g.bench_function("forward_dynamics", |b| {
        b.iter(|| black_box(ws.forward_dynamics(&model, &Q, &QD, &tau).unwrap()[0]))
    });
    g.bench_function("forward_dynamics_aba", |b| {
        b.iter(|| black_box(ws.forward_dynamics_aba(&model, &Q, &QD, &tau).unwrap()[0]))
    });
    g.bench_function("forward_dynamics_crba", |b| {
        b.iter(|| black_box(ws.forward_dynamics_crba(&model, &Q, &QD, &tau).unwrap()[0]))
    });
    g.bench_function("linearize_dual", |b| {
        b.iter(|| black_box(ws.linearize(&model, &Q, &QD, &QDD).unwrap().c[(0, 0)]))
    });
    let mut out = [0.0; 72];
    g.bench_function("linearize_forward_fd", |b| {
        b.iter(|| {
            fd_linearize(&model, &mut ws, false, &mut out);
            black_box(out[0])
        })
    });
    g.bench_function("linearize_central_fd", |b| {
        b.iter(|| {
            fd_linearize(&model, &mut ws, true, &mut out);
            black_box(out[0])
        })
    });
    g.bench_function("state_space", |b| {
        b.iter(|| black_box(ws.state_space(&model, &Q, &QD, &tau).unwrap().f[(6, 0)]))
    });
    g.bench_function("second_order", |b| {
        b.iter(|| {
            black_box(
                ws.second_order(&model, &Q, &QD, &QDD)
                    .unwrap()
                    .d2tau_dq2
                    .get(0, 1, 1),
            )
        })
    });
    g.bench_function("costate_hessian", |b| {
        b.iter(|| {
            black_box(
                ws.costate_hessian(&model, &Q, &QD, &tau, &lambda)
                    .unwrap()
                    .xx[(0, 0)],
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
