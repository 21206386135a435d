//! Why a measurement of players or runs failed.

use std::path::PathBuf;

use rzero_engine::NotationError;
use rzero_engine::minimax::MinimaxError;
use rzero_engine::oracle::OracleError;
use rzero_games::connect4::pons::PonsError;

use crate::formats::ratings::RatingsError;
use crate::games::GameError;
use crate::matches::MatchError;
use crate::players::{Failure, PlayerError};
use crate::spec::SpecError;

/// Why `accuracy`, `curve`, `ladder` or `review` stopped.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// A run directory that cannot be opened, or its checkpoints listed.
    #[error(transparent)]
    Run(#[from] rzero_engine::run::RunDirError),
    /// A run's metrics that cannot be read.
    #[error(transparent)]
    Metrics(#[from] rzero_engine::run::metrics::MetricsError),
    /// A chart that cannot be drawn.
    #[error(transparent)]
    Plot(#[from] rzero_engine::report::plot::PlotError),
    /// A folder that cannot be made.
    #[error("{}: {source}", path.display())]
    Folder {
        /// The folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file that cannot be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A run of a game without solved positions.
    #[error("{}: {game} has no solved positions (curves need tictactoe or connect4)", run.display())]
    Unsolved {
        /// The run directory.
        run: PathBuf,
        /// Its game.
        game: String,
    },
    /// A Pons set that is unknown or cannot be read.
    #[error(transparent)]
    Pons(#[from] PonsError),
    /// The exact solver refused a position.
    #[error(transparent)]
    Minimax(#[from] MinimaxError),
    /// Solved positions that could not be had.
    #[error(transparent)]
    Oracle(#[from] OracleError),
    /// A set of no positions.
    #[error("the set is empty")]
    EmptySet,
    /// A bad player spec.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// A player that cannot be built.
    #[error(transparent)]
    Player(#[from] PlayerError),
    /// A player that failed on a position.
    #[error("{spec}: {source}")]
    Failed {
        /// The player's spec.
        spec: String,
        /// How it failed.
        source: Failure,
    },
    /// A checkpoint's game that cannot be set up.
    #[error(transparent)]
    Game(#[from] GameError),
    /// The ladder's match failed.
    #[error(transparent)]
    Match(#[from] MatchError),
    /// Results that cannot be rated.
    #[error(transparent)]
    Ratings(#[from] RatingsError),
    /// Results files with no games.
    #[error("the results hold no games")]
    NoGames,
    /// Results of more than one game.
    #[error("the results mix games: {0} and {1}")]
    MixedGames(String, String),
    /// Results of a game without a perfect judge.
    #[error("review needs a solved game: tictactoe or connect4, not {0}")]
    NoJudge(String),
    /// A review by opening of games without random openings.
    #[error("the games have no random opening plies (arena --openings N)")]
    NoOpenings,
    /// A recorded move after the game had ended (`at`: match, game and ply).
    #[error("{at}: move after the end of the game")]
    AfterEnd {
        /// Where.
        at: String,
    },
    /// A recorded move that does not parse.
    #[error("{at}: {source}")]
    Notation {
        /// Where.
        at: String,
        /// Why.
        source: NotationError,
    },
    /// A recorded move that is not legal.
    #[error("{at}: illegal move {text}")]
    Illegal {
        /// Where.
        at: String,
        /// The move.
        text: String,
    },
}
