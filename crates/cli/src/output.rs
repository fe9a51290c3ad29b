//! Files written by `dualtrack run`: `metrics.json`, `metrics.md`, `run_info.json`,
//! `timeseries/*.csv` and `plots/*.{png,svg}`. Everything is computed in memory first, and the
//! set is written all or nothing ([`OutputSet`]), so a failure never leaves a half-written file
//! nor a mix of old and new files.

use std::fmt::Write as _;
use std::path::Path;

use std::collections::HashMap;

use dualtrack_sim::SimError;
use dualtrack_sim::limits::Limits;
use dualtrack_sim::metrics::{self, MetricsFile};
use dualtrack_sim::scenario::{Scenario, SweepMethod};
use dualtrack_sim::study::{RunResult, StudyResult};

use crate::atomic::{self, Kind, OutputSet};
use crate::error::{CliError, Result};
use crate::plots::{Figure, Panel, Series};

/// At most this many rows per time-series CSV (every `stride`-th tick, last tick included).
pub const CSV_MAX_ROWS: usize = 501;

fn json<T: serde::Serialize>(v: &T) -> Result<Vec<u8>> {
    let mut s = serde_json::to_string_pretty(v).map_err(|source| CliError::Json {
        path: "json".into(),
        source,
    })?;
    s.push('\n');
    Ok(s.into_bytes())
}

