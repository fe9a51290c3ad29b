//! Typed errors of the program: the simulation library's, and the program's own, writing its
//! outputs (files, standard output, figures). Each prints as one line naming the file.

use dualtrack_sim::SimError;
use thiserror::Error;

/// Every failure the `dualtrack` program reports.
#[derive(Debug, Error)]
pub enum CliError {
    /// The simulation library's error (the input, the computation).
    #[error(transparent)]
    Sim(#[from] SimError),
    /// Writing a file (or standard output) failed.
    #[error("i/o error on {path}: {source}")]
    Io {
        /// The file, as the user named it.
        path: String,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The folder of an output file could not be created.
    #[error("i/o error on {path}: cannot create its folder {folder}: {source}")]
    CreateFolder {
        /// The file.
        path: String,
        /// Its folder.
        folder: String,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// A value could not be written as JSON.
    #[error("i/o error on {path}: {source}")]
    Json {
        /// The file the JSON was for.
        path: String,
        /// The serializer's error.
        source: serde_json::Error,
    },
    /// A number of a JSON output is not finite (serde would write it as `null`).
    #[error("i/o error on {path}: {at} is not a finite number")]
    NotFinite {
        /// The file.
        path: String,
        /// Where in the JSON tree, e.g. `study.outcomes[3].peak_torque_ratio`.
        at: String,
    },
    /// Drawing a figure failed.
    #[error("plot {path}: {message}")]
    Plot {
        /// The figure file.
        path: String,
        /// The backend's message.
        message: String,
    },
}

impl CliError {
    /// Process exit code: the simulation library's for its errors (2 for bad input, 1 for a
    /// failed computation), 1 for a failed write.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Sim(e) => e.exit_code(),
            _ => 1,
        }
    }

    /// The same error with every path and message of it passed through `place` (an output set
    /// names its files at their place in the target, not in the staging folder).
    pub fn map_paths(self, place: impl Fn(String) -> String) -> Self {
        match self {
            CliError::Io { path, source } => CliError::Io {
                path: place(path),
                source,
            },
            CliError::CreateFolder {
                path,
                folder,
                source,
            } => CliError::CreateFolder {
                path: place(path),
                folder: place(folder),
                source,
            },
            CliError::Json { path, source } => CliError::Json {
                path: place(path),
                source,
            },
            CliError::NotFinite { path, at } => CliError::NotFinite {
                path: place(path),
                at,
            },
            CliError::Plot { path, message } => CliError::Plot {
                path: place(path),
                message: place(message),
            },
            e @ CliError::Sim(_) => e,
        }
    }
}

/// Result alias of the program.
pub type Result<T> = std::result::Result<T, CliError>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn write_errors_exit_with_1_and_the_library_s_keep_their_code() {
        let e = CliError::Io {
            path: "out/metrics.json".into(),
            source: std::io::Error::from(std::io::ErrorKind::PermissionDenied),
        };
        assert_eq!(e.exit_code(), 1);
        assert!(
            e.to_string().starts_with("i/o error on out/metrics.json: "),
            "{e}"
        );
        let e = CliError::from(SimError::invalid("--out", "bad"));
        assert_eq!(e.exit_code(), 2);
        assert_eq!(e.to_string(), "invalid input at `--out`: bad");
        let e = CliError::NotFinite {
            path: "/tmp/.dualtrack-staging-1/study.json".into(),
            at: "study.wall_time".into(),
        }
        .map_paths(|p| p.replace("/tmp/.dualtrack-staging-1", "results"));
        assert_eq!(
            e.to_string(),
            "i/o error on results/study.json: study.wall_time is not a finite number"
        );
    }
}
