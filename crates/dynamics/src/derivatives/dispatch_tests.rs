//! The builds for each instruction set ([`simd`]) of the derivative passes and the f64 inverse
//! dynamics agree bit for bit.

use super::chain_pass::{ChainBuffers, chain_rnea};
use super::chain_pass2::{Chain2Buffers, Tau, chain_rnea2};
use crate::model::{Coulomb, DhLink, DhModelBuilder};
use crate::spatial::{Transform, Vec3};
use core::f64::consts::FRAC_PI_2;
use dual::{Taylor2, tri};

/// A PUMA-like arm with armature and friction (every term of the passes), floor-mounted
/// (joint 0 vertical, gravity along -z, so `q_0` is cyclic).
fn arm() -> crate::Model {
    arm_with([0.0, 0.0, -9.81], Transform::identity())
}

/// [`arm`] with another gravity and base.
fn arm_with(gravity: [f64; 3], base: Transform<f64>) -> crate::Model {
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
    .fold(
        DhModelBuilder::standard().gravity(gravity).base(base),
        |b, (i, l)| {
            let m = 1.0 + i as f64;
            b.link(
                l.inertial(m, [0.05, -0.02 * m, 0.1], inertia)
                    .armature(0.2 / m)
                    .friction(0.5 + 0.1 * m, Coulomb::symmetric(0.3)),
            )
        },
    )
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
#[cfg_attr(
    debug_assertions,
    ignore = "debug builds run the baseline build only (`simd::dispatched!`): cargo test --release"
)]
fn the_chain_passes_give_the_same_bits_on_every_instruction_set() {
    let model = arm();
    if std::arch::is_x86_feature_detected!("avx2") && std::env::var_os("DUALTRACK_SIMD").is_none() {
        assert!(simd::is_accelerated(), "AVX2 present, not chosen");
    }
    let baseline = |f: &mut dyn FnMut()| simd::with_arch(simd::baseline(), f);
    let (mut base, mut fast) = (ChainBuffers::new(6), ChainBuffers::new(6));
    let (mut base2, mut fast2) = (Chain2Buffers::new(6), Chain2Buffers::new(6));
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    // Both layouts of the second-order pass: q_0 cyclic, and not (tilted gravity).
    let tilted = arm_with([0.5, 0.0, -9.8], Transform::identity());
    for [q, qd, qdd] in states(50) {
        base.set_angles(&model, &q);
        fast.set_angles(&model, &q);
        let chunk = &model.chunks[0];
        baseline(&mut || chain_rnea(&model, &mut base, &q, &qd, &qdd, chunk, true));
        chain_rnea(&model, &mut fast, &q, &qd, &qdd, chunk, true);
        for (a, b) in base.tau.iter().zip(&fast.tau) {
            assert_eq!(a.re.to_bits(), b.re.to_bits());
            assert_eq!(bits(&a.eps), bits(&b.eps), "first order at {q:?}");
        }
        for m in [&model, &tilted] {
            baseline(&mut || chain_rnea2(m, &mut base2, &q, &qd, &qdd));
            chain_rnea2(m, &mut fast2, &q, &qd, &qdd);
            let parts = |b: &Chain2Buffers| match b.tau() {
                Tau::All(t) => t.iter().flat_map(|f| all_parts(&f[2])).collect::<Vec<_>>(),
                Tau::Cyclic(t) => t.iter().flat_map(|f| all_parts(&f[2])).collect(),
            };
            assert_eq!(
                bits(&parts(&base2)),
                bits(&parts(&fast2)),
                "second order at {q:?}"
            );
        }
    }
}

/// Value, gradient and Hessian in one list.
fn all_parts<const N: usize, const H: usize>(t: &Taylor2<N, H>) -> Vec<f64> {
    let mut p = vec![t.re];
    p.extend(t.grad);
    p.extend(t.hess);
    p
}

