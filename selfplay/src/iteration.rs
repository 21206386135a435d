//! One iteration of the training loop: what the loop hands it ([`IterationContext`]), what it
//! reports ([`IterationReport`]) and why it fails ([`IterationError`]); the [`Iterate`] trait the
//! loop drives; and [`AlphaZero`], the real one: self-play with the search
//! ([`crate::play_games`]), training the network ([`crate::learn`]), evaluation
//! ([`crate::evaluate`]).
//!
//! Everything around an iteration is done by [`crate::training_loop`]: the run directory, the
//! replay window, chunk files, metrics, checkpoints' names and the `latest` pointer, the budget
//! and the progress display.
//!
//! With gating on, self-play keeps using the last accepted network while training goes on from
//! the newest weights; a resumed run starts self-play from the latest checkpoint.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use rand::Rng;
use rand::rngs::SmallRng;
use rzero_engine::network::checkpoint;
use rzero_engine::network::{
    EvalOptions, InferenceNet, NetConfig, NetError, NetEvaluator, OptimizerKind, SymmetryUse,
    TrainConfig, Trainer,
};
use rzero_engine::oracle::Oracle;
use rzero_engine::run::RunDir;
use rzero_engine::run::metrics::IterationMetrics;
use rzero_engine::search::SearchError;
use rzero_engine::{Game, Player, Status, Symmetry};

use crate::config::{Config, Optimizer};
use crate::evaluate::{EvalError, match_score, net_bot, optimal_share};
use crate::learn::{Diagnostics, MeanLosses, diagnose, draw_batch, train_steps};
use crate::play_games::{PlaySettings, SelfPlayOutput, play_games};
use crate::progress::Progress;
use crate::replay::{ReplayWindow, Sample, write_chunk};
use crate::seed::{self, Stream};

/// Why an iteration failed; one line.
#[derive(Debug, thiserror::Error)]
pub enum IterationError {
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

/// What one iteration measured. The training loop fills the timing, cumulative and sample-count fields
/// of `metrics` itself.
#[derive(Clone, PartialEq, Debug, Default)]
pub struct IterationReport {
    /// Games, outcome split, losses, evaluation scores, ...
    pub metrics: IterationMetrics,
    /// Plies played in all games (for the mean game length).
    pub plies: u64,
}

/// What the training loop runs each iteration; [`AlphaZero`] is the real one, tests use fakes.
pub trait Iterate<G: Game> {
    /// Runs iteration `ctx.iteration`.
    fn iterate(
        &mut self,
        ctx: &mut IterationContext<'_, G>,
    ) -> Result<IterationReport, IterationError>;

    /// Writes the network into the existing, empty directory `dir`.
    fn save_checkpoint(&self, dir: &Path) -> Result<(), IterationError>;
}

/// What one iteration gets from the training loop.
pub struct IterationContext<'a, G: Game> {
    /// The initial position of the configured game.
    pub game: &'a G,
    /// The run's configuration.
    pub config: &'a Config,
    /// This iteration (0-based).
    pub iteration: u64,
    /// The share of the run's budget spent before this iteration ([`crate::budget::RunBudget`]).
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
    pub fn store_samples(&mut self, samples: Vec<Sample>) -> Result<(), IterationError> {
        if self.stored.is_some() {
            return Err(IterationError::StoredTwice(self.iteration));
        }
        let path = self.run.chunk_path(self.iteration);
        write_chunk(&path, self.window.spec(), self.iteration, &samples)?;
        self.stored = Some(samples.len() as u64);
        self.window.extend(samples);
        Ok(())
    }
}

fn checkpoint_error(path: &Path) -> impl FnOnce(NetError) -> IterationError {
    let path = path.to_owned();
    move |source| IterationError::Checkpoint { path, source }
}

/// AlphaZero's iterations: the state kept across them, the network with its optimizer and the
/// self-play net.
pub struct AlphaZero<G: Game> {
    game: G,
    net_config: NetConfig,
    trainer: Trainer,
    /// The network self-play uses (the last accepted one under gating).
    best: InferenceNet,
    config_hash: String,
    /// The iteration last run (recorded in checkpoints).
    iteration: u64,
    /// Where each iteration's new games come from.
    source: Box<dyn GameSource<G>>,
}

