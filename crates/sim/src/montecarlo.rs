//! `dualtrack study`: a seeded Monte Carlo robustness map beyond the paper.
//!
//! The grid is disturbance magnitude (up to `max_disturbance` rad) x link-mass factor
//! (1 +- `max_mass_error`). In every cell `samples` cases are drawn with a seeded generator:
//! the magnitude and mass factor uniform in the cell, a random sign per joint for the
//! disturbance direction, a payload uniform in [0, `max_payload`] kg at the tool, and friction on
//! with probability 1/2 (the friction of the scenario's first plant with friction, else the
//! robot's own). Every controller of the scenario runs every case (in parallel with
//! rayon), twice: with a linear drive (the commanded torque applied as it is) and with the
//! drive clipping at the torque limits (`saturation`); the scenario's own `timing.saturation`
//! is not read. Success, the same with either drive: final position error below `tolerance`,
//! no applied torque beyond the limits (peak |tau| / limit <= 1) and no divergence; with the
//! clipping drive the torque part holds by construction, so success there is reaching the
//! tolerance with the torque the drive can give. A run within the limits is the same with
//! either drive (the clip is the identity there), so its clipping twin is not simulated again. A diverged case is recorded
//! as such (time and joint); the statistics count them and take the error percentiles and the
//! median RMS tracking error over the others.
//!
//! The study is a value ([`StudyReport`], serializable; its [`table`], [`markdown`] and
//! [`summary`] as text); the program writes it as `study.json`, `study.md` and heat maps.

use std::fmt::Write as _;

use rayon::prelude::*;
use serde::Serialize;

use crate::closed_loop::{Divergence, LoopOptions, simulate_recording};
use crate::error::{Result, SimError};
use crate::limits::Limits;
use crate::metrics;
use crate::provider::RobotProvider;
use crate::rng::Gaussian;
use crate::scenario::{PlantSpec, Scenario};
use crate::study::{gains_if_needed, in_run, make_controller, prepare, progress_bar};

/// Options of the robustness study.
#[derive(Debug, Clone)]
pub struct StudyOptions {
    /// Cases per grid cell.
    pub samples: usize,
    /// Seed of the case generator.
    pub seed: u64,
    /// Success tolerance on the final position error (rad).
    pub tolerance: f64,
    /// Largest disturbance magnitude (rad).
    pub max_disturbance: f64,
    /// Largest relative link-mass error.
    pub max_mass_error: f64,
    /// Largest payload (kg).
    pub max_payload: f64,
    /// Cells along the disturbance axis.
    pub disturbance_cells: usize,
    /// Cells along the mass axis.
    pub mass_cells: usize,
    /// Show a progress bar.
    pub progress: bool,
}

impl Default for StudyOptions {
    fn default() -> Self {
        Self {
            samples: 4,
            seed: 1,
            tolerance: 1e-3,
            max_disturbance: 1.0,
            max_mass_error: 0.3,
            max_payload: 2.0,
            disturbance_cells: 5,
            mass_cells: 5,
            progress: true,
        }
    }
}

/// One drawn case.
#[derive(Debug, Clone, Serialize)]
pub struct Case {
    /// Grid cell (disturbance index, mass index).
    pub cell: (usize, usize),
    /// Disturbance magnitude (rad).
    pub disturbance: f64,
    /// Direction signs.
    pub direction: Vec<f64>,
    /// Link-mass factor.
    pub mass_scale: f64,
    /// Payload (kg).
    pub payload: f64,
    /// Friction on.
    pub friction: bool,
}

/// Outcome of one controller on one case with one drive.
#[derive(Debug, Clone, Serialize)]
pub struct Outcome {
    /// Controller name.
    pub controller: String,
    /// Case index.
    pub case: usize,
    /// The drive clipped at the torque limits.
    pub saturation: bool,
    /// Final position error (rad); absent when the run diverged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub final_position_error: Option<f64>,
    /// RMS position tracking error over the run, all joints (rad); absent when the run
    /// diverged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rms_position_error: Option<f64>,
    /// Max peak torque ratio over joints (up to the divergence, if any).
    pub peak_torque_ratio: f64,
    /// Present when the run diverged: where, and on which joint.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub diverged: Option<Divergence>,
    /// Success by the study's criterion.
    pub success: bool,
}