/// With `q_0` cyclic (joint 0 vertical, gravity along it or none) the second-order pass runs
/// without `q_0`'s direction, and every other part is bit for bit that of the 12-direction
/// pass, whose parts along `q_0` are all exactly zero. A tilted gravity or base keeps the 12
/// directions.
#[test]
fn a_cyclic_first_joint_drops_its_direction_bit_for_bit() {
    let turned = Transform {
        rotation: crate::spatial::Mat3::rotation(&Vec3([0.0, 0.0, 1.0]), 0.7),
        translation: Vec3([0.1, -0.2, 0.5]),
    };
    let cyclic = [
        arm(),
        arm_with([0.0, 0.0, 0.0], Transform::identity()),
        arm_with([0.0, 0.0, 9.81], turned),
    ];
    let (mut narrow, mut wide) = (Chain2Buffers::new(6), Chain2Buffers::new(6));
    wide.keep_q0_direction = true;
    for model in &cyclic {
        for [q, qd, qdd] in states(20) {
            chain_rnea2(model, &mut narrow, &q, &qd, &qdd);
            chain_rnea2(model, &mut wide, &q, &qd, &qdd);
            let (Tau::Cyclic(n), Tau::All(w)) = (narrow.tau(), wide.tau()) else {
                panic!("expected the cyclic layout, then the 12 directions");
            };
            for (a, b) in n.iter().map(|f| &f[2]).zip(w.iter().map(|f| &f[2])) {
                assert_eq!(a.re.to_bits(), b.re.to_bits());
                assert_eq!(b.grad[0], 0.0);
                for (x, y) in a.grad.iter().zip(&b.grad[1..]) {
                    assert_eq!(x.to_bits(), y.to_bits(), "gradient at {q:?}");
                }
                for c in 0..12 {
                    for r in 0..c + 1 {
                        let h = b.hess[tri(r, c)];
                        if r == 0 {
                            assert_eq!(h, 0.0, "a part along q_0 at {q:?}");
                        } else {
                            let x = a.hess[tri(r - 1, c - 1)];
                            assert_eq!(x.to_bits(), h.to_bits(), "Hessian ({r}, {c}) at {q:?}");
                        }
                    }
                }
            }
        }
    }
    let tipped = Transform {
        rotation: crate::spatial::Mat3::rotation(&Vec3([1.0, 0.0, 0.0]), 0.1),
        translation: Vec3([0.0; 3]),
    };
    let (q, qd, qdd) = ([0.1; 6], [0.2; 6], [0.3; 6]);
    for model in [
        arm_with([1e-3, 0.0, -9.81], Transform::identity()),
        arm_with([0.0, 0.0, -9.81], tipped),
    ] {
        chain_rnea2(&model, &mut narrow, &q, &qd, &qdd);
        assert!(matches!(narrow.tau(), Tau::All(_)), "not cyclic");
    }
}

/// The f64 inverse dynamics, one state (the chain and the tree kernel) and four at a time,
/// gives the baseline build's bits.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "debug builds run the baseline build only (`simd::dispatched!`): cargo test --release"
)]
fn the_inverse_dynamics_gives_the_same_bits_on_every_instruction_set() {
    let panda = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/robots/panda.urdf"
    );
    let panda = crate::from_urdf_file(panda).unwrap();
    let numbers: Vec<f64> = states(60)
        .into_iter()
        .flat_map(|s| s.into_iter().flatten())
        .collect();
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    for model in [arm(), panda] {
        let n = model.dof();
        let rows = 9;
        let table = |k: usize| &numbers[k * rows * n..(k + 1) * rows * n];
        let (q, qd, qdd) = (table(0), table(1), table(2));
        let mut ws = crate::Workspace::new(&model);
        let mut run = || {
            let mut tau = vec![0.0; rows * n];
            ws.inverse_dynamics_rows(&model, q, qd, qdd, &mut tau)
                .unwrap();
            for r in 0..rows {
                let at = r * n..(r + 1) * n;
                let one = ws.inverse_dynamics(&model, &q[at.clone()], &qd[at.clone()], &qdd[at]);
                tau.extend_from_slice(one.unwrap());
            }
            tau
        };
        let base = simd::with_arch(simd::baseline(), &mut run);
        assert_eq!(bits(&base), bits(&run()), "{n} joints");
    }
}
