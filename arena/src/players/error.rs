//! Why a player cannot be built.

use std::path::PathBuf;

use rzero_engine::contest::Failure;
use rzero_engine::network::NetError;
use rzero_engine::network::checkpoint::META_FILE;
use rzero_engine::search::SearchError;
use rzero_engine::td::TableError;

use crate::games::GameError;

/// Why the player a spec names cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum PlayerError {
    /// An `az:PATH` that is neither a checkpoint nor a run directory.
    #[error("{} is neither a checkpoint (no {META_FILE}) nor a run directory", .0.display())]
    NotACheckpoint(PathBuf),
    /// A run directory that cannot be read.
    #[error(transparent)]
    Run(#[from] rzero_engine::run::RunDirError),
    /// A run without checkpoints.
    #[error("run {} has no checkpoint yet", .0.display())]
    NoCheckpoint(PathBuf),
    /// A checkpoint for another game.
    #[error("checkpoint {} is for {found}, not {wanted}", dir.display())]
    WrongGame {
        /// The checkpoint.
        dir: PathBuf,
        /// Its game.
        found: String,
        /// The game of the match.
        wanted: &'static str,
    },
    /// A checkpoint or network that does not load.
    #[error(transparent)]
    Net(#[from] NetError),
    /// A TD(0) table that does not load.
    #[error(transparent)]
    Table(#[from] TableError),
    /// A perfect player for a game without one.
    #[error(transparent)]
    Game(#[from] GameError),
    /// Search settings the search refuses.
    #[error(transparent)]
    Search(#[from] SearchError),
    /// A player that fails as it starts (a GTP engine that does not start or speak GTP).
    #[error(transparent)]
    Failed(#[from] Failure),
}
