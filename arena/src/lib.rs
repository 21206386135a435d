//! rzero-arena: matches between rzero players, their ratings, and terminal play.
//!
//! The modules in layers, each using only those listed before it:
//! - [`statistics`]: Elo by maximum likelihood and the SPRT (no players needed);
//! - [`formats`]: results files (one JSON line per game), SGF and the ratings table;
//! - [`spec`]: the player spec strings both binaries take;
//! - [`games`]: the games, chosen at run time and dispatched to generic code;
//! - [`players`]: contestants built from specs; [`gtp`]: GTP engines, client and server;
//! - [`models`]: networks shipped inside the binaries;
//! - [`matches`]: who plays whom, random openings, one game, a whole match;
//! - [`terminal`]: a person against the engine in the terminal;
//! - [`analysis`]: what is measured of players and runs: accuracy on solved positions, the
//!   learning curve, the rating ladder of a run's checkpoints, the review of played games.
//!
//! The binaries (`bin/`) share their command line's shape with selfplay's through
//! `rzero_engine::cli`, and print each library error as its one-line message.

#![warn(missing_docs)]

pub mod analysis;
pub mod formats;
pub mod games;
pub mod gtp;
pub mod matches;
pub mod models;
pub mod players;
pub mod spec;
pub mod statistics;
pub mod terminal;

pub use formats::records::{EndReason, GameRecord, Outcome, ReadReport, RecordError, Side};
pub use statistics::elo::{EloError, EloOptions, PairResult, PlayerRating, Ratings, fit_ratings};
pub use statistics::sprt::{Sprt, SprtError, SprtStatus};
