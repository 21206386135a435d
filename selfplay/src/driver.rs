//! The bookkeeping of the iteration loop, around the training step of [`crate::training_loop`]:
//! the budget, the replay window (rebuilt on resume), chunk files, metrics, checkpoints and the
//! run state.
//!
//! The state on disk always describes the latest checkpoint: metrics are appended first, then the
//! checkpoint is written and `latest` and `state.json` are moved to it. A run killed in between
//! redoes the iterations after its latest checkpoint; readers keep the last metrics record per
//! iteration.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rand::rngs::SmallRng;
use rzero_engine::oracle::Oracle;
use rzero_engine::run::{RunDir, RunState, checkpoint_name, metrics};
use rzero_engine::{Game, Symmetry};

use crate::Config;
use crate::error::Error;
use crate::progress::Progress;
use crate::replay::{ChunkSpec, ReplayWindow, Sample, read_header, write_chunk};
use crate::seed::{self, Stream};
use crate::training_loop::{IterationReport, TrainError, Trainer};

/// How long a run goes, from its `[run]` section.
#[derive(Clone, Copy, PartialEq, Debug)]
pub struct Budget {
    /// Total iterations, if limited.
    pub iterations: Option<u64>,
    /// Total wall seconds, if limited.
    pub seconds: Option<f64>,
}

impl Budget {
    /// The budget of `[run]` (0 means unlimited).
    pub fn new(iterations: u64, hours: f64) -> Budget {
        Budget {
            iterations: (iterations > 0).then_some(iterations),
            seconds: (hours > 0.0).then_some(hours * 3600.0),
        }
    }

    /// Whether a run in `state` is done. A time budget is spent once one more iteration, as long
    /// as the slowest of the recent ones ([`RunState::expected_iteration_seconds`]), would
    /// overrun it: a 2-hour run then ends within 2 hours instead of one iteration after.
    pub fn is_spent(&self, state: &RunState) -> bool {
        let next = state.expected_iteration_seconds();
        self.iterations.is_some_and(|n| state.iteration >= n)
            || self.seconds.is_some_and(|s| state.wall_seconds + next >= s)
    }

    /// The share of the budget a run in `state` has spent, in [0, 1]: the larger of its
    /// iterations' and its wall time's; 0 when unlimited.
    pub fn share_spent(&self, state: &RunState) -> f64 {
        let by_iterations = self
            .iterations
            .map_or(0.0, |n| state.iteration as f64 / n as f64);
        let by_time = self.seconds.map_or(0.0, |s| state.wall_seconds / s);
        by_iterations.max(by_time).min(1.0)
    }
}

/// The training step, as the driver sees it; [`Trainer`] is the real one, tests use fakes.
pub trait Step<G: Game> {
    /// Runs iteration `ctx.iteration`.
    fn run_iteration(
        &mut self,
        ctx: &mut IterationContext<'_, G>,
    ) -> Result<IterationReport, TrainError>;

    /// Writes the network into the existing, empty directory `dir`.
    fn save_checkpoint(&self, dir: &Path) -> Result<(), TrainError>;
}

impl<G: Oracle> Step<G> for Trainer<G> {
    fn run_iteration(
        &mut self,
        ctx: &mut IterationContext<'_, G>,
    ) -> Result<IterationReport, TrainError> {
        Trainer::run_iteration(self, ctx)
    }

    fn save_checkpoint(&self, dir: &Path) -> Result<(), TrainError> {
        Trainer::save_checkpoint(self, dir)
    }
}

/// What the training step of one iteration gets.
pub struct IterationContext<'a, G: Game> {
    /// The initial position of the configured game.
    pub game: &'a G,
    /// The run's configuration.
    pub config: &'a Config,
    /// This iteration (0-based).
    pub iteration: u64,
    /// The share of the run's budget spent before this iteration ([`Budget::share_spent`]).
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
    run: &'a RunDir,
    stored: Option<u64>,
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

/// A run being trained: its directory, configuration and state.
pub struct Session {
    /// The run directory.
    pub run: RunDir,
    /// The effective configuration.
    pub config: Config,
    /// The state as of the latest checkpoint (advanced in memory between checkpoints).
    pub state: RunState,
}

