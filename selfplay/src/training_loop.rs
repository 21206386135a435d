//! The AlphaZero step of one iteration: self-play with the search ([`crate::play_games`]),
//! training the network ([`crate::learn`]), evaluation ([`crate::evaluate`]).
//!
//! Everything around it is done by [`crate::driver`]: the run directory, the replay window,
//! chunk files, metrics, checkpoints' names and the `latest` pointer, the budget and the
//! progress display.
//!
//! With gating on, self-play keeps using the last accepted network while training goes on from
//! the newest weights; a resumed run starts self-play from the latest checkpoint.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use rand::Rng;
use rzero_engine::network::checkpoint;
use rzero_engine::network::{
    EvalOptions, InferenceNet, NetConfig, NetEvaluator, NetSize, OptimizerKind, SymmetryUse,
    TrainConfig,
};
use rzero_engine::oracle::Oracle;
use rzero_engine::run::metrics::IterationMetrics;
use rzero_engine::search::SearchError;
use rzero_engine::{Game, Player, Status};

use crate::config::{Config, Optimizer};
use crate::driver::IterationContext;
use crate::evaluate::{match_score, net_bot, optimal_share};
use crate::learn::{Diagnostics, MeanLosses, diagnose, draw_batch, train_steps};
use crate::play_games::{PlaySettings, Played, play_games};
use crate::seed::Stream;

