//! Shared helpers: loading the reference vectors and comparing with the tolerance
//! `1e-9 * max(1, |ref|)`.
#![allow(dead_code)]

use serde_json::Value;

pub const VECTORS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/reference/puma560_vectors.json"
);

pub fn points() -> Vec<Value> {
    let text = std::fs::read_to_string(VECTORS).expect("reference vectors file");
    let v: Value = serde_json::from_str(&text).expect("valid JSON");
    v["points"].as_array().expect("points").clone()
}

pub fn vec(p: &Value, key: &str) -> Vec<f64> {
    p[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

pub fn mat(p: &Value, key: &str) -> Vec<Vec<f64>> {
    p[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key}"))
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

pub fn tensor(p: &Value, key: &str) -> Vec<Vec<Vec<f64>>> {
    p[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key}"))
        .iter()
        .map(|m| {
            m.as_array()
                .unwrap()
                .iter()
                .map(|r| {
                    r.as_array()
                        .unwrap()
                        .iter()
                        .map(|x| x.as_f64().unwrap())
                        .collect()
                })
                .collect()
        })
        .collect()
}

/// Largest `|got - ref| / max(1, |ref|)`.
pub fn rel_err(got: &[f64], reference: &[f64]) -> f64 {
    assert_eq!(got.len(), reference.len());
    got.iter()
        .zip(reference)
        .map(|(g, r): (&f64, &f64)| div((*g - *r).abs(), r.abs().max(1.0)))
        .fold(0.0, f64::max)
}

/// Largest `|got - ref| / max(1, max|ref|)` (for Minv and ddq_*: relative to the largest entry).
pub fn rel_err_to_max(got: &[f64], reference: &[f64]) -> f64 {
    assert_eq!(got.len(), reference.len());
    let scale = reference.iter().fold(1.0f64, |a, r| a.max(r.abs()));
    let worst = got
        .iter()
        .zip(reference)
        .map(|(g, r): (&f64, &f64)| (*g - *r).abs())
        .fold(0.0, f64::max);
    div(worst, scale)
}

pub fn flat(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

pub fn flat3(t: &[Vec<Vec<f64>>]) -> Vec<f64> {
    t.iter().flatten().flatten().copied().collect()
}

pub fn dm_flat(m: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    let mut v = Vec::with_capacity(m.len());
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            v.push(m[(i, j)]);
        }
    }
    v
}

pub const TOL: f64 = 1e-9;

/// Tracks the worst error per quantity and prints a table.
#[derive(Default, Debug)]
pub struct Worst(pub Vec<(String, f64, String)>);

impl Worst {
    pub fn record(&mut self, what: &str, label: &str, err: f64) {
        match self.0.iter_mut().find(|(w, _, _)| w == what) {
            Some(e) => {
                if err > e.1 {
                    e.1 = err;
                    e.2 = label.to_string();
                }
            }
            None => self.0.push((what.to_string(), err, label.to_string())),
        }
    }

    pub fn report_and_check(&self) {
        for (w, e, l) in &self.0 {
            println!("max error {w:>14}: {e:.3e} (at {l})");
        }
        for (w, e, l) in &self.0 {
            assert!(*e <= TOL, "{w}: error {e:e} at {l} exceeds {TOL:e}");
        }
    }
}

/// `a / b` spelled out: with `dual` and `nalgebra` both loaded, rustc 1.95 can overflow
/// (E0275) resolving `f64 / f64` against dual's recursive `impl Div<Dual<T, N>> for f64`.
pub fn div(a: f64, b: f64) -> f64 {
    <f64 as core::ops::Div<f64>>::div(a, b)
}

/// `a * b` spelled out (see [`div`]).
pub fn mul(a: f64, b: f64) -> f64 {
    <f64 as core::ops::Mul<f64>>::mul(a, b)
}
