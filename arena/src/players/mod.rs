//! Players built from specs: everything that can sit at a board in a match, in `play` or behind
//! the GTP server.
//!
//! A [`Contestant`] wraps a [`Bot`] (random, mcts, az, solver), an external GTP engine or a
//! person, and adds what a match needs beyond choosing moves: resigning, failing (a crashed
//! engine), taking moves back and starting a new seeded game.

pub mod error;
pub mod human;
pub mod network;
pub mod solver;

use std::path::Path;
use std::time::Duration;

use rzero_engine::bot::{Bot, MctsBot, RandomBot};
use rzero_engine::evaluators::RolloutEvaluator;
use rzero_engine::network::InferenceNet;
use rzero_engine::network::burn::tensor::Device;
use rzero_engine::search::{Algorithm, Budget, SearchConfig};
use rzero_engine::td::{TdBot, ValueTable};
use rzero_engine::{Action, Game};

use crate::games::ArenaGame;
use crate::gtp::client::GtpPlayer;
use crate::spec::{Kind, MCTS_SIMS, PlayerSpec, simulations};
pub use error::PlayerError;
use network::{AzSettings, az_bot, load_network};
pub use rzero_engine::contest::{Contestant, Failure, Turn};

/// Makes a fresh bot for games from a start position, with a seed and a time per move.
type Factory<G> = Box<dyn FnMut(&G, u64, Option<Duration>) -> Result<Box<dyn Bot<G>>, PlayerError>>;

/// A [`Bot`] as a contestant; rebuilt for every game so each game has its own seed.
pub struct BotPlayer<G: Game> {
    name: String,
    make: Factory<G>,
    start: G,
    bot: Option<Box<dyn Bot<G>>>,
    seed: u64,
    own_time: Option<Duration>,
    time: Option<Duration>,
}

impl<G: Game> BotPlayer<G> {
    fn new(spec: &PlayerSpec, start: &G, make: Factory<G>) -> BotPlayer<G> {
        BotPlayer {
            name: spec.text.clone(),
            make,
            start: start.clone(),
            bot: None,
            seed: spec.seed.unwrap_or(0),
            own_time: spec.time,
            time: spec.time,
        }
    }

    fn bot(&mut self) -> Result<&mut Box<dyn Bot<G>>, Failure> {
        if self.bot.is_none() {
            let made = (self.make)(&self.start, self.seed, self.time);
            let bot = made.map_err(|e| Failure::Crash(e.to_string()))?;
            self.bot = Some(bot);
        }
        Ok(self.bot.as_mut().expect("just built"))
    }
}

impl<G: Game> Contestant<G> for BotPlayer<G> {
    fn name(&self) -> String {
        self.name.clone()
    }

    fn new_game(&mut self, start: &G, seed: u64) -> Result<(), Failure> {
        self.start = start.clone();
        self.seed = seed;
        self.bot = None;
        self.bot().map(|_| ())
    }

    fn turn(&mut self, game: &G) -> Result<Turn, Failure> {
        Ok(Turn::Play(self.bot()?.choose(game)?))
    }

    fn observe(&mut self, game: &G, action: Action) -> Result<(), Failure> {
        self.bot()?.observe(game, action);
        Ok(())
    }

    fn undo(&mut self, _plies: usize) -> Result<(), Failure> {
        self.bot()?.reset();
        Ok(())
    }

    fn set_move_time(&mut self, time: Option<Duration>) {
        let time = time.or(self.own_time);
        if time != self.time {
            self.time = time;
            self.bot = None;
        }
    }
}

/// The TD(0) table `path` names: the file, or the `td0.json` of a TD run directory.
fn load_table<G: Game>(path: &Path) -> Result<ValueTable, PlayerError> {
    let file = if path.is_dir() {
        path.join(rzero_engine::td::TABLE_FILE)
    } else {
        path.to_path_buf()
    };
    let (table, _) = ValueTable::load(&file, G::NAME).map_err(PlayerError::Table)?;
    Ok(table)
}

/// Builds the player `spec` names for games like `start`: loads checkpoints (their networks on
/// `device`), starts engines.
pub fn build<G: ArenaGame>(
    spec: &PlayerSpec,
    start: &G,
    device: &Device,
) -> Result<Box<dyn Contestant<G>>, PlayerError> {
    let time = spec.time;
    let make: Factory<G> = match &spec.kind {
        Kind::Random => Box::new(|_, seed, _| Ok(Box::new(RandomBot::new(seed)))),
        Kind::Mcts { sims, c, rollouts } => {
            let (sims, c, rollouts) = (*sims, *c, *rollouts);
            Box::new(move |_, seed, time| {
                let config = SearchConfig {
                    algorithm: Algorithm::Uct { c },
                    budget: Budget {
                        simulations: simulations(sims, time, MCTS_SIMS),
                        time,
                    },
                    solver: true,
                    seed,
                    ..SearchConfig::uct(MCTS_SIMS)
                };
                let evaluator = RolloutEvaluator::new(rollouts, seed ^ 0x5eed);
                let bot = MctsBot::new("mcts", config, evaluator)?;
                Ok(Box::new(bot) as Box<dyn Bot<G>>)
            })
        }
        Kind::Az {
            path,
            sims,
            search,
            batch,
            c,
            fpu,
            sym,
        } => {
            let net: InferenceNet = load_network(path, start, device)?;
            let (sims, search, batch, c, fpu, sym) = (*sims, *search, *batch, *c, *fpu, *sym);
            Box::new(move |start, seed, time| {
                let settings = AzSettings {
                    sims,
                    search,
                    batch,
                    c_puct: c,
                    fpu_reduction: fpu,
                    symmetry: sym,
                    time,
                    seed,
                };
                az_bot(&net, start, settings)
            })
        }
        Kind::Solver => {
            G::solver_bot(0)?;
            Box::new(|_, seed, _| Ok(G::solver_bot(seed)?))
        }
        Kind::Td { path } => {
            let table = load_table::<G>(path)?;
            Box::new(move |_, seed, _| Ok(Box::new(TdBot::new(table.clone(), seed))))
        }
        Kind::Gtp { command } => {
            return Ok(Box::new(GtpPlayer::start(&spec.text, command, time)?));
        }
        Kind::Human => return Ok(Box::new(human::Human::stdin(&spec.text))),
    };
    let mut player = BotPlayer::new(spec, start, make);
    player.bot()?;
    Ok(Box::new(player))
}
