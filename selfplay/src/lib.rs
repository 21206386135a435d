//! rzero-selfplay: everything around the AlphaZero training loop of the `selfplay` program.
//!
//! - [`config`]: the TOML configuration, per-game presets, flag overrides and a stable hash;
//! - [`rundir`]: creating and resuming a run directory (its layout is [`rzero_engine::run`]);
//! - [`replay`]: training samples, compact per-iteration chunks and the replay window;
//! - [`progress`]: the terminal progress display of a run;
//! - [`seed`]: reproducible random streams;
//! - [`budget`]: how long a run goes and how much of it is spent;
//! - [`iteration`]: one iteration as the training loop sees it (context, report, error), and
//!   AlphaZero's, built on [`play_games`] (batched self-play, with [`fork`]s of earlier games),
//!   [`learn`] (gradient steps), [`evaluate`] (matches, solved positions) and [`timed`] (network
//!   time);
//! - [`training_loop`]: the loop of iterations and its bookkeeping (state, chunks, metrics,
//!   checkpoints);
//! - [`td0`]: the tabular TD(0) baseline (`selfplay td0`);
//! - [`scaleout`]: a run shared by machines, `selfplay learner` and `selfplay actor`, over a
//!   [`store`] addressed by URL (a folder or S3);
//! - [`app`]: the commands behind the command line, and [`error`] their error.

pub mod app;
pub mod budget;
pub mod config;
pub mod error;
pub mod evaluate;
pub mod fork;
pub mod iteration;
pub mod learn;
pub mod play_games;
pub mod progress;
pub mod replay;
pub mod rundir;
pub mod scaleout;
pub mod seed;
pub mod store;
pub mod td0;
pub mod timed;
pub mod training_loop;

pub use config::{Config, ConfigError, GameKind, Overrides};
pub use error::Error;
