//! The typed-in parameter table equals `shared/reference/puma560_rtb_model.json` bit for bit.

use serde_json::Value;

const MODEL: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/reference/puma560_rtb_model.json"
);

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

#[test]
fn parameters_equal_reference_model_file() {
    let v: Value = serde_json::from_str(&std::fs::read_to_string(MODEL).unwrap()).unwrap();
    let links = v["links"].as_array().unwrap();
    assert_eq!(links.len(), 6);
    for (p, l) in puma560::LINKS.iter().zip(links) {
        assert_eq!(p.a, f(&l["a"]));
        assert_eq!(p.d, f(&l["d"]));
        assert_eq!(p.alpha, f(&l["alpha"]));
        assert_eq!(p.offset, f(&l["offset"]));
        assert_eq!(p.mass, f(&l["m"]));
        assert_eq!(p.motor_inertia, f(&l["Jm"]));
        assert_eq!(p.gear_ratio, f(&l["G"]));
        assert_eq!(p.motor_viscous, f(&l["B"]));
        for k in 0..2 {
            assert_eq!(p.qlim[k], f(&l["qlim"][k]));
            assert_eq!(p.motor_coulomb[k], f(&l["Tc"][k]));
        }
        for i in 0..3 {
            assert_eq!(p.com[i], f(&l["r"][i]));
            for j in 0..3 {
                assert_eq!(p.inertia[i][j], f(&l["I"][i][j]));
            }
        }
    }
    let cfg = &v["named_configurations"];
    for (name, q) in [
        ("qz", puma560::QZ),
        ("qr", puma560::QR),
        ("qs", puma560::QS),
        ("qn", puma560::QN),
    ] {
        for i in 0..6 {
            assert_eq!(q[i], f(&cfg[name]["q"][i]), "{name}[{i}]");
        }
    }
    for i in 0..3 {
        assert_eq!(puma560::GRAVITY[i], f(&v["gravity"][i]));
    }
}

#[test]
fn model_limits_and_armature() {
    let m = puma560::model();
    assert_eq!(m.dof(), 6);
    for (i, p) in puma560::LINKS.iter().enumerate() {
        assert_eq!(m.position_limits()[i], p.qlim);
        let b = &m.bodies()[i];
        let expected = <f64 as core::ops::Mul>::mul(p.gear_ratio.powi(2), p.motor_inertia);
        assert_eq!(b.actuator.armature, expected);
        assert!(b.actuator.coulomb.positive > 0.0 && b.actuator.coulomb.negative < 0.0);
    }
    let r = puma560::rigid_model();
    assert!(
        r.bodies()
            .iter()
            .all(|b| b.actuator == dynamics::Actuator::default())
    );
}
