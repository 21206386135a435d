//! rzero-engine: the game-independent core of rzero.
//!
//! - [`atomic`]: crash-safe file writes (temp file + rename);
//! - [`cli`] (feature `cli`): the binaries' one command-line shape: clap's derive API, one-line
//!   errors, exit codes;
//! - [`game`]: the [`Game`] trait every game implements;
//! - [`hash`]: FNV-1a, the one stable hash (configurations, checksums);
//! - [`evaluators`]: the batched [`Evaluator`] interface the search calls at its leaves, and
//!   network-free evaluators (uniform priors, random rollouts);
//! - [`symmetry`]: board symmetries for data augmentation;
//! - [`search`]: Monte Carlo tree search (UCT, PUCT, Gumbel) over any game;
//! - [`minimax`]: the exact solver of small games;
//! - [`oracle`]: what a game knows exactly: solved benchmark positions and a perfect judge;
//! - [`opening`]: random opening lines for matches and self-play;
//! - [`bot`]: one interface for everything that picks moves;
//! - [`contest`]: games between players, one at a time or in colour-swapped pairs, and their score;
//! - [`td`]: the tabular TD(0) learner, a baseline for small games;
//! - [`run`]: the run directory a training run writes: state, metrics, checkpoints;
//! - [`report`] (feature `report`): charts of a run's metrics and terminal progress bars;
//! - [`zobrist`]: compile-time Zobrist keys for position hashes.

pub mod atomic;
pub mod bot;
#[cfg(feature = "cli")]
pub mod cli;
pub mod contest;
pub mod evaluators;
pub mod game;
pub mod hash;
pub mod minimax;
#[cfg(feature = "network")]
pub mod network;
pub mod opening;
pub mod oracle;
#[cfg(feature = "report")]
pub mod report;
pub mod run;
pub mod search;
pub mod symmetry;
pub mod td;
pub mod zobrist;

pub use evaluators::{AuxiliaryHeads, Evaluator};
pub use game::{Action, Game, NotationError, Player, Shape, Status, legal_mask, parse_legal};
pub use symmetry::Symmetry;
