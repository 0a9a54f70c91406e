//! Output files written whole or not at all.
//!
//! [`OutputSet`] stages every file of a run in a hidden folder next to its destination
//! (`.mstmm-partial-<pid>`), and [`OutputSet::commit`] renames them into place only when all
//! were written: a failure (a full disk, an unwritable name) or an interrupted run never leaves
//! a truncated file behind, nor a half-updated set (but for a kill within the microseconds of the
//! renames themselves), only the hidden staging folder, which the next run into the same folder
//! removes. A run of `mstmm modes` also removes the `mode_NN.csv` files of
//! an earlier run that this one does not rewrite, so that the folder holds one run's modes.

use std::path::{Path, PathBuf};

/// The prefix of staging folders.
pub const STAGING_PREFIX: &str = ".mstmm-partial-";

/// Files staged for one destination folder.
#[derive(Debug)]
pub struct OutputSet {
    dir: PathBuf,
    staging: PathBuf,
    names: Vec<String>,
}

/// An error writing the output, naming the path.
#[derive(Debug, thiserror::Error)]
#[error("cannot {} {}: {source}", if *.creating { "create" } else { "write" }, path.display())]
pub struct WriteError {
    /// The file or folder.
    pub path: PathBuf,
    /// Whether a folder was being created.
    pub creating: bool,
    /// The cause.
    pub source: std::io::Error,
}

fn err(path: &Path) -> impl FnOnce(std::io::Error) -> WriteError + '_ {
    move |source| WriteError {
        path: path.to_path_buf(),
        creating: false,
        source,
    }
}

fn create_err(path: &Path) -> impl FnOnce(std::io::Error) -> WriteError + '_ {
    move |source| WriteError {
        path: path.to_path_buf(),
        creating: true,
        source,
    }
}

impl OutputSet {
    /// A set of files for `dir` (created if missing). Staging folders that earlier runs left
    /// behind in `dir` (interrupted, or killed) are removed first.
    ///
    /// # Errors
    /// [`WriteError`] if `dir` or the staging folder cannot be created.
    pub fn new(dir: &Path) -> Result<Self, WriteError> {
        std::fs::create_dir_all(dir).map_err(create_err(dir))?;
        if let Ok(entries) = std::fs::read_dir(dir) {
            for e in entries.flatten() {
                if e.file_name().to_string_lossy().starts_with(STAGING_PREFIX) {
                    let p = e.path();
                    let _ = std::fs::remove_dir_all(&p).or_else(|_| std::fs::remove_file(&p));
                }
            }
        }
        let staging = dir.join(format!("{STAGING_PREFIX}{}", std::process::id()));
        std::fs::create_dir_all(&staging).map_err(create_err(&staging))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            staging,
            names: Vec::new(),
        })
    }

    /// Stages `contents` as `name` (a plain file name, no folder).
    ///
    /// # Errors
    /// [`WriteError`] naming the final path if the staged copy cannot be written.
    pub fn add(&mut self, name: &str, contents: &str) -> Result<PathBuf, WriteError> {
        let final_path = self.dir.join(name);
        std::fs::write(self.staging.join(name), contents).map_err(err(&final_path))?;
        self.names.push(name.to_string());
        Ok(final_path)
    }

    /// Moves every staged file into place (each by one rename, atomic on one file system),
    /// then removes the files matching `stale` that this set did not write, and the staging
    /// folder.
    ///
    /// # Errors
    /// [`WriteError`] if a rename fails (the staging folder then keeps what was not moved).
    pub fn commit(self, stale: impl Fn(&str) -> bool) -> Result<(), WriteError> {
        // A destination that a rename cannot replace (a folder of that name) fails the set
        // before any file is moved.
        for name in &self.names {
            let to = self.dir.join(name);
            if to.is_dir() {
                return Err(WriteError {
                    path: to,
                    creating: false,
                    source: std::io::Error::other("a folder of that name is in the way"),
                });
            }
        }
        for name in &self.names {
            let to = self.dir.join(name);
            std::fs::rename(self.staging.join(name), &to).map_err(err(&to))?;
        }
        if let Ok(entries) = std::fs::read_dir(&self.dir) {
            for e in entries.flatten() {
                let name = e.file_name().to_string_lossy().to_string();
                if stale(&name) && !self.names.contains(&name) {
                    let _ = std::fs::remove_file(e.path());
                }
            }
        }
        std::fs::remove_dir_all(&self.staging).map_err(err(&self.staging))
    }
}

impl Drop for OutputSet {
    /// A set dropped without [`commit`](Self::commit) (an error on the way) removes its staging
    /// folder: nothing of the failed run is left.
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.staging);
    }
}

/// Writes `contents` to `path` whole or not at all: to a hidden sibling first, then one
/// rename.
///
/// # Errors
/// [`WriteError`] naming `path`.
pub fn write_atomic(path: &Path, contents: &str) -> Result<(), WriteError> {
    let name = path
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().to_string());
    let tmp = path.with_file_name(format!("{STAGING_PREFIX}{}-{name}", std::process::id()));
    let result = std::fs::write(&tmp, contents).and_then(|()| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(err(path))
}

/// Whether `name` is a per-mode file of `mstmm modes` (`mode_` digits `.csv`).
pub fn is_mode_file(name: &str) -> bool {
    name.strip_prefix("mode_")
        .and_then(|r| r.strip_suffix(".csv"))
        .is_some_and(|d| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mode_file_names() {
        assert!(is_mode_file("mode_01.csv") && is_mode_file("mode_123.csv"));
        assert!(!is_mode_file("modes.csv") && !is_mode_file("mode_.csv") && !is_mode_file("mode_1a.csv"));
    }
}
