//! Gradient of a 12-input function: one pass of `Dual<f64, 12>` vs central finite differences
//! (24 extra evaluations of the `f64` function).

use criterion::{Criterion, criterion_group, criterion_main};
use dual::{Dual, Scalar, gradient};
use std::hint::black_box;

const N: usize = 12;

/// A chain-like test function with transcendental terms (a stand-in for a dynamics evaluation):
/// `Σ sin(x_i) x_{i+1} + exp(-x_i²/2) + ln(1 + x_i²) + sqrt(1 + x_i x_{i+1}²)`.
fn f<S: Scalar>(x: [S; N]) -> S {
    let one = S::from_real(1.0);
    let half = S::from_real(0.5);
    let mut acc = S::zero();
    for i in 0..N {
        let xi = x[i];
        let xj = x[(i + 1) % N];
        acc += xi.sin() * xj + (-(xi * xi) * half).exp() + (one + xi * xi).ln();
        acc += (one + (xi * xj * xj).abs()).sqrt();
    }
    acc
}

fn fd_gradient(x: [f64; N], h: f64) -> (f64, [f64; N]) {
    let v = f(x);
    let mut g = [0.0; N];
    for i in 0..N {
        let (mut p, mut m) = (x, x);
        p[i] += h;
        m[i] -= h;
        g[i] = (f(p) - f(m)) / (2.0 * h);
    }
    (v, g)
}

fn bench(c: &mut Criterion) {
    let x: [f64; N] = core::array::from_fn(|i| 0.1 * i as f64 - 0.5);
    // sanity: both agree to FD accuracy
    let (_, gd) = gradient(f::<Dual<f64, N>>, x);
    let (_, gf) = fd_gradient(x, 1e-6);
    for i in 0..N {
        assert!(
            (gd[i] - gf[i]).abs() < 1e-6,
            "component {i}: {} vs {}",
            gd[i],
            gf[i]
        );
    }
    let mut group = c.benchmark_group("gradient_12");
    group.bench_function("f64_value", |b| b.iter(|| f(black_box(x))));
    group.bench_function("dual12", |b| {
        b.iter(|| gradient(f::<Dual<f64, N>>, black_box(x)))
    });
    group.bench_function("central_fd", |b| {
        b.iter(|| fd_gradient(black_box(x), black_box(1e-6)))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
