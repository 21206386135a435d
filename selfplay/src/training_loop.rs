//! The training loop: iterations of an [`Iterate`] (the AlphaZero one is
//! [`crate::iteration::AlphaZero`]) and their bookkeeping: the budget, the replay window (rebuilt
//! on resume), chunk files, metrics, checkpoints and the run state.
//!
//! The state on disk always describes the latest checkpoint: metrics are appended first, then the
//! checkpoint is written and `latest` and `state.json` are moved to it. A run killed in between
//! redoes the iterations after its latest checkpoint; readers keep the last metrics record per
//! iteration.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rzero_engine::Game;
use rzero_engine::run::{RunDir, RunState, checkpoint_name, metrics};

use crate::Config;
use crate::budget::RunBudget;
use crate::error::Error;
use crate::iteration::{Iterate, IterationContext, IterationReport};
use crate::progress::Progress;
use crate::replay::{ChunkSpec, ReplayWindow, read_header};

/// A run being trained: its directory, configuration and state.
pub struct TrainingRun {
    /// The run directory.
    pub run: RunDir,
    /// The effective configuration.
    pub config: Config,
    /// The state as of the latest checkpoint (advanced in memory between checkpoints).
    pub state: RunState,
}

/// What the loop has just written into the run directory, for a [`Publish`]er to share.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Written {
    /// The replay chunk of an iteration.
    Chunk(u64),
    /// `metrics.jsonl` and `metrics.csv`.
    Metrics,
    /// The checkpoint of an iteration, then `latest` and `state.json`.
    Checkpoint(u64),
}

/// Shares what a run writes as it is written (a scaled-out learner uploads it to the run's
/// store); the single-process run shares nothing.
pub trait Publish {
    /// Called after the loop has written `what` into `run`.
    fn publish(&mut self, run: &RunDir, what: Written) -> Result<(), Error>;

    /// Whether every iteration ends in a checkpoint (actors need each new network).
    fn checkpoint_every_iteration(&self) -> bool;
}

/// A run that shares nothing.
pub struct Alone;

impl Publish for Alone {
    fn publish(&mut self, _: &RunDir, _: Written) -> Result<(), Error> {
        Ok(())
    }

    fn checkpoint_every_iteration(&self) -> bool {
        false
    }
}

/// Runs `iterations` on `game` until the budget is spent; returns how many ran.
/// Warnings (skipped replay chunks) go to `progress`.
pub fn drive<G: Game, I: Iterate<G>>(
    game: &G,
    training_run: &mut TrainingRun,
    iterations: &mut I,
    progress: &mut Progress,
) -> Result<u64, Error> {
    drive_shared(game, training_run, iterations, progress, &mut Alone)
}

/// [`drive`], handing everything written to `publish`.
pub fn drive_shared<G: Game, I: Iterate<G>>(
    game: &G,
    training_run: &mut TrainingRun,
    iterations: &mut I,
    progress: &mut Progress,
    publish: &mut dyn Publish,
) -> Result<u64, Error> {
    let TrainingRun { run, config, state } = training_run;
    let budget = RunBudget::new(config.run.iterations, config.run.hours);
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
        let report = iterations.iterate(&mut ctx)?;
        if ctx.stored.is_some() {
            publish.publish(run, Written::Chunk(i))?;
        }
        let stored = ctx.stored.unwrap_or(0);
        previous_samples = stored;
        let seconds = started.elapsed().as_secs_f64();
        let record = advance(state, config, report, stored, seconds);
        metrics::append(&run.metrics_jsonl(), &record)?;
        metrics::sync_csv(&run.metrics_jsonl(), &run.metrics_csv())?;
        publish.publish(run, Written::Metrics)?;
        let last = budget.is_spent(state);
        if last || config.training.is_checkpoint(i) || publish.checkpoint_every_iteration() {
            previous = Some(checkpoint(run, iterations, state, i)?);
            publish.publish(run, Written::Checkpoint(i))?;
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
fn checkpoint<G: Game, I: Iterate<G>>(
    run: &RunDir,
    iterations: &I,
    state: &mut RunState,
    i: u64,
) -> Result<PathBuf, Error> {
    let dir = run.checkpoint_dir(i);
    // Anything there was left by an attempt at this iteration that died before `latest` named it.
    fresh_dir(&dir)?;
    iterations.save_checkpoint(&dir)?;
    run.set_latest(i)?;
    state.checkpoint = Some(checkpoint_name(i));
    run.write_state(state)?;
    Ok(dir)
}

/// Makes `dir` an empty directory, removing whatever an earlier attempt left there.
pub(crate) fn fresh_dir(dir: &Path) -> Result<(), Error> {
    let io = |source| Error::Io {
        path: dir.to_owned(),
        source,
    };
    if dir.exists() {
        std::fs::remove_dir_all(dir).map_err(io)?;
    }
    std::fs::create_dir_all(dir).map_err(io)
}
