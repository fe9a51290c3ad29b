//! Dual-number derivatives against the reference (Pinocchio 4.1.0 analytic derivatives):
//! first order at all 20 points, second-order tensors at the 5 points that carry them.

mod common;
use common::*;
use dynamics::Workspace;

#[test]
fn first_derivatives_match_reference() {
    let full = puma560::model();
    let rigid = full.rigid();
    let mut ws = Workspace::new(&rigid);
    let mut worst = Worst::default();
    for p in &points() {
        let label = p["label"].as_str().unwrap();
        let (q, qd, qdd) = (vec(p, "q"), vec(p, "qd"), vec(p, "qdd"));
        let lin = ws.linearize(&rigid, &q, &qd, &qdd).unwrap();
        worst.record("tau(dual)", label, rel_err(&lin.tau, &vec(p, "tau_rigid")));
        worst.record(
            "dtau_dq",
            label,
            rel_err(&dm_flat(&lin.c), &flat(&mat(p, "dtau_dq"))),
        );
        worst.record(
            "dtau_dqd",
            label,
            rel_err(&dm_flat(&lin.b), &flat(&mat(p, "dtau_dqd"))),
        );
        worst.record(
            "dtau_dqdd",
            label,
            rel_err(&dm_flat(&lin.a), &flat(&mat(p, "dtau_dqdd"))),
        );
        let ss = ws
            .state_space(&rigid, &q, &qd, &vec(p, "tau_rigid"))
            .unwrap();
        worst.record(
            "ddq_dq",
            label,
            rel_err_to_max(
                &dm_flat(&ss.ddq_dq().into_owned()),
                &flat(&mat(p, "ddq_dq")),
            ),
        );
        worst.record(
            "ddq_dqd",
            label,
            rel_err_to_max(
                &dm_flat(&ss.ddq_dqd().into_owned()),
                &flat(&mat(p, "ddq_dqd")),
            ),
        );
        worst.record(
            "Minv(G)",
            label,
            rel_err_to_max(&dm_flat(&ss.minv().into_owned()), &flat(&mat(p, "Minv"))),
        );
        // F's upper blocks are [0, I].
        for i in 0..6 {
            for j in 0..12 {
                assert_eq!(ss.f[(i, j)], if j == i + 6 { 1.0 } else { 0.0 });
            }
        }
        // Full model: same dtau/dq; dtau/dqd gains diag(G^2 B); A = M_full.
        let lin = ws.linearize(&full, &q, &qd, &qdd).unwrap();
        worst.record(
            "full dtau_dq",
            label,
            rel_err(&dm_flat(&lin.c), &flat(&mat(p, "dtau_dq"))),
        );
        let mut b_ref = mat(p, "dtau_dqd");
        for (i, l) in puma560::LINKS.iter().enumerate() {
            // Viscous friction is linear: its slope G^2 B holds at qd = 0 too; the exact
            // Coulomb step contributes slope 0.
            b_ref[i][i] += mul(l.gear_ratio.powi(2), l.motor_viscous);
        }
        worst.record(
            "full dtau_dqd",
            label,
            rel_err(&dm_flat(&lin.b), &flat(&b_ref)),
        );
        worst.record(
            "full dtau_dqdd",
            label,
            rel_err(&dm_flat(&lin.a), &flat(&mat(p, "M_full"))),
        );
        worst.record(
            "full tau(dual)",
            label,
            rel_err(&lin.tau, &vec(p, "tau_full")),
        );
    }
    worst.report_and_check();
}

#[test]
fn second_order_tensors_match_reference() {
    let rigid = puma560::rigid_model();
    let mut ws = Workspace::new(&rigid);
    let mut worst = Worst::default();
    let mut count = 0;
    for p in &points() {
        if p.get("second_order").is_none() {
            continue;
        }
        count += 1;
        let label = p["label"].as_str().unwrap();
        let so_ref = &p["second_order"];
        let (q, qd, qdd) = (vec(p, "q"), vec(p, "qd"), vec(p, "qdd"));
        let so = ws.second_order(&rigid, &q, &qd, &qdd).unwrap();
        worst.record(
            "d2tau_dq2",
            label,
            rel_err(
                so.d2tau_dq2.as_slice(),
                &flat3(&tensor(so_ref, "d2tau_dq2")),
            ),
        );
        worst.record(
            "d2tau_dq_dqd",
            label,
            rel_err(
                so.d2tau_dq_dqd.as_slice(),
                &flat3(&tensor(so_ref, "d2tau_dq_dqd")),
            ),
        );
        worst.record(
            "d2tau_dqd2",
            label,
            rel_err(
                so.d2tau_dqd2.as_slice(),
                &flat3(&tensor(so_ref, "d2tau_dqd2")),
            ),
        );
        worst.record(
            "dM_dq",
            label,
            rel_err(so.dm_dq.as_slice(), &flat3(&tensor(so_ref, "dM_dq"))),
        );
    }
    assert_eq!(count, 5);
    worst.report_and_check();
}

/// The costate-weighted Hessian of forward dynamics at the reference points (rigid model,
/// `tau = tau_rigid`) against central differences of the exact gradient `(F^T l, G^T l)`.
#[test]
fn costate_hessian_matches_differences_of_state_space() {
    let rigid = puma560::rigid_model();
    let mut ws = Workspace::new(&rigid);
    let lambda: Vec<f64> = (0..12).map(|i| (0.7 * i as f64 + 0.3).sin()).collect();
    let h = 1e-6;
    let mut worst = 0.0f64;
    for p in points().iter().take(6) {
        let (q, qd, tau) = (vec(p, "q"), vec(p, "qd"), vec(p, "tau_rigid"));
        let ch = ws
            .costate_hessian(&rigid, &q, &qd, &tau, &lambda)
            .unwrap()
            .clone();
        let z: Vec<f64> = q.iter().chain(&qd).chain(&tau).copied().collect();
        let mut grad = |z: &[f64]| -> Vec<f64> {
            let ss = ws
                .state_space(&rigid, &z[..6], &z[6..12], &z[12..])
                .unwrap();
            (0..18)
                .map(|c| {
                    (0..12)
                        .map(|r| {
                            mul(
                                lambda[r],
                                if c < 12 {
                                    ss.f[(r, c)]
                                } else {
                                    ss.g[(r, c - 12)]
                                },
                            )
                        })
                        .sum()
                })
                .collect()
        };
        for k in 0..18 {
            let mut zp = z.clone();
            zp[k] += h;
            let mut zm = z.clone();
            zm[k] -= h;
            let (gp, gm) = (grad(&zp), grad(&zm));
            let scale = gp.iter().fold(1.0f64, |a, v| a.max(v.abs()));
            for r in 0..18 {
                let fd = div(gp[r] - gm[r], h + h);
                let got = match (r < 12, k < 12) {
                    (true, true) => ch.xx[(r, k)],
                    (true, false) => ch.xtau[(r, k - 12)],
                    (false, true) => ch.xtau[(k, r - 12)],
                    (false, false) => ch.tautau[(r - 12, k - 12)],
                };
                worst = worst.max(div((got - fd).abs(), scale));
            }
        }
    }
    println!(
        "costate Hessian vs FD of exact gradient: max error {worst:.3e} (relative to the column's largest entry)"
    );
    assert!(worst < 1e-6, "{worst}");
}
