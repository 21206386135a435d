//! The training loop's bookkeeping with fake iterations: chunks, checkpoints, `latest`,
//! state, metrics, resuming (window rebuilt, redone iterations reproduced exactly).

use crate::common;

use std::fs;
use std::path::Path;

use rand::Rng;
use rzero_engine::Game;
use rzero_engine::run::metrics::{self, IterationMetrics};
use rzero_games::tictactoe::TicTacToe;
use rzero_selfplay::budget::RunBudget;
use rzero_selfplay::iteration::{Iterate, IterationContext, IterationError, IterationReport};
use rzero_selfplay::progress::Progress;
use rzero_selfplay::rundir;
use rzero_selfplay::seed::Stream;
use rzero_selfplay::training_loop::{self, TrainingRun};
use rzero_selfplay::{Config, GameKind, Overrides};

/// Plays random games as "self-play" and reports made-up losses.
#[derive(Default)]
struct FakeIterations {
    fail_at: Option<u64>,
    /// (iteration, window length before storing).
    windows: Vec<(u64, usize)>,
    /// `ctx.previous_samples` of each iteration.
    previous: Vec<u64>,
}

impl<G: Game> Iterate<G> for FakeIterations {
    fn iterate(
        &mut self,
        ctx: &mut IterationContext<'_, G>,
    ) -> Result<IterationReport, IterationError> {
        if self.fail_at == Some(ctx.iteration) {
            return Err(IterationError::StoredTwice(ctx.iteration));
        }
        self.windows.push((ctx.iteration, ctx.window.len()));
        self.previous.push(ctx.previous_samples);
        let seed = ctx.rng(Stream::SelfPlay).random();
        let samples = common::random_samples(ctx.game, 3, seed);
        let plies = samples.len() as u64;
        ctx.store_samples(samples)?;
        let target = |z, root_value| ctx.config.training.value_target(z, root_value);
        let batch =
            ctx.window
                .sample_batch(&mut ctx.rng(Stream::Training), 8, ctx.symmetries, target);
        assert_eq!(batch.map(|b| b.len()), Some(8));
        let loss = 1.0 / (ctx.iteration + 1) as f64;
        // Evaluated on odd iterations: the first against UCT only, later ones also against
        // the previous checkpoint, which they beat 3 to 1 (except gated-out iteration 5).
        let evaluated = ctx.iteration % 2 == 1;
        let metrics = IterationMetrics {
            games: 3,
            loss_total: Some(loss),
            loss_value: Some(loss / 3.0),
            loss_policy: Some(loss * 2.0 / 3.0),
            score_vs_uct: evaluated.then_some(0.5),
            score_vs_previous: (evaluated && ctx.iteration > 1).then_some(0.75),
            accepted: (ctx.iteration == 5).then_some(false),
            ..IterationMetrics::default()
        };
        Ok(IterationReport { metrics, plies })
    }

    fn save_checkpoint(&self, dir: &Path) -> Result<(), IterationError> {
        fs::write(dir.join("model.txt"), "weights").map_err(|e| IterationError::Checkpoint {
            path: dir.to_owned(),
            source: rzero_engine::network::NetError::Io {
                what: "write",
                path: dir.join("model.txt"),
                source: e.into(),
            },
        })
    }
}

fn config(iterations: u64) -> Config {
    let mut c = Config::preset(GameKind::TicTacToe, None).unwrap();
    c.run.iterations = iterations;
    c.training.checkpoint_every = 2;
    c
}

fn drive(
    training_run: &mut TrainingRun,
    fake: &mut FakeIterations,
) -> Result<u64, rzero_selfplay::Error> {
    let mut progress = Progress::new(
        RunBudget::new(training_run.config.run.iterations, 0.0),
        false,
    );
    training_loop::drive(&TicTacToe::default(), training_run, fake, &mut progress)
}

fn resume(dir: &Path, iterations: u64) -> TrainingRun {
    let flags = Overrides {
        iterations: Some(iterations),
        ..Overrides::default()
    };
    let r = rundir::resume(dir, &flags).unwrap();
    TrainingRun {
        run: r.run,
        config: r.config,
        state: r.state,
    }
}

fn start(dir: &Path, iterations: u64) -> TrainingRun {
    let config = config(iterations);
    let run = rundir::create(dir, &config).unwrap();
    let state = rundir::initial_state(&config);
    TrainingRun { run, config, state }
}

