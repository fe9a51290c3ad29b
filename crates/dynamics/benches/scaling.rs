//! Issue 6 bench 7: how cost grows with the number of joints, on random serial chains of
//! n = 6, 12, 24, 48 revolute joints (standard DH, physically consistent inertias, armature,
//! fixed seed).
//!
//! Group `scaling_linearize` (eq. 5-7, and eq. 12-13 for `state_space`):
//! - `workspace`: `Workspace::linearize`, the production path: `Dual<f64, 12>` RNEA passes over
//!   chunks of 12 of the `2n` inputs `(q, qd)` (`n / 6` passes) plus the f64 CRBA;
//! - `one_pass_2n`: a single RNEA pass on `Dual<f64, 2n>` through the public generic
//!   `algorithm::rnea` (the dual width is a const generic, so each n is its own instantiation:
//!   12, 24, 48, 96), plus the f64 CRBA;
//! - `state_space`: `Workspace::state_space` (`F`, `G`: forward dynamics, the linearisation at
//!   the resulting `qdd`, Cholesky solves).
//!
//! Group `scaling_sweep`: the continuous sweep (eq. 29-40), `2n` states, `n` inputs, on stage
//! matrices tabulated from the chain's own `state_space` along a smooth path (11 knots over
//! 10 ms, i.e. the 1 kHz controller period of the PUMA scenario, one RK4 step per interval,
//! terminal grading off: 10 RK4 steps), on
//! `Backend::Nalgebra` (stack buffers at n = 6, heap above) and `Backend::Faer`. The terminal
//! is free (`S_f = I`, p = 0, the `S` Riccati equation): with a full-state constraint `P` is
//! numerically singular at the first knot before `t_f` for the random 48-joint chain
//! (`QSingular`, rcond 0), and the sweep crate's own bench already times the constrained
//! (inverse) formulation against n.
//!
//! Growth exponents: fit `log t = a + k log n` to the medians (see BENCHMARKS.md).

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Criterion, criterion_group, criterion_main};
use dual::Dual;
use dynamics::{Data, DhLink, DhModelBuilder, Model, Workspace, algorithm};
use nalgebra::DMatrix;
use std::hint::black_box;
use sweep::{Backend, Stage, SweepOptions, Tabulated, Terminal, sweep_continuous};

const SIZES: [usize; 4] = [6, 12, 24, 48];
const SEED: u64 = 0x5CA1_1E06;

/// splitmix64 uniform in [0, 1).
fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    mul((z >> 11) as f64, div(1.0, (1u64 << 53) as f64))
}

/// `a * b` spelled out: with `dual`, nalgebra and faer loaded, rustc can overflow (E0275)
/// resolving a plain `f64 * f64` against dual's recursive scalar-operator impls.
#[inline]
fn mul(a: f64, b: f64) -> f64 {
    <f64 as core::ops::Mul<f64>>::mul(a, b)
}

/// `a / b` spelled out (see [`mul`]).
#[inline]
fn div(a: f64, b: f64) -> f64 {
    <f64 as core::ops::Div<f64>>::div(a, b)
}

fn range(state: &mut u64, lo: f64, hi: f64) -> f64 {
    uniform(state).mul_add(hi - lo, lo)
}

/// A random n-joint revolute chain. Link sizes shrink along the chain so a 48-joint arm stays
/// a few metres long; principal moments satisfy the triangle inequality.
fn chain(n: usize, state: &mut u64) -> Model {
    let mut b = DhModelBuilder::standard().gravity([0.0, 0.0, -9.81]);
    for i in 0..n {
        let s = div(1.0, 0.05f64.mul_add(i as f64, 1.0));
        let a = mul(range(state, 0.05, 0.3), s);
        let d = mul(range(state, -0.1, 0.1), s);
        let alpha = range(state, -3.1, 3.1);
        let mass = mul(range(state, 0.5, 5.0), s);
        let com = [
            mul(range(state, -0.5, 0.0), a),
            range(state, -0.05, 0.05),
            range(state, -0.05, 0.05),
        ];
        let l1 = range(state, 0.005, 0.05);
        let l2 = range(state, 0.005, 0.05);
        let l3 = range(state, (l1 - l2).abs(), l1 + l2).max(1e-3);
        let inertia = [[l1, 0.0, 0.0], [0.0, l2, 0.0], [0.0, 0.0, l3]];
        b = b.link(
            DhLink::revolute(a, d, alpha)
                .inertial(mass, com, inertia)
                .armature(range(state, 0.1, 0.5)),
        );
    }
    b.build().expect("random chain is valid")
}

