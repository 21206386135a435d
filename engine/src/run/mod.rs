//! The run directory: the layout of every file a training run writes, as a data format that
//! self-play writes and the arena reads (like KataGo's dataio).
//!
//! ```text
//! RUN_DIR/config.toml               effective configuration
//! RUN_DIR/state.json                progress at the latest checkpoint (what resuming needs)
//! RUN_DIR/latest                    name of the latest complete checkpoint directory
//! RUN_DIR/checkpoints/iter-000012/  written by the network module
//! RUN_DIR/replay/chunk-000012.bin   samples of one iteration
//! RUN_DIR/metrics.jsonl, metrics.csv, plots/
//! ```
//!
//! A directory is a run when it holds `state.json`, which creation writes last. What goes into
//! `config.toml` is the trainer's business: this module moves its text.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use crate::atomic;

#[cfg(feature = "network")]
pub mod checkpoints;
pub mod metrics;
mod state;

pub use state::{MAX_RECENT_ITERATIONS, RECENT_ITERATIONS, RunState, STATE_FORMAT};

/// Why a run directory cannot be created, resumed or read; always one line.
#[derive(Debug, thiserror::Error)]
pub enum RunDirError {
    /// Creating into a directory that holds other things.
    #[error("{} is not empty and is not a run directory; choose another one", .0.display())]
    NotEmpty(PathBuf),
    /// Creating a run where one exists.
    #[error("{} already holds a run; continue it with `selfplay resume {}`", .0.display(), .0.display())]
    AlreadyARun(PathBuf),
    /// Resuming or reading something that is not a run.
    #[error("{} is not a run directory (it has no state.json)", .0.display())]
    NotARun(PathBuf),
    /// A value given on resuming contradicts the run's configuration.
    #[error("{}: the run has {key} = {run}, not {requested}; it cannot change on resuming", path.display())]
    Mismatch {
        /// The run directory.
        path: PathBuf,
        /// Dotted configuration key.
        key: &'static str,
        /// The run's value.
        run: String,
        /// The flag's value.
        requested: String,
    },
    /// A checkpoints folder without a checkpoint.
    #[error("{} holds no checkpoints yet", .0.display())]
    NoCheckpoints(PathBuf),
    /// A checkpoint's metadata cannot be read (the message names it).
    #[cfg(feature = "network")]
    #[error(transparent)]
    Checkpoint(#[from] crate::network::NetError),
    /// A run file is unreadable or inconsistent.
    #[error("{}: {message}", path.display())]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// An I/O error on a run file.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The OS error.
        source: io::Error,
    },
}

pub(crate) fn io_err(path: &Path) -> impl FnOnce(io::Error) -> RunDirError + '_ {
    move |source| RunDirError::Io {
        path: path.to_owned(),
        source,
    }
}

/// A run directory on disk.
#[derive(Clone, Debug)]
pub struct RunDir {
    root: PathBuf,
}

impl RunDir {
    /// Creates a new run in `root` (which may exist if empty): its folders, `config` as
    /// `config.toml`, then `state` as `state.json`.
    pub fn create(root: &Path, config: &str, state: &RunState) -> Result<RunDir, RunDirError> {
        if root.join(STATE).exists() {
            return Err(RunDirError::AlreadyARun(root.to_owned()));
        }
        if root.exists() {
            let mut entries = fs::read_dir(root).map_err(io_err(root))?;
            if entries.next().is_some() {
                return Err(RunDirError::NotEmpty(root.to_owned()));
            }
        }
        let run = RunDir {
            root: root.to_owned(),
        };
        for dir in [
            run.root.clone(),
            run.checkpoints_dir(),
            run.replay_dir(),
            run.plots_dir(),
        ] {
            fs::create_dir_all(&dir).map_err(io_err(&dir))?;
        }
        run.write_config(config)?;
        run.write_state(state)?;
        Ok(run)
    }

    /// Opens an existing run without changing anything.
    pub fn open(root: &Path) -> Result<RunDir, RunDirError> {
        if !root.join(STATE).is_file() {
            return Err(RunDirError::NotARun(root.to_owned()));
        }
        Ok(RunDir {
            root: root.to_owned(),
        })
    }

    /// The directory.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// `config.toml`.
    pub fn config_path(&self) -> PathBuf {
        self.root.join(CONFIG)
    }

    /// `state.json`.
    pub fn state_path(&self) -> PathBuf {
        self.root.join(STATE)
    }

    /// `latest`.
    pub fn latest_path(&self) -> PathBuf {
        self.root.join(LATEST)
    }

    /// `checkpoints/`.
    pub fn checkpoints_dir(&self) -> PathBuf {
        self.root.join("checkpoints")
    }

    /// `replay/`.
    pub fn replay_dir(&self) -> PathBuf {
        self.root.join("replay")
    }

    /// `plots/`.
    pub fn plots_dir(&self) -> PathBuf {
        self.root.join("plots")
    }

    /// `metrics.jsonl`.
    pub fn metrics_jsonl(&self) -> PathBuf {
        self.root.join("metrics.jsonl")
    }

    /// `metrics.csv`.
    pub fn metrics_csv(&self) -> PathBuf {
        self.root.join("metrics.csv")
    }

    /// `replay/chunk-000012.bin` for iteration 12.
    pub fn chunk_path(&self, iteration: u64) -> PathBuf {
        self.replay_dir().join(format!("chunk-{iteration:06}.bin"))
    }

