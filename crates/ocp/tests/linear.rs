//! Known answers on linear systems: without active bounds box-DDP must reproduce the batch
//! least-squares optimum (the discrete Riccati solution, computed here independently as one
//! dense solve), with a terminal equality the dense KKT system's solution, and with binding
//! bounds a case solved by hand and random convex cases certified by their KKT conditions.

use nalgebra::{DMatrix, DVector};
use ocp::{Bounds, BoxDdp, Linear, Options, Status, TerminalMode, TrackingCost};
use proptest::prelude::*;

/// A deterministic pseudo-random number in [-1, 1) (splitmix64).
fn rand(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *seed;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

struct Case {
    sys: Linear,
    cost: TrackingCost,
    x0: Vec<f64>,
    xr: Vec<f64>,
    ur: Vec<f64>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    qf: DMatrix<f64>,
    dt: f64,
    n: usize,
}

/// A discretized, lightly damped oscillator chain (nx = 2 nu) with random weights and
/// reference: controllable, and the optimum is far from trivial.
fn case(seed: u64, nu: usize, n: usize) -> Case {
    let mut s = seed;
    let nx = 2 * nu;
    let dt = 0.05;
    let mut a = DMatrix::identity(nx, nx);
    let mut b = DMatrix::zeros(nx, nu);
    for i in 0..nu {
        a[(i, nu + i)] = dt;
        a[(nu + i, i)] = -dt * (1.0 + rand(&mut s).abs());
        a[(nu + i, nu + i)] = 1.0 - 0.1 * dt;
        if i + 1 < nu {
            a[(nu + i, i + 1)] = 0.3 * dt * rand(&mut s);
        }
        b[(nu + i, i)] = dt;
        b[(nu + (i + 1) % nu, i)] += 0.2 * dt * rand(&mut s);
    }
    let q = DMatrix::from_diagonal(&DVector::from_fn(nx, |_, _| {
        1.0 + rand(&mut s).abs() * 10.0
    }));
    let r = DMatrix::from_diagonal(&DVector::from_fn(nu, |_, _| 0.1 + rand(&mut s).abs()));
    let qf = DMatrix::from_diagonal(&DVector::from_fn(nx, |_, _| 5.0 + rand(&mut s).abs()));
    let mut cost = TrackingCost::new(n, dt, &q, &r, &qf).unwrap();
    let xr: Vec<f64> = (0..(n + 1) * nx).map(|_| rand(&mut s)).collect();
    let ur: Vec<f64> = (0..n * nu).map(|_| 0.5 * rand(&mut s)).collect();
    cost.set_reference(&xr, &ur).unwrap();
    let x0 = (0..nx).map(|_| 2.0 * rand(&mut s)).collect();
    Case {
        sys: Linear::new(a, b).unwrap(),
        cost,
        x0,
        xr,
        ur,
        q,
        r,
        qf,
        dt,
        n,
    }
}

/// The stacked prediction `X = S_x x0 + S_u U` (knots 0..=n).
fn prediction(c: &Case) -> (DMatrix<f64>, DMatrix<f64>) {
    let (nx, nu, n) = (c.sys.a.nrows(), c.sys.b.ncols(), c.n);
    let mut sx = DMatrix::zeros((n + 1) * nx, nx);
    let mut su = DMatrix::zeros((n + 1) * nx, n * nu);
    let mut ak = DMatrix::identity(nx, nx);
    for k in 0..=n {
        sx.view_mut((k * nx, 0), (nx, nx)).copy_from(&ak);
        ak = &c.sys.a * ak;
    }
    for k in 1..=n {
        for j in 0..k {
            // x_k gets A^{k-1-j} B u_j
            let mut blk = c.sys.b.clone();
            for _ in 0..(k - 1 - j) {
                blk = &c.sys.a * blk;
            }
            su.view_mut((k * nx, j * nu), (nx, nu)).copy_from(&blk);
        }
    }
    (sx, su)
}

/// The batch normal equations `H U = b` of the unconstrained problem.
fn normal_equations(c: &Case) -> (DMatrix<f64>, DVector<f64>, DMatrix<f64>, DMatrix<f64>) {
    let (nx, nu, n) = (c.sys.a.nrows(), c.sys.b.ncols(), c.n);
    let (sx, su) = prediction(c);
    let mut w = DMatrix::zeros((n + 1) * nx, (n + 1) * nx);
    for k in 0..n {
        w.view_mut((k * nx, k * nx), (nx, nx))
            .copy_from(&(&c.q * c.dt));
    }
    w.view_mut((n * nx, n * nx), (nx, nx)).copy_from(&c.qf);
    let mut rb = DMatrix::zeros(n * nu, n * nu);
    for k in 0..n {
        rb.view_mut((k * nu, k * nu), (nu, nu))
            .copy_from(&(&c.r * c.dt));
    }
    let x0 = DVector::from_column_slice(&c.x0);
    let xr = DVector::from_column_slice(&c.xr);
    let ur = DVector::from_column_slice(&c.ur);
    let h = su.transpose() * &w * &su + &rb;
    let b = su.transpose() * &w * (xr - &sx * x0) + &rb * ur;
    (h, b, sx, su)
}

fn wide(nu: usize) -> Bounds {
    Bounds::symmetric(&vec![1e6; nu]).unwrap()
}

fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

#[test]
fn unconstrained_solution_is_the_batch_least_squares_optimum() {
    let mut c = case(7, 3, 40);
    let (h, b, _, _) = normal_equations(&c);
    let u_star = h.cholesky().unwrap().solve(&b);
    let opts = Options {
        tol: 1e-14,
        ..Options::default()
    };
    let mut ddp = BoxDdp::new(6, 3, c.n, opts).unwrap();
    let rep = ddp.solve(&mut c.sys, &c.cost, &wide(3), &c.x0).unwrap();
    assert_eq!(rep.status, Status::Converged);
    // Linear dynamics, quadratic cost: one Newton step is exact; the second only confirms.
    assert!(rep.iterations <= 3, "{rep:?}");
    let e = max_rel(ddp.controls(), u_star.as_slice());
    assert!(e < 1e-9, "relative control error {e:e}");
}

#[test]
fn terminal_equality_matches_the_dense_kkt_system() {
    let mut c = case(11, 2, 30);
    let (nx, nu, n) = (4, 2, c.n);
    let (h, b, sx, su) = normal_equations(&c);
    // E U = d: x_N = x̄_N.
    let e = su.view((n * nx, 0), (nx, n * nu)).clone_owned();
    let x0 = DVector::from_column_slice(&c.x0);
    let d = DVector::from_column_slice(&c.xr[n * nx..]) - sx.view((n * nx, 0), (nx, nx)) * x0;
    let m = n * nu + nx;
    let mut kkt = DMatrix::zeros(m, m);
    kkt.view_mut((0, 0), (n * nu, n * nu)).copy_from(&h);
    kkt.view_mut((0, n * nu), (n * nu, nx))
        .copy_from(&e.transpose());
    kkt.view_mut((n * nu, 0), (nx, n * nu)).copy_from(&e);
    let mut rhs = DVector::zeros(m);
    rhs.rows_mut(0, n * nu).copy_from(&b);
    rhs.rows_mut(n * nu, nx).copy_from(&d);
    let sol = kkt.lu().solve(&rhs).unwrap();
    let opts = Options {
        tol: 1e-14,
        terminal: TerminalMode::constraint(1e-9),
        ..Options::default()
    };
    let mut ddp = BoxDdp::new(nx, nu, n, opts).unwrap();
    let rep = ddp.solve(&mut c.sys, &c.cost, &wide(nu), &c.x0).unwrap();
    assert_eq!(rep.status, Status::Converged, "{rep:?}");
    assert!(rep.terminal_error <= 1e-9, "{rep:?}");
    let err = max_rel(ddp.controls(), &sol.as_slice()[..n * nu]);
    assert!(err < 1e-6, "relative control error {err:e}");
    // The multiplier estimate λ + ρc is the dense system's ν.
    let k = ddp.kkt(&mut c.sys, &c.cost, &wide(nu)).unwrap();
    assert!(k.stationarity < 1e-8 * k.gradient_scale.max(1.0), "{k:?}");
}

#[test]
fn binding_limit_by_hand() {
    // x' = x + u, |u| <= 1, J = ½ Σ u² + ½ 100 x_3², x0 = 10: the unconstrained optimum
    // u = -100·10/(1 + 3·100) = -3.32 for all three, so every control sits at -1 and
    // x = 10, 9, 8, 7. Multipliers: ν_k = ∂J/∂u_k = u_k + 100 x_3 = 699.
    let mut sys = Linear::new(DMatrix::identity(1, 1), DMatrix::identity(1, 1)).unwrap();
    let cost = TrackingCost::diagonal(3, 1.0, &[0.0], &[1.0], &[100.0]).unwrap();
    let bounds = Bounds::symmetric(&[1.0]).unwrap();
    let mut ddp = BoxDdp::new(1, 1, 3, Options::default()).unwrap();
    let rep = ddp.solve(&mut sys, &cost, &bounds, &[10.0]).unwrap();
    assert_eq!(rep.status, Status::Converged);
    assert_eq!(ddp.controls(), &[-1.0, -1.0, -1.0]);
    assert_eq!(ddp.states(), &[10.0, 9.0, 8.0, 7.0]);
    assert_eq!(rep.cost, 0.5 * 3.0 + 0.5 * 100.0 * 49.0);
    let k = ddp.kkt(&mut sys, &cost, &bounds).unwrap();
    assert_eq!(k.active, 3);
    assert!((k.min_multiplier - 699.0).abs() < 1e-12, "{k:?}");
    assert_eq!(k.stationarity, 0.0);
    // The clamped controls have no feedback.
    assert!((0..3).all(|i| ddp.gain(i)[(0, 0)] == 0.0));
}

#[test]
fn partly_binding_limit_by_hand() {
    // x' = x + u, |u| <= 1, J = ½ Σ (4 x_k² + u_k²) over two periods plus ½ x_2², x0 = 2.
    // Riccati: P_2 = 1; k = 1: u_1 = -P_2/(1 + P_2) x_1 = -x_1/2, P_1 = 4 + 1 - 1/2 = 4.5;
    // k = 0: u_0 = -P_1/(1 + P_1) x_0 = -1.64, outside the box, so u_0 = -1 binds, x_1 = 1,
    // and the free u_1 = -0.5, x_2 = 0.5.
    let mut sys = Linear::new(DMatrix::identity(1, 1), DMatrix::identity(1, 1)).unwrap();
    let cost = TrackingCost::diagonal(2, 1.0, &[4.0], &[1.0], &[1.0]).unwrap();
    let bounds = Bounds::symmetric(&[1.0]).unwrap();
    let mut ddp = BoxDdp::new(1, 1, 2, Options::default()).unwrap();
    ddp.solve(&mut sys, &cost, &bounds, &[2.0]).unwrap();
    let u = ddp.controls();
    assert_eq!(u[0], -1.0);
    assert!((u[1] + 0.5).abs() < 1e-12, "{u:?}");
    let k = ddp.kkt(&mut sys, &cost, &bounds).unwrap();
    assert_eq!(k.active, 1);
    // ν_0 = ∂J/∂u_0 = u_0 + 4 x_1 + x_2 = -1 + 4 + 0.5 = 3.5 > 0: the right sign.
    assert!((k.min_multiplier - 3.5).abs() < 1e-12, "{k:?}");
    assert!(k.stationarity < 1e-12);
    // The free control's feedback is the Riccati gain -1/2.
    assert!((ddp.gain(1)[(0, 0)] + 0.5).abs() < 1e-12);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

    /// Random convex problems with binding boxes: the solution never leaves the box and meets
    /// the KKT conditions (which, the problem being convex, certify the global optimum).
    #[test]
    fn box_solution_is_feasible_and_kkt(seed in 0u64..10_000, limit in 0.05f64..0.6) {
        let mut c = case(seed, 2, 25);
        let bounds = Bounds::symmetric(&[limit, 0.8 * limit]).unwrap();
        let opts = Options { tol: 1e-13, max_iter: 200, ..Options::default() };
        let mut ddp = BoxDdp::new(4, 2, c.n, opts).unwrap();
        ddp.solve(&mut c.sys, &c.cost, &bounds, &c.x0).unwrap();
        let k = ddp.kkt(&mut c.sys, &c.cost, &bounds).unwrap();
        prop_assert_eq!(k.bound_excess, 0.0);
        prop_assert!(k.active > 0, "{:?}", k);
        prop_assert!(k.stationarity <= 1e-6 * k.gradient_scale.max(1e-3), "{:?}", k);
        prop_assert!(k.min_multiplier >= -1e-6 * k.gradient_scale.max(1e-3), "{:?}", k);
    }
}

#[test]
fn a_state_guess_reaches_the_same_optimum() {
    // Started from the reference (not a rollout), the first step is taken in full and the
    // solve ends at the batch optimum all the same.
    let mut c = case(5, 3, 30);
    let (h, b, _, _) = normal_equations(&c);
    let u_star = h.cholesky().unwrap().solve(&b);
    let opts = Options {
        tol: 1e-14,
        ..Options::default()
    };
    let mut ddp = BoxDdp::new(6, 3, c.n, opts).unwrap();
    ddp.set_guess(&c.xr, &c.ur).unwrap();
    let rep = ddp.solve(&mut c.sys, &c.cost, &wide(3), &c.x0).unwrap();
    assert_eq!(rep.status, Status::Converged);
    assert_eq!(ddp.state(0), c.x0.as_slice());
    let e = max_rel(ddp.controls(), u_star.as_slice());
    assert!(e < 1e-9, "relative control error {e:e}");
    // A shifted plan is feasible from its new start: re-solved from the plan's own state at
    // knot 1 (the horizon's reference unchanged), it stays a KKT point of that problem.
    let x1 = ddp.state(1).to_vec();
    ddp.shift(1);
    ddp.solve(&mut c.sys, &c.cost, &wide(3), &x1).unwrap();
    let k = ddp.kkt(&mut c.sys, &c.cost, &wide(3)).unwrap();
    assert!(k.stationarity < 1e-9 * k.gradient_scale.max(1.0), "{k:?}");
}
