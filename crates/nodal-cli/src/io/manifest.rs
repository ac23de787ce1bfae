//! `DIR/.nodal.manifest`: what nodal wrote into an output folder, one path relative to the
//! folder per line (a nested output folder, such as a parameter study's, as `name/`).
//!
//! A run records every file it writes ([`record`], called by
//! [`write_atomic`](super::atomic::write_atomic)) into the manifest of the folder it has locked
//! ([`OutputLock`](super::lock::OutputLock)). A new run into a folder, just before it writes its
//! first file, removes what the folder's manifest lists — the outputs of the run before, and
//! nothing it did not write — and starts the manifest again; a restart adds to it. A run that
//! stops before writing (bad input) leaves the folder as it was.

use std::collections::HashSet;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Component, Path, PathBuf};
use std::sync::Mutex;

/// The manifest's name in the output folder.
pub const MANIFEST: &str = ".nodal.manifest";

/// A folder being written, and whether its earlier outputs are still to be removed.
struct Recording {
    directory: PathBuf,
    replace_earlier: bool,
    file: Option<File>,
    listed: HashSet<String>,
}

/// The folders locked by this process, outermost first.
static RECORDING: Mutex<Vec<Recording>> = Mutex::new(Vec::new());

fn recordings() -> std::sync::MutexGuard<'static, Vec<Recording>> {
    RECORDING
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Starts recording what is written into `directory`; with `replace_earlier`, the outputs its
/// manifest lists are removed before the first write. A folder inside one already recorded is
/// listed in the outer manifest (as `name/`) at once.
///
/// # Errors
/// When the outer manifest cannot be written or its earlier outputs removed.
pub fn open(directory: &Path, replace_earlier: bool) -> std::io::Result<()> {
    let mut all = recordings();
    if let Some(outer) = innermost(&mut all, directory) {
        let relative = relative(&outer.directory, directory).map(|r| format!("{r}/"));
        if let Some(entry) = relative {
            outer.add(entry)?;
        }
    }
    all.push(Recording {
        directory: directory.to_path_buf(),
        replace_earlier,
        file: None,
        listed: HashSet::new(),
    });
    Ok(())
}

/// Stops recording `directory`.
pub fn close(directory: &Path) {
    recordings().retain(|r| r.directory != directory);
}

/// Lists `path`, just written, in the manifest of the innermost recorded folder holding it.
///
/// # Errors
/// When the manifest cannot be written or the earlier outputs removed.
pub fn record(path: &Path) -> std::io::Result<()> {
    let mut all = recordings();
    let Some(recording) = innermost(&mut all, path) else {
        return Ok(());
    };
    match relative(&recording.directory, path) {
        Some(entry) => recording.add(entry),
        None => Ok(()),
    }
}

/// The innermost recorded folder that holds `path` (and is not `path` itself).
fn innermost<'a>(all: &'a mut [Recording], path: &Path) -> Option<&'a mut Recording> {
    all.iter_mut()
        .filter(|r| path.starts_with(&r.directory) && path != r.directory)
        .max_by_key(|r| r.directory.components().count())
}

/// `path` relative to `directory`, with `/` separators.
fn relative(directory: &Path, path: &Path) -> Option<String> {
    let rest = path.strip_prefix(directory).ok()?;
    let parts: Vec<_> = rest
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    (!parts.is_empty()).then(|| parts.join("/"))
}

impl Recording {
    /// Adds `entry` to the manifest (once), first removing the earlier outputs if due.
    fn add(&mut self, entry: String) -> std::io::Result<()> {
        if self.file.is_none() {
            self.start()?;
            // The removal may have taken the (empty) folder that `entry` is about to fill.
            if let Some(parent) = self.directory.join(entry.trim_end_matches('/')).parent() {
                std::fs::create_dir_all(parent)?;
            }
        }
        if self.listed.insert(entry.clone()) {
            let file = self.file.as_mut().expect("started");
            writeln!(file, "{entry}")?;
            file.flush()?;
        }
        Ok(())
    }

    /// Opens the manifest: anew after removing what it listed, or (a restart) to add to it.
    fn start(&mut self) -> std::io::Result<()> {
        let path = self.directory.join(MANIFEST);
        if self.replace_earlier {
            remove_listed(&self.directory)?;
            self.file = Some(File::create(&path)?);
        } else {
            let earlier = std::fs::read_to_string(&path).unwrap_or_default();
            self.listed = earlier.lines().map(str::to_string).collect();
            self.file = Some(OpenOptions::new().create(true).append(true).open(&path)?);
        }
        Ok(())
    }
}

/// Removes what `directory`'s manifest lists: its files, then the folders they leave empty, a
/// nested output folder (`name/`) by its own manifest. Entries that would leave the folder
/// (absolute, or with `..`) are ignored.
fn remove_listed(directory: &Path) -> std::io::Result<()> {
    let Ok(text) = std::fs::read_to_string(directory.join(MANIFEST)) else {
        return Ok(());
    };
    let mut folders = Vec::new();
    for line in text.lines() {
        let entry = Path::new(line.trim_end_matches('/'));
        if line.is_empty()
            || !entry
                .components()
                .all(|c| matches!(c, Component::Normal(_)))
        {
            continue;
        }
        let path = directory.join(entry);
        if line.ends_with('/') {
            if path.is_dir() {
                remove_listed(&path)?;
                remove_if_present(&path.join(MANIFEST))?;
                folders.push(path);
            }
        } else if path.is_file() {
            std::fs::remove_file(&path)?;
            folders.extend(
                path.ancestors()
                    .skip(1)
                    .take_while(|a| *a != directory)
                    .map(Path::to_path_buf),
            );
        }
    }
    folders.sort_by_key(|f| std::cmp::Reverse(f.components().count()));
    folders.dedup();
    for folder in folders {
        // Only if empty: remove_dir refuses a folder that holds anything else.
        let _ = std::fs::remove_dir(&folder);
    }
    Ok(())
}

fn remove_if_present(path: &Path) -> std::io::Result<()> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(e),
        _ => Ok(()),
    }
}
