//! The `dualtrack` program: `run`, `gains`, `eval`, `init`, `study`.

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use dualtrack_cli::error::{CliError, Result};
use dualtrack_cli::{atomic, eval, init, output, study_output};
use dualtrack_sim::SimError;
use dualtrack_sim::limits::Limits;
use dualtrack_sim::provider::RobotProvider as _;
use dualtrack_sim::robots::{ModelRobot, full_model_within};
use dualtrack_sim::scenario::{MethodChoice, Scenario};
use dualtrack_sim::{gains, montecarlo, study};

#[derive(Parser, Debug)]
#[command(
    name = "dualtrack",
    version,
    about = "Optimal trajectory tracking of robot manipulators with exact dual-number derivatives"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Method {
    Auto,
    Continuous,
    Discrete,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum ModelKind {
    /// Rigid bodies only.
    Rigid,
    /// With armature and friction.
    Full,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a tracking study (default: the built-in PUMA-560 scenario of the paper).
    Run {
        /// Scenario TOML file (default: the built-in scenarios/puma560_paper.toml).
        scenario: Option<PathBuf>,
        /// Output directory.
        #[arg(long, default_value = "results")]
        out: PathBuf,
        /// Override the scenario's sweep method (`cost.method`).
        #[arg(long, value_enum)]
        method: Option<Method>,
    },
    /// Compute the optimal gain schedule and write it as JSON.
    Gains {
        /// Scenario TOML file (default: built-in).
        scenario: Option<PathBuf>,
        /// Sweep method (default: the scenario's `cost.method`).
        #[arg(long, value_enum)]
        method: Option<Method>,
        /// Output JSON file.
        #[arg(long)]
        output: PathBuf,
    },
    /// Evaluate dynamics and derivatives at the points of a JSON file.
    Eval {
        /// `puma560` or a URDF file.
        #[arg(long)]
        robot: String,
        /// Dynamics model.
        #[arg(long, value_enum, default_value = "full")]
        model: ModelKind,
        /// Also output the second-order tensors.
        #[arg(long)]
        second_order: bool,
        /// Input JSON `{"points": [{"q","qd","qdd"}...]}`.
        #[arg(long)]
        input: PathBuf,
        /// Output JSON (default: standard output).
        #[arg(long)]
        output: Option<PathBuf>,
    },
    /// Write a ready, commented scenario for a URDF arm (q0, qf, Q, R, baseline gains).
    Init {
        /// The arm's URDF file.
        #[arg(long)]
        robot: PathBuf,
        /// Scenario TOML to write (default: standard output).
        #[arg(long)]
        output: Option<PathBuf>,
        /// Duration of the motion (s).
        #[arg(long, default_value_t = 2.0)]
        tf: f64,
        /// Controller rate (Hz).
        #[arg(long, default_value_t = 1000.0)]
        rate: f64,
    },
    /// Monte Carlo robustness map (seeded, parallel).
    Study {
        /// Scenario TOML file (default: built-in).
        scenario: Option<PathBuf>,
        /// Output directory.
        #[arg(long, default_value = "results/study")]
        out: PathBuf,
        /// Samples per grid cell.
        #[arg(long, default_value_t = 4)]
        samples: usize,
        /// Random seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Success tolerance on the final position error (rad).
        #[arg(long, default_value_t = 1e-3)]
        tolerance: f64,
    },
}

fn load(path: &Option<PathBuf>, method: Option<Method>) -> Result<Scenario> {
    let mut s = match path {
        Some(p) => Scenario::from_file(p)?,
        None => Scenario::builtin()?,
    };
    if let Some(m) = method {
        s.cost.method = match m {
            Method::Auto => MethodChoice::Auto,
            Method::Continuous => MethodChoice::Continuous,
            Method::Discrete => MethodChoice::Discrete,
        };
    }
    Ok(s)
}

/// Writes `text` to standard output; a closed pipe or a full disk is an error, not a panic.
fn print_out(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|source| CliError::Io {
            path: "standard output".into(),
            source,
        })
}