/// An iteration's new games, with their counts in `metrics` (games, outcomes, self-play time).
pub struct Gathered {
    /// Game counts and self-play measurements.
    pub metrics: IterationMetrics,
    /// Plies played in all games.
    pub plies: u64,
    /// Their training samples.
    pub samples: Vec<Sample>,
}

/// Where an iteration's new games come from: played here ([`LocalPlay`]), or by actors
/// ([`crate::scaleout::Ingest`]).
pub trait GameSource<G: Game> {
    /// The new games of iteration `ctx.iteration`; `net` is the self-play network.
    fn gather(
        &mut self,
        net: &InferenceNet,
        ctx: &IterationContext<'_, G>,
    ) -> Result<Gathered, IterationError>;

    /// Whether training on the window as it was may run beside [`GameSource::gather`].
    fn overlaps(&self, config: &Config) -> bool;
}

/// Self-play in this process, with the self-play network.
pub struct LocalPlay;

impl<G: Game> GameSource<G> for LocalPlay {
    fn gather(
        &mut self,
        net: &InferenceNet,
        ctx: &IterationContext<'_, G>,
    ) -> Result<Gathered, IterationError> {
        let config = ctx.config;
        let games = config.selfplay.games_per_iteration as u64;
        let first = ctx.iteration << 32;
        let mut rng = ctx.rng(Stream::SelfPlay);
        let (played, seconds) = play_batch(
            ctx.game,
            config,
            net,
            &mut rng,
            first..first + games,
            ctx.progress,
        )?;
        let metrics = game_metrics(&played, config, seconds);
        let plies = played.games.iter().map(|g| g.plies).sum();
        let samples = played.games.into_iter().flat_map(|g| g.samples).collect();
        Ok(Gathered {
            metrics,
            plies,
            samples,
        })
    }

    fn overlaps(&self, config: &Config) -> bool {
        config.selfplay.overlap_training
    }
}

/// The architecture of `config.network` for `game`.
fn net_config<G: Game>(game: &G, config: &Config) -> NetConfig {
    NetConfig::for_game(game, config.network)
}

/// The optimizer settings of `config.training` at learning rate `lr` (constant: the run's
/// schedule is per iteration, applied by [`Trainer::set_learning_rate`]).
pub(crate) fn train_config(config: &Config, lr: f64) -> TrainConfig {
    let t = &config.training;
    let optimizer = match t.optimizer {
        Optimizer::Sgd => OptimizerKind::Sgd {
            momentum: t.momentum,
            nesterov: false,
        },
        Optimizer::Adamw => TrainConfig::default().optimizer,
    };
    TrainConfig {
        optimizer,
        learning_rate: lr,
        weight_decay: t.weight_decay,
        ownership_weight: t.ownership_weight,
        score_weight: t.score_weight,
        ..TrainConfig::default()
    }
}

impl<G: Oracle> AlphaZero<G> {
    /// A trainer for `game` under `config`, starting from the network in `checkpoint` (the
    /// run's latest), or from a fresh network when there is none.
    pub fn new(
        game: &G,
        config: &Config,
        checkpoint: Option<&Path>,
    ) -> Result<AlphaZero<G>, IterationError> {
        let net_config = net_config(game, config);
        // Each iteration sets its own rate before it trains (`train`).
        let tc = train_config(config, config.training.learning_rate);
        // Training runs on the device, and so does the self-play net taken from it.
        let device = config.run.device.open()?;
        let (trainer, iteration) = match checkpoint {
            Some(dir) => {
                let (trainer, meta) = checkpoint::resume(dir, game, &net_config, tc, &device)
                    .map_err(checkpoint_error(dir))?;
                (trainer, meta.iteration)
            }
            None => {
                let seed = config.run.seed;
                (Trainer::on_device(net_config, tc, seed, device)?, 0)
            }
        };
        Ok(AlphaZero {
            game: game.clone(),
            net_config,
            best: trainer.network(),
            trainer,
            config_hash: config.hash_hex(),
            iteration,
            source: Box::new(LocalPlay),
        })
    }

    /// Takes each iteration's new games from `source` instead of playing them here.
    pub fn with_source(self, source: Box<dyn GameSource<G>>) -> AlphaZero<G> {
        AlphaZero { source, ..self }
    }

