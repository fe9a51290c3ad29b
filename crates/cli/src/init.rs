//! `dualtrack init`: a ready, commented scenario for a URDF arm, so that a user with their own
//! arm does not pick q0, qf, Q, R and baseline gains by hand.
//!
//! The choices, per joint `i` (a URDF has no armature, so the control model is rigid):
//! - **Path.** `q0`, `qf` either side of the middle of the joint's limits, `|qf - q0|` half the
//!   range, at most 1 rad (revolute) or 0.1 m (prismatic); unlimited joints move from -0.5 to
//!   0.5 rad.
//! - **Scales.** The effective inertia `m_i = 1 / (M^-1)_ii` (the inertia joint `i` moves with
//!   the others free; the smallest over q0, the middle and qf), a design bandwidth
//!   `omega_0 = min(10 rad/s, rate / 16)` (well below the controller rate) and a position scale
//!   `l_i` of 0.1 rad or 0.01 m.
//! - **Cost (Bryson's rule).** `Q_qq = 1 / l_i^2`, `Q_vv = 1 / (l_i omega_0)^2`,
//!   `R = 1 / tau_i^2` with `tau_i = m_i omega_0^2 l_i` (the torque that moves the joint by `l_i`
//!   at the bandwidth): on a decoupled joint `m_i q'' = u` this puts the optimal loop's poles at
//!   `omega_0` with damping 0.87, whatever the joint's inertia, so a light gripper finger and a
//!   heavy shoulder get gains of the same speed. Full-state terminal constraint, `method =
//!   "auto"` (the discrete sweep where the continuous gains would diverge at the rate).
//! - **Baselines.** PD `kp = M_ii omega^2 + |dg_i/dq_i|`, `kd = 2 M_ii omega` (the mass
//!   matrix's diagonal, the inertia with the other joints held, as a PD holds them; the gravity
//!   stiffness on top) and computed torque with natural frequency `omega`, `zeta = 1`;
//!   `omega = omega_0` halved until the sampled loop on the linearized model is stable at the
//!   rate ([`dualtrack_sim::sampled`]).
//! - **Plants.** The nominal one and one with friction: the URDF's `<dynamics damping friction>`
//!   where it has any, else viscous `0.2 m_i omega_0` (a damping ratio of 0.1) and Coulomb
//!   `0.2 tau_i`.
//! - Torque limits are the URDF's `<limit effort>` (read with the model, reported as
//!   `peak_torque_ratio`; saturation off).

use std::fmt::Write as _;

use dynamics::{JointKind, Model, Workspace};

use dualtrack_sim::error::{Result, SimError};
use dualtrack_sim::robots::ModelRobot;
use dualtrack_sim::sampled;
use dualtrack_sim::scenario::Scenario;
use dualtrack_sim::study::prepare;

/// Options of [`scenario_text`].
#[derive(Debug, Clone, PartialEq)]
pub struct InitOptions {
    /// Duration of the motion (s).
    pub tf: f64,
    /// Controller rate (Hz).
    pub rate_hz: f64,
}

impl Default for InitOptions {
    fn default() -> Self {
        Self {
            tf: 2.0,
            rate_hz: 1000.0,
        }
    }
}

/// The number with 4 significant digits, as TOML reads it.
fn num(x: f64) -> String {
    let r: f64 = format!("{x:.3e}").parse().unwrap_or(x);
    format!("{r:?}")
}

fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| num(*x)).collect();
    format!("[{}]", items.join(", "))
}

/// Per-joint quantities of the generated scenario.
struct Design {
    q0: Vec<f64>,
    qf: Vec<f64>,
    /// Effective inertia per joint, `1 / (M^-1)_ii`.
    m: Vec<f64>,
    /// The mass matrix's diagonal `M_ii` (the inertia with the other joints held), largest
    /// over q0, the middle and qf.
    held: Vec<f64>,
    /// The gravity stiffness `|d g_i / d q_i|` at rest, largest over the same points.
    stiffness: Vec<f64>,
    /// Position scale per joint (rad or m).
    l: Vec<f64>,
    prismatic: Vec<bool>,
}

