//! Full DDP (`Hessian::Exact`): the Euler step's contracted second derivatives against central
//! differences of its exact first derivatives, and the exact pass against Gauss-Newton on a
//! pendulum and on the PUMA-560: the same optimum (KKT conditions met), in fewer iterations.

mod common;

use common::puma;
use dynamics::{DhLink, DhModelBuilder, Model};
use nalgebra::DMatrix;
use ocp::{
    Bounds, BoxDdp, Dynamics, EulerArm, Hessian, Linear, Options, Report, Status, TrackingCost,
};

/// `g(x, u) = [f_xᵀ p; f_uᵀ p]`, the gradient of `pᵀ f`, from the exact Jacobians.
fn costate_gradient(arm: &mut EulerArm, x: &[f64], u: &[f64], p: &[f64]) -> Vec<f64> {
    let (nx, nu) = (x.len(), u.len());
    let (mut fx, mut fu) = (DMatrix::zeros(nx, nx), DMatrix::zeros(nx, nu));
    let mut next = vec![0.0; nx];
    arm.linearize(0, x, u, &mut next, &mut fx, &mut fu).unwrap();
    let pv = nalgebra::DVector::from_column_slice(p);
    let gx = fx.transpose() * &pv;
    let gu = fu.transpose() * &pv;
    gx.iter().chain(gu.iter()).copied().collect()
}

/// The largest error of the contracted Hessian against central differences of
/// [`costate_gradient`], relative to the Hessian's largest entry; and that entry.
fn hessian_error(arm: &mut EulerArm, x: &[f64], u: &[f64], p: &[f64]) -> (f64, f64) {
    let (nx, nu) = (x.len(), u.len());
    let (mut hxx, mut hux, mut huu) = (
        DMatrix::zeros(nx, nx),
        DMatrix::zeros(nu, nx),
        DMatrix::zeros(nu, nu),
    );
    arm.second_order(0, x, u, p, &mut hxx, &mut hux, &mut huu)
        .unwrap();
    // The full (x, u) Hessian from the blocks.
    let m = nx + nu;
    let mut h = DMatrix::zeros(m, m);
    h.view_mut((0, 0), (nx, nx)).copy_from(&hxx);
    h.view_mut((nx, 0), (nu, nx)).copy_from(&hux);
    h.view_mut((0, nx), (nx, nu)).copy_from(&hux.transpose());
    h.view_mut((nx, nx), (nu, nu)).copy_from(&huu);
    let scale = h.amax();
    let step = 1e-5;
    let mut worst: f64 = 0.0;
    for j in 0..m {
        let (mut xa, mut xb, mut ua, mut ub) = (x.to_vec(), x.to_vec(), u.to_vec(), u.to_vec());
        if j < nx {
            xa[j] += step;
            xb[j] -= step;
        } else {
            ua[j - nx] += step;
            ub[j - nx] -= step;
        }
        let ga = costate_gradient(arm, &xa, &ua, p);
        let gb = costate_gradient(arm, &xb, &ub, p);
        for i in 0..m {
            let fd = (ga[i] - gb[i]) / (2.0 * step);
            worst = worst.max((fd - h[(i, j)]).abs());
        }
    }
    (worst / scale, scale)
}

/// The PUMA-560 (armature, no friction) at a generic state, a 10 ms step (the MPC's) and a
/// generic costate.
#[test]
fn euler_second_derivatives_match_differences_of_the_jacobians() {
    let mut arm = EulerArm::new(puma560::model().without_friction(), 0.01).unwrap();
    let x = [
        0.3, -0.5, 0.8, 0.1, -0.2, 0.4, 0.5, -0.3, 0.2, 0.7, -0.6, 0.1,
    ];
    let u = [10.0, -20.0, 5.0, 1.0, -2.0, 0.5];
    let p = [
        1.5, -0.7, 2.0, 0.3, -1.1, 0.9, -0.4, 0.8, 1.2, -2.5, 0.6, 0.2,
    ];
    arm.set_torque_offset(&[0.5, -1.0, 0.2, 0.0, 0.1, -0.1])
        .unwrap();
    let (err, scale) = hessian_error(&mut arm, &x, &u, &p);
    assert!(
        scale > 1e-3,
        "a Hessian that is not trivially zero: {scale}"
    );
    assert!(err < 1e-6, "relative error {err:e} (scale {scale:e})");
}