/// Writes a line to standard error. A failure is ignored: there is nowhere left to report it,
/// and the exit code still tells the outcome.
fn print_err(line: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

/// Prints what the URDF loader noticed in the robot's file (links without inertial data, mimic
/// joints) on standard error; the run goes on.
fn warn_about(robot: &str, model: &dynamics::Model) {
    for w in model.urdf_warnings() {
        print_err(&format!("dualtrack: warning: {robot}: {w}"));
    }
}

/// The scenario's robot, its URDF warnings printed.
fn robot_of(s: &Scenario) -> Result<ModelRobot> {
    let robot = ModelRobot::from_spec(&s.robot)?;
    warn_about(&s.robot.name, &robot.full);
    Ok(robot)
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Run {
            scenario,
            out,
            method,
        } => {
            let s = load(&scenario, method)?;
            let robot = robot_of(&s)?;
            s.validate(robot.dof(), &robot.position_limits())?;
            output::check_run_outputs(&s, &out)?;
            let res = study::run_study(&s, &robot, true)?;
            if let Some(note) = res.gains.as_ref().and_then(|g| g.note.as_ref()) {
                eprintln!("dualtrack: {note}");
            }
            output::write_all(&res, &out)?;
            print_out(&output::summary(&res, &out))?;
        }
        Command::Gains {
            scenario,
            method,
            output,
        } => {
            atomic::check_file_target("--output", &output)?;
            let s = load(&scenario, method)?;
            let robot = robot_of(&s)?;
            let nominal = study::prepare(&s, &robot)?;
            let chosen = gains::scenario_schedule(&robot.control, &s, &nominal)
                .map_err(|e| study::in_sweep(e, s.cost.method))?;
            if let Some(note) = &chosen.note {
                eprintln!("dualtrack: {note}");
            }
            let sched = chosen.schedule;
            let json = sched.to_json().map_err(SimError::from)?;
            atomic::write(&output, json.as_bytes())?;
            print_err(&format!(
                "wrote {} ({} knots, K1 {}x{})",
                output.display(),
                sched.len(),
                sched.dims().0,
                sched.dims().1
            ));
        }
        Command::Eval {
            robot,
            model,
            second_order,
            input,
            output,
        } => {
            if let Some(p) = &output {
                atomic::check_file_target("--output", p)?;
            }
            let limits = Limits::from_env()?;
            let full = full_model_within(&robot, &limits).map_err(|e| match e {
                SimError::Invalid { message, .. } => SimError::invalid("--robot", message),
                e => e,
            })?;
            warn_about(&robot, &full);
            if second_order {
                limits.check_second_order_joints("--second-order", full.dof())?;
            }
            let m = match model {
                ModelKind::Rigid => full.rigid(),
                ModelKind::Full => full,
            };
            let text = limits.read_input("--input", &input)?;
            let pts = eval::parse_points(&text, m.dof())?;
            limits.check_eval_output("--input", pts.len(), m.dof(), second_order)?;
            let res = eval::evaluate(&m, &pts, second_order)?;
            let mut json = serde_json::to_string(&res).map_err(|source| CliError::Json {
                path: output
                    .as_ref()
                    .map_or("standard output".into(), |p| p.display().to_string()),
                source,
            })?;
            json.push('\n');
            match output {
                Some(p) => atomic::write(&p, json.as_bytes())?,
                None => print_out(&json)?,
            }
        }
        Command::Init {
            robot,
            output,
            tf,
            rate,
        } => {
            let opts = init::InitOptions { tf, rate_hz: rate };
            // The scenario names the URDF relative to its own folder (how `run` reads it).
            let name = match &output {
                Some(p) => {
                    atomic::ensure_parent(p)?;
                    let folder = p.parent().filter(|f| !f.as_os_str().is_empty());
                    init::relative_to(&robot, folder.unwrap_or(std::path::Path::new(".")))
                }
                None => std::fs::canonicalize(&robot).unwrap_or_else(|_| robot.clone()),
            };
            let name = name.display().to_string();
            let text = init::scenario_text(&robot, &name, &opts)?;
            match output {
                Some(p) => {
                    atomic::write(&p, text.as_bytes())?;
                    eprintln!("wrote {}", p.display());
                }
                None => print!("{text}"),
            }
        }
        Command::Study {
            scenario,
            out,
            samples,
            seed,
            tolerance,
        } => {
            study_output::check_outputs(&out)?;
            let s = load(&scenario, None)?;
            let robot = robot_of(&s)?;
            let opts = montecarlo::StudyOptions {
                samples,
                seed,
                tolerance,
                ..montecarlo::StudyOptions::default()
            };
            let res = montecarlo::run(&s, &robot, &opts)?;
            study_output::write(&res, &out)?;
            print_out(&montecarlo::summary(&res))?;
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // One line per error: a message that carries a parser's line breaks is joined.
            let msg = e.to_string();
            let line: Vec<&str> = msg
                .lines()
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .collect();
            print_err(&format!("dualtrack: error: {}", line.join(" ")));
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