fn design(model: &Model) -> Result<Design> {
    let n = model.dof();
    let prismatic: Vec<bool> = model
        .bodies()
        .iter()
        .map(|b| b.kind == JointKind::Prismatic)
        .collect();
    let (mut q0, mut qf) = (vec![0.0; n], vec![0.0; n]);
    for (i, lim) in model.position_limits().iter().enumerate() {
        let (lo, hi) = (lim[0], lim[1]);
        let max_step = if prismatic[i] { 0.1 } else { 1.0 };
        let (c, a) = if lo.is_finite() && hi.is_finite() {
            ((lo + hi) / 2.0, (0.5 * (hi - lo)).min(max_step))
        } else if lo.is_finite() {
            (lo + max_step, max_step)
        } else if hi.is_finite() {
            (hi - max_step, max_step)
        } else {
            (0.0, max_step)
        };
        // Rounded to 4 digits as written, then kept inside the limits.
        q0[i] = num(c - a / 2.0).parse::<f64>().unwrap_or(c).clamp(lo, hi);
        qf[i] = num(c + a / 2.0).parse::<f64>().unwrap_or(c).clamp(lo, hi);
    }
    let mut ws = Workspace::new(model);
    let mid: Vec<f64> = q0.iter().zip(&qf).map(|(a, b)| (a + b) / 2.0).collect();
    let mut m = vec![f64::INFINITY; n];
    let (mut held, mut stiffness) = (vec![0.0f64; n], vec![0.0f64; n]);
    let at = |e: dynamics::DynamicsError| {
        SimError::invalid("--robot", format!("dynamics at the generated q0..qf: {e}"))
    };
    for q in [&q0, &mid, &qf] {
        let minv = ws.mass_matrix_inverse(model, q).map_err(at)?;
        for (i, mi) in m.iter_mut().enumerate() {
            *mi = mi.min(1.0 / minv[(i, i)]);
        }
        let lin = ws
            .linearize(model, q, &vec![0.0; n], &vec![0.0; n])
            .map_err(at)?;
        for i in 0..n {
            held[i] = held[i].max(lin.a[(i, i)]);
            stiffness[i] = stiffness[i].max(lin.c[(i, i)].abs());
        }
    }
    if let Some(i) = m.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
        return Err(SimError::invalid(
            "--robot",
            format!(
                "joint {} ({}) moves no inertia",
                i + 1,
                model.joint_names().nth(i).unwrap_or("?")
            ),
        ));
    }
    let l = prismatic
        .iter()
        .map(|&p| if p { 0.01 } else { 0.1 })
        .collect();
    Ok(Design {
        q0,
        qf,
        m,
        held,
        stiffness,
        l,
        prismatic,
    })
}

/// PD gains of bandwidth `omega`: `kp = M_ii omega^2 + |dg_i/dq_i|` (the gravity stiffness on
/// top, which a PD about the feedforward must also hold), `kd = 2 M_ii omega`.
fn pd_gains(d: &Design, omega: f64) -> (Vec<f64>, Vec<f64>) {
    let kp = d
        .held
        .iter()
        .zip(&d.stiffness)
        .map(|(m, k)| m * omega * omega + k)
        .collect();
    let kd = d.held.iter().map(|m| 2.0 * m * omega).collect();
    (kp, kd)
}

