//! What defines a match, and the rules its settings must keep.

use std::path::PathBuf;

use rzero_engine::network::burn::tensor::Device;

use super::error::MatchError;
use super::stopping::SprtOptions;
use crate::spec::{Kind, PlayerSpec};

/// Everything that defines a match.
#[derive(Clone, Debug)]
pub struct MatchOptions {
    /// The players.
    pub players: Vec<PlayerSpec>,
    /// Who plays whom (indices into `players`).
    pub pairings: Vec<(usize, usize)>,
    /// Games per pairing (the cap, with an SPRT).
    pub games: u64,
    /// Random plies opening each pair of games.
    pub openings: usize,
    /// Games played at once.
    pub concurrency: usize,
    /// Stop early when this test decides (two players only).
    pub sprt: Option<SprtOptions>,
    /// The results file (JSON lines), appended to.
    pub out: PathBuf,
    /// Seed of the openings.
    pub seed: u64,
    /// Show a progress bar on stderr (when it is a terminal).
    pub progress: bool,
    /// Where the `az` players' networks run.
    pub device: Device,
}

impl MatchOptions {
    /// Why these settings cannot make a match, if they cannot.
    pub fn check(&self) -> Result<(), MatchError> {
        let n = self.players.len();
        if n < 2 {
            return Err(MatchError::TooFewPlayers);
        }
        if self.pairings.is_empty() {
            return Err(MatchError::NoPairings);
        }
        if self.concurrency == 0 {
            return Err(MatchError::NoConcurrency);
        }
        let human = self.players.iter().any(|p| p.kind == Kind::Human);
        if human && self.concurrency > 1 {
            return Err(MatchError::HumanConcurrency);
        }
        if self.sprt.is_some() && n != 2 {
            return Err(MatchError::SprtPlayers);
        }
        Ok(())
    }
}