/// Runs iterations of `step` on `game` until the budget is spent; returns how many ran.
/// Warnings (skipped replay chunks) go to `progress`.
pub fn drive<G: Game, S: Step<G>>(
    game: &G,
    session: &mut Session,
    step: &mut S,
    progress: &mut Progress,
) -> Result<u64, Error> {
    let Session { run, config, state } = session;
    let budget = Budget::new(config.run.iterations, config.run.hours);
    let symmetries = if config.replay.symmetries {
        game.symmetries()
    } else {
        Vec::new()
    };
    let capacity = config.replay.window_size(state.iteration);
    let (mut window, warnings) = ReplayWindow::load_recent(
        &run.replay_dir(),
        ChunkSpec::of(game),
        capacity,
        state.iteration,
    )?;
    for warning in warnings {
        progress.println(&format!("selfplay: warning: {warning}"));
    }
    let mut previous = run.state_checkpoint(state)?;
    let mut previous_samples = last_chunk_samples(run, state.iteration);
    let mut ran = 0;
    while !budget.is_spent(state) {
        let started = Instant::now();
        let i = state.iteration;
        window.set_capacity(config.replay.window_size(i));
        let games = config.selfplay.games_per_iteration as u64;
        progress.start_iteration(i, games, state.wall_seconds);
        let mut ctx = IterationContext {
            game,
            config,
            iteration: i,
            budget_share: budget.share_spent(state),
            symmetries: &symmetries,
            window: &mut window,
            progress,
            previous_checkpoint: previous.as_deref(),
            previous_samples,
            run,
            stored: None,
        };
        let report = step.run_iteration(&mut ctx)?;
        let stored = ctx.stored.unwrap_or(0);
        previous_samples = stored;
        let seconds = started.elapsed().as_secs_f64();
        let record = advance(state, config, report, stored, seconds);
        metrics::append(&run.metrics_jsonl(), &record)?;
        metrics::sync_csv(&run.metrics_jsonl(), &run.metrics_csv())?;
        let last = budget.is_spent(state);
        if last || config.training.is_checkpoint(i) {
            previous = Some(checkpoint(run, step, state, i)?);
        }
        progress.finish_iteration(&record);
        ran += 1;
    }
    Ok(ran)
}

/// Samples in the chunk of the iteration before `next`; 0 when there is none or it is unreadable
/// (the window skips such a chunk too).
fn last_chunk_samples(run: &RunDir, next: u64) -> u64 {
    next.checked_sub(1)
        .and_then(|i| read_header(&run.chunk_path(i)).ok())
        .map_or(0, |h| h.samples)
}

/// Moves the in-memory state past an iteration and completes its metrics record.
fn advance(
    state: &mut RunState,
    config: &Config,
    report: IterationReport,
    samples: u64,
    seconds: f64,
) -> metrics::IterationMetrics {
    let threads = config.selfplay.threads as f64;
    state.iteration += 1;
    state.total_games += report.metrics.games;
    state.total_samples += samples;
    let keep = usize::try_from(config.evaluation.every).unwrap_or(usize::MAX);
    state.add_iteration_time(seconds, threads, keep);
    let mut record = metrics::IterationMetrics {
        iteration: state.iteration - 1,
        iteration_seconds: seconds,
        wall_seconds: state.wall_seconds,
        core_hours: state.core_seconds / 3600.0,
        samples,
        ..report.metrics
    };
    record.compute_rates(report.plies);
    chain_elo(state, &mut record);
    record
}

/// Elo gap for a score in (0, 1) under the logistic model; scores are clamped to [1%, 99%]
/// (about +-800) so a clean sweep in a short match stays finite.
fn elo_gap(score: f64) -> f64 {
    let s = score.clamp(0.01, 0.99);
    400.0 * (s / (1.0 - s)).log10()
}

/// Sets the record's Elo from its match against the previous checkpoint, as AlphaGo Zero chains
/// ratings; the run's Elo moves on only when the network is kept (always, without gating).
fn chain_elo(state: &mut RunState, record: &mut metrics::IterationMetrics) {
    let Some(score) = record.score_vs_previous else {
        if record.score_vs_uct.is_some() {
            record.elo = Some(state.elo);
        }
        return;
    };
    let elo = state.elo + elo_gap(score);
    record.elo = Some(elo);
    if record.accepted != Some(false) {
        state.elo = elo;
    }
}

