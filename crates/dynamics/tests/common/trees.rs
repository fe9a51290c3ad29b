//! Random trees for property tests: revolute and prismatic joints about z, -x and arbitrary
//! axes, each body's parent a random earlier body or the base (or the previous body, for
//! chains), arbitrary placements, inertias, armature, viscous and Coulomb friction.
#![allow(dead_code)]

use dynamics::spatial::{Mat3, Transform, Vec3};
use dynamics::{Actuator, BodySpec, Coulomb, CoulombMode, JointKind, Model, ModelBuilder};
use proptest::prelude::*;

#[derive(Clone, Debug)]
pub struct Gen {
    pub parent: f64,
    pub prismatic: bool,
    /// 0: +z, 1: -x, otherwise the random direction `dir`.
    pub axis_kind: u8,
    pub dir: [f64; 3],
    pub rpy: [f64; 3],
    pub xyz: [f64; 3],
    pub mass: f64,
    pub com: [f64; 3],
    pub moments: [f64; 3],
    pub axes: [f64; 3],
    pub act: [f64; 4],
}

pub fn body_gen() -> impl Strategy<Value = Gen> {
    (
        (0.0..1.0f64, prop::bool::weighted(0.3), 0u8..4),
        prop::array::uniform3(-1.0..1.0f64),
        (
            prop::array::uniform3(-3.2..3.2f64),
            prop::array::uniform3(-0.5..0.5f64),
        ),
        (0.1..4.0f64, prop::array::uniform3(-0.3..0.3f64)),
        (
            prop::array::uniform3(0.01..0.3f64),
            prop::array::uniform3(-3.2..3.2f64),
        ),
        prop::array::uniform4(0.0..0.3f64),
    )
        .prop_map(
            |(
                (parent, prismatic, axis_kind),
                dir,
                (rpy, xyz),
                (mass, com),
                (moments, axes),
                act,
            )| {
                Gen {
                    parent,
                    prismatic,
                    axis_kind,
                    dir,
                    rpy,
                    xyz,
                    mass,
                    com,
                    moments,
                    axes,
                    act,
                }
            },
        )
}

pub fn model(gens: &[Gen], smooth: bool) -> Model {
    model_in(gens, smooth, [0.3, -1.0, -9.81])
}

/// [`model`] under the given gravity.
pub fn model_in(gens: &[Gen], smooth: bool, gravity: [f64; 3]) -> Model {
    let mut b = ModelBuilder::new().gravity(gravity);
    if smooth {
        b = b.coulomb_mode(CoulombMode::Smooth { eps: 0.5 });
    }
    for (i, g) in gens.iter().enumerate() {
        let mut s = BodySpec::new(format!("b{i}"));
        // A random earlier body (a tree, not only a chain), or the base.
        let p = (g.parent * (i as f64 + 1.0)) as usize;
        s.parent = (p < i).then(|| format!("b{p}"));
        s.kind = if g.prismatic {
            JointKind::Prismatic
        } else {
            JointKind::Revolute
        };
        s.axis = match g.axis_kind {
            0 => [0.0, 0.0, 1.0],
            1 => [-1.0, 0.0, 0.0],
            _ if g.dir.iter().map(|x| x * x).sum::<f64>() > 0.01 => g.dir,
            _ => [0.0, 1.0, 0.0],
        };
        s.placement = Transform::from_rpy_xyz(g.rpy, g.xyz);
        s.mass = g.mass;
        s.com = g.com;
        let r = Mat3::rotation(&Vec3([0.0, 0.0, 1.0]), g.axes[0])
            * Mat3::rotation(&Vec3([0.0, 1.0, 0.0]), g.axes[1])
            * Mat3::rotation(&Vec3([1.0, 0.0, 0.0]), g.axes[2]);
        let [l1, l2, t] = g.moments;
        let l3 = (l1 - l2).abs() + t * 2.0 * l1.min(l2);
        s.inertia = Mat3::diagonal([l1, l2, l3.max(1e-3)]).congruence(&r).0;
        s.actuator = Actuator {
            armature: g.act[0],
            viscous: g.act[1],
            coulomb: Coulomb {
                positive: g.act[2],
                negative: -g.act[3],
            },
        };
        b = b.body(s);
    }
    b.build().expect("random tree is valid")
}

pub type TreeCase = (Vec<Gen>, bool, Vec<f64>, Vec<f64>, Vec<f64>);

pub fn cases() -> impl Strategy<Value = TreeCase> {
    (prop::collection::vec(body_gen(), 1..=7), prop::bool::ANY).prop_flat_map(|(g, smooth)| {
        let n = g.len();
        let v = |r: f64| prop::collection::vec(-r..r, n);
        (Just(g), Just(smooth), v(1.5), v(2.0), v(3.0))
    })
}

/// `gens` with each body's parent the previous body (a serial chain).
pub fn as_chain(mut gens: Vec<Gen>) -> Vec<Gen> {
    for (i, g) in gens.iter_mut().enumerate().skip(1) {
        // `model` takes body floor(parent (i + 1)) as the parent.
        g.parent = (i as f64 - 0.5) / (i as f64 + 1.0);
    }
    gens
}

/// `gens` with the given parents (`None`: the base; each an earlier body).
pub fn with_parents(mut gens: Vec<Gen>, parents: &[Option<usize>]) -> Vec<Gen> {
    for (i, (g, p)) in gens.iter_mut().zip(parents).enumerate() {
        // `model` takes body floor(parent (i + 1)) as the parent, the base if that is >= i.
        g.parent = match p {
            Some(p) => (*p as f64 + 0.5) / (i as f64 + 1.0),
            None => 1.0 - 1e-9,
        };
    }
    gens
}

/// A torso joint carrying two 7-joint arms with a finger each and a 2-joint head (19
/// bodies, the shape of the `tree19` bench): three passes, two arm paths and the head's, each
/// with side subtrees on the torso.
pub fn humanoid_parents() -> Vec<Option<usize>> {
    let mut p = vec![None];
    for first in [1, 9] {
        p.push(Some(0));
        p.extend((first..first + 7).map(Some));
    }
    p.push(Some(0));
    p.push(Some(17));
    p
}
