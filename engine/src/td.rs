//! TD(0) value tables (Sutton & Barto, chapter 1): the tabular self-play learner that is the
//! AlphaZero runs' baseline on tic-tac-toe.
//!
//! The table holds V(s) of *afterstates*: the chance of winning (a draw counts 1/2) for the
//! player who just moved into s; a state not yet in the table is worth 1/2, a finished one its
//! outcome. Both players share the table. A player moves greedily on V with probability
//! 1 - epsilon, and after a greedy move its previous afterstate S moves toward the new one S':
//! V(S) <- V(S) + alpha [V(S') - V(S)]. Exploratory moves teach nothing, as in the book. When
//! the game ends, each player's last afterstate moves toward that player's outcome.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::bot::{Bot, BotError, Decision};
use crate::game::{Action, Game, Player, Status};

/// The file a TD run directory keeps its table in.
pub const TABLE_FILE: &str = "td0.json";

/// Marks a file as a TD(0) table (checked on load).
const FORMAT: &str = "rzero-td0-table";

/// The value of a state nobody has judged yet.
const UNKNOWN: f32 = 0.5;

/// Learned afterstate values, by position hash.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ValueTable {
    values: HashMap<u64, f32>,
}

impl ValueTable {
    /// An empty table: every ongoing state is worth 1/2.
    pub fn new() -> ValueTable {
        ValueTable::default()
    }

    /// The number of states with a learned value.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Whether nothing was learned yet.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// V(`after`) for `mover`, the player who just moved into it: its outcome when the game is
    /// over, the learned value otherwise.
    pub fn value<G: Game>(&self, after: &G, mover: Player) -> f32 {
        match after.status() {
            Status::Ongoing => *self.values.get(&after.hash()).unwrap_or(&UNKNOWN),
            status => outcome(status, mover),
        }
    }

    /// The moves of `game` whose afterstates have the highest value, and that value; `None`
    /// when the game is over.
    pub fn best_moves<G: Game>(
        &self,
        game: &G,
        buf: &mut Vec<Action>,
    ) -> Option<(Vec<Action>, f32)> {
        game.legal_actions(buf);
        let mover = game.to_move();
        let mut best = (Vec::new(), f32::NEG_INFINITY);
        for &action in buf.iter() {
            let mut after = game.clone();
            after.play(action);
            let v = self.value(&after, mover);
            if v > best.1 {
                best = (vec![action], v);
            } else if v == best.1 {
                best.0.push(action);
            }
        }
        (!best.0.is_empty()).then_some(best)
    }

    /// Moves V(`state`) toward `target` by the step `alpha`.
    fn update(&mut self, state: u64, target: f32, alpha: f32) {
        let v = self.values.entry(state).or_insert(UNKNOWN);
        *v += alpha * (target - *v);
    }

    /// Writes the table for `game_name` atomically, sorted by hash so equal tables give equal
    /// files. `games` is how many games trained it.
    pub fn save(&self, path: &Path, game_name: &str, games: u64) -> Result<(), TableError> {
        let mut values: Vec<(u64, f32)> = self.values.iter().map(|(&k, &v)| (k, v)).collect();
        values.sort_unstable_by_key(|&(k, _)| k);
        let file = TableFile {
            format: FORMAT.into(),
            game: game_name.into(),
            games,
            values,
        };
        let bytes = serde_json::to_vec(&file).map_err(TableError::Encode)?;
        crate::atomic::write(path, &bytes).map_err(|source| TableError::Io {
            doing: "write",
            path: path.to_owned(),
            source,
        })
    }

    /// Reads a table saved for `game_name`; returns it with the number of games that trained it.
    pub fn load(path: &Path, game_name: &str) -> Result<(ValueTable, u64), TableError> {
        let path_buf = || path.to_owned();
        let bytes = std::fs::read(path).map_err(|source| TableError::Io {
            doing: "read",
            path: path_buf(),
            source,
        })?;
        let file: TableFile =
            serde_json::from_slice(&bytes).map_err(|source| TableError::Parse {
                path: path_buf(),
                source,
            })?;
        if file.format != FORMAT {
            return Err(TableError::Format {
                path: path_buf(),
                format: file.format,
            });
        }
        if file.game != game_name {
            return Err(TableError::OtherGame {
                path: path_buf(),
                found: file.game,
                wanted: game_name.into(),
            });
        }
        if let Some(&(state, value)) = file.values.iter().find(|(_, v)| !(0.0..=1.0).contains(v)) {
            return Err(TableError::Value {
                path: path_buf(),
                state,
                value,
            });
        }
        let values = file.values.into_iter().collect();
        Ok((ValueTable { values }, file.games))
    }
}