/// The scenario text for the URDF arm `model` (rigid; `has_friction`: whether the URDF gives
/// friction) named `robot_name` in the file (the path the scenario will find it at), with the
/// baseline gains at `omega_pd` (PD) and `omega_ct`.
#[allow(clippy::too_many_arguments)]
fn text(
    model: &Model,
    has_friction: bool,
    robot_name: &str,
    opts: &InitOptions,
    d: &Design,
    omega0: f64,
    omega_pd: f64,
    omega_ct: f64,
) -> String {
    let n = model.dof();
    let names: Vec<&str> = model.joint_names().collect();
    let stem = std::path::Path::new(robot_name)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "arm".into());
    let tau: Vec<f64> = (0..n).map(|i| d.m[i] * omega0 * omega0 * d.l[i]).collect();
    let mut q_diag: Vec<f64> = d.l.iter().map(|l| 1.0 / (l * l)).collect();
    q_diag.extend(d.l.iter().map(|l| 1.0 / (l * omega0).powi(2)));
    let r_diag: Vec<f64> = tau.iter().map(|t| 1.0 / (t * t)).collect();
    let direction: Vec<f64> = (0..n)
        .map(|i| {
            let s = if i % 2 == 0 { 1.0 } else { -1.0 };
            if d.prismatic[i] { 0.1 * s } else { s }
        })
        .collect();
    let (kp, kd) = pd_gains(d, omega_pd);
    let limits: Vec<String> = model
        .torque_limits()
        .iter()
        .map(|t| {
            if t.is_finite() {
                num(*t)
            } else {
                "none".into()
            }
        })
        .collect();
    let quoted = |s: &str| serde_json::to_string(s).unwrap_or_else(|_| format!("{s:?}"));

    let mut s = String::new();
    let _ = writeln!(
        s,
        "# A tracking study for {stem}, written by `dualtrack init`: edit freely.\n\
         # Units: SI, radians (metres for prismatic joints). Every key is documented in\n\
         # crates/sim/src/scenario.rs; how the values were chosen in crates/sim/src/init.rs.\n\
         # Joints, in the order of every per-joint list below (depth-first, as Pinocchio):\n\
         #   {}\n\
         # Torque limits (<limit effort>, reported as peak_torque_ratio): {}",
        names.join(", "),
        limits.join(", ")
    );
    let _ = writeln!(s, "name = {}", quoted(&stem));
    let _ = writeln!(
        s,
        "description = {}\n",
        quoted(&format!(
            "{stem}, q0 to qf by a quintic in {} s, {} Hz controller, Q and R by Bryson's rule, full-state terminal constraint",
            opts.tf, opts.rate_hz
        ))
    );
    let _ = writeln!(
        s,
        "[robot]\n\
         name = {}   # relative to this file\n\
         armature = false     # a URDF has no motor armature: rigid bodies\n\
         friction = false     # the control model has no friction\n",
        quoted(robot_name)
    );
    let _ = writeln!(
        s,
        "[trajectory]\n\
         # either side of the middle of each joint's limits\n\
         q0 = {}\n\
         qf = {}\n\
         tf = {}\n",
        list(&d.q0),
        list(&d.qf),
        num(opts.tf)
    );
    let _ = writeln!(
        s,
        "[timing]\n\
         rate_hz = {}      # controller rate, zero-order hold between ticks\n\
         substeps = 10        # RK4 substeps of the plant per period where it is not smooth\n\
         smooth_substeps = 2  # RK4 substeps per period where the plant is smooth\n\
         saturation = false   # clip at the torque limits\n",
        num(opts.rate_hz)
    );
    let _ = writeln!(
        s,
        "[cost]\n\
         # Bryson's rule with a design bandwidth of {} rad/s: 1/l^2 on positions (l = 0.1 rad,\n\
         # 0.01 m), 1/(l w)^2 on velocities, R = 1/tau^2 with tau = m w^2 l, m the joint's\n\
         # effective inertia ({})\n\
         q_diag = {}\n\
         r_diag = {}\n\
         terminal_constraint = true\n\
         # auto: the continuous sweep where its gains are stable at rate_hz, else the discrete one\n\
         method = \"auto\"\n",
        num(omega0),
        list(&d.m),
        list(&q_diag),
        list(&r_diag)
    );
    let _ = writeln!(
        s,
        "[disturbances]\n\
         # dq0 = d * direction (prismatic joints a tenth)\n\
         magnitudes = [0.05, 0.1]\n\
         direction = {}\n\
         plot_magnitude = 0.1\n\
         plot_plant = \"nominal\"\n",
        list(&direction)
    );
    let _ = writeln!(
        s,
        "[[plants]]\n\
         name = \"nominal\"     # the control model itself\n"
    );
    if has_friction {
        let _ = writeln!(
            s,
            "[[plants]]\n\
             name = \"friction\"    # the URDF's <dynamics damping friction>\n\
             friction = true\n"
        );
    } else {
        let viscous: Vec<f64> = d.m.iter().map(|m| 0.2 * m * omega0).collect();
        let coulomb: Vec<f64> = tau.iter().map(|t| 0.2 * t).collect();
        let _ = writeln!(
            s,
            "[[plants]]\n\
             name = \"friction\"    # the URDF has no <dynamics>: viscous 0.2 m w, Coulomb 0.2 tau\n\
             viscous = {}\n\
             coulomb = {}\n",
            list(&viscous),
            list(&coulomb)
        );
    }
    let _ = writeln!(
        s,
        "[[controllers]]\n\
         kind = \"feedforward\"\n\
         name = \"feedforward\"\n\n\
         [[controllers]]\n\
         kind = \"pd\"\n\
         name = \"pd\"\n\
         # kp = M_ii w^2 + |dg_i/dq_i|, kd = 2 M_ii w, w = {} rad/s (M_ii the mass matrix's\n\
         # diagonal, g the gravity torque; stable at rate_hz on the linearized arm)\n\
         kp = {}\n\
         kd = {}\n\n\
         [[controllers]]\n\
         kind = \"computed_torque\"\n\
         name = \"computed_torque\"\n\
         omega = {}\n\
         zeta = {}\n\n\
         [[controllers]]\n\
         kind = \"optimal\"\n\
         name = \"optimal\"",
        num(omega_pd),
        list(&kp),
        list(&kd),
        list(&vec![omega_ct; n]),
        list(&vec![1.0; n])
    );
    s
}

