//! One iteration's step as the training loop sees it: the [`Step`] trait, what a step gets
//! ([`IterationContext`]), what it reports and why it fails. The loop
//! ([`crate::training_loop`]) and the AlphaZero step ([`crate::iteration`]) both build on this
//! module, not on each other.

use std::path::{Path, PathBuf};

use rand::rngs::SmallRng;
use rzero_engine::network::NetError;
use rzero_engine::run::RunDir;
use rzero_engine::run::metrics::IterationMetrics;
use rzero_engine::search::SearchError;
use rzero_engine::{Game, Symmetry};

use crate::Config;
use crate::evaluate::EvalError;
use crate::progress::Progress;
use crate::replay::{ReplayWindow, Sample, write_chunk};
use crate::seed::{self, Stream};

/// Why the training step failed; one line.
#[derive(Debug, thiserror::Error)]
pub enum TrainError {
    /// The network could not be built or trained.
    #[error("network: {0}")]
    Network(#[from] NetError),
    /// The configured device cannot be opened.
    #[error(transparent)]
    Device(#[from] rzero_engine::network::DeviceError),
    /// The evaluation of the network failed.
    #[error("evaluation: {0}")]
    Evaluation(#[from] EvalError),
    /// A search failed.
    #[error("search: {0}")]
    Search(#[from] SearchError),
    /// `IterationContext::store_samples` was called twice in one iteration.
    #[error("samples of iteration {0} were already stored")]
    StoredTwice(u64),
    /// The samples could not be written.
    #[error(transparent)]
    Replay(#[from] crate::replay::ReplayError),
    /// The run's store failed.
    #[error(transparent)]
    Store(#[from] crate::store::StoreError),
    /// A run file could not be written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The network could not be saved or loaded.
    #[error("{}: {source}", path.display())]
    Checkpoint {
        /// The checkpoint directory.
        path: PathBuf,
        /// What failed.
        source: NetError,
    },
}

/// What one iteration measured. The driver fills the timing, cumulative and sample-count fields
/// of `metrics` itself.
#[derive(Clone, PartialEq, Debug, Default)]
pub struct IterationReport {
    /// Games, outcome split, losses, evaluation scores, ...
    pub metrics: IterationMetrics,
    /// Plies played in all games (for the mean game length).
    pub plies: u64,
}

/// One iteration's work, as the loop sees it; [`crate::iteration::AlphaZeroStep`] is the real
/// one, tests use fakes.
pub trait Step<G: Game> {
    /// Runs iteration `ctx.iteration`.
    fn run_iteration(
        &mut self,
        ctx: &mut IterationContext<'_, G>,
    ) -> Result<IterationReport, TrainError>;

    /// Writes the network into the existing, empty directory `dir`.
    fn save_checkpoint(&self, dir: &Path) -> Result<(), TrainError>;
}

/// What the training step of one iteration gets.
pub struct IterationContext<'a, G: Game> {
    /// The initial position of the configured game.
    pub game: &'a G,
    /// The run's configuration.
    pub config: &'a Config,
    /// This iteration (0-based).
    pub iteration: u64,
    /// The share of the run's budget spent before this iteration ([`crate::budget::Budget::share_spent`]).
    pub budget_share: f64,
    /// Symmetries for augmentation (empty when `replay.symmetries` is off).
    pub symmetries: &'a [Symmetry],
    /// The replay window, already sized for this iteration.
    pub window: &'a mut ReplayWindow,
    /// The progress display.
    pub progress: &'a Progress,
    /// The latest checkpoint before this iteration, if any.
    pub previous_checkpoint: Option<&'a Path>,
    /// Samples the previous iteration added to the window (0 for the first).
    pub previous_samples: u64,
    pub(crate) run: &'a RunDir,
    pub(crate) stored: Option<u64>,
}

impl<G: Game> IterationContext<'_, G> {
    /// This iteration's random stream for `stream`: reproducible across resumes.
    pub fn rng(&self, stream: Stream) -> SmallRng {
        seed::rng(self.config.run.seed, self.iteration, stream)
    }

    /// This iteration's learning rate under `[training]`'s schedule.
    pub fn learning_rate(&self) -> f64 {
        let training = &self.config.training;
        training.learning_rate_at(self.iteration, self.budget_share)
    }

    /// Writes this iteration's samples to its chunk file and adds them to the window. Call once
    /// per iteration, after self-play and before training.
    pub fn store_samples(&mut self, samples: Vec<Sample>) -> Result<(), TrainError> {
        if self.stored.is_some() {
            return Err(TrainError::StoredTwice(self.iteration));
        }
        let path = self.run.chunk_path(self.iteration);
        write_chunk(&path, self.window.spec(), self.iteration, &samples)?;
        self.stored = Some(samples.len() as u64);
        self.window.extend(samples);
        Ok(())
    }
}
