//! Dual-number derivatives against central finite differences on random robots (DH chains,
//! standard and modified, revolute and prismatic joints, smooth Coulomb friction).

mod common;
use common::*;
use dynamics::Workspace;
use proptest::prelude::*;

const H: f64 = 1e-6;
const TOL: f64 = 2e-5;

fn inputs() -> impl Strategy<Value = Case> {
    cases(5)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Eq. (6): `C = dtau/dq`, `B = dtau/dqd`, `A = dtau/dqdd` vs central differences of RNEA.
    #[test]
    fn linearize_matches_central_differences(((modified, links), q, qd, qdd) in inputs()) {
        let m = model_of(modified, &links);
        let n = m.dof();
        let mut ws = Workspace::new(&m);
        let lin = ws.linearize(&m, &q, &qd, &qdd).unwrap().clone();
        let tau0 = ws.inverse_dynamics(&m, &q, &qd, &qdd).unwrap().to_vec();
        prop_assert!(rel(&lin.tau, &tau0) < 1e-12);
        for k in 0..n {
            for (which, mat) in [(0, &lin.c), (1, &lin.b), (2, &lin.a)] {
                let mut args_p = [q.clone(), qd.clone(), qdd.clone()];
                let mut args_m = args_p.clone();
                args_p[which] = bump(&args_p[which], k, H);
                args_m[which] = bump(&args_m[which], k, -H);
                let tp = ws.inverse_dynamics(&m, &args_p[0], &args_p[1], &args_p[2]).unwrap().to_vec();
                let tm = ws.inverse_dynamics(&m, &args_m[0], &args_m[1], &args_m[2]).unwrap().to_vec();
                let fd = central(&tp, &tm, H);
                let col: Vec<f64> = (0..n).map(|i| mat[(i, k)]).collect();
                prop_assert!(rel(&col, &fd) < TOL, "input {} column {}: {:?} vs {:?}", which, k, col, fd);
            }
        }
    }

    /// Eq. (12)-(13): `F = df/dx`, `G = df/dtau` vs central differences of forward dynamics.
    #[test]
    fn state_space_matches_central_differences(((modified, links), q, qd, tau) in inputs()) {
        let m = model_of(modified, &links);
        let n = m.dof();
        let mut ws = Workspace::new(&m);
        let ss = ws.state_space(&m, &q, &qd, &tau).unwrap().clone();
        let x: Vec<f64> = q.iter().chain(&qd).chain(&tau).copied().collect();
        for k in 0..3 * n {
            let xp = bump(&x, k, H);
            let xm = bump(&x, k, -H);
            let fp = ws.forward_dynamics(&m, &xp[..n], &xp[n..2 * n], &xp[2 * n..]).unwrap().to_vec();
            let fm = ws.forward_dynamics(&m, &xm[..n], &xm[n..2 * n], &xm[2 * n..]).unwrap().to_vec();
            let fd = central(&fp, &fm, H);
            let col: Vec<f64> = (0..n).map(|i| if k < 2 * n { ss.f[(n + i, k)] } else { ss.g[(n + i, k - 2 * n)] }).collect();
            let scale = fd.iter().fold(1.0f64, |a, v| a.max(v.abs()));
            let err = col.iter().zip(&fd).fold(0.0f64, |a, (c, f)| a.max((*c - *f).abs()));
            prop_assert!(err < TOL * scale, "column {}: {:?} vs {:?}", k, col, fd);
        }
    }

    /// `state_space_at_acceleration_into` writes the bits of `state_space_at_acceleration`
    /// into the caller's slices, and refuses slices of the wrong length.
    #[test]
    fn state_space_into_slices_is_the_workspace_state_space(((modified, links), q, qd, qdd) in inputs()) {
        let m = model_of(modified, &links);
        let n = m.dof();
        let mut ws = Workspace::new(&m);
        let ss = ws.state_space_at_acceleration(&m, &q, &qd, &qdd).unwrap().clone();
        let (mut f, mut g) = (vec![f64::NAN; 4 * n * n], vec![f64::NAN; 2 * n * n]);
        ws.state_space_at_acceleration_into(&m, &q, &qd, &qdd, &mut f, &mut g).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        prop_assert_eq!(bits(&f), bits(ss.f.as_slice()));
        prop_assert_eq!(bits(&g), bits(ss.g.as_slice()));
        let short = ws.state_space_at_acceleration_into(&m, &q, &qd, &qdd, &mut f[1..], &mut g);
        prop_assert!(short.is_err());
    }

    /// Second-order tensors vs central differences of the (exact) first derivatives.
    #[test]
    fn second_order_matches_differences_of_first(((modified, links), q, qd, qdd) in inputs()) {
        let m = model_of(modified, &links);
        let n = m.dof();
        let mut ws = Workspace::new(&m);
        let so = ws.second_order(&m, &q, &qd, &qdd).unwrap().clone();
        for k in 0..n {
            let lp = ws.linearize(&m, &bump(&q, k, H), &qd, &qdd).unwrap().clone();
            let lm = ws.linearize(&m, &bump(&q, k, -H), &qd, &qdd).unwrap().clone();
            let dc = central(&flat(&lp.c), &flat(&lm.c), H);
            let da = central(&flat(&lp.a), &flat(&lm.a), H);
            let lp = ws.linearize(&m, &q, &bump(&qd, k, H), &qdd).unwrap().clone();
            let lm = ws.linearize(&m, &q, &bump(&qd, k, -H), &qdd).unwrap().clone();
            let dcv = central(&flat(&lp.c), &flat(&lm.c), H);
            let dbv = central(&flat(&lp.b), &flat(&lm.b), H);
            let mut got = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
            for i in 0..n {
                for j in 0..n {
                    got[0].push(so.d2tau_dq2.get(i, j, k));
                    got[1].push(so.dm_dq.get(i, j, k));
                    got[2].push(so.d2tau_dq_dqd.get(i, j, k));
                    got[3].push(so.d2tau_dqd2.get(i, j, k));
                }
            }
            prop_assert!(rel(&got[0], &dc) < TOL, "d2tau/dq2 k={}", k);
            prop_assert!(rel(&got[1], &da) < TOL, "dM/dq k={}", k);
            prop_assert!(rel(&got[2], &dcv) < TOL, "d2tau/dq dqd k={}", k);
            prop_assert!(rel(&got[3], &dbv) < TOL, "d2tau/dqd2 k={}", k);
            // Symmetry of d2tau/dq2 in (j, k).
            for i in 0..n {
                for j in 0..n {
                    prop_assert_eq!(so.d2tau_dq2.get(i, j, k), so.d2tau_dq2.get(i, k, j));
                }
            }
        }
    }

    /// Eq. (24): the costate-weighted Hessian of f(x, tau) vs central differences of the exact
    /// gradient `(F^T lambda, G^T lambda)`.
    #[test]
    fn costate_hessian_matches_differences_of_gradient(((modified, links), q, qd, tau) in inputs(), seed in 0u64..1000) {
        let m = model_of(modified, &links);
        let n = m.dof();
        let lambda: Vec<f64> = (0..2 * n).map(|i| ((i as f64 + 1.0) * (seed as f64 + 0.5)).sin()).collect();
        let mut ws = Workspace::new(&m);
        let ch = ws.costate_hessian(&m, &q, &qd, &tau, &lambda).unwrap().clone();
        let z: Vec<f64> = q.iter().chain(&qd).chain(&tau).copied().collect();
        let grad = |ws: &mut Workspace, z: &[f64]| -> Vec<f64> {
            let ss = ws.state_space(&m, &z[..n], &z[n..2 * n], &z[2 * n..]).unwrap();
            let mut g = vec![0.0; 3 * n];
            for c in 0..3 * n {
                for r in 0..2 * n {
                    let d = if c < 2 * n { ss.f[(r, c)] } else { ss.g[(r, c - 2 * n)] };
                    g[c] += lambda[r] * d;
                }
            }
            g
        };
        for k in 0..3 * n {
            let gp = grad(&mut ws, &bump(&z, k, H));
            let gm = grad(&mut ws, &bump(&z, k, -H));
            let fd = central(&gp, &gm, H);
            let col: Vec<f64> = (0..3 * n)
                .map(|r| match (r < 2 * n, k < 2 * n) {
                    (true, true) => ch.xx[(r, k)],
                    (true, false) => ch.xtau[(r, k - 2 * n)],
                    (false, true) => ch.xtau[(k, r - 2 * n)],
                    (false, false) => ch.tautau[(r - 2 * n, k - 2 * n)],
                })
                .collect();
            let scale = fd.iter().fold(1.0f64, |a, v| a.max(v.abs()));
            let err = col.iter().zip(&fd).fold(0.0f64, |a, (c, f)| a.max((*c - *f).abs()));
            prop_assert!(err < TOL * scale, "column {}: {:?} vs {:?}", k, col, fd);
        }
        // f is affine in tau.
        prop_assert!(ch.tautau.iter().all(|v| v.abs() < 1e-9));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Revolute chains (1 to 11 joints, so one or two chunks of the growing-width chain pass),
    /// smooth and exact Coulomb friction, tilted gravity: `Workspace::linearize` agrees with the
    /// generic dual RNEA to rounding.
    #[test]
    fn chain_pass_matches_generic_dual_rnea(
        (modified, links) in robot_gen(11),
        smooth in prop::bool::ANY,
        seed in prop::array::uniform3(-1.0..1.0f64),
    ) {
        let links: Vec<_> = links.into_iter().map(|mut l| { l.prismatic = false; l }).collect();
        let n = links.len();
        let m = build(modified, &links, smooth, dynamics::spatial::Transform::identity(), [1.0, -2.0, -9.0]);
        let q: Vec<f64> = (0..n).map(|i| seed[0] + 0.37 * i as f64).collect();
        let qd: Vec<f64> = (0..n).map(|i| seed[1] - 0.21 * i as f64).collect();
        let qdd: Vec<f64> = (0..n).map(|i| seed[2] + 0.13 * i as f64).collect();
        let mut ws = Workspace::new(&m);
        let lin = ws.linearize(&m, &q, &qd, &qdd).unwrap().clone();
        let (tau, b, c) = generic_dual_bc::<24>(&m, &q, &qd, &qdd);
        prop_assert!(rel(&lin.tau, &tau) < 1e-13);
        // Norm-wise: two exact AD passes that sum in different orders over up to 11 bodies.
        prop_assert!(rel_normwise(lin.b.as_slice(), &b) < 1e-13, "B {:?} vs {:?}", lin.b.as_slice(), b);
        prop_assert!(rel_normwise(lin.c.as_slice(), &c) < 1e-13, "C {:?} vs {:?}", lin.c.as_slice(), c);
    }
}
