//! `state.json`: a run's progress as of its latest checkpoint.

use serde::{Deserialize, Serialize};

/// Version of the `state.json` layout.
pub const STATE_FORMAT: u32 = 1;

/// Progress of a run as of its latest checkpoint. Self-play derives its random streams from
/// `seed` and the iteration number, so the iteration is the whole stream position.
#[derive(Clone, PartialEq, Debug, Serialize, Deserialize)]
pub struct RunState {
    /// Layout version, [`STATE_FORMAT`].
    pub format: u32,
    /// Game name (`Game::NAME`).
    pub game: String,
    /// The hash of the configuration the run was created with (hex).
    pub config_hash: String,
    /// Iterations completed: the next iteration to run (0-based).
    pub iteration: u64,
    /// Self-play games played.
    pub total_games: u64,
    /// Training samples generated.
    pub total_samples: u64,
    /// Wall time spent, in seconds, over all sessions.
    pub wall_seconds: f64,
    /// Wall time multiplied by the threads used, in seconds.
    pub core_seconds: f64,
    /// The run's seed.
    pub seed: u64,
    /// The checkpoint directory this state goes with (`None` before the first).
    pub checkpoint: Option<String>,
    /// Elo of the self-play network relative to the first evaluated one, chained through the
    /// matches against the previous checkpoint (absent in runs from before it was kept: 0).
    #[serde(default)]
    pub elo: f64,
    /// Wall seconds of the latest iterations, oldest first (as many as the run keeps, at least
    /// [`RECENT_ITERATIONS`]): what the time budget expects the next one to take (absent in
    /// older runs: empty).
    #[serde(default)]
    pub recent_iteration_seconds: Vec<f64>,
}

/// Iterations whose times [`RunState::recent_iteration_seconds`] keeps at least; a run that
/// evaluates less often keeps `evaluation.every` (up to [`MAX_RECENT_ITERATIONS`]), so the
/// slowest kept is one that evaluates.
pub const RECENT_ITERATIONS: usize = 10;

/// The most iteration times a run keeps.
pub const MAX_RECENT_ITERATIONS: usize = 100;

impl RunState {
    /// The state of a run of `game` that has not started, from a configuration hashing to
    /// `config_hash`, with `seed`.
    pub fn new(game: &str, config_hash: String, seed: u64) -> RunState {
        RunState {
            format: STATE_FORMAT,
            game: game.to_owned(),
            config_hash,
            iteration: 0,
            total_games: 0,
            total_samples: 0,
            wall_seconds: 0.0,
            core_seconds: 0.0,
            seed,
            checkpoint: None,
            elo: 0.0,
            recent_iteration_seconds: Vec::new(),
        }
    }

    /// Adds an iteration of `seconds` to the wall time and to the recent iterations, which keep
    /// the latest `keep` (clamped to [`RECENT_ITERATIONS`]..=[`MAX_RECENT_ITERATIONS`]).
    pub fn add_iteration_time(&mut self, seconds: f64, threads: f64, keep: usize) {
        let keep = keep.clamp(RECENT_ITERATIONS, MAX_RECENT_ITERATIONS);
        self.wall_seconds += seconds;
        self.core_seconds += seconds * threads;
        let recent = &mut self.recent_iteration_seconds;
        recent.push(seconds);
        let excess = recent.len().saturating_sub(keep);
        recent.drain(..excess);
    }

    /// The time the next iteration is expected to take: the slowest of the recent ones (an
    /// iteration that evaluates, or one late in the run, takes longer than the mean), else the
    /// mean so far, else 0.
    pub fn expected_iteration_seconds(&self) -> f64 {
        let slowest = self
            .recent_iteration_seconds
            .iter()
            .copied()
            .fold(0.0, f64::max);
        if slowest > 0.0 {
            slowest
        } else if self.iteration > 0 {
            self.wall_seconds / self.iteration as f64
        } else {
            0.0
        }
    }
}
