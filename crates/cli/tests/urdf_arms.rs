//! Issue 24 parts 6 and 7: `dualtrack init` writes a scenario that `dualtrack run` runs on any
//! fixed-base URDF arm: the UR5 and the Panda of `robots/` (the scenarios in `scenarios/` are
//! what `init` writes for them), and generated arms with axes along x, y and z, 6 to 9 joints
//! and light prismatic grippers. On the nominal plant no baseline diverges and the optimal
//! controller reaches the final state to 1e-6 rad.

use std::path::{Path, PathBuf};

use dualtrack_cli::init::{InitOptions, scenario_text};
use dualtrack_sim::robots::ModelRobot;
use dualtrack_sim::scenario::{ControllerSpec, Scenario};
use dualtrack_sim::study::run_study;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn repo(path: &str) -> PathBuf {
    Path::new(ROOT).join(path)
}

/// Runs the scenario file and checks the nominal plant's runs; returns the optimal
/// controller's worst final position error there.
fn run_and_check(path: &Path) -> f64 {
    let s = Scenario::from_file(path).unwrap();
    let robot = ModelRobot::from_spec(&s.robot).unwrap();
    let res = run_study(&s, &robot, false).unwrap();
    assert_eq!(
        res.runs.len(),
        s.plants.len() * s.disturbances.magnitudes.len() * s.controllers.len()
    );
    let mut worst = 0.0_f64;
    for r in res.runs.iter().filter(|r| r.metrics.plant == "nominal") {
        let m = &r.metrics;
        if m.controller == "feedforward" {
            continue;
        }
        assert!(m.diverged.is_none(), "{}: {m:?}", path.display());
        if m.controller == "optimal" {
            worst = worst.max(m.final_position_error);
        }
    }
    assert!(
        worst < 1e-6,
        "{}: optimal final position error {worst:e}",
        path.display()
    );
    worst
}

#[test]
fn the_committed_scenarios_are_what_init_writes() {
    for arm in ["ur5", "panda"] {
        let urdf = repo(&format!("robots/{arm}.urdf"));
        let text = scenario_text(
            &urdf,
            &format!("../robots/{arm}.urdf"),
            &InitOptions::default(),
        )
        .unwrap();
        let committed = std::fs::read_to_string(repo(&format!("scenarios/{arm}.toml"))).unwrap();
        assert_eq!(
            text, committed,
            "scenarios/{arm}.toml: regenerate it with dualtrack init"
        );
    }
}

#[test]
fn the_ur5_scenario_reaches_the_final_state() {
    run_and_check(&repo("scenarios/ur5.toml"));
}

#[test]
fn the_panda_scenario_reaches_the_final_state() {
    run_and_check(&repo("scenarios/panda.toml"));
}

/// A generated arm: `revolute` joints with axes cycling from `first_axis` (0 = x), link masses
/// from 2 kg down to a light wrist, and `fingers` light prismatic fingers (50 g) on the last
/// link (two are siblings: a tree).
fn urdf(revolute: usize, first_axis: usize, fingers: usize) -> String {
    let mut s = String::from("<robot name=\"gen\">\n<link name=\"base\"/>\n");
    let link = |s: &mut String, name: &str, parent: &str, kind: &str, axis, xyz: [f64; 3], m| {
        let axis = ["1 0 0", "0 1 0", "0 0 1"][axis];
        let (ix, iy, iz, ixy, iyz) = (0.02 * m, 0.025 * m, 0.015 * m, 0.001 * m, 0.0005 * m);
        let (lo, hi) = if kind == "prismatic" {
            (0.0, 0.04)
        } else {
            (-2.5, 2.5)
        };
        s.push_str(&format!(
            "<link name=\"{name}\"><inertial><origin xyz=\"0.01 0.02 0.05\" rpy=\"0 0 0\"/>\
             <mass value=\"{m}\"/><inertia ixx=\"{ix}\" ixy=\"{ixy}\" ixz=\"0\" iyy=\"{iy}\" \
             iyz=\"{iyz}\" izz=\"{iz}\"/></inertial></link>\n\
             <joint name=\"j_{name}\" type=\"{kind}\"><parent link=\"{parent}\"/>\
             <child link=\"{name}\"/><origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>\
             <axis xyz=\"{axis}\"/><limit effort=\"100\" velocity=\"3\" lower=\"{lo}\" \
             upper=\"{hi}\"/></joint>\n",
            xyz[0], xyz[1], xyz[2]
        ));
    };
    for i in 0..revolute {
        let parent = if i == 0 {
            "base".to_string()
        } else {
            format!("l{}", i - 1)
        };
        let mass = 2.0 - 1.7 * i as f64 / (revolute - 1) as f64;
        let xyz = [0.02, 0.01 * (i % 2) as f64, 0.12];
        link(
            &mut s,
            &format!("l{i}"),
            &parent,
            "revolute",
            (first_axis + i) % 3,
            xyz,
            mass,
        );
    }
    let last = format!("l{}", revolute - 1);
    for f in 0..fingers {
        let y = if f == 0 { 0.01 } else { -0.01 };
        link(
            &mut s,
            &format!("finger{f}"),
            &last,
            "prismatic",
            1,
            [0.0, y, 0.05],
            0.05,
        );
    }
    s + "</robot>\n"
}

/// `init` (its defaults: 2 s at 1 kHz) then `run` on generated arms; the scenario names the
/// URDF relative to its own folder.
#[test]
fn init_then_run_on_generated_arms() {
    let dir = std::env::temp_dir().join(format!("dualtrack-gen-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let opts = InitOptions::default();
    for (revolute, first_axis, fingers) in [(6, 2, 0), (7, 0, 0), (6, 1, 1), (6, 0, 2), (7, 2, 2)] {
        let name = format!("gen{revolute}_{first_axis}_{fingers}");
        let path = dir.join(format!("{name}.urdf"));
        std::fs::write(&path, urdf(revolute, first_axis, fingers)).unwrap();
        let text = scenario_text(&path, &format!("{name}.urdf"), &opts).unwrap();
        let mut s = Scenario::from_toml(&text).unwrap();
        assert_eq!(s.trajectory.q0.len(), revolute + fingers);
        assert_eq!(s.controllers.len(), 4);
        assert!(
            s.controllers
                .iter()
                .any(|c| matches!(c, ControllerSpec::ComputedTorque { .. }))
        );
        s.robot.name = format!("{name}.urdf");
        let scenario = dir.join(format!("{name}.toml"));
        std::fs::write(&scenario, &text).unwrap();
        run_and_check(&scenario);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
