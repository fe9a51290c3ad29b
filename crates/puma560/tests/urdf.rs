//! The PUMA-560 URDF (written from the DH table) gives the same dynamics and kinematics as the
//! DH build.

mod common;
use common::*;
use dynamics::Workspace;

#[test]
fn urdf_matches_dh_build_at_reference_points() {
    let urdf = puma560::urdf_rigid_model().unwrap();
    let dh = puma560::rigid_model();
    assert_eq!(urdf.dof(), 6);
    let names: Vec<&str> = urdf.link_names().collect();
    assert_eq!(
        names,
        ["link1", "link2", "link3", "link4", "link5", "link6"]
    );
    for i in 0..6 {
        assert_eq!(urdf.position_limits()[i], dh.position_limits()[i]);
    }
    assert_eq!(urdf.torque_limits(), &puma560::TORQUE_LIMITS);
    let mut wu = Workspace::new(&urdf);
    let mut wd = Workspace::new(&dh);
    let mut worst = Worst::default();
    for p in &points() {
        let label = p["label"].as_str().unwrap();
        let (q, qd, qdd) = (vec(p, "q"), vec(p, "qd"), vec(p, "qdd"));
        let tu = wu.inverse_dynamics(&urdf, &q, &qd, &qdd).unwrap().to_vec();
        worst.record("tau urdf-ref", label, rel_err(&tu, &vec(p, "tau_rigid")));
        let td = wd.inverse_dynamics(&dh, &q, &qd, &qdd).unwrap().to_vec();
        worst.record("tau urdf-dh", label, rel_err(&tu, &td));
        let mu = dm_flat(wu.mass_matrix(&urdf, &q).unwrap());
        worst.record("M urdf-ref", label, rel_err(&mu, &flat(&mat(p, "M_rigid"))));
        let lu = wu.linearize(&urdf, &q, &qd, &qdd).unwrap();
        worst.record(
            "dtau_dq urdf",
            label,
            rel_err(&dm_flat(&lu.c), &flat(&mat(p, "dtau_dq"))),
        );
        // Tool frame = DH frame {6}.
        let fu = wu.tool_frame(&urdf, &q).unwrap().to_homogeneous();
        let fd = wd.tool_frame(&dh, &q).unwrap().to_homogeneous();
        let fu: Vec<f64> = fu.iter().copied().collect();
        let fd: Vec<f64> = fd.iter().copied().collect();
        worst.record("tool frame", label, rel_err(&fu, &fd));
    }
    worst.report_and_check();
}
