//! A turn of a revolute joint's placement about the joint's own axis is a shift of its angle:
//! `Model::finish` moves such turns into `Body::angle_offset` where that leaves a signed
//! permutation (URDF quarter turns written `1.57079632679`). A model whose placements carry
//! turns `theta_i` about their joints' axes equals, at `q`, the model without them at
//! `q + theta`, in every entry point, on chains and trees with prismatic joints among the
//! revolute ones, and gets the same kernel: the signed-permutation chain kernels for chains
//! of revolute joints with quarter-turn placements.

use dynamics::spatial::{Mat3, Transform, Vec3};
use dynamics::{Actuator, BodySpec, Coulomb, Kernel, Model, ModelBuilder, Workspace};
use proptest::prelude::*;

#[derive(Clone, Debug)]
struct Link {
    /// The previous body (a chain) or a random earlier one.
    parent: f64,
    prismatic: bool,
    /// A signed basis vector: `+x, -x, +y, -y, +z, -z`.
    axis: usize,
    /// The placement's rotation in quarter turns about x, y, z (rpy).
    quarters: [u8; 3],
    /// The turn about the joint's own axis (revolute joints).
    turn: f64,
    xyz: [f64; 3],
    mass: f64,
    com: [f64; 3],
    moments: [f64; 3],
    act: [f64; 3],
}

fn link() -> impl Strategy<Value = Link> {
    (
        (0.0..1.0f64, prop::bool::weighted(0.2), 0usize..6),
        (prop::array::uniform3(0u8..4), -3.2..3.2f64),
        prop::array::uniform3(-0.5..0.5f64),
        (0.1..4.0f64, prop::array::uniform3(-0.3..0.3f64)),
        (
            prop::array::uniform3(0.01..0.3f64),
            prop::array::uniform3(0.0..0.3f64),
        ),
    )
        .prop_map(
            |((parent, prismatic, axis), (quarters, turn), xyz, (mass, com), (moments, act))| {
                Link {
                    parent,
                    prismatic,
                    axis,
                    quarters,
                    turn,
                    xyz,
                    mass,
                    com,
                    moments,
                    act,
                }
            },
        )
}

fn axis(k: usize) -> [f64; 3] {
    let mut a = [0.0; 3];
    a[k / 2] = if k.is_multiple_of(2) { 1.0 } else { -1.0 };
    a
}

/// The arm with (`turned`) or without the turns; a chain or a tree.
fn arm(links: &[Link], turned: bool, chain: bool) -> Model {
    let mut b = ModelBuilder::new().gravity([0.3, -1.0, -9.81]);
    let q = std::f64::consts::FRAC_PI_2;
    for (i, l) in links.iter().enumerate() {
        let mut s = BodySpec::new(format!("b{i}"));
        let p = if chain {
            i.checked_sub(1)
        } else {
            let p = (l.parent * (i as f64 + 1.0)) as usize;
            (p < i).then_some(p)
        };
        s.parent = p.map(|p| format!("b{p}"));
        s.kind = if l.prismatic {
            dynamics::JointKind::Prismatic
        } else {
            dynamics::JointKind::Revolute
        };
        s.axis = axis(l.axis);
        let [a, bq, c] = l.quarters.map(|k| k as f64 * q);
        let base = Transform::from_rpy_xyz([a, bq, c], l.xyz);
        s.placement = if turned && !l.prismatic {
            Transform::new(
                base.rotation * Mat3::rotation(&Vec3(s.axis), l.turn),
                base.translation,
            )
        } else {
            base
        };
        s.mass = l.mass;
        s.com = l.com;
        let [l1, l2, t] = l.moments;
        s.inertia = Mat3::diagonal([l1, l2, (l1 - l2).abs() + t * 2.0 * l1.min(l2) + 1e-3]).0;
        s.actuator = Actuator {
            armature: l.act[0],
            viscous: l.act[1],
            coulomb: Coulomb {
                positive: l.act[2],
                negative: -l.act[2],
            },
        };
        b = b.body(s);
    }
    b.build().expect("a valid arm")
}