/// Saves the network of iteration `i` and moves `latest` and `state.json` to it.
fn checkpoint<G: Game, S: Step<G>>(
    run: &RunDir,
    step: &S,
    state: &mut RunState,
    i: u64,
) -> Result<PathBuf, Error> {
    let dir = run.checkpoint_dir(i);
    let io = |source| Error::Io {
        path: dir.clone(),
        source,
    };
    if dir.exists() {
        // Left by an attempt at this iteration that died before `latest` named it.
        std::fs::remove_dir_all(&dir).map_err(io)?;
    }
    std::fs::create_dir_all(&dir).map_err(io)?;
    step.save_checkpoint(&dir)?;
    run.set_latest(i)?;
    state.checkpoint = Some(checkpoint_name(i));
    run.write_state(state)?;
    Ok(dir)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rzero_engine::run::RECENT_ITERATIONS;

    /// A state after the iterations of `seconds`, the budget's view of a run.
    fn after(seconds: &[f64]) -> RunState {
        after_keeping(seconds, RECENT_ITERATIONS)
    }

    /// [`after`] for a run that keeps `keep` iteration times.
    fn after_keeping(seconds: &[f64], keep: usize) -> RunState {
        let config = Config::preset(crate::config::GameKind::TicTacToe, None).unwrap();
        let mut state = crate::rundir::initial_state(&config);
        for &s in seconds {
            state.iteration += 1;
            state.add_iteration_time(s, 2.0, keep);
        }
        state
    }

    #[test]
    fn budget_zero_means_unlimited() {
        let mut state = after(&[1e9]);
        state.iteration = 1_000_000;
        assert!(!Budget::new(0, 0.0).is_spent(&state));
        assert!(Budget::new(3, 0.0).is_spent(&after(&[0.0; 3])));
        assert!(!Budget::new(3, 0.0).is_spent(&after(&[1e9, 1e9])));
        assert!(Budget::new(0, 1.0).is_spent(&after(&[3600.0])));
        // Time already spent with nothing to predict the next iteration from.
        let mut fresh = after(&[]);
        fresh.wall_seconds = 3599.0;
        assert!(!Budget::new(0, 1.0).is_spent(&fresh));
    }

    #[test]
    fn time_budget_skips_an_iteration_that_would_overrun() {
        // 10 iterations of 300 s: an 11th would end at 3,300 s, in time.
        assert!(!Budget::new(0, 1.0).is_spent(&after(&[300.0; 10])));
        // 11 in 3,290 s; a 12th as long as the slowest recent one (300 s) ends at 3,590 s.
        let mut times = vec![300.0; 10];
        times.push(290.0);
        assert!(!Budget::new(0, 1.0).is_spent(&after(&times)));
        // 11 in 3,160 s, the latest 10 of 300 s but one of 440 s: the mean (287 s) would start a
        // 12th, which may take 440 s and end at 3,600 s.
        let mut times = vec![20.0, 300.0, 300.0, 300.0, 440.0];
        times.extend([300.0; 6]);
        assert!(Budget::new(0, 1.0).is_spent(&after(&times)));
    }

    #[test]
    fn only_the_latest_iterations_set_the_expected_time() {
        let mut times = vec![1000.0];
        times.extend([10.0; RECENT_ITERATIONS]);
        let state = after(&times);
        assert_eq!(state.recent_iteration_seconds.len(), RECENT_ITERATIONS);
        assert_eq!(state.expected_iteration_seconds(), 10.0);
        // A run from before the recent times were kept falls back on its mean.
        let mut old = state.clone();
        old.recent_iteration_seconds.clear();
        assert_eq!(old.expected_iteration_seconds(), 1100.0 / 11.0);
        // A run that evaluates every 20 iterations keeps 20, so the slow one stays in view.
        let mut times = vec![500.0];
        times.extend([10.0; 20]);
        let expect = |t: &[f64], keep| after_keeping(t, keep).expected_iteration_seconds();
        assert_eq!(expect(&times[..20], 20), 500.0);
        assert_eq!(expect(&times[..20], 10), 10.0);
        assert_eq!(expect(&times, 20), 10.0);
        let kept = after_keeping(&times, 1000).recent_iteration_seconds.len();
        assert_eq!(kept, 21);
    }

    #[test]
    fn share_spent_is_the_larger_of_iterations_and_time() {
        let state = after(&[900.0, 900.0]);
        assert_eq!(Budget::new(0, 0.0).share_spent(&state), 0.0);
        assert_eq!(Budget::new(8, 0.0).share_spent(&state), 0.25);
        assert_eq!(Budget::new(0, 1.0).share_spent(&state), 0.5);
        assert_eq!(Budget::new(0, 0.25).share_spent(&state), 1.0);
    }
}
