//! Atomic file output: every file is written to a temporary sibling and renamed into place, so
//! an interrupted or failed run never leaves a half-written file; an [`OutputSet`] (the files of
//! `run` or `study`) is built in a staging folder and moved into place whole, so a failed run
//! never leaves a mix of old and new files.

use std::path::{Path, PathBuf};

use dualtrack_sim::SimError;

use crate::error::{CliError, Result};

/// An output target that cannot be one: bad input, named by its option.
fn invalid(key: &str, message: String) -> CliError {
    SimError::invalid(key, message).into()
}

fn io(path: &Path, source: std::io::Error) -> CliError {
    CliError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// The temporary sibling used for `path`.
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    // Keep the extension last: the PNG encoder picks the format from it.
    path.with_file_name(format!(".tmp{}-{name}", std::process::id()))
}

/// Creates the parent directory of `path` if needed; an error names `path`.
pub fn ensure_parent(path: &Path) -> Result<()> {
    if let Some(p) = path.parent()
        && !p.as_os_str().is_empty()
    {
        std::fs::create_dir_all(p).map_err(|source| CliError::CreateFolder {
            path: path.display().to_string(),
            folder: p.display().to_string(),
            source,
        })?;
    }
    Ok(())
}

/// Writes `bytes` to `path` atomically. Errors name `path`, the file asked for, also when it
/// is the temporary sibling that cannot be written.
pub fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    ensure_parent(path)?;
    let tmp = temp_path(path);
    if let Err(e) = std::fs::write(&tmp, bytes) {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(path, e));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(path, e)
    })
}

/// Refuses, before anything is computed, an output file `path` that cannot be one: an
/// existing directory, or a parent that exists and is not a directory.
pub fn check_file_target(key: &str, path: &Path) -> Result<()> {
    if path.is_dir() {
        return Err(invalid(key, format!("{} is a directory", path.display())));
    }
    check_parents(key, path)
}

/// The nearest existing ancestor of `path` is a directory.
fn check_parents(key: &str, path: &Path) -> Result<()> {
    let mut up = path.parent();
    while let Some(p) = up.filter(|p| !p.as_os_str().is_empty()) {
        if p.exists() {
            if !p.is_dir() {
                return Err(invalid(
                    key,
                    format!("{}: {} is not a directory", path.display(), p.display()),
                ));
            }
            break;
        }
        up = p.parent();
    }
    Ok(())
}

/// What an entry of an output set is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A file.
    File,
    /// A folder (replaced whole).
    Dir,
}

/// Refuses, before anything is computed, an output folder `target` that cannot take the set's
/// top-level `entries`: `target` is not a folder, or one of its entries exists with the other
/// kind (a file `plots` where the set writes a folder).
pub fn check_set_target(key: &str, target: &Path, entries: &[(&str, Kind)]) -> Result<()> {
    if target.exists() && !target.is_dir() {
        return Err(invalid(
            key,
            format!("{} is not a directory", target.display()),
        ));
    }
    check_parents(key, target)?;
    for (name, kind) in entries {
        let p = target.join(name);
        let clash = match kind {
            Kind::File => p.is_dir(),
            Kind::Dir => p.exists() && !p.is_dir(),
        };
        if clash {
            return Err(invalid(
                key,
                format!(
                    "{} exists and is not a {}",
                    p.display(),
                    if *kind == Kind::Dir {
                        "directory"
                    } else {
                        "file"
                    }
                ),
            ));
        }
    }
    Ok(())
}

/// An output set (a folder's top-level files and subfolders) built in a staging folder beside
/// its target and moved into place whole by [`OutputSet::commit`]: a run that fails before
/// or while committing leaves the earlier outputs as they were. The staging folder is removed
/// when the set is dropped uncommitted.
#[derive(Debug)]
pub struct OutputSet {
    key: String,
    target: PathBuf,
    staging: PathBuf,
    entries: Vec<(String, Kind)>,
    done: bool,
}

impl OutputSet {
    /// Creates the staging folder for `target` (inside it when it exists, so that the moves stay
    /// on one file system; beside it otherwise). `key` names the option in errors.
    pub fn begin(key: &str, target: &Path, entries: &[(&str, Kind)]) -> Result<Self> {
        check_set_target(key, target, entries)?;
        let tag = format!(".dualtrack-staging-{}", std::process::id());
        let staging = if target.is_dir() {
            target.join(tag)
        } else {
            ensure_parent(target)?;
            let name = target
                .file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            target.with_file_name(format!("{tag}-{name}"))
        };
        let _ = std::fs::remove_dir_all(&staging);
        std::fs::create_dir_all(&staging).map_err(|e| io(target, e))?;
        Ok(Self {
            key: key.into(),
            target: target.to_path_buf(),
            staging,
            entries: entries.iter().map(|(n, k)| (n.to_string(), *k)).collect(),
            done: false,
        })
    }

    /// Where the set's file `rel` (relative to the target) is written before the commit.
    pub fn path(&self, rel: &str) -> PathBuf {
        self.staging.join(rel)
    }

    /// Runs `write`, which writes the set's files at [`OutputSet::path`]; an error names the
    /// file at its place in the target, not in the staging folder.
    pub fn build(&self, write: impl FnOnce(&Self) -> Result<()>) -> Result<()> {
        let (staged, target) = (
            self.staging.display().to_string(),
            self.target.display().to_string(),
        );
        let place = |p: String| p.replace(&staged, &target);
        write(self).map_err(|e| e.map_paths(place))
    }

