//! The error of a `selfplay` command: one of the modules' errors, each a single line.

use rzero_engine::report::plot::PlotError;
use rzero_engine::run::RunDirError;
use rzero_engine::run::metrics::MetricsError;

use crate::config::ConfigError;
use crate::iteration::IterationError;
use crate::replay::ReplayError;

/// Anything that stops a command.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A bad configuration or flag.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The device named by `--device` or `run.device` cannot be opened.
    #[error(transparent)]
    Device(#[from] rzero_engine::network::DeviceError),
    /// A run directory that cannot be created, resumed or read.
    #[error(transparent)]
    RunDir(#[from] RunDirError),
    /// Replay samples that cannot be written or read.
    #[error(transparent)]
    Replay(#[from] ReplayError),
    /// Metrics that cannot be written or read.
    #[error(transparent)]
    Metrics(#[from] MetricsError),
    /// Charts that cannot be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// An iteration failed.
    #[error(transparent)]
    Iteration(#[from] IterationError),
    /// The TD(0) baseline failed.
    #[error(transparent)]
    Td(#[from] crate::td0::TdError),
    /// The run's store cannot be used.
    #[error(transparent)]
    Store(#[from] crate::store::StoreError),
    /// A scaled-out role cannot go on (a live lease, a bad name, ...).
    #[error("{0}")]
    Role(String),
    /// Any other I/O failure, with its path.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or directory.
        path: std::path::PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
}
