//! `az:PATH` players: a checkpoint's network guiding PUCT or Gumbel search, or, with `sims=0`,
//! its policy head alone.

use std::path::{Path, PathBuf};
use std::time::Duration;

use rzero_engine::bot::{Bot, BotError, Decision, MctsBot};
use rzero_engine::evaluators::Evaluator;
use rzero_engine::network::burn::tensor::Device;
use rzero_engine::network::checkpoint::{self, META_FILE};
use rzero_engine::network::{EvalOptions, InferenceNet, NetEvaluator, SymmetryUse};
use rzero_engine::run::RunDir;
use rzero_engine::search::{Algorithm, Budget, Search, SearchConfig};
use rzero_engine::{Action, AuxiliaryHeads, Game};

use super::error::PlayerError;
use crate::games::ArenaGame;
use crate::spec::{AZ_SIMS, NetSearch, simulations};

/// The checkpoint directory `path` names: itself, or a run directory's latest checkpoint.
pub fn resolve_checkpoint(path: &Path) -> Result<PathBuf, PlayerError> {
    if path.join(META_FILE).is_file() {
        return Ok(path.to_path_buf());
    }
    let run = RunDir::open(path).map_err(|_| PlayerError::NotACheckpoint(path.into()))?;
    run.latest_checkpoint()?
        .ok_or_else(|| PlayerError::NoCheckpoint(path.into()))
}

/// Loads the network of the checkpoint `path` names onto `device`, checking that it plays
/// `start`'s game and configuration as read with its own inputs ([`Game::for_network`]), and
/// the configuration it was trained under.
pub fn load_network<G: ArenaGame>(
    path: &Path,
    start: &G,
    device: &Device,
) -> Result<(InferenceNet, G::Config), PlayerError> {
    let dir = resolve_checkpoint(path)?;
    let meta = checkpoint::read_meta(&dir)?;
    if meta.game != G::NAME {
        return Err(PlayerError::WrongGame {
            dir,
            found: meta.game,
            wanted: G::NAME,
        });
    }
    let trained = checkpoint::trained_config::<G>(&meta)?;
    let seen = at_trained_komi(&start.for_network(&trained), &trained, &dir);
    let (net, _) = checkpoint::load(&dir, &seen, &meta.net, device)?;
    Ok((InferenceNet::from_net(&net, device), trained))
}

/// `seen`, or, where its network cannot see komi and was trained at another, `seen` at the
/// network's komi for the checkpoint check, with a warning: such a network still plays any komi,
/// as after GTP's `komi`, but its win rates are those of its own.
fn at_trained_komi<G: ArenaGame>(seen: &G, trained: &G::Config, dir: &Path) -> G {
    if G::network_key(seen.config()) == G::network_key(trained) {
        return seen.clone();
    }
    let (Some(komi), Some(playing)) = (G::config_komi(trained), G::config_komi(seen.config()))
    else {
        return seen.clone();
    };
    match G::with_komi(seen, komi) {
        Some(at) if G::network_key(at.config()) == G::network_key(trained) => {
            eprintln!(
                "warning: {} was trained at komi {komi} without a komi input; at komi {playing} its win rates are still komi {komi}'s",
                dir.display()
            );
            at
        }
        _ => seen.clone(),
    }
}

/// How an `az` player searches.
#[derive(Clone, Copy, Debug)]
pub struct AzSettings {
    /// Simulations per move as given (`Some(0)`: raw policy).
    pub sims: Option<u32>,
    /// PUCT or Gumbel.
    pub search: NetSearch,
    /// Leaves evaluated per network call.
    pub batch: usize,
    /// PUCT's `c_puct` in place of the default.
    pub c_puct: Option<f32>,
    /// PUCT's FPU reduction in place of the default.
    pub fpu_reduction: Option<f32>,
    /// The board symmetries the network sees positions under.
    pub symmetry: SymmetryUse,
    /// Time per move.
    pub time: Option<Duration>,
    /// Seed of the search and the evaluator.
    pub seed: u64,
}

/// A bot playing `net` in games like `start` (never a move the game says to avoid unless every
/// other loses, see [`ArenaGame::avoided`]).
pub fn az_bot<G: ArenaGame>(
    net: &InferenceNet,
    trained: &G::Config,
    start: &G,
    settings: AzSettings,
) -> Result<Box<dyn Bot<G>>, PlayerError> {
    let seen = start.for_network(trained);
    let bot = net_bot(net, &seen, settings)?;
    if seen.config() == start.config() {
        return Ok(bot);
    }
    Ok(Box::new(ForNetwork {
        bot,
        trained: trained.clone(),
    }))
}

