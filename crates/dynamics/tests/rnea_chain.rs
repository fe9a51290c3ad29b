//! The f64 inverse dynamics of serial revolute-z chains with signed-permutation placements
//! (the chain kernel `rnea_chain`: DH twists and offsets in multiples of `pi/2`) against the
//! generic RNEA run on `Dual<f64, 1>`, on random standard and modified DH arms of 1 to 9
//! links (9 is past the kernel's 8-joint limit), with armature, viscous and Coulomb friction,
//! random base transforms, and some chains that leave the fast path (a prismatic joint, an
//! offset that is not a multiple of `pi/2`): `Workspace::inverse_dynamics` and forward
//! dynamics (whose bias forces take the same kernel) must agree with the generic code.

mod common;
use common::chains::{D1, chain_cases, lift, real, snapped_model};
use common::rel_normwise;
use dynamics::{Data, DynamicsError, Workspace, algorithm};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn chain_inverse_dynamics_matches_the_generic_rnea(
        ((modified, links), snap, keep_prismatic, base, q, qd, qdd) in chain_cases()
    ) {
        let m = snapped_model(modified, &links, &snap, keep_prismatic, base);
        let mut ws = Workspace::new(&m);
        let mut d1 = Data::<D1>::new(&m);
        let (q1, qd1, qdd1) = (lift(&q), lift(&qd), lift(&qdd));

        let want = real(algorithm::rnea(&m, &mut d1, &q1, &qd1, &qdd1).unwrap());
        let got = ws.inverse_dynamics(&m, &q, &qd, &qdd).unwrap().to_vec();
        let err = rel_normwise(&got, &want);
        prop_assert!(err < 4e-14, "inverse_dynamics {err:e}: {got:?} vs {want:?}");
        // And against the f64 kernel `algorithm::rnea` runs (folded dense placements, the
        // path `inverse_dynamics` took before the chain kernel): the same round-off level.
        let mut d = Data::<f64>::new(&m);
        let old = algorithm::rnea(&m, &mut d, &q, &qd, &qdd).unwrap().to_vec();
        let err = rel_normwise(&got, &old);
        prop_assert!(err < 4e-14, "against the f64 kernel {err:e}: {got:?} vs {old:?}");

        // Forward dynamics' bias forces: `qdd` for the torques just computed.
        let tau1 = lift(&got);
        let want = real(algorithm::forward_dynamics(&m, &mut d1, &q1, &qd1, &tau1).unwrap());
        let fd = ws.forward_dynamics(&m, &q, &qd, &got).unwrap().to_vec();
        let err = rel_normwise(&fd, &want);
        prop_assert!(err < 1e-11, "forward_dynamics {err:e}: {fd:?} vs {want:?}");
    }
}

/// Non-finite inputs through the chain kernel: the error names the first one, as the input
/// checks did.
#[test]
fn puma_non_finite_inputs_are_reported() {
    let model = puma560::model();
    let mut ws = Workspace::new(&model);
    let ok = [0.1; 6];
    for (k, which) in ["q", "qd", "qdd"].into_iter().enumerate() {
        for index in 0..6 {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut x = [ok, ok, ok];
                x[k][index] = bad;
                let e = ws
                    .inverse_dynamics(&model, &x[0], &x[1], &x[2])
                    .unwrap_err();
                assert_eq!(e, DynamicsError::NonFiniteInput { what: which, index });
            }
        }
    }
}

/// The PUMA-560 through the chain kernel against the generic RNEA on a grid of states, for
/// the rigid and the full model.
#[test]
fn puma_inverse_dynamics_matches_the_generic_rnea() {
    let mut worst = 0.0f64;
    for model in [puma560::rigid_model(), puma560::model()] {
        let mut ws = Workspace::new(&model);
        let mut d1 = Data::<D1>::new(&model);
        for k in 0..64 {
            let st = |o: usize| -> Vec<f64> {
                (0..6)
                    .map(|i| ((k * 7 + i * 3 + o) % 17) as f64 * 0.4 - 3.2)
                    .collect()
            };
            let (q, qd, qdd) = (st(0), st(5), st(11));
            let want =
                real(algorithm::rnea(&model, &mut d1, &lift(&q), &lift(&qd), &lift(&qdd)).unwrap());
            let got = ws.inverse_dynamics(&model, &q, &qd, &qdd).unwrap().to_vec();
            worst = worst.max(rel_normwise(&got, &want));
        }
    }
    assert!(worst < 1e-14, "worst {worst:e}");
}
