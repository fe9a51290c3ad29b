//! Rigid-body identities on random robots: symmetric positive-definite `M`, `rnea(q, 0, 0) = g`,
//! forward dynamics inverts inverse dynamics, `Mdot - 2C` skew-symmetric, power balance,
//! `dV/dq = g`, base-transform invariance.

mod common;
use common::*;
use dual::Dual;
use dynamics::algorithm::{kinetic_energy, potential_energy};
use dynamics::spatial::{Mat3, Transform, Vec3};
use dynamics::{Data, Workspace};
use proptest::prelude::*;

fn inputs() -> impl Strategy<Value = Case> {
    cases(6)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn mass_matrix_symmetric_positive_definite(((modified, links), q, _qd, _qdd) in inputs()) {
        let m = model_of(modified, &links).rigid();
        let n = m.dof();
        let mut ws = Workspace::new(&m);
        let mm = ws.mass_matrix(&m, &q).unwrap().clone();
        for i in 0..n {
            for j in 0..n {
                let (a, b, d): (f64, f64, f64) = (mm[(i, j)], mm[(j, i)], mm[(i, i)]);
                prop_assert!((a - b).abs() <= mul(d.abs().max(1.0), 1e-12));
            }
        }
        let eig = nalgebra::SymmetricEigen::new(mm.clone()).eigenvalues;
        prop_assert!(eig.iter().all(|e| *e > 0.0), "eigenvalues {:?}", eig);
        // M^-1 M = I
        let minv = ws.mass_matrix_inverse(&m, &q).unwrap().clone();
        let id = &minv * &mm;
        let err = (id - nalgebra::DMatrix::<f64>::identity(n, n)).abs().max();
        prop_assert!(err < 1e-8, "M^-1 M - I = {}", err);
    }

    #[test]
    fn rnea_at_rest_is_gravity_and_forward_inverts_inverse(((modified, links), q, qd, qdd) in inputs()) {
        let m = model_of(modified, &links);
        let n = m.dof();
        let mut ws = Workspace::new(&m);
        let zero = vec![0.0; n];
        let t0 = ws.inverse_dynamics(&m, &q, &zero, &zero).unwrap().to_vec();
        let g = ws.gravity_torques(&m, &q).unwrap().to_vec();
        prop_assert!(rel(&t0, &g) < 1e-12);
        let tau = ws.inverse_dynamics(&m, &q, &qd, &qdd).unwrap().to_vec();
        let back = ws.forward_dynamics(&m, &q, &qd, &tau).unwrap().to_vec();
        prop_assert!(rel(&back, &qdd) < 1e-8, "{:?} vs {:?}", back, qdd);
        // tau = M qdd + c + g + friction.
        let mm = ws.mass_matrix(&m, &q).unwrap().clone();
        let c = ws.coriolis(&m, &q, &qd).unwrap().to_vec();
        let h = ws.nonlinear_effects(&m, &q, &qd).unwrap().to_vec();
        let rigid = m.rigid();
        let mut wr = Workspace::new(&rigid);
        let hr = wr.nonlinear_effects(&rigid, &q, &qd).unwrap().to_vec();
        for i in 0..n {
            let row: Vec<f64> = (0..n).map(|j| mm[(i, j)]).collect();
            let mq = dot(&row, &qdd);
            prop_assert!((mq + h[i] - tau[i]).abs() < mul(1e-9, tau[i].abs().max(1.0)));
            prop_assert!((hr[i] - c[i] - g[i]).abs() < mul(1e-9, hr[i].abs().max(1.0)));
        }
    }

    /// `Mdot - 2 C` is skew-symmetric, with `Mdot = sum_k dM/dq_k qd_k` and the Christoffel
    /// matrix `C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k`, which also
    /// reproduces the RNEA Coriolis vector `C qd`.
    #[test]
    fn mdot_minus_2c_is_skew(((modified, links), q, qd, qdd) in inputs()) {
        let m = model_of(modified, &links).rigid();
        let n = m.dof();
        let mut ws = Workspace::new(&m);
        let so = ws.second_order(&m, &q, &qd, &qdd).unwrap().clone();
        let dm = |i: usize, j: usize, k: usize| so.dm_dq.get(i, j, k);
        let mut mdot = nalgebra::DMatrix::<f64>::zeros(n, n);
        let mut cm = nalgebra::DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let (a, b, c, v): (f64, f64, f64, f64) = (dm(i, j, k), dm(i, k, j), dm(j, k, i), qd[k]);
                    mdot[(i, j)] += mul(a, v);
                    cm[(i, j)] += mul(mul(a + b - c, v), 0.5);
                }
            }
        }
        let nmat = &mdot - 2.0 * &cm;
        let skew_err = (&nmat + nmat.transpose()).abs().max();
        prop_assert!(skew_err < mul(1e-9, mdot.abs().max().max(1.0)), "skew error {}", skew_err);
        let c = ws.coriolis(&m, &q, &qd).unwrap().to_vec();
        let cq: Vec<f64> = (0..n).map(|i| (0..n).map(|j| cm[(i, j)] * qd[j]).sum()).collect();
        prop_assert!(rel(&cq, &c) < 1e-9);
    }

    /// Power balance without friction: `qd . (tau - g) = d/dt (1/2 qd^T M qd)` along
    /// `(q + t qd, qd + t qdd)`, the time derivative by a `Dual<f64, 1>` energy evaluation.
    /// Also `dV/dq = g(q)` by duals on the potential energy.
    #[test]
    fn power_balance_and_potential_gradient(((modified, links), q, qd, qdd) in inputs()) {
        let m = model_of(modified, &links).without_friction();
        let n = m.dof();
        let mut ws = Workspace::new(&m);
        let tau = ws.inverse_dynamics(&m, &q, &qd, &qdd).unwrap().to_vec();
        let g = ws.gravity_torques(&m, &q).unwrap().to_vec();
        let tg: Vec<f64> = (0..n).map(|i| tau[i] - g[i]).collect();
        let power = dot(&qd, &tg);
        let mut d1 = Data::<Dual<f64, 1>>::new(&m);
        let qt: Vec<Dual<f64, 1>> = (0..n).map(|i| Dual::new(q[i], [qd[i]])).collect();
        let qdt: Vec<Dual<f64, 1>> = (0..n).map(|i| Dual::new(qd[i], [qdd[i]])).collect();
        let ke = kinetic_energy(&m, &mut d1, &qt, &qdt).unwrap();
        let ke64 = ws.kinetic_energy(&m, &q, &qd).unwrap();
        prop_assert!((ke.re - ke64).abs() < mul(1e-12, ke64.max(1.0)));
        prop_assert!((ke.eps[0] - power).abs() < mul(1e-9, power.abs().max(1.0)), "{} vs {}", ke.eps[0], power);
        // KE = 1/2 qd^T M qd.
        let mm = ws.mass_matrix(&m, &q).unwrap();
        let quad: f64 = (0..n).map(|i| (0..n).map(|j| qd[i] * mm[(i, j)] * qd[j]).sum::<f64>()).sum();
        prop_assert!((0.5 * quad - ke64).abs() < mul(1e-10, ke64.max(1.0)));
        for k in 0..n {
            let qk: Vec<Dual<f64, 1>> = (0..n).map(|i| Dual::new(q[i], [if i == k { 1.0 } else { 0.0 }])).collect();
            let v = potential_energy(&m, &mut d1, &qk).unwrap();
            prop_assert!((v.eps[0] - g[k]).abs() < mul(1e-9, g[k].abs().max(1.0)), "dV/dq{} = {} vs g = {}", k, v.eps[0], g[k]);
        }
    }

    /// Moving the base by `(R, p)` and rotating gravity with it leaves every torque unchanged;
    /// the base frame shifts all link frames.
    #[test]
    fn base_transform_invariance(((modified, links), q, qd, qdd) in inputs(), ang in prop::array::uniform3(-3.0..3.0f64), p in prop::array::uniform3(-1.0..1.0f64)) {
        let g0 = [0.0, 0.0, -9.81];
        let r = Mat3::rotation(&Vec3([0.0, 0.0, 1.0]), ang[0])
            * Mat3::rotation(&Vec3([0.0, 1.0, 0.0]), ang[1])
            * Mat3::rotation(&Vec3([1.0, 0.0, 0.0]), ang[2]);
        let base = Transform::new(r, Vec3(p));
        let g1 = r.mul_vec(&Vec3(g0)).0;
        let m0 = build(modified, &links, true, Transform::identity(), g0);
        let m1 = build(modified, &links, true, base, g1);
        let mut w0 = Workspace::new(&m0);
        let mut w1 = Workspace::new(&m1);
        let t0 = w0.inverse_dynamics(&m0, &q, &qd, &qdd).unwrap().to_vec();
        let t1 = w1.inverse_dynamics(&m1, &q, &qd, &qdd).unwrap().to_vec();
        prop_assert!(rel(&t1, &t0) < 1e-9, "{:?} vs {:?}", t1, t0);
        let f0 = w0.tool_frame(&m0, &q).unwrap();
        let f1 = w1.tool_frame(&m1, &q).unwrap();
        let moved = base * f0;
        let a: Vec<f64> = moved.to_homogeneous().iter().copied().collect();
        let b: Vec<f64> = f1.to_homogeneous().iter().copied().collect();
        prop_assert!(rel(&a, &b) < 1e-12);
    }
}
