//! The chain passes' builds for each instruction set ([`simd`]) agree bit for bit.

use super::chain_pass::{ChainBuffers, chain_rnea};
use super::chain_pass2::{Chain2Buffers, chain_rnea2};
use crate::model::{Coulomb, DhLink, DhModelBuilder};
use core::f64::consts::FRAC_PI_2;

/// A PUMA-like arm with armature and friction (every term of the passes).
fn arm() -> crate::Model {
    let inertia = [
        [0.03, 0.001, 0.0],
        [0.001, 0.02, 0.002],
        [0.0, 0.002, 0.025],
    ];
    let rev = |a, d, alpha| DhLink::revolute(a, d, alpha);
    [
        rev(0.0, 0.0, FRAC_PI_2),
        rev(0.43, 0.0, 0.0),
        rev(0.02, 0.15, -FRAC_PI_2),
        rev(0.0, 0.43, FRAC_PI_2),
        rev(0.0, 0.0, -FRAC_PI_2),
        rev(0.0, 0.0, 0.0),
    ]
    .into_iter()
    .enumerate()
    .fold(DhModelBuilder::standard(), |b, (i, l)| {
        let m = 1.0 + i as f64;
        b.link(
            l.inertial(m, [0.05, -0.02 * m, 0.1], inertia)
                .armature(0.2 / m)
                .friction(0.5 + 0.1 * m, Coulomb::symmetric(0.3)),
        )
    })
    .build()
    .unwrap()
}

/// The same pseudo-random states for every run (a fixed linear congruential sequence).
fn states(count: usize) -> Vec<[Vec<f64>; 3]> {
    let mut x = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        (x >> 11) as f64 / (1u64 << 53) as f64 * 6.0 - 3.0
    };
    (0..count)
        .map(|_| std::array::from_fn(|_| (0..6).map(|_| next()).collect()))
        .collect()
}

/// The dispatched build (AVX2 on this machine if it has it) gives the baseline's bits for
/// the value, every first derivative and every second derivative.
#[test]
fn the_chain_passes_give_the_same_bits_on_every_instruction_set() {
    let model = arm();
    if std::arch::is_x86_feature_detected!("avx2") && std::env::var_os("DUALTRACK_SIMD").is_none() {
        assert!(simd::is_accelerated(), "AVX2 present, not chosen");
    }
    let baseline = |f: &mut dyn FnMut()| simd::with_arch(simd::baseline(), f);
    let (mut base, mut fast) = (ChainBuffers::new(6), ChainBuffers::new(6));
    let (mut base2, mut fast2) = (Chain2Buffers::new(6), Chain2Buffers::new(6));
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    for [q, qd, qdd] in states(50) {
        baseline(&mut || chain_rnea(&model, &mut base, &q, &qd, &qdd, 0));
        chain_rnea(&model, &mut fast, &q, &qd, &qdd, 0);
        for (a, b) in base.tau.iter().zip(&fast.tau) {
            assert_eq!(a.re.to_bits(), b.re.to_bits());
            assert_eq!(bits(&a.eps), bits(&b.eps), "first order at {q:?}");
        }
        baseline(&mut || chain_rnea2(&model, &mut base2, &q, &qd, &qdd));
        chain_rnea2(&model, &mut fast2, &q, &qd, &qdd);
        for (a, b) in base2.tau.iter().zip(&fast2.tau) {
            assert_eq!(a.re.to_bits(), b.re.to_bits());
            assert_eq!(bits(&a.grad), bits(&b.grad), "gradient at {q:?}");
            assert_eq!(bits(&a.hess), bits(&b.hess), "Hessian at {q:?}");
        }
    }
}
