//! The output-folder lock: one nodal run writes into a folder at a time.
//!
//! A run takes `DIR/.nodal.lock` (created exclusively, holding its process id) before it writes
//! its first output, and removes it when it ends, however it ends short of being killed. A
//! second run into a locked folder stops at once with exit status 2, naming the holder; a lock
//! left by a process that no longer runs (killed with SIGKILL) is taken over.

use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::manifest;
use crate::error::InputError;

/// The lock file's name in the output folder.
pub const LOCK: &str = ".nodal.lock";

/// A held lock on an output folder; released (and the folder removed if this run created it
/// and left it empty) when dropped.
#[derive(Debug)]
pub struct OutputLock {
    path: PathBuf,
    created: Option<PathBuf>,
}

impl OutputLock {
    /// Locks `directory`, creating it if needed, and records what the run writes there
    /// ([`manifest::open`]): with `replace_earlier` (a new run, not a restart), the outputs of
    /// the run before are removed just before the first write.
    ///
    /// # Errors
    /// [`InputError`] (exit 2) naming the folder and the process that holds it, or when the
    /// folder cannot be created or the lock written.
    pub fn acquire(directory: &Path, replace_earlier: bool) -> Result<Self, InputError> {
        if directory.exists() && !directory.is_dir() {
            return Err(InputError::file(
                directory,
                "is a file, not a folder: choose another --out (or output.directory)",
            ));
        }
        let created = (!directory.exists()).then(|| directory.to_path_buf());
        std::fs::create_dir_all(directory)
            .map_err(|e| InputError::file(directory, format!("cannot create the folder: {e}")))?;
        let path = directory.join(LOCK);
        for _ in 0..2 {
            match OpenOptions::new().write(true).create_new(true).open(&path) {
                Ok(mut file) => {
                    write!(file, "{}", std::process::id()).map_err(|e| {
                        InputError::file(&path, format!("cannot write the lock: {e}"))
                    })?;
                    let lock = Self { path, created };
                    manifest::open(directory, replace_earlier).map_err(|e| {
                        InputError::file(directory, format!("cannot record its outputs: {e}"))
                    })?;
                    return Ok(lock);
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let holder = std::fs::read_to_string(&path).unwrap_or_default();
                    match holder.trim().parse::<u32>() {
                        Ok(pid) if is_running(pid) => {
                            return Err(InputError::file(
                                directory,
                                format!(
                                    "is in use by another nodal run (process {pid}); wait for \
                                     it, or choose another --out"
                                ),
                            ))
                        }
                        // A lock left behind by a process that no longer runs.
                        _ => {
                            let _ = std::fs::remove_file(&path);
                        }
                    }
                }
                Err(e) => {
                    return Err(InputError::file(
                        &path,
                        format!("cannot create the lock: {e}"),
                    ))
                }
            }
        }
        Err(InputError::file(&path, "cannot take the lock"))
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        if let Some(directory) = self.path.parent() {
            manifest::close(directory);
        }
        let _ = std::fs::remove_file(&self.path);
        if let Some(directory) = &self.created {
            // Only if empty: remove_dir refuses a folder with files.
            let _ = std::fs::remove_dir(directory);
        }
    }
}

/// Whether process `pid` runs (Linux: `/proc/<pid>`; elsewhere every holder counts as running
/// unless it is this process).
fn is_running(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    let proc = Path::new("/proc");
    !proc.is_dir() || proc.join(pid.to_string()).exists()
}
