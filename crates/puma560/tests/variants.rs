//! Model variants for plant/model mismatch: rigid, without friction, mass scale, payload.

use dynamics::Workspace;

const Q: [f64; 6] = [0.3, 0.9, -2.1, 0.4, 0.7, -0.2];
const QD: [f64; 6] = [0.5, -0.4, 0.8, -1.0, 0.6, 0.9];
const QDD: [f64; 6] = [1.0, -2.0, 0.5, 1.5, -0.7, 0.3];

#[test]
fn variants_change_only_what_they_say() {
    let full = puma560::model();
    let mut ws = Workspace::new(&full);
    let t_full = ws.inverse_dynamics(&full, &Q, &QD, &QDD).unwrap().to_vec();
    let rigid = full.rigid();
    let t_rigid = ws.inverse_dynamics(&rigid, &Q, &QD, &QDD).unwrap().to_vec();
    let nofric = full.without_friction();
    let t_nofric = ws
        .inverse_dynamics(&nofric, &Q, &QD, &QDD)
        .unwrap()
        .to_vec();
    for (i, b) in full.bodies().iter().enumerate() {
        let a = b.actuator;
        let coul = if QD[i] > 0.0 {
            a.coulomb.positive
        } else {
            a.coulomb.negative
        };
        // full = no-friction + viscous + Coulomb; no-friction = rigid + armature.
        let fric = a.viscous.mul_add(QD[i], coul);
        assert!((t_full[i] - t_nofric[i] - fric).abs() < 1e-12, "joint {i}");
        assert!(
            (t_nofric[i] - t_rigid[i] - a.armature.mul_add(QDD[i], 0.0)).abs() < 1e-12,
            "joint {i}"
        );
    }
    // Rigid-body torques are linear in the inertial parameters.
    let heavy = rigid.with_mass_scale(1.5).unwrap();
    let t_heavy = ws.inverse_dynamics(&heavy, &Q, &QD, &QDD).unwrap().to_vec();
    for i in 0..6 {
        assert!((t_heavy[i] - t_rigid[i].mul_add(1.5, 0.0)).abs() < 1e-12);
    }
}

#[test]
fn payload_adds_its_potential_energy() {
    let m = puma560::model();
    let mut ws = Workspace::new(&m);
    let c = [0.01, -0.02, 0.05];
    let mass = 2.5;
    let loaded = m.with_payload(mass, c).unwrap();
    let v0 = ws.potential_energy(&m, &Q).unwrap();
    let v1 = ws.potential_energy(&loaded, &Q).unwrap();
    let tool = ws.tool_frame(&m, &Q).unwrap();
    let p = tool.act_point(&dynamics::spatial::Vec3(c));
    // V = -m g . p with g = (0, 0, -9.81).
    let expected = mass.mul_add(9.81, 0.0).mul_add(p.0[2], 0.0);
    assert!(
        (v1 - v0 - expected).abs() < 1e-12,
        "{} vs {}",
        v1 - v0,
        expected
    );
    // And the payload's weight shows up in the static torques.
    let g0 = ws.gravity_torques(&m, &Q).unwrap().to_vec();
    let g1 = ws.gravity_torques(&loaded, &Q).unwrap().to_vec();
    assert!((g1[1] - g0[1]).abs() > 1.0);
}