/// A state of the chain: `q` in [-1, 1], `qd`, `qdd` in [-1, 1].
fn point(n: usize, state: &mut u64) -> [Vec<f64>; 3] {
    core::array::from_fn(|_| (0..n).map(|_| range(state, -1.0, 1.0)).collect())
}

/// Preallocated buffers of the one-pass `Dual<f64, W>` linearisation (`W = 2n`).
struct Wide<const W: usize> {
    data: Data<Dual<f64, W>>,
    dataf: Data<f64>,
    q: Vec<Dual<f64, W>>,
    qd: Vec<Dual<f64, W>>,
    qdd: Vec<Dual<f64, W>>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    a: DMatrix<f64>,
}

impl<const W: usize> Wide<W> {
    fn new(model: &Model) -> Self {
        let n = model.dof();
        assert_eq!(W, 2 * n, "dual width must be 2n");
        let z = Dual::constant(0.0);
        Wide {
            data: Data::new(model),
            dataf: Data::new(model),
            q: vec![z; n],
            qd: vec![z; n],
            qdd: vec![z; n],
            b: DMatrix::zeros(n, n),
            c: DMatrix::zeros(n, n),
            a: DMatrix::zeros(n, n),
        }
    }

    fn linearize(&mut self, model: &Model, q: &[f64], qd: &[f64], qdd: &[f64]) {
        let n = model.dof();
        for i in 0..n {
            self.q[i] = Dual::variable(q[i], i);
            self.qd[i] = Dual::variable(qd[i], n + i);
            self.qdd[i] = Dual::constant(qdd[i]);
        }
        let tau =
            algorithm::rnea(model, &mut self.data, &self.q, &self.qd, &self.qdd).expect("rnea");
        for i in 0..n {
            for j in 0..n {
                self.c[(i, j)] = tau[i].eps[j];
                self.b[(i, j)] = tau[i].eps[n + j];
            }
        }
        let m = algorithm::crba(model, &mut self.dataf, q).expect("crba");
        for i in 0..n {
            for j in 0..n {
                self.a[(i, j)] = m[i * n + j];
            }
        }
    }
}

fn max_abs_diff(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    a.iter()
        .zip(b.iter())
        .map(|(x, y): (&f64, &f64)| <f64 as core::ops::Sub>::sub(*x, *y).abs())
        .fold(0.0, f64::max)
}

fn bench_wide<const W: usize>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    model: &Model,
    x: &[Vec<f64>; 3],
) {
    let n = model.dof();
    let mut wide = Wide::<W>::new(model);
    // Sanity (untimed): the one-pass result equals the chunked production path.
    let mut ws = Workspace::new(model);
    let l = ws.linearize(model, &x[0], &x[1], &x[2]).expect("linearize");
    wide.linearize(model, &x[0], &x[1], &x[2]);
    let scale = l.c.amax().max(l.b.amax()).max(1.0);
    let diff = max_abs_diff(&wide.c, &l.c).max(max_abs_diff(&wide.b, &l.b));
    assert!(
        diff <= 1e-12 * scale,
        "n = {n}: one-pass vs chunked differ by {diff:e}"
    );
    g.bench_with_input(BenchmarkId::new("one_pass_2n", n), &n, |b, _| {
        b.iter(|| {
            wide.linearize(model, black_box(&x[0]), black_box(&x[1]), black_box(&x[2]));
            black_box(&wide.c);
        })
    });
}