/// A scenario for the URDF at `urdf` (see the module docs), naming it `robot_name` in the file
/// (the path the scenario will find it at: relative to the scenario's folder, or absolute).
pub fn scenario_text(
    urdf: &std::path::Path,
    robot_name: &str,
    opts: &InitOptions,
) -> Result<String> {
    if !(opts.tf.is_finite() && opts.tf > 0.0) {
        return Err(SimError::invalid("--tf", "must be finite and > 0"));
    }
    if !(opts.rate_hz.is_finite() && opts.rate_hz > 0.0) {
        return Err(SimError::invalid("--rate", "must be finite and > 0"));
    }
    // A scenario's robot.name is a URDF by its extension.
    if !robot_name.ends_with(".urdf") {
        return Err(SimError::invalid(
            "--robot",
            format!("{}: the file name must end in .urdf", urdf.display()),
        ));
    }
    // The same limits as every other URDF input (file size, XML depth, joints).
    let limits = dualtrack_sim::limits::Limits::from_env()?;
    let full = dualtrack_sim::robots::urdf_model_within("--robot", urdf, &limits)?;
    if full.dof() == 0 {
        return Err(SimError::invalid("--robot", "the URDF has no moving joint"));
    }
    let robot = ModelRobot {
        control: full.rigid(),
        full,
    };
    let d = design(&robot.control)?;
    let omega0 = (opts.rate_hz / 16.0).min(10.0);
    let (mut omega_pd, mut omega_ct) = (omega0, omega0);
    // Halve the baseline bandwidths until their sampled loops are stable at the rate.
    for _ in 0..12 {
        let t = text(
            &robot.control,
            robot.has_friction(),
            robot_name,
            opts,
            &d,
            omega0,
            omega_pd,
            omega_ct,
        );
        let mut s = Scenario::from_toml(&t)?;
        s.robot.name = urdf.display().to_string();
        let nominal = prepare(&s, &robot)?;
        let (kp, kd) = pd_gains(&d, omega_pd);
        let pd = sampled::worst_radius(&robot.control, &nominal, |_, _| {
            Ok(sampled::pd_gain(&kp, &kd))
        })?;
        let ct = sampled::worst_radius(&robot.control, &nominal, |_, lin| {
            Ok(sampled::computed_torque_gain(
                lin,
                &vec![omega_ct; d.m.len()],
                &vec![1.0; d.m.len()],
            ))
        })?;
        if !pd.unstable() && !ct.unstable() {
            return Ok(t);
        }
        if pd.unstable() {
            omega_pd /= 2.0;
        }
        if ct.unstable() {
            omega_ct /= 2.0;
        }
    }
    Err(SimError::invalid(
        "--robot",
        "no stable PD and computed-torque gains found for this arm at this rate",
    ))
}

/// `path` relative to the folder `base` when both resolve (canonical paths sharing a root),
/// else `path` made absolute: what a scenario in `base` should name `path` by.
pub fn relative_to(path: &std::path::Path, base: &std::path::Path) -> std::path::PathBuf {
    let abs = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    let Ok(base) = std::fs::canonicalize(base) else {
        return abs;
    };
    let (a, b): (Vec<_>, Vec<_>) = (abs.components().collect(), base.components().collect());
    let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    // Sharing only the root: the absolute path says more than a climb to it.
    if common <= 1 {
        return abs;
    }
    let mut rel = std::path::PathBuf::new();
    for _ in common..b.len() {
        rel.push("..");
    }
    for c in &a[common..] {
        rel.push(c);
    }
    rel
}
