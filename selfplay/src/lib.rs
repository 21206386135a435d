//! rzero-selfplay: everything around the AlphaZero training loop of the `selfplay` program.
//!
//! - [`config`]: the TOML configuration, per-game presets, flag overrides and a stable hash;
//! - [`rundir`]: creating and resuming a run directory (its layout is [`rzero_engine::run`]);
//! - [`replay`]: training samples, compact per-iteration chunks and the replay window;
//! - [`progress`]: the terminal progress display of a run;
//! - [`seed`]: reproducible random streams;
//! - [`driver`]: the iteration loop's bookkeeping (budget, state, checkpoints, metrics);
//! - [`training_loop`]: the self-play and training step itself, built on [`play_games`]
//!   (batched self-play, with [`fork`]s of earlier games), [`learn`] (gradient steps),
//!   [`evaluate`] (matches, solved positions) and [`timed`] (network time);
//! - [`td0`]: the tabular TD(0) baseline (`--method td0`);
//! - [`app`]: the commands behind the command line, and [`error`] their error.

pub mod app;
pub mod config;
pub mod driver;
pub mod error;
pub mod evaluate;
pub mod fork;
mod hash;
pub mod learn;
pub mod play_games;
pub mod progress;
pub mod replay;
pub mod rundir;
pub mod seed;
pub mod td0;
pub mod timed;
pub mod training_loop;

pub use config::{Config, ConfigError, GameKind, Overrides};
pub use error::Error;