#[test]
fn iterations_leave_chunks_checkpoints_state_and_metrics() {
    let dir = common::tempdir();
    let mut training_run = start(dir.path(), 3);
    let mut fake = FakeIterations::default();
    assert_eq!(drive(&mut training_run, &mut fake).unwrap(), 3);
    let run = &training_run.run;
    assert!((0..3).all(|i| run.chunk_path(i).is_file()));
    // Checkpoints every 2 iterations (after iteration 1) and at the end (iteration 2).
    assert!(!run.checkpoint_dir(0).exists());
    assert!(run.checkpoint_dir(1).join("model.txt").is_file());
    assert_eq!(
        run.latest_checkpoint().unwrap(),
        Some(run.checkpoint_dir(2))
    );
    let state = run.read_state().unwrap();
    assert_eq!(state, training_run.state);
    assert_eq!((state.iteration, state.total_games), (3, 9));
    assert_eq!(state.checkpoint.as_deref(), Some("iter-000002"));
    let records = metrics::read(&run.metrics_jsonl()).unwrap();
    assert_eq!(records.len(), 3);
    assert_eq!(
        records.iter().map(|r| r.samples).sum::<u64>(),
        state.total_samples
    );
    assert!(
        records
            .iter()
            .all(|r| r.mean_game_length >= 5.0 && r.mean_game_length <= 9.0)
    );
    let csv = fs::read_to_string(run.metrics_csv()).unwrap();
    assert_eq!(csv.lines().count(), 4);
    // The window only grew: before iteration i it held the samples of iterations 0..i.
    let sizes: Vec<usize> = fake.windows.iter().map(|w| w.1).collect();
    assert_eq!(sizes[0], 0);
    assert!(sizes.windows(2).all(|w| w[0] < w[1]));
    // Each iteration is told how many samples the one before stored.
    let stored: Vec<u64> = records.iter().map(|r| r.samples).collect();
    assert_eq!(fake.previous, [0, stored[0], stored[1]]);
}

#[test]
fn a_resumed_run_rebuilds_its_window_and_continues() {
    let dir = common::tempdir();
    let mut training_run = start(dir.path(), 3);
    drive(&mut training_run, &mut FakeIterations::default()).unwrap();
    let samples = training_run.state.total_samples as usize;
    let mut training_run = resume(dir.path(), 5);
    let mut fake = FakeIterations::default();
    assert_eq!(drive(&mut training_run, &mut fake).unwrap(), 2);
    assert_eq!(
        fake.windows[0],
        (3, samples),
        "all earlier samples are back in the window"
    );
    let records = metrics::read(&training_run.run.metrics_jsonl()).unwrap();
    assert_eq!(
        fake.previous[0], records[2].samples,
        "the previous iteration's count is read back from its chunk"
    );
    assert_eq!(training_run.run.read_state().unwrap().iteration, 5);
    let mut done = resume(dir.path(), 5);
    assert_eq!(
        drive(&mut done, &mut FakeIterations::default()).unwrap(),
        0,
        "budget spent"
    );
}

#[test]
fn a_crash_redoes_the_iterations_after_the_latest_checkpoint_identically() {
    let dir = common::tempdir();
    let mut training_run = start(dir.path(), 4);
    let mut fake = FakeIterations {
        fail_at: Some(3),
        ..FakeIterations::default()
    };
    assert!(drive(&mut training_run, &mut fake).is_err());
    // Iteration 2 ran (chunk, metrics) but its state was never checkpointed.
    let run = training_run.run.clone();
    let chunk2 = fs::read(run.chunk_path(2)).unwrap();
    assert_eq!(run.read_state().unwrap().iteration, 2);
    assert_eq!(metrics::read(&run.metrics_jsonl()).unwrap().len(), 3);
    let before_2 = fake.windows[2].1;
    let mut training_run = resume(dir.path(), 4);
    let mut fake = FakeIterations::default();
    assert_eq!(drive(&mut training_run, &mut fake).unwrap(), 2);
    assert_eq!(
        fake.windows[0],
        (2, before_2),
        "the window holds chunks 0 and 1 only"
    );
    assert_eq!(
        fs::read(run.chunk_path(2)).unwrap(),
        chunk2,
        "same seed stream, same games"
    );
    let iterations: Vec<u64> = metrics::read(&run.metrics_jsonl())
        .unwrap()
        .iter()
        .map(|r| r.iteration)
        .collect();
    assert_eq!(iterations, [0, 1, 2, 3]);
}

#[test]
fn elo_is_chained_through_the_matches_against_the_previous_checkpoint() {
    let dir = common::tempdir();
    let mut training_run = start(dir.path(), 8);
    drive(&mut training_run, &mut FakeIterations::default()).unwrap();
    let records = metrics::read(&training_run.run.metrics_jsonl()).unwrap();
    let elo: Vec<Option<f64>> = records.iter().map(|r| r.elo.map(|e| e.round())).collect();
    // 3:1 is +190.85 Elo; the gated-out network of iteration 5 is rated but not kept.
    let want = [
        None,
        Some(0.0),
        None,
        Some(191.0),
        None,
        Some(382.0),
        None,
        Some(382.0),
    ];
    assert_eq!(elo, want);
    assert!(
        (training_run.state.elo - 2.0 * 190.848).abs() < 0.01,
        "{}",
        training_run.state.elo
    );
    assert_eq!(
        training_run.run.read_state().unwrap().elo,
        training_run.state.elo
    );
}
