//! What the arena measures of players and self-play runs.
//!
//! - [`accuracy`]: the share of optimal moves on solved positions; [`curve`]: that share for a
//!   run's checkpoints against training core-hours;
//! - [`ladder`]: every checkpoint of a run rated against neighbours and references;
//! - [`review`]: the mistakes in played games, judged by a perfect player;
//! - [`error`]: why any of them failed.

pub mod accuracy;
pub mod curve;
pub mod error;
pub mod ladder;
pub mod review;

pub use error::AnalysisError;
