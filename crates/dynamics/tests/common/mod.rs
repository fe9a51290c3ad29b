//! Random robots for property tests: DH chains (standard or modified) with revolute and
//! prismatic joints, positive-definite physically consistent inertias, armature and friction.
#![allow(dead_code)]

use dynamics::spatial::{Mat3, Transform, Vec3};
use dynamics::{Actuator, Coulomb, CoulombMode, DhLink, DhModelBuilder, Model};
use proptest::prelude::*;

pub mod chains;
pub mod trees;

/// One random link.
#[derive(Clone, Debug)]
pub struct LinkGen {
    pub prismatic: bool,
    pub a: f64,
    pub d: f64,
    pub alpha: f64,
    pub theta: f64,
    pub mass: f64,
    pub com: [f64; 3],
    /// Principal moments: two free, the third between |l1 - l2| and l1 + l2 (triangle inequality).
    pub moments: [f64; 3],
    /// Rotation of the principal axes (z-y-x angles).
    pub axes: [f64; 3],
    pub armature: f64,
    pub viscous: f64,
    pub coulomb: [f64; 2],
}

fn link_gen() -> impl Strategy<Value = LinkGen> {
    (
        prop::bool::weighted(0.25),
        (-0.6..0.6f64, -0.6..0.6f64, -3.2..3.2f64, -3.2..3.2f64),
        (0.1..4.0f64, prop::array::uniform3(-0.3..0.3f64)),
        (0.01..0.3f64, 0.01..0.3f64, 0.0..1.0f64),
        prop::array::uniform3(-3.2..3.2f64),
        (0.0..0.2f64, 0.0..0.5f64, 0.0..0.3f64, 0.0..0.3f64),
    )
        .prop_map(
            |(
                prismatic,
                (a, d, alpha, theta),
                (mass, com),
                (l1, l2, t),
                axes,
                (armature, viscous, cp, cn),
            )| {
                let lo = (l1 - l2).abs();
                let hi = l1 + l2;
                let l3 = lo + t * (hi - lo);
                LinkGen {
                    prismatic,
                    a,
                    d,
                    alpha,
                    theta,
                    mass,
                    com,
                    moments: [l1, l2, l3.max(1e-3)],
                    axes,
                    armature,
                    viscous,
                    coulomb: [cp, -cn],
                }
            },
        )
}

/// A chain of 1..=max links; `modified` picks the DH convention.
pub fn robot_gen(max: usize) -> impl Strategy<Value = (bool, Vec<LinkGen>)> {
    (prop::bool::ANY, prop::collection::vec(link_gen(), 1..=max))
}

/// The inertia tensor `R diag(l) R^T`.
pub fn tensor(l: &LinkGen) -> [[f64; 3]; 3] {
    let r = Mat3::rotation(&Vec3([0.0, 0.0, 1.0]), l.axes[0])
        * Mat3::rotation(&Vec3([0.0, 1.0, 0.0]), l.axes[1])
        * Mat3::rotation(&Vec3([1.0, 0.0, 0.0]), l.axes[2]);
    Mat3::diagonal(l.moments).congruence(&r).0
}

/// Builds the model; `smooth` selects tanh Coulomb friction (differentiable), `base` a base
/// transform, `gravity` the gravity vector.
pub fn build(
    modified: bool,
    links: &[LinkGen],
    smooth: bool,
    base: Transform<f64>,
    gravity: [f64; 3],
) -> Model {
    let mut b = if modified {
        DhModelBuilder::modified()
    } else {
        DhModelBuilder::standard()
    };
    b = b.gravity(gravity).base(base);
    if smooth {
        b = b.coulomb_mode(CoulombMode::Smooth { eps: 0.5 });
    }
    for l in links {
        let row = if l.prismatic {
            DhLink::prismatic(l.a, l.theta, l.alpha).offset(l.d)
        } else {
            DhLink::revolute(l.a, l.d, l.alpha).offset(l.theta)
        };
        let act = Actuator {
            armature: l.armature,
            viscous: l.viscous,
            coulomb: Coulomb {
                positive: l.coulomb[0],
                negative: l.coulomb[1],
            },
        };
        b = b.link(row.inertial(l.mass, l.com, tensor(l)).actuator(act));
    }
    b.build().expect("random robot is valid")
}