    /// Scores the new network against the previous checkpoint, UCT and the solver; applies
    /// gating to the self-play network.
    fn evaluate(
        &mut self,
        ctx: &IterationContext<'_, G>,
        metrics: &mut IterationMetrics,
    ) -> Result<(), IterationError> {
        let config = ctx.config;
        let eval = &config.evaluation;
        let mut rng = ctx.rng(Stream::Evaluation);
        let net = self.trainer.network();
        let search = PlaySettings::new(&config.search).cheap;
        let sims = config.search.simulations;
        let bot = |n: InferenceNet| net_bot(n, ctx.game, search, sims);
        let games = eval.games;
        if let Some(dir) = ctx.previous_checkpoint {
            let (old, _) = checkpoint::load(dir, ctx.game, &self.net_config, net.device())
                .map_err(checkpoint_error(dir))?;
            let old = InferenceNet::from_net(&old, net.device());
            let (mut new_bot, mut old_bot) = (bot(net.clone())?, bot(old)?);
            let score = match_score(ctx.game, &mut new_bot, &mut old_bot, games, &mut rng)?;
            metrics.score_vs_previous = Some(score);
        }
        if eval.uct_simulations > 0 {
            let mut uct =
                rzero_engine::bot::MctsBot::uct(eval.uct_simulations as u32, rng.random())?;
            let mut new_bot = bot(net.clone())?;
            let score = match_score(ctx.game, &mut new_bot, &mut uct, games, &mut rng)?;
            metrics.score_vs_uct = Some(score);
        }
        if eval.solver_positions {
            match optimal_share(ctx.game, &net, &mut rng) {
                Ok(share) => metrics.solver_optimal_share = share,
                Err(why) => ctx.progress.println(&format!("selfplay: warning: {why}")),
            }
        }
        let accepted = match (eval.gating, metrics.score_vs_previous) {
            (true, Some(score)) => score >= eval.gating_threshold,
            _ => true,
        };
        if eval.gating {
            metrics.accepted = Some(accepted);
        }
        if accepted {
            self.best = net;
        }
        Ok(())
    }
}

impl<G: Oracle> Iterate<G> for AlphaZero<G> {
    /// Runs one iteration: self-play, training on the window with the new games, evaluation.
    /// With `selfplay.overlap_training`, training on the window as it was runs beside
    /// self-play, and the new games join the window afterwards.
    fn iterate(
        &mut self,
        ctx: &mut IterationContext<'_, G>,
    ) -> Result<IterationReport, IterationError> {
        self.iteration = ctx.iteration;
        let (gathered, trained) = if self.source.overlaps(ctx.config) {
            let steps = ctx.config.training.steps_for(ctx.previous_samples as usize);
            let (trainer, best, shared) = (&mut self.trainer, &self.best, &*ctx);
            let source = &mut self.source;
            let (gathered, trained) = std::thread::scope(|scope| {
                let training = scope.spawn(move || train(trainer, shared, steps));
                let gathered = source.gather(best, shared);
                (
                    gathered,
                    training.join().expect("the training thread panicked"),
                )
            });
            (gathered?, Some(trained?))
        } else {
            (self.source.gather(&self.best, ctx)?, None)
        };
        let Gathered {
            mut metrics,
            plies,
            samples,
        } = gathered;
        let new_samples = samples.len();
        ctx.store_samples(samples)?;
        let trained = match trained {
            Some(trained) => trained,
            None => {
                let steps = ctx.config.training.steps_for(new_samples);
                train(&mut self.trainer, ctx, steps)?
            }
        };
        trained.record(&mut metrics);
        let started = Instant::now();
        if ctx.config.evaluation.is_due(ctx.iteration) {
            self.evaluate(ctx, &mut metrics)?;
        } else {
            self.best = self.trainer.network();
        }
        metrics.eval_seconds = Some(started.elapsed().as_secs_f64());
        Ok(IterationReport { metrics, plies })
    }

    /// Writes the current network into the (existing, empty) directory `dir`.
    fn save_checkpoint(&self, dir: &Path) -> Result<(), IterationError> {
        self.trainer
            .save_checkpoint(dir, &self.game, self.iteration, self.config_hash.clone())
            .map_err(checkpoint_error(dir))
    }
}

