//! Bounds on the sizes that input drives (knots, Monte Carlo runs, the traces of a run, joints, eval output
//! numbers, input file bytes, XML depth), checked before anything of that size is allocated, so that no input makes the
//! program abort on memory, overflow a count or the stack, or run far beyond its work.
//!
//! Each limit has a default and an environment variable that changes it
//! ([`Limits::from_env`]); a limit error says the limit and the variable.

use std::io::Read as _;
use std::path::Path;

use crate::error::{Result, SimError};

/// One limit: its environment variable, default and what it counts.
#[derive(Debug, Clone, Copy)]
struct Spec {
    var: &'static str,
    default: u64,
}

const KNOTS: Spec = Spec {
    var: "DUALTRACK_MAX_KNOTS",
    default: 1_000_000,
};
const RUNS: Spec = Spec {
    var: "DUALTRACK_MAX_RUNS",
    default: 100_000,
};
const JOINTS: Spec = Spec {
    var: "DUALTRACK_MAX_JOINTS",
    default: 256,
};
const SECOND_ORDER_JOINTS: Spec = Spec {
    var: "DUALTRACK_MAX_SECOND_ORDER_JOINTS",
    default: 64,
};
const OUTPUT_VALUES: Spec = Spec {
    var: "DUALTRACK_MAX_OUTPUT_VALUES",
    default: 50_000_000,
};
const TRACE_VALUES: Spec = Spec {
    var: "DUALTRACK_MAX_TRACE_VALUES",
    default: 250_000_000,
};
const FILE_BYTES: Spec = Spec {
    var: "DUALTRACK_MAX_FILE_BYTES",
    default: 64 << 20,
};
const XML_DEPTH: Spec = Spec {
    var: "DUALTRACK_MAX_XML_DEPTH",
    default: dynamics::MAX_XML_DEPTH as u64,
};

/// The limits in force.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Controller ticks per run, `tf * rate_hz` (`DUALTRACK_MAX_KNOTS`, default 1 000 000):
    /// the nominal, the gain schedule and every run's trace hold a row per tick.
    pub knots: u64,
    /// Closed-loop runs of one `study` (cases times controllers; `DUALTRACK_MAX_RUNS`, default
    /// 100 000).
    pub runs: u64,
    /// Joints of a robot (`DUALTRACK_MAX_JOINTS`, default 256): the derivative buffers grow as
    /// n^2 per joint pass.
    pub joints: u64,
    /// Joints for `eval --second-order` (`DUALTRACK_MAX_SECOND_ORDER_JOINTS`, default 64): four
    /// n^3 tensors per point.
    pub second_order_joints: u64,
    /// Numbers in the output of one `eval` (points times the values per point;
    /// `DUALTRACK_MAX_OUTPUT_VALUES`, default 50 000 000): the output is built in memory, and
    /// its JSON text takes about 20 bytes per number.
    pub output_values: u64,
    /// Numbers the traces of one `run` hold together (runs times ticks times `3 n + 1`: state,
    /// torque and time; `DUALTRACK_MAX_TRACE_VALUES`, default 250 000 000, 2 GB): every run's
    /// trace is kept for its CSV and the plots.
    pub trace_values: u64,
    /// Bytes of an input file: scenario, URDF, eval points (`DUALTRACK_MAX_FILE_BYTES`,
    /// default 64 MiB).
    pub file_bytes: u64,
    /// Element nesting of a URDF (`DUALTRACK_MAX_XML_DEPTH`, default 64): the parser recurses
    /// once per element.
    pub xml_depth: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            knots: KNOTS.default,
            runs: RUNS.default,
            joints: JOINTS.default,
            second_order_joints: SECOND_ORDER_JOINTS.default,
            output_values: OUTPUT_VALUES.default,
            trace_values: TRACE_VALUES.default,
            file_bytes: FILE_BYTES.default,
            xml_depth: XML_DEPTH.default,
        }
    }
}