/// A linear system has a zero Hessian; a system without second derivatives refuses the exact
/// pass by name.
#[test]
fn linear_systems_have_no_curvature_and_others_must_provide_it() {
    struct NoSecond(Linear);
    impl Dynamics for NoSecond {
        fn nx(&self) -> usize {
            self.0.nx()
        }
        fn nu(&self) -> usize {
            self.0.nu()
        }
        fn step(
            &mut self,
            k: usize,
            x: &[f64],
            u: &[f64],
            x_next: &mut [f64],
        ) -> Result<(), ocp::OcpError> {
            self.0.step(k, x, u, x_next)
        }
        fn linearize(
            &mut self,
            k: usize,
            x: &[f64],
            u: &[f64],
            x_next: &mut [f64],
            fx: &mut DMatrix<f64>,
            fu: &mut DMatrix<f64>,
        ) -> Result<(), ocp::OcpError> {
            self.0.linearize(k, x, u, x_next, fx, fu)
        }
    }
    let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.005, 0.1]);
    let lin = Linear::new(a, b).unwrap();
    let n = 30;
    let cost = TrackingCost::diagonal(n, 0.1, &[1.0, 0.1], &[0.01], &[100.0, 10.0]).unwrap();
    let bounds = Bounds::symmetric(&[2.0]).unwrap();
    let exact = Options {
        hessian: Hessian::Exact,
        ..Options::default()
    };
    let x0 = [1.0, 0.0];
    let solve = |sys: &mut dyn Dynamics, o: Options| {
        let mut ddp = BoxDdp::new(2, 1, n, o).unwrap();
        ddp.solve(sys, &cost, &bounds, &x0)
            .map(|r| (r, ddp.controls().to_vec()))
    };
    let (gn, u_gn) = solve(&mut lin.clone(), Options::default()).unwrap();
    let (ex, u_ex) = solve(&mut lin.clone(), exact).unwrap();
    assert_eq!((gn.iterations, gn.cost), (ex.iterations, ex.cost));
    assert_eq!(u_gn, u_ex);
    let e = solve(&mut NoSecond(lin), exact).unwrap_err();
    assert!(e.to_string().contains("second derivatives"), "{e}");
}

/// A point mass 1 kg on a 1 m link about a horizontal axis.
fn pendulum_model() -> Model {
    DhModelBuilder::standard()
        .gravity([0.0, -9.81, 0.0])
        .link(DhLink::revolute(1.0, 0.0, 0.0).inertial(1.0, [0.0; 3], [[0.0; 3]; 3]))
        .build()
        .unwrap()
}

fn solve_with(
    hessian: Hessian,
    arm: &mut EulerArm,
    cost: &TrackingCost,
    bounds: &Bounds,
    x0: &[f64],
    us: &[f64],
) -> (Report, BoxDdp) {
    let (nx, nu) = (cost.nx(), cost.nu());
    let opts = Options {
        max_iter: 500,
        tol: 1e-13,
        hessian,
        ..Options::default()
    };
    let mut ddp = BoxDdp::new(nx, nu, cost.horizon(), opts).unwrap();
    ddp.set_controls(us).unwrap();
    let rep = ddp.solve(arm, cost, bounds, x0).unwrap();
    (rep, ddp)
}