/// Plays the games `ids` with `net` under `config`, drawing seeds from `rng`; returns them and
/// the seconds they took. Each finished game is shown on `progress`.
pub(crate) fn play_batch<G: Game>(
    game: &G,
    config: &Config,
    net: &InferenceNet,
    rng: &mut SmallRng,
    ids: Range<u64>,
    progress: &Progress,
) -> Result<(SelfPlayOutput, f64), IterationError> {
    let started = Instant::now();
    let evaluators = (0..config.selfplay.threads.max(1))
        .map(|_| {
            let options = EvalOptions {
                symmetry: if config.replay.symmetries {
                    SymmetryUse::Random
                } else {
                    SymmetryUse::Identity
                },
                seed: rng.random(),
                ..EvalOptions::default()
            };
            NetEvaluator::new(net.clone(), game, options)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let (finished, positions) = (AtomicU64::new(0), AtomicU64::new(0));
    let on_game = |samples: usize| {
        let done = finished.fetch_add(1, Ordering::Relaxed) + 1;
        let seen = positions.fetch_add(samples as u64, Ordering::Relaxed) + samples as u64;
        progress.games(done, seen);
    };
    let settings = PlaySettings::new(&config.search);
    let seed = rng.random();
    let parallel = config.selfplay.parallel_games;
    let played = play_games(game, &settings, ids, parallel, evaluators, seed, &on_game)?;
    Ok((played, started.elapsed().as_secs_f64()))
}

/// What an iteration's training did.
struct Trained {
    learning_rate: f64,
    losses: Option<MeanLosses>,
    diagnostics: Option<Diagnostics>,
    seconds: f64,
}

impl Trained {
    fn record(&self, metrics: &mut IterationMetrics) {
        metrics.learning_rate = Some(self.learning_rate);
        metrics.train_seconds = Some(self.seconds);
        if let Some(l) = self.losses {
            metrics.loss_total = Some(l.total);
            metrics.loss_value = Some(l.value);
            metrics.loss_policy = Some(l.policy);
            metrics.loss_ownership = l.ownership;
            metrics.loss_score = l.score;
        }
        if let Some(d) = self.diagnostics {
            metrics.policy_entropy = Some(d.entropy);
            metrics.value_accuracy = Some(d.value_accuracy);
        }
    }
}

/// Runs `steps` gradient steps on the window at this iteration's learning rate, then measures
/// the network's policy entropy and value accuracy on one more batch.
fn train<G: Game>(
    trainer: &mut Trainer,
    ctx: &IterationContext<'_, G>,
    steps: usize,
) -> Result<Trained, IterationError> {
    let started = Instant::now();
    let training = &ctx.config.training;
    let learning_rate = ctx.learning_rate();
    trainer.set_learning_rate(learning_rate)?;
    let mut rng = ctx.rng(Stream::Training);
    let (window, symmetries, progress) = (&*ctx.window, ctx.symmetries, ctx.progress);
    let report = |m: &MeanLosses| progress.losses(m.total, m.value, m.policy);
    let losses = train_steps(
        trainer, window, &mut rng, training, symmetries, steps, report,
    )?;
    let diagnostics = draw_batch(window, &mut rng, training, symmetries)
        .map(|batch| diagnose(&trainer.network(), &batch));
    Ok(Trained {
        learning_rate,
        losses,
        diagnostics,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// The game counts, outcome split and self-play throughput of `played`.
fn game_metrics(played: &SelfPlayOutput, config: &Config, seconds: f64) -> IterationMetrics {
    let count = |s: Status| played.games.iter().filter(|g| g.status == s).count() as u64;
    let stats = played.stats;
    let busy = seconds * config.selfplay.threads.max(1) as f64;
    IterationMetrics {
        selfplay_seconds: Some(seconds),
        games: played.games.len() as u64,
        first_wins: count(Status::Won(Player::First)),
        second_wins: count(Status::Won(Player::Second)),
        draws: count(Status::Draw),
        mean_batch_size: stats.mean_batch(),
        forward_share: (busy > 0.0).then(|| stats.time.as_secs_f64() / busy),
        ..IterationMetrics::default()
    }
}
