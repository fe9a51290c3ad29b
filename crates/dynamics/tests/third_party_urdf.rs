//! The two third-party URDF arms of `../shared/robots/` (UR5, Franka Panda) against Pinocchio's
//! values on the same files: the joint order (depth-first, siblings in file order; the Panda's
//! two fingers are siblings), the loader's warnings (the Panda's mimic finger), and the
//! dynamics and derivatives at the points files' states, joint for joint.

use dynamics::{Model, UrdfWarning, Workspace};
use serde_json::Value;

fn shared(file: &str) -> String {
    format!(
        "{}/../../../shared/robots/{file}",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn load(robot: &str) -> (Model, Value) {
    let model = dynamics::from_urdf_file(shared(&format!("{robot}.urdf")))
        .unwrap()
        .rigid()
        .with_gravity([0.0, 0.0, -9.81])
        .unwrap();
    let text = std::fs::read_to_string(shared(&format!("{robot}_points.json"))).unwrap();
    (model, serde_json::from_str(&text).unwrap())
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// The numbers of nested arrays, in order (row-major for `[i][j]`, `[i][j][k]`).
fn flatten(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(flatten).collect(),
        x => vec![x.as_f64().unwrap()],
    }
}

/// Largest `|a - b|` over the entries, relative to `max(1, max |b|)`.
fn scaled_error(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(1.0_f64, |s, x| s.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0_f64, |e, (x, y)| e.max((x - y).abs()))
        / scale
}

fn rows(m: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
        .collect()
}

/// Every point of the robot's file: tau, M, g, dtau/dq, dtau/dqd and the second-order tensors,
/// in the file's joint order, to 1e-10 relative (Pinocchio agrees with the reference PUMA-560 to
/// 1e-13; a permuted order is off by O(1)).
fn check_points(robot: &str) {
    let (model, file) = load(robot);
    let names: Vec<&str> = file["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(model.joint_names().collect::<Vec<_>>(), names, "{robot}");
    let mut ws = Workspace::new(&model);
    let mut worst = 0.0_f64;
    for (k, p) in file["points"].as_array().unwrap().iter().enumerate() {
        let (q, qd, qdd) = (vector(&p["q"]), vector(&p["qd"]), vector(&p["qdd"]));
        let mut check = |what: &str, got: &[f64], want: &[f64]| {
            let e = scaled_error(got, want);
            assert!(e < 1e-10, "{robot} point {k} {what}: scaled error {e:e}");
            worst = worst.max(e);
        };
        let lin = ws.linearize(&model, &q, &qd, &qdd).unwrap().clone();
        check("tau", &lin.tau, &vector(&p["tau"]));
        check("dtau_dq", &rows(&lin.c), &flatten(&p["dtau_dq"]));
        check("dtau_dqd", &rows(&lin.b), &flatten(&p["dtau_dqd"]));
        let m = ws.mass_matrix(&model, &q).unwrap().clone();
        check("M", &rows(&m), &flatten(&p["M"]));
        let g = ws.gravity_torques(&model, &q).unwrap().to_vec();
        check("g", &g, &vector(&p["g"]));
        let so = ws.second_order(&model, &q, &qd, &qdd).unwrap();
        for (name, t) in [
            ("d2tau_dq2", &so.d2tau_dq2),
            ("d2tau_dq_dqd", &so.d2tau_dq_dqd),
            ("d2tau_dqd2", &so.d2tau_dqd2),
            ("dM_dq", &so.dm_dq),
        ] {
            let want = flatten(&p["second_order"][name]);
            let got: Vec<f64> = t.to_nested().concat().concat();
            check(name, &got, &want);
        }
    }
    eprintln!("{robot}: worst scaled error {worst:e}");
}

#[test]
fn ur5_matches_pinocchio_in_its_joint_order() {
    check_points("ur5");
}

#[test]
fn panda_matches_pinocchio_in_its_joint_order() {
    check_points("panda");
}

/// The Panda's right finger mimics the left one: kept as its own joint, with a warning. Its
/// massless frame links (`panda_link8`, `panda_hand_tcp`) are fixed to the massive hand, so no
/// body is massless and that is the only warning.
#[test]
fn panda_warns_about_its_mimic_finger() {
    let (model, _) = load("panda");
    assert_eq!(
        model.urdf_warnings(),
        [UrdfWarning::MimicJoint {
            joint: "panda_finger_joint2".into(),
            mimicked: "panda_finger_joint1".into()
        }]
    );
    let (ur5, _) = load("ur5");
    assert_eq!(ur5.urdf_warnings(), []);
}
