//! `dualtrack eval`: dynamics and derivatives at user points, as JSON.
//!
//! Input `{"points": [{"q": [..], "qd": [..], "qdd": [..]}, ...]}` (other fields ignored, so the
//! reference vectors file is valid input). Output `{"joint_names": [..], "points": [...]}`, the
//! joint names in the order of the entries, the points in input order with `tau`,
//! `mass_matrix`, `gravity`, `coriolis`, `dtau_dq`, `dtau_dqd`, `ddq_dq`, `ddq_dqd`, `minv`
//! and, with `--second-order`, `d2tau_dq2`, `d2tau_dq_dqd`, `d2tau_dqd2`, `dM_dq`.
//! Conventions of `shared/reference/README.md`: `J[i][j] = d out_i / d x_j`; tensors
//! `T[i][j][k]` with the first index the torque. `ddq_*` and `minv` are taken at
//! `tau = ` the point's own inverse-dynamics torque.

use dynamics::{Model, Workspace};
use nalgebra::DMatrix;
use serde::Serialize;
use serde_json::Value;

use dualtrack_sim::error::{Result, SimError};
use dualtrack_sim::model_dynamics::describe;

/// One input point.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Position.
    pub q: Vec<f64>,
    /// Velocity.
    pub qd: Vec<f64>,
    /// Acceleration.
    pub qdd: Vec<f64>,
}

/// Parses and checks the input; errors name the point and the field.
pub fn parse_points(text: &str, n: usize) -> Result<Vec<Point>> {
    let v: Value = serde_json::from_str(text)
        .map_err(|e| SimError::invalid("input", format!("not valid JSON: {e}")))?;
    let pts = v
        .get("points")
        .and_then(Value::as_array)
        .ok_or_else(|| SimError::invalid("points", "missing array `points`"))?;
    let mut out = Vec::with_capacity(pts.len());
    for (k, p) in pts.iter().enumerate() {
        let field = |name: &str| -> Result<Vec<f64>> {
            let key = format!("points[{k}].{name}");
            let arr = p
                .get(name)
                .and_then(Value::as_array)
                .ok_or_else(|| SimError::invalid(&key, "missing array"))?;
            if arr.len() != n {
                return Err(SimError::invalid(
                    &key,
                    format!("expected {n} numbers, got {}", arr.len()),
                ));
            }
            arr.iter()
                .enumerate()
                .map(|(i, x)| {
                    x.as_f64().filter(|f| f.is_finite()).ok_or_else(|| {
                        SimError::invalid(format!("{key}[{i}]"), "not a finite number")
                    })
                })
                .collect()
        };
        out.push(Point {
            q: field("q")?,
            qd: field("qd")?,
            qdd: field("qdd")?,
        });
    }
    Ok(out)
}

/// One output point.
#[derive(Debug, Clone, Serialize)]
pub struct EvalPoint {
    /// Inverse dynamics torque.
    pub tau: Vec<f64>,
    /// M(q).
    pub mass_matrix: Vec<Vec<f64>>,
    /// g(q).
    pub gravity: Vec<f64>,
    /// C(q, qd) qd.
    pub coriolis: Vec<f64>,
    /// d tau / d q.
    pub dtau_dq: Vec<Vec<f64>>,
    /// d tau / d qd.
    pub dtau_dqd: Vec<Vec<f64>>,
    /// d qdd / d q at tau.
    pub ddq_dq: Vec<Vec<f64>>,
    /// d qdd / d qd at tau.
    pub ddq_dqd: Vec<Vec<f64>>,
    /// M^-1.
    pub minv: Vec<Vec<f64>>,
    /// d2 tau_i / dq_j dq_k.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub d2tau_dq2: Option<Vec<Vec<Vec<f64>>>>,
    /// d2 tau_i / dq_j dqd_k.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub d2tau_dq_dqd: Option<Vec<Vec<Vec<f64>>>>,
    /// d2 tau_i / dqd_j dqd_k.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub d2tau_dqd2: Option<Vec<Vec<Vec<f64>>>>,
    /// d M_ij / d q_k.
    #[serde(rename = "dM_dq", skip_serializing_if = "Option::is_none")]
    pub dm_dq: Option<Vec<Vec<Vec<f64>>>>,
}

/// The output file.
#[derive(Debug, Clone, Serialize)]
pub struct EvalOutput {
    /// The model's joint names in the order of every vector's entries and every matrix's rows
    /// and columns ([`Model::joint_names`]).
    pub joint_names: Vec<String>,
    /// Points in input order.
    pub points: Vec<EvalPoint>,
}

fn rows<'a>(m: impl Into<nalgebra::DMatrixView<'a, f64>>) -> Vec<Vec<f64>> {
    let m = m.into();
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

/// Evaluates every point on `model`.
pub fn evaluate(model: &Model, points: &[Point], second_order: bool) -> Result<EvalOutput> {
    let mut ws = Workspace::new(model);
    let mut out = Vec::with_capacity(points.len());
    for (k, p) in points.iter().enumerate() {
        let ctx = |e: dynamics::DynamicsError| {
            SimError::invalid(format!("points[{k}]"), describe(model, &e))
        };
        let lin = ws
            .linearize(model, &p.q, &p.qd, &p.qdd)
            .map_err(ctx)?
            .clone();
        let mass: DMatrix<f64> = ws.mass_matrix(model, &p.q).map_err(ctx)?.clone();
        let gravity = ws.gravity_torques(model, &p.q).map_err(ctx)?.to_vec();
        let coriolis = ws.coriolis(model, &p.q, &p.qd).map_err(ctx)?.to_vec();
        let ss = ws.state_space(model, &p.q, &p.qd, &lin.tau).map_err(ctx)?;
        let (ddq_dq, ddq_dqd, minv) = (rows(ss.ddq_dq()), rows(ss.ddq_dqd()), rows(ss.minv()));
        let mut e = EvalPoint {
            tau: lin.tau.clone(),
            mass_matrix: rows(&mass),
            gravity,
            coriolis,
            dtau_dq: rows(&lin.c),
            dtau_dqd: rows(&lin.b),
            ddq_dq,
            ddq_dqd,
            minv,
            d2tau_dq2: None,
            d2tau_dq_dqd: None,
            d2tau_dqd2: None,
            dm_dq: None,
        };
        if second_order {
            let so = ws.second_order(model, &p.q, &p.qd, &p.qdd).map_err(ctx)?;
            e.d2tau_dq2 = Some(so.d2tau_dq2.to_nested());
            e.d2tau_dq_dqd = Some(so.d2tau_dq_dqd.to_nested());
            e.d2tau_dqd2 = Some(so.d2tau_dqd2.to_nested());
            e.dm_dq = Some(so.dm_dq.to_nested());
        }
        out.push(e);
    }
    Ok(EvalOutput {
        joint_names: model.joint_names().map(str::to_owned).collect(),
        points: out,
    })
}