/// [`az_bot`] for positions already read with the network's inputs.
fn net_bot<G: ArenaGame>(
    net: &InferenceNet,
    start: &G,
    settings: AzSettings,
) -> Result<Box<dyn Bot<G>>, PlayerError> {
    let options = EvalOptions {
        seed: settings.seed,
        symmetry: settings.symmetry,
        ..EvalOptions::default()
    };
    let evaluator = NetEvaluator::new(net.clone(), start, options)?;
    if settings.sims == Some(0) {
        return Ok(Box::new(PolicyBot::new(evaluator)));
    }
    let (mut config, default_sims) = match settings.search {
        NetSearch::Puct => (SearchConfig::puct(AZ_SIMS), None),
        // Gumbel plans its halving for the simulation count, so a timed search keeps one.
        NetSearch::Gumbel => (SearchConfig::gumbel(AZ_SIMS), Some(AZ_SIMS)),
    };
    let sims = match (settings.sims, default_sims) {
        (None, Some(n)) => n,
        (sims, _) => simulations(sims, settings.time, AZ_SIMS),
    };
    config.budget = Budget {
        simulations: sims,
        time: settings.time,
    };
    if let Algorithm::Puct {
        c_puct,
        fpu_reduction,
    } = &mut config.algorithm
    {
        *c_puct = settings.c_puct.unwrap_or(*c_puct);
        *fpu_reduction = settings.fpu_reduction.unwrap_or(*fpu_reduction);
    }
    config.leaves_per_batch = settings.batch;
    // Exact results propagate as in the rollout players (`mcts`), so a network player never
    // misses a forced win or walks into a proven loss that its search has seen.
    config.solver = true;
    config.seed = settings.seed;
    let bot = MctsBot::new("az", config, evaluator)?.avoiding(G::avoided);
    Ok(Box::new(bot))
}

/// A bot whose network reads positions with other inputs than the match's: every position is
/// handed on as [`Game::for_network`] reads it.
struct ForNetwork<G: Game> {
    bot: Box<dyn Bot<G>>,
    trained: G::Config,
}

impl<G: Game> Bot<G> for ForNetwork<G> {
    fn name(&self) -> String {
        self.bot.name()
    }

    fn choose(&mut self, game: &G) -> Result<Decision, BotError> {
        self.bot.choose(&game.for_network(&self.trained))
    }

    fn observe(&mut self, game: &G, action: Action) {
        self.bot.observe(&game.for_network(&self.trained), action);
    }

    fn reset(&mut self) {
        self.bot.reset();
    }

    fn choose_watched(
        &mut self,
        game: &G,
        go_on: &mut dyn FnMut(&Search<G>) -> bool,
    ) -> Option<Result<Decision, BotError>> {
        self.bot
            .choose_watched(&game.for_network(&self.trained), go_on)
    }

    fn auxiliary_heads(&mut self, positions: &[G]) -> Option<Vec<AuxiliaryHeads>> {
        let seen: Vec<G> = positions
            .iter()
            .map(|p| p.for_network(&self.trained))
            .collect();
        self.bot.auxiliary_heads(&seen)
    }
}

/// The policy head's most likely move, no search.
pub struct PolicyBot<G: Game> {
    evaluator: NetEvaluator<G>,
    priors: Vec<f32>,
}

impl<G: Game> PolicyBot<G> {
    /// Plays the favourite move of `evaluator`'s network.
    pub fn new(evaluator: NetEvaluator<G>) -> PolicyBot<G> {
        PolicyBot {
            evaluator,
            priors: Vec::new(),
        }
    }
}

impl<G: Game> Bot<G> for PolicyBot<G> {
    fn name(&self) -> String {
        "policy".into()
    }

    fn choose(&mut self, game: &G) -> Result<Decision, BotError> {
        if game.status().is_over() {
            return Err(BotError::GameOver);
        }
        self.priors.resize(game.num_actions(), 0.0);
        let mut value = [0.0];
        let position = std::slice::from_ref(game);
        self.evaluator
            .evaluate(position, &mut self.priors, &mut value);
        let mut top: Vec<(usize, f32)> = (0..self.priors.len())
            .filter(|&a| game.is_legal(a))
            .map(|a| (a, self.priors[a]))
            .collect();
        top.sort_by(|x, y| y.1.total_cmp(&x.1).then(x.0.cmp(&y.0)));
        let action = top.first().ok_or(BotError::GameOver)?.0;
        Ok(Decision {
            action,
            value: Some(value[0]),
            top,
            pv: vec![action],
        })
    }

    fn auxiliary_heads(&mut self, positions: &[G]) -> Option<Vec<AuxiliaryHeads>> {
        self.evaluator.auxiliary_heads(positions)
    }
}
