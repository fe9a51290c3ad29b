//! The f64 kernels (RNEA, CRBA, forward dynamics by CRBA + Cholesky and by the ABA) against
//! the generic scalar code they replace for `f64`, run on `Dual<f64, 1>` (whose real part is
//! the generic f64 computation), on random trees: revolute and prismatic joints about z and
//! about arbitrary axes, arbitrary placements, armature, viscous and Coulomb friction (exact
//! and smooth).

mod common;
use common::rel;
use common::trees::{Gen, cases, model};
use dual::Dual;
use dynamics::{BodySpec, CoulombMode, Data, Model, ModelBuilder, Workspace, algorithm};
use proptest::prelude::*;

type D1 = Dual<f64, 1>;

fn lift(x: &[f64]) -> Vec<D1> {
    x.iter().map(|&v| D1::constant(v)).collect()
}

fn real(x: &[D1]) -> Vec<f64> {
    x.iter().map(|v| v.re).collect()
}

/// Largest `|a - b|` over `max(1, max |b|)`: a norm-wise relative error.
fn normwise(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn f64_kernels_match_the_generic_code((gens, smooth, q, qd, x) in cases()) {
        let m = model(&gens, smooth);
        let n = m.dof();
        let mut ws = Workspace::new(&m);
        let mut d1 = Data::<D1>::new(&m);
        let (q1, qd1, x1) = (lift(&q), lift(&qd), lift(&x));

        // Inverse dynamics (x = qdd) and its special cases.
        let tau = ws.inverse_dynamics(&m, &q, &qd, &x).unwrap().to_vec();
        let tau1 = real(algorithm::rnea(&m, &mut d1, &q1, &qd1, &x1).unwrap());
        prop_assert!(rel(&tau, &tau1) < 1e-12, "rnea {:?} vs {:?}", tau, tau1);
        let h = ws.nonlinear_effects(&m, &q, &qd).unwrap().to_vec();
        let h1 = real(algorithm::nonlinear_effects(&m, &mut d1, &q1, &qd1).unwrap());
        prop_assert!(rel(&h, &h1) < 1e-12);
        let g = ws.gravity_torques(&m, &q).unwrap().to_vec();
        let g1 = real(algorithm::gravity_torques(&m, &mut d1, &q1).unwrap());
        prop_assert!(rel(&g, &g1) < 1e-12);
        let c = ws.coriolis(&m, &q, &qd).unwrap().to_vec();
        let c1 = real(algorithm::coriolis(&m, &mut d1, &q1, &qd1).unwrap());
        prop_assert!(rel(&c, &c1) < 1e-12);

        // Mass matrix.
        let mm = ws.mass_matrix(&m, &q).unwrap().as_slice().to_vec();
        let mm1 = real(algorithm::crba(&m, &mut d1, &q1).unwrap());
        prop_assert!(rel(&mm, &mm1) < 1e-12, "crba {:?} vs {:?}", mm, mm1);

        // Forward dynamics (x = tau): both f64 routes against the generic CRBA + Cholesky.
        let generic = real(algorithm::forward_dynamics(&m, &mut d1, &q1, &qd1, &x1).unwrap());
        let aba = ws.forward_dynamics_aba(&m, &q, &qd, &x).unwrap().to_vec();
        let crba = ws.forward_dynamics_crba(&m, &q, &qd, &x).unwrap().to_vec();
        let fd = ws.forward_dynamics(&m, &q, &qd, &x).unwrap().to_vec();
        prop_assert!(normwise(&aba, &generic) < 1e-12, "aba {:?} vs {:?}", aba, generic);
        prop_assert!(normwise(&crba, &generic) < 1e-12, "crba {:?} vs {:?}", crba, generic);
        prop_assert!(normwise(&fd, &generic) < 1e-12);
        prop_assert_eq!(fd.len(), n);

        // And the ABA inverts the f64 inverse dynamics.
        let back = ws.forward_dynamics_aba(&m, &q, &qd, &tau).unwrap().to_vec();
        prop_assert!(normwise(&back, &x) < 1e-9, "{:?} vs {:?}", back, x);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// The f64 inverse dynamics of trees whose placements are quarter turns (the signed
    /// permutations of most URDF joints: the tree RNEA's permutation forms, revolute and
    /// prismatic, next to general ones where a body keeps its random turn) against the
    /// generic code.
    #[test]
    fn f64_inverse_dynamics_of_quarter_turn_trees((gens, smooth, q, qd, x) in cases(), keep in prop::collection::vec(prop::bool::weighted(0.2), 7)) {
        let quarter = std::f64::consts::FRAC_PI_2;
        let gens: Vec<Gen> = gens
            .into_iter()
            .zip(&keep)
            .map(|(mut g, &keep)| {
                if !keep {
                    g.rpy = g.rpy.map(|a| (a / quarter).round() * quarter);
                    g.axis_kind %= 2;
                }
                g
            })
            .collect();
        let m = model(&gens, smooth);
        let mut ws = Workspace::new(&m);
        let mut d1 = Data::<D1>::new(&m);
        let tau = ws.inverse_dynamics(&m, &q, &qd, &x).unwrap().to_vec();
        let tau1 = real(algorithm::rnea(&m, &mut d1, &lift(&q), &lift(&qd), &lift(&x)).unwrap());
        prop_assert!(rel(&tau, &tau1) < 1e-12, "rnea {:?} vs {:?}", tau, tau1);
    }
}

#[test]
fn aba_reports_a_singular_mass_matrix() {
    // A massless, inertia-free body: M = 0.
    let m = ModelBuilder::new()
        .body(BodySpec::new("ghost"))
        .build()
        .unwrap();
    let mut ws = Workspace::new(&m);
    assert!(matches!(
        ws.forward_dynamics_aba(&m, &[0.0], &[0.0], &[1.0]),
        Err(dynamics::DynamicsError::SingularMassMatrix { pivot: 0, .. })
    ));
    assert!(matches!(
        ws.forward_dynamics_aba(&m, &[f64::NAN], &[0.0], &[1.0]),
        Err(dynamics::DynamicsError::NonFiniteInput { what: "q", .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// `Workspace::inverse_dynamics` screens finiteness on the torques and scans the inputs only
    /// then; it must report exactly what the input checks of `algorithm::rnea` report, for a
    /// NaN or an infinity at any position (one or two of them) of any input, also when bodies
    /// are massless and inertia-free (so nothing is lost through `0 * x` products either).
    #[test]
    fn inverse_dynamics_reports_every_non_finite_input(
        (gens, smooth, q, qd, x) in cases(),
        ghosts in prop::collection::vec(prop::bool::weighted(0.3), 7),
        second in prop::option::of((0usize..3, 0usize..7, 0usize..3)),
    ) {
        let m = if ghosts.iter().any(|&g| g) {
            ghost_model(&gens, &ghosts, smooth)
        } else {
            model(&gens, smooth)
        };
        let n = m.dof();
        let mut ws = Workspace::new(&m);
        let mut data = Data::<f64>::new(&m);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for which in 0..3 {
                for i in 0..n {
                    let mut inputs = [q.clone(), qd.clone(), x.clone()];
                    inputs[which][i] = bad;
                    if let Some((w2, i2, b2)) = second {
                        inputs[w2][i2 % n] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][b2];
                    }
                    let want = algorithm::rnea(&m, &mut data, &inputs[0], &inputs[1], &inputs[2])
                        .unwrap_err();
                    let got = ws
                        .inverse_dynamics(&m, &inputs[0], &inputs[1], &inputs[2])
                        .unwrap_err();
                    prop_assert_eq!(got, want);
                }
            }
        }
        // Finite inputs still give the torques.
        prop_assert!(ws.inverse_dynamics(&m, &q, &qd, &x).is_ok());
    }
}

/// [`model`] with the bodies flagged in `ghosts` massless and inertia-free.
fn ghost_model(gens: &[Gen], ghosts: &[bool], smooth: bool) -> Model {
    let full = model(gens, smooth);
    let mut b = ModelBuilder::new().gravity([0.3, -1.0, -9.81]);
    if smooth {
        b = b.coulomb_mode(CoulombMode::Smooth { eps: 0.5 });
    }
    for (i, (g, body)) in gens.iter().zip(full.bodies()).enumerate() {
        let mut s = BodySpec::new(format!("b{i}"));
        s.parent = body.parent.map(|p| format!("b{p}"));
        s.kind = body.kind;
        s.axis = body.axis.0;
        s.placement = body.placement;
        if !ghosts[i] {
            s.mass = g.mass;
            s.com = body.inertia.com().0;
            s.inertia = body.inertia.rot_com().0;
        }
        s.actuator = body.actuator;
        b = b.body(s);
    }
    b.build().expect("tree with massless bodies is valid")
}

/// `rows` states near `(q, qd, qdd)` (row `r` shifted by multiples of `r`), row-major.
fn rows_near(q: &[f64], qd: &[f64], qdd: &[f64], rows: usize) -> [Vec<f64>; 3] {
    let shift = |x: &[f64], s: f64| -> Vec<f64> {
        (0..rows)
            .flat_map(|r| {
                x.iter()
                    .enumerate()
                    .map(move |(j, v)| v + s * (r * (j + 2)) as f64)
            })
            .collect()
    };
    [shift(q, 0.37), shift(qd, -0.21), shift(qdd, 0.53)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// The four-state batch kernel gives every row the single call's torques (any row count:
    /// the last, partial group of four is padded), on random trees of revolute and prismatic
    /// joints with any axes and placements, armature and friction.
    #[test]
    fn inverse_dynamics_rows_match_the_single_calls(
        (gens, smooth, q, qd, x) in cases(),
        rows in 1usize..=9,
    ) {
        let m = model(&gens, smooth);
        let n = m.dof();
        let mut ws = Workspace::new(&m);
        let [qs, qds, xs] = rows_near(&q, &qd, &x, rows);
        let mut tau = vec![f64::NAN; rows * n];
        ws.inverse_dynamics_rows(&m, &qs, &qds, &xs, &mut tau).unwrap();
        for r in 0..rows {
            let at = r * n..(r + 1) * n;
            let one = ws
                .inverse_dynamics(&m, &qs[at.clone()], &qds[at.clone()], &xs[at.clone()])
                .unwrap()
                .to_vec();
            prop_assert!(rel(&tau[at.clone()], &one) < 1e-12, "row {r}: {:?} vs {:?}", &tau[at], one);
        }
    }

    /// A non-finite input anywhere gives the single call's error at the first row that has
    /// one, and no torques.
    #[test]
    fn inverse_dynamics_rows_name_the_first_bad_row(
        (gens, smooth, q, qd, x) in cases(),
        rows in 1usize..=9,
        (which, row, col, bad) in (0usize..3, 0usize..9, 0usize..7, prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY])),
    ) {
        let m = model(&gens, smooth);
        let n = m.dof();
        let (row, col) = (row % rows, col % n);
        let mut ws = Workspace::new(&m);
        let mut inputs = rows_near(&q, &qd, &x, rows);
        inputs[which][row * n + col] = bad;
        let [qs, qds, xs] = &inputs;
        let at = row * n..(row + 1) * n;
        let single = ws
            .inverse_dynamics(&m, &qs[at.clone()], &qds[at.clone()], &xs[at])
            .unwrap_err();
        let mut tau = vec![1.0; rows * n];
        let err = ws.inverse_dynamics_rows(&m, qs, qds, xs, &mut tau).unwrap_err();
        prop_assert_eq!(err, dynamics::DynamicsError::AtPoint { point: row, error: Box::new(single) });
        prop_assert!(tau.iter().all(|&t| t == 0.0));
    }
}

/// Tables of the wrong size are refused by name before anything runs.
#[test]
fn inverse_dynamics_rows_check_the_table_sizes() {
    let m = dynamics::from_urdf_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../puma560/urdf/puma560.urdf"
    ))
    .unwrap();
    let mut ws = Workspace::new(&m);
    let (good, short) = (vec![0.1; 12], vec![0.1; 11]);
    let mut tau = vec![0.0; 12];
    let err = ws
        .inverse_dynamics_rows(&m, &good, &short, &good, &mut tau)
        .unwrap_err();
    assert_eq!(err.to_string(), "`qd` has length 11, expected 12");
    let mut odd = vec![0.0; 13];
    let err = ws
        .inverse_dynamics_rows(&m, &good, &good, &good, &mut odd)
        .unwrap_err();
    assert_eq!(err.to_string(), "`tau` has length 13, expected 12");
    ws.inverse_dynamics_rows(&m, &good, &good, &good, &mut tau)
        .unwrap();
    let one = ws
        .inverse_dynamics(&m, &good[..6], &good[..6], &good[..6])
        .unwrap()
        .to_vec();
    assert!(rel(&tau[6..], &one) < 1e-12);
}
