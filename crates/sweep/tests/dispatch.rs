//! The fixed-size backend's kernels run in the CPU's best instruction set (`simd`): the
//! schedules are those of the baseline build, bit for bit, for both sweeps.

mod common;

use common::{Ltv, grid};
use dualtrack_sweep::{
    FnModel, GainSchedule, SweepOptions, Terminal, sweep_continuous, sweep_discrete,
};
use nalgebra::DMatrix;

fn assert_same(a: &GainSchedule, b: &GainSchedule, what: &str) {
    assert_eq!(a.t, b.t, "{what}");
    for k in 0..a.t.len() {
        let bits = |m: &DMatrix<f64>| m.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a.k1[k]), bits(&b.k1[k]), "{what}: K1 at knot {k}");
        assert_eq!(bits(&a.k2[k]), bits(&b.k2[k]), "{what}: K2 at knot {k}");
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "debug builds run the baseline build only (`simd::dispatched!`): cargo test --release"
)]
fn the_accelerated_kernels_give_the_baseline_schedules() {
    if std::arch::is_x86_feature_detected!("avx2") && std::env::var_os("DUALTRACK_SIMD").is_none() {
        assert!(simd::is_accelerated(), "AVX2 present, not chosen");
    }
    let opts = SweepOptions::default();
    let both = |run: &dyn Fn() -> GainSchedule, what: &str| {
        let base = simd::with_arch(simd::baseline(), run);
        assert_same(&run(), &base, what);
    };
    // PUMA-sized (12 states, 6 inputs) with a full-state constraint, and a small random system
    // (4 states, 2 inputs: another compile-time size) with a free end.
    let ts = grid(0.0, 0.3, 300);
    let term = Terminal::full_state(DMatrix::identity(12, 12) * 0.5);
    let fill = common::puma_like_fill(11);
    let model = || FnModel::new(12, 6, fill.clone());
    both(
        &|| sweep_discrete(&mut model(), &term, &ts, &opts).unwrap(),
        "PUMA-like, discrete",
    );
    both(
        &|| sweep_continuous(&mut model(), &term, &ts, &opts).unwrap(),
        "PUMA-like, continuous",
    );
    let sys = Ltv::random(4, 2, 5);
    let free = Terminal::free(DMatrix::identity(4, 4));
    let ts = grid(0.0, 1.0, 100);
    both(
        &|| sweep_discrete(&mut sys.model(), &free, &ts, &opts).unwrap(),
        "LTV, discrete",
    );
    both(
        &|| sweep_continuous(&mut sys.model(), &free, &ts, &opts).unwrap(),
        "LTV, continuous",
    );
}
