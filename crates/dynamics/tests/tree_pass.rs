//! The second-order tree passes (`Workspace::second_order` on every model with a centre of
//! mass per body that is not a revolute tree of at most six joints) against the generic
//! hyper-dual passes (`Workspace::second_order_nested`), on random trees and chains of up to
//! 14 bodies with revolute and prismatic joints about z, -x and arbitrary axes: more joints
//! than one pass carries, so the plans of several passes (chunk pairs, merged paths) are
//! exercised; the first-order chain pass on the same trees against the generic dual RNEA. And
//! which kernel each kind of model gets.

mod common;
use common::trees::{Gen, as_chain, body_gen, humanoid_parents, model, model_in, with_parents};
use common::{generic_dual_bc, rel_normwise, tensors_rel};
use dynamics::{Kernel, Workspace};
use proptest::prelude::*;

type Case = (Vec<Gen>, bool, bool, Vec<[Vec<f64>; 3]>);

/// A tree or a chain of 1..=14 bodies and three states.
fn cases() -> impl Strategy<Value = Case> {
    (
        prop::collection::vec(body_gen(), 1..=14),
        prop::bool::ANY,
        prop::bool::ANY,
    )
        .prop_flat_map(|(g, smooth, chain)| {
            let n = g.len();
            let v = move |r: f64| prop::collection::vec(-r..r, n);
            let state = (v(1.5), v(2.0), v(3.0)).prop_map(|(a, b, c)| [a, b, c]);
            (
                Just(g),
                Just(smooth),
                Just(chain),
                prop::collection::vec(state, 3),
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    /// Equal to rounding, and one workspace reused across states (the entries no pass writes
    /// stay exactly zero).
    #[test]
    fn tree_passes_match_nested_duals((gens, smooth, chain, states) in cases()) {
        let gens = if chain { as_chain(gens) } else { gens };
        let m = model(&gens, smooth);
        prop_assert_ne!(m.kernel(), Kernel::Generic);
        let (mut fast, mut slow) = (Workspace::new(&m), Workspace::new(&m));
        for [q, qd, qdd] in &states {
            let a = fast.second_order(&m, q, qd, qdd).unwrap().clone();
            let b = slow.second_order_nested(&m, q, qd, qdd).unwrap();
            let e = tensors_rel(&a, b);
            prop_assert!(e < 1e-11, "{:?}: {e:e}", m.kernel());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]

    /// A torso with two arms and a head: the passes that reuse the force a side subtree (the
    /// other arm, the head) sent the torso in an earlier pass, instead of running it again;
    /// with the torso turning about gravity (its `q` cyclic, without a direction) or not, or
    /// prismatic (always cyclic).
    #[test]
    fn side_subtrees_kept_between_passes_match_nested_duals(
        gens in prop::collection::vec(body_gen(), 19),
        (smooth, torso) in (prop::bool::ANY, 0..3u8),
        state in (prop::collection::vec(-1.5..1.5f64, 19), prop::collection::vec(-2.0..2.0f64, 19), prop::collection::vec(-3.0..3.0f64, 19)),
    ) {
        let mut gens = with_parents(gens, &humanoid_parents());
        let gravity = if torso == 1 {
            // Vertical: about z, gravity along -z, the placement a translation.
            gens[0].axis_kind = 0;
            gens[0].prismatic = false;
            gens[0].rpy = [0.0; 3];
            [0.0, 0.0, -9.81]
        } else {
            gens[0].prismatic = torso == 2;
            [0.3, -1.0, -9.81]
        };
        let m = model_in(&gens, smooth, gravity);
        let parents: Vec<_> = m.bodies().iter().map(|b| b.parent).collect();
        prop_assert_eq!(parents, humanoid_parents());
        let (q, qd, qdd) = state;
        let (mut fast, mut slow) = (Workspace::new(&m), Workspace::new(&m));
        let a = fast.second_order(&m, &q, &qd, &qdd).unwrap().clone();
        let b = slow.second_order_nested(&m, &q, &qd, &qdd).unwrap();
        let e = tensors_rel(&a, b);
        prop_assert!(e < 1e-11, "{:?}: {e:e}", m.kernel());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    /// The first-order chain pass on trees (widths that follow the ancestors and the subtree,
    /// prismatic joints, up to three chunks whose later ones reuse the first one's plain
    /// values), one workspace across states: `Workspace::linearize` equals the generic dual
    /// RNEA to rounding.
    #[test]
    fn tree_linearization_matches_generic_duals((gens, smooth, chain, states) in cases()) {
        let gens = if chain { as_chain(gens) } else { gens };
        let m = model(&gens, smooth);
        let mut ws = Workspace::new(&m);
        for [q, qd, qdd] in &states {
            let lin = ws.linearize(&m, q, qd, qdd).unwrap();
            let (tau, b, c) = generic_dual_bc::<28>(&m, q, qd, qdd);
            prop_assert!(rel_normwise(&lin.tau, &tau) < 1e-13);
            prop_assert!(rel_normwise(lin.b.as_slice(), &b) < 1e-13, "B {:?} vs {:?}", lin.b.as_slice(), b);
            prop_assert!(rel_normwise(lin.c.as_slice(), &c) < 1e-13, "C {:?} vs {:?}", lin.c.as_slice(), c);
        }
    }
}

fn robot(name: &str) -> dynamics::Model {
    let path = format!(
        "{}/../../../shared/robots/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    dynamics::from_urdf_file(&path).unwrap()
}

/// The one dispatch point: the kernel each kind of model gets when it is built.
#[test]
fn each_model_gets_its_kernel() {
    let puma = dynamics::from_urdf_file(format!(
        "{}/../puma560/urdf/puma560.urdf",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    assert_eq!(puma.kernel(), Kernel::PermChain6);
    // Axes along z and y in the file, aligned to z; its quarter turns about the joints' axes
    // (rpy = 1.57079632679, not exactly pi/2) moved into the joint angles: signed permutations.
    assert_eq!(robot("ur5").kernel(), Kernel::PermChain6);
    // Seven revolute joints and two prismatic fingers on the hand: a tree.
    assert_eq!(robot("panda").kernel(), Kernel::Tree);
    let gens: Vec<Gen> = (0..9)
        .map(|i| Gen {
            parent: 0.0,
            prismatic: i == 8,
            axis_kind: (i % 3) as u8,
            dir: [0.0, 1.0, 0.0],
            rpy: [0.3 * i as f64, 0.0, 0.0],
            xyz: [0.0, 0.1, 0.2],
            mass: 1.0,
            com: [0.0, 0.0, 0.1],
            moments: [0.1, 0.1, 0.5],
            axes: [0.0; 3],
            act: [0.0; 4],
        })
        .collect();
    // Six revolute joints, any placements, as a chain and as a tree (all on the base).
    assert_eq!(
        model(&as_chain(gens[..6].to_vec()), false).kernel(),
        Kernel::Revolute6
    );
    assert_eq!(model(&gens[..6], false).kernel(), Kernel::Revolute6);
    assert_eq!(
        model(&as_chain(gens[..8].to_vec()), false).kernel(),
        Kernel::Tree
    );
    assert_eq!(model(&as_chain(gens.clone()), false).kernel(), Kernel::Tree);
}

/// `n` bodies whose axes cycle through +z, -x and the direction (0, 1, 0), the last joint
/// prismatic (parents set by `as_chain` or by the test).
fn mixed_bodies(n: usize) -> Vec<Gen> {
    (0..n)
        .map(|i| Gen {
            parent: 0.0,
            prismatic: i == n - 1,
            axis_kind: (i % 3) as u8,
            dir: [0.0, 1.0, 0.0],
            rpy: [0.3 * i as f64, 0.1, 0.0],
            xyz: [0.0, 0.1, 0.2],
            mass: 1.0 + i as f64,
            com: [0.0, 0.05, 0.1],
            moments: [0.1, 0.1, 0.5],
            axes: [0.0; 3],
            act: [0.1; 4],
        })
        .collect()
}

/// One workspace handed two models of the same dof whose second-order kernels differ (the
/// chain pass, then the tree passes, then the chain pass again) gives each model's tensors.
#[test]
fn a_workspace_follows_models_with_other_kernels() {
    let gens = mixed_bodies(6);
    let mut revolute = gens.clone();
    revolute[5].prismatic = false;
    let (chain, tree) = (
        model(&as_chain(revolute), false),
        model(&as_chain(gens), false),
    );
    assert_eq!(chain.kernel(), Kernel::Revolute6);
    assert_eq!(tree.kernel(), Kernel::Tree);
    let (q, qd, qdd) = ([0.3; 6], [-0.2; 6], [0.5; 6]);
    let mut shared = Workspace::new(&chain);
    for m in [&chain, &tree, &chain] {
        let got = shared.second_order(m, &q, &qd, &qdd).unwrap().clone();
        let want = Workspace::new(m)
            .second_order_nested(m, &q, &qd, &qdd)
            .unwrap()
            .clone();
        assert!(tensors_rel(&got, &want) < 1e-11, "{:?}", m.kernel());
    }
}

/// One workspace handed tree models of the same dof with different plans (a chain with a
/// prismatic joint, and a torso with two branches): each call's tensors are the model's, not
/// partly the previous plan's (the passes write only their plan's pattern of entries).
#[test]
fn a_workspace_follows_trees_with_other_plans() {
    let gens = mixed_bodies(8);
    let branches = [
        None,
        Some(0),
        Some(1),
        Some(2),
        Some(0),
        Some(4),
        Some(5),
        Some(6),
    ];
    let (chain, tree) = (
        model(&as_chain(gens.clone()), false),
        model(&with_parents(gens, &branches), false),
    );
    assert_eq!(
        (chain.kernel(), tree.kernel()),
        (Kernel::Tree, Kernel::Tree)
    );
    let (q, qd, qdd) = ([0.3; 8], [-0.2; 8], [0.5; 8]);
    let mut shared = Workspace::new(&chain);
    for m in [&chain, &tree, &chain, &tree] {
        let got = shared.second_order(m, &q, &qd, &qdd).unwrap().clone();
        let want = Workspace::new(m)
            .second_order_nested(m, &q, &qd, &qdd)
            .unwrap()
            .clone();
        assert!(tensors_rel(&got, &want) < 1e-11, "{:?}", m.bodies().len());
    }
}
