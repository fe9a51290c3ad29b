//! The 20 reference points of `shared/reference/puma560_vectors.json` (RTB 1.5.0 and Pinocchio
//! 4.1.0): torques, mass matrices, gravity, Coriolis, forward dynamics and `M^-1`.

mod common;
use common::*;
use dynamics::Workspace;

#[test]
fn torques_mass_matrix_gravity_coriolis_match_reference() {
    let full = puma560::model();
    let rigid = full.rigid();
    let mut ws = Workspace::new(&full);
    let mut worst = Worst::default();
    let pts = points();
    assert_eq!(pts.len(), 20);
    for p in &pts {
        let label = p["label"].as_str().unwrap();
        let (q, qd, qdd) = (vec(p, "q"), vec(p, "qd"), vec(p, "qdd"));
        let tau = ws.inverse_dynamics(&rigid, &q, &qd, &qdd).unwrap().to_vec();
        worst.record("tau_rigid", label, rel_err(&tau, &vec(p, "tau_rigid")));
        let tau = ws.inverse_dynamics(&full, &q, &qd, &qdd).unwrap().to_vec();
        worst.record("tau_full", label, rel_err(&tau, &vec(p, "tau_full")));
        let g = ws.gravity_torques(&full, &q).unwrap().to_vec();
        worst.record("g", label, rel_err(&g, &vec(p, "g")));
        let c = ws.coriolis(&full, &q, &qd).unwrap().to_vec();
        worst.record("c", label, rel_err(&c, &vec(p, "c")));
        let m = dm_flat(ws.mass_matrix(&rigid, &q).unwrap());
        worst.record("M_rigid", label, rel_err(&m, &flat(&mat(p, "M_rigid"))));
        let m = dm_flat(ws.mass_matrix(&full, &q).unwrap());
        worst.record("M_full", label, rel_err(&m, &flat(&mat(p, "M_full"))));
        let minv = dm_flat(ws.mass_matrix_inverse(&rigid, &q).unwrap());
        worst.record("Minv", label, rel_err_to_max(&minv, &flat(&mat(p, "Minv"))));
        // Forward dynamics inverts inverse dynamics at the reference torque.
        let qdd_r = ws
            .forward_dynamics(&rigid, &q, &qd, &vec(p, "tau_rigid"))
            .unwrap()
            .to_vec();
        worst.record("aba(rigid)", label, rel_err(&qdd_r, &qdd));
        let qdd_f = ws
            .forward_dynamics(&full, &q, &qd, &vec(p, "tau_full"))
            .unwrap()
            .to_vec();
        worst.record("aba(full)", label, rel_err(&qdd_f, &qdd));
    }
    worst.report_and_check();
}

#[test]
fn model_reports_consistency_warnings_for_links_1_and_3() {
    let m = puma560::model();
    let links: Vec<String> = m
        .consistency_warnings()
        .iter()
        .filter_map(|w| match w {
            dynamics::ConsistencyWarning::TriangleInequality { link, .. } => Some(link.clone()),
            _ => None,
        })
        .collect();
    assert_eq!(links, vec!["link1".to_string(), "link3".to_string()]);
    assert_eq!(m.torque_limits(), &puma560::TORQUE_LIMITS);
}