/// Both passes reach the same optimum and the KKT conditions hold at both; returns the two
/// reports and the two stationarity measures (relative to the gradient scale).
fn compare(
    arm: &mut EulerArm,
    cost: &TrackingCost,
    bounds: &Bounds,
    x0: &[f64],
    us: &[f64],
) -> ((Report, f64), (Report, f64)) {
    let (gn, mut ddp_gn) = solve_with(Hessian::GaussNewton, arm, cost, bounds, x0, us);
    let (ex, mut ddp_ex) = solve_with(Hessian::Exact, arm, cost, bounds, x0, us);
    assert_eq!(gn.status, Status::Converged, "{gn:?}");
    assert_eq!(ex.status, Status::Converged, "{ex:?}");
    assert!(
        (gn.cost - ex.cost).abs() <= 1e-8 * gn.cost.abs(),
        "{gn:?} vs {ex:?}"
    );
    // The scale: the KKT gradient at the initial guess (its rollout).
    let (nx, nu, n) = (cost.nx(), cost.nu(), cost.horizon());
    let mut xs = x0.to_vec();
    for k in 0..n {
        let mut next = vec![0.0; nx];
        arm.step(k, &xs[k * nx..], &us[k * nu..(k + 1) * nu], &mut next)
            .unwrap();
        xs.extend(next);
    }
    let mut start = BoxDdp::new(nx, nu, n, Options::default()).unwrap();
    start.set_guess(&xs, us).unwrap();
    let g0 = start.kkt(arm, cost, bounds).unwrap().gradient_scale;
    let mut stat = [0.0; 2];
    for (s, ddp) in stat.iter_mut().zip([&mut ddp_gn, &mut ddp_ex]) {
        let k = ddp.kkt(arm, cost, bounds).unwrap();
        assert_eq!(k.bound_excess, 0.0);
        assert!(k.stationarity <= 1e-6 * g0, "{k:?}, scale {g0}");
        assert!(k.min_multiplier >= -1e-6 * g0, "{k:?}, scale {g0}");
        *s = k.stationarity / g0;
    }
    eprintln!(
        "Gauss-Newton {gn:?}, stationarity {:.2e}\nexact        {ex:?}, stationarity {:.2e}",
        stat[0], stat[1]
    );
    ((gn, stat[0]), (ex, stat[1]))
}

/// The pendulum swung from hanging towards upright in 2 s under a 6 N m limit with a soft
/// terminal weight: large costates (the terminal miss is paid for), so the dynamics'
/// curvature matters.
#[test]
fn exact_hessian_converges_in_fewer_iterations_on_a_pendulum() {
    let n = 200;
    let mut arm = EulerArm::new(pendulum_model(), 0.01).unwrap();
    let mut cost = TrackingCost::diagonal(n, 0.01, &[0.0, 0.0], &[1.0], &[50.0, 5.0]).unwrap();
    let mut xr = vec![0.0; (n + 1) * 2];
    xr[2 * n] = std::f64::consts::FRAC_PI_2;
    cost.set_reference(&xr, &vec![0.0; n]).unwrap();
    let bounds = Bounds::symmetric(&[6.0]).unwrap();
    let ((gn, _), (ex, _)) = compare(
        &mut arm,
        &cost,
        &bounds,
        &[-std::f64::consts::FRAC_PI_2, 0.0],
        &vec![0.0; n],
    );
    // Large residuals: Gauss-Newton converges linearly, full DDP quadratically.
    assert!(2 * ex.iterations <= gn.iterations, "{gn:?} vs {ex:?}");
}

/// The paper's PUMA-560 problem on 100 knots of 20 ms, terminal weight 100 on every state (a
/// penalty: the terminal residual stays, and with it the costates), from 0.5 and 1 rad off,
/// the latter with the limits at 30 % (12 controls at a bound at the optimum). Its residuals
/// are small, so Gauss-Newton is nearly Newton already and stops after as many iterations; at
/// the same stopping rule the exact pass lands on the optimum over 100 times more closely
/// (quadratic convergence in its last steps).
#[test]
fn exact_hessian_converges_more_tightly_on_the_puma() {
    let n = 100;
    let (mut arm, cost, bounds, ur) = puma::problem(n, 100.0);
    let scaled: Vec<f64> = puma560::TORQUE_LIMITS.iter().map(|l| 0.3 * l).collect();
    for (d, bounds) in [(0.5, bounds), (1.0, Bounds::symmetric(&scaled).unwrap())] {
        let x0 = puma::disturbed_start(&cost, d);
        let ((gn, s_gn), (ex, s_ex)) = compare(&mut arm, &cost, &bounds, &x0, &ur);
        assert!(s_ex * 100.0 <= s_gn, "{s_ex:e} vs {s_gn:e}");
        assert!(ex.iterations <= gn.iterations + 2, "{gn:?} vs {ex:?}");
    }
}