fn from_env_var(spec: Spec) -> Result<u64> {
    match std::env::var(spec.var) {
        Err(std::env::VarError::NotPresent) => Ok(spec.default),
        Err(std::env::VarError::NotUnicode(_)) => {
            Err(SimError::invalid(spec.var, "is not valid UTF-8"))
        }
        Ok(v) => match v.trim().parse::<u64>() {
            Ok(x) if x > 0 => Ok(x),
            _ => Err(SimError::invalid(
                spec.var,
                format!("must be a whole number >= 1, got {v:?}"),
            )),
        },
    }
}

impl Limits {
    /// The defaults, each replaced by its environment variable where set.
    pub fn from_env() -> Result<Self> {
        Ok(Self {
            knots: from_env_var(KNOTS)?,
            runs: from_env_var(RUNS)?,
            joints: from_env_var(JOINTS)?,
            second_order_joints: from_env_var(SECOND_ORDER_JOINTS)?,
            output_values: from_env_var(OUTPUT_VALUES)?,
            trace_values: from_env_var(TRACE_VALUES)?,
            file_bytes: from_env_var(FILE_BYTES)?,
            xml_depth: from_env_var(XML_DEPTH)?,
        })
    }

    /// Checks the tick count `tf * rate_hz` (a float: the check comes before any cast).
    pub fn check_knots(&self, key: &str, ticks: f64) -> Result<()> {
        over(key, "tf * rate_hz ticks", ticks, self.knots, KNOTS)
    }

    /// Checks the number of closed-loop runs of a study.
    pub fn check_runs(&self, key: &str, runs: f64) -> Result<()> {
        over(key, "runs (cases x controllers)", runs, self.runs, RUNS)
    }

    /// Checks a robot's joint count.
    pub fn check_joints(&self, key: &str, joints: usize) -> Result<()> {
        over(key, "joints", joints as f64, self.joints, JOINTS)
    }

    /// Checks a robot's joint count for the second-order tensors.
    pub fn check_second_order_joints(&self, key: &str, joints: usize) -> Result<()> {
        over(
            key,
            "joints for --second-order",
            joints as f64,
            self.second_order_joints,
            SECOND_ORDER_JOINTS,
        )
    }

    /// Checks the size of an `eval` output: `points` points of a robot of `joints` joints,
    /// with the second-order tensors or without.
    pub fn check_eval_output(
        &self,
        key: &str,
        points: usize,
        joints: usize,
        second_order: bool,
    ) -> Result<()> {
        let n = joints as f64;
        let per_point = 6.0 * n * n + 3.0 * n + if second_order { 4.0 * n * n * n } else { 0.0 };
        over(
            key,
            "output numbers (points x values per point)",
            points as f64 * per_point,
            self.output_values,
            OUTPUT_VALUES,
        )
    }

    /// Checks the numbers that the traces of `runs` runs of `ticks` ticks on `joints` joints
    /// hold together.
    pub fn check_traces(&self, key: &str, runs: usize, ticks: f64, joints: usize) -> Result<()> {
        let numbers = runs as f64 * (ticks + 1.0) * (3.0 * joints as f64 + 1.0);
        over(
            key,
            "trace numbers (runs x ticks x (3 joints + 1))",
            numbers,
            self.trace_values,
            TRACE_VALUES,
        )
    }

    /// The URDF bounds for the dynamics loader.
    pub fn urdf(&self) -> dynamics::UrdfLimits {
        dynamics::UrdfLimits {
            max_depth: usize::try_from(self.xml_depth).unwrap_or(usize::MAX),
            max_joints: usize::try_from(self.joints).unwrap_or(usize::MAX),
        }
    }

