//! rzero-arena: matches between rzero players, their ratings, and terminal play.
//!
//! Statistics and records (no players needed):
//! - [`elo`]: maximum-likelihood Elo ratings with confidence intervals and likelihood of superiority;
//! - [`sprt`]: a sequential probability ratio test deciding whether a change gained Elo;
//! - [`records`]: one JSON line per finished game, crash-safe appends, merging and resuming;
//! - [`sgf`]: Go games written as SGF FF\[4\];
//! - [`table`]: the plain-text ratings table; [`ratings`]: records to table, one way for all.
//!
//! Players and games:
//! - [`spec`]: the player spec strings both binaries take;
//! - [`games`]: the games, chosen at run time and dispatched to generic code;
//! - [`players`]: contestants built from specs; [`gtp`]: GTP engines, client and server;
//! - [`models`]: networks shipped inside the binaries.
//!
//! Matches and play ([`cli`] holds what the two binaries share):
//! - [`schedule`], [`openings`], [`runner`], [`matches`]: who plays whom, random openings, one
//!   game, a whole match; [`ladder`]: rating every checkpoint of a self-play run;
//! - [`session`]: a person against the engine in the terminal;
//! - [`accuracy`]: the share of optimal moves on solved positions; [`curve`]: that share for a
//!   run's checkpoints against training core-hours; [`review`]: the mistakes in played games,
//!   judged by a perfect player.

#![warn(missing_docs)]

mod linalg;
mod mle;
mod normal;

pub mod accuracy;
pub mod cli;
pub mod curve;
pub mod elo;
pub mod games;
pub mod gtp;
pub mod ladder;
pub mod matches;
pub mod models;
pub mod openings;
pub mod players;
pub mod ratings;
pub mod records;
pub mod review;
pub mod runner;
pub mod schedule;
pub mod session;
pub mod sgf;
pub mod spec;
pub mod sprt;
pub mod table;

pub use elo::{EloError, EloOptions, PairResult, PlayerRating, Ratings, fit_ratings};
pub use records::{EndReason, GameRecord, Outcome, ReadReport, RecordError, Side};
pub use sprt::{Sprt, SprtError, SprtStatus};