/// Issue 26: a smooth Coulomb friction the derivatives can see. The full PUMA-560 (armature,
/// viscous friction and Coulomb friction as `tanh(qd / 0.05)`) at velocities of the order of
/// the smoothing scale, where the friction's curvature is largest: the step's Jacobians
/// against central differences of the step, its contracted Hessian against central
/// differences of the Jacobians, and the friction visibly in both.
#[test]
fn smooth_coulomb_friction_derivatives_match_differences() {
    let smooth = puma560::model()
        .with_coulomb_mode(dynamics::CoulombMode::Smooth { eps: 0.05 })
        .unwrap();
    let x = [
        0.3, -0.5, 0.8, 0.1, -0.2, 0.4, 0.03, -0.02, 0.05, 0.04, -0.06, 0.01,
    ];
    let u = [10.0, -20.0, 5.0, 1.0, -2.0, 0.5];
    let p = [
        1.5, -0.7, 2.0, 0.3, -1.1, 0.9, -0.4, 0.8, 1.2, -2.5, 0.6, 0.2,
    ];
    let dt = 0.01;
    let mut arm = EulerArm::new(smooth, dt).unwrap();
    let (mut fx, mut fu) = (DMatrix::zeros(12, 12), DMatrix::zeros(12, 6));
    let mut next = [0.0; 12];
    arm.linearize(0, &x, &u, &mut next, &mut fx, &mut fu)
        .unwrap();
    let h = 1e-6;
    let (mut xp, mut xm) = ([0.0; 12], [0.0; 12]);
    for j in 0..12 {
        let (mut xa, mut xb) = (x, x);
        xa[j] += h;
        xb[j] -= h;
        arm.step(0, &xa, &u, &mut xp).unwrap();
        arm.step(0, &xb, &u, &mut xm).unwrap();
        for i in 0..12 {
            let fd = (xp[i] - xm[i]) / (2.0 * h);
            assert!(
                (fd - fx[(i, j)]).abs() < 1e-7 * (1.0 + fx[(i, j)].abs()),
                "f_x ({i}, {j}): {fd} vs {}",
                fx[(i, j)]
            );
        }
    }
    let (err, scale) = hessian_error(&mut arm, &x, &u, &p);
    assert!(err < 1e-6, "relative error {err:e} (scale {scale:e})");
    // The friction is in the derivatives: the velocity Jacobian differs from the frictionless
    // model's by far more than the tolerance.
    let mut plain = EulerArm::new(puma560::model().without_friction(), dt).unwrap();
    let (mut fx0, mut fu0) = (DMatrix::zeros(12, 12), DMatrix::zeros(12, 6));
    plain
        .linearize(0, &x, &u, &mut next, &mut fx0, &mut fu0)
        .unwrap();
    assert!((&fx - &fx0).amax() > 0.1, "{}", (&fx - &fx0).amax());
    let (mut h0, mut hs) = (
        [
            DMatrix::zeros(12, 12),
            DMatrix::zeros(6, 12),
            DMatrix::zeros(6, 6),
        ],
        [
            DMatrix::zeros(12, 12),
            DMatrix::zeros(6, 12),
            DMatrix::zeros(6, 6),
        ],
    );
    let [a, b, c] = &mut h0;
    plain.second_order(0, &x, &u, &p, a, b, c).unwrap();
    let [a, b, c] = &mut hs;
    arm.second_order(0, &x, &u, &p, a, b, c).unwrap();
    assert!(
        (&hs[0] - &h0[0]).amax() > 0.1 * scale,
        "{}",
        (&hs[0] - &h0[0]).amax()
    );
}