/// Statistics of one controller with one drive.
#[derive(Debug, Clone, Serialize)]
pub struct ControllerStats {
    /// Controller name.
    pub controller: String,
    /// The drive clipped at the torque limits.
    pub saturation: bool,
    /// Fraction of successful cases.
    pub success_rate: f64,
    /// Fraction of cases with the final position error below the tolerance (torque ignored).
    pub converged_rate: f64,
    /// Fraction of cases that stayed within the torque limits (error ignored).
    pub within_limits_rate: f64,
    /// How many cases diverged.
    pub diverged: usize,
    /// Median final position error of the cases that did not diverge (rad); absent when all
    /// diverged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub median_final_error: Option<f64>,
    /// 95th percentile of the final position error of the cases that did not diverge (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub p95_final_error: Option<f64>,
    /// Median RMS position tracking error of the cases that did not diverge (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub median_rms_error: Option<f64>,
    /// Success rate per cell, `[disturbance][mass]`.
    pub cell_success: Vec<Vec<f64>>,
}

/// The whole study.
#[derive(Debug, Clone, Serialize)]
pub struct StudyReport {
    /// Scenario name.
    pub scenario: String,
    /// Seed.
    pub seed: u64,
    /// Tolerance (rad).
    pub tolerance: f64,
    /// Disturbance cell edges (rad).
    pub disturbance_edges: Vec<f64>,
    /// Mass-factor cell edges.
    pub mass_edges: Vec<f64>,
    /// Drawn cases.
    pub cases: Vec<Case>,
    /// Outcomes, controller-major, then the drive (linear, clipping), then the case.
    pub outcomes: Vec<Outcome>,
    /// Statistics per controller and drive, in the order of the outcomes.
    pub stats: Vec<ControllerStats>,
    /// Wall time (s).
    pub wall_time: f64,
}

fn edges(lo: f64, hi: f64, cells: usize) -> Vec<f64> {
    (0..=cells)
        .map(|i| lo + (hi - lo) * i as f64 / cells as f64)
        .collect()
}

/// Draws the cases (deterministic in the seed).
pub fn draw_cases(n: usize, opts: &StudyOptions) -> Vec<Case> {
    let de = edges(0.0, opts.max_disturbance, opts.disturbance_cells);
    let me = edges(
        1.0 - opts.max_mass_error,
        1.0 + opts.max_mass_error,
        opts.mass_cells,
    );
    let mut g = Gaussian::new(opts.seed);
    let mut cases = Vec::new();
    for i in 0..opts.disturbance_cells {
        for j in 0..opts.mass_cells {
            for _ in 0..opts.samples {
                let d = de[i] + (de[i + 1] - de[i]) * g.uniform();
                let m = me[j] + (me[j + 1] - me[j]) * g.uniform();
                let direction = (0..n)
                    .map(|_| if g.uniform() < 0.5 { -1.0 } else { 1.0 })
                    .collect();
                cases.push(Case {
                    cell: (i, j),
                    disturbance: d,
                    direction,
                    mass_scale: m,
                    payload: opts.max_payload * g.uniform(),
                    friction: g.uniform() < 0.5,
                });
            }
        }
    }
    cases
}

fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    let last = sorted.len().checked_sub(1)?;
    sorted.get((last as f64 * p).round() as usize).copied()
}

/// The outcome of one run by the study's success criterion.
fn outcome(
    controller: &str,
    case: usize,
    saturation: bool,
    m: metrics::RunMetrics,
    tolerance: f64,
) -> Outcome {
    let peak = m.peak_torque_ratio.iter().cloned().fold(0.0, f64::max);
    let converged = m.diverged.is_none();
    let final_error = converged.then_some(m.final_position_error);
    Outcome {
        controller: controller.to_string(),
        case,
        saturation,
        final_position_error: final_error,
        rms_position_error: converged.then_some(m.rms_position_error),
        peak_torque_ratio: peak,
        success: final_error.is_some_and(|e| e < tolerance) && peak <= 1.0,
        diverged: m.diverged,
    }
}

