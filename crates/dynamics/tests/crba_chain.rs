//! The f64 mass matrix of serial revolute-z chains with signed-permutation placements (the
//! chain kernel `crba_chain`: DH twists and offsets in multiples of `pi/2`) against the generic
//! CRBA run on `Dual<f64, 1>`, on random standard and modified DH arms of 1 to 9 links
//! (9 is past the kernel's 8-joint limit), with armature, random base transforms, and some
//! chains that leave the fast path (a prismatic joint, an offset that is not a multiple of
//! `pi/2`): `Workspace::mass_matrix`, the f64 `algorithm::crba`, and forward dynamics (whose
//! CRBA runs on the folded placements) must all agree with the generic code.

mod common;
use common::chains::{D1, chain_cases, lift, real, snapped_model};
use common::rel_normwise;
use dynamics::{Data, Workspace, algorithm};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn chain_mass_matrix_matches_the_generic_crba(
        ((modified, links), snap, keep_prismatic, base, q, qd, tau) in chain_cases()
    ) {
        let m = snapped_model(modified, &links, &snap, keep_prismatic, base);
        let mut ws = Workspace::new(&m);
        let mut d1 = Data::<D1>::new(&m);
        let mut d = Data::<f64>::new(&m);
        let (q1, qd1, tau1) = (lift(&q), lift(&qd), lift(&tau));

        let generic = real(algorithm::crba(&m, &mut d1, &q1).unwrap());
        let mm = ws.mass_matrix(&m, &q).unwrap().as_slice().to_vec();
        // The same sums in other orders: 45 eps. In 10,240 random cases one reached 5.3e-15
        // (24 eps, a diagonal entry summed from larger terms); none passed 1e-14 in 51,200.
        let tol = 1e-14;
        let err = rel_normwise(&mm, &generic);
        prop_assert!(err < tol, "mass_matrix {err:e}: {mm:?} vs {generic:?}");
        let mf = algorithm::crba(&m, &mut d, &q).unwrap().to_vec();
        let err = rel_normwise(&mf, &generic);
        prop_assert!(err < tol, "crba::<f64> {err:e}: {mf:?} vs {generic:?}");
        // Both triangles, exactly symmetric.
        let n = m.dof();
        for i in 0..n {
            for j in 0..n {
                prop_assert_eq!(mm[i * n + j], mm[j * n + i]);
            }
        }

        // Forward dynamics runs the chain kernel on the folded placements of the bias RNEA.
        let want = real(algorithm::forward_dynamics(&m, &mut d1, &q1, &qd1, &tau1).unwrap());
        let got = ws.forward_dynamics(&m, &q, &qd, &tau).unwrap().to_vec();
        let err = rel_normwise(&got, &want);
        prop_assert!(err < 1e-11, "forward_dynamics {err:e}: {got:?} vs {want:?}");
    }
}

/// The PUMA-560 (every twist `0` or `+-pi/2`, offsets zero) through the chain kernel, against
/// the generic CRBA on a grid of configurations, for the rigid and the full model.
#[test]
fn puma_mass_matrix_matches_the_generic_crba() {
    let mut worst = 0.0f64;
    for model in [puma560::rigid_model(), puma560::model()] {
        let mut ws = Workspace::new(&model);
        let mut d1 = Data::<D1>::new(&model);
        for k in 0..64 {
            let q: Vec<f64> = (0..6)
                .map(|i| ((k * 7 + i * 3) % 17) as f64 * 0.4 - 3.2)
                .collect();
            let generic = real(algorithm::crba(&model, &mut d1, &lift(&q)).unwrap());
            let mm = ws.mass_matrix(&model, &q).unwrap().as_slice().to_vec();
            worst = worst.max(rel_normwise(&mm, &generic));
        }
    }
    assert!(worst < 2e-15, "worst {worst:e}");
}