/// Stage matrices of the chain along `q(t) = q0 + 0.3 sin(w t)` at `knots` times over `[0, tf]`:
/// `F`, `G` from `state_space` at the inverse-dynamics torque, `H_xx = I`, `H_tautau = 0.1 I`.
fn stages(model: &Model, q0: &[f64], knots: usize, tf: f64) -> (Vec<f64>, Vec<Stage>) {
    let n = model.dof();
    let mut ws = Workspace::new(model);
    let (mut t, mut out) = (Vec::new(), Vec::new());
    for k in 0..knots {
        let tk = div(mul(tf, k as f64), (knots - 1) as f64);
        let w: Vec<f64> = (0..n).map(|i| 0.1f64.mul_add(i as f64, 1.0)).collect();
        let q: Vec<f64> = (0..n)
            .map(|i| 0.3f64.mul_add(mul(w[i], tk).sin(), q0[i]))
            .collect();
        let qd: Vec<f64> = (0..n)
            .map(|i| mul(mul(0.3, w[i]), mul(w[i], tk).cos()))
            .collect();
        let qdd: Vec<f64> = (0..n)
            .map(|i| mul(mul(-0.3, mul(w[i], w[i])), mul(w[i], tk).sin()))
            .collect();
        let tau = ws
            .inverse_dynamics(model, &q, &qd, &qdd)
            .expect("id")
            .to_vec();
        let ss = ws.state_space(model, &q, &qd, &tau).expect("state space");
        let mut st = Stage::zeros(2 * n, n);
        st.f.copy_from(&ss.f);
        st.g.copy_from(&ss.g);
        st.hxx.fill_with_identity();
        st.huu.fill_with_identity();
        st.huu.scale_mut(0.1);
        t.push(tk);
        out.push(st);
    }
    (t, out)
}

fn benches(c: &mut Criterion) {
    let mut state = SEED;
    let models: Vec<(Model, [Vec<f64>; 3])> = SIZES
        .iter()
        .map(|&n| {
            let m = chain(n, &mut state);
            let x = point(n, &mut state);
            (m, x)
        })
        .collect();

    let mut g = c.benchmark_group("scaling_linearize");
    for (model, x) in &models {
        let n = model.dof();
        let mut ws = Workspace::new(model);
        g.bench_with_input(BenchmarkId::new("workspace", n), &n, |b, _| {
            b.iter(|| {
                let l = ws
                    .linearize(model, black_box(&x[0]), black_box(&x[1]), black_box(&x[2]))
                    .expect("linearize");
                black_box(l);
            })
        });
        match n {
            6 => bench_wide::<12>(&mut g, model, x),
            12 => bench_wide::<24>(&mut g, model, x),
            24 => bench_wide::<48>(&mut g, model, x),
            48 => bench_wide::<96>(&mut g, model, x),
            _ => unreachable!("sizes are fixed"),
        }
        let tau = ws
            .inverse_dynamics(model, &x[0], &x[1], &x[2])
            .expect("id")
            .to_vec();
        g.bench_with_input(BenchmarkId::new("state_space", n), &n, |b, _| {
            b.iter(|| {
                let ss = ws
                    .state_space(model, black_box(&x[0]), black_box(&x[1]), black_box(&tau))
                    .expect("state space");
                black_box(ss);
            })
        });
    }
    g.finish();

    let mut g = c.benchmark_group("scaling_sweep");
    g.sample_size(10);
    for (model, x) in &models {
        let n = model.dof();
        let (t, st) = stages(model, &x[0], 11, 0.01);
        let mut tab = Tabulated::new(t.clone(), st).expect("tabulated");
        let term = Terminal::free(DMatrix::identity(2 * n, 2 * n));
        for (name, backend) in [("nalgebra", Backend::Nalgebra), ("faer", Backend::Faer)] {
            let opts = SweepOptions {
                backend,
                substeps: 1,
                terminal_refinement: 1,
                ..SweepOptions::default()
            };
            // Sanity (untimed): the sweep succeeds and gives finite gains.
            let gs = sweep_continuous(&mut tab, &term, &t, &opts).expect("sweep");
            assert!(gs.k1.iter().all(|k| k.iter().all(|v| v.is_finite())));
            g.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| {
                    let gs = sweep_continuous(&mut tab, black_box(&term), black_box(&t), &opts)
                        .expect("sweep");
                    black_box(gs);
                })
            });
        }
    }
    g.finish();
}

criterion_group!(scaling_benches, benches);
criterion_main!(scaling_benches);