/// A random robot model with smooth friction, identity base, gravity -z.
pub fn model_of(modified: bool, links: &[LinkGen]) -> Model {
    build(
        modified,
        links,
        true,
        Transform::identity(),
        [0.0, 0.0, -9.81],
    )
}

/// A state vector strategy of length `n` in `[-r, r]`.
pub fn state(n: usize, r: f64) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-r..r, n)
}

/// Largest `|a - b| / max(1, |b|)`.
pub fn rel(a: &[f64], b: &[f64]) -> f64 {
    let mut worst = 0.0f64;
    for (x, y) in a.iter().zip(b) {
        worst = worst.max((x - y).abs() / y.abs().max(1.0));
    }
    worst
}

/// `tau`, `B` and `C` (column-major) by the generic RNEA on one dual `Dual<f64, W>` over all of
/// `(q, qd)` (`2 n <= W`): the reference for the specialised passes of `Workspace::linearize`.
pub fn generic_dual_bc<const W: usize>(
    m: &Model,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = m.dof();
    let dq: Vec<_> = (0..n)
        .map(|i| dual::Dual::<f64, W>::variable(q[i], i))
        .collect();
    let dqd: Vec<_> = (0..n).map(|i| dual::Dual::variable(qd[i], n + i)).collect();
    let dqdd: Vec<_> = qdd.iter().map(|&x| dual::Dual::constant(x)).collect();
    let mut data = dynamics::Data::<dual::Dual<f64, W>>::new(m);
    let tau = dynamics::algorithm::rnea(m, &mut data, &dq, &dqd, &dqdd).unwrap();
    let (mut b, mut c) = (vec![0.0; n * n], vec![0.0; n * n]);
    for i in 0..n {
        for j in 0..n {
            c[j * n + i] = tau[i].eps[j];
            b[j * n + i] = tau[i].eps[n + j];
        }
    }
    (tau.iter().map(|t| t.re).collect(), b, c)
}

/// Largest `|a - b|` over `max(1, max |b|)`: the norm-wise error, for matrices whose entries are
/// sums with cancellation (a small entry of a large matrix carries the round-off of its terms).
pub fn rel_normwise(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0f64, |m, y| m.max(y.abs()));
    let worst = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    worst / scale
}

/// Row-major copy of a matrix.
pub fn flat(m: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    let mut v = Vec::with_capacity(m.len());
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            v.push(m[(i, j)]);
        }
    }
    v
}

/// `x + h e_k`.
pub fn bump(x: &[f64], k: usize, h: f64) -> Vec<f64> {
    let mut y = x.to_vec();
    y[k] += h;
    y
}

/// Central difference `(f(+) - f(-)) / 2h` of two vectors.
pub fn central(plus: &[f64], minus: &[f64], h: f64) -> Vec<f64> {
    plus.iter()
        .zip(minus)
        .map(|(p, m)| (p - m) / (h + h))
        .collect()
}

/// `a . b`.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// A random robot `(modified DH?, links)` with three state vectors of its size.
pub type Case = ((bool, Vec<LinkGen>), Vec<f64>, Vec<f64>, Vec<f64>);

/// Robots of up to `max` links with `q` in [-1.5, 1.5], `qd` in [-2, 2], a third vector in [-3, 3].
pub fn cases(max: usize) -> impl Strategy<Value = Case> {
    robot_gen(max).prop_flat_map(|r| {
        let n = r.1.len();
        (Just(r), state(n, 1.5), state(n, 2.0), state(n, 3.0))
    })
}

/// Largest `|a - b| / max(1, |b|)` over the four second-order tensors.
pub fn tensors_rel(a: &dynamics::SecondOrder, b: &dynamics::SecondOrder) -> f64 {
    [
        rel(a.d2tau_dq2.as_slice(), b.d2tau_dq2.as_slice()),
        rel(a.d2tau_dq_dqd.as_slice(), b.d2tau_dq_dqd.as_slice()),
        rel(a.d2tau_dqd2.as_slice(), b.d2tau_dqd2.as_slice()),
        rel(a.dm_dq.as_slice(), b.dm_dq.as_slice()),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}