/// Why a table cannot be saved or loaded; one line, naming the file.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// The file cannot be read or written.
    #[error("cannot {doing} {}: {source}", path.display())]
    Io {
        /// `read` or `write`.
        doing: &'static str,
        /// The table file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The table cannot be encoded as JSON.
    #[error("cannot encode the TD(0) table: {0}")]
    Encode(serde_json::Error),
    /// The file is not JSON of a table.
    #[error("{} is not a TD(0) table: {source}", path.display())]
    Parse {
        /// The table file.
        path: PathBuf,
        /// Why it does not parse.
        source: serde_json::Error,
    },
    /// The file is JSON of something else.
    #[error("{} is not a TD(0) table (format {format:?})", path.display())]
    Format {
        /// The table file.
        path: PathBuf,
        /// The format it names.
        format: String,
    },
    /// The table was learnt on another game.
    #[error("{} is a table for {found}, not {wanted}", path.display())]
    OtherGame {
        /// The table file.
        path: PathBuf,
        /// The game it is for.
        found: String,
        /// The game asked for.
        wanted: String,
    },
    /// A value that is no probability.
    #[error("{}: value {value} of state {state:016x} is outside [0, 1]", path.display())]
    Value {
        /// The table file.
        path: PathBuf,
        /// The state's hash.
        state: u64,
        /// Its value.
        value: f32,
    },
}

/// The file layout of a saved table.
#[derive(Serialize, Deserialize)]
struct TableFile {
    format: String,
    game: String,
    games: u64,
    values: Vec<(u64, f32)>,
}

/// The outcome of a finished game for `player`: 1 win, 1/2 draw, 0 loss.
fn outcome(status: Status, player: Player) -> f32 {
    status
        .value_for(player)
        .map_or(UNKNOWN, |z| (z + 1.0) / 2.0)
}

/// How the learner explores and learns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TdConfig {
    /// Step size, in (0, 1].
    pub alpha: f32,
    /// Chance of a random (exploratory) move, in [0, 1].
    pub epsilon: f32,
}

impl Default for TdConfig {
    fn default() -> TdConfig {
        TdConfig {
            alpha: 0.1,
            epsilon: 0.1,
        }
    }
}

/// Trains a [`ValueTable`] by self-play.
#[derive(Debug)]
pub struct TdLearner {
    /// The table being learned.
    pub table: ValueTable,
    config: TdConfig,
    rng: SmallRng,
    buf: Vec<Action>,
}

impl TdLearner {
    /// A learner improving `table`, its moves and ties drawn from `seed`.
    pub fn new(table: ValueTable, config: TdConfig, seed: u64) -> TdLearner {
        TdLearner {
            table,
            config,
            rng: SmallRng::seed_from_u64(seed),
            buf: Vec::new(),
        }
    }

    /// Plays one game from `start` against itself, learning as it goes; returns the outcome.
    pub fn self_play<G: Game>(&mut self, start: &G) -> Status {
        let mut game = start.clone();
        // Each player's last afterstate (hash), by `Player::index`.
        let mut last: [Option<u64>; 2] = [None, None];
        while !game.status().is_over() {
            let mover = game.to_move();
            let Some((best, _)) = self.table.best_moves(&game, &mut self.buf) else {
                break;
            };
            let explore = self.rng.random::<f32>() < self.config.epsilon;
            let action = if explore {
                self.buf[self.rng.random_range(0..self.buf.len())]
            } else {
                best[self.rng.random_range(0..best.len())]
            };
            game.play(action);
            if !explore && let Some(previous) = last[mover.index()] {
                let target = self.table.value(&game, mover);
                self.table.update(previous, target, self.config.alpha);
            }
            last[mover.index()] = Some(game.hash());
        }
        let status = game.status();
        for player in [Player::First, Player::Second] {
            // The final afterstate of the player who ended the game already holds the outcome.
            if let Some(state) = last[player.index()].filter(|&s| s != game.hash()) {
                self.table
                    .update(state, outcome(status, player), self.config.alpha);
            }
        }
        status
    }
}

/// Plays greedily on a [`ValueTable`] (`td:PATH`), ties broken at random from a seed.
#[derive(Debug)]
pub struct TdBot {
    table: ValueTable,
    rng: SmallRng,
    buf: Vec<Action>,
}

impl TdBot {
    /// A greedy player on `table`.
    pub fn new(table: ValueTable, seed: u64) -> TdBot {
        TdBot {
            table,
            rng: SmallRng::seed_from_u64(seed),
            buf: Vec::new(),
        }
    }
}

impl<G: Game> Bot<G> for TdBot {
    fn name(&self) -> String {
        "td".into()
    }

    fn choose(&mut self, game: &G) -> Result<Decision, BotError> {
        let (best, v) = self
            .table
            .best_moves(game, &mut self.buf)
            .ok_or(BotError::GameOver)?;
        let action = best[self.rng.random_range(0..best.len())];
        let share = 1.0 / best.len() as f32;
        Ok(Decision {
            action,
            value: Some(2.0 * v - 1.0),
            top: best.iter().map(|&a| (a, share)).collect(),
            pv: vec![action],
        })
    }
}
