//! Sweep cost vs state dimension on both linear-algebra paths (continuous sweep, full-state
//! constraint, m = n/2, 10 knots, 4 RK4 substeps per knot, terminal grading off; 10 samples so
//! that n = 96 on nalgebra stays brief).
//!
//! `cargo bench -p dualtrack-sweep --bench sweep -- --warm-up-time 1 --measurement-time 2`

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use dualtrack_sweep::{Backend, FnModel, Stage, SweepOptions, Terminal, sweep_continuous};
use nalgebra::DMatrix;
use std::hint::black_box;

fn problem(n: usize) -> (usize, Stage) {
    let m = n / 2;
    let mut seed = 0x2545_F491_4F6C_DD1D_u64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut st = Stage::zeros(n, m);
    st.f = DMatrix::from_fn(n, n, |_, _| rnd()) / (n as f64).sqrt();
    st.g = DMatrix::from_fn(n, m, |_, _| rnd());
    st.hxx = DMatrix::identity(n, n);
    st.huu = DMatrix::identity(m, m);
    (m, st)
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("sweep_continuous");
    group.sample_size(10);
    let grid: Vec<f64> = (0..=10).map(|k| k as f64 * 0.002).collect();
    for n in [12, 24, 48, 96] {
        let (m, st) = problem(n);
        let term = Terminal::full_state(DMatrix::zeros(n, n));
        for (name, backend) in [("nalgebra", Backend::Nalgebra), ("faer", Backend::Faer)] {
            let opts = SweepOptions {
                backend,
                terminal_refinement: 1,
                ..SweepOptions::default()
            };
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| {
                    let mut model = FnModel::new(n, m, |_t, s: &mut Stage| {
                        s.f.copy_from(&st.f);
                        s.g.copy_from(&st.g);
                        s.hxx.copy_from(&st.hxx);
                        s.hxu.copy_from(&st.hxu);
                        s.huu.copy_from(&st.huu);
                        Ok(())
                    });
                    black_box(sweep_continuous(&mut model, &term, &grid, &opts).unwrap())
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