fn slug(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// File stem of the CSV of the run of `controller` on `plant` from disturbance `d`.
pub fn stem(plant: &str, d: f64, controller: &str) -> String {
    slug(&format!("{plant}_d{d}_{controller}"))
}

/// File stem of one run's CSV.
pub fn run_stem(r: &RunResult) -> String {
    stem(
        &r.metrics.plant,
        r.metrics.disturbance,
        &r.metrics.controller,
    )
}

/// Longest CSV stem, in bytes: file names are at most 255 bytes, and the temporary sibling
/// adds a prefix.
pub const MAX_STEM_BYTES: usize = 200;

/// The top-level entries of `run`'s output set.
pub const RUN_ENTRIES: [(&str, Kind); 5] = [
    ("metrics.json", Kind::File),
    ("metrics.md", Kind::File),
    ("run_info.json", Kind::File),
    ("timeseries", Kind::Dir),
    ("plots", Kind::Dir),
];

/// Checks, before anything is computed, that `run` can write every output of `s` into `dir`:
/// the folder can take the set, the number of runs is within the [`Limits`], and every run has
/// its own CSV name of a valid length (names that differ only in characters the file names
/// replace by `_`, or in case, collide). Errors name the scenario key.
pub fn check_run_outputs(s: &Scenario, dir: &Path) -> Result<()> {
    let d = &s.disturbances;
    let runs = s.plants.len() as f64 * d.magnitudes.len() as f64 * s.controllers.len() as f64;
    Limits::from_env()?.check_runs("controllers", runs)?;
    let mut seen: HashMap<String, (usize, usize, usize)> = HashMap::new();
    seen.insert("gains_k1".into(), (usize::MAX, 0, 0));
    for (i, p) in s.plants.iter().enumerate() {
        for (k, &m) in d.magnitudes.iter().enumerate() {
            for (j, c) in s.controllers.iter().enumerate() {
                let name = stem(&p.name, m, c.name());
                if name.len() > MAX_STEM_BYTES {
                    let (key, what) = if c.name().len() >= p.name.len() {
                        (format!("controllers[{j}].name"), c.name())
                    } else {
                        (format!("plants[{i}].name"), p.name.as_str())
                    };
                    return Err(SimError::invalid(
                        key,
                        format!(
                            "{what:?} makes the CSV name {name:?} {} bytes long, more than {MAX_STEM_BYTES}",
                            name.len()
                        ),
                    )
                    .into());
                }
                if let Some(&(i0, k0, j0)) = seen.get(&name.to_lowercase()) {
                    let key = if i0 == usize::MAX || j0 != j {
                        format!("controllers[{j}].name")
                    } else if i0 != i {
                        format!("plants[{i}].name")
                    } else {
                        format!("disturbances.magnitudes[{k}]")
                    };
                    let other = if i0 == usize::MAX {
                        "the gain schedule's".to_string()
                    } else {
                        format!(
                            "the run of controller {:?} on plant {:?} at d = {}",
                            s.controllers[j0].name(),
                            s.plants[i0].name,
                            d.magnitudes[k0]
                        )
                    };
                    return Err(SimError::invalid(
                        key,
                        format!(
                            "the run of controller {:?} on plant {:?} at d = {m} would write timeseries/{name}.csv, {other} file name (names differing only in case or in characters other than letters, digits, '-' and '.' collide)",
                            c.name(),
                            p.name
                        ),
                    )
                    .into());
                }
                seen.insert(name.to_lowercase(), (i, k, j));
            }
        }
    }
    atomic::check_set_target("--out", dir, &RUN_ENTRIES)
}

fn ticks_to_write(intervals: usize) -> Vec<usize> {
    let stride = intervals.div_ceil(CSV_MAX_ROWS - 1).max(1);
    let mut ks: Vec<usize> = (0..=intervals).step_by(stride).collect();
    if *ks.last().unwrap_or(&usize::MAX) != intervals {
        ks.push(intervals);
    }
    ks
}

/// CSV of one run: t, q, qd, desired q and qd, applied tau and tau0 (held over [t_k, t_k+1);
/// the last row repeats the last held torque).
pub fn run_csv(res: &StudyResult, r: &RunResult) -> String {
    let nom = &res.nominal;
    let n = nom.n;
    let mut s = String::from("t");
    for name in ["q", "qd", "q_des", "qd_des", "tau", "tau0"] {
        for i in 1..=n {
            // `tau0_i` keeps the nominal torque apart from `tau`.
            let sep = if name == "tau0" { "_" } else { "" };
            let _ = write!(s, ",{name}{sep}{i}");
        }
    }
    s.push('\n');
    // A diverged run's trace ends at the last tick before the divergence; the period it
    // diverged in has no recorded torque when it is the first (empty fields).
    let ticks = r.trace.ticks();
    let torques = r.trace.tau.len() / n.max(1);
    for k in ticks_to_write(ticks) {
        let x = r.trace.state(k);
        let kt = k.min(nom.intervals - 1);
        let _ = write!(s, "{}", r.trace.t[k]);
        for v in x
            .iter()
            .chain(nom.row(&nom.q, k))
            .chain(nom.row(&nom.qd, k))
        {
            let _ = write!(s, ",{v:.9e}");
        }
        match torques {
            0 => s.push_str(&",".repeat(n)),
            _ => {
                for v in r.trace.torque(k.min(torques - 1)) {
                    let _ = write!(s, ",{v:.9e}");
                }
            }
        }
        for v in nom.row(&nom.tau0, kt) {
            let _ = write!(s, ",{v:.9e}");
        }
        s.push('\n');
    }
    s
}

/// A run's legend label: the controller, and where it diverged if it did.
fn label(r: &RunResult) -> String {
    match &r.metrics.diverged {
        Some(d) => format!("{} ({d})", r.metrics.controller),
        None => r.metrics.controller.clone(),
    }
}

/// K1(t) at the ticks, one column per entry `K1_i_j` (1-based).
fn gains_csv(res: &StudyResult) -> Result<Option<String>> {
    let Some(g) = &res.gains else { return Ok(None) };
    let nom = &res.nominal;
    let (m, nx) = (g.gains.inputs(), g.gains.states());
    let mut k1 = vec![0.0; m * nx];
    let mut s = String::from("t");
    for i in 1..=m {
        for j in 1..=nx {
            let _ = write!(s, ",K1_{i}_{j}");
        }
    }
    s.push('\n');
    for k in ticks_to_write(nom.intervals.saturating_sub(1)) {
        let t = k as f64 * nom.h;
        g.gains.k1(t, &mut k1)?;
        let _ = write!(s, "{t}");
        for v in &k1 {
            let _ = write!(s, ",{v:.9e}");
        }
        s.push('\n');
    }
    Ok(Some(s))
}

/// The runs shown in the per-joint figures: the plot plant and plot magnitude.
pub fn plot_case(res: &StudyResult) -> (String, f64) {
    let d = &res.scenario.disturbances;
    let plant = d
        .plot_plant
        .clone()
        .unwrap_or_else(|| res.scenario.plants[0].name.clone());
    let mag = d
        .plot_magnitude
        .unwrap_or_else(|| d.magnitudes.iter().cloned().fold(0.0, f64::max));
    (plant, mag)
}

fn joint_figure(res: &StudyResult, quantity: usize) -> Figure {
    let nom = &res.nominal;
    let n = nom.n;
    let (plant, mag) = plot_case(res);
    let runs: Vec<&RunResult> = res
        .runs
        .iter()
        .filter(|r| r.metrics.plant == plant && r.metrics.disturbance == mag)
        .collect();
    let (what, unit, des_label) = match quantity {
        0 => ("position", "q (rad)", "desired q0"),
        1 => ("velocity", "qd (rad/s)", "desired qd0"),
        _ => ("torque", "tau (N m)", "nominal tau0"),
    };
    let t = &nom.times();
    let panels = (0..n)
        .map(|i| {
            let desired: Vec<(f64, f64)> = match quantity {
                0 => (0..=nom.intervals)
                    .map(|k| (t[k], nom.row(&nom.q, k)[i]))
                    .collect(),
                1 => (0..=nom.intervals)
                    .map(|k| (t[k], nom.row(&nom.qd, k)[i]))
                    .collect(),
                _ => (0..nom.intervals)
                    .map(|k| (t[k], nom.row(&nom.tau0, k)[i]))
                    .collect(),
            };
            let mut series = Vec::with_capacity(runs.len() + 1);
            for (c, r) in runs.iter().enumerate() {
                // A diverged run is named in the legend with no curve: its last values would
                // set the axes.
                let pts = match quantity {
                    _ if r.trace.diverged.is_some() => Vec::new(),
                    0 | 1 => (0..=nom.intervals)
                        .map(|k| (t[k], r.trace.state(k)[quantity * n + i]))
                        .collect(),
                    _ => (0..nom.intervals)
                        .map(|k| (t[k], r.trace.torque(k)[i]))
                        .collect(),
                };
                series.push(Series {
                    label: label(r),
                    points: pts,
                    color: c + 1,
                    dashed: false,
                });
            }
            // The reference last, so that it stays visible on top of the curves.
            series.push(Series {
                label: des_label.into(),
                points: desired,
                color: 0,
                dashed: true,
            });
            Panel {
                title: format!("joint {}", i + 1),
                x_label: "t (s)".into(),
                y_label: unit.into(),
                series,
                legend_lower_left: false,
            }
        })
        .collect();
    Figure {
        title: format!(
            "{}: desired and actual {what}, plant {plant}, d = {mag} rad",
            res.scenario.name
        ),
        rows: n.div_ceil(2),
        cols: 2,
        panels,
        size: (1400, 420 * n.div_ceil(2) as u32),
    }
}

fn error_figure(res: &StudyResult) -> Figure {
    let nom = &res.nominal;
    let mut panels = Vec::new();
    for p in &res.scenario.plants {
        for &d in &res.scenario.disturbances.magnitudes {
            let series = res
                .runs
                .iter()
                .filter(|r| r.metrics.plant == p.name && r.metrics.disturbance == d)
                .enumerate()
                .map(|(c, r)| Series {
                    label: label(r),
                    points: metrics::error_norm(&r.trace, nom)
                        .iter()
                        .enumerate()
                        .map(|(k, e)| (r.trace.t[k], e.max(1e-16).log10()))
                        .collect(),
                    color: c + 1,
                    dashed: false,
                })
                .collect();
            panels.push(Panel {
                title: format!("plant {}, d = {d} rad", p.name),
                x_label: "t (s)".into(),
                y_label: "log10 |q - q0| (rad)".into(),
                series,
                legend_lower_left: true,
            });
        }
    }
    let cols = res.scenario.disturbances.magnitudes.len().min(4);
    let rows = panels.len().div_ceil(cols);
    Figure {
        title: format!("{}: position error norm", res.scenario.name),
        rows,
        cols,
        panels,
        size: (420 * cols as u32 + 100, 380 * rows as u32 + 40),
    }
}

fn gains_figure(res: &StudyResult) -> Result<Option<Figure>> {
    let Some(g) = &res.gains else { return Ok(None) };
    let nom = &res.nominal;
    let (m, nx) = (g.gains.inputs(), g.gains.states());
    let n = m;
    let mut k1 = vec![0.0; m * nx];
    let mut pos: Vec<Vec<(f64, f64)>> = vec![Vec::new(); n];
    let mut vel: Vec<Vec<(f64, f64)>> = vec![Vec::new(); n];
    // K1 at every tick the controller uses (t_0 .. t_{N-1}).
    for k in 0..nom.intervals {
        let t = k as f64 * nom.h;
        g.gains.k1(t, &mut k1)?;
        for i in 0..n {
            // log10 |K|: the gains grow like 1/(tf - t)^2 and 1/(tf - t) near tf.
            pos[i].push((t, k1[i * nx + i].abs().max(1e-16).log10()));
            vel[i].push((t, k1[i * nx + n + i].abs().max(1e-16).log10()));
        }
    }
    let mk = |v: Vec<Vec<(f64, f64)>>, label: &str| -> Vec<Series> {
        v.into_iter()
            .enumerate()
            .map(|(i, points)| Series {
                label: format!(
                    "K1[{}][{}]",
                    i + 1,
                    if label == "Kq" { i + 1 } else { n + i + 1 }
                ),
                points,
                color: i + 1,
                dashed: false,
            })
            .collect()
    };
    Ok(Some(Figure {
        title: format!(
            "{}: optimal gains K1(t), diagonals of the position and velocity blocks (log scale)",
            res.scenario.name
        ),
        rows: 1,
        cols: 2,
        panels: vec![
            Panel {
                title: "position gains |K1[i][i]|".into(),
                x_label: "t (s)".into(),
                y_label: "log10 |K1| (N m / rad)".into(),
                series: mk(pos, "Kq"),
                legend_lower_left: false,
            },
            Panel {
                title: "velocity gains |K1[i][n+i]|".into(),
                x_label: "t (s)".into(),
                y_label: "log10 |K1| (N m s / rad)".into(),
                series: mk(vel, "Kqd"),
                legend_lower_left: false,
            },
        ],
        size: (1400, 520),
    }))
}

/// `run_info.json`: wall times and sizes (kept out of `metrics.json`, whose schema is fixed).
#[derive(Debug, serde::Serialize)]
pub struct RunInfo {
    /// Scenario name.
    pub scenario: String,
    /// Wall time of the gain precompute (linearization, costate, sweep), s; absent when no
    /// controller needs the gains (JSON holds no null).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub precompute_wall_time: Option<f64>,
    /// Wall time of all closed-loop runs, s.
    pub simulation_wall_time: f64,
    /// Number of runs.
    pub runs: usize,
    /// Controller ticks per run.
    pub ticks: usize,
    /// How many runs diverged (each marked `diverged` in `metrics.json`).
    pub diverged_runs: usize,
    /// The sweep of the optimal gains (`continuous` or `discrete`), when they were computed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sweep_method: Option<SweepMethod>,
    /// What the user should know about that choice (`cost.method`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sweep_note: Option<String>,
}

/// Writes every output of a study into `dir`, all or nothing ([`OutputSet`]): the set is
/// built beside `dir` and moved into place, so a failure leaves `dir`'s earlier outputs as they
/// were. Call [`check_run_outputs`] before the study to refuse an impossible set early.
pub fn write_all(res: &StudyResult, dir: &Path) -> Result<()> {
    let rows: Vec<_> = res.runs.iter().map(|r| r.metrics.clone()).collect();
    // Build everything that can fail before the first file is written.
    let metrics_json = json(&MetricsFile { runs: rows.clone() })?;
    let info = RunInfo {
        scenario: res.scenario.name.clone(),
        precompute_wall_time: res.gains.as_ref().map(|g| g.wall_time),
        simulation_wall_time: res.sim_wall_time,
        runs: res.runs.len(),
        ticks: res.nominal.intervals,
        diverged_runs: rows.iter().filter(|r| r.diverged.is_some()).count(),
        sweep_method: res.gains.as_ref().and_then(|g| g.method),
        sweep_note: res.gains.as_ref().and_then(|g| g.note.clone()),
    };
    let info_json = json(&info)?;
    let mut md = format!(
        "# {}\n\n{}\n\nPrecompute (gains) wall time: {}; closed-loop runs: {:.3} s.\n\n",
        res.scenario.name,
        res.scenario.description,
        info.precompute_wall_time
            .map(|t| format!("{t:.3} s"))
            .unwrap_or_else(|| "none".into()),
        res.sim_wall_time
    );
    if let Some(m) = info.sweep_method {
        let m = format!("{m:?}").to_lowercase();
        let _ = writeln!(md, "Optimal gains: the {m} sweep.\n");
    }
    if let Some(note) = &info.sweep_note {
        let _ = writeln!(md, "{note}\n");
    }
    if info.diverged_runs > 0 {
        let _ = writeln!(
            md,
            "{} of {} runs diverged.\n",
            info.diverged_runs, info.runs
        );
    }
    md.push_str(&metrics::markdown(&rows));
    let gains = gains_csv(res)?;
    let figs = [
        joint_figure(res, 0),
        joint_figure(res, 1),
        joint_figure(res, 2),
        error_figure(res),
    ];
    let gfig = gains_figure(res)?;

    let set = OutputSet::begin("--out", dir, &RUN_ENTRIES)?;
    set.build(|set| {
        atomic::write(&set.path("metrics.json"), &metrics_json)?;
        atomic::write(&set.path("metrics.md"), md.as_bytes())?;
        atomic::write(&set.path("run_info.json"), &info_json)?;
        let ts = set.path("timeseries");
        for r in &res.runs {
            atomic::write(
                &ts.join(format!("{}.csv", run_stem(r))),
                run_csv(res, r).as_bytes(),
            )?;
        }
        if let Some(g) = gains {
            atomic::write(&ts.join("gains_K1.csv"), g.as_bytes())?;
        }
        let plots = set.path("plots");
        for (fig, name) in figs
            .iter()
            .zip(["position", "velocity", "torque", "error_norm"])
        {
            fig.save(&plots.join(name))?;
        }
        if let Some(g) = gfig {
            g.save(&plots.join("gains_k1"))?;
        }
        Ok(())
    })?;
    set.commit()
}

/// One-screen terminal summary.
pub fn summary(res: &StudyResult, dir: &Path) -> String {
    let mut s = format!(
        "dualtrack run: {} ({} runs, {} ticks each)\n",
        res.scenario.name,
        res.runs.len(),
        res.nominal.intervals
    );
    if let Some(g) = &res.gains {
        let _ = writeln!(s, "gain precompute: {:.3} s", g.wall_time);
    }
    let _ = writeln!(s, "closed-loop runs: {:.3} s\n", res.sim_wall_time);
    let _ = writeln!(
        s,
        "{:<16} {:<10} {:>6} {:>11} {:>11} {:>11} {:>8} {:>5}",
        "controller", "plant", "d", "rms err", "final q err", "final qd er", "peak", "sat"
    );
    for r in &res.runs {
        let m = &r.metrics;
        if let Some(d) = &m.diverged {
            let _ = writeln!(
                s,
                "{:<16} {:<10} {:>6} {d} ({})",
                m.controller, m.plant, m.disturbance, d.what
            );
            continue;
        }
        let peak = m.peak_torque_ratio.iter().cloned().fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "{:<16} {:<10} {:>6} {:>11.3e} {:>11.3e} {:>11.3e} {:>8.3} {:>5}",
            m.controller,
            m.plant,
            m.disturbance,
            m.rms_position_error,
            m.final_position_error,
            m.final_velocity_error,
            peak,
            m.saturated_samples
        );
    }
    let _ = writeln!(s, "\noutputs in {}", dir.display());
    s
}