/// Why the training step failed; one line.
#[derive(Debug, thiserror::Error)]
pub enum TrainError {
    /// The network could not be built, trained or evaluated.
    #[error("network: {0}")]
    Network(String),
    /// A search failed.
    #[error("search: {0}")]
    Search(#[from] SearchError),
    /// `IterationContext::store_samples` was called twice in one iteration.
    #[error("samples of iteration {0} were already stored")]
    StoredTwice(u64),
    /// The samples could not be written.
    #[error(transparent)]
    Replay(#[from] crate::replay::ReplayError),
    /// The network could not be saved or loaded.
    #[error("{}: {message}", path.display())]
    Checkpoint {
        /// The checkpoint directory.
        path: PathBuf,
        /// What failed.
        message: String,
    },
}

fn checkpoint_error(path: &Path) -> impl FnOnce(rzero_engine::network::NetError) -> TrainError {
    let path = path.to_owned();
    move |e| TrainError::Checkpoint { path, message: e.0 }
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

/// The state kept across iterations: the network with its optimizer, and the self-play net.
pub struct Trainer<G: Game> {
    game: G,
    net_config: NetConfig,
    trainer: rzero_engine::network::Trainer,
    /// The network self-play uses (the last accepted one under gating).
    best: InferenceNet,
    config_hash: String,
    /// The iteration last run (recorded in checkpoints).
    iteration: u64,
}

/// The architecture of `config.network` for `game`.
fn net_config<G: Game>(game: &G, config: &Config) -> NetConfig {
    let n = &config.network;
    let size = NetSize {
        blocks: n.blocks,
        channels: n.channels,
        policy_channels: n.policy_channels,
        value_channels: n.value_channels,
        value_hidden: n.value_hidden,
    };
    NetConfig::for_game(game, size)
}

/// The optimizer settings of `config.training` at learning rate `lr` (constant: the run's
/// schedule is per iteration, applied by [`Trainer::set_learning_rate`]).
fn train_config(config: &Config, lr: f64) -> TrainConfig {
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
        ..TrainConfig::default()
    }
}

impl<G: Oracle> Trainer<G> {
    /// A trainer for `game` under `config`, starting from the network in `checkpoint` (the
    /// run's latest), or from a fresh network when there is none.
    pub fn new(
        game: &G,
        config: &Config,
        checkpoint: Option<&Path>,
    ) -> Result<Trainer<G>, TrainError> {
        let net_config = net_config(game, config);
        // Each iteration sets its own rate before it trains (`train`).
        let tc = train_config(config, config.training.learning_rate);
        let (trainer, iteration) = match checkpoint {
            Some(dir) => {
                let (trainer, meta) = checkpoint::resume(dir, game, &net_config, tc)
                    .map_err(checkpoint_error(dir))?;
                (trainer, meta.iteration)
            }
            None => {
                let trainer = rzero_engine::network::Trainer::new(net_config, tc, config.run.seed)
                    .map_err(|e| TrainError::Network(e.0))?;
                (trainer, 0)
            }
        };
        Ok(Trainer {
            game: game.clone(),
            net_config,
            best: trainer.network(),
            trainer,
            config_hash: config.hash_hex(),
            iteration,
        })
    }

    /// Runs one iteration: self-play, training on the window with the new games, evaluation.
    /// With `selfplay.overlap_training`, training on the window as it was runs beside
    /// self-play, and the new games join the window afterwards.
    pub fn run_iteration(
        &mut self,
        ctx: &mut IterationContext<'_, G>,
    ) -> Result<IterationReport, TrainError> {
        self.iteration = ctx.iteration;
        let ((played, selfplay_seconds), trained) = if ctx.config.selfplay.overlap_training {
            let steps = ctx.config.training.steps_for(ctx.previous_samples as usize);
            let (trainer, best, shared) = (&mut self.trainer, &self.best, &*ctx);
            let (played, trained) = std::thread::scope(|scope| {
                let training = scope.spawn(move || train(trainer, shared, steps));
                let played = self_play(best, shared);
                (
                    played,
                    training.join().expect("the training thread panicked"),
                )
            });
            (played?, Some(trained?))
        } else {
            (self_play(&self.best, ctx)?, None)
        };
        let mut metrics = game_metrics(&played, ctx.config, selfplay_seconds);
        let plies = played.games.iter().map(|g| g.plies).sum();
        let samples: Vec<_> = played.games.into_iter().flat_map(|g| g.samples).collect();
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

    /// Scores the new network against the previous checkpoint, UCT and the solver; applies
    /// gating to the self-play network.
    fn evaluate(
        &mut self,
        ctx: &IterationContext<'_, G>,
        metrics: &mut IterationMetrics,
    ) -> Result<(), TrainError> {
        let config = ctx.config;
        let eval = &config.evaluation;
        let mut rng = ctx.rng(Stream::Evaluation);
        let net = self.trainer.network();
        let search = PlaySettings::new(&config.search).cheap;
        let sims = config.search.simulations;
        let bot = |n: InferenceNet| net_bot(n, ctx.game, search, sims).map_err(TrainError::Network);
        let games = eval.games;
        if let Some(dir) = ctx.previous_checkpoint {
            let (old, _) = checkpoint::load(dir, ctx.game, &self.net_config, net.device())
                .map_err(checkpoint_error(dir))?;
            let old = InferenceNet::from_net(&old, net.device());
            let (mut new_bot, mut old_bot) = (bot(net.clone())?, bot(old)?);
            let score = match_score(ctx.game, &mut new_bot, &mut old_bot, games, &mut rng)
                .map_err(TrainError::Network)?;
            metrics.score_vs_previous = Some(score);
        }
        if eval.uct_simulations > 0 {
            let mut uct =
                rzero_engine::bot::MctsBot::uct(eval.uct_simulations as u32, rng.random())?;
            let mut new_bot = bot(net.clone())?;
            let score = match_score(ctx.game, &mut new_bot, &mut uct, games, &mut rng)
                .map_err(TrainError::Network)?;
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

    /// Writes the current network into the (existing, empty) directory `dir`.
    pub fn save_checkpoint(&self, dir: &Path) -> Result<(), TrainError> {
        self.trainer
            .save_checkpoint(dir, &self.game, self.iteration, self.config_hash.clone())
            .map_err(checkpoint_error(dir))
    }
}

/// Plays an iteration's games with `net`; returns them and the seconds they took.
fn self_play<G: Game>(
    net: &InferenceNet,
    ctx: &IterationContext<'_, G>,
) -> Result<(Played, f64), TrainError> {
    let started = Instant::now();
    let config = ctx.config;
    let mut rng = ctx.rng(Stream::SelfPlay);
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
            NetEvaluator::new(net.clone(), ctx.game, options)
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| TrainError::Network(e.0))?;
    let games = config.selfplay.games_per_iteration as u64;
    let first = ctx.iteration << 32;
    let (finished, positions) = (AtomicU64::new(0), AtomicU64::new(0));
    let progress = ctx.progress;
    let on_game = |samples: usize| {
        let done = finished.fetch_add(1, Ordering::Relaxed) + 1;
        let seen = positions.fetch_add(samples as u64, Ordering::Relaxed) + samples as u64;
        progress.games(done, seen);
    };
    let settings = PlaySettings::new(&config.search);
    let seed = rng.random();
    let parallel = config.selfplay.parallel_games;
    let played = play_games(
        ctx.game,
        &settings,
        first..first + games,
        parallel,
        evaluators,
        seed,
        &on_game,
    )?;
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
    trainer: &mut rzero_engine::network::Trainer,
    ctx: &IterationContext<'_, G>,
    steps: usize,
) -> Result<Trained, TrainError> {
    let started = Instant::now();
    let training = &ctx.config.training;
    let learning_rate = ctx.learning_rate();
    trainer
        .set_learning_rate(learning_rate)
        .map_err(|e| TrainError::Network(e.to_string()))?;
    let mut rng = ctx.rng(Stream::Training);
    let (window, symmetries, progress) = (&*ctx.window, ctx.symmetries, ctx.progress);
    let report = |m: &MeanLosses| progress.losses(m.total, m.value, m.policy);
    let losses = train_steps(
        trainer, window, &mut rng, training, symmetries, steps, report,
    )
    .map_err(|e| TrainError::Network(e.0))?;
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
fn game_metrics(played: &Played, config: &Config, seconds: f64) -> IterationMetrics {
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
