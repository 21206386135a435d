//! The network's error type.

use std::path::PathBuf;
use std::sync::Arc;

use super::device::DeviceError;

/// Why the network cannot do what was asked; each kind a caller may act on has its variant, and
/// every message is one line fit for a person.
#[derive(Clone, Debug, thiserror::Error)]
pub enum NetError {
    /// A checkpoint or network made for another game, game configuration or architecture than
    /// the one asked for.
    #[error("{0}")]
    Mismatch(String),
    /// A checkpoint file that is there but cannot be trusted: unparsable, a hash that does not
    /// match, missing or non-finite tensors.
    #[error("corrupt {what} {}: {why}", path.display())]
    Corrupt {
        /// Which file: `weights file`, `checkpoint metadata`, `optimizer state`.
        what: &'static str,
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        why: String,
    },
    /// A file or directory that cannot be read or written.
    #[error("cannot {what} {}: {source}", path.display())]
    Io {
        /// What was being done: `read checkpoint`, `write checkpoint`, ...
        what: &'static str,
        /// The file or directory.
        path: PathBuf,
        /// The OS error (shared, so the error clones).
        source: Arc<std::io::Error>,
    },
    /// An architecture or training configuration the network refuses.
    #[error("{0}")]
    Config(String),
    /// A training batch that does not fit the network.
    #[error("{0}")]
    Batch(String),
    /// Training produced a loss that is not finite.
    #[error("training diverged at step {step}: loss is {loss}")]
    Diverged {
        /// The step that diverged.
        step: u64,
        /// Its loss.
        loss: f32,
    },
    /// Weights, metadata or optimizer state that cannot be serialised.
    #[error("cannot serialise {what}: {why}")]
    Serialise {
        /// What was being serialised.
        what: &'static str,
        /// Why it failed.
        why: String,
    },
    /// The device cannot be used.
    #[error(transparent)]
    Device(#[from] DeviceError),
}