    /// Reads a UTF-8 input file of at most [`Limits::file_bytes`] bytes; every failure is an
    /// input error (exit code 2) naming `key` and the path.
    pub fn read_input(&self, key: &str, path: &Path) -> Result<String> {
        let fail = |m: String| SimError::invalid(key, format!("{}: {m}", path.display()));
        let file = std::fs::File::open(path).map_err(|e| fail(e.to_string()))?;
        if file.metadata().is_ok_and(|m| m.is_dir()) {
            return Err(fail("is a directory".into()));
        }
        // Read one byte past the limit: a file that grows, or a device without a size, is
        // bounded all the same.
        let mut bytes = Vec::new();
        file.take(self.file_bytes.saturating_add(1))
            .read_to_end(&mut bytes)
            .map_err(|e| fail(e.to_string()))?;
        if bytes.len() as u64 > self.file_bytes {
            return Err(fail(format!(
                "larger than the limit of {} bytes (set {} to raise it)",
                self.file_bytes, FILE_BYTES.var
            )));
        }
        String::from_utf8(bytes).map_err(|e| fail(format!("not UTF-8 text: {e}")))
    }

    /// The hint appended to a dynamics loader error that hit one of these limits.
    pub fn hint(e: &dynamics::ModelError) -> &'static str {
        match e {
            dynamics::ModelError::XmlTooDeep { .. } => {
                " (set DUALTRACK_MAX_XML_DEPTH to raise the limit)"
            }
            dynamics::ModelError::TooManyJoints { .. } => {
                " (set DUALTRACK_MAX_JOINTS to raise the limit)"
            }
            _ => "",
        }
    }
}

fn over(key: &str, what: &str, got: f64, limit: u64, spec: Spec) -> Result<()> {
    if got.is_nan() || got > limit as f64 {
        return Err(SimError::invalid(
            key,
            format!(
                "{got} {what} exceed the limit of {limit} (set {} to raise it)",
                spec.var
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_name_the_limit_and_the_variable() {
        let l = Limits::default();
        l.check_knots("timing.rate_hz", 2000.0).unwrap();
        let e = l
            .check_knots("timing.rate_hz", 2e20)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("timing.rate_hz")
                && e.contains("1000000")
                && e.contains("DUALTRACK_MAX_KNOTS"),
            "{e}"
        );
        assert!(l.check_knots("k", f64::NAN).is_err());
        assert!(l.check_runs("--samples", 1e12).is_err());
        assert!(l.check_joints("robot.name", 257).is_err());
        l.check_joints("robot.name", 256).unwrap();
        assert!(l.check_second_order_joints("--second-order", 65).is_err());
        // 20 points of 6 joints with the tensors are 20 * (216 + 18 + 864) numbers.
        l.check_eval_output("--input", 20, 6, true).unwrap();
        let e = l
            .check_eval_output("--input", 1_000_000, 6, true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("DUALTRACK_MAX_OUTPUT_VALUES"), "{e}");
        // The built-in study: 32 runs of 2000 ticks on 6 joints; 1e5 runs of 1e6 ticks are not.
        l.check_traces("controllers", 32, 2000.0, 6).unwrap();
        let e = l
            .check_traces("controllers", 100_000, 1e6, 6)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("DUALTRACK_MAX_TRACE_VALUES") && e.contains("controllers"),
            "{e}"
        );
    }

    #[test]
    fn input_files_are_bounded_and_named() {
        let dir = std::env::temp_dir().join(format!("dualtrack-limits-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("ten.txt");
        std::fs::write(&p, "0123456789").unwrap();
        let small = Limits {
            file_bytes: 9,
            ..Limits::default()
        };
        let e = small.read_input("--input", &p).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("DUALTRACK_MAX_FILE_BYTES"), "{e}");
        let exact = Limits {
            file_bytes: 10,
            ..Limits::default()
        };
        assert_eq!(exact.read_input("--input", &p).unwrap(), "0123456789");
        let e = exact.read_input("--input", &dir).unwrap_err().to_string();
        assert!(e.contains("is a directory"), "{e}");
        let e = exact
            .read_input("scenario", &dir.join("missing.toml"))
            .unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("missing.toml"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