/// The drive of a statistics row, as the tables and panels name it.
pub fn drive_label(saturation: bool) -> &'static str {
    if saturation {
        "clips at limits"
    } else {
        "linear"
    }
}

/// Runs the study.
pub fn run(s: &Scenario, robot: &dyn RobotProvider, opts: &StudyOptions) -> Result<StudyReport> {
    if opts.samples == 0 || opts.disturbance_cells == 0 || opts.mass_cells == 0 {
        return Err(SimError::invalid("--samples", "must be >= 1"));
    }
    if !opts.tolerance.is_finite() {
        return Err(SimError::invalid(
            "--tolerance",
            format!("must be finite, got {}", opts.tolerance),
        ));
    }
    if opts.tolerance <= 0.0 {
        return Err(SimError::invalid(
            "--tolerance",
            format!("must be > 0, got {}", opts.tolerance),
        ));
    }
    // Before anything is computed: every case and outcome is held in memory.
    let runs = opts.samples as f64
        * opts.disturbance_cells as f64
        * opts.mass_cells as f64
        * s.controllers.len() as f64
        * 2.0; // the linear and the clipping drive
    Limits::from_env()?.check_runs("--samples", runs)?;
    let start = std::time::Instant::now();
    let nominal = prepare(s, robot)?;
    let gains = gains_if_needed(s, robot, &nominal)?;
    let n = robot.dof();
    let limits = robot.torque_limits();
    let cases = draw_cases(n, opts);
    // The friction of a case with friction on: that of the scenario's first plant with
    // friction (its coefficients, for a robot without friction data of its own), else the
    // robot's.
    let friction = s
        .plants
        .iter()
        .find(|p| p.friction || p.viscous.is_some() || p.coulomb.is_some())
        .cloned()
        .unwrap_or_else(|| PlantSpec {
            friction: true,
            ..s.plants[0].clone()
        });
    let jobs: Vec<(usize, usize)> = (0..s.controllers.len())
        .flat_map(|c| (0..cases.len()).map(move |k| (c, k)))
        .collect();
    let bar = progress_bar(opts.progress, jobs.len(), "monte carlo", "eta");
    let outcomes: Vec<Result<Vec<Outcome>>> = jobs
        .par_iter()
        .map(|&(ci, k)| {
            let case = &cases[k];
            let spec = PlantSpec {
                name: format!("case{k}"),
                friction: case.friction && friction.friction,
                viscous: friction.viscous.clone().filter(|_| case.friction),
                coulomb: friction.coulomb.clone().filter(|_| case.friction),
                mass_scale: case.mass_scale,
                payload_mass: case.payload,
                payload_com: vec![0.0; 3],
                noise_q: 0.0,
                noise_qd: 0.0,
                seed: 0,
            };
            let mut x0 = vec![0.0; 2 * n];
            for i in 0..n {
                x0[i] = s.trajectory.q0[i] + case.disturbance * case.direction[i];
            }
            let name = s.controllers[ci].name().to_string();
            let mut pair = Vec::with_capacity(2);
            for saturation in [false, true] {
                if saturation {
                    // Within the limits the clip is the identity: the clipping run would be
                    // the same run, bit for bit.
                    let linear: &Outcome = &pair[0];
                    if linear.diverged.is_none() && linear.peak_torque_ratio <= 1.0 {
                        let twin = Outcome {
                            saturation: true,
                            ..linear.clone()
                        };
                        pair.push(twin);
                        continue;
                    }
                }
                let mut plant = robot.plant(&spec)?;
                let mut ctrl =
                    make_controller(&s.controllers[ci], &nominal, robot, gains.as_ref())?;
                let lo = LoopOptions {
                    substeps: s.timing.substeps,
                    smooth_substeps: s.timing.smooth_substeps,
                    saturation,
                    ..LoopOptions::default()
                };
                let tr = simulate_recording(plant.as_mut(), ctrl.as_mut(), &nominal, &x0, &lo)
                    .map_err(|e| in_run(e, &name, &spec.name, case.disturbance))?;
                let m =
                    metrics::compute(&name, &spec.name, case.disturbance, &tr, &nominal, &limits);
                pair.push(outcome(&name, k, saturation, m, opts.tolerance));
            }
            bar.inc(1);
            Ok(pair)
        })
        .collect();
    bar.finish_and_clear();
    let pairs = outcomes.into_iter().collect::<Result<Vec<_>>>()?;
    // Controller-major, then the drive, then the case (the jobs are controller-major).
    let mut outcomes = Vec::with_capacity(2 * pairs.len());
    for c in 0..s.controllers.len() {
        let of_c = &pairs[c * cases.len()..(c + 1) * cases.len()];
        for drive in 0..2 {
            outcomes.extend(of_c.iter().map(|p| p[drive].clone()));
        }
    }
    let mut stats = Vec::new();
    for (c, saturation) in s.controllers.iter().flat_map(|c| [(c, false), (c, true)]) {
        let mine: Vec<&Outcome> = outcomes
            .iter()
            .filter(|o| o.controller == c.name() && o.saturation == saturation)
            .collect();
        let rate = |f: &dyn Fn(&Outcome) -> bool| {
            mine.iter().filter(|o| f(o)).count() as f64 / mine.len().max(1) as f64
        };
        let mut errs: Vec<f64> = mine.iter().filter_map(|o| o.final_position_error).collect();
        errs.sort_by(f64::total_cmp);
        let mut rms: Vec<f64> = mine.iter().filter_map(|o| o.rms_position_error).collect();
        rms.sort_by(f64::total_cmp);
        let mut cell = vec![vec![0.0; opts.mass_cells]; opts.disturbance_cells];
        for o in &mine {
            let (i, j) = cases[o.case].cell;
            if o.success {
                cell[i][j] += 1.0 / opts.samples as f64;
            }
        }
        stats.push(ControllerStats {
            controller: c.name().to_string(),
            saturation,
            success_rate: rate(&|o: &Outcome| o.success),
            converged_rate: rate(&|o: &Outcome| {
                o.final_position_error.is_some_and(|e| e < opts.tolerance)
            }),
            within_limits_rate: rate(&|o: &Outcome| o.peak_torque_ratio <= 1.0),
            diverged: mine.iter().filter(|o| o.diverged.is_some()).count(),
            median_final_error: percentile(&errs, 0.5),
            p95_final_error: percentile(&errs, 0.95),
            median_rms_error: percentile(&rms, 0.5),
            cell_success: cell,
        });
    }
    Ok(StudyReport {
        scenario: s.name.clone(),
        seed: opts.seed,
        tolerance: opts.tolerance,
        disturbance_edges: edges(0.0, opts.max_disturbance, opts.disturbance_cells),
        mass_edges: edges(
            1.0 - opts.max_mass_error,
            1.0 + opts.max_mass_error,
            opts.mass_cells,
        ),
        cases,
        outcomes,
        stats,
        wall_time: start.elapsed().as_secs_f64(),
    })
}

