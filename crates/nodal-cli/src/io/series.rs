//! A time series of frames: the ParaView collection file `<name>.pvd`, rewritten (atomically)
//! after every frame so that it always lists exactly the frames on disk.

use std::fmt::Write;
use std::path::{Path, PathBuf};

use super::atomic::write_atomic;

/// The frames of one series, with the path of its `.pvd` file.
#[derive(Clone, Debug)]
pub struct Series {
    pvd: PathBuf,
    frames: Vec<(f64, String)>,
}

impl Series {
    /// A series written to `directory/name.pvd`.
    pub fn new(directory: &Path, name: &str) -> Self {
        Self {
            pvd: directory.join(format!("{name}.pvd")),
            frames: Vec::new(),
        }
    }

    /// A series that continues `frames` (time, file), already on disk.
    pub fn resume(directory: &Path, name: &str, frames: Vec<(f64, String)>) -> Self {
        Self {
            pvd: directory.join(format!("{name}.pvd")),
            frames,
        }
    }

    /// The frames so far, `(time, file)`.
    pub fn frames(&self) -> &[(f64, String)] {
        &self.frames
    }

    /// Path of the `.pvd` file.
    pub fn path(&self) -> &Path {
        &self.pvd
    }

    /// Records a frame already written at `file` (relative to the `.pvd` folder) for time or
    /// index `time`, and rewrites the `.pvd`.
    pub fn push(&mut self, time: f64, file: &str) -> std::io::Result<()> {
        self.frames.push((time, file.to_string()));
        self.write()
    }

    /// Rewrites the `.pvd` with the frames so far.
    pub fn write(&self) -> std::io::Result<()> {
        write_atomic(&self.pvd, self.xml().as_bytes())
    }

    /// The collection XML.
    pub fn xml(&self) -> String {
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (time, file) in &self.frames {
            let _ = writeln!(
                s,
                "    <DataSet timestep=\"{time}\" group=\"\" part=\"0\" file=\"{file}\"/>"
            );
        }
        s.push_str("  </Collection>\n</VTKFile>\n");
        s
    }
}
