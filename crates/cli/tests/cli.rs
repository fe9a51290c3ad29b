//! The `dualtrack` program end to end: `eval` against the reference vectors, and the error
//! contract (exit code 2, a message naming the point and field, nothing written).

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

const REF: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/reference/puma560_vectors.json"
);

fn exe() -> Command {
    Command::new(env!("CARGO_BIN_EXE_dualtrack"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dualtrack-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn flat(v: &Value, out: &mut Vec<f64>) {
    match v {
        Value::Array(a) => a.iter().for_each(|x| flat(x, out)),
        Value::Number(n) => out.push(n.as_f64().unwrap()),
        _ => panic!("not numeric: {v}"),
    }
}

/// Max of |ours - ref| / scale over entries; `relative_to_max` scales by the largest |ref|.
fn err(ours: &Value, reference: &Value, relative_to_max: bool) -> f64 {
    let (mut a, mut b) = (Vec::new(), Vec::new());
    flat(ours, &mut a);
    flat(reference, &mut b);
    assert_eq!(a.len(), b.len());
    let big = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(&b)
        .map(|(x, y)| {
            (x - y).abs()
                / if relative_to_max {
                    big
                } else {
                    y.abs().max(1.0)
                }
        })
        .fold(0.0, f64::max)
}

#[test]
fn eval_rigid_second_order_matches_reference() {
    let dir = tmp("eval");
    let out = dir.join("out.json");
    let st = exe()
        .args([
            "eval",
            "--robot",
            "puma560",
            "--model",
            "rigid",
            "--second-order",
            "--input",
            REF,
        ])
        .arg("--output")
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    let ours: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let reference: Value = serde_json::from_str(&std::fs::read_to_string(REF).unwrap()).unwrap();
    let (op, rp) = (
        ours["points"].as_array().unwrap(),
        reference["points"].as_array().unwrap(),
    );
    assert_eq!(op.len(), 20);
    let mut worst: f64 = 0.0;
    let mut n_second = 0;
    for (o, r) in op.iter().zip(rp) {
        for (mine, theirs, rel) in [
            ("tau", "tau_rigid", false),
            ("mass_matrix", "M_rigid", false),
            ("gravity", "g", false),
            ("coriolis", "c", false),
            ("dtau_dq", "dtau_dq", false),
            ("dtau_dqd", "dtau_dqd", false),
            ("ddq_dq", "ddq_dq", true),
            ("ddq_dqd", "ddq_dqd", true),
            ("minv", "Minv", true),
        ] {
            let e = err(&o[mine], &r[theirs], rel);
            assert!(e < 1e-9, "{} {mine}: {e:e}", r["label"]);
            worst = worst.max(e);
        }
        if let Some(so) = r.get("second_order") {
            n_second += 1;
            for f in ["d2tau_dq2", "d2tau_dq_dqd", "d2tau_dqd2"] {
                let e = err(&o[f], &so[f], false);
                assert!(e < 1e-9, "{} {f}: {e:e}", r["label"]);
            }
            let e = err(&o["dM_dq"], &so["dM_dq"], false);
            assert!(e < 1e-9, "{} dM_dq: {e:e}", r["label"]);
        }
    }
    assert!(n_second >= 5);
    eprintln!("eval vs reference: worst scaled error {worst:e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn eval_full_model_adds_armature_and_friction() {
    let dir = tmp("evalfull");
    let out = dir.join("out.json");
    let st = exe()
        .args(["eval", "--robot", "puma560", "--input", REF])
        .arg("--output")
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    let ours: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let reference: Value = serde_json::from_str(&std::fs::read_to_string(REF).unwrap()).unwrap();
    for (o, r) in ours["points"]
        .as_array()
        .unwrap()
        .iter()
        .zip(reference["points"].as_array().unwrap())
    {
        assert!(
            err(&o["tau"], &r["tau_full"], false) < 1e-9,
            "{}",
            r["label"]
        );
        assert!(
            err(&o["mass_matrix"], &r["M_full"], false) < 1e-9,
            "{}",
            r["label"]
        );
        assert!(o.get("d2tau_dq2").is_none());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_eval_input_names_point_and_field_and_writes_nothing() {
    let dir = tmp("bad");
    let input = dir.join("in.json");
    let out = dir.join("out.json");
    let z = "[0,0,0,0,0,0]";
    std::fs::write(
        &input,
        format!(r#"{{"points": [{{"q": {z}, "qd": {z}, "qdd": {z}}}, {{"q": {z}, "qd": [0,0,0,0,0], "qdd": {z}}}]}}"#),
    )
    .unwrap();
    let o = exe()
        .args(["eval", "--robot", "puma560", "--input"])
        .arg(&input)
        .arg("--output")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(msg.contains("points[1].qd"), "{msg}");
    assert!(!out.exists());
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        1,
        "only the input is left"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn invalid_scenario_exits_with_code_2_naming_the_key() {
    let dir = tmp("scen");
    let text = dualtrack_sim::scenario::BUILTIN_PAPER.replace("tf = 2.0", "tf = 0.0");
    let path = dir.join("bad.toml");
    std::fs::write(&path, text).unwrap();
    let o = exe()
        .arg("run")
        .arg(&path)
        .arg("--out")
        .arg(dir.join("out"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("trajectory.tf"));
    assert!(!dir.join("out").exists());
    let unknown = dualtrack_sim::scenario::BUILTIN_PAPER.replace("[timing]", "[timing]\nrate = 5");
    std::fs::write(&path, unknown).unwrap();
    let o = exe()
        .arg("gains")
        .arg(&path)
        .arg("--output")
        .arg(dir.join("g.json"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("rate"));
    assert!(!dir.join("g.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

const SHARED_ROBOTS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/robots");

/// `eval` on the Panda: the output names the joints in the order of its entries (Pinocchio's,
/// as in the points file), and the mimic finger is reported on standard error.
#[test]
fn eval_names_the_joints_and_reports_urdf_warnings() {
    let dir = tmp("names");
    let out = dir.join("out.json");
    let points = format!("{SHARED_ROBOTS}/panda_points.json");
    let o = exe()
        .args(["eval", "--robot", &format!("{SHARED_ROBOTS}/panda.urdf")])
        .args(["--model", "rigid", "--input", &points])
        .arg("--output")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let ours: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let file: Value = serde_json::from_str(&std::fs::read_to_string(&points).unwrap()).unwrap();
    assert_eq!(ours["joint_names"], file["joint_names"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("warning") && stderr.contains("`panda_finger_joint2` mimics"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A scenario naming `arm.urdf` finds it next to itself, from any working directory, whether
/// the scenario's own path is given relative or absolute.
#[test]
fn scenario_paths_are_relative_to_the_scenario_file() {
    let dir = tmp("paths");
    let sub = dir.join("arm");
    std::fs::create_dir_all(&sub).unwrap();
    std::fs::write(sub.join("arm.urdf"), puma560::URDF).unwrap();
    let text = dualtrack_sim::scenario::BUILTIN_PAPER
        .replace(r#"name = "puma560""#, r#"name = "arm.urdf""#)
        .replace("armature = true", "armature = false")
        .replace("rate_hz = 1000.0", "rate_hz = 100.0");
    assert!(text.contains("arm.urdf"));
    std::fs::write(sub.join("scenario.toml"), text).unwrap();
    let elsewhere = dir.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    for (cwd, scenario) in [
        (&dir, PathBuf::from("arm/scenario.toml")),
        (&elsewhere, sub.join("scenario.toml")),
    ] {
        let out = dir.join("g.json");
        let _ = std::fs::remove_file(&out);
        let o = exe()
            .current_dir(cwd)
            .arg("gains")
            .arg(&scenario)
            .args(["--method", "discrete", "--output"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{}: {}",
            scenario.display(),
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(out.exists());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 24: the three commands for a user's own arm (README): `init` writes a scenario that
/// names the URDF relative to itself, `run` runs it from another working directory (exit 0,
/// the optimal controller at the final state), and `gains` writes its schedule.
#[test]
fn init_then_run_a_urdf_arm_from_any_directory() {
    let dir = tmp("init");
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/ur5.urdf");
    std::fs::create_dir_all(dir.join("robots")).unwrap();
    std::fs::copy(urdf, dir.join("robots/ur5.urdf")).unwrap();
    let scenario = dir.join("studies/ur5.toml");
    let o = exe()
        .current_dir(&dir)
        .args(["init", "--robot", "robots/ur5.urdf"])
        .args(["--output", "studies/ur5.toml", "--tf", "1"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&scenario).unwrap();
    assert!(
        text.contains("name = \"../robots/ur5.urdf\""),
        "a relative robot path: {text}"
    );
    let elsewhere = dir.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    let out = dir.join("results");
    let o = exe()
        .current_dir(&elsewhere)
        .arg("run")
        .arg(&scenario)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    let runs = m["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 16);
    for r in runs {
        if r["controller"] == "optimal" && r["plant"] == "nominal" {
            let e = r["final_position_error"].as_f64().unwrap();
            assert!(e < 1e-6, "{r}");
        }
    }
    let gains = dir.join("gains.json");
    let o = exe()
        .current_dir(&elsewhere)
        .arg("gains")
        .arg(&scenario)
        .arg("--output")
        .arg(&gains)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(gains.exists());
    // A file that is not a URDF, by name or by content, is an input error naming --robot.
    std::fs::write(dir.join("bad.urdf"), "<robot name=\"x\"><link></robot>").unwrap();
    for bad in [scenario.clone(), dir.join("bad.urdf")] {
        let o = exe().args(["init", "--robot"]).arg(&bad).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{}", bad.display());
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(stderr.contains("--robot"), "{stderr}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 24: the issue's reproduction, the built-in scenario with `armature = false`: `run`
/// exits 0, the default method says it took the discrete sweep, the paper's PD gains diverge
/// on the light wrist and are recorded as such, the optimal controller reaches the final state,
/// the MPC row stays within the torque limits.
#[test]
fn the_rigid_puma_study_survives_its_diverging_pd() {
    let dir = tmp("rigid");
    let text = dualtrack_sim::scenario::BUILTIN_PAPER
        .replace("armature = true", "armature = false")
        .replace("magnitudes = [0.05, 0.1, 0.2, 0.4]", "magnitudes = [0.4]");
    std::fs::write(dir.join("rigid.toml"), text).unwrap();
    let out = dir.join("results");
    let o = exe()
        .arg("run")
        .arg(dir.join("rigid.toml"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(stderr.contains("cost.method = \"auto\""), "{stderr}");
    let json = std::fs::read_to_string(out.join("metrics.json")).unwrap();
    assert!(!json.contains("null"));
    let m: Value = serde_json::from_str(&json).unwrap();
    let runs = m["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 10);
    for r in runs {
        let diverged = r.get("diverged").is_some();
        assert_eq!(diverged, r["controller"] == "pd", "{r}");
        if r["controller"] == "optimal" && r["plant"] == "nominal" {
            assert!(r["final_position_error"].as_f64().unwrap() < 1e-6, "{r}");
        }
        if r["controller"] == "mpc" {
            // The built-in's MPC row (issue 26): within the limits by construction.
            let peak = r["peak_torque_ratio"].as_array().unwrap();
            assert!(peak.iter().all(|p| p.as_f64().unwrap() <= 1.0), "{r}");
            eprintln!(
                "mpc on {}: final error {}",
                r["plant"], r["final_position_error"]
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