/// Markdown table of the statistics, a row per controller and drive.
pub fn table(r: &StudyReport) -> String {
    let mut s = String::from(
        "| controller | drive | success rate | final error < tol | within torque limits | diverged | median RMS error (rad) | median final error (rad) | 95th pct final error (rad) |\n| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
    );
    let e = |v: Option<f64>| v.map_or_else(|| "-".to_string(), |v| format!("{v:.3e}"));
    for c in &r.stats {
        let _ = writeln!(
            s,
            "| {} | {} | {:.1}% | {:.1}% | {:.1}% | {} | {} | {} | {} |",
            c.controller,
            drive_label(c.saturation),
            100.0 * c.success_rate,
            100.0 * c.converged_rate,
            100.0 * c.within_limits_rate,
            c.diverged,
            e(c.median_rms_error),
            e(c.median_final_error),
            e(c.p95_final_error)
        );
    }
    s
}

/// Terminal summary.
pub fn summary(r: &StudyReport) -> String {
    format!(
        "dualtrack study: {} ({} cases x {} controllers x 2 drives, seed {}, tolerance {} rad, {:.1} s)\n\n{}",
        r.scenario,
        r.cases.len(),
        r.stats.len() / 2,
        r.seed,
        r.tolerance,
        r.wall_time,
        table(r)
    )
}