/// Largest `|a - b|` over `max(1, max |b|)`.
fn rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0f64, |m, y| m.max(y.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

type Case = (Vec<Link>, bool, [Vec<f64>; 3]);

fn cases() -> impl Strategy<Value = Case> {
    (
        prop::collection::vec(link(), 1..=9),
        prop::bool::weighted(0.7),
    )
        .prop_flat_map(|(links, chain)| {
            let n = links.len();
            let v = move |r: f64| prop::collection::vec(-r..r, n);
            (
                Just(links),
                Just(chain),
                (v(1.5), v(2.0), v(3.0)).prop_map(|(a, b, c)| [a, b, c]),
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn a_turn_about_the_joint_axis_is_a_shift_of_the_angle((links, chain, [q, qd, qdd]) in cases()) {
        let (turned, plain) = (arm(&links, true, chain), arm(&links, false, chain));
        prop_assert_eq!(turned.kernel(), plain.kernel());
        let revolute = links.iter().all(|l| !l.prismatic);
        if chain && revolute && links.len() <= 6 {
            prop_assert_eq!(turned.kernel(), Kernel::PermChain6);
        }
        let shifted: Vec<f64> = q
            .iter()
            .zip(&links)
            .map(|(x, l)| if l.prismatic { *x } else { x + l.turn })
            .collect();
        let (mut a, mut b) = (Workspace::new(&turned), Workspace::new(&plain));
        let tol = 1e-11;
        let ta = a.inverse_dynamics(&turned, &q, &qd, &qdd).unwrap().to_vec();
        let tb = b.inverse_dynamics(&plain, &shifted, &qd, &qdd).unwrap().to_vec();
        prop_assert!(rel(&ta, &tb) < tol, "tau {:?} vs {:?}", ta, tb);
        let ma = a.mass_matrix(&turned, &q).unwrap().as_slice().to_vec();
        let mb = b.mass_matrix(&plain, &shifted).unwrap().as_slice().to_vec();
        prop_assert!(rel(&ma, &mb) < tol, "M");
        let fa = a.forward_dynamics(&turned, &q, &qd, &qdd).unwrap().to_vec();
        let fb = b.forward_dynamics(&plain, &shifted, &qd, &qdd).unwrap().to_vec();
        prop_assert!(rel(&fa, &fb) < 1e-9, "qdd {:?} vs {:?}", fa, fb);
        let fa = a.forward_dynamics_aba(&turned, &q, &qd, &qdd).unwrap().to_vec();
        let fb = b.forward_dynamics_aba(&plain, &shifted, &qd, &qdd).unwrap().to_vec();
        prop_assert!(rel(&fa, &fb) < 1e-9, "ABA qdd {:?} vs {:?}", fa, fb);
        let la = a.linearize(&turned, &q, &qd, &qdd).unwrap().clone();
        let lb = b.linearize(&plain, &shifted, &qd, &qdd).unwrap();
        prop_assert!(rel(la.b.as_slice(), lb.b.as_slice()) < tol, "B");
        prop_assert!(rel(la.c.as_slice(), lb.c.as_slice()) < tol, "C");
        prop_assert!(rel(la.a.as_slice(), lb.a.as_slice()) < tol, "A");
        let sa = a.second_order(&turned, &q, &qd, &qdd).unwrap().clone();
        let sb = b.second_order(&plain, &shifted, &qd, &qdd).unwrap().clone();
        let na = a.second_order_nested(&turned, &q, &qd, &qdd).unwrap().clone();
        for (x, y, what) in [
            (&sa.d2tau_dq2, &sb.d2tau_dq2, "d2tau/dq2"),
            (&sa.d2tau_dq_dqd, &sb.d2tau_dq_dqd, "d2tau/dq dqd"),
            (&sa.d2tau_dqd2, &sb.d2tau_dqd2, "d2tau/dqd2"),
            (&sa.dm_dq, &sb.dm_dq, "dM/dq"),
            (&na.d2tau_dq2, &sb.d2tau_dq2, "nested d2tau/dq2"),
            (&na.dm_dq, &sb.dm_dq, "nested dM/dq"),
        ] {
            prop_assert!(rel(x.as_slice(), y.as_slice()) < 1e-10, "{}", what);
        }
        let ka = a.kinetic_energy(&turned, &q, &qd).unwrap();
        let kb = b.kinetic_energy(&plain, &shifted, &qd).unwrap();
        prop_assert!((ka - kb).abs() < tol * kb.abs().max(1.0));
        let ua = a.potential_energy(&turned, &q).unwrap();
        let ub = b.potential_energy(&plain, &shifted).unwrap();
        prop_assert!((ua - ub).abs() < tol * ub.abs().max(1.0));
        let (xa, xb) = (a.tool_frame(&turned, &q).unwrap(), b.tool_frame(&plain, &shifted).unwrap());
        let flat = |t: &Transform<f64>| {
            let mut v: Vec<f64> = t.rotation.0.iter().flatten().copied().collect();
            v.extend(t.translation.0);
            v
        };
        prop_assert!(rel(&flat(&xa), &flat(&xb)) < tol, "tool frame");
    }
}
