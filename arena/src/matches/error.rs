//! Why a match cannot be played or recorded.

use std::path::PathBuf;

use crate::formats::records::RecordError;
use crate::formats::sgf::SgfError;
use crate::players::PlayerError;
use crate::statistics::sprt::SprtError;

/// Why a match stopped with an error.
#[derive(Debug, thiserror::Error)]
pub enum MatchError {
    /// Fewer than two players.
    #[error("a match needs at least two players")]
    TooFewPlayers,
    /// No pairings.
    #[error("the match has no pairings")]
    NoPairings,
    /// `--concurrency 0`.
    #[error("--concurrency must be at least 1")]
    NoConcurrency,
    /// A person cannot sit at two boards at once.
    #[error("a match with a human player needs --concurrency 1")]
    HumanConcurrency,
    /// An SPRT with other than two players.
    #[error("--sprt tests the first player against the second: give exactly two")]
    SprtPlayers,
    /// `--sprt` that is not two or four numbers, or whose numbers the test refuses.
    #[error("--sprt {text}: {why}")]
    SprtSyntax {
        /// The flag's value.
        text: String,
        /// What is wrong with it.
        why: String,
    },
    /// The test refused a sample.
    #[error(transparent)]
    Sprt(#[from] SprtError),
    /// A player that cannot be built.
    #[error(transparent)]
    Player(#[from] PlayerError),
    /// The results file cannot be read or appended to.
    #[error(transparent)]
    Record(#[from] RecordError),
    /// A finished game without a valid SGF form.
    #[error("SGF of game {index}: {source}")]
    Sgf {
        /// The game's index.
        index: u64,
        /// Why.
        source: SgfError,
    },
    /// A file that cannot be written.
    #[error("{}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}