/// `study.md`: the criterion, the wall time and the [`table`].
pub fn markdown(r: &StudyReport) -> String {
    format!(
        "# Robustness study: {}\n\nSeed {}, success = final position error < {} rad and no applied torque beyond the limits, with a linear drive and with a drive that clips at the limits (where the torque part holds by construction).\nWall time {:.1} s.\n\n{}",
        r.scenario,
        r.seed,
        r.tolerance,
        r.wall_time,
        table(r)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nominal::Nominal;
    use crate::provider::OptimalGains;
    use crate::robot::{Pendulums, RobotDynamics};

    /// One pendulum; its plants are the control model scaled by the case's mass factor.
    struct Pendulum;

    impl RobotProvider for Pendulum {
        fn dof(&self) -> usize {
            1
        }
        fn position_limits(&self) -> Vec<(f64, f64)> {
            vec![(-3.0, 3.0)]
        }
        fn torque_limits(&self) -> Vec<f64> {
            vec![50.0]
        }
        fn control_model(&self) -> Result<Box<dyn RobotDynamics>> {
            self.plant(&PlantSpec {
                name: "control".into(),
                friction: false,
                mass_scale: 1.0,
                payload_mass: 0.0,
                payload_com: vec![0.0; 3],
                noise_q: 0.0,
                noise_qd: 0.0,
                seed: 0,
                viscous: None,
                coulomb: None,
            })
        }
        fn plant(&self, spec: &PlantSpec) -> Result<Box<dyn RobotDynamics>> {
            Ok(Box::new(Pendulums {
                m: vec![spec.mass_scale],
                b: vec![0.0],
                k: vec![spec.mass_scale],
                limits: self.torque_limits(),
            }))
        }
        fn optimal_gains(&self, _s: &Scenario, _n: &Nominal) -> Result<OptimalGains> {
            Err(SimError::GainsMissing {
                controller: "not used".into(),
            })
        }
    }

    /// A PD controller with gains far beyond the stability of RK4 at the controller period
    /// diverges on every case; feedforward does not.
    const SCENARIO: &str = r#"
name = "pendulum"
[robot]
name = "test"
[trajectory]
q0 = [0.0]
qf = [0.5]
tf = 0.5
[timing]
rate_hz = 100.0
substeps = 1
smooth_substeps = 1
[cost]
q_diag = [1.0, 1.0]
r_diag = [1.0]
[disturbances]
magnitudes = [0.1]
direction = [1.0]
[[plants]]
name = "nominal"
[[controllers]]
kind = "feedforward"
name = "ff"
[[controllers]]
kind = "pd"
name = "wild"
kp = [1e9]
kd = [1e7]
"#;

    #[test]
    fn diverged_cases_are_flagged_with_their_time_and_json_holds_no_null() {
        let s = Scenario::from_toml(SCENARIO).unwrap();
        let opts = StudyOptions {
            samples: 2,
            disturbance_cells: 1,
            mass_cells: 1,
            progress: false,
            ..StudyOptions::default()
        };
        let r = run(&s, &Pendulum, &opts).unwrap();
        let wild: Vec<&Outcome> = r
            .outcomes
            .iter()
            .filter(|o| o.controller == "wild" && !o.saturation)
            .collect();
        assert_eq!(wild.len(), 2);
        for o in &wild {
            assert!(o.diverged.is_some() && !o.success);
            let t = o.diverged.as_ref().unwrap().t;
            assert!((0.0..=0.5).contains(&t), "{t}");
            assert!(o.final_position_error.is_none() && o.rms_position_error.is_none());
        }
        let stats = |c: &str, sat: bool| {
            r.stats
                .iter()
                .find(|x| x.controller == c && x.saturation == sat)
                .unwrap()
        };
        assert_eq!(stats("wild", false).diverged, 2);
        assert!(stats("wild", false).median_final_error.is_none());
        assert!(stats("wild", false).median_rms_error.is_none());
        assert_eq!(stats("ff", false).diverged, 0);
        assert!(stats("ff", false).median_final_error.unwrap().is_finite());
        assert!(stats("ff", false).median_rms_error.unwrap() > 0.0);
        // The clipping drive bounds the wild torque at the limit: it no longer diverges.
        assert_eq!(stats("wild", true).diverged, 0);
        assert_eq!(stats("wild", true).within_limits_rate, 1.0);
        // What `study.json` holds: the report as serde writes it.
        let text = serde_json::to_string_pretty(&r).unwrap();
        assert!(!text.contains("null"), "{text}");
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        // stats: ff linear, ff clipping, wild linear, wild clipping.
        assert_eq!(v["stats"][2]["diverged"], 2);
        assert_eq!(v["stats"][3]["saturation"], true);
        // outcomes: ff (2 linear, 2 clipping), then wild.
        assert!(v["outcomes"][4]["diverged"]["t"].is_f64());
        assert!(v["outcomes"][0]["rms_position_error"].is_f64());
        let row = table(&r);
        assert!(
            row.contains("| wild | linear | 0.0% | 0.0% |") && row.contains("| 2 | - | - | - |"),
            "{row}"
        );
        assert!(row.contains("| wild | clips at limits |"), "{row}");
        assert!(markdown(&r).ends_with(&row));
    }

    /// The clipping drive's outcomes are those of a run with `saturation` on: simulated again
    /// for a controller beyond the limits, the linear run's twin for one within them.
    #[test]
    fn clipping_outcomes_are_those_of_a_clipping_run() {
        let text = SCENARIO.replace("kp = [1e9]\nkd = [1e7]", "kp = [1000.0]\nkd = [40.0]");
        let s = Scenario::from_toml(&text).unwrap();
        let opts = StudyOptions {
            samples: 2,
            disturbance_cells: 1,
            mass_cells: 1,
            progress: false,
            ..StudyOptions::default()
        };
        let r = run(&s, &Pendulum, &opts).unwrap();
        let cases = draw_cases(1, &opts);
        let nominal = prepare(&s, &Pendulum).unwrap();
        for o in &r.outcomes {
            let c = s
                .controllers
                .iter()
                .find(|c| c.name() == o.controller)
                .unwrap();
            let case = &cases[o.case];
            let mut plant = Pendulum
                .plant(&PlantSpec {
                    mass_scale: case.mass_scale,
                    ..s.plants[0].clone()
                })
                .unwrap();
            let mut ctrl = make_controller(c, &nominal, &Pendulum, None).unwrap();
            let x0 = [
                s.trajectory.q0[0] + case.disturbance * case.direction[0],
                0.0,
            ];
            let lo = LoopOptions {
                substeps: 1,
                smooth_substeps: 1,
                saturation: o.saturation,
                ..LoopOptions::default()
            };
            let tr = simulate_recording(plant.as_mut(), ctrl.as_mut(), &nominal, &x0, &lo).unwrap();
            let m = metrics::compute(&o.controller, "p", case.disturbance, &tr, &nominal, &[50.0]);
            assert_eq!(
                o.final_position_error,
                Some(m.final_position_error),
                "{o:?}"
            );
            assert_eq!(o.rms_position_error, Some(m.rms_position_error), "{o:?}");
            let peak = m.peak_torque_ratio[0];
            assert_eq!(o.peak_torque_ratio, peak, "{o:?}");
            if o.controller == "wild" {
                // 1000 N m/rad on more than 0.05 rad: beyond the 50 N m limit unless clipped.
                assert_eq!(peak <= 1.0, o.saturation, "{o:?}");
                assert!(o.saturation || !o.success, "{o:?}");
            }
        }
    }
}
