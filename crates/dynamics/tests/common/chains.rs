//! Random serial revolute-z chains with signed-permutation placements (DH twists and offsets
//! snapped to quarter turns), for the tests of the f64 chain kernels against the generic code.

use super::{LinkGen, build, robot_gen, state};
use core::f64::consts::FRAC_PI_2;
use dual::Dual;
use dynamics::Model;
use dynamics::spatial::Transform;
use proptest::prelude::*;

pub type D1 = Dual<f64, 1>;

/// Per link: twist and offset as quarter turns (`-1..=2`), and whether the offset is snapped.
pub type Snap = (i8, i8, bool);

/// A random arm, how each link is snapped, whether prismatic joints are kept, a base
/// transform (rpy, xyz), and `q`, `qd`, `tau`.
pub type ChainCase = (
    (bool, Vec<LinkGen>),
    Vec<Snap>,
    bool,
    ([f64; 3], [f64; 3]),
    Vec<f64>,
    Vec<f64>,
    Vec<f64>,
);

pub fn chain_cases() -> impl Strategy<Value = ChainCase> {
    robot_gen(9).prop_flat_map(|r| {
        let n = r.1.len();
        let snap = (-1i8..=2, -1i8..=2, prop::bool::weighted(0.9));
        (
            Just(r),
            prop::collection::vec(snap, n),
            prop::bool::weighted(0.15),
            (
                prop::array::uniform3(-3.2..3.2f64),
                prop::array::uniform3(-1.0..1.0f64),
            ),
            state(n, 3.2),
            state(n, 2.0),
            state(n, 3.0),
        )
    })
}

/// The arm with twists snapped to quarter turns, offsets snapped where `Snap` says so, and
/// prismatic joints only if `keep_prismatic`.
pub fn snapped_model(
    modified: bool,
    links: &[LinkGen],
    snap: &[Snap],
    keep_prismatic: bool,
    base: ([f64; 3], [f64; 3]),
) -> Model {
    let links: Vec<LinkGen> = links
        .iter()
        .zip(snap)
        .map(|(l, &(alpha, theta, snapped))| {
            let mut l = l.clone();
            l.alpha = f64::from(alpha) * FRAC_PI_2;
            if snapped {
                l.theta = f64::from(theta) * FRAC_PI_2;
            }
            l.prismatic &= keep_prismatic;
            l
        })
        .collect();
    let base = Transform::from_rpy_xyz(base.0, base.1);
    build(modified, &links, true, base, [0.0, 0.0, -9.81])
}

pub fn lift(x: &[f64]) -> Vec<D1> {
    x.iter().map(|&v| D1::constant(v)).collect()
}

pub fn real(x: &[D1]) -> Vec<f64> {
    x.iter().map(|v| v.re).collect()
}
