//! The second-order chain pass (`Workspace::second_order` on revolute z chains of up to six
//! joints, one `Taylor2` pass) against the generic hyper-dual passes
//! (`Workspace::second_order_nested`, `Dual<Dual<f64, 6>, 6>`): equal to rounding on random
//! chains and states, smooth and exact Coulomb friction, tilted gravity, a random base, and
//! floor-mounted chains whose `q_0` is cyclic.

mod common;
use common::*;
use dynamics::Workspace;
use dynamics::spatial::{Mat3, Transform, Vec3};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn chain_pass_matches_nested_duals(
        (modified, links) in robot_gen(6),
        smooth in prop::bool::ANY,
        base in prop::array::uniform4(-1.0..1.0f64),
        gravity in prop::array::uniform3(-10.0..10.0f64),
        state in prop::array::uniform3(prop::array::uniform6(-2.5..2.5f64)),
    ) {
        let links: Vec<_> = links.into_iter().map(|mut l| { l.prismatic = false; l }).collect();
        let n = links.len();
        let base = Transform {
            rotation: Mat3::rotation(&Vec3([0.0, 0.0, 1.0]), base[0])
                * Mat3::rotation(&Vec3([1.0, 0.0, 0.0]), base[1]),
            translation: Vec3([base[2], base[3], 0.5]),
        };
        let m = build(modified, &links, smooth, base, gravity);
        let (q, qd, qdd) = (&state[0][..n], &state[1][..n], &state[2][..n]);
        let mut ws = Workspace::new(&m);
        let chain = ws.second_order(&m, q, qd, qdd).unwrap().clone();
        let nested = ws.second_order_nested(&m, q, qd, qdd).unwrap().clone();
        let err = tensors_rel(&chain, &nested);
        prop_assert!(err < 1e-12, "relative difference {err:e}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// A floor-mounted chain (joint 0 vertical: base turned about z only, gravity along z, and
    /// for modified DH a first twist of 0), where `q_0` is cyclic and the chain pass runs
    /// without its direction: the same tensors as the nested passes, and the Hessian exactly
    /// zero along `q_0` (`tau` does not depend on it).
    #[test]
    fn chain_pass_matches_nested_duals_with_a_cyclic_first_joint(
        (modified, links) in robot_gen(6),
        smooth in prop::bool::ANY,
        base in prop::array::uniform3(-1.0..1.0f64),
        gz in -10.0..10.0f64,
        state in prop::array::uniform3(prop::array::uniform6(-2.5..2.5f64)),
    ) {
        let mut links: Vec<_> =
            links.into_iter().map(|mut l| { l.prismatic = false; l }).collect();
        links[0].alpha = 0.0;
        let n = links.len();
        let base = Transform {
            rotation: Mat3::rotation(&Vec3([0.0, 0.0, 1.0]), base[0]),
            translation: Vec3([base[1], base[2], 0.5]),
        };
        let m = build(modified, &links, smooth, base, [0.0, 0.0, gz]);
        let (q, qd, qdd) = (&state[0][..n], &state[1][..n], &state[2][..n]);
        let mut ws = Workspace::new(&m);
        let chain = ws.second_order(&m, q, qd, qdd).unwrap().clone();
        let nested = ws.second_order_nested(&m, q, qd, qdd).unwrap().clone();
        let err = tensors_rel(&chain, &nested);
        prop_assert!(err < 1e-12, "relative difference {err:e}");
        for i in 0..n {
            for j in 0..n {
                prop_assert_eq!(chain.d2tau_dq2.get(i, 0, j), 0.0);
                prop_assert_eq!(chain.d2tau_dq2.get(i, j, 0), 0.0);
                prop_assert_eq!(chain.d2tau_dq_dqd.get(i, 0, j), 0.0);
                // By the Christoffel identity from `d2 tau / dqd2`: zero up to rounding.
                prop_assert!(chain.dm_dq.get(i, j, 0).abs() < 1e-12);
            }
        }
    }
}

/// A model the chain pass does not apply to (a prismatic joint) goes the tree passes' way:
/// equal to the nested passes to rounding.
#[test]
fn other_models_use_the_tree_passes() {
    let link = LinkGen {
        prismatic: true,
        a: 0.1,
        d: 0.2,
        alpha: 0.3,
        theta: 0.4,
        mass: 1.0,
        com: [0.1, 0.0, 0.05],
        moments: [0.1, 0.2, 0.25],
        axes: [0.1, 0.2, 0.3],
        armature: 0.1,
        viscous: 0.2,
        coulomb: [0.1, -0.1],
    };
    let m = build(
        false,
        &[
            link.clone(),
            LinkGen {
                prismatic: false,
                ..link
            },
        ],
        true,
        Transform::identity(),
        [0.0, 0.0, -9.81],
    );
    let mut ws = Workspace::new(&m);
    let (q, qd, qdd) = ([0.3, -0.2], [0.5, 1.0], [0.1, -0.4]);
    let a = ws.second_order(&m, &q, &qd, &qdd).unwrap().clone();
    let b = ws.second_order_nested(&m, &q, &qd, &qdd).unwrap().clone();
    assert_eq!(m.kernel(), dynamics::Kernel::Tree);
    assert!(tensors_rel(&a, &b) < 1e-12);
}

/// A random tree of six revolute z joints (each body's parent a random earlier body or the
/// base), arbitrary placements and inertias, friction of both kinds.
fn tree(parents: &[f64; 6], geo: &[[f64; 6]; 6], smooth: bool) -> dynamics::Model {
    use dynamics::{Actuator, BodySpec, Coulomb, CoulombMode, ModelBuilder};
    let mut b = ModelBuilder::new().gravity([0.3, -1.0, -9.81]);
    if smooth {
        b = b.coulomb_mode(CoulombMode::Smooth { eps: 0.5 });
    }
    for (i, (&u, g)) in parents.iter().zip(geo).enumerate() {
        let mut s = BodySpec::new(format!("b{i}"));
        let p = (u * (i as f64 + 1.0)) as usize;
        s.parent = (p < i).then(|| format!("b{p}"));
        s.placement =
            Transform::from_rpy_xyz([g[0] * 3.0, g[1] * 3.0, g[2] * 3.0], [g[3], g[4], g[5]]);
        s.mass = 1.0 + g[0].abs();
        s.com = [0.1 * g[3], -0.2 * g[4], 0.15 * g[5]];
        s.inertia = Mat3::diagonal([0.1 + 0.05 * g[1].abs(), 0.12, 0.15])
            .congruence(&Mat3::rotation(&Vec3([0.0, 1.0, 0.0]), g[2]))
            .0;
        s.actuator = Actuator {
            armature: 0.1,
            viscous: 0.2 * g[4].abs(),
            coulomb: Coulomb {
                positive: 0.3,
                negative: -0.2,
            },
        };
        b = b.body(s);
    }
    b.build().expect("random tree is valid")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Trees, where a body's parent is not always the body before it (the chain pass then reads
    /// the parent's full-width buffers instead of the previous body's scratch).
    #[test]
    fn chain_pass_matches_nested_duals_on_trees(
        parents in prop::array::uniform6(0.0..1.0f64),
        geo in prop::array::uniform6(prop::array::uniform6(-1.0..1.0f64)),
        smooth in prop::bool::ANY,
        state in prop::array::uniform3(prop::array::uniform6(-2.5..2.5f64)),
    ) {
        let m = tree(&parents, &geo, smooth);
        let mut ws = Workspace::new(&m);
        let chain = ws.second_order(&m, &state[0], &state[1], &state[2]).unwrap().clone();
        let nested = ws.second_order_nested(&m, &state[0], &state[1], &state[2]).unwrap().clone();
        let err = tensors_rel(&chain, &nested);
        prop_assert!(err < 1e-12, "relative difference {err:e}");
    }
}

/// One workspace for two models of the same size with different placements: each call gives
/// the bits of a fresh workspace (the chain pass remakes its snapped placements from the
/// model it is given, not from the one it saw last).
#[test]
fn a_workspace_follows_the_model_it_is_given() {
    let parents = [0.0, 0.3, 0.5, 0.9, 0.2, 0.95];
    let geo = |s: f64| -> [[f64; 6]; 6] {
        std::array::from_fn(|i| std::array::from_fn(|j| (s * (i * 6 + j + 1) as f64).sin()))
    };
    let (m1, m2) = (
        tree(&parents, &geo(0.37), true),
        tree(&parents, &geo(0.71), false),
    );
    let (q, qd, qdd) = ([0.3, -0.2, 0.5, 1.0, -0.7, 0.4], [0.5; 6], [-0.1; 6]);
    let mut shared = Workspace::new(&m1);
    for m in [&m1, &m2, &m1] {
        let got = shared.second_order(m, &q, &qd, &qdd).unwrap().clone();
        let fresh = Workspace::new(m)
            .second_order(m, &q, &qd, &qdd)
            .unwrap()
            .clone();
        assert_eq!(got, fresh);
    }
    let a = Workspace::new(&m1)
        .second_order(&m1, &q, &qd, &qdd)
        .unwrap()
        .clone();
    let b = Workspace::new(&m2)
        .second_order(&m2, &q, &qd, &qdd)
        .unwrap()
        .clone();
    assert_ne!(a, b, "the two models differ");
}
