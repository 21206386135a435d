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

use rzero_engine::bot::{Bot, Decision, MctsBot, RandomBot};
use rzero_engine::evaluators::RolloutEvaluator;
use rzero_engine::network::burn::tensor::Device;
use rzero_engine::search::{Algorithm, Budget, Search, SearchConfig};
use rzero_engine::td::{TdBot, ValueTable};
use rzero_engine::{Action, AuxiliaryHeads, Game, Status};

use crate::games::ArenaGame;
use crate::gtp::client::GtpPlayer;
use crate::spec::{Kind, MCTS_SIMS, PlayerSpec, RESIGN_MOVES, simulations};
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
    /// Whether a move that wins at once is played without asking the bot (search players).
    finishes: bool,
    /// The `resign=` win rate, and the player's moves in a row below it.
    resign: Option<f32>,
    hopeless: usize,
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
            finishes: matches!(spec.kind, Kind::Mcts { .. } | Kind::Az { .. }),
            resign: spec.resign,
            hopeless: 0,
        }
    }

    /// `decision` as this player's turn: a resignation once its win rate has stayed below the
    /// `resign=` threshold for [`RESIGN_MOVES`] moves in a row.
    fn judged(&mut self, decision: Decision) -> Turn {
        let (Some(threshold), Some(value)) = (self.resign, decision.value) else {
            return Turn::Play(decision);
        };
        let below = (value + 1.0) / 2.0 < threshold;
        self.hopeless = if below { self.hopeless + 1 } else { 0 };
        if self.hopeless >= RESIGN_MOVES {
            Turn::Resign
        } else {
            Turn::Play(decision)
        }
    }

    /// The move that ends `game` at once in the mover's favour, where this player takes one.
    fn finishing(&self, game: &G) -> Option<Turn> {
        let action = self.finishes.then(|| winning_end(game)).flatten()?;
        Some(Turn::Play(Decision::just(action)))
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
        self.hopeless = 0;
        self.bot().map(|_| ())
    }

    fn turn(&mut self, game: &G) -> Result<Turn, Failure> {
        if let Some(turn) = self.finishing(game) {
            return Ok(turn);
        }
        let decision = self.bot()?.choose(game)?;
        Ok(self.judged(decision))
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

    fn turn_watched(
        &mut self,
        game: &G,
        go_on: &mut dyn FnMut(&Search<G>) -> bool,
    ) -> Option<Result<Turn, Failure>> {
        let chosen = match self.bot() {
            Ok(bot) => bot.choose_watched(game, go_on)?,
            Err(e) => return Some(Err(e)),
        };
        // The search still runs, for what it shows.
        let turn = match (self.finishing(game), chosen) {
            (_, Err(e)) => Err(Failure::from(e)),
            (Some(turn), _) => Ok(turn),
            (None, Ok(decision)) => Ok(self.judged(decision)),
        };
        Some(turn)
    }

    fn search_watched(
        &mut self,
        game: &G,
        go_on: &mut dyn FnMut(&Search<G>) -> bool,
    ) -> Option<Result<(), Failure>> {
        let searched = match self.bot() {
            Ok(bot) => bot.choose_watched(game, go_on)?,
            Err(e) => return Some(Err(e)),
        };
        Some(searched.map(|_| ()).map_err(Failure::from))
    }

    fn auxiliary_heads(&mut self, positions: &[G]) -> Option<Vec<AuxiliaryHeads>> {
        self.bot().ok()?.auxiliary_heads(positions)
    }
}

/// A legal move after which the mover has won: in Go, a pass after the opponent's pass when the
/// count (area scoring with komi) wins. A search can miss it where the move's prior is low, the
/// pass's above all; found here by trying every move.
pub fn winning_end<G: Game>(game: &G) -> Option<Action> {
    let mover = game.to_move();
    let mut after = game.clone();
    (0..game.num_actions()).find(|&action| {
        if !game.is_legal(action) {
            return false;
        }
        after.clone_from(game);
        after.play(action);
        after.status() == Status::Won(mover)
    })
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
                let bot = MctsBot::new("mcts", config, evaluator)?.avoiding(G::avoided);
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
            let (net, trained) = load_network(path, start, device)?;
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
                az_bot(&net, &trained, start, settings)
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