    /// `checkpoints/iter-000012` for iteration 12 (the directory itself is the network's).
    pub fn checkpoint_dir(&self, iteration: u64) -> PathBuf {
        self.checkpoints_dir().join(checkpoint_name(iteration))
    }

    /// Writes `config.toml` atomically.
    pub fn write_config(&self, toml: &str) -> Result<(), RunDirError> {
        let path = self.config_path();
        atomic::write(&path, toml.as_bytes()).map_err(io_err(&path))
    }

    /// The text of `config.toml`.
    pub fn read_config(&self) -> Result<String, RunDirError> {
        let path = self.config_path();
        fs::read_to_string(&path).map_err(io_err(&path))
    }

    /// Writes `state.json` atomically.
    pub fn write_state(&self, state: &RunState) -> Result<(), RunDirError> {
        let path = self.state_path();
        let json = serde_json::to_string_pretty(state).expect("a RunState serializes to JSON");
        atomic::write(&path, format!("{json}\n").as_bytes()).map_err(io_err(&path))
    }

    /// Reads `state.json`.
    pub fn read_state(&self) -> Result<RunState, RunDirError> {
        let path = self.state_path();
        let text = fs::read_to_string(&path).map_err(io_err(&path))?;
        let state: RunState = serde_json::from_str(&text).map_err(|e| RunDirError::Corrupt {
            path: path.clone(),
            message: e.to_string(),
        })?;
        if state.format != STATE_FORMAT {
            let message = format!("state format {} (expected {STATE_FORMAT})", state.format);
            return Err(RunDirError::Corrupt { path, message });
        }
        Ok(state)
    }

    /// Records the checkpoint of `iteration` as the latest; call once its directory is complete.
    pub fn set_latest(&self, iteration: u64) -> Result<(), RunDirError> {
        let path = self.latest_path();
        let line = format!("{}\n", checkpoint_name(iteration));
        atomic::write(&path, line.as_bytes()).map_err(io_err(&path))
    }

    /// The latest complete checkpoint directory, `None` before the first.
    pub fn latest_checkpoint(&self) -> Result<Option<PathBuf>, RunDirError> {
        let path = self.latest_path();
        match fs::read_to_string(&path) {
            Ok(text) => self.existing_checkpoint(text.trim(), path).map(Some),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(io_err(&path)(e)),
        }
    }

    /// The checkpoint directory `state` goes with (where a resumed run reloads its network):
    /// `None` before the first checkpoint. It can lag `latest` when a run died between moving
    /// the two, which is why resuming trusts the state.
    pub fn state_checkpoint(&self, state: &RunState) -> Result<Option<PathBuf>, RunDirError> {
        match &state.checkpoint {
            Some(name) => self.existing_checkpoint(name, self.state_path()).map(Some),
            None => Ok(None),
        }
    }

    /// The directory of checkpoint `name`, which file `source` names; an error if it is missing.
    fn existing_checkpoint(&self, name: &str, source: PathBuf) -> Result<PathBuf, RunDirError> {
        let dir = self.checkpoints_dir().join(name);
        if name.is_empty() || name.contains(['/', '\\']) || !dir.is_dir() {
            let message = format!("names {name:?}, which is not a checkpoint directory");
            return Err(RunDirError::Corrupt {
                path: source,
                message,
            });
        }
        Ok(dir)
    }

    /// Removes the temporary files of interrupted atomic writes (see
    /// [`crate::atomic::temp_path`]) from every run folder; returns what it removed.
    pub fn clean_stale(&self) -> Result<Vec<PathBuf>, RunDirError> {
        let mut dirs = vec![self.root.clone(), self.replay_dir(), self.plots_dir()];
        dirs.push(self.checkpoints_dir());
        dirs.extend(subdirs(&self.checkpoints_dir())?);
        let mut removed = Vec::new();
        for dir in dirs {
            for path in entries(&dir)? {
                if is_temp_file(&path) {
                    fs::remove_file(&path).map_err(io_err(&path))?;
                    removed.push(path);
                }
            }
        }
        Ok(removed)
    }
}

const CONFIG: &str = "config.toml";
const STATE: &str = "state.json";
const LATEST: &str = "latest";

/// `iter-000012` for iteration 12.
pub fn checkpoint_name(iteration: u64) -> String {
    format!("iter-{iteration:06}")
}

fn is_temp_file(path: &Path) -> bool {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy())
        .unwrap_or_default();
    // `.tmp.png`: charts keep their extension while being written (see `report::plot`).
    let temp_suffix = name.ends_with(".tmp") || name.ends_with(".tmp.png");
    name.starts_with('.') && temp_suffix && path.is_file()
}

/// The entries of `dir`; none when it does not exist.
fn entries(dir: &Path) -> Result<Vec<PathBuf>, RunDirError> {
    match fs::read_dir(dir) {
        Ok(list) => list
            .map(|e| e.map(|e| e.path()).map_err(io_err(dir)))
            .collect(),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(Vec::new()),
        Err(e) => Err(io_err(dir)(e)),
    }
}

fn subdirs(dir: &Path) -> Result<Vec<PathBuf>, RunDirError> {
    Ok(entries(dir)?.into_iter().filter(|p| p.is_dir()).collect())
}