    /// Moves the staged entries into place. A new target is one rename; into an existing one,
    /// each entry present there is moved aside first and the moves are undone on a failure,
    /// so that either every entry is the new one or every entry is the old one. Files of the
    /// target outside the set are left alone.
    pub fn commit(mut self) -> Result<()> {
        if !self.target.exists() {
            std::fs::rename(&self.staging, &self.target).map_err(|e| io(&self.target, e))?;
            self.done = true;
            return Ok(());
        }
        check_set_target(
            &self.key,
            &self.target,
            &self
                .entries
                .iter()
                .map(|(n, k)| (n.as_str(), *k))
                .collect::<Vec<_>>(),
        )?;
        let aside = self.staging.join(".old");
        std::fs::create_dir_all(&aside).map_err(|e| io(&self.target, e))?;
        // (entry, whether an old one was moved aside) for every entry moved so far.
        let mut moved: Vec<(&str, bool)> = Vec::new();
        let mut failure = None;
        for (name, _) in &self.entries {
            let (new, dst, old) = (
                self.staging.join(name),
                self.target.join(name),
                aside.join(name),
            );
            if !new.exists() {
                continue;
            }
            let had_old = dst.symlink_metadata().is_ok();
            if had_old && let Err(e) = std::fs::rename(&dst, &old) {
                failure = Some(io(&dst, e));
                break;
            }
            if let Err(e) = std::fs::rename(&new, &dst) {
                if had_old {
                    let _ = std::fs::rename(&old, &dst);
                }
                failure = Some(io(&dst, e));
                break;
            }
            moved.push((name, had_old));
        }
        if let Some(e) = failure {
            for (name, had_old) in moved.into_iter().rev() {
                let dst = self.target.join(name);
                let _ = std::fs::rename(&dst, self.staging.join(name));
                if had_old {
                    let _ = std::fs::rename(aside.join(name), &dst);
                }
            }
            return Err(e);
        }
        self.done = true;
        let _ = std::fs::remove_dir_all(&self.staging);
        Ok(())
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

/// Renames an already written temporary file into place (used by the plot backends, which
/// write files themselves).
pub fn commit(tmp: &Path, path: &Path) -> Result<()> {
    std::fs::rename(tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(tmp);
        io(path, e)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SET: [(&str, Kind); 2] = [("a.txt", Kind::File), ("sub", Kind::Dir)];

    fn fresh(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("dualtrack-atomic-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    fn stage(target: &Path, tag: &str) -> OutputSet {
        let set = OutputSet::begin("--out", target, &SET).unwrap();
        set.build(|set| {
            write(&set.path("a.txt"), tag.as_bytes())?;
            write(&set.path("sub/b.txt"), tag.as_bytes())
        })
        .unwrap();
        set
    }

    #[test]
    fn a_set_replaces_its_entries_whole_or_not_at_all() {
        let root = fresh("set");
        let target = root.join("out");
        stage(&target, "one").commit().unwrap();
        assert_eq!(std::fs::read(target.join("sub/b.txt")).unwrap(), b"one");
        std::fs::write(target.join("sub/stale.txt"), "x").unwrap();
        std::fs::write(target.join("other.txt"), "kept").unwrap();
        // Dropped before the commit (a failed run): nothing changes, nothing is left over.
        drop(stage(&target, "two"));
        assert_eq!(std::fs::read(target.join("a.txt")).unwrap(), b"one");
        assert!(target.join("sub/stale.txt").exists());
        let entries = |d: &Path| std::fs::read_dir(d).unwrap().count();
        assert_eq!(entries(&target), 3);
        stage(&target, "three").commit().unwrap();
        assert_eq!(std::fs::read(target.join("a.txt")).unwrap(), b"three");
        assert_eq!(std::fs::read(target.join("sub/b.txt")).unwrap(), b"three");
        assert!(!target.join("sub/stale.txt").exists());
        assert_eq!(std::fs::read(target.join("other.txt")).unwrap(), b"kept");
        assert_eq!(entries(&target), 3);
        assert_eq!(entries(&root), 1, "no staging folder beside the target");
        // A failed write names the file at its place in the target.
        let set = OutputSet::begin("--out", &target, &SET).unwrap();
        let e = set
            .build(|set| {
                write(&set.path("sub"), b"a file")?;
                write(&set.path("sub/c.txt"), b"x")
            })
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(&format!("{}", target.join("sub").display())),
            "{e}"
        );
        assert!(!e.contains("staging"), "{e}");
        drop(set);
        assert_eq!(std::fs::read(target.join("a.txt")).unwrap(), b"three");
        // An entry of the wrong kind is refused before anything is staged.
        std::fs::remove_dir_all(target.join("sub")).unwrap();
        std::fs::write(target.join("sub"), "a file").unwrap();
        let e = OutputSet::begin("--out", &target, &SET).unwrap_err();
        assert!(e.to_string().contains("not a directory"), "{e}");
        assert_eq!(e.exit_code(), 2);
        let _ = std::fs::remove_dir_all(&root);
    }

    #[test]
    fn file_targets_are_checked_and_errors_name_the_path_given() {
        let root = fresh("file");
        std::fs::create_dir_all(&root).unwrap();
        assert!(check_file_target("--output", &root).is_err());
        std::fs::write(root.join("f"), "").unwrap();
        let e = check_file_target("--output", &root.join("f/g.json")).unwrap_err();
        assert!(e.to_string().contains("is not a directory"), "{e}");
        check_file_target("--output", &root.join("new/g.json")).unwrap();
        let e = write(Path::new("/proc/dualtrack-none/x.json"), b"x").unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("/proc/dualtrack-none/x.json") && !m.contains(".tmp"),
            "{m}"
        );
        let _ = std::fs::remove_dir_all(&root);
    }
}
